// captive: a virtual captive-test matrix on the embedded panel solver or OpenFOAM, with the
// coefficient database (runs stored as they finish, finished runs reused), the added masses and,
// on request, the fits.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "manta/cfd/openfoam.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/common/process.hpp"
#include "manta/pipeline/assemble.hpp"
#include "manta/pipeline/campaign.hpp"

namespace manta::app {

namespace co = manta::coefficients;
namespace fs = std::filesystem;

namespace {

struct Args {
  std::string file, out, db, matrix, reference;
  int panels = 0;
  std::string deflection = "linearised", wake = "body";
  std::vector<std::string> without;
  bool fit = false;
  std::string solver = "panel", foamMesh = "coarse", work;
  int np = 1, iterations = 800, stlPanels = 16000, window = 200;
  bool prepare = false, collect = false, laminar = false, wholeMesh = false;
  std::string stop = "forces";
  double residual = 1e-5, forceBand = 0.05, gridRatio = 1;
};

std::string addedMassJson(const Eigen::Matrix<double, 6, 6>& M, const Eigen::Matrix<double, 6, 6>& P,
                          const cfd::CaptiveReference& ref, int panels) {
  const char* dof[6] = {"u", "v", "w", "p", "q", "r"};
  nlohmann::json j;
  j["rho_kg_m3"] = ref.rho;
  j["length_m"] = ref.length;
  j["origin_aft_of_nose_m"] = ref.originAftOfNose;
  j["panels"] = panels;
  j["note"] =
      "m_ij about the origin in body axes; prime = m_ij / (rho/2 L^(3+[i>=3]+[j>=3])); "
      "force coefficient X_i' of acceleration j' is -prime(i, j)";
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) {
      j["SI"][dof[i]][dof[k]] = M(i, k);
      j["prime"][dof[i]][dof[k]] = P(i, k);
    }
  return j.dump(2) + "\n";
}

int runCaptive(const Args& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const cfd::VehicleFile vf = cfd::readVehicleFile(a.file);
  pipeline::requireUndeflected(a.file, vf);
  cfd::PanelCaptiveOptions opt;
  opt.mesh = a.panels > 0 ? cfd::MeshOptions::forPanelCount(vf.vehicle, a.panels) : vf.mesh;
  opt.deflection = *enumFromName(cfd::kDeflectionModelNames, a.deflection);
  opt.wake = *enumFromName(cfd::kWakeModelNames, a.wake);
  cfd::switchOffCorrections(opt, a.without);
  const bool foam = a.solver == "openfoam";
  if (!foam && (a.prepare || a.collect))
    throw std::invalid_argument("--prepare-only and --collect need --solver openfoam");
  if (a.prepare && a.collect) throw std::invalid_argument("--prepare-only and --collect exclude each other");
  cfd::OpenFoamOptions fo;
  if (foam) {
    fo.mesh = cfd::scaledFoamMesh(cfd::foamMeshPreset(a.foamMesh), a.gridRatio);
    fo.processes = a.np;
    fo.iterations = a.iterations;
    fo.window = std::min(a.window, std::max(2, a.iterations / 4));
    fo.forceBand = a.forceBand;
    fo.residualTolerance = a.residual;
    fo.mirror = !a.wholeMesh;
    for (int k = 0; k < 4; ++k)
      if (a.stop == cfd::kFoamStopNames[k]) fo.stop = static_cast<cfd::OpenFoamOptions::Stop>(k);
    fo.turbulent = !a.laminar;
    fo.workDir = !a.work.empty()  ? fs::path(a.work)
                 : !a.out.empty() ? fs::path(a.out) / "openfoam"
                                  : fs::path("openfoam") / fs::path(a.file).stem();
    fo.mode = a.prepare   ? cfd::OpenFoamOptions::Mode::Prepare
              : a.collect ? cfd::OpenFoamOptions::Mode::Collect
                          : cfd::OpenFoamOptions::Mode::Run;
    if (!a.prepare && !manta::onPath("simpleFoam"))
      throw std::runtime_error(
          "--solver openfoam: simpleFoam not found (install Debian's openfoam package: bash scripts/setup.sh)");
  }
  const auto identity = foam ? pipeline::foamIdentity(pipeline::vehicleFingerprint(a.file), vf, fo, a.stlPanels)
                             : pipeline::panelIdentity(pipeline::vehicleFingerprint(a.file), vf, opt);
  fo.campaignKey = identity.key();
  const cfd::MeshOptions stlMesh = cfd::MeshOptions::forPanelCount(vf.vehicle, a.stlPanels);
  std::unique_ptr<co::Database> db;
  if (!a.db.empty()) db = std::make_unique<co::Database>(a.db);
  const cfd::CaptiveStore store = pipeline::captiveStore(db.get(), identity);
  // With a database the added masses are stored with the campaign and served from it.
  auto solver = pipeline::storedSolver(foam ? cfd::makeOpenFoamCaptiveSolver(vf.vehicle, stlMesh, fo, vf.reference)
                                            : cfd::makePanelCaptiveSolver(vf.vehicle, opt, vf.reference),
                                       store);
  // Default: the embedded matrix (the seed's plus slow arms) for the panel solver, the seed's
  // Table 2 for OpenFOAM (each arm run is a RANS case); data/matrices/seed.toml is the seed's.
  const auto matrix = !a.matrix.empty() ? cfd::readCaptiveMatrix(a.matrix)
                      : foam            ? cfd::seedMatrix()
                                        : cfd::embeddedMatrix(vf.reference.length, cfd::captiveTestSpeed(vf));
  std::cout << fmt::format("{}: {} captive tests ({} solver), L = {} m, origin {} m aft of the nose\n", vf.vehicle.name,
                           matrix.size(), solver->name(), vf.reference.length, vf.reference.originAftOfNose);
  if (foam) cfd::writeFoamCampaignScripts(fo, matrix);
  const auto batch = cfd::runMatrix(*solver, matrix, a.out.empty() ? fs::path() : fs::path(a.out) / "captive.csv",
                                    store, consoleMessages());
  const auto& results = batch.runs;
  if (db)
    std::cout << fmt::format("database {}: campaign {}, {} runs served from the database, {} computed\n", a.db,
                             store.campaign, batch.served, batch.computed);
  if (a.prepare) {
    std::cout << fmt::format("{} cases prepared in {} (bash {}/Allrun NP runs them all; see its README)\n",
                             batch.pending(), fo.workDir.string(), fo.workDir.string());
    return 0;
  }
  if (batch.pending() > 0)
    std::cout << fmt::format("{} runs not finished yet (no result in {}); collect again when they are\n",
                             batch.pending(), fo.workDir.string());
  for (const auto& f : batch.failures)
    if (!f.pending) std::cerr << "manta: run failed: " << f.what() << "\n";
  std::cout << co::captiveCsvHeader();
  for (const auto& r : results) std::cout << co::captiveCsvRow(r, store.key);
  if (!results.empty() && !results.front().notes.empty()) std::cout << "note: " << results.front().notes << "\n";
  if (const auto M = solver->addedMass()) {
    const auto P = cfd::addedMassPrime(*M, vf.reference.rho, vf.reference.length);
    std::cout << fmt::format(
        "added mass (prime, L = {} m): Xudot' = {:.6f}, Yvdot' = {:.6f}, Zwdot' = {:.6f}, Kpdot' = {:.3e}, "
        "Mqdot' = {:.6f}, Nrdot' = {:.6f}, Yrdot' = {:.6f}, Nvdot' = {:.6f}, Zqdot' = {:.6f}, Mwdot' = {:.6f}\n",
        vf.reference.length, -P(0, 0), -P(1, 1), -P(2, 2), -P(3, 3), -P(4, 4), -P(5, 5), -P(1, 5), -P(5, 1), -P(2, 4),
        -P(4, 2));
    if (!a.out.empty())
      manta::writeFileAtomic(fs::path(a.out) / "added_mass.json",
                             addedMassJson(*M, P, vf.reference, results.empty() ? 0 : results.front().panels));
  }
  if (a.fit) {
    co::ExtractionOptions eo;
    eo.length = vf.reference.length;
    const auto fitted = co::extractCoefficients(batch.table(a.file), eo);
    std::cout << fmt::format("fits by Ceres on L = {} m, origin {} m aft of the nose:\n", vf.reference.length,
                             vf.reference.originAftOfNose);
    std::cout << pipeline::fitsTable(fitted, a.reference, vf.reference.length);
    if (!a.out.empty())
      manta::writeFileAtomic(fs::path(a.out) / "coefficients.json",
                             pipeline::fitsJson(fitted, a.file, vf.reference.length));
    if (db) {
      const auto id = db->insertFit(store.campaign, fitted, "seed extraction rules (coefficients/extraction.hpp)");
      std::cout << fmt::format("fit {} stored in {} (campaign {}, {} runs)\n", id, a.db, store.campaign,
                               results.size());
    }
  }
  std::cout << fmt::format("{} runs in {:.2f} s wall\n", results.size(),
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (batch.failed() > 0) {
    std::cerr << fmt::format("manta: {} of {} runs failed (recorded in the database with their log tails)\n",
                             batch.failed(), matrix.size());
    return 1;
  }
  return 0;
}

}  // namespace

void addCaptiveCommand(CLI::App& app, Commands& commands) {
  auto a = std::make_shared<Args>();
  auto* cap = app.add_subcommand("captive", "virtual captive tests (seed matrix): embedded panel solver or OpenFOAM");
  cap->add_option("VEHICLE", a->file, "vehicle TOML file")->required()->check(CLI::ExistingFile);
  cap->add_option("--panels", a->panels, "target panel count (default: the file's [mesh])")->check(PanelCount);
  cap->add_option("--out", a->out, "folder for captive.csv (rows written as they finish) and added_mass.json");
  cap->add_option("--deflection", a->deflection,
                  "control deflections: linearised (turned normals, one matrix) or geometry (re-meshed)")
      ->check(CLI::IsMember(enumNames(cfd::kDeflectionModelNames)));
  cap->add_option("--wake", a->wake,
                  "trailing-edge wakes: body (straight aft, planar; default) or onset (along each run's onset flow)")
      ->check(CLI::IsMember(enumNames(cfd::kWakeModelNames)));
  cap->add_option("--db", a->db, "coefficient database (SQLite): runs stored as they finish, finished runs reused");
  addWithout(cap, a->without);
  cap->add_option("--matrix", a->matrix, "test matrix (TOML, [[run]] tables; default: the seed's Table 2)")
      ->check(CLI::ExistingFile);
  cap->add_flag("--fit", a->fit, "fit the coefficients (Ceres) and store the fit in the database");
  cap->add_option("--reference", a->reference, "coefficient set to compare the fit with")->check(CLI::ExistingFile);
  cap->add_option("--solver", a->solver, "panel (embedded, default) or openfoam (RANS, simpleFoam k-omega SST)")
      ->check(CLI::IsMember({"panel", "openfoam"}));
  cap->add_option("--mesh", a->foamMesh, "openfoam mesh preset: coarse (<= 300 k cells), medium, fine (cluster)")
      ->check(CLI::IsMember({"coarse", "medium", "fine"}));
  cap->add_option("--grid-ratio", a->gridRatio,
                  "openfoam: every cell of the preset divided by this ratio (a grid family for manta db grid-study: "
                  "e.g. 1, 1.414, 2)")
      ->check(CLI::Range(0.25, 4.0))
      ->capture_default_str();
  cap->add_option("--np", a->np, "openfoam: MPI ranks per case")->check(CLI::PositiveNumber);
  cap->add_option("--iterations", a->iterations, "openfoam: SIMPLE iterations per run (the cap with --stop)")
      ->check(CLI::Range(10, 1000000));
  cap->add_option("--stop", a->stop,
                  "openfoam: stop a run before the cap on its force history (band over the window), its residuals, "
                  "either, or never (iterations)")
      ->check(CLI::IsMember({"forces", "residuals", "either", "iterations"}))
      ->capture_default_str();
  cap->add_option("--window", a->window, "openfoam: trailing window of the force history [iterations]")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  cap->add_option("--force-band", a->forceBand,
                  "openfoam: converged when every load's band (max - min) over the window is within this fraction of "
                  "its mean")
      ->check(CLI::Range(1e-9, 1.0))
      ->capture_default_str();
  cap->add_option("--residual", a->residual, "openfoam: initial-residual tolerance of --stop residuals|either")
      ->check(CLI::Range(1e-15, 1.0))
      ->capture_default_str();
  cap->add_flag("--whole-mesh", a->wholeMesh,
                "openfoam: mesh the whole domain even where the vehicle is port-starboard symmetric (default: "
                "mesh the half and mirror it)");
  cap->add_option("--stl-panels", a->stlPanels, "openfoam: panels of the vehicle STL given to snappyHexMesh")
      ->check(CLI::Range(50, 2000000));
  cap->add_option("--work", a->work, "openfoam: campaign folder for the cases (default: <out>/openfoam)");
  cap->add_flag("--laminar", a->laminar, "openfoam: laminar flow (no turbulence model)");
  cap->add_flag("--prepare-only", a->prepare, "openfoam: write the cases and their Allrun scripts, run nothing");
  cap->add_flag("--collect", a->collect, "openfoam: read the forces of finished cases into the database, run nothing");
  commands.push_back({cap, [a] { return runCaptive(*a); }});
}

}  // namespace manta::app
