// The high-fidelity captive-test solver: OpenFOAM (v1912, Debian 12's `openfoam`) steady RANS.
//
// Every run is a self-contained case directory with its own `Allrun` script, so the same cases
// run here (manta drives them) or on a cluster (`manta captive --prepare-only`, submit, then
// `--collect`). Method (shared/seed/method.md, shared/openfoam/notes.md):
//  - one snappyHexMesh grid per deflection state, in body axes about the moment origin (x
//    forward, y starboard, z down), background box 17 L × 28 D × 28 D;
//  - drift and incidence by turning the onset flow, not the mesh;
//  - rotating arm in a frame rotating about the body origin (SRFSimpleFoam) with the seed's
//    extra uniform source −Ω×(Ω×R₀) (a stock semiImplicitSource) and the rotating frame's
//    relative velocity at the far field;
//  - simpleFoam / SRFSimpleFoam with k-ω SST and wall functions (or laminar), `forces` about
//    the moment origin, convergence judged on the force history over a trailing window.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "manta/cfd/captive.hpp"
#include "manta/common/enum_names.hpp"

namespace manta::cfd {

/// Mesh resolution of a preset. Lengths are multiples of the body diameter D and refinement
/// levels halve the background cell (level n: Δ0 / 2ⁿ).
struct FoamMeshSpec {
  std::string name;
  double backgroundCell = 1.6;       ///< Δ0 / D
  int hullLevel[2] = {4, 5};         ///< snappy surface level (min max) on the hull
  int appendageLevel[2] = {5, 6};    ///< on sail, fins, ring wings
  int featureLevel = 5;              ///< on feature edges (leading/trailing edges, tips)
  int nearLevel = 2, wakeLevel = 2;  ///< refinement boxes around and behind the body
  int layers = 3;                    ///< prism layers (0: none)
  double firstLayerYPlus = 50;       ///< first-cell height target for wall functions (turbulent)
  double expansion = 1.25;           ///< layer growth ratio
  long maxCells = 2000000;           ///< snappy's maxGlobalCells
  /// Calls visit(name, value) for every field (each changes the grid): the campaign key.
  template <class Visit>
  void forEachSetting(Visit&& visit) const {
    visit("mesh", std::string_view(name)), visit("cell", backgroundCell);
    visit("hull_min", hullLevel[0]), visit("hull_max", hullLevel[1]);
    visit("appendage_min", appendageLevel[0]), visit("appendage_max", appendageLevel[1]);
    visit("features", featureLevel), visit("near", nearLevel), visit("wake", wakeLevel);
    visit("layers", layers), visit("y+", firstLayerYPlus), visit("expansion", expansion);
    visit("max_cells", maxCells);
  }
};

/// The presets: "coarse" (≤ 300 k cells for SUBOFF, this 2-core machine), "medium", "fine"
/// (the seed's ~24 M, a cluster). Throws std::invalid_argument for another name.
FoamMeshSpec foamMeshPreset(const std::string& name);

struct OpenFoamOptions;
/// The names of the stop criteria on the command line (--stop).
inline constexpr const char* kFoamStopNames[] = {"iterations", "residuals", "forces", "either"};

/// A member of a systematically refined family for a grid study: every cell of `base` divided by
/// `ratio` in each direction (the background cell; the refinement levels, which are relative to
/// it, stay), so h_base / h = ratio and the cell count grows about as ratio³. The name records it
/// ("coarse/1.41"). Throws std::invalid_argument for a ratio outside [0.25, 4].
FoamMeshSpec scaledFoamMesh(const FoamMeshSpec& base, double ratio);

/// Options of the OpenFOAM back end; validate() throws std::invalid_argument naming the field.
struct OpenFoamOptions {
  FoamMeshSpec mesh = foamMeshPreset("coarse");
  std::filesystem::path workDir = "openfoam";  ///< campaign folder: mesh and run cases
  int processes = 1;                           ///< MPI ranks per case (decomposePar + mpirun)
  int iterations = 800;                        ///< SIMPLE iterations per run
  int window = 200;                            ///< trailing window for the force average
  /// A run is converged when every load's oscillation (max − min) over the window is within
  /// this fraction of max(|mean|, 1e-3 of the load scale ½ρU²L² or ½ρU²L³).
  double forceBand = 0.05;
  bool turbulent = true;               ///< k-ω SST with wall functions; false: laminar
  double turbulenceIntensity = 0.005;  ///< far-field I (k∞ = 1.5 (I U)²)
  double viscosityRatio = 5;           ///< far-field ν_t / ν (ω∞ = k∞ / (ν ν_t/ν))
  double designSpeed = 3.0;            ///< speed the first layer height is sized for [m/s]
  /// When a run stops before the cap of `iterations`: never (the cap alone); when every initial
  /// residual is below `residualTolerance` (OpenFOAM's residualControl); when every load's band
  /// (max − min) over the trailing `window` is within `forceBand` (the criterion collect() judges
  /// convergence by, checked while the solver runs by the case's own Allrun, so a case on a
  /// cluster stops the same way); or at whichever of the two comes first.
  enum class Stop { Iterations, Residuals, Forces, Either } stop = Stop::Forces;
  double residualTolerance = 1e-5;
  /// Mirror-symmetric grids by construction: where the (deflected) surface is port–starboard
  /// symmetric, mesh the half y ≥ 0 with a symmetry plane and mirror it (mirrorMesh), so that the
  /// grid and with it the straight-ahead solution are exactly symmetric and ±β runs mirror each
  /// other. A rudder deflection breaks the symmetry: those grids are meshed whole.
  bool mirror = true;
  /// prepare: write the cases, run nothing; collect: read finished cases, run nothing.
  enum class Mode { Run, Prepare, Collect } mode = Mode::Run;
  /// The campaign the cases belong to (pipeline's CampaignIdentity::key()): written into the work
  /// folder and every case as .manta_campaign; a folder or case of another campaign (another
  /// vehicle, mesh or settings) is refused instead of being reused or collected.
  std::string campaignKey;
  void validate() const;
  /// Calls visit(name, value) for every field that changes a result (the campaign key). Not
  /// listed: the work folder, the mode and the MPI rank count, so that cases prepared here and
  /// run on a cluster with another --np are collected into the same campaign.
  template <class Visit>
  void forEachSetting(Visit&& visit) const {
    mesh.forEachSetting(visit);
    visit("mirror", std::string_view(mirror ? "half mesh mirrored" : "whole mesh"));
    visit("iterations", iterations), visit("window", window), visit("force_band", forceBand);
    visit("stop", std::string_view(stop == Stop::Iterations  ? "iterations"
                                   : stop == Stop::Residuals ? "residuals"
                                   : stop == Stop::Forces    ? "forces"
                                                             : "either"));
    if (stop == Stop::Residuals || stop == Stop::Either) visit("residual", residualTolerance);
    visit("turbulence", std::string_view(turbulent ? "kOmegaSST wall functions" : "laminar"));
    visit("I", turbulenceIntensity), visit("nut/nu", viscosityRatio), visit("design_speed", designSpeed);
  }
};

/// One force history from OpenFOAM's `forces` function object: total force and moment about
/// CofR per iteration, merged over restarts (one postProcessing/<name>/<startTime> folder each).
struct FoamForceHistory {
  std::vector<double> time;
  std::vector<Eigen::Matrix<double, 6, 1>> loads;  ///< X Y Z [N], K M N [N m]
};

/// Reads postProcessing/<name>/*/ of a case: v1912's force.dat + moment.dat (also suffixed
/// force_N.dat reruns, the newest taken) or the Foundation layout forces.dat. Throws
/// std::runtime_error naming the folder when nothing can be read.
FoamForceHistory readFoamForces(const std::filesystem::path& caseDir, const std::string& name = "forces");

/// The steady result of a force history: the mean over the last `window` entries and the
/// oscillation band (max − min) of each load there.
struct FoamConvergence {
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> band = Eigen::Matrix<double, 6, 1>::Zero();
  int iterations = 0, window = 0;
  bool finite = true;      ///< false if any load is NaN or infinite (a diverged run)
  bool converged = false;  ///< every band within tolerance (see OpenFoamOptions::forceBand)
};
FoamConvergence judgeFoamConvergence(const FoamForceHistory& h, int window, double tolerance, double forceScale,
                                     double momentScale);

/// True when every vertex of the surface has its mirror image (y → −y) among the vertices, within
/// `tolerance` [m]: the surface is port–starboard symmetric.
bool surfaceMirrorSymmetric(const std::vector<Eigen::Vector3d>& vertices, double tolerance);

/// The largest distance from a grid point's mirror image (y → −y) to the nearest grid point [m],
/// looked for within 10⁻⁶ of the grid's extent (a point without a mirror that close counts as that
/// far): 0 for a mirrored grid. Reads <meshDir>/constant/polyMesh/points (ASCII). Throws
/// std::runtime_error naming the file when it cannot be read.
double foamMeshMirrorAsymmetry(const std::filesystem::path& meshDir);

/// Writes a body-free rotating-frame case (a box centred on the body origin, SRFSimpleFoam,
/// far field at the arm's relative velocity −V_B − Ω×r): the check that the uniform source
/// −Ω×(Ω×R₀) keeps still water still. `withSource = false` leaves the source out.
void writeRotatingFrameCheckCase(const std::filesystem::path& dir, const CaptiveCondition& arm, double boxSize,
                                 int cells, int iterations, bool withSource);

/// Velocity of still water relative to a frame rotating with the arm about the body origin:
/// −V_B − Ω × r (r from the body origin, body axes) [m/s].
Eigen::Vector3d armRelativeVelocity(const CaptiveCondition& arm, const Eigen::Vector3d& r);

/// Cell centres and a vector field read from an ASCII OpenFOAM time folder (for checks).
std::vector<Eigen::Vector3d> readFoamVectorField(const std::filesystem::path& file);

/// The OpenFOAM captive solver. run() meshes on first use of a deflection state, writes the
/// case, runs its Allrun and reads the forces; a failed or diverged run throws
/// CaptiveRunFailure naming the case and carrying its log tail. In Prepare mode run() writes
/// the cases and throws CaptiveRunFailure{pending}; in Collect mode it reads finished cases.
std::unique_ptr<CaptiveSolver> makeOpenFoamCaptiveSolver(const Vehicle& vehicle, const MeshOptions& surface,
                                                         const OpenFoamOptions& options,
                                                         const CaptiveReference& reference);

/// Refuses (InputError naming the file) a folder stamped with another campaign key, or an
/// existing case without a stamp; stamps an unstamped new folder.
void checkFoamCampaign(const std::filesystem::path& dir, const std::string& key, bool stampIfNew);

/// Writes the campaign's top-level Allrun (every mesh, then every case, in order) and a README
/// for a cluster, for the cases of `matrix`.
void writeFoamCampaignScripts(const OpenFoamOptions& options, const std::vector<CaptiveCondition>& matrix);

/// Name of the case folder of a condition ("drift_p04.0" …) and of its mesh ("mesh_r+00.0_s+00.0_b+00.0").
std::string foamCaseName(const CaptiveCondition& c);
std::string foamMeshName(const CaptiveCondition& c);

}  // namespace manta::cfd
