// manta: the command-line front end. Thin by design: it parses arguments, calls the
// libraries and writes what they return.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>

#include "case_file.hpp"
#include "manta/cfd/openfoam.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/cfd/viscous.hpp"
#include "manta/coefficients/conversions.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/coefficients/extraction.hpp"
#include "manta/common/units.hpp"
#include "manta/maneuvers/report.hpp"

namespace fs = std::filesystem;
namespace co = manta::coefficients;
namespace mv = manta::maneuvers;
using manta::app::Case;

namespace {

constexpr double kRad = manta::kRadPerDeg;

void writeOutputs(const fs::path& dir, const std::string& stem, const std::string& json, const std::string* csv) {
  if (dir.empty()) return;
  co::writeFileAtomic(dir / (stem + ".json"), json);
  if (csv) co::writeFileAtomic(dir / (stem + ".csv"), *csv);
  std::cout << "  wrote " << (dir / (stem + ".json")).string() << (csv ? " and .csv" : "") << "\n";
}

void reportMissing(const manta::eom::VehicleModel& model) {
  const auto& miss = model.missingCoefficients();
  if (!miss.empty()) {
    std::string list;
    for (const auto& k : miss) list += (list.empty() ? "" : ", ") + k;
    std::cout << "note: the set lacks " << miss.size() << " standard coefficients (zero in the model): " << list
              << "\n";
  }
  if (!model.set().estimates.empty())
    std::cout << "note: " << model.set().estimates.size()
              << " values in this set are labelled estimates (listed under \"estimates\" in the set file)\n";
}

int runCase(const Case& c) {
  const co::CoefficientSet set = co::readCoefficientSet(c.coefficientSet);
  const manta::eom::VehicleModel model(set);
  reportMissing(model);
  const auto& o = c.options;
  if (c.type == "turn") {
    auto r = mv::turningCircle(model, c.rudderDeg * kRad, o);
    std::cout << mv::turningCircleSummary(model, r, o) << mv::integratorSummary(r.simulation);
    const std::string csv = mv::timeSeriesCsv(r.simulation);
    writeOutputs(c.outDir, "turning_circle", mv::turningCircleJson(model, r, o), &csv);
    return r.simulation.status.ok() ? 0 : 1;
  }
  if (c.type == "zigzag" || c.type == "vertical_zigzag") {
    const auto plane = c.type == "zigzag" ? mv::ZigzagPlane::Horizontal : mv::ZigzagPlane::Vertical;
    auto r = mv::zigzag(model, plane, c.rudderDeg * kRad, c.switchDeg * kRad, c.executes, o);
    std::cout << mv::zigzagSummary(r) << mv::integratorSummary(r.simulation);
    const std::string csv = mv::timeSeriesCsv(r.simulation);
    writeOutputs(c.outDir, c.type, mv::zigzagJson(model, r, o), &csv);
    return r.simulation.status.ok() ? 0 : 1;
  }
  if (c.type == "pullout") {
    auto r = mv::pullOut(model, c.rudderDeg * kRad, c.turnTime, c.releaseTime, o);
    std::cout << mv::pullOutSummary(r);
    const std::string csvP = mv::timeSeriesCsv(r.simulation[0]), csvS = mv::timeSeriesCsv(r.simulation[1]);
    writeOutputs(c.outDir, "pullout", mv::pullOutJson(model, r, o), nullptr);
    if (!c.outDir.empty()) {
      co::writeFileAtomic(c.outDir / "pullout_positive_rudder.csv", csvP);
      co::writeFileAtomic(c.outDir / "pullout_negative_rudder.csv", csvS);
    }
    return 0;
  }
  if (c.type == "spiral") {
    auto r = mv::spiral(model, std::abs(c.rudderDeg) * kRad, c.stepDeg * kRad, c.holdTime, o);
    std::cout << mv::spiralSummary(r) << mv::integratorSummary(r.simulation);
    writeOutputs(c.outDir, "spiral", mv::spiralJson(model, r, o), nullptr);
    return r.simulation.status.ok() ? 0 : 1;
  }
  // stability
  const auto h = mv::horizontalStability(set);
  const auto v = mv::verticalStability(set, o.speed);
  const auto lin = mv::linearise(model, o.speed);
  std::cout << mv::stabilitySummary(model, h, v, lin);
  writeOutputs(c.outDir, "stability", mv::stabilityJson(model, h, v, lin), nullptr);
  return 0;
}

int runGeometry(const std::string& file, int panels, const std::string& stl, bool binary, const std::string& svg,
                const std::string& json, const std::string& sections, int strips) {
  namespace cfd = manta::cfd;
  const cfd::VehicleFile vf = cfd::readVehicleFile(file);
  const cfd::MeshOptions opt = panels > 0 ? cfd::MeshOptions::forPanelCount(vf.vehicle, panels) : vf.mesh;
  const cfd::SurfaceMesh mesh = cfd::buildMesh(vf.vehicle, opt);
  const auto q = cfd::checkMesh(mesh);
  const auto h = cfd::meshHydrostatics(mesh);
  const auto hull = cfd::hullIntegrals(*vf.vehicle.hull);
  std::cout << fmt::format("{}: {} ({} appendages)\n", vf.vehicle.name, vf.vehicle.hull->describe(),
                           vf.vehicle.wings.size());
  std::cout << fmt::format("  mesh: {} panels, {} vertices (hull {} x {}, wings {} x 2 x {})\n", mesh.panels.size(),
                           mesh.vertices.size(), opt.hullAxial, opt.hullCircumferential, opt.wingSpanwise,
                           opt.wingChordwise);
  std::cout << fmt::format("  closure max |∮n dS|/S = {:.2e}, smallest panel {:.2e} m², degenerate {}\n",
                           q.maxClosureError, q.minPanelArea, q.degeneratePanels);
  std::cout << fmt::format(
      "  hull (exact profile): volume {:.6f} m³, LCB {:.5f} m aft of nose, wetted area {:.5f} m²\n", hull.volume,
      hull.lcbAftOfNose, hull.wettedArea);
  std::cout << fmt::format("  vehicle (mesh): volume {:.6f} m³, CB ({:.5f}, {:.5f}, {:.5f}) m, wetted area {:.5f} m²\n",
                           h.volume, h.centreOfBuoyancy.x(), h.centreOfBuoyancy.y(), h.centreOfBuoyancy.z(),
                           h.wettedArea);
  if (!stl.empty()) {
    binary ? cfd::writeStlBinary(mesh, stl) : cfd::writeStlAscii(mesh, stl);
    std::cout << "  wrote " << stl << "\n";
  }
  if (!sections.empty()) {
    const auto sec = cfd::sectionalWidths(vf.vehicle, strips);
    std::string csv = "s_aft_of_nose_m,ds_m,h_m,b_m\n";
    for (std::size_t i = 0; i < sec.s.size(); ++i)
      csv += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f}\n", sec.s[i], sec.ds[i], sec.h[i], sec.b[i]);
    co::writeFileAtomic(sections, csv);
    std::cout << "  wrote " << sections << "\n";
  }
  if (!svg.empty()) {
    co::writeFileAtomic(svg, cfd::threeViewSvg(mesh, vf.vehicle.name));
    std::cout << "  wrote " << svg << "\n";
  }
  if (!json.empty()) {
    const std::string text = fmt::format(
        "{{\n  \"vehicle\": \"{}\",\n  \"panels\": {},\n  \"closure_error\": {:.6e},\n  \"hull_volume_m3\": {:.9f},\n"
        "  \"hull_lcb_aft_of_nose_m\": {:.9f},\n  \"hull_wetted_area_m2\": {:.9f},\n  \"volume_m3\": {:.9f},\n"
        "  \"centre_of_buoyancy_m\": [{:.9f}, {:.9f}, {:.9f}],\n  \"wetted_area_m2\": {:.9f}\n}}\n",
        vf.vehicle.name, mesh.panels.size(), q.maxClosureError, hull.volume, hull.lcbAftOfNose, hull.wettedArea,
        h.volume, h.centreOfBuoyancy.x(), h.centreOfBuoyancy.y(), h.centreOfBuoyancy.z(), h.wettedArea);
    co::writeFileAtomic(json, text);
    std::cout << "  wrote " << json << "\n";
  }
  return 0;
}

// Options shared by the maneuver subcommands.
struct CommonArgs {
  std::string set;
  double speed = 0;
  std::string out;
  double duration = 600, approach = 0, sample = 0.5, rtol = 1e-7, atol = 1e-8;
  std::string method = "bdf";
  std::string planes = "depth-keeping";
};

void addCommon(CLI::App* sub, CommonArgs& a, bool needsSpeed = true) {
  sub->add_option("SET", a.set, "coefficient-set JSON file")->required()->check(CLI::ExistingFile);
  auto* sp = sub->add_option("--speed", a.speed, "approach speed U0 [m/s] (default: the set's reference speed)");
  (void)needsSpeed;
  (void)sp;
  sub->add_option("--out", a.out, "folder for the CSV/JSON outputs");
  sub->add_option("--duration", a.duration, "simulated time after execute [s]")->capture_default_str();
  sub->add_option("--approach", a.approach, "straight approach before execute [s]")->capture_default_str();
  sub->add_option("--sample", a.sample, "output interval [s]")->capture_default_str();
  sub->add_option("--rtol", a.rtol, "CVODE relative tolerance")->capture_default_str();
  sub->add_option("--atol", a.atol, "CVODE absolute tolerance (scaled per state)")->capture_default_str();
  sub->add_option("--method", a.method, "integrator: bdf (dense Newton) or adams (fixed point)")
      ->check(CLI::IsMember({"bdf", "adams"}))
      ->capture_default_str();
  sub->add_option("--planes", a.planes, "stern planes: depth-keeping (PD controller) or fixed")
      ->check(CLI::IsMember({"depth-keeping", "fixed"}))
      ->capture_default_str();
}

Case toCase(const CommonArgs& a, const std::string& type) {
  Case c;
  c.coefficientSet = a.set;
  c.type = type;
  c.options.speed = a.speed;
  if (c.options.speed <= 0) c.options.speed = co::readCoefficientSet(a.set).reference.speed;
  c.options.duration = a.duration;
  c.options.approachTime = a.approach;
  c.options.sampleInterval = a.sample;
  c.options.integrator.relativeTolerance = a.rtol;
  c.options.integrator.absoluteTolerance = a.atol;
  c.options.integrator.method = *manta::eom::integrationMethodFromString(a.method);
  c.options.depthKeeping.enabled = a.planes == "depth-keeping";
  c.outDir = a.out;
  return c;
}

}  // namespace

// Fingerprint of a vehicle file's text (geometry and reference), which identifies a campaign.
static std::string vehicleFingerprint(const std::string& vehicleFile) {
  std::ifstream in(vehicleFile);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return manta::coefficients::fingerprint(text);
}

// The embedded solver's viscous corrections a user switched off (--without a,b,...).
static const std::vector<std::string> kCorrections = {"friction",  "hull-crossflow",    "appendage-crossflow",
                                                      "hull-lift", "hopkins-crossflow", "boundary-layer",
                                                      "tail-wake", "section-lift"};
static void switchOff(manta::cfd::PanelCaptiveOptions& opt, const std::vector<std::string>& without) {
  for (const auto& w : without) {
    if (w == "friction") opt.friction = false;
    if (w == "hull-crossflow") opt.hullCrossFlow = false;
    if (w == "appendage-crossflow") opt.appendageCrossFlow = false;
    if (w == "hull-lift") opt.hullViscousLift = false;
    if (w == "hopkins-crossflow") opt.hopkinsCrossFlow = false;
    if (w == "boundary-layer") opt.appendageBoundaryLayer = false;
    if (w == "tail-wake") opt.tailInHullWake = false;
    if (w == "section-lift") opt.viscousSectionLift = false;
  }
}
static void addWithout(CLI::App* sub, std::vector<std::string>& without) {
  sub->add_option("--without", without,
                  "embedded solver: corrections to switch off (friction, hull-crossflow, appendage-crossflow, "
                  "hull-lift, hopkins-crossflow, boundary-layer, tail-wake, section-lift)")
      ->delimiter(',')
      ->check(CLI::IsMember(kCorrections));
}

// Captive runs set every control deflection themselves (the test matrix's rudder_deg,
// stern_planes_deg, bow_planes_deg, which may be combined with drift or incidence); a deflection
// written in the vehicle file's [controls] would be silently replaced, so it is refused.
static void requireUndeflected(const std::string& file, const manta::cfd::VehicleFile& vf) {
  for (const auto& w : vf.vehicle.wings) {
    if (w.deflection == 0) continue;
    const char* key = w.control == manta::cfd::ControlKind::Rudder        ? "controls.rudder_deg"
                      : w.control == manta::cfd::ControlKind::SternPlanes ? "controls.stern_planes_deg"
                                                                          : "controls.bow_planes_deg";
    throw manta::coefficients::InputError(
        file, key,
        "captive tests set the deflections themselves: leave [controls] at 0 and give deflections in the test "
        "matrix (--matrix, keys rudder_deg / stern_planes_deg / bow_planes_deg, combinable with drift_deg or "
        "incidence_deg)");
  }
}

// The campaign of a panel-solver batch in the database: the vehicle file's text (geometry and
// reference) and every solver setting that changes the results.
static std::int64_t panelCampaign(manta::coefficients::Database& db, const std::string& vehicleFile,
                                  const manta::cfd::VehicleFile& vf, const manta::cfd::PanelCaptiveOptions& opt) {
  const auto& m = opt.mesh;
  const std::string settings = fmt::format(
      "panel; mesh {} {} {} {} conforming={}; deflection={}; wake={}; friction={} hull_crossflow={} "
      "appendage_crossflow={} hull_lift={} hopkins_crossflow={} appendage_bl={} tail_wake={} section_lift={}; rho={} "
      "nu={} L={} "
      "origin={}",
      m.hullAxial, m.hullCircumferential, m.wingChordwise, m.wingSpanwise, m.conformingRoots,
      opt.deflection == manta::cfd::DeflectionModel::Geometry ? "geometry" : "linearised",
      opt.wake == manta::cfd::WakeModel::OnsetFlow ? "onset" : "body", opt.friction, opt.hullCrossFlow,
      opt.appendageCrossFlow, opt.hullViscousLift, opt.hopkinsCrossFlow, opt.appendageBoundaryLayer, opt.tailInHullWake,
      opt.viscousSectionLift, vf.reference.rho, vf.reference.nu, vf.reference.length, vf.reference.originAftOfNose);
  return db.campaign(vf.vehicle.name, vehicleFingerprint(vehicleFile), "panel", settings);
}

static std::int64_t foamCampaign(manta::coefficients::Database& db, const std::string& vehicleFile,
                                 const manta::cfd::VehicleFile& vf, const manta::cfd::OpenFoamOptions& o,
                                 int stlPanels) {
  const auto& m = o.mesh;
  const std::string settings = fmt::format(
      "openfoam v1912; mesh {} (cell {} D, hull ({} {}), appendages ({} {}), features {}, boxes {} {}, layers {} "
      "y+ {} x{}); stl {} panels; {}; iterations {} window {}; I {} nut/nu {}; rho={} nu={} L={} origin={}",
      m.name, m.backgroundCell, m.hullLevel[0], m.hullLevel[1], m.appendageLevel[0], m.appendageLevel[1],
      m.featureLevel, m.nearLevel, m.wakeLevel, m.layers, m.firstLayerYPlus, m.expansion, stlPanels,
      o.turbulent ? "kOmegaSST wall functions" : "laminar", o.iterations, o.window, o.turbulenceIntensity,
      o.viscosityRatio, vf.reference.rho, vf.reference.nu, vf.reference.length, vf.reference.originAftOfNose);
  return db.campaign(vf.vehicle.name, vehicleFingerprint(vehicleFile), "openfoam", settings);
}

// The simulator-ready set: the vehicle file's base set on its reference, with the fits and the
// solver's added masses.
static manta::coefficients::CoefficientSet panelSet(const std::string& vehicleFile, const manta::cfd::VehicleFile& vf,
                                                    const std::vector<manta::coefficients::FittedCoefficient>& fitted,
                                                    manta::cfd::CaptiveSolver& solver, int panels,
                                                    const manta::cfd::PanelCaptiveOptions& opt) {
  namespace co = manta::coefficients;
  if (vf.simulation.baseSet.empty())
    throw co::InputError(vehicleFile, "simulation.base_set",
                         "a coefficient set needs a base set for the mass properties, propulsion and control limits");
  const co::CoefficientSet base = co::onReference(co::readCoefficientSet(vf.simulation.baseSet), vf.reference.length,
                                                  "L", vf.reference.originAftOfNose);
  const auto P = manta::cfd::addedMassPrime(*solver.addedMass(), vf.reference.rho, vf.reference.length);
  const std::string source = fmt::format("manta panel solver ({} panels)", panels);
  co::CoefficientSet set = co::assembleSet(base, fitted, P, source);
  // No hydrodynamic coefficient from the base set: the roll damping from the solver's steady-roll runs
  // (p′ = ±0.05, centred), and the hull's cross-flow strips by the captive solver's own method.
  {
    const double rate = 0.05, L = vf.reference.length;
    manta::cfd::CaptiveCondition plus{"roll", 3.0}, minus{"roll", 3.0};
    plus.armRadius = L / rate;
    minus.armRadius = -L / rate;
    const double Kp = (solver.run(plus).prime[3] - solver.run(minus).prime[3]) / (2 * rate);
    set.set("Kp", Kp, source + ": steady roll p' = ±0.05 about the x axis, centred difference");
    const auto& hull = *vf.vehicle.hull;
    const double Cd = manta::cfd::hullCrossFlowDrag(hull);
    const bool hopkins = opt.hullViscousLift && opt.hopkinsCrossFlow;
    const double from = hopkins ? manta::cfd::hopkinsSeparationStation(hull) : 0.0;
    // The captive solver's two cross-flow models as strips: the hull's (2 r, C_D = 1.2 eta, aft of ξ0 in
    // Hopkins' combination) and the appendages' planform drag (their extent outside the hull, the plate
    // C_Dc), one blended C_D per strip so that h Cdy is the sum of the two.
    constexpr int n = 80;
    const auto sec = manta::cfd::sectionalWidths(vf.vehicle, n);
    const double Cdc = manta::cfd::kSquarePlateNormalDrag;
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
  set.configuration = vf.vehicle.name + ": hydrodynamic coefficients from the manta panel solver (hull strips by " +
                      "its general method), mass properties, propulsion and control limits from " +
                      vf.simulation.baseSet.filename().string();
  set.vehicleName = vf.vehicle.name + " (manta panel solver)";
  return set;
}

// The fitted coefficients as a table (next to a reference set on the same length, if given)
// and, if `json` is not empty, as a JSON file.
static void printFits(const std::vector<manta::coefficients::FittedCoefficient>& fitted, const std::string& reference,
                      double length, const std::string& source, const std::string& json) {
  namespace co = manta::coefficients;
  std::optional<co::CoefficientSet> ref;
  if (!reference.empty()) {
    ref = co::readCoefficientSet(reference);
    if (std::abs(ref->reference.length - length) > 1e-9) ref = co::withReferenceLength(*ref, length, "L");
  }
  std::cout << fmt::format("{:>9} {:>12} {:>10} {:>8} {:>4}  {:>20}  {:>11} {:>8}\n", "coef", "value", "std err", "R2",
                           "n", "range", "reference", "diff");
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : fitted) {
    std::string refText = "-", diff = "-";
    if (ref && ref->has(c.name)) {
      const double rv = ref->coefficients.at(c.name).value;
      refText = fmt::format("{:.6f}", rv);
      if (rv != 0) diff = fmt::format("{:+.0f} %", 100 * (std::abs(c.value) - std::abs(rv)) / std::abs(rv));
    }
    std::cout << fmt::format("{:>9} {:>12.6f} {:>10.2e} {:>8.5f} {:>4}  [{:>8.4f}, {:>8.4f}]  {:>11} {:>8}\n", c.name,
                             c.value, c.standardError, c.rSquared, c.points, c.rangeMin, c.rangeMax, refText, diff);
    j.push_back({{"name", c.name},
                 {"value", c.value},
                 {"stderr", c.standardError},
                 {"r_squared", c.rSquared},
                 {"points", c.points},
                 {"range", {c.rangeMin, c.rangeMax}},
                 {"model", c.model}});
  }
  if (ref) std::cout << "diff: |manta| relative to |reference|, both on L = " << length << " m\n";
  if (!json.empty()) {
    nlohmann::json doc{{"source", source}, {"length_m", length}, {"coefficients", j}};
    co::writeFileAtomic(json, doc.dump(2) + "\n");
  }
}

int main(int argc, char** argv) {
  CLI::App app{"manta: submarine maneuvering toolkit (Feldman-form 6-DoF simulator)"};
  app.require_subcommand(1);

  CommonArgs turnA, zigA, spiA, pulA, staA;
  double turnRudder = 20, zigDefl = 20, zigSwitch = 20, spiMax = 20, spiStep = 2, spiHold = 120, pulRudder = 20,
         pulTurn = 300, pulRelease = 300;
  int zigExec = 4;
  std::string zigPlane = "horizontal";

  auto* turn = app.add_subcommand("turn", "turning circle: advance, transfer, tactical and steady diameter, ...");
  addCommon(turn, turnA);
  turn->add_option("--rudder", turnRudder, "rudder angle [deg], + = trailing edge to port")->capture_default_str();

  auto* zig = app.add_subcommand("zigzag", "zig-zag maneuver (horizontal δr/ψ or vertical δs/θ)");
  addCommon(zig, zigA);
  zig->add_option("--rudder,--deflection", zigDefl, "deflection [deg]")->capture_default_str();
  zig->add_option("--switch", zigSwitch, "switching heading (or pitch) change [deg]")->capture_default_str();
  zig->add_option("--executes", zigExec, "number of executes before stopping")->capture_default_str();
  zig->add_option("--plane", zigPlane, "horizontal or vertical")
      ->check(CLI::IsMember({"horizontal", "vertical"}))
      ->capture_default_str();

  auto* spi = app.add_subcommand("spiral", "Dieudonné spiral: steady yaw rate against rudder, both branches");
  addCommon(spi, spiA);
  spi->add_option("--max-rudder", spiMax, "largest rudder angle [deg]")->capture_default_str();
  spi->add_option("--step", spiStep, "rudder step [deg]")->capture_default_str();
  spi->add_option("--hold", spiHold, "time held at each angle [s]")->capture_default_str();

  auto* pul = app.add_subcommand("pullout", "pull-out maneuver from port and starboard turns");
  addCommon(pul, pulA);
  pul->add_option("--rudder", pulRudder, "rudder angle of the turn [deg]")->capture_default_str();
  pul->add_option("--turn-time", pulTurn, "time in the turn [s]")->capture_default_str();
  pul->add_option("--release-time", pulRelease, "time after the rudder is centred [s]")->capture_default_str();

  auto* sta = app.add_subcommand("stability", "G_h, G_v, lever arms, eigenvalues, critical speeds");
  addCommon(sta, staA);

  std::string caseFile;
  auto* sim = app.add_subcommand("simulate", "run a maneuver described in a TOML case file");
  sim->add_option("CASE", caseFile, "TOML case file")->required()->check(CLI::ExistingFile);

  std::string convSet, convOut, convLengthName = "L";
  double convLength = 0, convOrigin = NAN;
  auto* conv = app.add_subcommand("convert", "express a coefficient set on another reference length and/or origin");
  conv->add_option("SET", convSet, "coefficient-set JSON file")->required()->check(CLI::ExistingFile);
  conv->add_option("--length", convLength, "new reference length [m]");
  conv->add_option("--length-name", convLengthName, "label of the new length (L_OA, L_BP, ...)");
  conv->add_option("--origin", convOrigin, "new moment origin, distance aft of the nose [m]");
  conv->add_option("--out", convOut, "output JSON file")->required();

  std::string runFile, runOut, runDb;
  std::vector<std::string> runWithout, coefWithout, capWithout, repWithout;
  int runPanels = 4000;
  auto* run = app.add_subcommand(
      "run", "the whole pipeline on the embedded solver: captive tests, fits, coefficient set, stability, turn");
  run->add_option("VEHICLE", runFile, "vehicle TOML file (with a [simulation] base_set)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", runOut, "output folder (default out/<vehicle file name>)");
  run->add_option("--panels", runPanels, "target panel count")->capture_default_str();
  run->add_option("--db", runDb, "coefficient database (default OUT/manta.db)");
  addWithout(run, runWithout);

  std::string coefFile, coefDb, coefOut;
  int coefPanels = 4000;
  auto* coef = app.add_subcommand(
      "coefficients", "export a simulator-ready coefficient set from the captive runs stored in the database");
  coef->add_option("VEHICLE", coefFile, "vehicle TOML file (with a [simulation] base_set)")
      ->required()
      ->check(CLI::ExistingFile);
  coef->add_option("--db", coefDb, "coefficient database with the runs (manta captive --db / manta run)")
      ->required()
      ->check(CLI::ExistingFile);
  coef->add_option("--out", coefOut, "coefficient-set JSON file to write")->required();
  coef->add_option("--panels", coefPanels, "panel count the runs were made with")->capture_default_str();
  addWithout(coef, coefWithout);

  std::string cmpSet, cmpRef;
  auto* cmp = app.add_subcommand("compare", "two coefficient sets side by side, on the first one's length and origin");
  cmp->add_option("SET", cmpSet, "coefficient-set JSON file")->required()->check(CLI::ExistingFile);
  cmp->add_option("REFERENCE", cmpRef, "coefficient-set JSON file to compare with")
      ->required()
      ->check(CLI::ExistingFile);

  std::string fitCsv, fitReference, fitJson;
  double fitLength = 0;
  bool fitRobust = false;
  auto* fit = app.add_subcommand("fit", "fit coefficients (Ceres, with standard errors) to a captive-test force table");
  fit->add_option("FORCES", fitCsv, "captive-test CSV (manta captive's captive.csv, or measured data in its columns)")
      ->required()
      ->check(CLI::ExistingFile);
  fit->add_option("--length", fitLength, "reference length L of the table's prime system [m]")->required();
  fit->add_option("--reference", fitReference, "coefficient set to compare with (converted to --length)")
      ->check(CLI::ExistingFile);
  fit->add_flag("--robust", fitRobust, "Huber loss (for noisy data: OpenFOAM runs, tank data)");
  bool fitJoint = false;
  std::string fitForm = "odd-quadratic";
  fit->add_option("--form", fitForm, "nonlinear term: odd-quadratic (x|x|, Feldman) or cubic (x^3)")
      ->check(CLI::IsMember({"odd-quadratic", "cubic"}));
  fit->add_flag("--joint", fitJoint, "also fit each of Y, N, Z, M jointly over all its tests (sparse Cholesky)");
  fit->add_option("--json", fitJson, "write the fitted coefficients (JSON)");

  std::string geoFile, geoStl, geoSvg, geoJson, geoSections;
  int geoPanels = 0, geoStrips = 40;
  bool geoBinary = false;
  auto* geo = app.add_subcommand("geometry", "mesh a vehicle: STL, panel statistics, hydrostatics, three-view drawing");
  geo->add_option("VEHICLE", geoFile, "vehicle TOML file")->required()->check(CLI::ExistingFile);
  geo->add_option("--panels", geoPanels, "target panel count (default: the file's [mesh] resolution)");
  geo->add_option("--stl", geoStl, "write a triangulated STL [m]");
  geo->add_flag("--binary", geoBinary, "binary STL (default ASCII with one named solid per part)");
  geo->add_option("--svg", geoSvg, "write a three-view drawing (SVG)");
  geo->add_option("--json", geoJson, "write hydrostatics and mesh statistics (JSON)");
  geo->add_option("--sections", geoSections, "write the cross-flow sectional widths h(s), b(s) (CSV)");
  geo->add_option("--strips", geoStrips, "number of equal strips for --sections")->capture_default_str();

  std::string capFile, capOut;
  int capPanels = 0;
  std::string capDeflection = "linearised", capWake = "body", capDb;
  auto* cap = app.add_subcommand("captive", "virtual captive tests (seed matrix): embedded panel solver or OpenFOAM");
  cap->add_option("VEHICLE", capFile, "vehicle TOML file")->required()->check(CLI::ExistingFile);
  cap->add_option("--panels", capPanels, "target panel count (default: the file's [mesh])");
  cap->add_option("--out", capOut, "folder for captive.csv (rows written as they finish) and added_mass.json");
  cap->add_option("--deflection", capDeflection,
                  "control deflections: linearised (turned normals, one matrix) or geometry (re-meshed)")
      ->check(CLI::IsMember({"linearised", "geometry"}));
  cap->add_option("--wake", capWake,
                  "trailing-edge wakes: body (straight aft, planar; default) or onset (along each run's onset flow)")
      ->check(CLI::IsMember({"body", "onset"}));
  cap->add_option("--db", capDb, "coefficient database (SQLite): runs stored as they finish, finished runs reused");
  addWithout(cap, capWithout);
  bool capFit = false;
  std::string capMatrix;
  cap->add_option("--matrix", capMatrix, "test matrix (TOML, [[run]] tables; default: the seed's Table 2)")
      ->check(CLI::ExistingFile);
  std::string capReference;
  cap->add_flag("--fit", capFit, "fit the coefficients (Ceres) and store the fit in the database");
  cap->add_option("--reference", capReference, "coefficient set to compare the fit with")->check(CLI::ExistingFile);
  std::string capSolver = "panel", capFoamMesh = "coarse", capWork;
  int capNp = 1, capIterations = 800, capStlPanels = 16000;
  bool capPrepare = false, capCollect = false, capLaminar = false;
  cap->add_option("--solver", capSolver, "panel (embedded, default) or openfoam (RANS, simpleFoam k-omega SST)")
      ->check(CLI::IsMember({"panel", "openfoam"}));
  cap->add_option("--mesh", capFoamMesh, "openfoam mesh preset: coarse (<= 300 k cells), medium, fine (cluster)")
      ->check(CLI::IsMember({"coarse", "medium", "fine"}));
  cap->add_option("--np", capNp, "openfoam: MPI ranks per case")->check(CLI::PositiveNumber);
  cap->add_option("--iterations", capIterations, "openfoam: SIMPLE iterations per run")->check(CLI::Range(10, 1000000));
  cap->add_option("--stl-panels", capStlPanels, "openfoam: panels of the vehicle STL given to snappyHexMesh");
  cap->add_option("--work", capWork, "openfoam: campaign folder for the cases (default: <out>/openfoam)");
  cap->add_flag("--laminar", capLaminar, "openfoam: laminar flow (no turbulence model)");
  cap->add_flag("--prepare-only", capPrepare, "openfoam: write the cases and their Allrun scripts, run nothing");
  cap->add_flag("--collect", capCollect, "openfoam: read the forces of finished cases into the database, run nothing");

  std::string repIn, repOut, repDb, repReference;
  std::vector<std::string> repCompare;
  std::vector<double> repRudders = {10, 20, 30};
  double repSpeed = 0;
  int repPanels = 4000;
  auto* rep = app.add_subcommand(
      "report", "HTML report with figures: vehicle, coefficients, fits, stability, turning circles, zig-zag");
  rep->add_option("INPUT", repIn, "vehicle TOML (runs the pipeline first) or coefficient-set JSON")
      ->required()
      ->check(CLI::ExistingFile);
  rep->add_option("--out", repOut, "report folder: report.html, figures/*.png|svg, data/")->required();
  rep->add_option("--db", repDb, "coefficient database of the pipeline runs (vehicle TOML; default DIR/manta.db)");
  addWithout(rep, repWithout);
  rep->add_option("--reference", repReference,
                  "reference set for the coefficient table (default: the vehicle "
                  "file's reference_set)")
      ->check(CLI::ExistingFile);
  rep->add_option("--compare", repCompare, "further coefficient sets whose turning circles are overlaid")
      ->check(CLI::ExistingFile);
  rep->add_option("--rudders", repRudders, "turning-circle rudder angles [deg]")->capture_default_str();
  rep->add_option("--speed", repSpeed, "approach speed [m/s] (default: the set's reference speed)");
  rep->add_option("--panels", repPanels, "panel count of the pipeline (vehicle TOML)")->capture_default_str();

  CLI11_PARSE(app, argc, argv);

  try {
    if (*turn) {
      Case c = toCase(turnA, "turn");
      c.rudderDeg = turnRudder;
      return runCase(c);
    }
    if (*zig) {
      Case c = toCase(zigA, zigPlane == "horizontal" ? "zigzag" : "vertical_zigzag");
      c.rudderDeg = zigDefl;
      c.switchDeg = zigSwitch;
      c.executes = zigExec;
      return runCase(c);
    }
    if (*spi) {
      Case c = toCase(spiA, "spiral");
      c.rudderDeg = spiMax;
      c.stepDeg = spiStep;
      c.holdTime = spiHold;
      return runCase(c);
    }
    if (*pul) {
      Case c = toCase(pulA, "pullout");
      c.rudderDeg = pulRudder;
      c.turnTime = pulTurn;
      c.releaseTime = pulRelease;
      return runCase(c);
    }
    if (*sta) return runCase(toCase(staA, "stability"));
    if (*sim) return runCase(manta::app::readCase(caseFile));
    if (*cap) {
      namespace cfd = manta::cfd;
      const cfd::VehicleFile vf = cfd::readVehicleFile(capFile);
      requireUndeflected(capFile, vf);
      cfd::PanelCaptiveOptions opt;
      opt.mesh = capPanels > 0 ? cfd::MeshOptions::forPanelCount(vf.vehicle, capPanels) : vf.mesh;
      opt.deflection = capDeflection == "geometry" ? cfd::DeflectionModel::Geometry : cfd::DeflectionModel::Linearised;
      opt.wake = capWake == "onset" ? cfd::WakeModel::OnsetFlow : cfd::WakeModel::BodyAxis;
      switchOff(opt, capWithout);
      const auto t0 = std::chrono::steady_clock::now();
      const bool foam = capSolver == "openfoam";
      if (!foam && (capPrepare || capCollect))
        throw std::invalid_argument("--prepare-only and --collect need --solver openfoam");
      if (capPrepare && capCollect) throw std::invalid_argument("--prepare-only and --collect exclude each other");
      cfd::OpenFoamOptions fo;
      if (foam) {
        fo.mesh = cfd::foamMeshPreset(capFoamMesh);
        fo.processes = capNp;
        fo.iterations = capIterations;
        fo.window = std::min(fo.window, std::max(2, capIterations / 4));
        fo.turbulent = !capLaminar;
        fo.workDir = !capWork.empty()  ? fs::path(capWork)
                     : !capOut.empty() ? fs::path(capOut) / "openfoam"
                                       : fs::path("openfoam") / fs::path(capFile).stem();
        fo.mode = capPrepare   ? cfd::OpenFoamOptions::Mode::Prepare
                  : capCollect ? cfd::OpenFoamOptions::Mode::Collect
                               : cfd::OpenFoamOptions::Mode::Run;
        if (!capPrepare && std::system("command -v simpleFoam > /dev/null 2>&1") != 0)
          throw std::runtime_error(
              "--solver openfoam: simpleFoam not found (install Debian's openfoam package: bash scripts/setup.sh)");
      }
      const cfd::MeshOptions stlMesh = cfd::MeshOptions::forPanelCount(vf.vehicle, capStlPanels);
      auto solver = foam ? cfd::makeOpenFoamCaptiveSolver(vf.vehicle, stlMesh, fo, vf.reference)
                         : cfd::makePanelCaptiveSolver(vf.vehicle, opt, vf.reference);
      // Default: the embedded matrix (the seed's plus slow arms) for the panel solver, the seed's
      // Table 2 for OpenFOAM (each arm run is a RANS case); data/matrices/seed.toml is the seed's.
      const auto matrix = !capMatrix.empty() ? cfd::readCaptiveMatrix(capMatrix)
                          : foam             ? cfd::seedMatrix()
                                             : cfd::embeddedMatrix(vf.reference.length);
      std::cout << fmt::format("{}: {} captive tests ({} solver), L = {} m, origin {} m aft of the nose\n",
                               vf.vehicle.name, matrix.size(), solver->name(), vf.reference.length,
                               vf.reference.originAftOfNose);
      if (foam) cfd::writeFoamCampaignScripts(fo, matrix);
      std::unique_ptr<co::Database> db;
      cfd::CaptiveStore store;
      if (!capDb.empty()) {
        db = std::make_unique<co::Database>(capDb);
        store = {db.get(),
                 foam ? foamCampaign(*db, capFile, vf, fo, capStlPanels) : panelCampaign(*db, capFile, vf, opt)};
      }
      int served = 0;
      std::vector<cfd::CaptiveRunFailure> failures;
      const auto results =
          cfd::runMatrix(*solver, matrix, vf.reference, capOut.empty() ? fs::path() : fs::path(capOut) / "captive.csv",
                         store, &served, &failures);
      if (db)
        std::cout << fmt::format("database {}: campaign {}, {} runs served from the database, {} computed\n", capDb,
                                 store.campaign, served, int(results.size()) - served);
      int failed = 0, pending = 0;
      for (const auto& f : failures) (f.pending ? pending : failed)++;
      if (capPrepare) {
        std::cout << fmt::format("{} cases prepared in {} (bash {}/Allrun NP runs them all; see its README)\n", pending,
                                 fo.workDir.string(), fo.workDir.string());
        return 0;
      }
      if (pending > 0)
        std::cout << fmt::format("{} runs not finished yet (no result in {}); collect again when they are\n", pending,
                                 fo.workDir.string());
      for (const auto& f : failures)
        if (!f.pending) std::cerr << "manta: run failed: " << f.what() << "\n";
      std::cout << cfd::captiveCsvHeader();
      for (const auto& r : results) std::cout << cfd::captiveCsvRow(r);
      if (!results.empty() && !results.front().notes.empty()) std::cout << "note: " << results.front().notes << "\n";
      if (const auto M = solver->addedMass()) {
        const auto P = cfd::addedMassPrime(*M, vf.reference.rho, vf.reference.length);
        const char* dof[6] = {"u", "v", "w", "p", "q", "r"};
        nlohmann::json j;
        j["rho_kg_m3"] = vf.reference.rho;
        j["length_m"] = vf.reference.length;
        j["origin_aft_of_nose_m"] = vf.reference.originAftOfNose;
        j["panels"] = results.empty() ? 0 : results.front().panels;
        j["note"] =
            "m_ij about the origin in body axes; prime = m_ij / (rho/2 L^(3+[i>=3]+[j>=3])); "
            "force coefficient X_i' of acceleration j' is -prime(i, j)";
        for (int i = 0; i < 6; ++i)
          for (int k = 0; k < 6; ++k) {
            j["SI"][dof[i]][dof[k]] = (*M)(i, k);
            j["prime"][dof[i]][dof[k]] = P(i, k);
          }
        std::cout << fmt::format(
            "added mass (prime, L = {} m): Xudot' = {:.6f}, Yvdot' = {:.6f}, Zwdot' = {:.6f}, Kpdot' = {:.3e}, "
            "Mqdot' = {:.6f}, Nrdot' = {:.6f}, Yrdot' = {:.6f}, Nvdot' = {:.6f}, Zqdot' = {:.6f}, Mwdot' = {:.6f}\n",
            vf.reference.length, -P(0, 0), -P(1, 1), -P(2, 2), -P(3, 3), -P(4, 4), -P(5, 5), -P(1, 5), -P(5, 1),
            -P(2, 4), -P(4, 2));
        if (!capOut.empty()) co::writeFileAtomic(fs::path(capOut) / "added_mass.json", j.dump(2) + "\n");
      }
      if (capFit) {
        co::ExtractionOptions eo;
        eo.length = vf.reference.length;
        const auto fitted = co::extractCoefficients(cfd::toForceTable(results, capFile), eo);
        std::cout << fmt::format("fits by Ceres on L = {} m, origin {} m aft of the nose:\n", vf.reference.length,
                                 vf.reference.originAftOfNose);
        printFits(fitted, capReference, vf.reference.length, capFile,
                  capOut.empty() ? std::string() : (fs::path(capOut) / "coefficients.json").string());
        if (db) {
          const auto id = db->insertFit(store.campaign, fitted, "seed extraction rules (coefficients/extraction.hpp)");
          std::cout << fmt::format("fit {} stored in {} (campaign {}, {} runs)\n", id, capDb, store.campaign,
                                   results.size());
        }
      }
      std::cout << fmt::format("{} runs in {:.2f} s wall\n", results.size(),
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (failed > 0) {
        std::cerr << fmt::format("manta: {} of {} runs failed (recorded in the database with their log tails)\n",
                                 failed, matrix.size());
        return 1;
      }
      return 0;
    }
    // The whole pipeline on the embedded solver (manta run; manta report on a vehicle file).
    auto pipeline = [&](const std::string& runFile, const std::string& runOut, const std::string& runDb, int runPanels,
                        const std::vector<std::string>& without) -> int {
      namespace cfd = manta::cfd;
      const auto t0 = std::chrono::steady_clock::now();
      const cfd::VehicleFile vf = cfd::readVehicleFile(runFile);
      requireUndeflected(runFile, vf);
      if (vf.simulation.baseSet.empty())
        throw co::InputError(runFile, "simulation.base_set",
                             "manta run needs a base coefficient set for the mass properties, propulsion and control "
                             "limits");
      const fs::path out = runOut.empty() ? fs::path("out") / fs::path(runFile).stem() : fs::path(runOut);
      fs::create_directories(out);
      const fs::path dbFile = runDb.empty() ? out / "manta.db" : fs::path(runDb);
      // 1. Captive tests (panel method), through the database.
      cfd::PanelCaptiveOptions opt;
      opt.mesh = cfd::MeshOptions::forPanelCount(vf.vehicle, runPanels);
      switchOff(opt, without);
      auto solver = cfd::makePanelCaptiveSolver(vf.vehicle, opt, vf.reference);
      co::Database db(dbFile);
      const cfd::CaptiveStore store{&db, panelCampaign(db, runFile, vf, opt)};
      std::cout << fmt::format(
          "[1/4] {}: captive tests (seed matrix + slow arms), embedded panel solver, L = {} m, origin {} m\n",
          vf.vehicle.name, vf.reference.length, vf.reference.originAftOfNose);
      int served = 0;
      const auto results = cfd::runMatrix(*solver, cfd::embeddedMatrix(vf.reference.length), vf.reference,
                                          out / "captive.csv", store, &served);
      std::cout << fmt::format("      {} runs ({} from {}), {} panels\n", results.size(), served, dbFile.string(),
                               results.empty() ? 0 : results.front().panels);
      // 2. Fits.
      std::cout << "[2/4] coefficient fits (Ceres, standard errors):\n";
      co::ExtractionOptions eo;
      eo.length = vf.reference.length;
      const auto fitted = co::extractCoefficients(cfd::toForceTable(results, runFile), eo);
      printFits(fitted, vf.simulation.referenceSet.string(), vf.reference.length, runFile,
                (out / "coefficients.json").string());
      db.insertFit(store.campaign, fitted, "manta run: seed extraction rules");
      // 3. The coefficient set: the base set on this reference, with the fits and added masses.
      const co::CoefficientSet set = panelSet(runFile, vf, fitted, *solver, results.front().panels, opt);
      const fs::path setFile = out / "set.json";
      co::writeCoefficientSet(set, setFile);
      std::cout << fmt::format("[3/4] coefficient set {} (mass properties, propulsion, controls from {})\n",
                               setFile.string(), vf.simulation.baseSet.string());
      // 4. Stability and the turning circle.
      std::cout << "[4/4] stability indices and turning circle\n";
      CommonArgs ca;
      ca.set = setFile.string();
      ca.speed = vf.simulation.speed;
      ca.duration = vf.simulation.duration;
      ca.out = out.string();
      int rc = runCase(toCase(ca, "stability"));
      Case turn = toCase(ca, "turn");
      turn.rudderDeg = vf.simulation.rudderDeg;
      rc = std::max(rc, runCase(turn));
      std::cout << fmt::format("manta run: {:.1f} s wall; outputs in {}\n",
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                               out.string());
      return rc;
    };
    if (*run) return pipeline(runFile, runOut, runDb, runPanels, runWithout);
    if (*rep) {
      const fs::path out = repOut;
      const fs::path data = out / "data";
      fs::create_directories(data);
      std::string setFile = repIn, captive, fits, reference = repReference;
      nlohmann::json manifest;
      manifest["input"] = repIn;
      if (fs::path(repIn).extension() == ".toml") {
        const auto vf = manta::cfd::readVehicleFile(repIn);
        const int rc = pipeline(repIn, (data / "pipeline").string(),
                                repDb.empty() ? (out / "manta.db").string() : repDb, repPanels, repWithout);
        if (rc != 0) return rc;
        setFile = (data / "pipeline" / "set.json").string();
        captive = (data / "pipeline" / "captive.csv").string();
        fits = (data / "pipeline" / "coefficients.json").string();
        if (reference.empty() && !vf.simulation.referenceSet.empty()) reference = vf.simulation.referenceSet.string();
        // The three views of the geometry itself (appendages included), embedded as SVG.
        const auto mesh = manta::cfd::buildMesh(vf.vehicle, manta::cfd::MeshOptions::forPanelCount(vf.vehicle, 4000));
        co::writeFileAtomic(data / "three_view.svg", manta::cfd::threeViewSvg(mesh, vf.vehicle.name));
        manifest["three_view_svg"] = fs::absolute(data / "three_view.svg").string();
        manifest["title"] = vf.vehicle.name + ": coefficients, stability and maneuvers";
      }
      const co::CoefficientSet set = co::readCoefficientSet(setFile);
      if (!manifest.contains("title")) manifest["title"] = set.vehicleName + ": stability and maneuvers";
      manifest["set"] = fs::absolute(setFile).string();
      if (!captive.empty())
        manifest["captive"] = fs::absolute(captive).string(), manifest["fits"] = fs::absolute(fits).string();
      if (!reference.empty()) {
        // Compared on the set's own length and origin.
        const auto r = co::onReference(co::readCoefficientSet(reference), set.reference.length,
                                       set.reference.lengthName, set.reference.originAftOfNose);
        co::writeCoefficientSet(r, data / "reference_on_set.json");
        manifest["reference_set"] = fs::absolute(data / "reference_on_set.json").string();
      }
      CommonArgs ca;
      ca.set = setFile;
      ca.speed = repSpeed;
      ca.out = (data / "stability").string();
      int rc = runCase(toCase(ca, "stability"));
      manifest["stability"] = fs::absolute(data / "stability" / "stability.json").string();
      // Angles beyond the rudder's limit would repeat the limit's turn: left out, with a message.
      const double rudderMax =
          (set.rudder ? set.rudder->maxDeflection : co::ControlSurface{}.maxDeflection) * manta::kDegPerRad;
      std::vector<double> rudders;
      for (double d : repRudders)
        if (std::abs(d) <= rudderMax + 1e-9)
          rudders.push_back(d);
        else
          std::cerr << fmt::format("manta report: rudder {:g}° left out: beyond the set's limit {:g}°\n", d, rudderMax);
      if (rudders.empty()) rudders.push_back(rudderMax);
      repRudders = rudders;
      for (double d : repRudders) {
        ca.out = (data / fmt::format("turn_{:g}", d)).string();
        Case c = toCase(ca, "turn");
        c.rudderDeg = d;
        rc = std::max(rc, runCase(c));
        manifest["turns"].push_back({{"label", fmt::format("δr = {:g}°", d)}, {"dir", fs::absolute(ca.out).string()}});
      }
      // The same turn with each set to compare (this set, the reference, --compare sets).
      const double compareRudder = repRudders.empty() ? 20 : repRudders[repRudders.size() / 2];
      std::vector<std::pair<std::string, std::string>> sets = {
          {fs::path(repIn).extension() == ".toml" ? "manta set of " + fs::path(repIn).filename().string()
                                                  : fs::path(repIn).filename().string(),
           setFile}};
      if (!reference.empty()) sets.push_back({"reference: " + fs::path(reference).filename().string(), reference});
      for (const auto& c : repCompare) sets.push_back({fs::path(c).filename().string(), c});
      if (sets.size() > 1)
        for (std::size_t i = 0; i < sets.size(); ++i) {
          CommonArgs cc = ca;
          cc.set = sets[i].second;
          cc.speed = repSpeed > 0 ? repSpeed : set.reference.speed;
          cc.out = (data / fmt::format("compare_{}", i)).string();
          Case c = toCase(cc, "turn");
          c.rudderDeg = compareRudder;
          rc = std::max(rc, runCase(c));
          manifest["compare"].push_back({{"label", fmt::format("{} (δr = {:g}°)", sets[i].first, compareRudder)},
                                         {"dir", fs::absolute(cc.out).string()}});
        }
      ca.out = (data / "zigzag").string();
      ca.sample = 0.1;  // a zig-zag lasts seconds for a model-scale boat
      Case z = toCase(ca, "zigzag");
      z.rudderDeg = 20;
      z.switchDeg = 20;
      rc = std::max(rc, runCase(z));
      manifest["zigzag"] = {{"label", "20°/20° zig-zag"}, {"dir", fs::absolute(ca.out).string()}};
      if (rc != 0) return rc;
      co::writeFileAtomic(out / "report.json", manifest.dump(2) + "\n");
      const char* env = std::getenv("MANTA_REPORT_RENDERER");
      const std::string renderer = env ? env : MANTA_REPORT_RENDERER;
      // Debian's interpreter, which has python3-matplotlib (a python3 earlier on PATH may not).
      const char* py = std::getenv("MANTA_PYTHON");
      const std::string python = py ? py : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string cmd = python + " '" + renderer + "' '" + out.string() + "'";
      const int status = std::system(cmd.c_str());
      if (status != 0)
        throw std::runtime_error("report renderer failed (" + cmd +
                                 "); it needs python3 and python3-matplotlib (bash scripts/setup.sh installs them)");
      return 0;
    }
    if (*coef) {
      namespace cfd = manta::cfd;
      const cfd::VehicleFile vf = cfd::readVehicleFile(coefFile);
      requireUndeflected(coefFile, vf);
      cfd::PanelCaptiveOptions opt;
      opt.mesh = cfd::MeshOptions::forPanelCount(vf.vehicle, coefPanels);
      switchOff(opt, coefWithout);
      co::Database db(coefDb);
      const auto campaign = panelCampaign(db, coefFile, vf, opt);
      const auto stored = db.runs(campaign);
      if (stored.empty())
        throw co::InputError(coefDb, "runs",
                             "no runs of " + coefFile + " with these solver settings (--panels " +
                                 std::to_string(coefPanels) + "); run manta captive --db or manta run first");
      co::ForceTable table;
      table.source = coefDb;
      for (const auto& r : stored) table.rows.push_back(r.row);
      co::ExtractionOptions eo;
      eo.length = vf.reference.length;
      const auto fitted = co::extractCoefficients(table, eo);
      const auto fitId = db.insertFit(campaign, fitted, "manta coefficients: seed extraction rules");
      auto solver = cfd::makePanelCaptiveSolver(vf.vehicle, opt, vf.reference);  // for the added masses
      const co::CoefficientSet set = panelSet(coefFile, vf, fitted, *solver, stored.front().panels, opt);
      co::writeCoefficientSet(set, coefOut);
      std::cout << fmt::format("wrote {}: {} runs of campaign {} fitted (fit {}), added masses from {} panels\n",
                               coefOut, stored.size(), campaign, fitId, stored.front().panels);
      return 0;
    }
    if (*cmp) {
      const co::CoefficientSet a = co::readCoefficientSet(cmpSet);
      // Same system first: the reference moves to the set's origin, then to its length.
      const co::CoefficientSet b = co::onReference(co::readCoefficientSet(cmpRef), a.reference.length,
                                                   a.reference.lengthName, a.reference.originAftOfNose);
      std::cout << fmt::format("{} against {}, both on L = {} m ({}), origin {} m aft of the nose\n", cmpSet, cmpRef,
                               a.reference.length, a.reference.lengthName, a.reference.originAftOfNose);
      std::cout << fmt::format("{:>10} {:>13} {:>13} {:>10}\n", "coef", "set", "reference", "diff");
      for (const auto& [key, c] : a.coefficients) {
        if (!b.has(key)) continue;
        const double r = b.coefficients.at(key).value;
        const std::string diff = r != 0 ? fmt::format("{:+.1f} %", 100 * (c.value - r) / std::abs(r)) : "-";
        std::cout << fmt::format("{:>10} {:>13.6g} {:>13.6g} {:>10}\n", key, c.value, r, diff);
      }
      std::cout << "diff = (set - reference) / |reference|\n";
      return 0;
    }
    if (*fit) {
      co::ExtractionOptions o;
      o.length = fitLength;
      if (fitForm == "cubic") o.nonlinear = co::ExtractionOptions::Nonlinear::Cubic;
      if (fitRobust) {
        o.fit.loss = co::FitOptions::Loss::Huber;
        o.fit.lossScale = 1e-4;  // prime forces: residuals above 1e-4 count linearly
      }
      const auto table = co::readForceTable(fitCsv);
      const auto fitted = co::extractCoefficients(table, o);
      std::cout << fmt::format("{}: {} runs, L = {} m; fits by Ceres ({} loss)\n", fitCsv, table.rows.size(), fitLength,
                               fitRobust ? "Huber" : "squared");
      printFits(fitted, fitReference, fitLength, fitCsv, fitJson);
      if (fitJoint) {
        std::vector<co::FittedCoefficient> joint;
        for (char e : {'Y', 'N', 'Z', 'M'}) {
          const auto j = co::jointFit(table, e, o);
          joint.insert(joint.end(), j.begin(), j.end());
        }
        std::cout << "joint fits, one problem per equation over all its tests (SuiteSparse CHOLMOD):\n";
        printFits(joint, fitReference, fitLength, fitCsv, "");
      }
      return 0;
    }
    if (*geo) return runGeometry(geoFile, geoPanels, geoStl, geoBinary, geoSvg, geoJson, geoSections, geoStrips);
    if (*conv) {
      co::CoefficientSet s = co::readCoefficientSet(convSet);
      if (!std::isnan(convOrigin)) s = co::withOrigin(s, convOrigin);
      if (convLength > 0) s = co::withReferenceLength(s, convLength, convLengthName);
      co::writeCoefficientSet(s, convOut);
      std::cout << fmt::format("wrote {}: L = {} m ({}), origin {} m aft of the nose\n", convOut, s.reference.length,
                               s.reference.lengthName, s.reference.originAftOfNose);
      return 0;
    }
  } catch (const co::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
