#pragma once
// Solids of revolution for the planner tests (a cup, a bowl): meshes the tests write themselves.

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "model/mesh.h"

namespace vsg::planner::test {

// A solid of revolution about z from a closed profile (r, z) listed counter-clockwise in the
// (r, z) half-plane, whose first and last points lie on the axis (r = 0): a closed,
// outward-oriented triangle mesh with `segments` sectors.
inline model::TriangleMesh Revolve(const std::vector<std::pair<double, double>>& profile,
                                   int segments) {
  model::TriangleMesh mesh;
  // Vertex indices per profile point: one on the axis, else one per sector.
  std::vector<std::vector<int>> ring;
  for (const auto& [r, z] : profile) {
    std::vector<int> ids;
    if (r == 0.0) {
      ids.push_back(static_cast<int>(mesh.vertices.size()));
      mesh.vertices.emplace_back(0.0, 0.0, z);
    } else {
      for (int k = 0; k < segments; ++k) {
        const double a = 2 * std::numbers::pi * k / segments;
        ids.push_back(static_cast<int>(mesh.vertices.size()));
        mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
    }
    ring.push_back(ids);
  }
  auto at = [&](std::size_t i, int k) {
    return ring[i].size() == 1 ? ring[i][0] : ring[i][static_cast<std::size_t>(k % segments)];
  };
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
    for (int k = 0; k < segments; ++k) {
      const int a = at(i, k), b = at(i, k + 1), c = at(i + 1, k + 1), d = at(i + 1, k);
      // Counter-clockwise in (r, z), outward is to the right of the profile's direction t:
      // (b − a) × (c − a) ≈ e_φ × t, which is that side.
      if (a != b) mesh.triangles.push_back({a, b, c});
      if (c != d) mesh.triangles.push_back({a, c, d});
    }
  }
  return mesh;
}

}  // namespace vsg::planner::test
