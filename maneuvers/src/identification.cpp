#include "manta/maneuvers/identification.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Sparse>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "manta/coefficients/terms.hpp"
#include "manta/common/units.hpp"
#include "manta/maneuvers/maneuvers.hpp"

namespace manta::maneuvers {

namespace co = manta::coefficients;
namespace ix = eom::idx;

void IdentificationOptions::validate() const {
  if (free.empty()) throw std::invalid_argument("identify.free: no coefficient to estimate");
  for (const auto& k : free) {
    if (co::termIndex(k) < 0) throw std::invalid_argument("identify.free: \"" + k + "\" is not a coefficient name");
    if (std::count(free.begin(), free.end(), k) > 1)
      throw std::invalid_argument("identify.free: \"" + k + "\" is given twice");
  }
  if (!(segmentDuration > 0)) throw std::invalid_argument("identify.segment: must be positive");
  if (!(gapFactor > 1)) throw std::invalid_argument("identify.gap_factor: must exceed 1");
  if (!(priorSpread > 0)) throw std::invalid_argument("identify.prior_spread: must be positive");
  if (!(priorFloor > 0)) throw std::invalid_argument("identify.prior_floor: must be positive");
  if (!(lossScale > 0)) throw std::invalid_argument("identify.loss_scale: must be positive");
  if (!(correlationBound > 0 && correlationBound < 1))
    throw std::invalid_argument("identify.correlation_bound: must be in (0, 1)");
  if (maxIterations <= 0) throw std::invalid_argument("identify.max_iterations: must be positive");
  if (threads <= 0) throw std::invalid_argument("identify.threads: must be positive");
  integrator.validate();
}

namespace {

// A segment's initial state, the parameter block of multiple shooting: the ten integrated
// motion states, then the horizontal position when the trials measure it.
constexpr int kStateOf[12] = {ix::u,  ix::v,   ix::w,     ix::p,   ix::q,  ix::r,
                              ix::z0, ix::phi, ix::theta, ix::psi, ix::x0, ix::y0};
constexpr int kIntegrated = 10;

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }
bool isAngle(int state) { return state == ix::phi || state == ix::theta || state == ix::psi; }

// (simulated − measured) / sd of channel c at sample i, angles modulo 2π; NaN where not recorded.
double channelResidual(const Trial& trial, int c, std::size_t i, const eom::StateVector& x, double sd) {
  const auto& info = trialChannels()[std::size_t(c)];
  const double d = x[info.state] - trial.value[std::size_t(c)][i];
  return (info.angle ? wrap(d) : d) / sd;
}

struct Segment {
  const Trial* trial = nullptr;
  std::size_t first = 0, last = 0;  // samples first..last; `last` is the next segment's first when chained
  bool chained = false;
  std::vector<double> times() const {
    return std::vector<double>(trial->t.begin() + long(first), trial->t.begin() + long(last) + 1);
  }
};

struct Shooting {
  const co::CoefficientSet* start = nullptr;
  std::vector<std::string> free;
  int nc = 0, block = kIntegrated;  // block = 12 when positions are estimated
  eom::IntegratorOptions integrator;
  std::array<double, 12> continuityScale{};
  /// The factor on every stated noise level (and the continuity scales): 1, or √(χ²/dof) once the
  /// residuals showed the stated levels too small (IdentificationOptions::rescaleNoise).
  double noiseScale = 1;
};

co::CoefficientSet withValues(const Shooting& P, const double* c) {
  co::CoefficientSet set = *P.start;
  for (int j = 0; j < P.nc; ++j) set.coefficients[P.free[std::size_t(j)]].value = c[j];
  return set;
}

eom::StateVector blockState(const Shooting& P, const Segment& seg, const double* s) {
  eom::StateVector x = trialState(*seg.trial, seg.first, eom::StateVector::Zero());
  for (int m = 0; m < 12; ++m) x[kStateOf[m]] = m < P.block ? s[m] : 0.0;
  return x;
}

// One segment's integration, shared by its sample and continuity residual blocks: integrated once
// per parameter point (and again with sensitivities when a Jacobian is asked for).
class SegmentModel {
 public:
  SegmentModel(const Shooting& P, const Segment& seg) : P_(P), seg_(seg), times_(seg.times()) {}
  const Segment& segment() const { return seg_; }
  /// Integrates at (s, c) unless that was done already (with sensitivities when asked).
  void prepare(const double* s, const double* c, bool jacobian) {
    std::lock_guard<std::mutex> lock(mutex_);
    prepareLocked(s, c, jacobian);
  }
  /// State at the segment's sample k and its Jacobian [block | coefficients] (when J is given).
  bool sample(const double* s, const double* c, std::size_t k, eom::StateVector& x, Eigen::MatrixXd* J) {
    std::lock_guard<std::mutex> lock(mutex_);
    prepareLocked(s, c, J != nullptr);
    const int n = P_.block + P_.nc;
    if (!ok_ || k >= sim_.samples.size()) return false;
    x = sim_.samples[k].x;
    if (J) {
      const auto& S = sim_.sensitivities->samples[k];  // [coefficients | 10 initial states]
      J->setZero(ix::count, n);
      for (int m = 0; m < kIntegrated; ++m) J->col(m) = S.col(P_.nc + m);
      if (P_.block == 12) (*J)(ix::x0, 10) = 1.0, (*J)(ix::y0, 11) = 1.0;
      for (int j = 0; j < P_.nc; ++j) J->col(P_.block + j) = S.col(j);
    }
    return true;
  }

 private:
  void prepareLocked(const double* s, const double* c, bool jacobian) {
    const int n = P_.block + P_.nc;
    const bool same = key_.size() == std::size_t(n) && std::equal(s, s + P_.block, key_.begin()) &&
                      std::equal(c, c + P_.nc, key_.begin() + P_.block);
    if (same && (withJacobian_ || !jacobian)) return;
    key_.assign(s, s + P_.block);
    key_.insert(key_.end(), c, c + P_.nc);
    withJacobian_ = jacobian;
    ok_ = integrate(s, c, jacobian);
  }
  bool integrate(const double* s, const double* c, bool sensitivities) {
    try {
      const eom::VehicleModel model(withValues(P_, c));
      TrialControls controls(*seg_.trial);
      eom::SensitivityOptions so;
      so.coefficients = P_.free;
      so.initialStates.assign(kStateOf, kStateOf + kIntegrated);
      // The sensitivities in the error test: without it they are 1-2 % off after 20 s of a zig-zag
      // (the record's kinks every sample), and the covariance is built from them.
      so.errorControl = true;
      sim_ =
          eom::simulate(model, controls, blockState(P_, seg_, s), times_, P_.integrator, sensitivities ? &so : nullptr);
      return sim_.status.ok() && sim_.samples.size() == times_.size();
    } catch (const std::exception&) {
      return false;  // e.g. a mass matrix no longer positive definite: an infeasible step
    }
  }
  const Shooting& P_;
  Segment seg_;
  std::vector<double> times_;
  std::mutex mutex_;
  std::vector<double> key_;
  bool withJacobian_ = false, ok_ = false;
  eom::SimulationResult sim_;
};

// Before Ceres evaluates the residuals at a new point, every segment is integrated there, the
// segments shared out between the threads (the residual blocks then only read the results).
class SegmentIntegrations : public ceres::EvaluationCallback {
 public:
  SegmentIntegrations(std::vector<SegmentModel*> models, std::vector<double*> states, double* c, int threads)
      : models_(std::move(models)), states_(std::move(states)), c_(c), threads_(threads) {}
  void PrepareForEvaluation(bool jacobians, bool /*newPoint*/) override {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t k; (k = next++) < models_.size();) models_[k]->prepare(states_[k], c_, jacobians);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }

 private:
  std::vector<SegmentModel*> models_;
  std::vector<double*> states_;
  double* c_;
  int threads_;
};

class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(const MessageHandler& messages, int total) : messages_(messages), total_(total) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    notify(messages_, MessageLevel::Progress,
           fmt::format("identify: iteration {}, cost {:.6g}{}", it.iteration, it.cost,
                       it.iteration == 0 || it.step_is_successful ? "" : " (step rejected)"),
           it.iteration, total_);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const MessageHandler& messages_;
  int total_;
};

// The measured channels of one sample, weighted by their noise.
class SampleCost : public ceres::CostFunction {
 public:
  SampleCost(const Shooting& P, SegmentModel& seg, std::size_t k) : P_(P), seg_(seg), k_(k) {
    const Trial& tr = *seg.segment().trial;
    for (int c = 0; c < kChannelCount; ++c)
      if (tr.measured[std::size_t(c)]) channels_.push_back(c);
    set_num_residuals(int(channels_.size()));
    mutable_parameter_block_sizes()->push_back(P.block);
    mutable_parameter_block_sizes()->push_back(P.nc);
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    eom::StateVector x;
    Eigen::MatrixXd J;
    if (!seg_.sample(p[0], p[1], k_, x, jac ? &J : nullptr)) return false;
    const Trial& tr = *seg_.segment().trial;
    const std::size_t i = seg_.segment().first + k_;
    for (std::size_t q = 0; q < channels_.size(); ++q) {
      const int c = channels_[q];
      const auto& info = trialChannels()[std::size_t(c)];
      const double sd = tr.sigma[std::size_t(c)] * P_.noiseScale, e = channelResidual(tr, c, i, x, sd);
      const bool have = std::isfinite(e);
      r[q] = have ? e : 0.0;
      if (!jac) continue;
      for (int b = 0; b < 2; ++b) {
        if (!jac[b]) continue;
        const int width = b == 0 ? P_.block : P_.nc, offset = b == 0 ? 0 : P_.block;
        for (int m = 0; m < width; ++m)
          jac[b][q * std::size_t(width) + m] = have ? J(info.state, offset + m) / sd : 0.0;
      }
    }
    return true;
  }

 private:
  const Shooting& P_;
  SegmentModel& seg_;
  std::size_t k_;
  std::vector<int> channels_;
};

// A segment's end must meet the next segment's start.
class ContinuityCost : public ceres::CostFunction {
 public:
  ContinuityCost(const Shooting& P, SegmentModel& seg) : P_(P), seg_(seg) {
    set_num_residuals(P.block);
    for (int b : {P.block, P.nc, P.block}) mutable_parameter_block_sizes()->push_back(b);
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    eom::StateVector x;
    Eigen::MatrixXd J;
    const std::size_t end = seg_.segment().last - seg_.segment().first;
    if (!seg_.sample(p[0], p[1], end, x, jac ? &J : nullptr)) return false;
    const int n = P_.block;
    for (int m = 0; m < n; ++m) {
      const int st = kStateOf[m];
      const double d = x[st] - p[2][m];
      const double scale = P_.continuityScale[std::size_t(m)] * P_.noiseScale;
      r[m] = (isAngle(st) ? wrap(d) : d) / scale;
      if (!jac) continue;
      if (jac[0])
        for (int k = 0; k < n; ++k) jac[0][m * n + k] = J(st, k) / scale;
      if (jac[1])
        for (int j = 0; j < P_.nc; ++j) jac[1][m * P_.nc + j] = J(st, n + j) / scale;
      if (jac[2])
        for (int k = 0; k < n; ++k) jac[2][m * n + k] = k == m ? -1.0 / scale : 0.0;
    }
    return true;
  }

 private:
  const Shooting& P_;
  SegmentModel& seg_;
};

class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(std::vector<double> mean, std::vector<double> sd) : mean_(std::move(mean)), sd_(std::move(sd)) {
    set_num_residuals(int(mean_.size()));
    mutable_parameter_block_sizes()->push_back(int(mean_.size()));
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    const std::size_t n = mean_.size();
    for (std::size_t j = 0; j < n; ++j) {
      r[j] = (p[0][j] - mean_[j]) / sd_[j];
      if (jac && jac[0])
        for (std::size_t k = 0; k < n; ++k) jac[0][j * n + k] = j == k ? 1.0 / sd_[j] : 0.0;
    }
    return true;
  }

 private:
  std::vector<double> mean_, sd_;
};

// The prior standard deviation of a starting value: the set's own uncertainty (fit standard error
// and discretisation uncertainty combined), at least a fraction of the value (options.priorSpread);
// options.priorFloor for a term the set does not give (or gives as zero).
double priorSd(const co::CoefficientSet& set, const std::string& key, const IdentificationOptions& o) {
  const auto it = set.coefficients.find(key);
  const double value = it == set.coefficients.end() ? 0.0 : it->second.value;
  double var = 0;
  if (it != set.coefficients.end()) {
    if (it->second.stderr_) var += *it->second.stderr_ * *it->second.stderr_;
    if (it->second.uNum) var += *it->second.uNum * *it->second.uNum;
  }
  const double spread = value != 0 ? o.priorSpread * std::abs(value) : o.priorFloor;
  return std::max(std::sqrt(var), spread);
}

// Information on the coefficients (the first nc columns of J) once the other parameters are
// eliminated: H_cc − H_cs H_ss⁻¹ H_sc with H = JᵀJ.
Eigen::MatrixXd coefficientInformation(const Eigen::SparseMatrix<double, Eigen::RowMajor>& J, int nc) {
  const Eigen::SparseMatrix<double> H = Eigen::SparseMatrix<double>(J.transpose()) * J;
  const int ns = int(J.cols()) - nc;
  const Eigen::MatrixXd Hcc = Eigen::MatrixXd(H.topLeftCorner(nc, nc));
  if (ns == 0) return Hcc;
  Eigen::SparseMatrix<double> Hss = H.bottomRightCorner(ns, ns);
  const Eigen::MatrixXd Hsc = Eigen::MatrixXd(H.bottomLeftCorner(ns, nc));
  // A state the data leave free (no channel and no dynamics sees it) has a zero pivot: a
  // ridge far below any informed state's lets it carry no information instead of failing.
  double maxDiag = 0;
  for (int k = 0; k < ns; ++k) maxDiag = std::max(maxDiag, Hss.coeff(k, k));
  for (int k = 0; k < ns; ++k) Hss.coeffRef(k, k) += 1e-12 * maxDiag;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Hss);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("identify: the segment states' information is singular");
  const Eigen::MatrixXd X = ldlt.solve(Hsc);
  Eigen::MatrixXd I = Hcc - Hsc.transpose() * X;
  return 0.5 * (I + I.transpose());
}

Eigen::MatrixXd coefficientInformation(const ceres::CRSMatrix& crs, int nc) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> J(crs.num_rows, crs.num_cols);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[std::size_t(i)]; k < crs.rows[std::size_t(i) + 1]; ++k)
      triplets.emplace_back(i, crs.cols[std::size_t(k)], crs.values[std::size_t(k)]);
  J.setFromTriplets(triplets.begin(), triplets.end());
  return coefficientInformation(J, nc);
}

struct PseudoInverse {
  Eigen::MatrixXd covariance;  // pinv of the information
  Eigen::VectorXd standardError;
  double condition = 0;
};

// Pseudo-inverse of an information matrix through its unit-diagonal scaling; a coefficient on a
// null direction has an infinite standard error.
PseudoInverse pseudoInverse(const Eigen::MatrixXd& I) {
  const int n = int(I.rows());
  PseudoInverse out;
  Eigen::VectorXd d(n);
  for (int j = 0; j < n; ++j) d[j] = I(j, j) > 0 ? 1.0 / std::sqrt(I(j, j)) : 0.0;
  const Eigen::MatrixXd N = d.asDiagonal() * I * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(N);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double lmax = lambda.maxCoeff(), lmin = lambda.minCoeff();
  out.condition = lmin > 0 ? lmax / lmin : std::numeric_limits<double>::infinity();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  std::vector<bool> onNull(std::size_t(n), false);
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    if (lambda[k] > 1e-12 * lmax) {
      P += v * v.transpose() / lambda[k];
    } else {
      for (int j = 0; j < n; ++j)
        if (std::abs(v[j]) > 0.1) onNull[std::size_t(j)] = true;
      P += v * v.transpose() / (1e-12 * lmax);  // keeps a null pair's correlation at ±1
    }
  }
  out.covariance = d.asDiagonal() * P * d.asDiagonal();
  out.standardError = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int j = 0; j < n; ++j)
    if (onNull[std::size_t(j)] || d[j] == 0) out.standardError[j] = std::numeric_limits<double>::infinity();
  return out;
}

Eigen::MatrixXd correlationOf(const Eigen::MatrixXd& C) {
  const Eigen::VectorXd s = C.diagonal().cwiseMax(1e-300).cwiseSqrt();
  return s.cwiseInverse().asDiagonal() * C * s.cwiseInverse().asDiagonal();
}

// Cuts each gap-free piece of a trial into segments of about options.segmentDuration (appended to
// `segments`), with the sample index of each piece's start and the index of its first segment.
void cutSegments(const Trial& tr, const IdentificationOptions& options, std::vector<Segment>& segments,
                 std::vector<std::size_t>& pieceStarts, std::vector<int>& pieceFirstSegment) {
  if (tr.rudder.size() != tr.size() || tr.commandSpeed.size() != tr.size())
    throw std::invalid_argument("identify: trial " + tr.file + " has controls of the wrong length");
  auto starts = trialPieces(tr, options.gapFactor);
  starts.push_back(tr.size());
  for (std::size_t p = 0; p + 1 < starts.size(); ++p) {
    const std::size_t a = starts[p], e = starts[p + 1] - 1;  // samples a..e
    if (e < a + 1) continue;                                 // a lone sample between gaps: nothing to integrate
    pieceStarts.push_back(a);
    pieceFirstSegment.push_back(int(segments.size()));
    const double span = tr.t[e] - tr.t[a];
    const int n = std::max(1, int(std::lround(span / options.segmentDuration)));
    std::size_t from = a;
    for (int k = 1; k <= n && from < e; ++k) {
      std::size_t to = e;
      if (k < n) {
        const double target = tr.t[a] + span * k / n;
        to = std::size_t(std::lower_bound(tr.t.begin() + long(from), tr.t.begin() + long(e), target) - tr.t.begin());
        to = std::clamp(to, from + 1, e);
      }
      segments.push_back({&tr, from, to, to < e});
      from = to;
    }
    segments.back().chained = false;
  }
}

// The multiple-shooting information a planned trial would give on the coefficients, at the set's
// values and the run's own states at the segment starts: the same segments, weights and
// continuity as the identification (no robust loss), the segment states eliminated.
Eigen::MatrixXd plannedInformation(const Shooting& P, const Trial& trial, const eom::SimulationResult& run,
                                   const IdentificationOptions& options, const double* c) {
  std::vector<Segment> segments;
  std::vector<std::size_t> starts;
  std::vector<int> first;
  cutSegments(trial, options, segments, starts, first);
  const int nseg = int(segments.size()), ncol = P.nc + nseg * P.block;
  std::vector<Eigen::Triplet<double>> triplets;
  int row = 0;
  for (int k = 0; k < nseg; ++k) {
    const Segment& seg = segments[std::size_t(k)];
    SegmentModel model(P, seg);
    std::vector<double> s(std::size_t(P.block));
    for (int m = 0; m < P.block; ++m) s[std::size_t(m)] = run.samples[seg.first].x[kStateOf[m]];
    const int col = P.nc + k * P.block;
    eom::StateVector x;
    Eigen::MatrixXd J;
    auto put = [&](int r, int st, double scale) {
      for (int m = 0; m < P.block; ++m) triplets.emplace_back(r, col + m, J(st, m) / scale);
      for (int j = 0; j < P.nc; ++j) triplets.emplace_back(r, j, J(st, P.block + j) / scale);
    };
    const std::size_t samples = seg.last - seg.first + (seg.chained ? 0 : 1);
    for (std::size_t i = 0; i < samples; ++i) {
      if (!model.sample(s.data(), c, i, x, &J)) return Eigen::MatrixXd::Zero(P.nc, P.nc);
      for (int ch = 0; ch < kChannelCount; ++ch)
        if (trial.measured[std::size_t(ch)])
          put(row++, trialChannels()[std::size_t(ch)].state, trial.sigma[std::size_t(ch)] * P.noiseScale);
    }
    if (!seg.chained) continue;
    if (!model.sample(s.data(), c, seg.last - seg.first, x, &J)) return Eigen::MatrixXd::Zero(P.nc, P.nc);
    for (int m = 0; m < P.block; ++m) {
      const double scale = P.continuityScale[std::size_t(m)] * P.noiseScale;
      put(row, kStateOf[m], scale);
      triplets.emplace_back(row++, col + P.block + m, -1.0 / scale);
    }
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> Jall(row, ncol);
  Jall.setFromTriplets(triplets.begin(), triplets.end());
  return coefficientInformation(Jall, P.nc);
}

// Candidate maneuvers to separate what the trials cannot, flown with the estimate at the trials'
// speed and measured like the first trial.
struct Candidate {
  std::string name;
  Trial trial;
  eom::SimulationResult run;
};

std::vector<Candidate> candidateManeuvers(const co::CoefficientSet& set, const Trial& like) {
  std::vector<Candidate> out;
  const eom::VehicleModel model(set);
  ManeuverOptions mo;
  mo.speed = like.commandSpeed.front();
  mo.sampleInterval = medianStep(like);
  mo.duration = 100;
  mo.approachTime = 5;
  auto add = [&](const std::string& name, const eom::SimulationResult& sim) {
    if (!sim.status.ok() || sim.samples.size() < 4) return;
    // Replayed as a record, so that the run is what the identification's model makes of it.
    Trial trial = trialFromSimulation(sim, like.sigma, nullptr, name);
    TrialControls controls(trial);
    auto replay = eom::simulate(model, controls, sim.samples.front().x, trial.t);
    if (replay.status.ok())
      out.push_back({name, trialFromSimulation(replay, like.sigma, nullptr, name), std::move(replay)});
  };
  const double rMax = model.maxRudder(), deg = kRadPerDeg;
  try {
    if (rMax > 0) {
      add("20/20 zig-zag",
          zigzag(model, ZigzagPlane::Horizontal, std::min(20 * deg, rMax), 20 * deg, 4, mo).simulation);
      add("10/10 zig-zag",
          zigzag(model, ZigzagPlane::Horizontal, std::min(10 * deg, rMax), 10 * deg, 4, mo).simulation);
      add("turning circle at 10 deg rudder", turningCircle(model, std::min(10 * deg, rMax), mo).simulation);
      add("turning circle at 30 deg rudder", turningCircle(model, std::min(30 * deg, rMax), mo).simulation);
      add("pull-out from 20 deg rudder", pullOut(model, std::min(20 * deg, rMax), 100, 100, mo).simulation[0]);
    }
    if (model.maxSternPlanes() > 0) {
      ManeuverOptions vo = mo;
      vo.depthKeeping.enabled = false;
      add("vertical 10/10 zig-zag (stern planes, pitch)",
          zigzag(model, ZigzagPlane::Vertical, std::min(10 * deg, model.maxSternPlanes()), 10 * deg, 4, vo).simulation);
    }
  } catch (const std::exception&) {
    // A candidate the estimate cannot fly (loss of control, integration failure) is not offered.
  }
  return out;
}

std::array<double, kChannelCount> rmsOf(const Trial& trial, const std::vector<eom::SimulationResult>& runs,
                                        const std::vector<std::size_t>& starts) {
  std::array<double, kChannelCount> sum{}, count{};
  for (std::size_t p = 0; p < runs.size(); ++p)
    for (std::size_t k = 0; k < runs[p].samples.size(); ++k) {
      const std::size_t i = starts[p] + k;
      for (int c = 0; c < kChannelCount; ++c) {
        if (!trial.measured[std::size_t(c)]) continue;
        const double d = channelResidual(trial, c, i, runs[p].samples[k].x, trial.sigma[std::size_t(c)]);
        if (std::isfinite(d)) sum[std::size_t(c)] += d * d, count[std::size_t(c)] += 1;
      }
    }
  std::array<double, kChannelCount> rms{};
  for (int c = 0; c < kChannelCount; ++c)
    rms[std::size_t(c)] = count[std::size_t(c)] > 0 ? std::sqrt(sum[std::size_t(c)] / count[std::size_t(c)])
                                                    : std::numeric_limits<double>::quiet_NaN();
  return rms;
}

}  // namespace

IdentificationResult identify(const co::CoefficientSet& start, const std::vector<Trial>& trials,
                              const IdentificationOptions& options) {
  options.validate();
  if (trials.empty()) throw std::invalid_argument("identify: no trial");
  const auto clock0 = std::chrono::steady_clock::now();
  Shooting P;
  P.start = &start;
  P.free = options.free;
  P.nc = int(options.free.size());
  P.integrator = options.integrator;
  const bool positions = std::any_of(trials.begin(), trials.end(), [](const Trial& t) {
    return t.measured[0] || t.measured[1];  // x0_m, y0_m
  });
  P.block = positions ? 12 : kIntegrated;

  // Continuity weights: a hundredth of the finest noise on each state (the channel's own, or the
  // noise-like scale of its kind), so the segments join to well inside the measurement noise.
  const double U = std::max(0.1, trials.front().commandSpeed.front()), L = start.reference.length;
  for (int m = 0; m < 12; ++m) {
    const int st = kStateOf[m];
    double scale = st <= ix::w ? 1e-3 * U : st <= ix::r ? 1e-3 * U / L : isAngle(st) ? 1e-3 : 1e-3 * L;
    for (const auto& tr : trials)
      for (int c = 0; c < kChannelCount; ++c)
        if (tr.measured[std::size_t(c)] && trialChannels()[std::size_t(c)].state == st)
          scale = std::min(scale, tr.sigma[std::size_t(c)]);
    P.continuityScale[std::size_t(m)] = 1e-2 * scale;
  }

  // Segments: each gap-free piece cut into pieces of about segmentDuration.
  std::vector<Segment> segments;
  std::vector<std::vector<std::size_t>> pieceStarts(trials.size());
  std::vector<std::vector<int>> pieceFirstSegment(trials.size());
  for (std::size_t ti = 0; ti < trials.size(); ++ti)
    cutSegments(trials[ti], options, segments, pieceStarts[ti], pieceFirstSegment[ti]);
  if (segments.empty()) throw std::invalid_argument("identify: the trials have no two consecutive samples");

  // Starting values: the free coefficients from the set; each segment's state from the measured
  // channels at its first sample, the unmeasured ones from the starting set's integration of the
  // segment before (a straight run at the command speed for a piece's first).
  std::vector<double> c0(std::size_t(P.nc));
  for (int j = 0; j < P.nc; ++j) c0[std::size_t(j)] = start.get(P.free[std::size_t(j)]);
  std::vector<double> c = c0;
  std::vector<std::vector<double>> s(segments.size(), std::vector<double>(std::size_t(P.block)));
  {
    const eom::VehicleModel model(start);
    eom::StateVector carry;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const Segment& seg = segments[k];
      const bool pieceStart = k == 0 || !segments[k - 1].chained;
      if (pieceStart) carry = eom::straightAhead(seg.trial->commandSpeed[seg.first]);
      const eom::StateVector x = trialState(*seg.trial, seg.first, carry);
      for (int m = 0; m < P.block; ++m) s[k][std::size_t(m)] = x[kStateOf[m]];
      TrialControls controls(*seg.trial);
      const auto sim = eom::simulate(model, controls, x, seg.times(), P.integrator);
      carry = sim.status.ok() ? sim.samples.back().x : x;
    }
  }

  // The problem.
  std::vector<std::unique_ptr<SegmentModel>> models;
  for (const auto& seg : segments) models.push_back(std::make_unique<SegmentModel>(P, seg));
  std::vector<SegmentModel*> modelPointers;
  std::vector<double*> statePointers;
  for (std::size_t k = 0; k < segments.size(); ++k)
    modelPointers.push_back(models[k].get()), statePointers.push_back(s[k].data());
  SegmentIntegrations integrations(modelPointers, statePointers, c.data(), options.threads);
  ceres::Problem::Options po;
  po.evaluation_callback = &integrations;
  ceres::Problem problem(po);
  std::vector<ceres::ResidualBlockId> dataBlocks;
  int residuals = 0;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const Segment& seg = segments[k];
    const std::size_t samples = seg.last - seg.first + (seg.chained ? 0 : 1);
    int channels = 0;
    for (bool m : seg.trial->measured) channels += m;
    for (std::size_t i = 0; i < samples; ++i) {
      ceres::LossFunction* loss = nullptr;
      const double a = options.lossScale * std::sqrt(double(channels));
      if (options.loss == IdentificationOptions::Loss::Huber) loss = new ceres::HuberLoss(a);
      if (options.loss == IdentificationOptions::Loss::Cauchy) loss = new ceres::CauchyLoss(a);
      dataBlocks.push_back(problem.AddResidualBlock(new SampleCost(P, *models[k], i), loss, s[k].data(), c.data()));
      residuals += channels;
    }
    if (seg.chained) {
      dataBlocks.push_back(
          problem.AddResidualBlock(new ContinuityCost(P, *models[k]), nullptr, s[k].data(), c.data(), s[k + 1].data()));
      residuals += P.block;
    }
  }
  std::vector<double> sdPrior(std::size_t(P.nc));
  for (int j = 0; j < P.nc; ++j) sdPrior[std::size_t(j)] = priorSd(start, P.free[std::size_t(j)], options);
  if (options.priors) {
    problem.AddResidualBlock(new PriorCost(c0, sdPrior), nullptr, c.data());
    residuals += P.nc;
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.maxIterations;
  so.num_threads = options.threads;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-20;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  ProgressCallback progress(options.messages, options.maxIterations);
  so.callbacks.push_back(&progress);
  notify(options.messages, MessageLevel::Info,
         fmt::format("identify: {} coefficients, {} segments of about {:g} s, {} residuals\n", P.nc, segments.size(),
                     options.segmentDuration, residuals));
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  const int dof = std::max(1, residuals - (P.nc + int(segments.size()) * P.block));
  int iterations = int(summary.iterations.size()) - 1;
  const double chi2Stated = 2 * summary.final_cost / dof;
  if (options.rescaleNoise && chi2Stated > 2 && summary.IsSolutionUsable()) {
    // The residuals are well beyond the stated noise (a model structure the trials' boat does not
    // have, or noise levels stated too small): scale the levels to the residuals and solve again
    // from here, so that the priors keep their weight against the data.
    P.noiseScale = std::sqrt(chi2Stated);
    notify(
        options.messages, MessageLevel::Info,
        fmt::format("\nidentify: chi2/dof {:.3g} at the stated noise; noise levels scaled by {:.3g}, solving again\n",
                    chi2Stated, P.noiseScale));
    ceres::Solver::Summary again;
    ceres::Solve(so, &problem, &again);
    again.initial_cost = summary.initial_cost;
    iterations += int(again.iterations.size()) - 1;
    summary = again;
  }

  IdentificationResult result;
  auto& sm = result.summary;
  sm.iterations = iterations;
  sm.noiseScale = P.noiseScale;
  sm.initialCost = summary.initial_cost;
  sm.finalCost = summary.final_cost;
  sm.converged = summary.termination_type == ceres::CONVERGENCE;
  sm.ceresReport = summary.BriefReport();
  sm.segments = int(segments.size());
  sm.residuals = residuals;
  sm.parameters = P.nc + int(segments.size()) * P.block;
  // At the stated noise levels (the priors' share, small beside tens of thousands of residuals, is
  // scaled along).
  sm.chiSquarePerDof = 2 * summary.final_cost * P.noiseScale * P.noiseScale / dof;
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("identify: Ceres found no usable solution: " + sm.ceresReport);

  // The information on the coefficients from the trials (segment states eliminated), then with
  // the priors.
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks.push_back(c.data());
  for (auto& b : s) eo.parameter_blocks.push_back(b.data());
  eo.residual_blocks = dataBlocks;
  eo.num_threads = options.threads;
  ceres::CRSMatrix crs;
  double cost = 0;
  problem.Evaluate(eo, &cost, nullptr, nullptr, &crs);
  const Eigen::MatrixXd Idata = coefficientInformation(crs, P.nc);
  Eigen::MatrixXd Ipost = Idata;
  if (options.priors)
    for (int j = 0; j < P.nc; ++j) Ipost(j, j) += 1.0 / (sdPrior[std::size_t(j)] * sdPrior[std::size_t(j)]);
  const PseudoInverse post = pseudoInverse(Ipost), data = pseudoInverse(Idata);
  result.covariance = post.covariance;
  result.correlation = correlationOf(post.covariance);
  result.dataCorrelation = correlationOf(data.covariance);
  result.informationCondition = data.condition;

  // The updated set, with provenance.
  std::string files;
  for (const auto& tr : trials) files += (files.empty() ? "" : ", ") + tr.file;
  result.set = start;
  for (int j = 0; j < P.nc; ++j) {
    const std::string& key = P.free[std::size_t(j)];
    IdentifiedCoefficient ic;
    ic.key = key;
    ic.initial = c0[std::size_t(j)];
    ic.estimate = c[std::size_t(j)];
    ic.priorSd = options.priors ? sdPrior[std::size_t(j)] : 0.0;
    ic.standardError = post.standardError[j];
    ic.dataStandardError = data.standardError[j];
    ic.changed = std::abs(ic.estimate - ic.initial) > 2 * ic.standardError;
    result.coefficients.push_back(ic);
    co::Coefficient& out = result.set.coefficients[key];
    out.value = ic.estimate;
    out.stderr_ = ic.standardError;
    out.uNum.reset();
    out.uNumMethod.clear();
    out.source = fmt::format(
        "identified from free-running trials ({}) by multiple shooting, manta identify; was {:.6g}", files, ic.initial);
    out.covariance.clear();
    for (int k = 0; k < P.nc; ++k) out.covariance[P.free[std::size_t(k)]] = result.covariance(j, k);
  }
  // The starting fits' covariances with an identified coefficient no longer hold.
  for (auto& [key, coef] : result.set.coefficients)
    if (std::find(P.free.begin(), P.free.end(), key) == P.free.end())
      for (const auto& f : P.free) coef.covariance.erase(f);
  result.set.notes.push_back(fmt::format(
      "manta identify: {} of {} coefficients changed by more than 2 standard errors, from {} ({} segments, chi2/dof "
      "{:.3g}, {})",
      std::count_if(result.coefficients.begin(), result.coefficients.end(), [](const auto& x) { return x.changed; }),
      P.nc, files, sm.segments, sm.chiSquarePerDof, sm.converged ? "converged" : "NOT converged"));

  // Identifiability.
  for (int a = 0; a < P.nc; ++a)
    for (int b = a + 1; b < P.nc; ++b) {
      const double rho = result.dataCorrelation(a, b);
      if (std::abs(rho) > options.correlationBound)
        result.inseparable.push_back({P.free[std::size_t(a)], P.free[std::size_t(b)], rho, "", 0});
    }
  if (options.suggestManeuvers && !result.inseparable.empty()) {
    const auto candidates = candidateManeuvers(result.set, trials.front());
    std::vector<Eigen::MatrixXd> Icand;
    for (const auto& cand : candidates) Icand.push_back(plannedInformation(P, cand.trial, cand.run, options, c.data()));
    for (auto& pair : result.inseparable) {
      const int a = int(std::find(P.free.begin(), P.free.end(), pair.a) - P.free.begin());
      const int b = int(std::find(P.free.begin(), P.free.end(), pair.b) - P.free.begin());
      double best = std::abs(pair.correlation);
      for (std::size_t q = 0; q < candidates.size(); ++q) {
        const double rho = correlationOf(pseudoInverse(Idata + Icand[q]).covariance)(a, b);
        if (std::abs(rho) < best) best = std::abs(rho), pair.maneuver = candidates[q].name, pair.correlationWith = rho;
      }
    }
  }
  for (const auto& pair : result.inseparable) {
    std::string s1 = fmt::format(
        "{} and {}: correlation {:+.4f} in the trials' own information (bound {:.2f}): the trials identify only a "
        "combination of the two, not each.",
        pair.a, pair.b, pair.correlation, options.correlationBound);
    if (!pair.maneuver.empty() && std::abs(pair.correlationWith) <= options.correlationBound)
      s1 += fmt::format(
          " Adding a {} (simulated with the estimate, measured like the first trial) would bring it to {:+.3f}.",
          pair.maneuver, pair.correlationWith);
    else if (!pair.maneuver.empty())
      s1 += fmt::format(
          " None of the candidate maneuvers (simulated with the estimate) separates them: the best, a {}, leaves it at "
          "{:+.4f}; fix one of them (leave it out of --free) or give it a tighter prior.",
          pair.maneuver, pair.correlationWith);
    result.statements.push_back(s1);
  }
  for (const auto& ic : result.coefficients)
    if (options.priors && !(ic.dataStandardError < ic.priorSd))
      result.statements.push_back(fmt::format(
          "{}: the trials alone give a standard error of {:.3g}, no better than its prior's {:.3g}: it stays near its "
          "starting value.",
          ic.key, ic.dataStandardError, ic.priorSd));
  if (result.informationCondition > 1e8)
    result.statements.push_back(
        fmt::format("The trials' information matrix is ill-conditioned (condition {:.3g} at unit "
                    "diagonal).",
                    result.informationCondition));
  if (P.noiseScale > 1)
    result.statements.push_back(fmt::format(
        "The residuals are {:.2f} times the stated noise (chi2/dof {:.3g}): the model structure (terms, cross-flow, "
        "mass properties) differs from the trials' boat, or the noise levels were stated too small. The levels were "
        "scaled by {:.2f} and the problem solved again, so the standard errors take the scaled levels; with a "
        "structure that differs, the estimates are effective values that compensate for it.",
        std::sqrt(sm.chiSquarePerDof), sm.chiSquarePerDof, P.noiseScale));
  else if (sm.chiSquarePerDof > 2 || sm.chiSquarePerDof < 0.5)
    result.statements.push_back(fmt::format(
        "The weighted residuals are {:.2f} times the stated noise (chi2/dof {:.3g}): the noise levels or the model "
        "structure are off, and the standard errors, which take the stated levels, are then too optimistic or too "
        "pessimistic (--rescale-noise scales the levels to the residuals).",
        std::sqrt(sm.chiSquarePerDof), sm.chiSquarePerDof));

  // The trials re-simulated with the starting and the identified set.
  const eom::VehicleModel before(start), after(result.set);
  for (std::size_t ti = 0; ti < trials.size(); ++ti) {
    TrialReplay replay;
    replay.file = trials[ti].file;
    replay.pieceStarts = pieceStarts[ti];
    for (std::size_t p = 0; p < pieceStarts[ti].size(); ++p) {
      const int k = pieceFirstSegment[ti][p];
      int kl = k;
      while (segments[std::size_t(kl)].chained) ++kl;
      const Segment& first = segments[std::size_t(k)];
      const eom::StateVector x0 = blockState(P, first, s[std::size_t(k)].data());
      const std::vector<double> times(trials[ti].t.begin() + long(first.first),
                                      trials[ti].t.begin() + long(segments[std::size_t(kl)].last) + 1);
      TrialControls controls(trials[ti]);
      replay.before.push_back(eom::simulate(before, controls, x0, times, P.integrator));
      replay.after.push_back(eom::simulate(after, controls, x0, times, P.integrator));
    }
    replay.rmsBefore = rmsOf(trials[ti], replay.before, replay.pieceStarts);
    replay.rmsAfter = rmsOf(trials[ti], replay.after, replay.pieceStarts);
    result.trials.push_back(std::move(replay));
  }
  sm.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  return result;
}

}  // namespace manta::maneuvers
