// The benchmark report: every object row of a run with its status and reason, its plan summary
// (read from the stored plan) and both controllers' counts and outcomes (from the stored
// trials, counted here independently); sweeps of older stores without object rows still
// appear; the HTML is well formed and carries the documented ids and data attributes.

#include "reports/benchmark_report.h"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "model/sha256.h"
#include "tests/reports/report_test_util.h"

namespace vsg::reports {
namespace {

using analysis::Controller;

struct Pose {
  const char* adaptive;
  const char* non_adaptive;
};
// 5 poses: adaptive 3/5 successes, non-adaptive 2/5.
constexpr Pose kPoses[] = {{"success", "success"},
                           {"success", "pushed_away"},
                           {"success", "pushed_away"},
                           {"tipped_over", "no_grasp"},
                           {"dropped_on_lift", "success"}};

std::int64_t BenchmarkSweep(analysis::ResultsStore& store, const std::string& plan_json,
                            const std::string& object, int index, int poses) {
  analysis::SweepInfo info;
  info.plan_sha256 = model::Sha256Hex(plan_json);
  info.grid.range_x_m = info.grid.range_y_m = 0.0;
  info.grid.step_m = 0.03;
  info.grid.trials_per_cell = 5;
  info.software_version = "test";
  info.plan_json = plan_json;
  info.scene_json = R"({"kind": "benchmark", "hand": "dlr-hit-ii", "object": ")" + object +
                    R"(", "object_index": )" + std::to_string(index) + R"(, "poses": 5})";
  const std::int64_t id = store.CreateSweep(info);
  for (int k = 0; k < poses; ++k) {
    for (Controller c : analysis::kBothControllers) {
      analysis::TrialRecord r;
      r.spec.plan_sha256 = info.plan_sha256;
      r.spec.controller = c;
      r.spec.trial.error_x_m = 0.001 * k;
      r.spec.trial.seed = 100 + static_cast<std::uint64_t>(k);
      r.spec.trial_index = k;
      r.outcome = c == Controller::kAdaptive ? kPoses[k].adaptive : kPoses[k].non_adaptive;
      r.success = r.outcome == "success";
      r.first_contact_finger = 0;
      r.peak_force_N = {1.0};
      r.sim_time_s = 4.0;
      r.friction = 0.5;
      r.mass_kg = 0.04;
      r.software_version = "test";
      store.Insert(id, r);
    }
  }
  return id;
}

TEST(BenchmarkReportTest, RowsCountsPlanSummaryAndLegacySweeps) {
  test::TempDir dir("benchmark_report");
  const auto file = dir.path() / "b.sqlite";
  const std::string plan_json = test::ReadText(VSG_PLAN_FIXTURE);
  const nlohmann::json plan = nlohmann::json::parse(plan_json);
  const std::string run = R"({"kind": "benchmark_run", "hand": "dlr-hit-ii", "poses": 5})";
  {
    analysis::ResultsStore store(file);
    const std::int64_t full = BenchmarkSweep(store, plan_json, "glue stick <1>", 0, 5);
    const std::int64_t partial = BenchmarkSweep(store, plan_json + " ", "banana.ply", 2, 2);
    (void)BenchmarkSweep(store, plan_json + "  ", "old.ply", 0, 1);  // no object row
    analysis::BenchmarkObjectRecord r;
    r.run_json = run;
    r.object_index = 2;
    r.object = "banana.ply";
    r.source = "/ycb/banana.ply";
    r.status = "crashed";
    r.message = "the object's process ended while simulating: signal 11 (Segmentation fault)";
    r.plan_source = "planner";
    r.sweep_id = partial;
    (void)store.PutBenchmarkObject(r);  // stored first, shown by object index
    r.object_index = 1;
    r.object = "flat.obj";
    r.source = "/ycb/flat.obj";
    r.status = "not_loaded";
    r.message = "mesh '/ycb/flat.obj': 4 degenerate faces";
    r.plan_source.clear();
    r.sweep_id = -1;
    (void)store.PutBenchmarkObject(r);
    r.object_index = 0;
    r.object = "glue stick <1>";
    r.source = "glue stick <1>";
    r.status = "ok";
    r.message.clear();
    r.plan_source = "planner";
    r.sweep_id = full;
    (void)store.PutBenchmarkObject(r);
  }
  const analysis::ResultsStore store(file, analysis::StoreAccess::kReadOnly);
  const BenchmarkReportData data = LoadBenchmarkReportData(store);
  ASSERT_EQ(data.runs.size(), 2u) << "the run, and the legacy sweep as a run of its own";
  const BenchmarkRunReport& r0 = data.runs[0];
  EXPECT_EQ(r0.hand, "dlr-hit-ii");
  EXPECT_EQ(r0.poses, 5);
  ASSERT_EQ(r0.objects.size(), 3u);
  EXPECT_EQ(r0.objects[0].record.object, "glue stick <1>");
  EXPECT_EQ(r0.objects[1].record.status, "not_loaded");
  EXPECT_EQ(r0.objects[2].record.status, "crashed");
  // Counts from the pose table: 3/5 and 2/5; the crashed object's 2 stored poses: 2/2, 1/2.
  const BenchmarkObjectRow& ok = r0.objects[0];
  EXPECT_EQ(ok.count.adaptive_successes, 3);
  EXPECT_EQ(ok.count.adaptive_trials, 5);
  EXPECT_EQ(ok.count.non_adaptive_successes, 2);
  EXPECT_EQ(ok.count.non_adaptive_trials, 5);
  EXPECT_EQ(ok.adaptive_outcomes, (std::map<std::string, int>{
                                      {"success", 3}, {"tipped_over", 1}, {"dropped_on_lift", 1}}));
  EXPECT_EQ(ok.non_adaptive_outcomes,
            (std::map<std::string, int>{{"success", 2}, {"pushed_away", 2}, {"no_grasp", 1}}));
  EXPECT_EQ(r0.objects[2].count.adaptive_successes, 2);
  EXPECT_EQ(r0.objects[2].count.non_adaptive_successes, 1);
  EXPECT_EQ(r0.objects[1].count.adaptive_trials, 0);
  EXPECT_FALSE(r0.objects[1].has_plan);
  EXPECT_EQ(r0.total.adaptive_successes, 5);
  EXPECT_EQ(r0.total.adaptive_trials, 7);
  EXPECT_EQ(r0.total.non_adaptive_successes, 3);
  EXPECT_EQ(r0.total.non_adaptive_trials, 7);
  // The plan summary is the fixture's, read here with nlohmann directly.
  ASSERT_TRUE(ok.has_plan);
  EXPECT_EQ(ok.approach, plan.at("approach"));
  ASSERT_EQ(ok.fingers.size(), plan.at("fingers").size());
  for (std::size_t f = 0; f < ok.fingers.size(); ++f) {
    EXPECT_EQ(ok.fingers[f], plan.at("fingers")[f].at("name"));
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(ok.contacts_H_m[f][k],
                       plan.at("fingers")[f].at("contact_point_H_m")[k].get<double>());
    }
  }
  EXPECT_DOUBLE_EQ(ok.epsilon, plan.at("quality").at("epsilon").get<double>());
  // The legacy sweep: an "ok" row saying where it comes from.
  ASSERT_EQ(data.runs[1].objects.size(), 1u);
  EXPECT_EQ(data.runs[1].objects[0].record.object, "old.ply");
  EXPECT_EQ(data.runs[1].objects[0].record.status, "ok");
  EXPECT_EQ(data.runs[1].objects[0].count.adaptive_trials, 1);

  std::ostringstream html;
  WriteBenchmarkHtml(data, html);
  const std::string page = html.str();
  EXPECT_EQ(test::CheckTagBalance(page), "");
  EXPECT_NE(page.find("id=\"benchmark-run-0\""), std::string::npos);
  EXPECT_NE(page.find("id=\"benchmark-run-1\""), std::string::npos);
  EXPECT_NE(page.find("id=\"paper-object-set\""), std::string::npos);
  EXPECT_NE(page.find("data-successes=\"231\" data-trials=\"240\""), std::string::npos);
  EXPECT_NE(page.find("data-successes=\"188\" data-trials=\"240\""), std::string::npos);
  EXPECT_NE(page.find("<tr class=\"object ok\" data-object=\"glue stick &lt;1&gt;\">"),
            std::string::npos)
      << "names are escaped";
  EXPECT_NE(page.find("signal 11 (Segmentation fault)"), std::string::npos);
  const std::size_t total = page.find("id=\"benchmark-total-0\"");
  ASSERT_NE(total, std::string::npos);
  const std::string total_row = page.substr(total, page.find("</tr>", total) - total);
  EXPECT_NE(total_row.find("data-successes=\"5\" data-trials=\"7\""), std::string::npos)
      << total_row;
  EXPECT_NE(total_row.find("1 of 3 ok"), std::string::npos) << total_row;
}

TEST(BenchmarkReportTest, AStoreWithoutBenchmarksIsRefusedNamingTheFile) {
  test::TempDir dir("benchmark_report_none");
  const auto file = dir.path() / "c.sqlite";
  (void)test::WriteSyntheticStore(file);  // a coverage sweep only
  const analysis::ResultsStore store(file, analysis::StoreAccess::kReadOnly);
  try {
    (void)LoadBenchmarkReportData(store);
    ADD_FAILURE() << "a store without benchmark runs was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no benchmark run"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsg::reports
