#pragma once
/// @file
/// Runs the pending trials of a sweep on a pool of threads, both controllers of a trial key
/// together where both are pending, and stores the records of each task as it finishes.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/results_store.h"
#include "analysis/sweep.h"

namespace vsg::analysis {

/// Progress of a running sweep.
struct Progress {
  std::int64_t done = 0;    ///< trials in the store (including those of earlier runs)
  std::int64_t total = 0;   ///< trials the sweep asks for
  std::int64_t run = 0;     ///< trials finished by this run
  double elapsed_s = 0.0;   ///< wall time of this run [s]
  double rate_per_s = 0.0;  ///< trials finished by this run per second [1/s]
  double eta_s = 0.0;       ///< estimated time to finish [s] (0 when unknown or done)
};

/// Receives progress reports; RunSweep calls it from one thread at a time.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// After each stored task (one trial, or the two of a pair).
  virtual void OnProgress(const Progress& progress) = 0;
  /// Once, when the run ends (also after an error).
  virtual void OnFinish(const Progress& progress) { OnProgress(progress); }
};

/// Outcome of RunSweep.
struct RunSummary {
  std::int64_t total = 0;         ///< specs given
  std::int64_t skipped = 0;       ///< specs already in the store before the run (resumed)
  std::int64_t run = 0;           ///< trials run and stored by this run
  std::int64_t run_in_pairs = 0;  ///< of `run`, the trials stored by pair tasks (2 per pair)
};

/// Both controllers' records of one trial key (errors, yaw, seed, cell and trial index).
struct RecordPair {
  TrialRecord adaptive;
  TrialRecord non_adaptive;
};

/// Runs one trial: returns the record of the spec it is given.
using TrialFunction = std::function<TrialRecord(const TrialSpec&)>;

/// Runs both controllers of the trial key of `spec` (its controller is not an input): returns
/// the records of `spec` with Controller::kAdaptive and with kNonAdaptive.
using PairFunction = std::function<RecordPair(const TrialSpec& spec)>;

/// One unit of work of a sweep: a single trial, or both controllers of one trial key.
struct SweepTask {
  /// One spec (a single trial), or two (a pair task): the adaptive and the non-adaptive spec of
  /// one trial key, in that order.
  std::vector<TrialSpec> specs;
  [[nodiscard]] bool is_pair() const { return specs.size() == 2; }
};

/// Whether `a` and `b` are the same trial apart from the controller (plan, errors, yaw, seed,
/// cell and trial index equal).
[[nodiscard]] bool SameTrialKey(const TrialSpec& a, const TrialSpec& b);

/// Groups specs into tasks: a trial key whose adaptive and non-adaptive spec are both in
/// `pending` becomes one pair task, a key with only one of them a single task. Tasks are in
/// the order of their first spec in `pending` (so EnumerateTrials order, cell by cell, is
/// kept); a repeated spec beyond the first of its key and controller becomes a single task of
/// its own. Every spec of `pending` is in exactly one task.
[[nodiscard]] std::vector<SweepTask> GroupByTrialKey(const std::vector<TrialSpec>& pending);

/// Runs every spec that has no row in sweep `sweep_id` yet (resume) on `jobs` threads, grouped
/// by GroupByTrialKey: a pair task with `run_pair` (one call, both records), a single task
/// with `run_trial`. The records of a task are inserted in one transaction
/// (ResultsStore::InsertBatch) as soon as the task finishes, so stopping the process loses at
/// most the tasks in flight and never stores half of a pair task. The store is used under a
/// mutex, from the worker that finished the task. Both functions must be thread safe and
/// return the records of the specs they were given. Progress counts trials (a pair is 2) and
/// is reported after each stored task. If a function throws, no new task starts, the tasks in
/// flight finish and are stored, and the first exception is rethrown.
/// @throws std::invalid_argument if jobs < 1, or a returned record's spec differs from the spec
/// it was run for (nothing of that task is stored); whatever the functions or
/// ResultsStore::InsertBatch throw.
/// @note not real-time safe
RunSummary RunSweep(ResultsStore& store, std::int64_t sweep_id, const std::vector<TrialSpec>& specs,
                    const TrialFunction& run_trial, const PairFunction& run_pair, int jobs,
                    ProgressSink* progress = nullptr);

/// The per-spec form: every pending spec is a single task run with `run_trial`, stored in its
/// own transaction (the pair form with no pair function). Same contract otherwise.
/// @throws as the pair form.
/// @note not real-time safe
RunSummary RunSweep(ResultsStore& store, std::int64_t sweep_id, const std::vector<TrialSpec>& specs,
                    const TrialFunction& run_trial, int jobs, ProgressSink* progress = nullptr);

/// One line of progress text, e.g. "[#####     ] 1200/2400  50.0%  12.3 trials/s  ETA 1m38s".
/// A bar_width of 0 leaves the bar out.
[[nodiscard]] std::string FormatProgress(const Progress& progress, int bar_width);

/// "1h02m03s", "4m05s" or "7s".
[[nodiscard]] std::string FormatDuration(double seconds);

}  // namespace vsg::analysis
