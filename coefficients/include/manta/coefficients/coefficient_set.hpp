// A coefficient set: everything the simulator needs to know about one vehicle, in the
// prime system of spec §2.2 with its reference quantities recorded (spec §2.7).
//
// File format: JSON "manta.coefficient_set" version 1 (docs/coefficients.md). Reading
// validates every key and value; an error names the file, the JSON key and the reason.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "manta/common/enum_names.hpp"
#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"

namespace manta::coefficients {

/// Reference quantities of the prime system.
struct Reference {
  double rho = 1025.0;           ///< water density [kg/m^3]
  double g = 9.80665;            ///< gravity [m/s^2]
  double length = 1.0;           ///< reference length L [m]
  std::string lengthName = "L";  ///< which length L is (L_BP, L_OA, ...)
  double originAftOfNose = 0.0;  ///< body origin, distance aft of the nose [m]
  double speed = 1.0;            ///< speed the coefficients were derived at [m/s]
  std::string source;
};

/// Inertia tensor components about the body origin [kg m^2]; products defined positive
/// (Ixy = ∫ x y dm), so the tensor is [[Ixx,-Ixy,-Ixz],[-Ixy,Iyy,-Iyz],[-Ixz,-Iyz,Izz]].
struct Inertia {
  double Ixx = 0, Iyy = 0, Izz = 0, Ixy = 0, Ixz = 0, Iyz = 0;
};

struct MassProperties {
  double mass = 0;             ///< [kg]
  double weight = 0;           ///< W [N]
  double buoyancy = 0;         ///< B [N]
  std::array<double, 3> cg{};  ///< (x_G, y_G, z_G) from the origin, body axes [m]
  std::array<double, 3> cb{};  ///< (x_B, y_B, z_B) from the origin, body axes [m]
  Inertia inertia;             ///< about the origin [kg m^2]
  std::string source;
};

/// One coefficient value with optional standard error and source.
struct Coefficient {
  double value = 0;
  std::optional<double> stderr_;
  std::string source;
  /// Discretisation uncertainty U_num of the value (grid_convergence.hpp), in the value's units,
  /// and how it was obtained (the convergence type, order, safety factor, meshes).
  std::optional<double> uNum;
  std::string uNumMethod;
  /// Covariance of the fit's estimate with every coefficient of the same fit (itself included:
  /// the variance), prime units; empty when the value did not come from a fit.
  std::map<std::string, double> covariance;
};

/// One hull cross-flow strip (spec §2.5), midpoint rule.
struct CrossFlowStrip {
  double x = 0;    ///< strip centre from the origin, + forward [m]
  double dx = 0;   ///< strip width [m]
  double h = 0;    ///< local height seen by sway [m]
  double b = 0;    ///< local breadth seen by heave [m]
  double Cdy = 0;  ///< 2-D cross-flow drag coefficient, sway [-]
  double Cdz = 0;  ///< 2-D cross-flow drag coefficient, heave [-]
};

enum class PropulsionModel { CommandSpeed, NpsEpsilon };
/// The names in set files (propulsion.model).
inline constexpr EnumName<PropulsionModel> kPropulsionModelNames[] = {{PropulsionModel::CommandSpeed, "command_speed"},
                                                                      {PropulsionModel::NpsEpsilon, "nps_epsilon"}};
std::string toString(PropulsionModel m);
std::optional<PropulsionModel> propulsionModelFromString(const std::string& s);

/// Propulsion constants (spec §2.7 item 7 and §2.6).
struct Propulsion {
  PropulsionModel model = PropulsionModel::CommandSpeed;
  // Command-speed model: X_prop = (rho/2) L^2 (a u^2 + b u u_c + c u_c^2). When c is
  // absent, c = -Xuu - a - b so that thrust balances resistance at u = u_c.
  double a = 0, b = 0;
  std::optional<double> c;
  // NPS AUV II epsilon model (spec §2.6).
  double Cd0 = 0.00385;
  double speedPerRate = 0.012;  ///< u at eta_p = 1 per unit shaft speed [m/rad]
  double thrustCoeff = 0.008;   ///< C_t = thrustCoeff L^2 eta_p|eta_p| / 2
};

/// Limits of one control surface.
struct ControlSurface {
  double maxDeflection = 0.5235987755982988;  ///< [rad]
  std::optional<double> maxRate;              ///< [rad/s]; empty = no rate limit
  double timeConstant = 0.1;                  ///< actuator lag [s]
};

/// A labelled estimate that fills a gap in published data (never silent).
struct Estimate {
  std::string key;
  double value = 0;
  std::string method;
  std::string citation;
};

/// The constant description of a vehicle's hydrodynamics and mass properties.
struct CoefficientSet {
  std::string vehicleName;
  std::string configuration;
  std::string description;
  Reference reference;
  MassProperties mass;
  std::map<std::string, Coefficient> coefficients;  ///< nondimensional, keys from terms.hpp
  std::vector<CrossFlowStrip> strips;
  std::string stripsSource;
  Propulsion propulsion;
  std::optional<ControlSurface> rudder, sternPlanes, bowPlanes;
  std::vector<Estimate> estimates;
  std::vector<std::string> notes;
  std::string sourceFile;  ///< where it was read from (for messages)

  /// Coefficient value, 0 when absent.
  double get(const std::string& key) const;
  bool has(const std::string& key) const { return coefficients.count(key) != 0; }
  void set(const std::string& key, double value, const std::string& source = {});

  /// Nondimensional mass m' = m / ((rho/2) L^3).
  double massPrime() const;

  /// Throws InputError naming the field when the set is unphysical.
  void validate() const;
};

/// Reads and validates a set. Throws InputError.
CoefficientSet readCoefficientSet(const std::filesystem::path& file);
/// Parses from a JSON string; `file` is only used in messages.
CoefficientSet parseCoefficientSet(const std::string& json, const std::string& file);
/// Serialises to JSON text (round-trips through parseCoefficientSet).
std::string toJson(const CoefficientSet& set);
/// Writes atomically (temporary file + rename).
void writeCoefficientSet(const CoefficientSet& set, const std::filesystem::path& file);

}  // namespace manta::coefficients
