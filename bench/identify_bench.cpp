// Identification speed (issue 20): 12 coefficients of NPS AUV II from 600 s of synthetic trials
// sampled at 10 Hz (a 20/20 and a 10/10 zig-zag and a turning circle, 200 s each, navigation-grade
// noise), the start 30 % off. Target: at most 30 s on 2 cores.
#include <benchmark/benchmark.h>

#include <random>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/common/units.hpp"
#include "manta/maneuvers/identification.hpp"
#include "manta/maneuvers/maneuvers.hpp"

using namespace manta;
using namespace manta::maneuvers;

namespace {

struct Setup {
  coefficients::CoefficientSet truth, start;
  std::vector<Trial> trials;
  std::vector<std::string> free = {"Yv", "Yr", "Nv", "Nr", "Ydr", "Ndr", "Kp", "Kv", "Kr", "Yp", "Np", "Yrdot"};
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    s.truth = coefficients::readCoefficientSet(MANTA_SOURCE_DIR "/data/vehicles/nps_auv2.json");
    const eom::VehicleModel model(s.truth);
    ManeuverOptions o;
    o.speed = s.truth.reference.speed;
    o.duration = 198;
    o.approachTime = 2;
    o.sampleInterval = 0.1;
    const double d = kRadPerDeg;
    const std::array<double, kChannelCount> sigma = {0.2,  0.2,  0.05, 0.05 * d, 0.05 * d, 0.1 * d,
                                                     0.01, 0.01, 0.01, 0.05 * d, 0.05 * d, 0.05 * d};
    std::mt19937_64 rng(600);
    const eom::SimulationResult runs[3] = {zigzag(model, ZigzagPlane::Horizontal, 20 * d, 20 * d, 6, o).simulation,
                                           zigzag(model, ZigzagPlane::Horizontal, 10 * d, 10 * d, 6, o).simulation,
                                           turningCircle(model, 20 * d, o).simulation};
    const char* names[3] = {"zigzag_20_20", "zigzag_10_10", "turn_20"};
    for (int k = 0; k < 3; ++k) {
      // The recorded deflections replayed on the true set, then measured with noise.
      const Trial record = trialFromSimulation(runs[k], sigma, nullptr, names[k]);
      TrialControls controls(record);
      const auto sim = eom::simulate(model, controls, runs[k].samples.front().x, record.t);
      s.trials.push_back(trialFromSimulation(sim, sigma, &rng, names[k]));
    }
    s.start = s.truth;
    for (std::size_t j = 0; j < s.free.size(); ++j)
      s.start.set(s.free[j], s.truth.get(s.free[j]) * (j % 2 ? 0.7 : 1.3));
    return s;
  }();
  return s;
}

void BM_Identify12CoefficientsFrom600s(benchmark::State& state) {
  const Setup& s = setup();
  IdentificationOptions o;
  o.free = s.free;
  o.threads = 2;
  o.suggestManeuvers = false;
  for (auto _ : state) {
    const auto r = identify(s.start, s.trials, o);
    state.counters["iterations"] = r.summary.iterations;
    state.counters["segments"] = r.summary.segments;
    state.counters["chi2_dof"] = r.summary.chiSquarePerDof;
    double worst = 0;
    for (const auto& e : r.coefficients)
      worst = std::max(worst, std::abs(e.estimate - s.truth.get(e.key)) / e.standardError);
    state.counters["max_error_in_sigma"] = worst;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Identify12CoefficientsFrom600s)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
