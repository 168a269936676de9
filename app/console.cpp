#include <cmath>
#include <iostream>
#include <memory>

#include "commands.hpp"

namespace manta::app {

MessageHandler consoleMessages() {
  auto progressOpen = std::make_shared<bool>(false);
  return [progressOpen](const Message& m) {
    if (m.level == MessageLevel::Progress) {
      std::cerr << "\r" << m.text << std::flush;
      *progressOpen = m.done < m.total;
      if (!*progressOpen) std::cerr << "\n";
      return;
    }
    if (*progressOpen) std::cerr << "\n", *progressOpen = false;
    if (m.level == MessageLevel::Info)
      std::cout << m.text << std::flush;
    else
      std::cerr << m.text << "\n";
  };
}

namespace {
// A finite number, then `rule` on it (an empty message: accepted).
CLI::Validator number(const char* description, std::string (*rule)(double)) {
  return CLI::Validator(
      [rule](std::string& s) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(s, &used);
          if (used != s.size()) return "\"" + s + "\" is not a number";
        } catch (const std::exception&) {
          return "\"" + s + "\" is not a finite number";
        }
        if (!std::isfinite(v)) return "\"" + s + "\" is not a finite number";
        return rule(v);
      },
      description);
}
}  // namespace

const CLI::Validator Finite = number("FINITE", [](double) { return std::string(); });
const CLI::Validator Positive =
    number("POSITIVE", [](double v) { return v > 0 ? std::string() : std::string("must be positive"); });
const CLI::Validator NonNegative =
    number("NONNEGATIVE", [](double v) { return v >= 0 ? std::string() : std::string("must not be negative"); });
const CLI::Validator PanelCount = CLI::Range(50, 100000);

void addWithout(CLI::App* sub, std::vector<std::string>& without) {
  std::vector<std::string> names;
  std::string list;
  for (const auto& c : cfd::kViscousCorrections) {
    names.emplace_back(c.name);
    list += (list.empty() ? "" : ", ") + std::string(c.name);
  }
  sub->add_option("--without", without, "embedded solver: corrections to switch off (" + list + ")")
      ->delimiter(',')
      ->check(CLI::IsMember(names));
}

}  // namespace manta::app
