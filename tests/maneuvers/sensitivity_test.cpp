// Sensitivities of the maneuvering metrics and stability indices against central differences of
// whole simulations (issue 17: each metric to 1 %, several coefficients, event-time metrics).
#include "manta/maneuvers/sensitivity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "manta/maneuvers/stability.hpp"
#include "test_support.hpp"

using namespace manta;
using namespace manta::maneuvers;

namespace {

coefficients::CoefficientSet perturbed(const coefficients::CoefficientSet& s, const std::string& key, double delta) {
  auto p = s;
  p.set(key, s.get(key) + delta);
  return p;
}

ManeuverOptions tightOptions(double speed, double duration) {
  ManeuverOptions o;
  o.speed = speed;
  o.duration = duration;
  o.approachTime = 5;
  o.integrator.relativeTolerance = 1e-10;
  o.integrator.absoluteTolerance = 1e-11;
  return o;
}

// Central differences of the metrics by re-running the maneuver with c' ± h, h = 1e-3 |c'|.
template <class Run>
void expectMatchesDifferences(const MetricSensitivities& s, const coefficients::CoefficientSet& set, Run run,
                              double tolerance) {
  for (std::size_t j = 0; j < s.coefficients.size(); ++j) {
    const std::string& key = s.coefficients[j];
    const double h = 1e-3 * std::max(std::abs(set.get(key)), 1e-4);
    const MetricSensitivities plus = run(perturbed(set, key, h)), minus = run(perturbed(set, key, -h));
    for (std::size_t i = 0; i < s.metrics.size(); ++i) {
      const int ip = plus.row(s.metrics[i]), im = minus.row(s.metrics[i]);
      ASSERT_GE(ip, 0) << s.metrics[i];
      ASSERT_GE(im, 0) << s.metrics[i];
      const double fd = (plus.value[ip] - minus.value[im]) / (2 * h);
      const double an = s.derivative(Eigen::Index(i), Eigen::Index(j));
      // Relative to the metric's scale per unit relative change of c' (a derivative that is
      // nearly zero is compared against the metric's size, not its own).
      const double scale =
          std::max(std::abs(fd), 1e-3 * std::abs(s.value[Eigen::Index(i)]) / std::max(std::abs(set.get(key)), 1e-4));
      EXPECT_NEAR(an, fd, tolerance * scale) << "d " << s.metrics[i] << " / d " << key;
    }
  }
}

}  // namespace

TEST(Sensitivity, TurningCircleMetricsMatchCentralDifferencesOfWholeRuns) {
  const auto set = test::suboff();
  const eom::VehicleModel model(set);
  const auto o = tightOptions(3.0, 250);
  auto standard = o;  // the sensitivities at the simulator's default tolerances
  standard.integrator = {};
  const double rudder = 20 * M_PI / 180;
  const std::vector<std::string> keys = {"Nr", "Yv", "Ndr", "Nv", "Yrdot"};
  const auto s = turningCircleSensitivities(model, rudder, standard, keys);
  for (const char* name : {"advance", "transfer", "tactical_diameter", "time_to_90", "steady_diameter"})
    ASSERT_GE(s.row(name), 0) << name;
  expectMatchesDifferences(
      s, set,
      [&](const coefficients::CoefficientSet& p) {
        const eom::VehicleModel m(p);
        return turningCircleSensitivities(m, rudder, o, {});
      },
      0.01);
}

// The overshoots and reversal times of a zig-zag: the rudder switches at a heading that each
// coefficient moves, so the sensitivities jump there. The reversal time (execute_2) depends on
// the coefficients only through its event time.
TEST(Sensitivity, ZigzagOvershootsAndReversalTimesMatchCentralDifferences) {
  const auto set = test::suboff();
  const eom::VehicleModel model(set);
  const auto o = tightOptions(3.0, 300);
  auto standard = o;
  standard.integrator = {};
  const double d = 20 * M_PI / 180;
  const std::vector<std::string> keys = {"Nr", "Ndr", "Yv", "Nrdot"};
  const auto s = zigzagSensitivities(model, ZigzagPlane::Horizontal, d, d, 3, standard, keys);
  for (const char* name : {"overshoot_1", "overshoot_2", "execute_2", "overshoot_time_1", "initial_turning_time"})
    ASSERT_GE(s.row(name), 0) << name;
  expectMatchesDifferences(
      s, set,
      [&](const coefficients::CoefficientSet& p) {
        const eom::VehicleModel m(p);
        return zigzagSensitivities(m, ZigzagPlane::Horizontal, d, d, 3, o, {});
      },
      0.01);
}

// The stability indices' derivatives are exact: against central differences to 1e-6.
TEST(Sensitivity, StabilityIndexDerivativesAreExact) {
  auto set = test::suboff();
  const std::vector<std::string> keys = {"Yv", "Yr", "Nv", "Nr", "Zw", "Zq", "Mw", "Mq", "Zwdot", "Mqdot", "Ydr"};
  const double U = 3.0;
  const auto s = stabilitySensitivities(set, U, keys);
  EXPECT_NEAR(s.value[s.row("Gh")], horizontalStability(set).Gh, 1e-14);
  EXPECT_NEAR(s.value[s.row("Gv")], verticalStability(set, U).Gv, 1e-14);
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const double h = 1e-6 * std::abs(set.get(keys[j]));
    const auto p = perturbed(set, keys[j], h), m = perturbed(set, keys[j], -h);
    const double dGh = (horizontalStability(p).Gh - horizontalStability(m).Gh) / (2 * h);
    const double dGv = (verticalStability(p, U).Gv - verticalStability(m, U).Gv) / (2 * h);
    EXPECT_NEAR(s.derivative(s.row("Gh"), Eigen::Index(j)), dGh, 1e-6 * std::max(1.0, std::abs(dGh))) << keys[j];
    EXPECT_NEAR(s.derivative(s.row("Gv"), Eigen::Index(j)), dGv, 1e-6 * std::max(1.0, std::abs(dGv))) << keys[j];
  }
  // The critical speed of a boat with a small BG: through the bound that sets it.
  const int row = s.row("critical_speed");  // SUBOFF's BG keeps it stable below U* = 1.28 m/s
  ASSERT_GE(row, 0);
  {
    for (std::size_t j = 0; j < keys.size(); ++j) {
      const double h = 1e-6 * std::abs(set.get(keys[j]));
      const auto up = verticalStability(perturbed(set, keys[j], h), U).criticalSpeed;
      const auto dn = verticalStability(perturbed(set, keys[j], -h), U).criticalSpeed;
      ASSERT_TRUE(up && dn);
      const double fd = (*up - *dn) / (2 * h);
      EXPECT_NEAR(s.derivative(row, Eigen::Index(j)), fd, 1e-5 * std::max(1.0, std::abs(fd))) << keys[j];
    }
  }
}
