#include <gtest/gtest.h>

#include <cmath>

#include "manta/coefficients/conversions.hpp"
#include "manta/eom/simulator.hpp"
#include "test_support.hpp"

using namespace manta::eom;
namespace co = manta::coefficients;

TEST(VehicleModel, EachTermContributesItsPrimeGroup) {
  auto s = manta::test::bareRigidBody({0, 0, 0}, {0, 0, 0});
  s.set("Nr", -0.004);
  s.set("Yv|v|", -0.03);
  s.set("Ydr", 0.006);
  const VehicleModel model(s);
  StateVector x = straightAhead(2.0);
  x[idx::v] = -0.3;
  x[idx::r] = 0.1;
  x[idx::dr] = 0.2;
  Workspace ws;
  Commands cmd;
  cmd.commandSpeed = 2.0;
  externalForces(model, ws, x.data(), cmd);
  const double q = 0.5 * s.reference.rho, L = s.reference.length;
  EXPECT_NEAR(ws.forces.hydrodynamic[5], q * std::pow(L, 4) * -0.004 * 2.0 * 0.1, 1e-12);
  EXPECT_NEAR(ws.forces.hydrodynamic[1], q * L * L * (-0.03 * -0.3 * 0.3 + 0.006 * 4.0 * 0.2), 1e-12);
}

TEST(VehicleModel, AddedMassEntersTheMassMatrix) {
  const auto s = manta::test::suboff();
  const VehicleModel model(s);
  const double q = 0.5 * s.reference.rho, L = s.reference.length;
  EXPECT_NEAR(model.addedMassMatrix()(1, 1), -q * std::pow(L, 3) * s.get("Yvdot"), 1e-9);
  EXPECT_NEAR(model.addedMassMatrix()(5, 1), -q * std::pow(L, 4) * s.get("Nvdot"), 1e-9);
  EXPECT_NEAR(model.addedMassMatrix()(4, 4), -q * std::pow(L, 5) * s.get("Mqdot"), 1e-9);
  EXPECT_NEAR(model.massMatrix()(0, 0), s.mass.mass - q * std::pow(L, 3) * s.get("Xudot"), 1e-9);
}

TEST(VehicleModel, WrongSignedAddedMassIsRejected) {
  auto s = manta::test::nps();
  s.set("Yvdot", +1.0);  // more negative mass than the body has
  EXPECT_THROW(VehicleModel{s}, manta::InputError);
}

// Strip integrals of spec §2.5 against their closed forms for a constant section
// h = b = 0.53 m over [-L/2, L/2] (NPS AUV II): pure sway Y = -(rho/2) Cdy h L v|v|;
// pure yaw N = -(rho/2) Cdy h r|r| ∫|x|^3 dx = -(rho/2) Cdy h r|r| L^4/32.
TEST(VehicleModel, CrossFlowStripsMatchTheirClosedForms) {
  const auto s = manta::test::nps();
  const VehicleModel model(s);
  const double rho = s.reference.rho, L = s.reference.length, h = 0.53, Cdy = 0.5, Cdz = 0.6;
  Workspace ws;
  Commands cmd;
  StateVector x = StateVector::Zero();
  x[idx::v] = 0.2;
  externalForces(model, ws, x.data(), cmd);
  EXPECT_TRUE(manta::test::relNear(ws.forces.crossFlow[1], -0.5 * rho * Cdy * h * L * 0.04, 1e-12));
  EXPECT_NEAR(ws.forces.crossFlow[5], 0.0, 1e-9);
  x[idx::v] = 0;
  x[idx::r] = 0.1;
  externalForces(model, ws, x.data(), cmd);
  EXPECT_TRUE(manta::test::relNear(ws.forces.crossFlow[5], -0.5 * rho * Cdy * h * 0.01 * std::pow(L, 4) / 32, 2e-3));
  x[idx::r] = 0;
  x[idx::q] = 0.1;  // pitch: damping moment (M < 0 for q > 0), no net heave force
  externalForces(model, ws, x.data(), cmd);
  EXPECT_TRUE(manta::test::relNear(ws.forces.crossFlow[4], -0.5 * rho * Cdz * h * 0.01 * std::pow(L, 4) / 32, 2e-3));
  EXPECT_NEAR(ws.forces.crossFlow[2], 0.0, 1e-9);
  x[idx::q] = 0;
  x[idx::w] = 0.2;  // heave: drag opposes w (the sign MSS had wrong until issue #73)
  externalForces(model, ws, x.data(), cmd);
  EXPECT_LT(ws.forces.crossFlow[2], 0.0);
}

TEST(VehicleModel, PropulsionBalancesResistanceAtTheCommandSpeed) {
  for (const auto& s : {manta::test::suboff(), manta::test::nps()}) {
    const VehicleModel model(s);
    Workspace ws;
    Commands cmd;
    cmd.commandSpeed = 1.7;
    StateVector x = straightAhead(1.7), xd;
    stateDerivative(model, ws, x.data(), cmd, xd.data());
    EXPECT_NEAR(xd[idx::u], 0.0, 1e-12) << s.vehicleName;
    EXPECT_NEAR(propulsionFactor(model, 1.7, 1.7), 0.0, 1e-12);
    EXPECT_NEAR(propulsionFactor(model, 1.7, 0.0), -1.0, 1e-12);  // propeller stopped: eta - 1 = epsilon = -1
  }
}

namespace {
struct Rudder final : Controller {
  double U;
  Commands commands(double t, const double*) const override {
    Commands c;
    c.commandSpeed = U;
    c.rudder = t > 5 ? 0.25 : 0.0;
    c.sternPlanes = t > 5 ? 0.05 : 0.0;
    return c;
  }
};
}  // namespace

// The same vehicle expressed on L_OA about another origin simulates the same motion:
// the trajectory of one physical point (the original origin) agrees.
TEST(VehicleModel, ConvertedSetSimulatesTheSameTrajectory) {
  const auto a = manta::test::suboff();
  const double newOrigin = 2.35;
  const auto b = co::withReferenceLength(co::withOrigin(a, newOrigin), 4.356, "L_OA");
  const VehicleModel ma(a), mb(b);
  Rudder ctl;
  ctl.U = a.reference.speed;
  IntegratorOptions opt;
  opt.relativeTolerance = 1e-10;
  opt.absoluteTolerance = 1e-11;
  const auto ra = simulate(ma, ctl, straightAhead(ctl.U), 0, 120, 1.0, opt);
  const Eigen::Vector3d offset(newOrigin - a.reference.originAftOfNose, 0, 0);  // old origin in b's body axes
  StateVector xb0 = straightAhead(ctl.U);
  xb0[idx::x0] = -offset.x();  // both runs start with the old origin at the earth origin
  const auto rb = simulate(mb, ctl, xb0, 0, 120, 1.0, opt);
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  double maxErr = 0, travel = 0;
  for (std::size_t i = 0; i < ra.samples.size(); ++i) {
    const auto& xa = ra.samples[i].x;
    const auto& xb = rb.samples[i].x;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(xb[idx::psi], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(xb[idx::theta], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(xb[idx::phi], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d pb = Eigen::Vector3d(xb[idx::x0], xb[idx::y0], xb[idx::z0]) + R * offset;
    const Eigen::Vector3d pa(xa[idx::x0], xa[idx::y0], xa[idx::z0]);
    maxErr = std::max(maxErr, (pa - pb).norm());
    travel = std::max(travel, pa.norm());
    for (int k : {idx::phi, idx::theta, idx::psi, idx::p, idx::q, idx::r}) EXPECT_NEAR(xa[k], xb[k], 1e-6);
  }
  EXPECT_GT(travel, 50.0);
  EXPECT_LT(maxErr, 1e-5 * travel);
}
