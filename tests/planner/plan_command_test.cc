// `vsgrasp plan` (cli/plan_command.h): text and JSON output, the plan file, exit codes and
// bad input.

#include "cli/plan_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "datasets/catalogue.h"
#include "executor/config.h"
#include "model/grasp_plan.h"

namespace vsg::cli {
namespace {

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PlanCommandTest, GlueStickThreeFingerTopWritesAValidPlan) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "vsgrasp_plan_command_test.json";
  PlanOptions o;
  o.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  o.hand = "dlr-hit-ii";
  o.object = "glue-stick";
  o.fingers = "3";
  o.approach = "top";
  o.output = file.string();
  std::ostringstream out;
  ASSERT_EQ(RunPlanCommand(o, out), kExitOk) << out.str();
  const std::string text = out.str();
  EXPECT_NE(text.find("status: solved"), std::string::npos) << text;
  EXPECT_NE(text.find("thumb spring thumb-index: rest"), std::string::npos) << text;
  EXPECT_NE(text.find("collision spring index-middle: l_safe 30.0 mm"), std::string::npos) << text;
  EXPECT_NE(text.find("why: 3-finger precision grasp from above"), std::string::npos) << text;
  const model::GraspPlan plan = model::GraspPlanFromJson(ReadFile(file), file.string());
  EXPECT_EQ(plan.hand.name, "dlr-hit-ii");
  EXPECT_EQ(plan.hand.sha256, datasets::LoadHand("dlr-hit-ii").sha256);
  EXPECT_EQ(plan.object.sha256, datasets::LoadObject("glue-stick").sha256);
  EXPECT_EQ(plan.fingers.size(), 3u);
  EXPECT_NO_THROW((void)executor::BuildExecutorConfig(plan, datasets::LoadHand("dlr-hit-ii").hand));
  std::filesystem::remove(file);
}

TEST(PlanCommandTest, JsonSummaryAndFailureExitCode) {
  PlanOptions o;
  o.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  o.hand = "dlr-hit-ii";
  o.object = "glue-stick";
  o.fingers = "2";
  o.approach = "top";
  o.json = true;
  std::ostringstream out;
  ASSERT_EQ(RunPlanCommand(o, out), kExitOk) << out.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j.at("status"), "solved");
  EXPECT_EQ(j.at("fingers").size(), 2u);
  EXPECT_EQ(j.at("epsilon").get<double>(), 0.0);
  EXPECT_EQ(j.at("thumb_springs").size(), 1u);
  EXPECT_GT(j.at("thumb_springs")[0].at("damping_ratio").get<double>(), 1.0);

  // A status other than solved is exit code 4 with the status printed: a 300 mm cube (an OFF
  // file) is wider than the hand opens.
  const std::filesystem::path cube =
      std::filesystem::temp_directory_path() / "vsgrasp_plan_command_test_cube.off";
  {
    std::ofstream f(cube);
    f << "OFF\n8 12 0\n";
    for (const char* v :
         {"-1 -1 -1", "1 -1 -1", "1 1 -1", "-1 1 -1", "-1 -1 1", "1 -1 1", "1 1 1", "-1 1 1"}) {
      double x, y, z;
      std::istringstream(v) >> x >> y >> z;
      f << 0.15 * x << " " << 0.15 * y << " " << 0.15 * z << "\n";
    }
    f << "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
         "3 2 3 7\n3 2 7 6\n3 0 4 7\n3 0 7 3\n3 1 2 6\n3 1 6 5\n";
  }
  PlanOptions large = o;
  large.object = cube.string();
  large.fingers = "auto";
  large.approach = "auto";
  std::ostringstream out2;
  EXPECT_EQ(RunPlanCommand(large, out2), kExitFailed);
  const nlohmann::json j2 = nlohmann::json::parse(out2.str());
  EXPECT_EQ(j2.at("status"), "object too large");
  EXPECT_NEAR(j2.at("finger_form").at("object_width_m").get<double>(), 0.3, 1e-9);
  std::filesystem::remove(cube);
}

TEST(PlanCommandTest, BadInputThrows) {
  PlanOptions o;
  o.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  o.hand = "no-such-hand";
  o.object = "glue-stick";
  std::ostringstream out;
  try {
    (void)RunPlanCommand(o, out);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-hand"), std::string::npos) << e.what();
  }
  o.hand = "allegro-v4";
  o.fingers = "5";
  try {
    (void)RunPlanCommand(o, out);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 4 fingers"), std::string::npos) << e.what();
  }
}

TEST(PlanCommandTest, ParsesFlags) {
  CLI::App app;
  std::function<int()> run;
  AddPlanCommand(app, run);
  const char* argv[] = {"vsgrasp",  "plan",       "--hand",    "dlr-hit-ii",
                        "--object", "glue-stick", "--fingers", "7"};
  EXPECT_THROW(app.parse(8, const_cast<char**>(argv)), CLI::ValidationError);
}

// --preshape-clearance-mm sets PlanRequest::preshape_clearance_m; the text states the request
// and each fingertip's achieved start distance; `auto` says when and why it fell back.
TEST(PlanCommandTest, PreshapeClearanceFlagAndFallbackAreReported) {
  PlanOptions o;
  o.timeout_s = 600.0;
  o.hand = "dlr-hit-ii";
  o.object = "glue-stick";
  o.fingers = "3";
  o.approach = "top";
  o.preshape_clearance_mm = 20.0;
  std::ostringstream out;
  ASSERT_EQ(RunPlanCommand(o, out), kExitOk) << out.str();
  EXPECT_NE(out.str().find("preshape clearance (requested 20.0 mm): thumb "), std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("preshape clearance 20.0 mm requested"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("finger-finger clearance "), std::string::npos) << out.str();

  o.preshape_clearance_mm = 0.0;
  try {
    (void)RunPlanCommand(o, out);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--preshape-clearance-mm 0: must be in (0, 100] mm");
  }

  PlanOptions a;
  a.timeout_s = 600.0;
  a.hand = "dlr-hit-ii";
  a.object = "spray-bottle";
  a.approach = "top";
  std::ostringstream auto_out;
  ASSERT_EQ(RunPlanCommand(a, auto_out), kExitOk) << auto_out.str();
  EXPECT_NE(auto_out.str().find("5 fingers spread the load"), std::string::npos);
  EXPECT_NE(auto_out.str().find("\n  5-finger form: no reachable grasp (5-finger top: "),
            std::string::npos)
      << auto_out.str();
  EXPECT_NE(auto_out.str().find("; fell back to 3 fingers\n"), std::string::npos) << auto_out.str();
}

// The command: `vsgrasp plan --hand dlr-hit-ii --object spray-bottle --fingers 5
// --approach top` plans the paper's 5-finger grasp.
TEST(PlanCommandTest, SprayBottleFiveFingersFromAbove) {
  PlanOptions o;
  o.timeout_s = 600.0;
  o.hand = "dlr-hit-ii";
  o.object = "spray-bottle";
  o.fingers = "5";
  o.approach = "top";
  std::ostringstream out;
  ASSERT_EQ(RunPlanCommand(o, out), kExitOk) << out.str();
  EXPECT_NE(out.str().find("5-finger top grasp, epsilon "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("collision spring ring-little"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace vsg::cli
