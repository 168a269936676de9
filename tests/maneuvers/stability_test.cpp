#include "manta/maneuvers/stability.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace manta::maneuvers;
using manta::test::relNear;

// Roddy (1990) Table 4 prints G_h = -0.443297 and G_v = -1.162874 for the fully appended
// model; the printed derivatives reproduce them to 4e-4 and exactly (spec §4.3).
TEST(Stability, ShippedSuboffReproducesRoddysMargins) {
  const auto s = manta::test::suboff();
  const auto h = horizontalStability(s);
  const auto v = verticalStability(s, s.reference.speed);
  EXPECT_TRUE(relNear(h.Gh, -0.443297, 1e-3));
  EXPECT_TRUE(relNear(v.Gv, -1.162874, 1e-3));
  // And the values computed from the printed derivatives (verification-cases.md §7.1).
  EXPECT_TRUE(relNear(h.Gh, -0.443480, 1e-5));
  EXPECT_TRUE(relNear(v.Gv, -1.162874, 1e-5));
  EXPECT_TRUE(relNear(h.leverSway, 0.49034, 1e-4));
  EXPECT_TRUE(relNear(h.leverYaw, 0.33969, 1e-4));
  EXPECT_TRUE(relNear(v.leverHeave, 0.742200, 1e-5));
  EXPECT_TRUE(relNear(v.leverPitch, 0.34315, 1e-4));
  EXPECT_TRUE(relNear(h.A, 6.814095e-05, 1e-5));
  EXPECT_TRUE(relNear(h.B, 2.188756e-04, 1e-5));
  EXPECT_TRUE(relNear(h.C, -5.469866e-05, 1e-5));
  EXPECT_TRUE(relNear(h.roots[0].real(), 0.233005, 1e-5));
  EXPECT_TRUE(relNear(h.roots[1].real(), -3.445106, 1e-5));
  EXPECT_FALSE(h.stable);
  // Linear steady turn algebra (verification-cases.md §7.1): r'/δr = 2.60750, v'/δr = -1.00905.
  EXPECT_TRUE(relNear(h.rPerRudder, 2.60750, 1e-5));
  EXPECT_TRUE(relNear(h.vPerRudder, -1.00905, 1e-5));
}

TEST(Stability, VerticalCubicAndCriticalSpeeds) {
  auto s = manta::test::suboff();
  // With BG = 0 the cubic is that of verification-cases.md §7.1.
  s.mass.cg[2] = s.mass.cb[2] = 0;
  auto v = verticalStability(s, s.reference.speed);
  EXPECT_TRUE(relNear(v.a3, 6.344130e-05, 1e-5));
  EXPECT_TRUE(relNear(v.a2, 1.609758e-04, 1e-5));
  EXPECT_TRUE(relNear(v.a1, -5.967581e-05, 1e-5));
  EXPECT_EQ(v.a0, 0.0);
  EXPECT_FALSE(v.criticalSpeed);
  // With BG: U_c^2 = 1.1221 g BG (m' = 0.018296), and at U* the a1 coefficient vanishes.
  const auto t = manta::test::suboff();
  const double BG = t.mass.cg[2] - t.mass.cb[2];
  v = verticalStability(t, t.reference.speed);
  ASSERT_TRUE(v.reversalSpeed);
  EXPECT_TRUE(relNear(*v.reversalSpeed * *v.reversalSpeed, 1.1221 * t.reference.g * BG, 2e-4));
  // The static limit: a1 vanishes at the classical U*.
  ASSERT_TRUE(v.staticCriticalSpeed);
  EXPECT_NEAR(verticalStability(t, *v.staticCriticalSpeed).a1, 0.0, 1e-12);
  EXPECT_GT(verticalStability(t, 0.9 * *v.staticCriticalSpeed).a1, 0.0);
  EXPECT_LT(verticalStability(t, 1.1 * *v.staticCriticalSpeed).a1, 0.0);
  // The verdict's limit is lower: the oscillatory condition a2 a1 > a3 a0 fails first (a complex
  // pair crosses into the right half plane while a1 is still positive), at 1.282 m/s.
  ASSERT_TRUE(v.criticalSpeed);
  EXPECT_LT(*v.criticalSpeed, *v.staticCriticalSpeed);
  EXPECT_NEAR(*v.criticalSpeed, 1.282, 5e-4);
  const auto at = verticalStability(t, *v.criticalSpeed);
  EXPECT_NEAR(at.a2 * at.a1 - at.a3 * at.a0, 0.0, 1e-12 * at.a2 * at.a1);
  EXPECT_GT(at.a1, 0.0);
  EXPECT_TRUE(verticalStability(t, 0.99 * *v.criticalSpeed).stable);
  EXPECT_FALSE(verticalStability(t, 1.01 * *v.criticalSpeed).stable);
  EXPECT_FALSE(v.minimumStableSpeed);
}

// The vertical verdict agrees everywhere with the roots it summarises: swept over speed, the
// Routh–Hurwitz verdict, the cubic's roots and the 6-DoF model's heave–pitch eigenvalues say the
// same (the 6-DoF model couples surge and the horizontal plane in, hence a margin of 2 % around U*).
TEST(Stability, VerticalVerdictAgreesWithTheEigenvaluesAtEverySpeed) {
  const auto s = manta::test::suboff();
  const manta::eom::VehicleModel model(s);
  const double Ustar = *verticalStability(s, s.reference.speed).criticalSpeed;
  int checked = 0;
  for (double U = 0.2; U <= 6.0; U += 0.05) {
    const auto v = verticalStability(s, U);
    bool rootsStable = true;
    for (const auto& r : v.roots) rootsStable = rootsStable && r.real() < 0;
    EXPECT_EQ(v.stable, rootsStable) << "U = " << U;
    EXPECT_EQ(v.stable, U < Ustar) << "U = " << U;
    if (std::abs(U - Ustar) < 0.02 * Ustar) continue;
    const auto lin = linearise(model, U);
    bool eigenStable = true;
    for (std::size_t i = 0; i < lin.eigenvalues.size(); ++i)
      if (lin.verticalShare[i] > 0.5) eigenStable = eigenStable && lin.eigenvalues[i].real() < 0;
    EXPECT_EQ(v.stable, eigenStable) << "U = " << U;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Stability, NpsIsStableInBothPlanes) {
  const auto s = manta::test::nps();
  const auto h = horizontalStability(s);
  EXPECT_TRUE(relNear(h.Gh, 0.808789, 1e-5));  // verification-cases.md §7.2
  EXPECT_TRUE(relNear(h.A, 1.229068e-03, 1e-5));
  EXPECT_TRUE(relNear(h.roots[0].real(), -0.541938, 1e-5));
  EXPECT_TRUE(relNear(verticalStability(s, 1.885).Gv, 1.3366, 1e-4));
  EXPECT_TRUE(h.stable);
}

// Eigenvalues of the full linearised 6-DoF model agree in sign with G: SUBOFF has an
// unstable sway–yaw root (G_h < 0) and, above U*, an unstable heave–pitch pair (G_v < 0);
// NPS AUV II has none.
TEST(Stability, SixDofEigenvaluesAgreeWithTheIndices) {
  const auto s = manta::test::suboff();
  const manta::eom::VehicleModel model(s);
  auto lin = linearise(model, s.reference.speed);
  bool horizontalUnstable = false, verticalUnstable = false;
  for (std::size_t i = 0; i < lin.eigenvalues.size(); ++i) {
    if (lin.eigenvalues[i].real() <= 1e-9) continue;
    horizontalUnstable |= lin.horizontalShare[i] > 0.5;
    verticalUnstable |= lin.verticalShare[i] > 0.5;
  }
  EXPECT_TRUE(horizontalUnstable);
  EXPECT_TRUE(verticalUnstable);
  // The unstable sway–yaw root is close to the 2-DoF root s' = 0.233 (roll couples weakly).
  double best = 1e9;
  for (auto l : lin.eigenvaluesPrime) best = std::min(best, std::abs(l - std::complex<double>(0.233005, 0)));
  EXPECT_LT(best, 0.01);
  // Below U* the vertical plane is stable with BG.
  const auto v = verticalStability(s, s.reference.speed);
  lin = linearise(model, 0.8 * *v.criticalSpeed);
  for (std::size_t i = 0; i < lin.eigenvalues.size(); ++i)
    if (lin.verticalShare[i] > 0.5) {
      EXPECT_LT(lin.eigenvalues[i].real(), 0.0);
    }

  const manta::eom::VehicleModel nps(manta::test::nps());
  for (auto l : linearise(nps, 1.885).eigenvalues) EXPECT_LT(l.real(), 0.0);
}
