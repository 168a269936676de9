// Propagation of coefficient uncertainty to the maneuvers and the stability indices (issue 17,
// items 3–4): Monte Carlo over the coefficients' joint distribution (coefficients/distribution.hpp)
// on all cores, with Monte Carlo standard errors, against the first-order estimate from the
// sensitivities (sensitivity.hpp), and the ranking of which coefficient matters.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "manta/coefficients/distribution.hpp"
#include "manta/maneuvers/maneuvers.hpp"
#include "manta/maneuvers/sensitivity.hpp"

namespace manta::maneuvers {

/// Statistics of one quantity over the samples where it exists (NaN = absent, e.g. a turn that
/// never reached 180°).
struct SampleStatistics {
  std::string name, unit;
  double nominal = 0;  ///< at the set's own values
  int count = 0;       ///< samples where it exists
  double mean = 0, standardDeviation = 0;
  double meanStandardError = 0;               ///< s / √n
  double standardDeviationStandardError = 0;  ///< s / √(2 (n − 1)) (normal samples)
  double lower95 = 0, upper95 = 0;            ///< 2.5 % and 97.5 % sample quantiles
  /// First-order (linearised) standard deviation √(g Σ gᵀ) from the sensitivities g at the
  /// nominal values; NaN when the quantity has no sensitivities.
  double firstOrderSigma = 0;
};
SampleStatistics sampleStatistics(const std::string& name, const std::string& unit, double nominal,
                                  const std::vector<double>& values);

/// A probability estimated from samples, with its binomial standard error √(p (1 − p) / n).
struct Probability {
  double p = 0, standardError = 0;
  int count = 0;
};

/// Draws `samples` coefficient vectors (serially, from `seed`, so the draws do not depend on the
/// number of threads) and evaluates f(index, coefficients) for each on `threads` threads (0 = all
/// cores). f returns `outputs` values (NaN for absent ones) and may throw: that sample's outputs
/// are then NaN and its message is kept.
struct MonteCarloRun {
  Eigen::MatrixXd inputs;             ///< samples × coefficients
  Eigen::MatrixXd outputs;            ///< samples × outputs
  std::vector<std::string> failures;  ///< "sample i: message"
  int threads = 1;
  double wallTime = 0;  ///< [s]
};
MonteCarloRun monteCarlo(const coefficients::CoefficientDistribution& distribution, int samples, std::uint64_t seed,
                         int threads, int outputs, const std::function<Eigen::VectorXd(int, const Eigen::VectorXd&)>& f,
                         const std::function<void(int done, int total)>& progress = {});

struct UncertaintyOptions {
  int samples = 1000;
  std::uint64_t seed = 1;
  int threads = 0;                                                                  ///< 0 = all cores
  double rudder = 0.3490658503988659;                                               ///< turning circle δr [rad] (20°)
  bool zigzag = true;                                                               ///< also the δ/ψ zig-zag
  double zigzagDeflection = 0.3490658503988659, zigzagSwitch = 0.3490658503988659;  ///< [rad]
  ManeuverOptions maneuver;                                                         ///< speed, duration, integrator
  int tracks = 200;            ///< sample turning tracks kept for the envelope
  double trackInterval = 0.5;  ///< [s] between kept track points (the first 1¼ circles)
  void validate() const;
};

/// One coefficient's share in one metric's uncertainty: |∂metric/∂c'| σ(c').
struct Contribution {
  std::string metric, coefficient;
  double derivative = 0;     ///< ∂metric/∂c' [metric unit]
  double sigma = 0;          ///< σ(c') [-]
  double contribution = 0;   ///< |derivative| σ [metric unit]
  double normalised = 0;     ///< contribution / |metric| (when the metric is not zero)
  double varianceShare = 0;  ///< (derivative σ)² / Σ_k (derivative_k σ_k)²
};

struct UncertaintyResult {
  std::vector<std::string> coefficients;  ///< the distribution's keys
  std::vector<std::string> components;    ///< what makes up each one's variance
  Eigen::VectorXd sigma;                  ///< their standard deviations
  std::vector<std::string> outputNames, outputUnits;
  Eigen::VectorXd nominal;  ///< outputs at the set's values
  MonteCarloRun run;
  std::vector<SampleStatistics> statistics;  ///< per output
  Probability GhNegative, GvNegative;        ///< P(G_h < 0), P(G_v < 0)
  /// Per output that has sensitivities: every coefficient's contribution, largest first.
  std::vector<std::vector<Contribution>> ranking;
  MetricSensitivities turnSensitivities, zigzagSensitivities, stability;
  std::vector<std::vector<std::array<double, 2>>> tracks;  ///< (x0, y0) of the first samples' turns [m]
  std::vector<std::array<double, 2>> nominalTrack;
  double sensitivityTime = 0;  ///< wall time of the sensitivities [s]
};

/// The turning circle (advance, transfer, tactical and steady diameter), the zig-zag's first two
/// overshoots, G_h, G_v and the critical speed: nominal, Monte Carlo statistics, P(G < 0), the
/// first-order estimate and the ranking.
UncertaintyResult propagateUncertainty(const coefficients::CoefficientSet& set,
                                       const coefficients::CoefficientDistribution& distribution,
                                       const UncertaintyOptions& options,
                                       const std::function<void(int done, int total)>& progress = {});

/// As JSON (statistics, probabilities, ranking, the coefficients' distribution) and CSV (one
/// row per sample: coefficients and outputs; the ranking; the tracks).
std::string uncertaintyJson(const UncertaintyResult& result, const UncertaintyOptions& options);
std::string samplesCsv(const UncertaintyResult& result);
std::string rankingCsv(const UncertaintyResult& result);
std::string tracksCsv(const UncertaintyResult& result);
/// Tables for people: the statistics against the first-order estimate, the probabilities and the
/// five coefficients that matter most for each metric.
std::string uncertaintyTable(const UncertaintyResult& result);

}  // namespace manta::maneuvers
