// run (the whole pipeline on the embedded solver) and report (HTML with figures): thin wrappers
// of pipeline::run and pipeline::makeReport.
#include <memory>

#include "commands.hpp"
#include "manta/common/units.hpp"
#include "manta/pipeline/propagation.hpp"
#include "manta/pipeline/report.hpp"
#include "manta/pipeline/run.hpp"

namespace manta::app {

void addPipelineCommands(CLI::App& app, Commands& commands) {
  {
    struct Args {
      std::string file, out, db;
      int panels = 4000;
      std::vector<std::string> without;
      bool uncertainty = false;
      double ratio = 1.41421356237309515;
    };
    auto a = std::make_shared<Args>();
    auto* run = app.add_subcommand(
        "run", "the whole pipeline on the embedded solver: captive tests, fits, coefficient set, stability, turn");
    run->add_option("VEHICLE", a->file, "vehicle TOML file (mass, propulsion, limits: docs/vehicle_file.md)")
        ->required()
        ->check(CLI::ExistingFile);
    run->add_option("--out", a->out, "output folder (default out/<vehicle file name>)");
    run->add_option("--panels", a->panels, "target panel count")->check(PanelCount)->capture_default_str();
    run->add_option("--db", a->db, "coefficient database (default OUT/manta.db)");
    run->add_flag("--uncertainty", a->uncertainty,
                  "also run two coarser meshes: U_num of every load and coefficient (uncertainty.json)");
    run->add_option("--refinement-ratio", a->ratio, "panel-size ratio between the meshes (--uncertainty)")
        ->check(CLI::Range(1.1, 2.5))
        ->capture_default_str();
    addWithout(run, a->without);
    commands.push_back({run, [a] {
                          pipeline::RunOptions o;
                          o.vehicleFile = a->file;
                          o.outDir = a->out;
                          o.database = a->db;
                          o.panels = a->panels;
                          o.uncertainty = a->uncertainty;
                          o.uncertaintyOptions.ratio = a->ratio;
                          cfd::switchOffCorrections(o.captive, a->without);
                          o.messages = consoleMessages();
                          return pipeline::run(o).maneuversOk ? 0 : 1;
                        }});
  }
  {
    struct Args {
      std::string in, out, db, reference;
      std::vector<std::string> compare, without;
      std::vector<double> rudders = {10, 20, 30};
      double speed = 0;
      int panels = 4000;
      bool svg = false;
      std::string uncertainty;
    };
    auto a = std::make_shared<Args>();
    auto* rep = app.add_subcommand(
        "report", "HTML report with figures: vehicle, coefficients, fits, stability, turning circles, zig-zag");
    rep->add_option("INPUT", a->in, "vehicle TOML (runs the pipeline first) or coefficient-set JSON")
        ->required()
        ->check(CLI::ExistingFile);
    rep->add_option("--out", a->out, "report folder: report.html, figures/*.png, data/")->required();
    rep->add_flag("--svg", a->svg, "also write every figure as SVG (figures/*.svg)");
    rep->add_option("--db", a->db, "coefficient database of the pipeline runs (vehicle TOML; default DIR/manta.db)");
    addWithout(rep, a->without);
    rep->add_option("--reference", a->reference,
                    "reference set for the coefficient table (default: the vehicle file's reference_set)")
        ->check(CLI::ExistingFile);
    rep->add_option("--compare", a->compare, "further coefficient sets whose turning circles are overlaid")
        ->check(CLI::ExistingFile);
    rep->add_option("--rudders", a->rudders, "turning-circle rudder angles [deg]")
        ->check(Finite & CLI::Range(-90.0, 90.0))
        ->capture_default_str();
    rep->add_option("--speed", a->speed, "approach speed [m/s] (default: the set's reference speed)")->check(Positive);
    rep->add_option("--panels", a->panels, "panel count of the pipeline (vehicle TOML)")
        ->check(PanelCount)
        ->capture_default_str();
    rep->add_option("--uncertainty", a->uncertainty,
                    "a `manta uncertainty` output folder: coefficients with their uncertainty, the band of turning "
                    "tracks, the metrics' and indices' distributions, the tornado chart")
        ->check(CLI::ExistingDirectory);
    commands.push_back({rep, [a] {
                          pipeline::ReportOptions o;
                          o.input = a->in;
                          o.outDir = a->out;
                          o.database = a->db;
                          o.referenceSet = a->reference;
                          for (const auto& c : a->compare) o.compare.emplace_back(c);
                          o.ruddersDeg = a->rudders;
                          o.svg = a->svg;
                          o.speed = a->speed;
                          o.panels = a->panels;
                          o.uncertainty = a->uncertainty;
                          cfd::switchOffCorrections(o.captive, a->without);
                          o.messages = consoleMessages();
                          return pipeline::makeReport(o).maneuversOk ? 0 : 1;
                        }});
  }
  {
    struct Args {
      std::string in, out, db;
      int samples = 1000, threads = 0, panels = 4000;
      std::uint64_t seed = 1;
      double rudder = 20, speed = 0, duration = 600, ratio = 1.41421356237309515, coverage = 2;
      std::vector<std::string> spreads, without;
      bool noZigzag = false, noFit = false, noUNum = false;
    };
    auto a = std::make_shared<Args>();
    auto* unc = app.add_subcommand(
        "uncertainty",
        "every prediction with its uncertainty: Monte Carlo of the turning circle, zig-zag, G_h, G_v and U* over "
        "the coefficients' joint distribution, first-order estimate, which coefficients matter");
    unc->add_option("INPUT", a->in,
                    "coefficient-set JSON (its stderr, covariance, u_num), or vehicle TOML (the pipeline on three "
                    "meshes first: U_num of every coefficient)")
        ->required()
        ->check(CLI::ExistingFile);
    unc->add_option("--out", a->out, "output folder")->required();
    unc->add_option("--samples", a->samples, "Monte Carlo samples")
        ->check(CLI::Range(1, 10000000))
        ->capture_default_str();
    unc->add_option("--seed", a->seed, "random seed (same seed, same samples)")->capture_default_str();
    unc->add_option("--threads", a->threads, "threads (0: all cores)")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    unc->add_option("--rudder", a->rudder, "turning-circle rudder angle [deg]")
        ->check(Finite & CLI::Range(-90.0, 90.0))
        ->capture_default_str();
    unc->add_option("--speed", a->speed, "approach speed [m/s] (default: the set's reference speed)")->check(Positive);
    unc->add_option("--duration", a->duration, "turning-circle duration [s]")->check(Positive)->capture_default_str();
    unc->add_option("--spread", a->spreads,
                    "a spread of a coefficient, KEY=SIGMA (prime units) or KEY=P% of its value; KEY * for every "
                    "coefficient (the model-form uncertainty no solver reports on itself); repeatable");
    unc->add_option("--coverage-factor", a->coverage, "U_num is taken as k standard uncertainties (95 %: k = 2)")
        ->check(Positive)
        ->capture_default_str();
    unc->add_flag("--no-zigzag", a->noZigzag, "leave out the 20/20 zig-zag");
    unc->add_flag("--no-fit-covariance", a->noFit, "leave out the fits' covariances");
    unc->add_flag("--no-u-num", a->noUNum, "leave out the discretisation uncertainty");
    unc->add_option("--db", a->db, "coefficient database (vehicle TOML; default OUT/manta.db)");
    unc->add_option("--panels", a->panels, "finest panel count (vehicle TOML)")
        ->check(PanelCount)
        ->capture_default_str();
    unc->add_option("--refinement-ratio", a->ratio, "panel-size ratio between the three meshes (vehicle TOML)")
        ->check(CLI::Range(1.1, 2.5))
        ->capture_default_str();
    addWithout(unc, a->without);
    commands.push_back({unc, [a] {
                          pipeline::PropagationOptions o;
                          o.input = a->in;
                          o.outDir = a->out;
                          o.database = a->db;
                          o.panels = a->panels;
                          o.discretisation.ratio = a->ratio;
                          cfd::switchOffCorrections(o.captive, a->without);
                          for (const auto& s : a->spreads)
                            o.distribution.spreads.push_back(coefficients::CoefficientSpread::parse(s, "--spread"));
                          o.distribution.coverageFactor = a->coverage;
                          o.distribution.fitCovariance = !a->noFit;
                          o.distribution.discretisation = !a->noUNum;
                          o.propagation.samples = a->samples;
                          o.propagation.seed = a->seed;
                          o.propagation.threads = a->threads;
                          o.propagation.rudder = a->rudder * kRadPerDeg;
                          o.propagation.zigzag = !a->noZigzag;
                          o.propagation.maneuver.speed = a->speed;
                          o.propagation.maneuver.duration = a->duration;
                          o.messages = consoleMessages();
                          const auto s = pipeline::propagate(o);
                          return Eigen::Index(s.result.run.failures.size()) == s.result.run.outputs.rows() ? 1 : 0;
                        }});
  }
}

}  // namespace manta::app
