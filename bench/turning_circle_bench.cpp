// Speed of the simulator (issue 16: a 600 s SUBOFF turning circle at 20° rudder in at most
// 5 ms of CPU on one core, the NPS AUV II 400 s turn in at most 2 ms). Run: build/bench/manta_bench
#include <benchmark/benchmark.h>

#include <cmath>

#include "manta/common/units.hpp"
#include "manta/maneuvers/maneuvers.hpp"
#include "manta/maneuvers/sensitivity.hpp"
#include "manta/maneuvers/uncertainty.hpp"

namespace {

const manta::coefficients::CoefficientSet& suboff() {
  static const auto s =
      manta::coefficients::readCoefficientSet(std::string(MANTA_SOURCE_DIR) + "/data/vehicles/suboff_roddy1990.json");
  return s;
}

void turningCircle(benchmark::State& state, manta::eom::IntegrationMethod method, double sample) {
  const manta::eom::VehicleModel model(suboff());
  manta::maneuvers::ManeuverOptions o;
  o.speed = 3.3439;
  o.duration = 600;
  o.sampleInterval = sample;
  o.integrator.method = method;
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    auto r = manta::maneuvers::turningCircle(model, 20 * manta::kRadPerDeg, o);
    benchmark::DoNotOptimize(r.metrics.tacticalDiameter);
    steps = r.simulation.stats.steps;
    rhs = r.simulation.stats.rhsEvaluations;
  }
  state.counters["steps"] = double(steps);
  state.counters["rhs_evals"] = double(rhs);
}

// NPS AUV II, 400 s turn at 20° rudder from its design speed (issue 16: at most 2 ms).
void npsTurningCircle(benchmark::State& state) {
  static const auto set =
      manta::coefficients::readCoefficientSet(std::string(MANTA_SOURCE_DIR) + "/data/vehicles/nps_auv2.json");
  const manta::eom::VehicleModel model(set);
  manta::maneuvers::ManeuverOptions o;
  o.speed = 1.885;
  o.duration = 400;
  long steps = 0;
  for (auto _ : state) {
    auto r = manta::maneuvers::turningCircle(model, 20 * manta::kRadPerDeg, o);
    benchmark::DoNotOptimize(r.metrics.tacticalDiameter);
    steps = r.simulation.stats.steps;
  }
  state.counters["steps"] = double(steps);
}

void rightHandSide(benchmark::State& state) {
  const manta::eom::VehicleModel model(suboff());
  manta::eom::Workspace ws;
  manta::eom::StateVector x = manta::eom::straightAhead(3.0), xd;
  x[manta::eom::idx::v] = -0.2;
  x[manta::eom::idx::r] = 0.1;
  manta::eom::Commands cmd;
  cmd.commandSpeed = 3.0;
  for (auto _ : state) {
    manta::eom::stateDerivative(model, ws, x.data(), cmd, xd.data());
    benchmark::DoNotOptimize(xd);
  }
}

}  // namespace

// Issue 17: forward sensitivities of the same 600 s turn with respect to 12 coefficients, at most
// 10 times the cost of the turn alone (compare with turningCircle/bdf_sample_0_5s).
void turningCircleSensitivities(benchmark::State& state) {
  const manta::eom::VehicleModel model(suboff());
  manta::maneuvers::ManeuverOptions o;
  o.speed = 3.3439;
  o.duration = 600;
  const std::vector<std::string> keys = {"Yv",    "Yr",    "Nv", "Nr", "Ydr", "Ndr",
                                         "Yvdot", "Nrdot", "Zw", "Mw", "Zq",  "Mq"};
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    manta::maneuvers::TurningCircleResult r;
    auto s = manta::maneuvers::turningCircleSensitivities(model, 20 * manta::kRadPerDeg, o, keys, &r);
    benchmark::DoNotOptimize(s.derivative.data());
    steps = r.simulation.stats.steps;
    rhs = r.simulation.stats.rhsEvaluations;
  }
  state.counters["steps"] = double(steps);
  state.counters["rhs_evals"] = double(rhs);
}
BENCHMARK(turningCircleSensitivities)->Unit(benchmark::kMillisecond);

// Issue 17: a 1,000-sample Monte Carlo of the 600 s 20° turning circle (and the stability
// indices) on all cores, at most 15 s wall; the coefficients spread by 5 %.
void monteCarloTurningCircle(benchmark::State& state) {
  namespace co = manta::coefficients;
  co::DistributionOptions d;
  d.spreads = {co::CoefficientSpread::parse("*=5%", "spread")};
  const auto dist = co::coefficientDistribution(suboff(), d);
  manta::maneuvers::UncertaintyOptions o;
  o.samples = 1000;
  o.zigzag = state.range(0) != 0;
  o.maneuver.speed = 3.3439;
  o.maneuver.duration = 600;
  double wall = 0;
  for (auto _ : state) {
    const auto r = manta::maneuvers::propagateUncertainty(suboff(), dist, o);
    benchmark::DoNotOptimize(r.statistics.data());
    wall = r.run.wallTime;
    state.counters["threads"] = r.run.threads;
    state.counters["failed"] = double(r.run.failures.size());
  }
  state.counters["mc_wall_s"] = wall;
}
BENCHMARK(monteCarloTurningCircle)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

BENCHMARK_CAPTURE(turningCircle, bdf_sample_0_5s, manta::eom::IntegrationMethod::BDF, 0.5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(turningCircle, bdf_sample_5s, manta::eom::IntegrationMethod::BDF, 5.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(turningCircle, adams_sample_0_5s, manta::eom::IntegrationMethod::Adams, 0.5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(npsTurningCircle)->Unit(benchmark::kMillisecond);
BENCHMARK(rightHandSide);
BENCHMARK_MAIN();
