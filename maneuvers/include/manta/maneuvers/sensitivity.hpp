// Which coefficient matters (issue 17, item 3): derivatives of the maneuvering metrics and the
// stability indices with respect to prime coefficients of the set.
//
// Maneuver metrics: forward sensitivities of the whole run (CVODES, eom/simulator.hpp), with the
// event times differentiated by the implicit function theorem, so that a metric read at a heading
// change (advance, transfer, tactical diameter) or at a rudder reversal (zig-zag overshoots) moves
// with its event. Stability indices: exact derivatives of the closed forms of spec §4.1–4.2
// (forward-mode automatic differentiation of the same formulas), the critical speed through the
// Routh–Hurwitz condition that sets it.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "manta/maneuvers/maneuvers.hpp"

namespace manta::maneuvers {

/// d(metric)/dc' for a set of metrics and coefficients.
struct MetricSensitivities {
  std::vector<std::string> coefficients;  ///< keys (terms.hpp), columns
  std::vector<std::string> metrics;       ///< names, rows (e.g. "tactical_diameter")
  std::vector<std::string> units;         ///< the metric's unit (m, s, rad, -)
  Eigen::VectorXd value;                  ///< the metrics
  Eigen::MatrixXd derivative;             ///< d metric_i / d c'_j [metric unit per unit c']
  /// Row of a metric by name; -1 when absent.
  int row(const std::string& metric) const;
};

/// Turning-circle metrics: advance, transfer, tactical_diameter, time_to_90, time_to_180 (when
/// reached), steady_diameter, steady_yaw_rate, drift_angle, speed_ratio, steady_heel.
MetricSensitivities turningCircleSensitivities(const eom::VehicleModel& model, double rudder,
                                               const ManeuverOptions& options,
                                               const std::vector<std::string>& coefficients,
                                               TurningCircleResult* result = nullptr);

/// Zig-zag metrics: overshoot_k and overshoot_time_k (k = 1, 2, …), execute_k (the reversal
/// times), initial_turning_time and period when reached.
MetricSensitivities zigzagSensitivities(const eom::VehicleModel& model, ZigzagPlane plane, double deflection,
                                        double switchAngle, int executes, const ManeuverOptions& options,
                                        const std::vector<std::string>& coefficients, ZigzagResult* result = nullptr);

/// Stability indices G_h, G_v, the linear steady-turn r'/δr, and (when it exists at speed U) the
/// vertical critical speed U*; exact derivatives with respect to the coefficients.
MetricSensitivities stabilitySensitivities(const coefficients::CoefficientSet& set, double speed,
                                           const std::vector<std::string>& coefficients);

}  // namespace manta::maneuvers
