#include "manta/coefficients/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "manta/common/units.hpp"

using namespace manta::coefficients;

namespace {
// A drift sweep: v' = −sin β for β = −14°…14° every 2° (the seed's matrix).
std::vector<double> driftSweep() {
  std::vector<double> v;
  for (int d = -14; d <= 14; d += 2) v.push_back(-std::sin(d * manta::kRadPerDeg));
  return v;
}
std::vector<double> oddSquare(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) out.push_back(x * std::abs(x));
  return out;
}
}  // namespace

// Noise-free data are recovered exactly, with R² = 1.
TEST(Fit, LinearModelRecoversExactCoefficients) {
  const auto v = driftSweep(), vv = oddSquare(v);
  std::vector<double> y;
  for (std::size_t i = 0; i < v.size(); ++i) y.push_back(-0.0305 * v[i] - 0.081 * vv[i]);
  const auto r = fitLinear({"Yv", "Yv|v|"}, {v, vv}, y);
  EXPECT_NEAR(r["Yv"], -0.0305, 1e-12);
  EXPECT_NEAR(r["Yv|v|"], -0.081, 1e-11);
  EXPECT_NEAR(r.rSquared, 1.0, 1e-12);
  EXPECT_EQ(r.points, 15);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.xMin, -std::sin(14 * manta::kRadPerDeg), 1e-15);
  // Dense QR and sparse normal Cholesky (CHOLMOD) agree.
  FitOptions sparse;
  sparse.linearSolver = FitOptions::LinearSolver::SparseNormalCholesky;
  EXPECT_NEAR(fitLinear({"Yv", "Yv|v|"}, {v, vv}, y, sparse)["Yv"], -0.0305, 1e-10);
}

// With Gaussian noise the estimates fall within their reported 2σ intervals in at least
// 90 % of seeded trials (t with 13 degrees of freedom: 93 % expected), and the errors are
// not overstated either (at most 99 %).
TEST(Fit, StandardErrorsCoverTheTruth) {
  const auto v = driftSweep(), vv = oddSquare(v);
  std::mt19937 rng(20261213);
  std::normal_distribution<double> noise(0.0, 2e-4);
  const int trials = 400;
  int inside[2] = {0, 0};
  for (int t = 0; t < trials; ++t) {
    std::vector<double> y;
    for (std::size_t i = 0; i < v.size(); ++i) y.push_back(-0.0305 * v[i] - 0.081 * vv[i] + noise(rng));
    const auto r = fitLinear({"Yv", "Yv|v|"}, {v, vv}, y);
    inside[0] += std::abs(r["Yv"] + 0.0305) <= 2 * r.errorOf("Yv");
    inside[1] += std::abs(r["Yv|v|"] + 0.081) <= 2 * r.errorOf("Yv|v|");
  }
  for (int k : {0, 1}) {
    EXPECT_GE(inside[k], int(0.90 * trials)) << k;
    EXPECT_LE(inside[k], int(0.99 * trials)) << k;
  }
}

// A robust loss keeps two wild points from dragging the estimate.
TEST(Fit, HuberLossResistsOutliers) {
  const auto v = driftSweep(), vv = oddSquare(v);
  std::vector<double> y;
  for (std::size_t i = 0; i < v.size(); ++i) y.push_back(-0.0305 * v[i] - 0.081 * vv[i]);
  y[3] += 0.004, y[11] -= 0.003;  // a diverged run and a bad reading
  const auto plain = fitLinear({"Yv", "Yv|v|"}, {v, vv}, y);
  FitOptions robust;
  robust.loss = FitOptions::Loss::Huber;
  robust.lossScale = 1e-4;
  const auto huber = fitLinear({"Yv", "Yv|v|"}, {v, vv}, y, robust);
  EXPECT_LT(std::abs(huber["Yv"] + 0.0305), 0.25 * std::abs(plain["Yv"] + 0.0305));
}

// A model that is not linear in its parameter: the sway force of cross-flow strips with an
// unknown drag coefficient, Y(v) = −C_D Σ ½ h_k |v| v Δs_k (h, Δs known), plus a linear term.
TEST(Fit, NonlinearModelThroughAStripIntegral) {
  const auto v = driftSweep();
  const std::vector<double> h = {0.1, 0.3, 0.5, 0.5, 0.4, 0.2}, ds(6, 0.7);
  double strip = 0;
  for (std::size_t k = 0; k < h.size(); ++k) strip += 0.5 * h[k] * ds[k];
  auto model = [&](const double* th, int i) { return th[0] * v[i] - th[1] * strip * v[i] * std::abs(v[i]); };
  std::vector<double> y;
  const double truth[2] = {-0.03, 0.75};
  for (int i = 0; i < int(v.size()); ++i) y.push_back(model(truth, i));
  const auto r = fitModel({"Yv", "C_D"}, model, y, {0.0, 1.0}, {}, v);
  EXPECT_NEAR(r["Yv"], -0.03, 1e-9);
  EXPECT_NEAR(r["C_D"], 0.75, 1e-8);
  EXPECT_NEAR(r.rSquared, 1.0, 1e-10);
  // Exponential saturation, truly nonlinear in b: y = a (1 − exp(−b x)).
  std::vector<double> x, z;
  for (int i = 1; i <= 12; ++i) x.push_back(0.25 * i), z.push_back(2.0 * (1 - std::exp(-1.3 * 0.25 * i)));
  const auto e =
      fitModel({"a", "b"}, [&](const double* th, int i) { return th[0] * (1 - std::exp(-th[1] * x[i])); }, z, {1, 1});
  EXPECT_NEAR(e["a"], 2.0, 1e-7);
  EXPECT_NEAR(e["b"], 1.3, 1e-7);
}

TEST(Fit, BadInputIsRefusedWithAReason) {
  const auto v = driftSweep(), vv = oddSquare(v);
  std::vector<double> y(v.size(), 0.0);
  auto refuses = [](const std::function<void()>& call, const std::string& what) {
    try {
      call();
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refuses([&] { fitLinear({"Yv", "Yv|v|"}, {{0.1, 0.2}, {0.01, 0.04}}, {1, 2}); }, "too few");
  auto bad = y;
  bad[4] = std::nan("");
  refuses([&] { fitLinear({"Yv"}, {v}, bad); }, "not finite");
  refuses([&] { fitLinear({"Yv", "Yv again"}, {v, v}, y); }, "rank-deficient");
  refuses([&] { fitLinear({"Yv"}, {{0.1, 0.2}}, y); }, "values for");
  FitOptions o;
  o.lossScale = -1;
  refuses([&] { fitLinear({"Yv"}, {v}, y, o); }, "lossScale");
}
