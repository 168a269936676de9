// Monte Carlo propagation (issue 17, item 4): exact moments of a linear case within their
// standard errors, reproducibility, the distribution's make-up, and agreement with the
// first-order estimate from the sensitivities for small spreads.
#include "manta/maneuvers/uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

using namespace manta;
using namespace manta::maneuvers;
namespace co = manta::coefficients;

namespace {

co::CoefficientDistribution correlatedDistribution() {
  co::CoefficientDistribution d;
  d.keys = {"Yv", "Nr", "Ndr"};
  d.mean.resize(3);
  d.mean << -0.03, -0.016, -0.0065;
  d.covariance.resize(3, 3);
  d.covariance << 4e-6, -1.5e-6, 0, -1.5e-6, 2.25e-6, 3e-7, 0, 3e-7, 1e-6;
  d.components = {"test", "test", "test"};
  return d;
}

}  // namespace

// A quantity linear in the coefficients, y = a·c + b: its Monte Carlo mean and variance equal
// a·μ + b and aᵀΣa within three of their standard errors.
TEST(MonteCarlo, LinearCaseMatchesAnalyticMomentsWithinStandardErrors) {
  const auto d = correlatedDistribution();
  Eigen::VectorXd a(3);
  a << 100.0, -300.0, 50.0;
  const double b = 7.0;
  const int n = 4000;
  const auto run = monteCarlo(
      d, n, 12345, 2, 1, [&](int, const Eigen::VectorXd& c) { return Eigen::VectorXd::Constant(1, a.dot(c) + b); });
  std::vector<double> y(run.outputs.data(), run.outputs.data() + n);
  const auto s = sampleStatistics("y", "-", a.dot(d.mean) + b, y);
  const double mean = a.dot(d.mean) + b, var = a.dot(d.covariance * a);
  EXPECT_EQ(s.count, n);
  EXPECT_NEAR(s.mean, mean, 3 * s.meanStandardError);
  // Var estimate: standard error σ² √(2/(n−1)) for normal samples.
  EXPECT_NEAR(s.standardDeviation * s.standardDeviation, var, 3 * var * std::sqrt(2.0 / (n - 1)));
  // The draws themselves have the distribution's covariance (correlations included).
  const Eigen::MatrixXd centred = run.inputs.rowwise() - run.inputs.colwise().mean();
  const Eigen::MatrixXd cov = centred.transpose() * centred / double(n - 1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double se =
          std::sqrt((d.covariance(i, i) * d.covariance(j, j) + d.covariance(i, j) * d.covariance(i, j)) / n);
      EXPECT_NEAR(cov(i, j), d.covariance(i, j), 3.5 * se) << i << "," << j;
    }
  // A wrong variance (the spread doubled) would be far outside.
  EXPECT_GT(std::abs(4 * var - s.standardDeviation * s.standardDeviation), 20 * var * std::sqrt(2.0 / (n - 1)));
}

TEST(MonteCarlo, SameSeedSameResultsWhateverTheThreads) {
  const auto d = correlatedDistribution();
  auto f = [](int, const Eigen::VectorXd& c) { return Eigen::VectorXd::Constant(2, c.squaredNorm()); };
  const auto one = monteCarlo(d, 300, 7, 1, 2, f), two = monteCarlo(d, 300, 7, 2, 2, f);
  EXPECT_EQ(one.inputs, two.inputs);
  EXPECT_EQ(one.outputs, two.outputs);
  const auto other = monteCarlo(d, 300, 8, 2, 2, f);
  EXPECT_NE(one.inputs, other.inputs);
  // A sample whose evaluation throws is kept as NaN with its message.
  const auto failing = monteCarlo(d, 10, 7, 2, 1, [](int i, const Eigen::VectorXd& c) {
    if (i == 3) throw std::runtime_error("mass matrix not positive definite");
    return Eigen::VectorXd::Constant(1, c[0]);
  });
  ASSERT_EQ(failing.failures.size(), 1u);
  EXPECT_EQ(failing.failures[0], "sample 3: mass matrix not positive definite");
  EXPECT_TRUE(std::isnan(failing.outputs(3, 0)));
}

// The distribution of a set: the fit's covariance as stored, U_num / 2 independent, the user's
// spreads in quadrature.
TEST(CoefficientDistribution, AddsFitCovarianceDiscretisationAndUserSpread) {
  auto s = test::suboff();
  for (auto& [k, c] : s.coefficients) c.stderr_.reset(), c.uNum.reset(), c.covariance.clear();
  auto& yv = s.coefficients.at("Yv");
  auto& yr = s.coefficients.at("Yr");
  yv.stderr_ = 1e-3, yr.stderr_ = 2e-3;
  yv.covariance = {{"Yv", 1e-6}, {"Yr", -1e-6}};
  yr.covariance = {{"Yr", 4e-6}, {"Yv", -1e-6}};
  s.coefficients.at("Nr").uNum = 4e-4;
  co::DistributionOptions o;
  o.spreads = {co::CoefficientSpread::parse("Nr=10%", "--spread"),
               co::CoefficientSpread::parse("Yv=0.002", "--spread")};
  const auto d = co::coefficientDistribution(s, o);
  ASSERT_EQ(d.keys.size(), 3u);
  const int iv = d.index("Yv"), ir = d.index("Yr"), in = d.index("Nr");
  EXPECT_DOUBLE_EQ(d.covariance(iv, iv), 1e-6 + 4e-6);
  EXPECT_DOUBLE_EQ(d.covariance(iv, ir), -1e-6);
  EXPECT_DOUBLE_EQ(d.covariance(ir, iv), -1e-6);
  const double nr = s.get("Nr");
  EXPECT_NEAR(d.covariance(in, in), 4e-8 + 0.01 * nr * nr, 1e-18);
  EXPECT_DOUBLE_EQ(d.covariance(in, iv), 0.0);
  EXPECT_THROW(co::CoefficientSpread::parse("Nr=ten%", "--spread"), InputError);
  EXPECT_THROW(co::CoefficientSpread::parse("Nrr=1%", "--spread"), InputError);
  o.spreads = {co::CoefficientSpread::parse("Xvv=1%", "--spread")};  // not in the set
  EXPECT_THROW(co::coefficientDistribution(s, o), InputError);
}

// SUBOFF with a 2 % spread on its damping and control derivatives: the Monte Carlo standard
// deviations of the tactical diameter and G_h agree with the first-order estimate (small spread,
// nearly linear), and P(G_h < 0) is 1 for a boat as unstable as Roddy's.
TEST(MonteCarlo, SmallSpreadAgreesWithFirstOrderEstimate) {
  const auto s = test::suboff();
  co::DistributionOptions o;
  for (const char* k : {"Yv", "Yr", "Nv", "Nr", "Ydr", "Ndr"})
    o.spreads.push_back(co::CoefficientSpread::parse(std::string(k) + "=2%", "--spread"));
  const auto d = co::coefficientDistribution(s, o);
  UncertaintyOptions u;
  u.samples = 200;
  u.zigzag = false;
  u.maneuver.speed = 3.0;
  u.maneuver.duration = 300;
  u.tracks = 5;
  const auto r = propagateUncertainty(s, d, u);
  EXPECT_TRUE(r.run.failures.empty());
  for (const char* name : {"tactical_diameter", "Gh"}) {
    const auto it = std::find_if(r.statistics.begin(), r.statistics.end(),
                                 [&](const SampleStatistics& x) { return x.name == name; });
    ASSERT_NE(it, r.statistics.end());
    EXPECT_EQ(it->count, 200) << name;
    EXPECT_NEAR(it->standardDeviation, it->firstOrderSigma,
                4 * it->standardDeviationStandardError + 0.05 * it->firstOrderSigma)
        << name;
    EXPECT_NEAR(it->mean, it->nominal, 4 * it->meanStandardError + 0.02 * it->firstOrderSigma) << name;
  }
  EXPECT_DOUBLE_EQ(r.GhNegative.p, 1.0);
  EXPECT_EQ(r.tracks.size(), 5u);
  ASSERT_FALSE(r.ranking.front().empty());
  // The ranking is ordered and its variance shares add up to one.
  double total = 0;
  for (std::size_t k = 0; k < r.ranking.front().size(); ++k) {
    total += r.ranking.front()[k].varianceShare;
    if (k > 0) {
      EXPECT_GE(r.ranking.front()[k - 1].contribution, r.ranking.front()[k].contribution);
    }
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}
