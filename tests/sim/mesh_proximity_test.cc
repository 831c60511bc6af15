// The mesh nearest-point structure of the plant's sphere–mesh contact (sim/mesh_proximity.h):
// against an independent brute-force computation, analytic distances of a box and a sphere,
// inside/outside, zero-area faces, and the hull support vertices.
#include "sim/mesh_proximity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <set>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "model/mesh.h"

namespace vsg::sim::internal {
namespace {

using Eigen::Vector3d;

// An independent closest point on a triangle: the projection on its plane when it falls inside
// (by the signs of the sub-triangle normals), else the nearest of the three edge segments.
Vector3d BruteClosestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const Vector3d q = p - ((p - a).dot(n) / nn) * n;
    const bool in = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                    (a - c).cross(q - c).dot(n) >= 0;
    if (in) return q;
  }
  auto seg = [&p](const Vector3d& u, const Vector3d& v) {
    const Vector3d d = v - u;
    const double t =
        d.squaredNorm() > 0 ? std::clamp((p - u).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    return Vector3d(u + t * d);
  };
  Vector3d best = seg(a, b);
  for (const Vector3d& s : {seg(b, c), seg(c, a)}) {
    if ((p - s).squaredNorm() < (p - best).squaredNorm()) best = s;
  }
  return best;
}

double BruteDistance(const model::TriangleMesh& m, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    const Vector3d c =
        BruteClosestOnTriangle(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    best = std::min(best, (p - c).norm());
  }
  return best;
}

// Random points in the box around the mesh, grown by `margin` [m].
std::vector<Vector3d> RandomPoints(const model::TriangleMesh& m, double margin, int n,
                                   unsigned seed) {
  Vector3d lo = m.vertices[0], hi = m.vertices[0];
  for (const Vector3d& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  lo.array() -= margin;
  hi.array() += margin;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) {
    out.emplace_back(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                     lo.z() + u(rng) * (hi.z() - lo.z()));
  }
  return out;
}

// Analytic signed distance of a centred box with half sizes e (negative inside).
double BoxSignedDistance(const Vector3d& p, const Vector3d& e) {
  const Vector3d q = p.cwiseAbs() - e;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

TEST(MeshProximityTest, BoxDistancesAndSidesAreAnalytic) {
  const Vector3d size(0.07, 0.05, 0.12);
  const model::TriangleMesh box = datasets::MakeBoxMesh(size, 0.02);
  const MeshProximity mp(box);
  EXPECT_EQ(mp.num_degenerate_faces(), 0);
  int inside = 0;
  for (const Vector3d& p : RandomPoints(box, 0.03, 4000, 1)) {
    MeshProximity::Nearest q;
    ASSERT_TRUE(mp.FindNearest(p, 1.0, &q));
    const double sd = BoxSignedDistance(p, 0.5 * size);
    EXPECT_NEAR(q.inside ? -q.distance_m : q.distance_m, sd, 1e-12) << p.transpose();
    EXPECT_NEAR((p - q.point).norm(), q.distance_m, 1e-15);
    inside += q.inside;
  }
  EXPECT_GT(inside, 500);  // the samples do reach inside
}

TEST(MeshProximityTest, AgreesWithBruteForceOnASphereAndAScan) {
  std::vector<model::TriangleMesh> meshes{datasets::MakeSphereMesh(0.04, 0.01),
                                          datasets::MakeCylinderMesh(0.033, 0.1, 0.008)};
  const char* ycb = std::getenv("VSG_YCB_DIR");
  const std::filesystem::path banana =
      ycb != nullptr ? std::filesystem::path(ycb) / "011_banana.ply" : std::filesystem::path();
  if (ycb != nullptr && std::filesystem::exists(banana)) {
    meshes.push_back(datasets::LoadObject(banana.string()).object.mesh);
  } else {
    std::cout << "[ note ] VSG_YCB_DIR not set or without 011_banana.ply: the scan is skipped\n";
  }
  for (const model::TriangleMesh& m : meshes) {
    const MeshProximity mp(m);
    for (const Vector3d& p : RandomPoints(m, 0.02, 300, 2)) {
      MeshProximity::Nearest q;
      ASSERT_TRUE(mp.FindNearest(p, 1.0, &q));
      EXPECT_NEAR(q.distance_m, BruteDistance(m, p), 1e-12) << p.transpose();
    }
  }
}

TEST(MeshProximityTest, InsideOutsideOfASphereMatchesTheRadius) {
  const double R = 0.04;
  const model::TriangleMesh s = datasets::MakeSphereMesh(R, 0.004);
  const MeshProximity mp(s);
  // The facets lie within the chord sagitta of the sphere: points clearly in or out.
  const double sag = 0.004 * 0.004 / (8.0 * R) * 4.0;
  for (const Vector3d& p : RandomPoints(s, 0.01, 3000, 3)) {
    const double r = p.norm();
    if (std::abs(r - R) < sag + 1e-4) continue;
    MeshProximity::Nearest q;
    ASSERT_TRUE(mp.FindNearest(p, 1.0, &q));
    EXPECT_EQ(q.inside, r < R) << "r = " << r;
  }
}

TEST(MeshProximityTest, TheSearchRadiusCapsTheAnswer) {
  const model::TriangleMesh box = datasets::MakeBoxMesh(Vector3d(0.1, 0.1, 0.1), 0.05);
  const MeshProximity mp(box);
  MeshProximity::Nearest q;
  q.face = 12345;
  EXPECT_FALSE(mp.FindNearest(Vector3d(0.2, 0, 0), 0.1, &q));  // 0.15 m away
  EXPECT_EQ(q.face, 12345);                                    // untouched
  ASSERT_TRUE(mp.FindNearest(Vector3d(0.2, 0, 0), 0.16, &q));
  EXPECT_NEAR(q.distance_m, 0.15, 1e-15);
  EXPECT_NEAR(mp.bound_radius_m(), std::sqrt(3.0) * 0.05, 1e-15);
}

TEST(MeshProximityTest, ZeroAreaFacesAreLeftOutWithoutChangingDistances) {
  model::TriangleMesh box = datasets::MakeBoxMesh(Vector3d(0.06, 0.06, 0.06), 0.06);
  const MeshProximity clean(box);
  // Split one triangle at the midpoint of an edge into two halves and close the seam with a
  // zero-area sliver along that edge, the way scans carry them: the mesh stays closed and
  // manifold, and the sliver adds no surface.
  const std::array<int, 3> t = box.triangles[0];
  const Vector3d mid = 0.5 * (box.vertices[t[0]] + box.vertices[t[1]]);
  const int m = static_cast<int>(box.vertices.size());
  box.vertices.push_back(mid);
  box.triangles[0] = {t[0], m, t[2]};
  box.triangles.push_back({m, t[1], t[2]});
  box.triangles.push_back({t[0], t[1], m});  // collinear: zero area
  const MeshProximity dirty(box);
  EXPECT_EQ(dirty.num_degenerate_faces(), 1);
  for (const Vector3d& p : RandomPoints(box, 0.02, 1000, 4)) {
    MeshProximity::Nearest a, b;
    ASSERT_TRUE(clean.FindNearest(p, 1.0, &a));
    ASSERT_TRUE(dirty.FindNearest(p, 1.0, &b));
    EXPECT_NEAR(a.distance_m, b.distance_m, 1e-12);
  }
}

TEST(MeshProximityTest, SupportVerticesOfABoxAreItsCorners) {
  const Vector3d e(0.035, 0.025, 0.06);
  const model::TriangleMesh box = datasets::MakeBoxMesh(2.0 * e, 0.01);
  const MeshProximity mp(box);
  const std::vector<int> sv = mp.SupportVertices(128);
  std::set<std::array<int, 3>> corners;
  for (int v : sv) {
    const Vector3d& p = box.vertices[v];
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(std::abs(p[k]), e[k], 1e-12) << p.transpose();
    corners.insert({p.x() > 0, p.y() > 0, p.z() > 0});
  }
  EXPECT_EQ(corners.size(), 8u);
  EXPECT_EQ(sv.size(), 8u);
  // Corner pseudo-normals point out along the diagonal's octant, and the rounding sphere of a
  // corner sits at (e − rho) on each axis, tangent to the three faces (the analytic box's).
  const double rho = 1e-3;
  for (int v : sv) {
    const Vector3d n = mp.vertex_normal(v);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_GT(n[k] * box.vertices[v][k], 0.0);
    const Vector3d c = mp.InscribedCentre(v, rho);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(c[k]), e[k] - rho, 1e-12);
  }
}

// A block whose top is a shallow V valley: two walls tilted ±6.5° about x, meeting at y = 0,
// z = z0 (a closed, outward-oriented mesh of 16 triangles). [m]
model::TriangleMesh ValleyBlock(double alpha_rad, double z0) {
  const double h = 0.02, zt = z0 + h * std::tan(alpha_rad);
  model::TriangleMesh m;
  m.vertices = {{-h, -h, 0}, {h, -h, 0},  {h, h, 0},   {-h, h, 0},  {-h, -h, zt},
                {h, -h, zt}, {-h, 0, z0}, {h, 0, z0}, {-h, h, zt}, {h, h, zt}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {6, 7, 9}, {6, 9, 8},
                 {0, 1, 5}, {0, 5, 4}, {2, 3, 8}, {2, 8, 9}, {1, 2, 7}, {1, 7, 5},
                 {2, 9, 7}, {0, 6, 3}, {0, 4, 6}, {3, 6, 8}};
  return m;
}

// A sphere over the valley touches both walls: two minima of the distance whose normals are 13°
// apart, one patch (within 30°). Their depths cross where the sphere passes the valley line.
// The contact must follow continuously (keeping the deepest alone flipped the normal by 13° at
// the crossing: the YCB large marker's stall under an Allegro fingertip), equal the bisector
// there by symmetry, and be the deeper wall's own normal once the other is shallower than half
// of it. Oracle: the walls' planes (depth r − distance to the plane, analytic).
TEST(MeshProximityTest, TwoMinimaOfOnePatchBlendWithoutAJumpWhereTheirDepthsCross) {
  const double alpha = 6.5 * std::numbers::pi / 180.0, z0 = 0.01, r = 0.014;
  const model::TriangleMesh mesh = ValleyBlock(alpha, z0);
  ASSERT_TRUE(model::ValidateMesh(mesh).ok());
  MeshProximity prox(mesh);
  const Vector3d n_a(0, std::sin(alpha), std::cos(alpha));   // wall y < 0
  const Vector3d n_b(0, -std::sin(alpha), std::cos(alpha));  // wall y > 0
  const double depth0 = 1.3e-4;                               // at the valley line
  const double hz = z0 + (r - depth0) / std::cos(alpha);      // sphere centre height
  std::array<MeshProximity::Contact, MeshProximity::kMaxContacts> out;
  double nearest = 0.0;
  Vector3d previous = Vector3d::Zero();
  double largest_turn_deg = 0.0;
  for (int k = -600; k <= 600; ++k) {
    const double y = 1e-6 * k;  // 1 µm steps over ±0.6 mm
    const Vector3d p(0.003, y, hz);
    ASSERT_EQ(prox.FindContacts(p, r, out.data(), &nearest), 1) << "y " << y;
    const double d_a = (p - Vector3d(0, 0, z0)).dot(n_a), d_b = (p - Vector3d(0, 0, z0)).dot(n_b);
    EXPECT_NEAR(out[0].depth_m, r - std::min(d_a, d_b), 1e-12) << "y " << y;
    const Vector3d& n = out[0].normal;
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    if (k > -600) {
      largest_turn_deg = std::max(
          largest_turn_deg,
          std::acos(std::clamp(n.dot(previous), -1.0, 1.0)) * 180.0 / std::numbers::pi);
    }
    previous = n;
    if (k == 0) {
      EXPECT_LT((n - Vector3d::UnitZ()).norm(), 1e-9) << "not the bisector";
    }
    const double shallow = r - std::max(d_a, d_b), deep = r - std::min(d_a, d_b);
    if (shallow < 0.5 * deep) {
      EXPECT_LT((n - (y > 0 ? n_b : n_a)).norm(), 1e-9) << "y " << y;
    }
  }
  // The normal turns 13° over the ±0.38 mm where both walls weigh: ≈ 0.02° per µm step.
  EXPECT_LT(largest_turn_deg, 0.2);
}

}  // namespace
}  // namespace vsg::sim::internal
