// One description of a captive-test run, shared by every stage that touches one: the solvers
// (cfd) produce it, the coefficient database stores it, the fits read it, and the captive CSV
// carries it between programs. Adding a test kind means adding it to CaptiveTest (with its
// name below), then to the solvers that implement it and, if it is fitted, to extraction.cpp.
//
// Conditions follow the seed method (shared/seed/method.md): straight tow at speed U,
// oblique tow in drift β (v = −U sin β, so v' = −β) and incidence α (w = U sin α),
// rotating arm in yaw or pitch at radius R (r = U/R or q = U/R, the body origin on the
// arm), and control deflections. Forces and moments are in body axes about the vehicle's
// moment origin; nondimensional forms divide by ½ρU²L² and ½ρU²L³.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace manta::coefficients {

/// The kind of a captive test: which motion variable its sweep moves.
enum class CaptiveTest {
  Straight,     ///< straight tow at speed U
  Drift,        ///< oblique tow in drift β
  Incidence,    ///< oblique tow in incidence α
  ArmYaw,       ///< rotating arm in yaw, r = U/R
  ArmPitch,     ///< rotating arm in pitch, q = U/R
  Rudder,       ///< rudder deflection δr
  SternPlanes,  ///< stern-plane deflection δs
  /// Steady roll about the body's x axis at p = U/R (p′ = L/R); the pipeline uses it for K′p
  /// (not a test of the matrices or fits).
  Roll,
};

/// Every test kind, in the order above.
inline constexpr CaptiveTest kCaptiveTests[] = {CaptiveTest::Straight,    CaptiveTest::Drift,    CaptiveTest::Incidence,
                                                CaptiveTest::ArmYaw,      CaptiveTest::ArmPitch, CaptiveTest::Rudder,
                                                CaptiveTest::SternPlanes, CaptiveTest::Roll};

/// The name of a test kind in files, the database and on the command line: straight, drift,
/// incidence, arm_yaw, arm_pitch, rudder, stern_planes, roll.
std::string_view toString(CaptiveTest test);
/// The test kind of a name, or nullopt for an unknown one.
std::optional<CaptiveTest> captiveTestFromString(std::string_view name);
/// The key (test-matrix file and captive CSV) of the variable a test sweeps: drift_deg,
/// incidence_deg, arm_radius_m, rudder_deg, stern_planes_deg; empty for the straight tow.
std::string_view sweptKey(CaptiveTest test);
/// "straight, drift, …": the names for error messages.
std::string captiveTestNames();

/// The condition of one run (all angles in radians, lengths in metres, speed in m/s).
struct CaptiveCondition {
  CaptiveTest test = CaptiveTest::Straight;
  double speed = 1;      ///< U, speed of the body origin [m/s]
  double drift = 0;      ///< β [rad]
  double incidence = 0;  ///< α [rad]
  double armRadius = 0;  ///< R [m], 0 = no rotation; R < 0: the other sense (r, q = U/R < 0)
  double rudder = 0, sternPlanes = 0, bowPlanes = 0;  ///< deflections [rad], spec §1.2 signs
  /// Body-origin velocity (u, v, w) [m/s] and rotation (p, q, r) [rad/s] of this condition.
  Eigen::Vector3d velocity() const;
  Eigen::Vector3d rotation() const;
};

/// One run: its condition, its loads and how it was obtained. From a measured table only the
/// condition and the prime loads may be known (the other fields stay at their defaults).
struct CaptiveRun {
  CaptiveCondition condition;
  Eigen::Matrix<double, 6, 1> loads = Eigen::Matrix<double, 6, 1>::Zero();  ///< X Y Z [N], K M N [N m]
  Eigen::Matrix<double, 6, 1> prime = Eigen::Matrix<double, 6, 1>::Zero();  ///< X′ … N′ (½ρU²L², ½ρU²L³)
  int panels = 0;                                                           ///< solver size (panels or cells)
  double wallTime = 0;                                                      ///< [s]
  std::string solver;
  std::string notes;
};

/// A set of runs (a captive CSV, a batch, a campaign of the database) and where it came from.
struct CaptiveTable {
  std::string source;  ///< file or solver name, for messages and provenance
  std::vector<CaptiveRun> runs;
  std::string campaign;  ///< the campaign key of a manta captive CSV (empty: not recorded)
};

/// The captive CSV: header and one row per run (angles in degrees; the columns test, speed_m_s,
/// drift_deg, incidence_deg, arm_radius_m, rudder_deg, stern_planes_deg, bow_planes_deg,
/// X_N … N_Nm, Xp … Np, panels, wall_time_s, solver, campaign). `campaign` is the key of the
/// vehicle file and solver settings the run belongs to (pipeline/campaign.hpp), so that a file
/// never silently mixes campaigns.
std::string captiveCsvHeader();
std::string captiveCsvRow(const CaptiveRun& run, std::string_view campaign = {});

/// Reads a captive CSV (manta's, or measured data in its columns: the condition columns and
/// Xp … Np are required, the dimensional loads, panels, wall_time_s and solver optional, other
/// columns ignored). A condition repeated with identical loads (a batch run twice into one file)
/// counts once; repeated with other loads it is an error, and so is a campaign column that
/// changes between rows (a mixture of two campaigns). Throws InputError naming the file, the
/// line or column and the fault (missing column, not a number, NaN, unknown test).
CaptiveTable readCaptiveCsv(const std::filesystem::path& csv);
/// The same from the text of a captive CSV; `file` names it in messages.
CaptiveTable parseCaptiveCsv(const std::string& text, const std::string& file);

}  // namespace manta::coefficients
