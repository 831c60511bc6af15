// The command line's progress printers (cli/terminal_progress.h): what a user sees in a log
// file (plain lines, rate-limited) and on a terminal (one line redrawn in place).
#include "cli/terminal_progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

namespace vsg::cli {
namespace {

using ::testing::HasSubstr;

TEST(TerminalProgressTest, PlainLinesAreRateLimitedAndTheLastOneIsAlwaysPrinted) {
  std::ostringstream out;
  TerminalProgress printer(out, /*is_tty=*/false, /*line_interval_s=*/5.0);
  analysis::Progress p;
  p.total = 10;
  for (int k = 1; k <= 10; ++k) {
    p.done = p.run = k;
    p.elapsed_s = 1.0 * k;  // one trial per second: lines at 1 s and 6 s
    p.rate_per_s = 1.0;
    p.eta_s = 10.0 - k;
    printer.OnProgress(p);
  }
  printer.OnFinish(p);
  EXPECT_EQ(out.str(),
            "1/10  10.0%  1.0 trials/s  ETA 9s\n"
            "6/10  60.0%  1.0 trials/s  ETA 4s\n"
            "10/10 100.0%  1.0 trials/s  done in 10s\n");
  std::ostringstream tty;
  TerminalProgress bar(tty, /*is_tty=*/true);
  bar.OnFinish(p);
  EXPECT_EQ(tty.str().front(), '\r');
  EXPECT_THAT(tty.str(), HasSubstr("] 10/10 100.0%"));
  EXPECT_EQ(tty.str().back(), '\n');
}

TEST(TerminalProgressTest, TheSearchPrintsEveryEvaluationAndRateLimitsTheRest) {
  std::ostringstream out;
  TerminalSearchProgress printer(out, /*is_tty=*/false, /*line_interval_s=*/10.0);
  analysis::SearchProgress p;
  p.max_evaluations = 40;
  p.budget_s = 600.0;
  for (int k = 1; k <= 3; ++k) {
    p.evaluations = k;
    p.elapsed_s = 4.0 * k;  // lines at 4 s (the first) only; 8 s and 12 s are within 10 s
    printer.OnProgress(p);
  }
  analysis::DesignEvaluation e;
  e.index = 2;
  e.status = "measured";
  e.adaptive_area_m2 = 14e-4;
  e.non_adaptive_area_m2 = 9e-4;
  e.trials_run = 25;
  e.wall_time_s = 61.2;
  printer.OnEvaluation(e, p);
  printer.OnFinish(p);
  const std::string text = out.str();
  EXPECT_EQ(text.substr(0, text.find('\n')), analysis::FormatSearchProgress([] {
              analysis::SearchProgress first;
              first.max_evaluations = 40;
              first.budget_s = 600.0;
              first.evaluations = 1;
              first.elapsed_s = 4.0;
              return first;
            }()));
  EXPECT_THAT(text,
              HasSubstr("\n#2 measured: adaptive 14.0 cm2, non-adaptive 9.0 cm2, 25 trials, 61 s\n"));
  EXPECT_EQ(text.substr(text.rfind('\n', text.size() - 2) + 1),
            analysis::FormatSearchProgress(p) + "\n");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

TEST(TerminalProgressTest, AFileIsNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(IsTerminal(f));
  std::fclose(f);
}

}  // namespace
}  // namespace vsg::cli
