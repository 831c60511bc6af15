// `vsgrasp plan --optimize-tolerance`: its flags are checked before anything runs, and a search
// of a few evaluations on the glue stick writes a plan that loads and simulates, and a record
// whose best areas `vsgrasp coverage` of the written plan reproduces on the same grid and seed
// (the written plan is the evaluated one, the seeds are the coverage command's).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/run_cli.h"

namespace {

using vsg::testing::CliResult;
using vsg::testing::RunCli;
namespace fs = std::filesystem;

const std::string kPlan = "plan --hand dlr-hit-ii --object glue-stick --fingers 3 --approach top ";

#if VSG_OPTIMIZE_PART == 1
void ExpectRejected(const std::string& flags, int rc, const std::string& text) {
  const vsg::testing::TempDir dir("optimize_flags");
  const CliResult r = RunCli(kPlan + flags, dir.path());
  EXPECT_EQ(r.rc, rc) << flags << "\n" << r.out << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << flags << "\n" << r.err;
  // Rejected before the planner or the simulator ran: nothing written.
  EXPECT_TRUE(fs::is_empty(dir.path())) << flags;
}

TEST(OptimizeToleranceCliTest, RejectsBadFlagsBeforeRunning) {
  ExpectRejected("--optimize-tolerance", 3, "--optimize-tolerance: needs -o FILE");
  ExpectRejected("--optimize-tolerance -o b.json --budget-min 0", 3,
                 "--budget-min 0: must be in (0, 1440] minutes");
  ExpectRejected("--optimize-tolerance -o b.json --budget-min 2000", 3,
                 "--budget-min 2000: must be in (0, 1440] minutes");
  ExpectRejected("--optimize-tolerance -o b.json --max-evaluations 0", 3,
                 "--max-evaluations 0: must be >= 1");
  ExpectRejected("--optimize-tolerance -o b.json --jobs -1", 3, "--jobs -1: must be >= 1");
  ExpectRejected("--optimize-tolerance -o b.json --search-step-mm 0", 3,
                 "--search-step-mm 0: must be > 0");
  ExpectRejected("--optimize-tolerance -o b.json --search-range-mm 30 --search-step-mm 10", 3,
                 "the range must be an even number of steps");
  ExpectRejected("--optimize-tolerance -o b.json --search-range-mm 25 --search-step-mm 10", 3,
                 "the range must be an even number of steps");
  ExpectRejected("--optimize-tolerance -o b.json --search-record b.json", 3,
                 "--search-record 'b.json': must differ from the plan output");
  // Search settings without the search: a usage error.
  ExpectRejected("-o b.json --budget-min 3", 2, "only with --optimize-tolerance");
  ExpectRejected("-o b.json --search-record r.json", 2, "only with --optimize-tolerance");
}
#endif

nlohmann::json ReadJson(const fs::path& p) {
  return nlohmann::json::parse(vsg::testing::ReadWholeFile(p));
}

// Runs a search of `evaluations` on a grid of ±range, then checks the record and that
// `vsgrasp coverage` of the written plan on the same grid gives the best evaluation's areas.
void SearchAndReproduce(int range_mm, int evaluations) {
  const vsg::testing::TempDir dir("optimize_e2e");
  const std::string range = std::to_string(range_mm);
  const CliResult r = RunCli(kPlan + "--optimize-tolerance -o best.json --search-range-mm " +
                                 range + " --search-step-mm 10 --max-evaluations " +
                                 std::to_string(evaluations) + " --jobs 2",
                             dir.path());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  // Progress on stderr: one line per evaluation with both areas.
  EXPECT_NE(r.err.find("#0 ok: adaptive"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("eval " + std::to_string(evaluations) + "/" + std::to_string(evaluations)),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("wrote best.json, best.search.json and best.search.sqlite"),
            std::string::npos)
      << r.out;
  ASSERT_TRUE(fs::exists(dir.path() / "best.search.sqlite"));

  const nlohmann::json rec = ReadJson(dir.path() / "best.search.json");
  EXPECT_EQ(rec.at("schema"), "vsgrasp-tolerance-search/1");
  EXPECT_EQ(rec.at("algorithm").at("library"), "NLopt");
  EXPECT_EQ(rec.at("algorithm").at("name"), "LN_SBPLX");
  EXPECT_EQ(rec.at("algorithm").at("max_evaluations"), evaluations);
  EXPECT_EQ(rec.at("grid").at("range_x_m"), 1e-3 * range_mm);
  EXPECT_EQ(rec.at("grid").at("refine_levels"), range_mm > 0 ? 1 : 0);
  EXPECT_EQ(rec.at("seeds").at("base_seed"), 1);
  EXPECT_EQ(rec.at("plan_file"), "best.json");
  const nlohmann::json& params = rec.at("parameters");
  ASSERT_EQ(params.size(), 8u);
  const nlohmann::json& evals = rec.at("evaluations");
  ASSERT_EQ(evals.size(), static_cast<std::size_t>(evaluations));
  for (const nlohmann::json& e : evals) {
    // Every value within its row's bounds, in SI, by name.
    for (const nlohmann::json& p : params) {
      const double v = e.at("parameters").at(p.at("name").get<std::string>());
      EXPECT_GE(v, p.at("lower").get<double>()) << p.at("name");
      EXPECT_LE(v, p.at("upper").get<double>()) << p.at("name");
    }
    const std::string status = e.at("status");
    EXPECT_TRUE(status == "ok" || status == "cached" || status == "no_plan") << e.dump();
    EXPECT_GE(e.at("adaptive_area_m2").get<double>(), 0.0);
    EXPECT_GE(e.at("non_adaptive_area_m2").get<double>(), 0.0);
    EXPECT_GT(e.at("wall_time_s").get<double>(), 0.0);
    if (status == "no_plan") {  // a placement the planner cannot reach: area 0, the reason said
      EXPECT_EQ(e.at("adaptive_area_m2"), 0.0);
      EXPECT_EQ(e.at("trials_run"), 0);
      EXPECT_NE(e.at("message").get<std::string>().find("planner: "), std::string::npos);
    } else {
      EXPECT_EQ(e.at("plan_sha256").get<std::string>().size(), 64u);
    }
  }
  // The start is the planner's plan: evaluation 0 at the table's start values.
  for (const nlohmann::json& p : params) {
    EXPECT_EQ(evals[0].at("parameters").at(p.at("name").get<std::string>()), p.at("start"));
  }
  // The planner's threshold: 5 sigma of the 0.005 N m sensor noise after the momentum
  // observer's 50 Hz filter at 1 kHz, 0.00918 N m (PlanTest checks the formula; 0.025, 5 x the
  // raw sigma, before session 9).
  EXPECT_NEAR(evals[0].at("parameters").at("contact_threshold_N_m").get<double>(), 0.00918,
              1e-5);
  // The best is the first evaluation with the largest adaptive area.
  const int best = rec.at("best_index");
  ASSERT_GE(best, 0);
  double top = -1.0;
  int first_top = -1;
  for (std::size_t i = 0; i < evals.size(); ++i) {
    const double a = evals[i].at("adaptive_area_m2");
    if (a > top) {
      top = a;
      first_top = static_cast<int>(i);
    }
  }
  EXPECT_EQ(best, first_top);
  const nlohmann::json& b = evals[static_cast<std::size_t>(best)];

  // The written plan carries the best evaluation's values.
  const nlohmann::json plan = ReadJson(dir.path() / "best.json");
  EXPECT_EQ(plan.at("contact_detection").at("threshold_N_m"),
            b.at("parameters").at("contact_threshold_N_m"));
  double closing = 0.0;
  for (const nlohmann::json& f : plan.at("fingers")) {
    closing = std::max(closing, f.at("approach_path").back().at("t_s").get<double>());
  }
  EXPECT_DOUBLE_EQ(closing, b.at("parameters").at("closing_time_s").get<double>());

  // It loads and simulates, and the coverage command reproduces the recorded areas.
  const CliResult sim = RunCli("simulate --plan best.json --json", dir.path());
  ASSERT_TRUE(sim.rc == 0 || sim.rc == 4) << sim.out << sim.err;  // 4: the grasp failed
  const nlohmann::json trial = nlohmann::json::parse(sim.out);
  EXPECT_EQ(trial.at("outcome") == "success", sim.rc == 0) << sim.out;
  const std::string refine = range_mm > 0 ? " --refine --refine-levels 1" : "";
  const CliResult cov = RunCli("coverage --plan best.json --range-mm " + range +
                                   " --step-mm 10 --trials 1 --seed 1 --jobs 2 --json "
                                   "--db cov.sqlite" +
                                   refine,
                               dir.path());
  ASSERT_EQ(cov.rc, 0) << cov.out << cov.err;
  const nlohmann::json c = nlohmann::json::parse(cov.out);
  EXPECT_EQ(c.at("adaptive").at("area_m2"), b.at("adaptive_area_m2")) << cov.out;
  EXPECT_EQ(c.at("non_adaptive").at("area_m2"), b.at("non_adaptive_area_m2")) << cov.out;
}

#if VSG_OPTIMIZE_PART == 1
TEST(OptimizeToleranceCliTest, ABudgetSpentBeforeAnyEvaluationEndsIsExitFourWithTheStartPlan) {
  const vsg::testing::TempDir dir("optimize_budget");
  const CliResult r = RunCli(kPlan +
                                 "--optimize-tolerance -o best.json --search-range-mm 0 "
                                 "--budget-min 0.001",
                             dir.path());
  EXPECT_EQ(r.rc, 4) << r.out << r.err;
  EXPECT_NE(r.out.find("no evaluation finished within the budget"), std::string::npos) << r.out;
  const nlohmann::json rec = ReadJson(dir.path() / "best.search.json");
  EXPECT_EQ(rec.at("best_index"), -1);
  ASSERT_EQ(rec.at("evaluations").size(), 1u);
  EXPECT_EQ(rec.at("evaluations")[0].at("status"), "aborted");
  EXPECT_NE(rec.at("stop_reason").get<std::string>().find("wall-clock budget"), std::string::npos);
  // The start plan is written (unmeasured) and valid.
  const CliResult sim = RunCli("simulate --plan best.json --json", dir.path());
  EXPECT_TRUE(sim.rc == 0 || sim.rc == 4) << sim.err;
}

TEST(OptimizeToleranceCliTest, AOneCellSearchWritesAPlanTheCoverageCommandReproduces) {
  SearchAndReproduce(0, 3);
}
#else
// The refined grid (±20 mm, a 20 mm coarse pass, then the boundary at 10 mm): about 30 trials
// per evaluation, a minute or two on 2 cores (label slow).
TEST(OptimizeToleranceCliTest, ARefinedSearchWritesAPlanTheCoverageCommandReproduces) {
  SearchAndReproduce(20, 2);
}
#endif

}  // namespace
