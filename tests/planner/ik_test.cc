#include "planner/ik.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "model/hand.h"
#include "model/kinematics.h"

#include "tests/expect_throws.h"
#include "tests/malloc_counter.h"
#include "tests/model/coupled_hand_urdf.h"

namespace vsg::planner {
namespace {

using model::HandVector;
constexpr double kPi = std::numbers::pi;

// Uniform in-limit configuration (limits of the solver: the actuated ones intersected with the
// coupled joints').
HandVector RandomInLimits(const InverseKinematics& ik, std::mt19937_64& rng) {
  HandVector q(ik.hand().num_coordinates());
  for (int k = 0; k < q.size(); ++k) {
    q[k] = std::uniform_real_distribution<double>(ik.lower_limits()[k], ik.upper_limits()[k])(rng);
  }
  return q;
}

void ExpectWithinLimits(const InverseKinematics& ik, const HandVector& q) {
  for (int k = 0; k < q.size(); ++k) {
    EXPECT_GE(q[k], ik.lower_limits()[k]) << ik.hand().coordinate_joint(k).name;
    EXPECT_LE(q[k], ik.upper_limits()[k]) << ik.hand().coordinate_joint(k).name;
    EXPECT_GE(q[k], ik.hand().lower_limits()[k]) << ik.hand().coordinate_joint(k).name;
    EXPECT_LE(q[k], ik.hand().upper_limits()[k]) << ik.hand().coordinate_joint(k).name;
  }
}

// FK(IK(FK(q))) == FK(q) for random in-limit q, one finger at a time, from a seed that is an
// unrelated random configuration.
void CheckRoundTrip(const std::string& hand_name, int samples) {
  const datasets::LoadedHand loaded = datasets::LoadHand(hand_name);
  InverseKinematics ik(loaded.hand);
  model::HandKinematics fk(loaded.hand);
  std::mt19937_64 rng(20240611);
  int converged = 0;
  int total = 0;
  for (int s = 0; s < samples; ++s) {
    const HandVector q_true = RandomInLimits(ik, rng);
    const HandVector q_seed = RandomInLimits(ik, rng);
    fk.Update(q_true);
    for (int f = 0; f < loaded.hand.num_fingers(); ++f) {
      const Eigen::Vector3d target = fk.p_HS(f);
      const IkResult r = ik.SolveFinger(f, target, q_seed);
      ++total;
      ASSERT_EQ(r.status, IkStatus::kConverged)
          << hand_name << " finger " << loaded.hand.fingers()[f].name << " sample " << s
          << " residual " << r.residual_m;
      ++converged;
      model::HandKinematics check(loaded.hand);
      check.Update(r.q);
      EXPECT_LT((check.p_HS(f) - target).norm(), 1e-6);
      EXPECT_NEAR(r.residual_m, (check.p_HS(f) - target).norm(), 1e-12);
      EXPECT_EQ(r.finger_residual_m[f], r.residual_m);
      ExpectWithinLimits(ik, r.q);
      // The other fingers keep the seed.
      for (int g = 0; g < loaded.hand.num_fingers(); ++g) {
        if (g == f) continue;
        const model::Finger& other = loaded.hand.fingers()[g];
        for (int k = other.first_coordinate; k < other.first_coordinate + other.num_coordinates;
             ++k) {
          EXPECT_EQ(r.q[k], q_seed[k]);
        }
      }
    }
  }
  EXPECT_EQ(converged, total);
}

TEST(IkTest, DlrRoundTripOfRandomReachableTargets) { CheckRoundTrip("dlr-hit-ii", 60); }

TEST(IkTest, AllegroRoundTripOfRandomReachableTargets) { CheckRoundTrip("allegro-v4", 60); }

TEST(IkTest, AllFingersAtOnce) {
  for (const char* name : {"dlr-hit-ii", "allegro-v4"}) {
    const datasets::LoadedHand loaded = datasets::LoadHand(name);
    InverseKinematics ik(loaded.hand);
    model::HandKinematics fk(loaded.hand);
    std::mt19937_64 rng(7);
    for (int s = 0; s < 20; ++s) {
      const HandVector q_true = RandomInLimits(ik, rng);
      fk.Update(q_true);
      std::vector<FingertipTarget> targets;
      for (int f = loaded.hand.num_fingers() - 1; f >= 0; --f) targets.push_back({f, fk.p_HS(f)});
      const IkResult r = ik.Solve(targets, HandVector::Zero(loaded.hand.num_coordinates()));
      ASSERT_EQ(r.status, IkStatus::kConverged) << name << " sample " << s;
      EXPECT_LT(r.residual_m, 1e-6);
      model::HandKinematics check(loaded.hand);
      check.Update(r.q);
      double largest = 0.0;
      for (const FingertipTarget& t : targets) {
        const double e = (check.p_HS(t.finger) - t.p_HS).norm();
        EXPECT_LT(e, 1e-6);
        EXPECT_NEAR(r.finger_residual_m[t.finger], e, 1e-12);
        largest = std::max(largest, e);
      }
      EXPECT_NEAR(r.residual_m, largest, 1e-12);
      ExpectWithinLimits(ik, r.q);
      EXPECT_GE(r.attempts, loaded.hand.num_fingers());
      EXPECT_GT(r.iterations, 0);
    }
  }
}

// The best residual for an unreachable target, against a brute-force search of the finger's
// joint box: IK must do at least as well as the grid, and cannot beat the true minimum, which
// is within the grid's resolution of the grid minimum.
TEST(IkTest, UnreachableTargetsReportTheBestResidual) {
  for (const char* name : {"dlr-hit-ii", "allegro-v4"}) {
    const datasets::LoadedHand loaded = datasets::LoadHand(name);
    InverseKinematics ik(loaded.hand);
    model::HandKinematics fk(loaded.hand);
    const int f = 1;  // the first finger after the thumb
    const model::Finger& finger = loaded.hand.fingers()[f];
    const HandVector mid = (ik.lower_limits() + ik.upper_limits()) / 2;
    fk.Update(mid);
    const Eigen::Vector3d base =
        fk.X_HL(loaded.hand.joints()[finger.chain[0]].child_link).translation();
    // Far beyond reach, beside the palm, and in the palm's middle behind the fingers.
    const std::vector<Eigen::Vector3d> targets = {base + Eigen::Vector3d(0.0, 0.0, 0.5),
                                                  base + Eigen::Vector3d(-0.2, 0.1, 0.05),
                                                  base + Eigen::Vector3d(-0.06, 0.0, 0.0)};
    for (const Eigen::Vector3d& target : targets) {
      const IkResult r = ik.SolveFinger(f, target, mid);
      EXPECT_EQ(r.status, IkStatus::kUnreachable) << name << " target " << target.transpose();
      ExpectWithinLimits(ik, r.q);
      fk.Update(r.q);
      EXPECT_NEAR(r.residual_m, (fk.p_HS(f) - target).norm(), 1e-12);
      // Brute force over the finger's coordinates.
      const int n = finger.num_coordinates;
      const int steps = n <= 3 ? 40 : 16;
      double grid_min = std::numeric_limits<double>::infinity();
      double cell = 0.0;  // largest coordinate step of the grid [rad]
      HandVector q = mid;
      std::array<int, model::kMaxFingerDofs> idx{};
      for (bool more = true; more;) {
        for (int i = 0; i < n; ++i) {
          const int k = finger.first_coordinate + i;
          q[k] =
              ik.lower_limits()[k] + (ik.upper_limits()[k] - ik.lower_limits()[k]) * idx[i] / steps;
          cell = std::max(cell, (ik.upper_limits()[k] - ik.lower_limits()[k]) / steps);
        }
        fk.Update(q);
        grid_min = std::min(grid_min, (fk.p_HS(f) - target).norm());
        more = false;
        for (int i = 0; i < n; ++i) {
          if (++idx[i] <= steps) {
            more = true;
            break;
          }
          idx[i] = 0;
        }
      }
      EXPECT_LE(r.residual_m, grid_min + 1e-9) << name;
      // Moving one grid half-cell per coordinate moves the sphere at most n · cell/2 · 0.2 m.
      EXPECT_GE(r.residual_m, grid_min - n * cell / 2 * 0.2) << name;
      EXPECT_GT(r.residual_m, 1e-3) << name;
      EXPECT_EQ(ToString(r.status), "unreachable");
    }
  }
}

// DLR/HIT II: the IK works on the 3 actuated coordinates per finger; an independent
// implementation of the [DH] sheet (modified DH, shared/reference/hands.md) with the distal joint
// θ3 = θ2 must reach the target with the solution, and would miss it with θ3 free (θ3 = 0).
Eigen::Vector3d DhSphereCentre(const Eigen::Isometry3d& X_HB, double t0, double t1, double t2,
                               double t3) {
  struct Row {
    double D, phi, a, alpha;
  };
  const Row rows[5] = {{0, 0, 0, 0},
                       {0, 0, 0, kPi / 2},
                       {0, 0, 0.055, 0},
                       {0, -kPi / 2, 0.025, 0},
                       {0.025, kPi, 0, -kPi / 2}};
  const double theta[5] = {t0, t1, t2, t3, 0.0};
  Eigen::Isometry3d X = X_HB;
  for (int i = 0; i < 5; ++i) {
    X.rotate(Eigen::AngleAxisd(rows[i].alpha, Eigen::Vector3d::UnitX()));
    X.translate(Eigen::Vector3d(rows[i].a, 0, 0));
    X.rotate(Eigen::AngleAxisd(theta[i] + rows[i].phi, Eigen::Vector3d::UnitZ()));
    X.translate(Eigen::Vector3d(0, 0, rows[i].D));
  }
  return X * Eigen::Vector3d(0, 0, -0.0093);  // sphere 9.3 mm short of the fingertip frame
}

TEST(IkTest, DlrCoupledJointsStayCoupled) {
  const datasets::LoadedHand loaded = datasets::LoadHand("dlr-hit-ii");
  const model::Hand& hand = loaded.hand;
  InverseKinematics ik(hand);
  // Index finger base, [DH] p.3-4, made orthonormal (the printed rows are to 6 decimals).
  Eigen::Matrix3d R;
  R << 0, -0.087156, 0.996195, 0, -0.996195, -0.087156, 1, 0, 0;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d X_HB = Eigen::Isometry3d::Identity();
  X_HB.linear() = svd.matrixU() * svd.matrixV().transpose();
  X_HB.translation() = Eigen::Vector3d(-0.002529881, 0.036800135, 0.108743545);
  const int f = *hand.FindFinger("index");
  const int k = hand.fingers()[f].first_coordinate;
  ASSERT_EQ(hand.fingers()[f].num_coordinates, 3);
  const model::Joint& j3 = hand.joints()[*hand.FindJoint("index_j3")];
  ASSERT_TRUE(j3.is_mimic);
  std::mt19937_64 rng(99);
  for (int s = 0; s < 40; ++s) {
    const HandVector q_true = RandomInLimits(ik, rng);
    const Eigen::Vector3d target =
        DhSphereCentre(X_HB, q_true[k], q_true[k + 1], q_true[k + 2], q_true[k + 2]);
    const IkResult r = ik.SolveFinger(f, target, RandomInLimits(ik, rng));
    ASSERT_EQ(r.status, IkStatus::kConverged) << "sample " << s;
    const double theta3 = j3.mimic_multiplier * r.q[k + 2] + j3.mimic_offset;
    EXPECT_DOUBLE_EQ(theta3, r.q[k + 2]);
    EXPECT_GE(theta3, j3.lower);
    EXPECT_LE(theta3, j3.upper);
    EXPECT_LT((DhSphereCentre(X_HB, r.q[k], r.q[k + 1], r.q[k + 2], theta3) - target).norm(), 2e-6);
    if (r.q[k + 2] > 0.3) {
      EXPECT_GT((DhSphereCentre(X_HB, r.q[k], r.q[k + 1], r.q[k + 2], 0.0) - target).norm(), 1e-3);
    }
  }
}

TEST(IkTest, SeedOutsideTheLimitsIsClamped) {
  const datasets::LoadedHand loaded = datasets::LoadHand("dlr-hit-ii");
  InverseKinematics ik(loaded.hand);
  const HandVector seed = ik.upper_limits() + HandVector::Constant(ik.upper_limits().size(), 1.0);
  model::HandKinematics fk(loaded.hand);
  fk.Update((ik.lower_limits() + ik.upper_limits()) / 2);
  const IkResult r = ik.SolveFinger(0, fk.p_HS(0), seed);
  EXPECT_EQ(r.status, IkStatus::kConverged);
  ExpectWithinLimits(ik, r.q);
  for (int k = 3; k < r.q.size(); ++k) EXPECT_EQ(r.q[k], ik.upper_limits()[k]);
}

TEST(IkTest, DeterministicForTheSameInputs) {
  const datasets::LoadedHand loaded = datasets::LoadHand("allegro-v4");
  InverseKinematics a(loaded.hand);
  InverseKinematics b(loaded.hand);
  const HandVector seed = HandVector::Zero(loaded.hand.num_coordinates());
  const Eigen::Vector3d far(0.3, 0.0, 0.3);  // unreachable: uses every random restart
  const IkResult ra = a.SolveFinger(1, far, seed);
  (void)a.SolveFinger(2, Eigen::Vector3d(0.05, 0.0, 0.1), seed);
  const IkResult ra2 = a.SolveFinger(1, far, seed);
  const IkResult rb = b.SolveFinger(1, far, seed);
  EXPECT_EQ(ra.attempts, 1 + a.config().num_restarts);
  for (int k = 0; k < seed.size(); ++k) {
    EXPECT_EQ(ra.q[k], ra2.q[k]);
    EXPECT_EQ(ra.q[k], rb.q[k]);
  }
  EXPECT_EQ(ra.residual_m, rb.residual_m);
  EXPECT_EQ(ra.iterations, rb.iterations);
}

#if VSG_COUNT_MALLOC
TEST(IkTest, SolveAllocatesNothing) {
  const datasets::LoadedHand loaded = datasets::LoadHand("dlr-hit-ii");
  InverseKinematics ik(loaded.hand);
  model::HandKinematics fk(loaded.hand);
  const HandVector q_true = (ik.lower_limits() * 0.3 + ik.upper_limits() * 0.7);
  fk.Update(q_true);
  std::array<FingertipTarget, 5> targets;
  for (int f = 0; f < 5; ++f) targets[f] = {f, fk.p_HS(f)};
  const HandVector seed = (ik.lower_limits() + ik.upper_limits()) / 2;
  (void)ik.Solve(targets, seed);
  const long before = vsg::testing::MallocCalls();
  const IkResult r = ik.Solve(targets, seed);
  const IkResult u = ik.SolveFinger(1, Eigen::Vector3d(0.0, 0.0, 1.0), seed);
  const long after = vsg::testing::MallocCalls();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(r.status, IkStatus::kConverged);
  EXPECT_EQ(u.status, IkStatus::kUnreachable);
}
#endif

using vsg::testing::ExpectThrowsWith;

TEST(IkTest, RejectsBadInput) {
  const datasets::LoadedHand loaded = datasets::LoadHand("dlr-hit-ii");
  InverseKinematics ik(loaded.hand);
  const HandVector seed = HandVector::Zero(15);
  ExpectThrowsWith([&] { (void)ik.SolveFinger(0, Eigen::Vector3d::Zero(), HandVector::Zero(14)); },
                   "IK: the seed has 14 entries, hand 'dlr-hit-ii' has 15 coordinates");
  HandVector nan_seed = seed;
  nan_seed[3] = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowsWith([&] { (void)ik.SolveFinger(0, Eigen::Vector3d::Zero(), nan_seed); },
                   "IK: the seed has a non-finite entry");
  ExpectThrowsWith([&] { (void)ik.SolveFinger(5, Eigen::Vector3d::Zero(), seed); },
                   "IK: finger index 5 out of range [0, 5)");
  ExpectThrowsWith(
      [&] {
        (void)ik.SolveFinger(2, Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0),
                             seed);
      },
      "IK: the target of finger 'middle' is not finite");
  const std::array<FingertipTarget, 2> twice = {FingertipTarget{1, {0, 0, 0.1}},
                                                FingertipTarget{1, {0, 0, 0.2}}};
  ExpectThrowsWith([&] { (void)ik.Solve(twice, seed); }, "IK: finger 'index' targeted twice");
  ExpectThrowsWith([&] { (void)ik.CalcSphereCentre(-1, seed); },
                   "CalcSphereCentre: finger index -1 out of range [0, 5)");
}

TEST(IkTest, ConfigValidation) {
  const datasets::LoadedHand loaded = datasets::LoadHand("allegro-v4");
  auto with = [&](auto change, const std::string& text) {
    IkConfig c;
    change(c);
    ExpectThrowsWith([&] { c.Validate(); }, text);
    ExpectThrowsWith([&] { InverseKinematics ik(loaded.hand, c); }, text);
  };
  with([](IkConfig& c) { c.tolerance_m = 0.0; },
       "IkConfig: tolerance_m = 0 must be finite and > 0");
  with([](IkConfig& c) { c.tolerance_m = std::nan(""); }, "IkConfig: tolerance_m = nan");
  with([](IkConfig& c) { c.max_iterations = 0; }, "IkConfig: max_iterations = 0 must be >= 1");
  with([](IkConfig& c) { c.num_restarts = -1; }, "IkConfig: num_restarts = -1 must be >= 0");
  with([](IkConfig& c) { c.initial_damping_m = -1.0; },
       "IkConfig: initial_damping_m = -1 must be finite and > 0");
  with([](IkConfig& c) { c.min_damping_m = 1.0; },
       "IkConfig: min_damping_m = 1 must be finite, > 0 and <= initial_damping_m");
  with([](IkConfig& c) { c.max_damping_m = 1e-3; },
       "IkConfig: max_damping_m = 0.001 must be finite and >= initial_damping_m");
  with([](IkConfig& c) { c.max_step = std::numeric_limits<double>::infinity(); },
       "IkConfig: max_step = inf must be finite and > 0");
  EXPECT_NO_THROW(IkConfig{}.Validate());
  EXPECT_EQ(ToString(IkStatus::kConverged), "converged");
}

// The coupled hand: θ1 = 2 q0 with θ1 in [-0.5, 0.5] leaves q0 in [-0.25, 0.25].
TEST(IkTest, CoupledJointLimitsNarrowTheCoordinate) {
  const model::Hand hand = model::Hand::FromUrdf(vsg::testing::kCoupledHandUrdf, "coupled.urdf");
  InverseKinematics ik(hand);
  const int k = *hand.FindCoordinate("thumb_j0");
  EXPECT_DOUBLE_EQ(ik.lower_limits()[k], -0.25);
  EXPECT_DOUBLE_EQ(ik.upper_limits()[k], 0.25);
  // The thumb tip at q0: (0.05 sin q0 + 0.05 sin 3q0, 0, 0.05 cos q0 + 0.05 cos 3q0). A target
  // at q0 = 0.4 needs θ1 = 0.8, beyond the coupled joint's limit: the solver stops at q0 = 0.25.
  auto tip = [](double q0) {
    return Eigen::Vector3d(0.05 * std::sin(q0) + 0.05 * std::sin(3 * q0), 0,
                           0.05 * std::cos(q0) + 0.05 * std::cos(3 * q0));
  };
  const HandVector seed = HandVector::Zero(hand.num_coordinates());
  const IkResult inside = ik.SolveFinger(0, tip(0.2), seed);
  EXPECT_EQ(inside.status, IkStatus::kConverged);
  EXPECT_NEAR(inside.q[k], 0.2, 1e-7);
  const IkResult beyond = ik.SolveFinger(0, tip(0.4), seed);
  EXPECT_EQ(beyond.status, IkStatus::kUnreachable);
  EXPECT_DOUBLE_EQ(beyond.q[k], 0.25);
  EXPECT_NEAR(beyond.residual_m, (tip(0.4) - tip(0.25)).norm(), 1e-9);
}

}  // namespace
}  // namespace vsg::planner
