// A short run of the plant's own integrator (IntegratorKind::kPlantRungeKutta3) for the
// sanitizer build, which skips the slow tests/sim/plant_stepper_test.cc: the hand descending
// onto the glue stick under a changing command, a push on the thumb on and off, the object's
// mass centre off its origin. Its derivative equals Simbody's forward dynamics throughout.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "sim/plant.h"
#include "tests/sim/derivative_check.h"
#include "tests/sim/plan_scene.h"

namespace vsg::sim {
namespace {

TEST(PlantStepperQuickTest, DerivativeEqualsSimbodysOnAShortDescent) {
  testing::PlanScene s("builtin:dlr-hit-ii/glue-stick/3-finger-top");
  s.object.mass.p_OCm_m = Eigen::Vector3d(0.004, -0.003, 0.012);
  PlantInitialState init;
  init.X_WH = s.plan.arm.X_WH_grasp;
  init.X_WH.translation().z() += 0.02;
  init.X_WO = s.plan.arm.X_WH_grasp * s.plan.X_HO;
  const int n = s.hand.num_coordinates();
  init.q = model::HandVector::Zero(n);
  for (int k = 0; k < n; ++k) {
    init.q[k] = 0.5 * (s.hand.lower_limits()[k] + s.hand.upper_limits()[k]);
  }
  Plant plant(s.hand, s.object, PlantConfig{}, init);
  (void)plant.MoveArm(s.plan.arm.X_WH_grasp.translation(), 0.3);
  model::HandVector tau(n);
  constexpr int kTicks = 250;
  for (int i = 0; i < kTicks; ++i) {
    for (int k = 0; k < n; ++k) tau[k] = 0.1 + 0.05 * std::sin(0.02 * i + k);
    ASSERT_TRUE(plant.SetTorqueCommand(tau));
    if (i == 100) {
      plant.SetExternalForce(s.hand.fingers()[0].tip_link, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(0.0, 0.4, 0.3));
    }
    if (i == 150) plant.ClearExternalForces();
    ASSERT_EQ(plant.Step(), StepStatus::kOk) << "tick " << i;
    if (i % 25 == 0) (void)testing::CompareStateDerivatives(plant, "tick " + std::to_string(i));
  }
  // The palm is where the 0.3 s minimum-jerk move puts it (its prescribed q, not integrated),
  // and the run took one step per tick at least.
  const double tau_move = plant.time_s() / 0.3;
  const double shape =
      tau_move * tau_move * tau_move * (10.0 - 15.0 * tau_move + 6.0 * tau_move * tau_move);
  const double z0 = init.X_WH.translation().z(), z1 = s.plan.arm.X_WH_grasp.translation().z();
  EXPECT_NEAR(plant.X_WH().translation().z(), z0 + (z1 - z0) * shape, 1e-12);
  EXPECT_GE(plant.stats().steps, kTicks);
}

}  // namespace
}  // namespace vsg::sim
