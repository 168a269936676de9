// The maneuvers with forward sensitivities, and the pieces of their metrics that the
// sensitivity code re-evaluates (private to manta_maneuvers).
#pragma once

#include <vector>

#include "manta/maneuvers/maneuvers.hpp"

namespace manta::maneuvers::detail {

TurningCircleResult turningCircle(const eom::VehicleModel& model, double rudder, const ManeuverOptions& options,
                                  const eom::SensitivityOptions* sensitivity);
ZigzagResult zigzag(const eom::VehicleModel& model, ZigzagPlane plane, double deflection, double switchAngle,
                    int executes, const ManeuverOptions& options, const eom::SensitivityOptions* sensitivity);

/// First sample of the steady window: the last revolution, or the last quarter of the run.
std::size_t steadyWindowBegin(const std::vector<eom::Sample>& samples, double executeTime);
/// The steady-turn metrics over samples [begin, end): yaw rate, drift, speed ratio, heel, pitch,
/// steady diameter, steadiness.
void steadyTurnMetrics(const std::vector<eom::Sample>& samples, std::size_t begin, double length, double speed,
                       TurningCircleMetrics& m);

}  // namespace manta::maneuvers::detail
