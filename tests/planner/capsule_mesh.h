#pragma once
// A capsule mesh for the tests that need an object which does not stand upright (it rests on
// its round end, its centre of mass above that end's centre of curvature): the planner's rest
// pose and the simulated object at rest.

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "model/mesh.h"

namespace vsg::planner::test {

// A closed capsule mesh along z (radius r, total height h, `seg` sides), standing on its lower
// round end at z = 0.
inline model::TriangleMesh CapsuleMesh(double r, double h, int rings_half, int seg) {
  model::TriangleMesh m;
  std::vector<std::pair<double, double>> lat;  // (radius, z) from the bottom up
  for (int i = 1; i <= rings_half; ++i) {
    const double a = 0.5 * std::numbers::pi * i / rings_half;
    lat.emplace_back(r * std::sin(a), r - r * std::cos(a));
  }
  for (int i = 0; i < rings_half; ++i) {
    const double a = 0.5 * std::numbers::pi * i / rings_half;
    lat.emplace_back(r * std::cos(a), h - r + r * std::sin(a));
  }
  m.vertices.emplace_back(0, 0, 0);
  for (const auto& [rr, z] : lat) {
    for (int j = 0; j < seg; ++j) {
      const double t = 2.0 * std::numbers::pi * j / seg;
      m.vertices.emplace_back(rr * std::cos(t), rr * std::sin(t), z);
    }
  }
  m.vertices.emplace_back(0, 0, h);
  const int n = static_cast<int>(lat.size());
  auto idx = [&](int i, int j) { return 1 + i * seg + (j % seg); };
  for (int j = 0; j < seg; ++j) m.triangles.push_back({0, idx(0, j + 1), idx(0, j)});
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < seg; ++j) {
      m.triangles.push_back({idx(i, j), idx(i, j + 1), idx(i + 1, j + 1)});
      m.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i + 1, j)});
    }
  }
  const int top = static_cast<int>(m.vertices.size()) - 1;
  for (int j = 0; j < seg; ++j) m.triangles.push_back({top, idx(n - 1, j), idx(n - 1, j + 1)});
  return m;
}

}  // namespace vsg::planner::test
