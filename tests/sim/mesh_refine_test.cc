#include "sim/mesh_refine.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

double SignedVolume(const model::TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  return v;
}

TEST(RefineMeshTest, SplitsLongEdgesAndKeepsTheMeshClosedAndItsVolume) {
  const model::TriangleMesh coarse = testing::PrismMesh(0.025, 0.2, 16);
  const model::TriangleMesh fine = internal::RefineMesh(coarse, 0.005);
  EXPECT_GT(fine.triangles.size(), 20 * coarse.triangles.size());
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : fine.triangles) {
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      EXPECT_LE((fine.vertices[a] - fine.vertices[b]).norm(), 0.005 + 1e-12);
      ++directed[{a, b}];
    }
  }
  // Closed and consistently oriented: every directed edge once, its reverse once.
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
  }
  EXPECT_NEAR(SignedVolume(fine), SignedVolume(coarse), 1e-15);
}

}  // namespace
}  // namespace vsg::sim
