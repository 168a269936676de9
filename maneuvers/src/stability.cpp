#include "manta/maneuvers/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/Polynomials>

#include "manta/coefficients/conversions.hpp"
#include "manta/eom/simulator.hpp"
#include "stability_core.hpp"

namespace manta::maneuvers {

namespace co = manta::coefficients;

namespace {

using detail::PrimeBody;
using detail::primeBody;

}  // namespace

HorizontalStability horizontalStability(const co::CoefficientSet& s) {
  const PrimeBody b = primeBody(s);
  const auto get = [&](const char* key) { return s.get(key); };
  const auto core = detail::horizontalCore<double>(get, b);
  HorizontalStability h;
  h.A = core.A, h.B = core.B, h.C = core.C, h.Gh = core.Gh;
  h.leverSway = core.leverSway, h.leverYaw = core.leverYaw;
  h.rPerRudder = core.rPerRudder, h.vPerRudder = core.vPerRudder;
  const std::complex<double> disc = std::sqrt(std::complex<double>(h.B * h.B - 4 * h.A * h.C));
  h.roots[0] = (-h.B + disc) / (2 * h.A);
  h.roots[1] = (-h.B - disc) / (2 * h.A);
  h.stable = h.B > 0 && h.C > 0;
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
  const double Zw = s.get("Zw"), Mw = s.get("Mw");
  const double Zds = s.get("Zds"), Mds = s.get("Mds");
  const double rho = s.reference.rho, L = s.reference.length;
  const double BGW = s.mass.cg[2] * s.mass.weight - s.mass.cb[2] * s.mass.buoyancy;  // zG W - zB B [N m]
  const auto get = [&](const char* key) { return s.get(key); };
  const auto core = detail::verticalCore<double>(get, b, BGW, rho, L, U);
  VerticalStability v;
  v.speed = U;
  v.Mtheta = core.Mtheta;
  v.a3 = core.a3, v.a2 = core.a2, v.a1 = core.a1, v.a0 = core.a0;
  v.Gv = core.Gv, v.leverHeave = core.leverHeave, v.leverPitch = core.leverPitch;
  v.stable = v.a2 > 0 && v.a1 > 0 && v.a0 > 0 && v.a2 * v.a1 > v.a3 * v.a0;
  Eigen::Vector4d poly(v.a0, v.a1, v.a2, v.a3);
  Eigen::PolynomialSolver<double, 3> solver;
  if (v.a3 != 0) {
    solver.compute(poly);
    for (int i = 0; i < 3; ++i) v.roots[i] = solver.roots()[i];
  }
  v.stableAtSomeSpeed = core.stableAtSomeSpeed;
  v.criticalSpeed = core.criticalSpeed;
  v.minimumStableSpeed = core.minimumStableSpeed;
  v.staticCriticalSpeed = core.staticCriticalSpeed;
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
