#include "planner/geometry.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "model/closest_point.h"
#include "model/format.h"

namespace vsg::planner {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Exact predicates make the tree's traversal consistent on shared edges (a ray through an edge
// hits one of its triangles); constructions (hit points) are in double.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalTriangles = std::vector<K::Triangle_3>;
using CgalPrimitive = CGAL::AABB_triangle_primitive<K, CgalTriangles::const_iterator>;
using CgalTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CgalPrimitive>>;

// |n·axis| above this puts a triangle on a cap (face) of the axis, below it on the side.
constexpr double kFaceCos = 0.70710678118654752;

K::Point_3 ToCgal(const Vector3d& p) { return K::Point_3(p.x(), p.y(), p.z()); }
Vector3d ToEigen(const K::Point_3& p) { return Vector3d(p.x(), p.y(), p.z()); }

void RequireFinite(const Vector3d& v, const char* what, const char* name) {
  if (!v.allFinite()) {
    std::ostringstream s;
    s << "ObjectGeometry::" << what << ": " << name << " = (" << model::FormatG(v.x()) << ", "
      << model::FormatG(v.y()) << ", " << model::FormatG(v.z()) << ") must be finite";
    throw std::invalid_argument(s.str());
  }
}

Vector3d RequireDirection(const Vector3d& v, const char* what, const char* name) {
  RequireFinite(v, what, name);
  const double n = v.norm();
  if (!(n > 0.0)) {
    throw std::invalid_argument(std::string("ObjectGeometry::") + what + ": " + name +
                                " has zero length, it must be a direction");
  }
  return v / n;
}

// A unit vector perpendicular to the unit vector a, chosen deterministically.
Vector3d AnyPerpendicular(const Vector3d& a) {
  const Vector3d helper = std::abs(a.x()) < 0.6   ? Vector3d::UnitX()
                          : std::abs(a.y()) < 0.6 ? Vector3d::UnitY()
                                                  : Vector3d::UnitZ();
  return a.cross(helper).normalized();
}


// Signed distance from a point to the surface of primitive solids in their own frame (P).
double CylinderSurfaceDistance(const Vector3d& p_P, double radius, double half_height) {
  const double rho = std::hypot(p_P.x(), p_P.y());
  const double dr = rho - radius;
  const double dz = std::abs(p_P.z()) - half_height;
  if (dr <= 0.0 && dz <= 0.0) return std::max(dr, dz);
  return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
}

double BoxSurfaceDistance(const Vector3d& p_P, const Vector3d& half_size) {
  const Vector3d q = p_P.cwiseAbs() - half_size;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0.0 ? outside : q.maxCoeff();
}

// Orthonormal, right-handed version of a nearly orthonormal matrix (its polar factor).
Matrix3d NearestRotation(const Matrix3d& M) {
  Eigen::JacobiSVD<Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0) U.col(2) *= -1.0;
  return U * svd.matrixV().transpose();
}

}  // namespace

void ValidateGeometryConfig(const GeometryConfig& config) {
  if (!std::isfinite(config.max_primitive_residual) || config.max_primitive_residual < 0.0) {
    throw std::invalid_argument("GeometryConfig: max_primitive_residual = " +
                                model::FormatG(config.max_primitive_residual) +
                                " must be finite and non-negative");
  }
}

std::string_view DescribeFit(const PrimitiveFit& fit) {
  if (!fit.best) return "none";
  return model::ToString(fit.best->primitive.kind);
}

struct ObjectGeometry::Impl {
  model::TriangleMesh mesh;
  GeometryConfig config;
  PrincipalAxes axes;
  OrientedBox box;
  PrimitiveFit fit;
  Vector3d min_corner{Vector3d::Zero()};
  Vector3d max_corner{Vector3d::Zero()};
  double area_m2{0.0};
  double rho_m{0.0};

  // Non-degenerate triangles only; `source` maps them back to mesh triangles.
  std::vector<int> source;
  std::vector<Vector3d> normal;                 // unit face normal
  std::vector<double> area;                     // face area
  std::vector<std::array<Vector3d, 3>> edge_n;  // pseudo-normal of edge k = (v_k, v_k+1)
  std::vector<Vector3d> vertex_n;               // angle-weighted pseudo-normal per vertex
  CgalTriangles cgal_triangles;
  CgalTree tree;

  // Contains() answers from a grid of cubic cells over the bounding box where it can: a cell
  // whose centre c lies farther than the cell's half-diagonal from the surface lies wholly on
  // c's side of the closed surface (the unsigned distance is 1-Lipschitz, so no surface point
  // is nearer to c than |d(c)|, and the segment from c to any point of the cell crosses none).
  // Each cell is classified by one exact query the first time a point falls in it; cells the
  // surface passes near are answered by the exact query every time. The planner's collision
  // checks test the centres of hand shapes that do not touch the surface (wholly inside or
  // wholly outside), about a million times for a YCB bottle the search refuses (perf, session
  // 18: a third of the planning time was these queries). States: kUnclassified, kOutside,
  // kInside, kNearSurface; relaxed atomics, so concurrent planners share the grid without a
  // lock (two that classify a cell at once store the same state).
  enum CellSide : std::uint8_t { kUnclassified = 0, kOutside, kInside, kNearSurface };
  Vector3d grid_origin{Vector3d::Zero()};  // the corner of cell (0, 0, 0) [m]
  double cell_m{0.0};                      // edge [m]
  std::array<int, 3> cells{0, 0, 0};
  std::unique_ptr<std::atomic<std::uint8_t>[]> cell_side;

  void BuildSideGrid();

  int Kept(CgalTriangles::const_iterator it) const {
    return static_cast<int>(it - cgal_triangles.begin());
  }
  const Vector3d& V(int kept, int corner) const {
    return mesh.vertices[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(
        source[static_cast<std::size_t>(kept)])][static_cast<std::size_t>(corner)])];
  }

  void BuildSurface();
  void BuildPrincipalAxes();
  void BuildOrientedBox();
  void BuildPrimitiveFit();

  OrientedBox BoxInFrame(const Matrix3d& R_OB) const;
  template <typename Distance>
  double RmsDistance(const Distance& distance) const;
  std::optional<PrimitiveCandidate> FitCylinder(Vector3d axis) const;
  std::optional<PrimitiveCandidate> FitBox(const Matrix3d& R_OB) const;
  std::optional<PrimitiveCandidate> FitSphere() const;
};

void ObjectGeometry::Impl::BuildSurface() {
  const auto& tris = mesh.triangles;
  source.reserve(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Vector3d& a = mesh.vertices[static_cast<std::size_t>(tris[t][0])];
    const Vector3d& b = mesh.vertices[static_cast<std::size_t>(tris[t][1])];
    const Vector3d& c = mesh.vertices[static_cast<std::size_t>(tris[t][2])];
    if (model::IsDegenerateTriangle(a, b, c)) continue;
    const Vector3d n2 = (b - a).cross(c - a);
    source.push_back(static_cast<int>(t));
    normal.push_back(n2.normalized());
    area.push_back(0.5 * n2.norm());
    area_m2 += area.back();
    cgal_triangles.emplace_back(ToCgal(a), ToCgal(b), ToCgal(c));
  }
  // Pseudo-normals: the sum of the two face normals on an edge, the angle-weighted sum of the
  // incident face normals at a vertex (Bærentzen & Aanæs 2005, eq. 1).
  std::unordered_map<std::uint64_t, Vector3d> edge_sum;
  edge_sum.reserve(source.size() * 2);
  auto key = [](int i, int j) {
    const auto lo = static_cast<std::uint64_t>(std::min(i, j));
    const auto hi = static_cast<std::uint64_t>(std::max(i, j));
    return (hi << 32) | lo;
  };
  vertex_n.assign(mesh.vertices.size(), Vector3d::Zero());
  for (std::size_t k = 0; k < source.size(); ++k) {
    const auto& tri = tris[static_cast<std::size_t>(source[k])];
    for (int e = 0; e < 3; ++e) {
      const int i = tri[static_cast<std::size_t>(e)];
      const int j = tri[static_cast<std::size_t>((e + 1) % 3)];
      const int h = tri[static_cast<std::size_t>((e + 2) % 3)];
      auto [it, inserted] = edge_sum.try_emplace(key(i, j), Vector3d::Zero());
      it->second += normal[k];
      const Vector3d& p = mesh.vertices[static_cast<std::size_t>(i)];
      const Vector3d u = (mesh.vertices[static_cast<std::size_t>(j)] - p).normalized();
      const Vector3d w = (mesh.vertices[static_cast<std::size_t>(h)] - p).normalized();
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
      vertex_n[static_cast<std::size_t>(i)] += angle * normal[k];
    }
  }
  edge_n.resize(source.size());
  for (std::size_t k = 0; k < source.size(); ++k) {
    const auto& tri = tris[static_cast<std::size_t>(source[k])];
    for (int e = 0; e < 3; ++e) {
      const Vector3d& s = edge_sum.at(
          key(tri[static_cast<std::size_t>(e)], tri[static_cast<std::size_t>((e + 1) % 3)]));
      edge_n[k][static_cast<std::size_t>(e)] = s.norm() > 0.0 ? s.normalized() : normal[k];
    }
  }
  for (Vector3d& n : vertex_n) {
    if (n.norm() > 0.0) n.normalize();
  }
  tree.insert(cgal_triangles.begin(), cgal_triangles.end());
  tree.build();
  tree.accelerate_distance_queries();
}

void ObjectGeometry::Impl::BuildSideGrid() {
  // 2 mm cells: a hand shape's centre that does not touch the surface lies at least its own
  // half-thickness (4.7-14 mm for the fingertips and links of the hands in hands/) from it, so
  // nearly every such query falls in a classified cell; at most 2^22 cells (4 MB), coarser for
  // objects larger than 0.32 m across.
  constexpr double kCellM = 0.002;
  constexpr double kMaxCells = 4194304.0;
  const Vector3d size = (max_corner - min_corner).cwiseMax(kCellM);
  cell_m = std::max(kCellM, std::cbrt(size.prod() / kMaxCells));
  std::size_t n = 1;
  for (int k = 0; k < 3; ++k) {
    cells[static_cast<std::size_t>(k)] = static_cast<int>(std::ceil(size[k] / cell_m)) + 1;
    n *= static_cast<std::size_t>(cells[static_cast<std::size_t>(k)]);
  }
  grid_origin = min_corner - Vector3d::Constant(0.5 * cell_m);
  // Value-initialised (C++20 std::atomic): every cell kUnclassified.
  cell_side = std::make_unique<std::atomic<std::uint8_t>[]>(n);
}

void ObjectGeometry::Impl::BuildPrincipalAxes() {
  const model::MassProperties mp = model::CalcMassPropertiesFromDensity(mesh, 1.0);
  axes.p_OCm_m = mp.p_OCm_m;
  axes.volume_m3 = mp.volume_m3;
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig(mp.I_Cm_kg_m2);
  axes.moments_per_density_m5 = eig.eigenvalues();
  axes.R_OA = eig.eigenvectors();
  if (axes.R_OA.determinant() < 0.0) axes.R_OA.col(2) *= -1.0;
  for (const Vector3d& v : mesh.vertices) {
    rho_m = std::max(rho_m, (v - axes.p_OCm_m).norm());
  }
}

// The bounding box of the vertices with axes the columns of R_OB, reordered by decreasing size.
OrientedBox ObjectGeometry::Impl::BoxInFrame(const Matrix3d& R_OB) const {
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d hi = -lo;
  for (const Vector3d& v : mesh.vertices) {
    const Vector3d q = R_OB.transpose() * v;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vector3d size = hi - lo;
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int i, int j) { return size[i] > size[j]; });
  OrientedBox box;
  Matrix3d R;
  for (int k = 0; k < 3; ++k) {
    R.col(k) = R_OB.col(order[static_cast<std::size_t>(k)]);
    box.size_m[k] = size[order[static_cast<std::size_t>(k)]];
  }
  if (R.determinant() < 0.0) R.col(2) *= -1.0;
  box.X_OB.linear() = R;
  box.X_OB.translation() = R_OB * (0.5 * (lo + hi));
  return box;
}

void ObjectGeometry::Impl::BuildOrientedBox() {
  // CGAL's optimiser evaluates every point of the convex hull in each of its ~3000 fitness
  // evaluations; a 16k-triangle scan has thousands of hull vertices. It runs on the extreme
  // vertices in kObbDirections directions spread evenly over the sphere (a Fibonacci lattice)
  // instead, and the box is then sized on all vertices in the rotation it found, so it always
  // encloses the mesh: the sampling can make the rotation slightly worse, never the box too
  // small.
  constexpr int kObbDirections = 256;
  std::vector<int> extreme;
  extreme.reserve(kObbDirections);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kObbDirections; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kObbDirections;
    const double rho = std::sqrt(1.0 - z * z);
    const Vector3d dir(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    int best = 0;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
      const double d = mesh.vertices[static_cast<std::size_t>(v)].dot(dir);
      if (d > best_dot) {
        best_dot = d;
        best = v;
      }
    }
    extreme.push_back(best);
  }
  std::sort(extreme.begin(), extreme.end());
  extreme.erase(std::unique(extreme.begin(), extreme.end()), extreme.end());
  std::vector<K::Point_3> points;
  points.reserve(extreme.size());
  for (int v : extreme) points.push_back(ToCgal(mesh.vertices[static_cast<std::size_t>(v)]));
  const OrientedBox pca_box = BoxInFrame(axes.R_OA);
  box = pca_box;
  if (points.size() < 4) return;  // CGAL needs four points; a closed mesh spanning 3-D has them
  K::Aff_transformation_3 transform;
  CGAL::oriented_bounding_box(points, transform, CGAL::parameters::random_seed(config.obb_seed));
  // The transformation rotates the points into the frame in which their axis-aligned box is
  // the optimum: its rows are the box axes in O.
  Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = CGAL::to_double(transform.m(i, j));
  }
  const OrientedBox cgal_box = BoxInFrame(NearestRotation(R.transpose()));
  if (cgal_box.volume_m3() < pca_box.volume_m3()) box = cgal_box;
}

// Area-weighted RMS of distance(p) over the surface: per triangle the centroid (weight A/2)
// and the three corners (A/6 each), a rule exact for functions linear on the triangle.
template <typename Distance>
double ObjectGeometry::Impl::RmsDistance(const Distance& distance) const {
  double sum = 0.0;
  for (std::size_t k = 0; k < source.size(); ++k) {
    const int kk = static_cast<int>(k);
    const Vector3d& a = V(kk, 0);
    const Vector3d& b = V(kk, 1);
    const Vector3d& c = V(kk, 2);
    const double dg = distance((a + b + c) / 3.0);
    const double da = distance(a), db = distance(b), dc = distance(c);
    sum += area[k] * (0.5 * dg * dg + (da * da + db * db + dc * dc) / 6.0);
  }
  return std::sqrt(sum / area_m2);
}

// Cylinder about `axis`: the axis is refined from the side normals (they are perpendicular to a
// cylinder's axis: the axis is the eigenvector of least eigenvalue of Σ A n nᵀ over the side
// triangles), the centre line from an algebraic circle fit (Kåsa) of the side vertices, the
// radius is their area-weighted mean distance from it, and the caps are the area-weighted mean
// axial positions of the cap vertices (the axial extent where a cap has no triangles).
std::optional<PrimitiveCandidate> ObjectGeometry::Impl::FitCylinder(Vector3d axis) const {
  const int n = static_cast<int>(source.size());
  for (int iteration = 0; iteration < 3; ++iteration) {
    Matrix3d M = Matrix3d::Zero();
    for (int k = 0; k < n; ++k) {
      const Vector3d& nk = normal[static_cast<std::size_t>(k)];
      if (std::abs(nk.dot(axis)) < kFaceCos)
        M += area[static_cast<std::size_t>(k)] * nk * nk.transpose();
    }
    if (M.trace() <= 0.0) return std::nullopt;
    Eigen::SelfAdjointEigenSolver<Matrix3d> eig(M);
    Vector3d refined = eig.eigenvectors().col(0);
    if (refined.dot(axis) < 0.0) refined = -refined;
    axis = refined;
  }
  const Vector3d e1 = AnyPerpendicular(axis);
  const Vector3d e2 = axis.cross(e1);
  const Vector3d& c0 = axes.p_OCm_m;
  // Kåsa: minimise Σ w (x² + y² + D x + E y + F)².
  Matrix3d N = Matrix3d::Zero();
  Vector3d rhs = Vector3d::Zero();
  double top_sum = 0.0, top_w = 0.0, bottom_sum = 0.0, bottom_w = 0.0;
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (int k = 0; k < n; ++k) {
    const double c = normal[static_cast<std::size_t>(k)].dot(axis);
    const double w = area[static_cast<std::size_t>(k)] / 3.0;
    for (int corner = 0; corner < 3; ++corner) {
      const Vector3d d = V(k, corner) - c0;
      const double t = d.dot(axis);
      t_min = std::min(t_min, t);
      t_max = std::max(t_max, t);
      if (c >= kFaceCos) {
        top_sum += w * t;
        top_w += w;
      } else if (c <= -kFaceCos) {
        bottom_sum += w * t;
        bottom_w += w;
      } else {
        const double x = d.dot(e1), y = d.dot(e2);
        const Vector3d row(x, y, 1.0);
        N += w * row * row.transpose();
        rhs -= w * (x * x + y * y) * row;
      }
    }
  }
  const Eigen::FullPivLU<Matrix3d> lu(N);
  if (lu.rank() < 3) return std::nullopt;
  const Vector3d def = lu.solve(rhs);
  const double cx = -0.5 * def.x(), cy = -0.5 * def.y();
  double radius_sum = 0.0, radius_w = 0.0;
  for (int k = 0; k < n; ++k) {
    if (std::abs(normal[static_cast<std::size_t>(k)].dot(axis)) >= kFaceCos) continue;
    const double w = area[static_cast<std::size_t>(k)] / 3.0;
    for (int corner = 0; corner < 3; ++corner) {
      const Vector3d d = V(k, corner) - c0;
      radius_sum += w * std::hypot(d.dot(e1) - cx, d.dot(e2) - cy);
      radius_w += w;
    }
  }
  const double radius = radius_sum / radius_w;
  const double top = top_w > 0.0 ? top_sum / top_w : t_max;
  const double bottom = bottom_w > 0.0 ? bottom_sum / bottom_w : t_min;
  if (!(radius > 0.0) || !(top > bottom)) return std::nullopt;
  PrimitiveCandidate out;
  out.primitive.kind = model::Primitive::Kind::kCylinder;
  out.primitive.radius_m = radius;
  out.primitive.height_m = top - bottom;
  Matrix3d R;
  R << e1, e2, axis;
  out.X_OP.linear() = R;
  out.X_OP.translation() = c0 + cx * e1 + cy * e2 + 0.5 * (top + bottom) * axis;
  const Eigen::Isometry3d X_PO = out.X_OP.inverse();
  const double half_height = 0.5 * out.primitive.height_m;
  out.rms_distance_m = RmsDistance([&](const Vector3d& p_O) {
    return CylinderSurfaceDistance(X_PO * p_O, radius, half_height);
  });
  return out;
}

// Box with axes the columns of R_OB: each face at the area-weighted mean position of the
// vertices of the triangles facing that way (the vertex extent where no triangle does).
std::optional<PrimitiveCandidate> ObjectGeometry::Impl::FitBox(const Matrix3d& R_OB) const {
  const int n = static_cast<int>(source.size());
  const Vector3d& c0 = axes.p_OCm_m;
  Vector3d hi_sum = Vector3d::Zero(), hi_w = Vector3d::Zero();
  Vector3d lo_sum = Vector3d::Zero(), lo_w = Vector3d::Zero();
  Vector3d t_min = Vector3d::Constant(std::numeric_limits<double>::infinity()), t_max = -t_min;
  for (int k = 0; k < n; ++k) {
    const Vector3d c = R_OB.transpose() * normal[static_cast<std::size_t>(k)];
    const double w = area[static_cast<std::size_t>(k)] / 3.0;
    for (int corner = 0; corner < 3; ++corner) {
      const Vector3d t = R_OB.transpose() * (V(k, corner) - c0);
      t_min = t_min.cwiseMin(t);
      t_max = t_max.cwiseMax(t);
      for (int axis = 0; axis < 3; ++axis) {
        if (c[axis] >= kFaceCos) {
          hi_sum[axis] += w * t[axis];
          hi_w[axis] += w;
        } else if (c[axis] <= -kFaceCos) {
          lo_sum[axis] += w * t[axis];
          lo_w[axis] += w;
        }
      }
    }
  }
  Vector3d lo, hi;
  for (int axis = 0; axis < 3; ++axis) {
    hi[axis] = hi_w[axis] > 0.0 ? hi_sum[axis] / hi_w[axis] : t_max[axis];
    lo[axis] = lo_w[axis] > 0.0 ? lo_sum[axis] / lo_w[axis] : t_min[axis];
    if (!(hi[axis] > lo[axis])) return std::nullopt;
  }
  // Reorder by decreasing size, right-handed.
  const Vector3d size = hi - lo;
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int i, int j) { return size[i] > size[j]; });
  PrimitiveCandidate out;
  out.primitive.kind = model::Primitive::Kind::kBox;
  Matrix3d R;
  for (int k = 0; k < 3; ++k) {
    R.col(k) = R_OB.col(order[static_cast<std::size_t>(k)]);
    out.primitive.box_size_m[k] = size[order[static_cast<std::size_t>(k)]];
  }
  if (R.determinant() < 0.0) R.col(2) *= -1.0;
  out.X_OP.linear() = R;
  out.X_OP.translation() = c0 + R_OB * (0.5 * (lo + hi));
  const Eigen::Isometry3d X_PO = out.X_OP.inverse();
  const Vector3d half = 0.5 * out.primitive.box_size_m;
  out.rms_distance_m =
      RmsDistance([&](const Vector3d& p_O) { return BoxSurfaceDistance(X_PO * p_O, half); });
  return out;
}

// Sphere: centre from an algebraic fit (minimise Σ w (|p|² + D·p + F)²) of the vertices, radius
// their area-weighted mean distance from it.
std::optional<PrimitiveCandidate> ObjectGeometry::Impl::FitSphere() const {
  const int n = static_cast<int>(source.size());
  const Vector3d& c0 = axes.p_OCm_m;
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (int k = 0; k < n; ++k) {
    const double w = area[static_cast<std::size_t>(k)] / 3.0;
    for (int corner = 0; corner < 3; ++corner) {
      const Vector3d d = V(k, corner) - c0;
      const Eigen::Vector4d row(d.x(), d.y(), d.z(), 1.0);
      N += w * row * row.transpose();
      rhs -= w * d.squaredNorm() * row;
    }
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(N);
  if (lu.rank() < 4) return std::nullopt;
  const Eigen::Vector4d sol = lu.solve(rhs);
  const Vector3d centre = c0 - 0.5 * sol.head<3>();
  double sum = 0.0, sum_w = 0.0;
  for (int k = 0; k < n; ++k) {
    const double w = area[static_cast<std::size_t>(k)] / 3.0;
    for (int corner = 0; corner < 3; ++corner) {
      sum += w * (V(k, corner) - centre).norm();
      sum_w += w;
    }
  }
  const double radius = sum / sum_w;
  if (!(radius > 0.0)) return std::nullopt;
  PrimitiveCandidate out;
  out.primitive.kind = model::Primitive::Kind::kSphere;
  out.primitive.radius_m = radius;
  out.X_OP.translation() = centre;
  out.rms_distance_m =
      RmsDistance([&](const Vector3d& p_O) { return (p_O - centre).norm() - radius; });
  return out;
}

void ObjectGeometry::Impl::BuildPrimitiveFit() {
  const double scale = 0.5 * box.size_m.z();
  auto keep_best = [&](std::optional<PrimitiveCandidate>& best,
                       std::optional<PrimitiveCandidate> candidate) {
    if (!candidate) return;
    candidate->normalized_residual = candidate->rms_distance_m / scale;
    if (!best || candidate->rms_distance_m < best->rms_distance_m) best = std::move(candidate);
  };
  std::optional<PrimitiveCandidate> cylinder, cuboid, sphere;
  const Matrix3d& R_box = box.X_OB.linear();
  for (int k = 0; k < 3; ++k) {
    keep_best(cylinder, FitCylinder(axes.R_OA.col(k)));
    keep_best(cylinder, FitCylinder(R_box.col(k)));
  }
  keep_best(cuboid, FitBox(R_box));
  keep_best(cuboid, FitBox(axes.R_OA));
  keep_best(sphere, FitSphere());
  fit.candidates.clear();
  for (auto* c : {&cylinder, &cuboid, &sphere}) {
    if (*c) fit.candidates.push_back(**c);
  }
  std::stable_sort(fit.candidates.begin(), fit.candidates.end(),
                   [](const PrimitiveCandidate& a, const PrimitiveCandidate& b) {
                     return a.normalized_residual < b.normalized_residual;
                   });
  fit.best.reset();
  if (!fit.candidates.empty() &&
      fit.candidates.front().normalized_residual <= config.max_primitive_residual) {
    fit.best = fit.candidates.front();
  }
}

ObjectGeometry::ObjectGeometry(model::TriangleMesh mesh, const GeometryConfig& config)
    : impl_(std::make_unique<Impl>()) {
  ValidateGeometryConfig(config);
  const model::MeshReport report = model::ValidateMesh(mesh);
  if (!report.ok()) {
    std::string message = "object geometry: ";
    for (std::size_t i = 0; i < report.issues.size(); ++i) {
      if (i > 0) message += "; ";
      message += report.issues[i].message;
    }
    throw std::invalid_argument(message);
  }
  Impl& m = *impl_;
  m.mesh = std::move(mesh);
  m.config = config;
  m.min_corner = report.min_corner_m;
  m.max_corner = report.max_corner_m;
  m.BuildSurface();
  m.BuildSideGrid();
  m.BuildPrincipalAxes();
  m.BuildOrientedBox();
  m.BuildPrimitiveFit();
}

ObjectGeometry::~ObjectGeometry() = default;
ObjectGeometry::ObjectGeometry(ObjectGeometry&&) noexcept = default;
ObjectGeometry& ObjectGeometry::operator=(ObjectGeometry&&) noexcept = default;

const model::TriangleMesh& ObjectGeometry::mesh() const { return impl_->mesh; }
const GeometryConfig& ObjectGeometry::config() const { return impl_->config; }
const PrincipalAxes& ObjectGeometry::principal_axes() const { return impl_->axes; }
const OrientedBox& ObjectGeometry::oriented_box() const { return impl_->box; }
const PrimitiveFit& ObjectGeometry::primitive_fit() const { return impl_->fit; }
const Eigen::Vector3d& ObjectGeometry::min_corner_m() const { return impl_->min_corner; }
const Eigen::Vector3d& ObjectGeometry::max_corner_m() const { return impl_->max_corner; }
double ObjectGeometry::surface_area_m2() const { return impl_->area_m2; }
double ObjectGeometry::torque_scale_m() const { return impl_->rho_m; }

double ObjectGeometry::CalcMaxSurfaceDistance(const Eigen::Vector3d& p_O) const {
  RequireFinite(p_O, "CalcMaxSurfaceDistance", "p_O");
  double rho = 0.0;
  for (const Vector3d& v : impl_->mesh.vertices) rho = std::max(rho, (v - p_O).norm());
  return rho;
}

std::optional<RayHit> ObjectGeometry::CastRay(const Eigen::Vector3d& origin_O,
                                              const Eigen::Vector3d& direction_O,
                                              double max_distance_m) const {
  RequireFinite(origin_O, "CastRay", "origin_O");
  const Vector3d d = RequireDirection(direction_O, "CastRay", "direction_O");
  if (std::isnan(max_distance_m) || max_distance_m < 0.0) {
    throw std::invalid_argument("ObjectGeometry::CastRay: max_distance_m = " +
                                model::FormatG(max_distance_m) + " must be non-negative");
  }
  const Impl& m = *impl_;
  const K::Ray_3 ray(ToCgal(origin_O), K::Vector_3(d.x(), d.y(), d.z()));
  const auto hit = m.tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  Vector3d p;
  if (const K::Point_3* point = boost::get<K::Point_3>(&hit->first)) {
    p = ToEigen(*point);
  } else if (const K::Segment_3* segment = boost::get<K::Segment_3>(&hit->first)) {
    // The ray runs in the triangle's plane: its first point is the nearer end.
    const Vector3d s0 = ToEigen(segment->source()), s1 = ToEigen(segment->target());
    p = (s0 - origin_O).dot(d) <= (s1 - origin_O).dot(d) ? s0 : s1;
  } else {
    return std::nullopt;
  }
  RayHit out;
  const int kept = m.Kept(hit->second);
  out.p_O_m = p;
  out.distance_m = std::max(0.0, (p - origin_O).dot(d));
  if (out.distance_m > max_distance_m) return std::nullopt;
  out.normal_O = m.normal[static_cast<std::size_t>(kept)];
  out.triangle = m.source[static_cast<std::size_t>(kept)];
  out.entering = out.normal_O.dot(d) < 0.0;
  return out;
}

ClosestPoint ObjectGeometry::FindClosestPoint(const Eigen::Vector3d& p_O) const {
  RequireFinite(p_O, "FindClosestPoint", "p_O");
  const Impl& m = *impl_;
  const auto nearest = m.tree.closest_point_and_primitive(ToCgal(p_O));
  const int kept = m.Kept(nearest.second);
  int region = 0;
  ClosestPoint out;
  out.p_O_m =
      model::ClosestPointOnTriangle(p_O, m.V(kept, 0), m.V(kept, 1), m.V(kept, 2), &region);
  const auto& tri =
      m.mesh.triangles[static_cast<std::size_t>(m.source[static_cast<std::size_t>(kept)])];
  if (region == 0) {
    out.normal_O = m.normal[static_cast<std::size_t>(kept)];
  } else if (region <= 3) {
    out.normal_O = m.vertex_n[static_cast<std::size_t>(tri[static_cast<std::size_t>(region - 1)])];
  } else {
    out.normal_O = m.edge_n[static_cast<std::size_t>(kept)][static_cast<std::size_t>(region - 4)];
  }
  out.distance_m = (p_O - out.p_O_m).norm();
  out.signed_distance_m =
      (p_O - out.p_O_m).dot(out.normal_O) < 0.0 ? -out.distance_m : out.distance_m;
  out.triangle = m.source[static_cast<std::size_t>(kept)];
  return out;
}

bool ObjectGeometry::Contains(const Eigen::Vector3d& p_O) const {
  RequireFinite(p_O, "Contains", "p_O");
  const Impl& m = *impl_;
  // Outside the bounding box of a closed surface is outside it.
  if ((p_O.array() < m.min_corner.array()).any() || (p_O.array() > m.max_corner.array()).any())
    return false;
  std::size_t index = 0;
  Vector3d centre;  // of the cell
  for (int k = 0; k < 3; ++k) {
    const int n = m.cells[static_cast<std::size_t>(k)];
    const int i = std::clamp(static_cast<int>((p_O[k] - m.grid_origin[k]) / m.cell_m), 0, n - 1);
    index = index * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
    centre[k] = m.grid_origin[k] + (i + 0.5) * m.cell_m;
  }
  std::atomic<std::uint8_t>& cell = m.cell_side[index];
  std::uint8_t side = cell.load(std::memory_order_relaxed);
  if (side == Impl::kUnclassified) {
    // The margin keeps a centre whose distance ties the half-diagonal near the surface.
    const double half_diagonal_m = 0.5 * std::sqrt(3.0) * m.cell_m * (1.0 + 1e-6);
    const double d = FindClosestPoint(centre).signed_distance_m;
    side = d > half_diagonal_m    ? Impl::kOutside
           : d < -half_diagonal_m ? Impl::kInside
                                  : Impl::kNearSurface;
    cell.store(side, std::memory_order_relaxed);
  }
  if (side == Impl::kOutside) return false;
  if (side == Impl::kInside) return true;
  return FindClosestPoint(p_O).signed_distance_m < 0.0;
}

CrossSection ObjectGeometry::CalcCrossSection(const Eigen::Vector3d& p_O,
                                              const Eigen::Vector3d& u_O,
                                              const Eigen::Vector3d& plane_normal_O) const {
  RequireFinite(p_O, "CalcCrossSection", "p_O");
  const Vector3d u = RequireDirection(u_O, "CalcCrossSection", "u_O");
  const Vector3d nrm = RequireDirection(plane_normal_O, "CalcCrossSection", "plane_normal_O");
  if (std::abs(u.dot(nrm)) > 1e-6) {
    throw std::invalid_argument(
        "ObjectGeometry::CalcCrossSection: u_O and plane_normal_O make " +
        model::FormatG(std::acos(std::clamp(u.dot(nrm), -1.0, 1.0)) * 180.0 / std::numbers::pi) +
        "°, they must be perpendicular");
  }
  const Impl& m = *impl_;
  CrossSection out;
  // Slice: where the plane cuts each triangle the tree reports, the extremes along u are at the
  // ends of the cut segment (a linear function on a segment).
  std::vector<CgalPrimitive::Id> ids;
  m.tree.all_intersected_primitives(K::Plane_3(ToCgal(p_O), K::Vector_3(nrm.x(), nrm.y(), nrm.z())),
                                    std::back_inserter(ids));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](const Vector3d& x) {
    const double s = (x - p_O).dot(u);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  };
  for (const auto& id : ids) {
    const int kept = m.Kept(id);
    std::array<double, 3> dist{};
    for (int c = 0; c < 3; ++c) dist[static_cast<std::size_t>(c)] = (m.V(kept, c) - p_O).dot(nrm);
    for (int c = 0; c < 3; ++c) {
      const double di = dist[static_cast<std::size_t>(c)];
      const double dj = dist[static_cast<std::size_t>((c + 1) % 3)];
      const Vector3d& vi = m.V(kept, c);
      const Vector3d& vj = m.V(kept, (c + 1) % 3);
      if (di == 0.0) take(vi);
      if ((di < 0.0 && dj > 0.0) || (di > 0.0 && dj < 0.0)) take(vi + (di / (di - dj)) * (vj - vi));
    }
  }
  if (lo <= hi) {
    out.slice_hit = true;
    out.slice_min_m = lo;
    out.slice_max_m = hi;
    out.slice_width_m = hi - lo;
  }
  // Line: every surface point on p + s·u.
  std::vector<CgalTree::Intersection_and_primitive_id<K::Line_3>::Type> hits;
  m.tree.all_intersections(K::Line_3(ToCgal(p_O), K::Vector_3(u.x(), u.y(), u.z())),
                           std::back_inserter(hits));
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const auto& h : hits) {
    if (const K::Point_3* point = boost::get<K::Point_3>(&h.first)) {
      take(ToEigen(*point));
    } else if (const K::Segment_3* segment = boost::get<K::Segment_3>(&h.first)) {
      take(ToEigen(segment->source()));
      take(ToEigen(segment->target()));
    }
  }
  if (lo <= hi) {
    out.line_hit = true;
    out.line_min_m = lo;
    out.line_max_m = hi;
    out.line_width_m = hi - lo;
  }
  return out;
}

std::vector<GraspLine> ObjectGeometry::FindGraspLines(const GraspLineQuery& query) const {
  if (query.samples < 1) {
    throw std::invalid_argument("GraspLineQuery: samples = " + std::to_string(query.samples) +
                                " must be at least 1");
  }
  if (!(query.min_width_m >= 0.0) || !(query.max_width_m >= query.min_width_m) ||
      !std::isfinite(query.max_width_m)) {
    throw std::invalid_argument("GraspLineQuery: widths " + model::FormatG(query.min_width_m) +
                                " .. " + model::FormatG(query.max_width_m) +
                                " m must be finite with 0 <= min_width_m <= max_width_m");
  }
  if (!(query.max_cone_angle_rad > 0.0) || !(query.max_cone_angle_rad < std::numbers::pi / 2)) {
    throw std::invalid_argument("GraspLineQuery: max_cone_angle_rad = " +
                                model::FormatG(query.max_cone_angle_rad) + " must be in (0, pi/2)");
  }
  const model::TriangleMesh& mesh = impl_->mesh;
  // Cumulative areas of the non-degenerate triangles, for area-weighted sampling.
  std::vector<double> cumulative;
  std::vector<std::size_t> index;
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vector3d a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Vector3d b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Vector3d c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 1e-14)) continue;
    total += area;
    cumulative.push_back(total);
    index.push_back(t);
  }
  std::vector<GraspLine> out;
  if (cumulative.empty()) return out;
  const double cos_max = std::cos(query.max_cone_angle_rad);
  // A 64-bit linear congruential generator (Knuth's MMIX constants): the same samples on
  // every platform, unlike the standard library's distributions.
  std::uint64_t state = 0x9E3779B97F4A7C15ull ^ query.seed;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  constexpr double kInside_m = 1e-6;
  for (int s = 0; s < query.samples; ++s) {
    const double pick = uniform() * total;
    const std::size_t k = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const auto& tri = mesh.triangles[index[std::min(k, index.size() - 1)]];
    const Vector3d a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Vector3d b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Vector3d c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    double u = uniform(), v = uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Vector3d p = a + u * (b - a) + v * (c - a);
    const Vector3d n = (b - a).cross(c - a).normalized();
    std::array<Vector3d, 2> dirs{-n, Vector3d(-n.x(), -n.y(), 0.0)};
    for (int j = 0; j < 2; ++j) {
      Vector3d d = dirs[static_cast<std::size_t>(j)];
      if (j == 1 && (d.norm() < 0.2 || std::abs(n.z()) < 1e-9)) continue;  // none, or = −n
      d.normalize();
      if (-d.dot(n) < cos_max) continue;
      const std::optional<RayHit> hit = CastRay(p + kInside_m * d, d, query.max_width_m);
      if (!hit || hit->entering) continue;
      const double width = hit->distance_m + kInside_m;
      if (width < query.min_width_m || width > query.max_width_m) continue;
      const double cos_exit = hit->normal_O.dot(d);
      if (cos_exit < cos_max) continue;
      GraspLine line;
      line.entry_O_m = p;
      line.entry_normal_O = n;
      line.exit_O_m = hit->p_O_m;
      line.exit_normal_O = hit->normal_O;
      line.direction_O = d;
      line.width_m = width;
      line.cone_angle_rad = std::acos(std::clamp(std::min(-d.dot(n), cos_exit), -1.0, 1.0));
      out.push_back(line);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const GraspLine& x, const GraspLine& y) {
    return x.cone_angle_rad < y.cone_angle_rad;
  });
  return out;
}

}  // namespace vsg::planner
