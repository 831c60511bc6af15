#pragma once
/// @file
/// Driving a coverage sweep to completion: the dense grid or the adaptive refinement level by
/// level, resumable from the store, optionally split over the ranks of a cluster, and the
/// choice of the trial whose time series the report shows.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/results_store.h"
#include "analysis/runner.h"
#include "analysis/sweep.h"
#include "model/enum_names.h"

namespace vsg::analysis {

/// The processes of a distributed run (MPI ranks). The local run is one rank.
class Cluster {
 public:
  virtual ~Cluster() = default;
  [[nodiscard]] virtual int rank() const = 0;  ///< 0 … size − 1; rank 0 owns the store
  [[nodiscard]] virtual int size() const = 0;  ///< ≥ 1
  /// Returns when every rank has called it.
  virtual void Barrier() = 0;
  /// Rank 0's value of `value` on every rank.
  [[nodiscard]] virtual std::int64_t Broadcast(std::int64_t value) = 0;
  /// Rank 0's true if any rank passed true (an error anywhere stops every rank).
  [[nodiscard]] virtual bool AnyTrue(bool value) = 0;
};

/// A single process: rank 0 of 1.
class LocalCluster final : public Cluster {
 public:
  [[nodiscard]] int rank() const override { return 0; }
  [[nodiscard]] int size() const override { return 1; }
  void Barrier() override {}
  [[nodiscard]] std::int64_t Broadcast(std::int64_t value) override { return value; }
  [[nodiscard]] bool AnyTrue(bool value) override { return value; }
};

/// Totals of RunCoverage.
struct CoverageRunSummary {
  std::int64_t run = 0;      ///< trials run and stored by this process (all ranks on rank 0)
  std::int64_t skipped = 0;  ///< trials found in the store at the start (resumed)
  int rounds = 0;            ///< refinement levels run (1 for a dense grid)
  std::int64_t total_in_store = 0;  ///< trial rows of the sweep at the end
};

/// The per-rank store of a distributed run: "<store>.rank<R>" beside the main store.
[[nodiscard]] std::filesystem::path RankStorePath(const std::filesystem::path& store, int rank);

/// Copies every trial of sweep `from_sweep` of `from` into sweep `to_sweep` of `to` in one
/// transaction (rows already there are kept, never duplicated), then its pose tracks (one more
/// transaction; a track already there is replaced by the same trial's). Returns the number of
/// trial rows added.
/// @throws whatever ResultsStore::InsertBatch throws (a record of another plan, …).
std::int64_t MergeTrials(const ResultsStore& from, std::int64_t from_sweep, ResultsStore& to,
                         std::int64_t to_sweep);

/// Runs sweep `sweep_id` of the store at `store_file` to completion on `jobs` threads per rank:
/// round after round it asks NextTrials (refine.h) what is still needed — every missing trial
/// of a dense grid, or the next refinement level — and runs it with RunSweep (pair form: a
/// trial key with both controllers missing is one `run_pair` call, a key missing one
/// controller one `run_trial` call), so stopping at any point and calling again (resume)
/// neither repeats nor loses a trial, and never leaves half of a pair task stored.
///
/// Distributed (cluster.size() > 1): every rank opens the main store read-only in spirit
/// (reads only), computes the same trial list and the same tasks (GroupByTrialKey), and runs
/// the tasks k with k mod size = rank, storing its records in its own store
/// RankStorePath(store_file, rank) (a copy of the sweep row, id 1) as they finish. After each
/// round rank 0 merges every rank store into the main store (one transaction per rank store)
/// and deletes them; at the start rank 0 merges rank stores left by a killed run. The seeds
/// depend only on the grid, so the results equal a local run's.
/// `progress` is only used on rank 0 (it sees rank 0's trials).
/// @throws std::invalid_argument for a missing sweep or jobs < 1; whatever the functions throw
/// (on the rank where it threw; the other ranks stop after the round with std::runtime_error).
CoverageRunSummary RunCoverage(const std::filesystem::path& store_file, std::int64_t sweep_id,
                               const TrialFunction& run_trial, const PairFunction& run_pair,
                               int jobs, ProgressSink* progress = nullptr,
                               Cluster* cluster = nullptr);

/// The per-trial form: every trial is a single task run with `run_trial` (the pair form with
/// no pair function; distributed, trial k goes to rank k mod size).
/// @throws as the pair form.
CoverageRunSummary RunCoverage(const std::filesystem::path& store_file, std::int64_t sweep_id,
                               const TrialFunction& run_trial, int jobs,
                               ProgressSink* progress = nullptr, Cluster* cluster = nullptr);

/// The trial whose time series a report shows: among the adaptive successes whose
/// non-adaptive twin (same cell and seed) failed, the one with the largest error |(x, y)|
/// (ties: lowest cell, then trial index); if there is none, the adaptive trial 0 of the
/// zero-error cell of yaw layer 0.
/// @throws std::invalid_argument if the grid is invalid or plan_sha256 malformed.
[[nodiscard]] TrialSpec ChooseTimeSeriesTrial(const SweepInfo& sweep,
                                              const std::vector<TrialRecord>& records);

/// Which trials of a sweep keep their pose tracks (`vsgrasp coverage --record-tracks`).
enum class RecordTracks {
  kNone,      ///< no track
  kBoundary,  ///< BoundaryCells' trials and both controllers of the chosen trial
  kAll,       ///< every trial
};
/// The names of RecordTracks in flags and messages (model/enum_names.h).
inline constexpr auto kRecordTracksNames = model::MakeEnumTable<RecordTracks>({
    {RecordTracks::kNone, "none"},
    {RecordTracks::kBoundary, "boundary"},
    {RecordTracks::kAll, "all"},
});

/// "none", "boundary" or "all".
[[nodiscard]] std::string_view ToString(RecordTracks mode);

/// Inverse of ToString. @throws std::invalid_argument naming the text and the accepted values.
[[nodiscard]] RecordTracks RecordTracksFromString(std::string_view text);

/// The cells (Cell::index, ascending) whose success rate differs from the rate of one of its
/// 4-neighbours on the same yaw layer for either controller: the rates CalcCoverage gives
/// (successes / trials; in a refined sweep the inferred rate for a cell it infers; 0 for a cell
/// without trials).
/// @throws what CalcCoverage throws.
[[nodiscard]] std::vector<int> BoundaryCells(const GridSpec& grid,
                                             const std::vector<TrialRecord>& records);

/// The specs of `records` whose tracks a sweep keeps under `mode`: kNone none; kAll every
/// record's; kBoundary the records of BoundaryCells and the records of both controllers of the
/// trial key of ChooseTimeSeriesTrial (the trial the report shows). In the order of `records`.
/// @throws what BoundaryCells and ChooseTimeSeriesTrial throw.
[[nodiscard]] std::vector<TrialSpec> TracksToKeep(RecordTracks mode, const SweepInfo& sweep,
                                                  const std::vector<TrialRecord>& records);

}  // namespace vsg::analysis
