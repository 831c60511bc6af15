#include "analysis/results_store.h"

#include <sqlite3.h>

#include <charconv>
#include <cmath>
#include <ctime>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "analysis/pose_track.h"
#include "model/sha256.h"

namespace vsg::analysis {
namespace internal {
namespace {

std::string Where(const std::filesystem::path& file) {
  return "results store '" + file.string() + "'";
}

// Shortest text that reads back to exactly the same doubles, comma separated.
std::string JoinDoubles(const std::vector<double>& values) {
  std::string out;
  char buf[64];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    const auto res = std::to_chars(buf, buf + sizeof buf, values[i]);
    out.append(buf, res.ptr);
  }
  return out;
}

std::vector<double> SplitDoubles(const std::string& text, const std::filesystem::path& file,
                                 const char* column) {
  std::vector<double> values;
  if (text.empty()) return values;
  const char* p = text.data();
  const char* end = p + text.size();
  while (true) {
    double v = 0.0;
    const auto res = std::from_chars(p, end, v);
    if (res.ec != std::errc()) {
      throw std::invalid_argument(Where(file) + ": column " + column + " holds '" + text +
                                  "', expected a comma-separated list of numbers");
    }
    values.push_back(v);
    p = res.ptr;
    if (p == end) break;
    if (*p != ',') {
      throw std::invalid_argument(Where(file) + ": column " + column + " holds '" + text +
                                  "', expected a comma-separated list of numbers");
    }
    ++p;
  }
  return values;
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// One prepared statement; finalised on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::filesystem::path& file)
      : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      Fail("cannot prepare statement");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Makes the statement ready to run again with new bindings.
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  void Bind(int i, double v) { Check(sqlite3_bind_double(stmt_, i, v)); }
  void Bind(int i, std::int64_t v) { Check(sqlite3_bind_int64(stmt_, i, v)); }
  void Bind(int i, int v) { Check(sqlite3_bind_int(stmt_, i, v)); }
  void Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  void BindBlob(int i, const std::string& v) {
    Check(sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }

  // Returns true while a row is available, false when done.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("statement failed");
    return false;
  }

  double Double(int i) const { return sqlite3_column_double(stmt_, i); }
  std::int64_t Int64(int i) const { return sqlite3_column_int64(stmt_, i); }
  int Int(int i) const { return sqlite3_column_int(stmt_, i); }
  std::string Text(int i) const {
    const auto* p = sqlite3_column_text(stmt_, i);
    return p == nullptr ? std::string()
                        : std::string(reinterpret_cast<const char*>(p),
                                      static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)));
  }

  std::string Blob(int i) const {
    const void* p = sqlite3_column_blob(stmt_, i);
    return p == nullptr ? std::string()
                        : std::string(static_cast<const char*>(p),
                                      static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)));
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(Where(file_) + ": " + what + ": " + sqlite3_errmsg(db_));
  }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) Fail("cannot bind a value");
  }
  sqlite3* db_;
  const std::filesystem::path& file_;
  sqlite3_stmt* stmt_ = nullptr;
};

void Exec(sqlite3* db, const char* sql, const std::filesystem::path& file) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    throw std::runtime_error(Where(file) + ": " + msg);
  }
}

// The columns that name one trial of a sweep, in every table of trials (after `id`).
constexpr const char* kTrialKeyDdl = R"sql(
  sweep_id INTEGER NOT NULL REFERENCES sweeps(id),
  plan_sha256 TEXT NOT NULL,
  controller TEXT NOT NULL CHECK (controller IN ('adaptive', 'non_adaptive')),
  error_x_m REAL NOT NULL,
  error_y_m REAL NOT NULL,
  yaw_rad REAL NOT NULL,
  seed INTEGER NOT NULL,
  cell_index INTEGER NOT NULL,
  trial_index INTEGER NOT NULL,)sql";

// CREATE TABLE `name` with one row per trial of a sweep (at most one: the UNIQUE key): the
// kTrialKeyDdl columns, then `columns` (each ended by a comma).
std::string CreateTrialTable(const char* name, const char* columns) {
  return std::string("CREATE TABLE ") + name + " (\n  id INTEGER PRIMARY KEY," + kTrialKeyDdl +
         columns + "\n  UNIQUE (sweep_id, controller, error_x_m, error_y_m, yaw_rad, seed));\n";
}

// The tables of the current schema but the time series (CreateTimeSeriesTable), which
// version 1 lacks; run inside one transaction with CreateTimeSeriesTable.
std::string CreateTables() {
  return R"sql(
CREATE TABLE vsgrasp_schema (version INTEGER NOT NULL);
CREATE TABLE sweeps (
  id INTEGER PRIMARY KEY,
  plan_sha256 TEXT NOT NULL,
  range_x_m REAL NOT NULL,
  range_y_m REAL NOT NULL,
  step_m REAL NOT NULL,
  yaw_rad TEXT NOT NULL,
  trials_per_cell INTEGER NOT NULL,
  base_seed INTEGER NOT NULL,
  created_utc TEXT NOT NULL,
  software_version TEXT NOT NULL,
  plan_json TEXT NOT NULL DEFAULT '',
  scene_json TEXT NOT NULL DEFAULT '',
  refine_levels INTEGER NOT NULL DEFAULT 0,
  physics_json TEXT NOT NULL DEFAULT '');
)sql" + CreateTrialTable("trials", R"sql(
  outcome TEXT NOT NULL,
  success INTEGER NOT NULL,
  first_contact_finger INTEGER NOT NULL,
  first_contact_time_s REAL NOT NULL,
  displacement_before_lift_m REAL NOT NULL,
  peak_force_N TEXT NOT NULL,
  sim_time_s REAL NOT NULL,
  wall_time_s REAL NOT NULL,
  friction REAL NOT NULL,
  mass_kg REAL NOT NULL,
  sensor_noise_N_m REAL NOT NULL,
  pose_noise_m REAL NOT NULL,
  software_version TEXT NOT NULL,
  disturb_tested INTEGER NOT NULL DEFAULT 0,
  disturb_passed INTEGER NOT NULL DEFAULT 0,
  disturb_held_mask INTEGER NOT NULL DEFAULT 0,
  disturb_displacement_m TEXT NOT NULL DEFAULT '',
  disturb_detail TEXT NOT NULL DEFAULT '',
  first_touch_finger INTEGER NOT NULL DEFAULT -1,
  first_touch_time_s REAL NOT NULL DEFAULT 0,
  displacement_at_detection_m REAL NOT NULL DEFAULT 0,)sql");
}

// The time-series table: part of a new store and added by the version 1 → 2 migration.
std::string CreateTimeSeriesTable() {
  return CreateTrialTable("time_series", "\n  csv TEXT NOT NULL,");
}

// The pose tracks table (analysis/pose_track.h, one BLOB per trial): part of a new store and
// added by the version 5 → 6 migration.
// (IF NOT EXISTS: a file someone set back to version 5 by hand may still hold the table.)
std::string CreateTracksTable() {
  return CreateTrialTable("IF NOT EXISTS tracks", "\n  track BLOB NOT NULL,");
}

// Version 5 → 6 besides CreateTracksTable: no track was recorded before.
constexpr const char* kMigrate5To6 = "UPDATE vsgrasp_schema SET version = 6;";

// The benchmark objects table: part of a new store and added by the version 2 → 3 migration.
constexpr const char* kCreateBenchmarkObjectsTable = R"sql(
CREATE TABLE benchmark_objects (
  id INTEGER PRIMARY KEY,
  run_json TEXT NOT NULL,
  object_index INTEGER NOT NULL,
  object TEXT NOT NULL,
  source TEXT NOT NULL,
  status TEXT NOT NULL,
  message TEXT NOT NULL,
  plan_source TEXT NOT NULL,
  sweep_id INTEGER REFERENCES sweeps (id),
  updated_utc TEXT NOT NULL,
  wall_time_s REAL NOT NULL,
  UNIQUE (run_json, object_index));
)sql";

// Version 4 → 5: the physical parameters a sweep ran with (analysis::PhysicsJson; a sweep
// stored before ran with the defaults of its software version: empty, not recorded) and per
// trial the first touch and the displacement at detection (not recorded before: −1, 0, 0).
constexpr const char* kMigrate4To5 = R"sql(
ALTER TABLE sweeps ADD COLUMN physics_json TEXT NOT NULL DEFAULT '';
ALTER TABLE trials ADD COLUMN first_touch_finger INTEGER NOT NULL DEFAULT -1;
ALTER TABLE trials ADD COLUMN first_touch_time_s REAL NOT NULL DEFAULT 0;
ALTER TABLE trials ADD COLUMN displacement_at_detection_m REAL NOT NULL DEFAULT 0;
UPDATE vsgrasp_schema SET version = 5;
)sql";

// Version 3 → 4: the disturbance test's columns of a trial (TrialRecord::disturb_*); the trials
// already stored were not disturbed (the defaults say so).
constexpr const char* kMigrate3To4 = R"sql(
ALTER TABLE trials ADD COLUMN disturb_tested INTEGER NOT NULL DEFAULT 0;
ALTER TABLE trials ADD COLUMN disturb_passed INTEGER NOT NULL DEFAULT 0;
ALTER TABLE trials ADD COLUMN disturb_held_mask INTEGER NOT NULL DEFAULT 0;
ALTER TABLE trials ADD COLUMN disturb_displacement_m TEXT NOT NULL DEFAULT '';
ALTER TABLE trials ADD COLUMN disturb_detail TEXT NOT NULL DEFAULT '';
UPDATE vsgrasp_schema SET version = 4;
)sql";

// Version 2 → 3 besides kCreateBenchmarkObjectsTable.
constexpr const char* kMigrate2To3 = "UPDATE vsgrasp_schema SET version = 3;";

// Version 1 → 2 besides CreateTimeSeriesTable: the plan and scene JSON of a sweep and the outcome
// 'diverged' renamed to sim's 'simulation_diverged' (kV1OutcomeColumn reads it the same way).
constexpr const char* kMigrate1To2 = R"sql(
ALTER TABLE sweeps ADD COLUMN plan_json TEXT NOT NULL DEFAULT '';
ALTER TABLE sweeps ADD COLUMN scene_json TEXT NOT NULL DEFAULT '';
ALTER TABLE sweeps ADD COLUMN refine_levels INTEGER NOT NULL DEFAULT 0;
UPDATE trials SET outcome = 'simulation_diverged' WHERE outcome = 'diverged';
UPDATE vsgrasp_schema SET version = 2;
)sql";

// The columns of a TrialSpec (BindSpec / ReadSpec order), shared by trials and time_series.
constexpr const char* kSpecColumns =
    "plan_sha256, controller, error_x_m, error_y_m, yaw_rad, seed, cell_index, trial_index";

// The trial columns after the spec and the outcome (Insert / LoadTrials order).
constexpr const char* kResultColumns =
    "success, first_contact_finger, first_contact_time_s, displacement_before_lift_m, "
    "peak_force_N, sim_time_s, wall_time_s, friction, mass_kg, sensor_noise_N_m, pose_noise_m, "
    "software_version, disturb_tested, disturb_passed, disturb_held_mask, "
    "disturb_displacement_m, disturb_detail, first_touch_finger, first_touch_time_s, "
    "displacement_at_detection_m";

// A version-4 file read without migrating: the detection columns it lacks, as the migration
// fills them.
constexpr const char* kV4ResultColumns =
    "success, first_contact_finger, first_contact_time_s, displacement_before_lift_m, "
    "peak_force_N, sim_time_s, wall_time_s, friction, mass_kg, sensor_noise_N_m, pose_noise_m, "
    "software_version, disturb_tested, disturb_passed, disturb_held_mask, "
    "disturb_displacement_m, disturb_detail, -1, 0, 0";

// A file before version 4 read without migrating: the disturbance columns it lacks, as the
// migration fills them.
constexpr const char* kV3ResultColumns =
    "success, first_contact_finger, first_contact_time_s, displacement_before_lift_m, "
    "peak_force_N, sim_time_s, wall_time_s, friction, mass_kg, sensor_noise_N_m, pose_noise_m, "
    "software_version, 0, 0, 0, '', '', -1, 0, 0";

// A version-1 file read without migrating: its outcome as version 2 names it.
constexpr const char* kV1OutcomeColumn =
    "CASE outcome WHEN 'diverged' THEN 'simulation_diverged' ELSE outcome END";

constexpr const char* kSweepColumns =
    "id, plan_sha256, range_x_m, range_y_m, step_m, yaw_rad, trials_per_cell, base_seed, "
    "created_utc, software_version, plan_json, scene_json, refine_levels, physics_json";

// A file of version 2 to 4 read without migrating: no physics_json, as the migration fills it.
constexpr const char* kV4SweepColumns =
    "id, plan_sha256, range_x_m, range_y_m, step_m, yaw_rad, trials_per_cell, base_seed, "
    "created_utc, software_version, plan_json, scene_json, refine_levels, ''";

// A version-1 file read without migrating: the sweep columns it lacks, as the migration fills
// them.
constexpr const char* kV1SweepColumns =
    "id, plan_sha256, range_x_m, range_y_m, step_m, yaw_rad, trials_per_cell, base_seed, "
    "created_utc, software_version, '', '', 0, ''";

// The sweep columns (ReadSweep order) of a file of schema `version`.
const char* SweepColumns(int version) {
  return version == 1 ? kV1SweepColumns : version < 5 ? kV4SweepColumns : kSweepColumns;
}

// Binds the kSpecColumns of `spec` from parameter `i` on; returns the next parameter.
int BindSpec(Statement& s, int i, const TrialSpec& spec) {
  s.Bind(i++, spec.plan_sha256);
  s.Bind(i++, std::string(ToString(spec.controller)));
  s.Bind(i++, spec.trial.error_x_m);
  s.Bind(i++, spec.trial.error_y_m);
  s.Bind(i++, spec.trial.error_yaw_rad);
  s.Bind(i++, static_cast<std::int64_t>(spec.trial.seed));
  s.Bind(i++, spec.cell_index);
  s.Bind(i++, spec.trial_index);
  return i;
}

// Reads the kSpecColumns from column `i` on into *spec; returns the next column.
int ReadSpec(const Statement& s, int i, TrialSpec* spec) {
  spec->plan_sha256 = s.Text(i++);
  spec->controller = ControllerFromString(s.Text(i++));
  spec->trial.error_x_m = s.Double(i++);
  spec->trial.error_y_m = s.Double(i++);
  spec->trial.error_yaw_rad = s.Double(i++);
  spec->trial.seed = static_cast<std::uint64_t>(s.Int64(i++));
  spec->cell_index = s.Int(i++);
  spec->trial_index = s.Int(i++);
  return i;
}

SweepInfo ReadSweep(const Statement& s, const std::filesystem::path& file) {
  SweepInfo info;
  info.id = s.Int64(0);
  info.plan_sha256 = s.Text(1);
  info.grid.range_x_m = s.Double(2);
  info.grid.range_y_m = s.Double(3);
  info.grid.step_m = s.Double(4);
  info.grid.yaw_rad = SplitDoubles(s.Text(5), file, "sweeps.yaw_rad");
  info.grid.trials_per_cell = s.Int(6);
  info.grid.base_seed = static_cast<std::uint64_t>(s.Int64(7));
  info.created_utc = s.Text(8);
  info.software_version = s.Text(9);
  info.plan_json = s.Text(10);
  info.scene_json = s.Text(11);
  info.grid.refine_levels = s.Int(12);
  info.physics_json = s.Text(13);
  return info;
}

}  // namespace
}  // namespace internal

ResultsStore::ResultsStore(const std::filesystem::path& file, StoreAccess access)
    : file_(file), read_only_(access == StoreAccess::kReadOnly) {
  using internal::Where;
  std::error_code ec;
  if (read_only_ && !std::filesystem::exists(file, ec)) {
    throw std::invalid_argument(Where(file) +
                                " does not exist (a read-only open never creates a store)");
  }
  const int flags = read_only_ ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const int rc = sqlite3_open_v2(file.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::invalid_argument(Where(file) +
                                (read_only_ ? ": cannot open the file for reading: "
                                            : ": cannot open or create the file: ") +
                                msg);
  }
  try {
    sqlite3_busy_timeout(db_, 10000);
    std::set<std::string> tables;
    {
      sqlite3_stmt* raw = nullptr;
      int prc = sqlite3_prepare_v2(db_, "SELECT name FROM sqlite_master WHERE type = 'table'", -1,
                                   &raw, nullptr);
      while (prc == SQLITE_OK && (prc = sqlite3_step(raw)) == SQLITE_ROW) {
        tables.insert(reinterpret_cast<const char*>(sqlite3_column_text(raw, 0)));
        prc = SQLITE_OK;
      }
      const int ext = sqlite3_extended_errcode(db_);
      sqlite3_finalize(raw);
      if (prc != SQLITE_DONE) {
        if (ext == SQLITE_NOTADB || prc == SQLITE_NOTADB) {
          throw std::invalid_argument(Where(file) +
                                      " is not a vsgrasp results store (not an SQLite database)");
        }
        throw std::invalid_argument(Where(file) + ": cannot read the file: " + sqlite3_errmsg(db_));
      }
    }
    if (!read_only_) {
      internal::Exec(db_,
                     "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;"
                     " PRAGMA foreign_keys = ON;",
                     file);
    }
    if (tables.empty()) {
      if (read_only_) {
        throw std::invalid_argument(Where(file) +
                                    " is an empty database, not a vsgrasp results store (no "
                                    "tables; `vsgrasp coverage --db` writes one)");
      }
      internal::Exec(db_, "BEGIN", file);
      internal::Exec(db_, internal::CreateTables().c_str(), file);
      internal::Exec(db_, internal::CreateTimeSeriesTable().c_str(), file);
      internal::Exec(db_, internal::kCreateBenchmarkObjectsTable, file);
      internal::Exec(db_, internal::CreateTracksTable().c_str(), file);
      internal::Exec(db_, "COMMIT", file);
      internal::Statement s(db_, "INSERT INTO vsgrasp_schema (version) VALUES (?)", file_);
      s.Bind(1, kSchemaVersion);
      s.Step();
      return;
    }
    if (tables.count("vsgrasp_schema") == 0) {
      throw std::invalid_argument(
          Where(file) +
          " is an SQLite database but not a vsgrasp results store (no vsgrasp_schema table)");
    }
    internal::Statement s(db_, "SELECT version FROM vsgrasp_schema", file_);
    if (!s.Step()) {
      throw std::invalid_argument(Where(file) + ": the vsgrasp_schema table is empty");
    }
    schema_version_ = s.Int(0);
    if (schema_version_ == 1 && !read_only_) {
      try {
        internal::Exec(db_, "BEGIN IMMEDIATE", file);
        internal::Exec(db_, internal::CreateTimeSeriesTable().c_str(), file);
        internal::Exec(db_, internal::kMigrate1To2, file);
        internal::Exec(db_, "COMMIT", file);
      } catch (const std::runtime_error& e) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw std::invalid_argument(Where(file) +
                                    ": cannot migrate schema version 1 to version 2: " + e.what());
      }
      schema_version_ = 2;
    }
    if (schema_version_ == 2 && !read_only_) {
      try {
        internal::Exec(db_, "BEGIN IMMEDIATE", file);
        internal::Exec(db_, internal::kCreateBenchmarkObjectsTable, file);
        internal::Exec(db_, internal::kMigrate2To3, file);
        internal::Exec(db_, "COMMIT", file);
      } catch (const std::runtime_error& e) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw std::invalid_argument(Where(file) +
                                    ": cannot migrate schema version 2 to version 3: " + e.what());
      }
      schema_version_ = 3;
    }
    if (schema_version_ == 3 && !read_only_) {
      try {
        internal::Exec(db_, "BEGIN IMMEDIATE", file);
        internal::Exec(db_, internal::kMigrate3To4, file);
        internal::Exec(db_, "COMMIT", file);
      } catch (const std::runtime_error& e) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw std::invalid_argument(Where(file) +
                                    ": cannot migrate schema version 3 to version 4: " + e.what());
      }
      schema_version_ = 4;
    }
    if (schema_version_ == 4 && !read_only_) {
      try {
        internal::Exec(db_, "BEGIN IMMEDIATE", file);
        internal::Exec(db_, internal::kMigrate4To5, file);
        internal::Exec(db_, "COMMIT", file);
      } catch (const std::runtime_error& e) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw std::invalid_argument(Where(file) +
                                    ": cannot migrate schema version 4 to version 5: " + e.what());
      }
      schema_version_ = 5;
    }
    if (schema_version_ == 5 && !read_only_) {
      try {
        internal::Exec(db_, "BEGIN IMMEDIATE", file);
        internal::Exec(db_, internal::CreateTracksTable().c_str(), file);
        internal::Exec(db_, internal::kMigrate5To6, file);
        internal::Exec(db_, "COMMIT", file);
      } catch (const std::runtime_error& e) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw std::invalid_argument(Where(file) +
                                    ": cannot migrate schema version 5 to version 6: " + e.what());
      }
      schema_version_ = 6;
    }
    if (schema_version_ != kSchemaVersion &&
        !(read_only_ && schema_version_ >= 1 && schema_version_ < kSchemaVersion)) {
      throw std::invalid_argument(Where(file) + " has schema version " +
                                  std::to_string(schema_version_) +
                                  ", this vsgrasp reads version " + std::to_string(kSchemaVersion) +
                                  (read_only_ ? " (and versions 1 to 5 read-only)" : ""));
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsStore::~ResultsStore() { sqlite3_close(db_); }

void ResultsStore::RequireWritable(const char* what) const {
  if (read_only_) {
    throw std::logic_error(internal::Where(file_) + " is open read-only: " + what +
                           " needs StoreAccess::kReadWrite");
  }
}

std::int64_t ResultsStore::CreateSweep(const SweepInfo& info) {
  RequireWritable("CreateSweep");
  info.grid.Validate();
  if (!info.plan_json.empty()) {
    const std::string hash = model::Sha256Hex(info.plan_json);
    if (hash != info.plan_sha256) {
      throw std::invalid_argument(internal::Where(file_) + ": sweep plan_json has SHA-256 " + hash +
                                  " but plan_sha256 is '" + info.plan_sha256 +
                                  "'; plan_json must be the exact plan bytes");
    }
  }
  internal::Statement s(db_,
                        "INSERT INTO sweeps (plan_sha256, range_x_m, range_y_m, step_m, yaw_rad, "
                        "trials_per_cell, base_seed, created_utc, software_version, plan_json, "
                        "scene_json, refine_levels, physics_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, "
                        "?, ?, ?, ?)",
                        file_);
  s.Bind(1, info.plan_sha256);
  s.Bind(2, info.grid.range_x_m);
  s.Bind(3, info.grid.range_y_m);
  s.Bind(4, info.grid.step_m);
  s.Bind(5, internal::JoinDoubles(info.grid.yaw_rad));
  s.Bind(6, info.grid.trials_per_cell);
  s.Bind(7, static_cast<std::int64_t>(info.grid.base_seed));
  s.Bind(8, info.created_utc.empty() ? internal::NowUtc() : info.created_utc);
  s.Bind(9, info.software_version);
  s.Bind(10, info.plan_json);
  s.Bind(11, info.scene_json);
  s.Bind(12, info.grid.refine_levels);
  s.Bind(13, info.physics_json);
  s.Step();
  return sqlite3_last_insert_rowid(db_);
}

SweepInfo ResultsStore::LoadSweep(std::int64_t sweep_id) const {
  internal::Statement s(db_,
                        (std::string("SELECT ") + internal::SweepColumns(schema_version_) +
                         " FROM sweeps WHERE id = ?")
                            .c_str(),
                        file_);
  s.Bind(1, sweep_id);
  if (!s.Step()) {
    throw std::invalid_argument(internal::Where(file_) + " has no sweep with id " +
                                std::to_string(sweep_id));
  }
  return internal::ReadSweep(s, file_);
}

std::vector<SweepInfo> ResultsStore::ListSweeps() const {
  internal::Statement s(db_,
                        (std::string("SELECT ") + internal::SweepColumns(schema_version_) +
                         " FROM sweeps ORDER BY id")
                            .c_str(),
                        file_);
  std::vector<SweepInfo> out;
  while (s.Step()) out.push_back(internal::ReadSweep(s, file_));
  return out;
}

bool ResultsStore::Insert(std::int64_t sweep_id, const TrialRecord& r) {
  RequireWritable("Insert");
  return InsertBatch(sweep_id, std::vector<TrialRecord>{r}) == 1;
}

std::int64_t ResultsStore::InsertBatch(std::int64_t sweep_id,
                                       const std::vector<TrialRecord>& records) {
  RequireWritable("InsertBatch");
  for (const TrialRecord& r : records) ValidateRecord(r);
  const SweepInfo sweep = LoadSweep(sweep_id);
  for (const TrialRecord& r : records) {
    if (r.spec.plan_sha256 != sweep.plan_sha256) {
      throw std::invalid_argument(internal::Where(file_) + ": record for plan " +
                                  r.spec.plan_sha256 + " does not belong to sweep " +
                                  std::to_string(sweep_id) + " of plan " + sweep.plan_sha256);
    }
  }
  if (records.empty()) return 0;
  internal::Exec(db_, "BEGIN IMMEDIATE", file_);
  std::int64_t added = 0;
  try {
    internal::Statement s(
        db_,
        (std::string("INSERT OR IGNORE INTO trials (sweep_id, ") + internal::kSpecColumns +
         ", outcome, " + internal::kResultColumns +
         ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
         "?, ?, ?, ?)")
            .c_str(),
        file_);
    for (const TrialRecord& r : records) {
      s.Reset();
      int i = 1;
      s.Bind(i++, sweep_id);
      i = internal::BindSpec(s, i, r.spec);
      s.Bind(i++, r.outcome);
      s.Bind(i++, r.success ? 1 : 0);
      s.Bind(i++, r.first_contact_finger);
      s.Bind(i++, r.first_contact_time_s);
      s.Bind(i++, r.displacement_before_lift_m);
      s.Bind(i++, internal::JoinDoubles(r.peak_force_N));
      s.Bind(i++, r.sim_time_s);
      s.Bind(i++, r.wall_time_s);
      s.Bind(i++, r.friction);
      s.Bind(i++, r.mass_kg);
      s.Bind(i++, r.sensor_noise_N_m);
      s.Bind(i++, r.pose_noise_m);
      s.Bind(i++, r.software_version);
      s.Bind(i++, r.disturb_tested ? 1 : 0);
      s.Bind(i++, r.disturb_passed ? 1 : 0);
      s.Bind(i++, r.disturb_held_mask);
      s.Bind(i++, internal::JoinDoubles(r.disturb_displacement_m));
      s.Bind(i++, r.disturb_detail);
      s.Bind(i++, r.first_touch_finger);
      s.Bind(i++, r.first_touch_time_s);
      s.Bind(i++, r.displacement_at_detection_m);
      s.Step();
      added += sqlite3_changes(db_) == 1 ? 1 : 0;
    }
    for (const TrialRecord& r : records) {
      if (!r.pose_track.empty()) PutTrackRow(sweep_id, r.spec, r.pose_track);
    }
    internal::Exec(db_, "COMMIT", file_);
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return added;
}

std::vector<TrialSpec> ResultsStore::Pending(std::int64_t sweep_id,
                                             const std::vector<TrialSpec>& all) const {
  using Key = std::tuple<std::string, double, double, double, std::uint64_t>;
  std::set<Key> done;
  internal::Statement s(db_,
                        "SELECT controller, error_x_m, error_y_m, yaw_rad, seed FROM trials "
                        "WHERE sweep_id = ?",
                        file_);
  s.Bind(1, sweep_id);
  while (s.Step()) {
    done.emplace(s.Text(0), s.Double(1), s.Double(2), s.Double(3),
                 static_cast<std::uint64_t>(s.Int64(4)));
  }
  std::vector<TrialSpec> pending;
  for (const TrialSpec& spec : all) {
    const Key key{std::string(ToString(spec.controller)), spec.trial.error_x_m,
                  spec.trial.error_y_m, spec.trial.error_yaw_rad, spec.trial.seed};
    if (done.count(key) == 0) pending.push_back(spec);
  }
  return pending;
}

std::vector<TrialRecord> ResultsStore::LoadTrials(std::int64_t sweep_id) const {
  internal::Statement s(
      db_,
      (std::string("SELECT ") + internal::kSpecColumns + ", " +
       (schema_version_ == 1 ? internal::kV1OutcomeColumn : "outcome") + ", " +
       (schema_version_ < 4   ? internal::kV3ResultColumns
        : schema_version_ < 5 ? internal::kV4ResultColumns
                              : internal::kResultColumns) +
       " FROM trials WHERE sweep_id = ? "
       "ORDER BY cell_index, trial_index, controller, id")
          .c_str(),
      file_);
  s.Bind(1, sweep_id);
  std::vector<TrialRecord> out;
  while (s.Step()) {
    TrialRecord r;
    int i = internal::ReadSpec(s, 0, &r.spec);
    r.outcome = s.Text(i++);
    r.success = s.Int(i++) != 0;
    r.first_contact_finger = s.Int(i++);
    r.first_contact_time_s = s.Double(i++);
    r.displacement_before_lift_m = s.Double(i++);
    r.peak_force_N = internal::SplitDoubles(s.Text(i++), file_, "trials.peak_force_N");
    r.sim_time_s = s.Double(i++);
    r.wall_time_s = s.Double(i++);
    r.friction = s.Double(i++);
    r.mass_kg = s.Double(i++);
    r.sensor_noise_N_m = s.Double(i++);
    r.pose_noise_m = s.Double(i++);
    r.software_version = s.Text(i++);
    r.disturb_tested = s.Int(i++) != 0;
    r.disturb_passed = s.Int(i++) != 0;
    r.disturb_held_mask = s.Int(i++);
    r.disturb_displacement_m =
        internal::SplitDoubles(s.Text(i++), file_, "trials.disturb_displacement_m");
    r.disturb_detail = s.Text(i++);
    r.first_touch_finger = s.Int(i++);
    r.first_touch_time_s = s.Double(i++);
    r.displacement_at_detection_m = s.Double(i++);
    out.push_back(std::move(r));
  }
  return out;
}

std::int64_t ResultsStore::CountTrials(std::int64_t sweep_id) const {
  internal::Statement s(db_, "SELECT COUNT(*) FROM trials WHERE sweep_id = ?", file_);
  s.Bind(1, sweep_id);
  s.Step();
  return s.Int64(0);
}

void ResultsStore::PutTimeSeries(std::int64_t sweep_id, const TrialSpec& spec,
                                 const std::string& csv) {
  RequireWritable("PutTimeSeries");
  const SweepInfo sweep = LoadSweep(sweep_id);
  if (spec.plan_sha256 != sweep.plan_sha256) {
    throw std::invalid_argument(internal::Where(file_) + ": time series for plan " +
                                spec.plan_sha256 + " does not belong to sweep " +
                                std::to_string(sweep_id) + " of plan " + sweep.plan_sha256);
  }
  const std::size_t eol = csv.find('\n');
  if (csv.empty() || eol == std::string::npos || eol == 0) {
    throw std::invalid_argument(internal::Where(file_) +
                                ": time series CSV must start with a header row ended by a line "
                                "break (got " +
                                std::to_string(csv.size()) + " bytes)");
  }
  internal::Statement s(
      db_,
      (std::string("INSERT INTO time_series (sweep_id, ") + internal::kSpecColumns +
       ", csv) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
       "ON CONFLICT (sweep_id, controller, error_x_m, error_y_m, yaw_rad, seed) "
       "DO UPDATE SET cell_index = excluded.cell_index, "
       "trial_index = excluded.trial_index, csv = excluded.csv")
          .c_str(),
      file_);
  int i = 1;
  s.Bind(i++, sweep_id);
  i = internal::BindSpec(s, i, spec);
  s.Bind(i++, csv);
  s.Step();
}

std::vector<std::pair<TrialSpec, std::string>> ResultsStore::GetTimeSeries(
    std::int64_t sweep_id) const {
  std::vector<std::pair<TrialSpec, std::string>> out;
  if (schema_version_ == 1) return out;  // version 1 has no time series
  internal::Statement s(db_,
                        (std::string("SELECT ") + internal::kSpecColumns +
                         ", csv FROM time_series WHERE sweep_id = ? ORDER BY id")
                            .c_str(),
                        file_);
  s.Bind(1, sweep_id);
  while (s.Step()) {
    TrialSpec spec;
    const int i = internal::ReadSpec(s, 0, &spec);
    out.emplace_back(std::move(spec), s.Text(i));
  }
  return out;
}

std::int64_t ResultsStore::PutBenchmarkObject(const BenchmarkObjectRecord& r) {
  RequireWritable("PutBenchmarkObject");
  const std::string where = internal::Where(file_) + ": benchmark object " +
                            std::to_string(r.object_index) + " ('" + r.object + "')";
  if (r.run_json.empty()) throw std::invalid_argument(where + ": run_json must not be empty");
  if (r.object.empty()) throw std::invalid_argument(where + ": object must not be empty");
  if (r.status.empty()) throw std::invalid_argument(where + ": status must not be empty");
  if (!std::isfinite(r.wall_time_s) || r.wall_time_s < 0.0) {
    throw std::invalid_argument(where + ": wall_time_s must be finite and >= 0");
  }
  if (r.sweep_id >= 0) (void)LoadSweep(r.sweep_id);  // throws naming the missing sweep
  internal::Statement s(db_,
                        "INSERT INTO benchmark_objects (run_json, object_index, object, source, "
                        "status, message, plan_source, sweep_id, updated_utc, wall_time_s) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
                        "ON CONFLICT (run_json, object_index) DO UPDATE SET "
                        "object = excluded.object, source = excluded.source, "
                        "status = excluded.status, message = excluded.message, "
                        "plan_source = excluded.plan_source, sweep_id = excluded.sweep_id, "
                        "updated_utc = excluded.updated_utc, wall_time_s = excluded.wall_time_s",
                        file_);
  s.Bind(1, r.run_json);
  s.Bind(2, r.object_index);
  s.Bind(3, r.object);
  s.Bind(4, r.source);
  s.Bind(5, r.status);
  s.Bind(6, r.message);
  s.Bind(7, r.plan_source);
  if (r.sweep_id >= 0) {
    s.Bind(8, r.sweep_id);
  }  // else NULL (left unbound)
  s.Bind(9, internal::NowUtc());
  s.Bind(10, r.wall_time_s);
  s.Step();
  internal::Statement id(
      db_, "SELECT id FROM benchmark_objects WHERE run_json = ? AND object_index = ?", file_);
  id.Bind(1, r.run_json);
  id.Bind(2, r.object_index);
  if (!id.Step()) throw std::runtime_error(where + ": the row was not stored");
  return id.Int64(0);
}

std::vector<BenchmarkObjectRecord> ResultsStore::ListBenchmarkObjects() const {
  std::vector<BenchmarkObjectRecord> out;
  if (schema_version_ < 3) return out;  // versions 1 and 2 have no benchmark_objects table
  internal::Statement s(db_,
                        "SELECT id, run_json, object_index, object, source, status, message, "
                        "plan_source, IFNULL(sweep_id, -1), updated_utc, wall_time_s "
                        "FROM benchmark_objects ORDER BY id",
                        file_);
  while (s.Step()) {
    BenchmarkObjectRecord r;
    r.id = s.Int64(0);
    r.run_json = s.Text(1);
    r.object_index = s.Int(2);
    r.object = s.Text(3);
    r.source = s.Text(4);
    r.status = s.Text(5);
    r.message = s.Text(6);
    r.plan_source = s.Text(7);
    r.sweep_id = s.Int64(8);
    r.updated_utc = s.Text(9);
    r.wall_time_s = s.Double(10);
    out.push_back(std::move(r));
  }
  return out;
}

void ResultsStore::PutTrackRow(std::int64_t sweep_id, const TrialSpec& spec,
                               const std::string& track) {
  (void)DecodePoseTrack(track, internal::Where(file_) + ": the track of cell " +
                                   std::to_string(spec.cell_index) + ", trial " +
                                   std::to_string(spec.trial_index) + ", " +
                                   std::string(ToString(spec.controller)));
  internal::Statement s(db_,
                        (std::string("INSERT INTO tracks (sweep_id, ") + internal::kSpecColumns +
                         ", track) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
                         "ON CONFLICT (sweep_id, controller, error_x_m, error_y_m, yaw_rad, seed) "
                         "DO UPDATE SET cell_index = excluded.cell_index, "
                         "trial_index = excluded.trial_index, track = excluded.track")
                            .c_str(),
                        file_);
  int i = 1;
  s.Bind(i++, sweep_id);
  i = internal::BindSpec(s, i, spec);
  s.BindBlob(i++, track);
  s.Step();
}

void ResultsStore::PutTracks(std::int64_t sweep_id,
                             const std::vector<std::pair<TrialSpec, std::string>>& tracks) {
  RequireWritable("PutTracks");
  const SweepInfo sweep = LoadSweep(sweep_id);
  for (const auto& [spec, track] : tracks) {
    if (spec.plan_sha256 != sweep.plan_sha256) {
      throw std::invalid_argument(internal::Where(file_) + ": track for plan " + spec.plan_sha256 +
                                  " does not belong to sweep " + std::to_string(sweep_id) +
                                  " of plan " + sweep.plan_sha256);
    }
  }
  if (tracks.empty()) return;
  internal::Exec(db_, "BEGIN IMMEDIATE", file_);
  try {
    for (const auto& [spec, track] : tracks) PutTrackRow(sweep_id, spec, track);
    internal::Exec(db_, "COMMIT", file_);
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<std::pair<TrialSpec, std::string>> ResultsStore::GetTracks(
    std::int64_t sweep_id, std::optional<int> cell_index) const {
  std::vector<std::pair<TrialSpec, std::string>> out;
  if (schema_version_ < 6) return out;  // no tracks before version 6
  internal::Statement s(db_,
                        (std::string("SELECT ") + internal::kSpecColumns +
                         ", track FROM tracks WHERE sweep_id = ? AND (? < 0 OR cell_index = ?) "
                         "ORDER BY cell_index, trial_index, controller, id")
                            .c_str(),
                        file_);
  s.Bind(1, sweep_id);
  s.Bind(2, cell_index.value_or(-1));
  s.Bind(3, cell_index.value_or(-1));
  while (s.Step()) {
    TrialSpec spec;
    const int i = internal::ReadSpec(s, 0, &spec);
    out.emplace_back(std::move(spec), s.Blob(i));
  }
  return out;
}

std::vector<TrialSpec> ResultsStore::TrackSpecs(std::int64_t sweep_id) const {
  std::vector<TrialSpec> out;
  if (schema_version_ < 6) return out;
  internal::Statement s(db_,
                        (std::string("SELECT ") + internal::kSpecColumns +
                         " FROM tracks WHERE sweep_id = ? "
                         "ORDER BY cell_index, trial_index, controller, id")
                            .c_str(),
                        file_);
  s.Bind(1, sweep_id);
  while (s.Step()) {
    TrialSpec spec;
    (void)internal::ReadSpec(s, 0, &spec);
    out.push_back(std::move(spec));
  }
  return out;
}

std::int64_t ResultsStore::DeleteTracks(std::int64_t sweep_id,
                                        const std::vector<TrialSpec>& specs) {
  RequireWritable("DeleteTracks");
  if (specs.empty()) return 0;
  std::int64_t removed = 0;
  internal::Exec(db_, "BEGIN IMMEDIATE", file_);
  try {
    internal::Statement s(db_,
                          "DELETE FROM tracks WHERE sweep_id = ? AND controller = ? AND "
                          "error_x_m = ? AND error_y_m = ? AND yaw_rad = ? AND seed = ?",
                          file_);
    for (const TrialSpec& spec : specs) {
      s.Reset();
      s.Bind(1, sweep_id);
      s.Bind(2, std::string(ToString(spec.controller)));
      s.Bind(3, spec.trial.error_x_m);
      s.Bind(4, spec.trial.error_y_m);
      s.Bind(5, spec.trial.error_yaw_rad);
      s.Bind(6, static_cast<std::int64_t>(spec.trial.seed));
      s.Step();
      removed += sqlite3_changes(db_);
    }
    internal::Exec(db_, "COMMIT", file_);
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return removed;
}

void ResultsStore::Vacuum() {
  RequireWritable("Vacuum");
  internal::Exec(db_, "VACUUM", file_);
}

}  // namespace vsg::analysis
