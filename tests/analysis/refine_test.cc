#include "analysis/refine.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/metrics.h"
#include "analysis_test_util.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

// Runs a sweep in memory the way RunCoverage does: NextTrials until nothing is left.
std::vector<TrialRecord> RunInMemory(const GridSpec& grid,
                                     TrialRecord (*trial)(const TrialSpec&)) {
  std::vector<TrialRecord> records;
  for (int round = 0; round < 20; ++round) {
    const std::vector<TrialSpec> next = NextTrials(test::kPlanHash, grid, records);
    if (next.empty()) return records;
    for (const TrialSpec& s : next) records.push_back(trial(s));
  }
  ADD_FAILURE() << "the refinement did not finish in 20 rounds";
  return records;
}

TrialRecord AlwaysSucceeds(const TrialSpec& spec) {
  TrialRecord r = test::FakeTrial(spec);
  r.success = true;
  r.outcome = "success";
  return r;
}

GridSpec FineGrid(int levels) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.06;
  g.step_m = 0.0025;  // 49 x 49 cells
  g.trials_per_cell = 4;
  g.refine_levels = levels;
  return g;
}

TEST(RefineTest, DenseGridRunsEveryTrialOnce) {
  const GridSpec g = FineGrid(0);
  const std::vector<TrialRecord> records = RunInMemory(g, test::FakeTrial);
  EXPECT_EQ(records.size(), EnumerateTrials(test::kPlanHash, g).size());
  const RefinementState s = AnalyseRefinement(g, records, 0);
  EXPECT_EQ(s.simulated_cells, g.cell_count());
  EXPECT_EQ(s.inferred_cells, 0);
  EXPECT_EQ(s.level, 1);
}

TEST(RefineTest, UniformSuccessNeedsOnlyTheCoarseLattice) {
  const GridSpec g = FineGrid(3);  // coarse step 20 mm: 7 x 7 lattice
  const std::vector<TrialRecord> records = RunInMemory(g, AlwaysSucceeds);
  EXPECT_EQ(records.size(), 7u * 7u * 4u * 2u);
  const CoverageReport report = CalcCoverage(g, records);
  // Every one of the 49 x 49 cells is inferred or simulated as success: the whole grid.
  const double full = std::pow(49 * g.step_m, 2);
  EXPECT_NEAR(report.adaptive.area_m2, full, 1e-12);
  EXPECT_NEAR(report.non_adaptive.area_m2, full, 1e-12);
  EXPECT_EQ(report.adaptive.inferred_cells, 49 * 49 - 7 * 7);
  EXPECT_EQ(report.adaptive.missing_trials, 0);
}

TEST(RefineTest, BoundaryRefinementMatchesDenseAreaWithFarFewerTrials) {
  // Synthetic analytic regions: discs of radius 40 mm (adaptive) and 20 mm (non-adaptive) with
  // ±4 mm seeded jitter at the boundary (test::FakeTrial).
  const GridSpec dense = FineGrid(0);
  const GridSpec refined = FineGrid(3);
  const std::vector<TrialRecord> d = RunInMemory(dense, test::FakeTrial);
  const std::vector<TrialRecord> r = RunInMemory(refined, test::FakeTrial);
  const CoverageReport cd = CalcCoverage(dense, d);
  const CoverageReport cr = CalcCoverage(refined, r);
  const double pi = std::numbers::pi;
  // The dense areas approximate the discs (pi R^2) within the cell quantisation.
  EXPECT_NEAR(cd.adaptive.area_m2, pi * 0.04 * 0.04, 0.05 * pi * 0.04 * 0.04);
  EXPECT_NEAR(cd.non_adaptive.area_m2, pi * 0.02 * 0.02, 0.08 * pi * 0.02 * 0.02);
  // Equal area accuracy: the refined areas equal the dense ones (same seeds on the simulated
  // cells; inferred cells are interior or exterior ones the dense grid also rates 0 or 1).
  EXPECT_NEAR(cr.adaptive.area_m2, cd.adaptive.area_m2, 0.01 * cd.adaptive.area_m2);
  EXPECT_NEAR(cr.non_adaptive.area_m2, cd.non_adaptive.area_m2, 0.01 * cd.non_adaptive.area_m2);
  EXPECT_EQ(cr.adaptive.missing_trials, 0);
  const double ratio = static_cast<double>(d.size()) / static_cast<double>(r.size());
  std::printf("refinement: dense %zu trials, refined %zu trials, ratio %.2f; areas dense %.6g / "
              "%.6g, refined %.6g / %.6g m^2\n",
              d.size(), r.size(), ratio, cd.adaptive.area_m2, cd.non_adaptive.area_m2,
              cr.adaptive.area_m2, cr.non_adaptive.area_m2);
  EXPECT_GT(ratio, 3.0);
  // Every refined record is the dense record of the same trial (identical seeded trials).
  for (const TrialRecord& rec : r) {
    bool found = false;
    for (const TrialRecord& dr : d) found = found || dr == rec;
    ASSERT_TRUE(found) << "cell " << rec.spec.cell_index;
  }
}

TEST(RefineTest, LevelsProceedCoarseToFineAndResumeMidLevel) {
  GridSpec g = FineGrid(2);
  g.range_x_m = g.range_y_m = 0.02;  // 17 x 17, coarse lattice 5 x 5
  std::vector<TrialRecord> records;
  RefinementState s = AnalyseRefinement(g, records, 0);
  EXPECT_EQ(s.level, 0);
  EXPECT_EQ(s.to_run.size(), 25u);
  // Half of the coarse pass done: the rest of level 0 is still asked for, nothing finer.
  const std::vector<TrialSpec> first = NextTrials(test::kPlanHash, g, records);
  for (std::size_t k = 0; k < first.size() / 2; ++k) records.push_back(test::FakeTrial(first[k]));
  const std::vector<TrialSpec> rest = NextTrials(test::kPlanHash, g, records);
  EXPECT_EQ(rest.size(), first.size() - first.size() / 2);
  EXPECT_EQ(AnalyseRefinement(g, records, 0).level, 0);
  for (const TrialSpec& t : rest) records.push_back(test::FakeTrial(t));
  s = AnalyseRefinement(g, records, 0);
  EXPECT_EQ(s.level, 1);
  EXPECT_FALSE(s.to_run.empty());
}

TEST(RefineTest, GridRejectsRangesThatAreNotCoarseMultiples) {
  GridSpec g = FineGrid(3);
  g.range_x_m = 0.05;  // 20 fine steps, not a multiple of 8
  try {
    g.Validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("with refine_levels = 3 the ranges must be whole multiples "
                                    "of the coarse step 0.02 m"));
  }
  g = FineGrid(9);
  EXPECT_THROW(g.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::analysis
