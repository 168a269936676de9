// Standard maneuvers and their metrics (spec §4.4): turning circle, horizontal and
// vertical zig-zag, pull-out and the Dieudonné spiral.
//
// Positions are those of the body origin (the coefficient set's moment origin), earth
// axes NED with the approach course along +x0. Drift angle β = atan2(-v, u) at the origin
// (ITTC convention). Angles in the structs are radians; the reports print degrees.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "manta/common/enum_names.hpp"
#include "manta/eom/simulator.hpp"

namespace manta::maneuvers {

/// Stern-plane depth keeping during horizontal maneuvers:
///   δs = kTheta θ + kQ q L/U − kZ (z0 − z_ref)/L, saturated at the plane limit.
/// A PD law on pitch and depth (positive δs = trailing edge down = bow-down moment,
/// spec §1.2). It is a controller, not part of the vehicle model.
struct DepthKeeping {
  bool enabled = true;
  double kTheta = 2.0;  ///< [rad/rad]
  double kQ = 2.0;      ///< [rad per unit q']
  double kZ = 0.5;      ///< [rad per unit depth error / L]
};

/// The attitudes and depth excursion beyond which a run is a loss of control, not a maneuver: the
/// boat has capsized, stood on its nose or tail, or run away in depth (the coefficients of a
/// maneuvering model describe moderate attitudes, and its metrics mean nothing past them).
struct ControlEnvelope {
  double maxHeel = 1.0471975511965976;   ///< |φ| [rad] (60°)
  double maxPitch = 0.7853981633974483;  ///< |θ| [rad] (45°)
  /// Depth runaway: a depth change of more than this many L within a track of `depthTrack` L
  /// (a mean path angle beyond about 11°; a slow drift over a long run is not a runaway).
  double maxDepthChange = 2.0;  ///< [L]
  double depthTrack = 10.0;     ///< [L]
};

/// Where a run left the envelope, if it did.
struct LossOfControl {
  bool lost = false;
  double time = 0;   ///< first sample outside the envelope [s]
  std::string what;  ///< e.g. "heel -61.2 deg beyond ±60 deg"
};

struct ManeuverOptions {
  double speed = 0;             ///< approach speed U0 [m/s]
  double duration = 600;        ///< simulated time after execute [s]
  double approachTime = 0;      ///< straight run before the first execute [s]
  double sampleInterval = 0.5;  ///< output interval [s]
  DepthKeeping depthKeeping;
  eom::IntegratorOptions integrator;
  ControlEnvelope envelope;
  /// Throws std::invalid_argument naming the option.
  void validate(const eom::VehicleModel& model) const;
};

struct TurningCircleMetrics {
  double rudder = 0;                              ///< δr [rad]
  int turnDirection = 0;                          ///< +1 starboard (ψ increasing), -1 port
  std::optional<double> advance;                  ///< along the approach course at 90° heading change [m]
  std::optional<double> transfer;                 ///< lateral offset at 90° [m] (magnitude)
  std::optional<double> tacticalDiameter;         ///< lateral offset at 180° [m] (magnitude)
  std::optional<double> timeTo90, timeTo180;      ///< after execute [s]
  double steadyDiameter = 0;                      ///< 2 U_h / |dψ/dt|, horizontal speed over heading rate [m]
  double steadyYawRate = 0;                       ///< r_ss [rad/s]
  double steadyYawRatePrime = 0;                  ///< r' = r L / U_ss
  double driftAngle = 0;                          ///< β_ss = atan2(-v, u) [rad]
  double speedRatio = 0;                          ///< U_ss / U0
  double steadyHeel = 0;                          ///< φ_ss [rad]
  double maxHeel = 0, timeOfMaxHeel = 0;          ///< snap roll: signed peak φ and its time after execute
  double depthChange = 0, maxDepthExcursion = 0;  ///< z_end − z0, max |z − z0| [m]
  double steadyPitch = 0, maxPitch = 0;           ///< [rad]
  bool steady = false;                            ///< r varied < 1 % over the last revolution
};

struct ManeuverResult {
  eom::SimulationResult simulation;
  std::vector<std::string> warnings;
  LossOfControl lossOfControl;
};

/// The first sample of a run outside the envelope.
LossOfControl lossOfControl(const eom::SimulationResult& sim, double length, const ControlEnvelope& envelope);

struct TurningCircleResult : ManeuverResult {
  TurningCircleMetrics metrics;
};
/// Turning circle: straight approach at U0, rudder to δr at t = approachTime.
TurningCircleResult turningCircle(const eom::VehicleModel& model, double rudder, const ManeuverOptions& options);

/// Zig-zag δ/ψ (horizontal: rudder, heading) or δs/θ (vertical: stern planes, pitch).
enum class ZigzagPlane { Horizontal, Vertical };
struct ZigzagMetrics {
  ZigzagPlane plane = ZigzagPlane::Horizontal;
  double deflection = 0, switchAngle = 0;    ///< [rad]
  std::vector<double> executeTimes;          ///< 1st, 2nd, ... execute after the approach [s]
  std::vector<double> overshootAngles;       ///< 1st, 2nd, ... [rad] beyond the switch angle
  std::vector<double> overshootTimes;        ///< time from the execute before it to the peak [s]
  std::optional<double> initialTurningTime;  ///< t_a: 1st execute to the first switch [s]
  std::optional<double> period;              ///< between the 1st and 3rd executes [s]
  std::vector<double> depthOvershoots;       ///< vertical: depth change past each reversal peak [m]
};
struct ZigzagResult : ManeuverResult {
  ZigzagMetrics metrics;
};
ZigzagResult zigzag(const eom::VehicleModel& model, ZigzagPlane plane, double deflection, double switchAngle,
                    int executes, const ManeuverOptions& options);

/// What a maneuver says about straight-line stability: a verdict only when the runs settled
/// (judged on the yaw rate's own change, so in the vehicle's time scale L/U, not in seconds).
enum class Verdict {
  Stable,
  Unstable,
  Undetermined,  ///< the runs had not settled by their end (lengthen them), or an integration failed
};
inline constexpr EnumName<Verdict> kVerdictNames[] = {
    {Verdict::Stable, "stable"}, {Verdict::Unstable, "unstable"}, {Verdict::Undetermined, "undetermined"}};

/// Pull-out: steady turn at ±δr for `turnTime`, rudder to zero for `releaseTime`.
struct PullOutMetrics {
  double rudder = 0;
  double yawRateBefore[2] = {0, 0};    ///< steady r before release, from +δr and −δr starts [rad/s]
  double residualYawRate[2] = {0, 0};  ///< mean r over the last 10 % after release [rad/s]
  /// Stable: both residuals below 1 % of the turn's rate. Unstable: a residual of at least that
  /// which has stopped changing (its mean over the last 10 % of the release within 2 % of the 10 %
  /// before). Otherwise undetermined: the yaw rate is still decaying (the release lasted
  /// `releaseTimePrime` = t U/L; lengthen it) — or an integration failed.
  Verdict verdict = Verdict::Undetermined;
  bool stable = false;          ///< verdict == Stable
  double releaseTimePrime = 0;  ///< release time × U / L [-]
};
struct PullOutResult {
  PullOutMetrics metrics;
  eom::SimulationResult simulation[2];
  LossOfControl lossOfControl;  ///< of either run (then no verdict)
};
PullOutResult pullOut(const eom::VehicleModel& model, double rudder, double turnTime, double releaseTime,
                      const ManeuverOptions& options);

/// Dieudonné spiral: rudder stepped from +δmax to −δmax and back, held `holdTime` at each
/// angle; the steady yaw rate of each hold, on the down and up branches.
struct SpiralPoint {
  double rudder = 0;        ///< [rad]
  double yawRate = 0;       ///< mean r over the last 25 % of the hold [rad/s]
  double yawRatePrime = 0;  ///< r L / U
  double speed = 0;         ///< [m/s]
  int branch = 0;           ///< -1 going down (from +δmax), +1 going up
  bool steady = false;      ///< the yaw rate had settled by the end of the hold (SpiralResult::settled)
};
struct SpiralResult {
  std::vector<SpiralPoint> points;
  double loopWidth = 0;     ///< rudder range over which the two branches differ in sign of r [rad]
  bool hysteresis = false;  ///< a loop exists (directional instability)
  /// Every hold reached its steady yaw rate: r′ over the last eighth of the hold within 0.005 of
  /// the eighth before. Without that the loop (or its absence) says nothing: the verdict is then
  /// undetermined (lengthen the hold; `holdTimePrime` = hold × U / L).
  bool settled = false;
  double holdTimePrime = 0;
  Verdict verdict = Verdict::Undetermined;
  eom::SimulationResult simulation;
  LossOfControl lossOfControl;  ///< (then no verdict)
};
SpiralResult spiral(const eom::VehicleModel& model, double maxRudder, double step, double holdTime,
                    const ManeuverOptions& options);

/// Speed U = sqrt(u^2+v^2+w^2) and drift β = atan2(-v, u) of a state.
double speedOf(const eom::StateVector& x);
double driftOf(const eom::StateVector& x);

}  // namespace manta::maneuvers
