#include "manta/coefficients/conversions.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

namespace manta::coefficients {

double dimensionalFactor(const Term& term, double rho, double length) {
  return 0.5 * rho * std::pow(length, term.lengthPower);
}

double rescaleToLength(const Term& term, double value, double fromLength, double toLength) {
  return value * std::pow(fromLength / toLength, term.lengthPower);
}

CoefficientSet withReferenceLength(const CoefficientSet& set, double newLength, const std::string& lengthName) {
  if (!(newLength > 0)) throw std::invalid_argument("withReferenceLength: length must be positive");
  CoefficientSet out = set;
  for (auto& [key, c] : out.coefficients) {
    const Term t = *findTerm(key);
    c.value = rescaleToLength(t, c.value, set.reference.length, newLength);
    if (c.stderr_) c.stderr_ = rescaleToLength(t, *c.stderr_, set.reference.length, newLength);
  }
  out.reference.length = newLength;
  out.reference.lengthName = lengthName;
  return out;
}

namespace {

struct Monomial {
  std::vector<Var> factors;
  double weight = 1;
};

// Expands a product of factors under v -> v - c r, w -> w + c q (and the accelerations).
std::vector<Monomial> expandShift(const Term& t, double c, bool& representable) {
  std::vector<Monomial> out{{{}, 1.0}};
  representable = true;
  for (Var f : t.factorList()) {
    std::vector<std::pair<Var, double>> alts;
    switch (f) {
      case Var::v:
        alts = {{Var::v, 1.0}, {Var::r, -c}};
        break;
      case Var::w:
        alts = {{Var::w, 1.0}, {Var::q, +c}};
        break;
      case Var::vdot:
        alts = {{Var::vdot, 1.0}, {Var::rdot, -c}};
        break;
      case Var::wdot:
        alts = {{Var::wdot, 1.0}, {Var::qdot, +c}};
        break;
      case Var::abs_v:
      case Var::abs_w:
      case Var::Ucf:
        representable = (c == 0.0);
        alts = {{f, 1.0}};
        break;
      default:
        alts = {{f, 1.0}};
    }
    std::vector<Monomial> next;
    for (const auto& m : out)
      for (const auto& [var, wgt] : alts) {
        if (wgt == 0.0) continue;
        Monomial n = m;
        n.factors.push_back(var);
        n.weight *= wgt;
        next.push_back(std::move(n));
      }
    out = std::move(next);
  }
  return out;
}

}  // namespace

CoefficientSet withOrigin(const CoefficientSet& set, double newOriginAftOfNose) {
  const double c = set.reference.originAftOfNose - newOriginAftOfNose;  // new origin forward of old [m]
  const double rho = set.reference.rho, L = set.reference.length;
  const auto terms = allTerms();

  std::map<int, double> dimensional;  // term index -> SI coefficient about the new origin
  auto add = [&](Equation eq, const std::vector<Var>& factors, double value, const std::string& from) {
    int idx = termIndexFor(eq, factors);
    if (idx < 0) {
      std::string f;
      for (Var v : factors) f += std::string(f.empty() ? "" : "*") + std::string(toString(v));
      throw std::invalid_argument("withOrigin: moving " + from + " needs a " + std::string(toString(eq)) + " term in " +
                                  f + ", which the model does not have");
    }
    dimensional[idx] += value;
  };
  for (const auto& [key, coef] : set.coefficients) {
    const int i = termIndex(key);
    const Term& t = terms[i];
    const double k = coef.value * dimensionalFactor(t, rho, L);
    if (k == 0.0) {
      dimensional[i] += 0.0;
      continue;
    }
    bool ok = true;
    auto monomials = expandShift(t, c, ok);
    if (!ok)
      throw std::invalid_argument("withOrigin: " + key + " (" + t.factorString() +
                                  ") cannot be moved to another origin exactly; represent the hull's "
                                  "nonlinear cross-flow by strips instead");
    for (const auto& m : monomials) {
      add(t.equation, m.factors, k * m.weight, key);
      if (t.equation == Equation::Y) add(Equation::N, m.factors, -c * k * m.weight, key);
      if (t.equation == Equation::Z) add(Equation::M, m.factors, +c * k * m.weight, key);
    }
  }

  CoefficientSet out = set;
  std::map<std::string, Coefficient> coefs;
  bool anyChanged = false;
  for (const auto& [idx, k] : dimensional) {
    const Term& t = terms[idx];
    Coefficient nc;
    auto old = set.coefficients.find(t.name);
    if (old != set.coefficients.end()) nc = old->second;
    nc.value = k / dimensionalFactor(t, rho, L);
    if (old == set.coefficients.end()) nc.source = "derived by moving the origin";
    // Standard errors do not transfer exactly (covariances are unknown); keep the old
    // one only when the value is unchanged.
    if (old != set.coefficients.end() && std::abs(nc.value - old->second.value) > 1e-15 * std::abs(nc.value)) {
      nc.stderr_.reset();
      nc.uNum.reset();
      nc.uNumMethod.clear();
      anyChanged = true;
    }
    coefs[t.name] = nc;
  }
  // A moved value mixes the fit's terms: their covariances would need the full transformation,
  // so none is kept rather than a wrong one.
  if (anyChanged)
    for (auto& [key, c] : coefs) c.covariance.clear();
  out.coefficients = coefs;

  // Mass properties: positions relative to the new origin, inertia by the parallel-axis
  // theorem through the CG.
  const auto& mp = set.mass;
  auto shifted = [&](std::array<double, 3> p) { return std::array<double, 3>{p[0] - c, p[1], p[2]}; };
  out.mass.cg = shifted(mp.cg);
  out.mass.cb = shifted(mp.cb);
  auto inertiaAbout = [&](const std::array<double, 3>& rG, double sign) {
    // returns I_O - sign * m [(rG.rG) E - rG rG^T] components
    const double m = mp.mass;
    Inertia d;
    const double r2 = rG[0] * rG[0] + rG[1] * rG[1] + rG[2] * rG[2];
    d.Ixx = sign * m * (r2 - rG[0] * rG[0]);
    d.Iyy = sign * m * (r2 - rG[1] * rG[1]);
    d.Izz = sign * m * (r2 - rG[2] * rG[2]);
    d.Ixy = sign * m * rG[0] * rG[1];  // products defined positive: Ixy = ∫ x y dm
    d.Ixz = sign * m * rG[0] * rG[2];
    d.Iyz = sign * m * rG[1] * rG[2];
    return d;
  };
  const Inertia toG = inertiaAbout(mp.cg, -1.0), fromG = inertiaAbout(out.mass.cg, +1.0);
  const Inertia& I = mp.inertia;
  out.mass.inertia = {I.Ixx + toG.Ixx + fromG.Ixx, I.Iyy + toG.Iyy + fromG.Iyy, I.Izz + toG.Izz + fromG.Izz,
                      I.Ixy + toG.Ixy + fromG.Ixy, I.Ixz + toG.Ixz + fromG.Ixz, I.Iyz + toG.Iyz + fromG.Iyz};
  for (auto& s : out.strips) s.x -= c;
  out.reference.originAftOfNose = newOriginAftOfNose;
  return out;
}

PrimeMass primeMass(const CoefficientSet& set) {
  const double L = set.reference.length, q3 = 0.5 * set.reference.rho * std::pow(L, 3),
               q5 = 0.5 * set.reference.rho * std::pow(L, 5);
  PrimeMass p;
  p.m = set.mass.mass / q3;
  p.xG = set.mass.cg[0] / L;
  p.yG = set.mass.cg[1] / L;
  p.zG = set.mass.cg[2] / L;
  p.Ix = set.mass.inertia.Ixx / q5;
  p.Iy = set.mass.inertia.Iyy / q5;
  p.Iz = set.mass.inertia.Izz / q5;
  return p;
}

CoefficientSet onReference(const CoefficientSet& set, double length, const std::string& lengthName,
                           double originAftOfNose) {
  CoefficientSet s = set;
  if (std::abs(s.reference.originAftOfNose - originAftOfNose) > 1e-9) s = withOrigin(s, originAftOfNose);
  if (std::abs(s.reference.length - length) > 1e-9) s = withReferenceLength(s, length, lengthName);
  return s;
}

}  // namespace manta::coefficients
