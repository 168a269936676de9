// Linear stability of straight flight (spec §4.1–4.3): the classical indices G_h, G_v,
// lever arms and neutral points, characteristic roots, the vertical-plane critical
// speed with BG and the stern-plane reversal speed; and the eigenvalues of the full
// linearised 6-DoF model.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <vector>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/eom/vehicle_model.hpp"

namespace manta::maneuvers {

/// Sway–yaw plane, prime system, roll decoupled (spec §4.1).
struct HorizontalStability {
  double A = 0, B = 0, C = 0;     ///< A s'^2 + B s' + C = 0
  double Gh = 0;                  ///< 1 - N'v (Y'r - m') / [Y'v (N'r - m'x'G)]; > 0 stable
  double leverSway = 0;           ///< l'_v = N'v / Y'v (sway neutral point, + forward of the origin) [-]
  double leverYaw = 0;            ///< l'_r = (N'r - m'x'G) / (Y'r - m') [-]
  std::complex<double> roots[2];  ///< s' (nondimensional time t U / L)
  bool stable = false;            ///< B > 0 and C > 0
  double rPerRudder = 0;          ///< linear steady turn r'/δr [1/rad]
  double vPerRudder = 0;          ///< linear steady turn v'/δr [1/rad]
};

/// Heave–pitch plane with BG at speed U (spec §4.2).
struct VerticalStability {
  double a3 = 0, a2 = 0, a1 = 0, a0 = 0;  ///< characteristic cubic at speed U
  double Gv = 0;                          ///< 1 - M'w (Z'q + m') / [Z'w (M'q - m'x'G)]
  double leverHeave = 0;                  ///< l'_w = -M'w / Z'w (vertical neutral point, + forward) [-]
  double leverPitch = 0;                  ///< l'_q = -(M'q - m'x'G) / (Z'q + m') [-]
  double Mtheta = 0;                      ///< M'_θ = -(zG W - zB B) / ((rho/2) L^3 U^2) [-]
  std::complex<double> roots[3];
  bool stable = false;  ///< Routh–Hurwitz at this speed
  /// U* below which BG keeps the plane stable by the full Routh–Hurwitz conditions (a1 > 0, a0 > 0
  /// and the oscillatory one a2 a1 > a3 a0), above which it is unstable [m/s]; empty when no such
  /// upper limit exists.
  std::optional<double> criticalSpeed;
  /// The static limit alone (a1 = 0; the classical U* formula, only when the hydrodynamic a1 < 0) [m/s].
  std::optional<double> staticCriticalSpeed;
  /// The lowest stable speed when the plane is stable only above it [m/s].
  std::optional<double> minimumStableSpeed;
  bool stableAtSomeSpeed = false;       ///< BG makes the plane stable in some range of speeds
  std::optional<double> reversalSpeed;  ///< stern-plane reversal speed U_c [m/s]
  double speed = 0;                     ///< U used [m/s]
};

HorizontalStability horizontalStability(const coefficients::CoefficientSet& set);
VerticalStability verticalStability(const coefficients::CoefficientSet& set, double U);

/// Linear steady turn of spec §4.1 at rudder δr [rad]: r', v', D/L, drift β = atan(-v').
struct LinearSteadyTurn {
  double rPrime = 0, vPrime = 0, diameterOverLength = 0, driftAngle = 0;
};
LinearSteadyTurn linearSteadyTurn(const coefficients::CoefficientSet& set, double rudder);

/// Eigenvalues of the full model linearised about straight level flight at speed U,
/// states (u, v, w, p, q, r, phi, theta); position and heading are ignorable.
struct LinearisedModel {
  double speed = 0;
  Eigen::Matrix<double, 8, 8> A;                       ///< d(state)/dt Jacobian [SI]
  std::vector<std::complex<double>> eigenvalues;       ///< [1/s]
  std::vector<std::complex<double>> eigenvaluesPrime;  ///< × L/U [-]
  /// Share of each eigenvector in the horizontal (v, r) and vertical (w, q, theta) states.
  std::vector<double> horizontalShare, verticalShare;
};
LinearisedModel linearise(const eom::VehicleModel& model, double U);

}  // namespace manta::maneuvers
