#pragma once
/// @file
/// Edge and connectivity bookkeeping shared by mesh validation (model) and mesh repair
/// (datasets). Internal: not part of the stable API.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "model/disjoint_sets.h"
#include "model/mesh.h"

namespace vsg::model::internal {

/// Möller–Trumbore: does the ray q + s·d, s > 0, cross the triangle (a, b, c)? (The parity of
/// such crossings tells inside from outside: mesh validation and mesh repair.)
inline bool RayCrossesTriangle(const Eigen::Vector3d& q, const Eigen::Vector3d& d,
                               const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d s = q - a;
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = d.dot(qv) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(qv) / det > 0.0;
}

/// One directed use of an undirected edge by a triangle.
struct EdgeUse {
  std::uint64_t key;  ///< EdgeKey of the edge
  int triangle;       ///< index of the triangle using it
  bool forward;       ///< the triangle traverses min vertex → max vertex
  bool operator<(const EdgeUse& o) const {
    return key != o.key ? key < o.key : triangle < o.triangle;
  }
};

/// (min vertex << 32) | max vertex. Preconditions: u, v ≥ 0.
inline std::uint64_t EdgeKey(int u, int v) {
  return (static_cast<std::uint64_t>(std::min(u, v)) << 32) |
         static_cast<std::uint64_t>(std::max(u, v));
}

/// The three edge uses of every triangle t with keep(t), sorted by (key, triangle).
/// Precondition: the kept triangles index existing vertices.
template <typename Keep>
std::vector<EdgeUse> SortedEdgeUses(const TriangleMesh& mesh, Keep keep) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!keep(t)) continue;
    const auto& tri = mesh.triangles[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const int u = tri[k];
      const int v = tri[(k + 1) % 3];
      uses.push_back({EdgeKey(u, v), static_cast<int>(t), u < v});
    }
  }
  std::sort(uses.begin(), uses.end());
  return uses;
}

/// SortedEdgeUses of every triangle.
inline std::vector<EdgeUse> SortedEdgeUses(const TriangleMesh& mesh) {
  return SortedEdgeUses(mesh, [](std::size_t) { return true; });
}

/// [begin, end) of the uses of one undirected edge in `uses` (sorted).
inline std::pair<std::size_t, std::size_t> EdgeRange(const std::vector<EdgeUse>& uses,
                                                     std::uint64_t key) {
  const auto lo = std::lower_bound(uses.begin(), uses.end(), EdgeUse{key, -1, false});
  auto hi = lo;
  while (hi != uses.end() && hi->key == key) ++hi;
  return {static_cast<std::size_t>(lo - uses.begin()), static_cast<std::size_t>(hi - uses.begin())};
}

}  // namespace vsg::model::internal
