#pragma once
// The physical checks an engineer makes on a planned grasp of a mesh object, with oracles that do
// not reuse the planner's geometry code where it matters:
//  - each fingertip sphere (forward kinematics at the contact configuration) touches the mesh
//    within 1 mm, and the planned contact point lies on the mesh within 1 mm: the distance is a
//    brute-force closest point over every triangle (Ericson, "Real-Time Collision Detection",
//    5.1.5), not the planner's CGAL tree;
//  - the contacts oppose: with 2 fingers the line between them lies inside the friction cone
//    (atan μ) at both ends, measured with the normals of the nearest mesh triangles; with 3 or
//    more the plan's Ferrari-Canny ε is positive and it is force closure;
//  - every contact and every fingertip sphere along the approach is above the table (z ≥ 0 of W)
//    and the spheres do not enter the mesh before their contact (brute-force distance);
//  - the preshaped hand is free of the object and the table at the grasp pose and at the start
//    of the arm's approach (FCL, planner/collision.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/kinematics.h"
#include "model/object.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/plan.h"

namespace vsg::planner::test {

struct MeshPoint {
  double distance_m{std::numeric_limits<double>::infinity()};
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};
  Eigen::Vector3d face_normal{Eigen::Vector3d::UnitZ()};
};

// Closest point on triangle abc to p (Ericson 5.1.5, by Voronoi regions).
inline Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                         const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Brute force over every non-degenerate triangle of `mesh` placed at X_WO.
inline MeshPoint NearestOnMesh(const model::TriangleMesh& mesh, const Eigen::Isometry3d& X_WO,
                               const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p = X_WO.inverse() * p_W;
  MeshPoint best;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-14) continue;
    const Eigen::Vector3d q = ClosestOnTriangle(p, a, b, c);
    const double d = (q - p).norm();
    if (d < best.distance_m) {
      best.distance_m = d;
      best.p = X_WO * q;
      best.face_normal = X_WO.linear() * n.normalized();
    }
  }
  return best;
}

inline void ExpectPhysicallyValidPlan(const model::Hand& hand, const model::Object& object,
                                      const PlanResult& r) {
  ASSERT_TRUE(r.plan.has_value());
  const model::GraspPlan& plan = *r.plan;
  const Eigen::Isometry3d& X_WH = plan.arm.X_WH_grasp;
  const int n = static_cast<int>(plan.fingers.size());
  std::vector<int> index;
  for (const model::PlannedFinger& f : plan.fingers) {
    for (int k = 0; k < hand.num_fingers(); ++k)
      if (hand.fingers()[static_cast<std::size_t>(k)].name == f.name) index.push_back(k);
  }
  ASSERT_EQ(static_cast<int>(index.size()), n);
  model::HandKinematics kin(hand);
  kin.Update(r.q_contact);
  std::vector<Eigen::Vector3d> contact_W, normal_in_W;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const double radius = hand.fingers()[static_cast<std::size_t>(index[ii])].sphere_radius_m;
    const Eigen::Vector3d centre_W = X_WH * kin.p_HS(index[ii]);
    const MeshPoint tip = NearestOnMesh(object.mesh, r.X_WO, centre_W);
    EXPECT_LE(std::abs(tip.distance_m - radius), 1e-3)
        << plan.fingers[ii].name << ": the fingertip sphere is " << 1e3 * (tip.distance_m - radius)
        << " mm from the mesh surface";
    const Eigen::Vector3d c_W = X_WH * plan.fingers[ii].contact_point_H_m;
    const MeshPoint on = NearestOnMesh(object.mesh, r.X_WO, c_W);
    EXPECT_LE(on.distance_m, 1e-3) << plan.fingers[ii].name << ": contact off the mesh";
    // The planned contact lies on the fingertip sphere's surface (within 1 mm).
    EXPECT_LE(std::abs((c_W - centre_W).norm() - radius), 1e-3)
        << plan.fingers[ii].name << ": the planned contact is "
        << 1e3 * ((c_W - centre_W).norm() - radius) << " mm from the fingertip sphere";
    EXPECT_GT(c_W.z(), 0.0) << plan.fingers[ii].name << ": contact at or below the table";
    contact_W.push_back(c_W);
    normal_in_W.push_back(-on.face_normal);
  }
  if (n == 2) {
    const double cone = std::atan(object.friction);
    const Eigen::Vector3d line = (contact_W[1] - contact_W[0]).normalized();
    // Each finger pushes towards the other: the line lies in both cones (a face normal of a
    // curved scan varies by a few degrees over the fingertip's patch: 5 deg allowed).
    EXPECT_LE(std::acos(std::clamp(line.dot(normal_in_W[0]), -1.0, 1.0)), cone + 0.09)
        << "thumb force outside its friction cone";
    EXPECT_LE(std::acos(std::clamp(-line.dot(normal_in_W[1]), -1.0, 1.0)), cone + 0.09)
        << "finger force outside its friction cone";
  } else {
    EXPECT_GT(plan.quality.epsilon, 0.0);
    EXPECT_TRUE(plan.quality.force_closure);
  }
  // Fingertip spheres along the approach: above the table, outside the mesh until the end.
  ASSERT_GE(r.approach_q_path.size(), 2u);
  const std::size_t steps = r.approach_q_path.size();
  for (std::size_t k = 0; k + 1 < steps; k += std::max<std::size_t>(1, steps / 8)) {
    kin.Update(r.approach_q_path[k]);
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double radius = hand.fingers()[static_cast<std::size_t>(index[ii])].sphere_radius_m;
      const Eigen::Vector3d centre_W = X_WH * kin.p_HS(index[ii]);
      EXPECT_GE(centre_W.z() - radius, -1e-4)
          << plan.fingers[ii].name << " in the table at approach step " << k;
      EXPECT_GE(NearestOnMesh(object.mesh, r.X_WO, centre_W).distance_m, radius - 1e-3)
          << plan.fingers[ii].name << " inside the object at approach step " << k;
    }
  }
  // The whole preshaped hand (FCL): clear of the object and the table, at the grasp pose and
  // where the arm's approach starts.
  const ObjectGeometry geometry(object.mesh);
  HandCollisionChecker checker(hand, geometry);
  Eigen::Isometry3d X_start = X_WH;
  X_start.translation() -= plan.arm.approach_distance_m * plan.arm.approach_direction_W;
  for (const Eigen::Isometry3d& X : {X_WH, X_start}) {
    const CollisionReport report = checker.CheckCollision(r.approach_q_path.front(), X, r.X_WO);
    EXPECT_FALSE(report.in_collision()) << "the preshaped hand collides";
  }
}

}  // namespace vsg::planner::test
