#include "manta/maneuvers/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/Polynomials>

#include "manta/coefficients/conversions.hpp"
#include "manta/eom/simulator.hpp"

namespace manta::maneuvers {

namespace co = manta::coefficients;

namespace {

struct PrimeBody {
  double m, mxG, Iy, Iz;
};

PrimeBody primeBody(const co::CoefficientSet& s) {
  const auto pm = co::primeMass(s);
  return {pm.m, pm.m * pm.xG, pm.Iy, pm.Iz};
}

}  // namespace

HorizontalStability horizontalStability(const co::CoefficientSet& s) {
  const PrimeBody b = primeBody(s);
  const double Yv = s.get("Yv"), Yr = s.get("Yr"), Nv = s.get("Nv"), Nr = s.get("Nr");
  const double Yvd = s.get("Yvdot"), Yrd = s.get("Yrdot"), Nvd = s.get("Nvdot"), Nrd = s.get("Nrdot");
  const double Ydr = s.get("Ydr"), Ndr = s.get("Ndr");
  HorizontalStability h;
  // Characteristic equation of spec §4.1.
  h.A = (b.m - Yvd) * (b.Iz - Nrd) - (b.mxG - Yrd) * (b.mxG - Nvd);
  h.B = -(b.m - Yvd) * (Nr - b.mxG) - (b.Iz - Nrd) * Yv + (b.mxG - Yrd) * Nv + (b.mxG - Nvd) * (Yr - b.m);
  h.C = Yv * (Nr - b.mxG) - Nv * (Yr - b.m);
  h.Gh = 1.0 - Nv * (Yr - b.m) / (Yv * (Nr - b.mxG));
  h.leverSway = Nv / Yv;
  h.leverYaw = (Nr - b.mxG) / (Yr - b.m);
  const std::complex<double> disc = std::sqrt(std::complex<double>(h.B * h.B - 4 * h.A * h.C));
  h.roots[0] = (-h.B + disc) / (2 * h.A);
  h.roots[1] = (-h.B - disc) / (2 * h.A);
  h.stable = h.B > 0 && h.C > 0;
  h.rPerRudder = (Nv * Ydr - Yv * Ndr) / h.C;
  h.vPerRudder = (Ndr * (Yr - b.m) - Ydr * (Nr - b.mxG)) / h.C;
  return h;
}

LinearSteadyTurn linearSteadyTurn(const co::CoefficientSet& s, double rudder) {
  const auto h = horizontalStability(s);
  LinearSteadyTurn t;
  t.rPrime = h.rPerRudder * rudder;
  t.vPrime = h.vPerRudder * rudder;
  t.diameterOverLength = 2.0 / std::abs(t.rPrime);
  t.driftAngle = std::atan(-t.vPrime);
  return t;
}

VerticalStability verticalStability(const co::CoefficientSet& s, double U) {
  const PrimeBody b = primeBody(s);
  const double Zw = s.get("Zw"), Zq = s.get("Zq"), Mw = s.get("Mw"), Mq = s.get("Mq");
  const double Zwd = s.get("Zwdot"), Zqd = s.get("Zqdot"), Mwd = s.get("Mwdot"), Mqd = s.get("Mqdot");
  const double Zds = s.get("Zds"), Mds = s.get("Mds");
  const double rho = s.reference.rho, L = s.reference.length;
  const double BGW = s.mass.cg[2] * s.mass.weight - s.mass.cb[2] * s.mass.buoyancy;  // zG W - zB B [N m]
  VerticalStability v;
  v.speed = U;
  v.Mtheta = -BGW / (0.5 * rho * std::pow(L, 3) * U * U);
  // Characteristic cubic of spec §4.2.
  v.a3 = (b.m - Zwd) * (b.Iy - Mqd) - (b.mxG + Zqd) * (b.mxG + Mwd);
  v.a2 = -(b.m - Zwd) * (Mq - b.mxG) - (b.Iy - Mqd) * Zw - (b.mxG + Zqd) * Mw - (b.mxG + Mwd) * (Zq + b.m);
  v.a1 = Zw * (Mq - b.mxG) - Mw * (Zq + b.m) + v.Mtheta * (Zwd - b.m);
  v.a0 = v.Mtheta * Zw;
  v.Gv = 1.0 - Mw * (Zq + b.m) / (Zw * (Mq - b.mxG));
  v.leverHeave = -Mw / Zw;
  v.leverPitch = -(Mq - b.mxG) / (Zq + b.m);
  v.stable = v.a2 > 0 && v.a1 > 0 && v.a0 > 0 && v.a2 * v.a1 > v.a3 * v.a0;
  Eigen::Vector4d poly(v.a0, v.a1, v.a2, v.a3);
  Eigen::PolynomialSolver<double, 3> solver;
  if (v.a3 != 0) {
    solver.compute(poly);
    for (int i = 0; i < 3; ++i) v.roots[i] = solver.roots()[i];
  }
  // Speeds at which BG keeps the plane stable. With x = 1/U², M'_θ = −K x (K = (z_G W − z_B B) /
  // (ρ/2 L³)), so a1 = A1 + K x (m' − Z'ẇ), a0 = −K x Z'w and the oscillatory Routh–Hurwitz term
  // a2 a1 − a3 a0 = a2 A1 + K x [a2 (m' − Z'ẇ) + a3 Z'w] are all linear in x: each condition holds
  // on a half-line of x, and their intersection is the stable range of speeds (a3, a2 do not
  // depend on U).
  if (BGW > 0 && v.a3 > 0) {
    const double K = BGW / (0.5 * rho * std::pow(L, 3));
    const double A1 = Zw * (Mq - b.mxG) - Mw * (Zq + b.m);
    double xLo = 0, xHi = std::numeric_limits<double>::infinity();
    bool possible = v.a2 > 0;
    // c0 + c1 x > 0 for x in [0, ∞): narrows [xLo, xHi].
    auto require = [&](double c0, double c1) {
      if (c1 > 0)
        xLo = std::max(xLo, -c0 / c1);
      else if (c1 < 0)
        xHi = std::min(xHi, -c0 / c1);
      else if (!(c0 > 0))
        possible = false;
    };
    require(A1, K * (b.m - Zwd));                              // a1 > 0
    require(0, -K * Zw);                                       // a0 > 0 (x > 0)
    require(v.a2 * A1, K * (v.a2 * (b.m - Zwd) + v.a3 * Zw));  // a2 a1 > a3 a0
    if (possible && xLo < xHi) {
      v.stableAtSomeSpeed = true;
      if (xLo > 0) v.criticalSpeed = 1 / std::sqrt(xLo);  // stable below U*
      if (std::isfinite(xHi)) v.minimumStableSpeed = 1 / std::sqrt(xHi);
    }
    // The classical static limit (a1 = 0 alone), for comparison with the literature.
    if (A1 < 0) v.staticCriticalSpeed = std::sqrt(K * (b.m - Zwd) / -A1);
  }
  const double cross = Mw * Zds - Mds * Zw;
  if (BGW > 0 && cross != 0) {
    const double Uc2 = 2 * BGW * Zds / (rho * std::pow(L, 3) * cross);
    if (Uc2 > 0) v.reversalSpeed = std::sqrt(Uc2);
  }
  return v;
}

LinearisedModel linearise(const eom::VehicleModel& model, double U) {
  namespace ix = eom::idx;
  const int states[8] = {ix::u, ix::v, ix::w, ix::p, ix::q, ix::r, ix::phi, ix::theta};
  eom::Commands cmd;
  cmd.commandSpeed = U;
  eom::Workspace ws;
  const eom::StateVector x0 = eom::straightAhead(U);
  const double L = model.length();
  LinearisedModel lin;
  lin.speed = U;
  for (int j = 0; j < 8; ++j) {
    // Central differences; steps scaled to each state's natural size.
    const int sj = states[j];
    const double h = (sj <= ix::w ? U : (sj <= ix::r ? U / L : 1.0)) * 1e-6;
    eom::StateVector xp = x0, xm = x0, fp, fm;
    xp[sj] += h;
    xm[sj] -= h;
    eom::stateDerivative(model, ws, xp.data(), cmd, fp.data());
    eom::stateDerivative(model, ws, xm.data(), cmd, fm.data());
    for (int i = 0; i < 8; ++i) lin.A(i, j) = (fp[states[i]] - fm[states[i]]) / (2 * h);
  }
  Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> es(lin.A);
  for (int i = 0; i < 8; ++i) {
    const auto lam = es.eigenvalues()[i];
    lin.eigenvalues.push_back(lam);
    lin.eigenvaluesPrime.push_back(lam * (L / U));
    // Normalise the eigenvector with the nondimensional state scales before measuring shares.
    Eigen::Matrix<std::complex<double>, 8, 1> e = es.eigenvectors().col(i);
    const double scale[8] = {1 / U, 1 / U, 1 / U, L / U, L / U, L / U, 1, 1};
    double total = 0, hor = 0, ver = 0;
    for (int k = 0; k < 8; ++k) {
      const double a = std::norm(e[k] * scale[k]);
      total += a;
      if (k == 1 || k == 5) hor += a;
      if (k == 2 || k == 4 || k == 7) ver += a;
    }
    lin.horizontalShare.push_back(total > 0 ? hor / total : 0);
    lin.verticalShare.push_back(total > 0 ? ver / total : 0);
  }
  return lin;
}

}  // namespace manta::maneuvers
