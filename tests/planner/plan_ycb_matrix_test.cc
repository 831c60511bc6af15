// The 12 YCB meshes (VSG_YCB_DIR) with both built-in hands, auto finger form and approach: at
// least as many planned per hand as measured (issue 15's target is 11 of 12), and every plan passes the physical checks
// of tests/planner/plan_checks.h (fingertips on the mesh by an independent brute-force closest
// point, opposing contacts, approach and preshape clear of the object and the table). Skipped
// without VSG_YCB_DIR.
//
// Masses as `vsgrasp plan` and the pipeline give them: a YCB mesh file takes the set's
// published (weighed) mass (datasets::PublishedObjectMass; Calli et al., IEEE RAM 2015). The
// bleach (1.13 kg), windex (1.02 kg), drill (0.90 kg) and mustard bottle (0.60 kg) are then
// near the Allegro's joint torque limits: held to them at each grasp's contacts (hold.h
// CalcJointLimitedHoldFactor), the springs' grip capped at the fingertip force limits.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "planner/plan.h"
#include "tests/planner/plan_checks.h"

namespace vsg::planner {
namespace {

std::vector<std::string> YcbFiles() {
  return {"003_cracker_box.ply",
          "006_mustard_bottle.ply",
          "010_potted_meat_can.ply",
          "011_banana.ply",
          "013_apple.ply",
          "019_pitcher_base.ply",
          "021_bleach_cleanser.ply",
          "022_windex_bottle.ply",
          "024_bowl.ply",
          "025_mug.ply",
          "035_power_drill.ply",
          "040_large_marker.ply"};
}

class PlanYcbMatrixTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PlanYcbMatrixTest, PlannedCountHeldAndEveryPlanPhysicallyValid) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  if (dir == nullptr || !std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  }
  const datasets::LoadedHand hand = datasets::LoadHand(GetParam());
  int total = 0, solved = 0;
  for (const std::string& file : YcbFiles()) {
    const std::filesystem::path path = std::filesystem::path(dir) / file;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    SCOPED_TRACE(GetParam() + " / " + file);
    const datasets::LoadedObject object = datasets::LoadObject(path.string());
    PlanRequest request;
    request.timeout_s = 60.0;  // the budget is measured by BM_PlanYcb, not here
    const PlanResult r = PlanGrasp(hand.hand, object.object, request);
    ++total;
    EXPECT_FALSE(r.message.empty());
    if (r.status == PlanStatus::kSolved) {
      EXPECT_LE(r.ik_residual_m, 1e-3);
      if (r.plan->fingers.size() >= 3) {
        EXPECT_GT(r.plan->quality.epsilon, 0.0);
      }
    }
    // A form tried first and not planned is named with its reason (the cracker box, 0.411 kg:
    // 5 fingers preferred, a 3-finger grasp returned).
    if (r.status == PlanStatus::kSolved &&
        static_cast<int>(r.plan->fingers.size()) != r.finger_form.order.front()) {
      const std::string first =
          std::to_string(r.finger_form.order.front()) + "-finger form: no reachable grasp (";
      EXPECT_NE(r.plan->rationale.find(first), std::string::npos) << r.plan->rationale;
      EXPECT_NE(r.plan->rationale.find("fell back to " + std::to_string(r.plan->fingers.size()) +
                                       " fingers"),
                std::string::npos)
          << r.plan->rationale;
      EXPECT_NE(r.message.find("(fell back from the " +
                               std::to_string(r.finger_form.order.front()) + "-finger form"),
                std::string::npos)
          << r.message;
    }
    if (file == "003_cracker_box.ply" && GetParam() == "dlr-hit-ii") {
      ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
      EXPECT_EQ(r.finger_form.order.front(), 5);
      EXPECT_NE(r.plan->rationale.find("5 fingers spread the load"), std::string::npos);
      EXPECT_NE(r.plan->rationale.find("5-finger form: no reachable grasp (5-finger top: "),
                std::string::npos)
          << r.plan->rationale;
    }
    std::printf("%-12s %-26s %-18s %.3f s CPU  %s\n", GetParam().c_str(), file.c_str(),
                std::string(ToString(r.status)).c_str(), r.cpu_s, r.message.c_str());
    for (const std::string& form : r.form_rejections) std::printf("    %s\n", form.c_str());
    if (r.status != PlanStatus::kSolved) {
      // A failure names, per grasp form tried, the rule that failed.
      EXPECT_FALSE(r.form_rejections.empty() && r.status == PlanStatus::kNoReachableGrasp)
          << r.message;
      continue;
    }
    ++solved;
    test::ExpectPhysicallyValidPlan(hand.hand, object.object, r);
  }
  std::printf("%s: %d of %d YCB meshes planned\n", GetParam().c_str(), solved, total);
  EXPECT_EQ(total, 12);
  // Issue 15's target is 11 of 12 for both hands. Measured with the published masses and the
  // hold rules (planner/hold.h: a 2-finger pinch must hang the object below its line and hold
  // its weight with the moment across the line; so must a 3+-finger pinch-line grasp):
  // dlr-hit-ii 8 (the mustard and windex bottles now at contacts that hold them, where the grip
  // needed elsewhere overran the springs; not the bleach, 5 fingers, no placement reaches; the
  // bowl, whose rim holds 0.03 x its weight; the drill, whose contacts hold 0.25 x; the lying
  // marker: its 2-finger pinches turn about their line, its 3-finger ones lie at its ends),
  // allegro-v4 8 since session 10 (the windex and the bleach, refused before by a scalar count
  // of 4 fingertips at 6.5 N, mu 0.5 and safety 2, are planned: their grasps' joint torque
  // limits hold at least 2 and 1.18 x their weight at the contacts, the springs' grip capped at the
  // fingertip limits, 1.34 and 1.84 x; the drill's contacts do not hold it; no reachable grasp
  // of the pitcher; the bowl and the lying marker as above; both dropped in simulation before
  // the rules). Since the pinch lines straight above a lying object's centre of mass
  // (planner/thin_parts.h) both hands plan the marker too. Session 11: dlr-hit-ii plans the
  // bleach with 3 fingers at its cap (the forms short of the fingertip-force count are tried
  // after the 5-finger one reaches nothing; its joints hold 1.56 x the weight, 1.09 with the
  // moment), 10; the windex bottle is refused by both hands (planner/stands.h: upright its
  // centre of mass falls 68.6 mm as it tips onto its side; it did so in simulation too): 9 and
  // 7. Session 12: allegro-v4 refuses the marker (planner/pinch_margin.h: its 14 mm fingertips
  // pinch it 12-13 deg off the normals, 16-17 deg after the lift's sag, past atan(mu / 2); both
  // controllers dropped it): 6; dlr-hit-ii refuses the bleach as too heavy (planner/lift_hold.h:
  // the springs' squeeze takes 88 % of the thumb's joint torque; both controllers dropped it): 8.
  // Since planner/rest_pose.h the windex bottle is planned lying in its rest pose, where neither
  // hand reaches a grasp that holds it (its status is then the lying object's).
  // The test holds what is reached (a floor).
  EXPECT_GE(solved, GetParam() == "dlr-hit-ii" ? 8 : 6);
}

INSTANTIATE_TEST_SUITE_P(BothHands, PlanYcbMatrixTest,
                         ::testing::Values(std::string("dlr-hit-ii"), std::string("allegro-v4")));

}  // namespace
}  // namespace vsg::planner
