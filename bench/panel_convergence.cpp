// Panel-count convergence of the seed matrix for SUBOFF AFF-8 (issue 4: "results change by
// less than 2 % when the panel count doubles"). Prints, for 1,500 → 3,000 → 6,000 target
// panels, the relative change of each test's principal loads: for the signed tests (drift,
// incidence, rudder, stern planes) the odd part (F(+x) − F(−x))/2 that the coefficient fits
// use, for the arms and the straight tow the loads themselves; and the even part of the drift
// runs' Z (the sail's vertical force), which no fitted coefficient uses.
//
//   build/bench/manta_panel_convergence [body|onset]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "manta/cfd/captive.hpp"
#include "manta/common/units.hpp"

using namespace manta::cfd;

int main(int argc, char** argv) {
  const Vehicle v = suboffPreset("AFF-8");
  const CaptiveReference ref{998.13, 1.0e-6, 4.261, 2.013};
  const bool onset = argc > 1 && std::string(argv[1]) == "onset";
  const auto matrix = seedMatrix();
  std::vector<std::vector<CaptiveRun>> all;
  std::vector<int> panels;
  std::vector<double> seconds;
  for (int n : {1500, 3000, 6000}) {
    const auto t0 = std::chrono::steady_clock::now();
    PanelCaptiveOptions o;
    o.mesh = MeshOptions::forPanelCount(v, n);
    o.wake = onset ? WakeModel::OnsetFlow : WakeModel::BodyAxis;
    auto solver = makePanelCaptiveSolver(v, o, ref);
    std::vector<CaptiveRun> rs;
    for (const auto& c : matrix) rs.push_back(solver->run(c));
    panels.push_back(rs.front().panels);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    all.push_back(std::move(rs));
  }
  std::printf("SUBOFF AFF-8, %s wakes, %d -> %d -> %d panels: value at the finest mesh, change per doubling\n",
              onset ? "onset-flow" : "body-axis", panels[0], panels[1], panels[2]);
  auto angle = [](const CaptiveCondition& c) {
    return c.test == CaptiveTest::Drift         ? c.drift
           : c.test == CaptiveTest::Incidence   ? c.incidence
           : c.test == CaptiveTest::Rudder      ? c.rudder
           : c.test == CaptiveTest::SternPlanes ? c.sternPlanes
                                                : 0.0;
  };
  const std::map<CaptiveTest, std::vector<int>> principal = {
      {CaptiveTest::Drift, {1, 5}},       {CaptiveTest::Incidence, {2, 4}}, {CaptiveTest::Rudder, {1, 5}},
      {CaptiveTest::SternPlanes, {2, 4}}, {CaptiveTest::ArmYaw, {1, 5}},    {CaptiveTest::ArmPitch, {2, 4}},
      {CaptiveTest::Straight, {0}}};
  const char* name[6] = {"X'", "Y'", "Z'", "K'", "M'", "N'"};
  double worst[2] = {0, 0};
  for (std::size_t k = 0; k < matrix.size(); ++k) {
    const auto& c = matrix[k];
    const double x = angle(c);
    const bool isSigned = c.test == CaptiveTest::Drift || c.test == CaptiveTest::Incidence ||
                          c.test == CaptiveTest::Rudder || c.test == CaptiveTest::SternPlanes;
    if (isSigned && x <= 0) continue;
    std::size_t mirror = k;
    if (isSigned)
      for (std::size_t j = 0; j < matrix.size(); ++j)
        if (matrix[j].test == c.test && std::abs(angle(matrix[j]) + x) < 1e-12) mirror = j;
    std::printf("%-12s %6.1f deg  R %4.0f m  U %5.2f m/s |", std::string(toString(c.test)).c_str(),
                x * manta::kDegPerRad, c.armRadius, c.speed);
    for (int i : principal.at(c.test)) {
      double f[3];
      for (int g = 0; g < 3; ++g)
        f[g] = isSigned ? 0.5 * (all[g][k].prime[i] - all[g][mirror].prime[i]) : all[g][k].prime[i];
      const double d1 = (f[1] - f[0]) / std::abs(f[1]), d2 = (f[2] - f[1]) / std::abs(f[2]);
      worst[0] = std::max(worst[0], std::abs(d1));
      worst[1] = std::max(worst[1], std::abs(d2));
      std::printf(" %s %10.6f %+6.2f %% %+6.2f %% |", name[i], f[2], 100 * d1, 100 * d2);
    }
    if (c.test == CaptiveTest::Drift) {
      double f[3];
      for (int g = 0; g < 3; ++g) f[g] = 0.5 * (all[g][k].prime[2] + all[g][mirror].prime[2]);
      std::printf(" Z' even %10.6f %+6.1f %% %+6.1f %%", f[2], 100 * (f[1] - f[0]) / std::abs(f[1]),
                  100 * (f[2] - f[1]) / std::abs(f[2]));
    }
    std::printf("\n");
  }
  // Panel count against time and a few loads (10° drift Y', N'; 10° incidence Z', M'; 10°
  // rudder Y'; yaw arm at R = 10 m N').
  auto find = [&](CaptiveTest test, double x, double R) {
    for (std::size_t k = 0; k < matrix.size(); ++k)
      if (matrix[k].test == test && std::abs(angle(matrix[k]) - x) < 1e-9 && std::abs(matrix[k].armRadius - R) < 1e-9)
        return k;
    return std::size_t(0);
  };
  const double d10 = 10 * manta::kRadPerDeg;
  const std::size_t kd = find(CaptiveTest::Drift, d10, 0), ki = find(CaptiveTest::Incidence, d10, 0),
                    kr = find(CaptiveTest::Rudder, d10, 0), ka = find(CaptiveTest::ArmYaw, 0, 10);
  std::printf("\n panels  matrix [s]   Y'(b=10)   N'(b=10)   Z'(a=10)   M'(a=10)  Y'(dr=10)   N'(R=10)\n");
  for (int g = 0; g < 3; ++g)
    std::printf("%7d %10.2f %10.6f %10.6f %10.6f %10.6f %10.6f %10.6f\n", panels[g], seconds[g], all[g][kd].prime[1],
                all[g][kd].prime[5], all[g][ki].prime[2], all[g][ki].prime[4], all[g][kr].prime[1],
                all[g][ka].prime[5]);
  std::printf("largest change of a principal load: %.2f %% on the first doubling, %.2f %% on the second\n",
              100 * worst[0], 100 * worst[1]);
}
