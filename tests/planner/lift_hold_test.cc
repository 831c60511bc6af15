// CalcLiftHoldFactor against hand-derived statics, and the planner's refusal of the grasp it
// finds too heavy to lift with the springs' squeeze (the YCB bleach bottle on the DLR/HIT II).

#include "planner/lift_hold.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "datasets/catalogue.h"
#include "model/kinematics.h"
#include "planner/hold.h"
#include "planner/plan.h"

namespace vsg::planner {
namespace {

// Two contacts on the x axis at ±d/2 pressing inwards, the centre of mass at (a, 0, −h), weight
// W along −z, one joint per contact whose torque is the contact force's normal part plus its
// vertical part, τ = f·(n + z) (the finger pushes and lifts through the same drive), limit τ_max.
// With the normal forces N' (equal: the x balance) and the vertical friction forces v1, v2, the
// larger vertical force is s W (1/2 + |a|/d) (the moment about y, as hold_test.cc's pinch), and
// each contact needs v ≤ μ N' (the pyramid has an edge along ±z for n = ±x) and
// N' + v ≤ τ_max (its joint). The squeeze N is a lower bound on N'. So the most vertical force
// is max over N' ≥ N of min(μ N', τ_max − N'): μ τ_max / (1 + μ) at N' = τ_max / (1 + μ) when
// N ≤ that, τ_max − N when the squeeze is larger, and nothing (infeasible) for N > τ_max.
LiftHoldQuery Pinch(double d, double a, double h, double squeeze_N, double tau_max, double W,
                    double mu) {
  LiftHoldQuery q;
  q.points_m = {Eigen::Vector3d(-d / 2, 0, 0), Eigen::Vector3d(d / 2, 0, 0)};
  q.normals_in = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()};
  q.squeeze_normal_N = {squeeze_N, squeeze_N};
  for (const Eigen::Vector3d& n : q.normals_in) {
    Eigen::MatrixXd J(3, 1);
    J.col(0) = n + Eigen::Vector3d::UnitZ();
    q.joint_jacobians.push_back(J);
    q.effort_limits_N_m.push_back(Eigen::VectorXd::Constant(1, tau_max));
  }
  q.center_of_mass_m = Eigen::Vector3d(a, 0, -h);
  q.weight_N = W;
  q.friction = mu;
  return q;
}

double ExpectedPinchFactor(double d, double a, double squeeze_N, double tau_max, double W,
                           double mu) {
  const double n_best = tau_max / (1.0 + mu);
  const double v = squeeze_N <= n_best ? mu * n_best : tau_max - squeeze_N;
  return v / (W * (0.5 + std::abs(a) / d));
}

TEST(LiftHoldTest, ASqueezeBelowTheBestNormalForceCostsNothing) {
  ASSERT_NEAR(std::abs(Eigen::Vector3d::UnitX().unitOrthogonal().z()) +
                  std::abs(Eigen::Vector3d::UnitX().unitOrthogonal().y()),
              1.0, 1e-12);
  const double d = 0.03, W = 2.0, mu = 0.5, tau = 3.0;  // best N' = 2 N
  for (double a : {0.0, 0.005, -0.01}) {
    for (double squeeze : {0.0, 1.0, 2.0}) {
      const LiftHoldResult r = CalcLiftHoldFactor(Pinch(d, a, 0.1, squeeze, tau, W, mu));
      const double expected = ExpectedPinchFactor(d, a, squeeze, tau, W, mu);
      EXPECT_TRUE(r.squeeze_feasible);
      EXPECT_NEAR(r.factor, expected, 1e-9 * expected) << "a " << a << " squeeze " << squeeze;
    }
  }
}

TEST(LiftHoldTest, ASqueezeThatTakesTheJointTorqueLeavesLessForTheWeight) {
  const double d = 0.03, W = 2.0, mu = 0.5, tau = 3.0;
  for (double a : {0.0, 0.008}) {
    for (double squeeze : {2.2, 2.5, 2.9}) {
      const LiftHoldResult r = CalcLiftHoldFactor(Pinch(d, a, 0.1, squeeze, tau, W, mu));
      const double expected = ExpectedPinchFactor(d, a, squeeze, tau, W, mu);
      EXPECT_TRUE(r.squeeze_feasible);
      EXPECT_NEAR(r.factor, expected, 1e-9 * expected) << "a " << a << " squeeze " << squeeze;
    }
  }
  // The larger the squeeze, the less it lifts, down to nothing at the joint limit.
  EXPECT_GT(CalcLiftHoldFactor(Pinch(d, 0.0, 0.1, 2.5, tau, W, mu)).factor,
            CalcLiftHoldFactor(Pinch(d, 0.0, 0.1, 2.9, tau, W, mu)).factor);
  EXPECT_NEAR(CalcLiftHoldFactor(Pinch(d, 0.0, 0.1, tau, tau, W, mu)).factor, 0.0, 1e-9);
}

TEST(LiftHoldTest, ASqueezeBeyondTheJointLimitsIsInfeasible) {
  const LiftHoldResult r = CalcLiftHoldFactor(Pinch(0.03, 0.0, 0.1, 3.2, 3.0, 2.0, 0.5));
  EXPECT_FALSE(r.squeeze_feasible);
  EXPECT_EQ(r.factor, 0.0);
}

TEST(LiftHoldTest, WithoutTheSqueezeItIsTheJointLimitedHoldFactor) {
  // Squeeze 0: the program is hold.h's with the joint limits (no normal bound, the moment
  // across the two contacts' line): two implementations (CGAL's exact solver, the tableau
  // simplex) on the same statics.
  const LiftHoldQuery lq = Pinch(0.03, 0.006, 0.1, 0.0, 3.0, 2.0, 0.5);
  HoldQuery hq;
  hq.points_m = lq.points_m;
  hq.normals_in = lq.normals_in;
  hq.max_normal_N.assign(2, std::numeric_limits<double>::infinity());
  hq.joint_jacobians = lq.joint_jacobians;
  hq.effort_limits_N_m = lq.effort_limits_N_m;
  hq.center_of_mass_m = lq.center_of_mass_m;
  hq.weight_N = lq.weight_N;
  hq.friction = lq.friction;
  const double hold = CalcHoldFactor(hq).factor;
  EXPECT_NEAR(CalcLiftHoldFactor(lq).factor, hold, 1e-9 * hold);
}

TEST(LiftHoldTest, RejectsBadInputNamingTheRule) {
  LiftHoldQuery q = Pinch(0.03, 0.0, 0.1, 1.0, 3.0, 2.0, 0.5);
  q.squeeze_normal_N[1] = -1.0;
  try {
    (void)CalcLiftHoldFactor(q);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contact 1: non-finite point, non-unit normal or bad "
                                         "squeeze"),
              std::string::npos)
        << e.what();
  }
  q = Pinch(0.03, 0.0, 0.1, 1.0, 3.0, 2.0, 0.5);
  q.weight_N = 0.0;
  EXPECT_THROW((void)CalcLiftHoldFactor(q), std::invalid_argument);
  q = Pinch(0.03, 0.0, 0.1, 1.0, 3.0, 2.0, 0.5);
  q.effort_limits_N_m[0] = Eigen::VectorXd::Constant(2, 1.0);
  EXPECT_THROW((void)CalcLiftHoldFactor(q), std::invalid_argument);
}

// The DLR/HIT II's grasp of the YCB bleach bottle (1.131 kg) at its cap, 3 fingers: the springs'
// squeeze takes 88 % of the thumb's joint torque, and in simulation (session 12) both
// controllers dropped it, also with the springs fully engaged before the lift, the thumb's
// drives saturating 0.1 s into it. Planned (and dropped) before lift_hold.h; now refused as too
// heavy with the squeeze's number.
TEST(LiftHoldTest, TheDlrHitIiRefusesTheBleachBottleItCannotLift) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  const std::filesystem::path mesh = dir == nullptr
                                         ? std::filesystem::path()
                                         : std::filesystem::path(dir) / "021_bleach_cleanser.ply";
  if (dir == nullptr || !std::filesystem::is_regular_file(mesh)) {
    GTEST_SKIP() << "VSG_YCB_DIR not set or without 021_bleach_cleanser.ply";
  }
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject object = datasets::LoadObject(mesh.string());
  PlanRequest request;
  // The planning budget is measured by BM_PlanYcb, not here: under the sanitizers this search
  // took more than its 10 s default wall budget (CI of session 12).
  request.timeout_s = 600.0;
  const PlanResult r = PlanGrasp(hand.hand, object.object, request);
  EXPECT_EQ(r.status, PlanStatus::kObjectTooHeavy) << r.message;
  EXPECT_FALSE(r.plan.has_value());
  EXPECT_NE(r.message.find("the springs' squeeze"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("x the weight"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace vsg::planner
