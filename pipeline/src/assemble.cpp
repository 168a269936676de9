#include "manta/pipeline/assemble.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "manta/cfd/mesh.hpp"
#include "manta/cfd/viscous.hpp"
#include "manta/coefficients/conversions.hpp"
#include "manta/common/input_error.hpp"

namespace manta::pipeline {

namespace co = manta::coefficients;

// The simulator-ready set from the vehicle file alone: the mass properties, propulsion and
// control limits of the file (a base set, if given, fills only what the file lacks), the fits,
// the solver's added masses, the roll damping of its steady-roll runs and the hull strips by its own method.
coefficients::CoefficientSet embeddedCoefficientSet(const std::filesystem::path& vehicleFile,
                                                    const cfd::VehicleFile& vf,
                                                    const std::vector<coefficients::FittedCoefficient>& fitted,
                                                    cfd::CaptiveSolver& solver, int panels,
                                                    const cfd::PanelCaptiveOptions& opt,
                                                    VehicleProperties* properties) {
  std::optional<co::CoefficientSet> base;
  if (!vf.simulation.baseSet.empty())
    base = co::onReference(co::readCoefficientSet(vf.simulation.baseSet), vf.reference.length, "L",
                           vf.reference.originAftOfNose);
  double Xuu = 0;
  for (const auto& c : fitted)
    if (c.name == "Xuu") Xuu = c.value;
  const auto hydrostatics = cfd::meshHydrostatics(cfd::buildMesh(vf.vehicle, opt.mesh));
  const VehicleProperties vp = vehicleProperties(vehicleFile, vf, hydrostatics, Xuu, base ? &*base : nullptr);
  if (properties) *properties = vp;
  // The non-hydrodynamic frame the fits go into: nothing hydrodynamic from anywhere but this solver.
  co::CoefficientSet frame;
  frame.vehicleName = vf.vehicle.name;
  frame.reference.rho = vf.reference.rho;
  frame.reference.length = vf.reference.length;
  frame.reference.lengthName = "L";
  frame.reference.originAftOfNose = vf.reference.originAftOfNose;
  frame.reference.speed = vp.speed;
  frame.reference.source = fmt::format(
      "vehicle file {}: rho, L and the origin of [reference]; speed: the self-propulsion speed (captive tests at {} "
      "m/s)",
      vehicleFile.filename().string(), cfd::captiveTestSpeed(vf));
  frame.mass = vp.mass;
  frame.propulsion = vp.propulsion;
  frame.rudder = vp.rudder;
  frame.sternPlanes = vp.sternPlanes;
  frame.bowPlanes = vp.bowPlanes;
  frame.estimates = vp.estimates;
  frame.description =
      "mass properties, propulsion and control limits: " +
      std::string(base ? "vehicle file, base set " + base->sourceFile + " where the file is silent" : "vehicle file") +
      " and stated defaults";
  frame.sourceFile = vehicleFile.string();
  const auto P = cfd::addedMassPrime(*solver.addedMass(), vf.reference.rho, vf.reference.length);
  const std::string source = fmt::format("manta panel solver ({} panels)", panels);
  co::CoefficientSet set = co::assembleSet(frame, fitted, P, source);
  if (vp.Kprop) set.set("Kprop", *vp.Kprop, "vehicle file propeller K_Q at self-propulsion (see estimates)");
  for (const auto& n : vp.notes) set.notes.push_back(n);
  // No hydrodynamic coefficient from the base set: the roll damping (K′p, K′p|p|, with Y′p, N′p) is fitted
  // from the matrix's steady-roll runs (embeddedMatrix), and the hull's cross-flow strips are built by the
  // captive solver's own method. A matrix without roll runs (a user's) gets K′p from two steady-roll runs
  // of the solver, p′ = ±0.05, centred.
  {
    if (!set.has("Kp")) {
      const double rate = 0.05, L = vf.reference.length;
      cfd::CaptiveCondition plus{cfd::CaptiveTest::Roll, 3.0}, minus{cfd::CaptiveTest::Roll, 3.0};
      plus.armRadius = L / rate;
      minus.armRadius = -L / rate;
      const auto rollPlus = solver.run(plus), rollMinus = solver.run(minus);
      const std::string roll = source + ": steady roll p' = ±0.05 about the x axis, centred difference";
      set.set("Kp", (rollPlus.prime[3] - rollMinus.prime[3]) / (2 * rate), roll);
      set.set("Yp", (rollPlus.prime[1] - rollMinus.prime[1]) / (2 * rate), roll);
      set.set("Np", (rollPlus.prime[5] - rollMinus.prime[5]) / (2 * rate), roll);
    }
    const auto& hull = *vf.vehicle.hull;
    const double Cd = cfd::hullCrossFlowDrag(hull);
    const bool hopkins = opt.hullViscousLift && opt.hopkinsCrossFlow;
    const double from = hopkins ? cfd::hopkinsSeparationStation(hull) : 0.0;
    // The captive solver's two cross-flow models as strips: the hull's (2 r, C_D = 1.2 eta, aft of ξ0 in
    // Hopkins' combination) and the appendages' planform drag (their extent outside the hull, the plate
    // C_Dc), one blended C_D per strip so that h Cdy is the sum of the two.
    constexpr int n = 80;
    const auto sec = cfd::sectionalWidths(vf.vehicle, n);
    const double Cdc = cfd::kSquarePlateNormalDrag;
    set.strips.clear();
    for (int i = 0; i < n; ++i) {
      const double d = 2 * hull.radius(sec.s[i]), hullOn = sec.s[i] >= from ? 1.0 : 0.0;
      const double hApp = sec.h[i] - d, bApp = sec.b[i] - d;
      // h, b are the section's whole height and breadth (the report draws the hull from them); forward of
      // Hopkins' ξ0 the hull's part carries no drag, so the blended C_D there is the appendages' alone.
      const double h = d + hApp, b = d + bApp;
      set.strips.push_back({vf.reference.originAftOfNose - sec.s[i], sec.ds[i], h, b,
                            h > 0 ? (hullOn * d * Cd + hApp * Cdc) / h : 0.0,
                            b > 0 ? (hullOn * d * Cd + bApp * Cdc) / b : 0.0});
    }
    set.stripsSource = fmt::format(
        "ESTIMATE (general method, the captive solver's cross-flow models): {} equal strips nose to tail; hull 2 r(s) "
        "with C_D = 1.2 eta = {:.4f} (Hoerner 1965 subcritical cylinder, Allen & Perkins 1951 eta) {}; appendages "
        "their extent outside the hull with the square-plate C_Dc = {} (Hoerner 1965; cross-flow concept, Flax & "
        "Lawrence 1951); h, b the whole section, Cdy, Cdz per strip the width-weighted blend (the hull's share 0 "
        "where its cross-flow drag is off)",
        n, Cd,
        hopkins ? fmt::format("aft of Hopkins' (1951) separation station {:.4f} m", from) : std::string("whole length"),
        Cdc);
    std::vector<co::Estimate> kept;
    for (const auto& e : set.estimates)
      if (e.key != "coefficients.Kp" && e.key.rfind("hull_crossflow", 0) != 0) kept.push_back(e);
    kept.push_back(
        {"hull_crossflow.strips.Cdy", Cd, set.stripsSource,
         "Hoerner, Fluid-Dynamic Drag (1965) ch. 3; Allen & Perkins, NACA Rep. 1048 (1951); Hopkins, NACA RM "
         "A51C14 (1951)"});
    kept.push_back({"hull_crossflow.strips.Cdz", Cd, set.stripsSource, kept.back().citation});
    set.estimates = kept;
  }
  // What the embedded prediction leaves at zero, said in the set rather than left silent.
  set.notes.push_back(
      "not predicted, zero in the model: Xvv, Xww, Xrr, Xqq (the second-order drag changes in drift, incidence "
      "and turning: the panel method's pressure drag is not accurate enough for them); Xdrdr, Xdsds are fitted from "
      "the deflection runs (their induced drag in the Trefftz plane)");
  set.configuration = fmt::format(
      "{}: hydrodynamic coefficients from the manta panel solver (hull strips by its general method), mass "
      "properties, propulsion and control limits from {}",
      vf.vehicle.name,
      base ? vehicleFile.filename().string() + " and the base set " + vf.simulation.baseSet.filename().string()
           : vehicleFile.filename().string());
  set.vehicleName = vf.vehicle.name + " (manta panel solver)";
  return set;
}

co::CoefficientSet withCampaignFits(const co::CoefficientSet& set, co::Database& db,
                                    const std::vector<std::int64_t>& campaigns, std::int64_t baseCampaign,
                                    const co::ExtractionOptions& options, const std::string& databaseName) {
  const auto summary = db.summary();
  auto find = [&](std::int64_t id) -> const co::Database::CampaignSummary* {
    for (const auto& c : summary.campaigns)
      if (c.id == id) return &c;
    return nullptr;
  };
  const auto* base = find(baseCampaign);
  co::CoefficientSet out = set;
  for (const auto id : campaigns) {
    const std::string key = fmt::format("campaign {}", id);
    const auto* c = find(id);
    if (!c) throw InputError(databaseName, key, "no such campaign (manta db check lists them)");
    if (base && c->geometryHash != base->geometryHash)
      throw InputError(databaseName, key,
                       fmt::format("is of another vehicle file ({}, fingerprint {}) than the panel campaign {}",
                                   c->vehicle, c->geometryHash.substr(0, 12), baseCampaign));
    const auto runs = db.runs(id);
    if (runs.empty()) throw InputError(databaseName, key, "holds no runs");
    const auto fitted = co::extractCoefficients(co::CaptiveTable{databaseName, runs, {}}, options);
    if (fitted.empty()) throw InputError(databaseName, key, "its runs determine no coefficient");
    db.insertFit(id, fitted, "manta coefficients --campaign: seed extraction rules");
    int size = 0;
    for (const auto& r : runs) size = std::max(size, r.panels);
    const std::string solver = c->solver == "openfoam" ? "OpenFOAM RANS" : c->solver;
    out = co::overlayFitted(out, fitted,
                            fmt::format("{} campaign {} ({} runs, {} {})", solver, id, runs.size(), size,
                                        c->solver == "openfoam" ? "cells" : "panels"));
  }
  return out;
}

std::string fitsTable(const std::vector<co::FittedCoefficient>& fitted, const std::filesystem::path& reference,
                      double length) {
  std::optional<co::CoefficientSet> ref;
  if (!reference.empty()) {
    ref = co::readCoefficientSet(reference);
    if (std::abs(ref->reference.length - length) > 1e-9) ref = co::withReferenceLength(*ref, length, "L");
  }
  std::string text = fmt::format("{:>9} {:>12} {:>10} {:>8} {:>4}  {:>20}  {:>11} {:>8}\n", "coef", "value", "std err",
                                 "R2", "n", "range", "reference", "diff");
  for (const auto& c : fitted) {
    std::string refText = "-", diff = "-";
    if (ref && ref->has(c.name)) {
      const double rv = ref->coefficients.at(c.name).value;
      refText = fmt::format("{:.6f}", rv);
      if (rv != 0) diff = fmt::format("{:+.0f} %", 100 * (std::abs(c.value) - std::abs(rv)) / std::abs(rv));
    }
    text += fmt::format("{:>9} {:>12.6f} {:>10.2e} {:>8.5f} {:>4}  [{:>8.4f}, {:>8.4f}]  {:>11} {:>8}\n", c.name,
                        c.value, c.standardError, c.rSquared, c.points, c.rangeMin, c.rangeMax, refText, diff);
  }
  if (ref) text += fmt::format("diff: |manta| relative to |reference|, both on L = {:g} m\n", length);
  return text;
}

std::string fitsJson(const std::vector<co::FittedCoefficient>& fitted, const std::string& source, double length) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : fitted)
    j.push_back({{"name", c.name},
                 {"value", c.value},
                 {"stderr", c.standardError},
                 {"r_squared", c.rSquared},
                 {"points", c.points},
                 {"range", {c.rangeMin, c.rangeMax}},
                 {"model", c.model}});
  const nlohmann::json doc{{"source", source}, {"length_m", length}, {"coefficients", j}};
  return doc.dump(2) + "\n";
}

}  // namespace manta::pipeline
