// The optional arm transit of a GraspPlan (ArmMotion::transit, docs/grasp-plan.md): it reads
// and writes back byte for byte, and every rule of the schema is enforced with a message that
// names the element.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "model/grasp_plan.h"

namespace vsg::model {
namespace {

const std::string kFixture = std::string(VSG_TEST_DATA_DIR) + "/plan_three_finger_glue_stick.json";

GraspPlan Fixture() {
  std::ifstream in(kFixture);
  std::stringstream s;
  s << in.rdbuf();
  return GraspPlanFromJson(s.str(), kFixture);
}

// A 3-waypoint transit: from 0.2 m above and 0.1 m beside the approach start, turning 0.3 rad
// about z on the way, ending exactly at the approach start.
GraspPlan WithTransit() {
  GraspPlan plan = Fixture();
  const ArmMotion& arm = plan.arm;
  const Eigen::Vector3d start =
      arm.X_WH_grasp.translation() - arm.approach_distance_m * arm.approach_direction_W;
  const Eigen::Quaterniond q_end(arm.X_WH_grasp.linear());
  const Eigen::Quaterniond q_mid = Eigen::Quaterniond(
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * arm.X_WH_grasp.linear());
  auto wxyz = [](const Eigen::Quaterniond& q) {
    return std::array<double, 4>{q.w(), q.x(), q.y(), q.z()};
  };
  plan.arm.transit = {{0.0, start + Eigen::Vector3d(0.1, 0.0, 0.2), wxyz(q_mid)},
                      {0.8, start + Eigen::Vector3d(0.0, 0.0, 0.1), wxyz(q_mid)},
                      {1.5, start, wxyz(q_end)}};
  return plan;
}

std::string MessageOf(const std::function<void(GraspPlan&)>& edit) {
  GraspPlan plan = WithTransit();
  edit(plan);
  try {
    ValidateGraspPlan(plan, "t");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<valid>";
}

TEST(GraspPlanTransitTest, RoundTripsByteForByteAndIsOptional) {
  const GraspPlan plan = WithTransit();
  const std::string json = ToJson(plan);
  EXPECT_NE(json.find("\"transit\": ["), std::string::npos);
  const GraspPlan back = GraspPlanFromJson(json, "with transit");
  ASSERT_EQ(back.arm.transit.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.arm.transit[i].t_s, plan.arm.transit[i].t_s);
    EXPECT_EQ(back.arm.transit[i].p_WH_m, plan.arm.transit[i].p_WH_m);
    EXPECT_EQ(back.arm.transit[i].q_WH_wxyz, plan.arm.transit[i].q_WH_wxyz);
  }
  EXPECT_EQ(ToJson(back), json);
  // The last pose is the approach start; X_WH() turns the quaternion into that rotation.
  EXPECT_LT((back.arm.transit.back().X_WH().linear() - plan.arm.X_WH_grasp.linear())
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  // Without one the field is not written (old files stay as they are).
  EXPECT_EQ(ToJson(Fixture()).find("\"transit\""), std::string::npos);
}

TEST(GraspPlanTransitTest, EveryRuleNamesTheElement) {
  EXPECT_EQ(MessageOf([](GraspPlan&) {}), "<valid>");
  EXPECT_EQ(MessageOf([](GraspPlan& p) { p.arm.transit.resize(1); }),
            "plan 't': arm.transit: needs at least 2 waypoints, got 1");
  EXPECT_EQ(MessageOf([](GraspPlan& p) { p.arm.transit[0].t_s = 0.1; }),
            "plan 't': arm.transit[0].t_s: must be 0, got 0.1");
  EXPECT_EQ(MessageOf([](GraspPlan& p) { p.arm.transit[2].t_s = 0.8; }),
            "plan 't': arm.transit[2].t_s: must be greater than the previous waypoint's 0.8, got "
            "0.8");
  EXPECT_EQ(MessageOf([](GraspPlan& p) { p.arm.transit[1].p_WH_m.y() = std::nan(""); }),
            "plan 't': arm.transit[1].position_m[1]: must be a finite number, got nan");
  const std::string unit =
      MessageOf([](GraspPlan& p) { p.arm.transit[1].q_WH_wxyz = {0.9, 0.1, 0.0, 0.0}; });
  EXPECT_EQ(unit.rfind("plan 't': arm.transit[1].quaternion_wxyz: must be a unit quaternion", 0),
            0u)
      << unit;
  const std::string moved =
      MessageOf([](GraspPlan& p) { p.arm.transit[2].p_WH_m.z() += 0.002; });
  EXPECT_EQ(moved.rfind("plan 't': arm.transit[2]: the last waypoint must be the approach start",
                        0),
            0u)
      << moved;
  EXPECT_NE(moved.find(" mm and 0 rad away"), std::string::npos) << moved;
  const std::string turned =
      MessageOf([](GraspPlan& p) { p.arm.transit[2].q_WH_wxyz = {1, 0, 0, 0}; });
  EXPECT_NE(turned.find("the last waypoint must be the approach start"), std::string::npos)
      << turned;
}

TEST(GraspPlanTransitTest, JsonShapeErrorsNameTheField) {
  std::string json = ToJson(WithTransit());
  const std::string key = "\"quaternion_wxyz\": [";
  const std::size_t at = json.find(key, json.find("\"transit\""));
  ASSERT_NE(at, std::string::npos);
  std::string bad = json;
  bad.replace(at, key.size(), "\"orientation\": [");
  try {
    (void)GraspPlanFromJson(bad, "bad.json");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plan 'bad.json': arm.transit[0]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vsg::model
