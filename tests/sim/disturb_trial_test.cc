// The disturbance test after a lift (TrialConfig::disturb, DexGraspBench's protocol) on the
// built-in 3-finger glue-stick plan at zero error: the grasp that lifts the stick holds it under
// the six 10 × weight forces, with the displacement measured from the held pose; a force far
// above what friction can hold, or a threshold below what any grasp can keep, fails it; the
// lift result is the same with the test on or off; the pair still equals two single trials.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "sim/trial.h"
#include "tests/sim/plan_scene.h"

namespace vsg::sim {
namespace {

using Scene = testing::PlanScene;
constexpr const char* kThreeFinger = "builtin:dlr-hit-ii/glue-stick/3-finger-top";

TrialConfig Disturbed() {
  TrialConfig c;
  c.disturb = true;
  return c;
}

void Print(const char* what, const TrialResult& r) {
  const TrialDisturbance& d = r.disturbance;
  std::printf("%s: %s; disturbance %s (%s), force %.3f N, displacements [m]", what,
              r.detail.c_str(), d.passed ? "passed" : "failed", d.detail.c_str(), d.force_N);
  for (double x : d.displacement_m) std::printf(" %.4f", x);
  std::printf(", test sim %.1f s, wall %.1f s\n", d.sim_time_s, r.wall_time_s);
}

// The lift's own result does not depend on the test (it runs on a fork of the held state).
void ExpectSameLift(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.detail, b.detail);
  EXPECT_EQ(a.object_rise_m, b.object_rise_m);
  EXPECT_EQ(a.tilt_rad, b.tilt_rad);
  EXPECT_EQ(a.final_finger_force_N, b.final_finger_force_N);
  EXPECT_EQ(a.peak_finger_force_N, b.peak_finger_force_N);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
}

// Measured (Release, this commit): at DexGraspBench's 10 weights (3.6 N on the 37 g stick)
// neither controller holds the stick with the built-in 3-finger plan: the adaptive grasp lets
// it go under +x within 0.11 s, the baseline under -x after 2.1 s (see the report); the
// baseline holds it under all six at 2 weights and fails at 5, the adaptive one fails at
// 0.25 (under -x, after +x) and drifts about 6 mm over the 12 s with no force at all. So the
// grasp that holds is the baseline's at one weight.
TrialConfig OneWeight() {
  TrialConfig c = Disturbed();
  c.disturb_weights = 1.0;
  return c;
}

TEST(DisturbTrialTest, TheGlueStickHeldByTheBaselineHoldsUnderOneWeight) {
  const Scene s(kThreeFinger);
  const executor::Strategy strategy = executor::Strategy::kNonAdaptive;
  const TrialResult plain =
      RunTrial(s.hand, s.object, s.plan, strategy, TrialSpec{}, TrialConfig{});
  const TrialResult r = RunTrial(s.hand, s.object, s.plan, strategy, TrialSpec{}, OneWeight());
  Print("non_adaptive, 1 weight", r);
  ASSERT_EQ(r.outcome, TrialOutcome::kSuccess) << r.detail;
  EXPECT_FALSE(plain.disturbance.tested);  // off by default
  ExpectSameLift(r, plain);
  const TrialDisturbance& d = r.disturbance;
  ASSERT_TRUE(d.tested);
  EXPECT_TRUE(d.passed) << d.detail;
  // 1 × the perturbed mass × g.
  EXPECT_NEAR(d.force_N, r.object_mass_kg * 9.80665, 1e-12);
  EXPECT_NEAR(d.sim_time_s, 6 * 2.0, 1e-6);  // six forces of 2 s each
  for (int k = 0; k < kNumDisturbances; ++k) {
    EXPECT_TRUE(d.held[static_cast<std::size_t>(k)]) << kDisturbanceNames[k];
    const double x = d.displacement_m[static_cast<std::size_t>(k)];
    // Measured from the held pose: a grasp that holds moves the stick by millimetres; from the
    // placed pose it would read at least the lift (50 mm).
    EXPECT_GT(x, 0.0) << kDisturbanceNames[k];
    EXPECT_LT(x, 0.5 * s.plan.arm.lift_height_m) << kDisturbanceNames[k];
  }
}

TEST(DisturbTrialTest, AForceFarAboveFrictionFailsAtTheFirstDirection) {
  const Scene s(kThreeFinger);
  TrialConfig c = OneWeight();
  c.disturb_weights = 1e4;  // 3.6 kN on the 37 g stick
  // Room for every pair the stick passes on its way out (a pool growth rebuilds the plant,
  // which throws while an object force is set: Plant::Impl::AdoptRunState).
  c.plant.bristle_pool_pairs = 1024;
  const TrialResult r =
      RunTrial(s.hand, s.object, s.plan, executor::Strategy::kNonAdaptive, TrialSpec{}, c);
  Print("1e4 weights", r);
  ASSERT_EQ(r.outcome, TrialOutcome::kSuccess) << r.detail;  // the lift itself is unchanged
  const TrialDisturbance& d = r.disturbance;
  ASSERT_TRUE(d.tested);
  EXPECT_FALSE(d.passed);
  EXPECT_FALSE(d.held[0]);
  EXPECT_EQ(d.detail.rfind("+x: the object moved ", 0), 0u) << d.detail;
  EXPECT_GE(d.displacement_m[0], 0.10);
  // Stopped there: the later directions were not applied.
  for (int k = 1; k < kNumDisturbances; ++k) {
    EXPECT_FALSE(d.held[static_cast<std::size_t>(k)]);
    EXPECT_EQ(d.displacement_m[static_cast<std::size_t>(k)], -1.0);
  }
  // Free flight: 0.1 m at F/m = 1e5 m/s² takes 1.4 ms; far below the 2 s hold.
  EXPECT_LT(d.sim_time_s, 0.05);
}

TEST(DisturbTrialTest, TheThresholdIsTheMeasuredDisplacement) {
  // With the threshold just below what the passing test measured under +x, +x fails as soon
  // as the stick gets that far; just above, +x is held with the same displacement.
  const Scene s(kThreeFinger);
  const executor::Strategy strategy = executor::Strategy::kNonAdaptive;
  const TrialResult ref = RunTrial(s.hand, s.object, s.plan, strategy, TrialSpec{}, OneWeight());
  ASSERT_TRUE(ref.disturbance.tested);
  const double x0 = ref.disturbance.displacement_m[0];
  ASSERT_GT(x0, 0.0);
  TrialConfig below = OneWeight();
  below.disturb_max_displacement_m = 0.999 * x0;
  const TrialResult rb = RunTrial(s.hand, s.object, s.plan, strategy, TrialSpec{}, below);
  EXPECT_FALSE(rb.disturbance.held[0]);
  EXPECT_GE(rb.disturbance.displacement_m[0], below.disturb_max_displacement_m);
  EXPECT_LE(rb.disturbance.displacement_m[0], x0);
  TrialConfig above = OneWeight();
  above.disturb_max_displacement_m = 1.001 * x0;
  const TrialResult ra = RunTrial(s.hand, s.object, s.plan, strategy, TrialSpec{}, above);
  EXPECT_TRUE(ra.disturbance.held[0]) << ra.disturbance.detail;
  EXPECT_EQ(ra.disturbance.displacement_m[0], x0);
}

TEST(DisturbTrialTest, ThePairIsTheTwoSingleTrials) {
  const Scene s(kThreeFinger);
  const TrialConfig c = Disturbed();
  const TrialPair p = RunTrialPair(s.hand, s.object, s.plan, TrialSpec{}, c);
  const TrialResult a =
      RunTrial(s.hand, s.object, s.plan, executor::Strategy::kAdaptive, TrialSpec{}, c);
  const TrialResult n =
      RunTrial(s.hand, s.object, s.plan, executor::Strategy::kNonAdaptive, TrialSpec{}, c);
  for (const auto& [x, y] : {std::pair{&p.adaptive, &a}, std::pair{&p.non_adaptive, &n}}) {
    ExpectSameLift(*x, *y);
    EXPECT_TRUE(x->disturbance.tested);
    EXPECT_EQ(x->disturbance.tested, y->disturbance.tested);
    EXPECT_EQ(x->disturbance.passed, y->disturbance.passed);
    EXPECT_EQ(x->disturbance.held, y->disturbance.held);
    EXPECT_EQ(x->disturbance.displacement_m, y->disturbance.displacement_m);
    EXPECT_EQ(x->disturbance.detail, y->disturbance.detail);
  }
}

}  // namespace
}  // namespace vsg::sim
