#include "manta/coefficients/coefficient_set.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "manta/coefficients/terms.hpp"
#include "manta/common/files.hpp"
#include "manta/common/json_table.hpp"
#include "manta/common/units.hpp"

namespace manta::coefficients {

using nlohmann::json;

std::string toString(PropulsionModel m) { return std::string(enumName(kPropulsionModelNames, m)); }

std::optional<PropulsionModel> propulsionModelFromString(const std::string& s) {
  return enumFromName(kPropulsionModelNames, s);
}

double CoefficientSet::get(const std::string& key) const {
  auto it = coefficients.find(key);
  return it == coefficients.end() ? 0.0 : it->second.value;
}

void CoefficientSet::set(const std::string& key, double value, const std::string& source) {
  auto& c = coefficients[key];
  c.value = value;
  if (!source.empty()) c.source = source;
}

double CoefficientSet::massPrime() const { return mass.mass / (0.5 * reference.rho * std::pow(reference.length, 3)); }

namespace {

using Reader = JsonTable;

ControlSurface readSurface(const Reader& r) {
  r.allowOnly({"max_deg", "rate_deg_s", "time_constant_s"});
  constexpr double deg = kRadPerDeg;
  ControlSurface s;
  s.maxDeflection = r.number("max_deg") * deg;
  if (auto rate = r.optNumber("rate_deg_s")) s.maxRate = *rate * deg;
  s.timeConstant = r.number("time_constant_s", 0.1);
  if (s.maxDeflection <= 0 || s.maxDeflection > M_PI / 2) r.fail("max_deg", "must be in (0, 90]");
  if (s.maxRate && *s.maxRate <= 0) r.fail("rate_deg_s", "must be positive (or null for no limit)");
  if (s.timeConstant <= 0) r.fail("time_constant_s", "must be positive");
  return s;
}

}  // namespace

CoefficientSet parseCoefficientSet(const std::string& text, const std::string& file) {
  const json j = parseJsonStrict(text, file);
  Reader top(j, file, "");
  top.allowOnly({"format", "version", "vehicle", "reference", "mass_properties", "coefficients", "hull_crossflow",
                 "propulsion", "controls", "estimates", "notes"});
  if (top.string("format") != "manta.coefficient_set") top.fail("format", "expected \"manta.coefficient_set\"");
  if (top.number("version") != 1) top.fail("version", "unsupported version (this build reads version 1)");

  CoefficientSet s;
  s.sourceFile = file;
  {
    Reader v = top.child("vehicle");
    v.allowOnly({"name", "configuration", "description"});
    s.vehicleName = v.string("name");
    if (s.vehicleName.empty()) v.fail("name", "missing (required)");
    s.configuration = v.string("configuration");
    s.description = v.string("description");
  }
  {
    Reader r = top.child("reference");
    r.allowOnly({"rho", "g", "length", "length_name", "origin_aft_of_nose", "speed", "source"});
    s.reference.rho = r.number("rho");
    s.reference.g = r.number("g", 9.80665);
    s.reference.length = r.number("length");
    s.reference.lengthName = r.string("length_name", "L");
    s.reference.originAftOfNose = r.number("origin_aft_of_nose");
    s.reference.speed = r.number("speed");
    s.reference.source = r.string("source");
  }
  {
    Reader m = top.child("mass_properties");
    m.allowOnly({"mass", "weight", "buoyancy", "cg", "cb", "inertia", "source"});
    s.mass.mass = m.number("mass");
    s.mass.weight = m.number("weight", s.mass.mass * s.reference.g);
    s.mass.buoyancy = m.number("buoyancy", s.mass.weight);
    s.mass.cg = m.vec3("cg");
    s.mass.cb = m.vec3("cb");
    s.mass.source = m.string("source");
    Reader in = m.child("inertia");
    in.allowOnly({"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"});
    s.mass.inertia = {in.number("Ixx"),    in.number("Iyy"),    in.number("Izz"),
                      in.number("Ixy", 0), in.number("Ixz", 0), in.number("Iyz", 0)};
  }
  if (top.has("coefficients")) {
    Reader c = top.child("coefficients");
    for (auto it = c.raw().begin(); it != c.raw().end(); ++it) {
      const std::string& key = it.key();
      if (termIndex(key) < 0) c.fail(key, "unknown coefficient name (see docs/coefficients.md for the keys)");
      Coefficient coef;
      if (it->is_object()) {
        Reader e(*it, file, c.join(key));
        e.allowOnly({"value", "stderr", "source", "u_num", "u_num_method", "covariance"});
        coef.value = e.number("value");
        coef.stderr_ = e.optNumber("stderr");
        coef.source = e.string("source");
        if (coef.stderr_ && *coef.stderr_ < 0) e.fail("stderr", "must not be negative");
        coef.uNum = e.optNumber("u_num");
        if (coef.uNum && *coef.uNum < 0) e.fail("u_num", "must not be negative");
        coef.uNumMethod = e.string("u_num_method");
        if (!coef.uNumMethod.empty() && !coef.uNum) e.fail("u_num_method", "given without u_num");
        if (e.has("covariance")) {
          Reader cov = e.child("covariance");
          for (auto ci = cov.raw().begin(); ci != cov.raw().end(); ++ci) {
            if (termIndex(ci.key()) < 0) cov.fail(ci.key(), "unknown coefficient name");
            coef.covariance[ci.key()] = cov.toNumber(*ci, ci.key());
          }
        }
      } else {
        coef.value = c.toNumber(*it, key);
      }
      s.coefficients[key] = coef;
    }
  }
  if (top.has("hull_crossflow")) {
    Reader h = top.child("hull_crossflow");
    h.allowOnly({"strips", "source"});
    s.stripsSource = h.string("source");
    const json& arr = h.raw().at("strips");
    if (!arr.is_array()) h.fail("strips", "expected an array");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      Reader st(arr[i], file, h.join("strips[" + std::to_string(i) + "]"));
      st.allowOnly({"x", "dx", "h", "b", "Cdy", "Cdz"});
      s.strips.push_back(
          {st.number("x"), st.number("dx"), st.number("h"), st.number("b"), st.number("Cdy"), st.number("Cdz")});
    }
  }
  if (top.has("propulsion")) {
    Reader p = top.child("propulsion");
    p.allowOnly({"model", "a", "b", "c", "Cd0", "speed_per_rate", "thrust_coeff"});
    auto model = propulsionModelFromString(p.string("model", "command_speed"));
    if (!model) p.fail("model", "expected \"command_speed\" or \"nps_epsilon\"");
    s.propulsion.model = *model;
    s.propulsion.a = p.number("a", 0);
    s.propulsion.b = p.number("b", 0);
    s.propulsion.c = p.optNumber("c");
    s.propulsion.Cd0 = p.number("Cd0", s.propulsion.Cd0);
    s.propulsion.speedPerRate = p.number("speed_per_rate", s.propulsion.speedPerRate);
    s.propulsion.thrustCoeff = p.number("thrust_coeff", s.propulsion.thrustCoeff);
  }
  if (top.has("controls")) {
    Reader c = top.child("controls");
    c.allowOnly({"rudder", "stern_planes", "bow_planes"});
    if (c.has("rudder")) s.rudder = readSurface(c.child("rudder"));
    if (c.has("stern_planes")) s.sternPlanes = readSurface(c.child("stern_planes"));
    if (c.has("bow_planes")) s.bowPlanes = readSurface(c.child("bow_planes"));
  }
  if (top.has("estimates")) {
    const json& arr = j.at("estimates");
    if (!arr.is_array()) top.fail("estimates", "expected an array");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      Reader e(arr[i], file, "estimates[" + std::to_string(i) + "]");
      e.allowOnly({"key", "value", "method", "citation"});
      s.estimates.push_back({e.string("key"), e.number("value"), e.string("method"), e.string("citation")});
    }
  }
  if (top.has("notes")) {
    const json& arr = j.at("notes");
    if (!arr.is_array()) top.fail("notes", "expected an array of strings");
    for (const auto& n : arr) {
      if (!n.is_string()) top.fail("notes", "expected an array of strings");
      s.notes.push_back(n.get<std::string>());
    }
  }
  s.validate();
  return s;
}

void CoefficientSet::validate() const {
  const std::string& f = sourceFile.empty() ? std::string("(coefficient set)") : sourceFile;
  auto positive = [&](double v, const char* key) {
    if (!(v > 0)) throw InputError(f, key, "must be positive (got " + std::to_string(v) + ")");
  };
  positive(reference.rho, "reference.rho");
  positive(reference.g, "reference.g");
  positive(reference.length, "reference.length");
  positive(reference.speed, "reference.speed");
  positive(mass.mass, "mass_properties.mass");
  positive(mass.weight, "mass_properties.weight");
  if (mass.buoyancy < 0) throw InputError(f, "mass_properties.buoyancy", "must not be negative");
  // Plausible ranges: finite values far outside them are typing errors that would otherwise give
  // a confident answer (a reference length of 1e-300 gave G_h = NaN with exit 0).
  auto within = [&](double v, double lo, double hi, const char* key, const char* unit) {
    if (!(v >= lo && v <= hi))
      throw InputError(f, key, fmt::format("{:g} {} is outside the plausible range [{:g}, {:g}]", v, unit, lo, hi));
  };
  within(reference.rho, 500, 2000, "reference.rho", "kg/m^3");
  within(reference.g, 1, 30, "reference.g", "m/s^2");
  within(reference.length, 1e-2, 1e3, "reference.length", "m");
  within(reference.speed, 1e-3, 100, "reference.speed", "m/s");
  const double L = reference.length;
  within(reference.originAftOfNose, -10 * L, 10 * L, "reference.origin_aft_of_nose", "m");
  // The mass of a body about as large as its reference length: m' = m / (ρ/2 L³) between 1e-5
  // (a slender hull many L long would still exceed it) and 10.
  const double mPrime = massPrime();
  if (!(mPrime >= 1e-5 && mPrime <= 10))
    throw InputError(
        f, "mass_properties.mass",
        fmt::format("m' = m / (rho/2 L^3) = {:.3g} is implausible for L = {:g} m (expected 1e-5 to 10)", mPrime, L));
  // W is m g by definition.
  if (std::abs(mass.weight - mass.mass * reference.g) > 0.01 * mass.mass * reference.g)
    throw InputError(f, "mass_properties.weight",
                     fmt::format("{:g} N is not m g = {:g} N (within 1 %)", mass.weight, mass.mass * reference.g));
  // An underwater vehicle floats near neutral: buoyancy within a factor 2 of the weight.
  if (mass.buoyancy > 0 && !(mass.buoyancy >= 0.5 * mass.weight && mass.buoyancy <= 2 * mass.weight))
    throw InputError(
        f, "mass_properties.buoyancy",
        fmt::format("{:g} N against a weight of {:g} N: not within a factor 2 of neutral", mass.buoyancy, mass.weight));
  for (int k = 0; k < 3; ++k) {
    const char* cg[3] = {"mass_properties.cg[0]", "mass_properties.cg[1]", "mass_properties.cg[2]"};
    const char* cb[3] = {"mass_properties.cb[0]", "mass_properties.cb[1]", "mass_properties.cb[2]"};
    within(mass.cg[k], -L, L, cg[k], "m");
    within(mass.cb[k], -L, L, cb[k], "m");
  }
  // Prime coefficients are of order 0.001-1; beyond 100 a value is an error (Zw = 1e308 printed
  // G_v = +1 stable with NaN roots).
  for (const auto& [key, c] : coefficients) {
    if (!std::isfinite(c.value) || std::abs(c.value) > 100)
      throw InputError(f, "coefficients." + key,
                       fmt::format("{:g} is not a plausible prime coefficient (|value| <= 100)", c.value));
  }
  // A fit's covariance: a variance is not negative and agrees with the standard error; the
  // covariance of a pair is the same read from either coefficient, and no correlation exceeds 1.
  for (const auto& [key, c] : coefficients) {
    for (const auto& [other, cov] : c.covariance) {
      const std::string at = "coefficients." + key + ".covariance." + other;
      if (!std::isfinite(cov)) throw InputError(f, at, "must be finite");
      if (other == key) {
        if (cov < 0) throw InputError(f, at, "a variance must not be negative");
        if (c.stderr_ && std::abs(std::sqrt(cov) - *c.stderr_) > 1e-6 * *c.stderr_ + 1e-300)
          throw InputError(f, at, fmt::format("variance {:g} is not stderr^2 = {:g}", cov, *c.stderr_ * *c.stderr_));
        continue;
      }
      const auto it = coefficients.find(other);
      if (it == coefficients.end()) continue;  // a term of the fit the set did not take
      const auto back = it->second.covariance.find(key);
      if (back != it->second.covariance.end() &&
          std::abs(back->second - cov) > 1e-9 * std::max(std::abs(cov), std::abs(back->second)) + 1e-300)
        throw InputError(
            f, at,
            fmt::format("{:g} differs from coefficients.{}.covariance.{} = {:g}", cov, other, key, back->second));
      const auto vi = c.covariance.find(key);
      const auto vj = it->second.covariance.find(other);
      if (vi != c.covariance.end() && vj != it->second.covariance.end() &&
          cov * cov > (1 + 1e-9) * vi->second * vj->second + 1e-300)
        throw InputError(f, at, "a correlation beyond ±1 (not a covariance matrix)");
    }
  }
  const Inertia& I = mass.inertia;
  positive(I.Ixx, "mass_properties.inertia.Ixx");
  positive(I.Iyy, "mass_properties.inertia.Iyy");
  positive(I.Izz, "mass_properties.inertia.Izz");
  // Triangle inequality of principal moments, checked on the diagonal as a cheap sanity test.
  if (I.Ixx > I.Iyy + I.Izz || I.Iyy > I.Ixx + I.Izz || I.Izz > I.Ixx + I.Iyy)
    throw InputError(f, "mass_properties.inertia", "moments violate the triangle inequality (not a physical body)");
  // Sets built in code bypass the reader's checks of each surface, so repeat them here.
  const std::pair<const std::optional<ControlSurface>*, const char*> surfaces[] = {
      {&rudder, "controls.rudder"}, {&sternPlanes, "controls.stern_planes"}, {&bowPlanes, "controls.bow_planes"}};
  for (const auto& [surface, key] : surfaces) {
    if (!*surface) continue;
    const ControlSurface& c = **surface;
    if (!(c.maxDeflection > 0 && c.maxDeflection <= M_PI / 2))
      throw InputError(f, std::string(key) + ".max_deg", "must be in (0, 90]");
    if (c.maxRate && !(*c.maxRate > 0)) throw InputError(f, std::string(key) + ".rate_deg_s", "must be positive");
    if (!(c.timeConstant > 0)) throw InputError(f, std::string(key) + ".time_constant_s", "must be positive");
  }
  for (std::size_t i = 0; i < strips.size(); ++i) {
    const auto& s = strips[i];
    std::string k = "hull_crossflow.strips[" + std::to_string(i) + "]";
    if (!(s.dx > 0)) throw InputError(f, k + ".dx", "must be positive");
    if (s.h < 0 || s.b < 0) throw InputError(f, k, "h and b must not be negative");
    if (s.Cdy < 0 || s.Cdz < 0) throw InputError(f, k, "drag coefficients must not be negative");
    if (i > 0) {
      const auto& p = strips[i - 1];
      double gap = std::abs((p.x - 0.5 * p.dx) - (s.x + 0.5 * s.dx));
      double gapRev = std::abs((p.x + 0.5 * p.dx) - (s.x - 0.5 * s.dx));
      if (std::min(gap, gapRev) > 1e-9 * reference.length + 1e-12)
        throw InputError(f, k, "strips must tile the hull without gaps or overlaps (midpoint rule, spec §3.2 item 5)");
    }
  }
  if (propulsion.model == PropulsionModel::NpsEpsilon) {
    positive(propulsion.speedPerRate, "propulsion.speed_per_rate");
  }
}

CoefficientSet readCoefficientSet(const std::filesystem::path& file) {
  return parseCoefficientSet(manta::readTextFile(file), file.string());
}

std::string toJson(const CoefficientSet& s) {
  json j;
  j["format"] = "manta.coefficient_set";
  j["version"] = 1;
  j["vehicle"] = {{"name", s.vehicleName}, {"configuration", s.configuration}, {"description", s.description}};
  j["reference"] = {{"rho", s.reference.rho},
                    {"g", s.reference.g},
                    {"length", s.reference.length},
                    {"length_name", s.reference.lengthName},
                    {"origin_aft_of_nose", s.reference.originAftOfNose},
                    {"speed", s.reference.speed},
                    {"source", s.reference.source}};
  const auto& I = s.mass.inertia;
  j["mass_properties"] = {
      {"mass", s.mass.mass},
      {"weight", s.mass.weight},
      {"buoyancy", s.mass.buoyancy},
      {"cg", s.mass.cg},
      {"cb", s.mass.cb},
      {"inertia", {{"Ixx", I.Ixx}, {"Iyy", I.Iyy}, {"Izz", I.Izz}, {"Ixy", I.Ixy}, {"Ixz", I.Ixz}, {"Iyz", I.Iyz}}},
      {"source", s.mass.source}};
  json coefs = json::object();
  for (const auto& [k, c] : s.coefficients) {
    json e = {{"value", c.value}};
    if (c.stderr_) e["stderr"] = *c.stderr_;
    if (!c.source.empty()) e["source"] = c.source;
    if (c.uNum) e["u_num"] = *c.uNum;
    if (!c.uNumMethod.empty()) e["u_num_method"] = c.uNumMethod;
    if (!c.covariance.empty()) e["covariance"] = c.covariance;
    coefs[k] = e;
  }
  j["coefficients"] = coefs;
  if (!s.strips.empty()) {
    json arr = json::array();
    for (const auto& st : s.strips)
      arr.push_back({{"x", st.x}, {"dx", st.dx}, {"h", st.h}, {"b", st.b}, {"Cdy", st.Cdy}, {"Cdz", st.Cdz}});
    j["hull_crossflow"] = {{"strips", arr}, {"source", s.stripsSource}};
  }
  json prop = {{"model", toString(s.propulsion.model)}};
  if (s.propulsion.model == PropulsionModel::CommandSpeed) {
    prop["a"] = s.propulsion.a;
    prop["b"] = s.propulsion.b;
    prop["c"] = s.propulsion.c ? json(*s.propulsion.c) : json(nullptr);
  } else {
    prop["Cd0"] = s.propulsion.Cd0;
    prop["speed_per_rate"] = s.propulsion.speedPerRate;
    prop["thrust_coeff"] = s.propulsion.thrustCoeff;
  }
  j["propulsion"] = prop;
  json controls = json::object();
  auto surf = [](const ControlSurface& c) {
    constexpr double deg = kDegPerRad;
    return json{{"max_deg", c.maxDeflection * deg},
                {"rate_deg_s", c.maxRate ? json(*c.maxRate * deg) : json(nullptr)},
                {"time_constant_s", c.timeConstant}};
  };
  if (s.rudder) controls["rudder"] = surf(*s.rudder);
  if (s.sternPlanes) controls["stern_planes"] = surf(*s.sternPlanes);
  if (s.bowPlanes) controls["bow_planes"] = surf(*s.bowPlanes);
  j["controls"] = controls;
  json est = json::array();
  for (const auto& e : s.estimates)
    est.push_back({{"key", e.key}, {"value", e.value}, {"method", e.method}, {"citation", e.citation}});
  j["estimates"] = est;
  j["notes"] = s.notes;
  return j.dump(2) + "\n";
}

void writeCoefficientSet(const CoefficientSet& set, const std::filesystem::path& file) {
  writeFileAtomic(file, toJson(set));
}

}  // namespace manta::coefficients
