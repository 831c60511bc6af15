// Renders the report of a synthetic store in headless Chromium (Debian's `chromium`): the
// screenshot is not blank and shows the map's green and red cells, and the rendered DOM holds the
// map, the metrics table and the time series. Skips, saying why, when chromium is absent; fails
// when chromium is present but does not render.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "reports/html_report.h"
#include "reports/report_data.h"
#include "tests/reports/chromium.h"
#include "tests/reports/report_test_util.h"

namespace vsg::reports {
namespace {

// The old headless mode, no GPU (the page is SVG).
int RunChromium(const std::string& chromium, const std::filesystem::path& profile,
                const std::string& mode, const std::filesystem::path& page,
                const std::filesystem::path& stdout_file,
                const std::filesystem::path& stderr_file) {
  return test::RunChromium(chromium, test::kChromiumNoGpu, profile, mode,
                           "file://" + page.string(), stdout_file, stderr_file);
}

TEST(BrowserTest, ChromiumRendersTheMapAndTheTable) {
  const std::string chromium = test::FindChromium();
  if (chromium.empty()) {
    GTEST_SKIP() << "chromium is not installed (/usr/bin/chromium missing; "
                    "scripts/install-deps.sh --test installs it): report rendering not checked";
  }
  test::TempDir dir("browser");
  const std::filesystem::path db = dir.path() / "results.sqlite";
  test::WriteSyntheticStore(db);
  analysis::ResultsStore store(db);
  const ReportData data = LoadReportData(store);
  const std::filesystem::path page = dir.path() / "report.html";
  {
    std::ofstream out(page);
    WriteHtmlReport(data, out);
  }
  const std::filesystem::path png = dir.path() / "shot.png";
  const int rc = RunChromium(chromium, dir.path() / "profile-shot", "--screenshot=" + png.string(),
                             page, dir.path() / "shot.out", dir.path() / "shot.err");
  ASSERT_EQ(rc, 0) << "chromium failed to take a screenshot:\n"
                   << test::ReadText(dir.path() / "shot.err");
  ASSERT_TRUE(std::filesystem::exists(png)) << "chromium wrote no screenshot:\n"
                                            << test::ReadText(dir.path() / "shot.err");

  const test::Image img = test::DecodePng(test::ReadText(png));
  EXPECT_EQ(img.width, 1400);
  EXPECT_EQ(img.height, 1000);
  std::set<std::uint32_t> colours;
  int green = 0, red = 0, dark = 0;
  for (const auto& p : img.rgb) {
    const int r = p[0], g = p[1], b = p[2];
    colours.insert(static_cast<std::uint32_t>(r) << 16 | g << 8 | b);
    if (g > r + 25 && g > b + 10) ++green;
    if (r > g + 30 && r > b + 30) ++red;
    if (r + g + b < 200) ++dark;
  }
  EXPECT_GT(colours.size(), 50u) << "the screenshot looks blank";
  // The map: 5 green cells and 8 red ones, each about 26 px square (≈ 680 px).
  EXPECT_GT(green, 2000) << "no green (both succeed) cells rendered";
  EXPECT_GT(red, 2000) << "no red (adaptive only) cells rendered";
  EXPECT_GT(dark, 500) << "no text or axes rendered";

  const std::filesystem::path dom = dir.path() / "dom.html";
  const int rc2 = RunChromium(chromium, dir.path() / "profile-dom", "--dump-dom", page, dom,
                              dir.path() / "dom.err");
  ASSERT_EQ(rc2, 0) << "chromium --dump-dom failed:\n" << test::ReadText(dir.path() / "dom.err");
  const std::string text = test::ReadText(dom);
  for (const char* id :
       {"coverage-map-0", "metrics-table-0", "paper-reference", "trial-series", "inputs"}) {
    EXPECT_NE(text.find(std::string("id=\"") + id + "\""), std::string::npos)
        << id << " missing from the rendered DOM";
  }
  EXPECT_NE(text.find("<svg id=\"coverage-map-0\""), std::string::npos);
  EXPECT_NE(text.find("<table class=\"metrics\" id=\"metrics-table-0\""), std::string::npos);
}

}  // namespace
}  // namespace vsg::reports
