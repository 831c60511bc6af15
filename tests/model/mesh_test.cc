// Mesh validation, exact mass properties, objects and the primitive generators.

#include "model/mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include "datasets/primitives.h"
#include "model/object.h"

namespace vsg::model {
namespace {

using datasets::MakeBoxMesh;
using datasets::MakeCapsuleMesh;
using datasets::MakeCylinderMesh;
using datasets::MakeSphereMesh;
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Helpers.

// The 12-triangle box (one cell per face).
TriangleMesh CoarseBox(const Eigen::Vector3d& size = Eigen::Vector3d::Constant(0.1)) {
  TriangleMesh m = MakeBoxMesh(size, 2 * size.norm());
  EXPECT_EQ(m.triangles.size(), 12u);
  return m;
}

TriangleMesh Transformed(TriangleMesh m, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  for (auto& v : m.vertices) v = R * v + t;
  return m;
}

TriangleMesh Reversed(TriangleMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

TriangleMesh Join(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const int offset = static_cast<int>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return m;
}

// Corner tetrahedron (0, a e_x, b e_y, c e_z), outward.
TriangleMesh CornerTetrahedron(double a, double b, double c) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {a, 0, 0}, {0, b, 0}, {0, 0, c}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

bool HasDefect(const std::vector<MeshIssue>& list, MeshDefect d) {
  return std::any_of(list.begin(), list.end(), [d](const MeshIssue& i) { return i.defect == d; });
}

std::string MessageOf(const std::vector<MeshIssue>& list, MeshDefect d) {
  for (const auto& i : list) {
    if (i.defect == d) return i.message;
  }
  return "";
}

double RelDiff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

double MatrixRelDiff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / b.norm();
}

Eigen::Vector3d SortedEigenvalues(const Eigen::Matrix3d& I) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  return es.eigenvalues();  // ascending
}

// Vertices on the cylinder's top rim.
int RimCount(const TriangleMesh& m, double radius, double height) {
  int n = 0;
  for (const auto& v : m.vertices) {
    if (std::abs(v.z() - height / 2) < 1e-15 && std::abs(v.head<2>().norm() - radius) < 1e-12) ++n;
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Identifiers.

TEST(MeshDefectTest, IdentifiersAreStableAndDistinct) {
  const std::vector<std::pair<MeshDefect, std::string>> expected{
      {MeshDefect::kEmpty, "empty"},
      {MeshDefect::kNonFiniteVertex, "non_finite_vertex"},
      {MeshDefect::kBadIndex, "bad_index"},
      {MeshDefect::kDegenerateTriangle, "degenerate_triangle"},
      {MeshDefect::kOpen, "open"},
      {MeshDefect::kNonManifoldEdge, "non_manifold_edge"},
      {MeshDefect::kInconsistentOrientation, "inconsistent_orientation"},
      {MeshDefect::kMultipleShells, "multiple_shells"},
      {MeshDefect::kNonPositiveVolume, "non_positive_volume"},
      {MeshDefect::kImplausibleSize, "implausible_size"}};
  for (const auto& [d, s] : expected) EXPECT_EQ(ToString(d), s);
}

TEST(PrimitiveKindTest, Names) {
  EXPECT_EQ(ToString(Primitive::Kind::kCylinder), "cylinder");
  EXPECT_EQ(ToString(Primitive::Kind::kBox), "box");
  EXPECT_EQ(ToString(Primitive::Kind::kSphere), "sphere");
  EXPECT_EQ(ToString(Primitive::Kind::kCapsule), "capsule");
}

// ---------------------------------------------------------------------------------------------
// Validation: one mesh per rule.

TEST(ValidateMeshTest, ClosedBoxIsValidWithEulerCharacteristicTwo) {
  const MeshReport r = ValidateMesh(MakeBoxMesh({0.1, 0.06, 0.04}));
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.num_vertices - r.num_edges + r.num_triangles, 2);
  EXPECT_EQ(2 * r.num_edges, 3 * r.num_triangles);
  EXPECT_EQ(r.shells, 1);
  EXPECT_NEAR(r.signed_volume_m3, 0.1 * 0.06 * 0.04, 1e-15);
  EXPECT_NEAR(r.surface_area_m2, 2 * (0.1 * 0.06 + 0.06 * 0.04 + 0.04 * 0.1), 1e-14);
  EXPECT_TRUE(r.min_corner_m.isApprox(Eigen::Vector3d(-0.05, -0.03, -0.02), 1e-15));
  EXPECT_TRUE(r.max_corner_m.isApprox(Eigen::Vector3d(0.05, 0.03, 0.02), 1e-15));
}

TEST(ValidateMeshTest, Empty) {
  const MeshReport r = ValidateMesh(TriangleMesh{});
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].defect, MeshDefect::kEmpty);
  EXPECT_EQ(r.issues[0].message,
            "the mesh is empty (0 vertices, 0 triangles): an object needs a closed surface");
  TriangleMesh only_vertices;
  only_vertices.vertices = {{0, 0, 0}};
  EXPECT_TRUE(HasDefect(ValidateMesh(only_vertices).issues, MeshDefect::kEmpty));
}

TEST(ValidateMeshTest, OpenBoxWithAFaceRemoved) {
  TriangleMesh m = CoarseBox();
  m.triangles.pop_back();
  const MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.boundary_edges, 3);
  ASSERT_TRUE(HasDefect(r.issues, MeshDefect::kOpen));
  EXPECT_EQ(MessageOf(r.issues, MeshDefect::kOpen),
            "3 boundary edges: the surface must be closed (every edge shared by exactly two "
            "triangles)");
  // The volume of an open surface means nothing, so it is not judged.
  EXPECT_FALSE(HasDefect(r.issues, MeshDefect::kNonPositiveVolume));
}

TEST(ValidateMeshTest, NonManifoldEdge) {
  TriangleMesh m = CoarseBox();
  const auto t = m.triangles[0];
  m.vertices.push_back(Eigen::Vector3d(0.3, 0.3, 0.3));
  m.triangles.push_back({t[0], t[1], static_cast<int>(m.vertices.size()) - 1});  // a fin
  const MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_EQ(r.boundary_edges, 2);
  const std::string msg = MessageOf(r.issues, MeshDefect::kNonManifoldEdge);
  EXPECT_NE(msg.find("1 non-manifold edge (first: vertices "), std::string::npos) << msg;
  EXPECT_NE(msg.find("shared by 3 triangles): an edge may join at most two triangles"),
            std::string::npos)
      << msg;
}

TEST(ValidateMeshTest, OneFlippedFace) {
  TriangleMesh m = CoarseBox();
  std::swap(m.triangles[4][1], m.triangles[4][2]);
  const MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.inconsistent_edges, 3);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(MessageOf(r.issues, MeshDefect::kInconsistentOrientation),
            "3 edges are traversed in the same direction by both triangles on them: "
            "neighbouring triangles must be oriented consistently (counter-clockwise seen from "
            "outside)");
  EXPECT_EQ(r.issues.size(), 1u);
}

TEST(ValidateMeshTest, NonFiniteVertex) {
  TriangleMesh m = CoarseBox();
  m.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
  m.vertices[5].z() = std::numeric_limits<double>::infinity();
  const MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.non_finite_vertices, 2);
  EXPECT_EQ(MessageOf(r.issues, MeshDefect::kNonFiniteVertex),
            "2 vertices have a NaN or infinite coordinate (first: vertex 3): every coordinate "
            "must be a finite number");
  EXPECT_FALSE(HasDefect(r.issues, MeshDefect::kImplausibleSize));
  EXPECT_FALSE(HasDefect(r.issues, MeshDefect::kNonPositiveVolume));
}

TEST(ValidateMeshTest, BadIndex) {
  TriangleMesh m = CoarseBox();
  m.triangles[2] = {0, 99, 1};
  m.triangles[7] = {4, 4, 5};
  const MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.bad_index_triangles, 2);
  EXPECT_EQ(MessageOf(r.issues, MeshDefect::kBadIndex),
            "2 triangles have an out-of-range or repeated vertex index (first: triangle 2 = "
            "(0, 99, 1) with 8 vertices): indices must be distinct and in [0, vertices)");
}

// A tetrahedron whose edge 0-1 is split by its midpoint on one side, with the needle (0, 1, m)
// closing the crack: closed, manifold and oriented, but one triangle has zero area.
TriangleMesh TetrahedronWithNeedle() {
  TriangleMesh m = CornerTetrahedron(0.05, 0.05, 0.05);
  m.vertices.push_back(0.5 * (m.vertices[0] + m.vertices[1]));
  m.triangles[1] = {0, 4, 3};
  m.triangles.push_back({4, 1, 3});
  m.triangles.push_back({0, 1, 4});
  return m;
}

TEST(ValidateMeshTest, DegenerateTriangleIsAWarning) {
  const MeshReport r = ValidateMesh(TetrahedronWithNeedle());
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.degenerate_triangles, 1);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(MessageOf(r.warnings, MeshDefect::kDegenerateTriangle),
            "1 degenerate triangle (zero or near-zero area; first: triangle 5): they enclose "
            "nothing but have no normal; contact code must skip them");
  EXPECT_NEAR(r.signed_volume_m3, std::pow(0.05, 3) / 6, 1e-18);
}

TEST(ValidateMeshTest, IsDegenerateTriangle) {
  const Eigen::Vector3d a(0, 0, 0), b(0.01, 0, 0);
  EXPECT_TRUE(IsDegenerateTriangle(a, b, a));                             // repeated point
  EXPECT_TRUE(IsDegenerateTriangle(a, b, Eigen::Vector3d(0.005, 0, 0)));  // collinear
  EXPECT_TRUE(IsDegenerateTriangle(a, b, Eigen::Vector3d(0.02, 1e-14, 0)));
  EXPECT_FALSE(IsDegenerateTriangle(a, b, Eigen::Vector3d(0.005, 1e-9, 0)));  // thin but sound
  EXPECT_TRUE(IsDegenerateTriangle(a, b, Eigen::Vector3d(NAN, 0, 0)));
}

TEST(ValidateMeshTest, TwoShellsAreAWarning) {
  const TriangleMesh two =
      Join(CoarseBox(), Transformed(CoarseBox(), Eigen::Matrix3d::Identity(), {0.3, 0, 0}));
  const MeshReport r = ValidateMesh(two);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.shells, 2);
  EXPECT_EQ(r.shell_triangles, (std::vector<int>{12, 12}));
  ASSERT_EQ(r.shell_volumes_m3.size(), 2u);
  EXPECT_NEAR(r.shell_volumes_m3[0], 1e-3, 1e-17);
  EXPECT_EQ(MessageOf(r.warnings, MeshDefect::kMultipleShells),
            "2 disjoint shells (12 triangles enclosing 0.001 m³, 12 triangles enclosing 0.001 "
            "m³): they move as one rigid object; split the file if they are separate objects");
}

TEST(ValidateMeshTest, InsideOut) {
  const MeshReport r = ValidateMesh(Reversed(CoarseBox()));
  EXPECT_LT(r.signed_volume_m3, 0.0);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].defect, MeshDefect::kNonPositiveVolume);
  EXPECT_EQ(r.issues[0].message,
            "signed volume -0.001 m³ is negative: the mesh is inside out (triangles clockwise "
            "seen from outside); reverse the vertex order of every triangle");
}

TEST(ValidateMeshTest, ShellsMustFaceTheRightWayForTheirNesting) {
  const TriangleMesh outer = CoarseBox();
  const TriangleMesh inner = CoarseBox(Eigen::Vector3d::Constant(0.04));
  // A hollow box: the cavity faces inward. Valid, two shells.
  const MeshReport hollow = ValidateMesh(Join(outer, Reversed(inner)));
  EXPECT_TRUE(hollow.ok());
  EXPECT_NEAR(hollow.signed_volume_m3, 1e-3 - 6.4e-5, 1e-17);
  // Both outward: the inner volume is counted twice.
  const MeshReport doubled = ValidateMesh(Join(outer, inner));
  EXPECT_EQ(MessageOf(doubled.issues, MeshDefect::kNonPositiveVolume),
            "1 of 2 shells face the wrong way for their nesting (first: 12 triangles enclosing "
            "6.4e-05 m³ inside 1 other shell): a solid's surface must face outward, a cavity's "
            "(inside an odd number of shells) inward");
  // Two separate boxes, one inside out: the total is positive but wrong.
  const TriangleMesh apart =
      Join(CoarseBox({0.1, 0.1, 0.2}),
           Reversed(Transformed(CoarseBox(), Eigen::Matrix3d::Identity(), {0.3, 0, 0})));
  const MeshReport r = ValidateMesh(apart);
  EXPECT_GT(r.signed_volume_m3, 0.0);
  EXPECT_EQ(MessageOf(r.issues, MeshDefect::kNonPositiveVolume),
            "1 of 2 shells face the wrong way for their nesting (first: 12 triangles enclosing "
            "-0.001 m³ inside 0 other shells): a solid's surface must face outward, a cavity's "
            "(inside an odd number of shells) inward");
  // A ball in a hollow box (depth 2) faces outward again.
  const TriangleMesh ball = MakeSphereMesh(0.01, 0.01);
  EXPECT_TRUE(ValidateMesh(Join(Join(outer, Reversed(inner)), ball)).ok());
}

TEST(ValidateMeshTest, FlatClosedSurface) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 1}};
  const MeshReport r = ValidateMesh(m);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(MessageOf(r.issues, MeshDefect::kNonPositiveVolume),
            "signed volume 0 m³: the closed surface encloses no volume (it is flat)");
}

TEST(ValidateMeshTest, MillimetreScaleMesh) {
  const MeshReport r = ValidateMesh(CoarseBox({100, 60, 40}));
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].defect, MeshDefect::kImplausibleSize);
  EXPECT_EQ(r.issues[0].message,
            "largest extent 100 m is above 2 m: the mesh is probably in millimetres, scale by "
            "0.001 (it would be 100 mm)");
}

TEST(ValidateMeshTest, FarTooLargeOrTooSmall) {
  const MeshReport large = ValidateMesh(CoarseBox(Eigen::Vector3d::Constant(5000)));
  EXPECT_EQ(MessageOf(large.issues, MeshDefect::kImplausibleSize),
            "largest extent 5000 m is above 2 m: far too large for a graspable object");
  const MeshReport small = ValidateMesh(CoarseBox(Eigen::Vector3d::Constant(5e-4)));
  EXPECT_EQ(MessageOf(small.issues, MeshDefect::kImplausibleSize),
            "largest extent 0.0005 m is below 0.001 m: far too small for a graspable object "
            "(coordinates must be in metres)");
  // The bounds themselves are plausible.
  EXPECT_TRUE(ValidateMesh(CoarseBox({2.0, 0.1, 0.1})).ok());
  EXPECT_TRUE(ValidateMesh(CoarseBox({1e-3, 1e-3, 1e-3})).ok());
}

TEST(ValidateMeshTest, EveryDefectHasItsOwnMessage) {
  TriangleMesh open = CoarseBox();
  open.triangles.pop_back();
  TriangleMesh fin = CoarseBox();
  fin.vertices.push_back({0.3, 0.3, 0.3});
  fin.triangles.push_back({fin.triangles[0][0], fin.triangles[0][1], 8});
  TriangleMesh flipped = CoarseBox();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  TriangleMesh nan = CoarseBox();
  nan.vertices[0].x() = NAN;
  TriangleMesh bad = CoarseBox();
  bad.triangles[0][0] = -1;
  const std::vector<std::pair<MeshDefect, TriangleMesh>> cases{
      {MeshDefect::kEmpty, TriangleMesh{}},
      {MeshDefect::kNonFiniteVertex, nan},
      {MeshDefect::kBadIndex, bad},
      {MeshDefect::kDegenerateTriangle, TetrahedronWithNeedle()},
      {MeshDefect::kOpen, open},
      {MeshDefect::kNonManifoldEdge, fin},
      {MeshDefect::kInconsistentOrientation, flipped},
      {MeshDefect::kMultipleShells,
       Join(CoarseBox(), Transformed(CoarseBox(), Eigen::Matrix3d::Identity(), {1, 0, 0}))},
      {MeshDefect::kNonPositiveVolume, Reversed(CoarseBox())},
      {MeshDefect::kImplausibleSize, CoarseBox({100, 100, 100})}};
  std::set<std::string> messages;
  for (const auto& [defect, mesh] : cases) {
    const MeshReport r = ValidateMesh(mesh);
    std::vector<MeshIssue> all = r.issues;
    all.insert(all.end(), r.warnings.begin(), r.warnings.end());
    const std::string msg = MessageOf(all, defect);
    EXPECT_FALSE(msg.empty()) << ToString(defect);
    EXPECT_TRUE(messages.insert(msg).second) << msg;
  }
  EXPECT_EQ(messages.size(), cases.size());
}

TEST(ValidateMeshTest, HundredThousandTrianglesIsFast) {
  const TriangleMesh m = MakeSphereMesh(0.1, 0.0016);
  ASSERT_GE(m.triangles.size(), 100000u);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshReport r = ValidateMesh(m);
  const auto t1 = std::chrono::steady_clock::now();
  const MassProperties mp = CalcMassPropertiesFromDensity(m, 1000);
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_TRUE(r.ok());
  EXPECT_GT(mp.volume_m3, 0);
  std::printf("[ timing ] %zu triangles: ValidateMesh %.1f ms, mass properties %.1f ms\n",
              m.triangles.size(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
}

// ---------------------------------------------------------------------------------------------
// Mass properties against closed forms.

TEST(MassPropertiesTest, BoxIsExact) {
  const Eigen::Vector3d s(0.1, 0.06, 0.04);
  const double rho = 700;
  const MassProperties mp = CalcMassPropertiesFromDensity(MakeBoxMesh(s), rho);
  const double m = rho * s.prod();
  EXPECT_LT(RelDiff(mp.volume_m3, s.prod()), 1e-13);
  EXPECT_LT(RelDiff(mp.mass_kg, m), 1e-13);
  EXPECT_LT(mp.p_OCm_m.norm(), 1e-16);
  const Eigen::Matrix3d I = Eigen::Vector3d(m * (s.y() * s.y() + s.z() * s.z()) / 12,
                                            m * (s.x() * s.x() + s.z() * s.z()) / 12,
                                            m * (s.x() * s.x() + s.y() * s.y()) / 12)
                                .asDiagonal();
  EXPECT_LT(MatrixRelDiff(mp.I_Cm_kg_m2, I), 1e-12) << mp.I_Cm_kg_m2;
}

TEST(MassPropertiesTest, CylinderMeshIsExactlyAPolygonalPrism) {
  for (const auto& [r, h, e] : std::vector<std::tuple<double, double, double>>{
           {0.015, 0.1, 0.003}, {0.025, 0.2, 0.003}, {0.04, 0.01, 0.005}}) {
    const TriangleMesh mesh = MakeCylinderMesh(r, h, e);
    const int n = RimCount(mesh, r, h);
    ASSERT_GE(n, 8);
    // Regular n-gon of circumradius r: area A = n r² sin(θ)/2 with θ = 2π/n; polar second
    // moment J = n r⁴ sin θ (2 + cos θ)/12 (sum of the n centre triangles), isotropic in-plane.
    const double th = 2 * kPi / n;
    const double area = n * r * r * std::sin(th) / 2;
    const double polar = n * std::pow(r, 4) * std::sin(th) * (2 + std::cos(th)) / 12;
    const double rho = 1000;
    const double m = rho * area * h;
    const double izz = rho * h * polar;
    const double ixx = rho * (h * polar / 2 + area * h * h * h / 12);
    const MassProperties mp = CalcMassPropertiesFromDensity(mesh, rho);
    EXPECT_LT(RelDiff(mp.volume_m3, area * h), 1e-12);
    EXPECT_LT(RelDiff(mp.mass_kg, m), 1e-12);
    EXPECT_LT(mp.p_OCm_m.norm(), 1e-12 * h);
    EXPECT_LT(RelDiff(mp.I_Cm_kg_m2(2, 2), izz), 1e-12);
    EXPECT_LT(RelDiff(mp.I_Cm_kg_m2(0, 0), ixx), 1e-12);
    EXPECT_LT(RelDiff(mp.I_Cm_kg_m2(1, 1), ixx), 1e-12);
    EXPECT_LT(std::abs(mp.I_Cm_kg_m2(0, 1)) + std::abs(mp.I_Cm_kg_m2(0, 2)) +
                  std::abs(mp.I_Cm_kg_m2(1, 2)),
              1e-12 * izz);
  }
}

TEST(MassPropertiesTest, CylinderMeshConvergesToTheCylinderAtSecondOrder) {
  const double r = 0.02, h = 0.08;
  const double v_exact = kPi * r * r * h;
  std::vector<double> vol_err, izz_err;
  for (double e : {0.004, 0.002, 0.001}) {
    const TriangleMesh mesh = MakeCylinderMesh(r, h, e);
    const int n = RimCount(mesh, r, h);
    const MassProperties mp = CalcMassPropertiesFromMass(mesh, 1.0);
    const double rel = 1 - mp.volume_m3 / v_exact;
    // The inscribed prism loses the circular segments: 1 - sin θ/θ ≤ θ²/6.
    const double th = 2 * kPi / n;
    EXPECT_GT(rel, 0);
    EXPECT_LE(rel, th * th / 6);
    vol_err.push_back(rel);
    izz_err.push_back(std::abs(mp.I_Cm_kg_m2(2, 2) / (0.5 * r * r) - 1));
    const double ixx = (3 * r * r + h * h) / 12;
    EXPECT_LT(std::abs(mp.I_Cm_kg_m2(0, 0) / ixx - 1), th * th / 6);
    std::printf("[ cylinder ] max edge %.3f m: n = %d, volume error %.3g, Izz error %.3g\n", e, n,
                rel, izz_err.back());
  }
  for (std::size_t i = 1; i < vol_err.size(); ++i) {
    EXPECT_LT(vol_err[i], 0.35 * vol_err[i - 1]);
    EXPECT_LT(izz_err[i], 0.35 * izz_err[i - 1]);
  }
}

TEST(MassPropertiesTest, SphereMeshConvergesToTheBall) {
  const double r = 0.05;
  const double v_exact = 4.0 / 3.0 * kPi * r * r * r;
  std::vector<double> vol_err, inertia_err;
  for (double e : {0.008, 0.004, 0.002}) {
    const TriangleMesh mesh = MakeSphereMesh(r, e);
    const MassProperties mp = CalcMassPropertiesFromMass(mesh, 2.0);
    vol_err.push_back(1 - mp.volume_m3 / v_exact);
    inertia_err.push_back(std::abs(mp.I_Cm_kg_m2(0, 0) / (0.4 * 2.0 * r * r) - 1));
    EXPECT_GT(vol_err.back(), 0);  // inscribed
    // Icosahedral symmetry makes the inertia exactly isotropic.
    EXPECT_LT(MatrixRelDiff(mp.I_Cm_kg_m2, mp.I_Cm_kg_m2(0, 0) * Eigen::Matrix3d::Identity()),
              1e-12);
    EXPECT_LT(mp.p_OCm_m.norm(), 1e-15);
    std::printf("[ sphere ] max edge %.3f m: %zu triangles, volume error %.3g, I error %.3g\n", e,
                mesh.triangles.size(), vol_err.back(), inertia_err.back());
  }
  for (std::size_t i = 1; i < vol_err.size(); ++i) {
    EXPECT_LT(vol_err[i], 0.35 * vol_err[i - 1]);
    EXPECT_LT(inertia_err[i], 0.35 * inertia_err[i - 1]);
  }
  EXPECT_LT(vol_err.back(), 1e-3);
  EXPECT_LT(inertia_err.back(), 2e-3);
}

TEST(MassPropertiesTest, OffCentreRotatedBoxFollowsRotationAndParallelAxis) {
  const Eigen::Vector3d s(0.1, 0.06, 0.04);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.3, -0.2, 0.5);
  const TriangleMesh mesh = Transformed(MakeBoxMesh(s), R, t);
  const double m = 1.3;
  const MassProperties mp = CalcMassPropertiesFromMass(mesh, m);
  const Eigen::Matrix3d I0 = Eigen::Vector3d(m * (s.y() * s.y() + s.z() * s.z()) / 12,
                                             m * (s.x() * s.x() + s.z() * s.z()) / 12,
                                             m * (s.x() * s.x() + s.y() * s.y()) / 12)
                                 .asDiagonal();
  EXPECT_LT(RelDiff(mp.volume_m3, s.prod()), 1e-12);
  EXPECT_LT((mp.p_OCm_m - t).norm(), 1e-15);
  EXPECT_LT(MatrixRelDiff(mp.I_Cm_kg_m2, R * I0 * R.transpose()), 1e-12);
  // The inertia about the mesh origin differs by the parallel-axis term m (|t|² 1 - t tᵀ); a
  // reference implementation that forgot the shift would return that instead.
  const Eigen::Matrix3d about_origin =
      R * I0 * R.transpose() +
      m * (t.squaredNorm() * Eigen::Matrix3d::Identity() - t * t.transpose());
  EXPECT_GT(MatrixRelDiff(mp.I_Cm_kg_m2, about_origin), 0.5);
}

TEST(MassPropertiesTest, CornerTetrahedron) {
  const double a = 0.03, b = 0.05, c = 0.07, rho = 2000;
  const MassProperties mp = CalcMassPropertiesFromDensity(CornerTetrahedron(a, b, c), rho);
  // ∫x² dV = V a²/10 and ∫xy dV = V ab/20 over the corner simplex (Dirichlet integrals).
  const double V = a * b * c / 6, m = rho * V;
  const Eigen::Vector3d d(a / 4, b / 4, c / 4);
  Eigen::Matrix3d I_origin;
  I_origin << m * (b * b + c * c) / 10, -m * a * b / 20, -m * a * c / 20,  //
      -m * a * b / 20, m * (a * a + c * c) / 10, -m * b * c / 20,          //
      -m * a * c / 20, -m * b * c / 20, m * (a * a + b * b) / 10;
  const Eigen::Matrix3d I_cm =
      I_origin - m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  EXPECT_LT(RelDiff(mp.volume_m3, V), 1e-14);
  EXPECT_LT((mp.p_OCm_m - d).norm(), 1e-16);
  EXPECT_LT(MatrixRelDiff(mp.I_Cm_kg_m2, I_cm), 1e-13) << mp.I_Cm_kg_m2 << "\n" << I_cm;
  // The unit corner tetrahedron: I_xx = m (1/5 - 1/8) = 3m/40, I_xy = -m/20 + m/16 = m/80.
  const MassProperties unit = CalcMassPropertiesFromMass(CornerTetrahedron(1, 1, 1), 1.0);
  EXPECT_NEAR(unit.I_Cm_kg_m2(0, 0), 3.0 / 40.0, 1e-15);
  EXPECT_NEAR(unit.I_Cm_kg_m2(0, 1), 1.0 / 80.0, 1e-15);
}

// A lumpy, asymmetric closed mesh: a capsule stretched and dented by a smooth radial bump.
TriangleMesh Lumpy() {
  TriangleMesh m = MakeCapsuleMesh(0.03, 0.04, 0.004);
  for (auto& v : m.vertices) {
    const double bump = 1 + 0.15 * std::sin(3 * v.x() / 0.03) * std::cos(2 * v.z() / 0.05);
    v = Eigen::Vector3d(1.0 * v.x(), 0.7 * v.y(), 1.3 * v.z()) * bump + Eigen::Vector3d(0.01, 0, 0);
  }
  return m;
}

TEST(MassPropertiesTest, InertiaEigenvaluesAreInvariantUnderRigidTransforms) {
  const TriangleMesh base = Lumpy();
  ASSERT_TRUE(ValidateMesh(base).ok());
  const MassProperties mp0 = CalcMassPropertiesFromDensity(base, 800);
  const Eigen::Vector3d eig0 = SortedEigenvalues(mp0.I_Cm_kg_m2);
  EXPECT_GT(eig0(0), 0);
  EXPECT_GT(RelDiff(eig0(1), eig0(0)), 0.05);  // genuinely asymmetric
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d t(offset(rng), offset(rng), offset(rng));
    const MassProperties mp = CalcMassPropertiesFromDensity(Transformed(base, R, t), 800);
    EXPECT_LT(RelDiff(mp.volume_m3, mp0.volume_m3), 1e-12);
    EXPECT_LT((mp.p_OCm_m - (R * mp0.p_OCm_m + t)).norm(), 1e-15);
    EXPECT_LT(MatrixRelDiff(mp.I_Cm_kg_m2, R * mp0.I_Cm_kg_m2 * R.transpose()), 1e-11);
    EXPECT_LT((SortedEigenvalues(mp.I_Cm_kg_m2) - eig0).norm() / eig0.norm(), 1e-11);
  }
}

TEST(MassPropertiesTest, FromMassAndFromDensityAgree) {
  const TriangleMesh mesh = Lumpy();
  const MassProperties by_density = CalcMassPropertiesFromDensity(mesh, 950);
  const MassProperties by_mass = CalcMassPropertiesFromMass(mesh, by_density.mass_kg);
  EXPECT_DOUBLE_EQ(by_mass.mass_kg, by_density.mass_kg);
  EXPECT_LT(MatrixRelDiff(by_mass.I_Cm_kg_m2, by_density.I_Cm_kg_m2), 1e-14);
  EXPECT_TRUE(by_mass.I_Cm_kg_m2.isApprox(by_mass.I_Cm_kg_m2.transpose(), 0.0));
}

TEST(MassPropertiesTest, RejectsBadInput) {
  const TriangleMesh box = CoarseBox();
  auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message([&] { CalcMassPropertiesFromDensity(box, 0.0); }),
            "mass properties: density_kg_per_m3 = 0 must be finite and positive");
  EXPECT_EQ(message([&] { CalcMassPropertiesFromMass(box, NAN); }),
            "mass properties: mass_kg = nan must be finite and positive");
  EXPECT_EQ(message([&] { CalcMassPropertiesFromMass(Reversed(box), 1.0); }),
            "mass properties: the mesh encloses a non-positive volume (-0.001 m³); it must be "
            "closed and oriented outward");
  TriangleMesh bad = box;
  bad.triangles[0][1] = 8;
  EXPECT_EQ(message([&] { CalcMassPropertiesFromMass(bad, 1.0); }),
            "mass properties: triangle 0 refers to vertex 8 of 8");
  EXPECT_EQ(message([&] { CalcMassPropertiesFromMass(TriangleMesh{}, 1.0); }),
            "mass properties: the mesh has no triangles");
}

// ---------------------------------------------------------------------------------------------
// Objects.

std::string ObjectError(TriangleMesh mesh, double mass, double density, double friction,
                        std::optional<Primitive> p = std::nullopt) {
  try {
    MakeObject("mug", std::move(mesh), mass, density, friction, p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(ObjectTest, MakeObjectFromMassOrDensity) {
  const Object by_mass = MakeObject("box", CoarseBox(), 0.4, 0.0, 0.6);
  EXPECT_EQ(by_mass.name, "box");
  EXPECT_DOUBLE_EQ(by_mass.mass.mass_kg, 0.4);
  EXPECT_DOUBLE_EQ(by_mass.friction, 0.6);
  EXPECT_FALSE(by_mass.primitive.has_value());
  const Object by_density = MakeObject("box", CoarseBox(), 0.0, 500.0, 0.6);
  EXPECT_NEAR(by_density.mass.mass_kg, 0.5, 1e-14);
}

TEST(ObjectTest, RejectsBadFieldsNamingThem) {
  const TriangleMesh box = CoarseBox();
  EXPECT_EQ(ObjectError(box, 1.0, 0.0, NAN),
            "object 'mug': friction = nan must be finite and positive");
  EXPECT_EQ(ObjectError(box, 1.0, 0.0, 0.0),
            "object 'mug': friction = 0 must be finite and positive");
  EXPECT_EQ(ObjectError(box, -1.0, 500.0, 0.5),
            "object 'mug': mass_kg = -1 must be finite and positive (or 0 to use the density)");
  EXPECT_EQ(ObjectError(box, INFINITY, 500.0, 0.5),
            "object 'mug': mass_kg = inf must be finite and positive (or 0 to use the density)");
  EXPECT_EQ(ObjectError(box, 0.0, -5.0, 0.5),
            "object 'mug': density_kg_per_m3 = -5 must be finite and positive");
  EXPECT_EQ(ObjectError(box, 1.0, NAN, 0.5),
            "object 'mug': density_kg_per_m3 = nan must be finite");
}

TEST(ObjectTest, RejectsInvalidMeshWithItsIssues) {
  TriangleMesh open = CoarseBox();
  open.triangles.pop_back();
  EXPECT_EQ(ObjectError(open, 1.0, 0.0, 0.5),
            "object 'mug': 3 boundary edges: the surface must be closed (every edge shared by "
            "exactly two triangles)");
  const std::string both = ObjectError(Reversed(CoarseBox({100, 100, 100})), 1.0, 0.0, 0.5);
  EXPECT_NE(both.find("inside out"), std::string::npos) << both;
  EXPECT_NE(both.find("; largest extent 100 m"), std::string::npos) << both;
  // Warnings do not block: two shells are one rigid object.
  const Object two = MakeObject(
      "pair", Join(CoarseBox(), Transformed(CoarseBox(), Eigen::Matrix3d::Identity(), {0.2, 0, 0})),
      1.0, 0.0, 0.5);
  EXPECT_NEAR(two.mass.p_OCm_m.x(), 0.1, 1e-15);
}

TEST(ObjectTest, PrimitiveMassPropertiesAreAnalyticAndMatchTheMesh) {
  struct Case {
    Primitive p;
    TriangleMesh mesh;
    Eigen::Vector3d I_per_kg;  // closed form, independent of object.cc
  };
  const double r = 0.02, h = 0.06;
  Primitive cyl{Primitive::Kind::kCylinder, r, h, Eigen::Vector3d::Zero()};
  Primitive box{Primitive::Kind::kBox, 0, 0, Eigen::Vector3d(0.05, 0.07, 0.03)};
  Primitive sph{Primitive::Kind::kSphere, r, 0, Eigen::Vector3d::Zero()};
  Primitive cap{Primitive::Kind::kCapsule, r, h, Eigen::Vector3d::Zero()};
  // Capsule by direct integration in slices: I_zz = ∫ ρ π ρ(z)⁴/2 dz, I_xx = ∫ ρ π ρ(z)²
  // (ρ(z)²/4 + z²) dz with ρ(z) the section radius; Simpson's rule on 20001 points.
  auto capsule_per_kg = [&] {
    const int n = 20000;
    const double z0 = -h / 2 - r, z1 = h / 2 + r, dz = (z1 - z0) / n;
    double vol = 0, izz = 0, ixx = 0;
    for (int i = 0; i <= n; ++i) {
      const double z = z0 + i * dz;
      const double zc = std::max(0.0, std::abs(z) - h / 2);
      const double s2 = std::max(0.0, r * r - zc * zc);
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      vol += w * kPi * s2;
      izz += w * kPi * s2 * s2 / 2;
      ixx += w * kPi * s2 * (s2 / 4 + z * z);
    }
    return Eigen::Vector3d(ixx / vol, ixx / vol, izz / vol);
  };
  const std::vector<Case> cases{
      {cyl,
       MakeCylinderMesh(r, h),
       {(3 * r * r + h * h) / 12, (3 * r * r + h * h) / 12, r * r / 2}},
      {box,
       MakeBoxMesh(box.box_size_m),
       {(0.07 * 0.07 + 0.03 * 0.03) / 12, (0.05 * 0.05 + 0.03 * 0.03) / 12,
        (0.05 * 0.05 + 0.07 * 0.07) / 12}},
      {sph, MakeSphereMesh(r), Eigen::Vector3d::Constant(0.4 * r * r)},
      {cap, MakeCapsuleMesh(r, h), capsule_per_kg()}};
  for (const Case& c : cases) {
    const Object o = MakeObject("p", c.mesh, 0.3, 0.0, 0.5, c.p);
    ASSERT_TRUE(o.primitive.has_value());
    EXPECT_DOUBLE_EQ(o.mass.mass_kg, 0.3);
    EXPECT_EQ(o.mass.p_OCm_m, Eigen::Vector3d::Zero());
    const Eigen::Matrix3d expected = (0.3 * c.I_per_kg).asDiagonal();
    EXPECT_LT(MatrixRelDiff(o.mass.I_Cm_kg_m2, expected), 1e-7) << ToString(c.p.kind);
    // The mesh approximates the solid: within 1 % at the default 3 mm edges.
    const MassProperties from_mesh = CalcMassPropertiesFromMass(c.mesh, 0.3);
    EXPECT_LT(RelDiff(from_mesh.volume_m3, o.mass.volume_m3), 0.01) << ToString(c.p.kind);
    EXPECT_LT(MatrixRelDiff(from_mesh.I_Cm_kg_m2, o.mass.I_Cm_kg_m2), 0.01) << ToString(c.p.kind);
    // By density, the analytic volume is used.
    const Object d = MakeObject("p", c.mesh, 0.0, 1000.0, 0.5, c.p);
    EXPECT_NEAR(d.mass.mass_kg, 1000.0 * o.mass.volume_m3, 1e-12);
  }
}

TEST(ObjectTest, PrimitiveMustMatchTheMesh) {
  Primitive wrong{Primitive::Kind::kCylinder, 0.05, 0.1, Eigen::Vector3d::Zero()};
  const std::string msg = ObjectError(MakeCylinderMesh(0.02, 0.1), 0.1, 0.0, 0.5, wrong);
  EXPECT_NE(msg.find("object 'mug': the mesh (extent"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not match the cylinder primitive"), std::string::npos) << msg;
  Primitive bad{Primitive::Kind::kCapsule, 0.02, -0.01, Eigen::Vector3d::Zero()};
  EXPECT_EQ(ObjectError(MakeCapsuleMesh(0.02, 0.01), 0.1, 0.0, 0.5, bad),
            "object 'mug': primitive capsule: height_m = -0.01 must be finite and non-negative");
}

// ---------------------------------------------------------------------------------------------
// Primitive meshes.

struct Quality {
  double max_edge{0}, min_edge{1e9}, min_area{1e9}, max_area{0};
  int max_valence{0};
};

Quality MeasureQuality(const TriangleMesh& m) {
  Quality q;
  std::vector<std::set<int>> adj(m.vertices.size());
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int u = t[static_cast<std::size_t>(k)], v = t[static_cast<std::size_t>((k + 1) % 3)];
      const double len =
          (m.vertices[static_cast<std::size_t>(u)] - m.vertices[static_cast<std::size_t>(v)])
              .norm();
      q.max_edge = std::max(q.max_edge, len);
      q.min_edge = std::min(q.min_edge, len);
      adj[static_cast<std::size_t>(u)].insert(v);
      adj[static_cast<std::size_t>(v)].insert(u);
    }
    const auto& a = m.vertices[static_cast<std::size_t>(t[0])];
    const double area = 0.5 * (m.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(m.vertices[static_cast<std::size_t>(t[2])] - a)
                                  .norm();
    q.min_area = std::min(q.min_area, area);
    q.max_area = std::max(q.max_area, area);
  }
  for (const auto& s : adj) q.max_valence = std::max(q.max_valence, static_cast<int>(s.size()));
  return q;
}

// Outward: each triangle's normal points away from the nearest point of the shape's core
// (the axis segment for cylinders and capsules, the centre for spheres and boxes).
void ExpectOutward(const TriangleMesh& m,
                   const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& core) {
  int inward = 0;
  for (const auto& t : m.triangles) {
    const auto& a = m.vertices[static_cast<std::size_t>(t[0])];
    const auto& b = m.vertices[static_cast<std::size_t>(t[1])];
    const auto& c = m.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d centroid = (a + b + c) / 3;
    if (n.dot(centroid - core(centroid)) <= 0) ++inward;
  }
  EXPECT_EQ(inward, 0);
}

TEST(PrimitiveMeshTest, ClosedOutwardUniformAndWithinTheEdgeBound) {
  for (double e : {0.003, 0.0015, 0.01}) {
    const double r = 0.015, h = 0.1;
    auto on_axis = [](double half) {
      return [half](const Eigen::Vector3d& p) {
        return Eigen::Vector3d(0, 0, std::clamp(p.z(), -half, half));
      };
    };
    const std::vector<std::tuple<std::string, TriangleMesh,
                                 std::function<Eigen::Vector3d(const Eigen::Vector3d&)>>>
        meshes{{"cylinder", MakeCylinderMesh(r, h, e), on_axis(h / 2 - 1e-9)},
               {"box", MakeBoxMesh({0.05, 0.03, 0.08}, e),
                [](const Eigen::Vector3d&) { return Eigen::Vector3d::Zero(); }},
               {"sphere", MakeSphereMesh(0.03, e),
                [](const Eigen::Vector3d&) { return Eigen::Vector3d::Zero(); }},
               {"capsule", MakeCapsuleMesh(r, 0.05, e), on_axis(0.025)},
               {"capsule h=0", MakeCapsuleMesh(r, 0.0, e), on_axis(0.0)}};
    for (const auto& [name, mesh, core] : meshes) {
      SCOPED_TRACE(name + " e=" + std::to_string(e));
      const MeshReport rep = ValidateMesh(mesh);
      EXPECT_TRUE(rep.ok());
      EXPECT_TRUE(rep.warnings.empty());
      EXPECT_EQ(rep.num_vertices - rep.num_edges + rep.num_triangles, 2);
      const Quality q = MeasureQuality(mesh);
      EXPECT_LE(q.max_edge, e);
      if (e < 0.01) {
        // Uniform: no slivers and no dense fans at the caps or poles.
        // (A fan cap would have a valence of the rim count, here 30 or more, and slivers.)
        EXPECT_GT(q.min_edge, 0.4 * e) << q.min_edge;
        EXPECT_LT(q.max_area / q.min_area, 3) << q.max_area / q.min_area;
        EXPECT_LE(q.max_valence, 8);
      }
      ExpectOutward(mesh, core);
    }
  }
}

TEST(PrimitiveMeshTest, FramesAsDocumented) {
  const auto check = [](const TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                        double tol) {
    const MeshReport r = ValidateMesh(m);
    EXPECT_LT((r.min_corner_m - lo).cwiseAbs().maxCoeff(), tol) << r.min_corner_m.transpose();
    EXPECT_LT((r.max_corner_m - hi).cwiseAbs().maxCoeff(), tol) << r.max_corner_m.transpose();
  };
  // Cylinder: rim vertices on the circle (x extent exact at angle 0), z exact.
  check(MakeCylinderMesh(0.02, 0.1), {-0.02, -0.02, -0.05}, {0.02, 0.02, 0.05}, 1e-4);
  const TriangleMesh cyl = MakeCylinderMesh(0.02, 0.1);
  for (const auto& v : cyl.vertices) {
    EXPECT_LE(v.head<2>().norm(), 0.02 + 1e-15);
    EXPECT_TRUE(std::abs(std::abs(v.z()) - 0.05) < 1e-15 ||
                std::abs(v.head<2>().norm() - 0.02) < 1e-15);
  }
  check(MakeBoxMesh({0.05, 0.03, 0.08}), {-0.025, -0.015, -0.04}, {0.025, 0.015, 0.04}, 1e-16);
  const TriangleMesh sph = MakeSphereMesh(0.03);
  for (const auto& v : sph.vertices) EXPECT_NEAR(v.norm(), 0.03, 1e-16);
  check(MakeCapsuleMesh(0.015, 0.05), {-0.015, -0.015, -0.04}, {0.015, 0.015, 0.04}, 1e-4);
  const TriangleMesh cap = MakeCapsuleMesh(0.015, 0.05);
  for (const auto& v : cap.vertices) {
    const double zc = std::max(0.0, std::abs(v.z()) - 0.025);
    EXPECT_NEAR(std::hypot(v.head<2>().norm(), zc), 0.015, 1e-15);
  }
}

TEST(PrimitiveMeshTest, RejectsBadArguments) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message([] { MakeCylinderMesh(-0.01, 0.1); }),
            "cylinder mesh: radius_m = -0.01 must be finite and positive");
  EXPECT_EQ(message([] { MakeCylinderMesh(0.01, NAN); }),
            "cylinder mesh: height_m = nan must be finite and positive");
  EXPECT_EQ(message([] {
              MakeBoxMesh({0.1, 0, 0.1});
            }),
            "box mesh: size_m.y = 0 must be finite and positive");
  EXPECT_EQ(message([] { MakeSphereMesh(0.05, 0.0); }),
            "sphere mesh: max_edge_m = 0 must be finite and positive");
  EXPECT_EQ(message([] { MakeCapsuleMesh(0.05, -1); }),
            "capsule mesh: cylinder_height_m = -1 must be finite and non-negative");
  const std::string budget = message([] { MakeSphereMesh(1.0, 1e-5); });
  EXPECT_NE(budget.find("sphere mesh: max_edge_m = 1e-05 would need about"), std::string::npos)
      << budget;
  EXPECT_NE(budget.find("(limit 4000000); use a larger max_edge_m"), std::string::npos) << budget;
}

TEST(PrimitiveObjectTest, MakersSetThePrimitive) {
  const Object cyl = datasets::MakeCylinderObject("glue", 0.015, 0.1, 0.03, 0.7);
  ASSERT_TRUE(cyl.primitive.has_value());
  EXPECT_EQ(cyl.primitive->kind, Primitive::Kind::kCylinder);
  EXPECT_EQ(cyl.primitive->radius_m, 0.015);
  EXPECT_EQ(cyl.primitive->height_m, 0.1);
  EXPECT_EQ(cyl.name, "glue");
  EXPECT_EQ(cyl.friction, 0.7);
  EXPECT_DOUBLE_EQ(cyl.mass.mass_kg, 0.03);
  EXPECT_NEAR(cyl.mass.I_Cm_kg_m2(2, 2), 0.03 * 0.015 * 0.015 / 2, 1e-18);
  const Object box = datasets::MakeBoxObject("b", {0.05, 0.05, 0.1}, 0.2, 0.5);
  EXPECT_EQ(box.primitive->kind, Primitive::Kind::kBox);
  EXPECT_EQ(box.primitive->box_size_m, Eigen::Vector3d(0.05, 0.05, 0.1));
  const Object sph = datasets::MakeSphereObject("s", 0.03, 0.1, 0.5);
  EXPECT_EQ(sph.primitive->kind, Primitive::Kind::kSphere);
  const Object cap = datasets::MakeCapsuleObject("c", 0.02, 0.05, 0.1, 0.5, 0.005);
  EXPECT_EQ(cap.primitive->kind, Primitive::Kind::kCapsule);
  EXPECT_LE(MeasureQuality(cap.mesh).max_edge, 0.005);

  auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message([] { datasets::MakeCylinderObject("glue", 0.015, 0.1, 0.0, 0.7); }),
            "object 'glue': mass_kg = 0 must be finite and positive");
  EXPECT_EQ(message([] { datasets::MakeSphereObject("s", 0.03, 0.1, NAN); }),
            "object 's': friction = nan must be finite and positive");
  EXPECT_EQ(message([] {
              datasets::MakeBoxObject("b", {0.05, -1, 0.1}, 0.2, 0.5);
            }),
            "object 'b': primitive box: box_size_m.y = -1 must be finite and positive");
}

}  // namespace
}  // namespace vsg::model
