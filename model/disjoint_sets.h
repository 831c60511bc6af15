#pragma once
/// @file
/// Union-find, shared by the mesh topology (model/mesh_topology.h: edge-connected shells) and the
/// simulator's joint blocks (sim/plant_builder.cc). Internal: not part of the stable API. C++17
/// (the Simbody translation units include it).

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace vsg::model::internal {

/// Union-find with path halving over 0 … n − 1; the representative of a set is its smallest
/// member.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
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

}  // namespace vsg::model::internal
