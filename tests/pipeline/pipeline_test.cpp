// The pipeline library: campaign keys that tell every result-changing setting apart (the
// command line's and the others), and run() as a function with its summary and messages.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "manta/cfd/vehicle_file.hpp"
#include "manta/coefficients/captive_run.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/common/files.hpp"
#include "manta/common/json_table.hpp"
#include "manta/pipeline/campaign.hpp"
#include "manta/pipeline/maneuver_case.hpp"
#include "manta/pipeline/run.hpp"
#include "test_support.hpp"

using namespace manta;
using namespace manta::pipeline;

namespace {

// Each variant changes one setting of the defaults.
template <class Options>
struct Variant {
  const char* what;
  void (*change)(Options&);
};

}  // namespace

// Every setting of the embedded solver, the mesh and the reference reaches the key: changing
// any one of them gives a key of its own (so a database never serves runs made otherwise),
// including those the command line cannot set (conforming roots, the hull's panel split).
TEST(Campaign, EverySettingOfTheEmbeddedSolverChangesTheKey) {
  using O = cfd::PanelCaptiveOptions;
  const Variant<O> variants[] = {
      {"hullAxial", [](O& o) { o.mesh.hullAxial += 2; }},
      {"hullCircumferential", [](O& o) { o.mesh.hullCircumferential += 2; }},
      {"wingChordwise", [](O& o) { o.mesh.wingChordwise += 2; }},
      {"wingSpanwise", [](O& o) { o.mesh.wingSpanwise += 2; }},
      {"conformingRoots", [](O& o) { o.mesh.conformingRoots = false; }},
      {"ringLift", [](O& o) { o.ringLift = false; }},
      {"deflection", [](O& o) { o.deflection = cfd::DeflectionModel::Geometry; }},
      {"wake", [](O& o) { o.wake = cfd::WakeModel::OnsetFlow; }},
      {"friction", [](O& o) { o.friction = false; }},
      {"junctionDrag", [](O& o) { o.junctionDrag = false; }},
      {"hullCrossFlow", [](O& o) { o.hullCrossFlow = false; }},
      {"appendageCrossFlow", [](O& o) { o.appendageCrossFlow = false; }},
      {"hullViscousLift", [](O& o) { o.hullViscousLift = false; }},
      {"hopkinsCrossFlow", [](O& o) { o.hopkinsCrossFlow = false; }},
      {"appendageBoundaryLayer", [](O& o) { o.appendageBoundaryLayer = false; }},
      {"tailInHullWake", [](O& o) { o.tailInHullWake = false; }},
      {"viscousSectionLift", [](O& o) { o.viscousSectionLift = false; }},
      {"deflectionDrag", [](O& o) { o.deflectionDrag = false; }},
      {"dAlembert", [](O& o) { o.dAlembert = false; }},
      {"tailVortex", [](O& o) { o.tailVortex = false; }},
  };
  const cfd::CaptiveReference ref{998.13, 1.0e-6, 4.261, 2.013};
  std::set<std::string> keys = {campaignSettings(O{}, ref)};
  for (const auto& v : variants) {
    O o;
    v.change(o);
    EXPECT_TRUE(keys.insert(campaignSettings(o, ref)).second) << v.what << " does not change the key";
  }
  // The model's revision is in the key, so runs of an earlier model are not served.
  EXPECT_NE(campaignSettings(O{}, ref).find(fmt::format("panel r{};", cfd::kPanelModelRevision)), std::string::npos);
  // Every switch of --without is one of them.
  for (const auto& c : cfd::kViscousCorrections) {
    O o;
    cfd::switchOffCorrections(o, {std::string(c.name)});
    EXPECT_TRUE(keys.count(campaignSettings(o, ref))) << c.name;
  }
  {
    O o;
    EXPECT_THROW(cfd::switchOffCorrections(o, {"frictoin"}), std::invalid_argument);
  }
  // The reference quantities too, and a key is reproducible.
  for (auto change : {+[](cfd::CaptiveReference& r) { r.rho = 1025; }, +[](cfd::CaptiveReference& r) { r.nu = 1.1e-6; },
                      +[](cfd::CaptiveReference& r) { r.length = 4.356; },
                      +[](cfd::CaptiveReference& r) { r.originAftOfNose = 2.0; }}) {
    cfd::CaptiveReference r = ref;
    change(r);
    EXPECT_TRUE(keys.insert(campaignSettings(O{}, r)).second);
  }
  EXPECT_EQ(campaignSettings(O{}, ref), campaignSettings(O{}, ref));
  // Shortest round-trip numbers: a change in the last digit is a change.
  cfd::CaptiveReference r = ref;
  r.nu = std::nextafter(r.nu, 1.0);
  EXPECT_NE(campaignSettings(O{}, r), campaignSettings(O{}, ref));
}

// The OpenFOAM key holds the grid and solver settings the command line does not reach
// (the layers' design speed, the cell cap, the convergence band) and leaves out what does not
// change a result (the work folder, the rank count, the mode).
TEST(Campaign, EveryResultChangingOpenFoamSettingChangesTheKey) {
  using O = cfd::OpenFoamOptions;
  const Variant<O> variants[] = {
      {"preset", [](O& o) { o.mesh = cfd::foamMeshPreset("medium"); }},
      {"backgroundCell", [](O& o) { o.mesh.backgroundCell *= 0.9; }},
      {"hullLevel", [](O& o) { o.mesh.hullLevel[1] += 1; }},
      {"appendageLevel", [](O& o) { o.mesh.appendageLevel[0] += 1; }},
      {"featureLevel", [](O& o) { o.mesh.featureLevel += 1; }},
      {"nearLevel", [](O& o) { o.mesh.nearLevel += 1; }},
      {"wakeLevel", [](O& o) { o.mesh.wakeLevel += 1; }},
      {"layers", [](O& o) { o.mesh.layers += 1; }},
      {"firstLayerYPlus", [](O& o) { o.mesh.firstLayerYPlus = 30; }},
      {"expansion", [](O& o) { o.mesh.expansion = 1.2; }},
      {"maxCells", [](O& o) { o.mesh.maxCells /= 2; }},
      {"iterations", [](O& o) { o.iterations += 100; }},
      {"window", [](O& o) { o.window += 10; }},
      {"forceBand", [](O& o) { o.forceBand = 0.02; }},
      {"turbulent", [](O& o) { o.turbulent = false; }},
      {"turbulenceIntensity", [](O& o) { o.turbulenceIntensity = 0.01; }},
      {"viscosityRatio", [](O& o) { o.viscosityRatio = 10; }},
      {"designSpeed", [](O& o) { o.designSpeed = 2.0; }},
  };
  const cfd::CaptiveReference ref{998.13, 1.0e-6, 4.261, 2.013};
  std::set<std::string> keys = {campaignSettings(O{}, 16000, ref)};
  for (const auto& v : variants) {
    O o;
    v.change(o);
    EXPECT_TRUE(keys.insert(campaignSettings(o, 16000, ref)).second) << v.what << " does not change the key";
  }
  EXPECT_TRUE(keys.insert(campaignSettings(O{}, 8000, ref)).second) << "STL panels";
  O same;
  same.processes = 8;
  same.workDir = "elsewhere";
  same.mode = O::Mode::Collect;
  EXPECT_EQ(campaignSettings(same, 16000, ref), campaignSettings(O{}, 16000, ref));
}

// run() is the pipeline as a call: a summary of what it did (runs computed, then served from
// the database on the second call with identical results), the set it made, and every message
// through the handler (progress once per run, the stage lines as information).
TEST(Pipeline, RunReturnsASummaryAndReportsThroughTheHandler) {
  const auto out = std::filesystem::path(testing::TempDir()) / "pipeline_run";
  std::filesystem::remove_all(out);
  RunOptions o;
  o.vehicleFile = manta::test::sourcePath("data/geometry/suboff_aff8.toml");
  o.outDir = out;
  o.panels = 1200;
  int progress = 0, lastTotal = 0;
  std::string info;
  o.messages = [&](const Message& m) {
    if (m.level == MessageLevel::Progress) ++progress, lastTotal = m.total;
    if (m.level == MessageLevel::Info) info += m.text;
  };
  const RunSummary first = run(o);
  const int n = int(cfd::embeddedMatrix(4.261).size());
  EXPECT_EQ(int(first.batch.runs.size()), n);
  EXPECT_EQ(first.batch.computed, n);
  EXPECT_EQ(first.batch.served, 0);
  EXPECT_TRUE(first.batch.failures.empty());
  EXPECT_EQ(progress, n);
  EXPECT_EQ(lastTotal, n);
  EXPECT_NE(info.find("[1/4]"), std::string::npos);
  EXPECT_NE(info.find("tactical diameter"), std::string::npos);
  EXPECT_TRUE(first.maneuversOk);
  EXPECT_TRUE(std::filesystem::exists(first.setFile));
  EXPECT_EQ(first.database, out / "manta.db");
  EXPECT_TRUE(first.set.has("Yv") && first.set.has("Nr") && first.set.has("Kp"));

  o.messages = {};  // silent
  const RunSummary second = run(o);
  EXPECT_EQ(second.batch.served, n);
  EXPECT_EQ(second.batch.computed, 0);
  for (const char* k : {"Yv", "Nv", "Yr", "Nr", "Zw", "Mq", "Ydr", "Zds", "Yvdot", "Kp"})
    EXPECT_EQ(second.set.coefficients.at(k).value, first.set.coefficients.at(k).value) << k;
  // Another setting, another campaign: nothing served.
  o.captive.tailInHullWake = false;
  o.outDir = out / "no_tail_wake";
  o.database = out / "manta.db";
  EXPECT_EQ(run(o).batch.served, 0);
}

// A failed integration yields no metrics and no verdict and leaves the outputs of an earlier run
// as they were (the command exits 1 and says why).
TEST(Pipeline, AFailedIntegrationLeavesEarlierOutputsAlone) {
  const auto out = std::filesystem::path(testing::TempDir()) / "failed_case";
  std::filesystem::remove_all(out);
  Case c;
  c.coefficientSet = manta::test::sourcePath("data/vehicles/nps_auv2.json");
  c.options.speed = 1.885;
  c.outDir = out;
  for (auto type : {ManeuverType::Turn, ManeuverType::PullOut}) {
    c.type = type;
    c.options.integrator.maxSteps = 200000;
    ASSERT_TRUE(runCase(c));
    const auto file = out / (type == ManeuverType::Turn ? "turning_circle.json" : "pullout.json");
    const std::string before = readTextFile(file);
    c.options.integrator.maxSteps = 2;  // CVODE gives up within the first output interval
    std::string warnings;
    EXPECT_FALSE(runCase(c, [&](const Message& m) {
      if (m.level == MessageLevel::Warning) warnings += m.text;
    }));
    EXPECT_NE(warnings.find("the integration failed"), std::string::npos);
    EXPECT_EQ(readTextFile(file), before);
  }
}

// A maneuver's outputs are a consistent pair: the CSV is written first, the JSON last with the
// CSV's fingerprint; temporaries left by killed writers are cleaned on the next write.
TEST(Pipeline, OutputPairsAreConsistentAndStaleTemporariesCleaned) {
  const auto out = std::filesystem::path(testing::TempDir()) / "output_pair";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const auto stale = out / ".turning_circle.json.tmp.999999999";  // a pid that cannot be alive
  { std::ofstream(stale) << "half a file"; }
  Case c;
  c.coefficientSet = manta::test::sourcePath("data/vehicles/nps_auv2.json");
  c.options.speed = 1.885;
  c.options.duration = 100;
  c.outDir = out;
  ASSERT_TRUE(runCase(c));
  EXPECT_FALSE(std::filesystem::exists(stale));
  const auto json = manta::parseJsonStrict(readTextFile(out / "turning_circle.json"), "turning_circle.json");
  EXPECT_EQ(json["time_series"]["file"], "turning_circle.csv");
  EXPECT_EQ(json["time_series"]["fnv1a64"], manta::coefficients::fingerprint(readTextFile(out / "turning_circle.csv")));
}

namespace {
// A solver that must not be used: a stored campaign needs no influence matrix.
class UnusableSolver final : public cfd::CaptiveSolver {
 public:
  std::string name() const override { return "panel"; }
  coefficients::CaptiveRun run(const coefficients::CaptiveCondition&) override {
    throw std::logic_error("the solver was asked for a stored run");
  }
  std::optional<Eigen::Matrix<double, 6, 6>> addedMass() override {
    throw std::logic_error("the solver was asked for stored added masses");
  }
  int size() override { throw std::logic_error("the solver was asked for its stored size"); }
};
}  // namespace

// The added masses and the panel count are stored with the campaign on first use (with a checksum),
// and with the runs they serve a later pipeline without building a matrix: here a second solver
// that throws on any use gives the same added masses, size and runs.
TEST(Campaign, AddedMassesAndRunsAreServedFromTheDatabase) {
  const std::string file = testing::TempDir() + "/stored_added_mass.db";
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file + ext);
  coefficients::Database db(file);
  const auto vf = cfd::readVehicleFile(test::sourcePath("data/geometry/suboff_aff8.toml"));
  cfd::PanelCaptiveOptions opt;
  opt.mesh = cfd::MeshOptions::forPanelCount(vf.vehicle, 800);
  const auto store = captiveStore(&db, panelIdentity("hash", vf, opt));
  auto first = storedSolver(cfd::makePanelCaptiveSolver(vf.vehicle, opt, vf.reference), store);
  const auto M = first->addedMass();
  ASSERT_TRUE(M.has_value());
  const int panels = first->size();
  coefficients::CaptiveCondition roll{coefficients::CaptiveTest::Roll, 3.0};
  roll.armRadius = vf.reference.length / 0.05;
  const auto run = first->run(roll);
  auto second = storedSolver(std::make_unique<UnusableSolver>(), store);
  EXPECT_EQ(second->size(), panels);
  EXPECT_EQ(*second->addedMass(), *M);  // exactly: stored in shortest round-trip form
  EXPECT_EQ(second->run(roll).prime, run.prime);
  EXPECT_GT((*M)(1, 1), 0);
}
