// The planner's contact threshold is a multiple of the executor's filtered noise: the
// planner's closed form (planner::CalcFilteredNoise) against the noise the executor's
// detector actually passes (two implementations), and the built-in plans' threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "datasets/plans.h"
#include "model/chain_dynamics.h"
#include "executor/contact_detector.h"
#include "planner/springs.h"
#include "test_support.h"

namespace vsg::executor {
namespace {

TEST(ThresholdTest, PlannerFilteredNoiseIsWhatTheDetectorPasses) {
  const model::Hand& h = testing::BuiltinHand(testing::kDlr);
  const double sigma = 0.005, dt = 1e-3;
  for (double cutoff : {20.0, 50.0, 100.0}) {
    ContactDetectionConfig cd;
    cd.threshold_N_m = HandVector::Constant(h.num_coordinates(), 1.0);
    cd.filter_cutoff_Hz = cutoff;
    std::vector<int> all;
    for (int f = 0; f < h.num_fingers(); ++f) all.push_back(f);
    ContactDetector det(h, cd, TorqueSensing::kJointTorqueSensor, all);
    model::ChainDynamics dyn(h);
    const HandVector q = testing::MidRange(h);
    const Eigen::Vector3d g(0.0, 0.0, -9.81);
    dyn.Update(q, HandVector::Zero(h.num_coordinates()), g, true, false);
    const HandVector still = testing::StaticSensorTorque(h, q, g, HandVector::Zero(q.size()));
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, sigma);
    double sum_sq = 0.0;
    long n = 0;
    for (int i = 0; i <= 60000; ++i) {
      HandVector tau = still;
      for (int k = 0; k < tau.size(); ++k) tau[k] += noise(rng);
      det.Update(i * dt, q, dyn.momentum(), dyn.velocity_product(), tau, dyn.tau_g());
      if (i < 200) continue;
      sum_sq += det.tau_ext_N_m().squaredNorm();
      n += det.tau_ext_N_m().size();
    }
    const double measured = std::sqrt(sum_sq / static_cast<double>(n));
    const double planned = planner::CalcFilteredNoise(sigma, cutoff, dt);
    EXPECT_NEAR(measured, planned, 0.02 * planned) << cutoff << " Hz";
  }
  EXPECT_THROW(planner::CalcFilteredNoise(0.0, 50.0, dt), std::invalid_argument);
  EXPECT_THROW(planner::CalcFilteredNoise(sigma, -1.0, dt), std::invalid_argument);
  EXPECT_THROW(planner::CalcFilteredNoise(sigma, 50.0, NAN), std::invalid_argument);
}

// (ThresholdTest.BuiltinPlansUseFiveSigmaOfTheFilteredNoise retired in issue 16 with the
// hand-assembled plans whose threshold it checked: the built-in plans are now the planner's
// output, whose threshold rule is the planner's spring design's to test, tests/planner/.)

}  // namespace
}  // namespace vsg::executor
