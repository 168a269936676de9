// manta identify: coefficients corrected from free-running trials (issue 20, docs/identification.md).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "manta/common/input_error.hpp"
#include "manta/pipeline/identify.hpp"

namespace manta::app {

namespace {

// --sigma "psi_deg=0.1,r_deg_s=0.05": noise levels by column, in the column's unit.
std::map<std::string, double> parseSigma(const std::vector<std::string>& items) {
  std::map<std::string, double> out;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--sigma", item, "expected column=value, e.g. psi_deg=0.1");
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end != value.c_str() + value.size() || !(v > 0) || !std::isfinite(v))
      throw InputError("--sigma", name, "\"" + value + "\" is not a positive number");
    out[name] = v;
  }
  return out;
}

}  // namespace

void addIdentifyCommand(CLI::App& app, Commands& commands) {
  struct Args {
    std::string set, out, loss = "huber";
    std::vector<std::string> trajectories, free, sigma, channels;
    double segment = 10, priorSpread = 0.5, lossScale = 3, bound = 0.99, gap = 2;
    int iterations = 50, threads = 2;
    bool noPriors = false, noPlots = false, noSuggest = false, rescale = false;
  };
  auto a = std::make_shared<Args>();
  auto* sub =
      app.add_subcommand("identify",
                         "coefficients from free-running trials: multiple shooting (CVODES sensitivities) and "
                         "Ceres, with priors from the set, covariance and identifiability (docs/identification.md)");
  sub->add_option("SET", a->set, "starting coefficient set (JSON)")->required()->check(CLI::ExistingFile);
  sub->add_option("--trajectory", a->trajectories, "trial CSV (repeat for several trials)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--free", a->free, "coefficients to estimate, comma-separated (e.g. Yv,Yr,Nv,Nr,Ydr,Ndr)")
      ->required()
      ->delimiter(',');
  sub->add_option("--out", a->out, "output folder: set.json, changes.csv, identification.json, report.md, PNGs")
      ->required();
  sub->add_option("--sigma", a->sigma, "noise levels column=value (column unit), over the files' own")->delimiter(',');
  sub->add_option("--channels", a->channels,
                  "motion channels to use, comma-separated column names (default: every one the files have)")
      ->delimiter(',');
  sub->add_option("--segment", a->segment, "multiple-shooting segment length [s]")
      ->check(Positive)
      ->capture_default_str();
  sub->add_option("--gap-factor", a->gap, "a time step this many times the median splits the record")
      ->check(CLI::Range(1.01, 1e6))
      ->capture_default_str();
  sub->add_flag("--no-priors", a->noPriors, "no priors from the starting set");
  sub->add_option("--prior-spread", a->priorSpread,
                  "least prior standard deviation, as a fraction of the value (the set's stated uncertainty "
                  "when larger)")
      ->check(Positive)
      ->capture_default_str();
  sub->add_option("--loss", a->loss, "robust loss on each sample")
      ->check(CLI::IsMember(enumNames(maneuvers::kIdentificationLossNames)))
      ->capture_default_str();
  sub->add_option("--loss-scale", a->lossScale, "robust loss threshold in noise standard deviations")
      ->check(Positive)
      ->capture_default_str();
  sub->add_option("--correlation-bound", a->bound, "|correlation| beyond which a pair is reported as not separated")
      ->check(CLI::Range(0.5, 0.999999))
      ->capture_default_str();
  sub->add_option("--max-iterations", a->iterations, "Ceres iterations")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "threads for the segment integrations")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_flag("--rescale-noise", a->rescale,
                "when chi2/dof exceeds 2, scale the noise levels by sqrt(chi2/dof) and solve again");
  sub->add_flag("--no-suggest", a->noSuggest, "do not simulate candidate maneuvers for inseparable pairs");
  sub->add_flag("--no-plots", a->noPlots, "write the CSV/JSON/markdown only");
  commands.push_back(
      {sub, [a] {
         pipeline::IdentifyOptions o;
         o.setFile = a->set;
         for (const auto& t : a->trajectories) o.trajectories.emplace_back(t);
         o.read.sigma = parseSigma(a->sigma);
         o.read.channels = a->channels;
         o.outDir = a->out;
         o.plots = !a->noPlots;
         o.messages = consoleMessages();
         auto& io = o.identification;
         io.free = a->free;
         io.segmentDuration = a->segment;
         io.gapFactor = a->gap;
         io.priors = !a->noPriors;
         io.priorSpread = a->priorSpread;
         io.loss = *enumFromName(maneuvers::kIdentificationLossNames, a->loss);  // checked by IsMember
         io.lossScale = a->lossScale;
         io.correlationBound = a->bound;
         io.maxIterations = a->iterations;
         io.threads = a->threads;
         io.suggestManeuvers = !a->noSuggest;
         const auto s = pipeline::identifyFromTrials(o);
         const auto& r = s.result;
         std::string out = fmt::format("{:<10} {:>12} {:>12} {:>9} {:>11}  {}\n", "coefficient", "start", "identified",
                                       "change", "std.error", "changed");
         for (const auto& c : r.coefficients)
           out += fmt::format("{:<10} {:>12.5g} {:>12.5g} {:>+8.1f}% {:>11.3g}  {}\n", c.key, c.initial, c.estimate,
                              c.initial != 0 ? 100 * (c.estimate - c.initial) / std::abs(c.initial) : 0.0,
                              c.standardError, c.changed ? "yes" : "");
         for (const auto& st : r.statements) out += "  " + st + "\n";
         out += fmt::format("{} iterations, {:.1f} s, chi2/dof {:.3f}{}\nwrote {} and {}\n", r.summary.iterations,
                            r.summary.seconds, r.summary.chiSquarePerDof, r.summary.converged ? "" : " (NOT converged)",
                            s.setFile.string(), s.report.string());
         std::cout << out;
         return 0;
       }});
}

}  // namespace manta::app
