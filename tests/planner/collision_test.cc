#include "planner/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "model/kinematics.h"

namespace vsg::planner {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using model::CollisionShape;

constexpr double kPi = std::numbers::pi;

const model::Hand& DlrHand() {
  static const model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  return hand;
}

int Finger(const char* name) { return *DlrHand().FindFinger(name); }

model::HandVector Straight() { return model::HandVector::Zero(DlrHand().num_coordinates()); }

Isometry3d Pose(const Eigen::Matrix3d& R, const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Isometry3d SomeHandPose() {
  return Pose(AngleAxisd(0.4, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix(),
              Vector3d(0.3, -0.2, 0.5));
}

// Points on the surface of a hand shape, in its frame G, no farther than ~spacing from any
// surface point.
std::vector<Vector3d> SurfaceSamples(const CollisionShape& s, double spacing) {
  std::vector<Vector3d> out;
  switch (s.kind) {
    case CollisionShape::Kind::kSphere: {
      const int n =
          static_cast<int>(std::ceil(4 * kPi * s.radius_m * s.radius_m / (spacing * spacing))) + 50;
      const double golden = kPi * (3.0 - std::sqrt(5.0));
      for (int i = 0; i < n; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / n, rho = std::sqrt(1 - z * z);
        out.push_back(s.radius_m *
                      Vector3d(rho * std::cos(golden * i), rho * std::sin(golden * i), z));
      }
      break;
    }
    case CollisionShape::Kind::kCylinder: {
      const int na = static_cast<int>(std::ceil(2 * kPi * s.radius_m / spacing));
      const int nz = static_cast<int>(std::ceil(s.length_m / spacing));
      const int nr = static_cast<int>(std::ceil(s.radius_m / spacing));
      for (int a = 0; a < na; ++a) {
        const double phi = 2 * kPi * a / na;
        for (int z = 0; z <= nz; ++z) {
          out.emplace_back(s.radius_m * std::cos(phi), s.radius_m * std::sin(phi),
                           s.length_m * (static_cast<double>(z) / nz - 0.5));
        }
        for (int r = 0; r < nr; ++r) {
          for (double side : {-0.5, 0.5}) {
            out.emplace_back(s.radius_m * r / nr * std::cos(phi),
                             s.radius_m * r / nr * std::sin(phi), side * s.length_m);
          }
        }
      }
      break;
    }
    case CollisionShape::Kind::kBox: {
      const Vector3d h = 0.5 * s.box_size_m;
      for (int axis = 0; axis < 3; ++axis) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        const int n1 = static_cast<int>(std::ceil(s.box_size_m[a1] / spacing));
        const int n2 = static_cast<int>(std::ceil(s.box_size_m[a2] / spacing));
        for (int i = 0; i <= n1; ++i) {
          for (int j = 0; j <= n2; ++j) {
            for (double side : {-1.0, 1.0}) {
              Vector3d p;
              p[axis] = side * h[axis];
              p[a1] = (2.0 * i / n1 - 1.0) * h[a1];
              p[a2] = (2.0 * j / n2 - 1.0) * h[a2];
              out.push_back(p);
            }
          }
        }
      }
      break;
    }
  }
  return out;
}

// Signed distance to a solid cylinder of radius r and height h about O's z axis.
double CylinderSdf(const Vector3d& p_O, double r, double h) {
  const double dr = std::hypot(p_O.x(), p_O.y()) - r, dz = std::abs(p_O.z()) - 0.5 * h;
  if (dr <= 0 && dz <= 0) return std::max(dr, dz);
  return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
}

struct ShapeKey {
  int link, shape;
  bool operator<(const ShapeKey& o) const {
    return std::tie(link, shape) < std::tie(o.link, o.shape);
  }
};

// ---------------------------------------------------------------------------------------------

TEST(HandCollisionCheckerTest, GlueStickBetweenFingersMatchesSampledOracle) {
  // The φ30 mm glue stick lying across the straight index and middle fingers (axis along the
  // hand's x, between the two fingers' y, at the height of their medial links), the hand at an
  // arbitrary pose in W, the table out of the way.
  const model::Hand& hand = DlrHand();
  const double r = 0.015, h = 0.1;
  const ObjectGeometry object(datasets::MakeCylinderMesh(r, h));
  CollisionConfig config;
  config.table_z_m = -10.0;
  HandCollisionChecker checker(hand, object, config);
  const Isometry3d X_WH = SomeHandPose();
  const Isometry3d X_HO = Pose(AngleAxisd(kPi / 2, Vector3d::UnitY()).toRotationMatrix(),
                               Vector3d(-0.003, 0.023, 0.17));
  const Isometry3d X_WO = X_WH * X_HO;
  const CollisionReport report = checker.CheckCollision(Straight(), X_WH, X_WO);
  ASSERT_TRUE(report.in_collision());

  // Oracle: sample every shape's surface at 0.25 mm in W and evaluate the analytic cylinder's
  // signed distance. The mesh is the inscribed prism, inside the cylinder by at most its
  // sagitta (< 0.1 mm): a sample deeper than that proves a collision; all samples farther than
  // the sampling error prove there is none.
  model::HandKinematics kinematics(hand);
  kinematics.Update(Straight());
  const double sagitta = 1e-4, spacing = 2.5e-4;
  std::set<ShapeKey> must, may;
  std::set<int> fingers;
  for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
    const auto& shapes = hand.links()[static_cast<std::size_t>(l)].collisions;
    for (int c = 0; c < static_cast<int>(shapes.size()); ++c) {
      const Isometry3d X_OG =
          X_HO.inverse() * kinematics.X_HL(l) * shapes[static_cast<std::size_t>(c)].X_LG;
      double min_sdf = 1e9;
      for (const Vector3d& p_G : SurfaceSamples(shapes[static_cast<std::size_t>(c)], spacing)) {
        min_sdf = std::min(min_sdf, CylinderSdf(X_OG * p_G, r, h));
      }
      if (min_sdf < -sagitta) must.insert({l, c});
      if (min_sdf < spacing) may.insert({l, c});
    }
  }
  std::set<ShapeKey> reported;
  for (const CollisionPair& p : report.pairs) {
    EXPECT_EQ(p.body, CollisionBody::kObject) << Describe(hand, p);
    reported.insert({p.link, p.shape});
    fingers.insert(p.finger);
  }
  for (const ShapeKey& k : must) EXPECT_TRUE(reported.count(k)) << "missed link " << k.link;
  for (const ShapeKey& k : reported) EXPECT_TRUE(may.count(k)) << "spurious link " << k.link;
  EXPECT_GE(must.size(), 3u);
  EXPECT_EQ(fingers, (std::set<int>{Finger("index"), Finger("middle")}));

  // Moved 0.2 m along the fingers, beyond the fingertips: free, and the distance agrees.
  const Isometry3d X_WO_away = X_WH * Isometry3d(Eigen::Translation3d(0, 0, 0.2)) * X_HO;
  EXPECT_FALSE(checker.CheckCollision(Straight(), X_WH, X_WO_away).in_collision());
  const DistanceReport d = checker.CalcMinimumDistance(Straight(), X_WH, X_WO_away);
  EXPECT_GT(d.distance_m, 0.1);
  EXPECT_EQ(checker.CalcMinimumDistance(Straight(), X_WH, X_WO).distance_m, 0.0);
}

TEST(HandCollisionCheckerTest, MinimumDistanceMatchesSampledOracle) {
  // The glue stick at random poses near the half-closed fingers. Oracle: the smallest analytic
  // signed distance over surface samples of every shape (0.25 mm apart). The mesh lies inside
  // the cylinder by at most its sagitta, so the mesh distance is within
  // [oracle − spacing, oracle + sagitta]. The nearest points must be on the two surfaces and
  // as far apart as the distance.
  const model::Hand& hand = DlrHand();
  const double r = 0.015, h = 0.1, sagitta = 1e-4, spacing = 2.5e-4;
  const ObjectGeometry object(datasets::MakeCylinderMesh(r, h));
  HandCollisionChecker checker(hand, object, CollisionConfig{false, 0.0});
  const model::HandVector q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  model::HandKinematics kinematics(hand);
  kinematics.Update(q);
  const Isometry3d X_WH = SomeHandPose();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  std::set<CollisionShape::Kind> closest_kinds;
  for (int trial = 0; trial < 60; ++trial) {
    const Isometry3d X_HO = Pose(
        AngleAxisd(kPi * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix(),
        Vector3d(0.03 + 0.08 * u(rng), 0.08 * u(rng), 0.15 + 0.08 * u(rng)));
    const DistanceReport d = checker.CalcMinimumDistance(q, X_WH, X_WH * X_HO);
    if (d.distance_m == 0.0) continue;
    ++checked;
    double oracle = 1e9;
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      for (const CollisionShape& s : hand.links()[static_cast<std::size_t>(l)].collisions) {
        const Isometry3d X_OG = X_HO.inverse() * kinematics.X_HL(l) * s.X_LG;
        for (const Vector3d& p_G : SurfaceSamples(s, spacing)) {
          oracle = std::min(oracle, CylinderSdf(X_OG * p_G, r, h));
        }
      }
    }
    EXPECT_GE(d.distance_m, oracle - spacing) << trial;
    EXPECT_LE(d.distance_m, oracle + sagitta) << trial;
    EXPECT_NEAR((d.p_W_hand_m - d.p_W_other_m).norm(), d.distance_m, 1e-12) << trial;
    const Vector3d p_O_other = (X_WH * X_HO).inverse() * d.p_W_other_m;
    EXPECT_LT(object.FindClosestPoint(p_O_other).distance_m, 1e-7) << trial;
    const model::Link& link = hand.links()[static_cast<std::size_t>(d.closest.link)];
    const CollisionShape& s = link.collisions[static_cast<std::size_t>(d.closest.shape)];
    closest_kinds.insert(s.kind);
    // The hand point is on that shape's surface: the nearest sample is within the spacing.
    const Isometry3d X_WG = X_WH * kinematics.X_HL(d.closest.link) * s.X_LG;
    double nearest_sample = 1e9;
    for (const Vector3d& p_G : SurfaceSamples(s, spacing)) {
      nearest_sample = std::min(nearest_sample, (X_WG * p_G - d.p_W_hand_m).norm());
    }
    EXPECT_LT(nearest_sample, spacing) << trial;
  }
  EXPECT_GE(checked, 15);
  EXPECT_TRUE(closest_kinds.count(CollisionShape::Kind::kCylinder));  // GJK pairs covered too
}

TEST(HandCollisionCheckerTest, ShapeWhollyInsideTheObjectCollides) {
  // A 0.6 m box around the whole hand: no hand shape touches its surface, all are inside.
  const model::Hand& hand = DlrHand();
  const ObjectGeometry object(datasets::MakeBoxMesh(Vector3d::Constant(0.6), 0.05));
  HandCollisionChecker checker(hand, object, CollisionConfig{false, 0.0});
  const Isometry3d X_WH = SomeHandPose();
  const CollisionReport report = checker.CheckCollision(Straight(), X_WH, X_WH);
  EXPECT_EQ(static_cast<int>(report.pairs.size()), checker.num_shapes());
  EXPECT_EQ(checker.CalcMinimumDistance(Straight(), X_WH, X_WH).distance_m, 0.0);
  CollisionQuery first;
  first.stop_at_first = true;
  EXPECT_EQ(checker.CheckCollision(Straight(), X_WH, X_WH, first).pairs.size(), 1u);
}

// A box whose lower face lies `gap_m` above the top of the middle fingertip sphere (straight
// fingers), centred over the sphere: the middle fingertip is the nearest shape and its distance
// is gap_m in closed form.
struct FingertipUnderBox {
  Isometry3d X_WH{SomeHandPose()};
  Isometry3d X_WO;
  Vector3d p_WS;  // sphere centre
  double radius_m{0.0};
  explicit FingertipUnderBox(double gap_m) {
    model::HandKinematics k(DlrHand());
    k.Update(Straight());
    const int f = Finger("middle");
    const Vector3d p_HS = k.p_HS(f);
    radius_m = DlrHand().fingers()[static_cast<std::size_t>(f)].sphere_radius_m;
    X_WO = X_WH * Isometry3d(Eigen::Translation3d(p_HS + Vector3d(0, 0, radius_m + gap_m + 0.01)));
    p_WS = X_WH * p_HS;
  }
};

const ObjectGeometry& SmallBox() {
  static const ObjectGeometry g(datasets::MakeBoxMesh(Vector3d::Constant(0.02)));
  return g;
}

TEST(HandCollisionCheckerTest, FingertipToBoxFaceDistanceIsClosedForm) {
  HandCollisionChecker checker(DlrHand(), SmallBox(), CollisionConfig{false, 0.0});
  for (double gap : {0.005, 0.002, 0.0005}) {
    const FingertipUnderBox setup(gap);
    const DistanceReport d = checker.CalcMinimumDistance(Straight(), setup.X_WH, setup.X_WO);
    EXPECT_NEAR(d.distance_m, gap, 1e-9) << gap;
    EXPECT_EQ(d.closest.finger, Finger("middle"));
    EXPECT_TRUE(d.closest.fingertip);
    EXPECT_EQ(d.closest.body, CollisionBody::kObject);
    const Vector3d up_W = setup.X_WH.linear() * Vector3d::UnitZ();
    EXPECT_LT((d.p_W_hand_m - (setup.p_WS + setup.radius_m * up_W)).norm(), 1e-7) << gap;
    EXPECT_LT((d.p_W_other_m - (setup.p_WS + (setup.radius_m + gap) * up_W)).norm(), 1e-7) << gap;
    EXPECT_FALSE(checker.CheckCollision(Straight(), setup.X_WH, setup.X_WO).in_collision());
  }
}

TEST(HandCollisionCheckerTest, FingertipAllowanceWithinTolerance) {
  HandCollisionChecker checker(DlrHand(), SmallBox(), CollisionConfig{false, 0.0});
  const int middle = Finger("middle");
  const FingertipUnderBox setup(-0.001);  // the sphere 1 mm into the box
  // Not allowed: the middle fingertip collides (and nothing else does).
  const CollisionReport plain = checker.CheckCollision(Straight(), setup.X_WH, setup.X_WO);
  ASSERT_EQ(plain.pairs.size(), 1u);
  EXPECT_EQ(plain.pairs[0].finger, middle);
  EXPECT_TRUE(plain.pairs[0].fingertip);
  EXPECT_EQ(Describe(DlrHand(), plain.pairs[0]),
            "link 'middle_tip' collision 'fingertip' vs object");
  EXPECT_TRUE(std::isnan(plain.fingertip_gap_m[static_cast<std::size_t>(middle)]));
  // Allowed within 2 mm: free, with the penetration reported as the gap.
  CollisionQuery query;
  query.contact_fingers[static_cast<std::size_t>(middle)] = true;
  query.contact_tolerance_m = 0.002;
  const CollisionReport allowed = checker.CheckCollision(Straight(), setup.X_WH, setup.X_WO, query);
  EXPECT_FALSE(allowed.in_collision());
  EXPECT_NEAR(allowed.fingertip_gap_m[static_cast<std::size_t>(middle)], -0.001, 1e-12);
  EXPECT_TRUE(std::isnan(allowed.fingertip_gap_m[static_cast<std::size_t>(Finger("thumb"))]));
  // The allowed fingertip is left out of the distance: the next shape is farther.
  const DistanceReport d = checker.CalcMinimumDistance(Straight(), setup.X_WH, setup.X_WO, query);
  EXPECT_GT(d.distance_m, 0.0);
  EXPECT_FALSE(d.closest.finger == middle && d.closest.fingertip);
  // Tolerance 0.5 mm: 1 mm is too deep.
  query.contact_tolerance_m = 0.0005;
  EXPECT_TRUE(checker.CheckCollision(Straight(), setup.X_WH, setup.X_WO, query).in_collision());
  // Allowing another finger does not allow this one.
  CollisionQuery other;
  other.contact_fingers[static_cast<std::size_t>(Finger("index"))] = true;
  EXPECT_TRUE(checker.CheckCollision(Straight(), setup.X_WH, setup.X_WO, other).in_collision());
}

TEST(HandCollisionCheckerTest, TableHalfSpaceMatchesSampledLowestPoint) {
  // Object far away: only the table counts. For random hand poses and configurations the
  // distance must be the height above the table of the lowest of many surface samples of all
  // shapes (an independent brute force: box corners are sampled exactly, rims and spheres
  // 0.2 mm apart, which puts the sampled minimum within 3e-6 m above the true one).
  const model::Hand& hand = DlrHand();
  CollisionConfig config;
  config.table_z_m = 0.05;
  HandCollisionChecker checker(hand, SmallBox(), config);
  const Isometry3d X_WO(Eigen::Translation3d(10, 10, 10));
  model::HandKinematics kinematics(hand);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    model::HandVector q(hand.num_coordinates());
    for (int k = 0; k < q.size(); ++k) {
      q[k] = hand.lower_limits()[k] + u(rng) * (hand.upper_limits()[k] - hand.lower_limits()[k]);
    }
    const Isometry3d X_WH =
        Pose(AngleAxisd(2 * kPi * u(rng),
                        Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized())
                 .toRotationMatrix(),
             Vector3d(0, 0, 0.3));
    kinematics.Update(q);
    double lowest = 1e9;
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      for (const CollisionShape& s : hand.links()[static_cast<std::size_t>(l)].collisions) {
        const Isometry3d X_WG = X_WH * kinematics.X_HL(l) * s.X_LG;
        for (const Vector3d& p : SurfaceSamples(s, 2e-4)) lowest = std::min(lowest, (X_WG * p).z());
      }
    }
    const DistanceReport d = checker.CalcMinimumDistance(q, X_WH, X_WO);
    EXPECT_EQ(d.closest.body, CollisionBody::kTable);
    EXPECT_LE(d.distance_m, lowest - config.table_z_m + 1e-12) << trial;
    EXPECT_GE(d.distance_m, lowest - config.table_z_m - 3e-6) << trial;
    EXPECT_NEAR(d.p_W_hand_m.z() - config.table_z_m, d.distance_m, 1e-12);
    // Lowered by that distance plus 1 mm: collides, with the table only; 1 mm short: free.
    Isometry3d X_low = X_WH;
    X_low.translation().z() -= d.distance_m + 0.001;
    const CollisionReport report = checker.CheckCollision(q, X_low, X_WO);
    ASSERT_TRUE(report.in_collision()) << trial;
    for (const CollisionPair& p : report.pairs) EXPECT_EQ(p.body, CollisionBody::kTable);
    X_low.translation().z() += 0.002;
    EXPECT_FALSE(checker.CheckCollision(q, X_low, X_WO).in_collision()) << trial;
  }
  // Without the table nothing collides.
  HandCollisionChecker no_table(hand, SmallBox(), CollisionConfig{false, 0.05});
  EXPECT_FALSE(no_table.CheckCollision(Straight(), Isometry3d::Identity(), X_WO).in_collision());
  EXPECT_GT(no_table.CalcMinimumDistance(Straight(), Isometry3d::Identity(), X_WO).distance_m,
            10.0);
}

TEST(HandCollisionCheckerTest, PalmOnTableDistanceIsItsHeight) {
  // Upright hand: the palm box's bottom face (z = 0 in H) is the lowest point.
  HandCollisionChecker checker(DlrHand(), SmallBox());
  const Isometry3d X_WO(Eigen::Translation3d(10, 10, 10));
  const DistanceReport d = checker.CalcMinimumDistance(
      Straight(), Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.03)), X_WO);
  EXPECT_NEAR(d.distance_m, 0.03, 1e-12);
  EXPECT_EQ(DlrHand().links()[static_cast<std::size_t>(d.closest.link)].name, "palm");
  const CollisionReport r =
      checker.CheckCollision(Straight(), Isometry3d(Eigen::Translation3d(0, 0, -0.001)), X_WO);
  ASSERT_FALSE(r.pairs.empty());
  EXPECT_EQ(Describe(DlrHand(), r.pairs[0]), "link 'palm' collision 'palm' vs table");
}

TEST(HandCollisionCheckerTest, PathStopsAtFirstCollision) {
  // Raise the straight hand towards the small box: from 100 mm below the middle fingertip's
  // contact to 10.5 mm past it, 110.5 mm in 111 equal steps (≤ 1 mm) of 0.9955 mm. Contact is
  // at 100.45 steps: sample 100 is 0.45 mm short, sample 101 is 0.55 mm in.
  const FingertipUnderBox contact(0.0);
  HandCollisionChecker checker(DlrHand(), SmallBox(), CollisionConfig{false, 0.0});
  const Vector3d up_W = contact.X_WH.linear() * Vector3d::UnitZ();
  HandWaypoint start{Straight(), contact.X_WH}, end{Straight(), contact.X_WH};
  start.X_WH.translation() -= 0.1 * up_W;
  end.X_WH.translation() += 0.0105 * up_W;
  const std::vector<HandWaypoint> path{start, end};
  PathResolution res;
  res.max_step_m = 0.001;
  const PathCheckResult result = checker.CheckPath(path, contact.X_WO, {}, res);
  ASSERT_FALSE(result.collision_free);
  EXPECT_EQ(result.segment, 0);
  EXPECT_NEAR(result.fraction, 101.0 / 111.0, 1e-12);
  EXPECT_EQ(result.samples_checked, 102);  // the start and samples 1…101
  ASSERT_TRUE(result.report.in_collision());
  EXPECT_EQ(result.report.pairs[0].finger, Finger("middle"));
  EXPECT_LT((result.sample.X_WH.translation() -
             (start.X_WH.translation() + 0.1105 * 101.0 / 111.0 * up_W))
                .norm(),
            1e-12);
  // Allowing the middle fingertip 2 mm: the first sample deeper than 2 mm is 103 (2.54 mm).
  CollisionQuery query;
  query.contact_fingers[static_cast<std::size_t>(Finger("middle"))] = true;
  const PathCheckResult allowed = checker.CheckPath(path, contact.X_WO, query, res);
  ASSERT_FALSE(allowed.collision_free);
  EXPECT_NEAR(allowed.fraction, 103.0 / 111.0, 1e-12);
  EXPECT_LT(allowed.report.fingertip_gap_m[static_cast<std::size_t>(Finger("middle"))], -0.002);
  // Stopping 0.5 mm short of contact: free, every sample checked (both ends included).
  HandWaypoint short_end = end;
  short_end.X_WH.translation() = contact.X_WH.translation() - 0.0005 * up_W;
  const PathCheckResult free =
      checker.CheckPath(std::vector<HandWaypoint>{start, short_end}, contact.X_WO, {}, res);
  EXPECT_TRUE(free.collision_free);
  EXPECT_EQ(free.segment, -1);
  EXPECT_EQ(free.samples_checked, 101);  // 99.5 mm at ≤ 1 mm: 100 steps
  // A joint motion is resolved in radians: 0.5 rad of one coordinate at 0.02 rad is 25 steps.
  model::HandVector q = Straight();
  q[1] = 0.5;
  const PathCheckResult joints = checker.CheckPath(
      std::vector<HandWaypoint>{{Straight(), start.X_WH}, {q, start.X_WH}}, contact.X_WO);
  EXPECT_TRUE(joints.collision_free);
  EXPECT_EQ(joints.samples_checked, 26);
}

TEST(HandCollisionCheckerTest, RejectsBadInputWithMessages) {
  HandCollisionChecker checker(DlrHand(), SmallBox());
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  const Isometry3d I = Isometry3d::Identity();
  EXPECT_EQ(message([&] { (void)checker.CheckCollision(model::HandVector::Zero(3), I, I); }),
            "HandCollisionChecker::CheckCollision: q has 3 entries, hand 'dlr-hit-ii' has 15 "
            "coordinates");
  model::HandVector q = Straight();
  q[4] = NAN;
  EXPECT_EQ(message([&] { (void)checker.CheckCollision(q, I, I); }),
            "HandCollisionChecker::CheckCollision: q[4] = nan must be finite");
  Isometry3d scaled = I;
  scaled.linear() *= 1.1;
  EXPECT_NE(message([&] {
              (void)checker.CalcMinimumDistance(Straight(), scaled, I);
            }).find("CalcMinimumDistance: X_WH is not a rigid transform"),
            std::string::npos);
  CollisionQuery query;
  query.contact_tolerance_m = -1.0;
  EXPECT_EQ(message([&] { (void)checker.CheckCollision(Straight(), I, I, query); }),
            "CollisionQuery: contact_tolerance_m = -1 must be finite and non-negative");
  EXPECT_EQ(message([&] { (void)checker.CheckPath({}, I); }),
            "HandCollisionChecker::CheckPath: the path has no waypoint");
  EXPECT_EQ(message([&] {
              ValidateCollisionConfig(CollisionConfig{true, INFINITY});
            }),
            "CollisionConfig: table_z_m = inf must be finite");
  const model::Hand allegro = datasets::LoadHand("allegro-v4").hand;
  HandCollisionChecker four(allegro, SmallBox());
  CollisionQuery fifth;
  fifth.contact_fingers[4] = true;
  EXPECT_EQ(message([&] {
              (void)four.CheckCollision(model::HandVector::Zero(allegro.num_coordinates()), I, I,
                                        fifth);
            }),
            "CollisionQuery: contact_fingers[4] is set but the hand has 4 fingers");
}

// The finger-finger clearance never exceeds the analytic gap between two fingertip spheres
// (|c_a − c_b| − r_a − r_b), equals it when the closest pair it names is two fingertips, and is
// 0 when two fingertip spheres overlap; random configurations from a fixed seed.
TEST(HandCollisionCheckerTest, FingerClearanceBoundedBySphereGaps) {
  const model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  const model::Object glue = datasets::LoadObject("glue-stick").object;
  const ObjectGeometry geometry(glue.mesh);
  HandCollisionChecker checker(hand, geometry);
  model::HandKinematics kin(hand);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int sphere_pairs = 0, overlaps = 0;
  for (int trial = 0; trial < 200; ++trial) {
    model::HandVector q(hand.num_coordinates());
    for (int k = 0; k < q.size(); ++k) {
      q[k] = hand.lower_limits()[k] + u01(rng) * (hand.upper_limits()[k] - hand.lower_limits()[k]);
    }
    kin.Update(q);
    double bound = std::numeric_limits<double>::infinity();
    for (int a = 0; a < hand.num_fingers(); ++a) {
      for (int b = a + 1; b < hand.num_fingers(); ++b) {
        const double gap = (kin.p_HS(a) - kin.p_HS(b)).norm() -
                           hand.fingers()[static_cast<std::size_t>(a)].sphere_radius_m -
                           hand.fingers()[static_cast<std::size_t>(b)].sphere_radius_m;
        bound = std::min(bound, std::max(0.0, gap));
      }
    }
    const FingerClearanceReport r = checker.CalcFingerClearance(q);
    EXPECT_LE(r.distance_m, bound + 1e-9) << trial;
    EXPECT_NE(r.a.finger, r.b.finger);
    EXPECT_GE(r.a.finger, 0);
    if (r.a.fingertip && r.b.fingertip) {
      ++sphere_pairs;
      EXPECT_NEAR(r.distance_m, bound, 1e-6) << trial;
    }
    if (bound == 0.0) {
      ++overlaps;
      EXPECT_EQ(r.distance_m, 0.0);
    }
  }
  EXPECT_GT(sphere_pairs, 0);
  std::printf("%d of 200 closest pairs are two fingertips, %d overlap\n", sphere_pairs, overlaps);
  try {
    (void)checker.CalcFingerClearance(model::HandVector::Zero(3));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("HandCollisionChecker::CalcFingerClearance: q has 3"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vsg::planner
