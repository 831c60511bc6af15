// The fingertip at rest on a surface (planner/fingertip_touch.h), the chords through the centre
// of mass (planner/placement_centre.h) and the object width the finger form measures across the
// centroid axis (planner/plan.h ChooseFingerForm), on meshes with analytic answers.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "datasets/catalogue.h"
#include "model/mesh.h"
#include "model/object.h"
#include "planner/fingertip_touch.h"
#include "planner/geometry.h"
#include "planner/placement_centre.h"
#include "planner/plan.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

// Appends the axis-aligned box [lo, hi] to `mesh` (12 outward triangles).
void AddBox(model::TriangleMesh* mesh, const Vector3d& lo, const Vector3d& hi) {
  const int base = static_cast<int>(mesh->vertices.size());
  for (int k = 0; k < 8; ++k) {
    mesh->vertices.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                                (k & 4) ? hi.z() : lo.z());
  }
  const std::array<std::array<int, 3>, 12> faces{{{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                                  {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                                  {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}}};
  for (const auto& f : faces) mesh->triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

// A polygon in the (u, v) plane with its triangulation, extruded along w from w0 to w1: a closed
// mesh, oriented outwards (the signed volume decides). axes: which of x, y, z are u, v, w.
model::TriangleMesh Extrude(const std::vector<std::pair<double, double>>& polygon,
                            const std::vector<std::array<int, 3>>& triangles, double w0, double w1,
                            std::array<int, 3> axes) {
  model::TriangleMesh mesh;
  const int n = static_cast<int>(polygon.size());
  for (double w : {w0, w1}) {
    for (const auto& [u, v] : polygon) {
      Vector3d p;
      p[axes[0]] = u;
      p[axes[1]] = v;
      p[axes[2]] = w;
      mesh.vertices.push_back(p);
    }
  }
  for (const auto& t : triangles) {
    mesh.triangles.push_back({t[0], t[2], t[1]});              // the w0 cap
    mesh.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // the w1 cap
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.push_back({i, j, n + j});
    mesh.triangles.push_back({i, n + j, n + i});
  }
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    volume += mesh.vertices[static_cast<std::size_t>(t[0])].dot(
        mesh.vertices[static_cast<std::size_t>(t[1])].cross(
            mesh.vertices[static_cast<std::size_t>(t[2])]));
  }
  if (volume < 0.0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

TEST(FingertipTouchTest, ASphereClosingOnABoxFaceRestsOneRadiusFromIt) {
  model::TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-0.03, -0.02, 0.0), Vector3d(0.03, 0.02, 0.03));
  const ObjectGeometry g(mesh);
  // Closing along +x onto the face x = -0.03 from 50 mm out: the centre stops at x = -0.04
  // (r = 10 mm), having travelled 40 mm; the contact on the face, the normal -x.
  const std::optional<FingertipTouch> t =
      TouchFingertip(g, Vector3d(-0.08, 0.005, 0.012), Vector3d::UnitX(), 0.01, 0.1);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->centre_O_m.x(), -0.04, 2e-6);
  EXPECT_NEAR(t->travel_m, 0.04, 2e-6);
  EXPECT_NEAR((t->contact_O_m - Vector3d(-0.03, 0.005, 0.012)).norm(), 0.0, 2e-6);
  EXPECT_NEAR((t->normal_out_O - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-6);
  // Closing obliquely (30 deg off the face normal) the centre still stops one radius out.
  const Vector3d d(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6), 0.0);
  const std::optional<FingertipTouch> o =
      TouchFingertip(g, Vector3d(-0.08, -0.01, 0.012), d, 0.01, 0.1);
  ASSERT_TRUE(o.has_value());
  EXPECT_NEAR(o->centre_O_m.x(), -0.04, 2e-6);
  EXPECT_NEAR(o->travel_m, 0.04 / std::cos(std::numbers::pi / 6), 2e-6);
  // Past an edge the sphere rests on the edge: the normal points from the edge to the centre.
  const std::optional<FingertipTouch> e =
      TouchFingertip(g, Vector3d(-0.08, 0.025, 0.012), Vector3d::UnitX(), 0.01, 0.1);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->contact_O_m.y(), 0.02, 1e-6);
  EXPECT_NEAR(e->contact_O_m.x(), -0.03, 1e-6);
  EXPECT_NEAR((e->centre_O_m - e->contact_O_m).norm(), 0.01, 2e-6);
  EXPECT_NEAR(e->centre_O_m.x(), -0.03 - std::sqrt(0.01 * 0.01 - 0.005 * 0.005), 2e-6);
}

TEST(FingertipTouchTest, NoRestWhenBlockedAtTheStartInsideOrOutOfTravel) {
  model::TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-0.03, -0.02, 0.0), Vector3d(0.03, 0.02, 0.03));
  const ObjectGeometry g(mesh);
  // Starting 5 mm from the face with a 10 mm sphere: it starts in contact.
  EXPECT_FALSE(TouchFingertip(g, Vector3d(-0.035, 0, 0.012), Vector3d::UnitX(), 0.01, 0.1));
  // Starting inside.
  EXPECT_FALSE(TouchFingertip(g, Vector3d(0, 0, 0.012), Vector3d::UnitX(), 0.01, 0.1));
  // 39 mm of travel where 40 mm are needed; moving away; passing beside the box.
  EXPECT_FALSE(TouchFingertip(g, Vector3d(-0.08, 0, 0.012), Vector3d::UnitX(), 0.01, 0.039));
  EXPECT_FALSE(TouchFingertip(g, Vector3d(-0.08, 0, 0.012), -Vector3d::UnitX(), 0.01, 0.5));
  EXPECT_FALSE(TouchFingertip(g, Vector3d(-0.08, 0.05, 0.012), Vector3d::UnitX(), 0.01, 0.5));
  EXPECT_THROW(TouchFingertip(g, Vector3d(-0.08, 0, 0), Vector3d(2, 0, 0), 0.01, 0.1),
               std::invalid_argument);
  EXPECT_THROW(TouchFingertip(g, Vector3d(-0.08, 0, 0), Vector3d::UnitX(), 0.0, 0.1),
               std::invalid_argument);
  EXPECT_THROW(TouchFingertip(g, Vector3d(NAN, 0, 0), Vector3d::UnitX(), 0.01, 0.1),
               std::invalid_argument);
}

TEST(CentreOfMassChordTest, BoxChordsAreItsSidesWithTheFaceNormals) {
  model::TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-0.03, -0.02, 0.0), Vector3d(0.03, 0.02, 0.03));
  const ObjectGeometry g(mesh);
  CentreOfMassChordQuery q;
  q.sphere_radius_m = 0.009;
  q.height_offsets_m = {0.0};
  q.lateral_offsets_m = {0.0};
  const std::vector<GraspLine> chords = FindCentreOfMassChords(g, Vector3d(0, 0, 0.015), q);
  // 12 directions. 0 deg: the 60 mm side, the face normals along it. 15 deg: the spheres rest
  // on the x faces with their centres on the line, 9 mm out (x = +-39 mm, y = +-39 tan 15 deg),
  // so the contacts are (+-30, +-10.45) mm, 63.5 mm apart at 19.2 deg to the normals, inside
  // the 0.35 rad cone; 165 deg its mirror. 90 deg: the 40 mm side. 75 and 105 deg: the contacts
  // (+-7.77, +-20) mm are at 21.2 deg to the y normals, outside the cone. 30 and 150 deg end on
  // the box's vertical edges, where the sphere's normal points from the edge to its centre.
  ASSERT_EQ(chords.size(), 6u);
  const double y15 = 0.039 * std::tan(std::numbers::pi / 12);
  // Within the 1 um the sphere tracing stops short of touching.
  EXPECT_NEAR(chords[1].width_m, std::hypot(0.06, 2 * y15), 3e-6);
  EXPECT_NEAR(chords[1].cone_angle_rad, std::atan2(2 * y15, 0.06), 3e-5);
  EXPECT_NEAR(chords[0].width_m, 0.060, 1e-6);
  EXPECT_NEAR((chords[0].entry_normal_O - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((chords[0].exit_normal_O - Vector3d(1, 0, 0)).norm(), 0.0, 1e-6);
  bool side40 = false;
  for (const GraspLine& l : chords) {
    side40 = side40 || std::abs(l.width_m - 0.040) < 1e-6;
    EXPECT_LE(l.cone_angle_rad, q.max_cone_angle_rad + 1e-12);
    // The rest contacts lie on the box surface: one coordinate at a face.
    for (const Vector3d& p : {l.entry_O_m, l.exit_O_m}) {
      const double face = std::min(std::abs(std::abs(p.x()) - 0.03), std::abs(std::abs(p.y()) - 0.02));
      EXPECT_LT(face, 1e-6) << p.transpose();
    }
  }
  EXPECT_TRUE(side40);
  // A centre of mass outside the object (and the offsets with it): no chord.
  EXPECT_TRUE(FindCentreOfMassChords(g, Vector3d(0, 0, 0.05), q).empty());
  q.directions = 0;
  EXPECT_THROW(FindCentreOfMassChords(g, Vector3d(0, 0, 0.015), q), std::invalid_argument);
}

TEST(CentreOfMassChordTest, TheChordCrossesThePartThatHoldsThePointNotTheWholeLine) {
  // Two blocks 10 mm apart on one line: a fingertip closing along x onto the first block's
  // +x face would start (5 mm beyond its 9 mm radius) inside the second, so no chord runs along
  // x, and none spans the 100 mm from the first block's far face to the second's.
  model::TriangleMesh mesh;
  AddBox(&mesh, Vector3d(-0.03, -0.02, 0.0), Vector3d(0.03, 0.02, 0.03));
  AddBox(&mesh, Vector3d(0.04, -0.02, 0.0), Vector3d(0.07, 0.02, 0.03));
  const ObjectGeometry g(mesh);
  CentreOfMassChordQuery q;
  q.sphere_radius_m = 0.009;
  q.height_offsets_m = {0.0};
  q.lateral_offsets_m = {0.0};
  q.max_width_m = 0.2;
  std::vector<GraspLine> chords = FindCentreOfMassChords(g, Vector3d(0, 0, 0.015), q);
  // Left: 90 deg across the first block's 40 mm (75 and 105 deg leave the cone, as on one box).
  ASSERT_EQ(chords.size(), 1u);
  EXPECT_NEAR(chords[0].width_m, 0.040, 1e-6);
  EXPECT_NEAR(std::abs(chords[0].direction_O.y()), 1.0, 1e-9);
  // With 30 mm between the blocks the sphere closes onto the first block's face along x: 60 mm,
  // the first block's side, not the line's 110 mm through both.
  model::TriangleMesh apart;
  AddBox(&apart, Vector3d(-0.03, -0.02, 0.0), Vector3d(0.03, 0.02, 0.03));
  AddBox(&apart, Vector3d(0.06, -0.02, 0.0), Vector3d(0.08, 0.02, 0.03));
  const ObjectGeometry ga(apart);
  q.max_width_m = 0.2;
  chords = FindCentreOfMassChords(ga, Vector3d(0, 0, 0.015), q);
  ASSERT_FALSE(chords.empty());
  EXPECT_NEAR(chords[0].width_m, 0.060, 1e-6);
}

// An L standing on the table: a slab 150 mm long (x), 40 mm deep (y), 35 mm high, and at its
// +x end a post 20 mm thick rising to 60 mm. The centroid axis lies in the slab; at 0.65 and
// 0.8 of the height (39 and 48 mm) it passes above the slab, where a level line along x meets
// only the post, beside the axis. The width across the centre is the slab's 40 mm depth (the
// line along y at 30 mm), not the post's 20 mm thickness (the finger form before this change).
TEST(CentreOfMassChordTest, FingerFormWidthIsAcrossTheAxisNotAPartBesideIt) {
  const std::vector<std::pair<double, double>> l_xz{{-0.075, 0.0}, {0.055, 0.0},   {0.075, 0.0},
                                                    {0.075, 0.060}, {0.055, 0.060}, {0.055, 0.035},
                                                    {-0.075, 0.035}};
  const std::vector<std::array<int, 3>> tris{{0, 1, 5}, {0, 5, 6}, {1, 2, 5}, {2, 3, 5}, {3, 4, 5}};
  model::TriangleMesh mesh = Extrude(l_xz, tris, -0.020, 0.020, {0, 2, 1});
  ASSERT_TRUE(model::ValidateMesh(mesh).ok()) << "the L mesh";
  const model::Object object = model::MakeObject("standing-l", mesh, 0.2, 0.0, 0.5);
  const ObjectGeometry g(mesh);
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const FingerFormChoice choice = ChooseFingerForm(hand.hand, object, g, PlanRequest{});
  EXPECT_NEAR(choice.object_width_m, 0.040, 1e-6) << choice.reason;
}

}  // namespace
}  // namespace vsg::planner
