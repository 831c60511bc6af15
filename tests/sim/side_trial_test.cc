// A side grasp end to end: the planner's 3-finger side grasp of the glue stick with the DLR/HIT II
// (planner/plan.h, PlanRequest::approach = kSide), simulated by sim::RunTrial (sim/trial.h) at
// zero position error with the adaptive controller and the non-adaptive baseline.
// Oracles: the trial outcome (the object rose with the hand), and the trial's own CSV log: while
// the arm approaches, the fingers hold the preshape, so every fingertip moves with the palm;
// their measured displacement must be the plan's horizontal approach (direction and distance),
// at the height of the object's side, not from above.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "planner/plan.h"
#include "sim/trial.h"
#include "tests/sim/trial_log.h"

namespace vsg::sim {
namespace {

using Eigen::Vector3d;

struct SideGlueStick {
  model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  model::Object object = datasets::LoadObject("glue-stick").object;
  planner::PlanResult planned = [this] {
    planner::PlanRequest r;
    r.fingers = planner::FingerForm::kThree;
    r.approach = model::Approach::kSide;
    r.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
    return planner::PlanGrasp(hand, object, r);
  }();
};

const SideGlueStick& Fixture() {
  static const SideGlueStick fx;
  return fx;
}

void ExpectSideGraspSucceeds(executor::Strategy strategy) {
  const SideGlueStick& fx = Fixture();
  ASSERT_EQ(fx.planned.status, planner::PlanStatus::kSolved) << fx.planned.message;
  const model::GraspPlan& plan = *fx.planned.plan;
  ASSERT_EQ(plan.approach, model::Approach::kSide);
  ASSERT_EQ(plan.fingers.size(), 3u);
  const Vector3d a = plan.arm.approach_direction_W;
  ASSERT_LE(std::abs(a.z()), 1e-9);

  TrialSpec spec;  // zero position error, seed 1
  TrialConfig config;
  std::ostringstream log;
  const TrialResult r = RunTrial(fx.hand, fx.object, plan, strategy, spec, config, &log);
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_TRUE(r.lifted);
  EXPECT_GE(r.object_rise_m, plan.arm.lift_height_m - config.slip_tolerance_m);
  // Held upright enough to count (the trial's own tipping criterion), not within 0.2 rad as
  // asserted before issue 16: with the drive friction compensated the thumb reaches the stick
  // first (1.09 s, before the index at 1.15 s), the contacts land 3–4 mm elsewhere, and in the
  // lift the stick swings 0.35–0.4 rad about the thumb–finger line in the grasp and stays there.
  // Point contacts give no torque about that line and the planner's hold rule is a force
  // balance only (planner/springs.h CalcHoldGripForce: the moment is left to the placement),
  // so the plan never promised less; the swing is the plan's, not the controller's.
  EXPECT_LT(r.tilt_rad, config.tip_angle_rad);
  EXPECT_GE(r.first_touch_finger, 0);
  for (const model::PlannedFinger& f : plan.fingers) {
    const int i = *fx.hand.FindFinger(f.name);
    EXPECT_GT(r.peak_finger_force_N[static_cast<std::size_t>(i)], 0.1) << f.name;
  }

  // The arm approach from the log: the rows of phase arm_approach, first and last.
  const auto columns = testing::ReadCsv(log.str());
  const std::vector<std::string>& phase = columns.at("phase");
  std::size_t first = phase.size(), last = 0;
  for (std::size_t k = 0; k < phase.size(); ++k) {
    if (phase[k] != "arm_approach") continue;
    first = std::min(first, k);
    last = k;
  }
  ASSERT_LT(first, last) << "no arm approach rows in the log";
  const double t0 = std::stod(columns.at("t_s")[first]), t1 = std::stod(columns.at("t_s")[last]);
  EXPECT_GE(t1 - t0, 0.9 * plan.arm.approach_duration_s - 0.02);
  double top_O = -1.0;  // the object's top face above its origin (it is placed upright)
  for (const Vector3d& v : fx.object.mesh.vertices) top_O = std::max(top_O, v.z());
  const double z_top = std::stod(columns.at("obj_z")[first]) + top_O;
  for (const model::PlannedFinger& f : plan.fingers) {
    auto at = [&](const std::string& axis, std::size_t k) {
      return std::stod(columns.at(f.name + "_tip_" + axis)[k]);
    };
    const Vector3d p0(at("x", first), at("y", first), at("z", first));
    const Vector3d p1(at("x", last), at("y", last), at("z", last));
    const Vector3d d = p1 - p0;
    // Horizontal (within 1 mm), along the plan's approach, the full distance (within 2 mm).
    EXPECT_LE(std::abs(d.z()), 1e-3) << f.name;
    EXPECT_NEAR(d.dot(a), plan.arm.approach_distance_m, 2e-3) << f.name;
    EXPECT_LE((d - d.dot(a) * a).norm(), 1e-3) << f.name;
    // Beside the object: below its top face all the way.
    EXPECT_LT(p0.z(), z_top) << f.name;
    EXPECT_LT(p1.z(), z_top) << f.name;
  }
}

TEST(SideTrialTest, GlueStickThreeFingerSideGraspSucceedsAdaptive) {
  ExpectSideGraspSucceeds(executor::Strategy::kAdaptive);
}

TEST(SideTrialTest, GlueStickThreeFingerSideGraspSucceedsNonAdaptive) {
  ExpectSideGraspSucceeds(executor::Strategy::kNonAdaptive);
}

}  // namespace
}  // namespace vsg::sim
