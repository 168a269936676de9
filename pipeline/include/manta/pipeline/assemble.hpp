// From fits to a simulator-ready coefficient set, and the fitted coefficients as a table for
// people and as JSON for programs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "manta/cfd/captive.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/coefficients/extraction.hpp"
#include "manta/pipeline/vehicle_properties.hpp"

namespace manta::pipeline {

/// The simulator-ready set of a vehicle on the embedded solver, from its vehicle file alone:
/// the mass properties, propulsion and control limits of the file ([mass], [propulsion],
/// [controls.<kind>]; a base set, if the file names one, fills only what the file lacks, and
/// stated defaults the rest: vehicle_properties.hpp), the fitted coefficients, the solver's
/// added masses, K′p from its steady-roll runs (p′ = ±0.05, centred) and the hull's cross-flow
/// strips by the captive solver's own method — no hydrodynamic coefficient from a base set.
/// `properties` (optional) receives the non-hydrodynamic data with their notes and warnings.
coefficients::CoefficientSet embeddedCoefficientSet(const std::filesystem::path& vehicleFile,
                                                    const cfd::VehicleFile& vehicle,
                                                    const std::vector<coefficients::FittedCoefficient>& fitted,
                                                    cfd::CaptiveSolver& solver, int panels,
                                                    const cfd::PanelCaptiveOptions& options,
                                                    VehicleProperties* properties = nullptr);

/// `set` with the fitted linear terms of further campaigns of the same vehicle file in `db` in place of
/// its own (coefficients::overlayFitted), in the order given: e.g. the panel set with the coefficients
/// an OpenFOAM campaign ran. Each campaign's fit is stored in the database. A campaign that does not
/// exist, is of another vehicle file than `baseCampaign` or holds no runs is an InputError naming
/// `databaseName` and the campaign.
coefficients::CoefficientSet withCampaignFits(const coefficients::CoefficientSet& set, coefficients::Database& db,
                                              const std::vector<std::int64_t>& campaigns, std::int64_t baseCampaign,
                                              const coefficients::ExtractionOptions& options,
                                              const std::string& databaseName);

/// The fitted coefficients as a table (value, standard error, R², points, range; next to a
/// reference set converted to `length` when `referenceSet` is not empty).
std::string fitsTable(const std::vector<coefficients::FittedCoefficient>& fitted,
                      const std::filesystem::path& referenceSet, double length);
/// The fitted coefficients as JSON: {"source", "length_m", "coefficients": [{name, value,
/// stderr, r_squared, points, range, model}]}.
std::string fitsJson(const std::vector<coefficients::FittedCoefficient>& fitted, const std::string& source,
                     double length);

}  // namespace manta::pipeline
