#include "sim/arm_motion.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace vsg::sim {
namespace {

TEST(ArmTrajectoryTest, MinimumJerkMoveEndpointsAndDerivatives) {
  ArmTrajectory arm(Eigen::Vector3d(0.1, 0.2, 0.3));
  const double end = arm.AppendMove(0.5, Eigen::Vector3d(0.1, 0.2, 0.35), 0.5);
  EXPECT_DOUBLE_EQ(end, 1.0);
  EXPECT_EQ(arm.Evaluate(0.2).p_WH_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_NEAR(arm.Evaluate(1.0).p_WH_m.z(), 0.35, 1e-15);
  EXPECT_NEAR(arm.Evaluate(2.0).p_WH_m.z(), 0.35, 1e-15);
  // Half way: s(1/2) = 1/2, peak velocity 15/8 · d / T.
  EXPECT_NEAR(arm.Evaluate(0.75).p_WH_m.z(), 0.325, 1e-15);
  EXPECT_NEAR(arm.Evaluate(0.75).v_WH_m_per_s.z(), 15.0 / 8.0 * 0.05 / 0.5, 1e-12);
  // Rest at both ends, C² joins.
  for (double t : {0.5, 1.0}) {
    EXPECT_NEAR(arm.Evaluate(t).v_WH_m_per_s.norm(), 0.0, 1e-12);
    EXPECT_NEAR(arm.Evaluate(t).a_WH_m_per_s2.norm(), 0.0, 1e-12);
  }
  // Velocity and acceleration are the derivatives of position (central differences).
  const double h = 1e-6;
  for (double t : {0.55, 0.7, 0.9, 0.99}) {
    const Eigen::Vector3d v_fd = (arm.Evaluate(t + h).p_WH_m - arm.Evaluate(t - h).p_WH_m) / (2 * h);
    const Eigen::Vector3d a_fd =
        (arm.Evaluate(t + h).v_WH_m_per_s - arm.Evaluate(t - h).v_WH_m_per_s) / (2 * h);
    EXPECT_NEAR((v_fd - arm.Evaluate(t).v_WH_m_per_s).norm(), 0.0, 1e-8) << t;
    EXPECT_NEAR((a_fd - arm.Evaluate(t).a_WH_m_per_s2).norm(), 0.0, 1e-6) << t;
  }
}

TEST(ArmTrajectoryTest, MovesQueueAfterEachOther) {
  ArmTrajectory arm(Eigen::Vector3d::Zero());
  arm.AppendMove(0.0, Eigen::Vector3d(1, 0, 0), 1.0);
  const double end = arm.AppendMove(0.2, Eigen::Vector3d(1, 1, 0), 2.0);
  EXPECT_DOUBLE_EQ(end, 3.0);  // starts when the first ends
  EXPECT_NEAR(arm.Evaluate(1.0).p_WH_m.y(), 0.0, 1e-15);
  EXPECT_NEAR(arm.Evaluate(2.0).p_WH_m.y(), 0.5, 1e-15);
  EXPECT_EQ(arm.final_target_m(), Eigen::Vector3d(1, 1, 0));
}

TEST(ArmTrajectoryTest, RejectsBadMoves) {
  ArmTrajectory arm(Eigen::Vector3d::Zero());
  try {
    arm.AppendMove(0.0, Eigen::Vector3d(1, 0, 0), 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("duration_s must be finite and > 0"), std::string::npos);
  }
  EXPECT_THROW(arm.AppendMove(0.0, Eigen::Vector3d(std::nan(""), 0, 0), 1.0),
               std::invalid_argument);
  EXPECT_THROW(ArmTrajectory(Eigen::Vector3d(0, INFINITY, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::sim
