#include "manta/coefficients/database.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "manta/coefficients/coefficient_set.hpp"

namespace manta::coefficients {

namespace {
const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS campaigns (
  id INTEGER PRIMARY KEY, vehicle TEXT NOT NULL, geometry_hash TEXT NOT NULL, solver TEXT NOT NULL,
  settings TEXT NOT NULL, created TEXT NOT NULL DEFAULT (datetime('now')),
  UNIQUE (geometry_hash, solver, settings));
CREATE TABLE IF NOT EXISTS runs (
  id INTEGER PRIMARY KEY, campaign INTEGER NOT NULL REFERENCES campaigns(id), test TEXT NOT NULL,
  speed REAL NOT NULL, drift REAL NOT NULL, incidence REAL NOT NULL, arm_radius REAL NOT NULL,
  rudder REAL NOT NULL, stern_planes REAL NOT NULL, bow_planes REAL NOT NULL,
  X REAL, Y REAL, Z REAL, K REAL, M REAL, N REAL, Xp REAL, Yp REAL, Zp REAL, Kp REAL, Mp REAL, Np REAL,
  panels INTEGER, wall_time REAL, notes TEXT, created TEXT NOT NULL DEFAULT (datetime('now')), checksum TEXT,
  UNIQUE (campaign, test, speed, drift, incidence, arm_radius, rudder, stern_planes, bow_planes));
CREATE TABLE IF NOT EXISTS failures (
  id INTEGER PRIMARY KEY, campaign INTEGER NOT NULL REFERENCES campaigns(id), test TEXT NOT NULL,
  speed REAL NOT NULL, drift REAL NOT NULL, incidence REAL NOT NULL, arm_radius REAL NOT NULL,
  rudder REAL NOT NULL, stern_planes REAL NOT NULL, bow_planes REAL NOT NULL, message TEXT NOT NULL,
  created TEXT NOT NULL DEFAULT (datetime('now')));
CREATE TABLE IF NOT EXISTS added_mass (
  campaign INTEGER PRIMARY KEY REFERENCES campaigns(id), panels INTEGER NOT NULL, matrix TEXT NOT NULL,
  checksum TEXT NOT NULL, created TEXT NOT NULL DEFAULT (datetime('now')));
CREATE TABLE IF NOT EXISTS fits (
  id INTEGER PRIMARY KEY, campaign INTEGER NOT NULL REFERENCES campaigns(id), description TEXT NOT NULL,
  runs TEXT NOT NULL, created TEXT NOT NULL DEFAULT (datetime('now')));
CREATE TABLE IF NOT EXISTS fitted (
  fit INTEGER NOT NULL REFERENCES fits(id), name TEXT NOT NULL, value REAL NOT NULL, stderr REAL NOT NULL,
  r_squared REAL, points INTEGER, range_min REAL, range_max REAL, model TEXT, covariance TEXT, u_num REAL,
  u_num_method TEXT, PRIMARY KEY (fit, name));
)sql";

// A prepared statement, finalised on scope exit.
struct Statement {
  sqlite3_stmt* s = nullptr;
  Statement(sqlite3* db, const char* sql, const std::string& file) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
      throw InputError(file, "(database)", std::string("cannot prepare a query: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
};
}  // namespace

namespace {
#define MANTA_RUN_COLUMNS                                                                           \
  "test, speed, drift, incidence, arm_radius, rudder, stern_planes, bow_planes, X, Y, Z, K, M, N, " \
  "Xp, Yp, Zp, Kp, Mp, Np, panels, wall_time, notes"
constexpr const char* kRunColumns = MANTA_RUN_COLUMNS;
// What a read adds to kRunColumns: the row id and its stored checksum (columns 23 and 24).
constexpr const char* kCheckedRunColumns = MANTA_RUN_COLUMNS ", id, checksum";
#undef MANTA_RUN_COLUMNS

CaptiveRun readRunColumns(sqlite3_stmt* s, const std::string& file) {
  CaptiveRun r;
  const auto* t = sqlite3_column_text(s, 0);
  const std::string name = t ? reinterpret_cast<const char*>(t) : "";
  const auto test = captiveTestFromString(name);
  if (!test) throw InputError(file, "runs.test", "unknown test \"" + name + "\" (known: " + captiveTestNames() + ")");
  auto& k = r.condition;
  k.test = *test;
  double* c[7] = {&k.speed, &k.drift, &k.incidence, &k.armRadius, &k.rudder, &k.sternPlanes, &k.bowPlanes};
  for (int k = 0; k < 7; ++k) *c[k] = sqlite3_column_double(s, 1 + k);
  for (int k = 0; k < 6; ++k) r.loads[k] = sqlite3_column_double(s, 8 + k);
  for (int k = 0; k < 6; ++k) r.prime[k] = sqlite3_column_double(s, 14 + k);
  r.panels = sqlite3_column_int(s, 20);
  r.wallTime = sqlite3_column_double(s, 21);
  const auto* n = sqlite3_column_text(s, 22);
  r.notes = n ? reinterpret_cast<const char*>(n) : "";
  return r;
}

// Reads a run and checks it against its checksum: a value edited in place or a page damaged
// without breaking SQLite's structure is refused, never used.
CaptiveRun readRun(sqlite3_stmt* s, std::int64_t campaign, const std::string& file) {
  CaptiveRun r = readRunColumns(s, file);
  const std::int64_t id = sqlite3_column_int64(s, 23);
  const auto* c = sqlite3_column_text(s, 24);
  const std::string stored = c ? reinterpret_cast<const char*>(c) : "";
  if (stored != runChecksum(campaign, r))
    throw InputError(file, fmt::format("runs (id {})", id),
                     stored.empty() ? "has no checksum (written outside manta)"
                                    : "fails its checksum: edited in place or damaged (manta db check lists such runs; "
                                      "delete the row to have the run computed again)");
  return r;
}
}  // namespace

struct Database::Impl {
  sqlite3* db = nullptr;
  std::string file;
  void exec(const char* sql) const {
    char* err = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw InputError(file, "(database)", msg);
    }
  }
  void step(Statement& st) const {
    const int rc = sqlite3_step(st.s);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) throw InputError(file, "(database)", sqlite3_errmsg(db));
  }
  // Binds the condition columns of a run starting at parameter `first`.
  static void bindCondition(sqlite3_stmt* s, int first, const CaptiveCondition& r) {
    sqlite3_bind_text(s, first, std::string(toString(r.test)).c_str(), -1, SQLITE_TRANSIENT);
    const double v[7] = {r.speed, r.drift, r.incidence, r.armRadius, r.rudder, r.sternPlanes, r.bowPlanes};
    for (int k = 0; k < 7; ++k) sqlite3_bind_double(s, first + 1 + k, v[k]);
  }
};

Database::Database(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()), file_(file) {
  impl_->file = file.string();
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path());
  if (sqlite3_open_v2(impl_->file.c_str(), &impl_->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = impl_->db ? sqlite3_errmsg(impl_->db) : "cannot open";
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    throw InputError(impl_->file, "(database)", msg);
  }
  sqlite3_busy_timeout(impl_->db, 10000);
  int upgradeFrom = 0;  // the older schema version found, 0 when current or new
  try {
    // A damaged page or an edit that broke the file's structure is found before anything is read.
    {
      Statement check(impl_->db, "PRAGMA quick_check", impl_->file);
      if (sqlite3_step(check.s) == SQLITE_ROW) {
        const char* r = reinterpret_cast<const char*>(sqlite3_column_text(check.s, 0));
        if (r && std::string(r) != "ok") throw InputError(impl_->file, "(integrity)", std::string("damaged: ") + r);
      }
    }
    // Write-ahead log with full sync: a committed run survives a crash of the process.
    impl_->exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON;");
    // A database of another schema version is refused before anything is written.
    {
      Statement exists(impl_->db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                       impl_->file);
      const bool hasMeta = sqlite3_step(exists.s) == SQLITE_ROW && sqlite3_column_int(exists.s, 0) > 0;
      if (!hasMeta) {
        Statement tables(impl_->db, "SELECT count(*) FROM sqlite_master WHERE type = 'table'", impl_->file);
        if (sqlite3_step(tables.s) == SQLITE_ROW && sqlite3_column_int(tables.s, 0) > 0)
          throw InputError(impl_->file, "schema_version", "an SQLite file, but not a manta database");
      }
      Statement q(impl_->db, hasMeta ? "SELECT value FROM meta WHERE key = 'schema_version'" : "SELECT NULL WHERE 0",
                  impl_->file);
      if (sqlite3_step(q.s) == SQLITE_ROW) {
        const std::string v = reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0));
        if (v == "1" || v == "2")
          upgradeFrom = std::stoi(v);
        else if (v != std::to_string(kSchemaVersion))
          throw InputError(
              impl_->file, "schema_version",
              "database schema version " + v + "; this manta reads version " + std::to_string(kSchemaVersion));
      }
    }
    impl_->exec("BEGIN IMMEDIATE");
    if (upgradeFrom == 1) {
      // Version 1 had no run checksums: add the column and seal the runs as they are now (an
      // edit made before the upgrade cannot be told from the original).
      impl_->exec("ALTER TABLE runs ADD COLUMN checksum TEXT");
      sealRuns();
    }
    if (upgradeFrom == 1 || upgradeFrom == 2) {
      // Version 2 kept a fitted coefficient's standard error only: add its covariance with the
      // fit's other terms and its discretisation uncertainty (empty for the fits stored before).
      for (const char* column : {"covariance TEXT", "u_num REAL", "u_num_method TEXT"}) {
        const std::string name = std::string(column).substr(0, std::string(column).find(' '));
        Statement has(impl_->db, "SELECT count(*) FROM pragma_table_info('fitted') WHERE name = ?", impl_->file);
        sqlite3_bind_text(has.s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
        if (sqlite3_step(has.s) == SQLITE_ROW && sqlite3_column_int(has.s, 0) == 0)
          impl_->exec(("ALTER TABLE fitted ADD COLUMN " + std::string(column)).c_str());
      }
      impl_->exec("UPDATE meta SET value = '3' WHERE key = 'schema_version'");
    }
    impl_->exec(kSchema);
    impl_->exec(
        ("INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', '" + std::to_string(kSchemaVersion) + "')")
            .c_str());
    impl_->exec("COMMIT");
  } catch (const std::exception& e) {
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    if (const auto* ie = dynamic_cast<const InputError*>(&e)) throw *ie;
    throw InputError(impl_->file, "(database)", e.what());
  }
}

Database::~Database() {
  if (impl_ && impl_->db) {
    // Committed runs move from the write-ahead log into the file itself, so the file alone
    // (copied, mailed) holds everything.
    sqlite3_wal_checkpoint_v2(impl_->db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
    sqlite3_close(impl_->db);
  }
}

void Database::checkpoint() {
  if (sqlite3_wal_checkpoint_v2(impl_->db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr) != SQLITE_OK)
    throw InputError(impl_->file, "(database)", std::string("checkpoint failed: ") + sqlite3_errmsg(impl_->db));
}

Database::Summary Database::summary() const {
  Summary s;
  {
    Statement q(impl_->db, "PRAGMA integrity_check", impl_->file);
    while (sqlite3_step(q.s) == SQLITE_ROW) {
      const char* r = reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0));
      s.integrity += (s.integrity.empty() ? "" : "; ") + std::string(r ? r : "?");
    }
  }
  {
    const std::string sql = std::string("SELECT ") + kCheckedRunColumns + ", campaign FROM runs ORDER BY id";
    Statement q(impl_->db, sql.c_str(), impl_->file);
    while (sqlite3_step(q.s) == SQLITE_ROW) {
      try {
        readRun(q.s, sqlite3_column_int64(q.s, 25), impl_->file);
      } catch (const InputError&) {
        s.badRuns.push_back(sqlite3_column_int64(q.s, 23));
      }
    }
  }
  Statement q(impl_->db,
              "SELECT c.id, c.vehicle, c.solver, c.settings, c.created, c.geometry_hash, "
              "(SELECT count(*) FROM runs r WHERE r.campaign = c.id), "
              "(SELECT count(*) FROM failures f WHERE f.campaign = c.id), "
              "(SELECT count(*) FROM fits t WHERE t.campaign = c.id) FROM campaigns c ORDER BY c.id",
              impl_->file);
  while (sqlite3_step(q.s) == SQLITE_ROW) {
    CampaignSummary c;
    c.id = sqlite3_column_int64(q.s, 0);
    auto text = [&](int k) {
      const auto* t = sqlite3_column_text(q.s, k);
      return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
    };
    c.vehicle = text(1);
    c.solver = text(2);
    c.settings = text(3);
    c.created = text(4);
    c.geometryHash = text(5);
    c.runs = sqlite3_column_int(q.s, 6);
    c.failures = sqlite3_column_int(q.s, 7);
    c.fits = sqlite3_column_int(q.s, 8);
    s.campaigns.push_back(c);
  }
  return s;
}

std::int64_t Database::campaign(const std::string& vehicle, const std::string& hash, const std::string& solver,
                                const std::string& settings) {
  {
    Statement ins(impl_->db,
                  "INSERT OR IGNORE INTO campaigns (vehicle, geometry_hash, solver, settings) VALUES (?, ?, ?, ?)",
                  impl_->file);
    sqlite3_bind_text(ins.s, 1, vehicle.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(ins.s, 2, hash.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(ins.s, 3, solver.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(ins.s, 4, settings.c_str(), -1, SQLITE_TRANSIENT);
    impl_->step(ins);
  }
  Statement q(impl_->db, "SELECT id FROM campaigns WHERE geometry_hash = ? AND solver = ? AND settings = ?",
              impl_->file);
  sqlite3_bind_text(q.s, 1, hash.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q.s, 2, solver.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q.s, 3, settings.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(q.s) != SQLITE_ROW) throw InputError(impl_->file, "campaigns", "campaign not stored");
  return sqlite3_column_int64(q.s, 0);
}

std::string runChecksum(std::int64_t campaign, const CaptiveRun& r) {
  // Doubles in their shortest round-trip form: the text is the same exactly when the values are.
  const auto& c = r.condition;
  std::string text = fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}", campaign, toString(c.test), c.speed, c.drift,
                                 c.incidence, c.armRadius, c.rudder, c.sternPlanes, c.bowPlanes);
  for (int k = 0; k < 6; ++k) text += fmt::format("|{}", r.loads[k]);
  for (int k = 0; k < 6; ++k) text += fmt::format("|{}", r.prime[k]);
  text += fmt::format("|{}|{}|", r.panels, r.wallTime);
  text += r.notes;
  return fingerprint(text);
}

void Database::sealRuns() {
  std::vector<std::pair<std::int64_t, std::string>> sums;
  {
    const std::string sql = std::string("SELECT ") + kRunColumns + ", id, campaign FROM runs";
    Statement q(impl_->db, sql.c_str(), impl_->file);
    while (sqlite3_step(q.s) == SQLITE_ROW)
      sums.emplace_back(sqlite3_column_int64(q.s, 23),
                        runChecksum(sqlite3_column_int64(q.s, 24), readRunColumns(q.s, impl_->file)));
  }
  for (const auto& [id, sum] : sums) {
    Statement u(impl_->db, "UPDATE runs SET checksum = ? WHERE id = ?", impl_->file);
    sqlite3_bind_text(u.s, 1, sum.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(u.s, 2, id);
    impl_->step(u);
  }
}

std::optional<CaptiveRun> Database::findRun(std::int64_t campaign, const CaptiveCondition& c) const {
  const std::string sql = std::string("SELECT ") + kCheckedRunColumns +
                          " FROM runs WHERE campaign = ? AND test = ? AND speed = ? AND drift = ? AND incidence = ? "
                          "AND arm_radius = ? AND rudder = ? AND stern_planes = ? AND bow_planes = ?";
  Statement q(impl_->db, sql.c_str(), impl_->file);
  sqlite3_bind_int64(q.s, 1, campaign);
  Impl::bindCondition(q.s, 2, c);
  if (sqlite3_step(q.s) != SQLITE_ROW) return std::nullopt;
  return readRun(q.s, campaign, impl_->file);
}

void Database::insertRun(std::int64_t campaign, const CaptiveRun& r) {
  const std::string sql =
      std::string("INSERT OR IGNORE INTO runs (campaign, ") + kRunColumns +
      ", checksum) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)";
  Statement ins(impl_->db, sql.c_str(), impl_->file);
  sqlite3_bind_int64(ins.s, 1, campaign);
  Impl::bindCondition(ins.s, 2, r.condition);
  for (int k = 0; k < 6; ++k) sqlite3_bind_double(ins.s, 10 + k, r.loads[k]);
  for (int k = 0; k < 6; ++k) sqlite3_bind_double(ins.s, 16 + k, r.prime[k]);
  sqlite3_bind_int(ins.s, 22, r.panels);
  sqlite3_bind_double(ins.s, 23, r.wallTime);
  sqlite3_bind_text(ins.s, 24, r.notes.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(ins.s, 25, runChecksum(campaign, r).c_str(), -1, SQLITE_TRANSIENT);
  impl_->step(ins);  // one statement = one (autocommit) transaction
}

void Database::recordFailure(std::int64_t campaign, const CaptiveCondition& c, const std::string& message) {
  Statement ins(impl_->db,
                "INSERT INTO failures (campaign, test, speed, drift, incidence, arm_radius, rudder, stern_planes, "
                "bow_planes, message) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                impl_->file);
  sqlite3_bind_int64(ins.s, 1, campaign);
  Impl::bindCondition(ins.s, 2, c);
  sqlite3_bind_text(ins.s, 10, message.c_str(), -1, SQLITE_TRANSIENT);
  impl_->step(ins);
}

std::vector<std::string> Database::failures(std::int64_t campaign) const {
  Statement q(impl_->db, "SELECT message FROM failures WHERE campaign = ? ORDER BY id", impl_->file);
  sqlite3_bind_int64(q.s, 1, campaign);
  std::vector<std::string> out;
  while (sqlite3_step(q.s) == SQLITE_ROW) out.push_back(reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0)));
  return out;
}

std::vector<CaptiveRun> Database::runs(std::int64_t campaign) const {
  const std::string sql = std::string("SELECT ") + kCheckedRunColumns + " FROM runs WHERE campaign = ? ORDER BY id";
  Statement q(impl_->db, sql.c_str(), impl_->file);
  sqlite3_bind_int64(q.s, 1, campaign);
  std::vector<CaptiveRun> out;
  while (sqlite3_step(q.s) == SQLITE_ROW) out.push_back(readRun(q.s, campaign, impl_->file));
  return out;
}

namespace {
// The 36 entries, row by row, in shortest round-trip form (the text is equal exactly when the
// values are), and the checksum of campaign, size and text.
std::string addedMassText(const Eigen::Matrix<double, 6, 6>& M) {
  std::string text;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) text += fmt::format("{}{}", text.empty() ? "" : " ", M(i, j));
  return text;
}
std::string addedMassChecksum(std::int64_t campaign, int panels, const std::string& text) {
  return fingerprint(fmt::format("{}|{}|{}", campaign, panels, text));
}
}  // namespace

void Database::storeAddedMass(std::int64_t campaign, const StoredAddedMass& a) {
  const std::string text = addedMassText(a.matrix);
  Statement ins(impl_->db, "INSERT OR REPLACE INTO added_mass (campaign, panels, matrix, checksum) VALUES (?, ?, ?, ?)",
                impl_->file);
  sqlite3_bind_int64(ins.s, 1, campaign);
  sqlite3_bind_int(ins.s, 2, a.panels);
  sqlite3_bind_text(ins.s, 3, text.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(ins.s, 4, addedMassChecksum(campaign, a.panels, text).c_str(), -1, SQLITE_TRANSIENT);
  impl_->step(ins);
}

std::optional<Database::StoredAddedMass> Database::addedMass(std::int64_t campaign) const {
  Statement q(impl_->db, "SELECT panels, matrix, checksum FROM added_mass WHERE campaign = ?", impl_->file);
  sqlite3_bind_int64(q.s, 1, campaign);
  if (sqlite3_step(q.s) != SQLITE_ROW) return std::nullopt;
  StoredAddedMass a;
  a.panels = sqlite3_column_int(q.s, 0);
  const auto* m = sqlite3_column_text(q.s, 1);
  const auto* c = sqlite3_column_text(q.s, 2);
  const std::string text = m ? reinterpret_cast<const char*>(m) : "";
  const std::string where = fmt::format("added_mass (campaign {})", campaign);
  if (!c || addedMassChecksum(campaign, a.panels, text) != reinterpret_cast<const char*>(c))
    throw InputError(impl_->file, where, "fails its checksum: edited in place or damaged (delete the row)");
  std::istringstream in(text);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      if (!(in >> a.matrix(i, j))) throw InputError(impl_->file, where, "not 36 numbers");
  return a;
}

std::int64_t Database::insertFit(std::int64_t campaign, const std::vector<FittedCoefficient>& coefficients,
                                 const std::string& description) {
  // The fit and all its coefficients in one transaction: never half a set.
  impl_->exec("BEGIN IMMEDIATE");
  try {
    std::string runIds;
    {
      Statement q(impl_->db, "SELECT group_concat(id) FROM runs WHERE campaign = ?", impl_->file);
      sqlite3_bind_int64(q.s, 1, campaign);
      if (sqlite3_step(q.s) == SQLITE_ROW && sqlite3_column_text(q.s, 0))
        runIds = reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0));
    }
    std::int64_t id = 0;
    {
      Statement ins(impl_->db, "INSERT INTO fits (campaign, description, runs) VALUES (?, ?, ?)", impl_->file);
      sqlite3_bind_int64(ins.s, 1, campaign);
      sqlite3_bind_text(ins.s, 2, description.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(ins.s, 3, runIds.c_str(), -1, SQLITE_TRANSIENT);
      impl_->step(ins);
      id = sqlite3_last_insert_rowid(impl_->db);
    }
    for (const auto& c : coefficients) {
      Statement ins(impl_->db,
                    "INSERT INTO fitted (fit, name, value, stderr, r_squared, points, range_min, range_max, model, "
                    "covariance, u_num, u_num_method) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    impl_->file);
      sqlite3_bind_int64(ins.s, 1, id);
      sqlite3_bind_text(ins.s, 2, c.name.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(ins.s, 3, c.value);
      sqlite3_bind_double(ins.s, 4, c.standardError);
      sqlite3_bind_double(ins.s, 5, c.rSquared);
      sqlite3_bind_int(ins.s, 6, c.points);
      sqlite3_bind_double(ins.s, 7, c.rangeMin);
      sqlite3_bind_double(ins.s, 8, c.rangeMax);
      sqlite3_bind_text(ins.s, 9, c.model.c_str(), -1, SQLITE_TRANSIENT);
      const std::string cov =
          nlohmann::json(c.covariance).dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
      sqlite3_bind_text(ins.s, 10, cov.c_str(), -1, SQLITE_TRANSIENT);
      if (c.uNum)
        sqlite3_bind_double(ins.s, 11, *c.uNum);
      else
        sqlite3_bind_null(ins.s, 11);
      sqlite3_bind_text(ins.s, 12, c.uNumMethod.c_str(), -1, SQLITE_TRANSIENT);
      impl_->step(ins);
    }
    impl_->exec("COMMIT");
    return id;
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<FittedCoefficient> Database::latestFit(std::int64_t campaign) const {
  Statement q(impl_->db,
              "SELECT name, value, stderr, r_squared, points, range_min, range_max, model, covariance, u_num, "
              "u_num_method FROM fitted WHERE fit = "
              "(SELECT max(id) FROM fits WHERE campaign = ?) ORDER BY rowid",
              impl_->file);
  sqlite3_bind_int64(q.s, 1, campaign);
  std::vector<FittedCoefficient> out;
  while (sqlite3_step(q.s) == SQLITE_ROW) {
    FittedCoefficient c;
    c.name = reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0));
    c.value = sqlite3_column_double(q.s, 1);
    c.standardError = sqlite3_column_double(q.s, 2);
    c.rSquared = sqlite3_column_double(q.s, 3);
    c.points = sqlite3_column_int(q.s, 4);
    c.rangeMin = sqlite3_column_double(q.s, 5);
    c.rangeMax = sqlite3_column_double(q.s, 6);
    const auto* m = sqlite3_column_text(q.s, 7);
    c.model = m ? reinterpret_cast<const char*>(m) : "";
    if (const auto* cov = sqlite3_column_text(q.s, 8)) {
      const auto j = nlohmann::json::parse(reinterpret_cast<const char*>(cov), nullptr, false);
      if (!j.is_object()) throw InputError(impl_->file, "fitted.covariance", "not a JSON object for " + c.name);
      for (auto it = j.begin(); it != j.end(); ++it)
        if (it->is_number()) c.covariance[it.key()] = it->get<double>();
    }
    if (sqlite3_column_type(q.s, 9) != SQLITE_NULL) c.uNum = sqlite3_column_double(q.s, 9);
    if (const auto* um = sqlite3_column_text(q.s, 10)) c.uNumMethod = reinterpret_cast<const char*>(um);
    out.push_back(c);
  }
  return out;
}

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace manta::coefficients
