// Objects that do not stand upright, placed at the rest pose the planner finds for them
// (planner/rest_pose.h), in the simulator: alone on the table (the hand 2 m above it) they stay
// put for 1 s (the capsule within 0.01 rad and 0.5 mm; the YCB windex bottle rocks within
// 0.2 rad), where upright the capsule tips over; and the planner's plan of the lying capsule,
// which places the mesh (loaded in its own upright frame) lying through the plan's X_HO, is
// lifted at zero error by the adaptive controller (sim::RunTrial).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "datasets/catalogue.h"
#include "executor/config.h"
#include "model/object.h"
#include "planner/plan.h"
#include "planner/rest_pose.h"
#include "sim/plant.h"
#include "sim/trial.h"
#include "tests/planner/capsule_mesh.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

model::Object Capsule() {
  // r 20 mm, 150 mm long, 16 sides, 85 g (tests/planner/rest_pose_test.cc).
  return model::MakeObject("capsule", planner::test::CapsuleMesh(0.02, 0.15, 12, 16), 0.085, 0.0,
                           0.5);
}

// X_WO turning the object by R_RO and putting its lowest vertex on the table.
Isometry3d OnTable(const model::Object& object, const Eigen::Matrix3d& R_RO) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R_RO;
  double z_min = 1e9;
  for (const Vector3d& v : object.mesh.vertices) z_min = std::min(z_min, (R_RO * v).z());
  X.translation().z() = -z_min;
  return X;
}

struct Stay {
  double tilt_rad{0.0};  ///< angle between the initial and final orientation [rad]
  double drift_m{0.0};   ///< horizontal travel of the centre of mass [m]
};

// The object alone on the table at X_WO for `duration_s`.
Stay AloneOnTable(const model::Object& object, const Isometry3d& X_WO, double duration_s) {
  PlantInitialState init;
  init.X_WH.translation() = Vector3d(0.0, 0.0, 2.0);
  init.X_WO = X_WO;
  Plant plant(testing::LoadHandFile(std::string(VSG_TEST_DATA_DIR) + "/mixed_joints_hand.urdf"),
              object, PlantConfig{}, init);
  EXPECT_EQ(plant.AdvanceBy(duration_s), StepStatus::kOk) << plant.last_error();
  const Isometry3d X_end = plant.X_WO();
  const Vector3d c0 = X_WO * object.mass.p_OCm_m, c1 = X_end * object.mass.p_OCm_m;
  return {Eigen::AngleAxisd(X_WO.linear().transpose() * X_end.linear()).angle(),
          (c1 - c0).head<2>().norm()};
}

TEST(RestPoseSimTest, TheCapsuleStaysPutAtItsRestAndTipsOverUpright) {
  const model::Object capsule = Capsule();
  const planner::RestPose rest = planner::FindRestPose(capsule.mesh.vertices, capsule.mass.p_OCm_m);
  ASSERT_TRUE(rest.verified) << rest.why_not;
  const Stay lying = AloneOnTable(capsule, OnTable(capsule, rest.R_RO), 1.0);
  std::printf("capsule at rest: tilt %.2e rad, drift %.3f mm over 1 s\n", lying.tilt_rad,
              1e3 * lying.drift_m);
  EXPECT_LT(lying.tilt_rad, 0.01);
  EXPECT_LT(lying.drift_m, 5e-4);
  const Stay upright = AloneOnTable(capsule, OnTable(capsule, Eigen::Matrix3d::Identity()), 1.0);
  std::printf("capsule upright: tilt %.2f rad, drift %.1f mm over 1 s\n", upright.tilt_rad,
              1e3 * upright.drift_m);
  EXPECT_GT(upright.tilt_rad, 0.5);
}

TEST(RestPoseSimTest, TheYcbWindexBottleStaysPutAtItsRest) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  const std::filesystem::path path =
      dir != nullptr ? std::filesystem::path(dir) / "022_windex_bottle.ply" : "";
  if (dir == nullptr || !std::filesystem::exists(path)) {
    GTEST_SKIP() << "VSG_YCB_DIR not set or without 022_windex_bottle.ply";
  }
  const model::Object bottle = datasets::LoadObject(path.string()).object;
  const planner::RestPose rest = planner::FindRestPose(bottle.mesh.vertices, bottle.mass.p_OCm_m);
  ASSERT_FALSE(rest.stands_upright);
  ASSERT_TRUE(rest.verified) << rest.why_not;
  const Stay lying = AloneOnTable(bottle, OnTable(bottle, rest.R_RO), 1.0);
  std::printf("windex at rest (tilted %.1f deg): tilt %.2e rad, drift %.3f mm over 1 s\n",
              rest.tilt_rad * 180 / std::numbers::pi, lying.tilt_rad, 1e3 * lying.drift_m);
  // Measured: it rocks about its long axis, up to 0.12 rad, its centre of mass within 1.5 mm
  // (the sim's table supports at the 2 mm band, sim::ContactConfig::mesh_rest_support_band_m;
  // at 0.5 mm it rolled 0.41 rad onto a side the support directions leave bare).
  EXPECT_LT(lying.tilt_rad, 0.2);
  EXPECT_LT(lying.drift_m, 3e-3);
}

class RestPoseTrialTest : public ::testing::TestWithParam<executor::Strategy> {};

TEST_P(RestPoseTrialTest, TheLyingCapsulesPlanIsLifted) {
  const model::Object capsule = Capsule();
  const model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  planner::PlanRequest request;
  request.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  const planner::PlanResult planned = planner::PlanGrasp(hand, capsule, request);
  ASSERT_EQ(planned.status, planner::PlanStatus::kSolved) << planned.message;
  const model::GraspPlan& plan = *planned.plan;
  // The trial places the object (its mesh in its own upright frame) at X_WH_grasp · X_HO: lying.
  EXPECT_NEAR(((plan.arm.X_WH_grasp * plan.X_HO).linear() * Vector3d::UnitZ()).z(), 0.0, 0.01);
  TrialSpec spec;  // zero position error, seed 1
  TrialConfig config;
  const TrialResult r = RunTrial(hand, capsule, plan, GetParam(), spec, config);
  std::printf("%s: %s, rise %.1f mm, tilt %.2f rad (%s)\n",
              GetParam() == executor::Strategy::kAdaptive ? "adaptive" : "non-adaptive",
              std::string(ToString(r.outcome)).c_str(), 1e3 * r.object_rise_m, r.tilt_rad,
              r.detail.c_str());
  // Asserted for the adaptive controller, the plan's target; the baseline's outcome is
  // printed (measured: dropped_on_lift at seed 1, the capsule tilting 0.14 rad in the lift).
  if (GetParam() == executor::Strategy::kAdaptive) {
    EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
    EXPECT_GE(r.object_rise_m, plan.arm.lift_height_m - config.slip_tolerance_m);
  }
  EXPECT_NE(r.outcome, TrialOutcome::kTippedOver) << r.detail;
  EXPECT_NE(r.outcome, TrialOutcome::kSimulationDiverged) << r.detail;
}

INSTANTIATE_TEST_SUITE_P(BothControllers, RestPoseTrialTest,
                         ::testing::Values(executor::Strategy::kAdaptive,
                                           executor::Strategy::kNonAdaptive));

}  // namespace
}  // namespace vsg::sim
