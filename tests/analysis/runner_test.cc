#include "analysis/runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "analysis_test_util.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

SweepInfo Sweep(int trials_per_cell) {
  SweepInfo info;
  info.plan_sha256 = test::kPlanHash;
  info.grid.range_x_m = info.grid.range_y_m = 0.01;
  info.grid.step_m = 0.005;
  info.grid.trials_per_cell = trials_per_cell;
  info.software_version = "0.1.0-test";
  return info;
}

class CountingSink : public ProgressSink {
 public:
  void OnProgress(const Progress& p) override {
    EXPECT_GE(p.done, last_done);
    last_done = p.done;
    ++calls;
    last = p;
  }
  void OnFinish(const Progress& p) override {
    ++finishes;
    last = p;
  }
  std::int64_t last_done = 0;
  int calls = 0;
  int finishes = 0;
  Progress last;
};

TEST(RunnerTest, ThreadsAndSingleThreadStoreIdenticalRecords) {
  test::TempDir dir("threads");
  const SweepInfo info = Sweep(4);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore one(dir.path() / "one.sqlite");
  ResultsStore four(dir.path() / "four.sqlite");
  const std::int64_t id1 = one.CreateSweep(info);
  const std::int64_t id4 = four.CreateSweep(info);
  CountingSink sink;
  const RunSummary s1 = RunSweep(one, id1, specs, test::FakeTrial, 1, &sink);
  const RunSummary s4 = RunSweep(four, id4, specs, test::FakeTrial, 4);
  EXPECT_EQ(s1.run, static_cast<std::int64_t>(specs.size()));
  EXPECT_EQ(s4.run, static_cast<std::int64_t>(specs.size()));
  EXPECT_EQ(sink.calls, static_cast<int>(specs.size()));
  EXPECT_EQ(sink.finishes, 1);
  EXPECT_EQ(sink.last.done, sink.last.total);
  const auto r1 = one.LoadTrials(id1);
  const auto r4 = four.LoadTrials(id4);
  ASSERT_EQ(r1.size(), specs.size());
  EXPECT_EQ(r1, r4);
  // Nothing left: a second run is a no-op resume.
  const RunSummary again = RunSweep(four, id4, specs, test::FakeTrial, 2);
  EXPECT_EQ(again.run, 0);
  EXPECT_EQ(again.skipped, static_cast<std::int64_t>(specs.size()));
}

TEST(RunnerTest, FailingTrialKeepsFinishedRecordsAndResumeCompletes) {
  test::TempDir dir("failing");
  const SweepInfo info = Sweep(2);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore store(dir.path() / "s.sqlite");
  const std::int64_t id = store.CreateSweep(info);
  auto flaky = [&](const TrialSpec& s) {
    if (s.cell_index == 12 && s.trial_index == 1) throw std::runtime_error("simulator crashed");
    return test::FakeTrial(s);
  };
  try {
    (void)RunSweep(store, id, specs, flaky, 2);
    ADD_FAILURE() << "the error was swallowed";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "simulator crashed");
  }
  const std::int64_t kept = store.CountTrials(id);
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, static_cast<std::int64_t>(specs.size()));
  const RunSummary rest = RunSweep(store, id, specs, test::FakeTrial, 2);
  EXPECT_EQ(rest.skipped, kept);
  EXPECT_EQ(rest.skipped + rest.run, static_cast<std::int64_t>(specs.size()));
  EXPECT_EQ(store.CountTrials(id), static_cast<std::int64_t>(specs.size()));
}

TEST(RunnerTest, RejectsBadJobsAndWrongRecords) {
  test::TempDir dir("wrong");
  const SweepInfo info = Sweep(1);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore store(dir.path() / "s.sqlite");
  const std::int64_t id = store.CreateSweep(info);
  try {
    (void)RunSweep(store, id, specs, test::FakeTrial, 0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("jobs = 0, must be >= 1"));
  }
  auto wrong = [](const TrialSpec& s) {
    TrialSpec other = s;
    other.seed += 1;
    return test::FakeTrial(other);
  };
  try {
    (void)RunSweep(store, id, specs, wrong, 1);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("returned a record for another trial (asked for cell 0"));
  }
  EXPECT_EQ(store.CountTrials(id), 0);
}

// A sweep in a child process killed with SIGKILL mid-way, then resumed here: every trial is
// stored exactly once.
TEST(RunnerTest, ResumeAfterSigkillLosesAndDuplicatesNothing) {
  test::TempDir dir("sigkill");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = Sweep(8);  // 25 cells × 8 trials × 2 controllers = 400 trials
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  std::int64_t id = 0;
  {
    ResultsStore store(file);
    id = store.CreateSweep(info);
  }
  auto slow = [](const TrialSpec& s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    return test::FakeTrial(s);
  };
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ResultsStore store(file);
      (void)RunSweep(store, id, specs, slow, 2);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  // Wait until the child has stored a good part of the sweep, then kill it.
  ResultsStore watcher(file);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (watcher.CountTrials(id) < 60 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
  EXPECT_EQ(WTERMSIG(status), SIGKILL);

  ResultsStore store(file);
  const std::int64_t before = store.CountTrials(id);
  EXPECT_GE(before, 60);
  EXPECT_LT(before, static_cast<std::int64_t>(specs.size()));
  const RunSummary resumed = RunSweep(store, id, specs, test::FakeTrial, 2);
  EXPECT_EQ(resumed.skipped, before);
  EXPECT_EQ(resumed.run, static_cast<std::int64_t>(specs.size()) - before);

  const std::vector<TrialRecord> rows = store.LoadTrials(id);
  ASSERT_EQ(rows.size(), specs.size());
  std::set<std::tuple<int, int, Controller>> keys;
  for (const TrialRecord& r : rows) {
    EXPECT_TRUE(keys.emplace(r.spec.cell_index, r.spec.trial_index, r.spec.controller).second)
        << "duplicate row: cell " << r.spec.cell_index << " trial " << r.spec.trial_index;
    EXPECT_EQ(r, test::FakeTrial(r.spec));  // rows written before the kill are intact
  }
  EXPECT_TRUE(store.Pending(id, specs).empty());
}

TEST(RunnerTest, FormatsProgress) {
  Progress p;
  p.done = 1200;
  p.total = 2400;
  p.run = 1000;
  p.elapsed_s = 80.0;
  p.rate_per_s = 12.5;
  p.eta_s = 96.0;
  EXPECT_EQ(FormatProgress(p, 10), "[#####     ] 1200/2400  50.0%  12.5 trials/s  ETA 1m36s");
  EXPECT_EQ(FormatProgress(p, 0), "1200/2400  50.0%  12.5 trials/s  ETA 1m36s");
  p.done = p.total;
  EXPECT_EQ(FormatProgress(p, 4), "[####] 2400/2400 100.0%  12.5 trials/s  done in 1m20s");
  EXPECT_EQ(FormatDuration(3723.0), "1h02m03s");
  EXPECT_EQ(FormatDuration(7.4), "7s");
}

TEST(RunnerTest, TerminalProgressPlainLinesAreRateLimited) {
  std::ostringstream out;
  TerminalProgress printer(out, /*is_tty=*/false, /*line_interval_s=*/5.0);
  Progress p;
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

}  // namespace
}  // namespace vsg::analysis
