// FindCentrePinchLines against the analytic tangent spheres of a lying cylinder, and the planner's
// 2-finger pinch of a lying cylinder across its middle (planner/thin_parts.h).

#include "planner/thin_parts.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "planner/plan.h"
#include "tests/expect_throws.h"
#include "tests/planner/mesh_off.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

constexpr double kR = 0.009;  // cylinder radius [m] (the YCB large marker's body: 18 mm across)
constexpr double kL = 0.12;   // its length [m]

// A cylinder of radius kR and length kL lying along y (the primitive mesh turned 90 deg about x).
model::TriangleMesh LyingCylinderMesh() {
  model::TriangleMesh m = datasets::MakeCylinderMesh(kR, kL, 0.001);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitX()).matrix();
  for (Vector3d& v : m.vertices) v = R * v;
  return m;
}

TEST(ThinPartsTest, LyingAndStandingCylindersAreTold) {
  EXPECT_TRUE(IsLyingElongated(ObjectGeometry(LyingCylinderMesh())));
  EXPECT_FALSE(IsLyingElongated(ObjectGeometry(datasets::MakeCylinderMesh(kR, kL, 0.001))));
  // A lying but short one (a puck on its side is not elongated): 18 mm long, 18 mm across.
  model::TriangleMesh puck = datasets::MakeCylinderMesh(kR, 0.018, 0.001);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitX()).matrix();
  for (Vector3d& v : puck.vertices) v = R * v;
  EXPECT_FALSE(IsLyingElongated(ObjectGeometry(puck)));
}

// The lowest line: a sphere of radius r whose centre moves level at height h touches the
// cylinder (axis at height z_c) where its centre is R + r from the axis, at the angle
// θ = asin((h − z_c) / (R + r)) above the horizontal; the contacts are R cos θ either side of
// the axis at height z_c + R sin θ, and the line between them makes θ with both normals. h is
// the first height on the query's grid (z_c + k δ) with the sphere r + clearance above the table.
TEST(ThinPartsTest, LowestLineMatchesTheTangentSpheres) {
  const ObjectGeometry g(LyingCylinderMesh());
  const Vector3d c = g.principal_axes().p_OCm_m;
  const double table = g.min_corner_m().z();
  for (double r : {0.0093, 0.014}) {  // the DLR/HIT II's and the Allegro's fingertip spheres
    SCOPED_TRACE("sphere radius " + std::to_string(r));
    CentrePinchQuery q;
    q.sphere_radius_m = r;
    q.max_width_m = 0.08;
    q.max_cone_angle_rad = 0.35;
    const std::vector<GraspLine> lines = FindCentrePinchLines(g, q);
    ASSERT_FALSE(lines.empty());
    const double k = std::ceil((table + r + q.table_clearance_m - c.z()) / q.height_step_m - 1e-9);
    const double h = c.z() + std::max(1.0, k) * q.height_step_m;
    const double theta = std::asin((h - c.z()) / (kR + r));
    const GraspLine& l = lines.front();
    // The mesh is a prism over a regular N-gon (N = 57 at 1 mm edges): a sphere resting on a
    // facet meets it along the facet's normal, so the contact normal lies within half a facet
    // angle δ = π / N of the round cylinder's; the width and the height follow to first order.
    const double delta = std::numbers::pi / std::ceil(2 * std::numbers::pi * kR / 0.001);
    EXPECT_NEAR(l.cone_angle_rad, theta, delta);
    EXPECT_NEAR(l.width_m, 2 * kR * std::cos(theta), 2 * kR * std::sin(theta + delta) * delta);
    const Vector3d mid = 0.5 * (l.entry_O_m + l.exit_O_m);
    EXPECT_NEAR(mid.x(), c.x(), 5e-5);
    EXPECT_NEAR(mid.y(), c.y(), 5e-5);
    EXPECT_NEAR(mid.z(), c.z() + kR * std::sin(theta), kR * delta);
    EXPECT_GT(mid.z(), c.z());                     // the centre of mass hangs below the line
    EXPECT_LT(std::abs(l.direction_O.y()), 1e-3);  // across the axis
    for (const GraspLine& line : lines) {
      EXPECT_LE(line.cone_angle_rad, q.max_cone_angle_rad + 1e-12);
      EXPECT_LE(line.width_m, q.max_width_m);
      for (const auto& [p, n] : {std::pair{line.entry_O_m, line.entry_normal_O},
                                 std::pair{line.exit_O_m, line.exit_normal_O}}) {
        // Each sphere rests on the surface, clear of it everywhere, above the table.
        const Vector3d centre = p + r * n;
        EXPECT_NEAR(g.FindClosestPoint(centre).distance_m, r, 2e-6);
        EXPECT_GE(centre.z(), table + r + q.table_clearance_m - 1e-9);
        // The line passes straight above the centre of mass.
        const Vector3d m = 0.5 * (line.entry_O_m + line.exit_O_m);
        EXPECT_NEAR(std::hypot(m.x() - c.x(), m.y() - c.y()), 0.0, 1e-4);
      }
    }
  }
  // A sphere too large to reach below the top within the cone: no line.
  CentrePinchQuery q;
  q.sphere_radius_m = 0.05;
  q.max_cone_angle_rad = 0.35;
  EXPECT_TRUE(FindCentrePinchLines(g, q).empty());
}

TEST(ThinPartsTest, RejectsAnInvalidQueryByField) {
  const ObjectGeometry g(LyingCylinderMesh());
  CentrePinchQuery q;
  q.sphere_radius_m = 0.0;
  testing::ExpectThrowsWith([&] { (void)FindCentrePinchLines(g, q); },
                            "CentrePinchQuery: sphere_radius_m");
  q = {};
  q.max_cone_angle_rad = 2.0;
  testing::ExpectThrowsWith([&] { (void)FindCentrePinchLines(g, q); },
                            "CentrePinchQuery: max_cone_angle_rad");
  q = {};
  q.yaw_steps = 0;
  testing::ExpectThrowsWith([&] { (void)FindCentrePinchLines(g, q); },
                            "CentrePinchQuery: yaw_steps");
}

// The DLR/HIT II pinches a lying φ18 × 120 mm cylinder (a marker's size, as a mesh file) with 2
// fingers across its middle, the centre of mass hanging below the contacts' line. Before the
// centre lines every sampled pinch line turned it more than 20 deg about the line (the 2-finger
// form was refused and 3 fingers planned).
TEST(ThinPartsTest, PlannerPinchesALyingCylinderAcrossItsMiddle) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsgrasp_thin_parts_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "lying_cylinder.off";
  test::WriteMeshOff(file, LyingCylinderMesh());
  const datasets::LoadedObject object = datasets::LoadObject(file.string());
  std::filesystem::remove_all(dir);
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  PlanRequest request;
  request.timeout_s = 60.0;  // the budget is measured by BM_PlanYcb, not here
  const PlanResult r = PlanGrasp(hand.hand, object.object, request);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  ASSERT_EQ(r.plan->fingers.size(), 2u) << r.message;
  EXPECT_TRUE(r.fallbacks.empty()) << r.fallbacks.front();
  const ObjectGeometry g(object.object.mesh);
  const Vector3d com = g.principal_axes().p_OCm_m;
  const Eigen::Isometry3d X_OH = r.plan->X_HO.inverse();
  const Vector3d a = X_OH * r.plan->fingers[0].contact_point_H_m;
  const Vector3d b = X_OH * r.plan->fingers[1].contact_point_H_m;
  const Vector3d u = (b - a).normalized();
  Vector3d across = com - a;
  across -= across.dot(u) * u;
  Vector3d down(0, 0, -1);
  down -= down.dot(u) * u;
  const double turn_deg =
      std::acos(std::clamp(across.normalized().dot(down.normalized()), -1.0, 1.0)) * 180 /
      std::numbers::pi;
  EXPECT_LT(turn_deg, 20.0) << "centre of mass " << across.norm() * 1e3 << " mm from the line";
  EXPECT_LT(std::abs(u.dot(Vector3d::UnitY())), 0.1);  // across the cylinder's axis
}

}  // namespace
}  // namespace vsg::planner
