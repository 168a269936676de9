// Virtual captive tests: the interface every CFD solver implements, the test matrix, and
// the batch runner that writes one CSV row per condition as it goes.
//
// Conditions and runs are those of coefficients/captive_run.hpp (the seed's tests, body axes,
// loads about the vehicle's moment origin).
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
#include "manta/coefficients/captive_run.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/coefficients/extraction.hpp"
#include "manta/common/messages.hpp"

namespace manta::cfd {

// The run description (test kind, condition, run with its loads, the captive CSV) is the one of
// coefficients/captive_run.hpp, which the database and the fits share.
using coefficients::CaptiveCondition;
using coefficients::CaptiveRun;
using coefficients::CaptiveTable;
using coefficients::CaptiveTest;

/// Reference quantities of a captive-test campaign.
struct CaptiveReference {
  double rho = 998.13;         ///< [kg/m^3]
  double nu = 1.0e-6;          ///< kinematic viscosity [m^2/s]
  double length = 1;           ///< L [m]
  double originAftOfNose = 0;  ///< moment origin [m]
  /// Calls visit(name, value) for every field (each changes a result): the campaign key.
  template <class Visit>
  void forEachSetting(Visit&& visit) const {
    visit("rho", rho), visit("nu", nu), visit("L", length), visit("origin", originAftOfNose);
  }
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
  virtual CaptiveRun run(const CaptiveCondition& condition) = 0;
  /// 6×6 added-mass matrix about the moment origin, body axes, SI (kg, kg m, kg m²), for a
  /// solver that can give it (potential flow); steady RANS cannot.
  virtual std::optional<Eigen::Matrix<double, 6, 6>> addedMass() { return std::nullopt; }
  /// The solver's size for the undeflected vehicle (panels; 0 where it is known only per run).
  virtual int size() { return 0; }
  /// Where the solver's progress and warnings go (meshing, running, unconverged forces).
  virtual void setMessageHandler(MessageHandler handler) { messages_ = std::move(handler); }

 protected:
  MessageHandler messages_;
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
/// The names of the deflection models (--deflection linearised|geometry).
inline constexpr EnumName<DeflectionModel> kDeflectionModelNames[] = {{DeflectionModel::Linearised, "linearised"},
                                                                      {DeflectionModel::Geometry, "geometry"}};

/// Options of the embedded solver; validate() throws std::invalid_argument naming the field.
struct PanelCaptiveOptions {
  MeshOptions mesh;
  DeflectionModel deflection = DeflectionModel::Linearised;
  WakeModel wake = WakeModel::BodyAxis;  ///< where the trailing-edge wakes go (panel_method.hpp)
  bool friction = true;                  ///< skin friction and form drag (ITTC-1957, Hoerner form factors)
  /// With friction: the appendages' junction interference drag (Hoerner 1965, viscous.hpp,
  /// hoernerJunctionDragArea) in the axial force.
  bool junctionDrag = true;
  bool hullCrossFlow = true;       ///< hull viscous cross-flow strips (Hoerner C_dc, Allen & Perkins η)
  bool appendageCrossFlow = true;  ///< nonlinear appendage normal force (cross-flow concept, plate C_Dc)
  /// Viscous hull lift: the separated afterbody develops no slender-body cross force aft of
  /// Hopkins' (1951) station ξ0 (viscous.hpp, hullViscousLiftLoads).
  bool hullViscousLift = true;
  /// Where the hull cross-flow drag acts when hullViscousLift is on: aft of ξ0 only, as Hopkins
  /// (1951) combines the two (true), or over the whole length as Allen & Perkins (1951) (false).
  bool hopkinsCrossFlow = true;
  /// Appendages in the hull's boundary layer: the pressure on each sail, fin, plane and ring panel is
  /// scaled by the local (u/U)² of a 1/7-power layer whose thickness is the hull's at that
  /// station (viscous.hpp, hullBoundaryLayerThickness).
  bool appendageBoundaryLayer = true;
  /// Fins in the hull's separated cross-flow: a fin whose root lies aft of Hopkins' station ξ0
  /// works in the separated afterbody flow, which does not develop the body upwash that potential
  /// flow puts on it, so its share of the loads from the cross-flow (v + x r, w − x q) is divided
  /// by the slender-body upwash factor K_W(B) (viscous.hpp, bodyUpwashFactor), and the lift it
  /// carries over onto the hull (K_B(W) = (1 + τ)² − K_W(B), Pitts, Nielsen & Kaattari 1957) falls
  /// with it. Its loads from its own deflection are unchanged. A ring wing aft of ξ0 loses the
  /// potential blockage (1 − a²/R²) of the local hull on its cross-flow share in the same way.
  bool tailInHullWake = true;
  /// The separated afterbody's vortex pair at the tail: the vorticity that carries Hopkins' viscous
  /// hull lift leaves the hull at ξ0 as a Föppl standing pair (viscous.hpp, foepplVortexPair) whose
  /// impulse is the cross force the hull keeps, and trails aft along the body axis. A fin aft of ξ0
  /// takes the pair's induced velocity normal to it (chord-weighted over its exposed span, the local
  /// hull radius holding the images) as a change of its incidence: its lift and its carry-over onto
  /// the hull change by that fraction of those in a uniform cross-flow equal to the hull's at ξ0
  /// (slender-body interference, Pitts, Nielsen & Kaattari 1957: weight ū (1 + τ)² / K_W(B)²). A ring
  /// wing aft of ξ0 takes the cos θ part of the pair's radial velocity round it. Acts only with
  /// hullViscousLift, whose force is the pair's impulse.
  bool tailVortex = true;
  /// Viscous lift slope of the sail, fins, planes and ring wings: each sheds κ times its Kutta circulation,
  /// κ = viscousCirculationFactor (viscous.hpp: the measured section slope 0.9 · 2π of Whicker &
  /// Fehlner 1958 against the section's potential-flow slope, through the Polhamus lift slope of
  /// the surface's aspect ratio), in every run, deflections included.
  bool viscousSectionLift = true;
  /// Ring wings lift (Kutta condition on their trailing-edge circle; MeshOptions::ringKutta, which
  /// the solver sets from this field whatever `mesh` says).
  bool ringLift = true;
  /// The axial force of a linearised deflection (DeflectionModel::Linearised) from the Trefftz
  /// plane: the run's X is that of the same motion without the deflection, less the induced drag
  /// the deflection adds (PanelSolver::trefftz, the roots' circulation continued across the
  /// closing hull). The turned normals tilt the surface's normal force by δ and carry none of the
  /// leading-edge suction of the deflected section, which gives X′δδ nearly twice the re-meshed
  /// geometry's; false keeps the pressure integral on the turned normals.
  bool deflectionDrag = true;
  /// d'Alembert's balance in the axial force: the undeflected axial flow's pressure integral is
  /// replaced by its Trefftz-plane induced drag in every run (the discretisation's residue, −3.5e-5
  /// in X′ at 4,000 panels on AFF-8, scaled with u²); false keeps the residue.
  bool dAlembert = true;
  void validate() const { mesh.validate(); }
  /// Calls visit(name, value) for every field that changes a result (the mesh's too): the
  /// campaign key of the database is built from it, so a field added above must be listed here
  /// or runs made with another value of it would be served as if they were the same.
  template <class Visit>
  void forEachSetting(Visit&& visit) const {
    mesh.forEachSetting(visit);
    visit("deflection", enumName(kDeflectionModelNames, deflection));
    visit("wake", enumName(kWakeModelNames, wake));
    visit("friction", friction), visit("junction_drag", junctionDrag), visit("hull_crossflow", hullCrossFlow);
    visit("appendage_crossflow", appendageCrossFlow), visit("hull_lift", hullViscousLift);
    visit("hopkins_crossflow", hopkinsCrossFlow), visit("appendage_bl", appendageBoundaryLayer);
    visit("tail_wake", tailInHullWake), visit("tail_vortex", tailVortex);
    visit("section_lift", viscousSectionLift);
    visit("ring_lift", ringLift), visit("deflection_drag", deflectionDrag), visit("dalembert", dAlembert);
  }
};

/// Revision of the embedded solver's model, raised with every change that moves its results (a
/// correction added or reworked): the campaign key carries it, so a database never serves runs
/// made by an earlier model under the same settings. 2: the rudders' and planes' carry-over onto
/// the hull scaled with their lift in the boundary layer.
inline constexpr int kPanelModelRevision = 2;

/// The corrections of the embedded solver by name, as the command line switches them off
/// (--without friction,tail-wake,…) and Python names them: each the switch it clears. All are
/// viscous corrections but "ring-lift", the ring wings' Kutta condition (ringLift),
/// "deflection-drag", the linearised deflection's axial force from the Trefftz plane, and
/// "dalembert", the axial flow's pressure-drag residue taken out.
struct ViscousCorrection {
  std::string_view name;
  void (*switchOff)(PanelCaptiveOptions&);
};
inline constexpr ViscousCorrection kViscousCorrections[] = {
    {"friction", [](PanelCaptiveOptions& o) { o.friction = false; }},
    {"junction-drag", [](PanelCaptiveOptions& o) { o.junctionDrag = false; }},
    {"hull-crossflow", [](PanelCaptiveOptions& o) { o.hullCrossFlow = false; }},
    {"appendage-crossflow", [](PanelCaptiveOptions& o) { o.appendageCrossFlow = false; }},
    {"hull-lift", [](PanelCaptiveOptions& o) { o.hullViscousLift = false; }},
    {"hopkins-crossflow", [](PanelCaptiveOptions& o) { o.hopkinsCrossFlow = false; }},
    {"boundary-layer", [](PanelCaptiveOptions& o) { o.appendageBoundaryLayer = false; }},
    {"tail-wake", [](PanelCaptiveOptions& o) { o.tailInHullWake = false; }},
    {"tail-vortex", [](PanelCaptiveOptions& o) { o.tailVortex = false; }},
    {"section-lift", [](PanelCaptiveOptions& o) { o.viscousSectionLift = false; }},
    {"ring-lift", [](PanelCaptiveOptions& o) { o.ringLift = false; }},
    {"deflection-drag", [](PanelCaptiveOptions& o) { o.deflectionDrag = false; }},
    {"dalembert", [](PanelCaptiveOptions& o) { o.dAlembert = false; }}};
/// Switches the named corrections off; throws std::invalid_argument for an unknown name.
void switchOffCorrections(PanelCaptiveOptions& options, const std::vector<std::string>& names);

/// The embedded solver: panel method plus the viscous corrections of viscous.hpp.
std::unique_ptr<CaptiveSolver> makePanelCaptiveSolver(const Vehicle& vehicle, const PanelCaptiveOptions& options,
                                                      const CaptiveReference& reference);
std::unique_ptr<CaptiveSolver> makePanelCaptiveSolver(const Vehicle& vehicle, const MeshOptions& mesh,
                                                      const CaptiveReference& reference);

/// The seed's steady test matrix (method.md, Table 2): straight tow 3.046–9.255 m/s, drift
/// and incidence −14°…14° in 2° steps at 3.00 m/s, rudder and stern planes −10°…10° in 5°
/// steps at 3.3436 m/s, rotating arm R = 10–16 m in 2 m steps in yaw and pitch at 3.00 m/s.
std::vector<CaptiveCondition> seedMatrix();

/// The seed's reference: SUBOFF's L_BP and the speed of its oblique and arm tests.
inline constexpr double kSeedLength = 4.261, kSeedSpeed = 3.0;

/// The embedded solver's default matrix: the seed's, plus rotating-arm runs of both senses at
/// r′ = q′ = L/R = ±0.01 and ±0.05 in yaw and pitch, for a vehicle of reference length
/// `length` [m] (a negative radius is a rotation of the other sense). For another vehicle the
/// seed's conditions are kept nondimensional: every speed scaled by speed/kSeedSpeed (the
/// straight tows span 1.015–3.085 times the test speed) and the seed's arm radii by
/// length/kSeedLength (the same r′ = 0.27–0.43); angles and deflections as the seed's. With
/// the defaults (and L = 4.261 m) the seed's own matrix.
std::vector<CaptiveCondition> embeddedMatrix(double length, double speed = kSeedSpeed);

/// Where a batch keeps its runs: the coefficient database and the campaign (vehicle, geometry,
/// solver settings) the runs belong to, and the campaign's key (pipeline/campaign.hpp), written
/// into the captive CSV's campaign column with or without a database.
struct CaptiveStore {
  coefficients::Database* database = nullptr;
  std::int64_t campaign = 0;
  std::string key;
};

/// What a batch did: its runs (in matrix order; a failed or pending run is left out), how many
/// were computed and how many served from the database, the failures with their reasons, and
/// the wall time.
struct CaptiveBatch {
  std::vector<CaptiveRun> runs;
  int computed = 0, served = 0;
  std::vector<CaptiveRunFailure> failures;  ///< failed runs and pending ones (OpenFOAM prepare/collect)
  double wallTime = 0;                      ///< [s]
  int failed() const;
  int pending() const;
  /// The runs as a table for the fits (extraction.hpp), `source` naming where they came from.
  CaptiveTable table(const std::string& source) const { return {source, runs, {}}; }
};

/// Runs a matrix. Without a database each run is appended to `csv` (flushed per row) when the
/// path is not empty. With a database every run is looked up first (served from the database if
/// it is there) and otherwise computed and stored at once, so an interrupted batch resumes where
/// it stopped; `csv` is then written whole (atomically) at the end with every run of the campaign
/// (earlier batches' too). An existing `csv` of another campaign (store.key) is refused before
/// anything runs (InputError naming the file); one of another column layout (an older manta's) is
/// renamed to `csv`.N.old with a warning; a last row torn by a kill is cut off before appending. A run whose solver
/// throws CaptiveRunFailure is left out of the runs and the batch goes on: failures (not pending ones) are recorded in
/// the database with their message. Progress (one message per run) and failures go to `messages`, which the solver's
/// own messages go to as well.
CaptiveBatch runMatrix(CaptiveSolver& solver, const std::vector<CaptiveCondition>& matrix,
                       const std::filesystem::path& csv, const CaptiveStore& store = {},
                       const MessageHandler& messages = {});

}  // namespace manta::cfd
