// CalcSpringLoadFriction against statics worked out by hand: a thumb opposing two fingers
// fanned out across a box's faces, the spring lines off the normals, the weight shared by the
// fingertips' equal height impedances.

#include "planner/spring_load.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

// The thumb at (d/2, 0, 0) pressing −x, two fingers at (−d/2, ±b, 0) pressing +x, the sphere
// centres r behind the contacts along the normals, one spring force F, the centre of mass at
// (0, c, −h) (below the contacts, the weight along −z).
SpringLoadQuery Fan(double d, double b, double r, double F, double c, double h, double W,
                    double mu) {
  SpringLoadQuery q;
  q.points_m = {Vector3d(d / 2, 0, 0), Vector3d(-d / 2, b, 0), Vector3d(-d / 2, -b, 0)};
  q.normals_in = {-Vector3d::UnitX(), Vector3d::UnitX(), Vector3d::UnitX()};
  for (std::size_t i = 0; i < 3; ++i) q.touch_m.push_back(q.points_m[i] - r * q.normals_in[i]);
  q.spring_force_N = {F, F};
  q.center_of_mass_m = Vector3d(0, c, -h);
  q.weight_N = W;
  q.friction = mu;
  return q;
}

TEST(SpringLoadTest, TheFannedFingersSpendTheirConesOnTheSpringLinesAndTheirShareOfTheWeight) {
  const double d = 0.06, b = 0.04, r = 0.014, F = 3.0, W = 4.0, mu = 0.5;
  // The spring lines from the fingers' centres to the thumb's: (d + 2r, ∓b, 0) / L. Finger i
  // gets F along its line: normal part F (d + 2r)/L, tangential F b/L; the thumb the sum,
  // 2 F (d + 2r)/L along its normal, nothing tangential. The springs' moments are about z.
  const double L = std::hypot(d + 2 * r, b);
  const double finger_n = F * (d + 2 * r) / L, finger_t = F * b / L;
  for (double c : {0.0, 0.01, -0.015}) {
    const SpringLoadResult out = CalcSpringLoadFriction(Fan(d, b, r, F, c, 0.05, W, mu));
    // The vertical shares: Σ v = W; about y (x arms ±d/2) the thumb carries what both fingers
    // do, v_t = W/2; about x (y arms from the centre of mass: −c, b − c, −b − c)
    // b (v1 − v2) = c W, so v1,2 = W/4 ± c W/(2b).
    const double v1 = W / 4 + c * W / (2 * b), v2 = W / 4 - c * W / (2 * b);
    ASSERT_EQ(out.vertical_N.size(), 3u);
    EXPECT_NEAR(out.vertical_N[0], W / 2, 1e-9) << "c " << c;
    EXPECT_NEAR(out.vertical_N[1], v1, 1e-9) << "c " << c;
    EXPECT_NEAR(out.vertical_N[2], v2, 1e-9) << "c " << c;
    EXPECT_NEAR(out.normal_N[0], 2 * finger_n, 1e-9);
    EXPECT_NEAR(out.normal_N[1], finger_n, 1e-9);
    EXPECT_NEAR(out.squeeze_friction_use[0], 0.0, 1e-9);
    EXPECT_NEAR(out.squeeze_friction_use[1], finger_t / (mu * finger_n), 1e-9);
    EXPECT_NEAR(out.friction_use[0], (W / 2) / (mu * 2 * finger_n), 1e-9);
    EXPECT_NEAR(out.friction_use[1], std::hypot(finger_t, v1) / (mu * finger_n), 1e-9);
    EXPECT_NEAR(out.friction_use[2], std::hypot(finger_t, v2) / (mu * finger_n), 1e-9);
    if (c != 0.0) {  // at c = 0 the fingers tie
      const int worst = c > 0.0 ? 1 : 2;
      EXPECT_EQ(out.worst, worst) << "c " << c;
      EXPECT_NEAR(out.max_use, out.friction_use[static_cast<std::size_t>(worst)], 1e-12);
    }
  }
  // With these numbers a finger's spring line alone uses b / (μ (d + 2r)) = 0.909 of its cone,
  // and its share W/4 = 1 N of the weight at c = 0 takes it to hypot(1.241, 1) / (0.5 × 2.731)
  // = 1.167: within the cone before the lift, out of it in the lift.
  const SpringLoadResult centred = CalcSpringLoadFriction(Fan(d, b, r, F, 0.0, 0.05, W, mu));
  EXPECT_NEAR(centred.squeeze_friction_use[1], 0.909090909, 1e-8);
  EXPECT_NEAR(centred.max_use, 1.16736, 1e-5);
  // A narrower fan (b = 0.02: 0.45 of the cone for the line) holds.
  EXPECT_LT(CalcSpringLoadFriction(Fan(d, 0.02, r, F, 0.0, 0.05, W, mu)).max_use, 1.0);
}

TEST(SpringLoadTest, AForceThatDoesNotPressItsContactUsesAnInfiniteCone) {
  // The finger's spring pointing away from its contact (the thumb behind the finger).
  SpringLoadQuery q = Fan(0.06, 0.0, 0.014, 3.0, 0.0, 0.05, 1.0, 0.5);
  q.normals_in[1] = -Vector3d::UnitX();
  const SpringLoadResult out = CalcSpringLoadFriction(q);
  EXPECT_TRUE(std::isinf(out.friction_use[1]));
  EXPECT_TRUE(std::isinf(out.max_use));
  EXPECT_EQ(out.worst, 1);
}

TEST(SpringLoadTest, RejectsBadInput) {
  const SpringLoadQuery good = Fan(0.06, 0.03, 0.014, 3.0, 0.0, 0.05, 4.0, 0.5);
  SpringLoadQuery q = good;
  q.spring_force_N.pop_back();
  EXPECT_THROW((void)CalcSpringLoadFriction(q), std::invalid_argument);
  q = good;
  q.spring_force_N[0] = -1.0;
  EXPECT_THROW((void)CalcSpringLoadFriction(q), std::invalid_argument);
  q = good;
  q.normals_in[2] *= 2.0;
  EXPECT_THROW((void)CalcSpringLoadFriction(q), std::invalid_argument);
  q = good;
  q.weight_N = 0.0;
  EXPECT_THROW((void)CalcSpringLoadFriction(q), std::invalid_argument);
  q = good;
  q.touch_m[1] = q.touch_m[0];
  EXPECT_THROW((void)CalcSpringLoadFriction(q), std::invalid_argument);
  q = good;
  q.touch_m.resize(1);
  EXPECT_THROW((void)CalcSpringLoadFriction(q), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::planner
