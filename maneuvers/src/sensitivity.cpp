#include "manta/maneuvers/sensitivity.hpp"

#include <ceres/jet.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "maneuver_runs.hpp"
#include "stability_core.hpp"

namespace manta::maneuvers {

namespace ix = eom::idx;

int MetricSensitivities::row(const std::string& metric) const {
  for (std::size_t i = 0; i < metrics.size(); ++i)
    if (metrics[i] == metric) return static_cast<int>(i);
  return -1;
}

namespace {

// Rows are added one metric at a time.
class Builder {
 public:
  explicit Builder(const std::vector<std::string>& coefficients) { s_.coefficients = coefficients; }
  void add(const std::string& name, const std::string& unit, double value, const Eigen::RowVectorXd& derivative) {
    s_.metrics.push_back(name);
    s_.units.push_back(unit);
    rows_.push_back(derivative);
    values_.push_back(value);
  }
  MetricSensitivities finish() {
    const auto n = static_cast<Eigen::Index>(rows_.size());
    s_.value.resize(n);
    s_.derivative.resize(n, static_cast<Eigen::Index>(s_.coefficients.size()));
    for (Eigen::Index i = 0; i < n; ++i)
      s_.value[i] = values_[std::size_t(i)], s_.derivative.row(i) = rows_[std::size_t(i)];
    return s_;
  }

 private:
  MetricSensitivities s_;
  std::vector<Eigen::RowVectorXd> rows_;
  std::vector<double> values_;
};

double sign(double x) { return x < 0 ? -1.0 : 1.0; }

// A run with no coefficients asked for has no CVODES sensitivities: empty columns stand in.
void requireSensitivities(eom::SimulationResult& sim, const char* what) {
  if (!sim.status.ok()) throw std::runtime_error(std::string(what) + ": " + sim.status.message);
  if (sim.sensitivities) return;
  sim.sensitivities.emplace();
  sim.sensitivities->samples.assign(sim.samples.size(), eom::SensitivityMatrix(eom::idx::count, 0));
  sim.sensitivities->events.assign(sim.events.size(), eom::SensitivityMatrix(eom::idx::count, 0));
  sim.sensitivities->eventTimes.assign(sim.events.size(), Eigen::RowVectorXd(0));
}

}  // namespace

MetricSensitivities turningCircleSensitivities(const eom::VehicleModel& model, double rudder, const ManeuverOptions& o,
                                               const std::vector<std::string>& coefficients, TurningCircleResult* out) {
  eom::SensitivityOptions so;
  so.coefficients = coefficients;
  // The steady window lies in the last quarter of the run (detail::steadyWindowBegin).
  so.samplesFrom = o.approachTime + 0.75 * o.duration - 1e-9;
  TurningCircleResult r = detail::turningCircle(model, rudder, o, coefficients.empty() ? nullptr : &so);
  requireSensitivities(r.simulation, "turning circle");
  const auto& sim = r.simulation;
  const auto& sens = *sim.sensitivities;
  const auto ns = static_cast<Eigen::Index>(coefficients.size());
  Builder b(coefficients);
  const auto& m = r.metrics;
  // The execute: a time event (its state's sensitivity is that of the approach).
  eom::StateVector atExec = sim.samples.front().x;
  eom::SensitivityMatrix sExec = eom::SensitivityMatrix::Zero(ix::count, ns);
  for (std::size_t k = 0; k < sim.events.size(); ++k)
    if (sim.events[k].index == 2) atExec = sim.events[k].x, sExec = sens.events[k];
  bool at90 = false, at180 = false;
  for (std::size_t k = 0; k < sim.events.size(); ++k) {
    const auto& e = sim.events[k];
    const auto& S = sens.events[k];
    if (e.index == 0 && !at90) {
      at90 = true;
      const double dy = e.x[ix::y0] - atExec[ix::y0];
      b.add("advance", "m", *m.advance, S.row(ix::x0) - sExec.row(ix::x0));
      b.add("transfer", "m", *m.transfer, sign(dy) * (S.row(ix::y0) - sExec.row(ix::y0)));
      b.add("time_to_90", "s", *m.timeTo90, sens.eventTimes[k]);
    }
    if (e.index == 1 && !at180) {
      at180 = true;
      const double dy = e.x[ix::y0] - atExec[ix::y0];
      b.add("tactical_diameter", "m", *m.tacticalDiameter, sign(dy) * (S.row(ix::y0) - sExec.row(ix::y0)));
      b.add("time_to_180", "s", *m.timeTo180, sens.eventTimes[k]);
    }
  }
  // The steady metrics are means over a window of samples: differentiated along each column of
  // the samples' sensitivities (a centred difference of the same smooth formulas, steps of 1e-6
  // of the states).
  const auto& samples = sim.samples;
  if (samples.size() >= 4) {
    const std::size_t begin = detail::steadyWindowBegin(samples, o.approachTime);
    const double L = model.length();
    // Only the window's samples enter the steady metrics.
    const std::vector<eom::Sample> window(samples.begin() + std::ptrdiff_t(begin), samples.end());
    auto steady = [&](const std::vector<eom::Sample>& S) {
      TurningCircleMetrics t;
      detail::steadyTurnMetrics(S, 0, L, o.speed, t);
      return std::array<double, 5>{t.steadyDiameter, t.steadyYawRate, t.driftAngle, t.speedRatio, t.steadyHeel};
    };
    const auto base = steady(window);
    for (std::size_t i = begin; i < samples.size(); ++i)
      if (sens.samples[i].cols() != ns) throw std::logic_error("turning circle: a steady sample has no sensitivities");
    Eigen::Matrix<double, 5, Eigen::Dynamic> d(5, ns);
    for (Eigen::Index j = 0; j < ns; ++j) {
      double worst = 0;
      for (std::size_t i = begin; i < samples.size(); ++i)
        for (int q = 0; q < ix::count; ++q)
          worst = std::max(worst, std::abs(sens.samples[i](q, j)) / (std::abs(samples[i].x[q]) + 1.0));
      if (worst == 0) {
        d.col(j).setZero();
        continue;
      }
      const double eps = 1e-6 / worst;
      auto plus = window, minus = window;
      for (std::size_t i = begin; i < samples.size(); ++i) {
        plus[i - begin].x += eps * sens.samples[i].col(j);
        minus[i - begin].x -= eps * sens.samples[i].col(j);
      }
      const auto p = steady(plus), q = steady(minus);
      for (int k = 0; k < 5; ++k) d(k, j) = (p[std::size_t(k)] - q[std::size_t(k)]) / (2 * eps);
    }
    const char* names[5] = {"steady_diameter", "steady_yaw_rate", "drift_angle", "speed_ratio", "steady_heel"};
    const char* units[5] = {"m", "rad/s", "rad", "-", "rad"};
    for (int k = 0; k < 5; ++k) b.add(names[k], units[k], base[std::size_t(k)], d.row(k));
  }
  if (out) *out = std::move(r);
  return b.finish();
}

MetricSensitivities zigzagSensitivities(const eom::VehicleModel& model, ZigzagPlane plane, double deflection,
                                        double switchAngle, int executes, const ManeuverOptions& o,
                                        const std::vector<std::string>& coefficients, ZigzagResult* out) {
  eom::SensitivityOptions so;
  so.coefficients = coefficients;
  so.samplesFrom = std::numeric_limits<double>::infinity();  // the metrics are read at events
  ZigzagResult r =
      detail::zigzag(model, plane, deflection, switchAngle, executes, o, coefficients.empty() ? nullptr : &so);
  requireSensitivities(r.simulation, "zig-zag");
  const auto& sim = r.simulation;
  const auto& sens = *sim.sensitivities;
  const auto ns = static_cast<Eigen::Index>(coefficients.size());
  const auto& m = r.metrics;
  Builder b(coefficients);
  const int angle = plane == ZigzagPlane::Horizontal ? ix::psi : ix::theta;
  // The reversal times: the switch events (index 0 or 1) at the executes after the first.
  std::vector<Eigen::RowVectorXd> dExec(m.executeTimes.size(), Eigen::RowVectorXd::Zero(ns));
  for (std::size_t k = 1; k < m.executeTimes.size(); ++k) {
    const double tk = m.executeTimes[k] + o.approachTime;
    for (std::size_t e = 0; e < sim.events.size(); ++e)
      if ((sim.events[e].index == 0 || sim.events[e].index == 1) && std::abs(sim.events[e].t - tk) < 1e-9) {
        dExec[k] = sens.eventTimes[e];
        break;
      }
    b.add("execute_" + std::to_string(k + 1), "s", m.executeTimes[k], dExec[k]);
  }
  std::size_t peak = 0;
  for (std::size_t k = 1; k < m.executeTimes.size() && peak < m.overshootAngles.size(); ++k) {
    const double tk = m.executeTimes[k] + o.approachTime;
    for (std::size_t e = 0; e < sim.events.size(); ++e)
      if (sim.events[e].index == 2 && sim.events[e].t > tk + 1e-9) {
        const double a = sim.events[e].x[angle];
        const std::string n = std::to_string(peak + 1);
        b.add("overshoot_" + n, "rad", m.overshootAngles[peak], sign(a) * sens.events[e].row(angle));
        b.add("overshoot_time_" + n, "s", m.overshootTimes[peak], sens.eventTimes[e] - dExec[k]);
        ++peak;
        break;
      }
  }
  if (m.initialTurningTime) b.add("initial_turning_time", "s", *m.initialTurningTime, dExec[1] - dExec[0]);
  if (m.period) b.add("period", "s", *m.period, dExec[2] - dExec[0]);
  if (out) *out = std::move(r);
  return b.finish();
}

MetricSensitivities stabilitySensitivities(const coefficients::CoefficientSet& set, double U,
                                           const std::vector<std::string>& coefficients) {
  using Jet = ceres::Jet<double, 1>;
  const auto body = detail::primeBody(set);
  const double BGW = set.mass.cg[2] * set.mass.weight - set.mass.cb[2] * set.mass.buoyancy;
  const auto ns = static_cast<Eigen::Index>(coefficients.size());
  Eigen::Matrix<double, 4, Eigen::Dynamic> d = Eigen::Matrix<double, 4, Eigen::Dynamic>::Zero(4, ns);
  double value[4] = {0, 0, 0, std::numeric_limits<double>::quiet_NaN()};
  bool critical = false;
  // One forward-mode pass per coefficient: the seed direction is that coefficient.
  for (Eigen::Index j = 0; j < ns; ++j) {
    const std::string& key = coefficients[std::size_t(j)];
    const auto get = [&](const char* k) {
      Jet x(set.get(k));
      if (key == k) x.v[0] = 1.0;
      return x;
    };
    const auto h = detail::horizontalCore<Jet>(get, body);
    const auto v = detail::verticalCore<Jet>(get, body, BGW, set.reference.rho, set.reference.length, U);
    value[0] = h.Gh.a, value[1] = v.Gv.a, value[2] = h.rPerRudder.a;
    d(0, j) = h.Gh.v[0], d(1, j) = v.Gv.v[0], d(2, j) = h.rPerRudder.v[0];
    if (v.criticalSpeed) critical = true, value[3] = v.criticalSpeed->a, d(3, j) = v.criticalSpeed->v[0];
  }
  if (ns == 0) {
    const auto get = [&](const char* k) { return set.get(k); };
    value[0] = detail::horizontalCore<double>(get, body).Gh;
    value[1] = detail::verticalCore<double>(get, body, BGW, set.reference.rho, set.reference.length, U).Gv;
  }
  Builder b(coefficients);
  b.add("Gh", "-", value[0], d.row(0));
  b.add("Gv", "-", value[1], d.row(1));
  b.add("r_per_rudder", "1/rad", value[2], d.row(2));
  if (critical) b.add("critical_speed", "m/s", value[3], d.row(3));
  return b.finish();
}

}  // namespace manta::maneuvers
