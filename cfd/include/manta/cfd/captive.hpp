// Virtual captive tests: the interface every CFD solver implements, the test matrix, and
// the batch runner that writes one CSV row per condition as it goes.
//
// Conditions follow the seed method (shared/seed/method.md): straight tow at speed U,
// oblique tow in drift β (v = −U sin β, so v' = −β) and incidence α (w = U sin α),
// rotating arm in yaw or pitch at radius R (r = U/R or q = U/R, the body origin on the
// arm), and control deflections. Forces and moments are in body axes about the vehicle's
// moment origin; nondimensional forms divide by ½ρU²L² and ½ρU²L³.
#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "manta/cfd/mesh.hpp"
#include "manta/cfd/panel_method.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/coefficients/extraction.hpp"

namespace manta::cfd {

struct CaptiveCondition {
  /// straight | drift | incidence | arm_yaw | arm_pitch | rudder | stern_planes; and roll, a steady
  /// roll about the body's x axis at p = U/armRadius (p′ = L/R), which the pipeline uses for K′p
  /// (not a test of the matrices or fits)
  std::string test = "straight";
  double speed = 1;      ///< U, speed of the body origin [m/s]
  double drift = 0;      ///< β [rad]
  double incidence = 0;  ///< α [rad]
  double armRadius = 0;  ///< R [m], 0 = no rotation; R < 0: the other sense (r, q = U/R < 0)
  double rudder = 0, sternPlanes = 0, bowPlanes = 0;  ///< deflections [rad], spec §1.2 signs
  /// Body-origin velocity (u, v, w) and rotation (p, q, r) of this condition.
  Eigen::Vector3d velocity() const;
  Eigen::Vector3d rotation() const;
};

/// Reference quantities of a captive-test campaign.
struct CaptiveReference {
  double rho = 998.13;         ///< [kg/m^3]
  double nu = 1.0e-6;          ///< kinematic viscosity [m^2/s]
  double length = 1;           ///< L [m]
  double originAftOfNose = 0;  ///< moment origin [m]
};

struct CaptiveResult {
  CaptiveCondition condition;
  Eigen::Matrix<double, 6, 1> loads = Eigen::Matrix<double, 6, 1>::Zero();  ///< X Y Z [N], K M N [N m]
  Eigen::Matrix<double, 6, 1> prime = Eigen::Matrix<double, 6, 1>::Zero();  ///< X' … N'
  int panels = 0;
  double wallTime = 0;  ///< [s]
  std::string solver;
  std::string notes;
};

/// A run that did not give a result: the solver failed or diverged (recorded with its log
/// tail, the batch goes on), or the case is only prepared / not finished yet (`pending`).
struct CaptiveRunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
  std::string caseName;  ///< the case folder (or another name of the run)
  bool pending = false;
};

/// A CFD solver that runs captive tests.
class CaptiveSolver {
 public:
  virtual ~CaptiveSolver() = default;
  virtual std::string name() const = 0;
  virtual CaptiveResult run(const CaptiveCondition& condition) = 0;
  /// 6×6 added-mass matrix about the moment origin, body axes, SI (kg, kg m, kg m²), for a
  /// solver that can give it (potential flow); steady RANS cannot.
  virtual std::optional<Eigen::Matrix<double, 6, 6>> addedMass() { return std::nullopt; }
};

/// The added-mass matrix in the prime system: m_ij / (½ρ L^(3 + [i ≥ 3] + [j ≥ 3])).
Eigen::Matrix<double, 6, 6> addedMassPrime(const Eigen::Matrix<double, 6, 6>& M, double rho, double length);

/// How the panel solver represents a control deflection.
enum class DeflectionModel {
  /// The surface's panels stay in place and their normals turn with it (a transpiration
  /// boundary condition, second-order error in the deflection): one factorised matrix serves
  /// every run. The default.
  Linearised,
  /// The surface is re-meshed at its deflection (its first spanwise panel twists from the
  /// undeflected root on the hull to the deflected section) and a new matrix is factorised
  /// per deflection state. For checking the linearised model.
  Geometry,
};

/// Options of the embedded solver; validate() throws std::invalid_argument naming the field.
struct PanelCaptiveOptions {
  MeshOptions mesh;
  DeflectionModel deflection = DeflectionModel::Linearised;
  WakeModel wake = WakeModel::BodyAxis;  ///< where the trailing-edge wakes go (panel_method.hpp)
  bool friction = true;                  ///< skin friction and form drag (ITTC-1957, Hoerner form factors)
  bool hullCrossFlow = true;             ///< hull viscous cross-flow strips (Hoerner C_dc, Allen & Perkins η)
  bool appendageCrossFlow = true;        ///< nonlinear appendage normal force (cross-flow concept, plate C_Dc)
  /// Viscous hull lift: the separated afterbody develops no slender-body cross force aft of
  /// Hopkins' (1951) station ξ0 (viscous.hpp, hullViscousLiftLoads).
  bool hullViscousLift = true;
  /// Where the hull cross-flow drag acts when hullViscousLift is on: aft of ξ0 only, as Hopkins
  /// (1951) combines the two (true), or over the whole length as Allen & Perkins (1951) (false).
  bool hopkinsCrossFlow = true;
  /// Appendages in the hull's boundary layer: the pressure on each sail, fin and plane panel is
  /// scaled by the local (u/U)² of a 1/7-power layer whose thickness is the hull's at that
  /// station (viscous.hpp, hullBoundaryLayerThickness).
  bool appendageBoundaryLayer = true;
  /// Fins in the hull's separated cross-flow: a fin whose root lies aft of Hopkins' station ξ0
  /// works in the separated afterbody flow, which does not develop the body upwash that potential
  /// flow puts on it, so its share of the loads from the cross-flow (v + x r, w − x q) is divided
  /// by the slender-body upwash factor K_W(B) (viscous.hpp, bodyUpwashFactor), and the lift it
  /// carries over onto the hull (K_B(W) = (1 + τ)² − K_W(B), Pitts, Nielsen & Kaattari 1957) falls
  /// with it. Its loads from its own deflection are unchanged.
  bool tailInHullWake = true;
  /// Viscous lift slope of the sail, fins and planes: each sheds κ times its Kutta circulation,
  /// κ = viscousCirculationFactor (viscous.hpp: the measured section slope 0.9 · 2π of Whicker &
  /// Fehlner 1958 against the section's potential-flow slope, through the Polhamus lift slope of
  /// the surface's aspect ratio), in every run, deflections included.
  bool viscousSectionLift = true;
  void validate() const { mesh.validate(); }
};

/// The embedded solver: panel method plus the viscous corrections of viscous.hpp.
std::unique_ptr<CaptiveSolver> makePanelCaptiveSolver(const Vehicle& vehicle, const PanelCaptiveOptions& options,
                                                      const CaptiveReference& reference);
std::unique_ptr<CaptiveSolver> makePanelCaptiveSolver(const Vehicle& vehicle, const MeshOptions& mesh,
                                                      const CaptiveReference& reference);

/// The seed's steady test matrix (method.md, Table 2): straight tow 3.046–9.255 m/s, drift
/// and incidence −14°…14° in 2° steps at 3.00 m/s, rudder and stern planes −10°…10° in 5°
/// steps at 3.3436 m/s, rotating arm R = 10–16 m in 2 m steps in yaw and pitch at 3.00 m/s.
std::vector<CaptiveCondition> seedMatrix();

/// The embedded solver's default matrix: the seed's, plus rotating-arm runs of both senses at
/// r′ = q′ = L/R = ±0.01 and ±0.05 in yaw and pitch at 3.00 m/s, for a vehicle of reference
/// length `length` [m] (a negative radius is a rotation of the other sense).
std::vector<CaptiveCondition> embeddedMatrix(double length);

/// Where a batch keeps its runs: the coefficient database and the campaign (vehicle, geometry,
/// solver settings) the runs belong to.
struct CaptiveStore {
  coefficients::Database* database = nullptr;
  std::int64_t campaign = 0;
};

/// Runs a matrix. Without a store each result is appended to `csv` (flushed per row) when the
/// path is not empty. With a store every run is looked up first (served from the database if
/// it is there) and otherwise computed and stored at once, so an interrupted batch resumes where
/// it stopped; `csv` is then written whole (atomically) at the end. `served` (optional) counts
/// the runs that came from the database. A run whose solver throws CaptiveRunFailure is left
/// out of the results and the batch goes on: failures (not pending ones) are recorded in the
/// database with their message, and every one is appended to `failures` when given.
std::vector<CaptiveResult> runMatrix(CaptiveSolver& solver, const std::vector<CaptiveCondition>& matrix,
                                     const CaptiveReference& reference, const std::filesystem::path& csv,
                                     const CaptiveStore& store = {}, int* served = nullptr,
                                     std::vector<CaptiveRunFailure>* failures = nullptr);

/// The results as a force table for the coefficient fits (coefficients/extraction.hpp).
coefficients::ForceTable toForceTable(const std::vector<CaptiveResult>& results, const std::string& source);

/// CSV header and row of a result (angles in degrees).
std::string captiveCsvHeader();
std::string captiveCsvRow(const CaptiveResult& r);

}  // namespace manta::cfd
