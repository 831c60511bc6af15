#include "sim/mesh_refine.h"

#include <array>
#include <map>
#include <utility>

namespace vsg::sim::internal {

model::TriangleMesh RefineMesh(const model::TriangleMesh& mesh, double max_edge_m) {
  model::TriangleMesh out = mesh;
  const double limit2 = max_edge_m * max_edge_m;
  for (int pass = 0; pass < 40; ++pass) {
    std::map<std::pair<int, int>, int> mid;  // long edge (low, high) → midpoint vertex
    auto key = [](int a, int b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); };
    for (const auto& t : out.triangles) {
      for (int e = 0; e < 3; ++e) {
        const int a = t[e], b = t[(e + 1) % 3];
        if ((out.vertices[a] - out.vertices[b]).squaredNorm() > limit2) mid.emplace(key(a, b), -1);
      }
    }
    if (mid.empty()) break;
    for (auto& [edge, v] : mid) {
      v = static_cast<int>(out.vertices.size());
      out.vertices.push_back(0.5 * (out.vertices[edge.first] + out.vertices[edge.second]));
    }
    std::vector<std::array<int, 3>> next;
    next.reserve(out.triangles.size() * 3);
    for (const auto& t : out.triangles) {
      std::array<int, 3> m{};  // midpoint of edge (t[e], t[e+1]) or -1
      int splits = 0;
      for (int e = 0; e < 3; ++e) {
        const auto it = mid.find(key(t[e], t[(e + 1) % 3]));
        m[e] = it == mid.end() ? -1 : it->second;
        if (m[e] >= 0) ++splits;
      }
      if (splits == 0) {
        next.push_back(t);
      } else if (splits == 3) {
        next.push_back({t[0], m[0], m[2]});
        next.push_back({m[0], t[1], m[1]});
        next.push_back({m[2], m[1], t[2]});
        next.push_back({m[0], m[1], m[2]});
      } else if (splits == 1) {
        int e = 0;
        while (m[e] < 0) ++e;
        const int a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
        next.push_back({a, m[e], c});
        next.push_back({m[e], b, c});
      } else {
        // Two split edges; e is the unsplit one: (a, b) unsplit, (b, c) and (c, a) split.
        int e = 0;
        while (m[e] >= 0) ++e;
        const int a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
        const int mbc = m[(e + 1) % 3], mca = m[(e + 2) % 3];
        next.push_back({mca, mbc, c});
        // Quad a, b, mbc, mca: cut along the shorter diagonal.
        if ((out.vertices[a] - out.vertices[mbc]).squaredNorm() <
            (out.vertices[b] - out.vertices[mca]).squaredNorm()) {
          next.push_back({a, b, mbc});
          next.push_back({a, mbc, mca});
        } else {
          next.push_back({a, b, mca});
          next.push_back({b, mbc, mca});
        }
      }
    }
    out.triangles = std::move(next);
  }
  return out;
}

}  // namespace vsg::sim::internal
