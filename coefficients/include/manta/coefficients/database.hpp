// The coefficient database: an SQLite file holding every captive-test run with its campaign
// (vehicle, geometry hash, solver and its settings) and every fitted coefficient set with the
// runs and model forms it came from.
//
// Each run is written in its own transaction as soon as it finishes, so a batch killed at any
// point (kill -9 included) keeps every finished run and no half-written one, and a resumed batch
// is served the finished runs instead of recomputing them. Every run carries a checksum of its
// condition and loads, checked whenever it is read: a run edited in place or damaged is refused.
// The file carries a schema version; version 1 (no checksums) is upgraded on open, a database of
// another version is refused, not altered.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "manta/coefficients/captive_run.hpp"
#include "manta/coefficients/extraction.hpp"

namespace manta::coefficients {

class Database {
 public:
  /// 2: runs carry a checksum; 3: fitted coefficients carry their covariance and U_num (1 and 2 are
  /// upgraded on open).
  static constexpr int kSchemaVersion = 3;

  /// Opens (creating if needed) the database file. Throws InputError naming the file for a
  /// file that is not an SQLite database, fails SQLite's quick integrity check, or has another
  /// schema version.
  explicit Database(const std::filesystem::path& file);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// The campaign of a vehicle geometry (by hash) and solver settings: created on first use,
  /// found again on later calls with the same hash, solver and settings.
  std::int64_t campaign(const std::string& vehicle, const std::string& geometryHash, const std::string& solver,
                        const std::string& settings);

  /// The stored run of this condition in the campaign, if any.
  std::optional<CaptiveRun> findRun(std::int64_t campaign, const CaptiveCondition& condition) const;
  /// Stores one run (one transaction). A condition already stored is left as it is.
  void insertRun(std::int64_t campaign, const CaptiveRun& run);
  /// Records a run that failed (solver error, divergence) with its message and log tail. It is
  /// not a result: a later batch tries the condition again.
  void recordFailure(std::int64_t campaign, const CaptiveCondition& condition, const std::string& message);
  /// The failure messages recorded for a campaign, oldest first.
  std::vector<std::string> failures(std::int64_t campaign) const;
  /// All runs of a campaign, in the order they were stored.
  std::vector<CaptiveRun> runs(std::int64_t campaign) const;

  /// The added-mass matrix of a campaign's (undeflected) vehicle, about the moment origin, SI, and
  /// the solver size it came from: stored once, so that a pipeline whose runs are all stored needs
  /// no influence matrix.
  struct StoredAddedMass {
    int panels = 0;
    Eigen::Matrix<double, 6, 6> matrix = Eigen::Matrix<double, 6, 6>::Zero();
  };
  void storeAddedMass(std::int64_t campaign, const StoredAddedMass& addedMass);
  /// The stored added masses of a campaign, if any (checked against their checksum).
  std::optional<StoredAddedMass> addedMass(std::int64_t campaign) const;

  /// Stores a fitted set with its provenance: the model forms and the ids of the runs used.
  std::int64_t insertFit(std::int64_t campaign, const std::vector<FittedCoefficient>& coefficients,
                         const std::string& description);
  /// The coefficients of the latest fit of a campaign (empty if none).
  std::vector<FittedCoefficient> latestFit(std::int64_t campaign) const;

  /// Moves committed transactions from the write-ahead log into the database file (also done when
  /// the database is closed and after every batch), so a copy of the file alone holds every run.
  void checkpoint();

  struct CampaignSummary {
    std::int64_t id = 0;
    std::string vehicle, geometryHash, solver, settings, created;
    int runs = 0, failures = 0, fits = 0;
  };
  struct Summary {
    std::string integrity;              ///< SQLite's integrity_check: "ok" or the faults found
    std::vector<std::int64_t> badRuns;  ///< ids of runs failing their checksum (refused when read)
    std::vector<CampaignSummary> campaigns;
  };
  /// The full integrity check and what each campaign holds (manta db check).
  Summary summary() const;

  const std::filesystem::path& file() const { return file_; }

 private:
  void sealRuns();  // fills the checksum of every run (upgrade from version 1)
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path file_;
};

/// The checksum stored with a run: the fingerprint of its campaign, condition, loads, size, wall
/// time and notes (doubles in shortest round-trip form).
std::string runChecksum(std::int64_t campaign, const CaptiveRun& run);

/// 64-bit FNV-1a hash of a text, as 16 hex digits (geometry and settings fingerprints).
std::string fingerprint(const std::string& text);

}  // namespace manta::coefficients
