// Campaigns: which stored runs a computation may reuse. A campaign is a vehicle file's text
// (geometry, reference) and the solver with every setting that changes a result, the key built
// from the option structs themselves (their forEachSetting), so a database never serves runs
// that were made with other settings.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "manta/cfd/captive.hpp"
#include "manta/cfd/openfoam.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/coefficients/database.hpp"

namespace manta::pipeline {

/// The settings key of the embedded solver: "panel; name=value …" over every setting of the
/// options (mesh included) and the reference.
std::string campaignSettings(const cfd::PanelCaptiveOptions& options, const cfd::CaptiveReference& reference);
/// The settings key of the OpenFOAM back end (its grid preset, solver settings, the STL's panel
/// count and the reference).
std::string campaignSettings(const cfd::OpenFoamOptions& options, int stlPanels,
                             const cfd::CaptiveReference& reference);

/// Fingerprint of a vehicle file's text (geometry and reference), which identifies a campaign.
std::string vehicleFingerprint(const std::filesystem::path& vehicleFile);

/// Who a batch's runs belong to: the vehicle, its file's fingerprint, the solver and its settings.
struct CampaignIdentity {
  std::string vehicle, geometryHash, solver, settings;
  /// 16 hex digits identifying the campaign without a database: written into captive.csv and
  /// into every OpenFOAM case, so that files of two campaigns are never mixed.
  std::string key() const;
};
CampaignIdentity panelIdentity(const std::string& geometryHash, const cfd::VehicleFile& vehicle,
                               const cfd::PanelCaptiveOptions& options);
CampaignIdentity foamIdentity(const std::string& geometryHash, const cfd::VehicleFile& vehicle,
                              const cfd::OpenFoamOptions& options, int stlPanels);
/// The store of a batch: the campaign in `db` (created if new; no database: campaign 0) and its key.
cfd::CaptiveStore captiveStore(coefficients::Database* db, const CampaignIdentity& identity);

/// A solver in front of `solver` that serves from the store's database what it holds: runs
/// (found by condition, otherwise computed and stored), the added masses and the solver size
/// (stored on first use). A pipeline whose runs are all stored then never builds the influence
/// matrix. Without a database it is `solver` itself.
std::unique_ptr<cfd::CaptiveSolver> storedSolver(std::unique_ptr<cfd::CaptiveSolver> solver,
                                                 const cfd::CaptiveStore& store);

/// Captive runs set every control deflection themselves (the test matrix's rudder_deg,
/// stern_planes_deg, bow_planes_deg, which may be combined with drift or incidence); a deflection
/// written in the vehicle file's [controls] would be silently replaced, so it is refused
/// (InputError naming the file and the key).
void requireUndeflected(const std::filesystem::path& vehicleFile, const cfd::VehicleFile& vehicle);

}  // namespace manta::pipeline
