#include "analysis/metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "analysis_test_util.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

// Records of every trial of the grid; success(spec) decides each.
std::vector<TrialRecord> MakeRecords(const GridSpec& g,
                                     const std::function<bool(const TrialSpec&)>& success) {
  std::vector<TrialRecord> out;
  for (const TrialSpec& s : EnumerateTrials(test::kPlanHash, g)) {
    TrialRecord r;
    r.spec = s;
    r.success = success(s);
    r.outcome = r.success ? "success" : "no_grasp";
    out.push_back(r);
  }
  return out;
}

TEST(MetricsTest, DiscRegionAreaIsPiRSquaredWithinDiscretisation) {
  GridSpec g;  // −60…60 mm, 5 mm steps
  g.trials_per_cell = 2;
  const double r = 0.04;
  const auto records = MakeRecords(
      g, [&](const TrialSpec& s) { return std::hypot(s.trial.error_x_m, s.trial.error_y_m) <= r; });
  const CoverageReport rep = CalcCoverage(g, records);
  const double exact = std::numbers::pi * r * r;
  // A lattice count of a disc differs from πr² by less than one cell per cell of perimeter.
  const double bound = 2.0 * std::numbers::pi * r * g.step_m;
  EXPECT_NEAR(rep.adaptive.area_m2, exact, bound);
  EXPECT_EQ(rep.adaptive.missing_trials, 0);
  EXPECT_EQ(rep.adaptive.trials, 625 * 2);
  // Outline: one closed counter-clockwise contour near the circle, enclosing about πr².
  ASSERT_EQ(rep.adaptive.outline.size(), 1u);
  const Polyline& line = rep.adaptive.outline[0];
  ASSERT_GE(line.x_m.size(), 20u);
  EXPECT_EQ(line.x_m.front(), line.x_m.back());
  EXPECT_EQ(line.y_m.front(), line.y_m.back());
  EXPECT_NEAR(PolylineArea(line), exact, bound);
  for (std::size_t k = 0; k < line.x_m.size(); ++k) {
    EXPECT_NEAR(std::hypot(line.x_m[k], line.y_m[k]), r, g.step_m);
  }
  // The tolerated error along every half axis is the largest cell centre inside the disc.
  ASSERT_TRUE(rep.adaptive.tolerated.plus_x_m.has_value());
  EXPECT_NEAR(*rep.adaptive.tolerated.plus_x_m, 0.04, 1e-12);
  EXPECT_NEAR(*rep.adaptive.tolerated.minus_y_m, 0.04, 1e-12);
}

TEST(MetricsTest, AllSuccessCoversTheWholeGrid) {
  GridSpec g;
  g.range_x_m = 0.03;
  g.range_y_m = 0.02;
  g.step_m = 0.01;
  g.trials_per_cell = 3;
  const CoverageReport rep = CalcCoverage(g, MakeRecords(g, [](const TrialSpec&) { return true; }));
  EXPECT_NEAR(rep.adaptive.area_m2, 0.07 * 0.05, 1e-15);
  EXPECT_NEAR(rep.non_adaptive.area_m2, 0.07 * 0.05, 1e-15);
  ASSERT_TRUE(rep.area_ratio.has_value());
  EXPECT_NEAR(*rep.area_ratio, 1.0, 1e-12);
  EXPECT_NEAR(*rep.area_increase_percent, 0.0, 1e-9);
  EXPECT_NEAR(*rep.adaptive.tolerated.plus_x_m, 0.03, 1e-12);
  EXPECT_NEAR(*rep.adaptive.tolerated.minus_x_m, 0.03, 1e-12);
  EXPECT_NEAR(*rep.adaptive.tolerated.plus_y_m, 0.02, 1e-12);
  // The outline runs halfway between the outermost centres and the rate-0 padding: a 0.07 × 0.05
  // box whose four corners marching squares cuts by a triangle of step²/8 each.
  ASSERT_EQ(rep.adaptive.outline.size(), 1u);
  EXPECT_NEAR(PolylineArea(rep.adaptive.outline[0]), 0.07 * 0.05 - 0.5 * 0.01 * 0.01, 1e-12);
}

// 3 × 3 cells of 10 mm, 4 trials each.
// adaptive successes:   corners 1, edge centres 2, centre 4 → Σ rate = 4·0.25 + 4·0.5 + 1 = 4
// non-adaptive:         centre 4, elsewhere 0            → Σ rate = 1
// areas 4e-4 and 1e-4 m², ratio 4, increase 300 %.
TEST(MetricsTest, HandComputedThreeByThree) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.01;
  g.step_m = 0.01;
  g.trials_per_cell = 4;
  const auto records = MakeRecords(g, [](const TrialSpec& s) {
    const int off = (s.trial.error_x_m != 0.0) + (s.trial.error_y_m != 0.0);
    if (s.controller == Controller::kNonAdaptive) return off == 0;
    const int succeeding = off == 0 ? 4 : (off == 1 ? 2 : 1);
    return s.trial_index < succeeding;
  });
  const CoverageReport rep = CalcCoverage(g, records);
  EXPECT_NEAR(rep.adaptive.area_m2, 4e-4, 1e-16);
  EXPECT_NEAR(rep.non_adaptive.area_m2, 1e-4, 1e-16);
  ASSERT_TRUE(rep.area_ratio.has_value());
  EXPECT_NEAR(*rep.area_ratio, 4.0, 1e-12);
  EXPECT_NEAR(*rep.area_increase_percent, 300.0, 1e-9);
  EXPECT_EQ(rep.adaptive.successes, 4 + 4 * 2 + 4 * 1);
  EXPECT_EQ(rep.adaptive.trials, 36);
  // Rate 0.5 at the edge centres meets the threshold: tolerated 10 mm; non-adaptive 0.
  EXPECT_NEAR(*rep.adaptive.tolerated.plus_x_m, 0.01, 1e-15);
  EXPECT_NEAR(*rep.adaptive.tolerated.minus_y_m, 0.01, 1e-15);
  EXPECT_EQ(*rep.non_adaptive.tolerated.plus_x_m, 0.0);
  EXPECT_EQ(*rep.non_adaptive.tolerated.minus_x_m, 0.0);
  // The 0.5 contour passes exactly through the four edge-centre samples: a diamond of area
  // 2·step², counter-clockwise.
  ASSERT_EQ(rep.adaptive.outline.size(), 1u);
  EXPECT_NEAR(PolylineArea(rep.adaptive.outline[0]), 2e-4, 1e-15);
}

TEST(MetricsTest, ZeroNonAdaptiveAreaLeavesRatioUndefined) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.01;
  g.step_m = 0.01;
  g.trials_per_cell = 1;
  const CoverageReport rep = CalcCoverage(
      g, MakeRecords(g, [](const TrialSpec& s) { return s.controller == Controller::kAdaptive; }));
  EXPECT_NEAR(rep.adaptive.area_m2, 9e-4, 1e-16);
  EXPECT_EQ(rep.non_adaptive.area_m2, 0.0);
  EXPECT_FALSE(rep.area_ratio.has_value());
  EXPECT_FALSE(rep.area_increase_percent.has_value());
  EXPECT_FALSE(rep.non_adaptive.tolerated.plus_x_m.has_value());
  EXPECT_TRUE(rep.non_adaptive.outline.empty());
}

TEST(MetricsTest, ToleratedErrorStopsAtFirstFailingCell) {
  // 7 × 3 field, centre row: x = −3…3 steps.
  //   row y=0: 0.5 0.9 1.0 [1.0] 0.6 0.49 1.0   → +x: 1 step (0.49 fails, the 1.0 beyond is
  //   not reached); −x: 3 steps (0.5 counts as success)
  //   column x=0: y=−1: 0.2, y=+1: 1.0          → −y: 0, +y: 1 step
  const std::vector<double> rate = {0,   0,    0,   0.2, 0, 0, 0,   0.5, 0.9, 1.0, 1.0,
                                    0.6, 0.49, 1.0, 0,   0, 0, 1.0, 0,   0,   0};
  const ToleratedError t = CalcToleratedError(rate, 7, 3, 0.005);
  EXPECT_NEAR(*t.plus_x_m, 0.005, 1e-15);
  EXPECT_NEAR(*t.minus_x_m, 0.015, 1e-15);
  EXPECT_EQ(*t.minus_y_m, 0.0);
  EXPECT_NEAR(*t.plus_y_m, 0.005, 1e-15);
  std::vector<double> failed_centre = rate;
  failed_centre[10] = 0.4;
  const ToleratedError none = CalcToleratedError(failed_centre, 7, 3, 0.005);
  EXPECT_FALSE(none.plus_x_m.has_value());
  EXPECT_FALSE(none.minus_y_m.has_value());
  try {
    (void)CalcToleratedError(std::vector<double>(8, 1.0), 4, 2, 0.005);
    ADD_FAILURE() << "even sizes accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("odd sizes"));
  }
}

TEST(MetricsTest, OutlineOfAnnulusHasOuterAndHoleContours) {
  // Ring of inner radius 3 and outer radius 8 samples on a 21 × 21 unit grid.
  const int n = 21;
  std::vector<double> rate(n * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double r = std::hypot(i - 10, j - 10);
      rate[static_cast<std::size_t>(j * n + i)] = (r >= 3.0 && r <= 8.0) ? 1.0 : 0.0;
    }
  }
  const std::vector<Polyline> lines = CalcOutline(rate, n, n, -10.0, -10.0, 1.0);
  ASSERT_EQ(lines.size(), 2u);
  double positive = 0.0;
  double negative = 0.0;
  for (const Polyline& p : lines) {
    const double a = PolylineArea(p);
    (a > 0 ? positive : negative) += a;
  }
  // Outer contour counter-clockwise, hole clockwise; together about the ring area.
  EXPECT_GT(positive, 0.0);
  EXPECT_LT(negative, 0.0);
  EXPECT_NEAR(positive + negative, std::numbers::pi * (64.0 - 9.0), 2 * std::numbers::pi * 11.0);
  EXPECT_NEAR(positive, std::numbers::pi * 64.0, 2 * std::numbers::pi * 8.0);
}

TEST(MetricsTest, OutlineSaddleResolvedByMean) {
  // Diagonal pair inside. Mean 0.5 ≥ level: the centre is inside, one connected contour.
  const std::vector<Polyline> joined = CalcOutline({1.0, 0.0, 0.0, 1.0}, 2, 2, 0.0, 0.0, 1.0);
  EXPECT_EQ(joined.size(), 1u);
  // Mean 0.45 < level: two separate blobs.
  const std::vector<Polyline> split = CalcOutline({0.9, 0.0, 0.0, 0.9}, 2, 2, 0.0, 0.0, 1.0);
  ASSERT_EQ(split.size(), 2u);
  for (const Polyline& p : split) {
    // Each blob: a diamond around one sample with half-diagonal 0.9 − 0.5 / 0.9 = 4/9.
    EXPECT_NEAR(PolylineArea(p), 2.0 * std::pow(4.0 / 9.0, 2), 1e-12);
  }
}

TEST(MetricsTest, MissingTrialsCountAsFailureAndAreReported) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.01;
  g.step_m = 0.01;
  g.trials_per_cell = 2;
  auto records = MakeRecords(g, [](const TrialSpec&) { return true; });
  records.resize(records.size() - 4);  // the last cell misses both trials of both controllers
  const CoverageReport rep = CalcCoverage(g, records);
  EXPECT_EQ(rep.adaptive.missing_trials, 2);
  EXPECT_EQ(rep.non_adaptive.missing_trials, 2);
  EXPECT_NEAR(rep.adaptive.area_m2, 8e-4, 1e-16);
}

TEST(MetricsTest, RejectsRecordsThatDoNotFitTheGrid) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.01;
  g.step_m = 0.01;
  g.trials_per_cell = 1;
  auto records = MakeRecords(g, [](const TrialSpec&) { return true; });
  auto moved = records;
  moved[3].spec.trial.error_x_m += 0.002;
  EXPECT_THROW(
      {
        try {
          (void)CalcCoverage(g, moved);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("record 3 (cell 1, trial 0, non_adaptive): its error "
                                          "does not match the cell centre"));
          throw;
        }
      },
      std::invalid_argument);
  auto twice = records;
  twice.push_back(records[0]);
  try {
    (void)CalcCoverage(g, twice);
    ADD_FAILURE() << "duplicate accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("the trial appears twice"));
  }
  try {
    (void)CalcCoverage(g, records, 1);
    ADD_FAILURE() << "bad yaw index accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("yaw_index 1 is outside the grid's 1 yaw values"));
  }
}

TEST(MetricsTest, YawLayersAreSeparate) {
  GridSpec g;
  g.range_x_m = g.range_y_m = 0.01;
  g.step_m = 0.01;
  g.trials_per_cell = 1;
  g.yaw_rad = {0.0, 0.5};
  const auto records =
      MakeRecords(g, [](const TrialSpec& s) { return s.trial.error_yaw_rad == 0.0; });
  EXPECT_NEAR(CalcCoverage(g, records, 0).adaptive.area_m2, 9e-4, 1e-16);
  EXPECT_EQ(CalcCoverage(g, records, 1).adaptive.area_m2, 0.0);
  EXPECT_EQ(CalcCoverage(g, records, 1).yaw_rad, 0.5);
}

// The layer's cells against MakeCells, an independent enumeration: every cell of layer k has
// iyaw = k and index first_cell + iy·cells_x + ix.
TEST(MetricsTest, YawLayerMatchesMakeCellsAndNamesTheCaller) {
  GridSpec g;
  g.range_x_m = 0.02;  // 5 columns
  g.range_y_m = 0.01;  // 3 rows
  g.step_m = 0.01;
  g.yaw_rad = {0.0, 0.25, -0.5};
  const std::vector<Cell> cells = MakeCells(g);
  for (int k = 0; k < 3; ++k) {
    const YawLayer layer = MakeYawLayer(g, k, "test");
    EXPECT_EQ(layer.cells_x, 5);
    EXPECT_EQ(layer.cells_y, 3);
    EXPECT_EQ(layer.cells, 15);
    EXPECT_EQ(layer.first_cell, 15 * k);
    for (int j = 0; j < layer.cells; ++j) {
      const Cell& c = cells[static_cast<std::size_t>(layer.first_cell + j)];
      EXPECT_EQ(c.iyaw, k);
      EXPECT_EQ(c.iy * layer.cells_x + c.ix, j);
    }
  }
  for (const int bad : {-1, 3}) {
    try {
      (void)MakeYawLayer(g, bad, "refinement");
      ADD_FAILURE() << "yaw index " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "refinement: yaw_index " + std::to_string(bad) +
                                           " is outside the grid's 3 yaw values");
    }
  }
}

TEST(MetricsTest, ObjectSetCounts) {
  // Two objects: 3 of 4 vs 1 of 4, and 2 of 2 vs 2 of 2.
  std::vector<TrialRecord> records;
  auto add = [&](const std::string& plan, Controller c, bool ok) {
    TrialRecord r;
    r.spec.plan_sha256 = plan;
    r.spec.controller = c;
    r.success = ok;
    records.push_back(r);
  };
  const std::string a(64, 'a');
  const std::string b(64, 'b');
  for (int k = 0; k < 4; ++k) add(a, Controller::kAdaptive, k < 3);
  for (int k = 0; k < 4; ++k) add(a, Controller::kNonAdaptive, k < 1);
  for (int k = 0; k < 2; ++k) add(b, Controller::kAdaptive, true);
  for (int k = 0; k < 2; ++k) add(b, Controller::kNonAdaptive, true);
  const ObjectSetCounts c = CountByPlan(records);
  ASSERT_EQ(c.per_plan.size(), 2u);
  EXPECT_EQ(c.per_plan.at(a).adaptive_successes, 3);
  EXPECT_EQ(c.per_plan.at(a).adaptive_trials, 4);
  EXPECT_EQ(c.per_plan.at(a).non_adaptive_successes, 1);
  EXPECT_EQ(c.per_plan.at(b).non_adaptive_trials, 2);
  EXPECT_EQ(c.total.adaptive_successes, 5);
  EXPECT_EQ(c.total.adaptive_trials, 6);
  EXPECT_EQ(c.total.non_adaptive_successes, 3);
  EXPECT_EQ(c.total.non_adaptive_trials, 6);
}

}  // namespace
}  // namespace vsg::analysis
