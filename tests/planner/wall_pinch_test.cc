// BoundWallPinchHold (planner/wall_pinch.h) against the friction couple of a straight wall, worked
// out by hand, and against the moment bound of any two contacts; and the planner's refusal of a
// flared thin-walled bowl (the YCB bowl's proportions), which names the wall and its bound. Before
// planner/wall_pinch.h the planner refused that bowl with "a fingertip's face too short above its
// contact" (the lift-sag rule, planner/contact_support.h), a rule of contacts at its rim, and said
// nothing of the moment no pinch of its wall can hold (issue 15).

#include "planner/wall_pinch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/mesh_io.h"
#include "datasets/primitives.h"
#include "model/mesh.h"
#include "planner/plan.h"
#include "tests/expect_throws.h"
#include "tests/planner/plan_scene_cache.h"
#include "tests/planner/revolve_mesh.h"

namespace vsg::planner {
namespace {

// A tub: a straight wall of outer radius kR and thickness kW, kH tall, on a 4 mm bottom.
constexpr double kR = 0.065, kW = 0.002, kH = 0.06;

model::TriangleMesh Tub() {
  return test::Revolve(
      {{0.0, 0.0}, {kR, 0.0}, {kR, kH}, {kR - kW, kH}, {kR - kW, 0.004}, {0.0, 0.004}}, 192);
}

// A bowl of the YCB bowl's size (024_bowl: 159 mm across, 54 mm tall, a wall of about 1 mm):
// a cone shell from r = 45 mm at the bottom to 75 mm at the top, 50 mm tall, its inside 1.5 mm
// in from the outside horizontally (1.29 mm across the wall, 31 deg from vertical), on a 3 mm
// bottom.
model::TriangleMesh FlaredBowl() {
  const double slope = 0.6;  // dr / dz of the wall
  const double dr = 0.0015;
  return test::Revolve({{0.0, 0.0},
                        {0.045, 0.0},
                        {0.075, 0.05},
                        {0.075 - dr, 0.05},
                        {0.045 - dr + slope * 0.003, 0.003},
                        {0.0, 0.003}},
                       128);
}

// The straight wall, pinched across by two contacts (normals ∓x) d from the centre of mass: the
// force balance gives equal normal forces; the weight s W is carried by the friction forces f1,
// f2 (vertical), whose couple over the wall's thickness w balances the weight's moment about
// the midpoint: f1 + f2 = s W, (w / 2)(f1 − f2) = d s W, so f1 = s W (1/2 + d / w) ≤ μ F and the
// largest s is 2 μ F w / (W (w + 2 d)), the same at every height (the moment of a vertical force
// does not depend on where along it the centre of mass lies). The friction pyramid has an edge
// along the vertical tangent here (t1 = n.unitOrthogonal() is horizontal for a horizontal n), so
// the linear program reaches the cone's value.
TEST(WallPinchTest, StraightWallHoldsTheFrictionCouple) {
  const ObjectGeometry g(Tub());
  WallPinchQuery q;
  q.max_normal_force_N = 10.0;
  q.friction = 0.5;
  q.weight_N = 1.5;
  q.max_thickness_m = 0.02;
  const WallPinchBound b = BoundWallPinchHold(g, q);
  ASSERT_GT(b.crossings, 0);
  // Walls all round, from the bottom's top (4 mm) to the rim: the heights 2 mm apart from 2 mm
  // to 58 mm, 28 of them, 27 above the bottom, at every azimuth.
  EXPECT_NEAR(b.coverage, 27.0 / 29.0, 0.04);
  EXPECT_TRUE(IsVessel(b));
  EXPECT_NEAR(b.min_thickness_m, kW, 1e-5);
  EXPECT_NEAR(b.max_thickness_m, kW, 1e-5);
  // The midpoints lie on the wall's mid-surface, up to the 192-gon's sagitta (0.009 mm).
  const double d = kR - 0.5 * kW;
  EXPECT_NEAR(b.min_com_distance_m, d, 5e-5);
  EXPECT_NEAR(b.max_com_distance_m, d, 5e-5);
  const double expected = 2 * q.friction * q.max_normal_force_N * kW / (q.weight_N * (kW + 2 * d));
  EXPECT_NEAR(b.hold_factor, expected, 0.01 * expected);
  // Linear in the force: twice the force, twice the weight held.
  q.max_normal_force_N *= 2;
  EXPECT_NEAR(BoundWallPinchHold(g, q).hold_factor, 2 * expected, 0.02 * expected);
  // The refusal states the numbers (here: 0.0505 x the weight, 198 N would hold it).
  q.max_normal_force_N = 10.0;
  const std::string why = DescribeWallPinchRefusal(b, q);
  std::ostringstream factor;
  factor.precision(3);
  factor << b.hold_factor;
  EXPECT_NE(why.find("hold at most " + factor.str() + " x the weight"), std::string::npos) << why;
  EXPECT_NE(why.find("a wall 2-2 mm thick"), std::string::npos) << why;
}

// No vessel: a solid cylinder's axis lies in its material, no wall is crossed and nothing is said.
TEST(WallPinchTest, ASolidObjectHasNoWall) {
  const ObjectGeometry g(datasets::MakeCylinderMesh(0.03, 0.1, 0.005));
  const WallPinchBound b = BoundWallPinchHold(g, WallPinchQuery{});
  EXPECT_EQ(b.crossings, 0);
  EXPECT_FALSE(IsVessel(b));
  EXPECT_EQ(DescribeWallPinchRefusal(b, WallPinchQuery{}), "");
}

// A wall that holds: a tub whose wall the fingertips can hold with a force far beyond the hand's
// says nothing (the refusal is only for a bound below the weight).
TEST(WallPinchTest, AHoldingWallIsNoRefusal) {
  const ObjectGeometry g(Tub());
  WallPinchQuery q;
  q.max_normal_force_N = 1000.0;
  q.weight_N = 1.5;
  q.max_thickness_m = 0.02;
  const WallPinchBound b = BoundWallPinchHold(g, q);
  ASSERT_GE(b.hold_factor, 1.0);
  EXPECT_EQ(DescribeWallPinchRefusal(b, q), "");
}

TEST(WallPinchTest, InvalidQueriesAreRefusedByField) {
  const ObjectGeometry g(Tub());
  auto with = [&](auto set, const char* field) {
    WallPinchQuery q;
    set(q);
    testing::ExpectThrowsWith([&] { BoundWallPinchHold(g, q); }, field);
  };
  with([](WallPinchQuery& q) { q.max_thickness_m = 0.0; }, "max_thickness_m");
  with([](WallPinchQuery& q) { q.max_normal_force_N = -1.0; }, "max_normal_force_N");
  with([](WallPinchQuery& q) { q.friction = std::nan(""); }, "friction");
  with([](WallPinchQuery& q) { q.weight_N = 0.0; }, "weight_N");
  with([](WallPinchQuery& q) { q.azimuth_steps = 0; }, "azimuth_steps");
  with([](WallPinchQuery& q) { q.height_step_m = 0.0; }, "height_step_m");
}

// Any two contacts w apart: their forces' moment about the midpoint is at most w F sqrt(1 + μ²)
// (each force at most F sqrt(1 + μ²) in its cone, w / 2 from it), and the weight's moment about
// the midpoint is s W d_h (d_h horizontal) across the vertical plane through the centre of mass
// and the contacts, which contains the pinch line: all of it must be balanced. So s ≤
// w F sqrt(1 + μ²) / (W d_h) at every crossing, on the flared wall too.
TEST(WallPinchTest, FlaredWallStaysBelowTheMomentBound) {
  const ObjectGeometry g(FlaredBowl());
  WallPinchQuery q;
  q.max_normal_force_N = 11.1;  // the DLR/HIT II's fingertip force at mid-range joints
  q.friction = 0.5;
  q.weight_N = 0.147 * 9.80665;
  q.max_thickness_m = 0.06;
  const WallPinchBound b = BoundWallPinchHold(g, q);
  ASSERT_GT(b.crossings, 0);
  // Across the wall along its normal: 1.5 mm cos 31 deg.
  EXPECT_NEAR(b.thickness_m, 0.0015 * std::cos(std::atan(0.6)), 2e-5);
  const double bound = b.thickness_m * q.max_normal_force_N *
                       std::sqrt(1 + q.friction * q.friction) / (q.weight_N * b.com_distance_m);
  EXPECT_GT(b.hold_factor, 0.0);
  EXPECT_LE(b.hold_factor, bound + 1e-9);
  EXPECT_LT(b.hold_factor, 0.2);
}

// The planner, both hands: the flared bowl is wider than either hand opens, its wall fits, and
// the refusal says no pinch of it holds the bowl, with the bound BoundWallPinchHold gives at the
// hand's fingertip force (the planner's own query: the finger spacing over μ as the thickness
// limit, the fingertip force of FingerFormChoice).
class WallPinchPlanTest : public ::testing::TestWithParam<std::string> {};

TEST_P(WallPinchPlanTest, AFlaredThinBowlIsRefusedWithItsWallsBound) {
  const datasets::LoadedHand hand = datasets::LoadHand(GetParam());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsg_wall_pinch_" + GetParam());
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "flared-bowl-150mm.off";
  datasets::WriteMesh(file, FlaredBowl(), datasets::MeshFormat::kOff);
  datasets::ObjectOptions options;
  options.mass_kg = 0.147;
  const datasets::LoadedObject object = datasets::LoadObject(file.string(), options);
  PlanRequest request;
  request.timeout_s = test::kTestTimeout_s;
  const PlanResult r = PlanGrasp(hand.hand, object.object, request);
  std::printf("%s: %s\n", GetParam().c_str(), r.message.c_str());
  EXPECT_EQ(r.status, PlanStatus::kNoReachableGrasp) << r.message;
  EXPECT_TRUE(r.finger_form.part_grasp) << r.finger_form.reason;
  ASSERT_NE(r.message.find("no precision grasp of its wall holds it"), std::string::npos)
      << r.message;
  double r_max = 0.0;
  for (const model::Finger& f : hand.hand.fingers()) r_max = std::max(r_max, f.sphere_radius_m);
  const ObjectGeometry g(object.object.mesh);
  WallPinchQuery q;
  q.friction = object.object.friction;
  q.max_thickness_m = (2 * r_max + request.springs.collision_margin_m) / q.friction;
  q.max_normal_force_N = r.finger_form.max_fingertip_force_N;
  q.weight_N = 0.147 * model::kStandardGravity_m_per_s2;
  const WallPinchBound b = BoundWallPinchHold(g, q);
  EXPECT_LT(b.hold_factor, 1.0);
  EXPECT_NE(r.message.find(DescribeWallPinchRefusal(b, q)), std::string::npos) << r.message;
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BothHands, WallPinchPlanTest,
                         ::testing::Values("dlr-hit-ii", "allegro-v4"));

}  // namespace
}  // namespace vsg::planner
