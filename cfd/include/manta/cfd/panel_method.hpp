// Potential flow about a closed body by a constant-strength source–doublet boundary-element
// method (Morino formulation; Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., ch. 9–13).
//
// The perturbation potential φ on the surface satisfies Green's third identity for the
// exterior of the body (n pointing into the fluid):
//   ½ φ(P) − PV∮ φ ∂/∂n_Q (1/4πr) dS_Q = −∮ (∂φ/∂n) (1/4πr) dS_Q,
// collocated at panel centroids. One influence matrix and one LU factorisation serve every
// right-hand side: onset flows (∂φ/∂n = −n·V_onset) and the six unit-motion radiation
// potentials (∂φ/∂n = n_j, the generalised normal) that give the added-mass matrix
// m_ij = −ρ ∮ φ_j n_i dS.
//
// Lifting surfaces: every marked trailing edge sheds a wake of constant doublet strength
// Δφ = φ_upper − φ_lower along the span (the Morino Kutta condition), a sheet of strips that
// reaches 50 body lengths downstream. By default (WakeModel::BodyAxis) the wakes run straight
// aft along the body axis for every onset flow: the planar wake of linear theory, whose error
// is second order in the flow angle for a free wake, and one LU serves every drift,
// incidence and rotation. WakeModel::OnsetFlow carries each run's wakes along its own onset
// flow instead: every trailing-edge vertex is traced along the relative velocity
// −V_B(x) = −(V + Ω × x), a straight line in drift and incidence and an arc about the pivot
// on a rotating arm; a path that starts on the hull (a wing root) is projected onto it so the
// sheet stays attached. The moved wakes change only the Kutta columns of the matrix, a
// rank-m update (m trailing-edge segments), so the solve reuses the single LU through the
// Woodbury identity (Golub & Van Loan, Matrix Computations, 4th ed., §2.1.4).
//
// A body-axis sheet that runs into another lifting surface downstream (the upper rudder behind
// the sail, once its tip is above the sail's root) ends on that surface's leading edge, which
// carries the circulation on through its own Kutta condition and wake; a piece of the sheet beside
// it is held half the surface's tip thickness clear of the tip along its chord (see AftRay in the
// .cpp).
//
// Where a wake sheet is attached to the surface (a wing root's wake along the hull) the
// surface potential jumps by Δφ across it; surface gradients are taken one-sided there
// (see cutStencils in the .cpp). Loads on wings come from surface pressure; lift and induced
// drag also from the Trefftz plane.
//
// Wing roots on a hull: with conforming roots (the default mesh) the hull is cut along each
// root and shares its vertices with the wing, so hull and appendages form one watertight
// surface; otherwise the hull panels under a root are dropped (a leaky junction, kept only
// for comparison).
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "manta/cfd/mesh.hpp"
#include "manta/common/enum_names.hpp"

namespace manta::cfd {

/// Influence of a flat constant-strength triangle (vertices a, b, c, counter-clockwise about
/// its normal) at point p: source ∫ dS/(4πr) and doublet ∫ ∂/∂n_Q (1/4πr) dS (exact).
struct TriangleInfluence {
  double source = 0, doublet = 0;
};
TriangleInfluence triangleInfluence(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c);

/// Where the trailing-edge wakes go in a steady motion (see above).
enum class WakeModel {
  BodyAxis,   ///< straight aft along −x for every run (planar wake of linear theory; default)
  OnsetFlow,  ///< along each run's onset flow, through a low-rank update of the one LU
};
/// The names of the wake models in files and on the command line (--wake body|onset).
inline constexpr EnumName<WakeModel> kWakeModelNames[] = {{WakeModel::BodyAxis, "body"},
                                                          {WakeModel::OnsetFlow, "onset"}};

/// The factorised boundary-element system of one (undeflected) geometry.
class PanelSolver {
 public:
  explicit PanelSolver(const SurfaceMesh& mesh, WakeModel wake = WakeModel::BodyAxis);
  ~PanelSolver();
  PanelSolver(PanelSolver&&) noexcept;

  int panelCount() const;
  const SurfaceMesh& mesh() const;  ///< the solver's own copy; panel i of the solver is panel i here (hull only)

  /// Surface potential for prescribed normal derivatives ∂φ/∂n at the panels (wakes along
  /// the body axis).
  Eigen::VectorXd solve(const Eigen::VectorXd& dphidn) const;

  /// The wakes of a steady motion (V, Ω about `origin`) under the solver's WakeModel: per
  /// trailing-edge segment the two traced edges of its strip, from the trailing edge
  /// downstream [m]. Exposed for checks and plots.
  struct WakeStrip {
    std::vector<Eigen::Vector3d> a, b;
  };
  std::vector<WakeStrip> wakeGeometry(const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                      const Eigen::Vector3d& origin) const;

  /// Perturbation potential and surface velocity for a body at rest in a uniform onset flow
  /// V [m/s] (body axes) or, equivalently, moving with -V.
  struct FlowSolution {
    Eigen::VectorXd phi;                    ///< perturbation potential at the panels [m^2/s]
    std::vector<Eigen::Vector3d> velocity;  ///< total velocity V + ∇φ at the panels [m/s]
    Eigen::VectorXd cp;                     ///< 1 − |V + ∇φ|² / |V|²
    /// Doublet strength Δφ of each wake strip [m²/s] (steadyMotion): φ_upper − φ_lower under the
    /// Kutta condition, the scaled circulation under a circulationScale.
    Eigen::VectorXd wakeStrength;
  };
  FlowSolution uniformFlow(const Eigen::Vector3d& V) const;

  /// Steady motion of the body in still water: body-point velocity V_B(x) = V + Ω × (x − origin)
  /// (straight tow, drift, incidence, rotating arm about a pivot: all steady in body axes).
  /// Boundary condition ∂φ/∂n = n·V_B; `velocity` holds the fluid velocity relative to the
  /// body, ∇φ − V_B, and `cp` is (p − p∞)/(½ρ|V|²) with p − p∞ = ρ (V_B·∇φ − ½|∇φ|²).
  ///
  /// `normals` (one per panel, optional) replaces the panel normals in the boundary condition:
  /// the linearised treatment of a deflected control surface, whose panels stay where they
  /// are while their normals turn with the surface (a transpiration condition; the error is
  /// second order in the deflection, and one factorisation serves every deflection).
  ///
  /// `circulationScale` (optional, one factor per trailing edge of the mesh) sheds from each
  /// trailing edge κ times the Kutta circulation: the body flow is then solved again, without
  /// the Kutta condition, with those wake strengths prescribed (the matrix without wake
  /// columns, factorised once). κ = 1 is the Kutta solution, κ = 0 the acyclic flow. It carries
  /// a viscous lift-slope reduction (viscous.hpp, viscousCirculationFactor) into the whole flow,
  /// the lift the surface carries over onto the hull included.
  FlowSolution steadyMotion(const Eigen::Vector3d& V, const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin,
                            const std::vector<Eigen::Vector3d>* normals = nullptr,
                            const std::vector<double>* circulationScale = nullptr) const;

  /// Force and moment about `origin` from a steadyMotion solution [N, N m]; pass the same
  /// `normals` as to steadyMotion so the pressure acts on the deflected surface. `pressureScale`
  /// (one factor per panel, optional) multiplies each panel's pressure: the local dynamic-pressure
  /// ratio of a surface working in the hull's boundary layer (strip theory; viscous.hpp).
  Eigen::Matrix<double, 6, 1> motionLoads(const FlowSolution& flow, const Eigen::Vector3d& V,
                                          const Eigen::Vector3d& Omega, double rho, const Eigen::Vector3d& origin,
                                          const std::vector<Eigen::Vector3d>* normals = nullptr,
                                          const std::vector<double>* pressureScale = nullptr) const;

  /// Outward unit normals of the solver's panels, and the mesh panel behind solver panel i.
  std::vector<Eigen::Vector3d> normals() const;
  int meshPanel(int i) const;

  /// Pressure force and moment about `origin` on the wetted panels: F = −∮ p n dS,
  /// p − p∞ = −ρ (V·∇φ + ½|∇φ|²) [N, N m].
  Eigen::Matrix<double, 6, 1> pressureLoads(const FlowSolution& flow, const Eigen::Vector3d& V, double rho,
                                            const Eigen::Vector3d& origin) const;

  /// 6×6 added-mass matrix about `origin` (body axes, SI) from the unit-motion potentials.
  Eigen::Matrix<double, 6, 6> addedMass(double rho, const Eigen::Vector3d& origin) const;

  /// Trefftz-plane analysis of the wakes (strengths flow.wakeStrength when set, else the
  /// trailing-edge jumps of flow.phi) for an onset flow of speed U along −x: lift
  /// L = ρ U ∑ Γ Δs (along each strip's upper normal) and induced drag D = −(ρ/2) ∑ Γ ∂φ/∂n Δs.
  /// A sheet whose root lies on the hull continues in the Trefftz plane from its root to the
  /// hull's axis with its root circulation (the trace behind a closed body, which carries the root
  /// circulation aft and sheds it across its axis); those pieces enter the drag, not the lift.
  struct Trefftz {
    double lift = 0, inducedDrag = 0;     ///< [N]
    std::vector<double> gamma, position;  ///< Γ per wake strip [m²/s] and strip-centre y [m]
  };
  Trefftz trefftz(const FlowSolution& flow, double U, double rho) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace manta::cfd
