// Tests of the planner's preshape clearance, finger-finger clearance, finger-form fallback
// explanation, the Allegro V4 plans and the OMPL fingertip-path fallback (planner/plan.h,
// planner/approach.h, planner/collision.h).
// Oracles: forward kinematics of the written preshape against the planned touch points and
// contact normals, an independent FCL re-check of the configurations, the executor's own
// validation of the plan for a hand without torque sensors, and a dense FCL re-check of an
// OMPL path around an obstacle that blocks the straight line.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "model/kinematics.h"
#include "planner/approach.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/ik.h"
#include "planner/plan.h"
#include "planner/springs.h"
#include "tests/planner/approach_continuity.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using model::HandVector;

constexpr double kTestTimeout_s = 600.0;  // sanitizer builds plan 10-30x slower

PlanResult Plan(const model::Hand& hand, const model::Object& object, FingerForm form,
                double clearance_m = 0.035, bool joint_space = false) {
  PlanRequest r;
  r.open_in_joint_space = joint_space;
  r.timeout_s = kTestTimeout_s;
  r.fingers = form;
  r.approach = model::Approach::kTop;
  r.preshape_clearance_m = clearance_m;
  return PlanGrasp(hand, object, r);
}

HandVector Preshape(const model::Hand& hand, const model::GraspPlan& plan) {
  HandVector q = HandVector::Zero(hand.num_coordinates());
  for (const auto& [name, value] : plan.preshape) q[*hand.FindCoordinate(name)] = value;
  return q;
}

Vector3d Touch(const model::Hand& hand, const model::PlannedFinger& f) {
  const double r =
      hand.fingers()[static_cast<std::size_t>(*hand.FindFinger(f.name))].sphere_radius_m;
  return f.contact_point_H_m - r * f.contact_normal_H;
}

// The preshape as written: every fingertip sphere centre is the reported distance from its
// touch point, on the outward contact normal when untilted, and at the requested clearance
// unless the plan states what stopped it.
void ExpectPreshapeClearance(const model::Hand& hand, const PlanResult& r, double requested_m) {
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  ASSERT_EQ(r.fingertip_clearance_m.size(), p.fingers.size());
  model::HandKinematics kin(hand);
  kin.Update(Preshape(hand, p));
  for (std::size_t i = 0; i < p.fingers.size(); ++i) {
    const model::PlannedFinger& f = p.fingers[i];
    const Vector3d d = kin.p_HS(*hand.FindFinger(f.name)) - Touch(hand, f);
    EXPECT_NEAR(d.norm(), r.fingertip_clearance_m[i], 2e-4) << f.name;
    EXPECT_LE(r.fingertip_clearance_m[i], requested_m + 1e-9) << f.name;
    if (r.fingertip_clearance_tilt_deg[i] == 0.0) {
      EXPECT_GE(d.normalized().dot(-f.contact_normal_H), 1.0 - 1e-6) << f.name;
    }
    if (r.fingertip_clearance_m[i] < requested_m - 1e-9) {
      EXPECT_FALSE(r.fingertip_clearance_limit[i].empty()) << f.name;
      EXPECT_NE(p.rationale.find("(limited by " + r.fingertip_clearance_limit[i] + ")"),
                std::string::npos)
          << p.rationale;
    } else {
      EXPECT_TRUE(r.fingertip_clearance_limit[i].empty()) << f.name;
    }
  }
  char requested[96];
  std::snprintf(requested, sizeof requested, "preshape clearance %.1f mm requested",
                requested_m * 1000);
  EXPECT_NE(p.rationale.find(requested), std::string::npos) << p.rationale;
}

// Glue stick, DLR/HIT II: the paper's 35 mm per side (the hand opens 120 mm around φ30 mm).
TEST(PlanFormTest, GlueStickPreshapeStartsAtTheRequestedClearance) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject glue = datasets::LoadObject("glue-stick");
  for (FingerForm form : {FingerForm::kTwo, FingerForm::kThree}) {
    const PlanResult r = Plan(hand.hand, glue.object, form);
    ExpectPreshapeClearance(hand.hand, r, 0.035);
  }
  // A smaller request: met or stated again, and no finger starts farther than before the
  // request was lowered... but never farther than asked.
  const PlanResult small = Plan(hand.hand, glue.object, FingerForm::kThree, 0.010);
  ExpectPreshapeClearance(hand.hand, small, 0.010);
  for (double c : small.fingertip_clearance_m) EXPECT_GE(c, 0.008);  // min_back_off_m
}

// The paper's hand opens 120 mm thumb to fingers around the φ30 mm stick. The straight
// normal lines of this model's fingertips leave their workspaces after 14 mm (the thumb) and
// 28 mm (index, middle) at the chosen placement, near the edge of the abduction range; opened
// in joint space, along the flexion arcs, every fingertip starts 30-35 mm from its contact, so
// the object may shift about that far before it meets a preshaped fingertip.
TEST(PlanFormTest, GlueStickPreshapeOpensWideInJointSpace) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject glue = datasets::LoadObject("glue-stick");
  for (FingerForm form : {FingerForm::kTwo, FingerForm::kThree}) {
    const PlanResult line = Plan(hand.hand, glue.object, form);
    ASSERT_EQ(line.status, PlanStatus::kSolved) << line.message;
    EXPECT_LT(*std::min_element(line.fingertip_clearance_m.begin(),
                                line.fingertip_clearance_m.end()),
              0.020);  // the straight lines alone: 14-16 mm (measured)
    const PlanResult r = Plan(hand.hand, glue.object, form, 0.035, true);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    ExpectPreshapeClearance(hand.hand, r, 0.035);
    // At least 30 mm: the opening keeps 0.03 rad inside the joint limits, which leaves the
    // 2-finger thumb 33 mm (measured) instead of the requested 35 mm.
    for (std::size_t i = 0; i < r.fingertip_clearance_m.size(); ++i)
      EXPECT_GE(r.fingertip_clearance_m[i], 0.030) << r.plan->fingers[i].name;
    // 30 mm + 2 x (9.3 mm sphere + 35 mm) = 119 mm if the fingertips backed off head on; the
    // arcs and the fingers' spread give a little less.
    EXPECT_GE(r.preshape_opening_m, 0.100);
    EXPECT_GE(r.cage_tolerance_m, 0.030);
  }
}

TEST(PlanFormTest, RejectsBadPreshapeClearance) {
  PlanRequest r;
  r.preshape_clearance_m = 0.2;
  try {
    r.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "PlanRequest: preshape_clearance_m = 0.2 must be at most 0.1 (100 mm)");
  }
  r = PlanRequest{};
  r.preshape_clearance_m = 0.005;
  try {
    r.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "PlanRequest: min_back_off_m = 0.008 must not exceed preshape_clearance_m = 0.005");
  }
}

// The finger-finger clearance the plan reports is the FCL distance between the shapes of two
// different fingers at the contacts and the preshape, ≥ 3 mm; an independent brute-force check
// over the shape pairs with FCL agrees.
TEST(PlanFormTest, FingersKeepTheirClearance) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject glue = datasets::LoadObject("glue-stick");
  const PlanResult r = Plan(hand.hand, glue.object, FingerForm::kThree);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const ObjectGeometry geometry(glue.object.mesh);
  HandCollisionChecker checker(hand.hand, geometry);
  const double at_contact = checker.CalcFingerClearance(r.q_contact).distance_m;
  const double at_preshape = checker.CalcFingerClearance(Preshape(hand.hand, *r.plan)).distance_m;
  EXPECT_GE(at_contact, 0.003);
  EXPECT_GE(at_preshape, 0.003);
  EXPECT_NEAR(r.finger_clearance_m, std::min(at_contact, at_preshape), 1e-9);
  // The fully open hand: fingers apart, the report names the closest pair.
  HandVector q = HandVector::Zero(hand.hand.num_coordinates());
  const FingerClearanceReport open = checker.CalcFingerClearance(q);
  EXPECT_GT(open.distance_m, 0.0);
  EXPECT_NE(Describe(hand.hand, open).find(" mm apart"), std::string::npos);
}

// The paper's 5-finger grasp: the φ50 mm spray bottle from above with the DLR/HIT II. Four
// fingertip spheres (r 9.3 mm) side by side on the φ50 circle at one height leave a distal
// link 0.4 mm from the next fingertip; the plan found has the thumb on the index side (the
// tests/model/dlr_reach_test.cc set-up, 48 deg off the opposition) and each next finger 8 mm
// higher. Checked as written: every fingertip touches the mesh within 1 mm at the contacts,
// the hand is free of the object and the table at the contacts and the preshape (FCL), the
// fingers keep 3 mm apart (FCL), and the five contacts are force closure.
TEST(PlanFormTest, SprayBottleFiveFingerTopIsValid) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject bottle = datasets::LoadObject("spray-bottle");
  const PlanResult r = Plan(hand.hand, bottle.object, FingerForm::kFive);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  ASSERT_EQ(p.fingers.size(), 5u);
  EXPECT_TRUE(r.fallbacks.empty());
  EXPECT_LE(r.ik_residual_m, 1e-3);
  EXPECT_GT(p.quality.epsilon, 0.0);
  EXPECT_TRUE(p.quality.force_closure);
  const ObjectGeometry geometry(bottle.object.mesh);
  HandCollisionChecker checker(hand.hand, geometry);
  const Isometry3d X_WO = p.arm.X_WH_grasp * p.X_HO;
  model::HandKinematics kin(hand.hand);
  kin.Update(r.q_contact);
  CollisionQuery touching;
  touching.contact_tolerance_m = 0.001;
  for (const model::PlannedFinger& f : p.fingers) {
    const int i = *hand.hand.FindFinger(f.name);
    EXPECT_LE((kin.p_HS(i) - Touch(hand.hand, f)).norm(), 1e-3) << f.name;
    touching.contact_fingers[static_cast<std::size_t>(i)] = true;
  }
  const CollisionReport at_contact =
      checker.CheckCollision(r.q_contact, p.arm.X_WH_grasp, X_WO, touching);
  EXPECT_FALSE(at_contact.in_collision()) << Describe(hand.hand, at_contact.pairs.front());
  for (std::size_t i = 0; i < p.fingers.size(); ++i) {
    EXPECT_LE(std::abs(at_contact.fingertip_gap_m[i]), 1e-3) << p.fingers[i].name;
  }
  const HandVector q_pre = Preshape(hand.hand, p);
  const CollisionReport at_preshape = checker.CheckCollision(q_pre, p.arm.X_WH_grasp, X_WO);
  EXPECT_FALSE(at_preshape.in_collision()) << Describe(hand.hand, at_preshape.pairs.front());
  const FingerClearanceReport fc_contact = checker.CalcFingerClearance(r.q_contact);
  const FingerClearanceReport fc_pre = checker.CalcFingerClearance(q_pre);
  EXPECT_GE(fc_contact.distance_m, 0.003) << Describe(hand.hand, fc_contact);
  EXPECT_GE(fc_pre.distance_m, 0.003) << Describe(hand.hand, fc_pre);
  EXPECT_EQ(p.collision_springs.size(), 3u);
  ExpectPreshapeClearance(hand.hand, r, 0.035);
  test::ExpectContinuousApproach("dlr-hit-ii/spray-bottle/5/top", hand.hand, r);
  EXPECT_NO_THROW((void)executor::BuildExecutorConfig(p, hand.hand));
  // The springs hold the bottle by friction at the written contacts (in H, "up" = W's z): each
  // thumb spring's squeeze K (d − l₀) times the contacts' vertical friction capacity per newton
  // (springs.h CalcHoldCapacity, which leaves out the fingers whose spring line slides) covers
  // the weight with the request's safety factor. The count-based rule alone (2.2 N) does not.
  std::vector<Eigen::Vector3d> centres, normals;
  for (const model::PlannedFinger& f : p.fingers) {
    centres.push_back(Touch(hand.hand, f));
    normals.push_back(f.contact_normal_H);
  }
  const Eigen::Vector3d up_H = p.arm.X_WH_grasp.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double capacity = CalcHoldCapacity(centres, normals, up_H, bottle.object.friction);
  const double weight_N = bottle.object.mass.mass_kg * model::kStandardGravity_m_per_s2;
  const double safety = PlanRequest{}.springs.grip_safety_factor;
  for (std::size_t i = 0; i < p.thumb_springs.size(); ++i) {
    const double d = (centres[0] - centres[i + 1]).norm();
    const double F = p.thumb_springs[i].stiffness_N_per_m * (d - p.thumb_springs[i].rest_length_m);
    EXPECT_GE(F * capacity, safety * weight_N * (1 - 1e-3)) << p.thumb_springs[i].finger;
    EXPECT_GT(F, 2.2 + 0.5);
  }
  EXPECT_NE(p.rationale.find("raised from 2.2 N by the friction-cone hold rule"), std::string::npos);
}

// `auto` on the spray bottle prefers 5 fingers; within auto's budget (48 candidates per form
// and side, ranked by ε) the DLR/HIT II has no 5-finger grasp of it, and the explanation says
// so and that it fell back.
TEST(PlanFormTest, AutoFormExplainsItsFallback) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject bottle = datasets::LoadObject("spray-bottle");
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  req.approach = model::Approach::kTop;
  const PlanResult r = PlanGrasp(hand.hand, bottle.object, req);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  ASSERT_EQ(r.finger_form.order.front(), 5);
  ASSERT_LT(r.plan->fingers.size(), 5u);
  ASSERT_FALSE(r.fallbacks.empty());
  EXPECT_EQ(r.fallbacks.front().rfind("5-finger form: no reachable grasp (5-finger top: ", 0), 0u)
      << r.fallbacks.front();
  EXPECT_NE(r.fallbacks.front().find("most often: "), std::string::npos) << r.fallbacks.front();
  const std::string& why = r.plan->rationale;
  EXPECT_NE(why.find("5 fingers spread the load"), std::string::npos) << why;
  EXPECT_NE(why.find(r.fallbacks.front() + "; "), std::string::npos) << why;
  EXPECT_NE(why.find("fell back to " + std::to_string(r.plan->fingers.size()) + " fingers."),
            std::string::npos)
      << why;
  EXPECT_NE(r.message.find("(fell back from the 5-finger form: no reachable grasp)"),
            std::string::npos)
      << r.message;
  // A form that was planned first mentions no fallback.
  const PlanResult three = Plan(hand.hand, bottle.object, FingerForm::kThree);
  ASSERT_EQ(three.status, PlanStatus::kSolved) << three.message;
  EXPECT_TRUE(three.fallbacks.empty());
  EXPECT_EQ(three.plan->rationale.find("fell back"), std::string::npos);
}

// The Allegro V4 (no joint torque sensors): 2- and 3-finger plans of the glue stick and the
// box from above, checked as written: IK within 1 mm, the preshape and the contacts free of
// the object and the table (FCL), ε > 0 for 3 fingers, fingers ≥ 3 mm apart, no torque
// feedback, the threshold on the estimate's noise, and the executor accepts the plan for an
// external-torque estimate.
TEST(PlanFormTest, AllegroPlansGlueStickAndBoxFromAbove) {
  const datasets::LoadedHand hand = datasets::LoadHand("allegro-v4");
  const SensingChoice sensing = ResolveSensing(SpringRequest{}, hand.hand);
  EXPECT_EQ(sensing.kind, TorqueSensing::kExternalEstimate);
  EXPECT_EQ(sensing.noise_N_m, 0.002);  // datasets/hands/allegro-v4.traits.json
  for (const char* name : {"glue-stick", "box"}) {
    const datasets::LoadedObject object = datasets::LoadObject(name);
    const ObjectGeometry geometry(object.object.mesh);
    for (FingerForm form : {FingerForm::kTwo, FingerForm::kThree}) {
      const PlanResult r = Plan(hand.hand, object.object, form);
      ASSERT_EQ(r.status, PlanStatus::kSolved) << name << ": " << r.message;
      const model::GraspPlan& p = *r.plan;
      const std::size_t n = form == FingerForm::kTwo ? 2 : 3;
      ASSERT_EQ(p.fingers.size(), n) << name;
      EXPECT_EQ(p.fingers[0].name, "thumb");
      EXPECT_LE(r.ik_residual_m, 1e-3);
      model::HandKinematics kin(hand.hand);
      kin.Update(r.q_contact);
      CollisionQuery touching;
      for (const model::PlannedFinger& f : p.fingers) {
        const int i = *hand.hand.FindFinger(f.name);
        EXPECT_LE((kin.p_HS(i) - Touch(hand.hand, f)).norm(), 1e-3) << name << " " << f.name;
        touching.contact_fingers[static_cast<std::size_t>(i)] = true;
      }
      touching.contact_tolerance_m = 0.001;
      HandCollisionChecker checker(hand.hand, geometry);
      const Isometry3d X_WO = p.arm.X_WH_grasp * p.X_HO;
      const CollisionReport at_contact =
          checker.CheckCollision(r.q_contact, p.arm.X_WH_grasp, X_WO, touching);
      EXPECT_FALSE(at_contact.in_collision())
          << name << ": " << Describe(hand.hand, at_contact.pairs.front());
      const CollisionReport at_preshape =
          checker.CheckCollision(Preshape(hand.hand, p), p.arm.X_WH_grasp, X_WO);
      EXPECT_FALSE(at_preshape.in_collision())
          << name << ": " << Describe(hand.hand, at_preshape.pairs.front());
      EXPECT_GE(checker.CalcFingerClearance(r.q_contact).distance_m, 0.003) << name;
      if (n >= 3) {
        EXPECT_GT(p.quality.epsilon, 0.0) << name;
      }
      EXPECT_EQ(p.torque_feedback.k_tau, 1.0);
      EXPECT_DOUBLE_EQ(p.contact_detection.threshold_N_m, 5 * 0.002);
      EXPECT_NE(p.rationale.find("Torque sensing: external_estimate"), std::string::npos);
      ExpectPreshapeClearance(hand.hand, r, 0.035);
      EXPECT_NO_THROW((void)executor::BuildExecutorConfig(
          p, hand.hand, executor::Strategy::kAdaptive, model::TorqueSensing::kExternalEstimate));
    }
  }
}

// The straight fingertip line from the preshape to the contact passes through an obstacle (a
// 4 mm cube at its midpoint): PlanFingertipApproach must fall back to OMPL RRT-Connect, and
// the path it returns is collision-free at dense samples (re-checked here at 0.5 mm / 0.005
// rad), timed with increasing times, and ends at the contact configuration.
TEST(PlanFormTest, OmplFallbackGoesAroundAnObstacleOnTheStraightLine) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject glue = datasets::LoadObject("glue-stick");
  const PlanResult r = Plan(hand.hand, glue.object, FingerForm::kTwo);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const HandVector& q_contact = r.q_contact;
  const int index = *hand.hand.FindFinger("index");
  InverseKinematics ik(hand.hand);
  // The start: the index finger abducted sideways from its contact configuration, its sphere
  // centre ≥ 26 mm from the contact one (room for the cube and both fingertip positions).
  const int k0 = hand.hand.fingers()[static_cast<std::size_t>(index)].first_coordinate;
  HandVector q_pre = q_contact;
  bool found = false;
  for (int k : {k0, k0 + 1}) {
    for (double delta : {0.3, -0.3, 0.5, -0.5}) {
      if (found) break;
      q_pre = q_contact;
      q_pre[k] = std::clamp(q_contact[k] + delta, ik.lower_limits()[k], ik.upper_limits()[k]);
      found = (ik.CalcSphereCentre(index, q_pre) - ik.CalcSphereCentre(index, q_contact)).norm() >=
              0.026;
    }
  }
  const Vector3d a_H = ik.CalcSphereCentre(index, q_pre);
  const Vector3d b_H = ik.CalcSphereCentre(index, q_contact);
  ASSERT_GE((b_H - a_H).norm(), 0.026);
  const Isometry3d& X_WH = r.plan->arm.X_WH_grasp;
  const model::Object ball =
      datasets::MakeBoxObject("obstacle", Vector3d::Constant(0.004), 0.01, 0.5);
  const ObjectGeometry geometry(ball.mesh);
  Isometry3d X_WO = Isometry3d::Identity();
  // On the line's midpoint, moved 5 mm away from the hand base (the finger links are on the
  // other side of the fingertip sphere, which sweeps 9.3 mm around the line).
  const Vector3d mid_H = 0.5 * (a_H + b_H);
  const Vector3d line = (b_H - a_H).normalized();
  const Vector3d away = (mid_H - mid_H.dot(line) * line).normalized();
  X_WO.translation() = X_WH * (mid_H + 0.005 * away) - geometry.principal_axes().p_OCm_m;
  CollisionConfig no_table;
  no_table.table = false;
  HandCollisionChecker checker(hand.hand, geometry, no_table);
  CollisionQuery query;
  query.contact_fingers[static_cast<std::size_t>(index)] = true;
  // The set-up: both ends free, the straight line not.
  for (const HandVector* q : std::vector<const HandVector*>{&q_pre, &q_contact}) {
    const CollisionReport c = checker.CheckCollision(*q, X_WH, X_WO, query);
    ASSERT_FALSE(c.in_collision()) << Describe(hand.hand, c.pairs.front());
  }
  InverseKinematics march(hand.hand);
  ApproachConfig config;
  config.ompl_time_s = 2.0;
  const FingertipApproach approach =
      PlanFingertipApproach(checker, march, {index}, q_pre, q_contact, X_WH, X_WO, config);
  ASSERT_TRUE(approach.solved) << approach.message;
  EXPECT_FALSE(approach.straight);
  EXPECT_NE(approach.message.find("OMPL RRT-Connect joint-space path (the straight fingertip "
                                  "lines collide: link 'index_"),
            std::string::npos)
      << approach.message;
  ASSERT_GE(approach.q_path.size(), 2u);
  EXPECT_EQ(approach.q_path.front(), q_pre);
  EXPECT_EQ(approach.q_path.back(), q_contact);
  // RRT-Connect's states, far apart in joint space, are subdivided: no coordinate moves more
  // than max_joint_jump_rad between consecutive configurations.
  EXPECT_GT(approach.q_path.size(), 2u);
  for (std::size_t i = 1; i < approach.q_path.size(); ++i) {
    EXPECT_LE((approach.q_path[i] - approach.q_path[i - 1]).cwiseAbs().maxCoeff(),
              config.max_joint_jump_rad + 1e-12)
        << "configurations " << i - 1 << " and " << i;
  }
  std::vector<HandWaypoint> waypoints;
  for (const HandVector& q : approach.q_path) waypoints.push_back({q, X_WH});
  PathResolution fine;
  fine.max_step_m = 0.0005;
  fine.max_step_rad = 0.005;
  const PathCheckResult check = checker.CheckPath(waypoints, X_WO, query, fine);
  EXPECT_TRUE(check.collision_free) << Describe(hand.hand, check.report.pairs.front());
  // It really leaves the straight line (by more than 1 mm somewhere).
  double off_line = 0.0;
  const Vector3d u = (b_H - a_H).normalized();
  for (const HandVector& q : approach.q_path) {
    const Vector3d p = ik.CalcSphereCentre(index, q) - a_H;
    off_line = std::max(off_line, (p - p.dot(u) * u).norm());
  }
  EXPECT_GT(off_line, 0.001);
  ASSERT_EQ(approach.paths.size(), 1u);
  const std::vector<model::PathPoint>& path = approach.paths[0];
  ASSERT_EQ(path.size(), static_cast<std::size_t>(config.num_points));
  EXPECT_EQ(path.front().t_s, 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_GT(path[i].t_s, path[i - 1].t_s);
  EXPECT_NEAR(path.back().t_s, approach.duration_s, 1e-12);
  EXPECT_GE(approach.duration_s, config.min_duration_s);
  EXPECT_LE((path.front().p_H_m - a_H).norm(), 1e-12);
  EXPECT_LE((path.back().p_H_m - b_H).norm(), 1e-12);
}

}  // namespace
}  // namespace vsg::planner
