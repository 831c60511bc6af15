// Contact detection (paper phase 2) through the executor with scripted inputs at 1 kHz:
// a torque step of 10 σ is detected within 5 ms, 10 s of σ = 0.005 N·m noise is not, and the
// momentum observer of the torque-sensor path does not mistake inertial torque for contact.
#include "executor/contact_detector.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "model/chain_dynamics.h"
#include "test_support.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::executor {
namespace {

using testing::BuiltinHand;

constexpr double kSigma_N_m = 0.005;
constexpr double kDt_s = 1e-3;
const Eigen::Vector3d kGravity_H(0.0, 0.0, -model::kStandardGravity_m_per_s2);

class DetectionTest : public ::testing::TestWithParam<const char*> {
 protected:
  const model::Hand& hand() const { return BuiltinHand(GetParam()); }
  TorqueSensing kind() const { return testing::KindOf(GetParam()); }

  // The measured torque of a hand held still at q with the external torque tau_ext, plus noise.
  HandVector Measured(const HandVector& q, const HandVector& tau_ext, std::mt19937& rng) const {
    std::normal_distribution<double> noise(0.0, kSigma_N_m);
    HandVector tau = kind() == TorqueSensing::kJointTorqueSensor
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

// The velocity-product torque ∂T/∂q of T = ½ q̇ᵀ M(q) q̇ by central differences of the model's
// mass matrix (an oracle independent of the executor's recursion).
HandVector EnergyGradient(const model::Hand& h, const HandVector& q, const HandVector& qd) {
  model::HandKinematics kin(h);
  auto T = [&](const HandVector& qq) {
    kin.Update(qq);
    model::HandMatrix M;
    M = model::testing::ReferenceMassMatrix(kin);
    return 0.5 * qd.dot(M * qd);
  };
  return testing::FdGradient(T, q);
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
    M = model::testing::ReferenceMassMatrix(kin);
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
    tau_g = model::testing::ReferenceGravityForces(kin, kGravity_H);
    HandState s = MakeHandState(h.num_coordinates(), TorqueSensing::kJointTorqueSensor);
    s.t_s = t;
    s.q = q_of(t);
    s.qd = qd_of(t);
    // ṗ = τ_s + τ_g + Cᵀq̇: no external torque (Cᵀq̇ = ∂T/∂q by finite differences).
    s.tau_measured = pdot - tau_g - EnergyGradient(h, q_of(t), qd_of(t));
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
  // Without the velocity-product term the estimate reads ∂T/∂q (> 1e-3 N·m here).
  EXPECT_LT(peak_estimate, 1e-4);
}

TEST(MomentumObserverTest, ExternalTorqueDuringMotionIsRecovered) {
  // Same swing plus a constant external torque on one joint: the estimate converges to it.
  const model::Hand& h = BuiltinHand(testing::kDlr);
  ContactDetectionConfig cd;
  cd.threshold_N_m = HandVector::Constant(h.num_coordinates(), 1.0);  // never triggers
  const int f = *h.FindFinger("middle");
  const model::Finger& fi = h.fingers()[f];
  ContactDetector det(h, cd, TorqueSensing::kJointTorqueSensor, {f});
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
    M = model::testing::ReferenceMassMatrix(kin);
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
    tau_g = model::testing::ReferenceGravityForces(kin, kGravity_H);
    model::HandMatrix M;
    M = model::testing::ReferenceMassMatrix(kin);
    const HandVector dTdq = EnergyGradient(h, q, qd);
    model::ChainDynamics dyn(h);
    dyn.Update(q, qd, kGravity_H, true, false);
    det.Update(t, q, M * qd, dyn.velocity_product(), pdot - tau_g - dTdq - tau_ext, tau_g);
  }
  for (int k = 0; k < h.num_coordinates(); ++k) {
    EXPECT_NEAR(det.tau_ext_N_m()[k], tau_ext[k], 2e-5) << "coordinate " << k;
  }
}

// The filtered noise of the estimate at rest is σ √(α/2) for the sensor kind (the observer
// averages two readings) and σ √(α/(2 − α)) for an estimate (contact_detector.h), α the
// filter's gain at 50 Hz and 1 kHz: measured over 60 s of white noise on every coordinate.
TEST_P(DetectionTest, FilteredNoiseIsWhatTheFilterPasses) {
  const model::Hand& h = hand();
  const HandVector q = testing::MidRange(h);
  std::mt19937 rng(7);
  ContactDetectionConfig cd;
  cd.threshold_N_m = HandVector::Constant(h.num_coordinates(), 1.0);
  cd.filter_cutoff_Hz = 50.0;
  std::vector<int> all;
  for (int f = 0; f < h.num_fingers(); ++f) all.push_back(f);
  ContactDetector det(h, cd, kind(), all);
  model::ChainDynamics dyn(h);
  dyn.Update(q, HandVector::Zero(h.num_coordinates()), kGravity_H, true, false);
  const HandVector zero = HandVector::Zero(h.num_coordinates());
  double sum_sq = 0.0;
  long samples = 0;
  for (int i = 0; i <= 60000; ++i) {
    det.Update(i * kDt_s, q, dyn.momentum(), dyn.velocity_product(), Measured(q, zero, rng),
               dyn.tau_g());
    if (i < 100) continue;
    sum_sq += det.tau_ext_N_m().squaredNorm();
    samples += det.tau_ext_N_m().size();
  }
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * 50.0 * kDt_s);
  const double expected = kind() == TorqueSensing::kJointTorqueSensor
                              ? kSigma_N_m * std::sqrt(alpha / 2.0)
                              : kSigma_N_m * std::sqrt(alpha / (2.0 - alpha));
  const double measured = std::sqrt(sum_sq / static_cast<double>(samples));
  EXPECT_NEAR(measured, expected, 0.02 * expected);
  RecordProperty("filtered_sigma_N_m", std::to_string(measured));
}

// The current contact state: it starts with the declared contact, survives noise on a light
// contact (1.5 × threshold, σ = 0.005 N·m raw), ends release_duration_s after the torque fell
// under release_fraction × threshold, while the latched flag stays; a new push starts it again.
TEST_P(DetectionTest, TouchingFollowsTheContactWithHysteresis) {
  const model::Hand& h = hand();
  const HandVector q = testing::MidRange(h);
  std::mt19937 rng(11);
  ContactDetectionConfig cd;
  const double threshold = 0.0092;  // 5 σ of the filtered noise at 50 Hz
  cd.threshold_N_m = HandVector::Constant(h.num_coordinates(), threshold);
  cd.filter_cutoff_Hz = 50.0;
  cd.min_duration_s = 0.005;
  const int f = *h.FindFinger("index");
  ContactDetector det(h, cd, kind(), {f});
  model::ChainDynamics dyn(h);
  dyn.Update(q, HandVector::Zero(h.num_coordinates()), kGravity_H, true, false);
  HandVector tau_ext = HandVector::Zero(h.num_coordinates());
  const int k = h.fingers()[f].first_coordinate + 1;
  int i = 0;
  auto run = [&](double seconds, double tau, bool* ever_off, double* off_at) {
    tau_ext[k] = tau;
    const int end = i + static_cast<int>(std::lround(seconds / kDt_s));
    for (; i < end; ++i) {
      det.Update(i * kDt_s, q, dyn.momentum(), dyn.velocity_product(), Measured(q, tau_ext, rng),
                 dyn.tau_g());
      if (ever_off != nullptr && !det.touching(f) && !*ever_off) {
        *ever_off = true;
        *off_at = i * kDt_s;
      }
    }
  };
  run(0.1, 0.0, nullptr, nullptr);
  EXPECT_FALSE(det.touching(f));
  run(0.1, 1.5 * threshold, nullptr, nullptr);
  ASSERT_TRUE(det.in_contact(f));
  ASSERT_TRUE(det.touching(f));
  bool off = false;
  double off_at = 0.0;
  run(5.0, 1.5 * threshold, &off, &off_at);
  EXPECT_FALSE(off) << "noise flickered a held contact off at " << off_at << " s";
  // The finger slides off: the torque falls to zero.
  const double release = i * kDt_s;
  off = false;
  run(0.1, 0.0, &off, &off_at);
  ASSERT_TRUE(off);
  EXPECT_FALSE(det.touching(f));
  EXPECT_TRUE(det.in_contact(f)) << "the latched flag is the phase machine's";
  EXPECT_GE(off_at - release, cd.release_duration_s - 1e-9);
  EXPECT_LE(off_at - release, cd.release_duration_s + 0.015);
  run(0.1, 1.5 * threshold, nullptr, nullptr);
  EXPECT_TRUE(det.touching(f));
}

// A joint at its mechanical stop feels the stop's torque as external (ContactDetectionConfig::
// stop_band_rad): an estimate of 3 x the threshold with the stop's sign (positive at the lower
// limit, negative at the upper) is not a contact within the band and is one outside it or with
// the other sign; the finger's other joints still detect.
TEST_P(DetectionTest, AJointAtItsStopIsNotAContact) {
  const model::Hand& h = hand();
  const double threshold = 0.0092;
  ContactDetectionConfig cd;
  cd.threshold_N_m = HandVector::Constant(h.num_coordinates(), threshold);
  cd.filter_cutoff_Hz = 50.0;
  cd.min_duration_s = 0.005;
  const int f = *h.FindFinger("thumb");
  // Its last coordinate: the DLR/HIT II's distal joint (lower limit 0) and the Allegro's.
  const int k = h.fingers()[f].first_coordinate + h.fingers()[f].num_coordinates - 1;
  const double lo = h.lower_limits()[k], hi = h.upper_limits()[k];
  ASSERT_GT(hi - lo, 4.0 * cd.stop_band_rad);
  // 0.2 s still at q with `tau` on coordinate `j`: whether the thumb was declared in contact.
  auto detects = [&](double qk, double tau, int j) {
    HandVector q = testing::MidRange(h);
    q[k] = qk;
    HandVector tau_ext = HandVector::Zero(h.num_coordinates());
    tau_ext[j] = tau;
    ContactDetector det(h, cd, kind(), {f});
    model::ChainDynamics dyn(h);
    dyn.Update(q, HandVector::Zero(h.num_coordinates()), kGravity_H, true, false);
    std::mt19937 rng(5);
    for (int i = 0; i < 200; ++i) {
      det.Update(i * kDt_s, q, dyn.momentum(), dyn.velocity_product(), Measured(q, tau_ext, rng),
                 dyn.tau_g());
    }
    return det.in_contact(f);
  };
  const double band = cd.stop_band_rad;
  const double push = 3.0 * threshold;
  EXPECT_FALSE(detects(lo, push, k)) << "at the lower stop, pushed up by it";
  EXPECT_FALSE(detects(lo + 0.5 * band, push, k)) << "in the band above the lower stop";
  EXPECT_FALSE(detects(hi, -push, k)) << "at the upper stop, pushed down by it";
  EXPECT_TRUE(detects(lo + 2.0 * band, push, k)) << "outside the band";
  EXPECT_TRUE(detects(lo, -push, k)) << "at the lower stop, the other sign";
  EXPECT_TRUE(detects(hi, push, k)) << "at the upper stop, the other sign";
  EXPECT_TRUE(detects(lo, push, k - 1)) << "another joint of the finger";
  cd.stop_band_rad = 0.0;
  EXPECT_TRUE(detects(lo + 0.5 * band, push, k)) << "band 0: every estimate counts";
}

}  // namespace
}  // namespace vsg::executor
