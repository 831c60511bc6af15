// `vsgrasp view` end to end: a page for a built-in plan; a missing or invalid plan is bad input
// (exit 3) with the plan loader's message; a missing three.js is named with its package.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/cli/run_cli.h"

namespace vsg::cli {
namespace {

using testing::RunCli;

TEST(ViewCliTest, WritesOneSelfContainedPageForABuiltinPlan) {
  testing::TempDir dir("view_cli");
  const auto page = dir.path() / "plan.html";
  const auto r = RunCli("view builtin:dlr-hit-ii/glue-stick/2-finger-top -o '" + page.string() + "'");
  if (r.rc == 4 && r.err.find("libjs-three") != std::string::npos) {
    GTEST_SKIP() << "libjs-three is not installed: " << r.err;
  }
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + page.string()), std::string::npos) << r.out;
  const std::string html = testing::ReadWholeFile(page);
  EXPECT_NE(html.find("<script id=\"viewer-data\" type=\"application/json\">"), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  // No element loads anything: no src= and no <link> (the scripts are inlined).
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(page.string() + ".tmp"));
}

TEST(ViewCliTest, MissingPlanIsBadInputNamingTheFile) {
  testing::TempDir dir("view_cli_missing");
  const auto page = dir.path() / "out.html";
  const auto r = RunCli("view '" + (dir.path() / "nope.json").string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("nope.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

TEST(ViewCliTest, InvalidPlanIsBadInputWithTheLoadersMessage) {
  testing::TempDir dir("view_cli_invalid");
  const auto plan = dir.path() / "bad.json";
  std::ofstream(plan) << "{\"schema\": \"vsgrasp.grasp_plan/2\", \"fingers\": [";
  const auto page = dir.path() / "out.html";
  auto r = RunCli("view '" + plan.string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed JSON"), std::string::npos) << r.err;
  std::ofstream(plan, std::ios::trunc) << "{\"schema\": \"vsgrasp.grasp_plan/2\", \"colour\": 1}";
  r = RunCli("view '" + plan.string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("plan '"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

TEST(ViewCliTest, MissingThreeJsIsNamedWithItsPackage) {
  testing::TempDir dir("view_cli_three");
  const auto page = dir.path() / "out.html";
  ::setenv("VSG_THREE_JS_DIR", "/nonexistent/three", 1);  // inherited by the command
  const auto r = RunCli("view builtin:dlr-hit-ii/glue-stick/2-finger-top -o '" + page.string() + "'");
  ::unsetenv("VSG_THREE_JS_DIR");
  EXPECT_EQ(r.rc, 4) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/three/build/three.min.js"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("install libjs-three"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

}  // namespace
}  // namespace vsg::cli
