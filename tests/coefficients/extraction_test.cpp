#include "manta/coefficients/extraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <regex>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/common/units.hpp"

using namespace manta::coefficients;
using manta::InputError;

namespace {
const double L = 4.261;

CaptiveRun runOf(const CaptiveCondition& c) {
  CaptiveRun r;
  r.condition = c;
  return r;
}

// A table synthesised from known coefficients in the extraction's model forms.
CaptiveTable synthetic(double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0.0, noise);
  auto odd = [](double x) { return x * std::abs(x); };
  CaptiveTable t;
  t.source = "synthetic";
  for (int d = -14; d <= 14; d += 2) {
    CaptiveRun r = runOf({CaptiveTest::Drift, 3.0, d * manta::kRadPerDeg});
    const double v = -std::sin(r.condition.drift);
    r.prime[1] = -0.0305 * v - 0.084 * odd(v) + e(rng);
    r.prime[5] = -0.0149 * v + 0.0033 * odd(v) + e(rng);
    t.runs.push_back(r);
  }
  for (double R : {10.0, 12.0, 14.0, 16.0}) {
    CaptiveRun r = runOf({CaptiveTest::ArmYaw, 3.0});
    r.condition.armRadius = R;
    const double rr = L / R;
    r.prime[1] = 0.0053 * rr + 0.0006 * rr * rr + e(rng);
    r.prime[5] = -0.0044 * rr - 0.0022 * rr * rr + e(rng);
    t.runs.push_back(r);
  }
  for (int d = -10; d <= 10; d += 5) {
    CaptiveRun r = runOf({CaptiveTest::Rudder, 3.3436});
    r.condition.rudder = d * manta::kRadPerDeg;
    r.prime[1] = 0.0059 * r.condition.rudder + 0.002 * odd(r.condition.rudder) + e(rng);
    r.prime[5] = -0.0022 * r.condition.rudder - 0.0009 * odd(r.condition.rudder) + e(rng);
    r.prime[0] = -0.00130 - 0.0028 * r.condition.rudder * r.condition.rudder + e(rng);
    t.runs.push_back(r);
  }
  // Straight tows at two speeds, X′ falling with the Reynolds number: the rudder's drag is fitted
  // within its sweep (one speed), not against the mean X′uu.
  for (auto [U, X] : {std::pair{3.0, -0.00135}, std::pair{3.3436, -0.00130}}) {
    CaptiveRun r = runOf({CaptiveTest::Straight, U});
    r.prime[0] = X + e(rng);
    t.runs.push_back(r);
  }
  return t;
}

double valueOf(const std::vector<FittedCoefficient>& c, const std::string& name, double* se = nullptr) {
  for (const auto& k : c)
    if (k.name == name) {
      if (se) *se = k.standardError;
      return k.value;
    }
  ADD_FAILURE() << "no " << name;
  return NAN;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string f = testing::TempDir() + "/" + name;
  std::ofstream(f) << text;
  return f;
}
const std::string kHeader =
    "test,speed_m_s,drift_deg,incidence_deg,arm_radius_m,rudder_deg,stern_planes_deg,bow_planes_deg,"
    "X_N,Y_N,Z_N,K_Nm,M_Nm,N_Nm,Xp,Yp,Zp,Kp,Mp,Np,panels,wall_time_s,solver\n";
}  // namespace

// Noise-free forces give back the coefficients they were made from.
TEST(Extraction, RecoversKnownCoefficients) {
  ExtractionOptions o;
  o.length = L;
  const auto c = extractCoefficients(synthetic(0.0, 1), o);
  EXPECT_NEAR(valueOf(c, "Yv"), -0.0305, 1e-12);
  EXPECT_NEAR(valueOf(c, "Yv|v|"), -0.084, 1e-11);
  EXPECT_NEAR(valueOf(c, "Nv"), -0.0149, 1e-12);
  EXPECT_NEAR(valueOf(c, "Yr"), 0.0053, 1e-11);
  EXPECT_NEAR(valueOf(c, "Nr"), -0.0044, 1e-11);
  EXPECT_NEAR(valueOf(c, "Ydr"), 0.0059, 1e-12);
  EXPECT_NEAR(valueOf(c, "Ndr"), -0.0022, 1e-12);
  EXPECT_NEAR(valueOf(c, "Xdrdr"), -0.0028, 1e-12);
  EXPECT_NEAR(valueOf(c, "Xuu"), -0.001325, 1e-12);
}

// With noise, the estimates fall inside their 2σ intervals in at least 90 % of seeded trials
// for the drift sweep (15 points, 13 degrees of freedom: 93 % expected). A four-radius arm
// fit has 2 degrees of freedom, where 2σ covers only 82 % (Student's t): checked against that.
TEST(Extraction, NoisyForcesWithinTwoSigma) {
  ExtractionOptions o;
  o.length = L;
  int drift = 0, arm = 0;
  const int trials = 300;
  for (unsigned seed = 0; seed < trials; ++seed) {
    const auto c = extractCoefficients(synthetic(5e-5, seed), o);
    double se = 0;
    drift += std::abs(valueOf(c, "Yv", &se) + 0.0305) <= 2 * se;
    drift += std::abs(valueOf(c, "Nv", &se) + 0.0149) <= 2 * se;
    arm += std::abs(valueOf(c, "Nr", &se) + 0.0044) <= 2 * se;
  }
  EXPECT_GE(drift, int(0.90 * 2 * trials)) << drift;
  EXPECT_LE(drift, int(0.98 * 2 * trials)) << drift;
  EXPECT_GE(arm, int(0.74 * trials)) << arm;
  EXPECT_LE(arm, int(0.90 * trials)) << arm;
}

TEST(Extraction, ReadsTheCaptiveCsvAndCountsARepeatOnce) {
  const std::string f =
      write("forces.csv", kHeader +
                              "drift,3,2,0,0,0,0,0,0,0,0,0,0,0,-0.001,0.0011,0,0,0,0.0005,100,0.01,panel\n"
                              "straight,3,0,0,0,0,0,0,0,0,0,0,0,0,-0.001,0,0,0,0,0,100,0.01,panel\n"
                              "drift,3,2,0,0,0,0,0,0,0,0,0,0,0,-0.001,0.0011,0,0,0,0.0005,100,0.02,panel\n");
  const auto t = readCaptiveCsv(f);
  ASSERT_EQ(t.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(t.runs[0].prime[1], 0.0011);
  EXPECT_NEAR(t.runs[0].condition.drift, 2 * manta::kRadPerDeg, 1e-15);
}

// Bad tables name the file, the place and the fault.
TEST(Extraction, BadTablesAreRefused) {
  auto refuses = [](const std::string& file, const std::string& pattern) {
    try {
      readCaptiveCsv(file);
      ADD_FAILURE() << file << " accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
    }
  };
  refuses(write("no_np.csv",
                "test,speed_m_s,drift_deg,incidence_deg,arm_radius_m,rudder_deg,stern_planes_deg,"
                "bow_planes_deg,Xp,Yp,Zp,Kp,Mp\ndrift,3,2,0,0,0,0,0,0,0,0,0,0\n"),
          "no_np.csv: Np: column missing");
  refuses(write("nan.csv", kHeader + "drift,3,2,0,0,0,0,0,0,0,0,0,0,0,-0.001,nan,0,0,0,0,1,1,panel\n"),
          "nan.csv: line 2, Yp: is not finite");
  refuses(write("word.csv", kHeader + "drift,3,two,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,1,panel\n"),
          "word.csv: line 2, drift_deg: \"two\" is not a number");
  refuses(write("dup.csv", kHeader + "drift,3,2,0,0,0,0,0,0,0,0,0,0,0,-0.001,0.0011,0,0,0,0.0005,1,1,panel\n" +
                               "drift,3,2,0,0,0,0,0,0,0,0,0,0,0,-0.001,0.0013,0,0,0,0.0005,1,1,panel\n"),
          "dup.csv: line 3: duplicate condition .* different from line 2");
  refuses(write("test.csv", kHeader + "spin,3,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,1,panel\n"),
          "test.csv: line 2, test: unknown test");
  // Too few points for a two-term model.
  CaptiveTable few;
  few.source = "few.csv";
  for (int d : {-2, 2}) {
    CaptiveRun r = runOf({CaptiveTest::Drift, 3.0, d * manta::kRadPerDeg});
    few.runs.push_back(r);
  }
  ExtractionOptions o;
  o.length = L;
  try {
    extractCoefficients(few, o);
    ADD_FAILURE() << "two drift runs accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("few.csv: drift: 2 runs are too few"))) << e.what();
  }
}

// The simulator-ready set: fitted linear terms and panel added masses replace the base's,
// quadratic terms stay with the base's cross-flow strips, fit-only companions are dropped,
// and replaced estimates are no longer listed as estimates.
TEST(Extraction, AssembledSetTakesTheFitsAndKeepsTheRest) {
  const CoefficientSet base =
      readCoefficientSet(std::string(MANTA_SOURCE_DIR) + "/data/vehicles/suboff_roddy1990.json");
  ASSERT_FALSE(base.strips.empty());
  const std::vector<FittedCoefficient> fitted = {{"Yv", -0.0306, 5e-5, 1, 15, -0.24, 0.24, "Y' = ...", {}, {}, {}},
                                                 {"Yv|v|", -0.084, 2e-4, 1, 15, -0.24, 0.24, "Y' = ...", {}, {}, {}},
                                                 {"Ydr|dr|", 0.002, 1e-4, 1, 5, -0.17, 0.17, "Y' = ...", {}, {}, {}}};
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A(0, 0) = 0.0007;
  A(1, 1) = 0.0183;
  A(1, 5) = A(5, 1) = 0.00006;
  const CoefficientSet s = assembleSet(base, fitted, A, "test solver");
  EXPECT_DOUBLE_EQ(s.get("Yv"), -0.0306);
  EXPECT_DOUBLE_EQ(s.get("Yv|v|"), base.get("Yv|v|"));  // left to the strips' model
  EXPECT_FALSE(s.has("Ydr|dr|"));
  EXPECT_DOUBLE_EQ(s.get("Xudot"), -0.0007);
  EXPECT_DOUBLE_EQ(s.get("Yvdot"), -0.0183);
  EXPECT_DOUBLE_EQ(s.get("Yrdot"), -0.00006);
  EXPECT_DOUBLE_EQ(s.get("Nv"), base.get("Nv"));  // not fitted: the base's value
  EXPECT_EQ(s.mass.mass, base.mass.mass);
  EXPECT_EQ(s.coefficients.at("Yv").source.rfind("test solver", 0), 0u);
  for (const auto& e : s.estimates) EXPECT_NE(e.key, "coefficients.Xudot");
  EXPECT_EQ(s.estimates.size(), base.estimates.size() - 2);  // Xudot and Kpdot were estimates
}

// Another campaign's fits over a set (e.g. RANS runs of some coefficients over the panel set): the
// fitted terms and their uncertainty replace the set's, everything else stays, and a covariance that
// would pair values of the two sources is dropped on both sides.
TEST(Extraction, OverlaidFitsReplaceOnlyTheirTermsAndTheirCovariances) {
  CoefficientSet base = readCoefficientSet(std::string(MANTA_SOURCE_DIR) + "/data/vehicles/suboff_roddy1990.json");
  base.strips.clear();  // quadratic terms taken too
  ExtractionOptions o;
  o.length = L;
  const CoefficientSet panel =
      assembleSet(base, extractCoefficients(synthetic(1e-4, 7), o), Eigen::Matrix<double, 6, 6>::Zero(), "panel");
  ASSERT_EQ(panel.coefficients.at("Yv|v|").covariance.count("Yv"), 1u);
  auto& yvPanel = const_cast<CoefficientSet&>(panel).coefficients.at("Yv");
  yvPanel.uNum = 1e-3, yvPanel.uNumMethod = "grid study";
  const std::vector<FittedCoefficient> rans = {
      {"Yv", -0.0216, 4e-4, 0.99, 7, -0.14, 0.14, "Y' = ...", {{"Yv", 1.6e-7}, {"Ydr|dr|", 1e-9}}, {}, {}},
      {"Ydr|dr|", 0.002, 1e-4, 1, 5, -0.17, 0.17, "Y' = ...", {}, {}, {}}};
  std::vector<std::string> taken;
  const CoefficientSet s = overlayFitted(panel, rans, "OpenFOAM RANS campaign 1", &taken);
  EXPECT_EQ(taken, std::vector<std::string>{"Yv"});  // Ydr|dr| is a fit-only companion
  EXPECT_DOUBLE_EQ(s.get("Yv"), -0.0216);
  const auto& yv = s.coefficients.at("Yv");
  EXPECT_DOUBLE_EQ(*yv.stderr_, 4e-4);
  EXPECT_FALSE(yv.uNum.has_value());  // the panel grid study's U_num is not the RANS value's
  EXPECT_EQ(yv.source.rfind("OpenFOAM RANS campaign 1: Ceres fit", 0), 0u);
  EXPECT_TRUE(yv.covariance.empty() || yv.covariance.size() == 1);
  // Y'v|v| stays the panel fit's, without its covariance with the panel Y'v that is gone.
  EXPECT_DOUBLE_EQ(s.get("Yv|v|"), panel.get("Yv|v|"));
  EXPECT_TRUE(s.coefficients.at("Yv|v|").covariance.empty());
  EXPECT_DOUBLE_EQ(s.get("Nv"), panel.get("Nv"));
  EXPECT_EQ(s.coefficients.at("Nv").covariance, panel.coefficients.at("Nv").covariance);
  EXPECT_EQ(s.mass.mass, panel.mass.mass);
  EXPECT_NE(s.notes.back().find("1 coefficients from OpenFOAM RANS campaign 1 (Yv)"), std::string::npos);
}

// The joint fit of one equation over all its tests gives the test-by-test coefficients on
// separable data, and recovers the truth from combined runs (drift with rudder) that the
// test-by-test fits cannot use.
TEST(Extraction, JointFitOfOneEquation) {
  ExtractionOptions o;
  o.length = L;
  const CaptiveTable t = synthetic(0.0, 3);
  const auto joint = jointFit(t, 'Y', o);
  EXPECT_NEAR(valueOf(joint, "Yv"), -0.0305, 1e-10);
  EXPECT_NEAR(valueOf(joint, "Yr"), 0.0053, 1e-10);
  EXPECT_NEAR(valueOf(joint, "Ydr"), 0.0059, 1e-10);
  CaptiveTable mixed;
  mixed.source = "mixed";
  auto odd = [](double x) { return x * std::abs(x); };
  for (int d = -8; d <= 8; d += 4)
    for (int r = -10; r <= 10; r += 5) {
      CaptiveRun row = runOf({CaptiveTest::Drift, 3.0, d * manta::kRadPerDeg});
      row.condition.rudder = r * manta::kRadPerDeg;
      const double v = -std::sin(row.condition.drift);
      row.prime[5] = -0.0149 * v + 0.0033 * odd(v) - 0.0022 * row.condition.rudder - 0.0009 * odd(row.condition.rudder);
      mixed.runs.push_back(row);
    }
  const auto n = jointFit(mixed, 'N', o);
  EXPECT_NEAR(valueOf(n, "Nv"), -0.0149, 1e-9);
  EXPECT_NEAR(valueOf(n, "Ndr"), -0.0022, 1e-9);
  EXPECT_THROW(jointFit(mixed, 'Z', o), InputError);  // nothing excites Z: too few points / rank
}

// The cubic alternative: data made with v³ are fitted exactly by the cubic form (Y'vvv) and
// less well by the Feldman v|v| form, which is how the seed's odd/even comparison is made.
TEST(Extraction, CubicFormForTheOddEvenComparison) {
  CaptiveTable t;
  t.source = "cubic";
  for (int d = -14; d <= 14; d += 2) {
    CaptiveRun r = runOf({CaptiveTest::Drift, 3.0, d * manta::kRadPerDeg});
    const double v = -std::sin(r.condition.drift);
    r.prime[1] = -0.03 * v - 0.5 * v * v * v;
    t.runs.push_back(r);
  }
  ExtractionOptions o;
  o.length = L;
  o.nonlinear = ExtractionOptions::Nonlinear::Cubic;
  const auto c = extractCoefficients(t, o);
  EXPECT_NEAR(valueOf(c, "Yv"), -0.03, 1e-12);
  EXPECT_NEAR(valueOf(c, "Yvvv"), -0.5, 1e-10);
  o.nonlinear = ExtractionOptions::Nonlinear::OddQuadratic;
  double r2 = 0;
  for (const auto& k : extractCoefficients(t, o))
    if (k.name == "Yv") r2 = k.rSquared;
  EXPECT_LT(r2, 1 - 1e-6);  // v|v| cannot represent v³ exactly
}

// Runs that combine motions (a rudder run in drift, an arm run at incidence) stay out of the
// test-by-test sweeps, which would otherwise mix them in; two-sided arm sweeps fit an offset (the
// load at zero rotation of a vehicle without top–bottom symmetry) and recover the slope.
TEST(Extraction, CombinedRunsStayOutOfSweepsAndTwoSidedArmsFitAnOffset) {
  ExtractionOptions o;
  o.length = L;
  CaptiveTable t = synthetic(0.0, 1);
  CaptiveRun combined = runOf({CaptiveTest::Rudder, 3.3436, 6 * manta::kRadPerDeg});
  combined.condition.rudder = 10 * manta::kRadPerDeg;
  combined.prime[1] = 1.0;  // far off any sweep's model
  t.runs.push_back(combined);
  combined.condition.test = CaptiveTest::Drift;
  t.runs.push_back(combined);
  CaptiveRun armInIncidence = runOf({CaptiveTest::ArmYaw, 3.0, 0, 4 * manta::kRadPerDeg, 12});
  armInIncidence.prime[1] = armInIncidence.prime[5] = 1.0;
  t.runs.push_back(armInIncidence);
  const auto c = extractCoefficients(t, o);
  EXPECT_NEAR(valueOf(c, "Yv"), -0.0305, 1e-12);
  EXPECT_NEAR(valueOf(c, "Ydr"), 0.0059, 1e-12);
  EXPECT_NEAR(valueOf(c, "Yr"), 0.0053, 1e-11);
  // Pitch arms of both senses with an offset Z0 in Z′ and M′.
  CaptiveTable p;
  p.source = "pitch";
  for (double rate : {-0.05, -0.01, 0.01, 0.05, 0.27, 0.3, 0.36, 0.43}) {
    CaptiveRun r = runOf({CaptiveTest::ArmPitch, 3.0});
    r.condition.armRadius = L / rate;
    r.prime[2] = -2e-5 - 0.0094 * rate - 0.0018 * rate * std::abs(rate);
    r.prime[4] = 1e-5 - 0.0043 * rate - 0.0008 * rate * std::abs(rate);
    p.runs.push_back(r);
  }
  const auto q = extractCoefficients(p, o);
  EXPECT_NEAR(valueOf(q, "Zq"), -0.0094, 1e-11);
  EXPECT_NEAR(valueOf(q, "Zq|q|"), -0.0018, 1e-10);
  EXPECT_NEAR(valueOf(q, "Zq_0"), -2e-5, 1e-12);
  EXPECT_NEAR(valueOf(q, "Mq"), -0.0043, 1e-11);
  EXPECT_NEAR(valueOf(q, "Mq_0"), 1e-5, 1e-12);
}

// Each fitted coefficient carries its covariance with the other terms of its fit: the diagonal
// is the variance (standard error squared), the matrix is symmetric, and Yv and Yv|v| of a drift
// sweep are strongly anticorrelated (v′ and v′|v′| are nearly collinear over ±14°).
TEST(Extraction, CoefficientsCarryTheirFitCovariance) {
  ExtractionOptions o;
  o.length = L;
  const auto c = extractCoefficients(synthetic(1e-4, 7), o);
  auto find = [&](const std::string& n) {
    for (const auto& k : c)
      if (k.name == n) return k;
    throw std::runtime_error(n);
  };
  const auto yv = find("Yv"), yvv = find("Yv|v|");
  ASSERT_EQ(yv.covariance.size(), 2u);
  EXPECT_NEAR(yv.covariance.at("Yv"), yv.standardError * yv.standardError, 1e-15);
  EXPECT_DOUBLE_EQ(yv.covariance.at("Yv|v|"), yvv.covariance.at("Yv"));
  const double rho = yv.covariance.at("Yv|v|") / (yv.standardError * yvv.standardError);
  EXPECT_LT(rho, -0.8);
  EXPECT_GT(rho, -1.0);
}
