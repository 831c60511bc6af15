// Contact detection (paper phase 2) through the executor with scripted inputs at 1 kHz:
// a torque step of 10 σ is detected within 5 ms, 10 s of σ = 0.005 N·m noise is not, and the
// momentum observer of the torque-sensor path does not mistake inertial torque for contact.
#include "executor/contact_detector.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "test_support.h"

namespace vsg::executor {
namespace {

using testing::BuiltinHand;

constexpr double kSigma_N_m = 0.005;
constexpr double kDt_s = 1e-3;
const Eigen::Vector3d kGravity_H(0.0, 0.0, -model::kStandardGravity_m_per_s2);

class DetectionTest : public ::testing::TestWithParam<const char*> {
 protected:
  const model::Hand& hand() const { return BuiltinHand(GetParam()); }
  TorqueKind kind() const { return testing::KindOf(GetParam()); }

  // The measured torque of a hand held still at q with the external torque tau_ext, plus noise.
  HandVector Measured(const HandVector& q, const HandVector& tau_ext, std::mt19937& rng) const {
    std::normal_distribution<double> noise(0.0, kSigma_N_m);
    HandVector tau = kind() == TorqueKind::kJointTorqueSensor
                         ? testing::StaticSensorTorque(hand(), q, kGravity_H, tau_ext)
                         : tau_ext;
    for (int k = 0; k < tau.size(); ++k) tau[k] += noise(rng);
    return tau;
  }

  HandState State(double t, const HandVector& q, const HandVector& tau) const {
    HandState s = MakeHandState(hand().num_coordinates(), kind());
    s.t_s = t;
    s.q = q;
    s.tau_measured = tau;
    s.g_H = kGravity_H;
    s.valid = true;
    return s;
  }
};

INSTANTIATE_TEST_SUITE_P(BuiltinHands, DetectionTest,
                         ::testing::Values(testing::kDlr, testing::kAllegro));

TEST_P(DetectionTest, TenSigmaStepDetectedWithinFiveMilliseconds) {
  const model::Hand& h = hand();
  const HandVector q = testing::MidRange(h);
  double worst_delay = 0.0;
  for (int seed = 0; seed < 20; ++seed) {
    for (const char* finger : {"index", "ring"}) {
      std::mt19937 rng(1000 + seed);
      GraspExecutor ex(h, testing::MakeConfig(GetParam()));
      const int f = *h.FindFinger(finger);
      // The step on the finger's flexion joint (coordinate 1 of the finger), either sign.
      const int k = h.fingers()[f].first_coordinate + 1;
      const double step = (seed % 2 == 0 ? 1.0 : -1.0) * 10.0 * kSigma_N_m;
      const double t_step = 0.2;
      HandVector tau_ext = HandVector::Zero(h.num_coordinates());
      HandVector cmd;
      int i = 0;
      for (; i < 400 && ex.first_contact_finger() < 0; ++i) {
        const double t = i * kDt_s;
        tau_ext[k] = t >= t_step - 1e-12 ? step : 0.0;
        ASSERT_FALSE(IsFault(ex.Update(State(t, q, Measured(q, tau_ext, rng)), &cmd)));
      }
      ASSERT_EQ(ex.first_contact_finger(), f) << "seed " << seed << ", finger " << finger;
      const double delay = ex.first_contact_time_s() - t_step;
      EXPECT_GE(delay, 0.0) << "triggered before the step";
      EXPECT_LE(delay, 0.005 + 1e-9) << "seed " << seed << ", finger " << finger;
      worst_delay = std::max(worst_delay, delay);
      EXPECT_EQ(ex.hand_phase(), HandPhase::kAdaptive);
      EXPECT_EQ(ex.finger_phase(f), FingerPhase::kReactive);
    }
  }
  RecordProperty("worst_delay_ms", std::to_string(worst_delay * 1e3));
}

TEST_P(DetectionTest, TenSecondsOfSensorNoiseTriggerNothing) {
  const model::Hand& h = hand();
  const HandVector q = testing::MidRange(h);
  std::mt19937 rng(424242);
  GraspExecutor ex(h, testing::MakeConfig(GetParam()));
  const HandVector zero = HandVector::Zero(h.num_coordinates());
  HandVector cmd;
  double sum_sq = 0.0, peak = 0.0;
  int samples = 0;
  for (int i = 0; i <= 10000; ++i) {
    ASSERT_FALSE(IsFault(ex.Update(State(i * kDt_s, q, Measured(q, zero, rng)), &cmd)));
    if (i < 10) continue;  // observer start-up
    const HandVector& est = ex.contact_detector().tau_ext_N_m();
    sum_sq += est.squaredNorm();
    samples += static_cast<int>(est.size());
    peak = std::max(peak, est.cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(ex.first_contact_finger(), -1);
  EXPECT_EQ(ex.hand_phase(), HandPhase::kApproach);
  for (int f = 0; f < h.num_fingers(); ++f) EXPECT_FALSE(ex.contact_detector().in_contact(f));
  const double filtered_sigma = std::sqrt(sum_sq / samples);
  // The documented filtered noise (contact_detector.h): ≈ 0.0017 / 0.0028 N·m.
  EXPECT_LT(filtered_sigma, 0.6 * kSigma_N_m);
  EXPECT_LT(peak, 0.025) << "the 5 σ threshold was crossed by noise";
  RecordProperty("filtered_sigma_N_m", std::to_string(filtered_sigma));
  RecordProperty("peak_N_m", std::to_string(peak));
}

TEST(MomentumObserverTest, InertialTorqueOfFreeMotionIsNotContact) {
  // The DLR/HIT II swings its index finger fast enough that the inertial torque d(Mq̇)/dt
  // is well above the threshold; the sensor reads exactly what moves the link, so the
  // external torque is zero and nothing may trigger.
  const model::Hand& h = BuiltinHand(testing::kDlr);
  ExecutorConfig config = testing::MakeConfig(testing::kDlr);
  GraspExecutor ex(h, config);
  const int f = *h.FindFinger("index");
  const model::Finger& fi = h.fingers()[f];
  const HandVector q0 = testing::MidRange(h);
  const double omega = 2.0 * std::numbers::pi * 5.0;
  auto q_of = [&](double t) {
    HandVector q = q0;
    for (int j = 0; j < fi.num_coordinates; ++j) {
      q[fi.first_coordinate + j] += 0.25 * std::sin(omega * t + j);
    }
    return q;
  };
  auto qd_of = [&](double t) {
    HandVector qd = HandVector::Zero(h.num_coordinates());
    for (int j = 0; j < fi.num_coordinates; ++j) {
      qd[fi.first_coordinate + j] = 0.25 * omega * std::cos(omega * t + j);
    }
    return qd;
  };
  model::HandKinematics kin(h);
  auto p_of = [&](double t) {
    kin.Update(q_of(t));
    model::HandMatrix M;
    kin.CalcMassMatrix(&M);
    return HandVector(M * qd_of(t));
  };
  double peak_inertial = 0.0, peak_estimate = 0.0;
  HandVector cmd;
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * kDt_s;
    const double ht = 1e-6;
    const HandVector pdot = (p_of(t + ht) - p_of(t - ht)) / (2.0 * ht);
    kin.Update(q_of(t));
    HandVector tau_g;
    kin.CalcGravityForces(kGravity_H, &tau_g);
    HandState s = MakeHandState(h.num_coordinates(), TorqueKind::kJointTorqueSensor);
    s.t_s = t;
    s.q = q_of(t);
    s.qd = qd_of(t);
    s.tau_measured = pdot - tau_g;  // ṗ = τ_s + τ_g: no external torque
    s.g_H = kGravity_H;
    s.valid = true;
    ASSERT_FALSE(IsFault(ex.Update(s, &cmd)));
    peak_inertial = std::max(peak_inertial, pdot.cwiseAbs().maxCoeff());
    if (i > 10) {
      peak_estimate =
          std::max(peak_estimate, ex.contact_detector().tau_ext_N_m().cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GT(peak_inertial, 2.0 * 0.025) << "the motion is too gentle to test anything";
  EXPECT_EQ(ex.first_contact_finger(), -1);
  EXPECT_LT(peak_estimate, 0.1 * 0.025);
}

TEST(MomentumObserverTest, ExternalTorqueDuringMotionIsRecovered) {
  // Same swing plus a constant external torque on one joint: the estimate converges to it.
  const model::Hand& h = BuiltinHand(testing::kDlr);
  ContactDetectionConfig cd;
  cd.threshold_N_m = HandVector::Constant(h.num_coordinates(), 1.0);  // never triggers
  const int f = *h.FindFinger("middle");
  const model::Finger& fi = h.fingers()[f];
  ContactDetector det(h, cd, TorqueKind::kJointTorqueSensor, {f});
  const HandVector q0 = testing::MidRange(h);
  model::HandKinematics kin(h);
  const double omega = 2.0 * std::numbers::pi * 2.0;
  auto state = [&](double t, HandVector* q, HandVector* qd) {
    *q = q0;
    *qd = HandVector::Zero(h.num_coordinates());
    for (int j = 0; j < fi.num_coordinates; ++j) {
      (*q)[fi.first_coordinate + j] += 0.2 * std::sin(omega * t);
      (*qd)[fi.first_coordinate + j] = 0.2 * omega * std::cos(omega * t);
    }
  };
  auto p_of = [&](double t) {
    HandVector q, qd;
    state(t, &q, &qd);
    kin.Update(q);
    model::HandMatrix M;
    kin.CalcMassMatrix(&M);
    return HandVector(M * qd);
  };
  HandVector tau_ext = HandVector::Zero(h.num_coordinates());
  tau_ext[fi.first_coordinate + 1] = 0.04;
  for (int i = 0; i <= 500; ++i) {
    const double t = i * kDt_s;
    HandVector q, qd;
    state(t, &q, &qd);
    const HandVector pdot = (p_of(t + 1e-6) - p_of(t - 1e-6)) / 2e-6;
    kin.Update(q);
    HandVector tau_g;
    kin.CalcGravityForces(kGravity_H, &tau_g);
    model::HandMatrix M;
    kin.CalcMassMatrix(&M);
    det.Update(t, M * qd, pdot - tau_g - tau_ext, tau_g);
  }
  for (int k = 0; k < h.num_coordinates(); ++k) {
    EXPECT_NEAR(det.tau_ext_N_m()[k], tau_ext[k], 1e-4) << "coordinate " << k;
  }
}

}  // namespace
}  // namespace vsg::executor
