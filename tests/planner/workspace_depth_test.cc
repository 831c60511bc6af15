// The placement scan's neighbour count (planner/plan_stages.h Workspace::Count27, a dense grid
// filled once) against a direct count over the occupied voxels' set, at points inside, at the
// edge of and outside the occupied region.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "planner/plan_stages.h"

namespace vsg::planner::internal {
namespace {

int CountByLookup(const std::set<std::int64_t>& occupied, const Eigen::Vector3d& p) {
  const auto c = Workspace::Cell(p);
  int n = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        n += static_cast<int>(occupied.count(Workspace::Key(c[0] + dx, c[1] + dy, c[2] + dz)));
  return n;
}

TEST(WorkspaceDepthTest, Count27AgreesWithADirectCountOverTheOccupiedVoxels) {
  std::mt19937 rng(7);
  // A thick spherical shell of voxels off the origin, with negative indices, as a fingertip
  // workspace in the hand frame has: 40 mm to 90 mm from a centre at (-30, 50, 120) mm.
  const Eigen::Vector3d centre_m(-0.03, 0.05, 0.12);
  Workspace w;
  std::set<std::int64_t> occupied;
  // Every voxel whose centre lies in the shell, but one in ten left out (holes), in a shuffled
  // order.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto lo = Workspace::Cell(centre_m - Eigen::Vector3d::Constant(0.1));
  const auto hi = Workspace::Cell(centre_m + Eigen::Vector3d::Constant(0.1));
  for (int ix = lo[0]; ix <= hi[0]; ++ix)
    for (int iy = lo[1]; iy <= hi[1]; ++iy)
      for (int iz = lo[2]; iz <= hi[2]; ++iz) {
        const std::int64_t key = Workspace::Key(ix, iy, iz);
        const double r = (Workspace::Centre(key) - centre_m).norm();
        if (r < 0.04 || r > 0.09 || u(rng) < 0.1) continue;
        occupied.insert(key);
        w.keys.push_back(key);
      }
  std::shuffle(w.keys.begin(), w.keys.end(), rng);
  ASSERT_GT(w.keys.size(), 1000u);
  w.FillDepth();
  int nonzero = 0, full = 0;
  std::uniform_real_distribution<double> wide(-0.13, 0.13);
  for (int i = 0; i < 50000; ++i) {
    const Eigen::Vector3d p = centre_m + Eigen::Vector3d(wide(rng), wide(rng), wide(rng));
    const int expected = CountByLookup(occupied, p);
    ASSERT_EQ(w.Count27(p), expected) << "at " << p.transpose();
    nonzero += expected > 0;
    full += expected == 27;
  }
  // The samples covered empty space, the shell's edges and its interior.
  EXPECT_GT(nonzero, 5000);
  EXPECT_GT(full, 100);
  EXPECT_LT(nonzero, 45000);
}

TEST(WorkspaceDepthTest, AnEmptyWorkspaceCountsNothing) {
  Workspace w;
  w.FillDepth();
  EXPECT_EQ(w.Count27(Eigen::Vector3d::Zero()), 0);
  EXPECT_EQ(w.Count27(Eigen::Vector3d(-1.0, 2.0, 3.0)), 0);
}

}  // namespace
}  // namespace vsg::planner::internal
