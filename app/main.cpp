// manta: the command-line front end. It only wires the command groups (one file each: maneuver,
// coefficient, geometry, captive and pipeline commands) and turns errors into exit statuses:
// 2 for bad input (the message names the file and key), 1 for a failed computation.
#include <iostream>

#include "commands.hpp"
#include "manta/coefficients/coefficient_set.hpp"

int main(int argc, char** argv) {
  CLI::App app{"manta: submarine maneuvering toolkit (Feldman-form 6-DoF simulator)"};
  app.require_subcommand(1);
  manta::app::Commands commands;
  manta::app::addManeuverCommands(app, commands);
  manta::app::addCoefficientCommands(app, commands);
  manta::app::addGeometryCommand(app, commands);
  manta::app::addCaptiveCommand(app, commands);
  manta::app::addPipelineCommands(app, commands);
  manta::app::addDatabaseCommand(app, commands);
  manta::app::addIdentifyCommand(app, commands);
  // A malformed or out-of-range argument is bad input like any other: exit status 2 (CLI11's own
  // codes would be 100–110); --help exits 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& c : commands)
      if (*c.sub) return c.run();
  } catch (const manta::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
