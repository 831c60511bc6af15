#pragma once
// A built-in plan with the hand and object it names, loaded for the sim tests.

#include <string>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"

namespace vsg::sim::testing {

/// A hand-assembled plan of session 8 frozen as a test scene (tests/sim/data/handmade_plans/,
/// README there): `setup` is "glue-stick-3-finger-top", "glue-stick-2-finger-top" or
/// "spray-bottle-5-finger-top". For tests of the simulator and the executor that need a fixed
/// realistic grasp, not the built-in plans (the planner's output, which move with it).
inline std::string HandmadePlan(const std::string& setup) {
  return std::string(::vsg::test_paths::SourceDir()) + "/tests/sim/data/handmade_plans/" + setup +
         ".json";
}

struct PlanScene {
  explicit PlanScene(const std::string& plan_name)
      : plan(datasets::LoadPlan(plan_name).plan),
        hand(datasets::LoadHand(plan.hand.name).hand),
        object(datasets::LoadObject(plan.object.name).object) {}
  model::GraspPlan plan;
  model::Hand hand;
  model::Object object;
};

}  // namespace vsg::sim::testing
