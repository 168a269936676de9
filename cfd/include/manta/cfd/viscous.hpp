// Viscous corrections of the panel method: skin friction and form drag (resistance).
//
// Each model is a published correlation, cited at its definition; none is fitted to any
// vehicle's measured data.
#pragma once

#include <string>
#include <vector>

#include "manta/cfd/mesh.hpp"

namespace manta::cfd {

/// ITTC-1957 model–ship correlation line C_F = 0.075 / (log10 Re − 2)^2 (8th ITTC, 1957).
double ittc1957(double Re);
/// Schoenherr (ATTC 1947) line 0.242 / sqrt(C_F) = log10(Re C_F), solved by Newton iteration.
double schoenherr(double Re);
/// Hoerner (1965, Fluid-Dynamic Drag, ch. 6) form factor of a streamlined body of revolution:
/// 1 + 1.5 (D/L)^1.5 + 7 (D/L)^3.
double hoernerBodyFormFactor(double diameterOverLength);
/// Hoerner (1965, ch. 6) form factor of a streamlined section: 1 + 2 t/c + 60 (t/c)^4.
double hoernerSectionFormFactor(double thicknessOverChord);

enum class FrictionLine { Ittc1957, Schoenherr };

/// Hoerner (1965, Fluid-Dynamic Drag, ch. 8, eq. 12 and fig. 23, p. 8-10) interference drag of a
/// streamlined section meeting a wall at zero lift, where the two boundary layers merge and the
/// section's pressure rise thickens them: ΔD/(q t²) = 0.75 t/c − 0.0003/(t/c)², t the section's
/// thickness at the junction [m]. Returns the drag area ΔD/q [m²]; it is floored at 0 below
/// t/c ≈ 0.074, where the correlation (made on t/c ≈ 0.10–0.57) would give a thrust.
double hoernerJunctionDragArea(double thicknessOverChord, double thickness);

struct ResistanceOptions {
  FrictionLine line = FrictionLine::Ittc1957;
  /// Each appendage's junctions (its root on the hull, a strut's tip on a ring wing) carry
  /// Hoerner's interference drag (hoernerJunctionDragArea) on the section at the junction.
  bool junctionDrag = true;
};

/// Resistance of a vehicle at speed U: each wetted part's frictional drag ½ρU² S C_F(Re) (1 + k),
/// with Re on the hull length for the hull, on the mean chord for an appendage and on the section chord
/// for a ring wing, and (ResistanceOptions::junctionDrag) each junction's interference drag as a part
/// of its own, named "<appendage> root" or "<appendage> tip", with no wetted area.
struct ResistanceBreakdown {
  struct Part {
    std::string name;
    double wettedArea = 0, reynolds = 0, frictionCoefficient = 0, formFactor = 0, drag = 0;
  };
  std::vector<Part> parts;
  double total = 0;  ///< [N]
};
ResistanceBreakdown resistance(const Vehicle& vehicle, const SurfaceMesh& mesh, double U, double rho, double nu,
                               const ResistanceOptions& options = {});

/// Allen & Perkins (1951, NACA Rep. 1048) finite-length factor η of the cross-flow drag of a
/// body of revolution, linear between η = 0.62 at L/D = 6 and 0.66 at L/D = 10 (the curve as
/// reproduced by Jorgensen 1977, NASA TR R-474), held constant outside that range.
double allenPerkinsEta(double lengthOverDiameter);

/// The hull's largest radius [m] (sampled at 1,001 stations) and its cross-flow drag coefficient
/// C_D = η C_dc = 1.2 η(L/D) of hullCrossFlowLoads below.
double hullMaxRadius(const HullProfile& hull);
double hullCrossFlowDrag(const HullProfile& hull);

/// Viscous cross-flow loads on the hull (spec §2.5 strip form with h = b = 2R(s)): each strip
/// of the hull, at body-point velocity V + Ω × x, carries a drag ½ρ C_D 2R U_c² dx along its
/// local cross-flow; C_D = η C_dc with C_dc = 1.2, the subcritical circular-cylinder value
/// (Hoerner 1965, ch. 3). Loads about `origin` in body axes [N, N m].
Eigen::Matrix<double, 6, 1> hullCrossFlowLoads(const HullProfile& hull, const Eigen::Vector3d& V,
                                               const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin, double rho,
                                               int strips = 200);

/// Hull viscous cross-flow drag acting only from station `fromStation` [m aft of the nose] to
/// the tail: Hopkins (1951) applies it aft of the separation station ξ0 (hopkinsSeparationStation),
/// Allen & Perkins (1951) over the whole length (fromStation = 0, hullCrossFlowLoads above).
Eigen::Matrix<double, 6, 1> hullCrossFlowLoadsFrom(const HullProfile& hull, double fromStation,
                                                   const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                   const Eigen::Vector3d& origin, double rho, int strips = 200);

/// Station of the most negative dS/dξ (ξ1, m aft of the nose; S = πR² the section area), found
/// on a fine grid of the profile.
double steepestAreaDecreaseStation(const HullProfile& hull);

/// Hopkins' (1951, NACA RM A51C14, "A semi-empirical method for calculating the pitching moment
/// of bodies of revolution at low Mach numbers") empirical separation station: the slender-body
/// (potential) cross force is developed from the nose to ξ0 only, with
/// ξ0 / L = 0.378 + 0.527 ξ1 / L, ξ1 the station of the steepest decrease of the section area;
/// held inside [the maximum-area station, L]. Checked against Hopkins' own statement in the test.
double hopkinsSeparationStation(const HullProfile& hull);

/// Viscous hull lift (Hopkins 1951; the large-angle factor cos(α/2) of Jorgensen 1977, NASA
/// TR R-474): the panel method gives the full potential flow, whose afterbody carries the
/// slender-body cross force f(ξ) = −ρ u d(S V_c)/dξ per unit length (Munk 1924) that a real,
/// separating afterbody does not develop. This returns minus that force aft of `separation` (ξ0),
/// strip by strip with the local body-point cross-flow V_c(ξ) = (v + x r, w − x q) and axial
/// speed u, so it enters drift, incidence and the rotating arm alike, scaled by Munk's factor
/// k2 − k1 (munkFactor) as the finite body's potential force is. For a closed tail its force is
/// −(k2 − k1) ρ u S(ξ0) V_c(ξ0) (linear in the cross-flow: Y′v = Z′w = −2 (k2 − k1) S(ξ0)/L², the
/// DATCOM §4.2.1.1 body lift slope), acting aft, which reduces the Munk moment. Loads about
/// `origin` [N, N m].
Eigen::Matrix<double, 6, 1> hullViscousLiftLoads(const HullProfile& hull, double separation, const Eigen::Vector3d& V,
                                                 const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin,
                                                 double rho, int strips = 400);

/// Munk's (1924, NACA Rep. 184) apparent-mass factor k2 − k1 of the prolate spheroid of fineness
/// ratio L/D (Lamb 1932, §373): the ratio of a finite body's potential cross force to the
/// slender-body value, as Hopkins (1951) and DATCOM §4.2.1.1 apply it.
double munkFactor(double lengthOverDiameter);

/// Thickness δ [m] of the turbulent boundary layer on a hull of revolution at station s [m aft
/// of the nose] at speed U: the momentum integral of a thin axisymmetric layer without pressure
/// gradient, d(momentum area)/ds = r0 c_f/2 (Schlichting, Boundary-Layer Theory, ch. 11 and 21),
/// with the local flat-plate skin friction c_f = 0.0592 Re_s^(−1/5), and the momentum area of a
/// 1/7-power profile with transverse curvature, δ r0 (7/72) + δ² (7/240) (thin limit δ = (72/7) θ).
/// The layer thickens where the hull radius r0 shrinks, as on a tail cone.
double hullBoundaryLayerThickness(const HullProfile& hull, double s, double U, double nu);

/// Dynamic-pressure ratio (u/U)² at distance y [m] from the wall in a layer of thickness δ with
/// the 1/7-power velocity profile u/U = (y/δ)^(1/7); 1 outside the layer.
double boundaryLayerDynamicPressureRatio(double y, double delta);

/// Slender-body interference factor K_W(B) of a fin on a circular body (Pitts, Nielsen &
/// Kaattari 1957, NACA Rep. 1307, eq. for K_W(B)): the ratio of the fin's lift in the presence
/// of the body, at the body's angle of attack, to the lift of the isolated fin; τ = a/s, body
/// radius over the fin's tip radius. 1 at τ = 0, 2 at τ = 1. It is the body's upwash on the fin.
double bodyUpwashFactor(double radiusOverTipRadius);

/// The separated afterbody's standing vortex pair (Föppl 1913; Milne-Thomson, Theoretical
/// Hydrodynamics, §13.51), in the cross-flow plane of a circle of radius a in a uniform cross-flow V:
/// two vortices of circulation ∓Γ at (d, ±l) behind it (d along V) with their images, standing on
/// Föppl's curve r² − a² = 2 r l with Γ = 4π V l (1 − a⁴/r⁴). The member taken is the one whose
/// impulse, 2ρΓ l (1 − a²/r²) per unit length, is the cross force Hopkins' model (hullViscousLiftLoads)
/// leaves in the wake, ρ (k2 − k1) π a² V: the vorticity that carries the viscous hull lift. Lengths in
/// units of a, Γ in units of V a (the pair's shape does not depend on the cross-flow speed).
struct SeparatedVortexPair {
  double downstream = 0, lateral = 0;  ///< d/a, l/a
  double circulation = 0;              ///< Γ/(V a) of the vortex at +l (negative: it turns against V)
};
SeparatedVortexPair foepplVortexPair(double munkFactor);

/// Velocity per unit cross-flow speed induced by that pair (shed where the hull's radius is a0 [m]) at
/// `point` [m] of a cross-flow plane where the hull's radius is `a` [m] (its images are in that circle):
/// 2-D, in the pair's frame (first component along the cross-flow V, second along +l). The pair's own
/// field, without the uniform stream and the local body's doublet; between the vortices it opposes V.
Eigen::Vector2d vortexPairVelocity(const SeparatedVortexPair& pair, double a0, double a, const Eigen::Vector2d& point);

/// Lift-curve slope of a symmetric section in potential flow, 2π (1 + 4/(3√3) t/c) [1/rad]: exact
/// for a Joukowski section of thickness ratio t/c (Abbott & von Doenhoff 1959, Theory of Wing
/// Sections, §4.3; Katz & Plotkin 2001, §6.7), the slope a thick section has in a panel method.
double potentialSectionLiftSlope(double thicknessRatio);

/// Measured section lift-curve slope of the low-aspect-ratio all-movable control surfaces of
/// submarine practice, 0.9 · 2π [1/rad] (Whicker & Fehlner 1958, DTMB Rep. 933, the 1.8π of their
/// lift-slope formula; used the same way by Hoerner & Borst 1985, Fluid-Dynamic Lift, ch. 3). The
/// boundary layer at the trailing edge keeps the circulation below the Kutta value.
inline constexpr double kViscousSectionLiftSlope = 0.9 * 2 * M_PI;

/// Lift-curve slope of a straight-tapered wing at low speed [1/rad] (Polhamus; DATCOM §4.1.3.2,
/// eq. 4.1.3.2-a with β = 1): C_Lα = 2πA / (2 + √(A²/κ² (1 + tan²Λ½) + 4)), κ = a0 / 2π, for
/// aspect ratio A, half-chord sweep Λ½ [rad] and section slope a0 [1/rad]. It joins the slender
/// wing's πA/2 at small A and a0 at large A.
double wingLiftSlope(double aspectRatio, double halfChordSweep, double sectionLiftSlope);

/// Viscous circulation factor of a lifting surface: the ratio of its lift-curve slope with the
/// measured section slope (kViscousSectionLiftSlope) to that with the potential-flow slope of its
/// own section (potentialSectionLiftSlope), both by wingLiftSlope. Multiplying the Kutta
/// circulation by it gives the panel method the viscous lift slope (PanelSolver::steadyMotion,
/// circulationScale). Near 1 for very low aspect ratios, whose lift does not depend on the section.
double viscousCirculationFactor(double thicknessRatio, double aspectRatio, double halfChordSweep);

/// Radial station [m] where a wing leaves the hull: the station whose mid-chord point lies on the
/// hull's surface (the wing's own rootRadius when that is already outside).
double exposedRootRadius(const Wing& wing, const HullProfile& hull);

/// The same for a wing of a vehicle: thickness ratio of its section (Section::thickness), aspect
/// ratio 2 b²/S of the exposed planform reflected in the hull (b from exposedRootRadius to the
/// tip), half-chord sweep from its leading-edge sweep and taper over that span.
double viscousCirculationFactor(const Wing& wing, const HullProfile& hull);

/// Lift-curve slope of a ring (annular) wing by lifting-line theory [1/rad], on the projected area
/// D c: C_Lα = (π a0 / 2) / (1 + a0 / (4 A)), A = D / c, a0 the section slope. The circulation
/// Γ0 cos θ round the ring sheds a cylindrical wake whose doublet sheet induces a uniform downwash
/// inside it, Γ0 / (2 R) far downstream and half that at the ring (the ring-wing lifting line of
/// Ribner 1947, J. Aero. Sci. 14, and Weissinger 1955; derivation in docs/panel_method.md). It is
/// π² at A → ∞ with a0 = 2π; for short rings slender-body theory's πA (twice the lift of a planar
/// wing of the same span) holds instead, which this formula, like any lifting line, overestimates.
double ringWingLiftSlope(double aspectRatio, double sectionLiftSlope);

/// Viscous circulation factor of a ring wing: ringWingLiftSlope with the measured section slope
/// (kViscousSectionLiftSlope) over that with its section's potential slope
/// (potentialSectionLiftSlope of ring.thickness); A = D / c with D the mean of the leading- and
/// trailing-edge diameters and c the chord. It tends to 1 for short rings (whose slender-body lift
/// does not depend on the section), as viscousCirculationFactor does for wings of low aspect ratio.
double viscousCirculationFactor(const RingWing& ring);

/// C_D of a square flat plate normal to the flow, 1.18 (Hoerner 1965, Fluid-Dynamic Drag, ch. 3).
inline constexpr double kSquarePlateNormalDrag = 1.18;

/// Nonlinear normal force of the low-aspect-ratio appendages by the cross-flow concept
/// (Flax & Lawrence 1951; Hoerner & Borst 1985, Fluid-Dynamic Lift): the attached-flow
/// lift (the panel method's) plus the drag of the planform in the flow normal to it. Each
/// element of the (deflected) mean surface, at body-point velocity V_B = V + Ω × x, carries
/// −½ρ C_Dc (V_B·n)|V_B·n| dA along its normal n, with C_Dc = kSquarePlateNormalDrag. The
/// ring wing is not included. Loads about `origin` in body axes [N, N m]. Stall is not modelled.
Eigen::Matrix<double, 6, 1> appendageCrossFlowLoads(const Vehicle& vehicle, const Eigen::Vector3d& V,
                                                    const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin,
                                                    double rho, double Cdc = kSquarePlateNormalDrag);

/// The mean-surface elements of the cross-flow model above: centre x [m], unit normal n, area
/// dA [m²]. They depend only on the (deflected) geometry, so a captive campaign builds them once
/// per deflection state (each root point costs a root-radius solve on the hull).
struct CrossFlowElement {
  Eigen::Vector3d x, n;
  double area = 0;
};
std::vector<CrossFlowElement> appendageCrossFlowElements(const Vehicle& vehicle);
/// The cross-flow loads of prepared elements (identical to the overload on the vehicle).
Eigen::Matrix<double, 6, 1> appendageCrossFlowLoads(const std::vector<CrossFlowElement>& elements,
                                                    const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                    const Eigen::Vector3d& origin, double rho,
                                                    double Cdc = kSquarePlateNormalDrag);

}  // namespace manta::cfd
