#pragma once
/// @file
/// The terminal side of long work: the sweep's and the tolerance search's progress printed to
/// a stream, one line redrawn in place on a terminal, plain rate-limited lines otherwise (a log
/// file, CI). analysis reports the progress (analysis::ProgressSink, SearchProgressSink) and
/// formats it (FormatProgress, FormatSearchProgress); printing it is the command line's.

#include <cstdio>
#include <ostream>

#include "analysis/runner.h"
#include "analysis/tolerance_design.h"

namespace vsg::cli {

/// Whether `stream` is a terminal.
[[nodiscard]] bool IsTerminal(std::FILE* stream);

/// A sweep's progress: on a terminal one bar redrawn with a carriage return at most every
/// 0.1 s; otherwise a plain line at most every line_interval_s seconds, plus the final line.
class TerminalProgress : public analysis::ProgressSink {
 public:
  /// @param is_tty use IsTerminal(stderr) for the real stream
  TerminalProgress(std::ostream& out, bool is_tty, double line_interval_s = 5.0);
  void OnProgress(const analysis::Progress& progress) override;
  void OnFinish(const analysis::Progress& progress) override;

 private:
  std::ostream& out_;
  bool tty_;
  double line_interval_s_;
  double last_line_s_ = -1.0;
};

/// The tolerance search's progress like TerminalProgress (at most every 0.2 s on a terminal),
/// and one line per finished evaluation either way.
class TerminalSearchProgress : public analysis::SearchProgressSink {
 public:
  TerminalSearchProgress(std::ostream& out, bool is_tty, double line_interval_s = 10.0);
  void OnProgress(const analysis::SearchProgress& progress) override;
  void OnEvaluation(const analysis::DesignEvaluation& evaluation,
                    const analysis::SearchProgress& progress) override;
  void OnFinish(const analysis::SearchProgress& progress) override;

 private:
  std::ostream& out_;
  bool tty_;
  double line_interval_s_;
  double last_line_s_{-1.0};
};

}  // namespace vsg::cli
