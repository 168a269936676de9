// The report: from a vehicle file (the pipeline runs first) or a coefficient set to an HTML page
// with figures. This orchestrates the runs it shows (stability, turning circles at several rudder
// angles, the same turn with each set to compare, a 20°/20° zig-zag), writes their outputs under
// <outDir>/data and the manifest <outDir>/report.json (described by report/report.schema.json),
// and starts the renderer (report/render.py, matplotlib) on it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "manta/cfd/captive.hpp"
#include "manta/common/messages.hpp"

namespace manta::pipeline {

struct ReportOptions {
  std::filesystem::path input;         ///< vehicle TOML (runs the pipeline first) or coefficient-set JSON
  std::filesystem::path outDir;        ///< report.html, figures/, data/
  std::filesystem::path database;      ///< pipeline runs (vehicle input); default <outDir>/manta.db
  std::filesystem::path referenceSet;  ///< for the coefficient table; default the vehicle file's reference_set
  /// Further sets: their turning circles overlaid, their coefficients side by side with this set and the
  /// reference on this set's length and origin (e.g. a RANS set against the panel set and a tank set).
  std::vector<std::filesystem::path> compare;
  /// Vehicle files whose three views are drawn over this one's (vehicle input only; e.g. the start
  /// of a design against the design).
  std::vector<std::filesystem::path> compareVehicles;
  std::vector<double> ruddersDeg = {10, 20, 30};  ///< turning-circle rudder angles [deg]
  double speed = 0;                               ///< approach speed [m/s]; 0: the set's reference speed
  int panels = 4000;                              ///< panel count of the pipeline (vehicle input)
  cfd::PanelCaptiveOptions captive;               ///< the embedded solver's settings (vehicle input)
  /// The renderer and its interpreter; empty: $MANTA_REPORT_RENDERER or the source tree's
  /// report/render.py, and $MANTA_PYTHON or /usr/bin/python3 (Debian's, with matplotlib).
  std::filesystem::path renderer, python;
  bool render = true;  ///< false: write the data and report.json only
  bool svg = false;    ///< also write every figure as SVG (figures/<name>.svg) beside its PNG
  /// A `manta uncertainty` output folder to draw (coefficients ± U, track band, distributions, tornado).
  std::filesystem::path uncertainty;
  MessageHandler messages;
  void validate() const;
};

struct ReportSummary {
  std::filesystem::path html, manifest;  ///< report.html (if rendered), report.json
  bool maneuversOk = true;               ///< false if an integration failed (nothing rendered then)
};

/// The outline of a vehicle file for the overlaid three views (JSON: the hull profile as
/// (s aft of the nose, radius) pairs [m], and each appendage's name and planform corners
/// (s, y, z) [m], root leading edge, tip leading edge, tip and root trailing edges).
std::string vehicleOutlineJson(const std::filesystem::path& vehicleFile);

/// Builds the report. Throws InputError for bad input, std::runtime_error when the renderer
/// fails (naming the command).
ReportSummary makeReport(const ReportOptions& options);

/// The renderer manta was built with (report/render.py in the source tree).
std::filesystem::path defaultReportRenderer();
/// The interpreter of the plotting scripts: $MANTA_PYTHON, else Debian's /usr/bin/python3 (which has
/// python3-matplotlib; a python3 earlier on PATH may not), else python3.
std::filesystem::path plottingPython();

}  // namespace manta::pipeline
