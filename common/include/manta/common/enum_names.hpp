// Names of enumerators as they appear in files and on the command line: one table per enum,
// next to the enum, read through these helpers (so a name is spelt once, and an unknown name
// gets an error listing the known ones).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace manta {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The name of `value` in `table` ("unknown" if the table lacks it).
template <class E, std::size_t N>
constexpr std::string_view enumName(const EnumName<E> (&table)[N], E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  return "unknown";
}

/// The enumerator called `name` in `table`, or nullopt.
template <class E, std::size_t N>
constexpr std::optional<E> enumFromName(const EnumName<E> (&table)[N], std::string_view name) {
  for (const auto& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

/// Every name of `table`, in order (for command-line checks and messages).
template <class E, std::size_t N>
std::vector<std::string> enumNames(const EnumName<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

/// "a, b, c": the names for an error message.
template <class E, std::size_t N>
std::string enumNameList(const EnumName<E> (&table)[N]) {
  std::string s;
  for (const auto& e : table) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

}  // namespace manta
