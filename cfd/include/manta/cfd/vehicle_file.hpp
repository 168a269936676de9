// The vehicle description file (TOML): hull, appendages, control deflections, mesh.
// Errors name the file, the key and the reason (manta::InputError).
#pragma once

#include <filesystem>

#include "manta/cfd/captive.hpp"
#include "manta/cfd/mesh.hpp"

namespace manta::cfd {

struct VehicleFile {
  Vehicle vehicle;
  MeshOptions mesh;
  CaptiveReference reference;  ///< [reference]: rho, nu, length, origin_aft_of_nose
  /// [simulation]: what `manta run` needs beyond the hydrodynamics.
  struct Simulation {
    std::filesystem::path baseSet;       ///< coefficient set with mass properties, propulsion, control limits
    std::filesystem::path referenceSet;  ///< coefficient set to compare the fits with (optional)
    double speed = 0;                    ///< approach speed [m/s] (0: the base set's reference speed)
    double rudderDeg = 20;               ///< turning-circle rudder angle [deg]
    double duration = 600;               ///< turning-circle duration after execute [s]
  } simulation;
};

VehicleFile readVehicleFile(const std::filesystem::path& file);
/// The same from the text of a vehicle file; `file` names it in messages and is where relative
/// paths (base_set, reference_set) are resolved from, as if the text were that file.
VehicleFile parseVehicleFile(const std::string& text, const std::filesystem::path& file);

/// A captive-test matrix written by the user (TOML): one [[run]] table per sweep,
///   [[run]]
///   test = "drift"          # straight | drift | incidence | arm_yaw | arm_pitch | rudder | stern_planes
///   speed = 3.0             # [m/s], a number or an array (one run per value)
///   drift_deg = [-4, 0, 4]  # the swept quantity of the test, a number or an array:
///                           # drift_deg, incidence_deg, arm_radius_m (< 0: the other sense of
///                           # rotation), rudder_deg, stern_planes_deg
///   rudder_deg = 10         # any other of drift_deg, incidence_deg, rudder_deg, stern_planes_deg,
///                           # bow_planes_deg: combined with it (every combination is one run; the
///                           # swept key varies fastest). Combined runs enter the joint fits only.
/// Errors name the file, the run and the key (InputError).
std::vector<CaptiveCondition> readCaptiveMatrix(const std::filesystem::path& file);

}  // namespace manta::cfd
