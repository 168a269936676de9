#include "manta/cfd/captive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "manta/cfd/panel_method.hpp"
#include "manta/cfd/viscous.hpp"
#include "manta/coefficients/coefficient_set.hpp"
#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"
#include "manta/common/units.hpp"

namespace manta::cfd {

namespace {

// The name of the mesh part behind each solver panel (a wing "w" owns the parts "w" and "w_tip").
std::vector<const std::string*> partNames(const PanelSolver& solver) {
  const SurfaceMesh& mesh = solver.mesh();
  std::vector<const std::string*> ofMeshPanel(mesh.panels.size(), nullptr);
  for (const auto& p : mesh.parts)
    for (int k = p.firstPanel; k < p.firstPanel + p.panelCount; ++k) ofMeshPanel[k] = &p.name;
  std::vector<const std::string*> out(solver.panelCount());
  for (int i = 0; i < solver.panelCount(); ++i) out[i] = ofMeshPanel[solver.meshPanel(i)];
  return out;
}

class PanelCaptiveSolver final : public CaptiveSolver {
 public:
  PanelCaptiveSolver(const Vehicle& v, const PanelCaptiveOptions& o, const CaptiveReference& ref)
      : vehicle_(v), options_(o), ref_(ref) {
    vehicle_.validate();
    options_.validate();
    separation_ = hopkinsSeparationStation(*vehicle_.hull);
    // Hopkins' lift and the pair it sheds rest on Munk's k2 − k1 of a slender hull: none for a sphere.
    const HullProfile& hull = *vehicle_.hull;
    const double fineness = hull.length() / (2 * hullMaxRadius(hull));
    if (options_.hullViscousLift && !(fineness > 1.01))
      throw std::invalid_argument(
          fmt::format("panel solver: the viscous hull lift (Hopkins) needs a slender hull, length/diameter above 1.01 "
                      "(this one: {:.3f}); switch it off (--without hull-lift)",
                      fineness));
    if (fineness > 1.01) vortexPair_ = foepplVortexPair(munkFactor(fineness));
  }
  std::string name() const override { return "panel"; }

  CaptiveRun run(const CaptiveCondition& c) override {
    const auto t0 = std::chrono::steady_clock::now();
    if (!(c.speed > 0)) throw std::invalid_argument("captive condition: speed must be positive");
    const bool linearised = options_.deflection == DeflectionModel::Linearised;
    auto& entry = linearised ? solverFor(0, 0, 0) : solverFor(c.rudder, c.sternPlanes, c.bowPlanes);
    const Eigen::Vector3d V = c.velocity(), Omega = c.rotation(), origin(-ref_.originAftOfNose, 0, 0);
    CaptiveRun r;
    r.condition = c;
    r.solver = name();
    std::vector<Eigen::Vector3d> normals;
    const bool deflected = c.rudder != 0 || c.sternPlanes != 0 || c.bowPlanes != 0;
    if (linearised && deflected) normals = deflectedNormals(*entry.solver, c);
    const auto* bc = normals.empty() ? nullptr : &normals;
    const std::vector<double>* scale = options_.appendageBoundaryLayer ? &boundaryLayerScale(entry, c.speed) : nullptr;
    const std::vector<double>* kappa = options_.viscousSectionLift ? &circulationScale(entry) : nullptr;
    const auto flow = entry.solver->steadyMotion(V, Omega, origin, bc, kappa);
    // The potential-flow loads (kept apart: the linearised deflection's corrections below use them).
    const Eigen::Matrix<double, 6, 1> potential =
        entry.solver->motionLoads(flow, V, Omega, ref_.rho, origin, bc, scale);
    r.loads = potential;
    // d'Alembert: the undeflected axial flow's exact axial force is its induced drag (Trefftz
    // plane), and what the pressure integral gives beyond it is the discretisation's residue
    // (and the boundary-layer scale's, which breaks the closed-surface balance); that residue,
    // scaled with u², is taken out of every run, so friction and junction drag alone carry the
    // resistance. It vanishes as the mesh is refined (docs/panel_method.md, d'Alembert's row).
    if (options_.dAlembert && V.x() != 0) {
      const Eigen::Vector3d axialOnly(V.x(), 0, 0);
      const auto still = entry.solver->steadyMotion(axialOnly, Eigen::Vector3d::Zero(), origin, nullptr, kappa);
      const double pressure =
          entry.solver->motionLoads(still, axialOnly, Eigen::Vector3d::Zero(), ref_.rho, origin, nullptr, scale)[0];
      r.loads[0] -= pressure + entry.solver->trefftz(still, std::abs(V.x()), ref_.rho).inducedDrag;
    }
    // The axial flow alone (same deflections and roll rate), the reference of both tail corrections
    // below: solved once, when the first of them needs it.
    const Eigen::Vector3d Vaxial(V.x(), 0, 0), roll(Omega.x(), 0, 0);
    std::optional<PanelSolver::FlowSolution> axialFlow;
    auto axial = [&]() -> const PanelSolver::FlowSolution& {
      if (!axialFlow) axialFlow = entry.solver->steadyMotion(Vaxial, roll, origin, bc, kappa);
      return *axialFlow;
    };
    // Fins in the separated afterbody flow: their cross-flow share without the body's upwash. The
    // share is the fins' loads in this run less those in the axial flow alone (same deflections and
    // the same roll rate: a rolling circular hull induces no upwash, so roll stays in the reference).
    if (options_.tailInHullWake && (std::abs(V.y()) + std::abs(V.z()) + std::hypot(Omega.y(), Omega.z()) > 0)) {
      const auto& weight = wakeWeights(entry);
      if (!weight.empty()) {
        std::vector<double> w = weight;
        if (scale)
          for (std::size_t i = 0; i < w.size(); ++i) w[i] *= (*scale)[i];
        r.loads += entry.solver->motionLoads(flow, V, Omega, ref_.rho, origin, bc, &w) -
                   entry.solver->motionLoads(axial(), Vaxial, roll, ref_.rho, origin, bc, &w);
      }
    }
    // The afterbody's vortex pair at the tail (tailVortex): the fins' lift in a uniform cross-flow equal
    // to the hull's at ξ0 (body-point velocity there), weighted per fin by the pair's induced incidence.
    if (options_.tailVortex && options_.hullViscousLift) {
      const Eigen::Vector3d atSeparation = V + Omega.cross(Eigen::Vector3d(-separation_, 0, 0) - origin);
      const Eigen::Vector2d cross(-atSeparation.y(), -atSeparation.z());  // the fluid's, relative to the hull
      if (cross.norm() > 1e-9 * c.speed) {
        std::vector<double> w = vortexWeights(entry, cross.normalized());
        if (!w.empty()) {
          if (scale)
            for (std::size_t i = 0; i < w.size(); ++i) w[i] *= (*scale)[i];
          const Eigen::Vector3d Vuniform(V.x(), atSeparation.y(), atSeparation.z());
          const auto uniform = entry.solver->steadyMotion(Vuniform, roll, origin, bc, kappa);
          r.loads += entry.solver->motionLoads(uniform, Vuniform, roll, ref_.rho, origin, bc, &w) -
                     entry.solver->motionLoads(axial(), Vaxial, roll, ref_.rho, origin, bc, &w);
        }
      }
    }
    if (linearised && deflected) {
      // The same motion undeflected, and its loads with the same pressure scale.
      const auto plain = entry.solver->steadyMotion(V, Omega, origin, nullptr, kappa);
      const auto untouched = entry.solver->motionLoads(plain, V, Omega, ref_.rho, origin, nullptr, scale);
      // Linearised deflection in the hull's boundary layer: the layer scales the deflected surfaces'
      // pressure, and the lift a deflected surface carries over onto the hull, a fixed proportion of
      // its own in slender-body theory (k_B(W)/k_W(B), Pitts, Nielsen & Kaattari 1957), falls with
      // it: the hull's part of the deflection's loads is scaled by the fraction of their lateral
      // deflection load the surfaces keep in the layer.
      double kept = 1;
      if (scale) {
        const auto& onHull = hullPanels(entry);
        const Eigen::Matrix<double, 6, 1> hull =
            entry.solver->motionLoads(flow, V, Omega, ref_.rho, origin, bc, &onHull) -
            entry.solver->motionLoads(plain, V, Omega, ref_.rho, origin, nullptr, &onHull);
        const Eigen::Matrix<double, 6, 1> layer = potential - untouched - hull;
        const Eigen::Matrix<double, 6, 1> free = entry.solver->motionLoads(flow, V, Omega, ref_.rho, origin, bc) -
                                                 entry.solver->motionLoads(plain, V, Omega, ref_.rho, origin) - hull;
        const double unscaled = free.segment<2>(1).norm();
        if (unscaled > 0) kept = layer.segment<2>(1).norm() / unscaled;
        r.loads -= (1 - kept) * hull;
      }
      // X from the Trefftz plane (PanelCaptiveOptions::deflectionDrag). The induced drag of a surface
      // in the hull's boundary layer falls with the square of its lift there (strip theory scales the
      // pressure, not the wake), so the increment is scaled by the square of the kept fraction.
      if (options_.deflectionDrag) {
        const double induced = entry.solver->trefftz(flow, c.speed, ref_.rho).inducedDrag -
                               entry.solver->trefftz(plain, c.speed, ref_.rho).inducedDrag;
        r.loads[0] += untouched[0] - potential[0] - kept * kept * induced;
      }
    }
    // Viscous corrections: skin friction and form drag. Friction is tangential to a slender
    // body, so it acts along the body axis, on the axial flow (R(U) u/U); the lateral viscous
    // loads are the cross-flow model's (resolving the drag along the motion instead would add
    // a spurious linear side force −R sin β).
    if (options_.friction) {
      const double drag = resistance(entry.vehicle, entry.solver->mesh(), c.speed, ref_.rho, ref_.nu,
                                     {.junctionDrag = options_.junctionDrag})
                              .total;
      r.loads[0] -= drag * V.x() / c.speed;
    }
    // Hull viscous lift: the afterbody's potential cross force lost to separation (Hopkins 1951).
    if (options_.hullViscousLift)
      r.loads += hullViscousLiftLoads(*entry.vehicle.hull, separation_, V, Omega, origin, ref_.rho);
    // Hull viscous cross-flow (the source of the nonlinear v|v|, w|w|, r|r|, q|q| terms), over the
    // whole length or, in Hopkins' combination with the lift model, aft of ξ0.
    if (options_.hullCrossFlow)
      r.loads += hullCrossFlowLoadsFrom(*entry.vehicle.hull,
                                        options_.hullViscousLift && options_.hopkinsCrossFlow ? separation_ : 0.0, V,
                                        Omega, origin, ref_.rho);
    // Nonlinear appendage lift (cross-flow concept), on the surfaces at this run's deflections.
    if (options_.appendageCrossFlow)
      r.loads += appendageCrossFlowLoads(crossFlowElements(c), V, Omega, origin, ref_.rho);
    const double q = 0.5 * ref_.rho * c.speed * c.speed, L = ref_.length;
    r.prime.head<3>() = r.loads.head<3>() / (q * L * L);
    r.prime.tail<3>() = r.loads.tail<3>() / (q * L * L * L);
    r.panels = entry.solver->panelCount();
    r.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  int size() override { return solverFor(0, 0, 0).solver->panelCount(); }
  std::optional<Eigen::Matrix<double, 6, 6>> addedMass() override {
    return solverFor(0, 0, 0).solver->addedMass(ref_.rho, Eigen::Vector3d(-ref_.originAftOfNose, 0, 0));
  }

 private:
  struct Entry {
    Vehicle vehicle;
    std::unique_ptr<PanelSolver> solver;
    std::map<double, std::vector<double>> boundaryLayerScale;  ///< per speed: per solver panel
    std::optional<std::vector<double>> wakeWeights;            ///< per panel, on fins aft of ξ0
    std::optional<std::vector<double>> circulationScale;       ///< per trailing edge of the mesh
    std::optional<std::vector<double>> hullPanels;             ///< per panel: 1 on the hull, 0 elsewhere
  };
  // The appendages' cross-flow elements at a run's deflections, built once per deflection state.
  const std::vector<CrossFlowElement>& crossFlowElements(const CaptiveCondition& c) {
    const auto key = std::make_tuple(c.rudder, c.sternPlanes, c.bowPlanes);
    auto it = crossFlowElements_.find(key);
    if (it == crossFlowElements_.end())
      it = crossFlowElements_
               .emplace(key, appendageCrossFlowElements(deflect(vehicle_, c.rudder, c.sternPlanes, c.bowPlanes)))
               .first;
    return it->second;
  }
  std::map<std::tuple<double, double, double>, std::vector<CrossFlowElement>> crossFlowElements_;
  // Per trailing edge of the mesh: the viscous circulation factor of the wing that sheds it.
  const std::vector<double>& circulationScale(Entry& e) const {
    if (e.circulationScale) return *e.circulationScale;
    std::vector<double> kappa;
    for (const auto& te : e.solver->mesh().trailingEdges) {
      double k = 1;
      for (const auto& w : e.vehicle.wings)
        if (w.name == te.part) k = viscousCirculationFactor(w, *e.vehicle.hull);
      for (const auto& r : e.vehicle.rings)
        if (r.name == te.part) k = viscousCirculationFactor(r);
      kappa.push_back(k);
    }
    e.circulationScale = std::move(kappa);
    return *e.circulationScale;
  }
  // The station [m aft of the nose] and radius [m] of a ring wing's mid-chord circle.
  static std::pair<double, double> ringMidChord(const RingWing& ring) {
    const auto [so, ro] = ring.point(0.5, +1);
    const auto [si, ri] = ring.point(0.5, -1);
    return {0.5 * (so + si), 0.5 * (ro + ri)};
  }
  // Per solver panel: (1/K_W(B) − 1)(1 + τ)²/K_W(B) on the panels of each fin whose root mid-chord
  // lies aft of ξ0 (τ = hull radius there / tip radius), 1/(1 − a²/R²) − 1 on those of each ring
  // wing aft of it, 0 elsewhere; empty when nothing qualifies.
  const std::vector<double>& wakeWeights(Entry& e) const {
    if (e.wakeWeights) return *e.wakeWeights;
    const HullProfile& hull = *e.vehicle.hull;
    std::map<std::string, double> weightOf;
    for (const auto& w : e.vehicle.wings) {
      const double sMid = w.leadingEdgeAt(w.rootRadius) + 0.5 * w.rootChord;
      if (sMid <= separation_) continue;
      // The fin's lift falls from K_W(B) L_iso to L_iso, and the lift it carries over onto the
      // hull, K_B(W)/K_W(B) of its own with K_W(B) + K_B(W) = (1 + τ)² (Pitts et al. 1957), with
      // it; the carry-over acts at the fin's stations, so both are applied on the fin's panels.
      const double tau = std::clamp(hull.radius(sMid) / w.tipRadius(), 0.0, 0.99), K = bodyUpwashFactor(tau);
      weightOf[w.name] = weightOf[w.name + "_tip"] = (1 / K - 1) * (1 + tau) * (1 + tau) / K;
    }
    // A ring wing aft of ξ0 takes the cos θ part of the radial velocity round it, which potential flow
    // gives as (1 − a²/R²) of the cross-flow (the local hull's doublet); without the hull's cross-flow
    // response it is the whole cross-flow, so the ring's share is divided by that blockage.
    for (const auto& ring : e.vehicle.rings) {
      const auto [sMid, R] = ringMidChord(ring);
      if (sMid <= separation_) continue;
      const double a = hull.radius(std::clamp(sMid, 0.0, hull.length())), blockage = 1 - a * a / (R * R);
      if (blockage > 0) weightOf[ring.name] = 1 / blockage - 1;
    }
    std::vector<double> weight;
    if (!weightOf.empty()) {
      const auto names = partNames(*e.solver);
      weight.assign(names.size(), 0.0);
      for (std::size_t i = 0; i < names.size(); ++i)
        if (const auto it = weightOf.find(*names[i]); it != weightOf.end()) weight[i] = it->second;
    }
    e.wakeWeights = std::move(weight);
    return *e.wakeWeights;
  }
  // Per panel, the afterbody vortex pair's weight for a cross-flow at ξ0 along `along` (unit, y–z of
  // body axes, the fluid's direction): ū (1 + τ)² / K_W(B)² on the panels of each fin aft of ξ0, ū the
  // pair's chord-weighted induced velocity normal to the fin over the cross-flow's component there.
  std::vector<double> vortexWeights(Entry& e, const Eigen::Vector2d& along) const {
    const HullProfile& hull = *e.vehicle.hull;
    const double L = hull.length(), a0 = hull.radius(separation_);
    const SeparatedVortexPair& pair = vortexPair_;
    const Eigen::Vector2d lateral(-along.y(), along.x());
    std::map<std::string, double> weightOf;
    for (const auto& w : e.vehicle.wings) {
      const double sMid = w.leadingEdgeAt(w.rootRadius) + 0.5 * w.rootChord;
      if (sMid <= separation_) continue;
      const Eigen::Vector3d es = w.spanDirection(), et = w.thicknessDirection();
      const Eigen::Vector2d span(es.y(), es.z()), normal(et.y(), et.z());
      const double facing = along.dot(normal);
      if (std::abs(facing) < 1e-6) continue;  // parallel to the cross-flow: no lift from it, none induced
      const double a = hull.radius(sMid), root = std::max(exposedRootRadius(w, hull), a), tip = w.tipRadius();
      double induced = 0, chords = 0;
      constexpr int n = 40;
      for (int k = 0; k < n; ++k) {
        const double r = root + (k + 0.5) / n * (tip - root), chord = w.chordAt(r);
        const Eigen::Vector2d p = r * span;
        const Eigen::Vector2d u = vortexPairVelocity(pair, a0, a, {p.dot(along), p.dot(lateral)});
        induced += chord * (u.x() * along + u.y() * lateral).dot(normal), chords += chord;
      }
      const double ubar = induced / chords / facing;
      const double tau = std::clamp(a / tip, 0.0, 0.99), K = bodyUpwashFactor(tau);
      weightOf[w.name] = weightOf[w.name + "_tip"] = ubar * (1 + tau) * (1 + tau) / (K * K);
    }
    // A ring wing's lift follows the cos θ part of the radial velocity round it (θ from the cross-flow),
    // which potential flow gives as (1 − a²/R²) of the cross-flow (the local hull's doublet); the pair
    // changes it by c/(1 − a²/R²), c the pair's cos θ part at the ring's mid-chord circle.
    for (const auto& ring : e.vehicle.rings) {
      const auto [sMid, R] = ringMidChord(ring);
      if (sMid <= separation_) continue;
      const double a = hull.radius(std::clamp(sMid, 0.0, L)), blockage = 1 - a * a / (R * R);
      constexpr int n = 72;
      double c = 0;
      for (int k = 0; k < n; ++k) {
        const double theta = 2 * M_PI * (k + 0.5) / n;
        const Eigen::Vector2d u = vortexPairVelocity(pair, a0, a, {R * std::cos(theta), R * std::sin(theta)});
        c += (u.x() * std::cos(theta) + u.y() * std::sin(theta)) * std::cos(theta) * 2 / n;
      }
      if (blockage > 0) weightOf[ring.name] = c / blockage;
    }
    if (weightOf.empty()) return {};
    const auto names = partNames(*e.solver);
    std::vector<double> weight(names.size(), 0.0);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (const auto it = weightOf.find(*names[i]); it != weightOf.end()) weight[i] = it->second;
    return weight;
  }
  // The local dynamic-pressure ratio (u/U)² of each appendage panel in the hull's boundary
  // layer at speed U (1 on the hull and outside the layer); computed once per speed.
  const std::vector<double>& boundaryLayerScale(Entry& e, double U) const {
    auto it = e.boundaryLayerScale.find(U);
    if (it != e.boundaryLayerScale.end()) return it->second;
    const SurfaceMesh& mesh = e.solver->mesh();
    std::set<std::string> wingParts;
    for (const auto& w : e.vehicle.wings) wingParts.insert({w.name, w.name + "_tip"});
    for (const auto& r : e.vehicle.rings) wingParts.insert(r.name);  // its inner surface may lie in the layer
    const auto names = partNames(*e.solver);
    const HullProfile& hull = *e.vehicle.hull;
    std::map<int, double> delta;  // δ per station, on a grid of L/400
    const double L = hull.length();
    std::vector<double> scale(e.solver->panelCount(), 1.0);
    for (int i = 0; i < int(scale.size()); ++i) {
      if (!wingParts.count(*names[i])) continue;
      const Eigen::Vector3d x = mesh.centroid(e.solver->meshPanel(i));
      const double s = std::clamp(-x.x(), 0.0, L);
      const int station = int(std::lround(s / L * 400));
      auto d = delta.find(station);
      if (d == delta.end())
        d = delta.emplace(station, hullBoundaryLayerThickness(hull, station * L / 400, U, ref_.nu)).first;
      const double wall = std::hypot(x.y(), x.z()) - hull.radius(s);
      scale[i] = boundaryLayerDynamicPressureRatio(wall, d->second);
    }
    return e.boundaryLayerScale.emplace(U, std::move(scale)).first->second;
  }
  // Per solver panel, 1 on the hull and 0 on every appendage and ring wing (a pressure weight).
  const std::vector<double>& hullPanels(Entry& e) const {
    if (e.hullPanels) return *e.hullPanels;
    std::set<std::string> appendages;
    for (const auto& w : e.vehicle.wings) appendages.insert({w.name, w.name + "_tip"});
    for (const auto& r : e.vehicle.rings) appendages.insert(r.name);
    const auto names = partNames(*e.solver);
    std::vector<double> mask(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) mask[i] = appendages.count(*names[i]) ? 0.0 : 1.0;
    e.hullPanels = std::move(mask);
    return *e.hullPanels;
  }
  static Vehicle deflect(Vehicle v, double dr, double ds, double db) {
    for (auto& w : v.wings) w.setCommands(dr, ds, db);
    return v;
  }
  // Linearised deflection: the normals of each deflected surface (its sides and tip) turned
  // by the surface's rotation.
  std::vector<Eigen::Vector3d> deflectedNormals(const PanelSolver& solver, const CaptiveCondition& c) const {
    const Vehicle v = deflect(vehicle_, c.rudder, c.sternPlanes, c.bowPlanes);
    std::map<std::string, Eigen::Matrix3d> rotation;
    for (const auto& w : v.wings)
      if (w.deflected()) {
        rotation[w.name] = deflectionRotation(w);
        rotation[w.name + "_tip"] = rotation[w.name];
      }
    auto n = solver.normals();
    const auto names = partNames(solver);
    for (int i = 0; i < int(n.size()); ++i) {
      const auto it = rotation.find(*names[i]);
      if (it != rotation.end()) n[i] = it->second * n[i];
    }
    return n;
  }
  // One factorised matrix per geometry: the undeflected vehicle, and with the Geometry
  // deflection model one per deflection state.
  Entry& solverFor(double dr, double ds, double db) {
    const auto key = std::make_tuple(dr, ds, db);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    Entry e{deflect(vehicle_, dr, ds, db), nullptr, {}, std::nullopt, std::nullopt, std::nullopt};
    MeshOptions mesh = options_.mesh;
    mesh.ringKutta = options_.ringLift;
    e.solver = std::make_unique<PanelSolver>(buildMesh(e.vehicle, mesh), options_.wake);
    return cache_.emplace(key, std::move(e)).first->second;
  }

  Vehicle vehicle_;
  PanelCaptiveOptions options_;
  CaptiveReference ref_;
  double separation_ = 0;           ///< Hopkins' ξ0 [m aft of the nose]
  SeparatedVortexPair vortexPair_;  ///< Föppl's pair shed at ξ0 (positions in hull radii there)
  std::map<std::tuple<double, double, double>, Entry> cache_;
};

}  // namespace

std::unique_ptr<CaptiveSolver> makePanelCaptiveSolver(const Vehicle& vehicle, const PanelCaptiveOptions& options,
                                                      const CaptiveReference& reference) {
  return std::make_unique<PanelCaptiveSolver>(vehicle, options, reference);
}

std::unique_ptr<CaptiveSolver> makePanelCaptiveSolver(const Vehicle& vehicle, const MeshOptions& mesh,
                                                      const CaptiveReference& reference) {
  PanelCaptiveOptions o;
  o.mesh = mesh;
  return makePanelCaptiveSolver(vehicle, o, reference);
}

Eigen::Matrix<double, 6, 6> addedMassPrime(const Eigen::Matrix<double, 6, 6>& M, double rho, double L) {
  Eigen::Matrix<double, 6, 6> P;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) P(i, j) = M(i, j) / (0.5 * rho * std::pow(L, 3 + (i >= 3) + (j >= 3)));
  return P;
}

std::vector<CaptiveCondition> seedMatrix() {
  std::vector<CaptiveCondition> m;
  for (int i = 0; i < 6; ++i) m.push_back({CaptiveTest::Straight, 3.046 + i * (9.255 - 3.046) / 5});
  for (int d = -14; d <= 14; d += 2) {
    CaptiveCondition c{CaptiveTest::Drift, 3.0};
    c.drift = d / kDegPerRad;
    m.push_back(c);
  }
  for (int a = -14; a <= 14; a += 2) {
    CaptiveCondition c{CaptiveTest::Incidence, 3.0};
    c.incidence = a / kDegPerRad;
    m.push_back(c);
  }
  for (int d = -10; d <= 10; d += 5) {
    CaptiveCondition c{CaptiveTest::Rudder, 3.3436};
    c.rudder = d / kDegPerRad;
    m.push_back(c);
  }
  for (int d = -10; d <= 10; d += 5) {
    CaptiveCondition c{CaptiveTest::SternPlanes, 3.3436};
    c.sternPlanes = d / kDegPerRad;
    m.push_back(c);
  }
  for (const CaptiveTest test : {CaptiveTest::ArmYaw, CaptiveTest::ArmPitch})
    for (int R = 10; R <= 16; R += 2) {
      CaptiveCondition c{test, 3.0};
      c.armRadius = R;
      m.push_back(c);
    }
  return m;
}

std::vector<CaptiveCondition> embeddedMatrix(double length, double speed) {
  if (!(length > 0)) throw std::invalid_argument("embeddedMatrix: the reference length must be positive");
  if (!(speed > 0)) throw std::invalid_argument("embeddedMatrix: the test speed must be positive");
  std::vector<CaptiveCondition> m = seedMatrix();
  if (speed != kSeedSpeed || length != kSeedLength)
    for (auto& c : m) {
      c.speed *= speed / kSeedSpeed;
      if (c.armRadius != 0) c.armRadius *= length / kSeedLength;
    }
  // Steady roll of both senses, p′ = ±0.02 … ±0.2 (a turning submarine's roll rates reach p′ ≈ 0.1): K′p
  // and K′p|p| from the fits.
  for (double rate : {-0.2, -0.1, -0.05, -0.02, 0.02, 0.05, 0.1, 0.2}) {
    CaptiveCondition c{CaptiveTest::Roll, speed};
    c.armRadius = length / rate;
    m.push_back(c);
  }
  // Slow rotation of both senses, r′ = q′ = ±0.01 and ±0.05 (R = ±100 L, ±20 L), so the fitted
  // linear rotary terms are slopes at r′ → 0 and the seed's R = 10–16 m give the nonlinear ones.
  for (const CaptiveTest test : {CaptiveTest::ArmYaw, CaptiveTest::ArmPitch})
    for (double rate : {-0.05, -0.01, 0.01, 0.05}) {
      CaptiveCondition c{test, speed};
      c.armRadius = length / rate;
      m.push_back(c);
    }
  return m;
}

void switchOffCorrections(PanelCaptiveOptions& options, const std::vector<std::string>& names) {
  for (const auto& n : names) {
    bool known = false;
    for (const auto& c : kViscousCorrections)
      if (c.name == n) c.switchOff(options), known = true;
    if (!known) {
      std::string list;
      for (const auto& c : kViscousCorrections) list += (list.empty() ? "" : ", ") + std::string(c.name);
      throw std::invalid_argument("unknown correction \"" + n + "\" (known: " + list + ")");
    }
  }
}

int CaptiveBatch::failed() const {
  return int(std::count_if(failures.begin(), failures.end(), [](const auto& f) { return !f.pending; }));
}
int CaptiveBatch::pending() const { return int(failures.size()) - failed(); }

namespace {
// A captive CSV that a batch will append to or replace: the same columns and the same campaign,
// or it is refused before anything runs; a last row torn by a kill (no newline) is cut off.
void checkCaptiveCsv(const std::filesystem::path& csv, const std::string& key, const MessageHandler& messages) {
  if (!std::filesystem::exists(csv) || std::filesystem::file_size(csv) == 0) return;
  std::string text = manta::readTextFile(csv);
  if (text.back() != '\n') {
    const auto cut = text.rfind('\n');
    text.resize(cut == std::string::npos ? 0 : cut + 1);
    notify(messages, MessageLevel::Warning,
           fmt::format("  {}: its last row was torn (a killed batch) and is dropped", csv.string()));
    manta::writeFileAtomic(csv, text);
    if (text.empty()) return;
  }
  const std::string header = coefficients::captiveCsvHeader();
  if (text.compare(0, header.size(), header) != 0) {
    // Another layout (an older manta's, or another file): kept beside, never appended to or lost.
    std::filesystem::path aside;
    for (int n = 1; aside.empty() || std::filesystem::exists(aside); ++n)
      aside = csv.string() + fmt::format(".{}.old", n);
    std::filesystem::rename(csv, aside);
    notify(messages, MessageLevel::Warning,
           fmt::format("  {}: other columns than this manta writes (an older version?): kept as {}", csv.string(),
                       aside.string()));
    return;
  }
  if (text.size() == header.size()) return;
  const auto table = coefficients::parseCaptiveCsv(text, csv.string());
  if (table.campaign != key)
    throw manta::InputError(
        csv.string(), "campaign",
        fmt::format("holds runs of campaign \"{}\", this batch is campaign \"{}\" (another vehicle file, geometry "
                    "or solver settings): write to another folder or remove the file, so the two are not mixed",
                    table.campaign, key));
}
}  // namespace

CaptiveBatch runMatrix(CaptiveSolver& solver, const std::vector<CaptiveCondition>& matrix,
                       const std::filesystem::path& csv, const CaptiveStore& store, const MessageHandler& messages) {
  const auto t0 = std::chrono::steady_clock::now();
  solver.setMessageHandler(messages);
  std::ofstream out;
  if (!csv.empty()) {
    checkCaptiveCsv(csv, store.key, messages);
    if (!csv.parent_path().empty()) std::filesystem::create_directories(csv.parent_path());
  }
  if (!csv.empty() && !store.database) {
    const bool fresh = !std::filesystem::exists(csv) || std::filesystem::file_size(csv) == 0;
    out.open(csv, std::ios::app);
    if (!out) throw std::runtime_error(csv.string() + ": cannot open for writing");
    if (fresh) out << coefficients::captiveCsvHeader() << std::flush;
  }
  CaptiveBatch batch;
  const int total = int(matrix.size());
  for (int i = 0; i < total; ++i) {
    const auto& c = matrix[i];
    std::optional<CaptiveRun> stored;
    if (store.database) stored = store.database->findRun(store.campaign, c);
    if (stored) {
      stored->condition = c;
      stored->solver = solver.name();
      batch.runs.push_back(*stored);
      ++batch.served;
    } else {
      try {
        CaptiveRun r = solver.run(c);
        // A NaN or infinite load is a failed run, never a stored or printed value.
        if (!r.loads.allFinite() || !r.prime.allFinite())
          throw CaptiveRunFailure(
              fmt::format("{} at {} m/s: the solver returned a non-finite load", toString(c.test), c.speed));
        batch.runs.push_back(std::move(r));
      } catch (const CaptiveRunFailure& f) {
        if (!f.pending && store.database) store.database->recordFailure(store.campaign, c, f.what());
        if (!f.pending)
          notify(messages, MessageLevel::Warning,
                 fmt::format("  captive test {}/{} ({}) failed: {}", i + 1, total, toString(c.test), f.what()));
        batch.failures.push_back(f);
        continue;
      }
      ++batch.computed;
      if (store.database) store.database->insertRun(store.campaign, batch.runs.back());  // committed before the next
    }
    if (out) out << coefficients::captiveCsvRow(batch.runs.back(), store.key) << std::flush;  // written as it goes
    notify(messages, MessageLevel::Progress,
           fmt::format("  captive test {}/{} ({}) {:.2f} s{}", i + 1, total, toString(c.test),
                       batch.runs.back().wallTime, stored ? " (from the database)" : ""),
           i + 1, total);
  }
  solver.setMessageHandler({});
  if (store.database) store.database->checkpoint();
  if (store.database && !csv.empty()) {
    // The whole campaign, so that a batch of a few conditions does not drop the earlier ones.
    std::string text = coefficients::captiveCsvHeader();
    for (auto r : store.database->runs(store.campaign)) {
      r.solver = solver.name();
      text += coefficients::captiveCsvRow(r, store.key);
    }
    manta::writeFileAtomic(csv, text);
  }
  batch.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return batch;
}

}  // namespace manta::cfd
