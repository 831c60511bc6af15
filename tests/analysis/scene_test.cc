#include "analysis/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "datasets/catalogue.h"
#include "datasets/plans.h"

namespace vsg::analysis {
namespace {

double ShoelaceArea(const std::vector<std::array<double, 2>>& p) {
  double twice = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * twice;
}

TEST(SceneTest, GlueStickSceneHasTheCylinderFootprintAndUnitApproaches) {
  const datasets::LoadedPlan plan = datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top");
  const datasets::LoadedObject object = datasets::LoadObject("glue-stick");
  GridSpec grid;
  grid.range_x_m = grid.range_y_m = 0.02;
  grid.step_m = 0.01;
  grid.trials_per_cell = 3;
  const std::string text = MakeSceneJson(plan.plan, object.object, grid);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("hand"), "dlr-hit-ii");
  EXPECT_EQ(j.at("object"), "glue-stick");
  EXPECT_EQ(j.at("controllers"), (nlohmann::json{"adaptive", "non_adaptive"}));
  EXPECT_EQ(j.at("grid").at("trials_per_cell"), 3);
  EXPECT_EQ(j.at("grid").at("step_m"), 0.01);
  EXPECT_EQ(j.at("grid").at("refine_levels"), 0);
  // The φ30 mm stick stands upright: its outline from above is a circle of radius 15 mm
  // around the expected position (a polygon inscribed in it).
  std::vector<std::array<double, 2>> footprint;
  for (const auto& p : j.at("object_footprint_m")) {
    footprint.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    EXPECT_NEAR(std::hypot(footprint.back()[0], footprint.back()[1]), 0.015, 2e-4);
  }
  ASSERT_GE(footprint.size(), 12u);
  const double area = ShoelaceArea(footprint);
  EXPECT_GT(area, 0.0);  // counter-clockwise
  EXPECT_NEAR(area, std::numbers::pi * 0.015 * 0.015, 0.03 * std::numbers::pi * 0.015 * 0.015);
  const auto& tips = j.at("fingertips");
  ASSERT_EQ(tips.size(), 3u);
  EXPECT_EQ(tips.at(0).at("finger"), plan.plan.fingers.at(0).name);
  for (const auto& t : tips) {
    const auto& c = t.at("contact_m");
    const auto& a = t.at("approach_m");
    // Contacts lie on the stick's side: 15 mm from its axis.
    EXPECT_NEAR(std::hypot(c.at(0).get<double>(), c.at(1).get<double>()), 0.015, 1e-3);
    EXPECT_NEAR(std::hypot(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()),
                1.0, 1e-12);
  }
}

TEST(SceneTest, JsonTextHelpers) {
  EXPECT_EQ(JsonString("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(-0.0), "0");
  EXPECT_THROW((void)JsonNumber(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::analysis
