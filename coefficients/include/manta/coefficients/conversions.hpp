// Conversions between prime systems: reference length and moment origin (spec §2.7).
//
// Both are exact for every term the transformation maps onto existing keys. A change of
// origin by c (new origin c metres FORWARD of the old one) substitutes the old-origin
// velocities v = v' - c r, w = w' + c q (and v̇, ẇ likewise) and transfers moments
// N' = N - c Y, M' = M + c Z (K is unchanged), which is Newton–Euler for a rigid shift
// along x. Terms of |v|, |w| or the cross-flow speed (v^2+w^2)^(1/2) do not stay in the
// term family under that substitution: the conversion refuses a non-zero one (use the
// strip representation, which moves exactly).
#pragma once

#include <string>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/terms.hpp"

namespace manta::coefficients {

/// The (rho/2) L^n factor that turns the prime coefficient of `term` into SI.
double dimensionalFactor(const Term& term, double rho, double length);

/// Prime value of `term` on reference length `toLength` given its value on `fromLength`:
/// c2 = c1 (L1/L2)^n.
double rescaleToLength(const Term& term, double value, double fromLength, double toLength);

/// The same set on another reference length [m]; `lengthName` labels it (e.g. "L_OA").
CoefficientSet withReferenceLength(const CoefficientSet& set, double newLength, const std::string& lengthName);

/// The same set about another moment origin, given as a distance aft of the nose [m].
/// Moves coefficients, mass properties (cg, cb, inertia by the parallel-axis theorem)
/// and cross-flow strips. Throws std::invalid_argument naming a term it cannot move.
CoefficientSet withOrigin(const CoefficientSet& set, double newOriginAftOfNose);

/// The set on another reference system: moved to `originAftOfNose` first, then expressed on
/// `length` (each step only when it changes something).
CoefficientSet onReference(const CoefficientSet& set, double length, const std::string& lengthName,
                           double originAftOfNose);

/// Nondimensional mass properties of spec §2.2 for reporting: m', x'_G, I'.
struct PrimeMass {
  double m = 0, xG = 0, yG = 0, zG = 0, Ix = 0, Iy = 0, Iz = 0;
};
PrimeMass primeMass(const CoefficientSet& set);

}  // namespace manta::coefficients
