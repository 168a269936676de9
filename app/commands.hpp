// The command groups of the manta command line. Each adds its subcommands to the app with the
// function that runs it; main() only wires them. The commands parse arguments, call the
// libraries (mostly manta_pipeline) and print what they return.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "manta/cfd/captive.hpp"
#include "manta/common/messages.hpp"

namespace manta::app {

/// A subcommand and the function that runs it (its exit status).
struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};
using Commands = std::vector<Command>;

void addManeuverCommands(CLI::App& app, Commands& commands);     ///< turn, zigzag, spiral, pullout, stability, simulate
void addCoefficientCommands(CLI::App& app, Commands& commands);  ///< convert, compare, fit, coefficients
void addGeometryCommand(CLI::App& app, Commands& commands);      ///< geometry
void addCaptiveCommand(CLI::App& app, Commands& commands);       ///< captive
void addPipelineCommands(CLI::App& app, Commands& commands);     ///< run, report
void addDatabaseCommand(CLI::App& app, Commands& commands);      ///< db check, db export
void addIdentifyCommand(CLI::App& app, Commands& commands);      ///< identify

/// Messages printed on the console: information on stdout, progress on one stderr line that
/// updates in place, warnings on stderr.
MessageHandler consoleMessages();

/// A number that is finite (CLI11's range checks let NaN through); compose with a range: Finite & Range.
extern const CLI::Validator Finite;
/// A finite, positive number; a finite number not below 0.
extern const CLI::Validator Positive, NonNegative;
/// Target panel counts a run can hold in memory (a dense solver: 8 N² bytes per matrix).
extern const CLI::Validator PanelCount;

/// --without a,b,…: the embedded solver's viscous corrections to switch off.
void addWithout(CLI::App* sub, std::vector<std::string>& without);

}  // namespace manta::app
