// A trial whose placed object overlaps the preshaped hand at the approach start, and the stall
// guard (sim/trial.h: TrialOutcome::kStartOverlap, kSimStalled; PlantConfig::max_steps_per_tick).
// Oracles: the geometry (a fingertip sphere centre put on the glue stick's axis lies R + r inside
// the stick: Plant::CalcNearestHandPart must give that depth), the outcome of both controllers,
// and the real case of issue 15: the YCB mug displaced 15,15 mm into the DLR/HIT II's preshape,
// whose integrator took 16 steps per simulated ms (47,575 steps in 0.105 s, 16 s of CPU) before
// the trial ended as tipped_over.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "model/kinematics.h"
#include "sim/plant.h"
#include "sim/trial.h"
#include "tests/sim/sim_test_util.h"
#include "tests/sim/plan_scene.h"

namespace vsg::sim {
namespace {

struct GlueStick {
  model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  model::Object object = datasets::LoadObject("glue-stick").object;
  // The hand-assembled 3-finger plan of session 8, frozen (tests/sim/data/handmade_plans/).
  model::GraspPlan plan =
      datasets::LoadPlan(vsg::sim::testing::HandmadePlan("glue-stick-3-finger-top")).plan;
  model::HandVector q_preshape =
      executor::BuildExecutorConfig(plan, hand, executor::Strategy::kAdaptive,
                                    model::TorqueSensing::kJointTorqueSensor, "test")
          .q_preshape;
  // The palm at the approach start (as RunTrial places it).
  Eigen::Isometry3d X_WH0 = [this] {
    Eigen::Isometry3d X = plan.arm.X_WH_grasp;
    X.translation() -= plan.arm.approach_distance_m * plan.arm.approach_direction_W;
    return X;
  }();
  Eigen::Isometry3d X_WO_expected = plan.arm.X_WH_grasp * plan.X_HO;
};

// A finger whose fingertip sphere centre at the approach start lies within the stick's height
// (the stick stands upright with its origin at its centre), at least R from either end face:
// the stick moved under it has the centre on its axis, R + r deep (the side is the nearest
// surface). −1 when there is none.
int FingerOverTheStick(const GlueStick& g, Eigen::Vector3d* p_W) {
  model::HandKinematics kin(g.hand);
  kin.Update(g.q_preshape);
  const double R = g.object.primitive->radius_m;
  const double half = 0.5 * g.object.primitive->height_m;
  const double z_c = g.X_WO_expected.translation().z();
  for (const model::Finger& f : g.hand.fingers()) {
    const int i = static_cast<int>(&f - g.hand.fingers().data());
    bool in_plan = false;
    for (const auto& pf : g.plan.fingers) in_plan = in_plan || pf.name == f.name;
    if (!in_plan) continue;
    const Eigen::Vector3d p = g.X_WH0 * kin.p_HS(i);
    if (std::abs(p.z() - z_c) < half - R - 0.002) {
      *p_W = p;
      return i;
    }
  }
  return -1;
}

TEST(StartOverlapTest, ATipCentreOnTheStickAxisIsRPlusRDeepAndBothControllersSettle) {
  const GlueStick g;
  ASSERT_TRUE(g.object.primitive && g.object.primitive->kind == model::Primitive::Kind::kCylinder);
  Eigen::Vector3d p_tip;
  const int f = FingerOverTheStick(g, &p_tip);
  ASSERT_GE(f, 0) << "no preshaped fingertip of the plan lies within the stick's height at the "
                     "approach start";
  const double r_tip = g.hand.fingers()[f].sphere_radius_m;
  const double R = g.object.primitive->radius_m;

  // The plant's measure, at zero error (the planner's clearance) and with the stick under the tip.
  PlantInitialState init;
  init.X_WH = g.X_WH0;
  init.q = g.q_preshape;
  init.X_WO = g.X_WO_expected;
  {
    const Plant clear(g.hand, g.object, PlantConfig{}, init);
    EXPECT_GT(clear.CalcNearestHandPart().gap_m, 0.0);
  }
  init.X_WO.translation().head<2>() = p_tip.head<2>();
  const Plant inside(g.hand, g.object, PlantConfig{}, init);
  const Plant::NearestHandPart near = inside.CalcNearestHandPart();
  EXPECT_NEAR(near.gap_m, -(R + r_tip), 1e-9);
  EXPECT_EQ(near.part, g.hand.fingers()[f].name + " fingertip");
  EXPECT_DOUBLE_EQ(inside.CalcHandObjectGap(), near.gap_m);

  // The trial: both controllers settle at t = 0 with the overlap named, nothing simulated.
  TrialConfig config;
  config.pose_noise_m = 0.0;
  config.yaw_noise_rad = 0.0;
  TrialSpec spec;
  spec.error_x_m = p_tip.x() - g.X_WO_expected.translation().x();
  spec.error_y_m = p_tip.y() - g.X_WO_expected.translation().y();
  const TrialPair pair = RunTrialPair(g.hand, g.object, g.plan, spec, config);
  for (const TrialResult* r : {&pair.adaptive, &pair.non_adaptive}) {
    EXPECT_EQ(r->outcome, TrialOutcome::kStartOverlap) << ToString(r->outcome) << ": " << r->detail;
    EXPECT_EQ(r->sim_time_s, 0.0);
    EXPECT_EQ(r->stats.steps, 0);
    EXPECT_NE(r->detail.find(g.hand.fingers()[f].name + " fingertip"), std::string::npos)
        << r->detail;
  }
  EXPECT_EQ(pair.adaptive.detail, pair.non_adaptive.detail);
  // RunTrial gives the same as the pair.
  const TrialResult one =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kNonAdaptive, spec, config);
  EXPECT_EQ(one.outcome, TrialOutcome::kStartOverlap);
  EXPECT_EQ(one.detail, pair.non_adaptive.detail);
}

TEST(StartOverlapTest, StallGuardConfigRulesNameTheField) {
  TrialConfig c;
  c.stall_steps_per_ms = 0.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = TrialConfig{};
  c.stall_window_s = -1.0;
  try {
    c.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stall_window_s"), std::string::npos) << e.what();
  }
  PlantConfig p;
  p.max_steps_per_tick = 0;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_steps_per_tick"), std::string::npos) << e.what();
  }
}

// The YCB mug (issue 15): the plan `vsgrasp plan --hand dlr-hit-ii --object 025_mug.ply` made
// on 2026-12-23 (tests/sim/data/mug_dlr_three_finger_plan.json), the mug displaced 15,15 mm.
struct Mug {
  model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  model::GraspPlan plan = model::GraspPlanFromJson(
      testing::ReadFile(std::string(VSG_TEST_DATA_DIR) + "/mug_dlr_three_finger_plan.json"),
      "mug_dlr_three_finger_plan.json");
  model::Object object;
};

std::string MugPath() {
  const char* dir = std::getenv("VSG_YCB_DIR");
  if (dir == nullptr || *dir == '\0') return "";
  const std::string p = std::string(dir) + "/025_mug.ply";
  return std::filesystem::exists(p) ? p : "";
}

TEST(StartOverlapTest, TheDisplacedYcbMugIsAStartOverlapAndWithoutTheCheckTheGuardEndsIt) {
  const std::string path = MugPath();
  if (path.empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or has no 025_mug.ply";
  Mug m;
  m.object = datasets::LoadObject(path).object;
  TrialSpec spec;
  spec.error_x_m = 0.015;
  spec.error_y_m = 0.015;
  TrialConfig config;
  const TrialPair pair = RunTrialPair(m.hand, m.object, m.plan, spec, config);
  for (const TrialResult* r : {&pair.adaptive, &pair.non_adaptive}) {
    EXPECT_EQ(r->outcome, TrialOutcome::kStartOverlap) << ToString(r->outcome) << ": " << r->detail;
    EXPECT_EQ(r->stats.steps, 0);
  }
  // Without the check the trial starts inside the wall; the guard ends it within its first
  // windows (before it, 47,575 steps and tipped_over at 0.105 s).
  config.check_start_overlap = false;
  const TrialResult r =
      RunTrial(m.hand, m.object, m.plan, executor::Strategy::kAdaptive, spec, config);
  EXPECT_EQ(r.outcome, TrialOutcome::kSimStalled) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_NE(r.detail.find("steps per simulated ms"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("arm approach"), std::string::npos) << r.detail;
  EXPECT_GT(r.peak_steps_per_ms, config.stall_steps_per_ms);
  // Ended as soon as the first window's budget (10 steps per ms × 20 ms) was spent: within one
  // tick's steps of it (the plant's per-tick limit, 1000, bounds a tick).
  const double budget = config.stall_steps_per_ms * 1e3 * config.stall_window_s;
  EXPECT_LE(r.sim_time_s, config.stall_window_s) << r.detail;
  EXPECT_GT(static_cast<double>(r.stats.steps), budget) << r.detail;
  EXPECT_LE(static_cast<double>(r.stats.steps),
            budget + static_cast<double>(config.plant.max_steps_per_tick))
      << r.detail;
  // The per-tick limit of the plant alone (no windowed guard): the same start stalls in the
  // plant's first ticks.
  config.stall_steps_per_ms = 1e9;
  config.plant.max_steps_per_tick = 5;
  const TrialResult t =
      RunTrial(m.hand, m.object, m.plan, executor::Strategy::kAdaptive, spec, config);
  EXPECT_EQ(t.outcome, TrialOutcome::kSimStalled) << ToString(t.outcome) << ": " << t.detail;
  EXPECT_NE(t.detail.find("steps in one control period"), std::string::npos) << t.detail;
  EXPECT_LT(t.sim_time_s, 0.02) << t.detail;
}

TEST(StartOverlapTest, TheYcbMugAtZeroErrorIsNotAnOverlapAndRunsAtAboutOneStepPerMs) {
  const std::string path = MugPath();
  if (path.empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or has no 025_mug.ply";
  Mug m;
  m.object = datasets::LoadObject(path).object;
  const TrialResult r =
      RunTrial(m.hand, m.object, m.plan, executor::Strategy::kAdaptive, TrialSpec{}, TrialConfig{});
  EXPECT_NE(r.outcome, TrialOutcome::kStartOverlap) << r.detail;
  EXPECT_NE(r.outcome, TrialOutcome::kSimStalled) << r.detail;
  EXPECT_GT(r.peak_steps_per_ms, 0.9);
  EXPECT_LT(r.peak_steps_per_ms, TrialConfig{}.stall_steps_per_ms) << r.detail;
}

}  // namespace
}  // namespace vsg::sim
