#include "manta/cfd/viscous.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace manta::cfd {

double ittc1957(double Re) {
  if (!(Re > 100)) throw std::invalid_argument("ittc1957: Reynolds number out of range");
  const double d = std::log10(Re) - 2;
  return 0.075 / (d * d);
}

double schoenherr(double Re) {
  if (!(Re > 100)) throw std::invalid_argument("schoenherr: Reynolds number out of range");
  double cf = ittc1957(Re);  // start close, then Newton on f(cf) = 0.242/sqrt(cf) − log10(Re cf)
  for (int i = 0; i < 50; ++i) {
    const double f = 0.242 / std::sqrt(cf) - std::log10(Re * cf);
    const double df = -0.121 / (cf * std::sqrt(cf)) - 1 / (cf * std::log(10.0));
    const double step = f / df;
    cf -= step;
    if (std::abs(step) < 1e-15 * cf) break;
  }
  return cf;
}

double hoernerBodyFormFactor(double d) { return 1 + 1.5 * std::pow(d, 1.5) + 7 * std::pow(d, 3); }
double hoernerSectionFormFactor(double t) { return 1 + 2 * t + 60 * std::pow(t, 4); }

ResistanceBreakdown resistance(const Vehicle& v, const SurfaceMesh& mesh, double U, double rho, double nu,
                               FrictionLine line) {
  if (!(U > 0 && rho > 0 && nu > 0)) throw std::invalid_argument("resistance: U, rho and nu must be positive");
  auto cf = [&](double Re) { return line == FrictionLine::Ittc1957 ? ittc1957(Re) : schoenherr(Re); };
  const double q = 0.5 * rho * U * U;
  ResistanceBreakdown out;
  auto partArea = [&](const std::string& name, bool withCaps) {
    double a = 0;
    for (const auto& p : mesh.parts) {
      const bool match = p.name == name || (withCaps && p.name == name + "_tip");
      if (!match || !p.wetted) continue;
      for (int i = p.firstPanel; i < p.firstPanel + p.panelCount; ++i)
        if (mesh.covered.empty() || !mesh.covered[i]) a += mesh.area(i);
    }
    return a;
  };
  // Hull: Re on its length, Hoerner's body form factor for its fineness ratio.
  {
    const double L = v.hull->length();
    double Rmax = 0;
    for (int i = 0; i <= 1000; ++i) Rmax = std::max(Rmax, v.hull->radius(L * i / 1000.0));
    ResistanceBreakdown::Part p{"hull", partArea("hull", false), U * L / nu, 0, hoernerBodyFormFactor(2 * Rmax / L), 0};
    p.frictionCoefficient = cf(p.reynolds);
    p.drag = q * p.wettedArea * p.frictionCoefficient * p.formFactor;
    out.parts.push_back(p);
  }
  for (const auto& w : v.wings) {
    const double meanChord = 0.5 * (w.rootChord + w.tipChord);
    // Thickness ratio of the section at its thickest point (sampled).
    double tc = 0;
    for (int k = 0; k <= 200; ++k) tc = std::max(tc, 2 * w.section.halfThickness(k / 200.0, meanChord) / meanChord);
    ResistanceBreakdown::Part p{w.name, partArea(w.name, true), U * meanChord / nu, 0, hoernerSectionFormFactor(tc), 0};
    p.frictionCoefficient = cf(p.reynolds);
    p.drag = q * p.wettedArea * p.frictionCoefficient * p.formFactor;
    out.parts.push_back(p);
  }
  for (const auto& p : out.parts) out.total += p.drag;
  return out;
}

double allenPerkinsEta(double LoD) {
  const double t = std::clamp((LoD - 6.0) / 4.0, 0.0, 1.0);
  return 0.62 + 0.04 * t;
}

Eigen::Matrix<double, 6, 1> hullCrossFlowLoads(const HullProfile& hull, const Eigen::Vector3d& V,
                                               const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin, double rho,
                                               int strips) {
  const double L = hull.length();
  double Rmax = 0;
  for (int i = 0; i <= 1000; ++i) Rmax = std::max(Rmax, hull.radius(L * i / 1000.0));
  const double Cd = allenPerkinsEta(L / (2 * Rmax)) * 1.2;
  Eigen::Matrix<double, 6, 1> F = Eigen::Matrix<double, 6, 1>::Zero();
  const double ds = L / strips;
  for (int i = 0; i < strips; ++i) {
    const double s = (i + 0.5) * ds;
    const Eigen::Vector3d x(-s, 0, 0), r = x - origin;
    const Eigen::Vector3d vb = V + Omega.cross(r);  // body-point velocity
    const Eigen::Vector3d vc(0, vb.y(), vb.z());    // its cross-flow part
    const double Uc = vc.norm();
    if (Uc < 1e-12) continue;
    const Eigen::Vector3d dF = -0.5 * rho * Cd * 2 * hull.radius(s) * Uc * vc * ds;  // opposes the cross-flow
    F.head<3>() += dF;
    F.tail<3>() += r.cross(dF);
  }
  return F;
}

Eigen::Matrix<double, 6, 1> appendageCrossFlowLoads(const Vehicle& v, const Eigen::Vector3d& V,
                                                    const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin,
                                                    double rho, double Cdc) {
  Eigen::Matrix<double, 6, 1> F = Eigen::Matrix<double, 6, 1>::Zero();
  constexpr int nc = 12, ns = 12;  // mean-surface elements along the chord and the span
  for (const auto& w : v.wings) {
    // Mean-surface grid points, each computed once (a root point costs a root-radius solve).
    std::vector<Eigen::Vector3d> g((nc + 1) * (ns + 1));
    for (int i = 0; i <= nc; ++i)
      for (int j = 0; j <= ns; ++j) g[i * (ns + 1) + j] = wingPoint(w, *v.hull, double(i) / nc, double(j) / ns, 0);
    auto at = [&](int i, int j) -> const Eigen::Vector3d& { return g[i * (ns + 1) + j]; };
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j < ns; ++j) {
        const Eigen::Vector3d &a = at(i, j), &b = at(i + 1, j), &c = at(i + 1, j + 1), &d = at(i, j + 1);
        const Eigen::Vector3d dA = 0.5 * (c - a).cross(d - b);  // vector area (either side)
        const double area = dA.norm();
        if (area < 1e-14) continue;
        const Eigen::Vector3d n = dA / area, x = 0.25 * (a + b + c + d), r = x - origin;
        const double vn = (V + Omega.cross(r)).dot(n);
        const Eigen::Vector3d dF = -0.5 * rho * Cdc * vn * std::abs(vn) * area * n;  // opposes the normal motion
        F.head<3>() += dF;
        F.tail<3>() += r.cross(dF);
      }
  }
  return F;
}

}  // namespace manta::cfd
