// Units and angle conversions shared by every module. SI inside manta; degrees appear only at
// the edges (vehicle files, test matrices, printed tables, plots), converted with these names
// and nothing else: one name per factor, so a reader never has to guess which way a bare
// "kDeg" goes.
#pragma once

#include <numbers>

namespace manta {

/// Radians per degree, π/180: multiply an angle in degrees by it to get radians.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
/// Degrees per radian, 180/π: multiply an angle in radians by it to get degrees.
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// An angle in degrees as radians.
constexpr double radians(double degrees) { return degrees * kRadPerDeg; }
/// An angle in radians as degrees.
constexpr double degrees(double radians) { return radians * kDegPerRad; }

/// One foot [m] (international foot), for geometry given in feet (SUBOFF, Groves 1989).
inline constexpr double kMetrePerFoot = 0.3048;

}  // namespace manta
