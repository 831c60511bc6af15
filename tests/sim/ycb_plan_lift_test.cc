// A YCB mesh the planner plans for is lifted at zero error by the adaptive controller: the
// user's path (vsgrasp plan, then vsgrasp simulate) through the libraries, for the grasp whose
// drop the planner's hold rules did not predict (issue 15).
//
// The Allegro V4's 4-finger grasp of 003_cracker_box (session 16): the fanned index and ring
// fingers' spring lines lay 24.5 deg off their contact normals, 90 % of their friction cones
// (μ 0.5) before any weight; in the lift the index slid at its cone, 16.7 mm up the box, and the
// box settled 10.8 mm in the fingers, past the 10 mm slip tolerance (dropped_on_lift). The
// planner now asks each contact's force as the executor gives it (planner/spring_load.h) to stay
// within its cone and plans another grasp.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>

#include "datasets/catalogue.h"
#include "executor/config.h"
#include "planner/plan.h"
#include "sim/trial.h"

namespace vsg::sim {
namespace {

struct Case {
  const char* hand;
  const char* mesh;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.hand << " " << c.mesh; }

class YcbPlanLiftTest : public ::testing::TestWithParam<Case> {};

TEST_P(YcbPlanLiftTest, ThePlannedGraspIsLiftedAtZeroError) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  const std::filesystem::path path =
      dir != nullptr ? std::filesystem::path(dir) / GetParam().mesh : "";
  if (dir == nullptr || !std::filesystem::exists(path)) {
    GTEST_SKIP() << "VSG_YCB_DIR not set or without " << GetParam().mesh;
  }
  const model::Hand hand = datasets::LoadHand(GetParam().hand).hand;
  const model::Object object = datasets::LoadObject(path.string()).object;
  planner::PlanRequest request;
  request.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  const planner::PlanResult planned = planner::PlanGrasp(hand, object, request);
  ASSERT_EQ(planned.status, planner::PlanStatus::kSolved) << planned.message;
  const model::GraspPlan& plan = *planned.plan;
  TrialSpec spec;  // zero position error, seed 1: the pipeline smoke's trial
  TrialConfig config;
  const TrialResult r = RunTrial(hand, object, plan, executor::Strategy::kAdaptive, spec, config);
  std::printf("%s %s: %zu fingers, %s, rise %.1f mm (%s)\n", GetParam().hand, GetParam().mesh,
              plan.fingers.size(), std::string(ToString(r.outcome)).c_str(), 1e3 * r.object_rise_m,
              r.detail.c_str());
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_GE(r.object_rise_m, plan.arm.lift_height_m - config.slip_tolerance_m);
}

INSTANTIATE_TEST_SUITE_P(Issue15, YcbPlanLiftTest,
                         ::testing::Values(Case{"allegro-v4", "003_cracker_box.ply"}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = std::string(info.param.hand) + "_" + info.param.mesh;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace vsg::sim
