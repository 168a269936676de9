// Discretisation uncertainty of a captive campaign on the embedded solver (issue 17, item 1):
// the same matrix on three systematically refined meshes, U_num of every load of every run and
// of every fitted coefficient and added mass by the three-grid estimator
// (coefficients/grid_convergence.hpp). The runs of each mesh are a campaign of their own in the
// coefficient database, so a study resumes after a crash like any batch.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "manta/cfd/captive.hpp"
#include "manta/cfd/mesh.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/coefficients/extraction.hpp"
#include "manta/coefficients/grid_convergence.hpp"

namespace manta::pipeline {

struct DiscretisationStudyOptions {
  /// Target ratio of the panel size between consecutive meshes, h2/h1 = h3/h2 (every surface
  /// direction coarsened by it; ITTC 7.5-03-01-01 recommends √2 to 2).
  double ratio = 1.41421356237309515;
  /// The estimator's settings; the observed order is capped at 2, the panel method's order
  /// (constant-strength flat panels; the spheroid's added masses converge at p = 2.0:
  /// PanelMethod.GridConvergenceOfSpheroidAddedMassBracketsLamb), so an erratic high order
  /// cannot shrink U_num.
  coefficients::GridConvergenceOptions gci = [] {
    coefficients::GridConvergenceOptions g;
    g.formalOrder = 2.0;
    return g;
  }();
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The three meshes, finest first: `fine` and two coarsenings by `ratio` in every direction
/// (counts rounded to integers, the hull's circumferential count to a multiple of 4 for the
/// cruciform symmetry). The study's ratios come from the actual panel counts.
std::array<cfd::MeshOptions, 3> refinedMeshes(const cfd::MeshOptions& fine, double ratio);

struct LoadUncertainty {
  coefficients::CaptiveCondition condition;
  std::array<double, 3> panels{};                        ///< fine, medium, coarse
  std::array<coefficients::GridConvergence, 6> prime{};  ///< X' … N'
};

struct CoefficientUncertainty {
  std::string name;
  std::array<double, 3> values{};  ///< fine, medium, coarse
  coefficients::GridConvergence study;
};

struct DiscretisationStudy {
  std::array<int, 3> panels{};  ///< fine, medium, coarse (panels, or cells of a volume grid)
  int dimension = 2;            ///< of the grids: 2 surface panels, 3 volume cells
  std::string sizeName = "panels";
  double r21 = 0, r32 = 0;  ///< panel-size ratios (N_fine/N_medium)^½, (N_medium/N_coarse)^½
  std::vector<LoadUncertainty> runs;
  std::vector<CoefficientUncertainty> coefficients;
  /// One line for a set's u_num_method.
  std::string method(const CoefficientUncertainty& c) const;
};

/// The study from the three meshes' results: `runs[k]` and `fitted[k]` of mesh k (finest
/// first, the same conditions in the same order), `addedMass[k]` the prime added-mass matrix
/// (its ten maneuvering entries become coefficients Xudot … Mwdot like the set's).
/// Throws std::invalid_argument when the meshes' runs do not match.
DiscretisationStudy discretisationStudy(const std::array<std::vector<cfd::CaptiveRun>, 3>& runs,
                                        const std::array<std::vector<coefficients::FittedCoefficient>, 3>& fitted,
                                        const std::array<Eigen::Matrix<double, 6, 6>, 3>& addedMass,
                                        const std::array<int, 3>& panels, const DiscretisationStudyOptions& options);

/// The same study from three campaigns stored in a database, finest first: any solver (OpenFOAM's
/// coarse, medium and fine presets, three panel meshes), computed where the runs exist. The
/// conditions run in all three are studied, each load on the grid sizes of its own runs (an
/// OpenFOAM deflection has a grid of its own), h ∝ N^(-1/D) with D = 3 for the volume grids of
/// OpenFOAM and 2 for surface panels. The coefficients are each campaign's latest stored fit, or,
/// where a campaign has none, the seed's extraction of its runs on reference length `length`
/// (0: required fits). Throws InputError naming the database for a campaign that does not exist,
/// solvers that differ, or grids that do not refine.
DiscretisationStudy storedGridStudy(const coefficients::Database& db, const std::array<std::int64_t, 3>& campaigns,
                                    double length, const DiscretisationStudyOptions& options);

/// The study as JSON (meshes, ratios, every run's loads and every coefficient with its three
/// values, convergence, order, extrapolated value and U_num).
std::string discretisationStudyJson(const DiscretisationStudy& study);
/// The coefficients as a table for people: value (fine), fit σ where given, U_num, convergence.
std::string discretisationStudyTable(const DiscretisationStudy& study,
                                     const std::vector<coefficients::FittedCoefficient>& fineFits);

}  // namespace manta::pipeline
