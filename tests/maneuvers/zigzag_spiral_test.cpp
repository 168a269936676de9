#include <gtest/gtest.h>

#include <cmath>

#include "manta/common/units.hpp"
#include "manta/maneuvers/maneuvers.hpp"
#include "test_support.hpp"

using namespace manta::maneuvers;

namespace {
ManeuverOptions optionsAt(double U) {
  ManeuverOptions o;
  o.speed = U;
  o.duration = 400;
  return o;
}
}  // namespace

// SUBOFF with Roddy's derivatives is directionally unstable (G_h < 0): the spiral shows a
// hysteresis loop, the two branches turning opposite ways with the rudder amidships.
TEST(Spiral, UnstableSuboffShowsAHysteresisLoop) {
  const manta::eom::VehicleModel model(manta::test::suboff());
  const auto r = spiral(model, 10 * manta::kRadPerDeg, 2 * manta::kRadPerDeg, 60, optionsAt(3.3439));
  ASSERT_TRUE(r.simulation.status.ok());
  EXPECT_TRUE(r.hysteresis);
  EXPECT_GE(r.loopWidth, 2 * manta::kRadPerDeg);
  double down0 = 0, up0 = 0;
  for (const auto& p : r.points)
    if (std::abs(p.rudder) < 1e-12) (p.branch < 0 ? down0 : up0) = p.yawRatePrime;
  EXPECT_LT(down0 * up0, 0.0);
  EXPECT_GT(std::abs(down0), 0.05);  // a real turn, not numerical noise
}

TEST(Spiral, StableNpsHasNoLoop) {
  const manta::eom::VehicleModel model(manta::test::nps());
  const auto r = spiral(model, 10 * manta::kRadPerDeg, 2 * manta::kRadPerDeg, 60, optionsAt(1.885));
  ASSERT_TRUE(r.simulation.status.ok());
  EXPECT_FALSE(r.hysteresis);
  // The steady yaw rate is an odd, single-valued function of the rudder.
  double plus = 0, minus = 0;
  for (const auto& p : r.points) {
    if (std::abs(p.rudder - 10 * manta::kRadPerDeg) < 1e-12) plus = p.yawRatePrime;
    if (std::abs(p.rudder + 10 * manta::kRadPerDeg) < 1e-12) minus = p.yawRatePrime;
  }
  EXPECT_LT(plus, -0.05);  // δr > 0 turns to port
  EXPECT_NEAR(plus, -minus, 0.02 * std::abs(plus));
  for (const auto& p : r.points)
    if (std::abs(p.rudder) < 1e-12) {
      EXPECT_LT(std::abs(p.yawRatePrime), 1e-3);
    }
}

TEST(PullOut, SignsOfStability) {
  const manta::eom::VehicleModel nps(manta::test::nps());
  EXPECT_TRUE(pullOut(nps, 15 * manta::kRadPerDeg, 150, 150, optionsAt(1.885)).metrics.stable);
  const manta::eom::VehicleModel suboff(manta::test::suboff());
  const auto r = pullOut(suboff, 15 * manta::kRadPerDeg, 100, 100, optionsAt(3.3439));
  EXPECT_FALSE(r.metrics.stable);
  EXPECT_LT(r.metrics.residualYawRate[0] * r.metrics.residualYawRate[1], 0.0);  // keeps turning either way
}

TEST(Zigzag, HorizontalTwentyTwenty) {
  const manta::eom::VehicleModel model(manta::test::nps());
  const auto r =
      zigzag(model, ZigzagPlane::Horizontal, 20 * manta::kRadPerDeg, 20 * manta::kRadPerDeg, 4, optionsAt(1.885));
  const auto& m = r.metrics;
  ASSERT_GE(m.executeTimes.size(), 4u);
  ASSERT_GE(m.overshootAngles.size(), 2u);
  EXPECT_DOUBLE_EQ(m.executeTimes[0], 0.0);
  for (std::size_t i = 1; i < m.executeTimes.size(); ++i) EXPECT_GT(m.executeTimes[i], m.executeTimes[i - 1]);
  for (double a : m.overshootAngles) {
    EXPECT_GT(a, 0.0);
    EXPECT_LT(a, 20 * manta::kRadPerDeg);
  }
  ASSERT_TRUE(m.initialTurningTime);
  EXPECT_GT(*m.initialTurningTime, 0);
  // Reversal happens exactly at the switch heading (CVODE root finding).
  for (const auto& e : r.simulation.events)
    if (e.index == 0 || e.index == 1) {
      EXPECT_NEAR(std::abs(e.x[manta::eom::idx::psi]), 20 * manta::kRadPerDeg, 1e-8);
    }
}

TEST(Zigzag, VerticalInPitch) {
  const manta::eom::VehicleModel model(manta::test::nps());
  const auto r =
      zigzag(model, ZigzagPlane::Vertical, 10 * manta::kRadPerDeg, 5 * manta::kRadPerDeg, 4, optionsAt(1.885));
  const auto& m = r.metrics;
  ASSERT_GE(m.overshootAngles.size(), 2u);
  ASSERT_GE(m.depthOvershoots.size(), 1u);
  for (double a : m.overshootAngles) EXPECT_GT(a, 0.0);
}

// Verdicts are judged in the vehicle's own time scale: NPS AUV II (G_h = +0.81) at 0.1 m/s has not
// settled after the default 300 s release or 120 s holds (5.7 and 2.3 L/U), which is said as no
// verdict rather than a false UNSTABLE; with times scaled by L/U it is stable, and Roddy's SUBOFF
// (G_h < 0) stays unstable.
TEST(Verdicts, PullOutAndSpiralJudgeInTheVehiclesTimeScale) {
  using namespace manta::maneuvers;
  const manta::eom::VehicleModel nps(manta::test::nps());
  ManeuverOptions slow;
  slow.speed = 0.1;
  const double rad = manta::kRadPerDeg;
  EXPECT_EQ(pullOut(nps, 20 * rad, 300, 300, slow).metrics.verdict, Verdict::Undetermined);
  const double T = 60 * nps.length() / slow.speed;  // 60 L/U
  const auto settled = pullOut(nps, 20 * rad, T, T, slow);
  EXPECT_EQ(settled.metrics.verdict, Verdict::Stable);
  EXPECT_NEAR(settled.metrics.releaseTimePrime, 60, 1e-9);
  const auto spiralSlow = spiral(nps, 10 * rad, 5 * rad, 120, slow);
  EXPECT_FALSE(spiralSlow.settled);
  EXPECT_EQ(spiralSlow.verdict, Verdict::Undetermined);
  EXPECT_EQ(spiral(nps, 10 * rad, 5 * rad, T, slow).verdict, Verdict::Stable);
  const manta::eom::VehicleModel suboff(manta::test::suboff());
  ManeuverOptions o;
  o.speed = 3.3439;
  EXPECT_EQ(pullOut(suboff, 20 * rad, 300, 300, o).metrics.verdict, Verdict::Unstable);
  EXPECT_EQ(spiral(suboff, 20 * rad, 2 * rad, 120, o).verdict, Verdict::Unstable);
}

// A run past the control envelope is a loss of control, not a maneuver: the shipped SUBOFF set
// rolls over in a 20° turn at 20 m/s; at its test speed it does not.
TEST(Verdicts, CapsizeIsALossOfControl) {
  using namespace manta::maneuvers;
  const manta::eom::VehicleModel suboff(manta::test::suboff());
  ManeuverOptions o;
  o.speed = 20;
  o.duration = 60;
  const auto fast = turningCircle(suboff, 20 * manta::kRadPerDeg, o);
  ASSERT_TRUE(fast.lossOfControl.lost);
  EXPECT_NE(fast.lossOfControl.what.find("heel"), std::string::npos);
  bool beyond = false;
  for (const auto& s : fast.simulation.samples)
    if (s.t <= fast.lossOfControl.time) beyond = std::abs(s.x[manta::eom::idx::phi]) > o.envelope.maxHeel;
  EXPECT_TRUE(beyond);  // the first sample past the bound, not an earlier one
  o.speed = 3.3439;
  o.duration = 600;
  EXPECT_FALSE(turningCircle(suboff, 20 * manta::kRadPerDeg, o).lossOfControl.lost);
}
