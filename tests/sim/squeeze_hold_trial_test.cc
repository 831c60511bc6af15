// ExecutorConfig::hold_planned_squeeze on the trial that showed the need for it: the planner's
// 3-finger glue-stick plan (the built-in one, DLR/HIT II), the stick 25 mm towards the fingers,
// seed 1. The index and middle touch first and push the stick back; before the squeeze hold
// the springs drew the thumb in only until the thumb–index spring was at 35.8 mm against its
// 34.6 mm rest length (0.26–0.30 N, within the thumb's drive friction), the thumb stopped
// about 1 mm short of the stick, and the stick was lifted between the index and the middle
// with the thumb at 0 N: dropped_on_lift, "not held between the thumb and a finger". With the
// hold, the thumb keeps closing until it presses on the stick with the planned squeeze.
#include <gtest/gtest.h>

#include <string>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"

namespace vsg::sim {
namespace {

TEST(SqueezeHoldTrialTest, TheThumbReachesAStickPushedTowardsTheFingers) {
  const datasets::LoadedPlan plan =
      datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top");
  const model::Hand hand = datasets::LoadHand(plan.plan.hand.name).hand;
  const model::Object object = datasets::LoadObject(plan.plan.object.name).object;
  TrialSpec spec;
  spec.error_x_m = -0.025;
  spec.seed = 1;
  const TrialResult r =
      RunTrial(hand, object, plan.plan, executor::Strategy::kAdaptive, spec, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  const int thumb = *hand.FindFinger("thumb");
  const int index = *hand.FindFinger("index");
  ASSERT_EQ(hand.fingers()[r.first_contact_finger].name, "index") << "not the trial measured";
  // The planned squeeze is K (d_p − l_0) = 2.2 N per thumb spring for this plan; the thumb
  // opposes two of them. 1 N is well above the 0.05 N a touch counts at and well below what
  // the two springs pull with.
  EXPECT_GT(r.final_finger_force_N[thumb], 1.0);
  EXPECT_GT(r.final_finger_force_N[index], 0.5);
}

}  // namespace
}  // namespace vsg::sim
