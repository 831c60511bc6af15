#include "analysis/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "analysis_test_util.h"
#include "tests/expect_throws.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

using vsg::testing::ThrownMessage;

TEST(SweepTest, ControllerNamesRoundTrip) {
  for (Controller c : kBothControllers) EXPECT_EQ(ControllerFromString(ToString(c)), c);
  EXPECT_EQ(ToString(Controller::kAdaptive), "adaptive");
  EXPECT_EQ(ToString(Controller::kNonAdaptive), "non_adaptive");
  EXPECT_THAT(ThrownMessage([] { (void)ControllerFromString("Adaptive"); }),
              HasSubstr("controller 'Adaptive' is unknown, expected adaptive, non_adaptive"));
}

TEST(SweepTest, ValidateNamesFieldAndRule) {
  GridSpec g;
  g.step_m = 0.0;
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }),
              HasSubstr("step_m = 0, must be finite and > 0"));
  g = GridSpec{};
  g.range_x_m = 0.052;
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }),
              HasSubstr("range_x_m = 0.052 m is not a whole multiple of step_m = 0.005"));
  g = GridSpec{};
  g.range_y_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }), HasSubstr("range_y_m = nan, must be finite"));
  g = GridSpec{};
  g.yaw_rad.clear();
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }), HasSubstr("yaw_rad is empty"));
  g = GridSpec{};
  g.yaw_rad = {0.0, 0.1, 0.0};
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }), HasSubstr("yaw_rad[2] = 0 repeats yaw_rad[0]"));
  g = GridSpec{};
  g.trials_per_cell = 0;
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }), HasSubstr("trials_per_cell = 0, must be >= 1"));
  g = GridSpec{};
  g.range_x_m = g.range_y_m = 10.0;
  g.step_m = 0.001;
  EXPECT_THAT(ThrownMessage([&] { g.Validate(); }), HasSubstr("exceed the limit"));
  EXPECT_NO_THROW(GridSpec{}.Validate());
}

TEST(SweepTest, CellsCoverTheGridInIndexOrder) {
  GridSpec g;
  g.range_x_m = 0.06;
  g.range_y_m = 0.02;
  g.step_m = 0.005;
  g.yaw_rad = {0.0, 0.3};
  const std::vector<Cell> cells = MakeCells(g);
  ASSERT_EQ(g.cells_x(), 25);
  ASSERT_EQ(g.cells_y(), 9);
  ASSERT_EQ(cells.size(), 25u * 9u * 2u);
  for (const Cell& c : cells) {
    EXPECT_EQ(c.index, (c.iyaw * 9 + c.iy) * 25 + c.ix);
    EXPECT_NEAR(c.error_x_m, -0.06 + 0.005 * c.ix, 1e-15);
    EXPECT_NEAR(c.error_y_m, -0.02 + 0.005 * c.iy, 1e-15);
    EXPECT_EQ(c.yaw_rad, g.yaw_rad[static_cast<std::size_t>(c.iyaw)]);
    EXPECT_DOUBLE_EQ(c.area_m2, 0.005 * 0.005);
  }
  // The centre cell is exactly zero error.
  EXPECT_EQ(cells[4 * 25 + 12].error_x_m, 0.0);
  EXPECT_EQ(cells[4 * 25 + 12].error_y_m, 0.0);
}

TEST(SweepTest, SplitMix64MatchesReferenceGenerator) {
  // First outputs of the reference splitmix64 generator (state 0, then its next state).
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(SplitMix64(0x9e3779b97f4a7c15ULL), 0x6e789e6aa1b965f4ULL);
}

TEST(SweepTest, BothControllersGetIdenticalSeeds) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.01;
  g.trials_per_cell = 3;
  const std::vector<TrialSpec> specs = EnumerateTrials(test::kPlanHash, g);
  ASSERT_EQ(specs.size(), 5u * 5u * 3u * 2u);
  for (std::size_t k = 0; k < specs.size(); k += 2) {
    const TrialSpec& a = specs[k];
    const TrialSpec& n = specs[k + 1];
    EXPECT_EQ(a.controller, Controller::kAdaptive);
    EXPECT_EQ(n.controller, Controller::kNonAdaptive);
    TrialSpec same = n;
    same.controller = Controller::kAdaptive;
    EXPECT_EQ(same, a) << "pair " << k / 2;
    EXPECT_EQ(a.trial.seed, TrialSeed(g.base_seed, a.cell_index, a.trial_index));
  }
}

TEST(SweepTest, SeedsDistinctAcrossCellsAndTrialsAndDependOnBaseSeed) {
  GridSpec g;  // 25 x 25 cells x 10 trials
  g.yaw_rad = {0.0, 0.2};
  const std::vector<TrialSpec> specs = EnumerateTrials(test::kPlanHash, g);
  std::set<std::uint64_t> seeds;
  for (const TrialSpec& s : specs) seeds.insert(s.trial.seed);
  EXPECT_EQ(seeds.size(), specs.size() / 2);
  GridSpec other = g;
  other.base_seed = 2;
  const std::vector<TrialSpec> specs2 = EnumerateTrials(test::kPlanHash, other);
  int equal = 0;
  for (std::size_t k = 0; k < specs.size(); ++k)
    equal += specs[k].trial.seed == specs2[k].trial.seed;
  EXPECT_EQ(equal, 0);
  // Deterministic: the same grid gives the same list.
  EXPECT_EQ(EnumerateTrials(test::kPlanHash, g), specs);
}

TEST(SweepTest, RejectsBadPlanHash) {
  EXPECT_THAT(ThrownMessage([] { (void)EnumerateTrials("abc", GridSpec{}); }),
              HasSubstr("plan hash 'abc' is not a SHA-256 digest"));
}

TEST(SweepTest, ValidateRecordNamesTrialAndField) {
  TrialSpec spec;
  spec.cell_index = 7;
  spec.trial_index = 2;
  spec.controller = Controller::kNonAdaptive;
  TrialRecord r = test::FakeTrial(spec);
  EXPECT_NO_THROW(ValidateRecord(r));
  TrialRecord bad = r;
  bad.outcome = "exploded";
  bad.success = false;
  EXPECT_THAT(ThrownMessage([&] { ValidateRecord(bad); }),
              HasSubstr("trial (cell 7, trial 2, non_adaptive): outcome 'exploded' is unknown"));
  bad = r;
  bad.outcome = "tipped_over";
  bad.success = true;
  EXPECT_THAT(ThrownMessage([&] { ValidateRecord(bad); }),
              HasSubstr("success = true contradicts outcome 'tipped_over'"));
  bad = r;
  bad.peak_force_N[1] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ThrownMessage([&] { ValidateRecord(bad); }),
              HasSubstr("peak_force_N = inf is not finite"));
  bad = r;
  bad.mass_kg = -1.0;
  EXPECT_THAT(ThrownMessage([&] { ValidateRecord(bad); }), HasSubstr("mass_kg = -1, must be >= 0"));
  bad = r;
  bad.first_contact_finger = -2;
  EXPECT_THAT(ThrownMessage([&] { ValidateRecord(bad); }), HasSubstr("first_contact_finger = -2"));
}

}  // namespace
}  // namespace vsg::analysis
