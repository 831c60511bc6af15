#include "analysis/results_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <stdexcept>

#include "analysis_test_util.h"
#include "model/sha256.h"
#include "tests/analysis/version1_store.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

std::string OpenError(const std::filesystem::path& file) {
  try {
    ResultsStore store(file);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<opened>";
}

using vsg::testing::RawExec;
using vsg::testing::WriteVersion1Copy;
using vsg::testing::WriteVersion1Store;

SweepInfo SmallSweep() {
  SweepInfo info;
  info.plan_sha256 = test::kPlanHash;
  info.grid.range_x_m = 0.01;
  info.grid.range_y_m = 0.005;
  info.grid.step_m = 0.005;
  info.grid.yaw_rad = {0.0, -0.25, 1.0 / 3.0};
  info.grid.trials_per_cell = 2;
  info.grid.base_seed = 0xfedcba9876543210ULL;  // above 2^63: stored through int64
  info.software_version = "0.1.0-test";
  return info;
}

TEST(ResultsStoreTest, SweepAndEveryTrialFieldRoundTrip) {
  test::TempDir dir("roundtrip");
  const auto file = dir.path() / "sweep.sqlite";
  SweepInfo info = SmallSweep();
  std::vector<TrialRecord> written;
  std::int64_t id = 0;
  {
    ResultsStore store(file);
    id = store.CreateSweep(info);
    for (const TrialSpec& s : EnumerateTrials(info.plan_sha256, info.grid)) {
      TrialRecord r = test::FakeTrial(s);
      if (s.cell_index == 1) r.peak_force_N.clear();  // an empty list round-trips too
      ASSERT_TRUE(store.Insert(id, r));
      written.push_back(r);
    }
  }
  // Reopen from the file alone.
  ResultsStore store(file);
  const SweepInfo loaded = store.LoadSweep(id);
  info.id = id;
  EXPECT_FALSE(loaded.created_utc.empty());
  info.created_utc = loaded.created_utc;
  EXPECT_EQ(loaded, info);
  EXPECT_EQ(store.ListSweeps(), std::vector<SweepInfo>{info});
  const std::vector<TrialRecord> read = store.LoadTrials(id);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    EXPECT_EQ(read[k], written[k]) << "record " << k;  // bit-exact doubles, seed, strings
  }
  EXPECT_EQ(store.CountTrials(id), static_cast<std::int64_t>(written.size()));
}

// The outcomes added for issue 15's mug (sim::TrialOutcome::kStartOverlap, kSimStalled) are
// stored and read back as their own outcomes, and counted as failures.
TEST(ResultsStoreTest, StartOverlapAndSimStalledAreStoredAsTheirOwnOutcomes) {
  test::TempDir dir("new_outcomes");
  ResultsStore store(dir.path() / "s.sqlite");
  const SweepInfo info = SmallSweep();
  const std::int64_t id = store.CreateSweep(info);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  const char* names[] = {"start_overlap", "sim_stalled"};
  for (int k = 0; k < 2; ++k) {
    TrialRecord r = test::FakeTrial(specs[static_cast<std::size_t>(k)]);
    r.outcome = names[k];
    r.success = false;
    ASSERT_TRUE(store.Insert(id, r));
  }
  const std::vector<TrialRecord> read = store.LoadTrials(id);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].outcome, "start_overlap");
  EXPECT_EQ(read[1].outcome, "sim_stalled");
  EXPECT_FALSE(read[0].success);
  EXPECT_FALSE(read[1].success);
  // Marked a success, either contradicts its outcome.
  TrialRecord bad = test::FakeTrial(specs[2]);
  bad.outcome = "sim_stalled";
  bad.success = true;
  EXPECT_THROW((void)store.Insert(id, bad), std::invalid_argument);
}

TEST(ResultsStoreTest, UniqueKeyPreventsDuplicates) {
  test::TempDir dir("unique");
  ResultsStore store(dir.path() / "s.sqlite");
  const SweepInfo info = SmallSweep();
  const std::int64_t id = store.CreateSweep(info);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  TrialRecord r = test::FakeTrial(specs[0]);
  EXPECT_TRUE(store.Insert(id, r));
  r.wall_time_s += 1.0;  // same trial, other outcome: still the same key
  EXPECT_FALSE(store.Insert(id, r));
  EXPECT_EQ(store.CountTrials(id), 1);
  EXPECT_EQ(store.LoadTrials(id)[0].wall_time_s, test::FakeTrial(specs[0]).wall_time_s);
  // The other controller on the same seed is a different row.
  EXPECT_TRUE(store.Insert(id, test::FakeTrial(specs[1])));
  // The same trial in another sweep is a different row too.
  const std::int64_t id2 = store.CreateSweep(info);
  EXPECT_TRUE(store.Insert(id2, test::FakeTrial(specs[0])));
  // The constraint itself, bypassing INSERT OR IGNORE.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "s.sqlite").c_str(), &db), SQLITE_OK);
  const int rc = sqlite3_exec(
      db,
      "INSERT INTO trials SELECT NULL, sweep_id, plan_sha256, controller, error_x_m, "
      "error_y_m, yaw_rad, seed, cell_index, trial_index, outcome, success, "
      "first_contact_finger, first_contact_time_s, displacement_before_lift_m, peak_force_N, "
      "sim_time_s, wall_time_s, friction, mass_kg, sensor_noise_N_m, pose_noise_m, "
      "software_version, disturb_tested, disturb_passed, disturb_held_mask, "
      "disturb_displacement_m, disturb_detail, first_touch_finger, first_touch_time_s, "
      "displacement_at_detection_m FROM trials WHERE id = 1",
      nullptr, nullptr, nullptr);
  EXPECT_EQ(rc, SQLITE_CONSTRAINT);
  sqlite3_close(db);
}

TEST(ResultsStoreTest, PendingListsOnlyMissingTrialsInOrder) {
  test::TempDir dir("pending");
  ResultsStore store(dir.path() / "s.sqlite");
  const SweepInfo info = SmallSweep();
  const std::int64_t id = store.CreateSweep(info);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  std::vector<TrialSpec> expected;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (k % 3 == 0) {
      ASSERT_TRUE(store.Insert(id, test::FakeTrial(specs[k])));
    } else {
      expected.push_back(specs[k]);
    }
  }
  EXPECT_EQ(store.Pending(id, specs), expected);
  EXPECT_EQ(store.Pending(id + 1, specs), specs);  // nothing stored for another sweep
}

TEST(ResultsStoreTest, InsertRejectsInvalidOrForeignRecords) {
  test::TempDir dir("reject");
  ResultsStore store(dir.path() / "s.sqlite");
  const SweepInfo info = SmallSweep();
  const std::int64_t id = store.CreateSweep(info);
  TrialRecord r = test::FakeTrial(EnumerateTrials(info.plan_sha256, info.grid)[0]);
  TrialRecord bad = r;
  bad.friction = std::nan("");
  EXPECT_THROW((void)store.Insert(id, bad), std::invalid_argument);
  bad = r;
  bad.spec.plan_sha256 = std::string(64, 'b');
  try {
    (void)store.Insert(id, bad);
    ADD_FAILURE() << "foreign plan accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not belong to sweep"));
  }
  try {
    (void)store.Insert(id + 5, r);
    ADD_FAILURE() << "unknown sweep accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no sweep with id " + std::to_string(id + 5)));
  }
  EXPECT_EQ(store.CountTrials(id), 0);
}

// A batch is one transaction: all rows or none. A trigger that aborts on the batch's second
// row (an SQLite-level failure after the first row was written) must leave nothing behind.
TEST(ResultsStoreTest, InsertBatchStoresAllOrNothing) {
  test::TempDir dir("batch");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = SmallSweep();
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  std::int64_t id = 0;
  {
    ResultsStore store(file);
    id = store.CreateSweep(info);
    EXPECT_EQ(store.InsertBatch(id, {}), 0);
    // Two new rows, then the same two plus a third: only the third is added.
    EXPECT_EQ(store.InsertBatch(id, {test::FakeTrial(specs[0]), test::FakeTrial(specs[1])}), 2);
    EXPECT_EQ(store.InsertBatch(id, {test::FakeTrial(specs[0]), test::FakeTrial(specs[1]),
                                     test::FakeTrial(specs[2])}),
              1);
    EXPECT_EQ(store.CountTrials(id), 3);
    // A record that fails validation anywhere in the batch: nothing of the batch is written.
    TrialRecord bad = test::FakeTrial(specs[4]);
    bad.mass_kg = -1.0;
    try {
      (void)store.InsertBatch(id, {test::FakeTrial(specs[3]), bad});
      ADD_FAILURE() << "invalid record accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("mass_kg = -1, must be >= 0"));
    }
    TrialRecord foreign = test::FakeTrial(specs[4]);
    foreign.spec.plan_sha256 = std::string(64, 'c');
    EXPECT_THROW((void)store.InsertBatch(id, {test::FakeTrial(specs[3]), foreign}),
                 std::invalid_argument);
    EXPECT_EQ(store.CountTrials(id), 3);
  }
  RawExec(file, "CREATE TRIGGER refuse AFTER INSERT ON trials WHEN NEW.seed = " +
                    std::to_string(static_cast<std::int64_t>(specs[5].trial.seed)) +
                    " AND NEW.controller = 'non_adaptive' BEGIN SELECT RAISE(ABORT, "
                    "'refused by the test'); END;");
  ResultsStore store(file);
  ASSERT_EQ(specs[4].trial.seed, specs[5].trial.seed);  // one trial key, both controllers
  try {
    (void)store.InsertBatch(id, {test::FakeTrial(specs[4]), test::FakeTrial(specs[5])});
    ADD_FAILURE() << "the trigger did not fire";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("refused by the test"));
  }
  EXPECT_EQ(store.CountTrials(id), 3) << "half of the batch was committed";
  // The connection is usable after the rollback.
  EXPECT_EQ(store.InsertBatch(id, {test::FakeTrial(specs[4])}), 1);
  EXPECT_EQ(store.LoadTrials(id).back(), test::FakeTrial(specs[4]));
}

TEST(ResultsStoreTest, SchemaMismatchNamesBothVersionsAndTheFile) {
  test::TempDir dir("schema");
  const auto file = dir.path() / "old.sqlite";
  { ResultsStore store(file); }
  RawExec(file, "UPDATE vsgrasp_schema SET version = 7");
  const std::string msg = OpenError(file);
  EXPECT_THAT(msg, HasSubstr("results store '" + file.string() +
                             "' has schema version 7, this vsgrasp reads version " +
                             std::to_string(ResultsStore::kSchemaVersion)));
}

TEST(ResultsStoreTest, PlanAndSceneJsonRoundTripAndPlanHashIsChecked) {
  test::TempDir dir("planjson");
  const auto file = dir.path() / "s.sqlite";
  SweepInfo info = SmallSweep();
  info.plan_json = "{\"schema\": 1, \"name\": \"3-finger-top\"}\n";
  info.plan_sha256 = model::Sha256Hex(info.plan_json);
  info.scene_json = R"({"hand": "dlr-hit-ii", "object": "glue-stick"})";
  info.grid.range_x_m = 0.02;
  info.grid.range_y_m = 0.04;
  info.grid.refine_levels = 2;
  std::int64_t id = 0;
  {
    ResultsStore store(file);
    id = store.CreateSweep(info);
  }
  ResultsStore store(file);
  const SweepInfo loaded = store.LoadSweep(id);
  EXPECT_EQ(loaded.plan_json, info.plan_json);
  EXPECT_EQ(loaded.scene_json, info.scene_json);
  EXPECT_EQ(loaded.grid, info.grid);  // refine_levels included
  EXPECT_EQ(model::Sha256Hex(loaded.plan_json), loaded.plan_sha256);
  SweepInfo wrong = info;
  wrong.plan_json += " ";
  try {
    (void)store.CreateSweep(wrong);
    ADD_FAILURE() << "plan_json with another hash accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("sweep plan_json has SHA-256 " + model::Sha256Hex(wrong.plan_json) +
                          " but plan_sha256 is '" + info.plan_sha256 + "'"));
  }
  EXPECT_EQ(store.ListSweeps().size(), 1u);
}

TEST(ResultsStoreTest, TimeSeriesRoundTripReplaceAndReject) {
  test::TempDir dir("timeseries");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = SmallSweep();
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  const std::string csv_a = "t_s,phase,f0_tip_x\n0,1,0.25\n0.01,1,0.2500000000000001\n";
  const std::string csv_b = "t_s,phase\n0,2\n";
  std::int64_t id = 0;
  {
    ResultsStore store(file);
    id = store.CreateSweep(info);
    const std::int64_t other = store.CreateSweep(info);
    store.PutTimeSeries(id, specs[3], csv_a);
    store.PutTimeSeries(id, specs[0], csv_b);
    store.PutTimeSeries(other, specs[0], csv_a);
  }
  ResultsStore store(file);
  auto series = store.GetTimeSeries(id);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].first, specs[3]);
  EXPECT_EQ(series[0].second, csv_a);  // byte-exact
  EXPECT_EQ(series[1].first, specs[0]);
  EXPECT_EQ(series[1].second, csv_b);
  // The same trial again replaces its CSV and keeps its place.
  store.PutTimeSeries(id, specs[3], csv_b);
  series = store.GetTimeSeries(id);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].first, specs[3]);
  EXPECT_EQ(series[0].second, csv_b);
  EXPECT_TRUE(store.GetTimeSeries(id + 7).empty());
  auto message = [&](std::int64_t sweep, const TrialSpec& spec, const std::string& csv) {
    try {
      store.PutTimeSeries(sweep, spec, csv);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<stored>");
  };
  EXPECT_THAT(message(id, specs[1], ""), HasSubstr("must start with a header row"));
  EXPECT_THAT(message(id, specs[1], "t_s,phase"), HasSubstr("must start with a header row"));
  EXPECT_THAT(message(id + 7, specs[1], csv_a),
              HasSubstr("has no sweep with id " + std::to_string(id + 7)));
  TrialSpec foreign = specs[1];
  foreign.plan_sha256 = std::string(64, 'c');
  EXPECT_THAT(message(id, foreign, csv_a), HasSubstr("does not belong to sweep"));
  EXPECT_EQ(store.GetTimeSeries(id).size(), 2u);
}

TEST(ResultsStoreTest, MigratesVersion1StoresInPlace) {
  test::TempDir dir("migrate");
  const auto file = dir.path() / "v1.sqlite";
  WriteVersion1Store(file);
  {
    ResultsStore store(file);
    const SweepInfo sweep = store.LoadSweep(1);
    EXPECT_EQ(sweep.software_version, "0.1.0-old");
    EXPECT_EQ(sweep.grid.base_seed, 9u);
    EXPECT_TRUE(sweep.plan_json.empty());
    EXPECT_TRUE(sweep.scene_json.empty());
    const std::vector<TrialRecord> trials = store.LoadTrials(1);
    ASSERT_EQ(trials.size(), 2u);
    EXPECT_EQ(trials[0].spec.trial.seed, 77u);
    EXPECT_EQ(trials[1].outcome, "simulation_diverged");  // renamed to sim's vocabulary
    EXPECT_NO_THROW(ValidateRecord(trials[1]));
    EXPECT_EQ(trials[0].peak_force_N, (std::vector<double>{1.0, 2.0, 3.0}));
    EXPECT_TRUE(store.GetTimeSeries(1).empty());
    TrialSpec spec = trials[0].spec;
    store.PutTimeSeries(1, spec, "t_s\n0\n");
    EXPECT_EQ(store.GetTimeSeries(1).size(), 1u);
  }
  // The file now says version 6 (1 → 2 → 3 → 4 → 5 → 6) and opens again without migrating.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT version FROM vsgrasp_schema", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), ResultsStore::kSchemaVersion);
  sqlite3_finalize(st);
  sqlite3_close(db);
  ResultsStore again(file);
  EXPECT_EQ(again.CountTrials(1), 2);
}

TEST(ResultsStoreTest, RejectsFilesThatAreNotStores) {
  test::TempDir dir("notastore");
  const auto text = dir.path() / "notes.txt";
  std::ofstream(text) << "this is not a database, it is a text file long enough to be read\n"
                      << std::string(200, 'x') << "\n";
  EXPECT_THAT(OpenError(text),
              HasSubstr("results store '" + text.string() +
                        "' is not a vsgrasp results store (not an SQLite database)"));
  const auto other = dir.path() / "other.sqlite";
  RawExec(other, "CREATE TABLE cats (name TEXT)");
  EXPECT_THAT(OpenError(other), HasSubstr("'" + other.string() +
                                          "' is an SQLite database but not a vsgrasp results "
                                          "store (no vsgrasp_schema table)"));
  const auto missing = dir.path() / "no" / "such" / "dir" / "s.sqlite";
  EXPECT_THAT(OpenError(missing),
              HasSubstr("results store '" + missing.string() + "': cannot open or create"));
}

TEST(ResultsStoreTest, UsesWriteAheadLog) {
  test::TempDir dir("wal");
  const auto file = dir.path() / "s.sqlite";
  ResultsStore store(file);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
}

// The schema version a file states, read with plain SQLite.
int FileSchemaVersion(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  int version = -1;
  if (sqlite3_prepare_v2(db, "SELECT version FROM vsgrasp_schema", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW) {
    version = sqlite3_column_int(st, 0);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return version;
}

std::string ReadOnlyOpenError(const std::filesystem::path& file) {
  try {
    ResultsStore store(file, StoreAccess::kReadOnly);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<opened>";
}

// Beside a WAL-mode file a reader may leave -wal / -shm, but it must write nothing into them.
void ExpectNoWalContent(const std::filesystem::path& file) {
  const std::filesystem::path wal = file.string() + "-wal";
  if (std::filesystem::exists(wal)) {
    EXPECT_EQ(std::filesystem::file_size(wal), 0u) << wal;
  }
}

// A version-2 store with every kind of row: a sweep with plan JSON, trials (one diverged), a
// time series.
std::int64_t WriteCurrentStore(const std::filesystem::path& file) {
  ResultsStore store(file);
  SweepInfo info = SmallSweep();
  info.created_utc = "2026-12-14T11:00:00Z";
  const std::int64_t id = store.CreateSweep(info);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  for (std::size_t k = 0; k < specs.size(); k += 5) {
    TrialRecord r = test::FakeTrial(specs[k]);
    if (k == 10) {
      r.success = false;
      r.outcome = "simulation_diverged";
    }
    EXPECT_TRUE(store.Insert(id, r));
  }
  store.PutTimeSeries(id, specs[3], "t_s,phase\n0,approach\n");
  return id;
}

TEST(ResultsStoreTest, ReadOnlyOpenReadsAVersion1FileAsTheMigrationWouldWithoutChangingIt) {
  test::TempDir dir("readonly_v1");
  const auto v2 = dir.path() / "v2.sqlite";
  const std::int64_t id = WriteCurrentStore(v2);
  for (const bool wal : {true, false}) {
    SCOPED_TRACE(wal ? "WAL-mode file" : "rollback-journal file");
    const auto v1 = dir.path() / (wal ? "v1_wal.sqlite" : "v1_journal.sqlite");
    const auto migrated = dir.path() / (wal ? "m_wal.sqlite" : "m_journal.sqlite");
    ASSERT_NO_FATAL_FAILURE(WriteVersion1Copy(v2, v1, wal));
    ASSERT_NO_FATAL_FAILURE(WriteVersion1Copy(v2, migrated, wal));
    const std::string before = vsg::testing::ReadWholeFile(v1);
    ASSERT_FALSE(before.empty());
    ASSERT_EQ(FileSchemaVersion(v1), 1);
    {
      const ResultsStore reader(v1, StoreAccess::kReadOnly);
      const ResultsStore upgraded(migrated);  // the other path: migrate in place, then read
      EXPECT_TRUE(reader.read_only());
      EXPECT_EQ(reader.schema_version(), 1);
      EXPECT_FALSE(upgraded.read_only());
      EXPECT_EQ(upgraded.schema_version(), ResultsStore::kSchemaVersion);
      EXPECT_EQ(reader.ListSweeps(), upgraded.ListSweeps());
      const SweepInfo sweep = reader.LoadSweep(id);
      EXPECT_EQ(sweep, upgraded.LoadSweep(id));
      EXPECT_EQ(sweep.created_utc, "2026-12-14T11:00:00Z");
      EXPECT_EQ(sweep.grid.base_seed, SmallSweep().grid.base_seed);
      EXPECT_TRUE(sweep.plan_json.empty());
      const std::vector<TrialRecord> a = reader.LoadTrials(id);
      const std::vector<TrialRecord> b = upgraded.LoadTrials(id);
      ASSERT_EQ(a.size(), b.size());
      ASSERT_FALSE(a.empty());
      int diverged = 0;
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k], b[k]) << k;
        EXPECT_NO_THROW(ValidateRecord(a[k]));
        diverged += a[k].outcome == "simulation_diverged" ? 1 : 0;
      }
      EXPECT_EQ(diverged, 1);  // read back under the version-2 name
      EXPECT_EQ(reader.CountTrials(id), static_cast<std::int64_t>(a.size()));
      const std::vector<TrialSpec> all = EnumerateTrials(sweep.plan_sha256, sweep.grid);
      EXPECT_EQ(reader.Pending(id, all), upgraded.Pending(id, all));
      EXPECT_TRUE(reader.GetTimeSeries(id).empty());
    }
    EXPECT_EQ(vsg::testing::ReadWholeFile(v1), before) << "the read-only open changed the file";
    EXPECT_EQ(FileSchemaVersion(v1), 1);
    EXPECT_EQ(FileSchemaVersion(migrated), ResultsStore::kSchemaVersion);
    ExpectNoWalContent(v1);
  }
}

TEST(ResultsStoreTest, ReadOnlyOpenOfACurrentStoreReadsEverythingAndRefusesWrites) {
  test::TempDir dir("readonly_v2");
  const auto file = dir.path() / "s.sqlite";
  const std::int64_t id = WriteCurrentStore(file);
  const std::string before = vsg::testing::ReadWholeFile(file);
  {
    const ResultsStore writer_view(file);
    ResultsStore reader(file, StoreAccess::kReadOnly);
    EXPECT_EQ(reader.schema_version(), ResultsStore::kSchemaVersion);
    EXPECT_EQ(reader.LoadSweep(id), writer_view.LoadSweep(id));
    EXPECT_EQ(reader.LoadTrials(id), writer_view.LoadTrials(id));
    EXPECT_EQ(reader.GetTimeSeries(id), writer_view.GetTimeSeries(id));
    ASSERT_EQ(reader.GetTimeSeries(id).size(), 1u);
    auto logic_error = [&](auto&& write) -> std::string {
      try {
        write();
      } catch (const std::logic_error& e) {
        return e.what();
      }
      return "<written>";
    };
    const std::string where = "results store '" + file.string() + "' is open read-only: ";
    EXPECT_EQ(logic_error([&] { reader.CreateSweep(SmallSweep()); }),
              where + "CreateSweep needs StoreAccess::kReadWrite");
    const TrialRecord r = test::FakeTrial(EnumerateTrials(test::kPlanHash, SmallSweep().grid)[1]);
    EXPECT_EQ(logic_error([&] { reader.Insert(id, r); }),
              where + "Insert needs StoreAccess::kReadWrite");
    EXPECT_EQ(logic_error([&] { reader.PutTimeSeries(id, r.spec, "t_s\n0\n"); }),
              where + "PutTimeSeries needs StoreAccess::kReadWrite");
    EXPECT_EQ(reader.CountTrials(id), writer_view.CountTrials(id));
  }
  // Neither connection wrote: the bytes are what WriteCurrentStore left.
  EXPECT_EQ(vsg::testing::ReadWholeFile(file), before);
}

TEST(ResultsStoreTest, ReadOnlyOpenRefusesMissingEmptyAndNewerFilesNamingThem) {
  test::TempDir dir("readonly_bad");
  const auto missing = dir.path() / "gone.sqlite";
  EXPECT_EQ(ReadOnlyOpenError(missing),
            "results store '" + missing.string() +
                "' does not exist (a read-only open never creates a store)");
  EXPECT_FALSE(std::filesystem::exists(missing));

  const auto empty = dir.path() / "empty.sqlite";
  std::ofstream(empty).close();
  EXPECT_EQ(ReadOnlyOpenError(empty),
            "results store '" + empty.string() +
                "' is an empty database, not a vsgrasp results store (no tables; `vsgrasp "
                "coverage --db` writes one)");
  EXPECT_EQ(std::filesystem::file_size(empty), 0u);

  const auto text = dir.path() / "notes.txt";
  std::ofstream(text) << "not a database, a text file long enough to be read as a header\n"
                      << std::string(200, 'x') << "\n";
  EXPECT_THAT(ReadOnlyOpenError(text), HasSubstr("results store '" + text.string() +
                                                 "' is not a vsgrasp results store (not an "
                                                 "SQLite database)"));

  const auto newer = dir.path() / "v7.sqlite";
  { ResultsStore store(newer); }
  ASSERT_NO_FATAL_FAILURE(RawExec(newer, "UPDATE vsgrasp_schema SET version = 7"));
  const std::string bytes = vsg::testing::ReadWholeFile(newer);
  EXPECT_EQ(ReadOnlyOpenError(newer), "results store '" + newer.string() +
                                          "' has schema version 7, this vsgrasp reads version 6 "
                                          "(and versions 1 to 5 read-only)");
  EXPECT_EQ(vsg::testing::ReadWholeFile(newer), bytes);
}

BenchmarkObjectRecord SomeObject(std::int64_t sweep_id, int index, std::string status) {
  BenchmarkObjectRecord r;
  r.run_json = R"({"hand": "dlr-hit-ii", "poses": 24})";
  r.object_index = index;
  r.object = "banana.ply";
  r.source = "/data/ycb/banana.ply";
  r.status = std::move(status);
  r.message = "SimTK Exception: Face 105598 is degenerate";
  r.plan_source = "planner";
  r.sweep_id = sweep_id;
  r.wall_time_s = 12.5;
  return r;
}

TEST(ResultsStoreTest, BenchmarkObjectsRoundTripAndAreReplacedByRunAndIndex) {
  test::TempDir dir("bench_objects");
  const auto file = dir.path() / "b.sqlite";
  ResultsStore store(file);
  const std::int64_t sweep = store.CreateSweep(SmallSweep());
  BenchmarkObjectRecord a = SomeObject(sweep, 0, "crashed");
  BenchmarkObjectRecord b = SomeObject(-1, 1, "not_loaded");
  b.object = "notes.obj";
  const std::int64_t id_a = store.PutBenchmarkObject(a);
  const std::int64_t id_b = store.PutBenchmarkObject(b);
  EXPECT_NE(id_a, id_b);
  std::vector<BenchmarkObjectRecord> rows = store.ListBenchmarkObjects();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, id_a);
  EXPECT_FALSE(rows[0].updated_utc.empty());
  a.id = id_a;
  a.updated_utc = rows[0].updated_utc;
  EXPECT_EQ(rows[0], a);
  EXPECT_EQ(rows[1].sweep_id, -1) << "no sweep is stored as NULL and read as -1";
  // A rerun of the same object of the same run replaces its row (same id).
  a.status = "ok";
  a.message.clear();
  EXPECT_EQ(store.PutBenchmarkObject(a), id_a);
  rows = store.ListBenchmarkObjects();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, "ok");
  EXPECT_EQ(rows[0].message, "");
  // Another run keeps its own rows.
  a.run_json = R"({"hand": "allegro-v4", "poses": 24})";
  EXPECT_NE(store.PutBenchmarkObject(a), id_a);
  EXPECT_EQ(store.ListBenchmarkObjects().size(), 3u);
  // Bad rows are refused, naming the rule.
  BenchmarkObjectRecord bad = SomeObject(sweep + 100, 5, "ok");
  EXPECT_THROW((void)store.PutBenchmarkObject(bad), std::invalid_argument);
  bad = SomeObject(-1, 5, "");
  try {
    (void)store.PutBenchmarkObject(bad);
    ADD_FAILURE() << "an empty status was stored";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("status must not be empty"));
  }
  EXPECT_EQ(store.ListBenchmarkObjects().size(), 3u);
}

TEST(ResultsStoreTest, VersionTwoStoreIsMigratedToThreeKeepingItsSweepsAndReadOnlyAsItIs) {
  test::TempDir dir("v2_to_v3");
  const auto file = dir.path() / "v2.sqlite";
  std::int64_t sweep = 0;
  {
    ResultsStore store(file);
    sweep = store.CreateSweep(SmallSweep());
  }
  // A version-2 file: the version-2 schema is this one less the benchmark_objects table (the
  // version 2 → 3 change adds only that table), the disturbance columns (3 → 4) and the
  // sweep's physics (4 → 5).
  RawExec(file,
          "DROP TABLE benchmark_objects; ALTER TABLE sweeps DROP COLUMN physics_json;"
          " ALTER TABLE trials DROP COLUMN first_touch_finger;"
          " ALTER TABLE trials DROP COLUMN first_touch_time_s;"
          " ALTER TABLE trials DROP COLUMN displacement_at_detection_m;"
          " ALTER TABLE trials DROP COLUMN disturb_tested;"
          " ALTER TABLE trials DROP COLUMN disturb_passed;"
          " ALTER TABLE trials DROP COLUMN disturb_held_mask;"
          " ALTER TABLE trials DROP COLUMN disturb_displacement_m;"
          " ALTER TABLE trials DROP COLUMN disturb_detail; UPDATE vsgrasp_schema SET version = 2");
  ASSERT_EQ(FileSchemaVersion(file), 2);
  const std::string before = vsg::testing::ReadWholeFile(file);
  {
    const ResultsStore reader(file, StoreAccess::kReadOnly);
    EXPECT_EQ(reader.schema_version(), 2);
    EXPECT_TRUE(reader.ListBenchmarkObjects().empty());
    EXPECT_EQ(reader.ListSweeps().size(), 1u);
  }
  EXPECT_EQ(vsg::testing::ReadWholeFile(file), before) << "a read-only open changed the file";
  {
    ResultsStore store(file);  // migrates (to 3, 4, then 5)
    EXPECT_EQ(store.schema_version(), ResultsStore::kSchemaVersion);
    EXPECT_EQ(store.ListSweeps().size(), 1u);
    EXPECT_TRUE(store.ListBenchmarkObjects().empty());
    (void)store.PutBenchmarkObject(SomeObject(sweep, 0, "ok"));
  }
  EXPECT_EQ(FileSchemaVersion(file), ResultsStore::kSchemaVersion);
  const ResultsStore again(file, StoreAccess::kReadOnly);
  ASSERT_EQ(again.ListBenchmarkObjects().size(), 1u);
  EXPECT_EQ(again.ListBenchmarkObjects()[0].sweep_id, sweep);
}

}  // namespace
}  // namespace vsg::analysis
