#include "manta/cfd/viscous.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

using namespace manta::cfd;

// Friction lines against verification-cases.md §4.2.
TEST(Viscous, FrictionLines) {
  EXPECT_DOUBLE_EQ(ittc1957(1e7), 0.003);
  EXPECT_NEAR(ittc1957(1e6), 0.0046875, 1e-9);
  EXPECT_NEAR(ittc1957(1.42478e7), 0.0028237, 1e-7);
  EXPECT_NEAR(schoenherr(1e7), 0.0029343, 1e-7);
  EXPECT_NEAR(schoenherr(1e9), 0.0015309, 1e-7);
  EXPECT_NEAR(schoenherr(1e5), 0.0071794, 1e-7);
  EXPECT_NEAR(hoernerBodyFormFactor(1 / 8.575), 1.0708, 1e-4);
  EXPECT_NEAR(hoernerSectionFormFactor(0.2), 1.496, 1e-12);
}

// SUBOFF AFF-8 resistance against Liu & Huang (1998) Table 14: the correlation (no tuning)
// follows the measured curve; the comparison at each speed is printed and kept within 15 %.
TEST(Viscous, SuboffAff8ResistanceFollowsLiuAndHuang) {
  const Vehicle v = suboffPreset("AFF-8");
  const auto mesh = buildMesh(v, MeshOptions::forPanelCount(v, 4000));
  const double rho = 998.13, nu = 1.0e-6;  // ν assumed (water temperature not reported)
  std::ifstream in(manta::test::sourcePath("data/reference/suboff_resistance_aff8.csv"));
  ASSERT_TRUE(in) << "data/reference/suboff_resistance_aff8.csv";
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> c;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    const double U = std::stod(c[0]), R = std::stod(c[1]);
    const auto r = resistance(v, mesh, U, rho, nu);
    std::printf("U = %.3f m/s: manta %.1f N, Liu & Huang %.1f N (%+.1f %%)\n", U, r.total, R, 100 * (r.total / R - 1));
    EXPECT_TRUE(manta::test::relNear(r.total, R, 0.15));
    ++rows;
  }
  EXPECT_EQ(rows, 6);
}

// Cross-flow strips in pure drift: Y = −½ρ η C_dc v|v| ∫ 2R ds, and the ±v symmetry.
TEST(Viscous, HullCrossFlowInDrift) {
  const auto hull = suboffHull();
  const double rho = 998.13, v = -0.3;
  const auto F = hullCrossFlowLoads(*hull, Eigen::Vector3d(3, v, 0), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d(-2.013, 0, 0), rho, 4000);
  double projected = 0;  // ∫ 2R ds
  for (int i = 0; i < 100000; ++i)
    projected += 2 * hull->radius((i + 0.5) * hull->length() / 100000) * hull->length() / 100000;
  const double Cd = 1.2 * allenPerkinsEta(8.575);
  EXPECT_NEAR(Cd, 1.2 * 0.64575, 1e-12);
  EXPECT_TRUE(manta::test::relNear(F[1], -0.5 * rho * Cd * v * std::abs(v) * projected, 1e-5));
  EXPECT_NEAR(F[0], 0.0, 1e-12);
  EXPECT_NEAR(F[2], 0.0, 1e-12);
  const auto G = hullCrossFlowLoads(*hull, Eigen::Vector3d(3, -v, 0), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d(-2.013, 0, 0), rho, 4000);
  EXPECT_NEAR(G[1], -F[1], 1e-9);
  EXPECT_NEAR(G[5], -F[5], 1e-9);
  // Pure yaw about the origin: the strips ahead and behind push opposite ways, damping r.
  const auto Y = hullCrossFlowLoads(*hull, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, 0, 0.2),
                                    Eigen::Vector3d(-2.013, 0, 0), rho);
  EXPECT_LT(Y[5], 0.0);
}

// Appendage cross-flow: a rectangular fin on a cylindrical mid-body, in pure sway, carries
// the normal drag of its planform, −½ρ C_Dc v|v| S; a fin in the flow's plane carries none;
// a deflected fin at zero drift feels its own turned normal.
TEST(Viscous, AppendageCrossFlowIsThePlanformNormalDrag) {
  Vehicle v;
  v.name = "fin test";
  v.hull = offsetsHull({0, 1, 9, 10}, {0.0, 0.5, 0.5, 0.0});
  Wing fin;
  fin.name = "rudder";
  fin.rootChord = fin.tipChord = 0.4;
  fin.rootRadius = 0;
  fin.span = 1.5;
  fin.rootLeadingEdge = 4.8;
  fin.rollAngle = 0;  // on top: its normal is ±y
  fin.section = sectionFromName("naca0012");
  fin.control = ControlKind::Rudder;
  v.wings = {fin};
  const double rho = 1000, sway = 0.5;
  // Planform outside the hull: 0.4 m chord from the root (r0 = sqrt(0.25 − t²) ≈ 0.5) to r = 1.5.
  double S = 0;
  for (int i = 0; i < 2000; ++i) {
    const double xi = (i + 0.5) / 2000, t = fin.section.halfThickness(xi, 0.4);
    S += 0.4 / 2000 * (1.5 - std::sqrt(0.25 - t * t));
  }
  const auto F =
      appendageCrossFlowLoads(v, Eigen::Vector3d(0, sway, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d(-5, 0, 0), rho);
  EXPECT_TRUE(manta::test::relNear(F[1], -0.5 * rho * kSquarePlateNormalDrag * sway * sway * S, 2e-3)) << F[1];
  EXPECT_NEAR(F[2], 0.0, 1e-9);
  EXPECT_LT(F[3], 0.0);  // the force acts above the axis: K = −z Y < 0 for Y < 0 at z < 0
  const auto G =
      appendageCrossFlowLoads(v, Eigen::Vector3d(3, 0, 0.4), Eigen::Vector3d::Zero(), Eigen::Vector3d(-5, 0, 0), rho);
  EXPECT_NEAR(G.norm(), 0.0, 1e-9);  // heave and surge are in the fin's plane
  v.wings[0].deflection = 0.1;       // trailing edge to port: the flow pushes the fin to starboard
  const auto D =
      appendageCrossFlowLoads(v, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d(-5, 0, 0), rho);
  EXPECT_TRUE(manta::test::relNear(D[1], 0.5 * rho * kSquarePlateNormalDrag * std::pow(3 * std::sin(0.1), 2) * S, 2e-2))
      << D[1];
}
