// `vsgrasp simulate --view` in headless Chromium (software WebGL, the network pointed at a
// closed loopback port): a lifted trial scrubbed to its end (#t=end) shows the object higher on
// the screen than at its start, by about what the camera makes of the recorded rise; the hand
// is drawn; the page asks for nothing over the network. Skips without chromium or libjs-three.

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli/run_cli.h"
#include "tests/reports/viewer_page_util.h"

namespace vsg::cli {
namespace {

using reports::test::Image;

// Mean pixel row and count of the object's colour.
std::pair<double, int> ObjectRow(const Image& img) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (reports::test::IsObjectColour(img.rgb[static_cast<std::size_t>(y) * img.width + x])) {
        sum += y;
        ++n;
      }
    }
  }
  return {n ? sum / n : 0.0, n};
}

TEST(ViewBrowserTest, ScrubbedToTheEndTheLiftedObjectIsHigherOnTheScreen) {
  const std::string chromium = reports::test::FindChromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed: the viewer is not rendered";
  testing::TempDir dir("view_browser");
  const auto page = dir.path() / "trial.html";
  const auto r = testing::RunCli(
      "simulate --plan builtin:dlr-hit-ii/glue-stick/3-finger-top --error-mm 0,0 --json --view '" +
      page.string() + "'");
  if (r.rc == 4 && r.err.find("libjs-three") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.rc, 0) << r.err << r.out;  // the zero-error adaptive trial lifts
  const std::string html = testing::ReadWholeFile(page);
  const nlohmann::json data = reports::test::ViewerData(html);

  // One track alone (#track=0) so the canvas is the whole window and the projection is known.
  const auto start = reports::test::Render(chromium, page, "#t=0&track=0", dir.path() / "start");
  const auto end = reports::test::Render(chromium, page, "#t=end&track=0", dir.path() / "end");
  for (const auto* s : {&start, &end}) {
    ASSERT_FALSE(s->state.contains("error")) << s->state.dump();
    EXPECT_EQ(s->state["resources"], 0);
    EXPECT_TRUE(reports::test::PageRequests(s->netlog).empty());
    EXPECT_EQ(s->state["shown"].size(), 1u);
  }
  const nlohmann::json& track = data["tracks"][0];
  const std::size_t last = track["t"].size() - 1;
  // The page's end is the later of the two trials; track 0 shows its last sample there.
  EXPECT_DOUBLE_EQ(end.state["worlds"][0]["t"].get<double>(), track["t"][last].get<double>());
  EXPECT_DOUBLE_EQ(start.state["time"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(start.state["worlds"][0]["t"].get<double>(), track["t"][0].get<double>());

  int hand_px = 0;
  for (const auto& p : end.image.rgb) hand_px += reports::test::IsHandColour(p) ? 1 : 0;
  EXPECT_GT(hand_px, 1000) << "the hand is not drawn";
  const auto [row0, n0] = ObjectRow(start.image);
  const auto [row1, n1] = ObjectRow(end.image);
  ASSERT_GT(n0, 500);
  ASSERT_GT(n1, 500);
  // What the camera makes of the recorded object positions at the two instants.
  auto at = [&](std::size_t k) {
    return Eigen::Vector3d(track["obj"][7 * k], track["obj"][7 * k + 1], track["obj"][7 * k + 2]);
  };
  const double predicted_px =
      reports::test::Project(data["camera"], at(0), reports::test::kShotWidth,
                             reports::test::kShotHeight)
          .y() -
      reports::test::Project(data["camera"], at(last), reports::test::kShotWidth,
                             reports::test::kShotHeight)
          .y();
  ASSERT_GT(predicted_px, 40.0) << "the lift should move the object on the screen";
  EXPECT_GT(row0 - row1, 0.5 * predicted_px) << "object rows: start " << row0 << ", end " << row1
                                             << ", predicted rise " << predicted_px << " px";
  EXPECT_LT(row0 - row1, 1.5 * predicted_px);
}

}  // namespace
}  // namespace vsg::cli
