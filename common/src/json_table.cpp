#include "manta/common/json_table.hpp"

#include <set>
#include <vector>

namespace manta {

nlohmann::json parseJsonStrict(const std::string& text, const std::string& file) {
  using json = nlohmann::json;
  // The keys seen in each open object and the path of keys to it (array elements by index).
  struct Open {
    std::set<std::string> keys;
    std::string path;
    bool isObject = true;
    std::size_t index = 0;
  };
  std::vector<Open> open;
  std::string lastKey;
  auto childPath = [&]() -> std::string {
    if (open.empty()) return "";
    const Open& o = open.back();
    if (!o.isObject) return o.path + "[" + std::to_string(o.index) + "]";
    return o.path.empty() ? lastKey : o.path + "." + lastKey;
  };
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        open.push_back({{}, childPath(), event == json::parse_event_t::object_start, 0});
        break;
      case json::parse_event_t::key:
        lastKey = parsed.get<std::string>();
        if (!open.back().keys.insert(lastKey).second)
          throw InputError(file, childPath(), "duplicate key (given twice in one object)");
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        open.pop_back();
        if (!open.empty() && !open.back().isObject) ++open.back().index;
        break;
      case json::parse_event_t::value:
        if (!open.empty() && !open.back().isObject) ++open.back().index;
        break;
    }
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const json::parse_error& e) {
    throw InputError(file, "(JSON)", std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {
    // A number too large for a double (out_of_range.406) and the like (found by fuzzing).
    throw InputError(file, "(JSON)", std::string("not readable: ") + e.what());
  }
}

}  // namespace manta
