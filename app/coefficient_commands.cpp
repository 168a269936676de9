// convert, compare and fit (coefficient sets and force tables) and coefficients (a set from the
// captive runs stored in the database).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/coefficients/conversions.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/pipeline/assemble.hpp"
#include "manta/pipeline/campaign.hpp"

namespace manta::app {

namespace co = manta::coefficients;

namespace {

void addConvert(CLI::App& app, Commands& commands) {
  struct Args {
    std::string set, out, lengthName = "L";
    double length = 0, origin = NAN;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("convert", "express a coefficient set on another reference length and/or origin");
  sub->add_option("SET", a->set, "coefficient-set JSON file")->required()->check(CLI::ExistingFile);
  sub->add_option("--length", a->length, "new reference length [m]")->check(Positive);
  sub->add_option("--length-name", a->lengthName, "label of the new length (L_OA, L_BP, ...)");
  sub->add_option("--origin", a->origin, "new moment origin, distance aft of the nose [m]")->check(Finite);
  sub->add_option("--out", a->out, "output JSON file")->required();
  commands.push_back({sub, [a] {
                        co::CoefficientSet s = co::readCoefficientSet(a->set);
                        if (!std::isnan(a->origin)) s = co::withOrigin(s, a->origin);
                        if (a->length > 0) s = co::withReferenceLength(s, a->length, a->lengthName);
                        co::writeCoefficientSet(s, a->out);
                        std::cout << fmt::format("wrote {}: L = {} m ({}), origin {} m aft of the nose\n", a->out,
                                                 s.reference.length, s.reference.lengthName,
                                                 s.reference.originAftOfNose);
                        return 0;
                      }});
}

void addCompare(CLI::App& app, Commands& commands) {
  struct Args {
    std::string set, reference;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("compare", "two coefficient sets side by side, on the first one's length and origin");
  sub->add_option("SET", a->set, "coefficient-set JSON file")->required()->check(CLI::ExistingFile);
  sub->add_option("REFERENCE", a->reference, "coefficient-set JSON file to compare with")
      ->required()
      ->check(CLI::ExistingFile);
  commands.push_back({sub, [a] {
                        const co::CoefficientSet s = co::readCoefficientSet(a->set);
                        // Same system first: the reference moves to the set's origin, then to its length.
                        const co::CoefficientSet b =
                            co::onReference(co::readCoefficientSet(a->reference), s.reference.length,
                                            s.reference.lengthName, s.reference.originAftOfNose);
                        std::cout << fmt::format("{} against {}, both on L = {} m ({}), origin {} m aft of the nose\n",
                                                 a->set, a->reference, s.reference.length, s.reference.lengthName,
                                                 s.reference.originAftOfNose);
                        std::cout << fmt::format("{:>10} {:>13} {:>13} {:>10}\n", "coef", "set", "reference", "diff");
                        for (const auto& [key, c] : s.coefficients) {
                          if (!b.has(key)) continue;
                          const double r = b.coefficients.at(key).value;
                          const std::string diff =
                              r != 0 ? fmt::format("{:+.1f} %", 100 * (c.value - r) / std::abs(r)) : "-";
                          std::cout << fmt::format("{:>10} {:>13.6g} {:>13.6g} {:>10}\n", key, c.value, r, diff);
                        }
                        std::cout << "diff = (set - reference) / |reference|\n";
                        return 0;
                      }});
}

void addFit(CLI::App& app, Commands& commands) {
  struct Args {
    std::string csv, reference, json, form = "odd-quadratic";
    double length = 0;
    bool robust = false, joint = false;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("fit", "fit coefficients (Ceres, with standard errors) to a captive-test force table");
  sub->add_option("FORCES", a->csv, "captive-test CSV (manta captive's captive.csv, or measured data in its columns)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--length", a->length, "reference length L of the table's prime system [m]")
      ->required()
      ->check(Positive);
  sub->add_option("--reference", a->reference, "coefficient set to compare with (converted to --length)")
      ->check(CLI::ExistingFile);
  sub->add_flag("--robust", a->robust, "Huber loss (for noisy data: OpenFOAM runs, tank data)");
  sub->add_option("--form", a->form, "nonlinear term: odd-quadratic (x|x|, Feldman) or cubic (x^3)")
      ->check(CLI::IsMember({"odd-quadratic", "cubic"}));
  sub->add_flag("--joint", a->joint, "also fit each of Y, N, Z, M jointly over all its tests (sparse Cholesky)");
  sub->add_option("--json", a->json, "write the fitted coefficients (JSON)");
  commands.push_back({sub, [a] {
                        co::ExtractionOptions o;
                        o.length = a->length;
                        if (a->form == "cubic") o.nonlinear = co::ExtractionOptions::Nonlinear::Cubic;
                        if (a->robust) {
                          o.fit.loss = co::FitOptions::Loss::Huber;
                          o.fit.lossScale = 1e-4;  // prime forces: residuals above 1e-4 count linearly
                        }
                        const auto table = co::readCaptiveCsv(a->csv);
                        const auto fitted = co::extractCoefficients(table, o);
                        std::cout << fmt::format("{}: {} runs, L = {} m; fits by Ceres ({} loss)\n", a->csv,
                                                 table.runs.size(), a->length, a->robust ? "Huber" : "squared");
                        std::cout << pipeline::fitsTable(fitted, a->reference, a->length);
                        if (!a->json.empty())
                          manta::writeFileAtomic(a->json, pipeline::fitsJson(fitted, a->csv, a->length));
                        if (a->joint) {
                          std::vector<co::FittedCoefficient> joint;
                          for (char e : {'Y', 'N', 'Z', 'M'}) {
                            const auto j = co::jointFit(table, e, o);
                            joint.insert(joint.end(), j.begin(), j.end());
                          }
                          std::cout << "joint fits, one problem per equation over all its tests (SuiteSparse "
                                       "CHOLMOD):\n";
                          std::cout << pipeline::fitsTable(joint, a->reference, a->length);
                        }
                        return 0;
                      }});
}

void addCoefficients(CLI::App& app, Commands& commands) {
  struct Args {
    std::string vehicle, db, out;
    int panels = 0;
    std::vector<std::string> without;
    std::string deflection = "linearised", wake = "body";
    std::vector<std::int64_t> campaigns;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "coefficients", "export a simulator-ready coefficient set from the captive runs stored in the database");
  sub->add_option("VEHICLE", a->vehicle, "vehicle TOML file (mass, propulsion, limits: docs/vehicle_file.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--db", a->db, "coefficient database with the runs (manta captive --db / manta run)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", a->out, "coefficient-set JSON file to write")->required();
  sub->add_option("--panels", a->panels,
                  "panel count the runs were made with (default: the file's [mesh], as manta captive)")
      ->check(PanelCount);
  addWithout(sub, a->without);
  sub->add_option("--deflection", a->deflection,
                  "control deflections the runs were made with (manta captive --deflection)")
      ->check(CLI::IsMember(enumNames(cfd::kDeflectionModelNames)));
  sub->add_option("--wake", a->wake, "trailing-edge wakes the runs were made with (manta captive --wake)")
      ->check(CLI::IsMember(enumNames(cfd::kWakeModelNames)));
  sub->add_option("--campaign", a->campaigns,
                  "further campaigns of the same vehicle in the database (e.g. OpenFOAM runs, manta db check lists "
                  "them): their fitted linear terms replace the panel solver's, in the order given")
      ->check(CLI::PositiveNumber);
  commands.push_back(
      {sub, [a] {
         const cfd::VehicleFile vf = cfd::readVehicleFile(a->vehicle);
         pipeline::requireUndeflected(a->vehicle, vf);
         cfd::PanelCaptiveOptions opt;
         opt.mesh = a->panels > 0 ? cfd::MeshOptions::forPanelCount(vf.vehicle, a->panels) : vf.mesh;
         cfd::switchOffCorrections(opt, a->without);
         opt.deflection = *enumFromName(cfd::kDeflectionModelNames, a->deflection);
         opt.wake = *enumFromName(cfd::kWakeModelNames, a->wake);
         co::Database db(a->db);
         const auto store =
             pipeline::captiveStore(&db, pipeline::panelIdentity(pipeline::vehicleFingerprint(a->vehicle), vf, opt));
         const auto campaign = store.campaign;
         const co::CaptiveTable table{a->db, db.runs(campaign), {}};
         if (table.runs.empty())
           throw manta::InputError(
               a->db, "runs",
               "no runs of " + a->vehicle + " with these solver settings (--panels " +
                   (a->panels > 0 ? std::to_string(a->panels) : std::string("of the file's [mesh]")) +
                   "); run manta captive --db or manta run first");
         co::ExtractionOptions eo;
         eo.length = vf.reference.length;
         const auto fitted = co::extractCoefficients(table, eo);
         const auto fitId = db.insertFit(campaign, fitted, "manta coefficients: seed extraction rules");
         // Added masses (and the steady-roll runs) from the database when stored there.
         auto solver = pipeline::storedSolver(cfd::makePanelCaptiveSolver(vf.vehicle, opt, vf.reference), store);
         const int panels = solver->size();
         co::CoefficientSet set = pipeline::embeddedCoefficientSet(a->vehicle, vf, fitted, *solver, panels, opt);
         if (!a->campaigns.empty()) set = pipeline::withCampaignFits(set, db, a->campaigns, campaign, eo, a->db);
         co::writeCoefficientSet(set, a->out);
         std::cout << fmt::format("wrote {}: {} runs of campaign {} fitted (fit {}), added masses from {} panels\n",
                                  a->out, table.runs.size(), campaign, fitId, panels);
         return 0;
       }});
}

}  // namespace

void addCoefficientCommands(CLI::App& app, Commands& commands) {
  addConvert(app, commands);
  addCompare(app, commands);
  addFit(app, commands);
  addCoefficients(app, commands);
}

}  // namespace manta::app
