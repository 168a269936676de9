// Time integration of the equations of motion with SUNDIALS CVODE (spec §3.2).
//
// Options -> validation -> Summary: IntegratorOptions::validate() names the bad field;
// SimulationResult carries a status with the reason the run ended, CVODE's own flag
// text when it failed, and the integrator statistics.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "manta/common/enum_names.hpp"
#include "manta/eom/vehicle_model.hpp"

namespace manta::eom {

enum class IntegrationMethod { BDF, Adams };
/// The names in case files and on the command line (--method bdf|adams).
inline constexpr EnumName<IntegrationMethod> kIntegrationMethodNames[] = {{IntegrationMethod::BDF, "bdf"},
                                                                          {IntegrationMethod::Adams, "adams"}};
std::string toString(IntegrationMethod m);
std::optional<IntegrationMethod> integrationMethodFromString(const std::string& s);

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::BDF;  ///< BDF + dense direct solver, or Adams + fixed point
  double relativeTolerance = 1e-7;                    ///< CVODE reltol [-]
  double absoluteTolerance = 1e-8;                    ///< CVODE abstol, scaled per state (see simulator.cpp)
  double maxStep = 0;                                 ///< [s]; 0 = unlimited
  long maxSteps = 200000;                             ///< per output interval
  /// Throws std::invalid_argument naming the field and the rule.
  void validate() const;
};

/// A maneuver drives the run: it gives commands, declares event functions for CVODE's
/// root finder, and reacts to events (switch the rudder, stop). Commands may depend on
/// the state (feedback) but must be continuous between events.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual Commands commands(double t, const double* x) const = 0;
  virtual int eventCount() const { return 0; }
  /// g[i](t, x); an event fires where g[i] changes sign.
  virtual void eventFunctions(double /*t*/, const double* /*x*/, double* /*g*/) const {}
  /// Continue: the commands may jump here (the integrator restarts its history at the event);
  /// Unchanged: the commands are the same smooth function on both sides (an event that only
  /// marks a time, e.g. a heading reached), so the integration goes on without a restart;
  /// Stop: end the simulation.
  enum class Action { Continue, Stop, Unchanged };
  /// Called at an event; `fired[i]` is nonzero (its sign the crossing direction) for the
  /// functions that crossed. May change the controller's mode.
  virtual Action onEvent(double /*t*/, const double* /*x*/, const int* /*fired*/) { return Action::Continue; }
};

struct Sample {
  double t = 0;
  StateVector x;
  Commands cmd;
};

struct EventRecord {
  double t = 0;
  int index = 0;      ///< event function index
  int direction = 0;  ///< +1 rising, -1 falling
  StateVector x;
};

struct IntegratorStats {
  long steps = 0, rhsEvaluations = 0, jacobianEvaluations = 0, errorTestFailures = 0, nonlinearIterations = 0,
       nonlinearFailures = 0, rootEvaluations = 0, reinitialisations = 0;
  double lastStep = 0;
};

struct SimulationStatus {
  enum class Reason { ReachedEnd, StoppedByController, IntegratorFailure };
  Reason reason = Reason::ReachedEnd;
  double timeReached = 0;
  std::string message;
  bool ok() const { return reason != Reason::IntegratorFailure; }
};

/// Forward sensitivities of a run with respect to prime coefficients of the set (CVODES,
/// staggered corrector; issue 17). The sensitivity equations ṡ = (∂f/∂x) s + ∂f/∂c' take ∂f/∂c'
/// exactly (coefficientDerivative) and (∂f/∂x) s as a forward difference along s (steps of 1e-7
/// of the states, both truncation and round-off near 1e-7 relative). The horizontal
/// position's sensitivities are the quadrature of the linearised kinematics over the dense output,
/// like the position itself. At an event that switches the commands (Action::Continue), the
/// sensitivities jump by (f⁻ − f⁺) dt_e/dc' (the event time moves with the coefficients).
struct SensitivityOptions {
  std::vector<std::string> coefficients;  ///< keys (terms.hpp)
  /// Include the sensitivities in the local error test. Off by default: the steps the states
  /// need already give the metrics' derivatives within 0.1 % of central differences of whole
  /// runs at the default tolerances (tests/maneuvers/sensitivity_test.cpp), at 2/3 of the cost.
  bool errorControl = false;
  /// The samples before this time [s] get no sensitivities (an empty matrix): a metric read
  /// from the end of a run (a steady turn) needs only the last ones, and a long run's thousands of
  /// matrices cost more than the sensitivities themselves.
  double samplesFrom = -std::numeric_limits<double>::infinity();
  /// Also the sensitivities to the initial values of these states (idx:: indices of the integrated
  /// states: not x0, y0, whose sensitivities are the identity and the integral of the others'):
  /// multiple shooting's ∂x(t)/∂x(t0) (issue 20). Their columns follow the coefficients'.
  std::vector<int> initialStates;
};

using SensitivityMatrix = Eigen::Matrix<double, idx::count, Eigen::Dynamic>;

struct TrajectorySensitivities {
  std::vector<std::string> coefficients;
  std::vector<int> initialStates;  ///< the columns after the coefficients'
  /// ∂x/∂c' at each sample time (columns: coefficients); empty before SensitivityOptions::samplesFrom.
  std::vector<SensitivityMatrix> samples;
  /// At each event: the total derivative of the event state, dx(t_e)/dc' = ∂x/∂c' + ẋ dt_e/dc'
  /// (ẋ before the event), and of the event time.
  std::vector<SensitivityMatrix> events;
  std::vector<Eigen::RowVectorXd> eventTimes;
};

struct SimulationResult {
  std::vector<Sample> samples;  ///< at the fixed output interval (and the final time)
  std::vector<EventRecord> events;
  SimulationStatus status;
  IntegratorStats stats;
  std::optional<TrajectorySensitivities> sensitivities;  ///< when requested
};

/// Integrates from (t0, x0) to tEnd, sampling every `sampleInterval` seconds.
/// With `sensitivity`, also the forward sensitivities (the initial state is taken independent
/// of the coefficients).
SimulationResult simulate(const VehicleModel& model, Controller& controller, const StateVector& x0, double t0,
                          double tEnd, double sampleInterval, const IntegratorOptions& options = {},
                          const SensitivityOptions* sensitivity = nullptr);

/// The same with the samples at the given times (strictly increasing; times.front() is the
/// initial time, times.back() the final one): a recorded trial's own sample times.
SimulationResult simulate(const VehicleModel& model, Controller& controller, const StateVector& x0,
                          const std::vector<double>& times, const IntegratorOptions& options = {},
                          const SensitivityOptions* sensitivity = nullptr);

/// Straight, level flight at speed U [m/s] with actuators at zero: the usual initial state.
StateVector straightAhead(double U);

}  // namespace manta::eom
