// Time integration of the equations of motion with SUNDIALS CVODE (spec §3.2).
//
// Options -> validation -> Summary: IntegratorOptions::validate() names the bad field;
// SimulationResult carries a status with the reason the run ended, CVODE's own flag
// text when it failed, and the integrator statistics.
#pragma once

#include <memory>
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

struct SimulationResult {
  std::vector<Sample> samples;  ///< at the fixed output interval (and the final time)
  std::vector<EventRecord> events;
  SimulationStatus status;
  IntegratorStats stats;
};

/// Integrates from (t0, x0) to tEnd, sampling every `sampleInterval` seconds.
SimulationResult simulate(const VehicleModel& model, Controller& controller, const StateVector& x0, double t0,
                          double tEnd, double sampleInterval, const IntegratorOptions& options = {});

/// Straight, level flight at speed U [m/s] with actuators at zero: the usual initial state.
StateVector straightAhead(double U);

}  // namespace manta::eom
