#include "manta/coefficients/extraction.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/terms.hpp"
#include "manta/common/units.hpp"

namespace manta::coefficients {

void ExtractionOptions::validate() const {
  if (!(length > 0)) throw std::invalid_argument("extraction: length (L of the prime system) must be positive");
  if (minimumPoints < 3) throw std::invalid_argument("extraction: minimumPoints must be at least 3");
  fit.validate();
}

namespace {
// The row of the fit's covariance matrix that belongs to `name`, by the other terms' names.
std::map<std::string, double> covarianceOf(const FitResult& f, const std::string& name) {
  std::map<std::string, double> row;
  const auto i = std::find(f.names.begin(), f.names.end(), name) - f.names.begin();
  for (std::size_t j = 0; j < f.names.size(); ++j) row[f.names[j]] = f.covariance(i, Eigen::Index(j));
  return row;
}

// A run of a test-by-test sweep moves only its test's own variable: a rudder run in drift (a
// combined run of a tank matrix) belongs to the joint fit, not to the rudder or drift sweep.
bool onlySwept(const CaptiveRun& r) {
  const auto& c = r.condition;
  const bool drift = c.drift != 0, incidence = c.incidence != 0, arm = c.armRadius != 0, rudder = c.rudder != 0,
             planes = c.sternPlanes != 0, bow = c.bowPlanes != 0;
  const int others =
      drift * (c.test != CaptiveTest::Drift) + incidence * (c.test != CaptiveTest::Incidence) +
      arm * (c.test != CaptiveTest::ArmYaw && c.test != CaptiveTest::ArmPitch && c.test != CaptiveTest::Roll) +
      rudder * (c.test != CaptiveTest::Rudder) + planes * (c.test != CaptiveTest::SternPlanes) + bow;
  return others == 0;
}
}  // namespace

std::vector<FittedCoefficient> extractCoefficients(const CaptiveTable& table, const ExtractionOptions& o) {
  o.validate();
  std::vector<FittedCoefficient> out;
  // One sweep: the rows of `test`, their regressor x, and for each load index k the linear
  // coefficient name and its quadratic companion.
  // One sweep: the rows of `test`, their regressor x (the motion variable `var`, written with a
  // prime when it is a nondimensional motion), and for each load index k its linear term
  // (e.g. "Yv"); the nonlinear companion is named from it: Yv|v| (Feldman) or Yvvv (cubic).
  // The seed's rotary tests run at one sign of r′ only, so those fits go through the origin (the
  // straight tow has no side force), as the seed prescribes; with both senses an offset is fitted
  // too (below). Static and control sweeps are symmetric.
  const bool cubic = o.nonlinear == ExtractionOptions::Nonlinear::Cubic;
  auto sweep = [&](CaptiveTest test, const std::string& var, bool primed, auto regressor,
                   const std::vector<std::pair<int, std::string>>& fits) {
    std::vector<double> x;
    std::vector<const CaptiveRun*> rows;
    for (const auto& r : table.runs)
      if (r.condition.test == test && onlySwept(r)) x.push_back(regressor(r)), rows.push_back(&r);
    if (rows.empty()) return;
    if (int(rows.size()) < o.minimumPoints)
      throw InputError(table.source, std::string(toString(test)),
                       std::to_string(rows.size()) + " runs are too few for a two-term fit (at least " +
                           std::to_string(o.minimumPoints) + ")");
    std::vector<double> xx;
    for (double v : x) xx.push_back(cubic ? v * v * v : v * std::abs(v));
    // An arm sweep with rotations of both senses gets a constant term as well: a vehicle without
    // top–bottom symmetry (a sail) has loads at zero rotation, and the one-sided seed radii would
    // otherwise fold that offset into the slope. (Drift and incidence sweeps are symmetric, so an
    // offset is orthogonal to their odd regressors.)
    const bool bothSenses = std::any_of(x.begin(), x.end(), [](double v) { return v < 0; }) &&
                            std::any_of(x.begin(), x.end(), [](double v) { return v > 0; });
    const bool intercept = (test == CaptiveTest::ArmYaw || test == CaptiveTest::ArmPitch) && bothSenses;
    const std::vector<double> ones(x.size(), 1.0);
    const std::string X = var + (primed ? "'" : "");
    for (const auto& [k, linear] : fits) {
      const std::string quadratic = cubic ? linear + var + var : linear + "|" + var + "|";
      const std::string offset = linear + "_0";  // the load at zero rotation (fit-only, not a catalogue term)
      const std::string model = std::string(1, linear[0]) + "' = " + (intercept ? offset + " + " : "") + linear + " " +
                                X + " + " + quadratic + " " + (cubic ? X + "^3" : X + "|" + X + "|");
      std::vector<double> y;
      for (const auto* r : rows) y.push_back(r->prime[k]);
      FitResult f;
      try {
        f = intercept ? fitLinear({linear, quadratic, offset}, {x, xx, ones}, y, o.fit)
                      : fitLinear({linear, quadratic}, {x, xx}, y, o.fit);
      } catch (const std::invalid_argument& e) {
        throw InputError(table.source, std::string(toString(test)) + " / " + linear, e.what());
      }
      for (const auto& name : f.names)
        out.push_back({name,
                       f[name],
                       f.errorOf(name),
                       f.rSquared,
                       f.points,
                       f.xMin,
                       f.xMax,
                       model,
                       covarianceOf(f, name),
                       {},
                       {}});
    }
  };
  const auto armRate = [&](const CaptiveRun& r) { return o.length / r.condition.armRadius; };
  // Roll moments (K′v, K′δr: the sail's and the rudders' side forces act off the axis) are fitted
  // where the sweeps give them, so a set takes no roll coefficient from elsewhere.
  sweep(CaptiveTest::Drift, "v", true, [](const CaptiveRun& r) { return -std::sin(r.condition.drift); },
        {{1, "Yv"}, {5, "Nv"}, {3, "Kv"}});
  sweep(CaptiveTest::Incidence, "w", true, [](const CaptiveRun& r) { return std::sin(r.condition.incidence); },
        {{2, "Zw"}, {4, "Mw"}});
  sweep(CaptiveTest::ArmYaw, "r", true, armRate, {{1, "Yr"}, {5, "Nr"}, {3, "Kr"}});
  sweep(CaptiveTest::ArmPitch, "q", true, armRate, {{2, "Zq"}, {4, "Mq"}});
  // Steady roll about the x axis (p′ = L/R): the roll damping and its nonlinear part (the fins' and
  // sail's cross-flow drag), and the side force and yaw moment of rolling (a sail off the axis).
  sweep(CaptiveTest::Roll, "p", true, armRate, {{3, "Kp"}, {1, "Yp"}, {5, "Np"}});
  sweep(CaptiveTest::Rudder, "dr", false, [](const CaptiveRun& r) { return r.condition.rudder; },
        {{1, "Ydr"}, {5, "Ndr"}, {3, "Kdr"}});
  sweep(CaptiveTest::SternPlanes, "ds", false, [](const CaptiveRun& r) { return r.condition.sternPlanes; },
        {{2, "Zds"}, {4, "Mds"}});
  // X′uu: the straight tows at their speeds; X′ = X′uu u′² with u′ = 1, fitted as a constant.
  std::vector<double> ones, xs;
  for (const auto& r : table.runs)
    if (r.condition.test == CaptiveTest::Straight && onlySwept(r)) ones.push_back(1.0), xs.push_back(r.prime[0]);
  if (ones.size() >= 2) {
    const FitResult f = fitLinear({"Xuu"}, {ones}, xs, o.fit);
    out.push_back({"Xuu",
                   f["Xuu"],
                   f.errorOf("Xuu"),
                   f.rSquared,
                   f.points,
                   1.0,
                   1.0,
                   "X' = Xuu u'^2 (straight tows)",
                   covarianceOf(f, "Xuu"),
                   {},
                   {}});
  }
  // The drag of the deflected surfaces, X = (ρ/2) L² X′δδ u² δ²: X′ = X′0 + X′δδ δ² over the sweep's runs
  // (one speed), so the resistance's Reynolds dependence stays in the constant X′0.
  auto deflectionDrag = [&](CaptiveTest test, const std::string& name, auto angle) {
    std::vector<double> squared, axial;
    for (const auto& r : table.runs)
      if (r.condition.test == test && onlySwept(r)) squared.push_back(angle(r) * angle(r)), axial.push_back(r.prime[0]);
    const auto [lo, hi] = std::minmax_element(squared.begin(), squared.end());
    if (squared.size() < 3 || !(*hi > *lo)) return;
    FitResult f;
    try {
      f = fitLinear({name, name + "_0"}, {squared, std::vector<double>(squared.size(), 1.0)}, axial, o.fit);
    } catch (const std::invalid_argument& e) {
      throw InputError(table.source, std::string(toString(test)) + " / " + name, e.what());
    }
    out.push_back({name,
                   f[name],
                   f.errorOf(name),
                   f.rSquared,
                   f.points,
                   std::sqrt(*lo),
                   std::sqrt(*hi),
                   "X' = X'0 + " + name + " d^2 (one speed)",
                   covarianceOf(f, name),
                   {},
                   {}});
  };
  deflectionDrag(CaptiveTest::Rudder, "Xdrdr", [](const CaptiveRun& r) { return r.condition.rudder; });
  deflectionDrag(CaptiveTest::SternPlanes, "Xdsds", [](const CaptiveRun& r) { return r.condition.sternPlanes; });
  return out;
}

std::vector<FittedCoefficient> jointFit(const CaptiveTable& table, char equation, const ExtractionOptions& o) {
  o.validate();
  const bool lateral = equation == 'Y' || equation == 'N';
  if (!lateral && equation != 'Z' && equation != 'M')
    throw std::invalid_argument("jointFit: equation must be Y, N, Z or M");
  const int k = equation == 'Y' ? 1 : equation == 'N' ? 5 : equation == 'Z' ? 2 : 4;
  const std::string E(1, equation);
  const std::vector<std::string> names =
      lateral ? std::vector<std::string>{E + "v", E + "r", E + "dr", E + "v|v|", E + "r|r|", E + "dr|dr|"}
              : std::vector<std::string>{E + "w", E + "q", E + "ds", E + "w|w|", E + "q|q|", E + "ds|ds|"};
  std::vector<std::vector<double>> cols(6);
  std::vector<double> y;
  for (const auto& r : table.runs) {
    const bool uses =
        r.condition.test == CaptiveTest::Straight ||
        (lateral ? (r.condition.test == CaptiveTest::Drift || r.condition.test == CaptiveTest::ArmYaw ||
                    r.condition.test == CaptiveTest::Rudder)
                 : (r.condition.test == CaptiveTest::Incidence || r.condition.test == CaptiveTest::ArmPitch ||
                    r.condition.test == CaptiveTest::SternPlanes));
    if (!uses) continue;
    // Motion variables of the run: the velocity angle, the rotation L/R and the deflection.
    const bool arm = r.condition.test == (lateral ? CaptiveTest::ArmYaw : CaptiveTest::ArmPitch);
    const double x[3] = {lateral ? -std::sin(r.condition.drift) : std::sin(r.condition.incidence),
                         arm && r.condition.armRadius != 0 ? o.length / r.condition.armRadius : 0.0,
                         lateral ? r.condition.rudder : r.condition.sternPlanes};
    for (int j = 0; j < 3; ++j) cols[j].push_back(x[j]), cols[j + 3].push_back(x[j] * std::abs(x[j]));
    y.push_back(r.prime[k]);
  }
  // Terms the table does not excite (no yaw-arm runs, say) are left out, not fitted to zero.
  std::vector<std::string> used;
  std::vector<std::vector<double>> usedCols;
  for (std::size_t j = 0; j < names.size(); ++j)
    if (std::any_of(cols[j].begin(), cols[j].end(), [](double v) { return v != 0; }))
      used.push_back(names[j]), usedCols.push_back(cols[j]);
  if (used.empty()) throw InputError(table.source, "joint fit of " + E, "no run excites this equation");
  FitOptions fo = o.fit;
  fo.linearSolver = FitOptions::LinearSolver::SparseNormalCholesky;
  FitResult f;
  try {
    f = fitLinear(used, usedCols, y, fo);
  } catch (const std::invalid_argument& e) {
    throw InputError(table.source, "joint fit of " + E, e.what());
  }
  std::vector<FittedCoefficient> out;
  for (std::size_t j = 0; j < used.size(); ++j)
    out.push_back({used[j],
                   f.value[Eigen::Index(j)],
                   f.standardError[Eigen::Index(j)],
                   f.rSquared,
                   f.points,
                   *std::min_element(usedCols[j].begin(), usedCols[j].end()),
                   *std::max_element(usedCols[j].begin(), usedCols[j].end()),
                   "joint " + E + "' over all " + (lateral ? "horizontal" : "vertical") + "-plane tests",
                   covarianceOf(f, used[j]),
                   {},
                   {}});
  return out;
}

}  // namespace manta::coefficients

namespace manta::coefficients {

namespace {
// The fitted catalogue terms into s (the strips' quadratic ones skipped); returns the names taken.
std::vector<std::string> takeFitted(CoefficientSet& s, const std::vector<FittedCoefficient>& fitted,
                                    const std::string& source) {
  const bool strips = !s.strips.empty();
  // A catalogue term the set takes: fit-only companions (e.g. Ydr|dr|) are not catalogue terms. With
  // cross-flow strips the nonlinear sway, heave, pitch and yaw terms are the strips'; the strips act on
  // the axis and carry no roll moment (and no X), so those equations' nonlinear terms are taken.
  auto takes = [&](const std::string& name) {
    const auto t = findTerm(name);
    if (!t) return false;
    const bool stripsCover = t->equation != Equation::K && t->equation != Equation::X;
    return !(strips && stripsCover && name.find('|') != std::string::npos);
  };
  std::vector<std::string> names;
  for (const auto& c : fitted) {
    if (!takes(c.name)) continue;
    s.set(c.name, c.value, source + ": Ceres fit, " + c.model);
    auto& e = s.coefficients[c.name];
    e.stderr_ = c.standardError;
    // The fit's covariance with the terms the set takes (the marginal of the kept ones).
    e.covariance.clear();
    for (const auto& [other, cov] : c.covariance)
      if (takes(other)) e.covariance[other] = cov;
    if (!e.covariance.empty()) e.covariance[c.name] = c.standardError * c.standardError;  // round-off below 0
    e.uNum.reset(), e.uNumMethod.clear();
    if (c.uNum) e.uNum = c.uNum, e.uNumMethod = c.uNumMethod;
    names.push_back(c.name);
  }
  return names;
}
}  // namespace

CoefficientSet overlayFitted(const CoefficientSet& base, const std::vector<FittedCoefficient>& fitted,
                             const std::string& source, std::vector<std::string>* taken) {
  CoefficientSet s = base;
  const auto names = takeFitted(s, fitted, source);
  // A covariance entry of a base value that was not replaced pairs it with a value it no longer
  // belongs with: the pairs between the two sources are dropped on both sides.
  for (auto& entry : s.coefficients) {
    const std::string& key = entry.first;  // not a structured binding: lambdas may not capture those (C++20)
    auto& c = entry.second;
    const bool mine = std::find(names.begin(), names.end(), key) != names.end();
    std::erase_if(c.covariance, [&](const auto& kv) {
      const bool other = std::find(names.begin(), names.end(), kv.first) != names.end();
      return kv.first != key && mine != other;
    });
    if (c.covariance.size() == 1) c.covariance.clear();
  }
  std::erase_if(s.estimates, [&](const Estimate& e) {
    const std::string key = e.key.rfind("coefficients.", 0) == 0 ? e.key.substr(13) : e.key;
    return std::find(names.begin(), names.end(), key) != names.end();
  });
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  s.description = base.description + " | " + std::to_string(names.size()) + " coefficients from " + source;
  s.notes.push_back(std::to_string(names.size()) + " coefficients from " + source + " (" + list +
                    "); the others as in the base (" + base.vehicleName + ")");
  s.validate();
  if (taken) *taken = names;
  return s;
}

CoefficientSet assembleSet(const CoefficientSet& base, const std::vector<FittedCoefficient>& fitted,
                           const Eigen::Matrix<double, 6, 6>& A, const std::string& source) {
  CoefficientSet s = base;
  const bool strips = !base.strips.empty();
  int taken = static_cast<int>(takeFitted(s, fitted, source).size());
  // Added masses: X'_i of acceleration j' is −m'_ij (the non-circulatory panel solution).
  for (const auto& [key, i, j] : kAddedMassTerms) {
    if (!findTerm(key)) continue;
    s.set(key, -A(i, j), source + ": panel-method added mass");
    s.coefficients[key].stderr_.reset();
    s.coefficients[key].covariance.clear();
    ++taken;
  }
  // Estimates of the base that a computed value replaced are no longer estimates.
  std::erase_if(s.estimates, [&](const Estimate& e) {
    const std::string key = e.key.rfind("coefficients.", 0) == 0 ? e.key.substr(13) : e.key;
    const auto it = s.coefficients.find(key);
    return it != s.coefficients.end() && it->second.source.rfind(source, 0) == 0;
  });
  s.description = base.description + " | hydrodynamic coefficients from " + source;
  int kept = 0;
  for (const auto& [key, c] : s.coefficients)
    if (c.source.rfind(source, 0) != 0) ++kept;
  s.notes.push_back(std::to_string(taken) + " coefficients from " + source +
                    " (fitted linear terms and panel added masses); " +
                    (kept > 0 ? "the other " + std::to_string(kept) + " coefficients, " : std::string()) +
                    "the mass properties, propulsion, control limits" +
                    std::string(strips ? " and hull cross-flow strips" : "") + " from " + base.sourceFile);
  s.validate();
  return s;
}

}  // namespace manta::coefficients
