#include "manta/maneuvers/trial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"
#include "manta/common/units.hpp"

namespace manta::maneuvers {

namespace ix = eom::idx;

const std::array<ChannelInfo, kChannelCount>& trialChannels() {
  static const std::array<ChannelInfo, kChannelCount> channels = {{
      {"x0_m", ix::x0, 1.0, false, "x0 [m]"},
      {"y0_m", ix::y0, 1.0, false, "y0 [m]"},
      {"z0_m", ix::z0, 1.0, false, "z0 [m]"},
      {"phi_deg", ix::phi, kRadPerDeg, true, "phi [deg]"},
      {"theta_deg", ix::theta, kRadPerDeg, true, "theta [deg]"},
      {"psi_deg", ix::psi, kRadPerDeg, true, "psi [deg]"},
      {"u_m_s", ix::u, 1.0, false, "u [m/s]"},
      {"v_m_s", ix::v, 1.0, false, "v [m/s]"},
      {"w_m_s", ix::w, 1.0, false, "w [m/s]"},
      {"p_deg_s", ix::p, kRadPerDeg, false, "p [deg/s]"},
      {"q_deg_s", ix::q, kRadPerDeg, false, "q [deg/s]"},
      {"r_deg_s", ix::r, kRadPerDeg, false, "r [deg/s]"},
  }};
  return channels;
}

int channelIndex(const std::string& column) {
  const auto& ch = trialChannels();
  for (int c = 0; c < kChannelCount; ++c)
    if (column == ch[std::size_t(c)].column) return c;
  return -1;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(trim(cell));
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

// A number, or NaN for an empty cell or "nan" when `missingAllowed`; anything else is an error.
double number(const std::string& cell, bool missingAllowed, const std::string& file, const std::string& where) {
  if (cell.empty() || cell == "nan" || cell == "NaN") {
    if (missingAllowed) return kNaN;
    throw InputError(file, where, "no value (this column must be recorded at every sample)");
  }
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size()) throw InputError(file, where, "\"" + cell + "\" is not a number");
  if (!std::isfinite(v)) throw InputError(file, where, "\"" + cell + "\" is not finite");
  return v;
}

// "# sigma: a=1, b=2" into `out` (column units).
void readSigmaLine(const std::string& body, const std::string& file, int line, std::map<std::string, double>& out) {
  for (const auto& item : split(body, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string where = fmt::format("line {}, sigma", line);
    if (eq == std::string::npos) throw InputError(file, where, "\"" + item + "\" is not column=value");
    const std::string name = trim(item.substr(0, eq));
    const double v = number(trim(item.substr(eq + 1)), false, file, where + " " + name);
    if (!(v > 0)) throw InputError(file, where + " " + name, "a noise level must be positive");
    out[name] = v;
  }
}

}  // namespace

Trial readTrial(const std::filesystem::path& file, const TrialReadOptions& options) {
  return parseTrial(readTextFile(file), file.string(), options);
}

Trial parseTrial(const std::string& text, const std::string& file, const TrialReadOptions& options) {
  Trial trial;
  trial.file = file;
  std::map<std::string, double> sigma;
  std::vector<std::string> header;
  int timeColumn = -1, uColumn = -1;
  std::vector<int> channelOf;      // per column: channel index or -1
  std::array<int, 4> controlOf{};  // column of dr, ds, db, uc (-1 absent)
  controlOf.fill(-1);
  static const char* kControls[4] = {"dr_deg", "ds_deg", "db_deg", "uc_m_s"};
  for (const auto& name : options.channels)
    if (channelIndex(name) < 0) throw InputError(file, "channels " + name, "not a motion channel of the trial format");
  auto used = [&](const std::string& column) {
    return options.channels.empty() ||
           std::find(options.channels.begin(), options.channels.end(), column) != options.channels.end();
  };
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string s = trim(raw);
    if (s.empty()) continue;
    if (s[0] == '#') {
      const std::string body = trim(s.substr(1));
      if (body.rfind("sigma:", 0) == 0) readSigmaLine(body.substr(6), file, line, sigma);
      continue;
    }
    const auto cells = split(s, ',');
    if (header.empty()) {
      header = cells;
      channelOf.assign(header.size(), -1);
      for (std::size_t k = 0; k < header.size(); ++k) {
        const std::string& h = header[k];
        if (std::count(header.begin(), header.end(), h) > 1)
          throw InputError(file, fmt::format("line {}, column {}", line, h), "appears twice in the header");
        if (h == "t_s")
          timeColumn = int(k);
        else if (const int c = channelIndex(h); c >= 0 && used(h))
          channelOf[k] = c, trial.measured[std::size_t(c)] = true;
        else if (auto it = std::find(std::begin(kControls), std::end(kControls), h); it != std::end(kControls))
          controlOf[std::size_t(it - std::begin(kControls))] = int(k);
        else
          trial.ignoredColumns.push_back(h);
        if (h == "u_m_s") uColumn = int(k);
      }
      if (timeColumn < 0) throw InputError(file, fmt::format("line {}", line), "the header has no t_s column");
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(file, fmt::format("line {}", line),
                       fmt::format("{} fields for the header's {} columns", cells.size(), header.size()));
    auto where = [&](std::size_t k) { return fmt::format("line {}, column {}", line, header[k]); };
    const double t = number(cells[std::size_t(timeColumn)], false, file, where(std::size_t(timeColumn)));
    if (!trial.t.empty() && !(t > trial.t.back()))
      throw InputError(file, where(std::size_t(timeColumn)),
                       fmt::format("time {} s does not increase (previous sample {} s)", t, trial.t.back()));
    trial.t.push_back(t);
    for (std::size_t k = 0; k < header.size(); ++k)
      if (const int c = channelOf[k]; c >= 0)
        trial.value[std::size_t(c)].push_back(number(cells[k], true, file, where(k)) *
                                              trialChannels()[std::size_t(c)].toSI);
    std::vector<double>* control[4] = {&trial.rudder, &trial.sternPlanes, &trial.bowPlanes, &trial.commandSpeed};
    for (int j = 0; j < 4; ++j) {
      const int k = controlOf[std::size_t(j)];
      double v = 0;
      if (k >= 0)
        v = number(cells[std::size_t(k)], false, file, where(std::size_t(k))) * (j < 3 ? kRadPerDeg : 1.0);
      else if (j == 3) {
        // No propulsion record: the command that holds the first measured speed.
        if (uColumn < 0)
          throw InputError(file, "uc_m_s", "no propulsion command and no u_m_s to take it from (give one of them)");
        v = trial.commandSpeed.empty() ? number(cells[std::size_t(uColumn)], false, file, where(std::size_t(uColumn)))
                                       : trial.commandSpeed.front();
      }
      control[j]->push_back(v);
    }
  }
  if (header.empty()) throw InputError(file, "", "no header line (t_s, then the measured channels)");
  for (const auto& name : options.channels)
    if (!trial.measured[std::size_t(channelIndex(name))]) throw InputError(file, name, "no such column in the trial");
  if (trial.t.size() < 3)
    throw InputError(file, "", fmt::format("{} samples: a trial needs at least 3", trial.t.size()));
  for (int c = 0; c < kChannelCount; ++c) {
    if (!trial.measured[std::size_t(c)]) continue;
    const std::string name = trialChannels()[std::size_t(c)].column;
    auto it = options.sigma.find(name);
    double s = 0;
    if (it != options.sigma.end())
      s = it->second;
    else if (auto jt = sigma.find(name); jt != sigma.end())
      s = jt->second;
    else
      throw InputError(file, name,
                       "no noise level for this measured channel (add a line '# sigma: " + name +
                           "=...' in the column's unit, or give it with --sigma)");
    if (!(s > 0) || !std::isfinite(s)) throw InputError(file, name, "the noise level must be positive");
    trial.sigma[std::size_t(c)] = s * trialChannels()[std::size_t(c)].toSI;
    const auto& v = trial.value[std::size_t(c)];
    if (std::none_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
      throw InputError(file, name, "the column has no values");
  }
  for (const auto& [name, s] : sigma)
    if (channelIndex(name) < 0) throw InputError(file, "sigma " + name, "not a motion channel of the trial format");
  if (std::none_of(trial.measured.begin(), trial.measured.end(), [](bool b) { return b; }))
    throw InputError(file, "", "no measured motion channel (u_m_s, r_deg_s, psi_deg, x0_m, ...)");
  return trial;
}

std::string trialCsv(const Trial& trial) {
  const auto& ch = trialChannels();
  std::string out = "# sigma: ";
  bool first = true;
  for (int c = 0; c < kChannelCount; ++c)
    if (trial.measured[std::size_t(c)]) {
      out += fmt::format("{}{}={:.9g}", first ? "" : ", ", ch[std::size_t(c)].column,
                         trial.sigma[std::size_t(c)] / ch[std::size_t(c)].toSI);
      first = false;
    }
  out += "\nt_s";
  for (int c = 0; c < kChannelCount; ++c)
    if (trial.measured[std::size_t(c)]) out += std::string(",") + ch[std::size_t(c)].column;
  out += ",dr_deg,ds_deg,db_deg,uc_m_s\n";
  for (std::size_t i = 0; i < trial.size(); ++i) {
    out += fmt::format("{:.10g}", trial.t[i]);
    for (int c = 0; c < kChannelCount; ++c) {
      if (!trial.measured[std::size_t(c)]) continue;
      const double v = trial.value[std::size_t(c)][i];
      out += std::isfinite(v) ? fmt::format(",{:.12g}", v / ch[std::size_t(c)].toSI) : std::string(",");
    }
    out += fmt::format(",{:.12g},{:.12g},{:.12g},{:.12g}\n", trial.rudder[i] * kDegPerRad,
                       trial.sternPlanes[i] * kDegPerRad, trial.bowPlanes[i] * kDegPerRad, trial.commandSpeed[i]);
  }
  return out;
}

Trial trialFromSimulation(const eom::SimulationResult& sim, const std::array<double, kChannelCount>& sigma,
                          std::mt19937_64* rng, const std::string& name) {
  Trial trial;
  trial.file = name;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int c = 0; c < kChannelCount; ++c) {
    trial.measured[std::size_t(c)] = sigma[std::size_t(c)] > 0;
    trial.sigma[std::size_t(c)] = sigma[std::size_t(c)];
  }
  for (const auto& s : sim.samples) {
    if (!trial.t.empty() && !(s.t > trial.t.back())) continue;  // an event's repeated time
    trial.t.push_back(s.t);
    for (int c = 0; c < kChannelCount; ++c) {
      if (!trial.measured[std::size_t(c)]) continue;
      const double noise = rng ? sigma[std::size_t(c)] * normal(*rng) : 0.0;
      trial.value[std::size_t(c)].push_back(s.x[trialChannels()[std::size_t(c)].state] + noise);
    }
    // The deflections the boat had: the actuator states, or the prescribed angles themselves.
    trial.rudder.push_back(s.cmd.prescribed ? s.cmd.rudder : s.x[ix::dr]);
    trial.sternPlanes.push_back(s.cmd.prescribed ? s.cmd.sternPlanes : s.x[ix::ds]);
    trial.bowPlanes.push_back(s.cmd.prescribed ? s.cmd.bowPlanes : s.x[ix::db]);
    trial.commandSpeed.push_back(s.cmd.commandSpeed);
  }
  return trial;
}

double medianStep(const Trial& trial) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < trial.size(); ++i) steps.push_back(trial.t[i] - trial.t[i - 1]);
  if (steps.empty()) return 0;
  std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

std::vector<std::size_t> trialPieces(const Trial& trial, double gapFactor) {
  const double median = medianStep(trial);
  std::vector<std::size_t> starts = {0};
  for (std::size_t i = 1; i < trial.size(); ++i)
    if (trial.t[i] - trial.t[i - 1] > gapFactor * median) starts.push_back(i);
  return starts;
}

eom::Commands TrialControls::commands(double t, const double*) const {
  const auto& T = trial_.t;
  const std::size_t n = T.size();
  // The interval [T[i], T[i+1]] holding t (the hint makes the usual forward sweep O(1)).
  std::size_t i = std::min(hint_, n - 2);
  if (!(t >= T[i] && t <= T[i + 1])) {
    i = std::size_t(std::upper_bound(T.begin(), T.end(), t) - T.begin());
    i = std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, n - 2);
  }
  hint_ = i;
  const double h = T[i + 1] - T[i], a = std::clamp((t - T[i]) / h, 0.0, 1.0);
  auto at = [&](const std::vector<double>& v) { return v[i] + a * (v[i + 1] - v[i]); };
  eom::Commands c;
  c.prescribed = true;
  c.rudder = at(trial_.rudder);
  c.sternPlanes = at(trial_.sternPlanes);
  c.bowPlanes = at(trial_.bowPlanes);
  c.commandSpeed = at(trial_.commandSpeed);
  return c;
}

eom::StateVector trialState(const Trial& trial, std::size_t i, const eom::StateVector& fill) {
  eom::StateVector x = fill;
  for (int c = 0; c < kChannelCount; ++c) {
    if (!trial.measured[std::size_t(c)]) continue;
    const double v = trial.value[std::size_t(c)][i];
    if (std::isfinite(v)) x[trialChannels()[std::size_t(c)].state] = v;
  }
  x[ix::dr] = trial.rudder[i];
  x[ix::ds] = trial.sternPlanes[i];
  x[ix::db] = trial.bowPlanes[i];
  return x;
}

}  // namespace manta::maneuvers
