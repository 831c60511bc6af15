#pragma once
/// @file
/// SQLite results store of coverage sweeps: one row per finished trial with every input and
/// outcome, written as trials finish, so a sweep can resume and a report can be rebuilt from the
/// file alone (DESIGN.md "Coverage").

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/sweep.h"

struct sqlite3;

namespace vsg::analysis {

/// One sweep of a store: what was asked for.
struct SweepInfo {
  std::int64_t id = 0;           ///< assigned by ResultsStore::CreateSweep
  std::string plan_sha256;       ///< the plan every trial of the sweep runs
  GridSpec grid;                 ///< the error grid and seeding
  std::string created_utc;       ///< ISO-8601 UTC creation time (set by CreateSweep if empty)
  std::string software_version;  ///< vsgrasp version that created the sweep
  /// The grasp plan's JSON text, exactly the bytes whose SHA-256 is plan_sha256 (empty: not
  /// recorded). Lets a report or a rerun rebuild the sweep from the file alone.
  std::string plan_json;
  /// What a report draws, as JSON (empty: not recorded), see MakeSceneJson in analysis/scene.h:
  /// {"hand", "object", "controllers", "object_footprint_m", "fingertips", "grid"}.
  std::string scene_json;
  /// The physical parameters the trials ran with, analysis::PhysicsJson (empty: not recorded,
  /// a sweep of a store before schema version 5: the defaults of its software version).
  std::string physics_json;

  friend bool operator==(const SweepInfo&, const SweepInfo&) = default;
};

/// The state of one object of an object-set benchmark run (`vsgrasp benchmark`): whether it
/// was loaded, planned and simulated, and why not. Trials themselves are rows of its sweep.
struct BenchmarkObjectRecord {
  std::int64_t id = 0;  ///< assigned by the store
  /// The run's settings as JSON (hand, poses, error bounds, seed): the objects of one run share
  /// it, and a resumed run finds its rows by it.
  std::string run_json;
  int object_index = 0;  ///< position of the object in the run's object list
  std::string object;    ///< object name (a mesh's file name)
  std::string source;    ///< the object as given: a built-in name or a mesh file path
  /// "ok" (planned and simulated), "not_loaded", "not_planned", "planning_failed",
  /// "simulation_failed" or "crashed" (see the benchmark command).
  std::string status;
  std::string message;         ///< why, for any status but "ok" (and notes for "ok")
  std::string plan_source;     ///< "planner", a built-in plan's name, …; empty when none
  std::int64_t sweep_id = -1;  ///< the object's sweep, −1 when it has none (not planned)
  std::string updated_utc;     ///< ISO-8601 UTC time of the last PutBenchmarkObject (set by it)
  double wall_time_s = 0.0;    ///< wall time of the object (load, plan and trials) [s]

  friend bool operator==(const BenchmarkObjectRecord&, const BenchmarkObjectRecord&) = default;
};

/// How ResultsStore opens its file.
enum class StoreAccess : std::uint8_t {
  /// Read and write: creates the file and its schema when missing or empty, migrates a
  /// version-1 store to the current version in place, switches the file to WAL mode.
  kReadWrite,
  /// Read only (SQLITE_OPEN_READONLY): never creates, migrates or writes the file, so a report
  /// leaves a results file byte-identical. A version-1 store is read through a compatibility
  /// path (no plan or scene JSON, refine_levels 0, no time series, outcome "diverged" read as
  /// "simulation_diverged"). SQLite may leave empty `-wal`/`-shm` files beside a WAL-mode file
  /// (it needs them to read safely while another process writes).
  kReadOnly,
};

/// A results file. One object is one SQLite connection; it is not thread safe (guard it with a
/// mutex, as RunSweep does). Several processes may read the file while one writes (WAL mode).
/// Every trial row (or batch of rows, InsertBatch) is committed in its own transaction with
/// synchronous=NORMAL, so a crash or kill loses at most the trials in flight; UNIQUE(sweep,
/// controller, error x, error y, yaw, seed) makes a duplicate row impossible.
class ResultsStore {
 public:
  /// Schema version this build reads and writes. Older files are migrated in place when opened
  /// for writing, and read as they are when opened read-only: version 1 (no plan/scene JSON, no
  /// time series, outcome "diverged" instead of "simulation_diverged"), version 2 (no
  /// benchmark_objects table: ListBenchmarkObjects gives none), version 3 (no disturbance
  /// columns: every trial reads as not disturbed, TrialRecord::disturb_tested false), version 4
  /// (no detection columns, no physics JSON), version 5 (no tracks table: GetTracks gives none).
  static constexpr int kSchemaVersion = 6;

  /// Opens `file`. With StoreAccess::kReadWrite (the default) it creates the file (and the
  /// schema) if it does not exist or is an empty database and migrates a version-1 store to the
  /// current version (one transaction). With StoreAccess::kReadOnly it changes nothing on disk.
  /// @throws std::invalid_argument naming the file if it cannot be opened or created, does not
  /// exist (read-only), is not an SQLite database, is an SQLite database that is not a vsgrasp
  /// store (read-only: also an empty database), or has a schema version this build cannot read
  /// (the message names both versions).
  explicit ResultsStore(const std::filesystem::path& file,
                        StoreAccess access = StoreAccess::kReadWrite);
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  /// The file this store was opened on.
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

  /// True when opened with StoreAccess::kReadOnly.
  [[nodiscard]] bool read_only() const { return read_only_; }

  /// The schema version of the file as this store reads it: kSchemaVersion, or 1, 2 or 3 for
  /// such a file opened read-only.
  [[nodiscard]] int schema_version() const { return schema_version_; }

  /// Adds a sweep and returns its id. @throws std::invalid_argument if the grid is invalid or
  /// plan_json is given and its SHA-256 is not plan_sha256; std::logic_error if read_only().
  std::int64_t CreateSweep(const SweepInfo& info);

  /// The sweep with `sweep_id`. @throws std::invalid_argument naming the file if there is none.
  [[nodiscard]] SweepInfo LoadSweep(std::int64_t sweep_id) const;

  /// All sweeps in id order.
  [[nodiscard]] std::vector<SweepInfo> ListSweeps() const;

  /// Stores one finished trial in its own transaction. Returns false (and changes nothing) if
  /// the sweep already has a row with the same controller, errors and seed.
  /// @throws std::invalid_argument if the record fails ValidateRecord, its plan differs from the
  /// sweep's plan or the sweep does not exist; std::runtime_error on an SQLite write error;
  /// std::logic_error if read_only().
  bool Insert(std::int64_t sweep_id, const TrialRecord& record);

  /// Stores several finished trials in ONE transaction: all of them or, on an error, none
  /// (RunSweep stores both records of a pair task this way), with the pose track of every
  /// record that carries one (TrialRecord::pose_track, as PutTracks). Rows the sweep already has
  /// (same controller, errors and seed) are skipped; returns the number of rows added. Every record
  /// is checked before anything is written.
  /// @throws as Insert, for the first offending record.
  std::int64_t InsertBatch(std::int64_t sweep_id, const std::vector<TrialRecord>& records);

  /// The specs of `all` that have no row in the sweep yet, in the order of `all` (for resume).
  [[nodiscard]] std::vector<TrialSpec> Pending(std::int64_t sweep_id,
                                               const std::vector<TrialSpec>& all) const;

  /// Every trial row of the sweep, ordered by cell index, trial index and controller.
  [[nodiscard]] std::vector<TrialRecord> LoadTrials(std::int64_t sweep_id) const;

  /// Number of trial rows of the sweep.
  [[nodiscard]] std::int64_t CountTrials(std::int64_t sweep_id) const;

  /// Stores the time-series log of one trial of the sweep: `csv` exactly as sim::RunTrial
  /// writes it (header row first). A second call for the same trial (same controller, errors
  /// and seed) replaces the first.
  /// @throws std::invalid_argument if the sweep does not exist, the spec's plan is not the
  /// sweep's plan, or csv is empty or has no line break after its header;
  /// std::runtime_error on an SQLite write error; std::logic_error if read_only().
  void PutTimeSeries(std::int64_t sweep_id, const TrialSpec& spec, const std::string& csv);

  /// Every time series of the sweep, in the order they were first stored (none in a version-1
  /// file opened read-only).
  [[nodiscard]] std::vector<std::pair<TrialSpec, std::string>> GetTimeSeries(
      std::int64_t sweep_id) const;

  /// Stores the state of a benchmark object, replacing the row of the same run_json and
  /// object_index (id kept); returns the row id. updated_utc is set to now.
  /// @throws std::invalid_argument if run_json, object or status is empty, or sweep_id ≥ 0
  /// names no sweep; std::runtime_error on an SQLite write error; std::logic_error if
  /// read_only().
  std::int64_t PutBenchmarkObject(const BenchmarkObjectRecord& record);

  /// Stores pose tracks (analysis/pose_track.h: EncodePoseTrack bytes) of trials of the sweep
  /// in one transaction; a track of a trial that has one (same controller, errors and seed)
  /// replaces it. InsertBatch stores a record's TrialRecord::pose_track the same way.
  /// @throws std::invalid_argument if the sweep does not exist, a spec's plan is not the
  /// sweep's, or a track does not decode (DecodePoseTrack); std::runtime_error on an SQLite
  /// write error; std::logic_error if read_only().
  void PutTracks(std::int64_t sweep_id,
                 const std::vector<std::pair<TrialSpec, std::string>>& tracks);

  /// The stored tracks of the sweep (of one cell when `cell_index` is given), ordered by cell
  /// index, trial index and controller; none in a file before schema version 6.
  [[nodiscard]] std::vector<std::pair<TrialSpec, std::string>> GetTracks(
      std::int64_t sweep_id, std::optional<int> cell_index = std::nullopt) const;

  /// The specs of the stored tracks of the sweep (GetTracks without the bytes).
  [[nodiscard]] std::vector<TrialSpec> TrackSpecs(std::int64_t sweep_id) const;

  /// Deletes the tracks of `specs` (matched by controller, errors and seed) in one
  /// transaction; returns the number removed. @throws std::logic_error if read_only().
  std::int64_t DeleteTracks(std::int64_t sweep_id, const std::vector<TrialSpec>& specs);

  /// Rebuilds the file without its free pages (SQLite VACUUM), e.g. after DeleteTracks.
  /// @throws std::runtime_error on an SQLite error; std::logic_error if read_only().
  void Vacuum();

  /// Every benchmark object row in id order (none in a file of schema version 1 or 2 opened
  /// read-only: those record benchmark objects only as sweeps).
  [[nodiscard]] std::vector<BenchmarkObjectRecord> ListBenchmarkObjects() const;

 private:
  // Throws std::logic_error naming the file and `what` when the store is read-only.
  void RequireWritable(const char* what) const;
  // Inserts or replaces one track row, inside the caller's transaction; checks it decodes.
  void PutTrackRow(std::int64_t sweep_id, const TrialSpec& spec, const std::string& track);

  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  bool read_only_ = false;
  int schema_version_ = kSchemaVersion;
};

}  // namespace vsg::analysis
