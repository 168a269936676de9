#include "manta/pipeline/identify.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"
#include "manta/common/process.hpp"
#include "manta/common/units.hpp"
#include "manta/pipeline/report.hpp"

#ifndef MANTA_IDENTIFY_PLOTTER
#define MANTA_IDENTIFY_PLOTTER "report/identify_plots.py"
#endif

namespace manta::pipeline {

namespace fs = std::filesystem;
namespace mv = manta::maneuvers;
using json = nlohmann::json;

namespace {

// A file-name stem of a trial: its index and its own stem, restricted to safe characters.
std::string trialStem(std::size_t k, const std::string& file) {
  std::string stem = fs::path(file).stem().string(), safe;
  for (char ch : stem) safe += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
  return fmt::format("trial{}_{}", k + 1, safe.empty() ? "record" : safe);
}

std::string matrixCsv(const std::vector<std::string>& keys, const Eigen::MatrixXd& m) {
  std::string out = "coefficient";
  for (const auto& k : keys) out += "," + k;
  out += "\n";
  for (int i = 0; i < int(keys.size()); ++i) {
    out += keys[std::size_t(i)];
    for (int j = 0; j < int(keys.size()); ++j) out += fmt::format(",{:.6f}", m(i, j));
    out += "\n";
  }
  return out;
}

json finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The trial's samples with the measured channel and the two re-simulations, in the CSV's units.
std::string replayCsv(const mv::Trial& trial, const mv::TrialReplay& replay) {
  const auto& ch = mv::trialChannels();
  std::string out = "t_s,piece";
  for (int c = 0; c < mv::kChannelCount; ++c)
    if (trial.measured[std::size_t(c)]) {
      const std::string n = ch[std::size_t(c)].column;
      out += fmt::format(",{0},{0}_before,{0}_after,{0}_sigma", n);
    }
  out += ",dr_deg,ds_deg\n";
  for (std::size_t p = 0; p < replay.after.size(); ++p)
    for (std::size_t k = 0; k < replay.after[p].samples.size(); ++k) {
      const std::size_t i = replay.pieceStarts[p] + k;
      out += fmt::format("{:.6f},{}", trial.t[i], p + 1);
      for (int c = 0; c < mv::kChannelCount; ++c) {
        if (!trial.measured[std::size_t(c)]) continue;
        const auto& info = ch[std::size_t(c)];
        const double m = trial.value[std::size_t(c)][i];
        auto sim = [&](const eom::SimulationResult& r) {
          return k < r.samples.size() ? r.samples[k].x[info.state] / info.toSI : std::nan("");
        };
        out += std::isfinite(m) ? fmt::format(",{:.9g}", m / info.toSI) : std::string(",");
        out += fmt::format(",{:.9g},{:.9g},{:.6g}", sim(replay.before[p]), sim(replay.after[p]),
                           trial.sigma[std::size_t(c)] / info.toSI);
      }
      out += fmt::format(",{:.6f},{:.6f}\n", trial.rudder[i] * kDegPerRad, trial.sternPlanes[i] * kDegPerRad);
    }
  return out;
}

}  // namespace

IdentifySummary identifyFromTrials(const IdentifyOptions& o) {
  if (o.trajectories.empty()) throw std::invalid_argument("identify: no --trajectory given");
  const auto start = coefficients::readCoefficientSet(o.setFile);
  std::vector<mv::Trial> trials;
  std::vector<std::string> texts;
  for (const auto& f : o.trajectories) {
    texts.push_back(readTextFile(f));
    trials.push_back(mv::parseTrial(texts.back(), f.string(), o.read));
    if (!trials.back().ignoredColumns.empty()) {
      std::string list;
      for (const auto& c : trials.back().ignoredColumns) list += (list.empty() ? "" : ", ") + c;
      notify(o.messages, MessageLevel::Info, fmt::format("{}: ignored columns {}\n", f.string(), list));
    }
  }
  mv::IdentificationOptions io = o.identification;
  io.messages = o.messages;
  IdentifySummary summary;
  summary.result = mv::identify(start, trials, io);
  const auto& r = summary.result;
  fs::create_directories(o.outDir);

  summary.setFile = o.outDir / "set.json";
  coefficients::writeCoefficientSet(r.set, summary.setFile);

  std::vector<std::string> keys;
  std::string changes =
      "coefficient,initial,estimate,change_percent,standard_error,data_standard_error,prior_sd,shift_in_standard_"
      "errors,"
      "changed\n";
  for (const auto& c : r.coefficients) {
    keys.push_back(c.key);
    changes += fmt::format("{},{:.8g},{:.8g},{:.3f},{:.4g},{:.4g},{:.4g},{:.3f},{}\n", c.key, c.initial, c.estimate,
                           c.initial != 0 ? 100 * (c.estimate - c.initial) / std::abs(c.initial) : 0.0, c.standardError,
                           c.dataStandardError, c.priorSd, (c.estimate - c.initial) / c.standardError,
                           c.changed ? "yes" : "no");
  }
  writeFileAtomic(o.outDir / "changes.csv", changes);
  writeFileAtomic(o.outDir / "correlation.csv", matrixCsv(keys, r.correlation));
  writeFileAtomic(o.outDir / "data_correlation.csv", matrixCsv(keys, r.dataCorrelation));

  json doc;
  doc["set"] = {{"file", o.setFile.string()}, {"fnv1a64", coefficients::fingerprint(readTextFile(o.setFile))}};
  doc["trials"] = json::array();
  const auto& channels = mv::trialChannels();
  for (std::size_t k = 0; k < trials.size(); ++k) {
    json t = {{"file", trials[k].file},
              {"fnv1a64", coefficients::fingerprint(texts[k])},
              {"samples", trials[k].size()},
              {"pieces", r.trials[k].pieceStarts.size()},
              {"replay", trialStem(k, trials[k].file) + ".csv"}};
    json rms = json::object();
    for (int c = 0; c < mv::kChannelCount; ++c)
      if (trials[k].measured[std::size_t(c)])
        rms[channels[std::size_t(c)].column] = {
            {"sigma", trials[k].sigma[std::size_t(c)] / channels[std::size_t(c)].toSI},
            {"rms_before_in_sigma", finite(r.trials[k].rmsBefore[std::size_t(c)])},
            {"rms_after_in_sigma", finite(r.trials[k].rmsAfter[std::size_t(c)])}};
    t["channels"] = rms;
    doc["trials"].push_back(t);
    writeFileAtomic(o.outDir / (trialStem(k, trials[k].file) + ".csv"), replayCsv(trials[k], r.trials[k]));
  }
  const auto& s = r.summary;
  doc["options"] = {{"free", io.free},
                    {"segment_s", io.segmentDuration},
                    {"priors", io.priors},
                    {"prior_spread", io.priorSpread},
                    {"loss", std::string(enumName(mv::kIdentificationLossNames, io.loss))},
                    {"loss_scale_sigma", io.lossScale},
                    {"correlation_bound", io.correlationBound},
                    {"rescale_noise", io.rescaleNoise},
                    {"rtol", io.integrator.relativeTolerance}};
  doc["summary"] = {{"iterations", s.iterations},
                    {"initial_cost", s.initialCost},
                    {"final_cost", s.finalCost},
                    {"converged", s.converged},
                    {"ceres", s.ceresReport},
                    {"segments", s.segments},
                    {"residuals", s.residuals},
                    {"parameters", s.parameters},
                    {"chi2_per_dof", s.chiSquarePerDof},
                    {"noise_scale", s.noiseScale},
                    {"seconds", s.seconds},
                    {"information_condition", finite(r.informationCondition)}};
  doc["coefficients"] = json::array();
  for (const auto& c : r.coefficients)
    doc["coefficients"].push_back({{"key", c.key},
                                   {"initial", c.initial},
                                   {"estimate", c.estimate},
                                   {"standard_error", c.standardError},
                                   {"data_standard_error", finite(c.dataStandardError)},
                                   {"prior_sd", c.priorSd},
                                   {"changed", c.changed}});
  std::vector<std::vector<double>> cov(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = 0; j < keys.size(); ++j) cov[i].push_back(r.covariance(long(i), long(j)));
  doc["covariance"] = cov;
  doc["inseparable"] = json::array();
  for (const auto& p : r.inseparable)
    doc["inseparable"].push_back({{"a", p.a},
                                  {"b", p.b},
                                  {"correlation", p.correlation},
                                  {"separating_maneuver", p.maneuver},
                                  {"correlation_with_it", p.correlationWith}});
  doc["statements"] = r.statements;
  writeFileAtomic(o.outDir / "identification.json", doc.dump(2) + "\n");

  // report.md: the table of changes, the findings, the fit per trial, the figures.
  std::string md =
      fmt::format("# Identification from free-running trials\n\nStart: `{}`. Trials: ", o.setFile.string());
  for (std::size_t k = 0; k < trials.size(); ++k) md += fmt::format("{}`{}`", k ? ", " : "", trials[k].file);
  md += fmt::format(
      ".\n\nMultiple shooting, {} segments, {} residuals; Ceres: {} ({} iterations, {:.1f} s). chi2/dof = {:.3f} at "
      "the "
      "stated noise; noise levels scaled by {:.3g}.\n\n",
      s.segments, s.residuals, s.converged ? "converged" : "NOT converged", s.iterations, s.seconds, s.chiSquarePerDof,
      s.noiseScale);
  md +=
      "| coefficient | start | identified | change | std. error | trials alone | prior sd | changed |\n"
      "|---|---:|---:|---:|---:|---:|---:|:-:|\n";
  for (const auto& c : r.coefficients)
    md += fmt::format("| {} | {:.5g} | {:.5g} | {:+.1f} % | {:.3g} | {:.3g} | {:.3g} | {} |\n", c.key, c.initial,
                      c.estimate, c.initial != 0 ? 100 * (c.estimate - c.initial) / std::abs(c.initial) : 0.0,
                      c.standardError, c.dataStandardError, c.priorSd, c.changed ? "yes" : "");
  md += fmt::format("\nCondition of the trials' information (unit diagonal): {:.3g}.\n\n", r.informationCondition);
  if (!r.statements.empty()) {
    md += "## Identifiability\n\n";
    for (const auto& st : r.statements) md += "- " + st + "\n";
    md += "\n";
  }
  md +=
      "## Fit per trial (RMS of simulated − measured, in noise standard deviations)\n\n| trial | channel | start set | "
      "identified |\n|---|---|---:|---:|\n";
  for (std::size_t k = 0; k < trials.size(); ++k)
    for (int c = 0; c < mv::kChannelCount; ++c)
      if (trials[k].measured[std::size_t(c)])
        md += fmt::format("| {} | {} | {:.2f} | {:.2f} |\n", fs::path(trials[k].file).filename().string(),
                          channels[std::size_t(c)].column, r.trials[k].rmsBefore[std::size_t(c)],
                          r.trials[k].rmsAfter[std::size_t(c)]);
  if (o.plots) {
    md += "\n## Figures\n\n![correlation](correlation.png)\n\n";
    for (std::size_t k = 0; k < trials.size(); ++k) {
      const std::string stem = trialStem(k, trials[k].file);
      md += fmt::format("![{0} channels]({0}_channels.png)\n\n![{0} residuals]({0}_residuals.png)\n\n", stem);
    }
  }
  summary.report = o.outDir / "report.md";
  writeFileAtomic(summary.report, md);

  if (o.plots) {
    notify(o.messages, MessageLevel::Info, "identify: plotting\n");
    if (runProcess({plottingPython().string(), MANTA_IDENTIFY_PLOTTER, o.outDir.string()}) != 0)
      throw std::runtime_error("identify: the plots failed (" MANTA_IDENTIFY_PLOTTER "; needs python3-matplotlib)");
  }
  return summary;
}

}  // namespace manta::pipeline
