// Speed of one design evaluation (issue 19): a new geometry of SUBOFF AFF-8 (stern fins' span and chord
// changed) through the whole embedded pipeline — mesh, influence matrix and factorisation, the captive
// runs, fits, set, stability and the 20° turn — at manta design's default 4000 panels. Every iteration
// takes a geometry never computed before (a fresh database), so nothing is served from a cache.
// Target: at most 10 s on 2 cores.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "manta/pipeline/design.hpp"

namespace {
namespace fs = std::filesystem;

void BM_DesignEvaluationNewGeometry(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / ("manta_design_bench_" + std::to_string(::getpid()));
  manta::pipeline::DesignOptions o;
  o.vehicleFile = fs::path(MANTA_SOURCE_DIR) / "data/geometry/suboff_aff8.toml";
  o.spec = manta::pipeline::readDesignSpec(fs::path(MANTA_SOURCE_DIR) / "data/designs/suboff_aff8_stern_fins.toml");
  o.plots = false;
  int k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    o.outDir = dir;
    const double scale = 0.9 + 0.001 * (k++);
    state.ResumeTiming();
    const auto e = manta::pipeline::evaluateDesign(o, {scale, 1.1});
    benchmark::DoNotOptimize(e.objective);
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_DesignEvaluationNewGeometry)->Unit(benchmark::kSecond)->Iterations(3);
}  // namespace

BENCHMARK_MAIN();
