#include "manta/maneuvers/maneuvers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "maneuver_runs.hpp"
#include "manta/common/units.hpp"

namespace manta::maneuvers {

namespace ix = eom::idx;
using eom::Commands;
using eom::Controller;
using eom::StateVector;

double speedOf(const StateVector& x) {
  return std::sqrt(x[ix::u] * x[ix::u] + x[ix::v] * x[ix::v] + x[ix::w] * x[ix::w]);
}
double driftOf(const StateVector& x) { return std::atan2(-x[ix::v], x[ix::u]); }

void ManeuverOptions::validate(const eom::VehicleModel& model) const {
  if (!(speed > 0)) throw std::invalid_argument("speed: must be positive (the model is a forward-speed model)");
  if (!(duration > 0)) throw std::invalid_argument("duration: must be positive");
  if (approachTime < 0) throw std::invalid_argument("approach_time: must not be negative");
  if (!(sampleInterval > 0)) throw std::invalid_argument("sample_interval: must be positive");
  integrator.validate();
  if (depthKeeping.enabled && model.maxSternPlanes() <= 0)
    throw std::invalid_argument("depth_keeping: the vehicle has no stern planes (controls.stern_planes)");
}

namespace {

// Shared pieces of every maneuver controller: the command speed and depth keeping.
class ManeuverController : public Controller {
 public:
  ManeuverController(const eom::VehicleModel& model, const ManeuverOptions& o, double z0)
      : model_(model), opt_(o), zRef_(z0) {}

 protected:
  Commands base(const double* x) const {
    Commands c;
    c.commandSpeed = opt_.speed;
    if (opt_.depthKeeping.enabled) {
      const auto& k = opt_.depthKeeping;
      const double L = model_.length();
      c.sternPlanes = k.kTheta * x[ix::theta] + k.kQ * x[ix::q] * L / opt_.speed - k.kZ * (x[ix::z0] - zRef_) / L;
    }
    return c;
  }
  const eom::VehicleModel& model_;
  const ManeuverOptions& opt_;
  double zRef_;
};

class TurnController final : public ManeuverController {
 public:
  TurnController(const eom::VehicleModel& m, const ManeuverOptions& o, double rudder, double psi0)
      : ManeuverController(m, o, 0.0), rudder_(rudder), psi0_(psi0) {}
  Commands commands(double t, const double* x) const override {
    Commands c = base(x);
    c.rudder = t >= opt_.approachTime ? rudder_ : 0.0;
    return c;
  }
  int eventCount() const override { return 3; }
  void eventFunctions(double t, const double* x, double* g) const override {
    const double d = x[ix::psi] - psi0_;
    g[0] = d * d - std::pow(M_PI / 2, 2);  // 90° heading change
    g[1] = d * d - std::pow(M_PI, 2);      // 180°
    g[2] = t - opt_.approachTime;          // execute
  }
  // The rudder steps at the execute; the heading events only mark the advance, transfer and
  // tactical diameter.
  Action onEvent(double, const double*, const int* fired) override {
    return fired[2] ? Action::Continue : Action::Unchanged;
  }

 private:
  double rudder_, psi0_;
};

struct Window {
  std::size_t begin, end;
};

double meanOf(const std::vector<eom::Sample>& s, Window w, int index) {
  double sum = 0;
  for (std::size_t i = w.begin; i < w.end; ++i) sum += s[i].x[index];
  return sum / double(std::max<std::size_t>(1, w.end - w.begin));
}

}  // namespace

LossOfControl lossOfControl(const eom::SimulationResult& sim, double length, const ControlEnvelope& e) {
  LossOfControl l;
  if (sim.samples.empty()) return l;
  // Track length travelled up to each sample (trapezoidal), for the depth-runaway window.
  const auto& S = sim.samples;
  std::vector<double> track(S.size(), 0.0);
  for (std::size_t i = 1; i < S.size(); ++i)
    track[i] = track[i - 1] + 0.5 * (speedOf(S[i].x) + speedOf(S[i - 1].x)) * (S[i].t - S[i - 1].t);
  std::size_t first = 0;  // the earliest sample within depthTrack L behind sample i
  for (std::size_t i = 0; i < S.size(); ++i) {
    const auto& s = S[i];
    while (track[i] - track[first] > e.depthTrack * length) ++first;
    double dz = 0;
    for (std::size_t j = first; j < i; ++j)
      if (std::abs(s.x[ix::z0] - S[j].x[ix::z0]) > std::abs(dz)) dz = s.x[ix::z0] - S[j].x[ix::z0];
    const double phi = s.x[ix::phi], theta = s.x[ix::theta];
    if (std::abs(phi) > e.maxHeel)
      l.what = fmt::format("heel {:+.1f} deg beyond ±{:.0f} deg", phi * kDegPerRad, e.maxHeel * kDegPerRad);
    else if (std::abs(theta) > e.maxPitch)
      l.what = fmt::format("pitch {:+.1f} deg beyond ±{:.0f} deg", theta * kDegPerRad, e.maxPitch * kDegPerRad);
    else if (std::abs(dz) > e.maxDepthChange * length)
      l.what = fmt::format("depth change {:+.2f} m within {:g} L of track, beyond ±{:g} L = {:.2f} m", dz, e.depthTrack,
                           e.maxDepthChange, e.maxDepthChange * length);
    if (!l.what.empty()) {
      l.lost = true;
      l.time = s.t;
      return l;
    }
  }
  return l;
}

std::size_t detail::steadyWindowBegin(const std::vector<eom::Sample>& S, double tExec) {
  // The last revolution (or the last quarter of the run if it is shorter).
  const double rEnd = S.back().x[ix::r];
  const double tEnd = S.back().t;
  double window = 0.25 * (tEnd - tExec);
  if (std::abs(rEnd) > 1e-9) window = std::min(window, 2 * M_PI / std::abs(rEnd));
  std::size_t begin = 0;
  while (begin < S.size() && S[begin].t < tEnd - window) ++begin;
  return std::min(begin, S.size() - 2);
}

void detail::steadyTurnMetrics(const std::vector<eom::Sample>& S, std::size_t begin, double length, double speed,
                               TurningCircleMetrics& m) {
  const Window w{begin, S.size()};
  m.steadyYawRate = meanOf(S, w, ix::r);
  double rMin = 1e300, rMax = -1e300, Usum = 0, betaSum = 0;
  for (std::size_t i = w.begin; i < w.end; ++i) {
    rMin = std::min(rMin, S[i].x[ix::r]);
    rMax = std::max(rMax, S[i].x[ix::r]);
    Usum += speedOf(S[i].x);
    betaSum += driftOf(S[i].x);
  }
  const double n = double(w.end - w.begin);
  const double Uss = Usum / n;
  m.driftAngle = betaSum / n;
  m.steady = std::abs(m.steadyYawRate) > 0 && (rMax - rMin) < 0.01 * std::abs(m.steadyYawRate);
  m.turnDirection = m.steadyYawRate >= 0 ? 1 : -1;
  // The circle the body origin draws: horizontal speed over the heading rate
  // ψ̇ = (q sin φ + r cos φ) / cos θ (spec kinematics). With heel, ψ̇ differs from the body yaw
  // rate r: 2 U/|r| overstated SUBOFF's 20° steady diameter by 2 % at 11° heel.
  double psiDot = 0, Uh = 0;
  for (std::size_t i = w.begin; i < w.end; ++i) {
    const auto& x = S[i].x;
    const double ph = x[ix::phi], th = x[ix::theta];
    psiDot += (x[ix::q] * std::sin(ph) + x[ix::r] * std::cos(ph)) / std::cos(th);
    const double zDot =
        -x[ix::u] * std::sin(th) + x[ix::v] * std::cos(th) * std::sin(ph) + x[ix::w] * std::cos(th) * std::cos(ph);
    const double U = speedOf(x);
    Uh += std::sqrt(std::max(0.0, U * U - zDot * zDot));
  }
  psiDot /= n, Uh /= n;
  m.steadyDiameter = std::abs(psiDot) > 0 ? 2 * Uh / std::abs(psiDot) : INFINITY;
  m.steadyYawRatePrime = m.steadyYawRate * length / Uss;
  m.speedRatio = Uss / speed;
  m.steadyHeel = meanOf(S, w, ix::phi);
  m.steadyPitch = meanOf(S, w, ix::theta);
}

namespace {

// A maneuver's run from straight-ahead flight at U0 over the approach and the duration, with its
// failure and loss of control as warnings.
void simulateManeuver(const eom::VehicleModel& model, Controller& ctl, const ManeuverOptions& o,
                      const eom::SensitivityOptions* sensitivity, ManeuverResult& res) {
  res.simulation = eom::simulate(model, ctl, eom::straightAhead(o.speed), 0.0, o.approachTime + o.duration,
                                 o.sampleInterval, o.integrator, sensitivity);
  if (!res.simulation.status.ok()) res.warnings.push_back(res.simulation.status.message);
  res.lossOfControl = lossOfControl(res.simulation, model.length(), o.envelope);
  if (res.lossOfControl.lost) res.warnings.push_back("loss of control: " + res.lossOfControl.what);
}

}  // namespace

TurningCircleResult turningCircle(const eom::VehicleModel& model, double rudder, const ManeuverOptions& o) {
  return detail::turningCircle(model, rudder, o, nullptr);
}

TurningCircleResult detail::turningCircle(const eom::VehicleModel& model, double rudder, const ManeuverOptions& o,
                                          const eom::SensitivityOptions* sensitivity) {
  o.validate(model);
  if (model.maxRudder() <= 0) throw std::invalid_argument("rudder: the vehicle has no rudder (controls.rudder)");
  TurningCircleResult res;
  if (std::abs(rudder) > model.maxRudder())
    res.warnings.push_back("rudder angle exceeds the vehicle's limit and is saturated");
  TurnController ctl(model, o, rudder, 0.0);
  simulateManeuver(model, ctl, o, sensitivity, res);
  auto& m = res.metrics;
  m.rudder = rudder;
  const auto& S = res.simulation.samples;
  const double tExec = o.approachTime;
  // Origin position at execute (interpolated between samples is unnecessary: the execute
  // is an event, and the approach is straight along +x0).
  StateVector atExec = StateVector::Zero();
  for (const auto& e : res.simulation.events)
    if (e.index == 2) atExec = e.x;
  if (tExec == 0) atExec = S.front().x;
  for (const auto& e : res.simulation.events) {
    if (e.index == 0 && !m.advance) {
      m.advance = e.x[ix::x0] - atExec[ix::x0];
      m.transfer = std::abs(e.x[ix::y0] - atExec[ix::y0]);
      m.timeTo90 = e.t - tExec;
    }
    if (e.index == 1 && !m.tacticalDiameter) {
      m.tacticalDiameter = std::abs(e.x[ix::y0] - atExec[ix::y0]);
      m.timeTo180 = e.t - tExec;
    }
  }
  if (S.size() < 4) return res;
  detail::steadyTurnMetrics(S, detail::steadyWindowBegin(S, tExec), model.length(), o.speed, m);
  const double z0 = S.front().x[ix::z0];
  m.depthChange = S.back().x[ix::z0] - z0;
  for (const auto& s : S) {
    if (s.t < tExec) continue;
    if (std::abs(s.x[ix::phi]) > std::abs(m.maxHeel)) m.maxHeel = s.x[ix::phi], m.timeOfMaxHeel = s.t - tExec;
    m.maxDepthExcursion = std::max(m.maxDepthExcursion, std::abs(s.x[ix::z0] - z0));
    if (std::abs(s.x[ix::theta]) > std::abs(m.maxPitch)) m.maxPitch = s.x[ix::theta];
  }
  if (!m.steady) res.warnings.push_back("the turn did not settle: yaw rate still varies by more than 1 % at the end");
  return res;
}

namespace {

class ZigzagController final : public ManeuverController {
 public:
  ZigzagController(const eom::VehicleModel& m, const ManeuverOptions& o, ZigzagPlane plane, double defl, double sw,
                   int executes)
      : ManeuverController(m, o, 0.0), plane_(plane), defl_(defl), switch_(sw), maxExecutes_(executes) {
    // CVODE cannot see a root at the initial time, so an execute at t = 0 is recorded here.
    if (o.approachTime == 0) executes_.push_back(0.0);
  }
  Commands commands(double t, const double* x) const override {
    Commands c = base(x);
    const double d = t >= opt_.approachTime ? sign_ * defl_ : 0.0;
    if (plane_ == ZigzagPlane::Horizontal) {
      c.rudder = d;
    } else {
      c.sternPlanes = d;
      c.rudder = 0;
    }
    return c;
  }
  int eventCount() const override { return 5; }
  void eventFunctions(double t, const double* x, double* g) const override {
    const double a = angle(x);
    g[0] = a - switch_;
    g[1] = a + switch_;
    g[2] = plane_ == ZigzagPlane::Horizontal ? x[ix::r] : x[ix::q];  // angle extremum (overshoot peak)
    g[3] = t - opt_.approachTime;                                    // 1st execute
    // Depth-rate zero for the vertical zig-zag's depth overshoot (spec §1.4 z0').
    double pd[3], ed[3];
    eom::kinematics(x, x + ix::phi, pd, ed);
    g[4] = pd[2];
  }
  Action onEvent(double t, const double* /*x*/, const int* fired) override {
    if (fired[3]) executes_.push_back(t - opt_.approachTime);
    for (int k : {0, 1}) {
      if (!fired[k] || t < opt_.approachTime) continue;
      const int side = k == 0 ? +1 : -1;  // crossed +switch or -switch
      if (nextSide_ == 0 || nextSide_ == side) {
        sign_ = -sign_;
        nextSide_ = -side;
        executes_.push_back(t - opt_.approachTime);
        if (int(executes_.size()) >= maxExecutes_) stopAfterPeak_ = true;
      }
    }
    if (fired[2] && stopAfterPeak_ && t > opt_.approachTime) return Action::Stop;
    return Action::Continue;
  }
  double angle(const double* x) const { return plane_ == ZigzagPlane::Horizontal ? x[ix::psi] : x[ix::theta]; }
  const std::vector<double>& executes() const { return executes_; }

 private:
  ZigzagPlane plane_;
  double defl_, switch_;
  int maxExecutes_;
  double sign_ = 1;
  int nextSide_ = 0;
  bool stopAfterPeak_ = false;
  std::vector<double> executes_;
};

}  // namespace

ZigzagResult zigzag(const eom::VehicleModel& model, ZigzagPlane plane, double deflection, double switchAngle,
                    int executes, const ManeuverOptions& options) {
  return detail::zigzag(model, plane, deflection, switchAngle, executes, options, nullptr);
}

ZigzagResult detail::zigzag(const eom::VehicleModel& model, ZigzagPlane plane, double deflection, double switchAngle,
                            int executes, const ManeuverOptions& options, const eom::SensitivityOptions* sensitivity) {
  ManeuverOptions o = options;
  if (plane == ZigzagPlane::Vertical) o.depthKeeping.enabled = false;  // the planes are the maneuver
  o.validate(model);
  if (!(switchAngle > 0)) throw std::invalid_argument("switch angle: must be positive");
  if (executes < 2) throw std::invalid_argument("executes: at least 2 (first execute and one reversal)");
  if (plane == ZigzagPlane::Horizontal && model.maxRudder() <= 0)
    throw std::invalid_argument("rudder: the vehicle has no rudder");
  if (plane == ZigzagPlane::Vertical && model.maxSternPlanes() <= 0)
    throw std::invalid_argument("stern planes: the vehicle has none");
  ZigzagController ctl(model, o, plane, deflection, switchAngle, executes);
  ZigzagResult res;
  simulateManeuver(model, ctl, o, sensitivity, res);
  auto& m = res.metrics;
  m.plane = plane;
  m.deflection = deflection;
  m.switchAngle = switchAngle;
  m.executeTimes = ctl.executes();
  if (m.executeTimes.size() >= 2) m.initialTurningTime = m.executeTimes[1] - m.executeTimes[0];
  if (m.executeTimes.size() >= 3) m.period = m.executeTimes[2] - m.executeTimes[0];
  // Overshoots: the first angle extremum after each reversal (2nd, 3rd ... execute).
  const int angleIndex = plane == ZigzagPlane::Horizontal ? ix::psi : ix::theta;
  for (std::size_t k = 1; k < m.executeTimes.size(); ++k) {
    const double tk = m.executeTimes[k] + o.approachTime;
    for (const auto& e : res.simulation.events)
      if (e.index == 2 && e.t > tk + 1e-9) {
        m.overshootAngles.push_back(std::abs(e.x[angleIndex]) - switchAngle);
        m.overshootTimes.push_back(e.t - tk);
        break;
      }
    if (plane == ZigzagPlane::Vertical) {
      // Depth overshoot: depth change from the reversal to the next depth-rate zero.
      const auto& S = res.simulation.samples;
      double zAt = 0;
      for (const auto& s : S)
        if (s.t <= tk) zAt = s.x[ix::z0];
      for (const auto& e : res.simulation.events)
        if (e.index == 4 && e.t > tk + 1e-9) {
          m.depthOvershoots.push_back(std::abs(e.x[ix::z0] - zAt));
          break;
        }
    }
  }
  return res;
}

namespace {

class ScheduleController final : public ManeuverController {
 public:
  // Piecewise-constant rudder: rudder[i] from times[i] on.
  ScheduleController(const eom::VehicleModel& m, const ManeuverOptions& o, std::vector<double> times,
                     std::vector<double> rudder)
      : ManeuverController(m, o, 0.0), times_(std::move(times)), rudder_(std::move(rudder)) {}
  Commands commands(double t, const double* x) const override {
    Commands c = base(x);
    c.rudder = rudder_[current_];
    (void)t;
    return c;
  }
  int eventCount() const override { return 1; }
  void eventFunctions(double t, const double*, double* g) const override {
    g[0] = current_ + 1 < times_.size() ? t - times_[current_ + 1] : -1.0;
  }
  Action onEvent(double, const double*, const int* fired) override {
    if (fired[0] && current_ + 1 < times_.size()) ++current_;
    return Action::Continue;
  }

 private:
  std::vector<double> times_, rudder_;
  std::size_t current_ = 0;
};

double meanYawRate(const eom::SimulationResult& sim, double t0, double t1) {
  double s = 0;
  int n = 0;
  for (const auto& smp : sim.samples)
    if (smp.t >= t0 && smp.t <= t1) s += smp.x[ix::r], ++n;
  return n ? s / n : 0.0;
}

}  // namespace

PullOutResult pullOut(const eom::VehicleModel& model, double rudder, double turnTime, double releaseTime,
                      const ManeuverOptions& o) {
  o.validate(model);
  PullOutResult res;
  auto& m = res.metrics;
  m.rudder = rudder;
  for (int side = 0; side < 2; ++side) {
    const double d = side == 0 ? rudder : -rudder;
    ScheduleController ctl(model, o, {0.0, turnTime}, {d, 0.0});
    res.simulation[side] = eom::simulate(model, ctl, eom::straightAhead(o.speed), 0.0, turnTime + releaseTime,
                                         o.sampleInterval, o.integrator);
    m.yawRateBefore[side] = meanYawRate(res.simulation[side], 0.9 * turnTime, turnTime);
    m.residualYawRate[side] = meanYawRate(res.simulation[side], turnTime + 0.9 * releaseTime, turnTime + releaseTime);
  }
  m.releaseTimePrime = releaseTime * o.speed / model.length();
  for (const auto& sim : res.simulation)
    if (!res.lossOfControl.lost) res.lossOfControl = lossOfControl(sim, model.length(), o.envelope);
  if (!res.simulation[0].status.ok() || !res.simulation[1].status.ok() || res.lossOfControl.lost)
    return res;  // no verdict
  const double ref = std::max(std::abs(m.yawRateBefore[0]), std::abs(m.yawRateBefore[1]));
  bool small = true, settled = true;
  for (int side = 0; side < 2; ++side) {
    const double r = m.residualYawRate[side];
    const double before = meanYawRate(res.simulation[side], turnTime + 0.8 * releaseTime, turnTime + 0.9 * releaseTime);
    small = small && std::abs(r) < 0.01 * ref;
    settled = settled && std::abs(r - before) <= 0.02 * std::abs(r);
  }
  m.verdict = small ? Verdict::Stable : settled ? Verdict::Unstable : Verdict::Undetermined;
  m.stable = m.verdict == Verdict::Stable;
  return res;
}

SpiralResult spiral(const eom::VehicleModel& model, double maxRudder, double step, double holdTime,
                    const ManeuverOptions& o) {
  o.validate(model);
  if (!(step > 0) || !(maxRudder > 0)) throw std::invalid_argument("spiral: max rudder and step must be positive");
  if (!(holdTime > 0)) throw std::invalid_argument("spiral: hold time must be positive");
  std::vector<double> angles, times;
  std::vector<int> branch;
  const int n = static_cast<int>(std::round(maxRudder / step));
  for (int i = n; i >= -n; --i) angles.push_back(i * step), branch.push_back(-1);
  for (int i = -n + 1; i <= n; ++i) angles.push_back(i * step), branch.push_back(+1);
  for (std::size_t i = 0; i < angles.size(); ++i) times.push_back(double(i) * holdTime);
  ScheduleController ctl(model, o, times, angles);
  SpiralResult res;
  res.simulation = eom::simulate(model, ctl, eom::straightAhead(o.speed), 0.0, double(angles.size()) * holdTime,
                                 o.sampleInterval, o.integrator);
  const double L = model.length();
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double t1 = times[i] + holdTime, t0 = t1 - 0.25 * holdTime;
    SpiralPoint p;
    p.rudder = angles[i];
    p.branch = branch[i];
    p.yawRate = meanYawRate(res.simulation, t0, t1);
    double U = 0;
    int k = 0;
    for (const auto& s : res.simulation.samples)
      if (s.t >= t0 && s.t <= t1) U += speedOf(s.x), ++k;
    p.speed = k ? U / k : o.speed;
    p.yawRatePrime = p.yawRate * L / p.speed;
    // Settled: r′ over the last eighth of the hold within 0.005 of the eighth before.
    const double tm = t1 - 0.125 * holdTime;
    const double late = meanYawRate(res.simulation, tm, t1), early = meanYawRate(res.simulation, t0, tm);
    p.steady = std::abs(late - early) * L / p.speed < 0.005;
    res.points.push_back(p);
  }
  res.holdTimePrime = holdTime * o.speed / L;
  res.lossOfControl = lossOfControl(res.simulation, L, o.envelope);
  res.settled = res.simulation.status.ok() && !res.lossOfControl.lost &&
                std::all_of(res.points.begin(), res.points.end(), [](const SpiralPoint& p) { return p.steady; });
  // Loop: rudder angles where the down and up branches turn in opposite directions.
  std::vector<double> differing;
  for (const auto& d : res.points)
    for (const auto& u : res.points)
      if (d.branch < 0 && u.branch > 0 && std::abs(d.rudder - u.rudder) < 1e-12 &&
          d.yawRatePrime * u.yawRatePrime < 0 && std::abs(d.yawRatePrime - u.yawRatePrime) > 0.02)
        differing.push_back(d.rudder);
  if (!differing.empty()) {
    auto [lo, hi] = std::minmax_element(differing.begin(), differing.end());
    res.loopWidth = *hi - *lo + step;
    res.hysteresis = true;
  }
  res.verdict = !res.settled ? Verdict::Undetermined : res.hysteresis ? Verdict::Unstable : Verdict::Stable;
  return res;
}

}  // namespace manta::maneuvers
