#include "manta/cfd/captive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include "manta/cfd/panel_method.hpp"
#include "manta/cfd/viscous.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"
#include "manta/common/units.hpp"
#include "test_support.hpp"

using namespace manta::cfd;

namespace {
const CaptiveReference kRef{998.13, 1.0e-6, 4.261, 2.013};
const MeshOptions kMesh{48, 24, 6, 3};

// The panel method alone: every viscous correction off.
PanelCaptiveOptions potentialOnly(const MeshOptions& mesh) {
  PanelCaptiveOptions o;
  o.mesh = mesh;
  o.friction = o.hullCrossFlow = o.appendageCrossFlow = o.hullViscousLift = o.appendageBoundaryLayer =
      o.tailInHullWake = o.viscousSectionLift = o.dAlembert = false;
  return o;
}

// The embedded matrix's runs of the given kinds on AFF-8 at 1,500 panels (every correction), their fits,
// and the centred difference of one load between the runs at rotation ±rate (L/R).
struct RotaryRuns {
  std::vector<CaptiveRun> runs;
  std::map<std::string, double> fit;
  double centred(CaptiveTest test, int load, double rate) const {
    double plus = NAN, minus = NAN;
    for (const auto& r : runs)
      if (r.condition.test == test && std::abs(std::abs(kRef.length / r.condition.armRadius) - rate) < 1e-12)
        (r.condition.armRadius > 0 ? plus : minus) = r.prime[load];
    return (plus - minus) / (2 * rate);
  }
};
RotaryRuns aff8EmbeddedRuns(const std::vector<CaptiveTest>& kinds, std::size_t expected) {
  const Vehicle v = suboffPreset("AFF-8");
  PanelCaptiveOptions o;
  o.mesh = MeshOptions::forPanelCount(v, 1500);
  auto solver = makePanelCaptiveSolver(v, o, kRef);
  std::vector<CaptiveCondition> chosen;
  for (const auto& c : embeddedMatrix(kRef.length))
    if (std::find(kinds.begin(), kinds.end(), c.test) != kinds.end()) chosen.push_back(c);
  EXPECT_EQ(chosen.size(), expected);
  RotaryRuns out;
  out.runs = runMatrix(*solver, chosen, "").runs;
  manta::coefficients::ExtractionOptions eo;
  eo.length = kRef.length;
  for (const auto& f : manta::coefficients::extractCoefficients(CaptiveTable{"AFF-8", out.runs, {}}, eo))
    out.fit[f.name] = f.value;
  return out;
}

// AFF-8 at 1,500 panels with every correction (first) and with all but the tail wake (second).
std::pair<std::unique_ptr<CaptiveSolver>, std::unique_ptr<CaptiveSolver>> aff8WithAndWithoutTailWake() {
  const Vehicle v = suboffPreset("AFF-8");
  PanelCaptiveOptions on, off;
  on.mesh = off.mesh = MeshOptions::forPanelCount(v, 1500);
  off.tailInHullWake = false;
  return {makePanelCaptiveSolver(v, on, kRef), makePanelCaptiveSolver(v, off, kRef)};
}
}  // namespace

TEST(Captive, SeedMatrixHasTheSeedTests) {
  const auto m = seedMatrix();
  EXPECT_EQ(m.size(), 6u + 15 + 15 + 5 + 5 + 8);
  int drift = 0, arm = 0;
  for (const auto& c : m)
    drift += c.test == CaptiveTest::Drift, arm += c.test == CaptiveTest::ArmYaw || c.test == CaptiveTest::ArmPitch;
  EXPECT_EQ(drift, 15);
  EXPECT_EQ(arm, 8);
  CaptiveCondition c{CaptiveTest::Drift, 3.0};
  c.drift = 0.1;
  EXPECT_NEAR(c.velocity().y(), -3.0 * std::sin(0.1), 1e-15);  // v' = −β
}

// ±β give mirrored loads; a rotating arm of very large radius tends to the straight tow;
// the drift moment of the bare hull is the Munk moment N'v = Y'v̇ − X'u̇ of its added masses.
TEST(Captive, BareHullSymmetryArmLimitAndMunk) {
  const Vehicle v = suboffPreset("AFF-1");
  PanelCaptiveOptions potential;  // the panel method's own moment, without the viscous hull lift
  potential.mesh = kMesh;
  potential.hullViscousLift = false;
  auto solver = makePanelCaptiveSolver(v, potential, kRef);
  CaptiveCondition p{CaptiveTest::Drift, 3.0}, m{CaptiveTest::Drift, 3.0};
  p.drift = 4 * manta::kRadPerDeg;
  m.drift = -p.drift;
  const auto rp = solver->run(p), rm = solver->run(m);
  EXPECT_NEAR(rp.loads[0], rm.loads[0], 1e-9 * std::abs(rp.loads[0]));
  EXPECT_NEAR(rp.loads[1], -rm.loads[1], 1e-9 * std::abs(rp.loads[5]));
  EXPECT_NEAR(rp.loads[5], -rm.loads[5], 1e-9 * std::abs(rp.loads[5]));
  CaptiveCondition straight{CaptiveTest::Straight, 3.0}, arm{CaptiveTest::ArmYaw, 3.0};
  arm.armRadius = 1e7;
  const auto rs = solver->run(straight), ra = solver->run(arm);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(ra.loads[i], rs.loads[i], 1e-5 * (1 + std::abs(rs.loads[0])));
  EXPECT_LT(rs.loads[0], 0.0);  // resistance
  const PanelSolver ps(buildMesh(v, kMesh));
  const auto MA = ps.addedMass(kRef.rho, Eigen::Vector3d(-kRef.originAftOfNose, 0, 0));
  const double q3 = 0.5 * kRef.rho * std::pow(kRef.length, 3);
  const double Nv = rp.prime[5] / (std::cos(p.drift) * -std::sin(p.drift));  // N' = N'v u' v'
  EXPECT_TRUE(manta::test::relNear(Nv, (MA(0, 0) - MA(1, 1)) / q3, 0.01)) << Nv;
}

// The whole chain on the bare hull: the drift sweep's forces, fitted by Ceres, give N'v equal
// to the Munk moment of the panel added masses (1 %) and no linear side force (potential flow
// gives none; Allen & Perkins' cross-flow drag over the whole length is quadratic).
TEST(Captive, FittedBareHullCoefficientsAreMunkAndCrossFlow) {
  const Vehicle v = suboffPreset("AFF-1");
  PanelCaptiveOptions potential;
  potential.mesh = kMesh;
  potential.hullViscousLift = false;
  auto solver = makePanelCaptiveSolver(v, potential, kRef);
  std::vector<CaptiveCondition> sweep;
  for (int d = -14; d <= 14; d += 2) {
    CaptiveCondition c{CaptiveTest::Drift, 3.0};
    c.drift = d * manta::kRadPerDeg;
    sweep.push_back(c);
  }
  const auto results = runMatrix(*solver, sweep, "").runs;
  manta::coefficients::ExtractionOptions o;
  o.length = kRef.length;
  const auto fitted = manta::coefficients::extractCoefficients(CaptiveTable{"AFF-1 drift", results, {}}, o);
  const auto MA = *solver->addedMass();
  const double q3 = 0.5 * kRef.rho * std::pow(kRef.length, 3);
  double Nv = NAN, Yv = NAN, Yvv = NAN;
  for (const auto& c : fitted) {
    if (c.name == "Nv") Nv = c.value;
    if (c.name == "Yv") Yv = c.value;
    if (c.name == "Yv|v|") Yvv = c.value;
  }
  EXPECT_TRUE(manta::test::relNear(Nv, (MA(0, 0) - MA(1, 1)) / q3, 0.01)) << Nv;
  EXPECT_LT(std::abs(Yv), 0.02 * std::abs(Nv));
  EXPECT_LT(Yvv, -0.05);  // the hull's cross-flow drag, -(1/2) C_D ∫2R ds / L² ≈ -0.08
}

namespace {
// A solver that counts its runs and fails after a given number (an interrupted batch).
class FlakySolver final : public CaptiveSolver {
 public:
  explicit FlakySolver(int failAfter) : failAfter_(failAfter) {}
  std::string name() const override { return "flaky"; }
  CaptiveRun run(const CaptiveCondition& c) override {
    if (++calls == failAfter_) throw std::runtime_error("node lost");
    CaptiveRun r;
    r.condition = c;
    r.prime[1] = -0.03 * c.velocity().y() / c.speed;
    r.loads[1] = 100 * r.prime[1];
    r.panels = 10;
    return r;
  }
  int calls = 0;

 private:
  int failAfter_;
};
}  // namespace

// Through the database an interrupted batch resumes: the finished runs are served, the rest
// computed once, and the table ends with every condition exactly once.
TEST(Captive, InterruptedBatchResumesFromTheDatabase) {
  const std::string file = testing::TempDir() + "/resume_batch.db";
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file + ext);
  manta::coefficients::Database db(file);
  const CaptiveStore store{&db, db.campaign("test", "hash", "flaky", ""), {}};
  const auto matrix = seedMatrix();
  FlakySolver first(20);
  EXPECT_THROW(runMatrix(first, matrix, "", store), std::runtime_error);
  EXPECT_EQ(db.runs(store.campaign).size(), 19u);  // the 19 finished runs are kept
  FlakySolver second(1000);
  const std::string csv = testing::TempDir() + "/resume_batch.csv";
  std::filesystem::remove(csv);
  const auto batch = runMatrix(second, matrix, csv, store);
  const auto& results = batch.runs;
  EXPECT_EQ(batch.served, 19);
  EXPECT_EQ(batch.computed, int(matrix.size()) - 19);
  EXPECT_EQ(second.calls, int(matrix.size()) - 19);
  EXPECT_EQ(results.size(), matrix.size());
  EXPECT_EQ(db.runs(store.campaign).size(), matrix.size());
  std::ifstream in(csv);
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, int(matrix.size()) + 1);
  FlakySolver third(1);  // would fail at once: everything must come from the database
  EXPECT_EQ(runMatrix(third, matrix, "", store).served, int(matrix.size()));
}

// captive.csv never mixes campaigns or loses batches: without a database a batch of another
// campaign (vehicle, settings) is refused before it runs, one of the same campaign appends, a row
// torn by a kill is cut off; with a database the file is the whole campaign, earlier batches
// included; a file of an older layout is kept aside; a file mixing campaigns is refused by the reader.
TEST(Captive, CaptiveCsvNeverMixesCampaignsOrLosesBatches) {
  const std::string csv = testing::TempDir() + "/campaign_batch.csv";
  for (const auto& f : {csv, csv + ".1.old"}) std::filesystem::remove(f);
  auto matrix = seedMatrix();
  matrix.resize(6);
  FlakySolver solver(1000);
  CaptiveStore a, b;
  a.key = "aaaaaaaaaaaaaaaa";
  b.key = "bbbbbbbbbbbbbbbb";
  runMatrix(solver, {matrix[0], matrix[1]}, csv, a);
  runMatrix(solver, {matrix[2]}, csv, a);  // the same campaign appends
  EXPECT_EQ(manta::coefficients::readCaptiveCsv(csv).runs.size(), 3u);
  EXPECT_EQ(manta::coefficients::readCaptiveCsv(csv).campaign, a.key);
  const int before = solver.calls;
  try {
    runMatrix(solver, {matrix[3]}, csv, b);
    ADD_FAILURE() << "a batch of another campaign was appended";
  } catch (const manta::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign_batch.csv: campaign: holds runs of campaign \"aaaaaaaaaaaaaaaa\""),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(solver.calls, before);  // refused before anything ran
  // A kill in the middle of a row: the torn row is dropped, the batch appends after the last whole one.
  {
    std::ofstream out(csv, std::ios::app);
    out << "drift,3,4";
  }
  runMatrix(solver, {matrix[3]}, csv, a);
  EXPECT_EQ(manta::coefficients::readCaptiveCsv(csv).runs.size(), 4u);
  // A hand-mixed file is refused by the reader, naming the line.
  {
    std::string text = manta::readTextFile(csv);
    const auto last = text.rfind(a.key);
    text.replace(last, a.key.size(), b.key);
    manta::writeFileAtomic(csv, text);
  }
  try {
    manta::coefficients::readCaptiveCsv(csv);
    ADD_FAILURE() << "a mixture of campaigns was read";
  } catch (const manta::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 5, campaign: \"bbbbbbbbbbbbbbbb\" differs from \"aaaaaaaaaaaaaaaa\""),
              std::string::npos)
        << e.what();
  }
  // An older layout (no campaign column) is kept aside, not appended to or lost.
  manta::writeFileAtomic(csv, "test,speed_m_s\nstraight,3\n");
  runMatrix(solver, {matrix[0]}, csv, a);
  EXPECT_EQ(manta::readTextFile(csv + ".1.old"), "test,speed_m_s\nstraight,3\n");
  EXPECT_EQ(manta::coefficients::readCaptiveCsv(csv).runs.size(), 1u);
  // With a database: two batches of one campaign, the file ends with both.
  std::filesystem::remove(csv);
  const std::string dbFile = testing::TempDir() + "/campaign_batch.db";
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(dbFile + ext);
  manta::coefficients::Database db(dbFile);
  CaptiveStore stored{&db, db.campaign("test", "hash", "flaky", ""), a.key};
  runMatrix(solver, {matrix[0], matrix[1], matrix[2]}, csv, stored);
  runMatrix(solver, {matrix[4]}, csv, stored);
  const auto table = manta::coefficients::readCaptiveCsv(csv);
  EXPECT_EQ(table.runs.size(), 4u);
  EXPECT_EQ(table.campaign, a.key);
}

TEST(Captive, BatchWritesRowsAsItGoes) {
  auto solver = makePanelCaptiveSolver(suboffPreset("AFF-1"), kMesh, kRef);
  std::vector<CaptiveCondition> m = {{CaptiveTest::Straight, 3.0}, {CaptiveTest::Drift, 3.0}};
  m[1].drift = 0.05;
  const std::string file = testing::TempDir() + "/captive_batch.csv";
  std::filesystem::remove(file);
  runMatrix(*solver, m, file);
  runMatrix(*solver, {m[0]}, file);  // appends, one header
  std::ifstream in(file);
  std::string line;
  int lines = 0, headers = 0;
  while (std::getline(in, line)) ++lines, headers += line.rfind("test,", 0) == 0;
  EXPECT_EQ(lines, 4);
  EXPECT_EQ(headers, 1);
}

// The bare hull with the viscous hull lift (Hopkins 1951): the fitted Y′v is the DATCOM body
// lift slope −2 (k2 − k1) S(ξ0)/L² (plus the panel method's residue, ~1e-4 of it), the drift
// moment is less destabilising than Munk's, and the slow arms give yaw damping N′r < 0 with
// Y′r > 0 (the afterbody force of a turning hull): the physical signs.
TEST(Captive, BareHullViscousLiftGivesSideForceAndYawDamping) {
  const Vehicle v = suboffPreset("AFF-1");
  PanelCaptiveOptions o;
  o.mesh = kMesh;
  auto solver = makePanelCaptiveSolver(v, o, kRef);
  const auto results = runMatrix(*solver, embeddedMatrix(kRef.length), "").runs;
  manta::coefficients::ExtractionOptions eo;
  eo.length = kRef.length;
  std::map<std::string, double> c;
  for (const auto& f : manta::coefficients::extractCoefficients(CaptiveTable{"AFF-1", results, {}}, eo))
    c[f.name] = f.value;
  const auto& hull = *v.hull;
  const double x0 = hopkinsSeparationStation(hull), S0 = M_PI * std::pow(hull.radius(x0), 2);
  const double k = munkFactor(hull.length() / (2 * 0.254));  // SUBOFF: D = 0.508 m
  // What the model adds inside the solver, at 1° drift (cos β cos(β/2) = 1 − 2e-4), with the
  // cross-flow drag over the same length in both runs: exactly the slope.
  PanelCaptiveOptions with = o, without = o;
  with.hopkinsCrossFlow = without.hopkinsCrossFlow = false;
  without.hullViscousLift = false;
  CaptiveCondition p{CaptiveTest::Drift, 3.0};
  p.drift = manta::kRadPerDeg;
  const double added = makePanelCaptiveSolver(v, with, kRef)->run(p).prime[1] -
                       makePanelCaptiveSolver(v, without, kRef)->run(p).prime[1];
  EXPECT_TRUE(manta::test::relNear(added / -std::sin(p.drift), -2 * k * S0 / std::pow(kRef.length, 2), 1e-3));
  // The fit over ±14° (panel residue, cross-flow drag and the cos β cos(β/2) shape included).
  EXPECT_TRUE(manta::test::relNear(c["Yv"], -2 * k * S0 / std::pow(kRef.length, 2), 0.04)) << c["Yv"];
  const auto MA = *solver->addedMass();
  const double munk = (MA(0, 0) - MA(1, 1)) / (0.5 * kRef.rho * std::pow(kRef.length, 3));
  EXPECT_LT(c["Nv"], 0.0);
  EXPECT_LT(std::abs(c["Nv"]), 0.8 * std::abs(munk));
  EXPECT_GT(c["Yr"], 0.0);
  EXPECT_LT(c["Nr"], -0.001);
  EXPECT_LT(c["Zw"], 0.0);
  EXPECT_LT(c["Mq"], -0.001);
}

// The fitted linear rotary terms are slopes at r′ → 0: equal to the centred difference of the two
// slowest arms (r′ = ±0.01) within 1 %, on the appended hull in yaw and in pitch.
TEST(Captive, RotarySlopesAreCentredDifferencesOfSlowArms) {
  const auto arms = aff8EmbeddedRuns({CaptiveTest::ArmYaw, CaptiveTest::ArmPitch}, 16);
  for (const auto& [name, test, load] : {std::tuple{"Yr", CaptiveTest::ArmYaw, 1},
                                         {"Nr", CaptiveTest::ArmYaw, 5},
                                         {"Zq", CaptiveTest::ArmPitch, 2},
                                         {"Mq", CaptiveTest::ArmPitch, 4}}) {
    const double d = arms.centred(test, load, 0.01);
    std::printf("%s: fitted %.6f, centred difference at r' = ±0.01 %.6f\n", name, arms.fit.at(name), d);
    EXPECT_TRUE(manta::test::relNear(arms.fit.at(name), d, 0.01)) << name;
  }
}

// A rudder deflected in drift (a combined run of a tank matrix): in potential flow the loads are
// those of drift plus those of the rudder, up to the second-order cross term of the linearised
// boundary condition (n_δ − n)·(V_β − V_0): within 3 % of the rudder's side force at 6° and 10°.
TEST(Captive, RudderInDriftSuperposesInPotentialFlow) {
  const Vehicle v = suboffPreset("AFF-8");
  auto s = makePanelCaptiveSolver(v, potentialOnly(MeshOptions::forPanelCount(v, 1500)), kRef);
  CaptiveCondition drift{CaptiveTest::Drift, 3.3436}, rudder{CaptiveTest::Rudder, 3.3436},
      both{CaptiveTest::Rudder, 3.3436}, tow{CaptiveTest::Straight, 3.3436};
  drift.drift = both.drift = 6 * manta::kRadPerDeg;
  rudder.rudder = both.rudder = 10 * manta::kRadPerDeg;
  const auto d = s->run(drift), r = s->run(rudder), b = s->run(both), t = s->run(tow);
  for (int k : {1, 5}) {
    const double superposed = d.prime[k] + r.prime[k] - t.prime[k];
    EXPECT_LT(std::abs(b.prime[k] - superposed), 0.03 * std::abs(r.prime[k] - t.prime[k]))
        << k << ": " << b.prime[k] << " vs " << superposed;
  }
}

// The fins in the hull's separated cross-flow: a deflection without cross-flow is untouched, and
// in drift the stern fins' share shrinks, so the side force falls in magnitude while keeping its
// sign; the sail (ahead of ξ0) is not a tail fin.
TEST(Captive, TailInHullWakeActsOnTheCrossFlowShareOnly) {
  auto [a, b] = aff8WithAndWithoutTailWake();
  CaptiveCondition rudder{CaptiveTest::Rudder, 3.3436}, drift{CaptiveTest::Drift, 3.0};
  rudder.rudder = 10 * manta::kRadPerDeg;
  drift.drift = 6 * manta::kRadPerDeg;
  const auto ra = a->run(rudder), rb = b->run(rudder);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(ra.prime[k], rb.prime[k], 1e-12) << k;
  const auto da = a->run(drift), db = b->run(drift);
  EXPECT_GT(da.prime[1], 0.0);  // v′ < 0 at β > 0: Y′ = Y′v v′ > 0
  EXPECT_LT(da.prime[1], 0.97 * db.prime[1]);
  EXPECT_GT(da.prime[1], 0.75 * db.prime[1]);
}

// The lifting ring wing and its struts (AFF-6): the struts run into the ring with a non-conforming
// junction (the parts of each inside the other are not wetted, a strut's trailing edge ends where
// its wake would enter the ring), so the potential-flow straight tow keeps a small residue
// (d'Alembert: 0; the axisymmetric ring circulation sheds no trailing vorticity) on two meshes — it
// was −8 N and +34 N before the struts left the wetted surface, against a friction drag of 96 N —
// and the ring's friction is in the resistance.
TEST(Captive, RingWingAndStrutsKeepDAlembert) {
  const Vehicle v = suboffPreset("AFF-6");
  for (int n : {2500, 4000}) {
    const PanelCaptiveOptions o = potentialOnly(MeshOptions::forPanelCount(v, n));
    CaptiveCondition tow{CaptiveTest::Straight, 3.046};
    const auto r = makePanelCaptiveSolver(v, o, kRef)->run(tow);
    const auto mesh = buildMesh(v, o.mesh);
    const auto R = resistance(v, mesh, 3.046, kRef.rho, kRef.nu);
    std::printf("AFF-6, %d panels: potential X = %.2f N, friction %.1f N\n", r.panels, r.loads[0], R.total);
    EXPECT_LT(std::abs(r.loads[0]), 0.1 * R.total);
    double ring = 0;
    for (const auto& p : R.parts)
      if (p.name == "ring_wing_1") ring = p.drag;
    EXPECT_GT(ring, 0.02 * R.total);
  }
}

namespace {
// The default solver on `panels` panels of `v`, and the same with one switch cleared.
std::pair<PanelCaptiveOptions, PanelCaptiveOptions> withAndWithout(const Vehicle& v, int panels,
                                                                   bool PanelCaptiveOptions::*field) {
  PanelCaptiveOptions on;
  on.mesh = MeshOptions::forPanelCount(v, panels);
  PanelCaptiveOptions off = on;
  off.*field = false;
  return {on, off};
}
}  // namespace

// The junction-drag switch reaches a drift run's axial force: with it off, X rises by the junctions'
// Hoerner drag that the resistance breakdown lists (on the axial flow, cos β), and nothing else moves.
TEST(Captive, JunctionDragSwitchMovesOnlyTheAxialForce) {
  const Vehicle v = suboffPreset("AFF-8");
  const auto [on, off] = withAndWithout(v, 1500, &PanelCaptiveOptions::junctionDrag);
  CaptiveCondition drift{CaptiveTest::Drift, 3.0};
  drift.drift = 4.0 * M_PI / 180;
  const auto a = makePanelCaptiveSolver(v, on, kRef)->run(drift), b = makePanelCaptiveSolver(v, off, kRef)->run(drift);
  const auto R = resistance(v, buildMesh(v, on.mesh), 3.0, kRef.rho, kRef.nu);
  double junctions = 0;
  for (const auto& p : R.parts)
    if (p.name.ends_with(" root")) junctions += p.drag;
  EXPECT_GT(junctions, 0.05 * R.total);
  // The drag acts along the body axis on the axial flow (R(U) u/U, as the friction).
  EXPECT_NEAR(b.loads[0] - a.loads[0], junctions * std::cos(4.0 * M_PI / 180), 1e-6 * junctions);
  for (int k = 1; k < 6; ++k) EXPECT_EQ(a.loads[k], b.loads[k]) << k;
}

// d'Alembert's balance: with the axial flow's pressure residue taken out, a straight tow's axial
// force is the resistance (friction, form and junction drag) and the induced drag alone; the residue
// the pressure integral leaves at 1,500 panels is more than 1 % of the resistance, and a drift run
// loses the same residue scaled with u² = U² cos²β.
TEST(Captive, DAlembertTakesThePressureResidueOutOfTheAxialForce) {
  const Vehicle v = suboffPreset("AFF-8");
  const auto [on, off] = withAndWithout(v, 1500, &PanelCaptiveOptions::dAlembert);
  auto a = makePanelCaptiveSolver(v, on, kRef), b = makePanelCaptiveSolver(v, off, kRef);
  const CaptiveCondition tow{CaptiveTest::Straight, 3.0};
  const double R = resistance(v, buildMesh(v, on.mesh), 3.0, kRef.rho, kRef.nu).total;
  const auto ta = a->run(tow), tb = b->run(tow);
  EXPECT_NEAR(ta.loads[0], -R, 1e-3 * R);  // the undeflected hull's induced drag: under 0.1 %
  const double residue = tb.loads[0] - ta.loads[0];
  std::printf("AFF-8, %d panels: pressure residue %.3f N against a resistance of %.1f N\n", ta.panels, residue, R);
  EXPECT_GT(std::abs(residue), 0.01 * R);
  CaptiveCondition drift{CaptiveTest::Drift, 3.0};
  drift.drift = 6.0 * M_PI / 180;
  const auto da = a->run(drift), db = b->run(drift);
  EXPECT_NEAR(db.loads[0] - da.loads[0], residue * std::pow(std::cos(drift.drift), 2), 1e-9 * R);
  for (int k = 1; k < 6; ++k) EXPECT_EQ(da.loads[k], db.loads[k]) << k;
}

// The boundary layer and a deflected rudder's carry-over: slender-body theory carries over onto the hull a
// fixed proportion of a fin's lift, so with the layer on, the rudder's whole side force (fins and hull)
// falls by the fraction the fins alone keep in the layer. That fraction is computed here from the
// geometrically deflected mesh (2°, potential flow) with the 1/7-power layer's (u/U)² on the fins'
// panels: 0.848 on AFF-3, and the linearised rudder's whole side force keeps 0.865 (the two deflection
// models' pressure distributions differ slightly). Before, the hull kept its potential-flow
// carry-over and the side force kept 0.910.
TEST(Captive, BoundaryLayerScalesTheRuddersCarryOverWithItsLift) {
  const Vehicle v = suboffPreset("AFF-3");
  const MeshOptions mesh = MeshOptions::forPanelCount(v, 2500);
  const double U = 3.0, delta = 2 * manta::kRadPerDeg;
  // The fins' share of the side force, scaled by the layer or not, for rudder δ (geometry).
  auto finsSideForce = [&](double rudder, bool layer) {
    Vehicle d = v;
    for (auto& w : d.wings) w.setCommands(rudder, 0, 0);
    const SurfaceMesh m = buildMesh(d, mesh);
    PanelSolver solver(m);
    const HullProfile& hull = *d.hull;
    std::vector<double> weight(solver.panelCount(), 0.0);
    for (int i = 0; i < solver.panelCount(); ++i) {
      const int k = solver.meshPanel(i);
      for (const auto& part : m.parts)
        if (k >= part.firstPanel && k < part.firstPanel + part.panelCount && part.name != "hull") {
          const Eigen::Vector3d x = m.centroid(k);
          const double s = std::clamp(-x.x(), 0.0, hull.length());
          weight[i] = layer ? boundaryLayerDynamicPressureRatio(std::hypot(x.y(), x.z()) - hull.radius(s),
                                                                hullBoundaryLayerThickness(hull, s, U, kRef.nu))
                            : 1.0;
        }
    }
    const Eigen::Vector3d V(U, 0, 0), origin(-kRef.originAftOfNose, 0, 0);
    const auto flow = solver.steadyMotion(V, Eigen::Vector3d::Zero(), origin);
    return solver.motionLoads(flow, V, Eigen::Vector3d::Zero(), kRef.rho, origin, nullptr, &weight)[1];
  };
  const double kept =
      (finsSideForce(delta, true) - finsSideForce(0, true)) / (finsSideForce(delta, false) - finsSideForce(0, false));
  PanelCaptiveOptions off = potentialOnly(mesh);
  PanelCaptiveOptions on = off;
  on.appendageBoundaryLayer = true;
  CaptiveCondition rudder{CaptiveTest::Rudder, U}, tow{CaptiveTest::Straight, U};
  rudder.rudder = delta;
  auto a = makePanelCaptiveSolver(v, on, kRef), b = makePanelCaptiveSolver(v, off, kRef);
  const double whole =
      (a->run(rudder).loads[1] - a->run(tow).loads[1]) / (b->run(rudder).loads[1] - b->run(tow).loads[1]);
  std::printf("AFF-3 rudder in the boundary layer: the fins keep %.4f, the whole side force %.4f\n", kept, whole);
  EXPECT_GT(kept, 0.8);
  EXPECT_LT(kept, 0.95);
  EXPECT_NEAR(whole, kept, 0.03);
}

// K′p as a test kind of the embedded matrix: its eight steady-roll runs (p′ = ±0.02 … ±0.2) fitted with
// K′p p′ + K′p|p| p′|p′| give the centred difference of the ±0.02 runs within 1 % (the slope at p′ → 0),
// and the nonlinear part is damping too (the fins' cross-flow drag opposes the rotation).
TEST(Captive, RollDampingIsFittedFromTheMatrixRollRuns) {
  const auto roll = aff8EmbeddedRuns({CaptiveTest::Roll}, 8);
  const double centred = roll.centred(CaptiveTest::Roll, 3, 0.02);
  std::printf("AFF-8 roll: K'p fit %.4e, centred %.4e, K'p|p| %.3e\n", roll.fit.at("Kp"), centred,
              roll.fit.at("Kp|p|"));
  EXPECT_TRUE(manta::test::relNear(roll.fit.at("Kp"), centred, 0.01));
  EXPECT_LT(roll.fit.at("Kp"), 0.0);
  EXPECT_LT(roll.fit.at("Kp|p|"), 0.0);
}

// Steady roll (the pipeline's K′p runs): the roll damping is negative, odd in p, and the tail-wake
// correction leaves it alone (a rolling circular hull puts no upwash on its fins).
TEST(Captive, SteadyRollDampsAndKeepsTheFinsUpwashFree) {
  auto [a, b] = aff8WithAndWithoutTailWake();
  CaptiveCondition plus{CaptiveTest::Roll, 3.0}, minus{CaptiveTest::Roll, 3.0};
  plus.armRadius = kRef.length / 0.05;
  minus.armRadius = -plus.armRadius;
  EXPECT_NEAR(plus.rotation().x(), 3.0 * 0.05 / kRef.length, 1e-15);
  const auto rp = a->run(plus), rm = a->run(minus), bp = b->run(plus);
  EXPECT_LT(rp.prime[3], 0.0);
  EXPECT_NEAR(rp.prime[3], -rm.prime[3], 1e-3 * std::abs(rp.prime[3]));
  EXPECT_NEAR(rp.prime[3], bp.prime[3], 1e-9 * std::abs(rp.prime[3]));
}

// The linearised deflection's drag (PanelCaptiveOptions::deflectionDrag). The turned normals tilt the
// rudders' normal force by δ without the leading-edge suction of a deflected section: X′δrδr from their
// pressure is more than twice the Trefftz-plane induced drag. With the Trefftz plane it agrees with
// the induced drag of the re-meshed deflected rudders (an independent geometry and matrix), and it
// respects Munk's minimum, D ≥ Y²/(π q b²) over the rudders' tip-to-tip span b; the lateral loads are
// untouched.
TEST(Captive, LinearisedDeflectionDragIsTheTrefftzPlaneDrag) {
  const Vehicle v = suboffPreset("AFF-8");
  const MeshOptions mesh = MeshOptions::forPanelCount(v, 2500);
  PanelCaptiveOptions on = potentialOnly(mesh), off = on;
  off.deflectionDrag = false;
  auto a = makePanelCaptiveSolver(v, on, kRef), b = makePanelCaptiveSolver(v, off, kRef);
  const double U = 3.0, delta = 10 * manta::kRadPerDeg, q = 0.5 * kRef.rho * U * U, L = kRef.length;
  CaptiveCondition tow{CaptiveTest::Straight, U}, plus{CaptiveTest::Rudder, U}, minus = plus;
  plus.rudder = delta, minus.rudder = -delta;
  const auto t = a->run(tow), p = a->run(plus), m = a->run(minus), pOff = b->run(plus);
  EXPECT_NEAR(t.prime[0], b->run(tow).prime[0], 1e-15);  // undeflected: the pressure integral as before
  for (int k = 1; k < 6; ++k) EXPECT_NEAR(p.prime[k], pOff.prime[k], 1e-12) << k;
  EXPECT_NEAR(p.prime[0], m.prime[0], 1e-9);  // even in δ
  const double Xdd = (p.prime[0] - t.prime[0]) / (delta * delta),
               XddOff = (pOff.prime[0] - t.prime[0]) / (delta * delta);
  // The re-meshed rudders at +10°: their Trefftz-plane induced drag.
  Vehicle deflected = v;
  for (auto& w : deflected.wings) w.setCommands(delta, 0, 0);
  const PanelSolver g(buildMesh(deflected, mesh));
  const Eigen::Vector3d V(U, 0, 0), zero = Eigen::Vector3d::Zero(), origin(-kRef.originAftOfNose, 0, 0);
  const auto flow = g.steadyMotion(V, zero, origin);
  const double D = g.trefftz(flow, U, kRef.rho).inducedDrag, Y = g.motionLoads(flow, V, zero, kRef.rho, origin)[1];
  double span = 0;
  for (const auto& part : g.mesh().parts)
    if (part.name.find("rudder") != std::string::npos)
      for (int i = part.firstPanel; i < part.firstPanel + part.panelCount; ++i)
        for (int k : g.mesh().panels[i]) span = std::max(span, 2 * std::abs(g.mesh().vertices[k].z()));
  const double XddGeometry = -D / (q * L * L * delta * delta), munk = Y * Y / (M_PI * q * span * span);
  std::printf("X'drdr: Trefftz %.5f, turned-normal pressure %.5f, re-meshed Trefftz %.5f; D %.2f N >= %.2f N\n", Xdd,
              XddOff, XddGeometry, D, munk);
  EXPECT_LT(Xdd, 0.0);
  EXPECT_TRUE(manta::test::relNear(Xdd, XddGeometry, 0.15));
  EXPECT_GT(XddOff / Xdd, 2.0);
  EXPECT_GT(D, munk);
  EXPECT_GT(-Xdd * q * L * L * delta * delta, munk);
}

// The afterbody's vortex pair at the tail: in drift it lowers the fins' side force (the pair opposes the
// cross-flow across the rudders' span) and keeps ±β mirrored; a deflection without cross-flow is
// untouched, and without the hull lift (whose force is the pair's impulse) there is no pair.
TEST(Captive, TailVortexActsOnTheCrossFlowShareOnly) {
  const Vehicle v = suboffPreset("AFF-8");
  PanelCaptiveOptions on, off, noLift, noLiftOff;
  on.mesh = off.mesh = noLift.mesh = noLiftOff.mesh = MeshOptions::forPanelCount(v, 1500);
  off.tailVortex = false;
  noLift.hullViscousLift = noLiftOff.hullViscousLift = false;
  noLiftOff.tailVortex = false;
  auto a = makePanelCaptiveSolver(v, on, kRef), b = makePanelCaptiveSolver(v, off, kRef);
  CaptiveCondition rudder{CaptiveTest::Rudder, 3.3436}, drift{CaptiveTest::Drift, 3.0}, mirror = drift;
  rudder.rudder = 10 * manta::kRadPerDeg;
  drift.drift = 6 * manta::kRadPerDeg, mirror.drift = -drift.drift;
  const auto ra = a->run(rudder), rb = b->run(rudder);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(ra.prime[k], rb.prime[k], 1e-12) << k;
  const auto da = a->run(drift), db = b->run(drift), ma = a->run(mirror);
  EXPECT_GT(da.prime[1], 0.0);
  EXPECT_LT(da.prime[1], 0.97 * db.prime[1]);
  EXPECT_GT(da.prime[1], 0.75 * db.prime[1]);
  EXPECT_LT(std::abs(da.prime[5]), std::abs(db.prime[5]) * 1.2);
  EXPECT_NEAR(ma.prime[1], -da.prime[1], 1e-9);
  EXPECT_NEAR(ma.prime[5], -da.prime[5], 1e-9);
  const auto na = makePanelCaptiveSolver(v, noLift, kRef)->run(drift),
             nb = makePanelCaptiveSolver(v, noLiftOff, kRef)->run(drift);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(na.prime[k], nb.prime[k], 1e-12) << k;
}

// A ring wing aft of ξ0 in the separated afterbody flow: its share of a drift run's loads loses the
// potential blockage of the local hull, so the side force grows by 1/(1 − a²/R²) − 1 of the ring's
// share (measured here as the loads of hull + ring less those of the bare hull), and a run without
// cross-flow is untouched.
TEST(Captive, RingWingInTheHullWakeLosesTheHullBlockage) {
  Vehicle ring = suboffPreset("AFF-6");
  ring.wings.clear();  // the ring alone: the struts are fins with weights of their own
  const Vehicle bare = suboffPreset("AFF-1");
  PanelCaptiveOptions off = potentialOnly(MeshOptions::forPanelCount(ring, 2000)), on = off;
  on.tailInHullWake = true;
  CaptiveCondition drift{CaptiveTest::Drift, 3.0}, tow{CaptiveTest::Straight, 3.0};
  drift.drift = 4 * manta::kRadPerDeg;
  auto a = makePanelCaptiveSolver(ring, on, kRef), b = makePanelCaptiveSolver(ring, off, kRef);
  const auto da = a->run(drift), db = b->run(drift);
  PanelCaptiveOptions bareOff = off;
  bareOff.mesh = MeshOptions::forPanelCount(bare, 2000);
  const auto dh = makePanelCaptiveSolver(bare, bareOff, kRef)->run(drift);
  const auto& r = ring.rings.front();
  const double s = 0.5 * (r.point(0.5, +1).first + r.point(0.5, -1).first),
               R = 0.5 * (r.point(0.5, +1).second + r.point(0.5, -1).second), h = ring.hull->radius(s);
  const double weight = 1 / (1 - h * h / (R * R)) - 1;
  const double share = db.prime[1] - dh.prime[1];
  std::printf("ring in the hull wake: weight %.4f, Y' %.6f -> %.6f, ring share %.6f, ratio %.3f\n", weight, db.prime[1],
              da.prime[1], share, (da.prime[1] - db.prime[1]) / share);
  EXPECT_GT(weight, 0.02);
  EXPECT_GT(std::abs(share), 0.1 * std::abs(db.prime[1]));
  EXPECT_TRUE(manta::test::relNear((da.prime[1] - db.prime[1]) / share, weight, 0.15));
  const auto ta = a->run(tow), tb = b->run(tow);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(ta.prime[k], tb.prime[k], 1e-12) << k;
}
