#include "manta/pipeline/assemble.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "manta/cfd/viscous.hpp"
#include "manta/coefficients/conversions.hpp"

namespace manta::pipeline {

namespace co = manta::coefficients;

// The simulator-ready set: the vehicle file's base set on its reference, with the fits and the
// solver's added masses.
coefficients::CoefficientSet embeddedCoefficientSet(const std::filesystem::path& vehicleFile,
                                                    const cfd::VehicleFile& vf,
                                                    const std::vector<coefficients::FittedCoefficient>& fitted,
                                                    cfd::CaptiveSolver& solver, int panels,
                                                    const cfd::PanelCaptiveOptions& opt) {
  if (vf.simulation.baseSet.empty())
    throw manta::InputError(
        vehicleFile.string(), "simulation.base_set",
        "a coefficient set needs a base set for the mass properties, propulsion and control limits");
  const co::CoefficientSet base = co::onReference(co::readCoefficientSet(vf.simulation.baseSet), vf.reference.length,
                                                  "L", vf.reference.originAftOfNose);
  const auto P = cfd::addedMassPrime(*solver.addedMass(), vf.reference.rho, vf.reference.length);
  const std::string source = fmt::format("manta panel solver ({} panels)", panels);
  co::CoefficientSet set = co::assembleSet(base, fitted, P, source);
  // No hydrodynamic coefficient from the base set: the roll damping from the solver's steady-roll runs
  // (p′ = ±0.05, centred), and the hull's cross-flow strips by the captive solver's own method.
  {
    const double rate = 0.05, L = vf.reference.length;
    cfd::CaptiveCondition plus{cfd::CaptiveTest::Roll, 3.0}, minus{cfd::CaptiveTest::Roll, 3.0};
    plus.armRadius = L / rate;
    minus.armRadius = -L / rate;
    const double Kp = (solver.run(plus).prime[3] - solver.run(minus).prime[3]) / (2 * rate);
    set.set("Kp", Kp, source + ": steady roll p' = ±0.05 about the x axis, centred difference");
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
      const double h = hullOn * d + hApp, b = hullOn * d + bApp;
      set.strips.push_back({vf.reference.originAftOfNose - sec.s[i], sec.ds[i], h, b,
                            h > 0 ? (hullOn * d * Cd + hApp * Cdc) / h : 0.0,
                            b > 0 ? (hullOn * d * Cd + bApp * Cdc) / b : 0.0});
    }
    set.stripsSource = fmt::format(
        "ESTIMATE (general method, the captive solver's cross-flow models): {} equal strips nose to tail; hull 2 r(s) "
        "with C_D = 1.2 eta = {:.4f} (Hoerner 1965 subcritical cylinder, Allen & Perkins 1951 eta) {}; appendages "
        "their extent outside the hull with the square-plate C_Dc = {} (Hoerner 1965; cross-flow concept, Flax & "
        "Lawrence 1951); Cdy, Cdz per strip the width-weighted blend",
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
  set.configuration = fmt::format(
      "{}: hydrodynamic coefficients from the manta panel solver (hull strips by its general method), mass "
      "properties, propulsion and control limits from {}",
      vf.vehicle.name, vf.simulation.baseSet.filename().string());
  set.vehicleName = vf.vehicle.name + " (manta panel solver)";
  return set;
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
