// A maneuver case: which maneuver, on which coefficient set, with which options, and where its
// outputs go. Read from a TOML case file (manta simulate) or built by a command or a program,
// and run with its outputs (summary text, CSV time series, JSON metrics) written.
#pragma once

#include <filesystem>
#include <string>

#include "manta/common/enum_names.hpp"
#include "manta/common/messages.hpp"
#include "manta/maneuvers/maneuvers.hpp"

namespace manta::pipeline {

enum class ManeuverType { Turn, Zigzag, VerticalZigzag, Spiral, PullOut, Stability };
/// The names in case files ([maneuver] type).
inline constexpr EnumName<ManeuverType> kManeuverTypeNames[] = {{ManeuverType::Turn, "turn"},
                                                                {ManeuverType::Zigzag, "zigzag"},
                                                                {ManeuverType::VerticalZigzag, "vertical_zigzag"},
                                                                {ManeuverType::Spiral, "spiral"},
                                                                {ManeuverType::PullOut, "pullout"},
                                                                {ManeuverType::Stability, "stability"}};

struct Case {
  std::filesystem::path coefficientSet;  ///< resolved relative to the case file
  ManeuverType type = ManeuverType::Turn;
  maneuvers::ManeuverOptions options;
  double rudderDeg = 20;                     ///< turn, pull-out: rudder; zigzag: deflection; spiral: max rudder [deg]
  double switchDeg = 20;                     ///< zigzag switch angle [deg]
  int executes = 4;                          ///< zigzag
  double stepDeg = 2;                        ///< spiral [deg]
  double holdTime = 120;                     ///< spiral [s]
  double turnTime = 300, releaseTime = 300;  ///< pull-out [s]
  std::filesystem::path outDir;              ///< empty = do not write files
};

/// Reads a case file; errors name the file and the key (manta::InputError).
Case readCase(const std::filesystem::path& file);

/// Runs a case: the summary (and notes on missing or estimated coefficients) goes to
/// `messages` as Info, the outputs to case.outDir (turning_circle.json/.csv, zigzag.json/.csv,
/// vertical_zigzag.*, spiral.json, pullout.json with pullout_{positive,negative}_rudder.csv,
/// stability.json). Returns false when the integrator failed.
bool runCase(const Case& c, const MessageHandler& messages = {});

}  // namespace manta::pipeline
