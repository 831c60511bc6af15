#include "analysis/coverage.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <barrier>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "analysis/metrics.h"
#include "analysis_test_util.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

SweepInfo Sweep(int refine_levels) {
  SweepInfo info;
  info.plan_sha256 = test::kPlanHash;
  info.grid.range_x_m = info.grid.range_y_m = 0.06;
  info.grid.step_m = 0.005;  // 25 x 25
  info.grid.trials_per_cell = 2;
  info.grid.refine_levels = refine_levels;
  info.software_version = "0.1.0-test";
  return info;
}

std::int64_t NewSweep(const std::filesystem::path& file, const SweepInfo& info) {
  ResultsStore store(file);
  return store.CreateSweep(info);
}

// Ranks as threads: a shared barrier and a shared flag stand in for MPI.
struct ThreadWorld {
  explicit ThreadWorld(int n) : size(n), barrier(n) {}
  int size;
  std::barrier<> barrier;
  std::atomic<int> any{0};
  std::atomic<std::int64_t> bcast{0};
};

class ThreadCluster final : public Cluster {
 public:
  ThreadCluster(ThreadWorld& world, int rank) : world_(world), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return world_.size; }
  void Barrier() override { world_.barrier.arrive_and_wait(); }
  std::int64_t Broadcast(std::int64_t value) override {
    if (rank_ == 0) world_.bcast = value;
    world_.barrier.arrive_and_wait();
    const std::int64_t v = world_.bcast;
    world_.barrier.arrive_and_wait();
    return v;
  }
  bool AnyTrue(bool value) override {
    if (value) world_.any = 1;
    world_.barrier.arrive_and_wait();
    const bool v = world_.any != 0;
    world_.barrier.arrive_and_wait();
    if (rank_ == 0) world_.any = 0;
    world_.barrier.arrive_and_wait();
    return v;
  }

 private:
  ThreadWorld& world_;
  int rank_;
};

TEST(CoverageTest, DenseRunStoresEveryTrialAndResumeAddsNothing) {
  test::TempDir dir("dense");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = Sweep(0);
  const std::int64_t id = NewSweep(file, info);
  const CoverageRunSummary s = RunCoverage(file, id, test::FakeTrial, 2);
  const auto expected = static_cast<std::int64_t>(EnumerateTrials(info.plan_sha256, info.grid).size());
  EXPECT_EQ(s.run, expected);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_EQ(s.rounds, 1);
  EXPECT_EQ(s.total_in_store, expected);
  const CoverageRunSummary again = RunCoverage(file, id, test::FakeTrial, 2);
  EXPECT_EQ(again.run, 0);
  EXPECT_EQ(again.rounds, 0);
  EXPECT_EQ(again.skipped, expected);
}

TEST(CoverageTest, RefinedRunAndResumeAfterAFailureAgreeWithAnUninterruptedRun) {
  test::TempDir dir("refined");
  const SweepInfo info = Sweep(2);
  const auto whole = dir.path() / "whole.sqlite";
  const std::int64_t id_whole = NewSweep(whole, info);
  const CoverageRunSummary s = RunCoverage(whole, id_whole, test::FakeTrial, 2);
  EXPECT_EQ(s.rounds, 3);  // coarse pass and two levels
  // A run that throws after 60 trials, then a resume.
  const auto broken = dir.path() / "broken.sqlite";
  const std::int64_t id_broken = NewSweep(broken, info);
  std::atomic<int> calls{0};
  auto failing = [&](const TrialSpec& spec) {
    if (calls.fetch_add(1) >= 60) throw std::runtime_error("trial crashed");
    return test::FakeTrial(spec);
  };
  EXPECT_THROW((void)RunCoverage(broken, id_broken, failing, 1), std::runtime_error);
  EXPECT_EQ(ResultsStore(broken).CountTrials(id_broken), 60);
  const CoverageRunSummary resumed = RunCoverage(broken, id_broken, test::FakeTrial, 2);
  EXPECT_EQ(resumed.skipped, 60);
  const std::vector<TrialRecord> a = ResultsStore(whole).LoadTrials(id_whole);
  const std::vector<TrialRecord> b = ResultsStore(broken).LoadTrials(id_broken);
  EXPECT_EQ(a, b);
  EXPECT_LT(a.size(), EnumerateTrials(info.plan_sha256, info.grid).size());
}

TEST(CoverageTest, RanksSplitTheTrialsAndGiveTheLocalResult) {
  test::TempDir dir("ranks");
  for (int levels : {0, 2}) {
    const SweepInfo info = Sweep(levels);
    const auto local = dir.path() / ("local" + std::to_string(levels) + ".sqlite");
    const auto dist = dir.path() / ("dist" + std::to_string(levels) + ".sqlite");
    const std::int64_t id_local = NewSweep(local, info);
    const std::int64_t id_dist = NewSweep(dist, info);
    (void)RunCoverage(local, id_local, test::FakeTrial, 1);
    ThreadWorld world(3);
    std::vector<std::int64_t> run(3);
    std::atomic<int> trials_seen[3] = {0, 0, 0};
    std::vector<std::thread> ranks;
    for (int r = 0; r < 3; ++r) {
      ranks.emplace_back([&, r] {
        ThreadCluster cluster(world, r);
        auto trial = [&, r](const TrialSpec& spec) {
          ++trials_seen[r];
          return test::FakeTrial(spec);
        };
        run[static_cast<std::size_t>(r)] = RunCoverage(dist, id_dist, trial, 1, nullptr,
                                                       &cluster).run;
      });
    }
    for (auto& t : ranks) t.join();
    const std::vector<TrialRecord> a = ResultsStore(local).LoadTrials(id_local);
    const std::vector<TrialRecord> b = ResultsStore(dist).LoadTrials(id_dist);
    EXPECT_EQ(a, b) << "levels " << levels;
    EXPECT_EQ(run[0], static_cast<std::int64_t>(b.size()));  // rank 0 counts every rank's rows
    for (int r = 0; r < 3; ++r) EXPECT_GT(trials_seen[r].load(), 0) << "rank " << r;
    EXPECT_EQ(trials_seen[0] + trials_seen[1] + trials_seen[2], static_cast<int>(b.size()));
    EXPECT_TRUE(std::filesystem::exists(dist));
    EXPECT_FALSE(std::filesystem::exists(RankStorePath(dist, 1)));  // merged and removed
  }
}

// The pair form (both controllers of a key in one call): locally and over 3 ranks it stores
// exactly the per-trial records, and ranks never split a pair (every call is a pair call).
TEST(CoverageTest, PairFormLocallyAndOverRanksGivesThePerTrialRecords) {
  test::TempDir dir("pair_ranks");
  for (int levels : {0, 2}) {
    const SweepInfo info = Sweep(levels);
    const std::string tag = std::to_string(levels);
    const auto single = dir.path() / ("single" + tag + ".sqlite");
    const auto local = dir.path() / ("local" + tag + ".sqlite");
    const auto dist = dir.path() / ("dist" + tag + ".sqlite");
    const std::int64_t id_single = NewSweep(single, info);
    const std::int64_t id_local = NewSweep(local, info);
    const std::int64_t id_dist = NewSweep(dist, info);
    (void)RunCoverage(single, id_single, test::FakeTrial, 1);
    std::atomic<int> local_pairs{0};
    std::atomic<int> singles{0};
    auto count_single = [&](const TrialSpec& s) {
      ++singles;
      return test::FakeTrial(s);
    };
    const CoverageRunSummary ls = RunCoverage(
        local, id_local, count_single,
        [&](const TrialSpec& s) {
          ++local_pairs;
          return test::FakePair(s);
        },
        2);
    EXPECT_EQ(ls.rounds, levels == 0 ? 1 : 3);
    ThreadWorld world(3);
    std::atomic<int> pairs_seen[3] = {0, 0, 0};
    std::vector<std::int64_t> run(3);
    std::vector<std::thread> ranks;
    for (int r = 0; r < 3; ++r) {
      ranks.emplace_back([&, r] {
        ThreadCluster cluster(world, r);
        auto pair = [&, r](const TrialSpec& spec) {
          ++pairs_seen[r];
          return test::FakePair(spec);
        };
        run[static_cast<std::size_t>(r)] =
            RunCoverage(dist, id_dist, count_single, pair, 1, nullptr, &cluster).run;
      });
    }
    for (auto& t : ranks) t.join();
    const std::vector<TrialRecord> a = ResultsStore(single).LoadTrials(id_single);
    const std::vector<TrialRecord> b = ResultsStore(local).LoadTrials(id_local);
    const std::vector<TrialRecord> c = ResultsStore(dist).LoadTrials(id_dist);
    EXPECT_EQ(a, b) << "levels " << levels;
    EXPECT_EQ(a, c) << "levels " << levels;
    EXPECT_EQ(singles.load(), 0);
    EXPECT_EQ(2 * local_pairs.load(), static_cast<int>(a.size()));
    EXPECT_EQ(2 * (pairs_seen[0] + pairs_seen[1] + pairs_seen[2]), static_cast<int>(a.size()));
    for (int r = 0; r < 3; ++r) EXPECT_GT(pairs_seen[r].load(), 0) << "rank " << r;
    EXPECT_EQ(run[0], static_cast<std::int64_t>(c.size()));
    EXPECT_FALSE(std::filesystem::exists(RankStorePath(dist, 2)));
  }
}

// A refined pair run that throws after some pairs, resumed: whole pairs only, and the result of
// an uninterrupted run.
TEST(CoverageTest, RefinedPairRunInterruptedAndResumedAgreesWithAnUninterruptedRun) {
  test::TempDir dir("pair_refined");
  const SweepInfo info = Sweep(2);
  const auto whole = dir.path() / "whole.sqlite";
  const std::int64_t id_whole = NewSweep(whole, info);
  (void)RunCoverage(whole, id_whole, test::FakeTrial, test::FakePair, 2);
  const auto broken = dir.path() / "broken.sqlite";
  const std::int64_t id_broken = NewSweep(broken, info);
  std::atomic<int> calls{0};
  auto failing = [&](const TrialSpec& spec) {
    if (calls.fetch_add(1) >= 30) throw std::runtime_error("trial crashed");
    return test::FakePair(spec);
  };
  EXPECT_THROW((void)RunCoverage(broken, id_broken, test::FakeTrial, failing, 1),
               std::runtime_error);
  EXPECT_EQ(ResultsStore(broken).CountTrials(id_broken), 60);
  const CoverageRunSummary resumed =
      RunCoverage(broken, id_broken, test::FakeTrial, test::FakePair, 2);
  EXPECT_EQ(resumed.skipped, 60);
  EXPECT_EQ(ResultsStore(whole).LoadTrials(id_whole), ResultsStore(broken).LoadTrials(id_broken));
}

TEST(CoverageTest, LeftoverRankStoresAreMergedOnResume) {
  test::TempDir dir("leftover");
  const SweepInfo info = Sweep(0);
  const auto file = dir.path() / "s.sqlite";
  const std::int64_t id = NewSweep(file, info);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  {
    ResultsStore left(RankStorePath(file, 4));
    const std::int64_t lid = left.CreateSweep(info);
    for (int k = 0; k < 10; ++k) ASSERT_TRUE(left.Insert(lid, test::FakeTrial(specs[k])));
  }
  ThreadWorld world(2);
  std::atomic<int> ran{0};
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r) {
    ranks.emplace_back([&, r] {
      ThreadCluster cluster(world, r);
      (void)RunCoverage(
          file, id,
          [&](const TrialSpec& s) {
            ++ran;
            return test::FakeTrial(s);
          },
          1, nullptr, &cluster);
    });
  }
  for (auto& t : ranks) t.join();
  EXPECT_EQ(ran.load(), static_cast<int>(specs.size()) - 10);
  EXPECT_EQ(ResultsStore(file).CountTrials(id), static_cast<std::int64_t>(specs.size()));
  EXPECT_FALSE(std::filesystem::exists(RankStorePath(file, 4)));
}

TEST(CoverageTest, TimeSeriesTrialIsTheFarthestAdaptiveOnlySuccess) {
  const SweepInfo info = Sweep(0);
  std::vector<TrialRecord> records;
  for (const TrialSpec& s : EnumerateTrials(info.plan_sha256, info.grid)) {
    records.push_back(test::FakeTrial(s));
  }
  const TrialSpec chosen = ChooseTimeSeriesTrial(info, records);
  EXPECT_EQ(chosen.controller, Controller::kAdaptive);
  const double e = std::hypot(chosen.trial.error_x_m, chosen.trial.error_y_m);
  // FakeTrial: adaptive succeeds inside 40 ± 4 mm, non-adaptive inside 20 ± 4 mm; the farthest
  // 5 mm grid point inside 44 mm that succeeded is between 36 and 44 mm.
  EXPECT_GE(e, 0.036);
  EXPECT_LT(e, 0.044);
  for (const TrialRecord& r : records) {
    if (r.spec.cell_index == chosen.cell_index && r.spec.trial_index == chosen.trial_index) {
      EXPECT_EQ(r.success, r.spec.controller == Controller::kAdaptive);
    }
    if (r.spec.controller == Controller::kAdaptive && r.success) {
      EXPECT_LE(std::hypot(r.spec.trial.error_x_m, r.spec.trial.error_y_m), e + 1e-12);
    }
  }
  // Without an adaptive-only success: the zero-error adaptive trial 0.
  for (TrialRecord& r : records) {
    r.success = false;
    r.outcome = "no_grasp";
  }
  const TrialSpec fallback = ChooseTimeSeriesTrial(info, records);
  EXPECT_EQ(fallback.trial.error_x_m, 0.0);
  EXPECT_EQ(fallback.trial.error_y_m, 0.0);
  EXPECT_EQ(fallback.trial_index, 0);
  EXPECT_EQ(fallback.controller, Controller::kAdaptive);
}

TEST(CoverageTest, RejectsBadJobsAndMissingSweep) {
  test::TempDir dir("bad");
  const auto file = dir.path() / "s.sqlite";
  const std::int64_t id = NewSweep(file, Sweep(0));
  try {
    (void)RunCoverage(file, id, test::FakeTrial, 0);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("jobs = 0, must be >= 1"));
  }
  EXPECT_THROW((void)RunCoverage(file, id + 1, test::FakeTrial, 1), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::analysis
