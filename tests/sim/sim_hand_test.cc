#include "sim/sim_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

using executor::HandIoStatus;

struct Fixture {
  model::Hand hand = testing::LoadHandFile(std::string(VSG_TEST_DATA_DIR) + "/mixed_joints_hand.urdf");
  Plant plant{hand, testing::MakeTestCylinder(0.025, 0.1, 0.3, 0.5), PlantConfig{}, [] {
                PlantInitialState init;
                init.X_WH.translation() = Eigen::Vector3d(0, 0, 2);
                init.X_WO.translation() = Eigen::Vector3d(0, 0, 0.05);
                return init;
              }()};
};

TEST(SimHandTest, ReadsEachSampleOnceWithTheConfiguredTorqueKind) {
  Fixture fx;
  SimHand sim(fx.plant);
  EXPECT_EQ(sim.num_coordinates(), fx.hand.num_coordinates());
  executor::HandState s = executor::MakeHandState(sim.num_coordinates());
  ASSERT_EQ(sim.Read(&s), HandIoStatus::kOk);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(sim.Read(&s), HandIoStatus::kNoNewSample);
  EXPECT_FALSE(s.valid);
  ASSERT_EQ(sim.Advance(), StepStatus::kOk);
  ASSERT_EQ(sim.Read(&s), HandIoStatus::kOk);
  EXPECT_DOUBLE_EQ(s.t_s, fx.plant.time_s());
  EXPECT_EQ(s.q, fx.plant.sample().q);
  EXPECT_EQ(s.qd, fx.plant.sample().qd);
  EXPECT_EQ(s.tau_measured, fx.plant.sample().tau_sensor);
  EXPECT_EQ(s.tau_kind, model::TorqueSensing::kJointTorqueSensor);
  EXPECT_NEAR((s.g_H - Eigen::Vector3d(0, 0, -9.80665)).norm(), 0.0, 1e-12);

  SimHand ext(fx.plant, model::TorqueSensing::kExternalEstimate);
  ASSERT_EQ(ext.Read(&s), HandIoStatus::kOk);
  EXPECT_EQ(s.tau_measured, fx.plant.sample().tau_ext_estimate);
  EXPECT_EQ(s.tau_kind, model::TorqueSensing::kExternalEstimate);
}

TEST(SimHandTest, WriteRejectsBadCommandsAndClampsToEffortLimits) {
  Fixture fx;
  SimHand sim(fx.plant);
  EXPECT_EQ(sim.Write(model::HandVector::Zero(sim.num_coordinates() + 1)),
            HandIoStatus::kRejected);
  model::HandVector tau = model::HandVector::Zero(sim.num_coordinates());
  tau[1] = std::nan("");
  EXPECT_EQ(sim.Write(tau), HandIoStatus::kRejected);
  tau[1] = -100.0;  // thumb_j2 effort 0.5
  ASSERT_EQ(sim.Write(tau), HandIoStatus::kOk);
  ASSERT_EQ(sim.Advance(), StepStatus::kOk);
  EXPECT_DOUBLE_EQ(fx.plant.sample().tau_applied[1], -0.5);
  EXPECT_EQ(sim.limits().effort_N_m, fx.hand.effort_limits());
  EXPECT_EQ(sim.fault(), executor::HandFault::kNone);
}

}  // namespace
}  // namespace vsg::sim
