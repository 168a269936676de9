// The C++ side of bench/python_overhead.py: N turning circles of the shipped SUBOFF set (20°,
// 3.3439 m/s, 600 s), each with its metrics as JSON (what manta.turning_circle returns besides
// the numpy time series), timed as one loop.
// usage: manta_turn_loop SET.json N
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "manta/common/units.hpp"
#include "manta/maneuvers/report.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: manta_turn_loop SET.json N\n");
    return 2;
  }
  namespace mv = manta::maneuvers;
  const auto set = manta::coefficients::readCoefficientSet(argv[1]);
  const manta::eom::VehicleModel model(set);
  mv::ManeuverOptions o;
  o.speed = 3.3439;
  const int n = std::atoi(argv[2]);
  double sum = 0;
  std::size_t bytes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    const auto r = mv::turningCircle(model, manta::radians(20), o);
    bytes += mv::turningCircleJson(model, r, o).size();
    sum += *r.metrics.tacticalDiameter;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("C++: %d turning circles in %.3f s (%.3f ms each); mean tactical diameter %.4f m; %zu JSON bytes\n", n, s,
              1e3 * s / n, sum / n, bytes);
  return 0;
}
