#include "manta/eom/simulator.hpp"

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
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
  N_Vector y = nullptr, abstol = nullptr, dense = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr, NLSsens = nullptr;
  N_Vector* yS = nullptr;  // sensitivities, Ns of them
  N_Vector* ySdense = nullptr;
  int Ns = 0;
  void* mem = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (NLSsens) SUNNonlinSolFree(NLSsens);
    if (yS) N_VDestroyVectorArray(yS, Ns);
    if (ySdense) N_VDestroyVectorArray(ySdense, Ns);
    if (LS) SUNLinSolFree(LS);
    if (NLS) SUNNonlinSolFree(NLS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (abstol) N_VDestroy(abstol);
    if (dense) N_VDestroy(dense);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// The horizontal position (x0, y0) never feeds back into the dynamics (deep, still
// water), so it is not a state of the integrator: the step is set by the dynamics alone, and
// the position is the integral of the kinematics (spec §1.4) over CVODE's dense output of the
// dynamics, by Gauss-Legendre quadrature inside each step (see PositionQuadrature).
// Controllers and event functions see x0 = y0 = NaN and must not use them.
constexpr int kOde = idx::count - 2;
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
  // Forward sensitivities (empty without): the coefficients and each ODE state's magnitude
  // scale for the difference quotients, |y| + atol/rtol.
  std::vector<CoefficientParameter> parameters;
  std::array<double, kOde> floor{};
};

// The ODE's right-hand side at (t, y) into out (kOde values), with the controller's commands.
void evalOde(UserData* d, double t, const double* y, double* out) {
  toState(y, nullptr, d->x);
  const Commands cmd = d->controller->commands(t, d->x.data());
  stateDerivative(*d->model, d->ws, d->x.data(), cmd, d->xdot.data());
  for (int i = 0; i < kOde; ++i) out[i] = d->xdot[kOdeToState[i]];
}

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<UserData*>(user);
  const double* yy = N_VGetArrayPointer(y);
  if (std::abs(std::cos(yy[8])) < 1e-6) return -1;  // Euler singularity at theta = ±90° (spec §1.4)
  evalOde(d, t, yy, N_VGetArrayPointer(ydot));
  return 0;
}

// The step of a difference quotient along direction s from y: 1e-7 of each state's magnitude at
// the most (near the square root of the round-off: a forward difference's truncation and
// round-off errors are then both ~1e-8 relative).
double directionStep(const UserData* d, const double* y, const double* s) {
  double worst = 0;
  for (int i = 0; i < kOde; ++i) worst = std::max(worst, std::abs(s[i]) / (std::abs(y[i]) + d->floor[i]));
  return worst > 0 ? 1e-7 / worst : 0.0;
}

// (∂f/∂y) s by a forward difference along s from f = f(t, y), into out.
void directional(UserData* d, double t, const double* y, const double* f, const double* s, double* out) {
  const double eps = directionStep(d, y, s);
  if (eps == 0) {
    for (int i = 0; i < kOde; ++i) out[i] = 0;
    return;
  }
  double yp[kOde], fp[kOde];
  for (int i = 0; i < kOde; ++i) yp[i] = y[i] + eps * s[i];
  evalOde(d, t, yp, fp);
  for (int i = 0; i < kOde; ++i) out[i] = (fp[i] - f[i]) / eps;
}

// CVODES' sensitivity right-hand side (CVSensRhsFn): ṡ_j = (∂f/∂y) s_j + ∂f/∂c'_j.
int sensitivityRhs(int Ns, sunrealtype t, N_Vector y, N_Vector ydot, N_Vector* yS, N_Vector* ySdot, void* user,
                   N_Vector, N_Vector) {
  auto* d = static_cast<UserData*>(user);
  const double* yy = N_VGetArrayPointer(y);
  const double* f = N_VGetArrayPointer(ydot);
  StateVector x, xdot, dxdot;
  toState(yy, nullptr, x);
  xdot.setZero();
  for (int i = 0; i < kOde; ++i) xdot[kOdeToState[i]] = f[i];
  const Commands cmd = d->controller->commands(t, x.data());
  for (int j = 0; j < Ns; ++j) {
    double* out = N_VGetArrayPointer(ySdot[j]);
    directional(d, t, yy, f, N_VGetArrayPointer(yS[j]), out);
    if (j >= int(d->parameters.size())) continue;  // an initial state's: no explicit term
    coefficientDerivative(*d->model, d->parameters[std::size_t(j)], x.data(), cmd, xdot.data(), dxdot.data());
    for (int i = 0; i < kOde; ++i) out[i] += dxdot[kOdeToState[i]];
  }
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

// The interpolating polynomial of CVODE's last step, valid on [t_n - h_u, t_n]: the dynamics'
// state at any time inside the step to the integrator's own accuracy. Loaded once per step as
// the Taylor coefficients y^(k)(t_n)/k!, k = 0..q (CVodeGetDky; q the step's order, at most 5),
// so that the samples and the position quadrature evaluate it by Horner's rule instead of one
// CVodeGetDky each.
class StepPolynomial {
 public:
  StepPolynomial(void* mem, N_Vector work) : mem_(mem), work_(work) {}
  /// After CVODE returned: reads the step just taken (nothing to do if it is the same step).
  void load() {
    double tn = 0;
    long steps = 0;
    check(CVodeGetCurrentTime(mem_, &tn), "CVodeGetCurrentTime");
    check(CVodeGetNumSteps(mem_, &steps), "CVodeGetNumSteps");
    if (steps == steps_ && tn == tn_) return;
    steps_ = steps, tn_ = tn;
    ++loads_;
    check(CVodeGetLastOrder(mem_, &order_), "CVodeGetLastOrder");
    double factorial = 1;
    for (int k = 0; k <= order_; ++k) {
      if (k > 0) factorial *= k;
      check(CVodeGetDky(mem_, tn, k, work_), "CVodeGetDky");
      const double* d = N_VGetArrayPointer(work_);
      for (int i = 0; i < kOde; ++i) coef_[k][i] = d[i] / factorial;
    }
  }
  /// After a re-initialisation the history is gone: the next load() reads afresh.
  void reset() { steps_ = -1; }
  long loadCount() const { return loads_; }
  int order() const { return order_; }
  double tn() const { return tn_; }
  /// The state (kOde values) at t inside the step.
  void evaluate(double t, double* y) const {
    const double s = t - tn_;
    for (int i = 0; i < kOde; ++i) y[i] = coef_[order_][i];
    for (int k = order_ - 1; k >= 0; --k)
      for (int i = 0; i < kOde; ++i) y[i] = y[i] * s + coef_[k][i];
  }

 private:
  void* mem_;
  N_Vector work_;
  long steps_ = -1, loads_ = 0;
  double tn_ = 0;
  int order_ = 0;
  double coef_[6][kOde] = {};
};

// The sensitivities' interpolating polynomial of the last step (CVodeGetSensDky), like
// StepPolynomial's for the state.
class SensitivityPolynomial {
 public:
  SensitivityPolynomial(void* mem, N_Vector* work, int Ns) : mem_(mem), work_(work), ns_(Ns) {
    coef_.assign(std::size_t(6 * Ns * kOde), 0.0);
  }
  int count() const { return ns_; }
  void load(const StepPolynomial& step) {
    if (step.loadCount() == loaded_) return;
    loaded_ = step.loadCount();
    order_ = step.order();
    tn_ = step.tn();
    double factorial = 1;
    for (int k = 0; k <= order_; ++k) {
      if (k > 0) factorial *= k;
      check(CVodeGetSensDky(mem_, tn_, k, work_), "CVodeGetSensDky");
      for (int j = 0; j < ns_; ++j) {
        const double* d = N_VGetArrayPointer(work_[j]);
        for (int i = 0; i < kOde; ++i) at(k, j)[i] = d[i] / factorial;
      }
    }
  }
  /// Sensitivity j (kOde values) at t inside the step.
  void evaluate(double t, int j, double* s) const {
    const double h = t - tn_;
    for (int i = 0; i < kOde; ++i) s[i] = at(order_, j)[i];
    for (int k = order_ - 1; k >= 0; --k)
      for (int i = 0; i < kOde; ++i) s[i] = s[i] * h + at(k, j)[i];
  }

 private:
  double* at(int k, int j) { return coef_.data() + std::size_t((k * ns_ + j) * kOde); }
  const double* at(int k, int j) const { return coef_.data() + std::size_t((k * ns_ + j) * kOde); }
  void* mem_;
  N_Vector* work_;
  int ns_;
  long loaded_ = -1;
  int order_ = 0;
  double tn_ = 0;
  std::vector<double> coef_;
};

// The linearised kinematics (spec §1.4): the rows of d(ẋ0, ẏ0)/d(u, v, w, φ, θ, ψ) at the ODE
// state y, so that a position's sensitivity rate is J s (one set of sines and cosines per node).
struct PositionJacobian {
  static constexpr int kColumns[6] = {0, 1, 2, 7, 8, 9};  // u v w phi theta psi in the ODE state
  double J[2][6];
  explicit PositionJacobian(const double* y) {
    const double u = y[0], v = y[1], w = y[2];
    const double cf = std::cos(y[7]), sf = std::sin(y[7]), ct = std::cos(y[8]), st = std::sin(y[8]);
    const double cp = std::cos(y[9]), sp = std::sin(y[9]);
    const double xv = cp * st * sf - sp * cf, xw = cp * st * cf + sp * sf;
    const double yv = sp * st * sf + cp * cf, yw = sp * st * cf - cp * sf;
    const double xDot = u * cp * ct + v * xv + w * xw, yDot = u * sp * ct + v * yv + w * yw;
    const double rx[6] = {cp * ct,
                          xv,
                          xw,
                          v * xw - w * xv,  // d/dphi: d(xv)/dphi = xw, d(xw)/dphi = -xv
                          cp * (-u * st + v * ct * sf + w * ct * cf),
                          -yDot};
    const double ry[6] = {sp * ct, yv, yw, v * yw - w * yv, sp * (-u * st + v * ct * sf + w * ct * cf), xDot};
    for (int k = 0; k < 6; ++k) J[0][k] = rx[k], J[1][k] = ry[k];
  }
  void apply(const double* s, double* out) const {
    out[0] = out[1] = 0;
    for (int k = 0; k < 6; ++k) out[0] += J[0][k] * s[kColumns[k]], out[1] += J[1][k] * s[kColumns[k]];
  }
};

// The horizontal position (x0, y0) over the steps' polynomials. The position's rate is the
// kinematics of the interpolated state (spec §1.4), integrated by three-point Gauss-Legendre
// quadrature (exact for polynomials of degree 5, CVODE's highest order) on sub-intervals over
// which no Euler angle turns by more than kMaxAngleStep. A steady turn's steps grow to hundreds
// of seconds; each sub-interval then has an error of about U h (ω h)^6 / 2·10^6 (the three-point
// rule's error term, Abramowitz & Stegun 25.4.30): 8·10^-9 of the distance run at 0.5 rad.
class PositionQuadrature {
 public:
  static constexpr double kMaxAngleStep = 0.5;  ///< [rad] per sub-interval
  PositionQuadrature(const StepPolynomial& step, const SensitivityPolynomial* sens, double t, double x0, double y0)
      : step_(step), sens_(sens), t_(t) {
    pos_[0] = x0, pos_[1] = y0;
    if (sens_) posS_.assign(std::size_t(2 * sens_->count()), 0.0);
  }
  double x() const { return pos_[0]; }
  double y() const { return pos_[1]; }
  /// d x0/dc'_j, d y0/dc'_j.
  double xS(int j) const { return posS_[std::size_t(2 * j)]; }
  double yS(int j) const { return posS_[std::size_t(2 * j + 1)]; }
  /// Integrate on from the last time to tb, both inside the step's interval; leaves the state
  /// at tb in `yb`.
  void advanceTo(double tb, double* yb) {
    step_.evaluate(tb, yb);
    if (!(tb > t_)) return;
    const double ta = t_;
    double ya[kOde];
    step_.evaluate(ta, ya);
    // Euler angles at indices 7..9 and rates at 3..5 of the ODE state (kOdeToState).
    double turn = std::max(rate(ya), rate(yb)) * (tb - ta);
    for (int i = 7; i < 10; ++i) turn = std::max(turn, std::abs(yb[i] - ya[i]));
    const int n = std::max(1, static_cast<int>(std::ceil(turn / kMaxAngleStep)));
    // Gauss-Legendre nodes and weights on [-1, 1] (A&S 25.4.30).
    static const double node[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, weight[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
    const double h = (tb - ta) / n;
    for (int k = 0; k < n; ++k) {
      const double mid = ta + (k + 0.5) * h;
      for (int j = 0; j < 3; ++j) {
        double y[kOde], posDot[3], eulerDot[3];
        step_.evaluate(mid + 0.5 * h * node[j], y);
        kinematics(y, y + 7, posDot, eulerDot);
        pos_[0] += 0.5 * h * weight[j] * posDot[0];
        pos_[1] += 0.5 * h * weight[j] * posDot[1];
        if (!sens_) continue;
        const PositionJacobian jac(y);
        for (int p = 0; p < sens_->count(); ++p) {
          double sp[kOde], rate[2];
          sens_->evaluate(mid + 0.5 * h * node[j], p, sp);
          jac.apply(sp, rate);
          posS_[std::size_t(2 * p)] += 0.5 * h * weight[j] * rate[0];
          posS_[std::size_t(2 * p + 1)] += 0.5 * h * weight[j] * rate[1];
        }
      }
    }
    t_ = tb;
  }
  /// Continue from t (after a re-initialisation at t).
  void restart(double t) { t_ = t; }

 private:
  static double rate(const double* y) {
    return std::max({std::abs(y[3]), std::abs(y[4]), std::abs(y[5])}) / std::max(1e-6, std::abs(std::cos(y[8])));
  }
  const StepPolynomial& step_;
  const SensitivityPolynomial* sens_;
  double t_, pos_[2];
  std::vector<double> posS_;
};

}  // namespace

SimulationResult simulate(const VehicleModel& model, Controller& controller, const StateVector& x0, double t0,
                          double tEnd, double sampleInterval, const IntegratorOptions& options,
                          const SensitivityOptions* sensitivity) {
  if (!(sampleInterval > 0)) throw std::invalid_argument("output.sample_interval: must be positive");
  if (!(tEnd > t0)) throw std::invalid_argument("duration: must be positive");
  const long n = static_cast<long>(std::ceil((tEnd - t0) / sampleInterval - 1e-9));
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(n) + 1);
  for (long k = 0; k < n; ++k)
    if (const double t = t0 + static_cast<double>(k) * sampleInterval; t < tEnd) times.push_back(t);
  times.push_back(tEnd);
  return simulate(model, controller, x0, times, options, sensitivity);
}

SimulationResult simulate(const VehicleModel& model, Controller& controller, const StateVector& x0,
                          const std::vector<double>& times, const IntegratorOptions& options,
                          const SensitivityOptions* sensitivity) {
  options.validate();
  if (times.size() < 2) throw std::invalid_argument("simulate: at least two sample times are needed");
  for (std::size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) throw std::invalid_argument("simulate: sample times must increase");
  const double t0 = times.front(), tEnd = times.back();

  SimulationResult result;
  UserData data{&model, &controller, {}, StateVector::Zero(), StateVector::Zero(), {}, {}};
  Cvode cv;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  cv.y = N_VNew_Serial(kOde, cv.ctx);
  cv.abstol = N_VNew_Serial(kOde, cv.ctx);
  cv.dense = N_VNew_Serial(kOde, cv.ctx);
  // Fused vector operations: one call for CVODE's linear combinations of the history instead of
  // one per term (these 13-element vectors cost more in calls than in arithmetic).
  for (N_Vector v : {cv.y, cv.abstol, cv.dense}) check(N_VEnableFusedOps_Serial(v, SUNTRUE), "N_VEnableFusedOps");
  for (int i = 0; i < kOde; ++i) N_VGetArrayPointer(cv.y)[i] = x0[kOdeToState[i]];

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
  check(CVodeSetStopTime(cv.mem, tEnd), "CVodeSetStopTime");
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

  // Forward sensitivities (CVODES, staggered corrector).
  const int Nc = sensitivity ? static_cast<int>(sensitivity->coefficients.size()) : 0;
  const int Ns = sensitivity ? Nc + static_cast<int>(sensitivity->initialStates.size()) : 0;
  // The ODE row of each initial-state parameter.
  std::vector<int> initialRow;
  if (sensitivity)
    for (int k : sensitivity->initialStates) {
      const int* it = std::find(kOdeToState, kOdeToState + kOde, k);
      if (it == kOdeToState + kOde)
        throw std::invalid_argument("sensitivity: initial state " + std::to_string(k) +
                                    " is not an integrated state (x0 and y0 are not)");
      initialRow.push_back(int(it - kOdeToState));
    }
  if (Ns > 0) {
    for (const auto& key : sensitivity->coefficients) data.parameters.emplace_back(model, key);
    for (int i = 0; i < kOde; ++i) data.floor[std::size_t(i)] = at[i] / options.relativeTolerance;
    cv.Ns = Ns;
    cv.yS = N_VCloneVectorArray(Ns, cv.y);
    cv.ySdense = N_VCloneVectorArray(Ns, cv.y);
    for (int j = 0; j < Ns; ++j) N_VConst(0.0, cv.yS[j]);  // the initial state does not depend on c'
    for (int j = Nc; j < Ns; ++j) N_VGetArrayPointer(cv.yS[j])[initialRow[std::size_t(j - Nc)]] = 1.0;
    check(CVodeSensInit(cv.mem, Ns, CV_STAGGERED, sensitivityRhs, cv.yS), "CVodeSensInit");
    // Tolerances of s_j from the states' by the coefficient's magnitude (|c'|, or 1e-3, a
    // typical prime coefficient, for one at zero): the error in c' s_j is held to the states'.
    std::vector<double> pbar;
    for (const auto& key : sensitivity->coefficients) {
      const double c = std::abs(model.set().get(key));
      pbar.push_back(c > 0 ? c : 1e-3);
    }
    for (int row : initialRow) pbar.push_back(std::abs(x0[kOdeToState[row]]) + data.floor[std::size_t(row)]);
    check(CVodeSetSensParams(cv.mem, nullptr, pbar.data(), nullptr), "CVodeSetSensParams");
    check(CVodeSensEEtolerances(cv.mem), "CVodeSensEEtolerances");
    check(CVodeSetSensErrCon(cv.mem, sensitivity->errorControl ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
    if (options.method == IntegrationMethod::Adams) {
      cv.NLSsens = SUNNonlinSol_FixedPointSens(Ns, cv.y, 0, cv.ctx);
      check(CVodeSetNonlinearSolverSensStg(cv.mem, cv.NLSsens), "CVodeSetNonlinearSolverSensStg");
    }
    result.sensitivities.emplace();
    result.sensitivities->coefficients = sensitivity->coefficients;
    result.sensitivities->initialStates = sensitivity->initialStates;
  }
  StepPolynomial step(cv.mem, cv.dense);
  std::optional<SensitivityPolynomial> sens;
  if (Ns > 0) sens.emplace(cv.mem, cv.ySdense, Ns);
  PositionQuadrature position(step, sens ? &*sens : nullptr, t0, x0[idx::x0], x0[idx::y0]);

  // The full state at a time inside the last step (t_n itself where CVODE just returned).
  auto stateAt = [&](double t) {
    double y[kOde];
    position.advanceTo(t, y);
    const double xy[2] = {position.x(), position.y()};
    StateVector x;
    toState(y, xy, x);
    return x;
  };
  // The sensitivities at t, after stateAt(t) moved the position quadrature there.
  auto sensitivitiesAt = [&](double t) {
    SensitivityMatrix S = SensitivityMatrix::Zero(idx::count, Ns);
    for (int j = 0; j < Ns; ++j) {
      double sj[kOde];
      sens->evaluate(t, j, sj);
      for (int i = 0; i < kOde; ++i) S(kOdeToState[i], j) = sj[i];
      S(idx::x0, j) = position.xS(j);
      S(idx::y0, j) = position.yS(j);
    }
    return S;
  };
  auto record = [&](double t, const StateVector& x, const SensitivityMatrix* S = nullptr) {
    Sample s;
    s.t = t;
    s.x = x;
    s.cmd = controller.commands(t, s.x.data());
    result.samples.push_back(s);
    if (Ns > 0)
      result.sensitivities->samples.push_back(t < sensitivity->samplesFrom ? SensitivityMatrix(idx::count, 0)
                                              : S                          ? *S
                                                                           : sensitivitiesAt(t));
  };
  if (Ns > 0) {
    SensitivityMatrix initial = SensitivityMatrix::Zero(idx::count, Ns);
    for (int j = Nc; j < Ns; ++j) initial(sensitivity->initialStates[std::size_t(j - Nc)], j) = 1.0;
    record(t0, x0, &initial);
  } else {
    record(t0, x0);
  }
  // An event function's directional derivative along dir (kOde values) at (t, y), and its
  // partial derivative in time, by centred differences.
  std::vector<double> gPlus(fired.size()), gMinus(fired.size());
  auto eventsAt = [&](double tt, const double* y, std::vector<double>& g) {
    StateVector xx;
    toState(y, nullptr, xx);
    controller.eventFunctions(tt, xx.data(), g.data());
  };
  auto eventDirectional = [&](double tt, const double* y, const double* dir, int i) {
    const double eps = directionStep(&data, y, dir);
    if (eps == 0) return 0.0;
    double yp[kOde], ym[kOde];
    for (int k = 0; k < kOde; ++k) yp[k] = y[k] + eps * dir[k], ym[k] = y[k] - eps * dir[k];
    eventsAt(tt, yp, gPlus);
    eventsAt(tt, ym, gMinus);
    return (gPlus[std::size_t(i)] - gMinus[std::size_t(i)]) / (2 * eps);
  };
  auto eventTimeDerivative = [&](double tt, const double* y, int i) {
    const double dt = 1e-6 * std::max(1.0, std::abs(tt));
    eventsAt(tt + dt, y, gPlus);
    eventsAt(tt - dt, y, gMinus);
    return (gPlus[std::size_t(i)] - gMinus[std::size_t(i)]) / (2 * dt);
  };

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

  // One step at a time (CV_ONE_STEP): the samples that fall inside each step are interpolated
  // from its polynomial, and the position quadrature follows the steps.
  const long nSamples = static_cast<long>(times.size()) - 1;
  result.samples.reserve(static_cast<std::size_t>(nSamples) + 2);
  if (Ns > 0) result.sensitivities->samples.reserve(static_cast<std::size_t>(nSamples) + 2);
  auto sampleTime = [&](long k) { return times[std::size_t(k)]; };
  auto nearly = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  // The samples due before t (and at t when `atT`), interpolated from the last step.
  long k = 1, stepsSinceSample = 0;
  auto samplesUpTo = [&](double t, bool atT) {
    while (k <= nSamples && sampleTime(k) <= t + 1e-12 * std::max(1.0, std::abs(t))) {
      if (!atT && nearly(sampleTime(k), t)) break;
      const double ts = std::min(sampleTime(k), t);
      record(ts, stateAt(ts));
      ++k;
      stepsSinceSample = 0;
    }
  };

  double t = t0;
  result.status.reason = SimulationStatus::Reason::ReachedEnd;
  while (k <= nSamples) {
    const int flag = CVode(cv.mem, tEnd, cv.y, &t, CV_ONE_STEP);
    if (flag < 0 || ++stepsSinceSample > options.maxSteps) {
      result.status.reason = SimulationStatus::Reason::IntegratorFailure;
      if (flag < 0) {
        // SUNDIALS allocates the flag's name; the caller frees it.
        char* name = CVodeGetReturnFlagName(flag);
        result.status.message = std::string("CVODE failed at t = ") + std::to_string(t) + " s: " + (name ? name : "?");
        std::free(name);
      } else {
        result.status.message = std::string("CVODE failed at t = ") + std::to_string(t) +
                                " s: CV_TOO_MUCH_WORK (more than integrator.max_steps steps in an output interval)";
      }
      break;
    }
    step.load();
    if (sens) sens->load(step);
    if (flag != CV_ROOT_RETURN) {
      samplesUpTo(t, true);
      stateAt(t);  // the position follows the steps
      continue;
    }
    // At an event, the samples before it; one at the event's own time follows the controller's
    // reaction (its commands are the new ones).
    samplesUpTo(t, false);
    check(CVodeGetRootInfo(cv.mem, fired.data()), "CVodeGetRootInfo");
    const StateVector xe = stateAt(t);
    // With sensitivities: the event time's derivative dt_e/dc' = -(∂g/∂y s) / (∂g/∂y f + ∂g/∂t)
    // (the implicit function theorem on g(t_e, y(t_e; c')) = 0), the total derivative of the event
    // state, and the jump of s where the commands switch.
    double ye[kOde], fMinus[kOde];
    SensitivityMatrix Sminus;
    Eigen::RowVectorXd dtSwitch;
    bool switchFound = false;
    StateVector fullRate = StateVector::Zero();
    if (Ns > 0) {
      for (int i = 0; i < kOde; ++i) ye[i] = xe[kOdeToState[i]];
      evalOde(&data, t, ye, fMinus);
      Sminus = sensitivitiesAt(t);
      for (int i = 0; i < kOde; ++i) fullRate[kOdeToState[i]] = fMinus[i];
      double posDot[3], eulerDot[3];
      kinematics(ye, ye + 7, posDot, eulerDot);
      fullRate[idx::x0] = posDot[0], fullRate[idx::y0] = posDot[1];
      dtSwitch = Eigen::RowVectorXd::Zero(Ns);
    }
    for (int i = 0; i < nEvents; ++i)
      if (fired[i]) {
        EventRecord e;
        e.t = t;
        e.index = i;
        e.direction = fired[i] > 0 ? 1 : -1;
        e.x = xe;
        result.events.push_back(e);
        if (Ns == 0) continue;
        Eigen::RowVectorXd dt = Eigen::RowVectorXd::Zero(Ns);
        const double rate = eventDirectional(t, ye, fMinus, i) + eventTimeDerivative(t, ye, i);
        for (int j = 0; j < Ns; ++j) {
          double sj[kOde];
          for (int k = 0; k < kOde; ++k) sj[k] = Sminus(kOdeToState[k], j);
          const double along = eventDirectional(t, ye, sj, i);
          dt[j] = along == 0 ? 0.0 : rate != 0 ? -along / rate : std::numeric_limits<double>::quiet_NaN();
        }
        // The first state event moves the switch (a time event's dt_e/dc' is zero).
        if (!switchFound && (dt.array() != 0).any()) dtSwitch = dt, switchFound = true;
        result.sensitivities->events.push_back(Sminus + fullRate * dt);
        result.sensitivities->eventTimes.push_back(dt);
      }
    const auto action = controller.onEvent(t, xe.data(), fired.data());
    if (action == Controller::Action::Stop) {
      record(t, xe, Ns > 0 ? &Sminus : nullptr);
      result.status.reason = SimulationStatus::Reason::StoppedByController;
      result.status.message = "stopped by the maneuver at t = " + std::to_string(t) + " s";
      break;
    }
    // A metric's event (a heading reached) changes nothing: integrate on.
    if (action == Controller::Action::Unchanged) {
      samplesUpTo(t, true);
      continue;
    }
    // The commands may jump at an event: restart the integrator's history there.
    accumulateStats();
    check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
    check(CVodeSetStopTime(cv.mem, tEnd), "CVodeSetStopTime");
    SensitivityMatrix Splus;
    if (Ns > 0) {
      // s+ = s- + (f- - f+) dt_e/dc': the state is continuous, its rate jumps at a time that
      // moves with c'. The position's rate is continuous, so its sensitivities do not jump.
      double fPlus[kOde];
      evalOde(&data, t, ye, fPlus);
      Splus = Sminus;
      for (int j = 0; j < Ns; ++j) {
        double* sj = N_VGetArrayPointer(cv.yS[j]);
        for (int i = 0; i < kOde; ++i) {
          sj[i] = Sminus(kOdeToState[i], j) + (fMinus[i] - fPlus[i]) * dtSwitch[j];
          Splus(kOdeToState[i], j) = sj[i];
        }
      }
      check(CVodeSensReInit(cv.mem, CV_STAGGERED, cv.yS), "CVodeSensReInit");
    }
    position.restart(t);
    step.reset();
    ++result.stats.reinitialisations;
    if (k <= nSamples && nearly(sampleTime(k), t)) {
      record(t, xe, Ns > 0 ? &Splus : nullptr);
      ++k;
    }
  }
  result.status.timeReached = t;
  if (result.status.message.empty()) result.status.message = "reached t = " + std::to_string(t) + " s";

  accumulateStats();
  result.stats.rhsEvaluations = data.ws.rhsEvaluations;  // includes the difference-quotient Jacobian calls
  return result;
}

}  // namespace manta::eom
