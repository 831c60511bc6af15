// The arm's transit (planner/arm_path.h): the straight motion when it is clear, an OMPL SE(3)
// path around the object when it is not, checked here independently at a finer resolution
// than the planner's own; start poses in collision fail with the reason; PlanGrasp puts the
// transit into the plan (and reports kNoArmPath when there is none).

#include "planner/arm_path.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "model/grasp_plan.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/plan.h"
#include "tests/expect_throws.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

struct Scene {
  datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  datasets::LoadedObject object = datasets::LoadObject("glue-stick");
  ObjectGeometry geometry{object.object.mesh};
  HandCollisionChecker checker{hand.hand, geometry};
  // The φ30 × 100 mm stick standing on the table at the origin (its mesh frame is centred).
  Isometry3d X_WO = [] {
    Isometry3d X = Isometry3d::Identity();
    X.translation() = Vector3d(0, 0, 0.05);
    return X;
  }();
  // Fingers straight and abducted to the middle of their ranges: the hand reaches about
  // 0.2 m along its z axis.
  model::HandVector q = (hand.hand.lower_limits() + hand.hand.upper_limits()) / 2;
};

// Palm down (H's z axis, along which the fingers extend, pointing down in W).
Isometry3d PalmDown(const Vector3d& p_W) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

// Samples the waypoint motion (linear position, slerp orientation) at 1 mm / 0.01 rad and
// returns the smallest FCL distance of the hand to the object and the table.
double SmallestDistance(Scene& s, const std::vector<model::ArmWaypoint>& w) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Isometry3d A = w[i - 1].X_WH(), B = w[i].X_WH();
    const Quaterniond qa(A.linear()), qb(B.linear());
    const double length = (B.translation() - A.translation()).norm();
    const int n = std::max(
        {1, static_cast<int>(std::ceil(length / 0.001)),
         static_cast<int>(std::ceil(qa.angularDistance(qb) / 0.01))});
    for (int k = 0; k <= n; ++k) {
      const double u = static_cast<double>(k) / n;
      Isometry3d X = Isometry3d::Identity();
      X.translation() = A.translation() + u * (B.translation() - A.translation());
      X.linear() = qa.slerp(u, qb).toRotationMatrix();
      least = std::min(least, s.checker.CalcMinimumDistance(s.q, X, s.X_WO).distance_m);
    }
  }
  return least;
}

void ExpectEnds(const ArmTransit& t, const Isometry3d& start, const Isometry3d& goal) {
  ASSERT_GE(t.waypoints.size(), 2u);
  EXPECT_EQ(t.waypoints.front().t_s, 0.0);
  EXPECT_LT((t.waypoints.front().X_WH().matrix() - start.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.waypoints.back().X_WH().matrix() - goal.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  for (std::size_t i = 1; i < t.waypoints.size(); ++i) {
    EXPECT_GT(t.waypoints[i].t_s, t.waypoints[i - 1].t_s);
  }
  EXPECT_EQ(t.duration_s, t.waypoints.back().t_s);
}

TEST(ArmTransitTest, ClearStraightMotionIsKeptAndTimedBySpeed) {
  Scene s;
  const Isometry3d start = PalmDown({0.3, 0.0, 0.45});
  const Isometry3d goal = PalmDown({0.0, 0.0, 0.35});  // fingertips 50 mm above the stick
  ArmTransitConfig config;
  const ArmTransit t = PlanArmTransit(s.checker, s.q, start, goal, s.X_WO, config);
  ASSERT_TRUE(t.solved) << t.message;
  EXPECT_TRUE(t.straight) << t.message;
  ASSERT_EQ(t.waypoints.size(), 2u);
  ExpectEnds(t, start, goal);
  // No turn: the duration is the length over the speed limit.
  const double length = std::hypot(0.3, 0.1);
  EXPECT_NEAR(t.duration_s, length / config.max_speed_m_per_s, 1e-12);
  EXPECT_GE(SmallestDistance(s, t.waypoints), config.clearance_m);
  EXPECT_NEAR(t.min_clearance_m, SmallestDistance(s, t.waypoints), 2e-3);
}

TEST(ArmTransitTest, BlockedStraightMotionGoesAroundTheObject) {
  Scene s;
  // Both ends with the fingertips at 0.05-0.06 m height, one on each side of the stick: the
  // straight motion would sweep the fingers through it.
  const Isometry3d start = PalmDown({0.25, 0.0, 0.26});
  const Isometry3d goal = PalmDown({-0.25, 0.0, 0.26});
  ArmTransitConfig config;
  config.ompl_time_s = 10.0;  // sanitizer builds are 10-30x slower
  const ArmTransit t = PlanArmTransit(s.checker, s.q, start, goal, s.X_WO, config);
  ASSERT_TRUE(t.solved) << t.message;
  EXPECT_FALSE(t.straight);
  EXPECT_NE(t.message.find("the straight motion comes"), std::string::npos) << t.message;
  EXPECT_NE(t.message.find("OMPL RRT-Connect SE(3)"), std::string::npos) << t.message;
  ExpectEnds(t, start, goal);
  // The straight motion really is blocked, and the plan is clear at 5x the planner's resolution.
  model::ArmWaypoint a = t.waypoints.front(), b = t.waypoints.back();
  b.t_s = 1.0;
  EXPECT_LT(SmallestDistance(s, {a, b}), config.clearance_m);
  EXPECT_GE(SmallestDistance(s, t.waypoints), config.clearance_m - 1e-4);
  // Every segment within the speed and turn limits.
  for (std::size_t i = 1; i < t.waypoints.size(); ++i) {
    const Isometry3d A = t.waypoints[i - 1].X_WH(), B = t.waypoints[i].X_WH();
    const double dt = t.waypoints[i].t_s - t.waypoints[i - 1].t_s;
    EXPECT_LE((B.translation() - A.translation()).norm() / dt,
              config.max_speed_m_per_s * (1 + 1e-9));
    EXPECT_LE(Quaterniond(A.linear()).angularDistance(Quaterniond(B.linear())) / dt,
              config.max_turn_rad_per_s * (1 + 1e-9));
  }
}

TEST(ArmTransitTest, StartInCollisionFailsNamingTheShape) {
  Scene s;
  const Isometry3d start = PalmDown({0.0, 0.0, 0.12});  // fingers through the stick and table
  const Isometry3d goal = PalmDown({0.0, 0.0, 0.35});
  const ArmTransit t = PlanArmTransit(s.checker, s.q, start, goal, s.X_WO);
  EXPECT_FALSE(t.solved);
  EXPECT_TRUE(t.waypoints.empty());
  EXPECT_EQ(t.message.rfind("the start pose is in collision (link '", 0), 0u) << t.message;
}

TEST(ArmTransitTest, BadInputIsRejectedNamingTheField) {
  Scene s;
  const Isometry3d goal = PalmDown({0.0, 0.0, 0.35});
  ArmTransitConfig config;
  config.clearance_m = -1.0;
  testing::ExpectThrowsWith(
      [&] { (void)PlanArmTransit(s.checker, s.q, goal, goal, s.X_WO, config); },
      "ArmTransitConfig: clearance_m = -1 must be finite and positive");
  Isometry3d skew = goal;
  skew.linear()(0, 1) = 0.5;
  testing::ExpectThrowsWith(
      [&] { (void)PlanArmTransit(s.checker, s.q, skew, goal, s.X_WO); },
      "PlanArmTransit: X_WH_start must be a finite rigid transform");
  testing::ExpectThrowsWith(
      [&] {
        (void)PlanArmTransit(s.checker, model::HandVector::Zero(3), goal, goal, s.X_WO);
      },
      "PlanArmTransit: q_preshape must have 15 finite coordinates");
}

// PlanGrasp: by default the arm comes straight down from 0.2 m above the approach start; the
// transit is in the plan (and its JSON) and ends at the approach start.
TEST(ArmTransitTest, PlanGraspPutsTheTransitIntoThePlan) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject object = datasets::LoadObject("glue-stick");
  PlanRequest request;
  request.fingers = FingerForm::kThree;
  request.approach = model::Approach::kTop;
  request.timeout_s = 600.0;
  const PlanResult r = PlanGrasp(hand.hand, object.object, request);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::ArmMotion& arm = r.plan->arm;
  ASSERT_EQ(arm.transit.size(), 2u);
  EXPECT_TRUE(r.straight_arm_transit);
  const Vector3d approach_start =
      arm.X_WH_grasp.translation() - arm.approach_distance_m * arm.approach_direction_W;
  EXPECT_LT((arm.transit.back().p_WH_m - approach_start).norm(), 1e-12);
  EXPECT_LT((arm.transit.front().p_WH_m - approach_start - Vector3d(0, 0, 0.2)).norm(), 1e-12);
  EXPECT_GE(r.arm_transit_clearance_m, request.arm_transit.clearance_m);
  // A side grasp's approach starts next to the table: the transit keeps what its end has.
  PlanRequest side = request;
  side.approach = model::Approach::kSide;
  const PlanResult s = PlanGrasp(hand.hand, object.object, side);
  ASSERT_EQ(s.status, PlanStatus::kSolved) << s.message;
  ASSERT_FALSE(s.plan->arm.transit.empty());
  EXPECT_LT(s.arm_transit_clearance_m, side.arm_transit.clearance_m);
  EXPECT_GT(s.arm_transit_clearance_m, 0.0);
  EXPECT_NE(r.plan->rationale.find("Arm transit: 2 poses"), std::string::npos);
  const std::string json = model::ToJson(*r.plan);
  EXPECT_NE(json.find("\"transit\""), std::string::npos);
  const model::GraspPlan back = model::GraspPlanFromJson(json, "transit plan");
  EXPECT_EQ(model::ToJson(back), json);
  ASSERT_EQ(back.arm.transit.size(), 2u);
  EXPECT_EQ(back.arm.transit[1].q_WH_wxyz, arm.transit[1].q_WH_wxyz);

  // A start pose with the fingers in the table: no arm path, no plan, the reason.
  request.arm_start_position_W_m = Vector3d(0.2, 0.0, 0.05);
  const PlanResult blocked = PlanGrasp(hand.hand, object.object, request);
  EXPECT_EQ(blocked.status, PlanStatus::kNoArmPath);
  EXPECT_EQ(ToString(blocked.status), "no arm path");
  EXPECT_FALSE(blocked.plan.has_value());
  EXPECT_NE(blocked.message.find("no collision-free arm transit from the start pose: the start "
                                 "pose is in collision"),
            std::string::npos)
      << blocked.message;
}

}  // namespace
}  // namespace vsg::planner
