// The shared simulation of both controllers (sim/trial.h, RunTrialPair) and the early no-grasp
// settle: a pair gives, field for field and log byte for byte, what two RunTrial calls give;
// two forks of one plant run bit-identically; a fork continues the run within the integrator's
// accuracy; settling a no-grasp trial early gives the outcome the timeout gives.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"
#include "tests/sim/plan_scene.h"

namespace vsg::sim {
namespace {

using Scene = testing::PlanScene;

// The hand-assembled plans of session 8 frozen as scenes (tests/sim/data/handmade_plans/):
// the measured numbers below are theirs, and the built-in plans now move with the planner.
const std::string kThreeFinger = testing::HandmadePlan("glue-stick-3-finger-top");
const std::string kTwoFinger = testing::HandmadePlan("glue-stick-2-finger-top");

// Every field of two results but the wall time, exactly.
void ExpectSameTrial(const TrialResult& a, const TrialResult& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.detail, b.detail);
  EXPECT_EQ(a.first_contact_finger, b.first_contact_finger);
  EXPECT_EQ(a.first_contact_time_s, b.first_contact_time_s);
  EXPECT_EQ(a.first_touch_finger, b.first_touch_finger);
  EXPECT_EQ(a.first_touch_time_s, b.first_touch_time_s);
  EXPECT_EQ(a.grasp_completed, b.grasp_completed);
  EXPECT_EQ(a.grasp_complete_time_s, b.grasp_complete_time_s);
  EXPECT_EQ(a.lifted, b.lifted);
  EXPECT_EQ(a.lift_start_time_s, b.lift_start_time_s);
  EXPECT_EQ(a.displacement_before_lift_m, b.displacement_before_lift_m);
  EXPECT_EQ(a.object_rise_m, b.object_rise_m);
  EXPECT_EQ(a.tilt_rad, b.tilt_rad);
  EXPECT_EQ(a.peak_finger_force_N, b.peak_finger_force_N);
  EXPECT_EQ(a.final_finger_force_N, b.final_finger_force_N);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.controllers_part_time_s, b.controllers_part_time_s);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.object_mass_kg, b.object_mass_kg);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.stats.realizations, b.stats.realizations);
  EXPECT_EQ(a.stats.error_test_failures, b.stats.error_test_failures);
  EXPECT_EQ(a.stats.restarts, b.stats.restarts);
}

// The pair against two single runs at one error, logs included.
void ExpectPairEqualsSingles(const Scene& s, double x_m, double y_m, std::uint64_t seed) {
  TrialSpec spec;
  spec.error_x_m = x_m;
  spec.error_y_m = y_m;
  spec.seed = seed;
  const TrialConfig config;
  std::ostringstream log_pair_a, log_pair_n, log_a, log_n;
  const TrialPair pair =
      RunTrialPair(s.hand, s.object, s.plan, spec, config, &log_pair_a, &log_pair_n);
  const TrialResult a =
      RunTrial(s.hand, s.object, s.plan, executor::Strategy::kAdaptive, spec, config, &log_a);
  const TrialResult n = RunTrial(s.hand, s.object, s.plan, executor::Strategy::kNonAdaptive,
                                 spec, config, &log_n);
  ExpectSameTrial(pair.adaptive, a, "adaptive");
  ExpectSameTrial(pair.non_adaptive, n, "non-adaptive");
  EXPECT_EQ(log_pair_a.str(), log_a.str());
  EXPECT_EQ(log_pair_n.str(), log_n.str());
  EXPECT_GT(log_a.str().size(), 1000u);
  EXPECT_GT(pair.adaptive.wall_time_s, 0.0);
  EXPECT_GT(pair.non_adaptive.wall_time_s, 0.0);
}

TEST(TrialPairTest, AtZeroErrorThePairIsTheTwoSingleTrials) {
  // Both lift the stick; the controllers part at the first detected contact, when the adaptive
  // one stops the first finger (its command changes there).
  const Scene s(kThreeFinger);
  ExpectPairEqualsSingles(s, 0.0, 0.0, 1);
  const TrialPair p = RunTrialPair(s.hand, s.object, s.plan, TrialSpec{}, TrialConfig{});
  ASSERT_GE(p.adaptive.first_contact_finger, 0);
  EXPECT_EQ(p.adaptive.controllers_part_time_s, p.non_adaptive.controllers_part_time_s);
  EXPECT_NEAR(p.adaptive.controllers_part_time_s, p.adaptive.first_contact_time_s, 1.5e-3);
}

TEST(TrialPairTest, WhereTheControllersPartThePairIsTheTwoSingleTrials) {
  // 25 mm towards the thumb: the adaptive grasp lifts the stick where it is, the baseline
  // pushes it back ~20 mm first (TrialTest.At25mmTowardsTheThumbOnlyTheAdaptiveGraspLeaves...).
  ExpectPairEqualsSingles(Scene(kThreeFinger), 0.025, 0.0, 1);
}

TEST(TrialPairTest, WithNothingTouchedThePairIsTheTwoSingleTrials) {
  // 60 mm off in both axes nothing touches the stick. With the 2-finger plan nothing is
  // touched at all: the two trials are one course.
  {
    const Scene s(kTwoFinger);
    ExpectPairEqualsSingles(s, 0.06, -0.06, 3);
    TrialSpec spec;
    spec.error_x_m = 0.06;
    spec.error_y_m = -0.06;
    spec.seed = 3;
    const TrialPair p = RunTrialPair(s.hand, s.object, s.plan, spec, TrialConfig{});
    EXPECT_EQ(p.adaptive.first_touch_finger, -1);
    EXPECT_EQ(p.adaptive.controllers_part_time_s, -1.0);
    EXPECT_EQ(p.non_adaptive.controllers_part_time_s, -1.0);
  }
  // The 3-finger plan's index and middle close on the stick from both sides, and with no stick
  // between them the 10 mm overshoot past their planned contacts brings them onto each other:
  // a real contact (FalseContactTest.OvershootDetectionsAreRealContactsBetweenTheFingers),
  // detected at 5 σ of the filtered noise (the 0.025 N·m of 14 σ before issue 16 missed it).
  // The adaptive controller then starts its spring frame and the two part there, after the
  // closing paths, the stick still untouched; the pair is still the two single trials.
  {
    const Scene s(kThreeFinger);
    ExpectPairEqualsSingles(s, 0.06, -0.06, 3);
    TrialSpec spec;
    spec.error_x_m = 0.06;
    spec.error_y_m = -0.06;
    spec.seed = 3;
    const TrialPair p = RunTrialPair(s.hand, s.object, s.plan, spec, TrialConfig{});
    EXPECT_EQ(p.adaptive.first_touch_finger, -1);
    EXPECT_EQ(p.non_adaptive.first_touch_finger, -1);
    double closing_end = 0.0;
    for (const model::PlannedFinger& f : s.plan.fingers)
      closing_end = std::max(closing_end, f.approach_path.back().t_s);
    closing_end += s.plan.arm.approach_duration_s;
    ASSERT_GE(p.adaptive.first_contact_finger, 1);  // index or middle, not the thumb
    EXPECT_GT(p.adaptive.first_contact_time_s, closing_end);
    EXPECT_EQ(p.adaptive.controllers_part_time_s, p.non_adaptive.controllers_part_time_s);
    EXPECT_NEAR(p.adaptive.controllers_part_time_s, p.adaptive.first_contact_time_s, 1.5e-3);
  }
}

// Advances a plant by `ticks` with a fixed command pattern that changes every tick (so the
// integrator works); returns the object position and the drive angles at the end.
std::vector<double> Drive(Plant& plant, int ticks, double phase) {
  const int n = plant.hand().num_coordinates();
  model::HandVector tau(n);
  for (int i = 0; i < ticks; ++i) {
    for (int k = 0; k < n; ++k) tau[k] = 0.05 * std::sin(0.01 * (i + phase) + k);
    EXPECT_TRUE(plant.SetTorqueCommand(tau));
    EXPECT_EQ(plant.Step(), StepStatus::kOk);
  }
  std::vector<double> out;
  for (int k = 0; k < 3; ++k) out.push_back(plant.X_WO().translation()[k]);
  const model::HandVector q = plant.drive_positions();
  out.insert(out.end(), q.data(), q.data() + q.size());
  out.push_back(plant.time_s());
  return out;
}

TEST(PlantForkTest, TwoForksRunBitForBitAlikeAndFollowTheOriginal) {
  const Scene s(kThreeFinger);
  PlantInitialState init;
  init.X_WH = s.plan.arm.X_WH_grasp;
  init.X_WH.translation().z() += 0.02;  // the hand 20 mm above its grasp pose
  init.X_WO = s.plan.arm.X_WH_grasp * s.plan.X_HO;
  init.q = model::HandVector::Zero(s.hand.num_coordinates());
  for (int k = 0; k < s.hand.num_coordinates(); ++k) {
    init.q[k] = 0.5 * (s.hand.lower_limits()[k] + s.hand.upper_limits()[k]);
  }
  Plant plant(s.hand, s.object, PlantConfig{}, init);
  (void)plant.MoveArm(s.plan.arm.X_WH_grasp.translation(), 0.3);
  (void)Drive(plant, 150, 0.0);
  const PlantStats before = plant.stats();
  const std::unique_ptr<Plant> f1 = plant.Fork();
  const std::unique_ptr<Plant> f2 = plant.Fork();
  EXPECT_EQ(f1->time_s(), plant.time_s());
  EXPECT_EQ(f1->stats().restarts, before.restarts + 1);
  EXPECT_EQ(f1->stats().steps, before.steps);
  EXPECT_EQ(plant.stats().restarts, before.restarts);  // the original is not touched
  // The sample (and so the next executor input) is the original's.
  EXPECT_EQ(f1->sample().q, plant.sample().q);
  EXPECT_EQ(f1->sample().tau_sensor, plant.sample().tau_sensor);
  const std::vector<double> r1 = Drive(*f1, 300, 150.0);
  const std::vector<double> r2 = Drive(*f2, 300, 150.0);
  EXPECT_EQ(r1, r2);  // bit for bit
  // The original, not restarted, takes another step sequence from the fork on and agrees to
  // the integrator's accuracy (relative 3e-3 per step, error-controlled): within 0.1 mrad and
  // 0.1 mm after 300 ticks of a changing command — the restart equivalence of the plant tests.
  const std::vector<double> r0 = Drive(plant, 300, 150.0);
  ASSERT_EQ(r0.size(), r1.size());
  for (std::size_t i = 0; i + 1 < r0.size(); ++i) EXPECT_NEAR(r0[i], r1[i], 1e-4) << i;
  EXPECT_EQ(r0.back(), r1.back());
  // The sensor noise stream continues, not restarts: the forks draw what the original draws.
  EXPECT_EQ(f1->sample().t_s, plant.sample().t_s);
}

TEST(PlantForkTest, HandObjectGapGrowsWithTheObjectsDistance) {
  const Scene s(kThreeFinger);
  auto gap_at = [&](double dx_m) {
    PlantInitialState init;
    init.X_WH = s.plan.arm.X_WH_grasp;
    init.X_WH.translation().z() += 0.2;  // the hand well above the table
    init.X_WO = s.plan.arm.X_WH_grasp * s.plan.X_HO;
    init.X_WO.translation().x() += dx_m;
    init.q = model::HandVector::Zero(s.hand.num_coordinates());
    for (int k = 0; k < s.hand.num_coordinates(); ++k) {
      init.q[k] = std::clamp(0.0, s.hand.lower_limits()[k], s.hand.upper_limits()[k]);
    }
    const Plant plant(s.hand, s.object, PlantConfig{}, init);
    return plant.CalcHandObjectGap();
  };
  const double g_half = gap_at(0.5);
  const double g_one = gap_at(1.0);
  // The hand spans ~0.25 m and the stick is 15 mm in radius.
  EXPECT_GT(g_half, 0.5 - 0.3);
  EXPECT_LT(g_half, 0.5);
  // The gap is a minimum of point-to-surface distances, each 1-Lipschitz in the object's
  // position and growing as the object moves away along x (it is beside the hand in +x): it
  // grows by at most the 0.5 m moved, and by a good part of it (the hand is 0.2 m above).
  EXPECT_LE(g_one - g_half, 0.5 + 1e-12);
  EXPECT_GT(g_one - g_half, 0.4);
  EXPECT_GT(gap_at(0.75), g_half);
  EXPECT_LT(gap_at(0.75), g_one);
}

TEST(TrialNoGraspTest, SettlingAtRestGivesTheTimeoutsOutcomeEarlier) {
  // The 2-finger plan: at this error nothing touches anything. (The 3-finger plan's index and
  // middle meet each other in the overshoot there — a detected contact, after which the settle
  // rule, TrialConfig::settle_no_grasp_at_rest, waits for the timeout by its definition: see
  // TrialPairTest.WithNothingTouchedThePairIsTheTwoSingleTrials.)
  const Scene s(kTwoFinger);
  TrialSpec spec;
  spec.error_x_m = 0.06;
  spec.error_y_m = -0.06;
  TrialConfig early;
  TrialConfig timeout;
  timeout.settle_no_grasp_at_rest = false;
  const TrialPair e = RunTrialPair(s.hand, s.object, s.plan, spec, early);
  const TrialPair t = RunTrialPair(s.hand, s.object, s.plan, spec, timeout);
  for (const auto& [r_early, r_timeout] :
       {std::pair{e.adaptive, t.adaptive}, std::pair{e.non_adaptive, t.non_adaptive}}) {
    EXPECT_EQ(r_early.outcome, TrialOutcome::kNoGrasp) << r_early.detail;
    EXPECT_EQ(r_timeout.outcome, TrialOutcome::kNoGrasp) << r_timeout.detail;
    EXPECT_NE(r_early.detail.find("rests at the end of its paths"), std::string::npos)
        << r_early.detail;
    EXPECT_NE(r_timeout.detail.find("after 3 s"), std::string::npos) << r_timeout.detail;
    // The timeout ends at the arm approach + 3 s; the settle comes before it.
    EXPECT_NEAR(r_timeout.sim_time_s, s.plan.arm.approach_duration_s + 3.0, 2e-3);
    EXPECT_LT(r_early.sim_time_s, r_timeout.sim_time_s - 0.01);
    // Up to the settle the two are one trial: no touch, the same peak forces (none).
    EXPECT_EQ(r_early.first_touch_finger, -1);
    EXPECT_EQ(r_early.peak_finger_force_N, r_timeout.peak_finger_force_N);
    // The object did not move in between (it was at rest, nothing near it).
    EXPECT_NEAR(r_early.displacement_before_lift_m, r_timeout.displacement_before_lift_m, 1e-4);
  }
}

TEST(TrialNoGraspTest, AHandRestingNearTheObjectWaitsForTheTimeout) {
  // 60 mm towards +y the idle fingers rest 0.7 mm beside the stick: inside the 3 mm clearance,
  // so the trial is not settled early (noise could still make them touch).
  const Scene s(kThreeFinger);
  TrialSpec spec;
  spec.error_y_m = 0.06;
  const TrialResult r =
      RunTrial(s.hand, s.object, s.plan, executor::Strategy::kAdaptive, spec, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::kNoGrasp) << r.detail;
  EXPECT_NE(r.detail.find("after 3 s"), std::string::npos) << r.detail;
}

TEST(TrialNoGraspTest, ConfigRejectsNonPositiveRestThresholds) {
  TrialConfig c;
  c.no_grasp_clearance_m = 0.0;
  try {
    c.Validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_grasp_clearance_m: must be finite and > 0 (got 0)"), std::string::npos)
        << e.what();
  }
  c = TrialConfig{};
  c.rest_joint_speed_rad_per_s = -1.0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::sim
