#pragma once
/// @file
/// Edge and connectivity bookkeeping shared by mesh validation (model) and mesh repair
/// (datasets). Internal: not part of the stable API.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "model/mesh.h"

namespace vsg::model::internal {

/// Union-find with path halving over 0 … n − 1; the representative of a set is its smallest
/// member.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      auto& p = parent_[static_cast<std::size_t>(x)];
      p = parent_[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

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
