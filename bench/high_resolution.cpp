// Potential-flow loads of a SUBOFF preset at high panel counts (docs/panel_method.md, "High
// resolution"): the straight tow's X′ (d'Alembert: 0) and the drift and incidence loads at 10°.
//   build/bench/manta_high_resolution AFF-3 8000 12000 16000
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "manta/cfd/captive.hpp"
#include "manta/common/units.hpp"

int main(int argc, char** argv) {
  using namespace manta::cfd;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PRESET PANELS [PANELS ...]\n", argv[0]);
    return 2;
  }
  const CaptiveReference ref{998.13, 1e-6, 4.261, 2.013};
  const Vehicle v = suboffPreset(argv[1]);
  for (int i = 2; i < argc; ++i) {
    PanelCaptiveOptions o;
    o.mesh = MeshOptions::forPanelCount(v, std::atoi(argv[i]));
    o.friction = o.hullCrossFlow = o.appendageCrossFlow = o.hullViscousLift = o.appendageBoundaryLayer =
        o.tailInHullWake = o.viscousSectionLift = o.dAlembert = false;
    const auto t0 = std::chrono::steady_clock::now();
    auto s = makePanelCaptiveSolver(v, o, ref);
    CaptiveCondition tow{CaptiveTest::Straight, 3.0}, drift{CaptiveTest::Drift, 3.0},
        incidence{CaptiveTest::Incidence, 3.0};
    drift.drift = incidence.incidence = 10 * manta::kRadPerDeg;
    const auto a = s->run(tow), b = s->run(drift), c = s->run(incidence);
    std::printf("%s %6d panels (%.0f s): X' %.3e | drift Y' %.6f N' %.6f | incidence Z' %.6f M' %.6f\n", argv[1],
                a.panels, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), a.prime[0],
                b.prime[1], b.prime[5], c.prime[2], c.prime[4]);
    std::fflush(stdout);
  }
}
