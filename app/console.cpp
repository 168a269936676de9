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
