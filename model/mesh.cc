#include "model/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "model/format.h"
#include "model/mesh_topology.h"

namespace vsg::model {
namespace {

using internal::EdgeUse;

constexpr double kDegenerateRatio = 1e-10;
// A closed mesh whose |signed volume| is below this fraction of (largest extent)³ is flat.
constexpr double kFlatVolumeRatio = 1e-12;
// How many shells a kMultipleShells message lists.
constexpr int kShellsListed = 5;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

bool WellIndexed(const std::array<int, 3>& t, int num_vertices) {
  for (int i : t) {
    if (i < 0 || i >= num_vertices) return false;
  }
  return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
}

// Volume, first moment and second moment (∫ x xᵀ dV) of the solid about a reference point,
// as the signed sum of the tetrahedra (r, a, b, c). For a tetrahedron with one corner at the
// origin and the others at a, b, c: V = a·(b×c)/6, ∫x dV = V (a+b+c)/4 and
// ∫x xᵀ dV = V/20 (a aᵀ + b bᵀ + c cᵀ + (a+b+c)(a+b+c)ᵀ).
struct Moments {
  double volume{0.0};
  Eigen::Vector3d first{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d second{Eigen::Matrix3d::Zero()};
};

Moments CalcMoments(const TriangleMesh& mesh, const Eigen::Vector3d& r, bool with_second) {
  Moments m;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])] - r;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])] - r;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])] - r;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d s = a + b + c;
    m.volume += v;
    m.first += (v / 4.0) * s;
    if (with_second) {
      m.second += (v / 20.0) *
                  (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  return m;
}

void CheckMassPreconditions(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices.size());
  if (mesh.triangles.empty()) {
    throw std::invalid_argument("mass properties: the mesh has no triangles");
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw std::invalid_argument("mass properties: vertex " + std::to_string(i) +
                                  " has a non-finite coordinate");
    }
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int v : mesh.triangles[i]) {
      if (v < 0 || v >= n) {
        throw std::invalid_argument("mass properties: triangle " + std::to_string(i) +
                                    " refers to vertex " + std::to_string(v) + " of " +
                                    std::to_string(n));
      }
    }
  }
}

// Volume, centre of mass and the inertia about it per unit density.
MassProperties CalcUnitDensityProperties(const TriangleMesh& mesh) {
  CheckMassPreconditions(mesh);
  Eigen::Vector3d lo = mesh.vertices.front();
  Eigen::Vector3d hi = lo;
  for (const auto& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Pass 1 about the box centre gives the centroid; pass 2 about the centroid gives the second
  // moment without the cancellation a far-away reference would cause.
  const Moments m1 = CalcMoments(mesh, 0.5 * (lo + hi), false);
  if (!(m1.volume > 0.0)) {
    throw std::invalid_argument("mass properties: the mesh encloses a non-positive volume (" +
                                FormatG(m1.volume, 4) +
                                " m³); it must be closed and oriented outward");
  }
  const Eigen::Vector3d centroid = 0.5 * (lo + hi) + m1.first / m1.volume;
  const Moments m2 = CalcMoments(mesh, centroid, true);
  // The second pass's first moment is ~0; remove its residual exactly (parallel-axis theorem).
  const Eigen::Vector3d d = m2.first / m2.volume;
  const Eigen::Matrix3d C = m2.second - m2.volume * d * d.transpose();
  MassProperties out;
  out.volume_m3 = m2.volume;
  out.mass_kg = m2.volume;
  out.p_OCm_m = centroid + d;
  out.I_Cm_kg_m2 = C.trace() * Eigen::Matrix3d::Identity() - C;
  out.I_Cm_kg_m2 = 0.5 * (out.I_Cm_kg_m2 + out.I_Cm_kg_m2.transpose()).eval();
  return out;
}

// Whether q lies inside the closed shell made of `triangles`: the parity of ray crossings,
// by majority over three skew directions so a ray grazing an edge cannot decide alone.
bool InsideShell(const TriangleMesh& mesh, const std::vector<int>& triangles,
                 const Eigen::Vector3d& q) {
  static const std::array<Eigen::Vector3d, 3> kDirections{
      Eigen::Vector3d(0.5377, 0.3134, 0.7826).normalized(),
      Eigen::Vector3d(-0.6412, 0.7093, 0.2931).normalized(),
      Eigen::Vector3d(0.1729, -0.8521, -0.4937).normalized()};
  int votes = 0;
  for (const Eigen::Vector3d& d : kDirections) {
    int hits = 0;
    for (int t : triangles) {
      const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
      hits += internal::RayCrossesTriangle(q, d, mesh.vertices[static_cast<std::size_t>(tri[0])],
                                           mesh.vertices[static_cast<std::size_t>(tri[1])],
                                           mesh.vertices[static_cast<std::size_t>(tri[2])])
                  ? 1
                  : 0;
    }
    votes += hits % 2;
  }
  return votes >= 2;
}

}  // namespace

std::string_view ToString(MeshDefect defect) { return kMeshDefectNames.Name(defect); }

bool IsDegenerateTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) return true;
  const double longest_sq =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return (b - a).cross(c - a).norm() <= kDegenerateRatio * longest_sq;
}

MeshReport ValidateMesh(const TriangleMesh& mesh) {
  MeshReport r;
  const int nv = static_cast<int>(mesh.vertices.size());
  const int nt = static_cast<int>(mesh.triangles.size());
  r.num_vertices = nv;
  r.num_triangles = nt;
  auto add = [&r](MeshDefect d, std::string message) {
    r.issues.push_back({d, std::move(message)});
  };
  if (nv == 0 || nt == 0) {
    add(MeshDefect::kEmpty, "the mesh is empty (" + Plural(nv, "vertex", "vertices") + ", " +
                                Plural(nt, "triangle", "triangles") +
                                "): an object needs a closed surface");
    return r;
  }

  // Vertices.
  int first_non_finite = -1;
  std::vector<char> finite(static_cast<std::size_t>(nv), 1);
  for (int i = 0; i < nv; ++i) {
    if (!mesh.vertices[static_cast<std::size_t>(i)].allFinite()) {
      finite[static_cast<std::size_t>(i)] = 0;
      ++r.non_finite_vertices;
      if (first_non_finite < 0) first_non_finite = i;
    }
  }
  if (r.non_finite_vertices > 0) {
    add(MeshDefect::kNonFiniteVertex, Plural(r.non_finite_vertices, "vertex has", "vertices have") +
                                          " a NaN or infinite coordinate (first: vertex " +
                                          std::to_string(first_non_finite) +
                                          "): every coordinate must be a finite number");
  }

  // Triangles: indices, then geometry of the well-indexed ones.
  std::vector<char> good(static_cast<std::size_t>(nt), 1);
  int first_bad = -1;
  int first_degenerate = -1;
  bool any_geometry = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
    if (!WellIndexed(tri, nv)) {
      good[static_cast<std::size_t>(t)] = 0;
      ++r.bad_index_triangles;
      if (first_bad < 0) first_bad = t;
      continue;
    }
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    const bool all_finite = finite[static_cast<std::size_t>(tri[0])] &&
                            finite[static_cast<std::size_t>(tri[1])] &&
                            finite[static_cast<std::size_t>(tri[2])];
    if (!all_finite) continue;
    any_geometry = true;
    lo = lo.cwiseMin(a).cwiseMin(b).cwiseMin(c);
    hi = hi.cwiseMax(a).cwiseMax(b).cwiseMax(c);
    r.surface_area_m2 += 0.5 * (b - a).cross(c - a).norm();
    if (IsDegenerateTriangle(a, b, c)) {
      ++r.degenerate_triangles;
      if (first_degenerate < 0) first_degenerate = t;
    }
  }
  if (r.bad_index_triangles > 0) {
    const auto& tri = mesh.triangles[static_cast<std::size_t>(first_bad)];
    add(MeshDefect::kBadIndex, Plural(r.bad_index_triangles, "triangle has", "triangles have") +
                                   " an out-of-range or repeated vertex index (first: triangle " +
                                   std::to_string(first_bad) + " = (" + std::to_string(tri[0]) +
                                   ", " + std::to_string(tri[1]) + ", " + std::to_string(tri[2]) +
                                   ") with " + Plural(nv, "vertex", "vertices") +
                                   "): indices must be distinct and in [0, vertices)");
  }
  if (r.degenerate_triangles > 0) {
    r.warnings.push_back(
        {MeshDefect::kDegenerateTriangle,
         Plural(r.degenerate_triangles, "degenerate triangle", "degenerate triangles") +
             " (zero or near-zero area; first: triangle " + std::to_string(first_degenerate) +
             "): they enclose nothing but have no normal; contact code must skip them"});
  }
  if (any_geometry) {
    r.min_corner_m = lo;
    r.max_corner_m = hi;
  }

  // Edges: sort the directed uses by undirected key and walk the groups.
  const std::vector<EdgeUse> uses =
      internal::SortedEdgeUses(mesh, [&](std::size_t t) { return good[t] != 0; });
  internal::DisjointSets shells(static_cast<std::size_t>(nt));
  std::uint64_t first_non_manifold = 0;
  int first_non_manifold_count = 0;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    int forward = 0;
    while (j < uses.size() && uses[j].key == uses[i].key) {
      forward += uses[j].forward ? 1 : 0;
      shells.Union(uses[i].triangle, uses[j].triangle);
      ++j;
    }
    const int count = static_cast<int>(j - i);
    ++r.num_edges;
    if (count == 1) {
      ++r.boundary_edges;
    } else if (count > 2) {
      if (r.non_manifold_edges == 0) {
        first_non_manifold = uses[i].key;
        first_non_manifold_count = count;
      }
      ++r.non_manifold_edges;
    } else if (forward != 1) {
      ++r.inconsistent_edges;
    }
    i = j;
  }
  if (r.boundary_edges > 0) {
    add(MeshDefect::kOpen, Plural(r.boundary_edges, "boundary edge", "boundary edges") +
                               ": the surface must be closed (every edge shared by exactly "
                               "two triangles)");
  }
  if (r.non_manifold_edges > 0) {
    add(MeshDefect::kNonManifoldEdge,
        Plural(r.non_manifold_edges, "non-manifold edge", "non-manifold edges") +
            " (first: vertices " + std::to_string(first_non_manifold >> 32) + "-" +
            std::to_string(first_non_manifold & 0xffffffffu) + ", shared by " +
            std::to_string(first_non_manifold_count) +
            " triangles): an edge may join at most two triangles");
  }
  if (r.inconsistent_edges > 0) {
    add(MeshDefect::kInconsistentOrientation,
        Plural(r.inconsistent_edges, "edge is", "edges are") +
            " traversed in the same direction by both " +
            (r.inconsistent_edges == 1 ? "of its triangles" : "triangles on them") +
            ": neighbouring triangles must be oriented consistently (counter-clockwise seen "
            "from outside)");
  }

  // Shells, each with its signed volume about the box centre.
  const Eigen::Vector3d ref =
      any_geometry ? Eigen::Vector3d(0.5 * (lo + hi)) : Eigen::Vector3d::Zero();
  std::vector<int> root_to_shell(static_cast<std::size_t>(nt), -1);
  std::vector<int> shell_count;
  std::vector<double> shell_volume;
  std::vector<std::vector<int>> shell_members;
  for (int t = 0; t < nt; ++t) {
    if (!good[static_cast<std::size_t>(t)]) continue;
    const int root = shells.Find(t);
    int& s = root_to_shell[static_cast<std::size_t>(root)];
    if (s < 0) {
      s = static_cast<int>(shell_count.size());
      shell_count.push_back(0);
      shell_volume.push_back(0.0);
      shell_members.emplace_back();
    }
    ++shell_count[static_cast<std::size_t>(s)];
    shell_members[static_cast<std::size_t>(s)].push_back(t);
    const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(tri[0])] - ref;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(tri[1])] - ref;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(tri[2])] - ref;
    shell_volume[static_cast<std::size_t>(s)] += a.dot(b.cross(c)) / 6.0;
  }
  r.shells = static_cast<int>(shell_count.size());
  std::vector<int> order(shell_count.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return shell_count[static_cast<std::size_t>(x)] > shell_count[static_cast<std::size_t>(y)];
  });
  for (int s : order) {
    r.shell_triangles.push_back(shell_count[static_cast<std::size_t>(s)]);
    r.shell_volumes_m3.push_back(shell_volume[static_cast<std::size_t>(s)]);
    r.signed_volume_m3 += shell_volume[static_cast<std::size_t>(s)];
  }
  if (r.non_finite_vertices > 0) r.signed_volume_m3 = std::numeric_limits<double>::quiet_NaN();
  if (r.shells > 1) {
    std::string list;
    for (int i = 0; i < std::min(r.shells, kShellsListed); ++i) {
      if (!list.empty()) list += ", ";
      list += Plural(r.shell_triangles[static_cast<std::size_t>(i)], "triangle", "triangles") +
              " enclosing " + FormatG(r.shell_volumes_m3[static_cast<std::size_t>(i)], 4) + " m³";
    }
    if (r.shells > kShellsListed) list += ", ...";
    r.warnings.push_back(
        {MeshDefect::kMultipleShells,
         std::to_string(r.shells) + " disjoint shells (" + list +
             "): they move as one rigid object; split the file if they are separate objects"});
  }

  const double extent = any_geometry ? (hi - lo).maxCoeff() : 0.0;
  const bool sound_topology = r.non_finite_vertices == 0 && r.bad_index_triangles == 0 &&
                              r.boundary_edges == 0 && r.non_manifold_edges == 0 &&
                              r.inconsistent_edges == 0;
  if (sound_topology && r.signed_volume_m3 <= kFlatVolumeRatio * extent * extent * extent) {
    if (r.signed_volume_m3 < 0.0 &&
        -r.signed_volume_m3 > kFlatVolumeRatio * extent * extent * extent) {
      add(MeshDefect::kNonPositiveVolume,
          "signed volume " + FormatG(r.signed_volume_m3, 4) +
              " m³ is negative: the mesh is inside out (triangles clockwise seen from "
              "outside); reverse the vertex order of every triangle");
    } else {
      add(MeshDefect::kNonPositiveVolume, "signed volume " + FormatG(r.signed_volume_m3, 4) +
                                              " m³: the closed surface encloses no volume "
                                              "(it is flat)");
    }
  } else if (sound_topology && r.shells > 1) {
    // Each shell must face outward if it lies inside an even number of others (a solid) and
    // inward if odd (a cavity); otherwise the volume is miscounted.
    const std::size_t ns = shell_members.size();
    std::vector<Eigen::Vector3d> box_lo(ns, Eigen::Vector3d::Constant(kInf));
    std::vector<Eigen::Vector3d> box_hi(ns, Eigen::Vector3d::Constant(-kInf));
    for (std::size_t s = 0; s < ns; ++s) {
      for (int t : shell_members[s]) {
        for (int v : mesh.triangles[static_cast<std::size_t>(t)]) {
          box_lo[s] = box_lo[s].cwiseMin(mesh.vertices[static_cast<std::size_t>(v)]);
          box_hi[s] = box_hi[s].cwiseMax(mesh.vertices[static_cast<std::size_t>(v)]);
        }
      }
    }
    int wrong = 0;
    int first_wrong = -1;
    int first_depth = 0;
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& t0 = mesh.triangles[static_cast<std::size_t>(shell_members[s][0])];
      const Eigen::Vector3d q = (mesh.vertices[static_cast<std::size_t>(t0[0])] +
                                 mesh.vertices[static_cast<std::size_t>(t0[1])] +
                                 mesh.vertices[static_cast<std::size_t>(t0[2])]) /
                                3.0;
      int depth = 0;
      for (std::size_t o = 0; o < ns; ++o) {
        if (o == s || (q.array() < box_lo[o].array()).any() ||
            (q.array() > box_hi[o].array()).any()) {
          continue;
        }
        depth += InsideShell(mesh, shell_members[o], q) ? 1 : 0;
      }
      if ((shell_volume[s] > 0.0) != (depth % 2 == 0)) {
        if (first_wrong < 0) {
          first_wrong = static_cast<int>(s);
          first_depth = depth;
        }
        ++wrong;
      }
    }
    if (wrong > 0) {
      const auto f = static_cast<std::size_t>(first_wrong);
      add(MeshDefect::kNonPositiveVolume,
          std::to_string(wrong) + " of " + std::to_string(r.shells) +
              " shells face the wrong way for their nesting (first: " +
              Plural(shell_count[f], "triangle", "triangles") + " enclosing " +
              FormatG(shell_volume[f], 4) + " m³ inside " +
              Plural(first_depth, "other shell", "other shells") +
              "): a solid's surface must face outward, a cavity's (inside an odd number of "
              "shells) inward");
    }
  }

  if (any_geometry && r.non_finite_vertices == 0) {
    const std::string size = "largest extent " + FormatG(extent, 4) + " m";
    if (extent > kMaxPlausibleExtent_m) {
      const double scaled = extent * 1e-3;
      if (scaled >= kMinPlausibleExtent_m && scaled <= kMaxPlausibleExtent_m) {
        add(MeshDefect::kImplausibleSize,
            size + " is above " + FormatG(kMaxPlausibleExtent_m, 4) +
                " m: the mesh is probably in millimetres, scale by 0.001 (it would be " +
                FormatG(scaled * 1e3, 4) + " mm)");
      } else {
        add(MeshDefect::kImplausibleSize, size + " is above " + FormatG(kMaxPlausibleExtent_m, 4) +
                                              " m: far too large for a graspable object");
      }
    } else if (extent < kMinPlausibleExtent_m) {
      add(MeshDefect::kImplausibleSize, size + " is below " + FormatG(kMinPlausibleExtent_m, 4) +
                                            " m: far too small for a graspable object "
                                            "(coordinates must be in metres)");
    }
  }
  return r;
}

MassProperties CalcMassPropertiesFromDensity(const TriangleMesh& mesh, double density_kg_per_m3) {
  if (!std::isfinite(density_kg_per_m3) || density_kg_per_m3 <= 0.0) {
    throw std::invalid_argument("mass properties: density_kg_per_m3 = " +
                                FormatG(density_kg_per_m3, 4) + " must be finite and positive");
  }
  MassProperties out = CalcUnitDensityProperties(mesh);
  out.mass_kg = density_kg_per_m3 * out.volume_m3;
  out.I_Cm_kg_m2 *= density_kg_per_m3;
  return out;
}

MassProperties CalcMassPropertiesFromMass(const TriangleMesh& mesh, double mass_kg) {
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    throw std::invalid_argument("mass properties: mass_kg = " + FormatG(mass_kg, 4) +
                                " must be finite and positive");
  }
  MassProperties out = CalcUnitDensityProperties(mesh);
  out.I_Cm_kg_m2 *= mass_kg / out.volume_m3;
  out.mass_kg = mass_kg;
  return out;
}

}  // namespace vsg::model
