// Reach of the built-in DLR/HIT II model against the grasps of Chen, Ott and Lii (§4): the
// 120 mm thumb–finger opening and the 5-finger overhead grasp of the φ50 mm spray bottle.
//
// Frames: the hand base H of the model (shared/reference/hands.md, [DH] p.3–4): the fingers
// extend along +z_H at zero joint angles and flex towards +x_H, where the thumb sits. "From
// above" means z_H points down; "height" is then −z_H.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include "datasets/catalogue.h"
#include "model/hand.h"
#include "model/kinematics.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/ik.h"
#include "planner/quality.h"

namespace vsg::model {
namespace {

using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kThumb = 0;
constexpr int kIndex = 1;

// Hand base -> finger base [DH] p.3-4 (hands.md), as printed: rotation rows, translation [m].
struct PrintedBase {
  double R[9];
  double p[3];
};
constexpr PrintedBase kThumbBase = {
    {0.429051, -0.571047, -0.699872, 0.187173, 0.814200, -0.549586, 0.883675, 0.104803, 0.456218},
    {0.062569057, 0.044544548, 0.080044647}};
constexpr PrintedBase kIndexBase = {{0, -0.087156, 0.996195, 0, -0.996195, -0.087156, 1, 0, 0},
                                    {-0.002529881, 0.036800135, 0.108743545}};

// A straight finger (all joints 0) ends 105 mm ([DH] p.2: 55 + 25 + 25 mm) along the finger
// base's x axis, the first column of the printed rotation.
Vector3d StraightTip(const PrintedBase& b) {
  return Vector3d(b.p[0], b.p[1], b.p[2]) + 0.105 * Vector3d(b.R[0], b.R[3], b.R[6]);
}

Hand LoadDlr() { return datasets::LoadHand("dlr-hit-ii").hand; }

HandVector Zero(const Hand& hand) { return HandVector::Zero(hand.num_coordinates()); }

// Finger f's coordinates set to (j0, j1, j2), the others 0.
HandVector FingerAt(const Hand& hand, int f, double j0, double j1, double j2) {
  HandVector q = Zero(hand);
  const int c0 = hand.fingers()[f].first_coordinate;
  q[c0] = j0;
  q[c0 + 1] = j1;
  q[c0 + 2] = j2;
  return q;
}

// The paper (§4): "the open distance between the thumb and the remaining fingers (120mm)". In
// the model it is the thumb–index fingertip distance of the fully open hand, every joint at 0:
// 120.65 mm. That configuration is inside the model's limits only because the flexion lower
// limits are 0; at [DH]'s printed 5 deg the fully open hand has 91.8 mm.
TEST(DlrReachTest, FullyOpenHandOpensThePapers120mmThumbToIndex) {
  const Hand hand = LoadDlr();
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    EXPECT_LE(hand.lower_limits()[k], 0.0) << hand.coordinate_joint(k).name;
    EXPECT_GE(hand.upper_limits()[k], 0.0) << hand.coordinate_joint(k).name;
  }
  HandKinematics kin(hand);
  kin.Update(Zero(hand));
  const Vector3d thumb = kin.X_HT(kThumb).translation();
  const Vector3d index = kin.X_HT(kIndex).translation();
  // Independent of the URDF: the printed [DH] rows (within 2e-6 of a rotation, x 105 mm).
  EXPECT_LT((thumb - StraightTip(kThumbBase)).norm(), 1e-6);
  EXPECT_LT((index - StraightTip(kIndexBase)).norm(), 1e-6);
  const Vector3d d = thumb - index;
  // By hand from hands.md: d = (110.149, 27.398, -40.913) mm, |d| = 120.654 mm.
  EXPECT_NEAR(d.norm(), 0.120654, 1e-6);
  EXPECT_NEAR(d.norm(), 0.120, 0.001);  // the paper's figure
  // The thumb tip is 40.9 mm higher up the hand axis than the index tip; pitching the approach
  // axis by beta about y_H towards the thumb, down = (sin b, 0, cos b), levels them at
  // tan b = 40.913 / 110.149: b = 20.38 deg, an overhead approach.
  const double beta = std::atan2(-d.z(), d.x());
  EXPECT_NEAR(beta / kDeg, 20.377, 0.01);
  EXPECT_NEAR(d.dot(Vector3d(std::sin(beta), 0, std::cos(beta))), 0.0, 1e-15);

  // At [DH]'s 5 deg lower limits (kinematics ignores limits) the fully open hand is far short.
  const double j = 5 * kDeg;
  HandVector q5 = Zero(hand);
  for (int f : {kThumb, kIndex}) {
    q5[hand.fingers()[f].first_coordinate + 1] = j;
    q5[hand.fingers()[f].first_coordinate + 2] = j;
  }
  kin.Update(q5);
  EXPECT_NEAR((kin.X_HT(kThumb).translation() - kin.X_HT(kIndex).translation()).norm(), 0.0918,
              0.0001);
}

// With the hand axis vertical, thumb and index sphere centres at one height (|dz| < 1 mm, the
// thumb on the +x_H side: facing each other, not crossed) open much less than 120 mm: the thumb
// reaches only z_H = 140-178 mm, where the index must curl. On a 3 deg grid of both fingers the
// widest such pair is 86 mm apart (on a 1.5 deg grid 86.5 mm: thumb j0 -9, j1 = j2 = 0; index
// j0 15, j1 0, j2 64.5 deg). A grid finds a lower bound of the maximum, so this pins the figure
// rather than proving the maximum; 120 mm is not an equal-height opening of this hand.
TEST(DlrReachTest, OpeningAtEqualHeightWithTheHandAxisVerticalIsBelow120mm) {
  const Hand hand = LoadDlr();
  HandKinematics kin(hand);
  const double step = 3 * kDeg;
  std::map<int, std::vector<Vector3d>> by_mm[2];
  const int fingers[2] = {kThumb, kIndex};
  for (int k = 0; k < 2; ++k) {
    const int f = fingers[k];
    const int c0 = hand.fingers()[f].first_coordinate;
    for (double a = hand.lower_limits()[c0]; a <= hand.upper_limits()[c0] + 1e-9; a += step) {
      for (double b = hand.lower_limits()[c0 + 1]; b <= hand.upper_limits()[c0 + 1] + 1e-9;
           b += step) {
        for (double c = hand.lower_limits()[c0 + 2]; c <= hand.upper_limits()[c0 + 2] + 1e-9;
             c += step) {
          kin.Update(FingerAt(hand, f, a, b, c));
          const Vector3d p = kin.p_HS(f);
          by_mm[k][static_cast<int>(std::floor(p.z() * 1000))].push_back(p);
        }
      }
    }
  }
  double widest = 0.0;
  for (const auto& [z, thumbs] : by_mm[0]) {
    const auto it = by_mm[1].find(z);
    if (it == by_mm[1].end()) continue;
    for (const Vector3d& t : thumbs) {
      for (const Vector3d& i : it->second) {
        if (t.x() > i.x()) widest = std::max(widest, (t - i).norm());
      }
    }
  }
  EXPECT_GT(widest, 0.080);
  EXPECT_LT(widest, 0.095);
}

// The paper's 5-finger object, grasped from above (hand axis vertical, z_H down) near its top:
// the bottle axis at (74, 6) mm in H, its top face at z_H = 140 mm, all five fingertip spheres
// touching its side 30 mm below the top (z_H = 170 mm), at azimuths about the axis, from +x_H
// towards +y_H: thumb 56, index 135, middle 169, ring 204, little 240 deg. The thumb can touch the
// bottle only on the index side (the paper: the thumb "located in closest proximity to the index
// finger"), 49 deg off the direct opposition of the fingers' mean azimuth (187 deg); the grasp is
// force closure all the same. Found by a search over axis position, height and azimuths (grid
// of the sphere-centre workspaces, then IK); here it is checked from scratch.
TEST(DlrReachTest, FiveFingerSprayBottleGraspFromAboveIsReachable) {
  const Hand hand = LoadDlr();
  const datasets::LoadedObject bottle = datasets::LoadObject("spray-bottle");
  ASSERT_TRUE(bottle.object.primitive.has_value());
  const double radius = bottle.object.primitive->radius_m;
  const double height = bottle.object.primitive->height_m;
  ASSERT_DOUBLE_EQ(radius, 0.025);
  ASSERT_DOUBLE_EQ(height, 0.2);

  const Vector3d axis_xy(0.074, 0.006, 0.0);
  const double z_contact = 0.170;
  const double z_top = 0.140;
  const std::array<double, 5> azimuth_deg = {56, 135, 169, 204, 240};
  const double r_sphere = hand.fingers()[kThumb].sphere_radius_m;
  ASSERT_NEAR(r_sphere, 0.0093, 1e-12);

  std::vector<planner::FingertipTarget> targets;
  std::vector<planner::ContactPoint> contacts;
  for (int f = 0; f < 5; ++f) {
    const double phi = azimuth_deg[f] * kDeg;
    const Vector3d out(std::cos(phi), std::sin(phi), 0.0);  // outward normal of the side
    const Vector3d on_axis = axis_xy + Vector3d(0, 0, z_contact);
    targets.push_back({f, on_axis + (radius + r_sphere) * out});
    contacts.push_back({on_axis + radius * out, -out, Vector3d::UnitZ()});
  }
  planner::IkConfig config;
  config.tolerance_m = 1e-6;
  planner::InverseKinematics ik(hand, config);
  const HandVector seed = (ik.lower_limits() + ik.upper_limits()) / 2;
  const planner::IkResult result = ik.Solve(targets, seed);
  ASSERT_EQ(result.status, planner::IkStatus::kConverged);
  EXPECT_LE(result.residual_m, 0.001);
  const HandVector& q = result.q;
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    EXPECT_GE(q[k], hand.lower_limits()[k]) << hand.coordinate_joint(k).name;
    EXPECT_LE(q[k], hand.upper_limits()[k]) << hand.coordinate_joint(k).name;
  }
  // Forward kinematics agrees with the targets, and adjacent fingertip spheres do not overlap.
  HandKinematics kin(hand);
  kin.Update(q);
  for (int f = 0; f < 5; ++f) {
    EXPECT_LT((kin.p_HS(f) - targets[f].p_HS).norm(), 1e-6) << hand.fingers()[f].name;
    EXPECT_NEAR(kin.p_HS(f).z(), z_contact, 1e-6);
  }
  for (int f = 1; f + 1 < 5; ++f) {
    EXPECT_GT((kin.p_HS(f) - kin.p_HS(f + 1)).norm(), 2 * r_sphere) << f;
  }

  // No link, palm or thumb-mount shape enters the bottle; the fingertip spheres touch it. The
  // bottle frame O has its axis along z_O with the top face at z_O = +h/2, facing the palm
  // (-z_H), so R_HO = diag(1, -1, -1).
  planner::ObjectGeometry geometry(bottle.object.mesh);
  planner::CollisionConfig collision_config;
  collision_config.table = false;
  planner::HandCollisionChecker checker(hand, geometry, collision_config);
  Eigen::Isometry3d X_HO = Eigen::Isometry3d::Identity();
  X_HO.linear() = Vector3d(1, -1, -1).asDiagonal();
  X_HO.translation() = axis_xy + Vector3d(0, 0, z_top + height / 2);
  planner::CollisionQuery query;
  query.contact_fingers = {true, true, true, true, true};
  const planner::CollisionReport report =
      checker.CheckCollision(q, Eigen::Isometry3d::Identity(), X_HO, query);
  for (const planner::CollisionPair& pair : report.pairs) {
    ADD_FAILURE() << planner::Describe(hand, pair);
  }
  for (int f = 0; f < 5; ++f) {
    // The mesh is a 3 mm-edge prism inside the round cylinder: the sphere touches it within a
    // fraction of a millimetre.
    EXPECT_NEAR(report.fingertip_gap_m[f], 0.0, 0.0005) << hand.fingers()[f].name;
  }

  // Force closure of the five frictional point contacts (mu of the bottle, 8-edge pyramids,
  // torque scale = largest distance of the surface from the centre of mass).
  planner::QualityConfig quality_config;
  quality_config.friction = bottle.object.friction;
  quality_config.torque_scale_m = std::hypot(radius, height / 2);
  quality_config.center_of_mass_m = X_HO.translation();
  quality_config.compute_volume = false;
  const planner::GraspQuality quality = planner::CalcGraspQuality(contacts, quality_config);
  EXPECT_TRUE(quality.force_closure);
  EXPECT_GT(quality.epsilon, 0.01);

  std::ostringstream degrees;
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    degrees << " " << hand.coordinate_joint(k).name << "=" << q[k] / kDeg;
  }
  std::cout << "5-finger spray-bottle configuration [deg]:" << degrees.str()
            << "\nFerrari-Canny epsilon " << quality.epsilon << ", IK residual "
            << result.residual_m << " m\n";
}

}  // namespace
}  // namespace vsg::model
