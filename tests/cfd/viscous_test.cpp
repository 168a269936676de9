#include "manta/cfd/viscous.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <sstream>

#include "manta/common/units.hpp"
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
  // Hoerner (1965) ch. 8 eq. 12: ΔD/(q t²) = 0.75 t/c − 0.0003/(t/c)²; 0.1425 at t/c = 0.2, and 0
  // below the root of the bracket, (0.0004)^(1/3) = 0.0737.
  EXPECT_NEAR(hoernerJunctionDragArea(0.2, 0.05), 0.1425 * 0.05 * 0.05, 1e-15);
  EXPECT_NEAR(hoernerJunctionDragArea(0.1, 0.01), (0.075 - 0.03) * 1e-4, 1e-15);
  EXPECT_EQ(hoernerJunctionDragArea(0.07, 0.01), 0.0);
  EXPECT_THROW(hoernerJunctionDragArea(0.0, 0.01), std::invalid_argument);
}

// The junctions the resistance counts: every appendage's root on the hull and a strut's tip on
// the ring wing, each with Hoerner's drag of the section there, and none with the switch off.
TEST(Viscous, JunctionDragOfEachRootAndOfTheStrutsOnTheRing) {
  const Vehicle v = suboffPreset("Roddy-1");
  const auto mesh = buildMesh(v, MeshOptions::forPanelCount(v, 2000));
  const double U = 3.0, rho = 998.13, nu = 1.0e-6, q = 0.5 * rho * U * U;
  const auto with = resistance(v, mesh, U, rho, nu), without = resistance(v, mesh, U, rho, nu, {.junctionDrag = false});
  std::map<std::string, double> junctions;
  for (const auto& p : with.parts)
    if (p.wettedArea == 0) junctions[p.name] = p.drag;
  ASSERT_EQ(junctions.size(), 5u + 8u);  // sail + 4 fins at their roots; 4 struts at both ends
  for (const auto& p : without.parts) EXPECT_GT(p.wettedArea, 0) << p.name;
  for (const char* ring : {"ring_wing_1 root", "ring_wing_1 tip"}) EXPECT_EQ(junctions.count(ring), 0u);
  // The upper rudder's root: the chord where its mid-chord point meets the hull, 20 % thick.
  const Wing& rudder = v.wings[1];
  ASSERT_EQ(rudder.name, "upper_rudder");
  const double c = rudder.chordAt(exposedRootRadius(rudder, *v.hull));
  EXPECT_NEAR(c, 0.2153, 5e-4);  // Groves' c(y) at the hull
  EXPECT_NEAR(junctions.at("upper_rudder root"), q * 0.1425 * std::pow(0.2 * c, 2), 1e-9);
  // A strut (NACA 0012, chord 0.25 ft) carries the same drag at both ends.
  EXPECT_NEAR(junctions.at("strut_1 tip"), q * hoernerJunctionDragArea(0.12, 0.12 * 0.25 * 0.3048), 1e-9);
  EXPECT_NEAR(junctions.at("strut_1 root"), junctions.at("strut_1 tip"), 1e-12);
  double sum = 0;
  for (const auto& [name, d] : junctions) sum += d;
  EXPECT_NEAR(with.total - without.total, sum, 1e-9);
}

// SUBOFF AFF-8 resistance against Liu & Huang (1998) Table 14: the correlation (no tuning)
// with the appendages' junction drag follows the measured curve within 5 % at each speed (printed);
// without the junctions it is 4–11 % low.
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
    EXPECT_TRUE(manta::test::relNear(r.total, R, 0.05));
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

// Munk's factor k2 − k1 against Lamb's table (Hydrodynamics, 6th ed., §373: k1, k2 of prolate
// spheroids at a/b = 4, 6, 10: 0.082/0.860, 0.045/0.918, 0.021/0.960).
TEST(Viscous, MunkFactorFollowsLambsTable) {
  EXPECT_NEAR(munkFactor(4), 0.860 - 0.082, 2e-3);
  EXPECT_NEAR(munkFactor(6), 0.918 - 0.045, 2e-3);
  EXPECT_NEAR(munkFactor(10), 0.960 - 0.021, 2e-3);
  EXPECT_THROW(munkFactor(1), std::invalid_argument);
}

// Hopkins' separation station: on a prolate spheroid dS/dξ = −2πb²(ξ − a)/a² is steepest at the
// tail, ξ1 = L, so ξ0 = (0.378 + 0.527) L; on SUBOFF it lies on the afterbody, aft of the
// parallel middle body (which ends 3.0734 m aft of the nose; Groves et al. 1989).
TEST(Viscous, HopkinsSeparationStation) {
  const auto spheroid = spheroidHull(4.0, 0.5);
  EXPECT_NEAR(steepestAreaDecreaseStation(*spheroid) / 4.0, 1.0, 1e-3);
  EXPECT_NEAR(hopkinsSeparationStation(*spheroid) / 4.0, 0.905, 1e-3);
  const auto suboff = suboffHull();
  const double x0 = hopkinsSeparationStation(*suboff), x1 = steepestAreaDecreaseStation(*suboff);
  std::printf("SUBOFF: steepest area decrease at %.4f m, Hopkins x0 = %.4f m (%.4f L)\n", x1, x0,
              x0 / suboff->length());
  EXPECT_GT(x1, 3.0734);
  EXPECT_NEAR(x0, (0.378 + 0.527 * x1 / suboff->length()) * suboff->length(), 1e-12);
  EXPECT_GT(x0, 3.0734);
}

// The viscous hull lift in drift is the removed afterbody slender-body force: its side force is
// −(k2 − k1) ρ u cos(α/2) S(ξ0) v for a closed tail (the DATCOM body lift slope), and its yaw
// moment the integral of the removed distribution, evaluated here independently with the
// spheroid's analytic dS/dξ.
TEST(Viscous, HullViscousLiftIsTheRemovedAfterbodyForce) {
  const double L = 4.0, D = 0.5, a = L / 2, b = D / 2, rho = 1000, u = 3, v = -0.2;
  const auto hull = spheroidHull(L, D);
  const double x0 = hopkinsSeparationStation(*hull), k = munkFactor(L / D);
  const Eigen::Vector3d origin(-1.7, 0, 0);
  const auto F = hullViscousLiftLoads(*hull, x0, Eigen::Vector3d(u, v, 0), Eigen::Vector3d::Zero(), origin, rho);
  const double S0 = M_PI * std::pow(hull->radius(x0), 2), cosHalf = std::cos(0.5 * std::atan2(std::abs(v), u));
  EXPECT_TRUE(manta::test::relNear(F[1], -k * rho * u * cosHalf * S0 * v, 1e-9));
  EXPECT_NEAR(F[0], 0, 1e-12);
  EXPECT_NEAR(F[2], 0, 1e-12);
  // N = ∫ (x − x_o) dY, dY = +k ρ u cos(α/2) v dS/dξ dξ aft of ξ0, x = −ξ (Simpson, 2000 intervals).
  double N = 0;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double xi = x0 + (L - x0) * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double dSdxi = -2 * M_PI * b * b * (xi - a) / (a * a);
    N += w * (-xi - origin.x()) * k * rho * u * cosHalf * v * dSdxi;
  }
  N *= (L - x0) / n / 3;
  EXPECT_TRUE(manta::test::relNear(F[5], N, 2e-4)) << F[5] << " " << N;
  // It acts aft of the origin against the cross-flow: Y′v < 0 and a moment that opposes Munk's.
  EXPECT_LT(F[1] / v, 0.0);
  EXPECT_GT(F[5] / v, 0.0);
  // Rotation: V_c(ξ) = (x − x_o) r, so Y = −(k2 − k1) ρ u S(ξ0) (x(ξ0) − x_o) r: Y′r > 0.
  const double r = 0.05;
  const auto R = hullViscousLiftLoads(*hull, x0, Eigen::Vector3d(u, 0, 0), Eigen::Vector3d(0, 0, r), origin, rho);
  const double vc0 = (-x0 - origin.x()) * r;
  const double cosR = std::cos(0.5 * std::atan2(std::abs(vc0), u));  // varies along ξ: checked loosely
  EXPECT_TRUE(manta::test::relNear(R[1], -k * rho * u * S0 * vc0 * cosR, 2e-3)) << R[1];
  EXPECT_GT(R[1] / r, 0.0);
  EXPECT_LT(R[5] / r, 0.0);  // yaw damping
}

// Boundary-layer thickness: on a long cylinder it is the flat plate's, δ = 0.37 s Re_s^(−1/5)
// (Schlichting, Boundary-Layer Theory, eq. 21.8; within 4 %: the local c_f used, 0.0592 Re^(−1/5),
// integrates to 0.381); it grows faster than that on a tail cone; the 1/7-power profile.
TEST(Viscous, HullBoundaryLayer) {
  const auto cylinder = offsetsHull({0, 0.05, 0.1, 20, 20.05, 20.1}, {0, 1.8, 2, 2, 1.8, 0});  // δ ≪ r0
  const double U = 3, nu = 1e-6, s = 10;
  const double d = hullBoundaryLayerThickness(*cylinder, s, U, nu);
  EXPECT_TRUE(manta::test::relNear(d, 0.37 * s * std::pow(U * s / nu, -0.2), 0.04)) << d;
  const auto suboff = suboffHull();
  const double mid = hullBoundaryLayerThickness(*suboff, 3.0, 3, nu),
               tail = hullBoundaryLayerThickness(*suboff, 4.1, 3, nu);
  std::printf("SUBOFF at 3 m/s: delta = %.4f m at 3.0 m, %.4f m at 4.1 m\n", mid, tail);
  EXPECT_GT(tail, 1.5 * mid * std::pow(4.1 / 3.0, 0.8));
  EXPECT_DOUBLE_EQ(boundaryLayerDynamicPressureRatio(0.2, 0.1), 1.0);
  EXPECT_NEAR(boundaryLayerDynamicPressureRatio(0.05, 0.1), std::pow(0.5, 2.0 / 7.0), 1e-15);
  EXPECT_DOUBLE_EQ(boundaryLayerDynamicPressureRatio(0.0, 0.1), 0.0);
}

// Pitts, Nielsen & Kaattari's (1957) slender-body upwash factor: 1 for a vanishing body, 2 for a
// vanishing fin, and the values of their chart in between (K_W(B) ≈ 1.16, 1.35, 1.45, 1.77 at
// a/s = 0.2, 0.4, 0.5, 0.8, read to ±0.02).
TEST(Viscous, BodyUpwashFactorOfPittsNielsenKaattari) {
  EXPECT_NEAR(bodyUpwashFactor(0), 1.0, 1e-15);
  EXPECT_NEAR(bodyUpwashFactor(1e-6), 1.0, 1e-5);
  EXPECT_NEAR(bodyUpwashFactor(0.999), 2.0, 2e-3);
  EXPECT_NEAR(bodyUpwashFactor(0.2), 1.16, 0.02);
  EXPECT_NEAR(bodyUpwashFactor(0.4), 1.35, 0.02);
  EXPECT_NEAR(bodyUpwashFactor(0.5), 1.45, 0.02);
  EXPECT_NEAR(bodyUpwashFactor(0.8), 1.77, 0.02);
  for (double t = 0.05; t < 0.99; t += 0.05) EXPECT_GT(bodyUpwashFactor(t + 0.01), bodyUpwashFactor(t));
  EXPECT_THROW(bodyUpwashFactor(1.0), std::invalid_argument);
}

// The viscous lift-slope model: the Joukowski section slope, the Polhamus (DATCOM 4.1.3.2-a)
// wing slope in its limits and equal to Helmbold's for a thin unswept section, and the factor
// of a SUBOFF stern fin against the formulas evaluated by hand from its dimensions.
TEST(Viscous, ViscousCirculationFactor) {
  EXPECT_NEAR(potentialSectionLiftSlope(0.0), 2 * M_PI, 1e-14);
  EXPECT_NEAR(potentialSectionLiftSlope(0.12), 2 * M_PI * (1 + 0.12 * 0.769800), 1e-5);
  EXPECT_NEAR(kViscousSectionLiftSlope, 1.8 * M_PI, 1e-14);  // Whicker & Fehlner's 1.8π
  for (double A : {0.5, 1.0, 4.0})
    EXPECT_NEAR(wingLiftSlope(A, 0.0, 2 * M_PI), 2 * M_PI * A / (2 + std::sqrt(A * A + 4)), 1e-14);
  EXPECT_TRUE(manta::test::relNear(wingLiftSlope(1e-4, 0.3, 5.0), M_PI * 1e-4 / 2, 1e-6));  // slender wing
  EXPECT_TRUE(manta::test::relNear(wingLiftSlope(1e6, 0.0, 5.0), 5.0, 1e-5));               // section
  EXPECT_NEAR(viscousCirculationFactor(0.2, 1e-4, 0.0), 1.0, 1e-6);
  EXPECT_NEAR(viscousCirculationFactor(0.2, 1e6, 0.0), 0.9 / (1 + 0.2 * 0.769800), 1e-5);
  EXPECT_THROW(wingLiftSlope(0.0, 0.0, 5.0), std::invalid_argument);
  // SUBOFF stern fin (Groves 1989): tip on R = 0.833333 ft, c(r) = 0.88859 − 0.466308 r ft, LE
  // sweep tan⁻¹ 0.466308, TE straight at 13.146284 ft, t/c = 0.20. The exposed root: where the
  // mid-chord point meets the hull (scanned here on a 1e-5 ft grid).
  const Vehicle v = suboffPreset("AFF-3");
  const auto& fin = v.wings.front();
  const double ft = manta::kMetrePerFoot;
  double r0 = 0;
  while (r0 < 0.833333 * ft && r0 < v.hull->radius((13.146284 - 0.5 * (0.88859 - 0.466308 * r0 / ft)) * ft))
    r0 += 1e-5 * ft;
  EXPECT_NEAR(exposedRootRadius(fin, *v.hull), r0, 2e-5 * ft);
  const double b = 0.833333 * ft - r0, c0 = (0.88859 - 0.466308 * r0 / ft) * ft, ct = 0.5 * ft;
  const double A = 2 * b * b / (0.5 * (c0 + ct) * b), tl = 0.466308 - 0.5 * (c0 - ct) / b;
  auto slope = [&](double kappa) {
    return 2 * M_PI * A / (2 + std::sqrt(A * A / (kappa * kappa) * (1 + tl * tl) + 4));
  };
  const double byHand = slope(0.9) / slope(1 + 0.2 * 0.769800);
  std::printf("SUBOFF fin: exposed span %.4f m, A_e %.3f, κ = %.4f (by hand %.4f)\n", b, A,
              viscousCirculationFactor(fin, *v.hull), byHand);
  EXPECT_NEAR(viscousCirculationFactor(fin, *v.hull), byHand, 2e-4);
  EXPECT_GT(byHand, 0.9);
  EXPECT_LT(byHand, 0.97);
}

// The ring wing's lifting line and its viscous circulation factor: π²/(1 + π/(2A)) for a thin
// section at A = D/c, the section's slope for a long ring, 1 for a short one; SUBOFF ring wing 1
// (Groves 1989: LE 13.46990 ft on R 0.43004 ft, TE 14.21661 ft on R 0.35659 ft, t/c 0.10) by hand.
TEST(Viscous, RingWingLiftingLineAndCirculationFactor) {
  for (double A : {0.5, 1.0, 8.0})
    EXPECT_NEAR(ringWingLiftSlope(A, 2 * M_PI), M_PI * M_PI / (1 + M_PI / (2 * A)), 1e-12);
  EXPECT_TRUE(manta::test::relNear(ringWingLiftSlope(1e6, 5.0), 0.5 * M_PI * 5.0, 1e-5));
  EXPECT_THROW(ringWingLiftSlope(0.0, 5.0), std::invalid_argument);
  RingWing r = suboffPreset("AFF-6").rings.front();
  const double ft = manta::kMetrePerFoot, D = (0.43004 + 0.35659) * ft;
  const double c = std::hypot(14.21661 - 13.46990, 0.43004 - 0.35659) * ft, A = D / c;
  auto slope = [&](double a0) { return 0.5 * M_PI * a0 / (1 + a0 / (4 * A)); };
  const double byHand = slope(1.8 * M_PI) / slope(2 * M_PI * (1 + 0.1 * 0.769800));
  std::printf("SUBOFF ring wing 1: A = %.3f, kappa = %.4f (by hand %.4f)\n", A, viscousCirculationFactor(r), byHand);
  EXPECT_NEAR(viscousCirculationFactor(r), byHand, 1e-7);  // 4/(3√3) to six figures by hand
  EXPECT_GT(byHand, 0.9);
  EXPECT_LT(byHand, 0.96);
  r.leadingEdgeRadius = r.trailingEdgeRadius = 1e-5 * c;  // a very short ring: section-independent
  EXPECT_NEAR(viscousCirculationFactor(r), 1.0, 1e-4);
}

// The afterbody's Föppl pair: on Föppl's curve r² − a² = 2 r l with Γ = 4π V l (1 − a⁴/r⁴) (Milne-Thomson
// §13.51), standing (the stream, the body's doublet and the rest of the vortex system leave the vortex at
// rest: the self-induced field cancels in the mean over four points round it), its impulse the cross
// force Hopkins' model keeps, (k2 − k1) π ρ a² V per unit length, and opposing the cross-flow between
// the vortices.
TEST(Viscous, FoepplPairStandsAndCarriesTheHopkinsImpulse) {
  for (double k : {0.5, 0.96}) {
    const auto p = foepplVortexPair(k);
    const double r = std::hypot(p.downstream, p.lateral);
    EXPECT_NEAR(r * r - 1, 2 * r * p.lateral, 1e-12);
    EXPECT_NEAR(p.circulation, -4 * M_PI * p.lateral * (1 - std::pow(r, -4)), 1e-12);
    EXPECT_NEAR(-2 * p.circulation * p.lateral * (1 - 1 / (r * r)), k * M_PI, 1e-9);
    const std::complex<double> z0(p.downstream, p.lateral);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    const double eps = 1e-4;
    for (std::complex<double> d : {std::complex<double>(eps, 0), {-eps, 0}, {0, eps}, {0, -eps}}) {
      const auto z = z0 + d;
      const auto stream = 1.0 - 1.0 / (z * z);  // u − i v of the cross-flow past the unit circle
      mean +=
          0.25 * (vortexPairVelocity(p, 1, 1, {z.real(), z.imag()}) + Eigen::Vector2d(stream.real(), -stream.imag()));
    }
    EXPECT_LT(mean.norm(), 1e-6) << "k = " << k;
    EXPECT_LT(vortexPairVelocity(p, 1, 1, {p.downstream, 0}).x(), -0.5);
  }
  // SUBOFF's k2 − k1: the pair stands 1.52 radii behind the axis, 0.48 radii to each side.
  const auto s = foepplVortexPair(munkFactor(8.575));
  EXPECT_NEAR(s.downstream, 1.52, 0.01);
  EXPECT_NEAR(s.lateral, 0.48, 0.01);
  EXPECT_THROW(foepplVortexPair(0.0), std::invalid_argument);
}
