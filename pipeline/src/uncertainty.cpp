#include "manta/pipeline/uncertainty.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "manta/common/input_error.hpp"

namespace manta::pipeline {

namespace co = manta::coefficients;

void DiscretisationStudyOptions::validate() const {
  if (!(ratio >= 1.1 && ratio <= 2.5))
    throw std::invalid_argument("uncertainty: the refinement ratio must be in [1.1, 2.5] (ITTC: √2 to 2)");
  gci.validate();
}

std::array<cfd::MeshOptions, 3> refinedMeshes(const cfd::MeshOptions& fine, double ratio) {
  DiscretisationStudyOptions check;
  check.ratio = ratio;
  check.validate();
  std::array<cfd::MeshOptions, 3> m{fine, fine, fine};
  for (int k = 1; k < 3; ++k) {
    const double f = std::pow(ratio, k);
    auto coarsen = [&](int n, int least) { return std::max(least, int(std::lround(n / f))); };
    m[k].hullAxial = coarsen(fine.hullAxial, 4);
    m[k].hullCircumferential = std::max(8, 4 * int(std::lround(fine.hullCircumferential / f / 4)));
    m[k].wingChordwise = coarsen(fine.wingChordwise, 2);
    m[k].wingSpanwise = coarsen(fine.wingSpanwise, 1);
    m[k].validate();
  }
  return m;
}

namespace {

bool sameCondition(const co::CaptiveCondition& a, const co::CaptiveCondition& b) {
  return a.test == b.test && a.speed == b.speed && a.drift == b.drift && a.incidence == b.incidence &&
         a.armRadius == b.armRadius && a.rudder == b.rudder && a.sternPlanes == b.sternPlanes &&
         a.bowPlanes == b.bowPlanes;
}

// The study of every coefficient that the three meshes all have (values by name, finest first).
std::vector<CoefficientUncertainty> coefficientStudies(const std::array<std::map<std::string, double>, 3>& value,
                                                       double r21, double r32, const co::GridConvergenceOptions& gci) {
  std::vector<CoefficientUncertainty> out;
  for (const auto& [name, fine] : value[0]) {
    if (!value[1].count(name) || !value[2].count(name)) continue;
    CoefficientUncertainty c;
    c.name = name;
    c.values = {fine, value[1].at(name), value[2].at(name)};
    c.study = co::gridConvergence(c.values[0], c.values[1], c.values[2], r21, r32, gci);
    out.push_back(c);
  }
  return out;
}

}  // namespace

DiscretisationStudy discretisationStudy(const std::array<std::vector<cfd::CaptiveRun>, 3>& runs,
                                        const std::array<std::vector<co::FittedCoefficient>, 3>& fitted,
                                        const std::array<Eigen::Matrix<double, 6, 6>, 3>& addedMass,
                                        const std::array<int, 3>& panels, const DiscretisationStudyOptions& o) {
  o.validate();
  if (!(panels[0] > panels[1] && panels[1] > panels[2] && panels[2] > 0))
    throw std::invalid_argument("uncertainty: the meshes' panel counts must fall from the finest to the coarsest");
  DiscretisationStudy s;
  s.panels = panels;
  // A surface mesh: h ∝ N^(-1/2) (Celik et al. 2008, eq. 1 with D = 2).
  s.r21 = std::sqrt(double(panels[0]) / panels[1]);
  s.r32 = std::sqrt(double(panels[1]) / panels[2]);
  if (runs[0].size() != runs[1].size() || runs[0].size() != runs[2].size())
    throw std::invalid_argument("uncertainty: the three meshes ran different matrices");
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    if (!sameCondition(runs[0][i].condition, runs[1][i].condition) ||
        !sameCondition(runs[0][i].condition, runs[2][i].condition))
      throw std::invalid_argument(fmt::format("uncertainty: run {} is not the same condition on the three meshes", i));
    LoadUncertainty l;
    l.condition = runs[0][i].condition;
    for (int m = 0; m < 3; ++m) l.panels[m] = runs[m][i].panels;
    for (int k = 0; k < 6; ++k)
      l.prime[k] =
          co::gridConvergence(runs[0][i].prime[k], runs[1][i].prime[k], runs[2][i].prime[k], s.r21, s.r32, o.gci);
    s.runs.push_back(l);
  }
  std::array<std::map<std::string, double>, 3> value;
  for (int m = 0; m < 3; ++m) {
    for (const auto& c : fitted[m]) value[m][c.name] = c.value;
    for (const auto& [key, i, j] : co::kAddedMassTerms) value[m][key] = -addedMass[m](i, j);
  }
  s.coefficients = coefficientStudies(value, s.r21, s.r32, o.gci);
  return s;
}

DiscretisationStudy storedGridStudy(const co::Database& db, const std::array<std::int64_t, 3>& campaigns, double length,
                                    const DiscretisationStudyOptions& o) {
  o.validate();
  const std::string file = db.file().string();
  const auto summary = db.summary();
  std::array<const co::Database::CampaignSummary*, 3> info{};
  for (int m = 0; m < 3; ++m) {
    for (const auto& c : summary.campaigns)
      if (c.id == campaigns[std::size_t(m)]) info[std::size_t(m)] = &c;
    if (!info[std::size_t(m)])
      throw InputError(file, "campaigns", fmt::format("no campaign {}", campaigns[std::size_t(m)]));
  }
  if (info[0]->solver != info[1]->solver || info[0]->solver != info[2]->solver)
    throw InputError(file, "campaigns", "the three campaigns come from different solvers");
  DiscretisationStudy s;
  s.dimension = info[0]->solver == "openfoam" ? 3 : 2;
  s.sizeName = s.dimension == 3 ? "cells" : "panels";
  const double D = s.dimension;
  std::array<std::vector<cfd::CaptiveRun>, 3> runs;
  for (int m = 0; m < 3; ++m) runs[std::size_t(m)] = db.runs(campaigns[std::size_t(m)]);
  // The conditions of the finest campaign that the other two ran as well.
  std::array<double, 3> sizeSum{};
  for (const auto& fine : runs[0]) {
    const cfd::CaptiveRun* match[3] = {&fine, nullptr, nullptr};
    for (int m = 1; m < 3; ++m)
      for (const auto& r : runs[std::size_t(m)])
        if (sameCondition(r.condition, fine.condition)) match[m] = &r;
    if (!match[1] || !match[2]) continue;
    LoadUncertainty l;
    l.condition = fine.condition;
    for (int m = 0; m < 3; ++m)
      l.panels[std::size_t(m)] = match[m]->panels, sizeSum[std::size_t(m)] += match[m]->panels;
    if (!(l.panels[0] > l.panels[1] && l.panels[1] > l.panels[2] && l.panels[2] > 0))
      throw InputError(file, "runs",
                       fmt::format("{} {}: the grids do not refine from campaign {} to {} ({} / {} / {} {})",
                                   co::toString(fine.condition.test), fine.condition.speed, campaigns[2], campaigns[0],
                                   l.panels[0], l.panels[1], l.panels[2], s.sizeName));
    const double r21 = std::pow(l.panels[0] / l.panels[1], 1 / D), r32 = std::pow(l.panels[1] / l.panels[2], 1 / D);
    for (int k = 0; k < 6; ++k)
      l.prime[std::size_t(k)] =
          co::gridConvergence(match[0]->prime[k], match[1]->prime[k], match[2]->prime[k], r21, r32, o.gci);
    s.runs.push_back(l);
  }
  if (s.runs.empty()) throw InputError(file, "runs", "the three campaigns have no condition in common");
  const double n = double(s.runs.size());
  for (int m = 0; m < 3; ++m) s.panels[std::size_t(m)] = int(std::lround(sizeSum[std::size_t(m)] / n));
  s.r21 = std::pow(sizeSum[0] / sizeSum[1], 1 / D);  // the mean grid sizes, unrounded
  s.r32 = std::pow(sizeSum[1] / sizeSum[2], 1 / D);
  std::array<std::map<std::string, double>, 3> value;
  for (int m = 0; m < 3; ++m) {
    auto fit = db.latestFit(campaigns[std::size_t(m)]);
    if (fit.empty()) {
      if (!(length > 0))
        throw InputError(file, "fits",
                         fmt::format("campaign {} has no stored fit: give the reference length to fit its runs",
                                     campaigns[std::size_t(m)]));
      co::CaptiveTable t;
      t.source = fmt::format("{} campaign {}", file, campaigns[std::size_t(m)]);
      t.runs = runs[std::size_t(m)];
      co::ExtractionOptions eo;
      eo.length = length;
      fit = co::extractCoefficients(t, eo);
    }
    for (const auto& c : fit) value[std::size_t(m)][c.name] = c.value;
  }
  s.coefficients = coefficientStudies(value, s.r21, s.r32, o.gci);
  return s;
}

std::string DiscretisationStudy::method(const CoefficientUncertainty& c) const {
  const auto& g = c.study;
  return fmt::format("three-mesh study ({} / {} / {} {}, r21 = {:.3f}, r32 = {:.3f}): {}{}{}", panels[0], panels[1],
                     panels[2], sizeName, r21, r32, co::toString(g.convergence),
                     g.convergence == co::Convergence::Monotone
                         ? fmt::format(", p = {:.2f}, F_s = {}", g.observedOrder, g.safetyFactor)
                         : std::string(),
                     g.flagged ? " (FLAGGED: " + g.note + ")" : std::string());
}

std::string discretisationStudyJson(const DiscretisationStudy& s) {
  using nlohmann::json;
  auto study = [](const co::GridConvergence& g) {
    return json{{"convergence", co::toString(g.convergence)},
                {"R", std::isfinite(g.R) ? json(g.R) : json(nullptr)},
                {"observed_order", g.observedOrder},
                {"order_used", g.orderUsed},
                {"extrapolated", g.extrapolated},
                {"u_num", g.uncertainty},
                {"gci", g.gci},
                {"safety_factor", g.safetyFactor},
                {"flagged", g.flagged},
                {"note", g.note}};
  };
  json runs = json::array();
  for (const auto& r : s.runs) {
    json loads = json::object();
    const char* names[6] = {"Xp", "Yp", "Zp", "Kp", "Mp", "Np"};
    for (int k = 0; k < 6; ++k) loads[names[k]] = study(r.prime[k]);
    const auto& c = r.condition;
    runs.push_back({{"test", std::string(co::toString(c.test))},
                    {"speed_m_s", c.speed},
                    {"drift_rad", c.drift},
                    {"incidence_rad", c.incidence},
                    {"arm_radius_m", c.armRadius},
                    {"rudder_rad", c.rudder},
                    {"stern_planes_rad", c.sternPlanes},
                    {"bow_planes_rad", c.bowPlanes},
                    {"loads", loads}});
  }
  json coefs = json::array();
  for (const auto& c : s.coefficients) {
    json e = study(c.study);
    e["name"] = c.name;
    e["values_fine_medium_coarse"] = c.values;
    coefs.push_back(e);
  }
  const json doc{
      {"format", "manta.discretisation_study"},
      {"version", 1},
      {"panels_fine_medium_coarse", s.panels},
      {"grid_size", s.sizeName},
      {"dimension", s.dimension},
      {"r21", s.r21},
      {"r32", s.r32},
      {"estimator", "Roache (1998) GCI, Celik et al. (2008) procedure; ITTC 7.5-03-01-01 convergence conditions"},
      {"coefficients", coefs},
      {"runs", runs}};
  return doc.dump(1) + "\n";
}

std::string discretisationStudyTable(const DiscretisationStudy& s, const std::vector<co::FittedCoefficient>& fineFits) {
  std::map<std::string, double> sigma;
  for (const auto& c : fineFits) sigma[c.name] = c.standardError;
  std::string t = fmt::format("discretisation uncertainty: {} / {} / {} {}, r21 = {:.3f}, r32 = {:.3f}\n", s.panels[0],
                              s.panels[1], s.panels[2], s.sizeName, s.r21, s.r32);
  t += fmt::format("{:>10} {:>12} {:>10} {:>10} {:>8} {:>12} {:>6}  {}\n", "coef", "value", "fit σ", "U_num", "U/|v|",
                   "extrapolated", "p", "convergence");
  for (const auto& c : s.coefficients) {
    const auto& g = c.study;
    const auto it = sigma.find(c.name);
    t += fmt::format("{:>10} {:>12.6f} {:>10} {:>10.2e} {:>7.1f}% {:>12.6f} {:>6.2f}  {}{}\n", c.name, c.values[0],
                     it != sigma.end() ? fmt::format("{:.2e}", it->second) : std::string("-"), g.uncertainty,
                     c.values[0] != 0 ? 100 * g.uncertainty / std::abs(c.values[0]) : 0.0, g.extrapolated,
                     g.observedOrder, co::toString(g.convergence), g.flagged ? "  FLAGGED" : "");
  }
  return t;
}

}  // namespace manta::pipeline
