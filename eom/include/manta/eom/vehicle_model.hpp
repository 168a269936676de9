// The Feldman-form 6-DoF equations of motion (spec §2–§3): the constant vehicle model,
// its workspace, the state layout and the right-hand side.
//
// Frames: E = earth (NED, z down), B = body (x forward, y starboard, z down) with origin
// at the coefficient set's moment origin. All quantities SI; angles in radians.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "manta/coefficients/coefficient_set.hpp"

namespace manta::eom {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Layout of the ODE state vector.
///   [0..5]   u v w p q r        body velocities of the origin [m/s, rad/s]
///   [6..8]   x0 y0 z0           origin position in earth axes (NED) [m]
///   [9..11]  phi theta psi      Euler angles, z-y-x order (spec §1.4) [rad]
///   [12..14] dr ds db           actuator (control-surface) deflections [rad]
namespace idx {
inline constexpr int u = 0, v = 1, w = 2, p = 3, q = 4, r = 5;
inline constexpr int x0 = 6, y0 = 7, z0 = 8, phi = 9, theta = 10, psi = 11;
inline constexpr int dr = 12, ds = 13, db = 14;
inline constexpr int count = 15;
}  // namespace idx

using StateVector = Eigen::Matrix<double, idx::count, 1>;

/// Commands over time: demanded deflections and the command speed u_c (spec §2.7 item 7).
struct Commands {
  double rudder = 0;        ///< δr demanded [rad], + trailing edge to port
  double sternPlanes = 0;   ///< δs demanded [rad], + trailing edge down
  double bowPlanes = 0;     ///< δb demanded [rad], + trailing edge down
  double commandSpeed = 0;  ///< u_c [m/s]: the steady straight-ahead speed of the propulsion setting
  /// The demands are the deflections themselves (a trial's recorded angles, issue 20): the forces
  /// take them in place of the actuator states, which are then held (their kinks at every record
  /// sample would only cost integration steps). Off: the actuator model (lag, rate and angle limits).
  bool prescribed = false;
};

/// Forces and moments about the origin, body axes, by source [N, N m].
struct ForceBreakdown {
  Vector6 hydrodynamic = Vector6::Zero();  ///< coefficient terms (not acceleration terms)
  Vector6 crossFlow = Vector6::Zero();
  Vector6 hydrostatic = Vector6::Zero();
  Vector6 propulsion = Vector6::Zero();
  Vector6 rigidBody = Vector6::Zero();  ///< Coriolis/centripetal terms moved to the right (spec §3.1)
  Vector6 total() const { return hydrodynamic + crossFlow + hydrostatic + propulsion - rigidBody; }
};

/// Constant description of a vehicle, built once from a coefficient set (Model of the
/// Model/Data split). Read-only after construction; share it between threads.
class VehicleModel {
 public:
  explicit VehicleModel(const coefficients::CoefficientSet& set);

  const coefficients::CoefficientSet& set() const { return set_; }
  double rho() const { return set_.reference.rho; }
  double length() const { return set_.reference.length; }
  double mass() const { return set_.mass.mass; }

  /// M_RB + M_A [SI], constant for constant coefficients (spec §3.1).
  const Matrix6& massMatrix() const { return massMatrix_; }
  const Matrix6& massMatrixInverse() const { return massInverse_; }
  const Matrix6& rigidBodyMassMatrix() const { return rigidMass_; }
  const Matrix6& addedMassMatrix() const { return addedMass_; }
  /// Inertia tensor about the origin [kg m^2].
  const Eigen::Matrix3d& inertia() const { return inertia_; }
  const Eigen::Vector3d& rG() const { return rG_; }
  const Eigen::Vector3d& rB() const { return rB_; }

  /// Keys of the model's standard terms that the set does not give (zero in the model).
  const std::vector<std::string>& missingCoefficients() const { return missing_; }
  /// Deflection limits [rad]; a surface the vehicle lacks has limit 0.
  double maxRudder() const { return maxDefl_[0]; }
  double maxSternPlanes() const { return maxDefl_[1]; }
  double maxBowPlanes() const { return maxDefl_[2]; }

  /// Internal compiled form of the terms (public for the workspace-free hot loop).
  struct ActiveTerm {
    double k;      // (rho/2) L^n * coefficient'
    int equation;  // 0..5
    int factorCount;
    std::array<std::uint8_t, 5> f;  // Var indices
  };
  struct Strip {
    double x, dx, cdyH, cdzB;
  };
  struct Actuator {
    double max, rate, tau;  // rate = +inf when unlimited; max = 0 when absent
  };
  const std::vector<ActiveTerm>& activeTerms() const { return terms_; }
  const std::vector<Strip>& strips() const { return strips_; }
  const std::array<Actuator, 3>& actuators() const { return act_; }

 private:
  coefficients::CoefficientSet set_;
  Matrix6 rigidMass_, addedMass_, massMatrix_, massInverse_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d rG_, rB_;
  std::vector<ActiveTerm> terms_;
  std::vector<Strip> strips_;
  std::array<Actuator, 3> act_{};
  std::array<double, 3> maxDefl_{};
  std::vector<std::string> missing_;
};

/// Scratch space and last-evaluation diagnostics (Data of the Model/Data split).
struct Workspace {
  ForceBreakdown forces;  ///< filled by stateDerivative
  long rhsEvaluations = 0;
};

/// Propulsion-ratio factor for the "...eta" terms: (u_c/u - 1), or epsilon(n) for the
/// NPS model; guarded for u -> 0 (spec §3.2 item 5).
double propulsionFactor(const VehicleModel& model, double u, double commandSpeed);

/// Evaluates d(state)/dt. Fills ws.forces. Does not allocate.
void stateDerivative(const VehicleModel& model, Workspace& ws, const double* x, const Commands& cmd, double* xdot);

/// Body forces and moments about the origin for a given state (no acceleration terms);
/// ws.forces holds the breakdown.
Vector6 externalForces(const VehicleModel& model, Workspace& ws, const double* x, const Commands& cmd);

/// A prime coefficient of the set as a parameter of the equations of motion (forward
/// sensitivities, simulator.hpp): which term it is and its (rho/2) L^n.
class CoefficientParameter {
 public:
  /// Throws std::invalid_argument for a key that is not a term (terms.hpp). A term the set does
  /// not give is a parameter at zero.
  CoefficientParameter(const VehicleModel& model, const std::string& key);
  const std::string& key() const { return key_; }
  int termIndex() const { return term_; }
  double dimensionalFactor() const { return factor_; }
  bool entersThrust() const { return propulsionXuu_; }

 private:
  std::string key_;
  int term_ = -1;
  double factor_ = 0;
  bool propulsionXuu_ = false;
};

/// d(state derivative)/dc' at state x with commands cmd, where xdot = f(x) (stateDerivative):
/// exact, since the forces are linear in every non-acceleration coefficient and the added
/// masses enter only through M^-1. Only the six accelerations are nonzero.
void coefficientDerivative(const VehicleModel& model, const CoefficientParameter& c, const double* x,
                           const Commands& cmd, const double* xdot, double* dxdot);

/// Non-acceleration rigid-body terms C(ν) of spec §2.1 (Newton–Euler, general origin).
Vector6 rigidBodyCoriolis(double m, const Eigen::Vector3d& rG, const Eigen::Matrix3d& I_O, const Vector6& nu);

/// Hydrostatic forces of spec §2.3 for roll phi and pitch theta [rad].
Vector6 hydrostaticForces(double W, double B, const Eigen::Vector3d& rG, const Eigen::Vector3d& rB, double phi,
                          double theta);

/// Earth-frame rates of position and Euler angles (spec §1.4).
void kinematics(const double* nu, const double* euler, double* posDot, double* eulerDot);

}  // namespace manta::eom
