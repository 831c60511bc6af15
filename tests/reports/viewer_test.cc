// The viewer page's data (reports/viewer.h) without a browser: rounding, escaping inside the
// script element, the plan moved to the world frame, a camera that frames the scene, and the
// errors for a missing three.js and for tracks that do not fit the hand.

#include "reports/viewer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/kinematics.h"
#include "tests/expect_throws.h"
#include "tests/reports/viewer_page_util.h"

namespace vsg::reports {
namespace {

struct Fixture {
  datasets::LoadedPlan loaded = datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top");
  datasets::LoadedHand hand = datasets::LoadHand(loaded.plan.hand.name);
  datasets::LoadedObject object = datasets::LoadPlanObject(loaded);
  ViewerScene scene = MakePlanScene(hand.hand, object.object.mesh, loaded.plan);
};

TEST(ViewerTest, MissingThreeJsNamesTheFileAndThePackage) {
  Fixture fx;
  try {
    (void)MakeViewerPage(fx.hand.hand, fx.scene, {}, "/nonexistent/three");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/three/build/three.min.js"), std::string::npos) << what;
    EXPECT_NE(what.find("install libjs-three"), std::string::npos) << what;
  }
}

TEST(ViewerTest, DataIsRoundedAndCannotEndTheScriptElement) {
  Fixture fx;
  fx.scene.title = "a</script><b>x";
  const std::string data = MakeViewerData(fx.hand.hand, fx.scene, {});
  EXPECT_EQ(data.find("</"), std::string::npos);
  const nlohmann::json d = nlohmann::json::parse(data);
  EXPECT_EQ(d["title"], "a</script><b>x");
  const auto& v = d["object"]["v"];
  const auto& mesh = fx.object.object.mesh;
  ASSERT_EQ(v.size(), 3 * mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = v[3 * i + k].get<double>();
      EXPECT_NEAR(x * 1e4, std::round(x * 1e4), 1e-6);  // a multiple of 0.1 mm
      EXPECT_LE(std::abs(x - mesh.vertices[i][k]), 0.5e-4 + 1e-12);
    }
  }
  EXPECT_EQ(d["object"]["f"].size(), 3 * mesh.triangles.size());
  // Every link of the hand, the joints parent before child.
  ASSERT_EQ(d["hand"]["links"].size(), fx.hand.hand.links().size());
  std::vector<bool> placed(fx.hand.hand.links().size(), false);
  for (const auto& r : d["hand"]["roots"]) placed[r.get<std::size_t>()] = true;
  for (const auto& j : d["hand"]["joints"]) {
    EXPECT_TRUE(placed[j["p"].get<std::size_t>()]);
    placed[j["c"].get<std::size_t>()] = true;
  }
  for (bool p : placed) EXPECT_TRUE(p);
}

TEST(ViewerTest, PlanSceneIsInTheWorldFrameAndTheCameraFramesIt) {
  Fixture fx;
  const model::GraspPlan& plan = fx.loaded.plan;
  const Eigen::Isometry3d& X_WH = plan.arm.X_WH_grasp;
  ASSERT_EQ(fx.scene.contacts.size(), plan.fingers.size());
  for (std::size_t i = 0; i < plan.fingers.size(); ++i) {
    const ViewerContact& c = fx.scene.contacts[i];
    EXPECT_LT((c.p_W_m - X_WH * plan.fingers[i].contact_point_H_m).norm(), 1e-12);
    EXPECT_NEAR(c.n_W.norm(), 1.0, 1e-9);
    ASSERT_EQ(c.path_W_m.size(), plan.fingers[i].approach_path.size());
    // The last path point is where the sphere touches the contact: one radius away.
    const int f = *fx.hand.hand.FindFinger(c.finger);
    EXPECT_NEAR((c.path_W_m.back() - c.p_W_m).norm(), fx.hand.hand.fingers()[f].sphere_radius_m,
                1e-3);
  }
  EXPECT_EQ(fx.scene.springs.size(), plan.thumb_springs.size() + plan.collision_springs.size());
  // The camera: every object vertex and every link origin of the preshaped hand inside the
  // vertical field of view's cone around the view axis.
  const ViewerCamera& cam = fx.scene.camera;
  const Eigen::Vector3d axis = (cam.target_W_m - cam.eye_W_m).normalized();
  const double half = 0.5 * cam.fov_deg * std::numbers::pi / 180.0;
  auto inside = [&](const Eigen::Vector3d& p) {
    return std::acos(std::clamp((p - cam.eye_W_m).normalized().dot(axis), -1.0, 1.0)) < half;
  };
  for (const Eigen::Vector3d& v : fx.object.object.mesh.vertices) {
    EXPECT_TRUE(inside(fx.scene.X_WO * v));
  }
  model::HandKinematics kin(fx.hand.hand);
  kin.Update(fx.scene.q);
  for (std::size_t l = 0; l < fx.hand.hand.links().size(); ++l) {
    EXPECT_TRUE(inside(X_WH * kin.X_HL(static_cast<int>(l)).translation()))
        << fx.hand.hand.links()[l].name;
  }
}

TEST(ViewerTest, PreshapeJointTheHandLacksIsNamed) {
  Fixture fx;
  model::GraspPlan plan = fx.loaded.plan;
  plan.preshape.emplace_back("no_such_joint", 0.1);
  vsg::testing::ExpectThrowsWith(
      [&] { (void)MakePlanScene(fx.hand.hand, fx.object.object.mesh, plan); }, "no_such_joint");
}

model::PoseSample Sample(const model::Hand& hand, double t, int springs) {
  model::PoseSample s;
  s.t_s = t;
  s.q = model::HandVector::Zero(hand.num_coordinates());
  s.p_contact_W_m.assign(hand.fingers().size(), Eigen::Vector3d::Zero());
  s.F_on_object_W_N.assign(hand.fingers().size(), Eigen::Vector3d::Zero());
  s.detected.assign(hand.fingers().size(), false);
  s.spring_length_m.assign(static_cast<std::size_t>(springs), 0.05);
  s.spring_force_N.assign(static_cast<std::size_t>(springs), 0.0);
  return s;
}

TEST(ViewerTest, TrackThatDoesNotFitTheHandIsRejected) {
  Fixture fx;
  const int springs = static_cast<int>(fx.loaded.plan.thumb_springs.size());
  ViewerTrack track;
  track.controller = "adaptive";
  track.poses.phase_names = {"approach"};
  track.poses.samples = {Sample(fx.hand.hand, 0.0, springs), Sample(fx.hand.hand, 0.01, springs)};
  const nlohmann::json d = nlohmann::json::parse(MakeViewerData(fx.hand.hand, fx.scene, {track}));
  EXPECT_EQ(d["tracks"][0]["t"].size(), 2u);
  EXPECT_EQ(d["tracks"][0]["q"].size(), 2u * fx.hand.hand.num_coordinates());
  ViewerTrack bad = track;
  bad.poses.samples[1].q = model::HandVector::Zero(3);
  vsg::testing::ExpectThrowsWith([&] { (void)MakeViewerData(fx.hand.hand, fx.scene, {bad}); },
                                 "sample 1: sizes do not match the hand");
  bad = track;
  bad.poses.samples[1].t_s = 0.0;
  vsg::testing::ExpectThrowsWith([&] { (void)MakeViewerData(fx.hand.hand, fx.scene, {bad}); },
                                 "times must increase");
  bad = track;
  bad.poses.samples[0].X_WO.translation().x() = std::nan("");
  vsg::testing::ExpectThrowsWith([&] { (void)MakeViewerData(fx.hand.hand, fx.scene, {bad}); },
                                 "not finite");
}

}  // namespace
}  // namespace vsg::reports
