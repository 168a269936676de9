#include "manta/coefficients/captive_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "manta/coefficients/coefficient_set.hpp"
#include "manta/common/files.hpp"
#include "manta/common/units.hpp"

namespace manta::coefficients {

namespace {
// Each test kind's name and the key of the variable it sweeps: the one table to extend.
struct TestName {
  CaptiveTest test;
  std::string_view name, swept;
};
constexpr TestName kTestNames[] = {{CaptiveTest::Straight, "straight", ""},
                                   {CaptiveTest::Drift, "drift", "drift_deg"},
                                   {CaptiveTest::Incidence, "incidence", "incidence_deg"},
                                   {CaptiveTest::ArmYaw, "arm_yaw", "arm_radius_m"},
                                   {CaptiveTest::ArmPitch, "arm_pitch", "arm_radius_m"},
                                   {CaptiveTest::Rudder, "rudder", "rudder_deg"},
                                   {CaptiveTest::SternPlanes, "stern_planes", "stern_planes_deg"},
                                   {CaptiveTest::Roll, "roll", "arm_radius_m"}};
static_assert(std::size(kTestNames) == std::size(kCaptiveTests), "every CaptiveTest needs its name");
}  // namespace

std::string_view toString(CaptiveTest test) {
  for (const auto& t : kTestNames)
    if (t.test == test) return t.name;
  return "unknown";
}

std::optional<CaptiveTest> captiveTestFromString(std::string_view name) {
  for (const auto& t : kTestNames)
    if (t.name == name) return t.test;
  return std::nullopt;
}

std::string_view sweptKey(CaptiveTest test) {
  for (const auto& t : kTestNames)
    if (t.test == test) return t.swept;
  return "";
}

std::string captiveTestNames() {
  std::string s;
  for (const auto& t : kTestNames) s += (s.empty() ? "" : ", ") + std::string(t.name);
  return s;
}

Eigen::Vector3d CaptiveCondition::velocity() const {
  // Oblique tow: v' = −β, w' = α (seed method.md conventions).
  return speed * Eigen::Vector3d(std::cos(incidence) * std::cos(drift), -std::sin(drift),
                                 std::sin(incidence) * std::cos(drift));
}

Eigen::Vector3d CaptiveCondition::rotation() const {
  // R < 0: the pivot on the other side (the rotation of the other sense).
  if (armRadius == 0) return Eigen::Vector3d::Zero();
  if (test == CaptiveTest::Roll) return {speed / armRadius, 0, 0};  // steady roll p = U/R (p′ = L/R)
  if (test == CaptiveTest::ArmPitch) return {0, speed / armRadius, 0};
  return {0, 0, speed / armRadius};  // arm_yaw: r = U/R, pivot to starboard for r > 0
}

std::string captiveCsvHeader() {
  return "test,speed_m_s,drift_deg,incidence_deg,arm_radius_m,rudder_deg,stern_planes_deg,bow_planes_deg,"
         "X_N,Y_N,Z_N,K_Nm,M_Nm,N_Nm,Xp,Yp,Zp,Kp,Mp,Np,panels,wall_time_s,solver,campaign\n";
}

std::string captiveCsvRow(const CaptiveRun& r, std::string_view campaign) {
  const auto& c = r.condition;
  std::string s = fmt::format("{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", toString(c.test), c.speed,
                              c.drift * kDegPerRad, c.incidence * kDegPerRad, c.armRadius, c.rudder * kDegPerRad,
                              c.sternPlanes * kDegPerRad, c.bowPlanes * kDegPerRad);
  for (int i = 0; i < 6; ++i) s += fmt::format(",{:.9g}", r.loads[i]);
  for (int i = 0; i < 6; ++i) s += fmt::format(",{:.9g}", r.prime[i]);
  s += fmt::format(",{},{:.4f},{},{}\n", r.panels, r.wallTime, r.solver, campaign);
  return s;
}

namespace {
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

CaptiveTable readCaptiveCsv(const std::filesystem::path& csv) {
  return parseCaptiveCsv(manta::readTextFile(csv), csv.string());
}

CaptiveTable parseCaptiveCsv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, "(header)", "the file is empty");
  const auto header = splitCsv(line);
  std::map<std::string, int> col;
  for (int i = 0; i < int(header.size()); ++i) col[header[i]] = i;
  const char* needed[] = {"test",
                          "speed_m_s",
                          "drift_deg",
                          "incidence_deg",
                          "arm_radius_m",
                          "rudder_deg",
                          "stern_planes_deg",
                          "bow_planes_deg",
                          "Xp",
                          "Yp",
                          "Zp",
                          "Kp",
                          "Mp",
                          "Np"};
  for (const char* c : needed)
    if (!col.count(c)) throw InputError(file, c, "column missing from the header");
  const char* loadColumns[] = {"X_N", "Y_N", "Z_N", "K_Nm", "M_Nm", "N_Nm"};
  bool dimensional = true;
  for (const char* c : loadColumns) dimensional = dimensional && col.count(c);
  CaptiveTable t;
  t.source = file;
  std::map<std::string, std::size_t> byCondition;  // condition key -> run index
  std::vector<int> lineOf;                         // line of each run
  int campaignLine = 0;                            // line the file's campaign was read from
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    const auto cells = splitCsv(line);
    const std::string where = "line " + std::to_string(lineNo);
    if (cells.size() < header.size()) throw InputError(file, where, "has fewer cells than the header");
    auto number = [&](const char* name) {
      const std::string& s = cells[col[name]];
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        throw InputError(file, where + ", " + name, "\"" + s + "\" is not a number");
      }
      if (used != s.size()) throw InputError(file, where + ", " + name, "\"" + s + "\" is not a number");
      if (!std::isfinite(v)) throw InputError(file, where + ", " + name, "is not finite");
      return v;
    };
    CaptiveRun r;
    auto& c = r.condition;
    const std::string& name = cells[col["test"]];
    const auto test = captiveTestFromString(name);
    if (!test)
      throw InputError(file, where + ", test", "unknown test \"" + name + "\" (known: " + captiveTestNames() + ")");
    c.test = *test;
    c.speed = number("speed_m_s");
    if (!(c.speed > 0)) throw InputError(file, where + ", speed_m_s", "must be positive");
    c.drift = number("drift_deg") * kRadPerDeg;
    c.incidence = number("incidence_deg") * kRadPerDeg;
    c.armRadius = number("arm_radius_m");
    c.rudder = number("rudder_deg") * kRadPerDeg;
    c.sternPlanes = number("stern_planes_deg") * kRadPerDeg;
    c.bowPlanes = number("bow_planes_deg") * kRadPerDeg;
    const char* primes[] = {"Xp", "Yp", "Zp", "Kp", "Mp", "Np"};
    for (int k = 0; k < 6; ++k) r.prime[k] = number(primes[k]);
    if (dimensional)
      for (int k = 0; k < 6; ++k) r.loads[k] = number(loadColumns[k]);
    if (col.count("panels")) {
      const double n = number("panels");
      if (!(n >= 0 && n <= 1e9 && n == std::floor(n)))
        throw InputError(file, where + ", panels", "must be a whole number from 0 to 1e9");
      r.panels = int(n);
    }
    if (col.count("wall_time_s")) r.wallTime = number("wall_time_s");
    if (col.count("solver")) r.solver = cells[col["solver"]];
    if (col.count("campaign")) {
      // One file, one campaign: rows of another vehicle or other settings appended to it would
      // make a fit of a mixture.
      const std::string& k = cells[col["campaign"]];
      if (t.runs.empty() && byCondition.empty())
        t.campaign = k, campaignLine = lineNo;
      else if (k != t.campaign)
        throw InputError(file, where + ", campaign",
                         "\"" + k + "\" differs from \"" + t.campaign + "\" on line " + std::to_string(campaignLine) +
                             ": the file mixes runs of two campaigns (another vehicle, geometry or settings); "
                             "fit each campaign from its own file");
    }
    std::string key = name;
    for (const char* k : {"speed_m_s", "drift_deg", "incidence_deg", "arm_radius_m", "rudder_deg", "stern_planes_deg",
                          "bow_planes_deg"})
      key += "," + cells[col[k]];
    const auto it = byCondition.find(key);
    if (it != byCondition.end()) {
      // The same condition again: a batch run twice into one file repeats identical rows, which
      // count once; a repeat with other loads is an ambiguous table.
      const CaptiveRun& first = t.runs[it->second];
      for (int k = 0; k < 6; ++k)
        if (std::abs(first.prime[k] - r.prime[k]) > 1e-12 * (std::abs(first.prime[k]) + std::abs(r.prime[k])) + 1e-300)
          throw InputError(
              file, where,
              "duplicate condition (" + key + ") with loads different from line " + std::to_string(lineOf[it->second]));
    } else {
      lineOf.push_back(lineNo);
      byCondition[key] = t.runs.size();
      t.runs.push_back(r);
    }
  }
  if (t.runs.empty()) throw InputError(file, "(rows)", "no data rows");
  return t;
}

}  // namespace manta::coefficients
