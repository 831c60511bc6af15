#include "model/polygon2d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace vsg::model {
namespace {

using Point2 = std::array<double, 2>;

double ShoelaceArea(const std::vector<Point2>& p) {
  double twice = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point2& a = p[i];
    const Point2& b = p[(i + 1) % p.size()];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * twice;
}

TEST(Polygon2dTest, HullOfASquareWithInteriorEdgeAndRepeatedPoints) {
  const std::vector<Point2> pts{{0, 0},   {1, 0},    {1, 1},     {0, 1}, {0.5, 0.5},
                                {0.5, 0}, {1, 0.25}, {0.2, 0.7}, {0, 0}};
  const std::vector<Point2> expected{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(ConvexHull2d(pts), expected);  // counter-clockwise from the lowest x, collinear dropped
}

TEST(Polygon2dTest, FewerThanThreeDistinctPointsComeBackSortedAndDeduplicated) {
  EXPECT_TRUE(ConvexHull2d({}).empty());
  EXPECT_EQ(ConvexHull2d({{2, 1}, {2, 1}}), (std::vector<Point2>{{2, 1}}));
  EXPECT_EQ(ConvexHull2d({{3, 0}, {1, 0}, {3, 0}}), (std::vector<Point2>{{1, 0}, {3, 0}}));
}

TEST(Polygon2dTest, RandomCloudLiesInsideItsHullWhoseAreaIsTheDiscs) {
  // Points on and inside a unit circle: the hull is the 64-gon of the boundary points (its area
  // analytic: n/2 sin(2 pi/n)), and every point lies on the left of every hull edge.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  std::vector<Point2> cloud;
  constexpr int kN = 64;
  for (int i = 0; i < kN; ++i) {
    const double t = 2.0 * std::numbers::pi * i / kN;
    cloud.push_back({std::cos(t), std::sin(t)});
  }
  for (int i = 0; i < 500; ++i) {
    const Point2 p{u(rng), u(rng)};
    if (std::hypot(p[0], p[1]) < 0.95) cloud.push_back(p);
  }
  const std::vector<Point2> h = ConvexHull2d(cloud);
  ASSERT_EQ(h.size(), static_cast<std::size_t>(kN));
  EXPECT_NEAR(ShoelaceArea(h), 0.5 * kN * std::sin(2.0 * std::numbers::pi / kN), 1e-12);
  for (const Point2& p : cloud) {
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Point2& a = h[i];
      const Point2& b = h[(i + 1) % h.size()];
      EXPECT_GE((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]), -1e-12);
    }
  }
}

}  // namespace
}  // namespace vsg::model
