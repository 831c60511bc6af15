// BuildExecutorConfig and ValidateExecutorConfig: names resolved to indices, and every rule's
// message naming the field.
#include "executor/config.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace vsg::executor {
namespace {

using testing::BuiltinHand;

std::string BuildError(const model::GraspPlan& plan, const model::Hand& hand,
                       TorqueSensing kind = TorqueSensing::kJointTorqueSensor) {
  try {
    (void)BuildExecutorConfig(plan, hand, Strategy::kAdaptive, kind, "p.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string ValidateError(const ExecutorConfig& config, const model::Hand& hand) {
  try {
    ValidateExecutorConfig(config, hand);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BuildExecutorConfigTest, ResolvesNamesToIndices) {
  const model::Hand& h = BuiltinHand(testing::kDlr);
  model::GraspPlan plan = testing::MakePlan(h, {"thumb", "index", "ring"});
  plan.contact_detection.threshold_N_m = 0.03;
  plan.torque_feedback.k_tau = 2.5;
  // Preshape order does not matter: reverse it.
  std::reverse(plan.preshape.begin(), plan.preshape.end());
  const ExecutorConfig c = BuildExecutorConfig(plan, h, Strategy::kNonAdaptive);
  EXPECT_EQ(c.strategy, Strategy::kNonAdaptive);
  ASSERT_EQ(c.fingers.size(), 3u);
  EXPECT_EQ(c.fingers[0].finger, *h.FindFinger("thumb"));
  EXPECT_EQ(c.fingers[1].finger, *h.FindFinger("index"));
  EXPECT_EQ(c.fingers[2].finger, *h.FindFinger("ring"));
  EXPECT_EQ(c.fingers[2].approach_path.size(), plan.fingers[2].approach_path.size());
  ASSERT_EQ(c.thumb_springs.size(), 2u);
  EXPECT_EQ(c.thumb_springs[1].finger_a, 0);
  EXPECT_EQ(c.thumb_springs[1].finger_b, *h.FindFinger("ring"));
  EXPECT_EQ(c.thumb_springs[1].length_m, plan.thumb_springs[1].rest_length_m);
  ASSERT_EQ(c.collision_springs.size(), 1u);
  EXPECT_EQ(c.collision_springs[0].finger_a, *h.FindFinger("index"));
  EXPECT_EQ(c.collision_springs[0].finger_b, *h.FindFinger("ring"));
  EXPECT_EQ(c.collision_springs[0].length_m, plan.collision_springs[0].safe_distance_m);
  EXPECT_EQ(c.q_preshape, testing::MidRange(h));
  EXPECT_EQ(c.contact_detection.threshold_N_m, HandVector::Constant(h.num_coordinates(), 0.03));
  EXPECT_EQ(c.k_tau, HandVector::Constant(h.num_coordinates(), 2.5));
}

// A hand whose traits say it senses no torque cannot detect contact: refused, not run blind.
TEST(BuildExecutorConfigTest, RefusesAHandWithoutTorqueSensing) {
  const model::Hand& h = BuiltinHand(testing::kDlr);
  const model::GraspPlan plan = testing::MakePlan(h, {"thumb", "index"});
  const std::string e = BuildError(plan, h, TorqueSensing::kNone);
  EXPECT_NE(e.find("executor config: torque_kind: \"none\": contact detection (paper phase 2) "
                   "needs joint torque sensors or an external-torque estimate"),
            std::string::npos)
      << e;
  EXPECT_EQ(BuildError(plan, h, TorqueSensing::kExternalEstimate), "");
}

// The baseline's grip equals the springs' (DESIGN.md: both controllers get the same grip): it
// presses past the planned contacts with K_c × overshoot, so the overshoot is the thumb springs'
// mean force at the planned contacts over K_c. A hand-made two-spring plan: thumb sphere centre
// at the origin, the index's 50 mm and the ring's 40 mm away (contact points one sphere radius
// inside along the normals), rest lengths 30 and 35 mm at 220 and 100 N/m: 4.4 N and 0.5 N,
// mean 2.45 N, over K_c = 250 N/m: 9.8 mm.
TEST(BuildExecutorConfigTest, TheBaselinesOvershootGivesTheSpringsMeanForce) {
  const model::Hand& h = BuiltinHand(testing::kDlr);
  model::GraspPlan plan = testing::MakePlan(h, {"thumb", "index", "ring"});
  const Eigen::Vector3d centres[3] = {{0, 0, 0}, {0.05, 0, 0}, {0, 0.04, 0}};
  const Eigen::Vector3d normals[3] = {{0, 0, 1}, {0, 0, 1}, {1, 0, 0}};
  for (int i = 0; i < 3; ++i) {
    const double r = h.fingers()[*h.FindFinger(plan.fingers[i].name)].sphere_radius_m;
    plan.fingers[i].contact_normal_H = normals[i];
    plan.fingers[i].contact_point_H_m = centres[i] + r * normals[i];
  }
  plan.thumb_springs[0].rest_length_m = 0.030;
  plan.thumb_springs[0].stiffness_N_per_m = 220.0;
  plan.thumb_springs[1].rest_length_m = 0.035;
  plan.thumb_springs[1].stiffness_N_per_m = 100.0;
  plan.impedance.stiffness_N_per_m = 250.0;
  for (Strategy s : {Strategy::kAdaptive, Strategy::kNonAdaptive}) {
    const ExecutorConfig c = BuildExecutorConfig(plan, h, s);
    EXPECT_NEAR(c.overshoot_m, 0.5 * (220.0 * 0.020 + 100.0 * 0.005) / 250.0, 1e-12);
  }
  // A spring longer than its chord pushes nothing: it adds 0, not a negative force.
  plan.thumb_springs[1].rest_length_m = 0.045;
  EXPECT_NEAR(BuildExecutorConfig(plan, h, Strategy::kNonAdaptive).overshoot_m,
              0.5 * 220.0 * 0.020 / 250.0, 1e-12);
}

TEST(BuildExecutorConfigTest, NamesTheBadPlanField) {
  const model::Hand& h = BuiltinHand(testing::kAllegro);
  const model::GraspPlan good = testing::MakePlan(h, testing::AllFingers(h));
  ASSERT_EQ(BuildError(good, h, TorqueSensing::kExternalEstimate), "");

  struct Case {
    std::function<void(model::GraspPlan*)> edit;
    std::string message;
    TorqueSensing kind = TorqueSensing::kExternalEstimate;
  };
  const std::vector<Case> cases = {
      {[](model::GraspPlan* p) { p->fingers[2].name = "pinky"; },
       "plan 'p.json': fingers[2].name: 'pinky' is not a finger of hand 'allegro-v4' (fingers: "
       "thumb, index, middle, ring)"},
      {[](model::GraspPlan* p) { p->thumb_springs[0].finger = "little"; },
       "plan 'p.json': thumb_springs[0].finger: 'little' is not a finger of hand 'allegro-v4' "
       "(fingers: thumb, index, middle, ring)"},
      {[](model::GraspPlan* p) { p->preshape[3].first = "nope"; },
       "plan 'p.json': preshape[3]: 'nope' is not an actuated joint of hand 'allegro-v4'"},
      {[](model::GraspPlan* p) { p->preshape.pop_back(); },
       "plan 'p.json': preshape: actuated joint 'ring_j3' is missing (every actuated joint "
       "needs a value)"},
      {[](model::GraspPlan* p) { p->preshape[1].first = p->preshape[0].first; },
       "plan 'p.json': preshape[1]: joint 'thumb_j0' is given twice"},
      {[](model::GraspPlan* p) { std::swap(p->fingers[0], p->fingers[1]); },
       "plan 'p.json': executor config: fingers[0].finger: the first participating finger must "
       "be the thumb, got 'index'"},
      {[](model::GraspPlan* p) { p->thumb_springs.pop_back(); },
       "plan 'p.json': executor config: thumb_springs: needs n - 1 = 3 springs for 4 fingers, "
       "got 2"},
      {[](model::GraspPlan* p) { p->thumb_springs[1].finger = "index"; },
       "plan 'p.json': executor config: thumb_springs[1].finger_b: finger 'index' has two thumb "
       "springs"},
      {[](model::GraspPlan* p) { p->collision_springs[1].finger_a = "index"; },
       "plan 'p.json': executor config: collision_springs[1]: fingers 'index' and 'ring' are not "
       "adjacent participating fingers other than the thumb (in the hand's finger order: thumb, "
       "index, middle, ring)"},
      {[](model::GraspPlan* p) { p->collision_springs[1] = p->collision_springs[0]; },
       "plan 'p.json': executor config: collision_springs[1]: fingers 'index' and 'middle' "
       "already have a collision spring"},
      {[](model::GraspPlan* p) { p->thumb_springs[2].stiffness_N_per_m = -5.0; },
       "plan 'p.json': executor config: thumb_springs[2].stiffness_N_per_m: must be finite and "
       "> 0 (got -5)"},
      {[](model::GraspPlan* p) { p->collision_springs[0].safe_distance_m = 0.0; },
       "plan 'p.json': executor config: collision_springs[0].length_m (the safe distance "
       "l_safe): must be finite and > 0 (got 0)"},
      {[](model::GraspPlan* p) { p->thumb_springs[0].damping_N_s_per_m = std::nan(""); },
       "plan 'p.json': executor config: thumb_springs[0].damping_N_s_per_m: must be finite and "
       ">= 0 (got nan)"},
      {[](model::GraspPlan* p) { p->fingers[1].approach_path[2].t_s = 0.25; },
       "plan 'p.json': executor config: fingers[1].approach_path[2].t_s: times must increase "
       "strictly (got 0.25 after 0.25)"},
      {[](model::GraspPlan* p) { p->fingers[1].approach_path[0].t_s = 0.1; },
       "plan 'p.json': executor config: fingers[1].approach_path[0].t_s: the first point must be "
       "at t = 0 (got 0.1)"},
      {[](model::GraspPlan* p) { p->fingers[3].contact_normal_H *= 2.0; },
       "plan 'p.json': executor config: fingers[3].contact_normal_H: must be a finite unit "
       "vector (norm 2)"},
      {[](model::GraspPlan* p) { p->preshape[0].second = 3.0; },
       "plan 'p.json': executor config: q_preshape[0] (joint 'thumb_j0'): 3 is outside the joint "
       "limits [0.263, 1.396]"},
      {[](model::GraspPlan* p) { p->torque_feedback.k_tau = 2.0; },
       "plan 'p.json': executor config: k_tau[0] (joint 'thumb_j0'): must be 1 when the hand "
       "reports an external-torque estimate (eq. 11 needs the measured joint torque), got 2"},
      {[](model::GraspPlan* p) { p->torque_feedback.k_tau = 0.5; },
       "plan 'p.json': executor config: k_tau[0] (joint 'thumb_j0'): must be finite and >= 1 "
       "(eq. 11), got 0.5",
       TorqueSensing::kJointTorqueSensor},
      {[](model::GraspPlan* p) { p->contact_detection.threshold_N_m = 0.0; },
       "plan 'p.json': executor config: contact_detection.threshold_N_m[0] (joint 'thumb_j0'): "
       "must be finite and > 0 (got 0)"},
      {[](model::GraspPlan* p) { p->contact_detection.filter_cutoff_Hz = -1.0; },
       "plan 'p.json': executor config: contact_detection.filter_cutoff_Hz: must be finite and "
       "> 0 (got -1)"},
      {[](model::GraspPlan* p) {
         p->impedance.stiffness_N_per_m = std::numeric_limits<double>::infinity();
       },
       "plan 'p.json': executor config: impedance.stiffness_N_per_m: must be finite and > 0 "
       "(got inf)"},
      {[](model::GraspPlan* p) { p->completion.hold_time_s = -0.1; },
       "plan 'p.json': executor config: completion.hold_time_s: must be finite and >= 0 (got "
       "-0.1)"},
      {[](model::GraspPlan* p) { p->fingers.resize(1); },
       "plan 'p.json': executor config: fingers: needs 2..4 participating fingers of hand "
       "'allegro-v4', got 1"},
  };
  for (const Case& c : cases) {
    model::GraspPlan plan = good;
    c.edit(&plan);
    EXPECT_EQ(BuildError(plan, h, c.kind), c.message);
  }
}

TEST(BuildExecutorConfigTest, RejectsACoupledJointInThePreshape) {
  const model::Hand& h = BuiltinHand(testing::kDlr);
  model::GraspPlan plan = testing::MakePlan(h, {"thumb", "index"});
  plan.preshape[2].first = "thumb_j3";
  EXPECT_EQ(BuildError(plan, h),
            "plan 'p.json': preshape[2]: joint 'thumb_j3' is coupled (mimic); give the joint it "
            "follows");
}

TEST(ValidateExecutorConfigTest, NamesTheBadConfigField) {
  const model::Hand& h = BuiltinHand(testing::kDlr);
  const ExecutorConfig good = testing::MakeConfig(testing::kDlr);
  ASSERT_EQ(ValidateError(good, h), "");
  struct Case {
    std::function<void(ExecutorConfig*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](ExecutorConfig* c) { c->fingers[1].finger = 9; },
       "executor config: fingers[1].finger: 9 is not a finger index of hand 'dlr-hit-ii' (0..4)"},
      {[](ExecutorConfig* c) { c->fingers[2].finger = c->fingers[1].finger; },
       "executor config: fingers[2].finger: finger 'index' is listed twice"},
      {[](ExecutorConfig* c) { c->fingers[1].approach_path.clear(); },
       "executor config: fingers[1].approach_path: must have at least one point"},
      {[](ExecutorConfig* c) { c->k_tau.resize(3); },
       "executor config: k_tau: must have one entry per actuated coordinate (15), got 3"},
      {[](ExecutorConfig* c) { c->q_preshape.resize(0); },
       "executor config: q_preshape: must have one entry per actuated coordinate (15), got 0"},
      {[](ExecutorConfig* c) { c->joint_gains.reactive_damping_N_m_s_per_rad = -1.0; },
       "executor config: joint_gains.reactive_damping_N_m_s_per_rad: must be finite and >= 0 "
       "(got -1)"},
      {[](ExecutorConfig* c) { c->safety.effort_limit_fraction = 1.5; },
       "executor config: safety.effort_limit_fraction: must be in (0, 1] (got 1.5)"},
      {[](ExecutorConfig* c) { c->safety.joint_limit_margin_rad = -0.1; },
       "executor config: safety.joint_limit_margin_rad: must be finite and >= 0 (got -0.1)"},
      {[](ExecutorConfig* c) { c->overshoot_duration_s = 0.0; },
       "executor config: overshoot_duration_s: must be finite and > 0 (got 0)"},
      {[](ExecutorConfig* c) { c->thumb_springs[0].damping_ratio = -0.2; },
       "executor config: thumb_springs[0].damping_ratio: must be finite and >= 0 (got -0.2)"},
      {[](ExecutorConfig* c) { c->thumb_springs[0].finger_a = 2; },
       "executor config: thumb_springs[0].finger_a: must be the thumb, got 'middle'"},
      {[](ExecutorConfig* c) { c->fingers[0].approach_path[1].p_H_m.x() = std::nan(""); },
       "executor config: fingers[0].approach_path[1].p_H_m: must be finite"},
  };
  for (const Case& c : cases) {
    ExecutorConfig config = good;
    c.edit(&config);
    EXPECT_EQ(ValidateError(config, h), c.message);
    // The executor validates too, with the same message.
    try {
      GraspExecutor ex(h, config);
      ADD_FAILURE() << "constructed with: " << c.message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

TEST(StrategyTest, RoundTripsAndRejectsUnknownNames) {
  EXPECT_EQ(StrategyFromString("adaptive"), Strategy::kAdaptive);
  EXPECT_EQ(StrategyFromString("non_adaptive"), Strategy::kNonAdaptive);
  try {
    (void)StrategyFromString("greedy");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "strategy 'greedy': expected one of adaptive, non_adaptive");
  }
}

}  // namespace
}  // namespace vsg::executor
