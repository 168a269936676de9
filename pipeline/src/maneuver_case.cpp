#include "manta/pipeline/maneuver_case.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "manta/coefficients/conversions.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/common/toml_table.hpp"
#include "manta/common/units.hpp"
#include "manta/maneuvers/report.hpp"

namespace manta::pipeline {

using manta::InputError;

namespace {

using Table = manta::TomlTable;

}  // namespace

Case readCase(const std::filesystem::path& file) {
  const toml::table doc = manta::parseTomlFile(file);
  Table top(&doc, file.string(), "");
  top.allowOnly({"coefficient_set", "maneuver", "depth_keeping", "integrator", "output"});
  Case c;
  const std::string set = top.string("coefficient_set", "");
  if (set.empty()) top.fail("coefficient_set", "missing (required): path of the coefficient-set JSON");
  c.coefficientSet = file.parent_path() / set;

  Table m = top.child("maneuver");
  m.allowOnly({"type", "speed", "duration", "approach_time", "rudder_deg", "deflection_deg", "switch_deg", "executes",
               "max_rudder_deg", "step_deg", "hold_time", "turn_time", "release_time"});
  const auto type = enumFromName(kManeuverTypeNames, m.string("type", "turn"));
  if (!type) m.fail("type", "expected one of " + enumNameList(kManeuverTypeNames));
  c.type = *type;
  c.options.speed = m.number("speed", 0);
  if (!(c.options.speed > 0)) m.fail("speed", "missing or not positive [m/s]");
  c.options.duration = m.number("duration", 600);
  if (!(c.options.duration > 0)) m.fail("duration", "must be positive [s]");
  c.options.approachTime = m.number("approach_time", 0);
  if (c.options.approachTime < 0) m.fail("approach_time", "must not be negative [s]");
  c.rudderDeg = m.number("rudder_deg", m.number("deflection_deg", m.number("max_rudder_deg", 20)));
  if (std::abs(c.rudderDeg) > 90) m.fail("rudder_deg", "beyond ±90 degrees");
  c.switchDeg = m.number("switch_deg", 20);
  if (!(c.switchDeg > 0)) m.fail("switch_deg", "must be positive [deg]");
  c.executes = static_cast<int>(m.number("executes", 4));
  c.stepDeg = m.number("step_deg", 2);
  c.holdTime = m.number("hold_time", 120);
  c.turnTime = m.number("turn_time", 300);
  c.releaseTime = m.number("release_time", 300);

  Table d = top.child("depth_keeping");
  d.allowOnly({"enabled", "k_theta", "k_q", "k_z"});
  auto& dk = c.options.depthKeeping;
  dk.enabled = d.boolean("enabled", dk.enabled);
  dk.kTheta = d.number("k_theta", dk.kTheta);
  dk.kQ = d.number("k_q", dk.kQ);
  dk.kZ = d.number("k_z", dk.kZ);

  Table in = top.child("integrator");
  in.allowOnly({"method", "rtol", "atol", "max_step"});
  auto method = eom::integrationMethodFromString(in.string("method", "bdf"));
  if (!method) in.fail("method", "expected one of " + enumNameList(eom::kIntegrationMethodNames));
  c.options.integrator.method = *method;
  c.options.integrator.relativeTolerance = in.number("rtol", c.options.integrator.relativeTolerance);
  c.options.integrator.absoluteTolerance = in.number("atol", c.options.integrator.absoluteTolerance);
  c.options.integrator.maxStep = in.number("max_step", 0);
  try {
    c.options.integrator.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(file.string(), "integrator", e.what());
  }

  Table o = top.child("output");
  o.allowOnly({"dir", "sample_interval"});
  const std::string dir = o.string("dir", "");
  if (!dir.empty()) c.outDir = file.parent_path() / dir;
  c.options.sampleInterval = o.number("sample_interval", 0.5);
  if (!(c.options.sampleInterval > 0)) o.fail("sample_interval", "must be positive [s]");
  return c;
}

namespace {

namespace co = manta::coefficients;
namespace mv = manta::maneuvers;

// The time series first and the JSON last, naming the series it belongs to by its fingerprint:
// killed between the two, the folder holds a new CSV beside the old JSON, which no longer
// matches it (a reader checks "time_series"), never an unmarked mixture.
void writeOutputs(const std::filesystem::path& dir, const std::string& stem, const std::string& json,
                  const std::string* csv, const MessageHandler& messages) {
  if (dir.empty()) return;
  if (csv) {
    manta::writeFileAtomic(dir / (stem + ".csv"), *csv);
    nlohmann::json doc = nlohmann::json::parse(json);
    doc["time_series"] = {{"file", stem + ".csv"}, {"fnv1a64", co::fingerprint(*csv)}};
    manta::writeFileAtomic(dir / (stem + ".json"), doc.dump(2) + "\n");
  } else {
    manta::writeFileAtomic(dir / (stem + ".json"), json);
  }
  notify(messages, MessageLevel::Info,
         "  wrote " + (dir / (stem + ".json")).string() + (csv ? " and .csv" : "") + "\n");
}

void reportMissing(const eom::VehicleModel& model, const MessageHandler& messages) {
  const auto& miss = model.missingCoefficients();
  if (!miss.empty()) {
    std::string list;
    for (const auto& k : miss) list += (list.empty() ? "" : ", ") + k;
    notify(messages, MessageLevel::Info,
           fmt::format("note: the set lacks {} standard coefficients (zero in the model): {}\n", miss.size(), list));
  }
  if (!model.set().estimates.empty())
    notify(messages, MessageLevel::Info,
           fmt::format("note: {} values in this set are labelled estimates (listed under \"estimates\" in the set "
                       "file)\n",
                       model.set().estimates.size()));
}

}  // namespace

bool runCase(const Case& c, const MessageHandler& messages) {
  const co::CoefficientSet set = co::readCoefficientSet(c.coefficientSet);
  const eom::VehicleModel model(set);
  reportMissing(model, messages);
  const auto& o = c.options;
  auto say = [&](const std::string& text) { notify(messages, MessageLevel::Info, text); };
  // A failed integration yields no metrics and no verdict, and leaves earlier outputs untouched.
  auto failed = [&](const eom::SimulationResult& sim) {
    if (sim.status.ok()) return false;
    notify(messages, MessageLevel::Warning,
           fmt::format("manta: the integration failed at t = {:.3f} s ({}); no metrics, no verdict{}",
                       sim.status.timeReached, sim.status.message,
                       c.outDir.empty() ? "" : "; the outputs in " + c.outDir.string() + " are left as they were"));
    notify(messages, MessageLevel::Info, mv::integratorSummary(sim));
    return true;
  };
  // A run that left the control envelope is written (it is the record of what happened) but ends
  // the command with a failure status.
  auto lost = [&](const mv::LossOfControl& l) {
    if (l.lost)
      notify(messages, MessageLevel::Warning,
             fmt::format("manta: loss of control at t = {:.1f} s: {}", l.time, l.what));
    return l.lost;
  };
  switch (c.type) {
    case ManeuverType::Turn: {
      auto r = mv::turningCircle(model, radians(c.rudderDeg), o);
      if (failed(r.simulation)) return false;
      say(mv::turningCircleSummary(model, r, o) + mv::integratorSummary(r.simulation));
      const std::string csv = mv::timeSeriesCsv(r.simulation);
      writeOutputs(c.outDir, "turning_circle", mv::turningCircleJson(model, r, o), &csv, messages);
      return !lost(r.lossOfControl);
    }
    case ManeuverType::Zigzag:
    case ManeuverType::VerticalZigzag: {
      const bool horizontal = c.type == ManeuverType::Zigzag;
      const auto plane = horizontal ? mv::ZigzagPlane::Horizontal : mv::ZigzagPlane::Vertical;
      auto r = mv::zigzag(model, plane, radians(c.rudderDeg), radians(c.switchDeg), c.executes, o);
      if (failed(r.simulation)) return false;
      say(mv::zigzagSummary(r) + mv::integratorSummary(r.simulation));
      const std::string csv = mv::timeSeriesCsv(r.simulation);
      writeOutputs(c.outDir, std::string(enumName(kManeuverTypeNames, c.type)), mv::zigzagJson(model, r, o), &csv,
                   messages);
      return !lost(r.lossOfControl);
    }
    case ManeuverType::PullOut: {
      auto r = mv::pullOut(model, radians(c.rudderDeg), c.turnTime, c.releaseTime, o);
      if (failed(r.simulation[0]) || failed(r.simulation[1])) return false;
      say(mv::pullOutSummary(r));
      writeOutputs(c.outDir, "pullout", mv::pullOutJson(model, r, o), nullptr, messages);
      if (!c.outDir.empty()) {
        manta::writeFileAtomic(c.outDir / "pullout_positive_rudder.csv", mv::timeSeriesCsv(r.simulation[0]));
        manta::writeFileAtomic(c.outDir / "pullout_negative_rudder.csv", mv::timeSeriesCsv(r.simulation[1]));
      }
      return true;
    }
    case ManeuverType::Spiral: {
      auto r = mv::spiral(model, radians(std::abs(c.rudderDeg)), radians(c.stepDeg), c.holdTime, o);
      if (failed(r.simulation)) return false;
      say(mv::spiralSummary(r) + mv::integratorSummary(r.simulation));
      writeOutputs(c.outDir, "spiral", mv::spiralJson(model, r, o), nullptr, messages);
      return !lost(r.lossOfControl);
    }
    case ManeuverType::Stability: {
      const auto h = mv::horizontalStability(set);
      const auto v = mv::verticalStability(set, o.speed);
      const auto lin = mv::linearise(model, o.speed);
      say(mv::stabilitySummary(model, h, v, lin));
      writeOutputs(c.outDir, "stability", mv::stabilityJson(model, h, v, lin), nullptr, messages);
      return true;
    }
  }
  return true;
}

}  // namespace manta::pipeline
