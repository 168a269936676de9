#include "manta/pipeline/propagation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"
#include "manta/pipeline/run.hpp"

namespace manta::pipeline {

namespace co = manta::coefficients;
namespace fs = std::filesystem;

void PropagationOptions::validate() const {
  if (input.empty()) throw std::invalid_argument("uncertainty: input is empty");
  if (outDir.empty()) throw std::invalid_argument("uncertainty: outDir is empty");
  if (panels <= 0) throw std::invalid_argument("uncertainty: panels must be positive");
  distribution.validate();
  discretisation.validate();
  captive.validate();
}

namespace {

std::string coefficientsCsv(const co::CoefficientSet& set, const co::CoefficientDistribution& d) {
  std::ostringstream out;
  out << "coefficient,value,fit_stderr,u_num,u_num_method,sigma_used,components\n";
  for (const auto& [key, c] : set.coefficients) {
    const int i = d.index(key);
    auto quoted = [](const std::string& s) {
      std::string q = "\"";
      for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      return q + "\"";
    };
    out << fmt::format("{},{:.10g},{},{},{},{},{}\n", key, c.value, c.stderr_ ? fmt::format("{:.4g}", *c.stderr_) : "",
                       c.uNum ? fmt::format("{:.4g}", *c.uNum) : "", quoted(c.uNumMethod),
                       i >= 0 ? fmt::format("{:.4g}", std::sqrt(d.covariance(i, i))) : "",
                       i >= 0 ? quoted(d.components[std::size_t(i)]) : "");
  }
  return out.str();
}

}  // namespace

PropagationSummary propagate(const PropagationOptions& o) {
  o.validate();
  auto info = [&](const std::string& text) { notify(o.messages, MessageLevel::Info, text); };
  fs::create_directories(o.outDir);
  PropagationSummary s;
  co::CoefficientSet set;
  if (o.input.extension() == ".toml") {
    // The pipeline on three meshes: every coefficient with its U_num.
    RunOptions ro;
    ro.vehicleFile = o.input;
    ro.outDir = o.outDir;
    ro.database = o.database;
    ro.panels = o.panels;
    ro.captive = o.captive;
    ro.uncertainty = true;
    ro.uncertaintyOptions = o.discretisation;
    ro.messages = o.messages;
    const RunSummary rs = run(ro);
    set = rs.set;
    s.setFile = rs.setFile;
  } else {
    set = co::readCoefficientSet(o.input);
    s.setFile = o.input;
  }
  const co::CoefficientDistribution d = co::coefficientDistribution(set, o.distribution);
  if (d.keys.empty())
    throw InputError(s.setFile.string(), "coefficients",
                     "no coefficient carries an uncertainty (stderr, covariance or u_num) and no --spread was given: "
                     "nothing to propagate (run from the vehicle file for U_num from three meshes, or give "
                     "--spread KEY=SIGMA|P%)");
  maneuvers::UncertaintyOptions u = o.propagation;
  if (!(u.maneuver.speed > 0)) u.maneuver.speed = set.reference.speed;
  info(fmt::format(
      "uncertainty: {} coefficients with a spread; {} samples (seed {}) of the {:g}° turning circle{} at {:g} m/s, "
      "G_h, G_v and U*\n",
      d.keys.size(), u.samples, u.seed, u.rudder * 180 / M_PI, u.zigzag ? " and zig-zag" : "", u.maneuver.speed));
  s.result = maneuvers::propagateUncertainty(set, d, u, [&](int done, int total) {
    notify(o.messages, MessageLevel::Progress, fmt::format("Monte Carlo: {}/{} samples", done, total), done, total);
  });
  s.json = o.outDir / "propagation.json";
  s.samplesCsv = o.outDir / "propagation_samples.csv";
  s.rankingCsv = o.outDir / "propagation_ranking.csv";
  s.tracksCsv = o.outDir / "propagation_tracks.csv";
  s.coefficientsCsv = o.outDir / "propagation_coefficients.csv";
  manta::writeFileAtomic(s.json, maneuvers::uncertaintyJson(s.result, u));
  manta::writeFileAtomic(s.samplesCsv, maneuvers::samplesCsv(s.result));
  manta::writeFileAtomic(s.rankingCsv, maneuvers::rankingCsv(s.result));
  manta::writeFileAtomic(s.tracksCsv, maneuvers::tracksCsv(s.result));
  manta::writeFileAtomic(s.coefficientsCsv, coefficientsCsv(set, d));
  info(maneuvers::uncertaintyTable(s.result));
  for (const auto& f : s.result.run.failures) notify(o.messages, MessageLevel::Warning, "warning: " + f + "\n");
  info(fmt::format("uncertainty: Monte Carlo {:.2f} s on {} threads, sensitivities {:.3f} s; wrote {}\n",
                   s.result.run.wallTime, s.result.run.threads, s.result.sensitivityTime, s.json.string()));
  return s;
}

}  // namespace manta::pipeline
