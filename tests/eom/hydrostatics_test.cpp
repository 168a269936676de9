#include <gtest/gtest.h>

#include <cmath>

#include "manta/common/units.hpp"
#include "manta/eom/simulator.hpp"
#include "test_support.hpp"

using namespace manta::eom;

namespace {
// Period of theta(t) from its upward zero crossings (linear interpolation of samples).
double period(const SimulationResult& r) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const double a = r.samples[i - 1].x[idx::theta], b = r.samples[i].x[idx::theta];
    if (a < 0 && b >= 0)
      crossings.push_back(r.samples[i - 1].t + (r.samples[i].t - r.samples[i - 1].t) * (-a) / (b - a));
  }
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}
}  // namespace

// Only hydrostatics: a pitch disturbance oscillates about the CG at ω² = W·BG / I_yy,G
// (the couple of W and B is the only load). The origin is deliberately away from G so the
// general-origin rigid body is exercised.
TEST(Hydrostatics, PitchOscillatesAtTheAnalyticFrequency) {
  const double BG = 0.05;
  const std::array<double, 3> rG{0.4, 0.0, 0.1}, rB{0.4, 0.0, 0.1 - BG};
  auto s = manta::test::bareRigidBody(rG, rB);
  s.mass.inertia.Ixy = s.mass.inertia.Iyz = 0;  // y a principal axis through G (y_G = 0)
  const VehicleModel model(s);
  const double m = s.mass.mass, W = s.mass.weight;
  const double IyyG = s.mass.inertia.Iyy - m * (rG[0] * rG[0] + rG[2] * rG[2]);  // 9 kg m^2 by construction
  ASSERT_NEAR(IyyG, 9.0, 1e-12);
  const double omega = std::sqrt(W * BG / IyyG);
  StateVector x0 = StateVector::Zero();
  x0[idx::theta] = 0.5 * manta::kRadPerDeg;  // small amplitude: the sin θ nonlinearity shifts ω by θ²/16 ~ 1e-6
  manta::test::IdleController idle;
  IntegratorOptions opt;
  opt.relativeTolerance = 1e-10;
  opt.absoluteTolerance = 1e-12;
  const double T = 2 * M_PI / omega;
  const auto res = simulate(model, idle, x0, 0, 20 * T, T / 200, opt);
  ASSERT_TRUE(res.status.ok());
  EXPECT_TRUE(manta::test::relNear(period(res), T, 1e-4));
  // Hydrostatics of spec §2.3: the restoring moment at the initial tilt.
  Workspace ws;
  Commands cmd;
  externalForces(model, ws, x0.data(), cmd);
  EXPECT_NEAR(ws.forces.hydrostatic[4], -W * BG * std::sin(x0[idx::theta]), 1e-12);
}

TEST(Hydrostatics, SpecSignsForHeavyBodyAndOffsets) {
  // W > B: Z_hs = (W - B) cos θ cos φ pushes down (+z); X_hs = -(W - B) sin θ.
  const Eigen::Vector3d rG(0.1, 0.02, 0.05), rB(0, 0, 0);
  const Vector6 f = hydrostaticForces(1100, 1000, rG, rB, 0.1, 0.2);
  EXPECT_NEAR(f[0], -100 * std::sin(0.2), 1e-12);
  EXPECT_NEAR(f[2], 100 * std::cos(0.2) * std::cos(0.1), 1e-12);
  EXPECT_NEAR(f[3], 0.02 * 1100 * std::cos(0.2) * std::cos(0.1) - 0.05 * 1100 * std::cos(0.2) * std::sin(0.1), 1e-12);
  EXPECT_NEAR(f[4], -0.1 * 1100 * std::cos(0.2) * std::cos(0.1) - 0.05 * 1100 * std::sin(0.2), 1e-12);
  EXPECT_NEAR(f[5], 0.1 * 1100 * std::cos(0.2) * std::sin(0.1) + 0.02 * 1100 * std::sin(0.2), 1e-12);
}
