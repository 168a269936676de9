// `manta uncertainty`: every prediction with its uncertainty (issue 17). From a coefficient set
// (its fits' covariances and U_num as stored, plus the user's spreads) or from a vehicle file
// (the pipeline on three meshes first, giving every coefficient its U_num), the joint distribution
// of the coefficients, the maneuvers' and stability indices' Monte Carlo statistics against the
// first-order estimate, and the ranked contributions. Results go to the output folder as JSON and
// CSV; `manta report --uncertainty DIR` draws them.
#pragma once

#include <filesystem>
#include <optional>

#include "manta/cfd/captive.hpp"
#include "manta/coefficients/distribution.hpp"
#include "manta/common/messages.hpp"
#include "manta/maneuvers/uncertainty.hpp"
#include "manta/pipeline/uncertainty.hpp"

namespace manta::pipeline {

struct PropagationOptions {
  std::filesystem::path input;     ///< coefficient-set JSON, or vehicle TOML (three-mesh pipeline first)
  std::filesystem::path outDir;    ///< outputs (and, for a vehicle, the pipeline's)
  std::filesystem::path database;  ///< vehicle input; default <outDir>/manta.db
  int panels = 4000;               ///< finest mesh (vehicle input)
  cfd::PanelCaptiveOptions captive;
  DiscretisationStudyOptions discretisation;
  coefficients::DistributionOptions distribution;
  maneuvers::UncertaintyOptions propagation;  ///< speed 0: the set's reference speed
  MessageHandler messages;
  void validate() const;
};

struct PropagationSummary {
  std::filesystem::path setFile;  ///< the set propagated (the pipeline's for a vehicle input)
  std::filesystem::path json, samplesCsv, rankingCsv, tracksCsv, coefficientsCsv;
  maneuvers::UncertaintyResult result;
};

/// Writes propagation.json, propagation_samples.csv, propagation_ranking.csv,
/// propagation_tracks.csv and propagation_coefficients.csv (value, fit σ, U_num, the σ used and
/// its make-up per coefficient) in the output folder. A set whose coefficients carry no
/// uncertainty and no spread given is an InputError (it would propagate nothing).
PropagationSummary propagate(const PropagationOptions& options);

}  // namespace manta::pipeline
