// Free-running trial records (issue 20): what a vehicle's navigation recorded in a turning
// circle, zig-zag, spiral or pull-out, as the input of system identification (identification.hpp).
//
// The trial CSV (docs/identification.md) has the columns of manta's own time series
// (timeSeriesCsv, report.hpp), so a simulated run is a trial as it stands:
//   t_s                                   time [s], strictly increasing (a gap splits the record)
//   x0_m y0_m z0_m                        position of the body origin, earth axes NED [m]
//   phi_deg theta_deg psi_deg             Euler angles [deg]
//   u_m_s v_m_s w_m_s                     body velocities of the origin [m/s]
//   p_deg_s q_deg_s r_deg_s               body rates [deg/s]
//   dr_deg ds_deg db_deg                  measured deflections [deg] (an absent surface: 0)
//   uc_m_s                                propulsion command as command speed [m/s] (absent: the first u)
// Any subset of the twelve motion channels is measured; an empty cell is a missing value. Each
// measured channel needs its noise level (one standard deviation, in the column's unit), given in
// the file as a comment line `# sigma: psi_deg=0.1, r_deg_s=0.05` or on the command line. Other
// columns are ignored and listed.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "manta/eom/simulator.hpp"

namespace manta::maneuvers {

/// The motion channels a trial may measure.
inline constexpr int kChannelCount = 12;
struct ChannelInfo {
  const char* column;  ///< CSV column name
  int state;           ///< eom::idx index
  double toSI;         ///< column unit -> SI
  bool angle;          ///< an Euler angle: residuals are wrapped to (-π, π]
  const char* label;   ///< for plots: name [unit]
};
const std::array<ChannelInfo, kChannelCount>& trialChannels();
/// The channel of a column name, or -1.
int channelIndex(const std::string& column);

struct Trial {
  std::string file;       ///< where it came from (messages, provenance)
  std::vector<double> t;  ///< [s]
  /// value[c][i]: channel c at sample i, SI; NaN where not recorded.
  std::array<std::vector<double>, kChannelCount> value;
  std::array<bool, kChannelCount> measured{};  ///< the channel is in the record (with a noise level)
  std::array<double, kChannelCount> sigma{};   ///< noise standard deviation, SI
  /// Controls at each sample: deflections [rad] and command speed [m/s].
  std::vector<double> rudder, sternPlanes, bowPlanes, commandSpeed;
  std::vector<std::string> ignoredColumns;
  std::size_t size() const { return t.size(); }
};

struct TrialReadOptions {
  /// Noise levels by column name, in the column's unit; they take precedence over the file's.
  std::map<std::string, double> sigma;
  /// The motion channels to use (column names); empty: every one the file has. The others are
  /// ignored; a listed channel the file lacks is an error.
  std::vector<std::string> channels;
};

/// Reads a trial CSV. Malformed records throw InputError naming the file, the line and the column.
Trial readTrial(const std::filesystem::path& file, const TrialReadOptions& options = {});
Trial parseTrial(const std::string& text, const std::string& file, const TrialReadOptions& options = {});
/// The trial as CSV (the format above, sigma line included; missing values as empty cells).
std::string trialCsv(const Trial& trial);

/// The samples of a simulation as a trial: the channels with sigma > 0 are measured, each with
/// Gaussian noise of that standard deviation (SI) drawn from `rng` (none when `rng` is null); the
/// deflections are the simulated actuator states, the command speed the commanded one.
Trial trialFromSimulation(const eom::SimulationResult& sim, const std::array<double, kChannelCount>& sigma,
                          std::mt19937_64* rng, const std::string& name);

/// The median time step of a record [s] (0 for a single sample).
double medianStep(const Trial& trial);

/// Sample indices where a record breaks: a time step more than `gapFactor` times the median step
/// starts a new piece (the first piece starts at 0). Gaps split the multiple-shooting segments.
std::vector<std::size_t> trialPieces(const Trial& trial, double gapFactor);

/// Replays a trial's recorded controls: linear between samples, as prescribed deflections
/// (eom::Commands::prescribed), so the simulated boat sees the angles that were measured.
class TrialControls : public eom::Controller {
 public:
  explicit TrialControls(const Trial& trial) : trial_(trial) {}
  eom::Commands commands(double t, const double* x) const override;

 private:
  const Trial& trial_;
  mutable std::size_t hint_ = 0;
};

/// The state at sample i from the measured channels, the others (and missing values) from `fill`.
eom::StateVector trialState(const Trial& trial, std::size_t i, const eom::StateVector& fill);

}  // namespace manta::maneuvers
