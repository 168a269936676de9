// System identification from free-running trials (issue 20): synthetic trials from a known set
// give back that set; noisy ones give estimates whose stated standard errors are honest; what a
// trial cannot separate is reported; malformed trial files are refused with the line and column.
#include "manta/maneuvers/identification.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include "manta/common/input_error.hpp"
#include "manta/common/units.hpp"
#include "manta/maneuvers/maneuvers.hpp"
#include "test_support.hpp"

using namespace manta;
using namespace manta::maneuvers;

namespace {

// Navigation-grade noise: position 0.2 m, attitude 0.05 deg (roll, pitch) and 0.1 deg (heading),
// velocities 0.01 m/s, rates 0.05 deg/s.
std::array<double, kChannelCount> navigationNoise() {
  const double d = kRadPerDeg;
  return {0.2, 0.2, 0.05, 0.05 * d, 0.05 * d, 0.1 * d, 0.01, 0.01, 0.01, 0.05 * d, 0.05 * d, 0.05 * d};
}

ManeuverOptions trialOptions(double speed, double duration) {
  ManeuverOptions o;
  o.speed = speed;
  o.duration = duration;
  o.approachTime = 2;
  o.sampleInterval = 0.1;  // 10 Hz
  return o;
}

// A synthetic trial: the maneuver's recorded deflections replayed on the true set (so that the
// record is exactly what the identification's model makes of those deflections), measured with
// the given noise.
Trial synthetic(const coefficients::CoefficientSet& truth, const eom::SimulationResult& maneuver,
                const std::array<double, kChannelCount>& sigma, std::mt19937_64* rng, const std::string& name) {
  const Trial record = trialFromSimulation(maneuver, sigma, nullptr, name);
  const eom::VehicleModel model(truth);
  TrialControls controls(record);
  eom::IntegratorOptions io;
  io.relativeTolerance = 1e-11;
  io.absoluteTolerance = 1e-12;
  const auto sim = eom::simulate(model, controls, maneuver.samples.front().x, record.t, io);
  EXPECT_TRUE(sim.status.ok()) << sim.status.message;
  return trialFromSimulation(sim, sigma, rng, name);
}

// The start: each free coefficient 30 % off, alternately high and low.
coefficients::CoefficientSet perturbed(const coefficients::CoefficientSet& truth,
                                       const std::vector<std::string>& keys) {
  auto s = truth;
  for (std::size_t j = 0; j < keys.size(); ++j) s.set(keys[j], truth.get(keys[j]) * (j % 2 ? 0.7 : 1.3));
  return s;
}

struct Case {
  coefficients::CoefficientSet truth;
  std::vector<Trial> trials;
};

// Trials of a known set: a 20/20 zig-zag to its `executes`-th execute and `turnTime` of a 15° turn.
Case knownCase(const coefficients::CoefficientSet& truth, int executes, double turnTime, std::mt19937_64* rng,
               const std::string& name) {
  Case c{truth, {}};
  const eom::VehicleModel model(c.truth);
  const double U = c.truth.reference.speed;
  const auto zz =
      zigzag(model, ZigzagPlane::Horizontal, 20 * kRadPerDeg, 20 * kRadPerDeg, executes, trialOptions(U, 60));
  const auto tc = turningCircle(model, 15 * kRadPerDeg, trialOptions(U, turnTime));
  c.trials.push_back(synthetic(c.truth, zz.simulation, navigationNoise(), rng, name + "_zigzag"));
  c.trials.push_back(synthetic(c.truth, tc.simulation, navigationNoise(), rng, name + "_turn"));
  return c;
}

// NPS AUV II: the zig-zag to its fifth execute (about 35 s) and 40 s of the turn.
Case npsCase(std::mt19937_64* rng) { return knownCase(test::nps(), 5, 40, rng, "nps"); }

const std::vector<std::string> kHorizontal = {"Yv", "Yr", "Nv", "Nr", "Ydr", "Ndr"};

}  // namespace

TEST(Identification, NoiseFreeTrialsGiveBackTheTrueCoefficients) {
  // NPS AUV II and SUBOFF, a zig-zag and a turn each, start 30 % off, no priors: recovered to 1e-6.
  for (const bool isNps : {true, false}) {
    Case c;
    std::vector<std::string> keys = kHorizontal;
    if (isNps) {
      c = npsCase(nullptr);
      keys.push_back("Kp");
    } else {
      c = knownCase(test::suboff(), 3, 30, nullptr, "suboff");
      keys.push_back("Yvdot");
    }
    IdentificationOptions o;
    o.free = keys;
    o.priors = false;
    o.loss = IdentificationOptions::Loss::None;
    o.suggestManeuvers = false;
    o.integrator.relativeTolerance = 1e-10;
    o.integrator.absoluteTolerance = 1e-11;
    const auto r = identify(perturbed(c.truth, keys), c.trials, o);
    EXPECT_TRUE(r.summary.converged) << r.summary.ceresReport;
    double worst = 0;
    for (const auto& e : r.coefficients) {
      const double truth = c.truth.get(e.key);
      worst = std::max(worst, std::abs(e.estimate - truth) / std::abs(truth));
      EXPECT_NEAR(e.estimate, truth, 1e-6 * std::abs(truth)) << (isNps ? "NPS " : "SUBOFF ") << e.key;
      EXPECT_NEAR(e.initial, truth, 0.31 * std::abs(truth));
      EXPECT_GT(std::abs(e.initial - truth), 0.29 * std::abs(truth));  // it did start 30 % off
    }
    // The re-simulated trials: the identified set reproduces them; the start did not.
    for (const auto& t : r.trials)
      for (int ch = 0; ch < kChannelCount; ++ch) {
        EXPECT_LT(t.rmsAfter[std::size_t(ch)], 1e-3) << t.file << " " << trialChannels()[std::size_t(ch)].column;
      }
    EXPECT_GT(r.trials.front().rmsBefore[5], 10.0);  // heading: tens of noise levels off at the start
    std::ostringstream text;
    text << std::scientific << worst;
    RecordProperty(isNps ? "nps_worst_relative_error" : "suboff_worst_relative_error", text.str());
  }
}

TEST(Identification, StandardErrorsCoverTheTruthAboutNinetyFivePercentOfTheTime) {
  // Repeated noisy trials of NPS AUV II (8) and SUBOFF (6), six coefficients each, start 30 % off:
  // |estimate − truth| < 2 σ in about 95 % of the estimates, and the weighted residuals at the
  // stated noise (chi2/dof ≈ 1).
  std::mt19937_64 rng(20261218);
  int inside = 0, total = 0;
  for (int rep = 0; rep < 14; ++rep) {
    const bool nps = rep < 8;
    const Case c = nps ? npsCase(&rng) : knownCase(test::suboff(), 5, 40, &rng, "suboff");
    IdentificationOptions o;
    o.free = kHorizontal;
    o.suggestManeuvers = false;
    const auto r = identify(perturbed(c.truth, kHorizontal), c.trials, o);
    EXPECT_NEAR(r.summary.chiSquarePerDof, 1.0, 0.05) << rep;
    for (const auto& e : r.coefficients) {
      ++total;
      inside += std::abs(e.estimate - c.truth.get(e.key)) < 2 * e.standardError;
      EXPECT_LT(e.standardError, (nps ? 0.05 : 0.2) * std::abs(c.truth.get(e.key))) << e.key;  // informed
    }
  }
  const double fraction = double(inside) / total;
  // 84 estimates: at a true 95 %, fewer than 85 % inside (more than 12 outside) has a probability
  // of 0.1 %.
  EXPECT_GE(fraction, 0.85);
  EXPECT_LE(fraction, 1.0);
  RecordProperty("coverage", std::to_string(fraction));
}

TEST(Identification, ASteadyTurnCannotSeparateYvFromYrAndAZigzagWould) {
  // The steady part of one turning circle: v and r in one fixed ratio, so Yv and Yr (and Nv, Nr)
  // enter only as Yv v + Yr r. The report must say so and name a maneuver that separates them.
  const auto truth = test::nps();
  const eom::VehicleModel model(truth);
  const auto tc = turningCircle(model, 15 * kRadPerDeg, trialOptions(truth.reference.speed, 200));
  eom::SimulationResult steady = tc.simulation;
  steady.samples.erase(steady.samples.begin(), steady.samples.begin() + 1500);  // after 150 s
  steady.samples.resize(600);                                                   // 60 s of it
  const Trial trial = synthetic(truth, steady, navigationNoise(), nullptr, "steady_turn");
  IdentificationOptions o;
  o.free = {"Yv", "Yr"};
  const auto r = identify(truth, {trial}, o);
  ASSERT_EQ(r.inseparable.size(), 1u);
  EXPECT_GT(std::abs(r.inseparable[0].correlation), 0.9999);
  EXPECT_GT(r.informationCondition, 1e8);
  EXPECT_FALSE(r.inseparable[0].maneuver.empty());
  EXPECT_LT(std::abs(r.inseparable[0].correlationWith), o.correlationBound);
  EXPECT_NE(r.statements.front().find("Yv and Yr"), std::string::npos) << r.statements.front();
  // The same pair from a zig-zag is separated.
  const Case c = npsCase(nullptr);
  const auto rz = identify(truth, c.trials, o);
  EXPECT_TRUE(rz.inseparable.empty());
  EXPECT_LT(std::abs(rz.dataCorrelation(0, 1)), 0.98);
}

TEST(Identification, AGapSplitsTheTrialAndTheRestIsStillUsed) {
  const Case c = npsCase(nullptr);
  Trial gappy = c.trials[1];
  // Drop 3 s of records from the middle of the turn.
  const std::size_t a = 200, b = 230;
  ASSERT_GT(gappy.size(), b + 100);
  for (auto* v : {&gappy.t, &gappy.rudder, &gappy.sternPlanes, &gappy.bowPlanes, &gappy.commandSpeed})
    v->erase(v->begin() + a, v->begin() + b);
  for (auto& v : gappy.value)
    if (!v.empty()) v.erase(v.begin() + a, v.begin() + b);
  const auto pieces = trialPieces(gappy, 2.0);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[1], a);
  IdentificationOptions o;
  o.free = {"Yv", "Nr"};
  o.priors = false;
  o.loss = IdentificationOptions::Loss::None;
  o.suggestManeuvers = false;
  const auto r = identify(perturbed(c.truth, o.free), {gappy}, o);
  ASSERT_EQ(r.trials[0].pieceStarts.size(), 2u);
  for (const auto& e : r.coefficients) EXPECT_NEAR(e.estimate, c.truth.get(e.key), 1e-5 * std::abs(c.truth.get(e.key)));
}

TEST(TrialFile, RoundTripsAndRefusesMalformedRecordsWithLineAndColumn) {
  const Case c = npsCase(nullptr);
  const std::string csv = trialCsv(c.trials[1]);
  const Trial back = parseTrial(csv, "turn.csv");
  ASSERT_EQ(back.size(), c.trials[1].size());
  EXPECT_NEAR(back.value[5][100], c.trials[1].value[5][100], 1e-10);
  EXPECT_NEAR(back.sigma[5], c.trials[1].sigma[5], 1e-15);
  EXPECT_NEAR(back.rudder[300], c.trials[1].rudder[300], 1e-12);

  auto message = [](const std::string& text, const TrialReadOptions& o = {}) {
    try {
      parseTrial(text, "trial.csv", o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "# sigma: r_deg_s=0.05, psi_deg=0.1\nt_s,r_deg_s,psi_deg,dr_deg,uc_m_s\n";
  EXPECT_NE(message(head + "0,0,0,0,2\n0.1,0.1,x,0,2\n0.2,0,0,0,2\n").find("trial.csv: line 4, column psi_deg"),
            std::string::npos);
  EXPECT_NE(message(head + "0,0,0,0,2\n0.1,0,0,0,2\n0.1,0,0,0,2\n")
                .find("line 5, column t_s: time 0.1 s does not "
                      "increase"),
            std::string::npos);
  EXPECT_NE(message(head + "0,0,0,0,2\n0.1,0,0\n0.2,0,0,0,2\n").find("line 4: 3 fields"), std::string::npos);
  EXPECT_NE(message(head + "0,0,0,0,2\n0.1,0,0,,2\n0.2,0,0,0,2\n").find("line 4, column dr_deg: no value"),
            std::string::npos);
  EXPECT_NE(message("t_s,r_deg_s,uc_m_s\n0,0,2\n1,0,2\n2,0,2\n").find("r_deg_s: no noise level"), std::string::npos);
  EXPECT_NE(message("# sigma: r_deg_s=-1\nt_s,r_deg_s,uc_m_s\n0,0,2\n1,0,2\n2,0,2\n").find("must be positive"),
            std::string::npos);
  // Missing values are allowed in motion channels; a --sigma override supplies the noise level.
  TrialReadOptions o;
  o.sigma["r_deg_s"] = 0.2;
  const Trial t = parseTrial("t_s,r_deg_s,uc_m_s,lat_deg\n0,0,2,1\n1,,2,1\n2,0.5,2,1\n", "t.csv", o);
  EXPECT_TRUE(std::isnan(t.value[11][1]));
  EXPECT_NEAR(t.sigma[11], 0.2 * kRadPerDeg, 1e-15);
  ASSERT_EQ(t.ignoredColumns.size(), 1u);
  EXPECT_EQ(t.ignoredColumns[0], "lat_deg");
  // --channels: only those; the rest ignored, a missing one refused.
  TrialReadOptions only;
  only.channels = {"psi_deg"};
  const Trial one = parseTrial(head + "0,0,0,0,2\n0.1,0,0,0,2\n0.2,0,0,0,2\n", "t.csv", only);
  EXPECT_TRUE(one.measured[5]);
  EXPECT_FALSE(one.measured[11]);
  only.channels = {"u_m_s"};
  EXPECT_NE(message(head + "0,0,0,0,2\n0.1,0,0,0,2\n0.2,0,0,0,2\n", only).find("u_m_s: no such column"),
            std::string::npos);
}

TEST(Identification, InitialStateSensitivitiesMatchCentralDifferences) {
  // Multiple shooting's ∂x(t)/∂x(t0) from CVODES, at the samples of a replayed record, against
  // central differences of whole runs: every state at the end of 20 s of a zig-zag.
  const Case c = npsCase(nullptr);
  const Trial& trial = c.trials[0];
  const eom::VehicleModel model(c.truth);
  const std::vector<double> times(trial.t.begin(), trial.t.begin() + 201);
  eom::IntegratorOptions io;
  io.relativeTolerance = 1e-11;
  io.absoluteTolerance = 1e-12;
  const eom::StateVector x0 = trialState(trial, 0, eom::straightAhead(trial.commandSpeed[0]));
  eom::SensitivityOptions so;
  so.coefficients = {"Nr"};
  so.initialStates = {eom::idx::v, eom::idx::r, eom::idx::psi, eom::idx::phi};
  so.errorControl = true;  // as the identification integrates (without, 1-2 % errors after 20 s)
  TrialControls controls(trial);
  const auto run = eom::simulate(model, controls, x0, times, io, &so);
  ASSERT_TRUE(run.status.ok());
  ASSERT_EQ(run.samples.size(), times.size());
  const auto& S = run.sensitivities->samples.back();
  ASSERT_EQ(S.cols(), 5);
  for (int k = 0; k < 4; ++k) {
    const int st = so.initialStates[std::size_t(k)];
    const double h = 1e-5 * std::max(1.0, std::abs(x0[st]));
    eom::StateVector xp = x0, xm = x0;
    xp[st] += h, xm[st] -= h;
    const auto rp = eom::simulate(model, controls, xp, times, io), rm = eom::simulate(model, controls, xm, times, io);
    const eom::StateVector d = (rp.samples.back().x - rm.samples.back().x) / (2 * h);
    for (int i = 0; i < eom::idx::dr; ++i)
      EXPECT_NEAR(S(i, 1 + k), d[i], 2e-4 * (1 + d.cwiseAbs().maxCoeff())) << "state " << i << " wrt " << st;
  }
  // At the first sample the sensitivity to the initial state is the identity.
  EXPECT_EQ(run.sensitivities->samples.front()(eom::idx::psi, 3), 1.0);
  EXPECT_EQ(run.sensitivities->samples.front()(eom::idx::r, 3), 0.0);
}

TEST(Identification, NoiseStatedThreeTimesTooSmallIsFoundAndScaled) {
  // The trials' noise is three times what their files state: χ²/dof ≈ 9 at the stated levels;
  // with rescaleNoise the levels are scaled by ≈ 3 and the standard errors grow by as much.
  std::mt19937_64 rng(7);
  Case c = npsCase(&rng);
  for (auto& t : c.trials)
    for (auto& s : t.sigma) s /= 3;
  IdentificationOptions o;
  o.free = kHorizontal;
  o.suggestManeuvers = false;
  o.loss = IdentificationOptions::Loss::None;
  const auto plain = identify(perturbed(c.truth, kHorizontal), c.trials, o);
  o.rescaleNoise = true;
  const auto scaled = identify(perturbed(c.truth, kHorizontal), c.trials, o);
  EXPECT_NEAR(plain.summary.chiSquarePerDof, 9.0, 0.6);
  EXPECT_EQ(plain.summary.noiseScale, 1.0);
  EXPECT_NEAR(scaled.summary.noiseScale, 3.0, 0.1);
  EXPECT_NEAR(scaled.summary.chiSquarePerDof, 9.0, 0.6);
  for (std::size_t j = 0; j < kHorizontal.size(); ++j) {
    EXPECT_NEAR(scaled.coefficients[j].standardError / plain.coefficients[j].standardError, 3.0, 0.3) << kHorizontal[j];
    EXPECT_LT(std::abs(scaled.coefficients[j].estimate - c.truth.get(kHorizontal[j])),
              3 * scaled.coefficients[j].standardError)
        << kHorizontal[j];
  }
  EXPECT_NE(scaled.statements.back().find("The levels were scaled by 2.9"), std::string::npos)
      << scaled.statements.back();
}
