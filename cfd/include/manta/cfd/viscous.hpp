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

/// Resistance of a vehicle at speed U: each wetted part's frictional drag ½ρU² S C_F(Re) (1 + k),
/// with Re on the hull length for the hull and on the mean chord for an appendage.
struct ResistanceBreakdown {
  struct Part {
    std::string name;
    double wettedArea = 0, reynolds = 0, frictionCoefficient = 0, formFactor = 0, drag = 0;
  };
  std::vector<Part> parts;
  double total = 0;  ///< [N]
};
ResistanceBreakdown resistance(const Vehicle& vehicle, const SurfaceMesh& mesh, double U, double rho, double nu,
                               FrictionLine line = FrictionLine::Ittc1957);

/// Allen & Perkins (1951, NACA Rep. 1048) finite-length factor η of the cross-flow drag of a
/// body of revolution, linear between η = 0.62 at L/D = 6 and 0.66 at L/D = 10 (the curve as
/// reproduced by Jorgensen 1977, NASA TR R-474), held constant outside that range.
double allenPerkinsEta(double lengthOverDiameter);

/// Viscous cross-flow loads on the hull (spec §2.5 strip form with h = b = 2R(s)): each strip
/// of the hull, at body-point velocity V + Ω × x, carries a drag ½ρ C_D 2R U_c² dx along its
/// local cross-flow; C_D = η C_dc with C_dc = 1.2, the subcritical circular-cylinder value
/// (Hoerner 1965, ch. 3). Loads about `origin` in body axes [N, N m].
Eigen::Matrix<double, 6, 1> hullCrossFlowLoads(const HullProfile& hull, const Eigen::Vector3d& V,
                                               const Eigen::Vector3d& Omega, const Eigen::Vector3d& origin, double rho,
                                               int strips = 200);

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

}  // namespace manta::cfd
