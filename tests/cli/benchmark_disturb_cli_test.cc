// `vsgrasp benchmark --disturb` on a built-in object with two poses: every lift goes through
// DexGraspBench's disturbance test and nothing else does; the counts "lifted" and "lifted and
// held under disturbance" in --json, in the text output (beside the paper's 231/240 vs
// 188/240) and in the HTML report agree with the trials the store holds; without --disturb
// nothing is disturbed and the JSON has no such counts.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/results_store.h"
#include "tests/cli/run_cli.h"

namespace {

using vsg::testing::CliResult;
using vsg::testing::RunCli;
namespace fs = std::filesystem;

struct StoreCounts {
  int lifted[2] = {0, 0};  // adaptive, non-adaptive
  int disturbed[2] = {0, 0};
  int held[2] = {0, 0};
  int trials[2] = {0, 0};
};

// Counted from the store's trial rows (not from the command's own counting).
StoreCounts CountStore(const fs::path& db, bool disturb) {
  StoreCounts c;
  const vsg::analysis::ResultsStore store(db, vsg::analysis::StoreAccess::kReadOnly);
  for (const vsg::analysis::SweepInfo& s : store.ListSweeps()) {
    for (const vsg::analysis::TrialRecord& r : store.LoadTrials(s.id)) {
      const int k = r.spec.controller == vsg::analysis::Controller::kAdaptive ? 0 : 1;
      ++c.trials[k];
      c.lifted[k] += r.success ? 1 : 0;
      c.disturbed[k] += r.disturb_tested ? 1 : 0;
      c.held[k] += r.disturb_passed ? 1 : 0;
      // Only lifts are disturbed, each with its six directions.
      EXPECT_EQ(r.disturb_tested, disturb && r.success) << r.outcome;
      if (r.disturb_tested) {
        EXPECT_EQ(r.disturb_displacement_m.size(), 6u);
        EXPECT_FALSE(r.disturb_detail.empty());
      }
    }
  }
  return c;
}

std::string Cmd(const fs::path& db, const std::string& extra) {
  return "benchmark --hand dlr-hit-ii --objects glue-stick --poses 2 --jobs 1 --no-progress "
         "--db '" +
         db.string() + "' " + extra;
}

TEST(BenchmarkDisturbCliTest, CountsLiftedAndHeldUnderDisturbanceEverywhere) {
  vsg::testing::TempDir dir("benchmark_disturb");
  const fs::path db = dir.path() / "d.sqlite";
  const fs::path html = dir.path() / "d.html";
  const CliResult r = RunCli(Cmd(db, "--disturb --json --html '" + html.string() + "'"));
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("disturb"), true);
  const StoreCounts c = CountStore(db, true);
  ASSERT_EQ(c.trials[0], 2);
  ASSERT_EQ(c.trials[1], 2);
  const char* keys[2] = {"adaptive", "non_adaptive"};
  ASSERT_EQ(j.at("objects").size(), 1u);
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(keys[k]);
    for (const nlohmann::json& counts :
         {j.at("objects")[0].at(keys[k]), j.at("total").at(keys[k])}) {
      EXPECT_EQ(counts.at("trials"), 2);
      EXPECT_EQ(counts.at("successes"), c.lifted[k]);
      EXPECT_EQ(counts.at("lifted"), c.lifted[k]);
      EXPECT_EQ(counts.at("disturbed"), c.lifted[k]);  // every lift, and only lifts
      EXPECT_EQ(counts.at("held_under_disturbance"), c.held[k]);
    }
    EXPECT_EQ(c.disturbed[k], c.lifted[k]);
    EXPECT_LE(c.held[k], c.lifted[k]);
  }
  EXPECT_GT(c.lifted[0] + c.lifted[1], 0) << "no lift: the test was never exercised";
  EXPECT_EQ(j.at("paper").at("adaptive").at("successes"), 231);
  EXPECT_EQ(j.at("paper").at("non_adaptive").at("successes"), 188);

  // The HTML report shows the held counts per object and in total.
  const std::string page = vsg::testing::ReadWholeFile(html);
  const std::string held_a = "data-held=\"" + std::to_string(c.held[0]) + "\" data-lifted=\"" +
                             std::to_string(c.lifted[0]) + "\" data-trials=\"2\"";
  const std::string held_n = "data-held=\"" + std::to_string(c.held[1]) + "\" data-lifted=\"" +
                             std::to_string(c.lifted[1]) + "\" data-trials=\"2\"";
  const std::size_t row = page.find("data-object=\"glue-stick\"");
  ASSERT_NE(row, std::string::npos) << page;
  const std::string object_row = page.substr(row, page.find("</tr>", row) - row);
  EXPECT_NE(object_row.find(held_a), std::string::npos) << object_row;
  EXPECT_NE(object_row.find(held_n), std::string::npos) << object_row;
  const std::size_t total = page.find("id=\"benchmark-total-0\"");
  ASSERT_NE(total, std::string::npos);
  const std::string total_row = page.substr(total, page.find("</tr>", total) - total);
  EXPECT_NE(total_row.find(held_a), std::string::npos) << total_row;
  EXPECT_NE(page.find("lifted and held under disturbance"), std::string::npos);

  // The text output of the same run (a store of its own: the same seeds give the same trials).
  const fs::path db2 = dir.path() / "t.sqlite";
  const CliResult t = RunCli(Cmd(db2, "--disturb"));
  ASSERT_EQ(t.rc, 0) << t.out << t.err;
  EXPECT_NE(t.out.find("held under disturbance: adaptive " + std::to_string(c.held[0]) +
                       "/2 non-adaptive " + std::to_string(c.held[1]) + "/2"),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("total lifted and held under disturbance"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("lifted: adaptive " + std::to_string(c.lifted[0]) + " vs non-adaptive " +
                       std::to_string(c.lifted[1]) + " (the paper's 231/240 vs 188/240"),
            std::string::npos)
      << t.out;
}

TEST(BenchmarkDisturbCliTest, WithoutTheFlagNothingIsDisturbed) {
  vsg::testing::TempDir dir("benchmark_no_disturb");
  const fs::path db = dir.path() / "n.sqlite";
  const CliResult r = RunCli(Cmd(db, "--json"));
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("disturb"), false);
  EXPECT_FALSE(j.at("total").at("adaptive").contains("held_under_disturbance"));
  const StoreCounts c = CountStore(db, false);
  EXPECT_EQ(c.disturbed[0] + c.disturbed[1], 0);
  EXPECT_EQ(c.trials[0], 2);
}

}  // namespace
