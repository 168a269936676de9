#include "manta/eom/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "manta/coefficients/conversions.hpp"
#include "manta/coefficients/terms.hpp"

namespace manta::eom {

namespace co = manta::coefficients;

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

int accelerationColumn(co::Var v) {
  switch (v) {
    case co::Var::udot:
      return 0;
    case co::Var::vdot:
      return 1;
    case co::Var::wdot:
      return 2;
    case co::Var::pdot:
      return 3;
    case co::Var::qdot:
      return 4;
    case co::Var::rdot:
      return 5;
    default:
      return -1;
  }
}

// The keys a complete Feldman-form set normally gives; absent ones are reported once.
constexpr const char* kStandardKeys[] = {
    "Xudot", "Xuu", "Xvv", "Xww",   "Xrr",   "Xqq",   "Xdrdr", "Xdsds", "Yvdot", "Yrdot", "Ypdot", "Yv",
    "Yr",    "Yp",  "Ydr", "Zwdot", "Zqdot", "Zw",    "Zq",    "Zds",   "Kpdot", "Kvdot", "Krdot", "Kv",
    "Kp",    "Kr",  "Kdr", "Mwdot", "Mqdot", "Mw",    "Mq",    "Mds",   "Nvdot", "Nrdot", "Npdot", "Nv",
    "Nr",    "Np",  "Ndr", "Yv|v|", "Yr|r|", "Nv|v|", "Nr|r|", "Zw|w|", "Zq|q|", "Mw|w|", "Mq|q|", "Kp|p|",
};

}  // namespace

VehicleModel::VehicleModel(const co::CoefficientSet& set) : set_(set) {
  set_.validate();
  const double rho = set_.reference.rho, L = set_.reference.length, m = set_.mass.mass;
  const auto& I = set_.mass.inertia;
  inertia_ << I.Ixx, -I.Ixy, -I.Ixz, -I.Ixy, I.Iyy, -I.Iyz, -I.Ixz, -I.Iyz, I.Izz;
  rG_ = Eigen::Vector3d(set_.mass.cg[0], set_.mass.cg[1], set_.mass.cg[2]);
  rB_ = Eigen::Vector3d(set_.mass.cb[0], set_.mass.cb[1], set_.mass.cb[2]);

  // Rigid-body mass matrix about the origin (spec §3.1): F = m(v̇ - rG × ω̇), M = I ω̇ + m rG × v̇.
  rigidMass_.setZero();
  rigidMass_.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  rigidMass_.topRightCorner<3, 3>() = -m * skew(rG_);
  rigidMass_.bottomLeftCorner<3, 3>() = m * skew(rG_);
  rigidMass_.bottomRightCorner<3, 3>() = inertia_;

  addedMass_.setZero();
  const auto terms = co::allTerms();
  for (const auto& [key, coef] : set_.coefficients) {
    const co::Term& t = terms[co::termIndex(key)];
    const double k = coef.value * co::dimensionalFactor(t, rho, L);
    if (t.isAcceleration) {
      // G&H writes acceleration terms on the right; moved left they give M_A = -(rho/2)L^n coef.
      addedMass_(static_cast<int>(t.equation), accelerationColumn(t.factors[0])) -= k;
    } else if (k != 0.0) {
      ActiveTerm a{k, static_cast<int>(t.equation), t.factorCount, {}};
      for (int i = 0; i < t.factorCount; ++i) a.f[i] = static_cast<std::uint8_t>(t.factors[i]);
      terms_.push_back(a);
    }
  }
  massMatrix_ = rigidMass_ + addedMass_;
  Eigen::FullPivLU<Matrix6> lu(massMatrix_);
  if (!lu.isInvertible())
    throw manta::InputError(set_.sourceFile, "coefficients", "mass matrix M_RB + M_A is singular");
  massInverse_ = lu.inverse();
  // A physical mass matrix has a positive-definite symmetric part; a wrong-signed added
  // mass (e.g. Yvdot > m') makes the model unusable, so say so now.
  Eigen::SelfAdjointEigenSolver<Matrix6> es(0.5 * (massMatrix_ + massMatrix_.transpose()));
  if (es.eigenvalues().minCoeff() <= 0)
    throw manta::InputError(
        set_.sourceFile, "coefficients",
        "mass matrix M_RB + M_A is not positive definite (check the signs of the *dot coefficients)");

  for (const auto& s : set_.strips) strips_.push_back({s.x, s.dx, s.Cdy * s.h, s.Cdz * s.b});

  const double inf = std::numeric_limits<double>::infinity();
  auto actuator = [&](const std::optional<co::ControlSurface>& s) {
    if (!s) return Actuator{0.0, inf, 0.1};
    return Actuator{s->maxDeflection, s->maxRate.value_or(inf), s->timeConstant};
  };
  act_ = {actuator(set_.rudder), actuator(set_.sternPlanes), actuator(set_.bowPlanes)};
  maxDefl_ = {act_[0].max, act_[1].max, act_[2].max};

  for (const char* key : kStandardKeys)
    if (!set_.has(key)) {
      // The hull's nonlinear sway/heave terms may come from the strips instead (spec §2.7 item 6).
      std::string k(key);
      bool coveredByStrips = !strips_.empty() && (k == "Yv|v|" || k == "Yr|r|" || k == "Nv|v|" || k == "Nr|r|" ||
                                                  k == "Zw|w|" || k == "Zq|q|" || k == "Mw|w|" || k == "Mq|q|");
      bool coveredByProp = set_.propulsion.model == co::PropulsionModel::NpsEpsilon && k == "Xuu";
      if (!coveredByStrips && !coveredByProp) missing_.push_back(k);
    }
}

double propulsionFactor(const VehicleModel& model, double u, double commandSpeed) {
  // The G&H family is a forward-speed model; keep u away from zero (spec §3.2 item 5).
  const double uSafe = std::max(u, 1e-3);
  const auto& prop = model.set().propulsion;
  if (prop.model == co::PropulsionModel::CommandSpeed) return commandSpeed / uSafe - 1.0;
  // NPS AUV II epsilon(n), spec §2.6, with n = u_c / speed_per_rate so that eta_p = u_c / u.
  const double L = model.length();
  const double etaP = commandSpeed / uSafe;
  const double Ct = prop.thrustCoeff * L * L * etaP * std::abs(etaP) / 2.0;
  const double Ct1 = prop.thrustCoeff * L * L / 2.0;
  const double sign = (commandSpeed >= 0 ? 1.0 : -1.0);
  return -1.0 + sign * (std::sqrt(std::abs(Ct) + 1.0) - 1.0) / (std::sqrt(Ct1 + 1.0) - 1.0);
}

Vector6 rigidBodyCoriolis(double m, const Eigen::Vector3d& rG, const Eigen::Matrix3d& I_O, const Vector6& nu) {
  const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();
  Vector6 c;
  // Newton–Euler about the origin: F = m[v̇ + ω×v + ω̇×rG + ω×(ω×rG)], M = I_O ω̇ + ω×(I_O ω) + m rG×(v̇ + ω×v).
  c.head<3>() = m * (w.cross(v) + w.cross(w.cross(rG)));
  c.tail<3>() = w.cross(I_O * w) + m * rG.cross(w.cross(v));
  return c;
}

Vector6 hydrostaticForces(double W, double B, const Eigen::Vector3d& rG, const Eigen::Vector3d& rB, double phi,
                          double theta) {
  const double cphi = std::cos(phi), sphi = std::sin(phi), cth = std::cos(theta), sth = std::sin(theta);
  const double WmB = W - B;
  const Eigen::Vector3d mom = W * rG - B * rB;  // (xG W - xB B, yG W - yB B, zG W - zB B)
  Vector6 f;
  f << -WmB * sth, WmB * cth * sphi, WmB * cth * cphi,  // spec §2.3
      mom.y() * cth * cphi - mom.z() * cth * sphi, -mom.x() * cth * cphi - mom.z() * sth,
      mom.x() * cth * sphi + mom.y() * sth;
  return f;
}

void kinematics(const double* nu, const double* euler, double* posDot, double* eulerDot) {
  const double u = nu[0], v = nu[1], w = nu[2], p = nu[3], q = nu[4], r = nu[5];
  const double cf = std::cos(euler[0]), sf = std::sin(euler[0]);
  const double ct = std::cos(euler[1]), st = std::sin(euler[1]);
  const double cp = std::cos(euler[2]), sp = std::sin(euler[2]);
  posDot[0] = u * cp * ct + v * (cp * st * sf - sp * cf) + w * (cp * st * cf + sp * sf);
  posDot[1] = u * sp * ct + v * (sp * st * sf + cp * cf) + w * (sp * st * cf - cp * sf);
  posDot[2] = -u * st + v * ct * sf + w * ct * cf;
  eulerDot[0] = p + (q * sf + r * cf) * st / ct;
  eulerDot[1] = q * cf - r * sf;
  eulerDot[2] = (q * sf + r * cf) / ct;
}

namespace {

// The motion variables the terms multiply (terms.hpp Var), at state x with commands cmd.
std::array<double, co::kVarCount> motionVariables(const VehicleModel& model, const double* x, const Commands& cmd) {
  const double u = x[idx::u], v = x[idx::v], w = x[idx::w], p = x[idx::p], q = x[idx::q], r = x[idx::r];
  const double eta1 = propulsionFactor(model, u, cmd.commandSpeed);
  std::array<double, co::kVarCount> val{};
  val[int(co::Var::u)] = u;
  val[int(co::Var::v)] = v;
  val[int(co::Var::w)] = w;
  val[int(co::Var::p)] = p;
  val[int(co::Var::q)] = q;
  val[int(co::Var::r)] = r;
  val[int(co::Var::abs_u)] = std::abs(u);
  val[int(co::Var::abs_v)] = std::abs(v);
  val[int(co::Var::abs_w)] = std::abs(w);
  val[int(co::Var::abs_p)] = std::abs(p);
  val[int(co::Var::abs_q)] = std::abs(q);
  val[int(co::Var::abs_r)] = std::abs(r);
  val[int(co::Var::Ucf)] = std::sqrt(v * v + w * w);
  val[int(co::Var::dr)] = cmd.prescribed ? cmd.rudder : x[idx::dr];
  val[int(co::Var::ds)] = cmd.prescribed ? cmd.sternPlanes : x[idx::ds];
  val[int(co::Var::db)] = cmd.prescribed ? cmd.bowPlanes : x[idx::db];
  val[int(co::Var::eta1)] = eta1;
  return val;
}

}  // namespace

Vector6 externalForces(const VehicleModel& model, Workspace& ws, const double* x, const Commands& cmd) {
  const double u = x[idx::u], v = x[idx::v], w = x[idx::w], q = x[idx::q], r = x[idx::r];
  const double rho = model.rho(), L = model.length();
  const auto val = motionVariables(model, x, cmd);

  ForceBreakdown& f = ws.forces;
  f.hydrodynamic.setZero();
  for (const auto& t : model.activeTerms()) {
    double prod = t.k;
    for (int i = 0; i < t.factorCount; ++i) prod *= val[t.f[i]];
    f.hydrodynamic[t.equation] += prod;
  }

  // Viscous cross-flow strips, spec §2.5, midpoint rule over [x_tail, x_nose].
  f.crossFlow.setZero();
  for (const auto& s : model.strips()) {
    const double vy = v + s.x * r, vz = w - s.x * q;
    const double ucf = std::sqrt(vy * vy + vz * vz);
    if (ucf < 1e-9) continue;  // guard U_cf -> 0 (spec §3.2 item 5)
    const double D = s.cdyH * vy * vy + s.cdzB * vz * vz;
    const double fy = -0.5 * rho * D * vy / ucf * s.dx;
    const double fz = -0.5 * rho * D * vz / ucf * s.dx;
    f.crossFlow[1] += fy;
    f.crossFlow[2] += fz;
    f.crossFlow[4] -= s.x * fz;  // dM = -x dZ
    f.crossFlow[5] += s.x * fy;  // dN = +x dY
  }

  const auto& mp = model.set().mass;
  f.hydrostatic = hydrostaticForces(mp.weight, mp.buoyancy, model.rG(), model.rB(), x[idx::phi], x[idx::theta]);

  // Propulsion (spec §2.7 item 7; §2.6 for the NPS model).
  f.propulsion.setZero();
  const auto& prop = model.set().propulsion;
  const double q2 = 0.5 * rho * L * L;
  if (prop.model == co::PropulsionModel::CommandSpeed) {
    const double Xuu = model.set().get("Xuu");
    const double c = prop.c ? *prop.c : -Xuu - prop.a - prop.b;
    const double uc = cmd.commandSpeed;
    f.propulsion[0] = q2 * (prop.a * u * std::abs(u) + prop.b * u * uc + c * uc * std::abs(uc));
  } else {
    // u^2 Cd0 (eta_p|eta_p| - 1) with eta_p = u_c/u, written without dividing by u.
    f.propulsion[0] = q2 * prop.Cd0 * (cmd.commandSpeed * std::abs(cmd.commandSpeed) - u * std::abs(u));
  }

  Vector6 nu;
  nu << u, v, w, x[idx::p], q, r;
  f.rigidBody = rigidBodyCoriolis(model.mass(), model.rG(), model.inertia(), nu);
  return f.total();
}

void stateDerivative(const VehicleModel& model, Workspace& ws, const double* x, const Commands& cmd, double* xdot) {
  ++ws.rhsEvaluations;
  const Vector6 tau = externalForces(model, ws, x, cmd);
  Eigen::Map<Vector6> acceleration(xdot);
  acceleration.noalias() = model.massMatrixInverse() * tau;
  kinematics(x, x + idx::phi, xdot + idx::x0, xdot + idx::phi);

  // Actuators: first-order lag towards the saturated demand, rate-limited. Continuous in
  // the state, so the integrator needs no special handling.
  const double demand[3] = {cmd.rudder, cmd.sternPlanes, cmd.bowPlanes};
  if (cmd.prescribed) {
    xdot[idx::dr] = xdot[idx::ds] = xdot[idx::db] = 0;
    return;
  }
  const auto& act = model.actuators();
  for (int i = 0; i < 3; ++i) {
    const auto& a = act[i];
    const double target = std::clamp(demand[i], -a.max, a.max);
    const double rate = (target - x[idx::dr + i]) / a.tau;
    xdot[idx::dr + i] = std::clamp(rate, -a.rate, a.rate);
  }
}

CoefficientParameter::CoefficientParameter(const VehicleModel& model, const std::string& key) : key_(key) {
  term_ = co::termIndex(key);
  if (term_ < 0) throw std::invalid_argument("sensitivity parameter " + key + ": not a coefficient name (terms.hpp)");
  const co::Term& t = co::allTerms()[term_];
  factor_ = co::dimensionalFactor(t, model.rho(), model.length());
  // X_prop balances the resistance at u = u_c through c = -X'uu - a - b when the set gives no c
  // (spec §2.7 item 7), so X'uu enters the thrust too.
  const auto& prop = model.set().propulsion;
  propulsionXuu_ = key == "Xuu" && prop.model == co::PropulsionModel::CommandSpeed && !prop.c;
}

void coefficientDerivative(const VehicleModel& model, const CoefficientParameter& c, const double* x,
                           const Commands& cmd, const double* xdot, double* dxdot) {
  for (int i = 0; i < idx::count; ++i) dxdot[i] = 0;
  const co::Term& t = co::allTerms()[c.termIndex()];
  Eigen::Map<Vector6> out(dxdot);
  const auto& Minv = model.massMatrixInverse();
  const int eq = static_cast<int>(t.equation);
  if (t.isAcceleration) {
    // M_A(eq, j) = -(rho/2) L^n c' (the constructor), so d(M^-1 tau)/dc' = -M^-1 (dM/dc') M^-1 tau
    // = (rho/2) L^n M^-1 e_eq nudot_j: the forces do not depend on the added masses.
    out = c.dimensionalFactor() * xdot[accelerationColumn(t.factors[0])] * Minv.col(eq);
    return;
  }
  const auto val = motionVariables(model, x, cmd);
  Vector6 dtau = Vector6::Zero();
  double prod = c.dimensionalFactor();
  for (int i = 0; i < t.factorCount; ++i) prod *= val[static_cast<int>(t.factors[i])];
  dtau[eq] = prod;
  if (c.entersThrust()) {
    const double q2 = 0.5 * model.rho() * model.length() * model.length();
    dtau[0] -= q2 * cmd.commandSpeed * std::abs(cmd.commandSpeed);
  }
  out = Minv * dtau;
}

}  // namespace manta::eom
