// System identification from free-running trials (issue 20): the coefficients that explain
// recorded turning circles, zig-zags and pull-outs, with their covariance, starting from a set.
//
// Multiple shooting (Bock & Plitt 1984): each trial is cut into segments of about
// `segmentDuration`; each segment is integrated from its own initial state (a parameter block) with
// the CVODES forward sensitivities to that state and to the free coefficients, and a segment's end
// must meet the next one's start (continuity residuals, weighted a hundred times the measurement
// noise). Measured channels are weighted by their noise, one residual block per sample under a
// robust loss; the starting set's values are priors with their uncertainties. Ceres solves the
// block-sparse problem with SuiteSparse (SPARSE_NORMAL_CHOLESKY). The estimate's covariance is the
// inverse of the information on the coefficients after the segment states are eliminated (Schur
// complement); the data's own information (without the priors) says what the trials identify.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/common/enum_names.hpp"
#include "manta/common/messages.hpp"
#include "manta/eom/simulator.hpp"
#include "manta/maneuvers/trial.hpp"

namespace manta::maneuvers {

enum class IdentificationLoss { None, Huber, Cauchy };
/// The names on the command line, in Python and in identification.json (--loss huber|cauchy|none).
inline constexpr EnumName<IdentificationLoss> kIdentificationLossNames[] = {
    {IdentificationLoss::None, "none"}, {IdentificationLoss::Huber, "huber"}, {IdentificationLoss::Cauchy, "cauchy"}};

struct IdentificationOptions {
  std::vector<std::string> free;  ///< coefficient keys to estimate (terms.hpp)
  double segmentDuration = 10;    ///< [s] multiple-shooting segment length
  double gapFactor = 2;           ///< a time step this many times the median one is a gap (splits)
  bool priors = true;             ///< the starting values as priors
  /// The prior standard deviation of a starting value: the set's stated uncertainty (fit standard
  /// error and U_num combined) but never less than this fraction of its magnitude. A fit's standard
  /// error says how well a model matches its own captive runs, not how far the model is from the
  /// vehicle: a panel-method set's are 1e-16 to 1e-4 while its values are off by tens of per cent.
  double priorSpread = 0.5;
  /// The prior standard deviation [prime units] of a term the set does not give (or gives as zero):
  /// the size of a typical manoeuvring derivative, so the prior holds it near zero only where the
  /// trials say nothing.
  double priorFloor = 1e-3;
  using Loss = IdentificationLoss;
  Loss loss = Loss::Huber;
  /// Robust loss threshold, in noise standard deviations per channel of a sample.
  double lossScale = 3;
  /// |correlation| of two coefficients in the trials' own information beyond which they are
  /// reported as not separated: 0.99 is a variance inflation 1/(1 − ρ²) of 50, where the pair's
  /// common direction is known fifty times better (in variance) than either coefficient. Below it
  /// precise data still fix both (a zig-zag's Yv and Yr: ρ ≈ 0.97, each to a few per cent).
  double correlationBound = 0.99;
  /// When the residuals come out beyond twice the stated noise in χ²/dof, scale every noise level
  /// by √(χ²/dof) and solve again, so that the data weigh what their scatter says against the priors.
  /// Off by default: where the scatter is a model structure the trials' boat does not have, the
  /// robust loss then reweights the samples, and the SUBOFF example of docs/identification.md moved
  /// further along its Yv–Yr ridge, not back towards the priors.
  bool rescaleNoise = false;
  int maxIterations = 50;
  int threads = 2;
  /// Suggest which extra maneuver separates what the trials cannot (simulated with the estimate).
  bool suggestManeuvers = true;
  eom::IntegratorOptions integrator{eom::IntegrationMethod::BDF, 1e-8, 1e-9, 0, 200000};
  MessageHandler messages;  ///< progress: one message per Gauss-Newton iteration
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct IdentifiedCoefficient {
  std::string key;
  double initial = 0, estimate = 0;
  double priorSd = 0;  ///< 0 without priors
  double standardError = 0;
  double dataStandardError = 0;  ///< from the trials alone (infinite where they say nothing)
  bool changed = false;          ///< moved by more than two standard errors
};

/// A pair the trials cannot separate, and the extra maneuver that would.
struct Inseparable {
  std::string a, b;
  double correlation = 0;      ///< in the trials' own information
  std::string maneuver;        ///< the candidate that separates them best ("" when none was tried)
  double correlationWith = 0;  ///< the pair's correlation with that maneuver added
};

/// One trial before and after: the trial re-simulated (from the estimated initial state of each of
/// its pieces) with the starting and with the identified set.
struct TrialReplay {
  std::string file;
  std::vector<eom::SimulationResult> before, after;  ///< one per piece
  std::vector<std::size_t> pieceStarts;
  /// RMS of (simulated − measured) / sigma per channel (NaN where not measured).
  std::array<double, kChannelCount> rmsBefore{}, rmsAfter{};
};

struct IdentificationSummary {
  int iterations = 0;
  double initialCost = 0, finalCost = 0;
  bool converged = false;
  std::string ceresReport;
  int segments = 0, residuals = 0, parameters = 0;
  double chiSquarePerDof = 0;  ///< at the stated noise: 2·cost / (residuals − parameters), ≈ 1 when they are right
  double noiseScale = 1;       ///< the factor the noise levels were scaled by (IdentificationOptions::rescaleNoise)
  double seconds = 0;
};

struct IdentificationResult {
  coefficients::CoefficientSet set;  ///< the starting set with the estimates and their provenance
  std::vector<IdentifiedCoefficient> coefficients;
  Eigen::MatrixXd covariance, correlation;  ///< of the estimate (priors included), prime units
  Eigen::MatrixXd dataCorrelation;          ///< from the trials alone (pseudo-inverse)
  double informationCondition = 0;          ///< of the trials' information scaled to unit diagonal
  std::vector<Inseparable> inseparable;
  std::vector<std::string> statements;  ///< plain-language identifiability findings
  std::vector<TrialReplay> trials;
  IdentificationSummary summary;
};

/// Estimates `options.free` from the trials, starting from `start`. Throws std::invalid_argument
/// for an unknown coefficient or a trial too short to identify anything.
IdentificationResult identify(const coefficients::CoefficientSet& start, const std::vector<Trial>& trials,
                              const IdentificationOptions& options);

}  // namespace manta::maneuvers
