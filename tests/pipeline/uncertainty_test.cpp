// The campaign-level discretisation study (pipeline/uncertainty.hpp): the refined mesh family,
// and U_num of loads and coefficients from three meshes whose results follow a known order.
#include "manta/pipeline/uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "manta/common/input_error.hpp"

namespace {

using namespace manta::pipeline;

// Coarsening keeps the hull's circumferential count a multiple of 4 and falls in every direction.
TEST(DiscretisationStudy, RefinedMeshesCoarsenEveryDirection) {
  manta::cfd::MeshOptions fine;
  fine.hullAxial = 80, fine.hullCircumferential = 36, fine.wingChordwise = 12, fine.wingSpanwise = 8;
  const auto m = refinedMeshes(fine, std::sqrt(2.0));
  EXPECT_EQ(m[0].hullAxial, 80);
  EXPECT_EQ(m[1].hullAxial, 57);
  EXPECT_EQ(m[2].hullAxial, 40);
  for (const auto& k : m) EXPECT_EQ(k.hullCircumferential % 4, 0);
  EXPECT_LT(m[2].hullCircumferential, m[1].hullCircumferential);
  EXPECT_LT(m[1].hullCircumferential, m[0].hullCircumferential);
  EXPECT_LT(m[2].wingChordwise, m[0].wingChordwise);
  EXPECT_THROW(refinedMeshes(fine, 1.0), std::invalid_argument);
}

// Loads and coefficients that follow φ(h) = φ0 + C h² on three meshes (h ∝ N^(-1/2)) come out
// monotone with p = 2 and φ_ext = φ0; a coefficient missing on one mesh is left out; runs that
// do not match across the meshes are refused.
TEST(DiscretisationStudy, RecoversTheOrderOfLoadsAndCoefficients) {
  const std::array<int, 3> panels{4000, 2000, 1000};
  auto phi = [&](int m, double phi0, double C) { return phi0 + C / panels[m]; };  // h² ∝ 1/N
  std::array<std::vector<manta::cfd::CaptiveRun>, 3> runs;
  std::array<std::vector<manta::coefficients::FittedCoefficient>, 3> fits;
  std::array<Eigen::Matrix<double, 6, 6>, 3> added;
  for (int m = 0; m < 3; ++m) {
    manta::cfd::CaptiveRun r;
    r.condition = {manta::coefficients::CaptiveTest::Drift, 3.0};
    r.condition.drift = 0.1;
    r.panels = panels[m];
    for (int k = 0; k < 6; ++k) r.prime[k] = phi(m, 0.01 * (k + 1), 2.0);
    runs[m].push_back(r);
    fits[m].push_back({"Yv", phi(m, -0.03, 5.0), 1e-6, 1, 5, -0.1, 0.1, "Y' = Yv v'", {}, {}, {}});
    if (m != 2) fits[m].push_back({"Nv", -0.01, 0, 1, 5, -0.1, 0.1, "", {}, {}, {}});
    added[m] = Eigen::Matrix<double, 6, 6>::Identity() * phi(m, 0.02, -3.0);
  }
  const auto s = discretisationStudy(runs, fits, added, panels, {});
  EXPECT_NEAR(s.r21, std::sqrt(2.0), 1e-12);
  ASSERT_EQ(s.runs.size(), 1u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(s.runs[0].prime[k].observedOrder, 2.0, 1e-9);
    EXPECT_NEAR(s.runs[0].prime[k].extrapolated, 0.01 * (k + 1), 1e-12);
  }
  bool yv = false, nv = false, xudot = false;
  for (const auto& c : s.coefficients) {
    if (c.name == "Yv") {
      yv = true;
      EXPECT_NEAR(c.study.extrapolated, -0.03, 1e-12);
      EXPECT_NEAR(c.study.uncertainty, 1.25 * 5.0 / 4000, 1e-12);  // F_s |φ1 − φ0|
      EXPECT_NE(s.method(c).find("monotone, p = 2.00"), std::string::npos);
    }
    nv = nv || c.name == "Nv";
    if (c.name == "Xudot") {
      xudot = true;
      EXPECT_NEAR(c.study.extrapolated, -0.02, 1e-12);  // X'u̇ = −m'11
    }
  }
  EXPECT_TRUE(yv && xudot);
  EXPECT_FALSE(nv);
  auto bad = runs;
  bad[1][0].condition.drift = 0.2;
  EXPECT_THROW(discretisationStudy(bad, fits, added, panels, {}), std::invalid_argument);
  EXPECT_NE(discretisationStudyJson(s).find("\"format\": \"manta.discretisation_study\""), std::string::npos);
}

// Three stored OpenFOAM campaigns (coarse, medium, fine volume grids, h ∝ N^(-1/3)) whose loads
// follow φ0 + C h²: the stored study finds p = 2 and φ_ext = φ0 from the runs they share (a run
// only the fine grid has is left out), on each run's own cell counts; a campaign that does not
// exist and grids that do not refine are refused.
TEST(DiscretisationStudy, FromThreeStoredCampaignsOfVolumeGrids) {
  namespace co = manta::coefficients;
  const std::string file = testing::TempDir() + "/grid_study.db";
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file + ext);
  co::Database db(file);
  const std::array<double, 3> cells{8.0e5, 1.0e5, 1.25e4};  // r = 2 in h
  std::array<std::int64_t, 3> ids{};
  for (int m = 0; m < 3; ++m) {
    ids[m] = db.campaign("SUBOFF", co::fingerprint("g"), "openfoam", "mesh=" + std::to_string(m));
    for (int k = 0; k < 3; ++k) {
      co::CaptiveRun r;
      r.condition = {co::CaptiveTest::Drift, 3.0};
      r.condition.drift = 0.05 * (k + 1);
      // The deflected state's own grid: 10 % more cells, same ratios.
      r.panels = int(cells[m] * (k == 2 ? 1.1 : 1.0));
      const double h2 = std::pow(cells[m] / cells[0], -2.0 / 3.0);  // (h/h_fine)²
      for (int q = 0; q < 6; ++q) r.prime[q] = 0.001 * (q + 1) * (k + 1) * (1 + 0.05 * h2);
      db.insertRun(ids[m], r);
    }
    if (m == 0) {
      co::CaptiveRun extra;
      extra.condition = {co::CaptiveTest::Drift, 3.0};
      extra.condition.drift = 0.3;
      extra.panels = int(cells[0]);
      db.insertRun(ids[0], extra);
    }
    const double h2 = std::pow(cells[m] / cells[0], -2.0 / 3.0);
    db.insertFit(ids[m], {{"Yv", -0.03 * (1 + 0.1 * h2), 0, 1, 3, -0.1, 0.1, "Y' = ...", {}, {}, {}}}, "test");
  }
  const auto s = storedGridStudy(db, ids, 0.0, {});
  EXPECT_EQ(s.dimension, 3);
  EXPECT_NEAR(s.r21, 2.0, 0.01);
  ASSERT_EQ(s.runs.size(), 3u);
  for (const auto& r : s.runs)
    for (int q = 0; q < 6; ++q) {
      EXPECT_NEAR(r.prime[q].observedOrder, 2.0, 1e-6);
      EXPECT_EQ(r.prime[q].convergence, co::Convergence::Monotone);
    }
  EXPECT_NEAR(s.runs[0].prime[1].extrapolated, 0.002, 1e-12);
  ASSERT_EQ(s.coefficients.size(), 1u);
  EXPECT_NEAR(s.coefficients[0].study.extrapolated, -0.03, 1e-12);
  EXPECT_NE(s.method(s.coefficients[0]).find("cells"), std::string::npos);
  EXPECT_THROW(storedGridStudy(db, {ids[0], ids[1], 999}, 0.0, {}), manta::InputError);
  EXPECT_THROW(storedGridStudy(db, {ids[2], ids[1], ids[0]}, 0.0, {}), manta::InputError);  // coarsest first
}

}  // namespace
