// Every built-in hand and object with 2 and 3 requested fingers, from above and from the side
// (planner/plan.h; issue 5): a requested finger form is what the plan has, or the planner says
// why there is none; and every fingertip approach the planner writes is one continuous joint
// motion (no IK branch change), its fingertip positions continuous
// (tests/planner/approach_continuity.h states the oracles).

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "model/grasp_plan.h"
#include "planner/plan.h"
#include "tests/planner/approach_continuity.h"
#include "tests/planner/plan_scene_cache.h"

namespace vsg::planner {
namespace {

using test::ExpectContinuousApproach;

using test::kTestTimeout_s;
using test::Load;
using test::Loaded;

struct Case {
  std::string hand, object;
  int fingers{2};
  model::Approach approach{model::Approach::kTop};
  std::string label() const {
    return hand + "/" + object + "/" + std::to_string(fingers) + "/" +
           std::string(ToString(approach));
  }
};

std::vector<Case> AllCases() {
  std::vector<Case> out;
  for (const datasets::CatalogueEntry& h : datasets::BuiltinHands())
    for (const datasets::CatalogueEntry& o : datasets::BuiltinObjects())
      for (int n : {2, 3})
        for (model::Approach a : {model::Approach::kTop, model::Approach::kSide})
          out.push_back({h.name, o.name, n, a});
  return out;
}

// Each plan once (0.1-10 s each); `joint_space`: PlanRequest::open_in_joint_space.
const PlanResult& Plan(const Case& c, bool joint_space = false) {
  static std::map<std::string, PlanResult> cache;
  const std::string key = c.label() + (joint_space ? "/joint-space" : "");
  auto it = cache.find(key);
  if (it == cache.end()) {
    const Loaded& l = Load(c.hand, c.object);
    PlanRequest r;
    r.open_in_joint_space = joint_space;
    r.timeout_s = kTestTimeout_s;
    r.fingers = c.fingers == 2 ? FingerForm::kTwo : FingerForm::kThree;
    r.approach = c.approach;
    it = cache.emplace(key, PlanGrasp(l.hand.hand, l.object.object, r)).first;
  }
  return it->second;
}

// The reason a requested form has no plan is one of the planner's statuses, with the rule.
void ExpectStatedReason(const Case& c, const PlanResult& r) {
  SCOPED_TRACE(c.label());
  EXPECT_FALSE(r.plan.has_value());
  const std::string n = std::to_string(c.fingers);
  switch (r.status) {
    case PlanStatus::kObjectTooHeavy:
      // Every reachable grasp of the form fails the joint-torque hold rule, or the springs
      // cannot make the grip within the fingertip limits; either names its rule.
      EXPECT_EQ(r.message.rfind("object too heavy", 0), 0u) << r.message;
      EXPECT_TRUE(r.message.find("joint torque limits hold at most") != std::string::npos ||
                  r.message.find("for the thumb springs") != std::string::npos)
          << r.message;
      break;
    case PlanStatus::kNoReachableGrasp:
      EXPECT_EQ(r.message.rfind("no reachable grasp (" + n + "-finger " +
                                    std::string(ToString(c.approach)) + ": ",
                                0),
                0u)
          << r.message;
      EXPECT_NE(r.message.find("; last rejection: "), std::string::npos) << r.message;
      // Checked candidates were rejected for stated reasons, or there were none to check.
      EXPECT_TRUE(!r.rejections.empty() ||
                  r.message.find(" 0 candidates, 0 checked") != std::string::npos)
          << r.message;
      break;
    case PlanStatus::kObjectTooLarge:
      EXPECT_EQ(r.message.rfind("object too large: ", 0), 0u) << r.message;
      break;
    case PlanStatus::kNoArmPath:
      EXPECT_EQ(r.message.rfind("no collision-free arm transit", 0), 0u) << r.message;
      break;
    default:
      ADD_FAILURE() << "unexpected status " << ToString(r.status) << ": " << r.message;
  }
}

// A requested 2 or 3 fingers: a plan with exactly that many, from the requested side, with no
// fallback, or a non-solved status that names the rule; and every solved plan of the matrix is
// one continuous joint motion from the preshape to the contacts (see ExpectContinuousApproach).
// One test for both: CTest runs each test in its own process, so two tests planned the 32
// cases twice (about 40 s of the slow suite).
TEST(PlanMatrixTest, RequestedFingerCountIsPlannedOrRefusedAndApproachesAreContinuous) {
  int solved = 0;
  for (const Case& c : AllCases()) {
    const PlanResult& r = Plan(c);
    if (r.status == PlanStatus::kSolved) {
      ++solved;
      ExpectContinuousApproach(c.label(), Load(c.hand, c.object).hand.hand, r);
      ASSERT_TRUE(r.plan.has_value()) << c.label();
      EXPECT_EQ(r.plan->fingers.size(), static_cast<std::size_t>(c.fingers))
          << c.label() << ": " << r.message;
      EXPECT_TRUE(r.fallbacks.empty()) << c.label();
      EXPECT_EQ(r.plan->approach, c.approach) << c.label();
      EXPECT_EQ(r.message.rfind(std::to_string(c.fingers) + "-finger " +
                                    std::string(ToString(c.approach)) + " grasp",
                                0),
                0u)
          << c.label() << ": " << r.message;
    } else {
      ExpectStatedReason(c, r);
    }
  }
  EXPECT_GE(solved, 19);  // measured: 19 of the 32 (DLR/HIT II 7, Allegro 12)
}

// The defect this test was written for: the spray bottle (0.35 kg) with 2 Allegro fingers from
// the side gave a 3-finger plan without saying so. A requested form is that form or a status.
// The finger-form count (μ · 2 (n − 1) · a scalar fingertip force against the weight times the
// grip safety factor) finds 2 fingers short; since session 10 it orders the forms and refuses
// none (plan.h ChooseFingerForm): the 2-finger grasps are held to the joint torque limits at
// their contacts, so the answer is a 2-finger plan or a status naming another rule; with `auto`
// the planner still grasps it with 3 or more.
TEST(PlanMatrixTest, TheCountDoesNotRefuseARequestedFormNorReplaceIt) {
  const Case c{"allegro-v4", "spray-bottle", 2, model::Approach::kSide};
  const PlanResult& r = Plan(c);
  ASSERT_EQ(r.finger_form.order, std::vector<int>{2});
  EXPECT_NE(r.finger_form.reason.find("with the 2 fingers requested"), std::string::npos)
      << r.finger_form.reason;
  if (r.status == PlanStatus::kSolved) {
    EXPECT_EQ(r.plan->fingers.size(), 2u);
  } else {
    ExpectStatedReason(c, r);
    EXPECT_EQ(r.message.find("too heavy for the 2 fingers requested"), std::string::npos)
        << r.message;
  }
  const PlanRequest defaults;
  const double weight_N = 0.350 * model::kStandardGravity_m_per_s2;
  EXPECT_NEAR(r.finger_form.weight_N, weight_N, 1e-9);
  EXPECT_LT(0.5 * 2.0 * r.finger_form.max_fingertip_force_N,
            defaults.springs.grip_safety_factor * weight_N);
  EXPECT_GE(0.5 * 4.0 * r.finger_form.max_fingertip_force_N,
            defaults.springs.grip_safety_factor * weight_N);
  const Loaded& l = Load(c.hand, c.object);
  PlanRequest any;
  any.timeout_s = kTestTimeout_s;
  any.approach = model::Approach::kSide;
  const PlanResult a = PlanGrasp(l.hand.hand, l.object.object, any);
  ASSERT_EQ(a.status, PlanStatus::kSolved) << a.message;
  // Enough fingers to hold it by the same rule: 3, or 4 since the pinch-line candidates.
  EXPECT_GE(a.plan->fingers.size(), 3u);
}

// The same with the fingers that cannot back off along their normals opened in joint space:
// they close along the opening reversed (planner/approach.h FingerJointPath). Before that
// (the approach planned from the opened preshape by straight lines, else OMPL), 4 of these
// plans failed the test's IK along the written paths (dlr-hit-ii glue-stick/3/side,
// sphere/2/top, sphere/2/side: 0.0105-0.30 rad at the ends, IK not converging on the way), and
// 12 had written chords 0.3-1.0 mm off the fingertip curves.
TEST(PlanMatrixTest, FingertipApproachesOpenedInJointSpaceAreContinuous) {
  int checked = 0;
  for (const Case& c : AllCases()) {
    const PlanResult& r = Plan(c, true);
    if (r.status != PlanStatus::kSolved) continue;
    ++checked;
    ExpectContinuousApproach(c.label() + " (joint space)", Load(c.hand, c.object).hand.hand, r);
  }
  EXPECT_GE(checked, 19);
}

}  // namespace
}  // namespace vsg::planner
