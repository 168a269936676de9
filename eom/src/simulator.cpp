#include "manta/eom/simulator.hpp"

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace manta::eom {

std::string toString(IntegrationMethod m) { return std::string(enumName(kIntegrationMethodNames, m)); }

std::optional<IntegrationMethod> integrationMethodFromString(const std::string& s) {
  return enumFromName(kIntegrationMethodNames, s);
}

void IntegratorOptions::validate() const {
  if (!(relativeTolerance > 0 && relativeTolerance < 1))
    throw std::invalid_argument("integrator.rtol: must be in (0, 1), got " + std::to_string(relativeTolerance));
  if (!(absoluteTolerance > 0))
    throw std::invalid_argument("integrator.atol: must be positive, got " + std::to_string(absoluteTolerance));
  if (maxStep < 0) throw std::invalid_argument("integrator.max_step: must not be negative");
  if (maxSteps <= 0) throw std::invalid_argument("integrator.max_steps: must be positive");
}

StateVector straightAhead(double U) {
  StateVector x = StateVector::Zero();
  x[idx::u] = U;
  return x;
}

namespace {

// RAII owners for the SUNDIALS objects (kept out of the public header).
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, abstol = nullptr, quad = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  void* mem = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (NLS) SUNNonlinSolFree(NLS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (abstol) N_VDestroy(abstol);
    if (quad) N_VDestroy(quad);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// The horizontal position (x0, y0) never feeds back into the dynamics (deep, still
// water), so it is integrated as a CVODE quadrature outside the error test: the step is
// set by the dynamics, and the position inherits the accuracy of the same BDF/Adams
// formula. Controllers and event functions see x0 = y0 = NaN and must not use them.
constexpr int kOde = idx::count - 2;
constexpr double kPositionToleranceFactor = 10;
constexpr int kOdeToState[kOde] = {idx::u,   idx::v,     idx::w,   idx::p,  idx::q,  idx::r, idx::z0,
                                   idx::phi, idx::theta, idx::psi, idx::dr, idx::ds, idx::db};

void toState(const double* y, const double* quad, StateVector& x) {
  for (int i = 0; i < kOde; ++i) x[kOdeToState[i]] = y[i];
  x[idx::x0] = quad ? quad[0] : std::numeric_limits<double>::quiet_NaN();
  x[idx::y0] = quad ? quad[1] : std::numeric_limits<double>::quiet_NaN();
}

struct UserData {
  const VehicleModel* model;
  Controller* controller;
  Workspace ws;
  StateVector x, xdot;
};

void fullDerivative(sunrealtype t, N_Vector y, UserData* d) {
  toState(N_VGetArrayPointer(y), nullptr, d->x);
  const Commands cmd = d->controller->commands(t, d->x.data());
  stateDerivative(*d->model, d->ws, d->x.data(), cmd, d->xdot.data());
}

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<UserData*>(user);
  const double* yy = N_VGetArrayPointer(y);
  if (std::abs(std::cos(yy[8])) < 1e-6) return -1;  // Euler singularity at theta = ±90° (spec §1.4)
  fullDerivative(t, y, d);
  double* out = N_VGetArrayPointer(ydot);
  for (int i = 0; i < kOde; ++i) out[i] = d->xdot[kOdeToState[i]];
  return 0;
}

// The horizontal position needs only the kinematics (spec §1.4), not the hydrodynamic model:
// CVODE calls this once per step and stage, as often as the dynamics.
int quadratureRhs(sunrealtype /*t*/, N_Vector y, N_Vector qdot, void* user) {
  auto* d = static_cast<UserData*>(user);
  toState(N_VGetArrayPointer(y), nullptr, d->x);
  double posDot[3], eulerDot[3];
  kinematics(d->x.data(), d->x.data() + idx::phi, posDot, eulerDot);
  double* out = N_VGetArrayPointer(qdot);
  out[0] = posDot[0];
  out[1] = posDot[1];
  return 0;
}

int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* d = static_cast<UserData*>(user);
  toState(N_VGetArrayPointer(y), nullptr, d->x);
  d->controller->eventFunctions(t, d->x.data(), g);
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) {
    char* name = CVodeGetReturnFlagName(flag);  // allocated by SUNDIALS, freed by the caller
    const std::string message = std::string("CVODE ") + what + " failed: " + (name ? name : "?");
    std::free(name);
    throw std::runtime_error(message);
  }
}

}  // namespace

SimulationResult simulate(const VehicleModel& model, Controller& controller, const StateVector& x0, double t0,
                          double tEnd, double sampleInterval, const IntegratorOptions& options) {
  options.validate();
  if (!(sampleInterval > 0)) throw std::invalid_argument("output.sample_interval: must be positive");
  if (!(tEnd > t0)) throw std::invalid_argument("duration: must be positive");

  SimulationResult result;
  UserData data{&model, &controller, {}, StateVector::Zero(), StateVector::Zero()};
  Cvode cv;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  cv.y = N_VNew_Serial(kOde, cv.ctx);
  cv.abstol = N_VNew_Serial(kOde, cv.ctx);
  cv.quad = N_VNew_Serial(2, cv.ctx);
  // Fused vector operations: one call for CVODE's linear combinations of the history instead of
  // one per term (these 13-element vectors cost more in calls than in arithmetic).
  for (N_Vector v : {cv.y, cv.abstol, cv.quad}) check(N_VEnableFusedOps_Serial(v, SUNTRUE), "N_VEnableFusedOps");
  for (int i = 0; i < kOde; ++i) N_VGetArrayPointer(cv.y)[i] = x0[kOdeToState[i]];
  N_VGetArrayPointer(cv.quad)[0] = x0[idx::x0];
  N_VGetArrayPointer(cv.quad)[1] = x0[idx::y0];

  // Absolute tolerances per state kind: atol is for a velocity of order U; positions are
  // scaled by L, angles and rates by 1 (rad) and L/U.
  const double L = model.length(), U = std::max(1e-3, std::abs(x0[idx::u]));
  double* at = N_VGetArrayPointer(cv.abstol);
  for (int i = 0; i < kOde; ++i) {
    const int k = kOdeToState[i];
    at[i] = options.absoluteTolerance;
    if (k == idx::u || k == idx::v || k == idx::w) at[i] *= U;
    if (k == idx::p || k == idx::q || k == idx::r) at[i] *= U / L;
    if (k == idx::z0) at[i] *= L;
  }

  cv.mem = CVodeCreate(options.method == IntegrationMethod::BDF ? CV_BDF : CV_ADAMS, cv.ctx);
  if (!cv.mem) throw std::runtime_error("CVodeCreate failed");
  check(CVodeInit(cv.mem, rhs, t0, cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, &data), "CVodeSetUserData");
  check(CVodeSVtolerances(cv.mem, options.relativeTolerance, cv.abstol), "CVodeSVtolerances");
  check(CVodeQuadInit(cv.mem, quadratureRhs, cv.quad), "CVodeQuadInit");
  // The positions are in the error test, with the dynamics' tolerances (rtol, atol·L). Left
  // out, the steps of a steady turn grew to a large fraction of the turn's period and the track
  // wandered by hundreds of metres after a few minutes (found by the report's track figure)
  // while the dynamics stayed exact.
  check(CVodeSetQuadErrCon(cv.mem, SUNTRUE), "CVodeSetQuadErrCon");
  // Ten times the dynamics' tolerances: with the default rtol 1e-7 the SUBOFF 600 s turn takes
  // 1,957 steps instead of 2,749 (the positions' error test had set them), its metrics move by
  // less than 1e-7 relative and its track by millimetres over 2 km (a controller sampled every
  // 0.5 s, which restarts the integrator at each sample: 5 mm in 300 s; 100 times gave 4 cm).
  check(CVodeQuadSStolerances(cv.mem, kPositionToleranceFactor * options.relativeTolerance,
                              kPositionToleranceFactor * options.absoluteTolerance * L),
        "CVodeQuadSStolerances");
  check(CVodeSetMaxNumSteps(cv.mem, options.maxSteps), "CVodeSetMaxNumSteps");
  if (options.maxStep > 0) check(CVodeSetMaxStep(cv.mem, options.maxStep), "CVodeSetMaxStep");
  if (options.method == IntegrationMethod::BDF) {
    cv.A = SUNDenseMatrix(kOde, kOde, cv.ctx);
    cv.LS = SUNLinSol_Dense(cv.y, cv.A, cv.ctx);
    check(CVodeSetLinearSolver(cv.mem, cv.LS, cv.A), "CVodeSetLinearSolver");
    // Lightly damped modes (roll) lie outside the stability wedge of BDF orders 3-5;
    // CVODE's stability-limit detection lowers the order instead of shrinking the step.
    check(CVodeSetStabLimDet(cv.mem, SUNTRUE), "CVodeSetStabLimDet");
  } else {
    cv.NLS = SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx);
    check(CVodeSetNonlinearSolver(cv.mem, cv.NLS), "CVodeSetNonlinearSolver");
  }
  const int nEvents = controller.eventCount();
  if (nEvents > 0) check(CVodeRootInit(cv.mem, nEvents, roots), "CVodeRootInit");
  std::vector<int> fired(static_cast<std::size_t>(std::max(nEvents, 1)));

  // The full state at the time CVODE last returned (quadratures included).
  auto current = [&](double t) {
    StateVector x;
    if (t != t0) {
      double tq = 0;
      check(CVodeGetQuad(cv.mem, &tq, cv.quad), "CVodeGetQuad");
    }
    toState(N_VGetArrayPointer(cv.y), N_VGetArrayPointer(cv.quad), x);
    return x;
  };
  auto record = [&](double t) {
    Sample s;
    s.t = t;
    s.x = current(t);
    s.cmd = controller.commands(t, s.x.data());
    result.samples.push_back(s);
  };
  record(t0);

  // CVODE's counters restart at each CVodeReInit, so add them up per segment.
  auto accumulateStats = [&]() {
    long v = 0;
    CVodeGetNumSteps(cv.mem, &v), result.stats.steps += v;
    CVodeGetNumErrTestFails(cv.mem, &v), result.stats.errorTestFailures += v;
    CVodeGetNumNonlinSolvIters(cv.mem, &v), result.stats.nonlinearIterations += v;
    CVodeGetNumNonlinSolvConvFails(cv.mem, &v), result.stats.nonlinearFailures += v;
    if (nEvents > 0) CVodeGetNumGEvals(cv.mem, &v), result.stats.rootEvaluations += v;
    if (options.method == IntegrationMethod::BDF)
      CVodeGetNumJacEvals(cv.mem, &v), result.stats.jacobianEvaluations += v;
    CVodeGetLastStep(cv.mem, &result.stats.lastStep);
  };

  const long nSamples = static_cast<long>(std::ceil((tEnd - t0) / sampleInterval - 1e-9));
  result.samples.reserve(static_cast<std::size_t>(nSamples) + 2);
  double t = t0;
  long k = 1;
  result.status.reason = SimulationStatus::Reason::ReachedEnd;
  while (k <= nSamples) {
    const double tout = std::min(tEnd, t0 + k * sampleInterval);
    const int flag = CVode(cv.mem, tout, cv.y, &t, CV_NORMAL);
    if (flag < 0) {
      result.status.reason = SimulationStatus::Reason::IntegratorFailure;
      // SUNDIALS allocates the flag's name; the caller frees it.
      char* name = CVodeGetReturnFlagName(flag);
      result.status.message = std::string("CVODE failed at t = ") + std::to_string(t) + " s: " + (name ? name : "?");
      std::free(name);
      break;
    }
    if (flag == CV_ROOT_RETURN) {
      check(CVodeGetRootInfo(cv.mem, fired.data()), "CVodeGetRootInfo");
      const StateVector xe = current(t);
      const double* x = xe.data();
      for (int i = 0; i < nEvents; ++i)
        if (fired[i]) {
          EventRecord e;
          e.t = t;
          e.index = i;
          e.direction = fired[i] > 0 ? 1 : -1;
          e.x = xe;
          result.events.push_back(e);
        }
      const auto action = controller.onEvent(t, x, fired.data());
      if (action == Controller::Action::Stop) {
        record(t);
        result.status.reason = SimulationStatus::Reason::StoppedByController;
        result.status.message = "stopped by the maneuver at t = " + std::to_string(t) + " s";
        break;
      }
      // A metric's event (a heading reached) changes nothing: integrate on.
      if (action == Controller::Action::Unchanged) {
        if (tout - t <= 1e-12 * std::max(1.0, std::abs(t))) {
          record(t);
          ++k;
        }
        continue;
      }
      // The commands may jump at an event: restart the integrator's history there.
      accumulateStats();
      check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
      check(CVodeQuadReInit(cv.mem, cv.quad), "CVodeQuadReInit");
      ++result.stats.reinitialisations;
      // An event exactly at an output time: that sample is due now (CVODE refuses a tout at t).
      if (tout - t <= 1e-12 * std::max(1.0, std::abs(t))) {
        record(t);
        ++k;
      }
      continue;
    }
    record(t);
    ++k;
  }
  result.status.timeReached = t;
  if (result.status.message.empty()) result.status.message = "reached t = " + std::to_string(t) + " s";

  accumulateStats();
  result.stats.rhsEvaluations = data.ws.rhsEvaluations;  // includes the difference-quotient Jacobian calls
  return result;
}

}  // namespace manta::eom
