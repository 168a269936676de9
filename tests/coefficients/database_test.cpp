#include "manta/coefficients/database.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "manta/coefficients/coefficient_set.hpp"

using namespace manta::coefficients;
using manta::InputError;

namespace {
std::string freshFile(const std::string& name) {
  const std::string f = testing::TempDir() + "/" + name;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(f + ext);
  return f;
}
// Runs SQL on the file directly, as a user with the sqlite3 shell would (the Database closed).
void editWithSqlite(const std::string& file, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
}
CaptiveRun run(CaptiveTest test, double drift, double Yp) {
  CaptiveRun r;
  r.condition.test = test;
  r.condition.speed = 3.0;
  r.condition.drift = drift;
  r.prime[1] = Yp;
  r.loads[1] = Yp * 4491 * 18.16;
  r.panels = 1234;
  r.wallTime = 0.02;
  return r;
}
}  // namespace

// Runs are stored per campaign, found again by their condition (exactly), kept across
// reopening, and a condition stored twice stays one row.
TEST(Database, StoresFindsAndNeverDuplicatesRuns) {
  const std::string f = freshFile("runs.db");
  std::int64_t c1 = 0;
  {
    Database db(f);
    c1 = db.campaign("SUBOFF", fingerprint("geometry A"), "panel", "mesh 40 16");
    EXPECT_EQ(db.campaign("SUBOFF", fingerprint("geometry A"), "panel", "mesh 40 16"), c1);
    const auto c2 = db.campaign("SUBOFF", fingerprint("geometry B"), "panel", "mesh 40 16");
    EXPECT_NE(c2, c1);
    db.insertRun(c1, run(CaptiveTest::Drift, 0.0349, 0.0011));
    db.insertRun(c1, run(CaptiveTest::Drift, -0.0349, -0.0011));
    db.insertRun(c1, run(CaptiveTest::Drift, 0.0349, 0.9999));  // the same condition again: ignored
    EXPECT_TRUE(db.runs(c2).empty());
  }
  Database db(f);
  const auto all = db.runs(c1);
  ASSERT_EQ(all.size(), 2u);
  CaptiveCondition q;
  q.test = CaptiveTest::Drift;
  q.speed = 3.0;
  q.drift = 0.0349;
  const auto found = db.findRun(c1, q);
  ASSERT_TRUE(found.has_value());
  EXPECT_DOUBLE_EQ(found->prime[1], 0.0011);
  EXPECT_EQ(found->panels, 1234);
  q.drift = 0.0350;
  EXPECT_FALSE(db.findRun(c1, q).has_value());
}

TEST(Database, FitsKeepTheirCoefficientsAndProvenance) {
  const std::string f = freshFile("fits.db");
  Database db(f);
  const auto c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
  db.insertRun(c, run(CaptiveTest::Drift, 0.1, 0.007));
  EXPECT_TRUE(db.latestFit(c).empty());
  std::vector<FittedCoefficient> fit = {
      {"Yv", -0.0305, 4.9e-5, 0.99999, 15, -0.24, 0.24, "Y' = Yv v' + Yv|v| v'|v'|", {}, {}, {}},
      {"Nv", -0.0149, 2.4e-5, 0.99998, 15, -0.24, 0.24, "N' = ...", {}, {}, {}}};
  db.insertFit(c, fit, "seed rules, squared loss");
  fit[0].value = -0.031;
  db.insertFit(c, fit, "second fit");
  const auto latest = db.latestFit(c);
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_DOUBLE_EQ(latest[0].value, -0.031);
  EXPECT_DOUBLE_EQ(latest[1].standardError, 2.4e-5);
  EXPECT_EQ(latest[0].model, "Y' = Yv v' + Yv|v| v'|v'|");
}

// A fitted coefficient keeps its covariance with the fit's other terms and its U_num, exactly.
TEST(Database, FitsKeepCovarianceAndDiscretisationUncertainty) {
  const std::string f = freshFile("fits_cov.db");
  Database db(f);
  const auto c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
  FittedCoefficient yv{"Yv", -0.0305, 4.9e-5, 0.99999, 15, -0.24, 0.24, "Y' = Yv v' + Yv|v| v'|v'|", {}, {}, {}};
  yv.covariance = {{"Yv", 4.9e-5 * 4.9e-5}, {"Yv|v|", -1.3e-9 / 3}};
  yv.uNum = 2.5e-4;
  yv.uNumMethod = "GCI monotone p = 2.00, F_s = 1.25";
  FittedCoefficient nv{"Nv", -0.0149, 2.4e-5, 0.99998, 15, -0.24, 0.24, "N' = ...", {}, {}, {}};
  db.insertFit(c, {yv, nv}, "with U_num");
  const auto got = db.latestFit(c);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].covariance, yv.covariance);
  ASSERT_TRUE(got[0].uNum.has_value());
  EXPECT_DOUBLE_EQ(*got[0].uNum, 2.5e-4);
  EXPECT_EQ(got[0].uNumMethod, yv.uNumMethod);
  EXPECT_TRUE(got[1].covariance.empty());
  EXPECT_FALSE(got[1].uNum.has_value());
}

// A version-2 database (fits without covariance or U_num) is upgraded on open; its fits still read.
TEST(Database, AVersionTwoDatabaseIsUpgraded) {
  const std::string f = freshFile("v2.db");
  std::int64_t c = 0;
  {
    Database db(f);
    c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
    db.insertFit(c, {{"Yv", -0.03, 1e-5, 1, 5, -0.1, 0.1, "Y' = ...", {}, {}, {}}}, "old fit");
  }
  editWithSqlite(f,
                 "ALTER TABLE fitted DROP COLUMN covariance; ALTER TABLE fitted DROP COLUMN u_num; ALTER TABLE "
                 "fitted DROP COLUMN u_num_method; UPDATE meta SET value = '2' WHERE key = 'schema_version'");
  Database db(f);
  const auto got = db.latestFit(c);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_DOUBLE_EQ(got[0].value, -0.03);
  EXPECT_FALSE(got[0].uNum.has_value());
  // and a new fit with a covariance goes into the upgraded table
  db.insertFit(c, {{"Nv", -0.01, 1e-5, 1, 5, -0.1, 0.1, "N' = ...", {{"Nv", 1e-10}}, {}, {}}}, "new fit");
  EXPECT_DOUBLE_EQ(db.latestFit(c)[0].covariance.at("Nv"), 1e-10);
}

// Another schema version, an SQLite file of something else, and a file that is not a
// database are refused by name; none of them is modified.
TEST(Database, ForeignFilesAreRefused) {
  const std::string f = freshFile("old.db");
  { Database db(f); }
  editWithSqlite(f, "UPDATE meta SET value = '0' WHERE key = 'schema_version'");
  auto refuses = [](const std::string& file, const std::string& pattern) {
    try {
      Database db(file);
      ADD_FAILURE() << file << " accepted";
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
    }
  };
  refuses(f, "old.db: schema_version: database schema version 0; this manta reads version 3");
  const std::string other = freshFile("other.db");
  editWithSqlite(other, "CREATE TABLE t (x)");
  refuses(other, "other.db: schema_version: an SQLite file, but not a manta database");
  const std::string text = freshFile("text.db");
  { std::ofstream(text) << "not a database at all, just some text that is long enough to have a header\n"; }
  refuses(text, "text.db: \\(database\\): .*file is not a database");
}

// Committed runs reach the database file itself (checkpointed after a batch and on close), so a
// copy of manta.db alone, without its -wal file, holds them; a damaged file is refused on open.
TEST(Database, ACopyOfTheFileAloneHoldsEveryRunAndDamageIsRefused) {
  const std::string f = freshFile("copy.db"), copy = freshFile("copy_of.db");
  {
    Database db(f);
    const auto c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
    for (int k = 1; k <= 20; ++k) db.insertRun(c, run(CaptiveTest::Drift, 0.01 * k, 0.001 * k));
    db.checkpoint();
    std::filesystem::copy_file(f, copy, std::filesystem::copy_options::overwrite_existing);  // while still open
  }
  {
    Database db(copy);
    const auto s = db.summary();
    EXPECT_EQ(s.integrity, "ok");
    ASSERT_EQ(s.campaigns.size(), 1u);
    EXPECT_EQ(s.campaigns[0].runs, 20);
  }
  // Overwrite the middle of the file (its b-tree pages) with garbage.
  const auto size = std::filesystem::file_size(copy);
  {
    std::fstream io(copy, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(std::streamoff(size / 2));
    const std::string garbage(4096, '\xA5');
    io.write(garbage.data(), std::streamsize(std::min<std::uintmax_t>(garbage.size(), size / 2 - 1)));
  }
  try {
    Database db(copy);
    ADD_FAILURE() << "a damaged database was opened";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), copy);
  }
}

// A run edited in place (a load changed with the sqlite3 shell) keeps SQLite's structure intact,
// so quick_check passes; its checksum does not: reading it is refused by id, db check lists it.
TEST(Database, ARunEditedInPlaceIsRefusedByItsChecksum) {
  const std::string f = freshFile("edited.db");
  std::int64_t c = 0;
  {
    Database db(f);
    c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
    db.insertRun(c, run(CaptiveTest::Drift, 0.05, 0.002));
    db.insertRun(c, run(CaptiveTest::Drift, 0.10, 0.004));
    EXPECT_TRUE(db.summary().badRuns.empty());
  }
  editWithSqlite(f, "UPDATE runs SET Yp = 0.0041 WHERE drift = 0.10");
  Database db(f);
  const auto s = db.summary();
  EXPECT_EQ(s.integrity, "ok");
  ASSERT_EQ(s.badRuns.size(), 1u);
  EXPECT_EQ(s.badRuns[0], 2);
  CaptiveCondition q;
  q.test = CaptiveTest::Drift;
  q.speed = 3.0;
  q.drift = 0.05;
  EXPECT_TRUE(db.findRun(c, q).has_value());  // the untouched run is still served
  q.drift = 0.10;
  try {
    db.findRun(c, q);
    ADD_FAILURE() << "an edited run was served";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("edited.db: runs \\(id 2\\): fails its checksum"))) << e.what();
  }
  EXPECT_THROW(db.runs(c), InputError);
}

// A version-1 database (no checksum column) is upgraded on open: its runs are sealed and read.
TEST(Database, AVersionOneDatabaseIsUpgraded) {
  const std::string f = freshFile("v1.db");
  std::int64_t c = 0;
  {
    Database db(f);
    c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
    db.insertRun(c, run(CaptiveTest::Drift, 0.05, 0.002));
  }
  editWithSqlite(f, "ALTER TABLE runs DROP COLUMN checksum; UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  Database db(f);
  EXPECT_TRUE(db.summary().badRuns.empty());
  ASSERT_EQ(db.runs(c).size(), 1u);
  EXPECT_DOUBLE_EQ(db.runs(c)[0].prime[1], 0.002);
}

// Added masses are stored per campaign exactly (shortest round-trip text) and checked against
// their checksum when read.
TEST(Database, AddedMassesRoundTripAndAnEditIsRefused) {
  const std::string f = freshFile("added_mass.db");
  Database db(f);
  const auto c = db.campaign("SUBOFF", fingerprint("g"), "panel", "s");
  EXPECT_FALSE(db.addedMass(c).has_value());
  Database::StoredAddedMass a;
  a.panels = 4382;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a.matrix(i, j) = 1.0 / (1 + i + 7 * j) - (i == j ? 0.0 : 1e-17);
  db.storeAddedMass(c, a);
  const auto b = db.addedMass(c);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->panels, 4382);
  EXPECT_EQ(b->matrix, a.matrix);
  editWithSqlite(f, "UPDATE added_mass SET panels = 4000");
  EXPECT_THROW(db.addedMass(c), InputError);
}
