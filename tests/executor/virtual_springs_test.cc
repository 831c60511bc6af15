// Oracles for the virtual spring frame (paper eq. 2–10): torques against finite differences of
// an independently written energy, forces against K(‖x_a − x_b‖ − l_0), the one-sided
// collision springs, the damping along the spring (eq. 4) and its passivity, and the
// effective mass behind a damping ratio.
#include "executor/virtual_springs.h"

#include <gtest/gtest.h>

#include <random>

#include "test_support.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::executor {
namespace {

using testing::BuiltinHand;
using testing::FdDirectional;
using testing::FdGradient;
using testing::SpringEnergy;
using testing::TipDistance;

class SpringFrameTest : public ::testing::TestWithParam<const char*> {
 protected:
  const model::Hand& hand() const { return BuiltinHand(GetParam()); }

  // Springs over all fingers (thumb first), with random parameters.
  void MakeSprings(std::mt19937& rng, double l_safe_lo, double l_safe_hi) {
    thumb_.clear();
    collision_.clear();
    std::uniform_real_distribution<double> rest(0.02, 0.08), K(100.0, 300.0), D(5.0, 100.0),
        safe(l_safe_lo, l_safe_hi);
    for (int f = 1; f < hand().num_fingers(); ++f) {
      thumb_.push_back({0, f, rest(rng), K(rng), D(rng), std::nullopt});
    }
    for (int f = 1; f + 1 < hand().num_fingers(); ++f) {
      collision_.push_back({f, f + 1, safe(rng), K(rng), D(rng), std::nullopt});
    }
  }

  std::vector<SpringConfig> thumb_, collision_;
};

INSTANTIATE_TEST_SUITE_P(BuiltinHands, SpringFrameTest,
                         ::testing::Values(testing::kDlr, testing::kAllegro));

TEST_P(SpringFrameTest, TorqueIsNegativeEnergyGradient) {
  std::mt19937 rng(20240611);
  model::HandKinematics kin(hand());
  int active_collisions = 0, inactive_collisions = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Safe distances around the typical adjacent-tip distance, so both branches of eq. 8 occur.
    MakeSprings(rng, 0.01, 0.06);
    const HandVector q = testing::RandomQ(hand(), rng);
    VirtualSpringFrame frame(hand(), thumb_, collision_);
    kin.Update(q);
    HandVector tau;
    frame.Calc(FingertipsOf(kin, HandVector::Zero(hand().num_coordinates())), &tau);
    const HandVector grad = FdGradient(
        [&](const HandVector& qq) { return SpringEnergy(hand(), thumb_, collision_, qq); }, q);
    for (int k = 0; k < q.size(); ++k) {
      EXPECT_NEAR(tau[k], -grad[k], 1e-6 * (1.0 + grad.cwiseAbs().maxCoeff()))
          << "trial " << trial << " coordinate " << k;
    }
    EXPECT_NEAR(frame.energy_J(), SpringEnergy(hand(), thumb_, collision_, q), 1e-12);
    for (int i = 0; i < frame.num_collision_springs(); ++i) {
      (frame.collision_reading(i).active ? active_collisions : inactive_collisions) += 1;
    }
  }
  if (hand().num_fingers() > 2) {
    EXPECT_GT(active_collisions, 0)
        << "the random configurations never compressed a collision spring";
    EXPECT_GT(inactive_collisions, 0);
  }
}

TEST_P(SpringFrameTest, ForceAlongSpringIsStiffnessTimesStretch) {
  std::mt19937 rng(7);
  model::HandKinematics kin(hand());
  for (int trial = 0; trial < 20; ++trial) {
    MakeSprings(rng, 0.02, 0.05);
    const HandVector q = testing::RandomQ(hand(), rng);
    VirtualSpringFrame frame(hand(), thumb_, collision_);
    kin.Update(q);
    HandVector tau;
    frame.Calc(FingertipsOf(kin, HandVector::Zero(hand().num_coordinates())), &tau);
    const std::vector<Eigen::Vector3d> x = testing::Tips(hand(), q);
    for (int i = 0; i < frame.num_thumb_springs(); ++i) {
      const SpringConfig& s = thumb_[i];
      const double l = (x[0] - x[s.finger_b]).norm();
      const SpringReading& r = frame.thumb_reading(i);
      EXPECT_NEAR(r.length_m, l, 1e-12);
      EXPECT_NEAR(r.spring_force_N, s.stiffness_N_per_m * (l - s.length_m), 1e-9);
      EXPECT_TRUE(r.active);
      EXPECT_NEAR((r.u_ab - (x[0] - x[s.finger_b]) / l).norm(), 0.0, 1e-12);
    }
    for (int i = 0; i < frame.num_collision_springs(); ++i) {
      const SpringConfig& s = collision_[i];
      const double l = (x[s.finger_a] - x[s.finger_b]).norm();
      const SpringReading& r = frame.collision_reading(i);
      EXPECT_NEAR(r.length_m, l, 1e-12);
      EXPECT_EQ(r.active, l <= s.length_m);
      EXPECT_NEAR(r.spring_force_N, l <= s.length_m ? s.stiffness_N_per_m * (l - s.length_m) : 0.0,
                  1e-9);
      EXPECT_LE(r.spring_force_N, 0.0) << "a collision spring only repels";
    }
  }
}

TEST_P(SpringFrameTest, CollisionSpringZeroAboveSafeDistanceAndRepelsBelow) {
  if (hand().num_fingers() < 3) GTEST_SKIP() << "no adjacent non-thumb fingers";
  std::mt19937 rng(99);
  model::HandKinematics kin(hand());
  const model::Hand& h = hand();
  for (int trial = 0; trial < 20; ++trial) {
    const HandVector q = testing::RandomQ(h, rng);
    const HandVector qd = testing::RandomVector(h.num_coordinates(), rng, 1.0);
    const int a = 1 + trial % (h.num_fingers() - 2), b = a + 1;
    const double l = TipDistance(h, a, b, q);
    kin.Update(q);
    HandVector tau;

    // Just above the safe distance: exactly zero torque, also with the fingers moving.
    VirtualSpringFrame off(h, {}, {{a, b, 0.999 * l, 160.0, 80.0, std::nullopt}});
    off.Calc(FingertipsOf(kin, qd), &tau);
    for (int k = 0; k < tau.size(); ++k) EXPECT_EQ(tau[k], 0.0);
    EXPECT_FALSE(off.collision_reading(0).active);
    EXPECT_EQ(off.collision_reading(0).damping_force_N, 0.0);
    EXPECT_EQ(off.energy_J(), 0.0);

    // Below it: the torque moves each fingertip away from the other.
    VirtualSpringFrame on(h, {}, {{a, b, 1.2 * l, 160.0, 80.0, std::nullopt}});
    on.Calc(FingertipsOf(kin, HandVector::Zero(h.num_coordinates())), &tau);
    ASSERT_TRUE(on.collision_reading(0).active);
    auto dist = [&](const HandVector& qq) { return TipDistance(h, a, b, qq); };
    EXPECT_GT(FdDirectional(dist, q, tau), 0.0);
    for (int f : {a, b}) {
      HandVector only_f = HandVector::Zero(h.num_coordinates());
      const model::Finger& fi = h.fingers()[f];
      only_f.segment(fi.first_coordinate, fi.num_coordinates) =
          tau.segment(fi.first_coordinate, fi.num_coordinates);
      EXPECT_GT(FdDirectional(dist, q, only_f), 0.0) << "finger " << fi.name;
    }
    for (int f = 0; f < h.num_fingers(); ++f) {
      if (f == a || f == b) continue;
      const model::Finger& fi = h.fingers()[f];
      EXPECT_EQ(tau.segment(fi.first_coordinate, fi.num_coordinates).norm(), 0.0);
    }
  }
}

TEST_P(SpringFrameTest, DampingActsAlongTheSpring) {
  // eq. 4: the damping torque is −J_abᵀ D J_ab θ̇ with J_ab = ∂l/∂θ, here from finite
  // differences of the distance.
  std::mt19937 rng(3);
  const model::Hand& h = hand();
  model::HandKinematics kin(h);
  for (int trial = 0; trial < 20; ++trial) {
    const HandVector q = testing::RandomQ(h, rng);
    const HandVector qd = testing::RandomVector(h.num_coordinates(), rng, 2.0);
    const int b = 1 + trial % (h.num_fingers() - 1);
    const double D = 37.0;
    VirtualSpringFrame frame(h, {{0, b, 0.05, 220.0, D, std::nullopt}}, {});
    kin.Update(q);
    HandVector with, without;
    frame.Calc(FingertipsOf(kin, qd), &without, false);
    frame.Calc(FingertipsOf(kin, qd), &with, true);
    const HandVector grad_l =
        FdGradient([&](const HandVector& qq) { return TipDistance(h, 0, b, qq); }, q);
    const HandVector expected = -D * grad_l * grad_l.dot(qd);
    for (int k = 0; k < q.size(); ++k) {
      EXPECT_NEAR(with[k] - without[k], expected[k], 1e-6 * (1.0 + expected.cwiseAbs().maxCoeff()));
    }
    EXPECT_NEAR(frame.thumb_reading(0).length_rate_m_per_s, grad_l.dot(qd), 1e-7);
    EXPECT_NEAR(frame.thumb_reading(0).damping_force_N, D * grad_l.dot(qd), 1e-5);
  }
}

TEST_P(SpringFrameTest, FrameIsPassiveAlongScriptedMotion) {
  // Power into the mechanism P = τᵀθ̇ and stored energy V: P + dV/dt = −Σ D l̇² ≤ 0.
  const model::Hand& h = hand();
  std::mt19937 rng(11);
  MakeSprings(rng, 0.03, 0.07);
  VirtualSpringFrame frame(h, thumb_, collision_);
  model::HandKinematics kin(h);
  const HandVector q0 = testing::MidRange(h);
  const HandVector amp = 0.3 * (h.upper_limits() - h.lower_limits());
  const HandVector omega = testing::RandomVector(h.num_coordinates(), rng, 6.0);
  double worst = -1e300, dissipated = 0.0;
  const double dt = 1e-3;
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * dt;
    HandVector q(h.num_coordinates()), qd(h.num_coordinates());
    for (int k = 0; k < q.size(); ++k) {
      q[k] = q0[k] + amp[k] * std::sin(omega[k] * t + k);
      qd[k] = amp[k] * omega[k] * std::cos(omega[k] * t + k);
    }
    kin.Update(q);
    HandVector tau;
    frame.Calc(FingertipsOf(kin, qd), &tau);
    const double Vdot = FdDirectional(
        [&](const HandVector& qq) { return SpringEnergy(h, thumb_, collision_, qq); }, q, qd);
    const double net = tau.dot(qd) + Vdot;
    worst = std::max(worst, net);
    dissipated -= net * dt;
  }
  EXPECT_LE(worst, 1e-6) << "the spring frame injected power";
  EXPECT_GT(dissipated, 0.0) << "the damping never acted";
}

TEST_P(SpringFrameTest, EffectiveMassIsTheInertiaAlongTheSpring) {
  // m_eff = 1 / (∇l M⁻¹ ∇lᵀ) over the whole hand, ∇l from finite differences.
  const model::Hand& h = hand();
  std::mt19937 rng(5);
  model::HandKinematics kin(h);
  for (int trial = 0; trial < 10; ++trial) {
    const HandVector q = testing::RandomQ(h, rng);
    const int b = 1 + trial % (h.num_fingers() - 1);
    kin.Update(q);
    model::HandMatrix M;
    M = model::testing::ReferenceMassMatrix(kin);
    const HandVector g =
        FdGradient([&](const HandVector& qq) { return TipDistance(h, 0, b, qq); }, q, 1e-7);
    const Eigen::MatrixXd Mx = M;
    const Eigen::VectorXd gx = g;
    const double expected = 1.0 / gx.dot(Mx.ldlt().solve(gx));
    EXPECT_NEAR(EffectiveSpringMass(kin, M, 0, b), expected, 1e-5 * expected);
    EXPECT_GT(expected, 0.0);
  }
}

}  // namespace
}  // namespace vsg::executor
