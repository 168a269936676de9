// From captive-test forces to coefficients: the captive table (captive_run.hpp; one run per
// row, any source: the panel solver, OpenFOAM, a towing tank) and the seed's extraction rules
// (shared/seed/method.md), each a Ceres fit (fit.hpp) with standard errors.
//
// Model forms, in the prime system of the table (forces / ½ρU²L², moments / ½ρU²L³):
//   drift        Y′ = Y′v v′ + Y′v|v| v′|v′|,  N′ likewise           v′ = −sin β
//   incidence    Z′ = Z′w w′ + Z′w|w| w′|w′|,  M′ likewise           w′ = sin α
//   yaw arm      Y′ = Y′r r′ + Y′r|r| r′|r′|,  N′ likewise           r′ = L/R (through the origin)
//   pitch arm    Z′ = Z′q q′ + Z′q|q| q′|q′|,  M′ likewise           q′ = L/R
//                (an arm sweep with both senses of rotation, R < 0 too, adds a constant: the
//                loads at zero rotation of a vehicle without top–bottom symmetry)
//   rudder       Y′ = Y′δr δr + Y′δr|δr| δr|δr|, N′ likewise
//   stern planes Z′ = Z′δs δs + Z′δs|δs| δs|δs|, M′ likewise
//   straight tow X′ = X′uu (the mean over the speeds: X′ is X/(½ρU²L²) at u′ = 1)
// The quadratic terms take up the cross-flow (odd, quadratic) part, so the linear terms are
// slopes at the origin, as the seed and Roddy define them.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "manta/coefficients/captive_run.hpp"
#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/fit.hpp"

namespace manta::coefficients {

/// One fitted coefficient with its statistics.
struct FittedCoefficient {
  std::string name;  ///< catalogue key (terms.hpp), e.g. "Yv", "Nr", "Ydr"
  double value = 0, standardError = 0;
  double rSquared = 0;
  int points = 0;
  double rangeMin = 0, rangeMax = 0;  ///< range of the regressor used (v′, w′, r′, q′ or δ [rad])
  std::string model;                  ///< the model form, e.g. "Y' = Yv v' + Yv|v| v'|v'|"
  /// Covariance with every term of the same fit (itself included: the variance, standardError²).
  std::map<std::string, double> covariance;
  /// Discretisation uncertainty U_num (grid_convergence.hpp) and how it was obtained, when a
  /// three-mesh study gave one.
  std::optional<double> uNum;
  std::string uNumMethod;
};

struct ExtractionOptions {
  double length = 0;  ///< L of the table's prime system [m], for r′ = q′ = L/R
  /// The nonlinear companion of each linear term: x|x| (the Feldman form, spec §2.7: Y′v|v|, …)
  /// or x³ (the cubic alternative of the seed's odd/even comparison: Y′vvv, …, not simulator terms).
  enum class Nonlinear { OddQuadratic, Cubic };
  Nonlinear nonlinear = Nonlinear::OddQuadratic;
  FitOptions fit;
  int minimumPoints = 3;  ///< per fit; fewer gives an error naming the test
  void validate() const;
};

/// Fits every coefficient the table has data for (a test absent from the table is skipped).
/// Throws InputError (file = table source) when a test has too few points for its model.
std::vector<FittedCoefficient> extractCoefficients(const CaptiveTable& table, const ExtractionOptions& options);

/// Joint fit of one equation ('Y', 'N', 'Z' or 'M') across every test that excites it: for Y and
/// N the linear and odd-quadratic terms in v′, r′ and δr over the straight, drift, yaw-arm and
/// rudder runs together (Z, M: w′, q′, δs over straight, incidence, pitch-arm, stern-plane runs),
/// solved as one problem with Ceres' sparse normal Cholesky (SuiteSparse CHOLMOD). Runs that
/// combine motions (drift with rudder, say) enter with all their regressors, which the
/// test-by-test fits cannot use.
std::vector<FittedCoefficient> jointFit(const CaptiveTable& table, char equation, const ExtractionOptions& options);

}  // namespace manta::coefficients

namespace manta::coefficients {

/// A simulator-ready set from a base set (mass properties, propulsion, control limits, hull
/// cross-flow strips and any coefficient not measured) and the captive-test results: the
/// fitted linear coefficients and the added masses (prime, about the base's origin and on its
/// length: convert the base first) replace the base's. Quadratic terms (v|v| …) are not taken
/// when the base carries cross-flow strips, which already model them. Each replaced value's
/// source names `source`; the set's notes say what came from where.
CoefficientSet assembleSet(const CoefficientSet& base, const std::vector<FittedCoefficient>& fitted,
                           const Eigen::Matrix<double, 6, 6>& addedMassPrime, const std::string& source);

/// `base` with the fitted linear terms of another campaign (e.g. RANS runs of the coefficients it ran)
/// in place of its own: each taken value with its standard error, covariance and U_num and a source
/// naming `source`; quadratic terms are skipped when the base carries cross-flow strips (as in
/// assembleSet); the added masses and everything else stay the base's. `taken` (optional) receives the
/// names replaced. A note in the set says which values came from where.
CoefficientSet overlayFitted(const CoefficientSet& base, const std::vector<FittedCoefficient>& fitted,
                             const std::string& source, std::vector<std::string>* taken = nullptr);

/// The added-mass coefficients a set takes from a 6 × 6 prime added-mass matrix m′: the
/// coefficient `key` is −m′(i, j) (X′ of acceleration j′ is −m′_ij, the non-circulatory solution).
struct AddedMassTerm {
  const char* key;
  int i, j;
};
inline constexpr AddedMassTerm kAddedMassTerms[] = {
    {"Xudot", 0, 0},
    {"Yvdot", 1, 1},
    {"Zwdot", 2, 2},
    {"Kpdot", 3, 3},
    {"Mqdot", 4, 4},
    {"Nrdot", 5, 5},
    {"Yrdot", 1, 5},
    {"Nvdot", 5, 1},
    {"Zqdot", 2, 4},
    {"Mwdot", 4, 2},
    // Roll couplings (a sail or an X tail off the axis): zero for a body of revolution.
    {"Ypdot", 1, 3},
    {"Kvdot", 3, 1},
    {"Krdot", 3, 5},
    {"Npdot", 5, 3}};

}  // namespace manta::coefficients
