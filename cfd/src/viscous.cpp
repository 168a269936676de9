#include "manta/cfd/viscous.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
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

double hoernerJunctionDragArea(double tc, double t) {
  if (!(tc > 0 && t >= 0)) throw std::invalid_argument("hoernerJunctionDragArea: t/c must be positive, t not negative");
  return std::max(0.0, 0.75 * tc - 0.0003 / (tc * tc)) * t * t;
}

namespace {
// Whether a wing's tip ends in a ring wing's section (a ring strut): the tip's mid-chord point lies
// within the ring's thickness of its chord line, between its leading and trailing edges.
bool tipMeetsRing(const Wing& w, const RingWing& ring) {
  const double r = w.tipRadius(), s = w.leadingEdgeAt(r) + 0.5 * w.chordAt(r);
  if (s < ring.leadingEdge || s > ring.trailingEdge) return false;
  const double C = std::hypot(ring.trailingEdge - ring.leadingEdge, ring.trailingEdgeRadius - ring.leadingEdgeRadius);
  const double f = (s - ring.leadingEdge) / (ring.trailingEdge - ring.leadingEdge);
  const double chordLine = ring.leadingEdgeRadius + f * (ring.trailingEdgeRadius - ring.leadingEdgeRadius);
  return std::abs(r - chordLine) <= ring.thickness * C;
}
}  // namespace

ResistanceBreakdown resistance(const Vehicle& v, const SurfaceMesh& mesh, double U, double rho, double nu,
                               const ResistanceOptions& options) {
  if (!(U > 0 && rho > 0 && nu > 0)) throw std::invalid_argument("resistance: U, rho and nu must be positive");
  auto cf = [&](double Re) { return options.line == FrictionLine::Ittc1957 ? ittc1957(Re) : schoenherr(Re); };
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
    ResistanceBreakdown::Part p{
        "hull", partArea("hull", false), U * L / nu, 0, hoernerBodyFormFactor(2 * hullMaxRadius(*v.hull) / L), 0};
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
  // Ring wings: Re on the section chord, Hoerner's section form factor on its thickness ratio.
  for (const auto& ring : v.rings) {
    const double chord =
        std::hypot(ring.trailingEdge - ring.leadingEdge, ring.trailingEdgeRadius - ring.leadingEdgeRadius);
    double tc = 0;
    for (int k = 1; k < 200; ++k) {
      const auto [so, ro] = ring.point(k / 200.0, +1);
      const auto [si, ri] = ring.point(k / 200.0, -1);
      tc = std::max(tc, std::hypot(so - si, ro - ri) / chord);
    }
    ResistanceBreakdown::Part p{ring.name, partArea(ring.name, false),   U * chord / nu,
                                0,         hoernerSectionFormFactor(tc), 0};
    p.frictionCoefficient = cf(p.reynolds);
    p.drag = q * p.wettedArea * p.frictionCoefficient * p.formFactor;
    out.parts.push_back(p);
  }
  // Junctions: Hoerner's interference drag on the section where it meets the hull (the exposed
  // root, whose chord is the root's on the hull) and, for a strut, where its tip meets a ring.
  if (options.junctionDrag)
    for (const auto& w : v.wings) {
      const double tc = w.section.thickness;
      const double root = exposedRootRadius(w, *v.hull);
      const double sRoot = std::clamp(w.leadingEdgeAt(root) + 0.5 * w.chordAt(root), 0.0, v.hull->length());
      if (root > w.rootRadius || w.rootRadius <= v.hull->radius(sRoot)) {
        const double c = w.chordAt(root);
        out.parts.push_back({w.name + " root", 0, U * c / nu, 0, 0, q * hoernerJunctionDragArea(tc, tc * c)});
      }
      for (const auto& ring : v.rings)
        if (tipMeetsRing(w, ring))
          out.parts.push_back(
              {w.name + " tip", 0, U * w.tipChord / nu, 0, 0, q * hoernerJunctionDragArea(tc, tc * w.tipChord)});
    }
  for (const auto& p : out.parts) out.total += p.drag;
  return out;
}

double allenPerkinsEta(double LoD) {
  const double t = std::clamp((LoD - 6.0) / 4.0, 0.0, 1.0);
  return 0.62 + 0.04 * t;
}

double hullMaxRadius(const HullProfile& hull) {
  const double L = hull.length();
  double r = 0;
  for (int i = 0; i <= 1000; ++i) r = std::max(r, hull.radius(L * i / 1000.0));
  return r;
}

double hullCrossFlowDrag(const HullProfile& hull) {
  return allenPerkinsEta(hull.length() / (2 * hullMaxRadius(hull))) * 1.2;
}

Eigen::Matrix<double, 6, 1> hullCrossFlowLoads(const HullProfile& hull, const Eigen::Vector3d& V,
                                               const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin, double rho,
                                               int strips) {
  return hullCrossFlowLoadsFrom(hull, 0.0, V, Omega, origin, rho, strips);
}

Eigen::Matrix<double, 6, 1> hullCrossFlowLoadsFrom(const HullProfile& hull, double fromStation,
                                                   const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                   const Eigen::Vector3d& origin, double rho, int strips) {
  const double L = hull.length();
  const double Cd = hullCrossFlowDrag(hull);
  Eigen::Matrix<double, 6, 1> F = Eigen::Matrix<double, 6, 1>::Zero();
  const double s0 = std::clamp(fromStation, 0.0, L);
  const double ds = (L - s0) / strips;
  if (!(ds > 0)) return F;
  for (int i = 0; i < strips; ++i) {
    const double s = s0 + (i + 0.5) * ds;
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

namespace {
double sectionArea(const HullProfile& hull, double s) {
  const double r = hull.radius(s);
  return M_PI * r * r;
}
}  // namespace

double steepestAreaDecreaseStation(const HullProfile& hull) {
  const double L = hull.length();
  constexpr int n = 4000;
  const double h = L / n;
  double best = 0, at = L;
  // dS/dξ by central differences; the last few samples of a pointed or cusped tail are kept,
  // the ends themselves (where a profile may be singular) are not.
  for (int i = 1; i < n; ++i) {
    const double s = i * h;
    const double d = (sectionArea(hull, s + h) - sectionArea(hull, s - h)) / (2 * h);
    if (d < best) best = d, at = s;
  }
  return at;
}

double munkFactor(double LoD) {
  if (!(LoD > 1)) throw std::invalid_argument("munkFactor: the fineness ratio must exceed 1");
  const double e = std::sqrt(1 - 1 / (LoD * LoD)), l = std::log((1 + e) / (1 - e));
  const double a0 = 2 * (1 - e * e) / (e * e * e) * (0.5 * l - e);
  const double b0 = 1 / (e * e) - (1 - e * e) / (2 * e * e * e) * l;
  return b0 / (2 - b0) - a0 / (2 - a0);
}

double hullBoundaryLayerThickness(const HullProfile& hull, double s, double U, double nu) {
  if (!(U > 0 && nu > 0)) throw std::invalid_argument("hullBoundaryLayerThickness: U and nu must be positive");
  const double L = hull.length(), sEnd = std::clamp(s, 0.0, L);
  // ∫ r0 c_f/2 ds by the midpoint rule (c_f is integrable at the nose: Re_s^(−1/5)).
  constexpr int n = 400;
  const double h = sEnd / n;
  double integral = 0;
  for (int i = 0; i < n; ++i) {
    const double si = (i + 0.5) * h;
    integral += hull.radius(si) * 0.5 * 0.0592 * std::pow(U * si / nu, -0.2) * h;
  }
  // The layer's momentum area ∫ (u/U)(1 − u/U) r dr over r0 … r0 + δ equals that integral; with
  // the 1/7-power profile it is δ r0 (7/72) + δ² (7/240), which stays finite on a tail cone where
  // the thin-layer θ = integral / r0 would not (the transverse-curvature form of the momentum
  // integral: Granville 1953, DTMB Rep. 849; Patel 1974).
  const double r0 = hull.radius(sEnd), a = 7.0 / 240, b = r0 * 7.0 / 72;
  return (-b + std::sqrt(b * b + 4 * a * integral)) / (2 * a);
}

double boundaryLayerDynamicPressureRatio(double y, double delta) {
  if (!(delta > 0) || y >= delta) return 1;
  if (y <= 0) return 0;
  return std::pow(y / delta, 2.0 / 7.0);
}

double bodyUpwashFactor(double tau) {
  if (!(tau >= 0 && tau < 1)) throw std::invalid_argument("bodyUpwashFactor: a/s must lie in [0, 1)");
  if (tau == 0) return 1;
  const double t2 = tau * tau, t4 = t2 * t2, d = 1 / tau - tau;
  const double num = (1 + t4) * (0.5 * std::atan(0.5 * d) + M_PI / 4) - t2 * (d + 2 * std::atan(tau));
  return 2 / M_PI * num / ((1 - tau) * (1 - tau));
}

SeparatedVortexPair foepplVortexPair(double k) {
  if (!(k > 0 && k <= 1)) throw std::invalid_argument("foepplVortexPair: Munk's factor must lie in (0, 1]");
  // On Föppl's curve (a = 1): r = l + sqrt(l² + 1); the impulse grows monotonically with l.
  auto member = [](double l) {
    const double r = l + std::sqrt(l * l + 1), G = -4 * M_PI * l * (1 - std::pow(r, -4));
    return SeparatedVortexPair{std::sqrt(r * r - l * l), l, G};
  };
  auto impulse = [&](double l) {
    const auto p = member(l);
    const double r2 = p.downstream * p.downstream + l * l;
    return -2 * p.circulation * l * (1 - 1 / r2);
  };
  double lo = 0, hi = 10;
  for (int i = 0; i < 200 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (impulse(mid) < k * M_PI ? lo : hi) = mid;
  }
  return member(0.5 * (lo + hi));
}

Eigen::Vector2d vortexPairVelocity(const SeparatedVortexPair& pair, double a0, double a, const Eigen::Vector2d& point) {
  using C = std::complex<double>;
  const C z(point.x(), point.y());
  C w = 0;  // u − i v
  for (int side : {+1, -1}) {
    const C zk(pair.downstream * a0, side * pair.lateral * a0);
    const double G = side * pair.circulation * a0;  // per unit cross-flow speed
    const C image = a * a / std::conj(zk);
    w += C(0, -G / (2 * M_PI)) / (z - zk) + C(0, G / (2 * M_PI)) / (z - image);
  }
  return {w.real(), -w.imag()};
}

double potentialSectionLiftSlope(double t) {
  if (!(t >= 0 && t < 1)) throw std::invalid_argument("potentialSectionLiftSlope: t/c must lie in [0, 1)");
  return 2 * M_PI * (1 + 4 / (3 * std::sqrt(3.0)) * t);
}

double wingLiftSlope(double A, double halfChordSweep, double a0) {
  if (!(A > 0) || !(a0 > 0)) throw std::invalid_argument("wingLiftSlope: aspect ratio and section slope must be > 0");
  const double kappa = a0 / (2 * M_PI), tl = std::tan(halfChordSweep);
  return 2 * M_PI * A / (2 + std::sqrt(A * A / (kappa * kappa) * (1 + tl * tl) + 4));
}

double viscousCirculationFactor(double t, double A, double halfChordSweep) {
  return wingLiftSlope(A, halfChordSweep, kViscousSectionLiftSlope) /
         wingLiftSlope(A, halfChordSweep, potentialSectionLiftSlope(t));
}

double ringWingLiftSlope(double A, double a0) {
  if (!(A > 0) || !(a0 > 0))
    throw std::invalid_argument("ringWingLiftSlope: aspect ratio and section slope must be > 0");
  return 0.5 * M_PI * a0 / (1 + a0 / (4 * A));
}

double viscousCirculationFactor(const RingWing& ring) {
  const double D = ring.leadingEdgeRadius + ring.trailingEdgeRadius;
  const double c = std::hypot(ring.trailingEdge - ring.leadingEdge, ring.trailingEdgeRadius - ring.leadingEdgeRadius);
  const double A = D / c;
  return ringWingLiftSlope(A, kViscousSectionLiftSlope) /
         ringWingLiftSlope(A, potentialSectionLiftSlope(ring.thickness));
}

double exposedRootRadius(const Wing& w, const HullProfile& hull) {
  // The radial station whose mid-chord point lies on the hull: r = R_hull(s_LE(r) + c(r)/2).
  auto inside = [&](double r) {
    const double s = std::clamp(w.leadingEdgeAt(r) + 0.5 * w.chordAt(r), 0.0, hull.length());
    return r < hull.radius(s);
  };
  double lo = w.rootRadius, hi = w.tipRadius();
  if (!inside(lo)) return lo;  // the root station is already outside the hull
  if (inside(hi)) return hi;   // the whole surface is inside (Vehicle::validate reports it)
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double viscousCirculationFactor(const Wing& w, const HullProfile& hull) {
  const double t = w.section.thickness;  // t/c of every section type (geometry.hpp)
  const double r0 = exposedRootRadius(w, hull), b = w.tipRadius() - r0;
  if (!(b > 0)) return 1.0;
  const double c0 = w.chordAt(r0), area = 0.5 * (c0 + w.tipChord) * b;
  const double A = 2 * b * b / area;
  // Half-chord line: the leading edge's sweep less half the chord's taper per unit span.
  const double halfChord = std::atan(std::tan(w.sweep) - 0.5 * (c0 - w.tipChord) / b);
  return viscousCirculationFactor(t, A, halfChord);
}

double hopkinsSeparationStation(const HullProfile& hull) {
  const double L = hull.length();
  double sMax = 0, rMax = 0;
  for (int i = 0; i <= 4000; ++i) {
    const double s = L * i / 4000.0, r = hull.radius(s);
    if (r > rMax) rMax = r, sMax = s;
  }
  const double x1 = steepestAreaDecreaseStation(hull) / L;
  return std::clamp((0.378 + 0.527 * x1) * L, sMax, L);  // Hopkins (1951), his fig. relating x0 to x1
}

Eigen::Matrix<double, 6, 1> hullViscousLiftLoads(const HullProfile& hull, double separation, const Eigen::Vector3d& V,
                                                 const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin,
                                                 double rho, int strips) {
  Eigen::Matrix<double, 6, 1> F = Eigen::Matrix<double, 6, 1>::Zero();
  const double L = hull.length(), s0 = std::clamp(separation, 0.0, L);
  const double ds = (L - s0) / strips;
  if (!(ds > 0)) return F;
  const double k = munkFactor(L / (2 * hullMaxRadius(hull)));
  // S V_c at a station, and the local axial speed u and Jorgensen's factor cos(α/2), α the local
  // angle between the body-point velocity and the axis.
  auto crossMomentum = [&](double s) -> Eigen::Vector3d {
    const Eigen::Vector3d r = Eigen::Vector3d(-s, 0, 0) - origin;
    const Eigen::Vector3d vb = V + Omega.cross(r);
    return sectionArea(hull, s) * Eigen::Vector3d(0, vb.y(), vb.z());
  };
  Eigen::Vector3d before = crossMomentum(s0);
  for (int i = 0; i < strips; ++i) {
    const double sMid = s0 + (i + 0.5) * ds;
    const Eigen::Vector3d after = crossMomentum(s0 + (i + 1) * ds);
    const Eigen::Vector3d r = Eigen::Vector3d(-sMid, 0, 0) - origin;
    const Eigen::Vector3d vb = V + Omega.cross(r);
    const double u = vb.x(), alpha = std::atan2(std::hypot(vb.y(), vb.z()), std::abs(u));
    // The potential force on the strip is −ρ u Δ(S V_c) (ξ aft); its removal is +ρ u Δ(S V_c).
    const Eigen::Vector3d dF = k * rho * u * std::cos(0.5 * alpha) * (after - before);
    F.head<3>() += dF;
    F.tail<3>() += r.cross(dF);
    before = after;
  }
  return F;
}

std::vector<CrossFlowElement> appendageCrossFlowElements(const Vehicle& v) {
  std::vector<CrossFlowElement> out;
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
        out.push_back({0.25 * (a + b + c + d), dA / area, area});
      }
  }
  return out;
}

Eigen::Matrix<double, 6, 1> appendageCrossFlowLoads(const std::vector<CrossFlowElement>& elements,
                                                    const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                    const Eigen::Vector3d& origin, double rho, double Cdc) {
  Eigen::Matrix<double, 6, 1> F = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& e : elements) {
    const Eigen::Vector3d r = e.x - origin;
    const double vn = (V + Omega.cross(r)).dot(e.n);
    const Eigen::Vector3d dF = -0.5 * rho * Cdc * vn * std::abs(vn) * e.area * e.n;  // opposes the normal motion
    F.head<3>() += dF;
    F.tail<3>() += r.cross(dF);
  }
  return F;
}

Eigen::Matrix<double, 6, 1> appendageCrossFlowLoads(const Vehicle& v, const Eigen::Vector3d& V,
                                                    const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin,
                                                    double rho, double Cdc) {
  return appendageCrossFlowLoads(appendageCrossFlowElements(v), V, Omega, origin, rho, Cdc);
}

}  // namespace manta::cfd
