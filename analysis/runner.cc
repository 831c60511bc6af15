#include "analysis/runner.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace vsg::analysis {

RunSummary RunSweep(ResultsStore& store, std::int64_t sweep_id, const std::vector<TrialSpec>& specs,
                    const std::function<TrialRecord(const TrialSpec&)>& run_trial, int jobs,
                    ProgressSink* progress) {
  if (jobs < 1) {
    throw std::invalid_argument("sweep: jobs = " + std::to_string(jobs) + ", must be >= 1");
  }
  const std::vector<TrialSpec> pending = store.Pending(sweep_id, specs);
  RunSummary summary;
  summary.total = static_cast<std::int64_t>(specs.size());
  summary.skipped = summary.total - static_cast<std::int64_t>(pending.size());

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::mutex mutex;  // guards store, summary, progress and first_error
  std::exception_ptr first_error;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};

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

  auto worker = [&] {
    while (!stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      try {
        TrialRecord record = run_trial(pending[k]);
        if (!(record.spec == pending[k])) {
          throw std::invalid_argument(
              "sweep: the trial function returned a record for another trial (asked for cell " +
              std::to_string(pending[k].cell_index) + ", trial " +
              std::to_string(pending[k].trial_index) + ", " +
              std::string(ToString(pending[k].controller)) + ")");
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (store.Insert(sweep_id, record)) ++summary.run;
        if (progress != nullptr) progress->OnProgress(make_progress());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        stop.store(true);
      }
    }
  };

  const int threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(jobs), std::max<std::size_t>(pending.size(), 1)));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (progress != nullptr) progress->OnFinish(make_progress());
  if (first_error) std::rethrow_exception(first_error);
  return summary;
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

TerminalProgress::TerminalProgress(std::ostream& out, bool is_tty, double line_interval_s)
    : out_(out), tty_(is_tty), line_interval_s_(line_interval_s) {}

void TerminalProgress::OnProgress(const Progress& p) {
  const double interval = tty_ ? 0.1 : line_interval_s_;
  if (last_line_s_ >= 0.0 && p.elapsed_s - last_line_s_ < interval) return;
  last_line_s_ = p.elapsed_s;
  if (tty_) {
    out_ << '\r' << FormatProgress(p, 30) << "\x1b[K" << std::flush;
  } else {
    out_ << FormatProgress(p, 0) << '\n' << std::flush;
  }
}

void TerminalProgress::OnFinish(const Progress& p) {
  if (tty_) {
    out_ << '\r' << FormatProgress(p, 30) << "\x1b[K\n" << std::flush;
  } else {
    out_ << FormatProgress(p, 0) << '\n' << std::flush;
  }
}

bool TerminalProgress::IsTerminal(std::FILE* stream) { return isatty(fileno(stream)) == 1; }

}  // namespace vsg::analysis
