#include "analysis/runner.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace vsg::analysis {

namespace internal {
namespace {

std::string TaskName(const TrialSpec& spec) {
  return "cell " + std::to_string(spec.cell_index) + ", trial " +
         std::to_string(spec.trial_index) + ", " + std::string(ToString(spec.controller));
}

// The records of `task` from the function that runs it, checked against the task's specs.
std::vector<TrialRecord> RunTask(const SweepTask& task, const TrialFunction& run_trial,
                                 const PairFunction& run_pair) {
  std::vector<TrialRecord> records;
  if (task.is_pair()) {
    RecordPair pair = run_pair(task.specs[0]);
    records.push_back(std::move(pair.adaptive));
    records.push_back(std::move(pair.non_adaptive));
  } else {
    records.push_back(run_trial(task.specs[0]));
  }
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (!(records[k].spec == task.specs[k])) {
      throw std::invalid_argument(
          std::string("sweep: the ") + (task.is_pair() ? "pair" : "trial") +
          " function returned a record for another trial (asked for " +
          TaskName(task.specs[k]) + ")");
    }
  }
  return records;
}

}  // namespace
}  // namespace internal

bool SameTrialKey(const TrialSpec& a, const TrialSpec& b) {
  return a.plan_sha256 == b.plan_sha256 && a.trial == b.trial && a.cell_index == b.cell_index &&
         a.trial_index == b.trial_index;
}

std::vector<SweepTask> GroupByTrialKey(const std::vector<TrialSpec>& pending) {
  // Key: every field but the controller. Bit-exact doubles, as the store's UNIQUE key.
  using Key = std::tuple<std::string, double, double, double, std::uint64_t, int, int>;
  auto key_of = [](const TrialSpec& s) {
    return Key{s.plan_sha256, s.trial.error_x_m, s.trial.error_y_m, s.trial.error_yaw_rad,
               s.trial.seed,  s.cell_index,      s.trial_index};
  };
  // First index of each (key, controller) in `pending`.
  std::map<Key, std::array<std::size_t, 2>> first;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  for (std::size_t k = 0; k < pending.size(); ++k) {
    const auto it =
        first.try_emplace(key_of(pending[k]), std::array<std::size_t, 2>{kNone, kNone}).first;
    std::size_t& slot = it->second[pending[k].controller == Controller::kAdaptive ? 0 : 1];
    if (slot == kNone) slot = k;
  }
  std::vector<SweepTask> tasks;
  tasks.reserve(pending.size());
  std::vector<char> taken(pending.size(), 0);
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if (taken[k] != 0) continue;
    taken[k] = 1;
    const std::array<std::size_t, 2>& slots = first.at(key_of(pending[k]));
    const bool first_of_key = slots[0] == k || slots[1] == k;
    if (first_of_key && slots[0] != kNone && slots[1] != kNone) {
      const std::size_t twin = slots[0] == k ? slots[1] : slots[0];
      taken[twin] = 1;
      tasks.push_back(SweepTask{{pending[slots[0]], pending[slots[1]]}});
    } else {
      tasks.push_back(SweepTask{{pending[k]}});
    }
  }
  return tasks;
}

RunSummary RunSweep(ResultsStore& store, std::int64_t sweep_id, const std::vector<TrialSpec>& specs,
                    const TrialFunction& run_trial, const PairFunction& run_pair, int jobs,
                    ProgressSink* progress) {
  if (jobs < 1) {
    throw std::invalid_argument("sweep: jobs = " + std::to_string(jobs) + ", must be >= 1");
  }
  const std::vector<TrialSpec> pending = store.Pending(sweep_id, specs);
  std::vector<SweepTask> tasks;
  if (run_pair) {
    tasks = GroupByTrialKey(pending);
  } else {
    tasks.reserve(pending.size());
    for (const TrialSpec& s : pending) tasks.push_back(SweepTask{{s}});
  }
  RunSummary summary;
  summary.total = static_cast<std::int64_t>(specs.size());
  summary.skipped = summary.total - static_cast<std::int64_t>(pending.size());

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::mutex mutex;  // guards store, summary and progress

  // Rate and ETA in trials (a pair task counts 2) per second of this run's wall time.
  auto make_progress = [&] {
    Progress p;
    p.total = summary.total;
    p.run = summary.run;
    p.done = summary.skipped + summary.run;
    p.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    p.rate_per_s = p.elapsed_s > 0.0 ? static_cast<double>(p.run) / p.elapsed_s : 0.0;
    p.eta_s = p.rate_per_s > 0.0 ? static_cast<double>(p.total - p.done) / p.rate_per_s : 0.0;
    return p;
  };

  auto run_task = [&](std::size_t k) {
    const std::vector<TrialRecord> records = internal::RunTask(tasks[k], run_trial, run_pair);
    std::lock_guard<std::mutex> lock(mutex);
    const std::int64_t added = records.size() == 1 ? (store.Insert(sweep_id, records[0]) ? 1 : 0)
                                                   : store.InsertBatch(sweep_id, records);
    summary.run += added;
    if (tasks[k].is_pair()) summary.run_in_pairs += added;
    if (progress != nullptr) progress->OnProgress(make_progress());
  };

  // TBB schedules the tasks on at most `jobs` threads (the arena; the calling thread is one of
  // them). Each task is one unit of the range (a trial or a pair runs for seconds, so stealing
  // costs nothing); the first exception cancels the tasks not yet started and is rethrown here
  // once the running ones have finished (and stored their rows).
  std::exception_ptr first_error;
  const int threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(jobs), std::max<std::size_t>(tasks.size(), 1)));
  if (threads == 1) {
    try {
      for (std::size_t k = 0; k < tasks.size(); ++k) run_task(k);
    } catch (...) {
      first_error = std::current_exception();
    }
  } else {
    tbb::task_arena arena(threads);
    try {
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, tasks.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
              for (std::size_t k = range.begin(); k != range.end(); ++k) run_task(k);
            },
            tbb::simple_partitioner());
      });
    } catch (...) {
      first_error = std::current_exception();
    }
  }
  if (progress != nullptr) progress->OnFinish(make_progress());
  if (first_error) std::rethrow_exception(first_error);
  return summary;
}

RunSummary RunSweep(ResultsStore& store, std::int64_t sweep_id, const std::vector<TrialSpec>& specs,
                    const TrialFunction& run_trial, int jobs, ProgressSink* progress) {
  return RunSweep(store, sweep_id, specs, run_trial, PairFunction{}, jobs, progress);
}

std::string FormatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", s);
  }
  return buf;
}

std::string FormatProgress(const Progress& p, int bar_width) {
  const double fraction =
      p.total > 0 ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
  std::ostringstream out;
  if (bar_width > 0) {
    const int filled =
        std::min(bar_width, static_cast<int>(std::floor(fraction * bar_width + 1e-9)));
    out << '[' << std::string(static_cast<std::size_t>(filled), '#')
        << std::string(static_cast<std::size_t>(bar_width - filled), ' ') << "] ";
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%lld/%lld %5.1f%%  %.1f trials/s", static_cast<long long>(p.done),
                static_cast<long long>(p.total), 100.0 * fraction, p.rate_per_s);
  out << buf;
  if (p.done < p.total) {
    out << "  ETA " << (p.rate_per_s > 0.0 ? FormatDuration(p.eta_s) : std::string("?"));
  } else {
    out << "  done in " << FormatDuration(p.elapsed_s);
  }
  return out.str();
}

}  // namespace vsg::analysis
