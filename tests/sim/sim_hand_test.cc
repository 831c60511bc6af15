#include "sim/sim_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "model/chain_dynamics.h"
#include "model/kinematics.h"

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

  // Without torque sensors the driver's observer starts at its first sample: estimate and
  // filtered velocity 0 (they need a second sample).
  SimHand ext(fx.plant, model::TorqueSensing::kExternalEstimate);
  ASSERT_EQ(ext.Read(&s), HandIoStatus::kOk);
  EXPECT_EQ(s.tau_measured, model::HandVector::Zero(fx.hand.num_coordinates()));
  EXPECT_EQ(s.qd, model::HandVector::Zero(fx.hand.num_coordinates()));
  EXPECT_EQ(s.q, fx.plant.sample().q);
  EXPECT_EQ(s.tau_kind, model::TorqueSensing::kExternalEstimate);
}

// The hand of the sensing tests: the mixed-joint test hand at 2 m, the object far below.
struct SensingRig {
  explicit SensingRig(PlantConfig config = PlantConfig{}) : plant(hand, object, config, Init()) {}
  static PlantInitialState Init() {
    PlantInitialState init;
    init.X_WH.translation() = Eigen::Vector3d(0, 0, 2);
    init.X_WO.translation() = Eigen::Vector3d(0, 0, 0.05);
    return init;
  }
  model::Hand hand =
      testing::LoadHandFile(std::string(VSG_TEST_DATA_DIR) + "/mixed_joints_hand.urdf");
  model::Object object = testing::MakeTestCylinder(0.025, 0.1, 0.3, 0.5);
  Plant plant;
};

// A joint PD hold about q0 from the plant's own state plus gravity compensation from the
// model (so the command is the same whatever the sensing), written through `io`.
void HoldStep(SimHand& io, const model::HandVector& q0, model::ChainDynamics& dyn) {
  const PlantSample& s = io.plant().sample();
  dyn.Update(s.q, s.qd, io.plant().g_H(), /*momentum=*/false, /*mass_matrix=*/false);
  const model::HandVector tau = 2.0 * (q0 - s.q) - 0.05 * s.qd - dyn.tau_g();
  ASSERT_EQ(io.Write(tau), HandIoStatus::kOk);
  ASSERT_EQ(io.Advance(), StepStatus::kOk);
}

// Oracle: a constant force f at the thumb's fingertip sphere centre is the external joint
// torque J_Sᵀ f (J from the model at the held pose). The driver's observer reaches it as a
// first-order lag of 1/K_O behind the 40 Hz velocity filter: 63 % within 1/K_O plus the
// filter's time constant (16.7 + 4.0 ms), and the steady state within 2 % once the finger is
// held still again.
TEST(SimHandTest, TheDriversObserverRecoversAKnownExternalTorqueWithItsLag) {
  SensingRig rig;
  const model::Hand& hand = rig.hand;
  SimHandSensing sensing =
      SensingFor(hand, rig.plant.config().actuator, model::TorqueSensing::kExternalEstimate);
  SimHand io(rig.plant, sensing);
  model::HandKinematics kin(hand);
  model::ChainDynamics dyn(hand);
  const model::HandVector q0 = rig.plant.sample().q;
  executor::HandState s = executor::MakeHandState(hand.num_coordinates(),
                                                  model::TorqueSensing::kExternalEstimate);
  for (int i = 0; i < 200; ++i) {  // 0.2 s of hold: the observer settles on zero
    ASSERT_EQ(io.Read(&s), HandIoStatus::kOk);
    HoldStep(io, q0, dyn);
  }
  ASSERT_EQ(io.Read(&s), HandIoStatus::kOk);
  // The thumb's joints (the soft hold leaves the prismatic index slider swaying; its filtered
  // velocity lags that motion).
  const model::Finger& thumb = hand.fingers()[0];
  EXPECT_LT(s.tau_measured.segment(thumb.first_coordinate, thumb.num_coordinates)
                .cwiseAbs()
                .maxCoeff(),
            2e-4)
      << s.tau_measured.transpose();

  const Eigen::Vector3d f_W(0.0, 0.3, -0.2);
  rig.plant.SetExternalForce(thumb.tip_link, thumb.p_TS, f_W);
  const double t_push = rig.plant.time_s();
  int k_big = thumb.first_coordinate;  // the coordinate with the largest expected torque
  Eigen::VectorXd expected;
  {
    kin.Update(rig.plant.sample().q);
    expected = kin.J_S(0).transpose() * (rig.plant.X_WH().linear().transpose() * f_W);
    Eigen::Index c = 0;
    expected.cwiseAbs().maxCoeff(&c);
    k_big += static_cast<int>(c);
  }
  const double target = expected[k_big - thumb.first_coordinate];
  ASSERT_GT(std::abs(target), 0.01);
  double t63 = -1.0;
  for (int i = 0; i < 500; ++i) {
    HoldStep(io, q0, dyn);
    ASSERT_EQ(io.Read(&s), HandIoStatus::kOk);
    if (t63 < 0.0 && s.tau_measured[k_big] / target >= 1.0 - std::exp(-1.0)) {
      t63 = s.t_s - t_push;
    }
  }
  EXPECT_GT(t63, 0.012);
  EXPECT_LT(t63, 0.0167 + 0.0040 + 0.003);
  kin.Update(rig.plant.sample().q);
  expected = kin.J_S(0).transpose() * (rig.plant.X_WH().linear().transpose() * f_W);
  for (int c = 0; c < thumb.num_coordinates; ++c) {
    EXPECT_NEAR(s.tau_measured[thumb.first_coordinate + c], expected[c],
                0.02 * std::abs(target) + 1e-4)
        << "coordinate " << c;
  }
}

// In free motion with no contact the external torque is 0. The observer models the plant's
// drives (rotor inertia, viscous and Coulomb friction): its estimate stays below a fifth of the
// Coulomb friction while the fingers swing (measured 3.6e-3 N m: the friction model is evaluated
// at the filtered velocity, which lags the true one by ≈ 4 ms at the swing's reversals, where
// tanh(q̇/ω_c) is steep); the same observer without the Coulomb term shows the drive's friction
// as a phantom external torque of its full size (what a driver with a wrong drive model reports
// on a real hand).
TEST(SimHandTest, InFreeMotionTheEstimateIsNearZeroOnlyWithThePlantsDriveModel) {
  auto run = [](bool model_coulomb) {
    SensingRig rig;
    SimHandSensing sensing = SensingFor(rig.hand, rig.plant.config().actuator,
                                        model::TorqueSensing::kExternalEstimate);
    if (!model_coulomb) sensing.observer.coulomb_friction_N_m = 0.0;
    SimHand io(rig.plant, sensing);
    model::ChainDynamics dyn(rig.hand);
    const model::HandVector q_mid = rig.plant.sample().q;
    executor::HandState s = executor::MakeHandState(rig.hand.num_coordinates(),
                                                    model::TorqueSensing::kExternalEstimate);
    double peak = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const double t = rig.plant.time_s();
      // A 1 Hz swing of 0.3 rad about the start on every revolute coordinate, inside the
      // joint limits (a limit stop is an external torque); the prismatic slider holds.
      model::HandVector q0 = q_mid;
      for (int k = 0; k < q0.size(); ++k) {
        if (rig.hand.coordinate_joint(k).type != model::JointType::kPrismatic) {
          q0[k] += 0.3 * std::sin(2.0 * 3.14159265358979 * t);
        }
      }
      HoldStep(io, q0, dyn);
      EXPECT_EQ(io.Read(&s), HandIoStatus::kOk);
      for (int k = 0; k < s.tau_measured.size(); ++k) {
        if (t > 0.1 && rig.hand.coordinate_joint(k).type != model::JointType::kPrismatic) {
          peak = std::max(peak, std::abs(s.tau_measured[k]));
        }
      }
    }
    return peak;
  };
  const double with_model = run(true);
  const double without_coulomb = run(false);
  std::printf("free swing, peak |estimate|: %.2e N m with the plant's drive model, %.2e without "
              "its Coulomb term (tau_c %.3f N m)\n",
              with_model, without_coulomb, PlantConfig{}.actuator.coulomb_friction_N_m);
  EXPECT_LT(with_model, 0.2 * PlantConfig{}.actuator.coulomb_friction_N_m);
  EXPECT_GT(without_coulomb, 0.8 * PlantConfig{}.actuator.coulomb_friction_N_m);
}

// A fork of the plant continues the sensing as one hand: the copied SimHand on the fork reads
// what the original reads on the original plant, sample for sample; a fresh SimHand on the fork
// restarts its observer (a different reading), which is what the copy avoids.
TEST(SimHandTest, ACopyOnAForkContinuesTheObserverBitForBit) {
  SensingRig rig;
  const SimHandSensing sensing = SensingFor(rig.hand, rig.plant.config().actuator,
                                            model::TorqueSensing::kExternalEstimate);
  SimHand a(rig.plant, sensing);
  model::ChainDynamics dyn(rig.hand);
  model::HandVector q0 = rig.plant.sample().q;
  q0.array() += 0.2;
  executor::HandState sa = executor::MakeHandState(rig.hand.num_coordinates(),
                                                   model::TorqueSensing::kExternalEstimate);
  executor::HandState sb = sa, sc = sa;
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(a.Read(&sa), HandIoStatus::kOk);
    HoldStep(a, q0, dyn);
  }
  const std::unique_ptr<Plant> fork = rig.plant.Fork();
  const std::unique_ptr<Plant> fork2 = rig.plant.Fork();
  SimHand b(a, *fork);
  SimHand c(*fork2, sensing);
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(a.Read(&sa), HandIoStatus::kOk);
    ASSERT_EQ(b.Read(&sb), HandIoStatus::kOk);
    ASSERT_EQ(c.Read(&sc), HandIoStatus::kOk);
    ASSERT_EQ(sa.q, sb.q) << "tick " << i;
    ASSERT_EQ(sa.qd, sb.qd) << "tick " << i;
    ASSERT_EQ(sa.tau_measured, sb.tau_measured) << "tick " << i;
    HoldStep(a, q0, dyn);
    HoldStep(b, q0, dyn);
    HoldStep(c, q0, dyn);
  }
  EXPECT_NE(sa.tau_measured, sc.tau_measured);
}

// The readings are rounded to the traits' position resolution (the Allegro's CAN frames carry
// 333.3/65536 degree counts), and the sensing of a hand comes from its traits.
TEST(SimHandTest, PositionsAreRoundedToTheTraitsResolution) {
  SensingRig rig;
  SimHandSensing sensing = SensingFor(rig.hand, rig.plant.config().actuator);
  EXPECT_EQ(sensing.kind, model::TorqueSensing::kJointTorqueSensor);  // no traits: the default
  EXPECT_EQ(sensing.position_resolution_rad, 0.0);
  sensing.position_resolution_rad = 0.01;
  SimHand io(rig.plant, sensing);
  executor::HandState s = executor::MakeHandState(rig.hand.num_coordinates());
  model::ChainDynamics dyn(rig.hand);
  model::HandVector q0 = rig.plant.sample().q;
  q0.array() += 0.123;
  for (int i = 0; i < 100; ++i) HoldStep(io, q0, dyn);
  ASSERT_EQ(io.Read(&s), HandIoStatus::kOk);
  const model::HandVector& q = rig.plant.sample().q;
  for (int k = 0; k < q.size(); ++k) {
    EXPECT_NEAR(s.q[k], q[k], 0.005 + 1e-12) << k;
    EXPECT_NEAR(s.q[k] / 0.01, std::round(s.q[k] / 0.01), 1e-9) << k;
  }
  sensing.position_resolution_rad = -1.0;
  EXPECT_THROW(SimHand(rig.plant, sensing), std::invalid_argument);
  sensing.position_resolution_rad = 0.0;
  sensing.kind = model::TorqueSensing::kNone;
  EXPECT_THROW(SimHand(rig.plant, sensing), std::invalid_argument);
  model::HandTraits none;
  none.torque_sensing = model::TorqueSensing::kNone;
  none.torque_noise_N_m = 0.0;
  const std::string path = std::string(VSG_TEST_DATA_DIR) + "/mixed_joints_hand.urdf";
  const model::Hand blind = model::Hand::FromUrdf(testing::ReadFile(path), path, none);
  EXPECT_THROW((void)SensingFor(blind, PlantConfig{}.actuator), std::invalid_argument);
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
