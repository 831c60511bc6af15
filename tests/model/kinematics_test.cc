#include "model/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/chain_dynamics.h"
#include "model/hand.h"

namespace vsg::datasets::internal {
// Defined in the file generated from datasets/hands/*.urdf (datasets/embed_urdfs.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinHandUrdfs();
}  // namespace vsg::datasets::internal

#include "tests/malloc_counter.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::model {
namespace {

constexpr double kPi = std::numbers::pi;

Hand LoadBuiltin(std::string_view name) {
  for (const auto& [n, text] : datasets::internal::BuiltinHandUrdfs()) {
    if (n == name) return Hand::FromUrdf(text, "builtin:" + std::string(name));
  }
  throw std::runtime_error("no built-in hand '" + std::string(name) + "'");
}

Hand LoadTestHand(const std::string& file) {
  std::ifstream in(std::string(VSG_TEST_DATA_DIR) + "/" + file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open test file " + file);
  std::ostringstream text;
  text << in.rdbuf();
  return Hand::FromUrdf(text.str(), file);
}

int LinkIndex(const Hand& hand, const std::string& name) {
  const std::optional<int> l = hand.FindLink(name);
  if (!l) throw std::runtime_error("no link " + name);
  return *l;
}

// Uniform random coordinates: within the limits, or (wide) in [-pi, pi] for unlimited ones and
// when `wide` is set (kinematics does not care about limits).
HandVector RandomConfiguration(const Hand& hand, std::mt19937& rng, bool wide = false) {
  HandVector q(hand.num_coordinates());
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    double lo = hand.lower_limits()[k];
    double hi = hand.upper_limits()[k];
    if (wide || !std::isfinite(lo) || !std::isfinite(hi)) {
      const bool prismatic = hand.coordinate_joint(k).type == JointType::kPrismatic;
      lo = prismatic ? -0.05 : -kPi;
      hi = prismatic ? 0.05 : kPi;
    }
    q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

double RotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// ---------------------------------------------------------------------------------------------
// DLR/HIT Hand II, straight from the [DH] sheet (shared/reference/hands.md), independent of the
// URDF: modified DH, frame i from frame i-1 by Rx(alpha) Tx(a) Rz(theta + phi) Tz(D).

struct DhRow {
  double D, phi, a, alpha;
};
constexpr DhRow kDhTable[5] = {
    {0.0, 0.0, 0.0, 0.0},         // 0: j0, abduction
    {0.0, 0.0, 0.0, kPi / 2},     // 1: j1, flexion
    {0.0, 0.0, 0.055, 0.0},       // 2: proximal link, j2
    {0.0, -kPi / 2, 0.025, 0.0},  // 3: medial link, j3 (= j2)
    {0.025, kPi, 0.0, -kPi / 2},  // 4: distal link to the fingertip frame
};

Eigen::Isometry3d DhStep(const DhRow& row, double theta) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(row.alpha, Eigen::Vector3d::UnitX()));
  T.translate(Eigen::Vector3d(row.a, 0, 0));
  T.rotate(Eigen::AngleAxisd(theta + row.phi, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, row.D));
  return T;
}

struct DhBase {
  double R[9];
  double p[3];
};
// Hand base -> finger base [DH] p.3-4, thumb, index, middle, ring, little.
constexpr DhBase kDhBases[5] = {
    {{0.429051, -0.571047, -0.699872, 0.187173, 0.814200, -0.549586, 0.883675, 0.104803, 0.456218},
     {0.062569057, 0.044544548, 0.080044647}},
    {{0, -0.087156, 0.996195, 0, -0.996195, -0.087156, 1, 0, 0},
     {-0.002529881, 0.036800135, 0.108743545}},
    {{0, 0, 1, 0, -1, 0, 1, 0, 0}, {-0.0037, 0.01, 0.119043545}},
    {{0, 0.087156, 0.996195, 0, -0.996195, 0.087156, 1, 0, 0},
     {-0.002529881, -0.016800135, 0.114043545}},
    {{0, 0.173648, 0.984808, 0, -0.984808, 0.173648, 1, 0, 0},
     {0.000971571, -0.043396306, 0.095043545}},
};

// The printed rotation rows carry 6 decimals; the model uses their nearest rotation (polar
// factor U V^T of the SVD).
Eigen::Isometry3d DhBaseTransform(int finger) {
  const DhBase& b = kDhBases[finger];
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.R);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = svd.matrixU() * svd.matrixV().transpose();
  X.translation() = Eigen::Vector3d(b.p[0], b.p[1], b.p[2]);
  return X;
}

// DH frames 0..4 of finger f in the hand base, at actuated angles (j0, j1, j2); j3 = j2.
std::vector<Eigen::Isometry3d> DhFrames(int finger, double j0, double j1, double j2) {
  const double theta[5] = {j0, j1, j2, j2, 0.0};
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d X = DhBaseTransform(finger);
  for (int i = 0; i < 5; ++i) {
    X = X * DhStep(kDhTable[i], theta[i]);
    frames.push_back(X);
  }
  return frames;
}

TEST(KinematicsTest, DlrBaseRotationsAreCloseToThePrintedRows) {
  for (int f = 0; f < 5; ++f) {
    const Eigen::Matrix3d printed =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(kDhBases[f].R);
    EXPECT_LT(RotationDistance(DhBaseTransform(f).linear(), printed), 2e-6) << f;
    EXPECT_GT(DhBaseTransform(f).linear().determinant(), 0.0);
  }
}

TEST(KinematicsTest, DlrForwardKinematicsMatchesTheDhTable) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  HandKinematics kin(hand);
  std::mt19937 rng(20240611);
  std::vector<HandVector> configs = {HandVector::Zero(15), hand.lower_limits(),
                                     hand.upper_limits()};
  for (int i = 0; i < 20; ++i) configs.push_back(RandomConfiguration(hand, rng));
  for (int i = 0; i < 10; ++i) configs.push_back(RandomConfiguration(hand, rng, true));
  for (const HandVector& q : configs) {
    kin.Update(q);
    for (int f = 0; f < 5; ++f) {
      const std::string& name = hand.fingers()[f].name;
      SCOPED_TRACE(name + " at q = " + ::testing::PrintToString(q.transpose()));
      const auto frames = DhFrames(f, q[3 * f], q[3 * f + 1], q[3 * f + 2]);
      // Fingertip frame = DH frame 4.
      const Eigen::Isometry3d& X_HT = kin.X_HT(f);
      EXPECT_LT((X_HT.translation() - frames[4].translation()).norm(), 1e-9);
      EXPECT_LT(RotationDistance(X_HT.linear(), frames[4].linear()), 1e-9);
      // Every link frame is its DH frame (so the CAD inertias sit where [DH] says).
      for (int i = 0; i < 4; ++i) {
        const Eigen::Isometry3d& X_HL =
            kin.X_HL(LinkIndex(hand, name + "_link" + std::to_string(i)));
        EXPECT_LT((X_HL.translation() - frames[i].translation()).norm(), 1e-9) << i;
        EXPECT_LT(RotationDistance(X_HL.linear(), frames[i].linear()), 1e-9) << i;
      }
      // Sphere centre: on the distal axis (DH frame 3's y, from j3 to the tip), one radius
      // short of the fingertip point; the cap apex is the fingertip point.
      const Eigen::Vector3d axis = frames[3].linear().col(1);
      EXPECT_LT((frames[4].translation() - frames[3].translation() - 0.025 * axis).norm(), 1e-12);
      EXPECT_LT((kin.p_HS(f) - (frames[4].translation() - 0.0093 * axis)).norm(), 1e-9);
    }
  }
}

TEST(KinematicsTest, DlrStraightFingersReach105mm) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  HandKinematics kin(hand);
  kin.Update(HandVector::Zero(15));
  for (int f = 0; f < 5; ++f) {
    const Eigen::Isometry3d base = DhBaseTransform(f);
    const Eigen::Vector3d d = kin.X_HT(f).translation() - base.translation();
    EXPECT_NEAR(d.norm(), 0.105, 1e-12) << f;
    EXPECT_LT((d / 0.105 - base.linear().col(0)).norm(), 1e-12) << f;
  }
  // Middle finger by hand: base at (-3.7, 10, 119.043545) mm pointing along +z.
  EXPECT_LT((kin.X_HT(2).translation() - Eigen::Vector3d(-0.0037, 0.01, 0.224043545)).norm(),
            1e-12);
  // Flexing its j1 by 90 degrees swings the straight finger to +x (towards the thumb side).
  HandVector q = HandVector::Zero(15);
  q[7] = kPi / 2;
  kin.Update(q);
  EXPECT_LT((kin.X_HT(2).translation() - Eigen::Vector3d(0.1013, 0.01, 0.119043545)).norm(), 1e-12);
}

TEST(KinematicsTest, DlrCouplingMovesTheDistalJointWithJ2) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  HandKinematics kin(hand);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const HandVector q = RandomConfiguration(hand, rng);
    kin.Update(q);
    for (int f = 0; f < 5; ++f) {
      const std::string& name = hand.fingers()[f].name;
      const Eigen::Isometry3d X_12 = kin.X_HL(LinkIndex(hand, name + "_link1")).inverse() *
                                     kin.X_HL(LinkIndex(hand, name + "_link2"));
      const Eigen::Isometry3d X_23 = kin.X_HL(LinkIndex(hand, name + "_link2")).inverse() *
                                     kin.X_HL(LinkIndex(hand, name + "_link3"));
      // Joint angle of j2 (about link2's z) and of j3 (about link3's z, after phi = -pi/2).
      const double j2 = std::atan2(X_12.linear()(1, 0), X_12.linear()(0, 0));
      const double j3 = std::atan2(X_23.linear()(1, 0), X_23.linear()(0, 0)) + kPi / 2;
      EXPECT_NEAR(j2, q[3 * f + 2], 1e-12);
      EXPECT_NEAR(j3, q[3 * f + 2], 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Allegro Hand V4, composed joint by joint from the table of hands.md.

struct AllegroRow {
  Eigen::Vector3d xyz, rpy, axis;
};

Eigen::Isometry3d Origin(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(xyz);
  X.rotate(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()));
  X.rotate(Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()));
  X.rotate(Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
  return X;
}

// Joint rows j0..j3 and the fixed tip row of finger f (thumb, index, middle, ring).
std::vector<AllegroRow> AllegroTable(int finger) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ(), o = Eigen::Vector3d::Zero();
  if (finger == 0) {
    return {{{-0.0182, 0.019333, -0.045987}, {0, -1.65806279, -1.57079633}, -x},
            {{-0.027, 0.005, 0.0399}, o, z},
            {{0, 0, 0.0177}, o, y},
            {{0, 0, 0.0514}, o, y},
            {{0, 0, 0.0423}, o, o}};
  }
  const Eigen::Vector3d bases[3] = {
      {0, 0.0435, -0.001542}, {0, 0, 0.0007}, {0, -0.0435, -0.001542}};
  const double rolls[3] = {-0.08726646, 0.0, 0.08726646};
  return {{bases[finger - 1], {rolls[finger - 1], 0, 0}, z},
          {{0, 0, 0.0164}, o, y},
          {{0, 0, 0.054}, o, y},
          {{0, 0, 0.0384}, o, y},
          {{0, 0, 0.0267}, o, o}};
}

TEST(KinematicsTest, AllegroForwardKinematicsMatchesTheJointTable) {
  const Hand hand = LoadBuiltin("allegro-v4");
  HandKinematics kin(hand);
  std::mt19937 rng(99);
  std::vector<HandVector> configs = {HandVector::Zero(16), hand.lower_limits(),
                                     hand.upper_limits()};
  for (int i = 0; i < 20; ++i) configs.push_back(RandomConfiguration(hand, rng));
  for (int i = 0; i < 10; ++i) configs.push_back(RandomConfiguration(hand, rng, true));
  for (const HandVector& q : configs) {
    kin.Update(q);
    for (int f = 0; f < 4; ++f) {
      const std::string& name = hand.fingers()[f].name;
      SCOPED_TRACE(name + " at q = " + ::testing::PrintToString(q.transpose()));
      const std::vector<AllegroRow> rows = AllegroTable(f);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int i = 0; i < 4; ++i) {
        X = X * Origin(rows[i].xyz, rows[i].rpy) * Eigen::AngleAxisd(q[4 * f + i], rows[i].axis);
        const Eigen::Isometry3d& X_HL =
            kin.X_HL(LinkIndex(hand, name + "_link" + std::to_string(i)));
        EXPECT_LT((X_HL.translation() - X.translation()).norm(), 1e-9) << i;
        EXPECT_LT(RotationDistance(X_HL.linear(), X.linear()), 1e-9) << i;
      }
      X = X * Origin(rows[4].xyz, rows[4].rpy);
      EXPECT_LT((kin.X_HT(f).translation() - X.translation()).norm(), 1e-9);
      EXPECT_LT(RotationDistance(kin.X_HT(f).linear(), X.linear()), 1e-9);
      EXPECT_LT((kin.p_HS(f) - X.translation()).norm(), 1e-12);  // sphere centred at the tip
    }
  }
}

TEST(KinematicsTest, AllegroStraightFingersByHand) {
  const Hand hand = LoadBuiltin("allegro-v4");
  HandKinematics kin(hand);
  kin.Update(HandVector::Zero(16));
  const double length = 0.0164 + 0.054 + 0.0384 + 0.0267;
  const double s5 = std::sin(0.08726646), c5 = std::cos(0.08726646);
  // Index rolled by -5 degrees about x leans towards +y, ring towards -y.
  EXPECT_LT((kin.X_HT(1).translation() -
             Eigen::Vector3d(0, 0.0435 + length * s5, -0.001542 + length * c5))
                .norm(),
            1e-12);
  EXPECT_LT((kin.X_HT(2).translation() - Eigen::Vector3d(0, 0, 0.0007 + length)).norm(), 1e-12);
  EXPECT_LT((kin.X_HT(3).translation() -
             Eigen::Vector3d(0, -0.0435 - length * s5, -0.001542 + length * c5))
                .norm(),
            1e-12);
}

// ---------------------------------------------------------------------------------------------
// The planar test hand (tests/model/data/planar_odd_hand.urdf) in closed form.

TEST(KinematicsTest, PlanarHandClosedForm) {
  const Hand hand = LoadTestHand("planar_odd_hand.urdf");
  HandKinematics kin(hand);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const HandVector q = RandomConfiguration(hand, rng, true);
    kin.Update(q);
    const double a = q[0], b = q[1], s = q[2], t = q[3];
    const Eigen::Vector3d thumb(0.05 * std::cos(a) + 0.03 * std::cos(a + b),
                                0.03 + 0.05 * std::sin(a) + 0.03 * std::sin(a + b), 0);
    const Eigen::Vector3d index(s + 0.01 + 0.04 * std::cos(t) + 0.02 * std::cos(3 * t + 0.1),
                                -0.03 + 0.04 * std::sin(t) + 0.02 * std::sin(3 * t + 0.1), 0);
    EXPECT_LT((kin.X_HT(0).translation() - thumb).norm(), 1e-15);
    EXPECT_LT((kin.X_HT(1).translation() - index).norm(), 1e-15);
    EXPECT_LT((kin.p_HS(0) - (thumb - 0.005 * Eigen::Vector3d(std::cos(a + b), std::sin(a + b), 0)))
                  .norm(),
              1e-15);
    // Analytic tip Jacobians.
    FingerJacobian J_thumb(3, 2);
    J_thumb << -0.05 * std::sin(a) - 0.03 * std::sin(a + b), -0.03 * std::sin(a + b),
        0.05 * std::cos(a) + 0.03 * std::cos(a + b), 0.03 * std::cos(a + b), 0, 0;
    FingerJacobian J_index(3, 2);
    J_index << 1, -0.04 * std::sin(t) - 0.06 * std::sin(3 * t + 0.1), 0,
        0.04 * std::cos(t) + 0.06 * std::cos(3 * t + 0.1), 0, 0;
    EXPECT_LT((kin.J_T(0) - J_thumb).norm(), 1e-15);
    EXPECT_LT((kin.J_T(1) - J_index).norm(), 1e-15);
    EXPECT_LT((kin.J_S(1) - J_index).norm(), 1e-15);
  }
}

// ---------------------------------------------------------------------------------------------
// Jacobians, gravity and mass matrix on every hand against finite differences.

class HandFixture : public ::testing::TestWithParam<std::string> {
 protected:
  static Hand Load(const std::string& name) {
    return name.ends_with(".urdf") ? LoadTestHand(name) : LoadBuiltin(name);
  }
};

// f(q) for the central difference of a point.
using PointOfQ = std::function<Eigen::Vector3d(const HandKinematics&)>;

FingerJacobian CentralDifference(HandKinematics* kin, const HandVector& q, int finger,
                                 const PointOfQ& point, double h = 1e-6) {
  const Finger& f = kin->hand().fingers()[finger];
  FingerJacobian J(3, f.num_coordinates);
  for (int c = 0; c < f.num_coordinates; ++c) {
    HandVector qp = q, qm = q;
    qp[f.first_coordinate + c] += h;
    qm[f.first_coordinate + c] -= h;
    kin->Update(qp);
    const Eigen::Vector3d pp = point(*kin);
    kin->Update(qm);
    const Eigen::Vector3d pm = point(*kin);
    J.col(c) = (pp - pm) / (2 * h);
  }
  kin->Update(q);
  return J;
}

TEST_P(HandFixture, JacobiansMatchFiniteDifferences) {
  const Hand hand = Load(GetParam());
  HandKinematics kin(hand);
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 8; ++trial) {
    const HandVector q = RandomConfiguration(hand, rng, trial % 2 == 1);
    kin.Update(q);
    for (int f = 0; f < hand.num_fingers(); ++f) {
      SCOPED_TRACE(hand.fingers()[f].name);
      const FingerJacobian J_S = kin.J_S(f);
      const FingerJacobian J_T = kin.J_T(f);
      const FingerJacobian fd_S =
          CentralDifference(&kin, q, f, [f](const HandKinematics& k) { return k.p_HS(f); });
      const FingerJacobian fd_T = CentralDifference(
          &kin, q, f, [f](const HandKinematics& k) { return k.X_HT(f).translation(); });
      EXPECT_LT((J_S - fd_S).cwiseAbs().maxCoeff(), 1e-8) << "\n" << J_S << "\n" << fd_S;
      EXPECT_LT((J_T - fd_T).cwiseAbs().maxCoeff(), 1e-8) << "\n" << J_T << "\n" << fd_T;
      EXPECT_GT(J_S.norm(), 1e-3);  // not trivially zero
      // A point fixed on the finger's second movable link, off its origin.
      const Finger& finger = hand.fingers()[f];
      int link = -1;
      for (int j : finger.chain) {
        if (hand.joints()[j].type == JointType::kFixed) continue;
        link = hand.joints()[j].child_link;
        if (hand.joints()[j].coordinate > finger.first_coordinate) break;
      }
      const Eigen::Vector3d p_L(0.004, -0.003, 0.002);
      FingerJacobian J_P;
      kin.CalcPointJacobian(f, link, kin.X_HL(link) * p_L, &J_P);
      const FingerJacobian fd_P = CentralDifference(
          &kin, q, f, [link, p_L](const HandKinematics& k) { return k.X_HL(link) * p_L; });
      EXPECT_LT((J_P - fd_P).cwiseAbs().maxCoeff(), 1e-8) << "\n" << J_P << "\n" << fd_P;
    }
    // A finger does not move with the other fingers' coordinates.
    kin.Update(q);
    std::vector<Eigen::Vector3d> at_q;
    for (int f = 0; f < hand.num_fingers(); ++f) at_q.push_back(kin.p_HS(f));
    for (int c = 0; c < hand.num_coordinates(); ++c) {
      HandVector qp = q;
      qp[c] += 0.1;
      kin.Update(qp);
      for (int f = 0; f < hand.num_fingers(); ++f) {
        if (hand.coordinate_finger(c) != f) {
          EXPECT_EQ(kin.p_HS(f), at_q[f]) << c;
        }
      }
    }
  }
}

// Potential energy of all links in gravity g_H: V = -sum m g . p_cm.
double PotentialEnergy(const HandKinematics& kin, const Eigen::Vector3d& g_H) {
  double V = 0.0;
  const auto& links = kin.hand().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    V -= links[l].mass_kg * g_H.dot(kin.X_HL(l) * links[l].p_LCm);
  }
  return V;
}

TEST_P(HandFixture, GravityForcesAreMinusTheGradientOfPotentialEnergy) {
  const Hand hand = Load(GetParam());
  HandKinematics kin(hand);
  ChainDynamics dyn(hand);
  std::mt19937 rng(555);
  const Eigen::Vector3d gravities[2] = {Eigen::Vector3d(0, 0, -kStandardGravity_m_per_s2),
                                        Eigen::Vector3d(3.1, -5.2, -7.3)};
  for (int trial = 0; trial < 6; ++trial) {
    const HandVector q = RandomConfiguration(hand, rng, trial % 2 == 1);
    for (const Eigen::Vector3d& g : gravities) {
      kin.Update(q);
      // The product's one-pass dynamics and the per-link reference, both against −∂V/∂q.
      dyn.Update(q, HandVector::Zero(hand.num_coordinates()), g, false, false);
      const HandVector tau = dyn.tau_g();
      const HandVector tau_ref = model::testing::ReferenceGravityForces(kin, g);
      ASSERT_EQ(tau.size(), hand.num_coordinates());
      const double h = 1e-6;
      for (int c = 0; c < hand.num_coordinates(); ++c) {
        HandVector qp = q, qm = q;
        qp[c] += h;
        qm[c] -= h;
        kin.Update(qp);
        const double Vp = PotentialEnergy(kin, g);
        kin.Update(qm);
        const double Vm = PotentialEnergy(kin, g);
        EXPECT_NEAR(tau[c], -(Vp - Vm) / (2 * h), 1e-8) << "coordinate " << c;
        EXPECT_NEAR(tau_ref[c], -(Vp - Vm) / (2 * h), 1e-8) << "coordinate " << c;
      }
      // (The planar hand's joints all turn about z: gravity along z exerts no torque on it.)
      if (g.x() != 0.0) {
        EXPECT_GT(tau.norm(), 1e-3);
      }
    }
  }
}

// Kinetic energy at (q, qdot) from finite-differenced link poses:
// T = sum 1/2 m |v_cm|^2 + 1/2 w^T I_H w.
double KineticEnergy(HandKinematics* kin, const HandVector& q, const HandVector& qdot) {
  const double h = 1e-6;
  const auto& links = kin->hand().links();
  std::vector<Eigen::Isometry3d> plus, minus;
  kin->Update(q + h * qdot);
  for (int l = 0; l < static_cast<int>(links.size()); ++l) plus.push_back(kin->X_HL(l));
  kin->Update(q - h * qdot);
  for (int l = 0; l < static_cast<int>(links.size()); ++l) minus.push_back(kin->X_HL(l));
  kin->Update(q);
  double T = 0.0;
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    const Link& link = links[l];
    if (link.mass_kg == 0.0) continue;
    const Eigen::Vector3d v = (plus[l] * link.p_LCm - minus[l] * link.p_LCm) / (2 * h);
    const Eigen::AngleAxisd dR(plus[l].linear() * minus[l].linear().transpose());
    const Eigen::Vector3d w = dR.angle() * dR.axis() / (2 * h);
    const Eigen::Matrix3d R = kin->X_HL(l).linear();
    const Eigen::Matrix3d I_H = R * link.I_Cm_L * R.transpose();
    T += 0.5 * link.mass_kg * v.squaredNorm() + 0.5 * w.dot(I_H * w);
  }
  return T;
}

TEST_P(HandFixture, MassMatrixIsTheKineticEnergyHessian) {
  const Hand hand = Load(GetParam());
  HandKinematics kin(hand);
  ChainDynamics dyn(hand);
  const int n = hand.num_coordinates();
  std::mt19937 rng(777);
  for (int trial = 0; trial < 3; ++trial) {
    const HandVector q = RandomConfiguration(hand, rng, trial == 2);
    kin.Update(q);
    HandMatrix M;
    dyn.Update(q, HandVector::Zero(n), Eigen::Vector3d::Zero(), false, true);
    dyn.CalcMassMatrix(&M);
    // The per-link reference agrees with the one-pass recursion.
    EXPECT_LT((model::testing::ReferenceMassMatrix(kin) - M).cwiseAbs().maxCoeff(),
              1e-12 * M.cwiseAbs().maxCoeff());
    ASSERT_EQ(M.rows(), n);
    ASSERT_EQ(M.cols(), n);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-18);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(M)).info(), Eigen::Success);
    EXPECT_GT(
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(M)).eigenvalues().minCoeff(),
        0.0);
    // Block-diagonal by finger.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (hand.coordinate_finger(i) != hand.coordinate_finger(j)) {
          EXPECT_EQ(M(i, j), 0.0);
        }
      }
    }
    // Polarisation of the finite-differenced kinetic energy: T(e_i) = M_ii / 2 and
    // T(e_i + e_j) - T(e_i) - T(e_j) = M_ij.
    HandMatrix M_fd(n, n);
    std::vector<double> Ti(n);
    for (int i = 0; i < n; ++i) {
      Ti[i] = KineticEnergy(&kin, q, HandVector::Unit(n, i));
      M_fd(i, i) = 2 * Ti[i];
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const HandVector qdot = HandVector::Unit(n, i) + HandVector::Unit(n, j);
        M_fd(i, j) = M_fd(j, i) = KineticEnergy(&kin, q, qdot) - Ti[i] - Ti[j];
      }
    }
    EXPECT_LT((M - M_fd).cwiseAbs().maxCoeff(), 1e-8 * M.cwiseAbs().maxCoeff()) << "\n"
                                                                                << M << "\n\n"
                                                                                << M_fd;
    // And one random velocity.
    HandVector qdot(n);
    for (int i = 0; i < n; ++i) qdot[i] = std::uniform_real_distribution<double>(-2, 2)(rng);
    EXPECT_NEAR(0.5 * qdot.dot(M * qdot), KineticEnergy(&kin, q, qdot),
                1e-8 * qdot.squaredNorm() * M.cwiseAbs().maxCoeff());
  }
}

TEST_P(HandFixture, UpdateAndCalcAllocateNothing) {
#if !VSG_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting is off under AddressSanitizer";
#else
  const Hand hand = Load(GetParam());
  HandKinematics kin(hand);
  ChainDynamics dyn(hand);
  std::mt19937 rng(1);
  const HandVector q1 = RandomConfiguration(hand, rng);
  const HandVector q2 = RandomConfiguration(hand, rng);
  const HandVector qd = HandVector::Ones(hand.num_coordinates());
  HandMatrix M;
  FingerJacobian J;
  kin.Update(q1);  // warm-up
  const Eigen::Vector3d g(0, 0, -9.81);
  const long before = vsg::testing::MallocCalls();
  kin.Update(q2);
  dyn.Update(q2, qd, g, true, true);
  dyn.CalcMassMatrix(&M);
  kin.CalcPointJacobian(0, hand.fingers()[0].tip_link, kin.p_HS(0), &J);
  kin.CalcAngularJacobian(0, hand.fingers()[0].tip_link, &J);
  kin.Update(q1);
  const long after = vsg::testing::MallocCalls();
  EXPECT_EQ(after - before, 0);
  // The counter works: a heap vector is seen.
  std::vector<double>* v = new std::vector<double>(100);
  delete v;
  EXPECT_GT(vsg::testing::MallocCalls(), after);
#endif
}

INSTANTIATE_TEST_SUITE_P(Hands, HandFixture,
                         ::testing::Values("dlr-hit-ii", "allegro-v4", "planar_odd_hand.urdf"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n;
                           for (char c : info.param) {
                             if (std::isalnum(static_cast<unsigned char>(c))) n += c;
                           }
                           return n;
                         });

}  // namespace
}  // namespace vsg::model
