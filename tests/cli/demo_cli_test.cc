// `vsgrasp demo`, the README's main job, end to end: the built-in default plan through a coarse
// coverage sweep of both controllers to the report, in a fresh working folder. Label `slow`
// (162 simulated trials, a few minutes in Release).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/cli/run_cli.h"

namespace {

TEST(DemoCliTest, CoarseSweepOfBothControllersAndAReport) {
  const auto dir = vsg::testing::TestDir("demo_cli");
  const vsg::testing::CliResult r = vsg::testing::RunCli("demo --json", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("plan"), "builtin:dlr-hit-ii/glue-stick/3-finger-top");
  // ±40 mm in 10 mm steps: 9 × 9 cells, one seed each, for each controller.
  for (const char* c : {"adaptive", "non_adaptive"}) {
    EXPECT_EQ(j.at(c).at("trials").get<int>(), 81) << c;
    EXPECT_EQ(j.at(c).at("missing_trials").get<int>(), 0) << c;
    // The centre cell succeeds for both (TrialTest pins zero error), so the area is at least
    // one 10 × 10 mm cell and at most the whole 90 × 90 mm grid.
    EXPECT_GE(j.at(c).at("area_m2").get<double>(), 1e-4 - 1e-12) << c;
    EXPECT_LE(j.at(c).at("area_m2").get<double>(), 0.09 * 0.09 + 1e-12) << c;
    EXPECT_GE(j.at(c).at("successes").get<int>(), 1) << c;
  }
  for (const char* f : {"coverage.txt", "coverage.json", "coverage.csv", "report.html",
                        "demo.sqlite"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "vsgrasp-demo" / f)) << f;
  }
  const std::string html = vsg::testing::ReadWholeFile(dir / "vsgrasp-demo" / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  // No URL in the report itself. The 3D viewer's page is inlined in its frame's srcdoc, with
  // three.js as Debian ships it (author links in comments, the XHTML namespace URI); that it
  // fetches nothing is checked in the browser (ReportViewBrowserTest, the network log).
  const std::size_t frame = html.find("<iframe id=\"viewer-frame\"");
  ASSERT_NE(frame, std::string::npos) << "the demo's report embeds the viewer";
  const std::size_t frame_end = html.find("></iframe>", frame);
  ASSERT_NE(frame_end, std::string::npos);
  const std::string outside = html.substr(0, frame) + html.substr(frame_end);
  EXPECT_EQ(outside.find("http://"), std::string::npos) << "the report must be self-contained";
  EXPECT_EQ(outside.find("https://"), std::string::npos) << "the report must be self-contained";
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  // A second run finds the finished sweep and only reports: no trial runs again.
  const vsg::testing::CliResult again = vsg::testing::RunCli("demo --json", dir);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out).at("adaptive").at("area_m2"),
            j.at("adaptive").at("area_m2"));
}

}  // namespace
