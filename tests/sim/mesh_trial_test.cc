// A grasp on a mesh object against the same grasp on its analytic primitive: the built-in
// 3-finger plan closes on the φ30 mm glue stick given as a polygonal mesh (the plant's
// sphere–mesh contact) and as the analytic cylinder; both controllers lift it in both, the
// stick ends where the analytic one ends, the first touch comes at the same time.
#include <gtest/gtest.h>

#include <cmath>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"

namespace vsg::sim {
namespace {

TEST(MeshTrialTest, TheGlueStickAsAMeshIsGraspedAsTheAnalyticStick) {
  const model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  const model::Object analytic = datasets::LoadObject("glue-stick").object;
  model::Object mesh = analytic;
  mesh.primitive.reset();  // the plant takes the mesh path
  const model::GraspPlan plan =
      datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top").plan;
  const TrialConfig config;
  for (double error_x_m : {0.0, 0.01}) {
    TrialSpec spec;
    spec.error_x_m = error_x_m;
    const TrialPair a = RunTrialPair(hand, analytic, plan, spec, config);
    const TrialPair m = RunTrialPair(hand, mesh, plan, spec, config);
    for (const auto& [ra, rm, label] :
         {std::tuple{&a.adaptive, &m.adaptive, "adaptive"},
          std::tuple{&a.non_adaptive, &m.non_adaptive, "non-adaptive"}}) {
      SCOPED_TRACE(std::string(label) + " at x error " + std::to_string(error_x_m));
      EXPECT_EQ(ra->outcome, TrialOutcome::kSuccess) << ra->detail;
      EXPECT_EQ(rm->outcome, TrialOutcome::kSuccess) << rm->detail;
      EXPECT_EQ(rm->first_touch_finger, ra->first_touch_finger);
      // The mesh (edges ≤ 3 mm: a 32-gon) lies up to R (1 − cos(π/32)) = 72 µm inside the circle.
      EXPECT_NEAR(rm->first_touch_time_s, ra->first_touch_time_s, 0.02);
      EXPECT_NEAR(rm->object_rise_m, ra->object_rise_m, 0.003);
      EXPECT_NEAR(rm->displacement_before_lift_m, ra->displacement_before_lift_m, 0.003);
      EXPECT_LT(rm->stats.bristle_misses, 1);
    }
  }
}

}  // namespace
}  // namespace vsg::sim
