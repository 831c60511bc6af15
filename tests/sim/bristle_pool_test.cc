// The lazy bristle pool (sim/bristle_pool.h) against its rules, on hand-placed bodies: a
// frictional pair takes a slot within 2 mm plus 3 ticks of its bodies' fastest point speed,
// gives it back beyond twice that once its bristle has relaxed below 1e-12 (listing a slot
// whose states are not exactly 0 for zeroing), the pool reports running out, and a larger pool
// adopting a smaller one continues its assignment. It includes Simbody headers, so its unit is
// compiled like sim's Simbody units (C++17, without NDEBUG; tests/sim/CMakeLists.txt).
#include "sim/bristle_pool.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <tuple>
#include <vector>

namespace vsg::sim::internal {
namespace {

using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;

constexpr double kTick = 1e-3;       // [s]
constexpr double kTipRadius = 0.01;  // [m]
constexpr double kSupportRadius = 0.001;

// Body 0 is Ground (the table plane z = 0), body 1 a fingertip sphere, body 2 an object resting
// on one support sphere. Pairs: 0 the tip on the table (frictional), 1 the support on the
// table (frictional), 2 the tip on the table again but frictionless (never a slot).
struct Scene {
  Scene() {
    ContactPair tip;
    tip.body1 = SimTK::MobilizedBodyIndex(1);
    tip.body2 = SimTK::MobilizedBodyIndex(0);
    tip.r1 = kTipRadius;
    tip.shape = PairShape::kTablePlane;
    tip.mu = 0.5;
    ContactPair support = tip;
    support.body1 = SimTK::MobilizedBodyIndex(2);
    support.r1 = kSupportRadius;
    ContactPair frictionless = tip;
    frictionless.mu = 0.0;
    pairs = {tip, support, frictionless};
    groups = GroupPairs(pairs);
    SetGap(1, 1.0);  // far away
    SetGap(2, 1.0);
  }
  // Places body b (1: the tip, 2: the support) so that its sphere is `gap` above the table.
  void SetGap(int b, double gap) {
    X[b] = Transform(Vec3(0, 0, (b == 1 ? kTipRadius : kSupportRadius) + gap));
  }
  std::vector<double> Reach() const { return {0.0, kTipRadius, kSupportRadius}; }
  bool Update(BristlePool& pool, bool release) {
    return pool.Update(X.data(), V.data(), pairs, groups, z.data(), release);
  }

  std::vector<ContactPair> pairs;
  std::vector<PairGroup> groups;
  std::vector<Transform> X{3, Transform()};
  std::vector<SpatialVec> V{3, SpatialVec(Vec3(0), Vec3(0))};
  std::vector<double> z = std::vector<double>(2 * kBristleStates, 0.0);
};

TEST(BristlePoolTest, HandsOutSlotsWithinTwoMillimetresAtRest) {
  Scene s;
  BristlePool pool(2, s.Reach(), kTick);
  s.SetGap(1, 1.9e-3);
  s.SetGap(2, 2.1e-3);
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_EQ(s.pairs[0].z_offset, 0) << "slot 0 goes first";
  EXPECT_EQ(s.pairs[1].z_offset, -1) << "2.1 mm is beyond the 2 mm margin of bodies at rest";
  EXPECT_EQ(s.pairs[2].z_offset, -1) << "a frictionless pair holds no states";
  EXPECT_EQ(pool.used(), 1);
  EXPECT_EQ(pool.assignments(), 1);
  s.SetGap(2, 1.9e-3);
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_EQ(s.pairs[1].z_offset, kBristleStates);
  EXPECT_EQ(pool.used(), 2);
  EXPECT_EQ(pool.peak_used(), 2);
  EXPECT_EQ(pool.assignments(), 2);
}

TEST(BristlePoolTest, MarginGrowsByThreeTicksOfTheFastestPointSpeed) {
  // The support 2.5 mm above the table: the margin 2 mm + 3 ms × speed reaches it from a
  // speed of 0.5 mm / 3 ms = 0.1667 m/s.
  const double gap = 2.5e-3;
  for (const auto& [v, w, expect_slot] : std::vector<std::tuple<double, double, bool>>{
           {0.15, 0.0, false},   // margin 2.45 mm
           {0.18, 0.0, true},    // margin 2.54 mm
           {0.0, 150.0, false},  // |ω| × reach = 0.15 m/s
           {0.0, 180.0, true},   // 0.18 m/s
           {0.1, 80.0, true},    // 0.1 + 0.08 m/s: the two add
       }) {
    Scene s;
    BristlePool pool(2, s.Reach(), kTick);
    s.SetGap(2, gap);
    s.V[2] = SpatialVec(Vec3(w, 0, 0), Vec3(0, 0, -v));
    ASSERT_TRUE(s.Update(pool, true));
    EXPECT_EQ(s.pairs[1].z_offset >= 0, expect_slot) << "v " << v << " m/s, w " << w << " rad/s";
  }
}

TEST(BristlePoolTest, GivesBackARelaxedSlotBeyondTwiceTheMargin) {
  Scene s;
  BristlePool pool(2, s.Reach(), kTick);
  s.SetGap(1, 1e-3);
  ASSERT_TRUE(s.Update(pool, true));
  ASSERT_EQ(s.pairs[0].z_offset, 0);
  // Between the margin and twice the margin: kept (hysteresis).
  s.SetGap(1, 3.9e-3);
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_EQ(s.pairs[0].z_offset, 0);
  // Beyond twice the margin, the bristle not yet relaxed (2e-12 > 1e-12): kept.
  s.SetGap(1, 4.1e-3);
  s.z[2] = 2e-12;
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_EQ(s.pairs[0].z_offset, 0);
  // Relaxed, but release not asked for (the initial assignment): kept.
  s.z[2] = 5e-13;
  ASSERT_TRUE(s.Update(pool, false));
  EXPECT_EQ(s.pairs[0].z_offset, 0);
  EXPECT_TRUE(pool.to_zero().empty());
  // Released: the slot is free again and its states (not exactly 0) are listed for zeroing.
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_EQ(s.pairs[0].z_offset, -1);
  EXPECT_EQ(pool.used(), 0);
  EXPECT_EQ(pool.to_zero(), std::vector<int>{0});
  EXPECT_EQ(s.z[2], 5e-13) << "the pool only reads the states";
  // The list is the last update's only.
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_TRUE(pool.to_zero().empty());
  // A slot whose states are exactly 0 is given back without zeroing.
  s.SetGap(1, 1e-3);
  ASSERT_TRUE(s.Update(pool, true));
  ASSERT_EQ(s.pairs[0].z_offset, 0) << "the freed slot is handed out first again";
  s.SetGap(1, 5e-3);
  s.z[2] = 0.0;
  ASSERT_TRUE(s.Update(pool, true));
  EXPECT_EQ(s.pairs[0].z_offset, -1);
  EXPECT_TRUE(pool.to_zero().empty());
  EXPECT_EQ(pool.assignments(), 2);
  EXPECT_EQ(pool.peak_used(), 1);
}

TEST(BristlePoolTest, ReportsRunningOutAndAGrownPoolContinues) {
  Scene s;
  BristlePool small(1, s.Reach(), kTick);
  s.SetGap(1, 1e-3);
  s.SetGap(2, 1e-3);
  EXPECT_FALSE(s.Update(small, true)) << "two pairs within reach, one slot";
  EXPECT_EQ(s.pairs[0].z_offset, 0) << "the pair before the shortage keeps its slot";
  EXPECT_EQ(s.pairs[1].z_offset, -1);
  // The plant rebuilds with twice the slots and adopts the run: the same slot for pair 0, the
  // new slot for the pair that did not fit, one growth.
  std::vector<ContactPair> grown_pairs = s.pairs;
  for (ContactPair& p : grown_pairs) p.z_offset = -1;
  BristlePool grown(2, s.Reach(), kTick);
  grown.Adopt(small, &s.pairs, &grown_pairs, /*grown=*/true);
  EXPECT_EQ(grown_pairs[0].z_offset, 0);
  EXPECT_EQ(grown.growths(), 1);
  EXPECT_EQ(grown.assignments(), 1);
  s.pairs = grown_pairs;
  EXPECT_TRUE(s.Update(grown, true));
  EXPECT_EQ(s.pairs[0].z_offset, 0);
  EXPECT_EQ(s.pairs[1].z_offset, kBristleStates);
  EXPECT_EQ(grown.used(), 2);
  EXPECT_EQ(grown.assignments(), 2);
  // Pair lists of different sizes are not the same plant.
  std::vector<ContactPair> fewer(1);
  BristlePool other(2, s.Reach(), kTick);
  EXPECT_THROW(other.Adopt(grown, &s.pairs, &fewer, false), std::invalid_argument);
}

TEST(BristlePoolTest, NoPoolHandsOutNothing) {
  Scene s;
  BristlePool none;
  s.SetGap(1, 0.0);
  EXPECT_TRUE(s.Update(none, true));
  EXPECT_FALSE(none.lazy());
  EXPECT_EQ(s.pairs[0].z_offset, -1);
}

TEST(BristlePoolTest, RejectsAnEmptyPool) {
  try {
    BristlePool pool(0, {0.0}, kTick);
    FAIL() << "built a pool without slots";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "bristle pool: slots must be >= 1 (got 0)");
  }
}

}  // namespace
}  // namespace vsg::sim::internal
