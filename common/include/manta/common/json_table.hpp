// Strict reading of JSON input (nlohmann-json): a view of one object with its key path, every
// key checked against the allowed ones, every number finite, every error an InputError naming
// the file, the key path and the reason. The coefficient sets are read with it.
#pragma once

#include <array>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "manta/common/input_error.hpp"

namespace manta {

/// Parses JSON text strictly: a syntax error, or a key given twice in one object (which JSON
/// parsers otherwise resolve silently, the last one winning), is an InputError naming `file` and
/// the key path.
nlohmann::json parseJsonStrict(const std::string& text, const std::string& file);

class JsonTable {
 public:
  JsonTable(const nlohmann::json& j, std::string file, std::string path)
      : j_(j), file_(std::move(file)), path_(std::move(path)) {
    if (!j_.is_object()) fail("", "must be an object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw InputError(file_, join(key), reason);
  }

  std::string join(const std::string& key) const {
    if (key.empty()) return path_.empty() ? "(top level)" : path_;
    return path_.empty() ? key : path_ + "." + key;
  }

  bool has(const std::string& key) const { return j_.contains(key) && !j_.at(key).is_null(); }

  void allowOnly(std::initializer_list<const char*> keys) const {
    std::set<std::string> ok(keys.begin(), keys.end());
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!ok.count(it.key())) fail(it.key(), "unknown key");
  }

  double number(const std::string& key) const {
    if (!j_.contains(key)) fail(key, "missing (required)");
    return toNumber(j_.at(key), key);
  }
  double number(const std::string& key, double fallback) const {
    return has(key) ? toNumber(j_.at(key), key) : fallback;
  }
  std::optional<double> optNumber(const std::string& key) const {
    if (!has(key)) return std::nullopt;
    return toNumber(j_.at(key), key);
  }
  double toNumber(const nlohmann::json& v, const std::string& key) const {
    if (v.is_string()) {
      // JSON has no NaN/Inf literals; people write them as strings.
      fail(key, "expected a finite number, got the string \"" + v.get<std::string>() + "\"");
    }
    if (!v.is_number()) fail(key, "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "not a finite number");
    return d;
  }
  std::string string(const std::string& key, const std::string& fallback = {}) const {
    if (!has(key)) return fallback;
    if (!j_.at(key).is_string()) fail(key, "expected a string");
    return j_.at(key).get<std::string>();
  }
  std::array<double, 3> vec3(const std::string& key) const {
    if (!j_.contains(key)) fail(key, "missing (required)");
    const nlohmann::json& a = j_.at(key);
    if (!a.is_array() || a.size() != 3) fail(key, "expected an array of three numbers [x, y, z]");
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i) out[i] = toNumber(a[i], key + "[" + std::to_string(i) + "]");
    return out;
  }
  JsonTable child(const std::string& key) const {
    if (!j_.contains(key)) fail(key, "missing (required)");
    return JsonTable(j_.at(key), file_, join(key));
  }
  const nlohmann::json& raw() const { return j_; }
  const std::string& file() const { return file_; }

 private:
  const nlohmann::json& j_;
  std::string file_;
  std::string path_;
};

}  // namespace manta
