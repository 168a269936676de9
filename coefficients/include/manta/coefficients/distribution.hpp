// The joint distribution of a set's coefficients (issue 17, item 4): a multivariate normal whose
// covariance adds up, per coefficient,
//   - the fit's covariance with the other terms of the same fit (coefficient_set.hpp), as stored;
//   - the discretisation uncertainty as an independent term, u_num = U_num / k: U_num from the
//     grid-convergence estimator is an expanded uncertainty at about 95 % coverage (Roache's
//     F_s = 1.25 with three grids; ITTC 7.5-03-01-01, ASME V&V 20-2009 §2-4), so k = 2;
//   - any spread the user gives (the model-form uncertainty no solver reports on itself), absolute
//     or relative to the value.
// Samples come from the distribution's symmetric square root (eigen-decomposition, so a
// covariance with exactly dependent terms is fine), in a fixed order from one seed.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "manta/coefficients/coefficient_set.hpp"

namespace manta::coefficients {

/// A spread the user gives to one coefficient (or, with key "*", to every coefficient of the set).
struct CoefficientSpread {
  std::string key;
  double sigma = 0;       ///< standard deviation: prime units, or a fraction of |value| when relative
  bool relative = false;  ///< sigma is a fraction of |value|
  /// Parses "KEY=SIGMA" or "KEY=P%" (e.g. "Nr=10%", "Yv=0.002", "*=5%"). Throws InputError with
  /// `where` (the option's name) as the key.
  static CoefficientSpread parse(const std::string& text, const std::string& where);
};

struct DistributionOptions {
  bool fitCovariance = true;   ///< the fits' covariances
  bool discretisation = true;  ///< U_num / coverageFactor, independent
  double coverageFactor = 2.0;
  std::vector<CoefficientSpread> spreads;  ///< added in quadrature, independent
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct CoefficientDistribution {
  std::vector<std::string> keys;  ///< the coefficients with a nonzero variance
  Eigen::VectorXd mean;           ///< the set's values
  Eigen::MatrixXd covariance;     ///< prime units²
  /// Per key: what makes up its variance (e.g. "fit σ 2.1e-05; U_num/2 3.0e-04; user 10 %").
  std::vector<std::string> components;
  Eigen::VectorXd standardDeviation() const { return covariance.diagonal().cwiseMax(0.0).cwiseSqrt(); }
  int index(const std::string& key) const;  ///< -1 when absent
};

/// The distribution of `set`'s coefficients. A spread naming a coefficient the set lacks is an
/// InputError (key "spread"); a set without any uncertainty gives an empty distribution.
CoefficientDistribution coefficientDistribution(const CoefficientSet& set, const DistributionOptions& options);

/// Draws coefficient vectors from a distribution: N(mean, covariance) through the covariance's
/// symmetric square root, with the standard library's 64-bit Mersenne twister and normal
/// distribution (the same sequence for the same seed).
class CoefficientSampler {
 public:
  CoefficientSampler(const CoefficientDistribution& distribution, std::uint64_t seed);
  Eigen::VectorXd next();

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd root_;
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_;
};

/// `set` with the distribution's coefficients replaced by `values` (sources say "sample").
CoefficientSet withValues(const CoefficientSet& set, const std::vector<std::string>& keys,
                          const Eigen::VectorXd& values);

}  // namespace manta::coefficients
