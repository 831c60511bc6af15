// The 3D viewer inside `vsgrasp report`, in headless Chromium (software WebGL, the network
// pointed at a closed loopback port), on a 3 x 3 map recorded with --record-tracks all: the
// report opens on the time-series trial (the page says which set it shows), both controllers
// side by side right of the legend, the hand and the object drawn inside the viewer's frame;
// `#cell=10,0&t=end` shows that cell's trials (the state names the set, the report's section
// says it in data-shown, the pixels of the frame change); the page fetches nothing. Resumed
// with --record-tracks boundary the same map keeps only the chosen trial's pair: the report
// then says a cell has no track. Skips without chromium or libjs-three.

#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/results_store.h"
#include "reports/report_data.h"
#include "tests/cli/run_cli.h"
#include "tests/reports/viewer_page_util.h"

namespace vsg::cli {
namespace {

using reports::test::Image;

// Pixels inside the frame rectangle [left, top, width, height] satisfying `pred`.
template <class Pred>
int CountInFrame(const Image& img, const nlohmann::json& frame, Pred pred) {
  const int x0 = static_cast<int>(frame[0].get<double>()),
            y0 = static_cast<int>(frame[1].get<double>());
  const int x1 = x0 + static_cast<int>(frame[2].get<double>());
  const int y1 = y0 + static_cast<int>(frame[3].get<double>());
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) {
      n += pred(img.rgb[static_cast<std::size_t>(y) * img.width + x]) ? 1 : 0;
    }
  }
  return n;
}

constexpr int kWidth = 1200;
constexpr int kHeight = 4000;  // the whole report, no scrolling

TEST(ReportViewBrowserTest, OpensOnTheChosenTrialAndACellShowsItsTrials) {
  const std::string chromium = reports::test::FindChromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed: the viewer is not rendered";
  testing::TempDir dir("report_view_browser");
  const auto db = dir.path() / "all.sqlite";
  const std::string sweep =
      "coverage --plan builtin:dlr-hit-ii/glue-stick/3-finger-top --range-mm 10 --step-mm 10 "
      "--trials 1 --jobs 2 --no-progress --db '" +
      db.string() + "' --record-tracks ";
  auto r = testing::RunCli(sweep + "all");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  const auto page = dir.path() / "report.html";
  r = testing::RunCli("report '" + db.string() + "' -o '" + page.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  if (r.out.find("libjs-three") != std::string::npos) GTEST_SKIP() << r.out;
  EXPECT_NE(r.out.find("viewer: 9 cells with 3D tracks"), std::string::npos) << r.out;
  const std::string html = testing::ReadWholeFile(page);
  // One viewer page (three.js inlined once), in the frame's srcdoc.
  std::size_t pages = 0;
  for (std::size_t p = 0; (p = html.find("id=&quot;viewer-data&quot;", p)) != std::string::npos;
       ++p)
    ++pages;
  EXPECT_EQ(pages, 1u);
  std::string chosen;
  {
    const analysis::ResultsStore store(db, analysis::StoreAccess::kReadOnly);
    const auto series = store.GetTimeSeries(1);
    ASSERT_EQ(series.size(), 1u);
    chosen =
        reports::CellViewId(series[0].first.trial.error_x_m, series[0].first.trial.error_y_m, 0);
  }
  ASSERT_NE(chosen, "10,0");  // (the zero-error cell on this all-success map)

  const auto first =
      reports::test::Render(chromium, page, "", dir.path() / "first", kWidth, kHeight);
  const auto cell = reports::test::Render(chromium, page, "#cell=10,0&t=end", dir.path() / "cell",
                                          kWidth, kHeight);
  for (const auto* s : {&first, &cell}) {
    ASSERT_FALSE(s->state.contains("error")) << s->state.dump();
    ASSERT_TRUE(s->state.contains("frame")) << s->state.dump();
    EXPECT_EQ(s->state["resources"], 0);
    EXPECT_TRUE(reports::test::PageRequests(s->netlog).empty());
  }
  EXPECT_EQ(first.state["set"], chosen);
  EXPECT_NE(first.dom.find("data-shown=\"" + chosen + "\""), std::string::npos);
  EXPECT_EQ(cell.state["set"], "10,0");
  EXPECT_NE(cell.dom.find("data-shown=\"10,0\""), std::string::npos);
  EXPECT_DOUBLE_EQ(cell.state["time"].get<double>(), cell.state["end"].get<double>());
  // Both controllers side by side, right of the legend.
  ASSERT_EQ(first.state["views"].size(), 2u);
  const nlohmann::json& legend = first.state["legend"];
  EXPECT_GE(first.state["views"][0][0].get<double>(),
            legend[0].get<double>() + legend[2].get<double>());
  // The shown cell's object sits at its error (+10 mm in x from the chosen cell's).
  const double dx = cell.state["worlds"][0]["obj"][0].get<double>() -
                    first.state["worlds"][0]["obj"][0].get<double>();
  EXPECT_NEAR(dx, 0.010, 0.003);

  const nlohmann::json& frame = first.state["frame"];
  EXPECT_GT(CountInFrame(first.image, frame, reports::test::IsObjectColour), 500)
      << "the object is not drawn in the viewer";
  EXPECT_GT(CountInFrame(first.image, frame, reports::test::IsHandColour), 1000)
      << "the hand is not drawn in the viewer";
  // The cell's trials at their end (lifted) look different from the chosen trial at its start.
  ASSERT_EQ(first.image.width, cell.image.width);
  ASSERT_EQ(first.image.height, cell.image.height);
  int changed = 0;
  const int x0 = static_cast<int>(frame[0].get<double>()),
            y0 = static_cast<int>(frame[1].get<double>());
  for (int y = y0; y < std::min(first.image.height, y0 + static_cast<int>(frame[3].get<double>()));
       ++y) {
    for (int x = x0; x < std::min(first.image.width, x0 + static_cast<int>(frame[2].get<double>()));
         ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * first.image.width + x;
      changed += first.image.rgb[k] != cell.image.rgb[k] ? 1 : 0;
    }
  }
  EXPECT_GT(changed, 5000) << "showing the cell changed " << changed << " pixels of the viewer";

  // Resumed with `boundary`: only the chosen trial's pair keeps its track.
  r = testing::RunCli(sweep + "boundary --resume");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  const auto page2 = dir.path() / "boundary.html";
  r = testing::RunCli("report '" + db.string() + "' -o '" + page2.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("viewer: 1 cells with 3D tracks"), std::string::npos) << r.out;
  const auto none =
      reports::test::Render(chromium, page2, "#cell=10,0", dir.path() / "none", kWidth, kHeight);
  EXPECT_EQ(none.state["set"], chosen);
  EXPECT_NE(none.dom.find("cell 10,0 mm: no 3D track stored"), std::string::npos);
}

}  // namespace
}  // namespace vsg::cli
