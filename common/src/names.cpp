#include "manta/common/names.hpp"

#include <cstring>

namespace manta {

namespace {
bool alnum(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }
}  // namespace

bool isVehicleName(std::string_view name) {
  if (name.empty() || name.size() > 120 || name.front() == ' ' || name.back() == ' ') return false;
  for (char c : name)
    if (!alnum(c) && !std::strchr(" _-.,()+:/#", c)) return false;
  return true;
}

bool isPartName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  if (!((name[0] >= 'a' && name[0] <= 'z') || (name[0] >= 'A' && name[0] <= 'Z'))) return false;
  for (char c : name)
    if (!alnum(c) && c != '_') return false;
  return true;
}

std::string escapeMarkup(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  return out;
}

}  // namespace manta
