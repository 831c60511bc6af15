#pragma once
/// @file
/// Runs the pending trials of a sweep on a pool of threads and stores each record as it finishes.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <ostream>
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
  /// After each stored trial.
  virtual void OnProgress(const Progress& progress) = 0;
  /// Once, when the run ends (also after an error).
  virtual void OnFinish(const Progress& progress) { OnProgress(progress); }
};

/// Outcome of RunSweep.
struct RunSummary {
  std::int64_t total = 0;    ///< specs given
  std::int64_t skipped = 0;  ///< specs already in the store before the run (resumed)
  std::int64_t run = 0;      ///< trials run and stored by this run
};

/// Runs every spec that has no row in sweep `sweep_id` yet (resume) with `run_trial` on `jobs`
/// threads; each record is inserted (own transaction) as soon as it finishes, so stopping the
/// process loses at most the trials in flight. The store is used under a mutex, from the worker
/// that finished the trial. `run_trial` must be thread safe and return the record of the spec it
/// was given. If it throws, no new trial starts, the trials in flight finish and are stored, and
/// the first exception is rethrown.
/// @throws std::invalid_argument if jobs < 1, or a returned record's spec differs from the spec
/// it was run for; whatever run_trial or ResultsStore::Insert throws.
/// @note not real-time safe
RunSummary RunSweep(ResultsStore& store, std::int64_t sweep_id, const std::vector<TrialSpec>& specs,
                    const std::function<TrialRecord(const TrialSpec&)>& run_trial, int jobs,
                    ProgressSink* progress = nullptr);

/// One line of progress text, e.g. "[#####     ] 1200/2400  50.0%  12.3 trials/s  ETA 1m38s".
/// A bar_width of 0 leaves the bar out.
[[nodiscard]] std::string FormatProgress(const Progress& progress, int bar_width);

/// "1h02m03s", "4m05s" or "7s".
[[nodiscard]] std::string FormatDuration(double seconds);

/// Prints progress to a stream: on a terminal one bar redrawn with a carriage return; otherwise
/// a plain line at most every line_interval_s seconds, plus the final line.
class TerminalProgress : public ProgressSink {
 public:
  /// @param is_tty use IsTerminal(stdout/stderr) for the real streams
  TerminalProgress(std::ostream& out, bool is_tty, double line_interval_s = 5.0);
  void OnProgress(const Progress& progress) override;
  void OnFinish(const Progress& progress) override;

  /// Whether `stream` is a terminal.
  [[nodiscard]] static bool IsTerminal(std::FILE* stream);

 private:
  std::ostream& out_;
  bool tty_;
  double line_interval_s_;
  double last_line_s_ = -1.0;
};

}  // namespace vsg::analysis
