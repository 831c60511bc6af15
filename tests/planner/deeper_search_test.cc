// The automatic form choice's deeper search (planner/plan_search.cc SearchGrasps): when no form
// gives a grasp within the first budget of full checks and some (form, approach) pair left
// candidates unchecked, those pairs are searched again with a requested form's budget.
//
// A φ74 mm ball (an orange's size), 150 g, with the DLR/HIT II: every chord through a sphere's
// centre ranks alike by ε, and the first few hundred 3-finger candidates miss the IK by
// 0.4-4 mm, so the first 48 full checks per list gave no grasp of any form and the plan was
// refused ("no reachable grasp", session 18, found trying household shapes). A request for the
// 3-finger form alone checks up to 1000 and found one at the 572nd: the automatic plan must now
// be that same grasp (two paths through the planner agreeing), say that the deeper search found
// it, and pass the physical checks of tests/planner/plan_checks.h.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/mesh_io.h"
#include "datasets/primitives.h"
#include "model/grasp_plan.h"
#include "planner/plan.h"
#include "tests/planner/plan_checks.h"
#include "tests/planner/plan_scene_cache.h"

namespace vsg::planner {
namespace {

TEST(DeeperSearchTest, AnAutomaticPlanOfABallFindsTheGraspARequestedFormFinds) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "vsg_deeper_search";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "ball-74mm.off";
  datasets::WriteMesh(file, datasets::MakeSphereMesh(0.037, 0.006), datasets::MeshFormat::kOff);
  datasets::ObjectOptions options;
  options.mass_kg = 0.15;
  const datasets::LoadedObject object = datasets::LoadObject(file.string(), options);

  PlanRequest request;
  request.timeout_s = test::kTestTimeout_s;
  const PlanResult automatic = PlanGrasp(hand.hand, object.object, request);
  std::printf("auto: %s %.3f s CPU, %d checked  %s\n",
              std::string(ToString(automatic.status)).c_str(), automatic.cpu_s,
              automatic.candidates_checked, automatic.message.c_str());
  ASSERT_EQ(automatic.status, PlanStatus::kSolved) << automatic.message;
  ASSERT_EQ(automatic.plan->fingers.size(), 3u) << automatic.plan->rationale;
  const std::size_t note = automatic.plan->rationale.find("Found by a deeper search of ");
  ASSERT_NE(note, std::string::npos) << automatic.plan->rationale;
  EXPECT_NE(automatic.plan->rationale.find("3-finger top", note), std::string::npos)
      << automatic.plan->rationale;
  EXPECT_NE(automatic.message.find("(by the deeper search)"), std::string::npos)
      << automatic.message;
  test::ExpectPhysicallyValidPlan(hand.hand, object.object, automatic);

  request.fingers = FingerForm::kThree;
  const PlanResult three = PlanGrasp(hand.hand, object.object, request);
  ASSERT_EQ(three.status, PlanStatus::kSolved) << three.message;
  model::GraspPlan a = *automatic.plan, b = *three.plan;
  a.rationale.clear();
  b.rationale.clear();
  EXPECT_EQ(model::ToJson(a), model::ToJson(b));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vsg::planner
