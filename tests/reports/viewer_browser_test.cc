// The 3D viewer page of a plan in headless Chromium (software WebGL, the network pointed at a
// closed loopback port): the canvas is drawn, the object's colour is where the camera must show
// the object and the hand's colour where it must show the palm, the fingertips the page's own
// forward kinematics placed equal model::HandKinematics', and the page asked for nothing over
// the network. Skips, saying why, without chromium or libjs-three.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/kinematics.h"
#include "reports/viewer.h"
#include "tests/reports/viewer_page_util.h"

namespace vsg::reports {
namespace {

bool ThreeJsInstalled() {
  return std::filesystem::exists(std::filesystem::path(kThreeJsDir) / "build" / "three.min.js");
}

// Both hands: their kinematic trees differ (the DLR/HIT II's coupled distal joints, the
// Allegro's boxes and joint offsets).
class ViewerBrowserTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ViewerBrowserTest, PlanPageShowsTheObjectAndTheHandWhereTheCameraMustSeeThem) {
  const std::string chromium = test::FindChromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed: the viewer is not rendered";
  if (!ThreeJsInstalled()) GTEST_SKIP() << "libjs-three is not installed";
  const datasets::LoadedPlan loaded = datasets::LoadPlan(GetParam());
  const datasets::LoadedHand hand = datasets::LoadHand(loaded.plan.hand.name);
  const datasets::LoadedObject object = datasets::LoadPlanObject(loaded);
  ViewerScene scene = MakePlanScene(hand.hand, object.object.mesh, loaded.plan);
  scene.title = "plan <test> & \"quotes\" </script>";
  const std::string page = MakeViewerPage(hand.hand, scene);
  test::TempDir dir("viewer_browser");
  const auto file = dir.path() / "plan.html";
  std::ofstream(file, std::ios::binary) << page;

  const test::Rendered r = test::Render(chromium, file, "", dir.path() / "run");
  ASSERT_FALSE(r.state.contains("error")) << r.state.dump();
  // (The DOM run's window is smaller than the screenshot's by the browser frame.)
  EXPECT_EQ(r.state["canvas"][0], test::kShotWidth);
  EXPECT_EQ(r.state["resources"], 0);
  EXPECT_TRUE(test::PageRequests(r.netlog).empty());

  const test::Image& img = r.image;
  ASSERT_EQ(img.width, test::kShotWidth);
  std::set<std::uint32_t> colours;
  int object_px = 0, hand_px = 0;
  for (const auto& p : img.rgb) {
    colours.insert(static_cast<std::uint32_t>(p[0]) << 16 | p[1] << 8 | p[2]);
    object_px += test::IsObjectColour(p) ? 1 : 0;
    hand_px += test::IsHandColour(p) ? 1 : 0;
  }
  EXPECT_GT(colours.size(), 100u) << "the canvas looks blank";
  EXPECT_GT(object_px, 1000);
  EXPECT_GT(hand_px, 1000);

  // Where the camera must show them: the object's bounding-box centre and the palm's first
  // collision shape (the palm box above the object in a top grasp).
  const nlohmann::json data = test::ViewerData(page);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3d& v : object.object.mesh.vertices) {
    lo = lo.cwiseMin(scene.X_WO * v);
    hi = hi.cwiseMax(scene.X_WO * v);
  }
  // The legend keeps its own column: the one view starts right of it.
  ASSERT_EQ(r.state["views"].size(), 1u);
  const nlohmann::json& view = r.state["views"][0];
  ASSERT_TRUE(r.state.contains("legend"));
  const nlohmann::json& legend = r.state["legend"];
  EXPECT_GE(view[0].get<double>(), legend[0].get<double>() + legend[2].get<double>())
      << "the legend covers the view";
  EXPECT_GT(view[2].get<double>(), 0.5 * test::kShotWidth);
  const Eigen::Vector2d obj_px = test::ProjectInView(data["camera"], 0.5 * (lo + hi), view);
  EXPECT_GT(test::Share(img, obj_px, 6, test::IsObjectColour), 0.5)
      << "no object colour at the object's centre, pixel " << obj_px.transpose();
  model::HandKinematics kin(hand.hand);
  kin.Update(scene.q);
  int root = -1;
  for (std::size_t l = 0; l < hand.hand.links().size(); ++l) {
    if (hand.hand.links()[l].parent_joint < 0) root = static_cast<int>(l);
  }
  ASSERT_GE(root, 0);
  ASSERT_FALSE(hand.hand.links()[root].collisions.empty());
  const Eigen::Vector3d palm_W =
      scene.X_WH * kin.X_HL(root) * hand.hand.links()[root].collisions[0].X_LG.translation();
  const Eigen::Vector2d palm_px = test::ProjectInView(data["camera"], palm_W, view);
  EXPECT_GT(test::Share(img, palm_px, 6, test::IsHandColour), 0.5)
      << "no hand colour at the palm, pixel " << palm_px.transpose();

  // The page's forward kinematics against the model's (angles rounded to 1e-4 rad in the page:
  // well under 0.1 mm at the fingertips).
  const auto& world = r.state["worlds"][0];
  ASSERT_EQ(world["tips"].size(), static_cast<std::size_t>(hand.hand.num_fingers()));
  for (int f = 0; f < hand.hand.num_fingers(); ++f) {
    const Eigen::Vector3d expected = scene.X_WH * kin.p_HS(f);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(world["tips"][f][k].get<double>(), expected[k], 1e-4)
          << hand.hand.fingers()[f].name << " axis " << k;
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(world["obj"][k].get<double>(), scene.X_WO.translation()[k], 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(Hands, ViewerBrowserTest,
                         ::testing::Values("builtin:dlr-hit-ii/glue-stick/3-finger-top",
                                           "builtin:allegro-v4/glue-stick/2-finger-top"));

// The network check finds a request when there is one (else an empty list proves nothing).
TEST(ViewerNetworkCheckTest, SeesARequestOfThePage) {
  const std::string chromium = test::FindChromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed";
  test::TempDir dir("viewer_browser_net");
  const auto file = dir.path() / "fetch.html";
  std::ofstream(file) << "<!DOCTYPE html><html><body><img src=\"http://example.invalid/x.png\"/>"
                         "<pre id=\"viewer-state\" hidden=\"hidden\"></pre></body></html>";
  const test::Rendered r = test::Render(chromium, file, "", dir.path() / "run");
  const std::vector<std::string> urls = test::PageRequests(r.netlog);
  ASSERT_EQ(urls.size() > 0, true);
  EXPECT_EQ(urls.front(), "http://example.invalid/x.png");
}

}  // namespace
}  // namespace vsg::reports
