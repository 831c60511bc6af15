#include "cli/terminal_progress.h"

#include <unistd.h>

namespace vsg::cli {

bool IsTerminal(std::FILE* stream) { return isatty(fileno(stream)) == 1; }

TerminalProgress::TerminalProgress(std::ostream& out, bool is_tty, double line_interval_s)
    : out_(out), tty_(is_tty), line_interval_s_(line_interval_s) {}

void TerminalProgress::OnProgress(const analysis::Progress& p) {
  const double interval = tty_ ? 0.1 : line_interval_s_;
  if (last_line_s_ >= 0.0 && p.elapsed_s - last_line_s_ < interval) return;
  last_line_s_ = p.elapsed_s;
  if (tty_) {
    out_ << '\r' << analysis::FormatProgress(p, 30) << "\x1b[K" << std::flush;
  } else {
    out_ << analysis::FormatProgress(p, 0) << '\n' << std::flush;
  }
}

void TerminalProgress::OnFinish(const analysis::Progress& p) {
  out_ << (tty_ ? "\r" : "") << analysis::FormatProgress(p, tty_ ? 30 : 0)
       << (tty_ ? "\x1b[K\n" : "\n") << std::flush;
}

TerminalSearchProgress::TerminalSearchProgress(std::ostream& out, bool is_tty,
                                               double line_interval_s)
    : out_(out), tty_(is_tty), line_interval_s_(line_interval_s) {}

void TerminalSearchProgress::OnProgress(const analysis::SearchProgress& p) {
  const double interval = tty_ ? 0.2 : line_interval_s_;
  if (last_line_s_ >= 0.0 && p.elapsed_s - last_line_s_ < interval) return;
  last_line_s_ = p.elapsed_s;
  out_ << (tty_ ? "\r" : "") << analysis::FormatSearchProgress(p) << (tty_ ? "\x1b[K" : "\n")
       << std::flush;
}

void TerminalSearchProgress::OnEvaluation(const analysis::DesignEvaluation& e,
                                          const analysis::SearchProgress& p) {
  char b[200];
  std::snprintf(b, sizeof b, "#%d %s: adaptive %.1f cm2, non-adaptive %.1f cm2, %d trials, %.0f s",
                e.index, e.status.c_str(), 1e4 * e.adaptive_area_m2, 1e4 * e.non_adaptive_area_m2,
                e.trials_run, e.wall_time_s);
  out_ << (tty_ ? "\r" : "") << b << (tty_ ? "\x1b[K\n" : "\n");
  if (!e.message.empty()) out_ << "    " << e.message << "\n";
  out_ << std::flush;
  last_line_s_ = p.elapsed_s;
}

void TerminalSearchProgress::OnFinish(const analysis::SearchProgress& p) {
  out_ << (tty_ ? "\r" : "") << analysis::FormatSearchProgress(p) << (tty_ ? "\x1b[K\n" : "\n")
       << std::flush;
}

}  // namespace vsg::cli
