#include "planner/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "tests/planner/revolve_mesh.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

model::TriangleMesh Transformed(model::TriangleMesh mesh, const Isometry3d& X) {
  for (Vector3d& v : mesh.vertices) v = X * v;
  return mesh;
}

Isometry3d SomePose() {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()) *
                Eigen::AngleAxisd(-0.4, Vector3d(0.3, -1, 0.2).normalized()))
                   .toRotationMatrix();
  X.translation() = Vector3d(0.12, -0.05, 0.31);
  return X;
}

double AngleDeg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / kPi;
}

// Angle between two lines (directions up to sign) [deg].
double LineAngleDeg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180.0 / kPi;
}

// Exact first hit of a ray on an axis-aligned box centred at the origin (slab method), with the
// outward normal of the face hit. Returns false on a miss.
bool RayBox(const Vector3d& o, const Vector3d& d, const Vector3d& half, double* t_hit,
            Vector3d* normal) {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > half[k]) return false;
      continue;
    }
    double t1 = (-half[k] - o[k]) / d[k], t2 = (half[k] - o[k]) / d[k];
    double s = -1.0;
    if (t1 > t2) {
      std::swap(t1, t2);
      s = 1.0;
    }
    if (t1 > t_near) {
      t_near = t1;
      axis = k;
      sign = s;
    }
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_near < 0.0 || axis < 0) return false;
  *t_hit = t_near;
  *normal = Vector3d::Zero();
  (*normal)[axis] = sign;
  return true;
}

std::filesystem::path YcbDir() {
  const char* dir = std::getenv("VSG_YCB_DIR");
  if (dir == nullptr || !std::filesystem::is_directory(dir)) return {};
  return dir;
}

std::vector<std::filesystem::path> YcbMeshes() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(YcbDir())) {
    if (entry.path().extension() == ".ply") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// ---------------------------------------------------------------------------------------------
// Primitive fits

TEST(ObjectGeometryTest, FitRecoversBuiltinCylinder) {
  // The glue stick, posed arbitrarily: the fit must find it in the object frame.
  const double r = 0.015, h = 0.100;
  const Isometry3d X = SomePose();
  const ObjectGeometry g(Transformed(datasets::MakeCylinderMesh(r, h), X));
  const PrimitiveFit& fit = g.primitive_fit();
  ASSERT_TRUE(fit.best.has_value());
  EXPECT_EQ(DescribeFit(fit), "cylinder");
  const PrimitiveCandidate& c = *fit.best;
  EXPECT_NEAR(c.primitive.radius_m, r, 1e-4);
  EXPECT_NEAR(c.primitive.height_m, h, 1e-4);
  const Vector3d axis = c.X_OP.linear().col(2);
  EXPECT_LT(LineAngleDeg(axis, X.linear().col(2)), 0.5);
  EXPECT_LT((c.X_OP.translation() - X.translation()).norm(), 1e-4);
  // The vertices lie on the cylinder: radius and height are exact, the residual is the facets'
  // sagitta (well below 1 % of r).
  EXPECT_NEAR(c.primitive.radius_m, r, 1e-9);
  EXPECT_NEAR(c.primitive.height_m, h, 1e-9);
  EXPECT_LT(c.normalized_residual, 0.01);
  // The other kinds fit clearly worse.
  ASSERT_EQ(fit.candidates.size(), 3u);
  EXPECT_GT(fit.candidates[1].normalized_residual, 5 * c.normalized_residual);
}

TEST(ObjectGeometryTest, FitRecoversBox) {
  const Vector3d size(0.05, 0.04, 0.09);
  const Isometry3d X = SomePose();
  const ObjectGeometry g(Transformed(datasets::MakeBoxMesh(size), X));
  const PrimitiveFit& fit = g.primitive_fit();
  ASSERT_TRUE(fit.best.has_value());
  EXPECT_EQ(DescribeFit(fit), "box");
  const PrimitiveCandidate& c = *fit.best;
  // Sizes come sorted, longest first; the mesh is exact, so is the fit.
  EXPECT_NEAR(c.primitive.box_size_m.x(), 0.09, 1e-9);
  EXPECT_NEAR(c.primitive.box_size_m.y(), 0.05, 1e-9);
  EXPECT_NEAR(c.primitive.box_size_m.z(), 0.04, 1e-9);
  EXPECT_LT(c.rms_distance_m, 1e-9);
  EXPECT_LT((c.X_OP.translation() - X.translation()).norm(), 1e-9);
  EXPECT_LT(LineAngleDeg(c.X_OP.linear().col(0), X.linear().col(2)), 1e-6);  // the 90 mm side
  EXPECT_LT(LineAngleDeg(c.X_OP.linear().col(2), X.linear().col(1)), 1e-6);  // the 40 mm side
}

TEST(ObjectGeometryTest, FitRecoversSphere) {
  const double r = 0.030;
  const Isometry3d X = SomePose();
  const ObjectGeometry g(Transformed(datasets::MakeSphereMesh(r), X));
  const PrimitiveFit& fit = g.primitive_fit();
  ASSERT_TRUE(fit.best.has_value());
  EXPECT_EQ(DescribeFit(fit), "sphere");
  EXPECT_NEAR(fit.best->primitive.radius_m, r, 1e-9);  // the vertices lie on the sphere
  EXPECT_LT((fit.best->X_OP.translation() - X.translation()).norm(), 1e-9);
  EXPECT_LT(fit.best->normalized_residual, 0.01);
}

TEST(ObjectGeometryTest, ThresholdDecidesNone) {
  GeometryConfig config;
  config.max_primitive_residual = 0.0;  // nothing tessellated fits exactly enough
  const ObjectGeometry g(datasets::MakeCylinderMesh(0.015, 0.1), config);
  EXPECT_FALSE(g.primitive_fit().best.has_value());
  EXPECT_EQ(DescribeFit(g.primitive_fit()), "none");
  EXPECT_EQ(g.primitive_fit().candidates.front().primitive.kind, model::Primitive::Kind::kCylinder);
}

TEST(ObjectGeometryTest, YcbBananaAndDrillHaveNoPrimitive) {
  if (YcbDir().empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  for (const char* name : {"011_banana.ply", "035_power_drill.ply"}) {
    const auto loaded = datasets::LoadObject((YcbDir() / name).string());
    const ObjectGeometry g(loaded.object.mesh);
    const PrimitiveFit& fit = g.primitive_fit();
    ASSERT_FALSE(fit.candidates.empty()) << name;
    EXPECT_EQ(DescribeFit(fit), "none") << name;
    EXPECT_GT(fit.candidates.front().normalized_residual, g.config().max_primitive_residual)
        << name;
  }
}

// ---------------------------------------------------------------------------------------------
// Principal axes, bounding box, ρ

TEST(ObjectGeometryTest, PrincipalAxesOfBox) {
  const Vector3d size(0.05, 0.04, 0.09);
  const Isometry3d X = SomePose();
  const ObjectGeometry g(Transformed(datasets::MakeBoxMesh(size), X));
  const PrincipalAxes& a = g.principal_axes();
  EXPECT_NEAR(a.volume_m3, size.prod(), 1e-15);
  EXPECT_LT((a.p_OCm_m - X.translation()).norm(), 1e-12);
  // I/ρ = V (b² + c²)/12 about each axis; the least moment is about the longest side (z).
  const double V = size.prod();
  EXPECT_NEAR(a.moments_per_density_m5[0], V * (0.05 * 0.05 + 0.04 * 0.04) / 12, 1e-16);
  EXPECT_NEAR(a.moments_per_density_m5[2], V * (0.05 * 0.05 + 0.09 * 0.09) / 12, 1e-16);
  EXPECT_LT(LineAngleDeg(a.R_OA.col(0), X.linear().col(2)), 1e-6);
  EXPECT_NEAR(a.R_OA.determinant(), 1.0, 1e-12);
}

TEST(ObjectGeometryTest, OrientedBoxOfRotatedBoxIsItsSize) {
  const Vector3d size(0.05, 0.04, 0.09);
  const Isometry3d X = SomePose();
  const ObjectGeometry g(Transformed(datasets::MakeBoxMesh(size), X));
  const OrientedBox& b = g.oriented_box();
  EXPECT_NEAR(b.size_m.x(), 0.09, 1e-9);
  EXPECT_NEAR(b.size_m.y(), 0.05, 1e-9);
  EXPECT_NEAR(b.size_m.z(), 0.04, 1e-9);
  EXPECT_LT((b.X_OB.translation() - X.translation()).norm(), 1e-9);
  EXPECT_NEAR(b.X_OB.linear().determinant(), 1.0, 1e-12);
}

TEST(ObjectGeometryTest, OrientedBoxOfRotatedCubeFromCgal) {
  // A cube's inertia is isotropic: the principal axes say nothing and the box must come from
  // CGAL's optimiser. Its axis-aligned box in the cube's rotated frame would be far larger.
  const double a = 0.06;
  const Isometry3d X = SomePose();
  const ObjectGeometry g(Transformed(datasets::MakeBoxMesh(Vector3d::Constant(a)), X));
  const OrientedBox& b = g.oriented_box();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.size_m[k], a, 1e-5 * a) << k;
  EXPECT_LT((b.X_OB.translation() - X.translation()).norm(), 1e-5 * a);
  const Vector3d aabb = g.max_corner_m() - g.min_corner_m();
  EXPECT_GT(aabb.prod(), 1.5 * a * a * a);
}

TEST(ObjectGeometryTest, TorqueScaleOfBoxIsHalfDiagonal) {
  const Vector3d size(0.05, 0.04, 0.09);
  const ObjectGeometry g(Transformed(datasets::MakeBoxMesh(size), SomePose()));
  EXPECT_NEAR(g.torque_scale_m(), 0.5 * size.norm(), 1e-12);
  const ObjectGeometry s(datasets::MakeSphereMesh(0.03));
  EXPECT_NEAR(s.torque_scale_m(), 0.03, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Ray casting, closest points, cross-sections

TEST(ObjectGeometryTest, RaysOnBoxMatchClosedForm) {
  const Vector3d size(0.05, 0.04, 0.09), half = 0.5 * size;
  const ObjectGeometry g(datasets::MakeBoxMesh(size));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d o = 0.2 * Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Vector3d target(u(rng) * 0.04, u(rng) * 0.04, u(rng) * 0.06);
    const Vector3d d = (target - o).normalized();
    double t = 0.0;
    Vector3d n;
    const bool expect_hit = RayBox(o, d, half, &t, &n);
    const auto hit = g.CastRay(o, d);
    ASSERT_EQ(hit.has_value(), expect_hit) << i;
    if (!expect_hit) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_NEAR(hit->distance_m, t, 1e-9);
    EXPECT_LT((hit->p_O_m - (o + t * d)).norm(), 1e-9);
    EXPECT_LT((hit->normal_O - n).norm(), 1e-9);
    EXPECT_TRUE(hit->entering);
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 50);
  // From inside the first hit is an exit, with the normal still pointing out.
  const auto exit = g.CastRay(Vector3d::Zero(), Vector3d::UnitX());
  ASSERT_TRUE(exit.has_value());
  EXPECT_NEAR(exit->distance_m, half.x(), 1e-12);
  EXPECT_LT((exit->normal_O - Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_FALSE(exit->entering);
  // A limited ray stops short.
  EXPECT_FALSE(g.CastRay(Vector3d(0.1, 0, 0), -Vector3d::UnitX(), 0.07).has_value());
  EXPECT_TRUE(g.CastRay(Vector3d(0.1, 0, 0), -Vector3d::UnitX(), 0.08).has_value());
}

TEST(ObjectGeometryTest, RaysOnCylinderMatchClosedForm) {
  const double r = 0.015, h = 0.1;
  const model::TriangleMesh mesh = datasets::MakeCylinderMesh(r, h);
  int rim = 0;  // the mesh is a prism over a regular N-gon inscribed in the circle
  for (const Vector3d& v : mesh.vertices) {
    if (std::abs(v.z() - 0.5 * h) < 1e-12 && std::abs(std::hypot(v.x(), v.y()) - r) < 1e-12) ++rim;
  }
  ASSERT_GE(rim, 16);
  const double half_step = kPi / rim;
  const double sagitta = r * (1.0 - std::cos(half_step));
  const ObjectGeometry g(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    // Side: horizontal rays aimed at the axis hit the N-gon face within the sagitta of the
    // circle, with the face normal within half a step of the radial direction.
    const double phi = kPi * u(rng), z = 0.045 * u(rng);
    const Vector3d radial(std::cos(phi), std::sin(phi), 0.0);
    const Vector3d o = 0.1 * radial + Vector3d(0, 0, z);
    const auto side = g.CastRay(o, -radial);
    ASSERT_TRUE(side.has_value());
    EXPECT_GE(side->distance_m, 0.1 - r - 1e-12);
    EXPECT_LE(side->distance_m, 0.1 - r + sagitta + 1e-12);
    EXPECT_NEAR(side->p_O_m.z(), z, 1e-12);
    EXPECT_LE(AngleDeg(side->normal_O, radial), half_step * 180.0 / kPi + 1e-9);
    // Caps are flat: exact inside the inscribed polygon's incircle.
    const double rho = r * std::cos(half_step) * 0.999 * std::sqrt(0.5 * (u(rng) + 1.0));
    const Vector3d p_cap(rho * std::cos(phi), rho * std::sin(phi), 0.5 * h);
    const Vector3d d = (p_cap - Vector3d(0.02 * u(rng), 0.02 * u(rng), 0.2)).normalized();
    const Vector3d start = p_cap - 0.15 * d;
    const auto cap = g.CastRay(start, d);
    ASSERT_TRUE(cap.has_value());
    EXPECT_LT((cap->p_O_m - p_cap).norm(), 1e-9);
    EXPECT_NEAR(cap->distance_m, 0.15, 1e-9);
    EXPECT_LT((cap->normal_O - Vector3d::UnitZ()).norm(), 1e-9);
  }
}

TEST(ObjectGeometryTest, ClosestPointOnSphere) {
  const double r = 0.03;
  const Vector3d c(0.01, -0.02, 0.05);
  const model::TriangleMesh mesh =
      Transformed(datasets::MakeSphereMesh(r), Isometry3d(Eigen::Translation3d(c)));
  // The vertices lie on the sphere, so the polyhedron lies in the shell between r − depth and
  // r, depth being the deepest facet point (at the centroid of these near-equilateral facets),
  // and a facet's normal is within alpha of the radial directions over it. A query at radius a
  // then has its nearest point within depth + |a − r| alpha of the radial projection c + r·dir,
  // its distance within depth of |a − r|.
  double depth = 0.0, alpha = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vector3d g = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    depth = std::max(depth, r - (g - c).norm());
    for (int k = 0; k < 3; ++k) alpha = std::max(alpha, AngleDeg(mesh.vertices[t[k]] - c, g - c));
  }
  alpha *= kPi / 180.0;
  ASSERT_LT(depth, 1e-4);
  ASSERT_LT(alpha, 0.1);
  const ObjectGeometry g(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Vector3d dir = Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double a = std::max(0.005, r + 0.05 * u(rng));  // 5 mm from the centre to 80 mm
    const Vector3d p = c + a * dir;
    const ClosestPoint cp = g.FindClosestPoint(p);
    const double point_tol = 1.01 * (depth + std::abs(a - r) * alpha) + 1e-12;
    EXPECT_LT((cp.p_O_m - (c + r * dir)).norm(), point_tol) << i;
    EXPECT_NEAR(cp.signed_distance_m, a - r, 1.01 * depth) << i;
    EXPECT_NEAR(cp.distance_m, std::abs(cp.signed_distance_m), 1e-15);
    EXPECT_LT(AngleDeg(cp.normal_O, dir) * kPi / 180.0, 1.01 * alpha + point_tol / r) << i;
    if (a < r - depth) {
      EXPECT_TRUE(g.Contains(p)) << i;
    }
    if (a > r) {
      EXPECT_FALSE(g.Contains(p)) << i;
    }
  }
}

// Contains() answers from its grid of classified cells where it can; the exact answer is the
// sign of FindClosestPoint's signed distance. The two must agree at every point: uniformly over
// the bounding box and beyond it, and within 6 mm of the surface where the cells the surface
// passes near fall back to the exact query. Each point is asked twice (the first classifies its
// cell, the second reads it), the second sweep in reverse order.
void ExpectContainsMatchesSignedDistance(const ObjectGeometry& g, const std::string& name) {
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> u(0.0, 1.0), v(-1.0, 1.0);
  const Vector3d lo = g.min_corner_m(), hi = g.max_corner_m(), size = hi - lo;
  std::vector<Vector3d> points;
  for (int i = 0; i < 20000; ++i) {
    const Vector3d t(u(rng), u(rng), u(rng));
    points.push_back(lo - 0.1 * size + 1.2 * size.cwiseProduct(t));
  }
  const model::TriangleMesh& mesh = g.mesh();
  std::uniform_int_distribution<std::size_t> pick(0, mesh.vertices.size() - 1);
  for (int i = 0; i < 20000; ++i) {
    points.push_back(mesh.vertices[pick(rng)] + 0.006 * Vector3d(v(rng), v(rng), v(rng)));
  }
  int inside = 0, mismatches = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vector3d& p = points[pass == 0 ? k : points.size() - 1 - k];
      const bool exact = g.FindClosestPoint(p).signed_distance_m < 0.0;
      if (g.Contains(p) != exact && ++mismatches <= 5) {
        ADD_FAILURE() << name << ": Contains(" << p.transpose() << ") != " << exact << " (pass "
                      << pass << ")";
      }
      if (pass == 0 && exact) ++inside;
    }
  }
  EXPECT_EQ(mismatches, 0) << name;
  // Both answers occur often enough for the agreement to mean something.
  EXPECT_GT(inside, 1000) << name;
  EXPECT_LT(inside, 39000) << name;
}

TEST(ObjectGeometryTest, ContainsAgreesWithTheSignedDistanceOnSolidsAndThinWalls) {
  ExpectContainsMatchesSignedDistance(ObjectGeometry(datasets::MakeBoxMesh({0.05, 0.04, 0.09})),
                                      "box");
  ExpectContainsMatchesSignedDistance(ObjectGeometry(datasets::MakeSphereMesh(0.03)), "sphere");
  // A tub whose 1 mm wall is thinner than a grid cell: every cell on the wall is answered by the
  // exact query.
  ExpectContainsMatchesSignedDistance(
      ObjectGeometry(test::Revolve(
          {{0.0, 0.0}, {0.06, 0.0}, {0.06, 0.05}, {0.059, 0.05}, {0.059, 0.003}, {0.0, 0.003}},
          96)),
      "tub");
  // Analytic: the box's interior, away from its faces by more than the rounding.
  const Vector3d half(0.025, 0.02, 0.045);
  const ObjectGeometry box(datasets::MakeBoxMesh(2.0 * half));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> v(-1.5, 1.5);
  for (int i = 0; i < 5000; ++i) {
    const Vector3d p = half.cwiseProduct(Vector3d(v(rng), v(rng), v(rng)));
    const Vector3d margin = half - p.cwiseAbs();
    if (margin.cwiseAbs().minCoeff() < 1e-9) continue;
    EXPECT_EQ(box.Contains(p), margin.minCoeff() > 0.0) << p.transpose();
  }
}

TEST(ObjectGeometryTest, ContainsAgreesWithTheSignedDistanceOnYcbScans) {
  if (YcbDir().empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  // The bottle whose refusal made a million Contains() calls, the thin-walled bowl and mug.
  for (const char* name : {"021_bleach_cleanser.ply", "024_bowl.ply", "025_mug.ply"}) {
    const auto loaded = datasets::LoadObject((YcbDir() / name).string());
    ExpectContainsMatchesSignedDistance(ObjectGeometry(loaded.object.mesh), name);
  }
}

TEST(ObjectGeometryTest, ClosestPointOnBoxFacesEdgesAndCorners) {
  const Vector3d size(0.05, 0.04, 0.09), half = 0.5 * size;
  const ObjectGeometry g(datasets::MakeBoxMesh(size));
  // Face region: the projection; edge and corner regions: the edge point and the corner, with
  // the pseudo-normal (sum of the two / three face normals) pointing out.
  const ClosestPoint face = g.FindClosestPoint(Vector3d(0.1, 0.003, -0.01));
  EXPECT_LT((face.p_O_m - Vector3d(half.x(), 0.003, -0.01)).norm(), 1e-12);
  EXPECT_LT((face.normal_O - Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_NEAR(face.signed_distance_m, 0.1 - half.x(), 1e-12);
  const ClosestPoint edge = g.FindClosestPoint(Vector3d(0.1, 0.1, 0.01));
  EXPECT_LT((edge.p_O_m - Vector3d(half.x(), half.y(), 0.01)).norm(), 1e-12);
  EXPECT_LT((edge.normal_O - Vector3d(1, 1, 0).normalized()).norm(), 1e-12);
  EXPECT_NEAR(edge.signed_distance_m, std::hypot(0.1 - half.x(), 0.1 - half.y()), 1e-12);
  const ClosestPoint corner = g.FindClosestPoint(Vector3d(-0.1, 0.1, 0.1));
  EXPECT_LT((corner.p_O_m - Vector3d(-half.x(), half.y(), half.z())).norm(), 1e-12);
  EXPECT_LT((corner.normal_O - Vector3d(-1, 1, 1).normalized()).norm(), 1e-12);
  const ClosestPoint inside = g.FindClosestPoint(Vector3d(0.02, 0.0, 0.0));
  EXPECT_NEAR(inside.signed_distance_m, -(half.x() - 0.02), 1e-12);
  EXPECT_TRUE(g.Contains(Vector3d(0.02, 0.0, 0.0)));
  EXPECT_FALSE(g.Contains(Vector3d(0.03, 0.0, 0.0)));
}

TEST(ObjectGeometryTest, CrossSectionOfBoxAndCylinder) {
  const Vector3d size(0.05, 0.04, 0.09);
  const ObjectGeometry box(datasets::MakeBoxMesh(size));
  // Horizontal slice, fingers closing along the diagonal (1, 1, 0)/√2: the extent of an a × b
  // rectangle along it is (a + b)/√2; the line through the centre crosses the rectangle's
  // corner-to-corner diagonal only if a = b, here it leaves through the faces.
  const Vector3d u = Vector3d(1, 1, 0).normalized();
  const CrossSection s = box.CalcCrossSection(Vector3d(0, 0, 0.01), u, Vector3d::UnitZ());
  ASSERT_TRUE(s.slice_hit);
  EXPECT_NEAR(s.slice_width_m, (0.05 + 0.04) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.slice_min_m, -s.slice_max_m, 1e-12);
  ASSERT_TRUE(s.line_hit);
  EXPECT_NEAR(s.line_width_m, 0.04 * std::sqrt(2.0), 1e-12);  // leaves through y = ±0.02
  // A line along x off-centre crosses the full length.
  const CrossSection x =
      box.CalcCrossSection(Vector3d(0.3, 0.01, -0.02), Vector3d::UnitX(), Vector3d::UnitZ());
  EXPECT_NEAR(x.line_min_m, -0.3 - 0.025, 1e-12);
  EXPECT_NEAR(x.line_width_m, 0.05, 1e-12);
  // Above the box the slice is empty.
  EXPECT_FALSE(box.CalcCrossSection(Vector3d(0, 0, 0.1), u, Vector3d::UnitZ()).slice_hit);

  const double r = 0.025;
  const ObjectGeometry cyl(datasets::MakeCylinderMesh(r, 0.2));
  const double phi = 0.3;
  const Vector3d dir(std::cos(phi), std::sin(phi), 0.0);
  const CrossSection c = cyl.CalcCrossSection(Vector3d(0.0, 0.0, 0.05), dir, Vector3d::UnitZ());
  // Inscribed N-gon: between 2r cos(π/N) and 2r; N ≥ 2π r / 3 mm.
  const double sagitta = r * (1 - std::cos(kPi / std::ceil(2 * kPi * r / 0.003)));
  EXPECT_LE(c.slice_width_m, 2 * r + 1e-12);
  EXPECT_GE(c.slice_width_m, 2 * (r - sagitta) - 1e-12);
  EXPECT_LE(c.line_width_m, 2 * r + 1e-12);
  EXPECT_GE(c.line_width_m, 2 * (r - sagitta) - 1e-12);
  // Vertical slice through the axis, fingers along z: the height.
  const CrossSection v =
      cyl.CalcCrossSection(Vector3d(0.0, 0.0, 0.0), Vector3d::UnitZ(), Vector3d::UnitY());
  EXPECT_NEAR(v.slice_width_m, 0.2, 1e-12);
  EXPECT_NEAR(v.line_width_m, 0.2, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(ObjectGeometryTest, RejectsOpenMeshWithMessage) {
  model::TriangleMesh mesh = datasets::MakeBoxMesh(Vector3d(0.05, 0.04, 0.09));
  mesh.triangles.pop_back();
  try {
    const ObjectGeometry g(mesh);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("object geometry: ", 0), 0u) << what;
    EXPECT_NE(what.find("3 boundary edges"), std::string::npos) << what;
  }
}

TEST(ObjectGeometryTest, RejectsBadQueriesWithMessages) {
  const ObjectGeometry g(datasets::MakeBoxMesh(Vector3d(0.05, 0.04, 0.09)));
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message([&] { (void)g.CastRay(Vector3d::Zero(), Vector3d::Zero()); }),
            "ObjectGeometry::CastRay: direction_O has zero length, it must be a direction");
  EXPECT_NE(message([&] {
              (void)g.CastRay(Vector3d(NAN, 0, 0), Vector3d::UnitX());
            }).find("origin_O = (nan, 0, 0) must be finite"),
            std::string::npos);
  EXPECT_EQ(message([&] { (void)g.CastRay(Vector3d::Zero(), Vector3d::UnitX(), -1.0); }),
            "ObjectGeometry::CastRay: max_distance_m = -1 must be non-negative");
  EXPECT_EQ(message([&] {
              (void)g.CalcCrossSection(Vector3d::Zero(), Vector3d::UnitX(), Vector3d(1, 0, 1));
            }),
            "ObjectGeometry::CalcCrossSection: u_O and plane_normal_O make 45°, they must be "
            "perpendicular");
  EXPECT_NE(message([&] {
              (void)g.FindClosestPoint(Vector3d(0, INFINITY, 0));
            }).find("FindClosestPoint: p_O"),
            std::string::npos);
  GeometryConfig config;
  config.max_primitive_residual = -0.1;
  EXPECT_EQ(message([&] { ValidateGeometryConfig(config); }),
            "GeometryConfig: max_primitive_residual = -0.1 must be finite and non-negative");
}

// ---------------------------------------------------------------------------------------------
// YCB

TEST(ObjectGeometryTest, YcbMeshesBuildAndRayCast) {
  if (YcbDir().empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  const auto files = YcbMeshes();
  ASSERT_EQ(files.size(), 12u);
  for (const auto& file : files) {
    const auto loaded = datasets::LoadObject(file.string());
    const auto t0 = std::chrono::steady_clock::now();
    const ObjectGeometry g(loaded.object.mesh);
    const auto t1 = std::chrono::steady_clock::now();
    // Rays from a sphere around the object towards its centre: on a closed, outward-oriented
    // surface the first hit from outside always enters, and lies on its triangle's plane.
    const Vector3d centre = 0.5 * (g.min_corner_m() + g.max_corner_m());
    const double R = (g.max_corner_m() - g.min_corner_m()).norm();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int hits = 0;
    constexpr int kRays = 1000;
    for (int i = 0; i < kRays; ++i) {
      const Vector3d o = centre + R * Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Vector3d target =
          g.principal_axes().p_OCm_m + 0.3 * R * Vector3d(u(rng), u(rng), u(rng));
      const auto hit = g.CastRay(o, target - o);
      if (!hit) continue;
      ++hits;
      EXPECT_TRUE(hit->entering) << file.filename() << " ray " << i;
      const auto& t = g.mesh().triangles[static_cast<std::size_t>(hit->triangle)];
      EXPECT_NEAR((hit->p_O_m - g.mesh().vertices[t[0]]).dot(hit->normal_O), 0.0, 1e-12);
      EXPECT_NEAR(g.FindClosestPoint(hit->p_O_m).distance_m, 0.0, 1e-12);
    }
    const auto t2 = std::chrono::steady_clock::now();
    EXPECT_GT(hits, kRays / 10) << file.filename();
    EXPECT_GT(g.torque_scale_m(), 0.0);
    const auto& best = g.primitive_fit().candidates.front();
    std::printf(
        "%-26s %5zu tri  build %6.1f ms  %d rays + closest %6.1f ms  fit %-8s "
        "(best %s residual %.3f)  OBB %.1f x %.1f x %.1f mm  rho %.1f mm\n",
        file.filename().string().c_str(), g.mesh().triangles.size(),
        std::chrono::duration<double, std::milli>(t1 - t0).count(), kRays,
        std::chrono::duration<double, std::milli>(t2 - t1).count(),
        std::string(DescribeFit(g.primitive_fit())).c_str(),
        std::string(model::ToString(best.primitive.kind)).c_str(), best.normalized_residual,
        1e3 * g.oriented_box().size_m.x(), 1e3 * g.oriented_box().size_m.y(),
        1e3 * g.oriented_box().size_m.z(), 1e3 * g.torque_scale_m());
  }
}

TEST(ObjectGeometryTest, YcbBuildAnd1000RaysTimed) {
  if (YcbDir().empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  const auto loaded = datasets::LoadObject((YcbDir() / "006_mustard_bottle.ply").string());
  ASSERT_GE(loaded.object.mesh.triangles.size(), 16000u);
  // Wall and processor time: on a shared machine the wall clock counts other processes too.
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const ObjectGeometry g(loaded.object.mesh);
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d c = g.principal_axes().p_OCm_m;
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vector3d o = c + 0.5 * Vector3d(u(rng), u(rng), u(rng)).normalized();
    hits += g.CastRay(o, c - o).has_value() ? 1 : 0;
  }
  const auto t2 = std::chrono::steady_clock::now();
  const std::clock_t c2 = std::clock();
  EXPECT_GT(hits, 990);  // aimed at the centroid of a convex-ish bottle
  // Measured, not a budget (DESIGN.md: budgets live in benchmarks); printed for the record.
  const auto cpu_ms = [](std::clock_t a, std::clock_t b) {
    return 1e3 * static_cast<double>(b - a) / CLOCKS_PER_SEC;
  };
  std::printf(
      "006_mustard_bottle: %zu triangles, build %.1f ms wall / %.1f ms CPU, 1000 rays "
      "%.2f ms wall / %.2f ms CPU\n",
      g.mesh().triangles.size(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
      cpu_ms(c0, c1), std::chrono::duration<double, std::milli>(t2 - t1).count(), cpu_ms(c1, c2));
}

}  // namespace
}  // namespace vsg::planner
