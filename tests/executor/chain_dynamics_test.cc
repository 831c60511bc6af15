// The one-pass chain dynamics (model/chain_dynamics.h, the executor's per-cycle dynamics) against model::HandKinematics, an independent
// implementation (per-link Jacobians): sphere centres, their Jacobians, gravity forces and the
// mass matrix, at random configurations of both built-in hands and a massless test hand.
#include "model/chain_dynamics.h"

#include <gtest/gtest.h>

#include <random>

#include "test_support.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::model {
namespace {

void ExpectAgreement(const model::Hand& h, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  model::HandKinematics kin(h);
  ChainDynamics dyn(h);
  for (int trial = 0; trial < trials; ++trial) {
    const model::HandVector q = executor::testing::RandomQ(h, rng, 0.0);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    const Eigen::Vector3d g(u(rng), u(rng), u(rng));
    const model::HandVector qd = executor::testing::RandomVector(h.num_coordinates(), rng, 3.0);
    kin.Update(q);
    dyn.Update(q, qd, g, true, true);
    const model::HandVector tau_g = testing::ReferenceGravityForces(kin, g);
    const model::HandMatrix M = testing::ReferenceMassMatrix(kin);
    model::HandMatrix M_dyn;
    dyn.CalcMassMatrix(&M_dyn);
    EXPECT_EQ(M_dyn.rows(), h.num_coordinates());
    const double g_scale = 1e-12 * (1.0 + tau_g.cwiseAbs().maxCoeff());
    const double m_scale = 1e-12 * (1.0 + M.cwiseAbs().maxCoeff());
    EXPECT_LT((M_dyn - M).cwiseAbs().maxCoeff(), m_scale) << h.name() << " trial " << trial;
    for (int k = 0; k < h.num_coordinates(); ++k) {
      EXPECT_NEAR(dyn.tau_g()[k], tau_g[k], g_scale) << h.name() << " trial " << trial;
    }
    for (int fi = 0; fi < h.num_fingers(); ++fi) {
      const model::Finger& f = h.fingers()[fi];
      EXPECT_LT((dyn.p_HS(fi) - kin.p_HS(fi)).norm(), 1e-14) << h.name() << " " << f.name;
      ASSERT_EQ(dyn.J_S(fi).cols(), kin.J_S(fi).cols());
      EXPECT_LT((dyn.J_S(fi) - kin.J_S(fi)).cwiseAbs().maxCoeff(), 1e-14) << f.name;
      const auto block =
          M.block(f.first_coordinate, f.first_coordinate, f.num_coordinates, f.num_coordinates);
      ASSERT_EQ(dyn.M(fi).rows(), f.num_coordinates);
      EXPECT_LT((dyn.M(fi) - block).cwiseAbs().maxCoeff(), m_scale) << f.name;
      const auto qd_f = qd.segment(f.first_coordinate, f.num_coordinates);
      EXPECT_LT((dyn.v_HS(fi) - kin.J_S(fi) * qd_f).norm(), 1e-13) << f.name;
      EXPECT_LT((dyn.momentum().segment(f.first_coordinate, f.num_coordinates) - block * qd_f)
                    .cwiseAbs()
                    .maxCoeff(),
                3.0 * m_scale)
          << f.name;
    }
    // The momentum alone (the executor's path) is the same, and the rest is unchanged.
    const model::HandVector p_with_M = dyn.momentum();
    dyn.Update(q, qd, g, true, false);
    EXPECT_EQ(dyn.momentum(), p_with_M);
    // Without the mass matrix the rest is unchanged.
    dyn.Update(q, qd, g, false, false);
    for (int k = 0; k < h.num_coordinates(); ++k) EXPECT_NEAR(dyn.tau_g()[k], tau_g[k], g_scale);
  }
}

TEST(ChainDynamicsTest, AgreesWithModelKinematicsOnTheDlrHitII) {
  ExpectAgreement(executor::testing::BuiltinHand(executor::testing::kDlr), 50, 1);
}

TEST(ChainDynamicsTest, AgreesWithModelKinematicsOnTheAllegro) {
  ExpectAgreement(executor::testing::BuiltinHand(executor::testing::kAllegro), 50, 2);
}

TEST(ChainDynamicsTest, MasslessHandHasNoGravityOrInertia) {
  const model::Hand& h = executor::testing::DataHand("massless_two_finger.urdf");
  ExpectAgreement(h, 5, 3);
  ChainDynamics dyn(h);
  dyn.Update(executor::testing::MidRange(h), model::HandVector::Ones(h.num_coordinates()),
             Eigen::Vector3d(0, 0, -9.81), true, true);
  EXPECT_EQ(dyn.tau_g().norm(), 0.0);
  EXPECT_EQ(dyn.M(0).norm(), 0.0);
}

TEST(ChainDynamicsTest, MassMatrixGivesTheKineticEnergyOfTheLinks) {
  // ½ q̇ᵀ M q̇ equals Σ ½ (m v_cm² + ωᵀ I ω) of the links, velocities by finite differences of
  // the model's link poses.
  const model::Hand& h = executor::testing::BuiltinHand(executor::testing::kDlr);
  std::mt19937 rng(4);
  ChainDynamics dyn(h);
  model::HandKinematics a(h), b(h);
  for (int trial = 0; trial < 10; ++trial) {
    const model::HandVector q = executor::testing::RandomQ(h, rng);
    const model::HandVector qd = executor::testing::RandomVector(h.num_coordinates(), rng, 2.0);
    const double dt = 1e-7;
    a.Update(q - 0.5 * dt * qd);
    b.Update(q + 0.5 * dt * qd);
    double T = 0.0;
    for (int l = 0; l < static_cast<int>(h.links().size()); ++l) {
      const model::Link& link = h.links()[l];
      if (link.mass_kg <= 0.0) continue;
      const Eigen::Vector3d v = (b.X_HL(l) * link.p_LCm - a.X_HL(l) * link.p_LCm) / dt;
      const Eigen::Matrix3d Rdot = (b.X_HL(l).linear() - a.X_HL(l).linear()) / dt;
      const Eigen::Matrix3d R = 0.5 * (a.X_HL(l).linear() + b.X_HL(l).linear());
      const Eigen::Matrix3d W = Rdot * R.transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      T += 0.5 * link.mass_kg * v.squaredNorm() + 0.5 * w.dot(R * link.I_Cm_L * R.transpose() * w);
    }
    dyn.Update(q, qd, Eigen::Vector3d::Zero(), false, true);
    double T_M = 0.0;
    for (int fi = 0; fi < h.num_fingers(); ++fi) {
      const model::Finger& f = h.fingers()[fi];
      const auto qf = qd.segment(f.first_coordinate, f.num_coordinates);
      T_M += 0.5 * qf.dot(dyn.M(fi) * qf);
    }
    EXPECT_NEAR(T_M, T, 1e-6 * T) << "trial " << trial;
  }
}

// ∂T/∂q (the velocity-product torque Cᵀ q̇ of the momentum observer) against central finite
// differences of T(q) = ½ q̇ᵀ M(q) q̇ with the model's mass matrix, q̇ held.
void ExpectVelocityProductIsEnergyGradient(const model::Hand& h, unsigned seed) {
  std::mt19937 rng(seed);
  ChainDynamics dyn(h);
  model::HandKinematics kin(h);
  auto energy = [&](const model::HandVector& q, const model::HandVector& qd) {
    kin.Update(q);
    const model::HandMatrix M = testing::ReferenceMassMatrix(kin);
    return 0.5 * qd.dot(M * qd);
  };
  double largest = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const model::HandVector q = executor::testing::RandomQ(h, rng, 0.05);
    const model::HandVector qd = executor::testing::RandomVector(h.num_coordinates(), rng, 3.0);
    dyn.Update(q, qd, Eigen::Vector3d::Zero(), true, false);
    for (int k = 0; k < h.num_coordinates(); ++k) {
      const double e = 1e-6;
      model::HandVector qp = q, qm = q;
      qp[k] += e;
      qm[k] -= e;
      const double fd = (energy(qp, qd) - energy(qm, qd)) / (2.0 * e);
      largest = std::max(largest, std::abs(fd));
      EXPECT_NEAR(dyn.velocity_product()[k], fd, 1e-8 + 1e-6 * std::abs(fd))
          << h.name() << " trial " << trial << " coordinate " << k;
    }
  }
  EXPECT_GT(largest, 1e-4) << "the velocities are too slow to test anything";
}

TEST(ChainDynamicsTest, VelocityProductIsTheKineticEnergyGradientOnTheDlrHitII) {
  ExpectVelocityProductIsEnergyGradient(executor::testing::BuiltinHand(executor::testing::kDlr), 5);
}

TEST(ChainDynamicsTest, VelocityProductIsTheKineticEnergyGradientOnTheAllegro) {
  ExpectVelocityProductIsEnergyGradient(executor::testing::BuiltinHand(executor::testing::kAllegro), 6);
}

}  // namespace
}  // namespace vsg::model
