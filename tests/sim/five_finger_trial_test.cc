// The built-in 5-finger plan (datasets/plans/dlr-hit-ii/spray-bottle/5-finger-top.json, the
// paper's 5-finger overhead set-up: DLR/HIT II, φ50 × 200 mm spray bottle of 0.35 kg, μ 0.5)
// simulated at zero position error.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/grasp_plan.h"
#include "sim/trial.h"

namespace vsg::sim {
namespace {

constexpr char kPlan[] = "builtin:dlr-hit-ii/spray-bottle/5-finger-top";

TrialResult RunAtZeroError(executor::Strategy strategy) {
  const datasets::LoadedPlan plan = datasets::LoadPlan(kPlan);
  const model::Hand hand = datasets::LoadHand(plan.plan.hand.name).hand;
  const model::Object object = datasets::LoadObject(plan.plan.object.name).object;
  const TrialResult r = RunTrial(hand, object, plan.plan, strategy, TrialSpec{}, TrialConfig{});
  std::printf("%s %s: %s; rise %.4f m, tilt %.3f rad, displacement %.4f m, peak forces", kPlan,
              std::string(executor::ToString(strategy)).c_str(), r.detail.c_str(), r.object_rise_m,
              r.tilt_rad, r.displacement_before_lift_m);
  for (double f : r.peak_finger_force_N) std::printf(" %.2f", f);
  std::printf(" N, final forces");
  for (double f : r.final_finger_force_N) std::printf(" %.2f", f);
  std::printf(" N, grasp %s, wall %.1f s\n", r.grasp_completed ? "completed" : "not completed",
              r.wall_time_s);
  return r;
}

// What a successful lift means here: the trial's own verdict, the object rising with the hand
// by the plan's 50 mm within the trial's slip tolerance, upright (< 0.2 rad) and pushed less
// than 10 mm before the lift.
void ExpectLifted(const TrialResult& r, const model::GraspPlan& plan) {
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_TRUE(r.lifted);
  EXPECT_NEAR(r.object_rise_m, plan.arm.lift_height_m, TrialConfig{}.slip_tolerance_m);
  EXPECT_LT(r.tilt_rad, 0.2);
  EXPECT_LT(r.displacement_before_lift_m, 0.01);
}

// The thumb springs squeeze 17 mm (3.7 N each at 220 N/m, planner::CalcHoldGripForce): the
// 0.35 kg bottle (seed 1: 0.325 kg, μ 0.46) is held by friction through the lift and the hold.
// Not all five fingers hold it: the thumb can reach the bottle only 49 deg off the opposition
// of the fingers, so the thumb–index spring line meets the index's normal at about 52 deg and
// the thumb–middle line the middle's at about 34 deg, both outside the friction cone
// (atan 0.5 = 26.6 deg): those two tips slide round the bottle towards the thumb until their
// springs relax (the index never registers a contact, so phase 5 is not reached and the
// trial lifts at its 3 s grasp timeout with the fingers that touch). The thumb, ring and
// little (lines 16 deg and 2.5 deg off their normals) carry the bottle; the hold rule
// (planner::CalcHoldCapacity) counts only those three.
TEST(FiveFingerTrialTest, AdaptiveLiftsTheSprayBottleAtZeroError) {
  const TrialResult r = RunAtZeroError(executor::Strategy::kAdaptive);
  ExpectLifted(r, datasets::LoadPlan(kPlan).plan);
  ASSERT_EQ(r.final_finger_force_N.size(), 5u);
  EXPECT_GT(r.final_finger_force_N[0], 3.0);  // thumb
  EXPECT_GT(r.final_finger_force_N[3], 1.0);  // ring
  EXPECT_GT(r.final_finger_force_N[4], 1.0);  // little
  // The thumb carries the sum of the springs that hold (ring and little, ≈ 3.7 N × 1.9) and
  // stays well under the fingertip force the DLR/HIT II can give.
  for (double f : r.peak_finger_force_N) EXPECT_LT(f, 20.0);
}

// (The non-adaptive baseline does not lift this plan yet: its squeeze is the executor's
// 10 mm overshoot × K_c 300 N/m, 1.2–3.6 N per finger measured, and at the lift onset the index
// loses contact, the bottle tilts 0.08 rad and slides out. See the helper report; no test
// pins that failure.)

}  // namespace
}  // namespace vsg::sim
