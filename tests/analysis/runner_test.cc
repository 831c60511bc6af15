#include "analysis/runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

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
    other.trial.seed += 1;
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

// Creates the sweep `info` in a new store `file`; returns its id.
std::int64_t CreateSweepIn(const std::filesystem::path& file, const SweepInfo& info) {
  ResultsStore store(file);
  return store.CreateSweep(info);
}

// Runs sweep(store) in a child process on the store `file`, polls that store every `poll` until
// it holds `min_rows` trials of sweep `id` (60 s at most), calling watch(rows) at each poll,
// then kills the child with SIGKILL and checks that it died of it.
template <class Sweep, class Watch>
void SweepInChildAndKill(const std::filesystem::path& file, std::int64_t id, Sweep sweep,
                         std::int64_t min_rows, std::chrono::microseconds poll, Watch watch) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ResultsStore store(file);
      sweep(store);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  ResultsStore watcher(file);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::int64_t seen = 0;
  while ((seen = watcher.CountTrials(id)) < min_rows &&
         std::chrono::steady_clock::now() < deadline) {
    watch(seen);
    std::this_thread::sleep_for(poll);
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
}

// Every spec has exactly one stored row, and each row is what the fake trial gives.
void ExpectEveryTrialOnceAndIntact(ResultsStore& store, std::int64_t id,
                                   const std::vector<TrialSpec>& specs) {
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

// A sweep in a child process killed with SIGKILL mid-way, then resumed here: every trial is
// stored exactly once.
TEST(RunnerTest, ResumeAfterSigkillLosesAndDuplicatesNothing) {
  test::TempDir dir("sigkill");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = Sweep(8);  // 25 cells × 8 trials × 2 controllers = 400 trials
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  const std::int64_t id = CreateSweepIn(file, info);
  auto slow = [](const TrialSpec& s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    return test::FakeTrial(s);
  };
  // Killed once the child has stored a good part of the sweep.
  SweepInChildAndKill(
      file, id, [&](ResultsStore& store) { (void)RunSweep(store, id, specs, slow, 2); }, 60,
      std::chrono::milliseconds(2), [](std::int64_t) {});
  if (HasFatalFailure()) return;

  ResultsStore store(file);
  const std::int64_t before = store.CountTrials(id);
  EXPECT_GE(before, 60);
  EXPECT_LT(before, static_cast<std::int64_t>(specs.size()));
  const RunSummary resumed = RunSweep(store, id, specs, test::FakeTrial, 2);
  EXPECT_EQ(resumed.skipped, before);
  EXPECT_EQ(resumed.run, static_cast<std::int64_t>(specs.size()) - before);
  ExpectEveryTrialOnceAndIntact(store, id, specs);
}

// --- Pair tasks (GroupByTrialKey and the pair form of RunSweep), on synthetic specs with fake
// functions: no simulation.

// Trial key and controller of a spec, for sets of stored rows.
using RowKey = std::tuple<int, int, Controller>;

// Counts the calls of the fake trial and pair functions (thread safe).
struct CountingFakes {
  std::atomic<int> trials{0};
  std::atomic<int> pairs{0};
  TrialFunction trial() {
    return [this](const TrialSpec& s) {
      ++trials;
      return test::FakeTrial(s);
    };
  }
  PairFunction pair() {
    return [this](const TrialSpec& s) {
      ++pairs;
      return test::FakePair(s);
    };
  }
};

TEST(RunnerPairTest, GroupsEveryKeyWithBothControllersIntoOnePairInEnumerationOrder) {
  const SweepInfo info = Sweep(3);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  const std::vector<SweepTask> tasks = GroupByTrialKey(specs);
  ASSERT_EQ(tasks.size(), specs.size() / 2);  // 25 cells x 3 trials
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    ASSERT_TRUE(tasks[k].is_pair()) << "task " << k;
    // EnumerateTrials lists a key's adaptive then non-adaptive spec: task k is specs 2k, 2k+1.
    EXPECT_EQ(tasks[k].specs[0], specs[2 * k]);
    EXPECT_EQ(tasks[k].specs[1], specs[2 * k + 1]);
    EXPECT_EQ(tasks[k].specs[0].controller, Controller::kAdaptive);
    EXPECT_EQ(tasks[k].specs[1].controller, Controller::kNonAdaptive);
    EXPECT_TRUE(SameTrialKey(tasks[k].specs[0], tasks[k].specs[1]));
  }
  EXPECT_TRUE(GroupByTrialKey({}).empty());
}

TEST(RunnerPairTest, KeysWithOneControllerPendingAreSingleTasksInPlace) {
  const SweepInfo info = Sweep(1);
  std::vector<TrialSpec> all = EnumerateTrials(info.plan_sha256, info.grid);
  // Keys 0..3 (cells 0..3, trial 0): key 1 lacks its adaptive spec, key 2 its non-adaptive
  // spec, key 3 lists the non-adaptive spec first; key 0 is complete.
  std::vector<TrialSpec> pending{all[0], all[1], all[3], all[4], all[7], all[6]};
  const std::vector<SweepTask> tasks = GroupByTrialKey(pending);
  ASSERT_EQ(tasks.size(), 4u);
  EXPECT_TRUE(tasks[0].is_pair());
  EXPECT_EQ(tasks[0].specs, (std::vector<TrialSpec>{all[0], all[1]}));
  EXPECT_EQ(tasks[1].specs, std::vector<TrialSpec>{all[3]});
  EXPECT_EQ(tasks[2].specs, std::vector<TrialSpec>{all[4]});
  ASSERT_TRUE(tasks[3].is_pair());  // at the place of its first spec, adaptive first
  EXPECT_EQ(tasks[3].specs, (std::vector<TrialSpec>{all[6], all[7]}));

  // Same errors and seed but another cell or trial index is another key: no pair.
  TrialSpec other_cell = all[1];
  other_cell.cell_index += 100;
  TrialSpec other_trial = all[1];
  other_trial.trial_index += 1;
  for (const TrialSpec& twin : {other_cell, other_trial}) {
    EXPECT_FALSE(SameTrialKey(all[0], twin));
    const std::vector<SweepTask> t = GroupByTrialKey({all[0], twin});
    ASSERT_EQ(t.size(), 2u);
    EXPECT_FALSE(t[0].is_pair());
    EXPECT_FALSE(t[1].is_pair());
  }
  // A repeated spec: the first of each controller pair up, the repeat is a task of its own.
  const std::vector<SweepTask> rep = GroupByTrialKey({all[0], all[0], all[1]});
  ASSERT_EQ(rep.size(), 2u);
  EXPECT_EQ(rep[0].specs, (std::vector<TrialSpec>{all[0], all[1]}));
  EXPECT_EQ(rep[1].specs, std::vector<TrialSpec>{all[0]});
}

TEST(RunnerPairTest, RandomSubsetsEveryPendingSpecIsInExactlyOneTask) {
  const SweepInfo info = Sweep(2);
  const std::vector<TrialSpec> all = EnumerateTrials(info.plan_sha256, info.grid);
  std::mt19937_64 engine(20261215);
  for (int round = 0; round < 50; ++round) {
    std::vector<TrialSpec> pending;
    for (const TrialSpec& s : all) {
      if (std::uniform_real_distribution<double>(0.0, 1.0)(engine) < 0.7) pending.push_back(s);
    }
    std::shuffle(pending.begin(), pending.end(), engine);
    const std::vector<SweepTask> tasks = GroupByTrialKey(pending);
    std::multiset<RowKey> in_tasks;
    std::size_t pairs = 0;
    for (const SweepTask& t : tasks) {
      ASSERT_GE(t.specs.size(), 1u);
      ASSERT_LE(t.specs.size(), 2u);
      if (t.is_pair()) {
        ++pairs;
        EXPECT_EQ(t.specs[0].controller, Controller::kAdaptive);
        EXPECT_EQ(t.specs[1].controller, Controller::kNonAdaptive);
        EXPECT_TRUE(SameTrialKey(t.specs[0], t.specs[1]));
      }
      for (const TrialSpec& s : t.specs) {
        in_tasks.emplace(s.cell_index, s.trial_index, s.controller);
      }
    }
    std::multiset<RowKey> given;
    std::map<std::pair<int, int>, int> per_key;
    for (const TrialSpec& s : pending) {
      given.emplace(s.cell_index, s.trial_index, s.controller);
      ++per_key[{s.cell_index, s.trial_index}];
    }
    EXPECT_EQ(in_tasks, given);
    std::size_t both = 0;
    for (const auto& [key, n] : per_key) both += n == 2 ? 1 : 0;
    EXPECT_EQ(pairs, both) << "round " << round;  // every key with both pending is one pair
    EXPECT_EQ(tasks.size(), per_key.size());
  }
}

TEST(RunnerPairTest, PairFormStoresThePerSpecRecordsWithOneCallPerKey) {
  test::TempDir dir("pairs");
  const SweepInfo info = Sweep(4);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore single(dir.path() / "single.sqlite");
  ResultsStore paired(dir.path() / "paired.sqlite");
  const std::int64_t id_s = single.CreateSweep(info);
  const std::int64_t id_p = paired.CreateSweep(info);
  (void)RunSweep(single, id_s, specs, test::FakeTrial, 1);
  CountingFakes fakes;
  CountingSink sink;
  const RunSummary s = RunSweep(paired, id_p, specs, fakes.trial(), fakes.pair(), 2, &sink);
  EXPECT_EQ(fakes.pairs.load(), static_cast<int>(specs.size() / 2));
  EXPECT_EQ(fakes.trials.load(), 0);
  EXPECT_EQ(s.run, static_cast<std::int64_t>(specs.size()));
  EXPECT_EQ(s.run_in_pairs, s.run);
  // Progress counts trials: one report per pair task, 2 trials each, ending at the total.
  EXPECT_EQ(sink.calls, static_cast<int>(specs.size() / 2));
  EXPECT_EQ(sink.last.run, static_cast<std::int64_t>(specs.size()));
  EXPECT_EQ(sink.last.done, sink.last.total);
  EXPECT_EQ(paired.LoadTrials(id_p), single.LoadTrials(id_s));
}

TEST(RunnerPairTest, ResumingAStoreWithHalfKeysRunsTheMissingControllerAlone) {
  test::TempDir dir("half");
  const SweepInfo info = Sweep(2);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore store(dir.path() / "s.sqlite");
  const std::int64_t id = store.CreateSweep(info);
  // An old (per-spec) run stored the adaptive row of keys 0..9 and the non-adaptive row of
  // keys 10..14 and both rows of keys 15..19.
  for (std::size_t key = 0; key < 20; ++key) {
    if (key < 10 || key >= 15) {
      ASSERT_TRUE(store.Insert(id, test::FakeTrial(specs[2 * key])));
    }
    if (key >= 10) {
      ASSERT_TRUE(store.Insert(id, test::FakeTrial(specs[2 * key + 1])));
    }
  }
  const std::int64_t before = store.CountTrials(id);
  ASSERT_EQ(before, 25);  // 10 + 5 single rows, 5 whole keys
  CountingFakes fakes;
  CountingSink sink;
  const RunSummary s = RunSweep(store, id, specs, fakes.trial(), fakes.pair(), 3, &sink);
  EXPECT_EQ(fakes.trials.load(), 15);  // keys 0..14
  const int keys = static_cast<int>(specs.size() / 2);
  EXPECT_EQ(fakes.pairs.load(), keys - 20);
  EXPECT_EQ(s.skipped, before);
  EXPECT_EQ(s.run, static_cast<std::int64_t>(specs.size()) - before);
  EXPECT_EQ(s.run_in_pairs, 2 * (keys - 20));
  EXPECT_EQ(sink.calls, 15 + keys - 20);
  std::vector<TrialRecord> expected;
  for (const TrialSpec& spec : specs) expected.push_back(test::FakeTrial(spec));
  EXPECT_EQ(store.LoadTrials(id), expected);  // LoadTrials order is EnumerateTrials order
}

TEST(RunnerPairTest, APairWithAWrongRecordStoresNeitherRecord) {
  test::TempDir dir("wrongpair");
  const SweepInfo info = Sweep(1);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore store(dir.path() / "s.sqlite");
  const std::int64_t id = store.CreateSweep(info);
  auto wrong = [](const TrialSpec& s) {
    RecordPair p = test::FakePair(s);
    p.non_adaptive.spec.trial.seed += 1;
    return p;
  };
  try {
    (void)RunSweep(store, id, specs, test::FakeTrial, wrong, 1);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("the pair function returned a record for another trial "
                                    "(asked for cell 0, trial 0, non_adaptive)"));
  }
  EXPECT_EQ(store.CountTrials(id), 0) << "the valid adaptive record of the pair was stored";
}

TEST(RunnerPairTest, FailingPairKeepsWholePairsAndResumeCompletes) {
  test::TempDir dir("failpair");
  const SweepInfo info = Sweep(2);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  ResultsStore store(dir.path() / "s.sqlite");
  const std::int64_t id = store.CreateSweep(info);
  auto flaky = [](const TrialSpec& s) {
    if (s.cell_index == 12 && s.trial_index == 1) throw std::runtime_error("simulator crashed");
    return test::FakePair(s);
  };
  EXPECT_THROW((void)RunSweep(store, id, specs, test::FakeTrial, flaky, 2), std::runtime_error);
  std::map<std::pair<int, int>, int> rows;
  for (const TrialRecord& r : store.LoadTrials(id)) ++rows[{r.spec.cell_index, r.spec.trial_index}];
  EXPECT_FALSE(rows.empty());
  for (const auto& [key, n] : rows) {
    EXPECT_EQ(n, 2) << "half a pair stored: cell " << key.first << " trial " << key.second;
  }
  EXPECT_EQ(rows.count({12, 1}), 0u);
  CountingFakes fakes;
  const RunSummary rest = RunSweep(store, id, specs, fakes.trial(), fakes.pair(), 2);
  EXPECT_EQ(fakes.trials.load(), 0);
  EXPECT_EQ(rest.skipped + rest.run, static_cast<std::int64_t>(specs.size()));
  EXPECT_EQ(store.CountTrials(id), static_cast<std::int64_t>(specs.size()));
}

// A pair sweep in a child process killed with SIGKILL mid-way: the store never holds half of a
// pair (not even for a moment: the watcher never sees an odd row count), and a resume stores
// every trial exactly once.
TEST(RunnerPairTest, SigkillMidPairSweepNeverLeavesHalfAPair) {
  test::TempDir dir("pairkill");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = Sweep(8);  // 200 keys, 400 trials
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  const std::int64_t id = CreateSweepIn(file, info);
  auto slow = [](const TrialSpec& s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(6));
    return test::FakePair(s);
  };
  int odd_counts = 0;
  SweepInChildAndKill(
      file, id,
      [&](ResultsStore& store) { (void)RunSweep(store, id, specs, test::FakeTrial, slow, 2); }, 120,
      std::chrono::microseconds(200),
      [&](std::int64_t seen) {
        if (seen % 2 != 0) ++odd_counts;
      });
  if (HasFatalFailure()) return;
  EXPECT_EQ(odd_counts, 0) << "a reader saw half a pair";

  ResultsStore store(file);
  const std::int64_t before = store.CountTrials(id);
  EXPECT_GE(before, 120);
  EXPECT_LT(before, static_cast<std::int64_t>(specs.size()));
  std::map<std::pair<int, int>, int> rows;
  for (const TrialRecord& r : store.LoadTrials(id)) ++rows[{r.spec.cell_index, r.spec.trial_index}];
  for (const auto& [key, n] : rows) {
    EXPECT_EQ(n, 2) << "half a pair after the kill: cell " << key.first << " trial " << key.second;
  }
  CountingFakes fakes;
  const RunSummary resumed = RunSweep(store, id, specs, fakes.trial(), fakes.pair(), 2);
  EXPECT_EQ(fakes.trials.load(), 0);
  EXPECT_EQ(2 * fakes.pairs.load(), static_cast<int>(specs.size() - before));
  EXPECT_EQ(resumed.skipped, before);
  ExpectEveryTrialOnceAndIntact(store, id, specs);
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

}  // namespace
}  // namespace vsg::analysis
