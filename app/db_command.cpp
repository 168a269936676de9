// db: look after a coefficient database: check (integrity and what each campaign holds) and
// export (every campaign's runs as captive CSV files, with their settings).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/pipeline/campaign.hpp"
#include "manta/pipeline/uncertainty.hpp"

namespace manta::app {

namespace co = manta::coefficients;
namespace fs = std::filesystem;

void addDatabaseCommand(CLI::App& app, Commands& commands) {
  auto* db = app.add_subcommand("db", "coefficient database: check its integrity and contents, export its runs");
  db->require_subcommand(1);
  {
    auto file = std::make_shared<std::string>();
    auto* check = db->add_subcommand("check", "SQLite integrity check; campaigns with their runs, failures, fits");
    check->add_option("DB", *file, "coefficient database")->required()->check(CLI::ExistingFile);
    commands.push_back({check, [file] {
                          co::Database d(*file);
                          d.checkpoint();
                          const auto s = d.summary();
                          std::cout << fmt::format("{}: integrity {}; {} campaigns\n", *file, s.integrity,
                                                   s.campaigns.size());
                          for (const auto& c : s.campaigns)
                            std::cout << fmt::format(
                                "  campaign {}: {} ({}), {} runs, {} failures, {} fits, since {}\n"
                                "    {}\n",
                                c.id, c.vehicle, c.solver, c.runs, c.failures, c.fits, c.created, c.settings);
                          if (!s.badRuns.empty()) {
                            std::string ids;
                            for (const auto id : s.badRuns) ids += fmt::format("{}{}", ids.empty() ? "" : ", ", id);
                            std::cout << fmt::format(
                                "  {} runs fail their checksum (edited in place or damaged; refused when read): "
                                "ids {}\n",
                                s.badRuns.size(), ids);
                          }
                          return s.integrity == "ok" && s.badRuns.empty() ? 0 : 1;
                        }});
  }
  {
    struct Args {
      std::string file, out;
      std::int64_t campaign = 0;
    };
    auto a = std::make_shared<Args>();
    auto* ex = db->add_subcommand("export", "every campaign's runs as captive CSV (campaign_<id>.csv) and settings");
    ex->add_option("DB", a->file, "coefficient database")->required()->check(CLI::ExistingFile);
    ex->add_option("--out", a->out, "folder for the files")->required();
    ex->add_option("--campaign", a->campaign, "only this campaign (default: all)");
    commands.push_back(
        {ex, [a] {
           co::Database d(a->file);
           int written = 0;
           for (const auto& c : d.summary().campaigns) {
             if (a->campaign != 0 && c.id != a->campaign) continue;
             std::string csv = co::captiveCsvHeader();
             const std::string key = pipeline::CampaignIdentity{c.vehicle, c.geometryHash, c.solver, c.settings}.key();
             for (auto r : d.runs(c.id)) {
               r.solver = c.solver;
               csv += co::captiveCsvRow(r, key);
             }
             const fs::path base = fs::path(a->out) / fmt::format("campaign_{}", c.id);
             manta::writeFileAtomic(base.string() + ".csv", csv);
             manta::writeFileAtomic(base.string() + ".txt",
                                    fmt::format("vehicle: {}\nsolver: {}\nsettings: {}\nruns: {}\ncampaign key: {}\n",
                                                c.vehicle, c.solver, c.settings, c.runs, key));
             std::cout << fmt::format("wrote {}.csv ({} runs of {})\n", base.string(), c.runs, c.vehicle);
             ++written;
           }
           if (a->campaign != 0 && written == 0)
             throw manta::InputError(a->file, "campaigns", fmt::format("no campaign {}", a->campaign));
           return 0;
         }});
  }
  {
    struct Args {
      std::string file, out;
      std::vector<std::int64_t> campaigns;
      double length = 0;
    };
    auto a = std::make_shared<Args>();
    auto* gs = db->add_subcommand(
        "grid-study",
        "discretisation uncertainty from three stored campaigns of one vehicle on systematically refined grids "
        "(OpenFOAM's fine, medium and coarse presets, or three panel meshes): observed order, Richardson "
        "extrapolation and U_num of every common run's loads and every coefficient");
    gs->add_option("DB", a->file, "coefficient database")->required()->check(CLI::ExistingFile);
    gs->add_option("--campaigns", a->campaigns, "the three campaign ids, finest first (manta db check lists them)")
        ->required()
        ->expected(3)
        ->delimiter(',');
    gs->add_option("--length", a->length, "reference length [m] to fit a campaign's runs that has no stored fit")
        ->check(Positive);
    gs->add_option("--out", a->out, "write the study as JSON (manta.discretisation_study)");
    commands.push_back({gs, [a] {
                          co::Database d(a->file);
                          const auto s = pipeline::storedGridStudy(
                              d, {a->campaigns[0], a->campaigns[1], a->campaigns[2]}, a->length, {});
                          std::cout << pipeline::discretisationStudyTable(s, d.latestFit(a->campaigns[0]));
                          int flagged = 0;
                          for (const auto& r : s.runs)
                            for (const auto& g : r.prime) flagged += g.flagged;
                          std::cout << fmt::format(
                              "{} common runs; {} of their {} loads flagged (oscillatory, "
                              "divergent or an implausible order)\n",
                              s.runs.size(), flagged, 6 * s.runs.size());
                          if (!a->out.empty()) {
                            manta::writeFileAtomic(a->out, pipeline::discretisationStudyJson(s));
                            std::cout << "wrote " << a->out << "\n";
                          }
                          return 0;
                        }});
  }
}

}  // namespace manta::app
