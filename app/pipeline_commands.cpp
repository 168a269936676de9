// run (the whole pipeline on the embedded solver) and report (HTML with figures): thin wrappers
// of pipeline::run and pipeline::makeReport.
#include <fmt/format.h>

#include <iostream>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "manta/common/units.hpp"
#include "manta/pipeline/design.hpp"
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
      std::vector<std::string> compare, compareVehicles, without;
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
    rep->add_option("--compare", a->compare,
                    "further coefficient sets: turning circles overlaid, coefficients side by side with the set and "
                    "the reference")
        ->check(CLI::ExistingFile);
    rep->add_option("--compare-vehicle", a->compareVehicles,
                    "vehicle files drawn over the input vehicle's three views (e.g. a design's start)")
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
                          for (const auto& c : a->compareVehicles) o.compareVehicles.emplace_back(c);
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
  {
    struct Args {
      std::string vehicle, spec, out;
      int panels = 4000, sweep = 7, tradeoff = 4, outer = 30, inner = 25;
      double tolerance = 1e-4, step = 1e-3;
      bool noPlots = false, report = false;
      std::vector<std::string> without;
    };
    auto a = std::make_shared<Args>();
    auto* des = app.add_subcommand(
        "design",
        "appendage sizing: the parameters of a design file that meet its requirements at the least cost "
        "(the embedded pipeline inside an augmented-Lagrangian optimiser, Ceres)");
    des->add_option("VEHICLE", a->vehicle, "starting vehicle TOML file")->required()->check(CLI::ExistingFile);
    des->add_option("--spec", a->spec,
                    "design file (TOML: [[parameter]], [[requirement]], [objective]; docs/design.md)")
        ->required()
        ->check(CLI::ExistingFile);
    des->add_option("--out", a->out,
                    "output folder: design.toml, set.json, requirements.csv, history.csv, sweep.csv, "
                    "tradeoff.csv, summary.json, PNGs")
        ->required();
    des->add_option("--panels", a->panels, "target panel count of every evaluation (0: the file's [mesh])")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    des->add_option("--tolerance", a->tolerance, "largest relative violation of a requirement accepted as met")
        ->check(CLI::Range(1e-9, 0.1))
        ->capture_default_str();
    des->add_option("--step", a->step, "forward-difference step, a fraction of each parameter's range")
        ->check(CLI::Range(1e-6, 0.05))
        ->capture_default_str();
    des->add_option("--outer", a->outer, "SQP iterations (cap)")->check(CLI::Range(1, 100))->capture_default_str();
    des->add_option("--inner", a->inner, "Ceres iterations per model subproblem (cap, ×4)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    des->add_option("--sweep", a->sweep, "sweep points per parameter through the optimum (0: none)")
        ->check(CLI::Range(0, 100))
        ->capture_default_str();
    des->add_option("--tradeoff", a->tradeoff, "re-solves with the most binding bound moved (0: none)")
        ->check(CLI::Range(0, 50))
        ->capture_default_str();
    des->add_flag("--no-plots", a->noPlots, "write the CSV/JSON only");
    des->add_flag("--report", a->report,
                  "also manta report the designed vehicle into OUT/report against the start (turns, stability, "
                  "coefficients)");
    addWithout(des, a->without);
    commands.push_back({des, [a] {
                          pipeline::DesignOptions o;
                          o.vehicleFile = a->vehicle;
                          o.outDir = a->out;
                          o.spec = pipeline::readDesignSpec(a->spec);
                          o.panels = a->panels;
                          o.feasibilityTolerance = a->tolerance;
                          o.relativeStep = a->step;
                          o.maxOuterIterations = a->outer;
                          o.maxInnerIterations = a->inner;
                          o.sweepPoints = a->sweep == 1 ? 2 : a->sweep;
                          o.tradeoffPoints = a->tradeoff;
                          o.plots = !a->noPlots;
                          o.report = a->report;
                          cfd::switchOffCorrections(o.captive, a->without);
                          o.messages = consoleMessages();
                          const auto s = pipeline::runDesign(o);
                          std::string table = fmt::format("{:<44} {:>12} {:>12} {:>10} {:>7}\n", "requirement", "start",
                                                          "optimum", "margin", "active");
                          for (std::size_t i = 0; i < o.spec.requirements.size(); ++i) {
                            const auto& r = o.spec.requirements[i];
                            const double v = s.optimum.values[i];
                            double m = std::numeric_limits<double>::infinity();
                            if (r.min) m = std::min(m, v - *r.min);
                            if (r.max) m = std::min(m, *r.max - v);
                            table += fmt::format("{:<44} {:>12.5g} {:>12.5g} {:>10.3g} {:>7}\n", r.label,
                                                 s.start.values[i], v, m, s.active[i] ? "ACTIVE" : "");
                          }
                          for (std::size_t i = 0; i < o.spec.reported.size(); ++i)
                            table += fmt::format("{:<44} {:>12.5g} {:>12.5g}\n", o.spec.reported[i].label,
                                                 s.start.reported[i], s.optimum.reported[i]);
                          for (std::size_t i = 0; i < o.spec.parameters.size(); ++i)
                            table += fmt::format("parameter {:<34} {:>12.5g} {:>12.5g}\n", o.spec.parameters[i].name,
                                                 s.start.x[i], s.optimum.x[i]);
                          table +=
                              fmt::format("objective {:<34} {:>12.6g} {:>12.6g}\n",
                                          o.spec.objective.kind == pipeline::DesignObjective::Kind::Minimize
                                              ? o.spec.objective.quantity.label
                                              : "margin of requirement " + std::to_string(o.spec.objective.requirement),
                                          s.start.objective, s.optimum.objective);
                          std::cout << table
                                    << fmt::format(
                                           "{}; {} evaluations ({} served again), {} outer iterations, {:.1f} s; "
                                           "wrote {} and {}\n",
                                           s.message, s.evaluations, s.served, s.outerIterations, s.wallTime,
                                           s.vehicleFile.string(), s.setFile.string());
                          return s.feasible ? 0 : 2;
                        }});
  }
}

}  // namespace manta::app
