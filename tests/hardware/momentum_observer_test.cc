#include "executor/momentum_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "tests/hardware/hand_rig.h"

namespace vsg::hardware {
using executor::MomentumObserver;
using executor::MomentumObserverConfig;
using executor::VelocityFilter;
namespace {

using testing::AllegroHand;
using testing::DefaultRigOptions;
using testing::HandRig;

TEST(VelocityFilterTest, ConstantVelocityIsExactAndStepRespondsWithTheTimeConstant) {
  VelocityFilter f(2, 40.0);
  const double dt = 0.003;
  for (int i = 0; i < 200; ++i) {
    f.Update(0, 0.5 * i * dt, dt);  // 0.5 rad/s ramp
    f.Update(1, 1.0, dt);           // at rest
  }
  EXPECT_NEAR(f.velocity(0), 0.5, 1e-12);
  EXPECT_EQ(f.velocity(1), 0.0);
  // One sample of a new ramp: v = α × raw with α = 1 − exp(−2π 40 Hz × 3 ms) = 0.5297.
  VelocityFilter g(1, 40.0);
  g.Update(0, 0.0, dt);
  g.Update(0, 1.0 * dt, dt);
  EXPECT_NEAR(g.velocity(0), 1.0 - std::exp(-2.0 * M_PI * 40.0 * dt), 1e-12);
  g.Update(0, 5.0, -1.0);  // a bad dt changes nothing
  EXPECT_NEAR(g.velocity(0), 1.0 - std::exp(-2.0 * M_PI * 40.0 * dt), 1e-12);
  EXPECT_THROW(VelocityFilter(1, 0.0), std::invalid_argument);
}

TEST(MomentumObserverTest, ValidatesConfig) {
  MomentumObserverConfig c;
  c.gain_per_s = -1.0;
  try {
    c.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gain_per_s"), std::string::npos);
  }
  MomentumObserverConfig r;
  r.rotor_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MomentumObserver(AllegroHand(), r), std::invalid_argument);
}

// Oracle: the model plant with a known external torque, exact states at 333 Hz. The estimate
// must follow ṙ = K_O (τ_ext − r).
TEST(MomentumObserverTest, RecoversAStepOfExternalTorqueOnTheModelPlant) {
  const model::Hand& hand = AllegroHand();
  ModelAllegroPlantConfig pc = DefaultRigOptions().plant;
  ModelAllegroPlant plant(hand, pc);
  MomentumObserverConfig oc;
  oc.rotor_inertia_kg_m2 = pc.rotor_inertia_kg_m2;
  oc.viscous_friction_N_m_s_per_rad = pc.viscous_friction_N_m_s_per_rad;
  MomentumObserver obs(hand, oc);
  HoldController hold(hand, 0.3, 0.005);
  const int n = 16;
  executor::HandState s = executor::MakeHandState(n, model::TorqueSensing::kExternalEstimate);
  model::HandVector tau = model::HandVector::Zero(n);
  const double dt = 0.003;
  const int sub = 6;  // plant substeps per sample
  const int idx_j1 = plant.coordinate_of(1);
  const int thumb_j1 = plant.coordinate_of(13);
  double max_before = 0.0;
  double t63 = -1.0;
  const int i_step = 167;
  const double t_step = i_step * dt;
  for (int i = 0; i <= 333; ++i) {
    const double t = i * dt;
    if (i == i_step) {
      plant.set_external_torque(1, 0.05);
      plant.set_external_torque(13, -0.03);
    }
    for (int b = 0; b < 16; ++b) {
      s.q[plant.coordinate_of(b)] = plant.q(b);
      s.qd[plant.coordinate_of(b)] = plant.qd(b);
    }
    s.valid = true;
    s.t_s = t;
    ASSERT_TRUE(obs.Update(i == 0 ? 0.0 : dt, s.q, s.qd, tau, s.g_H));
    if (t < t_step) {
      max_before = std::max(max_before, obs.tau_ext_N_m().cwiseAbs().maxCoeff());
    } else if (t63 < 0.0 && obs.tau_ext_N_m()[idx_j1] >= 0.632 * 0.05) {
      t63 = t - t_step;
    }
    ASSERT_TRUE(hold.Update(s, &tau));
    AllegroJointArray tau_bus{};
    for (int b = 0; b < 16; ++b) tau_bus[b] = tau[plant.coordinate_of(b)];
    for (int k = 0; k < sub; ++k) plant.Step(dt / sub, tau_bus);
  }
  EXPECT_LT(max_before, 2e-3);  // discretisation only: the model is exact
  EXPECT_NEAR(obs.tau_ext_N_m()[idx_j1], 0.05, 0.0025);
  EXPECT_NEAR(obs.tau_ext_N_m()[thumb_j1], -0.03, 0.0015);
  // First-order response: 63 % after 1/K_O = 16.7 ms (to within a sample and the lag).
  EXPECT_GT(t63, 0.010);
  EXPECT_LT(t63, 0.025);
}

TEST(MomentumObserverTest, NonFiniteInputResets) {
  MomentumObserver obs(AllegroHand(), MomentumObserverConfig{});
  model::HandVector q = model::HandVector::Constant(16, 0.2);
  model::HandVector z = model::HandVector::Zero(16);
  ASSERT_TRUE(obs.Update(0.0, q, z, z, Eigen::Vector3d(0, 0, -9.81)));
  model::HandVector bad = q;
  bad[4] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(obs.Update(0.003, bad, z, z, Eigen::Vector3d(0, 0, -9.81)));
  EXPECT_TRUE(obs.tau_ext_N_m().isZero());
  EXPECT_FALSE(obs.Update(-1.0, q, z, z, Eigen::Vector3d(0, 0, -9.81)) &&
               obs.Update(-1.0, q, z, z, Eigen::Vector3d(0, 0, -9.81)));
}

// Through the whole chain — emulator, CAN frames (quantised positions), driver's velocity
// filter and observer: measure the estimate's noise and delay (documented in
// momentum_observer.h).
TEST(MomentumObserverTest, NoiseAndDelayThroughTheDriver) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  const int k1 = rig.driver().coordinate_of(1);
  for (int i = 0; i < 200; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  // Noise: 1 s at rest.
  std::vector<double> rest;
  for (int i = 0; i < 333; ++i) {
    ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
    for (int k = 0; k < 16; ++k) rest.push_back(rig.state().tau_measured[k]);
  }
  double sum = 0.0, sq = 0.0, peak = 0.0;
  for (double v : rest) {
    sum += v;
    sq += v * v;
    peak = std::max(peak, std::abs(v));
  }
  const double mean = sum / rest.size();
  const double stddev = std::sqrt(sq / rest.size() - mean * mean);
  // Step of 0.05 N·m on index_j1.
  const double t_step = rig.state().t_s;
  rig.plant().set_external_torque(1, 0.05);
  double t63 = -1.0, t95 = -1.0;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
    const double v = rig.state().tau_measured[k1];
    const double t = rig.state().t_s - t_step;
    if (t63 < 0.0 && v >= 0.632 * 0.05) t63 = t;
    if (t95 < 0.0 && v >= 0.95 * 0.05) t95 = t;
  }
  std::printf("observer through the driver: noise std %.2e N·m, peak %.2e N·m at rest; "
              "step 0.05 N·m: 63%% after %.1f ms, 95%% after %.1f ms, final %.4f N·m\n",
              stddev, peak, t63 * 1e3, t95 * 1e3, rig.state().tau_measured[k1]);
  RecordProperty("noise_std_N_m", std::to_string(stddev));
  RecordProperty("t63_ms", std::to_string(t63 * 1e3));
  EXPECT_LT(stddev, 1e-3);
  EXPECT_LT(peak, 5e-3);
  EXPECT_GT(t63, 0.010);
  EXPECT_LT(t63, 0.040);
  EXPECT_GT(t95, 0.0);
  EXPECT_LT(t95, 0.090);
  EXPECT_NEAR(rig.state().tau_measured[k1], 0.05, 0.005);
}

}  // namespace
}  // namespace vsg::hardware
