#include "manta/maneuvers/uncertainty.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "manta/common/units.hpp"
#include "manta/maneuvers/stability.hpp"

namespace manta::maneuvers {

namespace co = manta::coefficients;
namespace ix = eom::idx;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double pos = p * double(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - double(lo)) * (sorted[hi] - sorted[lo]);
}
}  // namespace

SampleStatistics sampleStatistics(const std::string& name, const std::string& unit, double nominal,
                                  const std::vector<double>& values) {
  SampleStatistics s;
  s.name = name, s.unit = unit, s.nominal = nominal, s.firstOrderSigma = kNaN;
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  s.count = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.standardDeviation = s.lower95 = s.upper95 = kNaN;
    return s;
  }
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  const double n = double(v.size());
  s.standardDeviation = v.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  s.meanStandardError = s.standardDeviation / std::sqrt(n);
  s.standardDeviationStandardError = v.size() > 1 ? s.standardDeviation / std::sqrt(2 * (n - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  s.lower95 = quantile(v, 0.025);
  s.upper95 = quantile(v, 0.975);
  return s;
}

MonteCarloRun monteCarlo(const co::CoefficientDistribution& d, int samples, std::uint64_t seed, int threads,
                         int outputs, const std::function<Eigen::VectorXd(int, const Eigen::VectorXd&)>& f,
                         const std::function<void(int, int)>& progress) {
  if (samples < 1) throw std::invalid_argument("samples: must be at least 1");
  if (outputs < 0) throw std::invalid_argument("outputs: must not be negative");
  const auto t0 = std::chrono::steady_clock::now();
  MonteCarloRun run;
  // All draws first, in order: the same seed gives the same samples whatever the thread count.
  co::CoefficientSampler sampler(d, seed);
  run.inputs.resize(samples, d.mean.size());
  for (int i = 0; i < samples; ++i) run.inputs.row(i) = sampler.next().transpose();
  run.outputs = Eigen::MatrixXd::Constant(samples, outputs, kNaN);
  run.threads = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  run.threads = std::min(run.threads, samples);
  std::vector<std::string> failure(static_cast<std::size_t>(samples));
  std::atomic<int> next{0}, done{0};
  std::mutex progressLock;
  const int every = std::max(1, samples / 50);
  auto worker = [&]() {
    for (int i = next++; i < samples; i = next++) {
      try {
        const Eigen::VectorXd out = f(i, run.inputs.row(i).transpose());
        if (out.size() != outputs) throw std::logic_error("wrong number of outputs");
        run.outputs.row(i) = out.transpose();
      } catch (const std::exception& e) {
        failure[std::size_t(i)] = e.what();
      }
      const int k = ++done;
      if (progress && (k % every == 0 || k == samples)) {
        std::lock_guard<std::mutex> lock(progressLock);
        progress(k, samples);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < run.threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (int i = 0; i < samples; ++i)
    if (!failure[std::size_t(i)].empty())
      run.failures.push_back(fmt::format("sample {}: {}", i, failure[std::size_t(i)]));
  run.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

void UncertaintyOptions::validate() const {
  if (samples < 1) throw std::invalid_argument("samples: must be at least 1");
  if (threads < 0) throw std::invalid_argument("threads: must not be negative");
  if (tracks < 0) throw std::invalid_argument("tracks: must not be negative");
  if (!(trackInterval > 0)) throw std::invalid_argument("track interval: must be positive");
  if (!(std::abs(rudder) > 0)) throw std::invalid_argument("rudder: must not be zero");
  if (zigzag && !(zigzagDeflection > 0 && zigzagSwitch > 0))
    throw std::invalid_argument("zig-zag deflection and switch angle: must be positive");
}

namespace {

struct Output {
  const char* name;
  const char* unit;
};
constexpr Output kTurnOutputs[] = {
    {"tactical_diameter", "m"}, {"advance", "m"}, {"transfer", "m"}, {"steady_diameter", "m"}};
constexpr Output kStabilityOutputs[] = {{"Gh", "-"}, {"Gv", "-"}, {"critical_speed", "m/s"}};
constexpr Output kZigzagOutputs[] = {{"overshoot_1", "rad"}, {"overshoot_2", "rad"}};

// The track of the first one and a quarter circles (a band of later circles would only repeat
// the steady diameter), a point every `interval` seconds.
std::vector<std::array<double, 2>> trackOf(const eom::SimulationResult& sim, double interval) {
  std::vector<std::array<double, 2>> t;
  double next = 0;
  const double psi0 = sim.samples.empty() ? 0.0 : sim.samples.front().x[ix::psi];
  for (const auto& s : sim.samples) {
    if (s.t >= next - 1e-9) t.push_back({s.x[ix::x0], s.x[ix::y0]}), next = s.t + interval;
    if (std::abs(s.x[ix::psi] - psi0) > 2.5 * M_PI) break;
  }
  return t;
}

}  // namespace

UncertaintyResult propagateUncertainty(const co::CoefficientSet& set, const co::CoefficientDistribution& d,
                                       const UncertaintyOptions& o, const std::function<void(int, int)>& progress) {
  o.validate();
  UncertaintyResult r;
  r.coefficients = d.keys;
  r.components = d.components;
  r.sigma = d.standardDeviation();
  for (const auto& x : kTurnOutputs) r.outputNames.push_back(x.name), r.outputUnits.push_back(x.unit);
  for (const auto& x : kStabilityOutputs) r.outputNames.push_back(x.name), r.outputUnits.push_back(x.unit);
  if (o.zigzag)
    for (const auto& x : kZigzagOutputs) r.outputNames.push_back(x.name), r.outputUnits.push_back(x.unit);
  const int nOut = static_cast<int>(r.outputNames.size());
  const double U = o.maneuver.speed;

  // One sample: the set with the sample's coefficients, its maneuvers and stability indices.
  r.tracks.assign(std::size_t(std::min(o.tracks, o.samples)), {});
  auto evaluate = [&](const co::CoefficientSet& s, std::vector<std::array<double, 2>>* track) {
    const eom::VehicleModel model(s);
    Eigen::VectorXd out = Eigen::VectorXd::Constant(nOut, kNaN);
    const auto tc = turningCircle(model, o.rudder, o.maneuver);
    if (tc.simulation.status.ok() && !tc.lossOfControl.lost) {
      const auto& m = tc.metrics;
      out[0] = m.tacticalDiameter.value_or(kNaN);
      out[1] = m.advance.value_or(kNaN);
      out[2] = m.transfer.value_or(kNaN);
      out[3] = std::isfinite(m.steadyDiameter) ? m.steadyDiameter : kNaN;
    }
    if (track) *track = trackOf(tc.simulation, o.trackInterval);
    out[4] = horizontalStability(s).Gh;
    const auto v = verticalStability(s, U);
    out[5] = v.Gv;
    out[6] = v.criticalSpeed.value_or(kNaN);
    if (o.zigzag) {
      const auto z =
          maneuvers::zigzag(model, ZigzagPlane::Horizontal, o.zigzagDeflection, o.zigzagSwitch, 3, o.maneuver);
      if (z.simulation.status.ok() && !z.lossOfControl.lost)
        for (std::size_t k = 0; k < 2 && k < z.metrics.overshootAngles.size(); ++k)
          out[7 + Eigen::Index(k)] = z.metrics.overshootAngles[k];
    }
    return out;
  };
  r.nominal = evaluate(set, &r.nominalTrack);
  {
    const eom::VehicleModel model(set);
    // The sensitivities at the nominal values, with respect to every uncertain coefficient.
    const auto t0 = std::chrono::steady_clock::now();
    r.turnSensitivities = turningCircleSensitivities(model, o.rudder, o.maneuver, d.keys);
    if (o.zigzag)
      r.zigzagSensitivities = maneuvers::zigzagSensitivities(model, ZigzagPlane::Horizontal, o.zigzagDeflection,
                                                             o.zigzagSwitch, 3, o.maneuver, d.keys);
    r.sensitivityTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.stability = stabilitySensitivities(set, U, d.keys);
  }
  r.run = monteCarlo(
      d, o.samples, o.seed, o.threads, nOut,
      [&](int i, const Eigen::VectorXd& c) {
        return evaluate(co::withValues(set, d.keys, c),
                        i < static_cast<int>(r.tracks.size()) ? &r.tracks[std::size_t(i)] : nullptr);
      },
      progress);

  // Statistics, the first-order estimate and the ranking.
  for (int k = 0; k < nOut; ++k) {
    std::vector<double> col(r.run.outputs.col(k).data(), r.run.outputs.col(k).data() + r.run.outputs.rows());
    auto st = sampleStatistics(r.outputNames[std::size_t(k)], r.outputUnits[std::size_t(k)], r.nominal[k], col);
    const std::string& name = r.outputNames[std::size_t(k)];
    const MetricSensitivities* src = nullptr;
    for (const auto* m : {&r.turnSensitivities, &r.zigzagSensitivities, &r.stability})
      if (m->row(name) >= 0) src = m;
    std::vector<Contribution> ranking;
    if (src && !d.keys.empty()) {
      const Eigen::RowVectorXd g = src->derivative.row(src->row(name));
      st.firstOrderSigma = std::sqrt(std::max(0.0, double(g * d.covariance * g.transpose())));
      double total = 0;
      for (Eigen::Index j = 0; j < g.size(); ++j) total += std::pow(g[j] * r.sigma[j], 2);
      for (Eigen::Index j = 0; j < g.size(); ++j) {
        Contribution c;
        c.metric = name;
        c.coefficient = d.keys[std::size_t(j)];
        c.derivative = g[j];
        c.sigma = r.sigma[j];
        c.contribution = std::abs(g[j]) * r.sigma[j];
        c.normalised =
            r.nominal[k] != 0 && std::isfinite(r.nominal[k]) ? c.contribution / std::abs(r.nominal[k]) : kNaN;
        c.varianceShare = total > 0 ? std::pow(c.contribution, 2) / total : 0.0;
        ranking.push_back(c);
      }
      std::stable_sort(ranking.begin(), ranking.end(),
                       [](const Contribution& a, const Contribution& b) { return a.contribution > b.contribution; });
    }
    r.statistics.push_back(st);
    r.ranking.push_back(ranking);
  }
  auto probability = [&](int col) {
    Probability p;
    int below = 0;
    for (Eigen::Index i = 0; i < r.run.outputs.rows(); ++i) {
      const double x = r.run.outputs(i, col);
      if (!std::isfinite(x)) continue;
      ++p.count;
      if (x < 0) ++below;
    }
    if (p.count > 0) {
      p.p = double(below) / p.count;
      p.standardError = std::sqrt(p.p * (1 - p.p) / p.count);
    }
    return p;
  };
  r.GhNegative = probability(4);
  r.GvNegative = probability(5);
  return r;
}

namespace {
nlohmann::json finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

std::string uncertaintyJson(const UncertaintyResult& r, const UncertaintyOptions& o) {
  using nlohmann::json;
  json j;
  j["format"] = "manta.uncertainty";
  j["version"] = 1;
  j["options"] = {
      {"samples", o.samples},
      {"seed", o.seed},
      {"threads", r.run.threads},
      {"rudder_deg", o.rudder * kDegPerRad},
      {"speed_m_s", o.maneuver.speed},
      {"duration_s", o.maneuver.duration},
      {"zigzag", o.zigzag ? json(fmt::format("{:g}/{:g}", o.zigzagDeflection * kDegPerRad, o.zigzagSwitch * kDegPerRad))
                          : json(nullptr)}};
  json coefs = json::array();
  for (std::size_t i = 0; i < r.coefficients.size(); ++i)
    coefs.push_back({{"key", r.coefficients[i]}, {"sigma", r.sigma[Eigen::Index(i)]}, {"components", r.components[i]}});
  j["coefficients"] = coefs;
  json stats = json::array();
  for (const auto& s : r.statistics)
    stats.push_back({{"name", s.name},
                     {"unit", s.unit},
                     {"nominal", finite(s.nominal)},
                     {"count", s.count},
                     {"mean", finite(s.mean)},
                     {"std", finite(s.standardDeviation)},
                     {"mean_standard_error", finite(s.meanStandardError)},
                     {"std_standard_error", finite(s.standardDeviationStandardError)},
                     {"lower_95", finite(s.lower95)},
                     {"upper_95", finite(s.upper95)},
                     {"first_order_std", finite(s.firstOrderSigma)}});
  j["statistics"] = stats;
  j["probabilities"] = {
      {"Gh_negative",
       {{"p", r.GhNegative.p}, {"standard_error", r.GhNegative.standardError}, {"count", r.GhNegative.count}}},
      {"Gv_negative",
       {{"p", r.GvNegative.p}, {"standard_error", r.GvNegative.standardError}, {"count", r.GvNegative.count}}}};
  json ranking = json::object();
  for (const auto& list : r.ranking) {
    if (list.empty()) continue;
    json a = json::array();
    for (const auto& c : list)
      a.push_back({{"coefficient", c.coefficient},
                   {"derivative", c.derivative},
                   {"sigma", c.sigma},
                   {"contribution", c.contribution},
                   {"normalised", finite(c.normalised)},
                   {"variance_share", c.varianceShare}});
    ranking[list.front().metric] = a;
  }
  j["ranking"] = ranking;
  j["failures"] = r.run.failures;
  j["wall_time_s"] = r.run.wallTime;
  j["sensitivity_time_s"] = r.sensitivityTime;
  return j.dump(2) + "\n";
}

std::string samplesCsv(const UncertaintyResult& r) {
  std::ostringstream out;
  out << "sample";
  for (const auto& k : r.coefficients) out << ',' << k;
  for (std::size_t k = 0; k < r.outputNames.size(); ++k)
    out << ',' << r.outputNames[k] << " [" << r.outputUnits[k] << ']';
  out << '\n';
  for (Eigen::Index i = 0; i < r.run.inputs.rows(); ++i) {
    out << i;
    for (Eigen::Index k = 0; k < r.run.inputs.cols(); ++k) out << ',' << fmt::format("{:.17g}", r.run.inputs(i, k));
    for (Eigen::Index k = 0; k < r.run.outputs.cols(); ++k) {
      const double x = r.run.outputs(i, k);
      out << ',';
      if (std::isfinite(x)) out << fmt::format("{:.10g}", x);
    }
    out << '\n';
  }
  return out.str();
}

std::string rankingCsv(const UncertaintyResult& r) {
  std::ostringstream out;
  out << "metric,rank,coefficient,derivative,sigma,contribution,normalised,variance_share\n";
  for (const auto& list : r.ranking)
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& c = list[k];
      out << fmt::format("{},{},{},{:.8g},{:.8g},{:.8g},{},{:.6g}\n", c.metric, k + 1, c.coefficient, c.derivative,
                         c.sigma, c.contribution,
                         std::isfinite(c.normalised) ? fmt::format("{:.6g}", c.normalised) : "", c.varianceShare);
    }
  return out.str();
}

std::string tracksCsv(const UncertaintyResult& r) {
  std::ostringstream out;
  out << "sample,x0 [m],y0 [m]\n";
  for (const auto& p : r.nominalTrack) out << fmt::format("nominal,{:.6g},{:.6g}\n", p[0], p[1]);
  for (std::size_t i = 0; i < r.tracks.size(); ++i)
    for (const auto& p : r.tracks[i]) out << fmt::format("{},{:.6g},{:.6g}\n", i, p[0], p[1]);
  return out.str();
}

std::string uncertaintyTable(const UncertaintyResult& r) {
  std::string t;
  t += fmt::format("  {:<18} {:>12} {:>12} {:>11} {:>11} {:>25} {:>11}\n", "quantity", "nominal", "MC mean", "MC std",
                   "1st-order", "95 % interval", "n");
  for (const auto& s : r.statistics) {
    if (s.count == 0 && !std::isfinite(s.nominal)) {
      t += fmt::format("  {:<18} not defined for the nominal set or any sample\n", s.name);
      continue;
    }
    const bool angle = s.unit == "rad";
    const double f = angle ? kDegPerRad : 1.0;
    const std::string unit = angle ? "deg" : s.unit;
    t += fmt::format("  {:<18} {:>12.5g} {:>12.5g} {:>11.3g} {:>11.3g} {:>25} {:>11}\n", s.name + " [" + unit + "]",
                     s.nominal * f, s.mean * f, s.standardDeviation * f, s.firstOrderSigma * f,
                     fmt::format("[{:.5g}, {:.5g}]", s.lower95 * f, s.upper95 * f), s.count);
    t += fmt::format("  {:<18} {:>12} {:>12.2g} {:>11.2g}\n", "", "(MC s.e.)", s.meanStandardError * f,
                     s.standardDeviationStandardError * f);
  }
  t += fmt::format("  P(G_h < 0) = {:.4f} ± {:.4f}   P(G_v < 0) = {:.4f} ± {:.4f}   ({} samples, {} failed)\n",
                   r.GhNegative.p, r.GhNegative.standardError, r.GvNegative.p, r.GvNegative.standardError,
                   r.run.outputs.rows(), r.run.failures.size());
  for (const auto& list : r.ranking) {
    if (list.empty()) continue;
    t += fmt::format("  which coefficients matter for {} (|d/dc'| x sigma, largest first):\n", list.front().metric);
    for (std::size_t k = 0; k < std::min<std::size_t>(5, list.size()); ++k) {
      const auto& c = list[k];
      if (c.contribution == 0) break;  // the rest do not enter this metric
      t += fmt::format("    {}. {:<8} d/dc' = {:+.4g}  sigma = {:.3g}  -> {:.4g} ({:.1f} % of the variance)\n", k + 1,
                       c.coefficient, c.derivative + 0.0, c.sigma, c.contribution, 100 * c.varianceShare);
    }
  }
  return t;
}

}  // namespace manta::maneuvers
