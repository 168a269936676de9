// The closed forms of spec §4.1–4.2 on any scalar type: double for the indices themselves,
// ceres::Jet for their exact derivatives (sensitivity.cpp). Private to manta_maneuvers.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/conversions.hpp"

namespace manta::maneuvers::detail {

struct PrimeBody {
  double m, mxG, Iy, Iz;
};

inline PrimeBody primeBody(const coefficients::CoefficientSet& s) {
  const auto pm = coefficients::primeMass(s);
  return {pm.m, pm.m * pm.xG, pm.Iy, pm.Iz};
}

template <class T>
struct HorizontalCore {
  T A, B, C, Gh, leverSway, leverYaw, rPerRudder, vPerRudder;
};

/// `get(key)` gives the prime coefficient as a T.
template <class T, class Get>
HorizontalCore<T> horizontalCore(const Get& get, const PrimeBody& b) {
  const T Yv = get("Yv"), Yr = get("Yr"), Nv = get("Nv"), Nr = get("Nr");
  const T Yvd = get("Yvdot"), Yrd = get("Yrdot"), Nvd = get("Nvdot"), Nrd = get("Nrdot");
  const T Ydr = get("Ydr"), Ndr = get("Ndr");
  HorizontalCore<T> h;
  // Characteristic equation of spec §4.1.
  h.A = (b.m - Yvd) * (b.Iz - Nrd) - (b.mxG - Yrd) * (b.mxG - Nvd);
  h.B = -(b.m - Yvd) * (Nr - b.mxG) - (b.Iz - Nrd) * Yv + (b.mxG - Yrd) * Nv + (b.mxG - Nvd) * (Yr - b.m);
  h.C = Yv * (Nr - b.mxG) - Nv * (Yr - b.m);
  h.Gh = 1.0 - Nv * (Yr - b.m) / (Yv * (Nr - b.mxG));
  h.leverSway = Nv / Yv;
  h.leverYaw = (Nr - b.mxG) / (Yr - b.m);
  h.rPerRudder = (Nv * Ydr - Yv * Ndr) / h.C;
  h.vPerRudder = (Ndr * (Yr - b.m) - Ydr * (Nr - b.mxG)) / h.C;
  return h;
}

template <class T>
struct VerticalCore {
  T a3, a2, a1, a0, Gv, leverHeave, leverPitch, Mtheta;
  std::optional<T> criticalSpeed, minimumStableSpeed, staticCriticalSpeed;
  bool stableAtSomeSpeed = false;
};

/// BGW = z_G W − z_B B [N m]; rho, L, U SI.
template <class T, class Get>
VerticalCore<T> verticalCore(const Get& get, const PrimeBody& b, double BGW, double rho, double L, double U) {
  using std::sqrt;
  const T Zw = get("Zw"), Zq = get("Zq"), Mw = get("Mw"), Mq = get("Mq");
  const T Zwd = get("Zwdot"), Zqd = get("Zqdot"), Mwd = get("Mwdot"), Mqd = get("Mqdot");
  VerticalCore<T> v;
  v.Mtheta = T(-BGW / (0.5 * rho * std::pow(L, 3) * U * U));
  // Characteristic cubic of spec §4.2.
  v.a3 = (b.m - Zwd) * (b.Iy - Mqd) - (b.mxG + Zqd) * (b.mxG + Mwd);
  v.a2 = -(b.m - Zwd) * (Mq - b.mxG) - (b.Iy - Mqd) * Zw - (b.mxG + Zqd) * Mw - (b.mxG + Mwd) * (Zq + b.m);
  v.a1 = Zw * (Mq - b.mxG) - Mw * (Zq + b.m) + v.Mtheta * (Zwd - b.m);
  v.a0 = v.Mtheta * Zw;
  v.Gv = 1.0 - Mw * (Zq + b.m) / (Zw * (Mq - b.mxG));
  v.leverHeave = -Mw / Zw;
  v.leverPitch = -(Mq - b.mxG) / (Zq + b.m);
  // Speeds at which BG keeps the plane stable. With x = 1/U², M'_θ = −K x (K = (z_G W − z_B B) /
  // (ρ/2 L³)), so a1 = A1 + K x (m' − Z'ẇ), a0 = −K x Z'w and the oscillatory Routh–Hurwitz term
  // a2 a1 − a3 a0 = a2 A1 + K x [a2 (m' − Z'ẇ) + a3 Z'w] are all linear in x: each condition holds
  // on a half-line of x, and their intersection is the stable range of speeds (a3, a2 do not
  // depend on U). The bound that binds sets U*, so U*'s derivative is that bound's.
  if (BGW > 0 && v.a3 > 0.0) {
    const double K = BGW / (0.5 * rho * std::pow(L, 3));
    const T A1 = Zw * (Mq - b.mxG) - Mw * (Zq + b.m);
    T xLo(0.0), xHi(std::numeric_limits<double>::infinity());
    bool possible = v.a2 > 0.0;
    // c0 + c1 x > 0 for x in [0, ∞): narrows [xLo, xHi].
    auto require = [&](const T& c0, const T& c1) {
      if (c1 > 0.0) {
        const T x = -c0 / c1;
        if (x > xLo) xLo = x;
      } else if (c1 < 0.0) {
        const T x = -c0 / c1;
        if (x < xHi) xHi = x;
      } else if (!(c0 > 0.0)) {
        possible = false;
      }
    };
    require(A1, K * (b.m - Zwd));                              // a1 > 0
    require(T(0.0), -K * Zw);                                  // a0 > 0 (x > 0)
    require(v.a2 * A1, K * (v.a2 * (b.m - Zwd) + v.a3 * Zw));  // a2 a1 > a3 a0
    if (possible && xLo < xHi) {
      v.stableAtSomeSpeed = true;
      if (xLo > 0.0) v.criticalSpeed = 1.0 / sqrt(xLo);  // stable below U*
      if (xHi < std::numeric_limits<double>::infinity()) v.minimumStableSpeed = 1.0 / sqrt(xHi);
    }
    // The classical static limit (a1 = 0 alone), for comparison with the literature.
    if (A1 < 0.0) v.staticCriticalSpeed = sqrt(K * (b.m - Zwd) / -A1);
  }
  return v;
}

}  // namespace manta::maneuvers::detail
