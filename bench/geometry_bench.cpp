// Speed of the geometry library (issue: meshing SUBOFF AFF-8 with 10,000 panels takes at
// most 0.1 s). Run: build/bench/manta_geometry_bench
#include <benchmark/benchmark.h>

#include "manta/cfd/captive.hpp"
#include "manta/cfd/mesh.hpp"
#include "manta/cfd/panel_method.hpp"

namespace {

void meshAff8(benchmark::State& state) {
  const manta::cfd::Vehicle v = manta::cfd::suboffPreset("AFF-8");
  const auto options = manta::cfd::MeshOptions::forPanelCount(v, int(state.range(0)));
  std::size_t panels = 0;
  for (auto _ : state) {
    const auto mesh = manta::cfd::buildMesh(v, options);
    panels = mesh.panels.size();
    benchmark::DoNotOptimize(mesh.vertices.data());
  }
  state.counters["panels"] = double(panels);
}

// Panel method on the SUBOFF bare hull: influence matrices + LU (setup), and one onset-flow
// solve with surface velocities (matrix already factorised).
void panelSetup(benchmark::State& state) {
  const manta::cfd::Vehicle v = manta::cfd::suboffPreset("AFF-1");
  const auto mesh = manta::cfd::buildMesh(v, manta::cfd::MeshOptions::forPanelCount(v, int(state.range(0))));
  for (auto _ : state) {
    manta::cfd::PanelSolver solver(mesh);
    benchmark::DoNotOptimize(solver.panelCount());
  }
  state.counters["panels"] = double(mesh.panels.size());
}

void panelSolve(benchmark::State& state) {
  const manta::cfd::Vehicle v = manta::cfd::suboffPreset("AFF-1");
  const manta::cfd::PanelSolver solver(
      manta::cfd::buildMesh(v, manta::cfd::MeshOptions::forPanelCount(v, int(state.range(0)))));
  const Eigen::Vector3d V(-3.0, 0.2, 0.1);
  for (auto _ : state) {
    auto flow = solver.uniformFlow(V);
    benchmark::DoNotOptimize(flow.cp.data());
  }
  state.counters["panels"] = double(solver.panelCount());
}

// The whole seed matrix (54 runs) for SUBOFF AFF-8 through the captive interface, from the
// vehicle to the last row: meshing, one factorisation (linearised deflections), 54 solves.
// Arguments: target panel count, and 1 for wakes along each run's onset flow (0: body axis).
void captiveSeedMatrixAff8(benchmark::State& state) {
  const manta::cfd::Vehicle v = manta::cfd::suboffPreset("AFF-8");
  manta::cfd::PanelCaptiveOptions o;
  o.mesh = manta::cfd::MeshOptions::forPanelCount(v, int(state.range(0)));
  o.wake = state.range(1) ? manta::cfd::WakeModel::OnsetFlow : manta::cfd::WakeModel::BodyAxis;
  const manta::cfd::CaptiveReference ref{998.13, 1.0e-6, 4.261, 2.013};
  const auto matrix = manta::cfd::seedMatrix();
  int panels = 0;
  for (auto _ : state) {
    auto solver = manta::cfd::makePanelCaptiveSolver(v, o, ref);
    for (const auto& c : matrix) panels = solver->run(c).panels;
  }
  state.counters["panels"] = panels;
  state.counters["runs"] = double(matrix.size());
}

// One undeflected AFF-8 solve with loads (the matrix already factorised).
void captiveRunAff8(benchmark::State& state) {
  const manta::cfd::Vehicle v = manta::cfd::suboffPreset("AFF-8");
  manta::cfd::PanelCaptiveOptions o;
  o.mesh = manta::cfd::MeshOptions::forPanelCount(v, int(state.range(0)));
  o.wake = state.range(1) ? manta::cfd::WakeModel::OnsetFlow : manta::cfd::WakeModel::BodyAxis;
  auto solver = manta::cfd::makePanelCaptiveSolver(v, o, {998.13, 1.0e-6, 4.261, 2.013});
  manta::cfd::CaptiveCondition c{manta::cfd::CaptiveTest::Drift, 3.0};
  c.drift = 0.1;
  solver->run(c);  // factorise outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(solver->run(c).loads.data());
}

}  // namespace

BENCHMARK(captiveSeedMatrixAff8)
    ->Args({2000, 0})
    ->Args({4000, 0})
    ->Args({4000, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(captiveRunAff8)->Args({4000, 0})->Args({4000, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(panelSetup)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(panelSolve)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(meshAff8)->Arg(4000)->Arg(10000)->Arg(40000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
