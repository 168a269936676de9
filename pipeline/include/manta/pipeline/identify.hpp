// manta identify: coefficients corrected from free-running trials (issue 20), written out for
// machines (the identified set with provenance, changes.csv, correlation CSVs, identification.json,
// the trials re-simulated) and for people (report.md with the table of changes and the
// identifiability findings, and plots of every measured channel before and after).
#pragma once

#include <filesystem>
#include <vector>

#include "manta/common/messages.hpp"
#include "manta/maneuvers/identification.hpp"

namespace manta::pipeline {

struct IdentifyOptions {
  std::filesystem::path setFile;                    ///< starting coefficient set (JSON)
  std::vector<std::filesystem::path> trajectories;  ///< trial CSVs (maneuvers/trial.hpp)
  maneuvers::TrialReadOptions read;
  maneuvers::IdentificationOptions identification;
  std::filesystem::path outDir;
  bool plots = true;  ///< report/identify_plots.py (matplotlib)
  MessageHandler messages;
};

struct IdentifySummary {
  maneuvers::IdentificationResult result;
  std::filesystem::path setFile, report;
};

/// Reads the set and the trials (InputError naming file, line and column), identifies, writes.
IdentifySummary identifyFromTrials(const IdentifyOptions& options);

}  // namespace manta::pipeline
