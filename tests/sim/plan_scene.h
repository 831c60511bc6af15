#pragma once
// A built-in plan with the hand and object it names, loaded for the sim tests.

#include <string>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"

namespace vsg::sim::testing {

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
