// The heavy narrow bottle (issue 15: the YCB bleach cleanser, 1.131 kg, 48 mm thick): the finger
// forms the fingertip-force count puts short of the margin are tried after the others
// (ChooseFingerForm), and the thumb springs are fitted to the fingertip force limits per
// reachable grasp (grip_fit.h).
// Oracles: the plan's own spring design against FitThumbSprings at the plan's contacts (two
// implementations agreeing), the fingertip force limit along the spring (CalcFingertipForceLimit)
// against the grip force for the refusal.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "model/kinematics.h"
#include "planner/geometry.h"
#include "planner/grip_fit.h"
#include "planner/plan.h"
#include "planner/springs.h"
#include "tests/expect_throws.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

constexpr double kTestTimeout_s = 600.0;  // sanitizer builds plan 10-30x slower
// The YCB object set's published mass of 021_bleach_cleanser (Calli et al. 2015) [kg].
constexpr double kBleachMass_kg = 1.131;

model::Object NarrowBottle() {
  // 48 mm thick like the bleach bottle, 70 x 200 mm; friction 0.5 (the planner's default μ).
  return datasets::MakeBoxObject("narrow-bottle", Vector3d(0.048, 0.070, 0.200), kBleachMass_kg,
                                 0.5);
}

// The DLR/HIT II's count: μ 2 (n − 1) × 11.1 N = 22.1 N for 3 fingers against 2 × 11.1 N, just
// short; the 5-finger form meets it. Before, the 3- and 2-finger forms were left out of the order
// and the planner stopped after the 5-finger form.
TEST(HeavyNarrowTest, FormsShortOfTheCountAreTriedAfterTheOthers) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const model::Object bottle = NarrowBottle();
  const ObjectGeometry geometry(bottle.mesh);
  const FingerFormChoice c = ChooseFingerForm(hand.hand, bottle, geometry, PlanRequest{});
  const double need = 2.0 * c.weight_N;
  ASSERT_LT(0.5 * 2 * 2 * c.max_fingertip_force_N, need) << c.reason;  // 3 fingers: short
  ASSERT_GE(0.5 * 2 * 4 * c.max_fingertip_force_N, need) << c.reason;  // 5 fingers: meets it
  EXPECT_EQ(c.order, (std::vector<int>{5, 3, 2})) << c.reason;
  // A requested form stays the only one.
  PlanRequest three;
  three.fingers = FingerForm::kThree;
  EXPECT_EQ(ChooseFingerForm(hand.hand, bottle, geometry, three).order, std::vector<int>{3});
}

// The whole planner on it: the 5-finger form reaches no grasp, the 3-finger one does, and its
// springs are the ones FitThumbSprings finds at the plan's contacts.
TEST(HeavyNarrowTest, TheDlrPlansThreeFingersWhoseSpringsFitTheLimits) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  const PlanResult r = PlanGrasp(hand.hand, NarrowBottle(), req);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  EXPECT_EQ(p.fingers.size(), 3u);
  ASSERT_FALSE(r.fallbacks.empty());
  EXPECT_EQ(r.fallbacks.front().rfind("5-finger form: no reachable grasp", 0), 0u)
      << r.fallbacks.front();
  // FitThumbSprings at the plan's contacts: the touch points are the contact points moved out
  // along the outward normal by the sphere radius, in W through the plan's palm pose.
  GripFitQuery q;
  q.q_touch = r.q_contact;
  q.X_WH = p.arm.X_WH_grasp;
  for (const model::PlannedFinger& f : p.fingers) {
    const int fi = *hand.hand.FindFinger(f.name);
    q.fingers.push_back(fi);
    const double radius = hand.hand.fingers()[static_cast<std::size_t>(fi)].sphere_radius_m;
    q.touch_W.push_back(q.X_WH * (f.contact_point_H_m - radius * f.contact_normal_H));
    q.normals_out_W.push_back(-(q.X_WH.linear() * f.contact_normal_H));
  }
  q.friction = 0.5;
  q.mass_kg = kBleachMass_kg;
  const GripFit fit = FitThumbSprings(hand.hand, req.springs, q);
  ASSERT_TRUE(fit.stiffness.ok) << fit.stiffness.why;
  ASSERT_EQ(p.thumb_springs.size(), 2u);
  for (std::size_t i = 0; i < p.thumb_springs.size(); ++i) {
    EXPECT_NEAR(fit.stiffness.stiffness_N_per_m, p.thumb_springs[i].stiffness_N_per_m, 1e-6);
    EXPECT_NEAR(fit.stiffness.rest.rest_length_m[i], p.thumb_springs[i].rest_length_m, 1e-7);
    EXPECT_NEAR(fit.stiffness.damping_N_s_per_m[i], p.thumb_springs[i].damping_N_s_per_m, 1e-6);
  }
  EXPECT_NEAR(fit.stiffness.rest.planned_grip_force_N, r.grip_force_N, 1e-6);
  // Three times the mass: the grip exceeds the fingertip force limit along a spring and, capped
  // there, the springs hold less than the weight: refused, naming the limit.
  q.mass_kg = 3 * kBleachMass_kg;
  const GripFit heavy = FitThumbSprings(hand.hand, req.springs, q);
  EXPECT_FALSE(heavy.stiffness.ok);
  EXPECT_NE(heavy.stiffness.why.find("exceeds the fingertip force limit"), std::string::npos)
      << heavy.stiffness.why;
  model::HandKinematics kin(hand.hand);
  kin.Update(q.q_touch);
  const Eigen::Isometry3d X_HW = q.X_WH.inverse();
  double lowest_limit = 1e9;
  for (std::size_t i = 1; i < q.fingers.size(); ++i) {
    const Vector3d u = (X_HW * q.touch_W[0] - X_HW * q.touch_W[i]).normalized();
    lowest_limit = std::min(lowest_limit, CalcFingertipForceLimit(kin, q.fingers[i], u));
  }
  EXPECT_GT(heavy.grip_force_N, lowest_limit);
}

TEST(HeavyNarrowTest, FitThumbSpringsValidatesItsQuery) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  GripFitQuery q;
  q.fingers = {0};
  q.q_touch = model::HandVector::Zero(hand.hand.num_coordinates());
  q.touch_W = {Vector3d::Zero()};
  q.normals_out_W = {Vector3d::UnitX()};
  q.mass_kg = 1.0;
  testing::ExpectThrowsWith([&] { (void)FitThumbSprings(hand.hand, SpringRequest{}, q); },
                            "fewer than 2");
  q.fingers = {0, 9};
  q.touch_W = {Vector3d::Zero(), Vector3d::UnitX()};
  q.normals_out_W = {Vector3d::UnitX(), -Vector3d::UnitX()};
  testing::ExpectThrowsWith([&] { (void)FitThumbSprings(hand.hand, SpringRequest{}, q); },
                            "out of range");
  q.fingers = {0, 1};
  q.touch_W = {Vector3d::Zero(), Vector3d::Zero()};
  testing::ExpectThrowsWith([&] { (void)FitThumbSprings(hand.hand, SpringRequest{}, q); },
                            "coincide");
  q.touch_W = {Vector3d::Zero(), Vector3d::UnitX()};
  q.mass_kg = 0.0;
  testing::ExpectThrowsWith([&] { (void)FitThumbSprings(hand.hand, SpringRequest{}, q); },
                            "positive");
}

}  // namespace
}  // namespace vsg::planner
