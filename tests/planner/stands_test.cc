// Whether an object stands upright on the table (planner/stands.h), on vertex sets written here
// with analytic rest poses: a flat-bottomed box, a capsule standing on its round end (centre of
// mass above the end's centre of curvature: it falls onto its side, the centre of mass R above
// the table), a roly-poly (centre of mass below that centre: it rights itself), a ball; and the
// planner refusing the standing capsule (it planned a grasp of it before, and the simulated
// capsule tipped over 0.5 rad before the fingers closed).
#include "planner/stands.h"

#include <gtest/gtest.h>

#include "datasets/catalogue.h"
#include "model/mesh.h"
#include "model/object.h"
#include "planner/plan.h"
#include "tests/planner/capsule_mesh.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace vsg::planner {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Points of a sphere of radius r about c, on a latitude–longitude grid (poles included).
void AddSphere(const Vector3d& c, double r, int rings, std::vector<Vector3d>* v) {
  for (int i = 0; i <= rings; ++i) {
    const double polar = kPi * i / rings;
    const int around = i == 0 || i == rings ? 1 : 2 * rings;
    for (int j = 0; j < around; ++j) {
      const double az = 2.0 * kPi * j / around;
      v->push_back(c + r * Vector3d(std::sin(polar) * std::cos(az),
                                    std::sin(polar) * std::sin(az), std::cos(polar)));
    }
  }
}

// A capsule along z: radius r, total height h, standing on its lower round end at z = 0.
std::vector<Vector3d> Capsule(double r, double h) {
  std::vector<Vector3d> v;
  AddSphere(Vector3d(0, 0, r), r, 36, &v);
  AddSphere(Vector3d(0, 0, h - r), r, 36, &v);
  return v;  // the hull of the two spheres is the capsule
}

TEST(StandsTest, AFlatBottomedBoxStandsWhereItIs) {
  std::vector<Vector3d> v;
  for (double x : {-0.02, 0.02}) {
    for (double y : {-0.02, 0.02}) {
      for (double z : {0.0, 0.15}) v.emplace_back(x, y, z);
    }
  }
  const StandCheck s = CheckStandsUpright(v, Vector3d(0.0, 0.0, 0.075));
  EXPECT_TRUE(s.stands);
  EXPECT_DOUBLE_EQ(s.com_drop_m, 0.0);
  EXPECT_DOUBLE_EQ(s.rest_tilt_rad, 0.0);
  EXPECT_DOUBLE_EQ(s.upright_com_height_m, 0.075);
}

TEST(StandsTest, ACapsuleOnItsRoundEndFallsOntoItsSide) {
  const double r = 0.02, h = 0.15;
  const StandCheck s = CheckStandsUpright(Capsule(r, h), Vector3d(0.0, 0.0, 0.5 * h));
  EXPECT_FALSE(s.stands);
  // Lying, its centre of mass is r above the table: a drop of h/2 − r, a quarter turn.
  EXPECT_NEAR(s.upright_com_height_m, 0.5 * h, 1e-9);
  EXPECT_NEAR(s.rest_com_height_m, r, 2e-4);
  EXPECT_NEAR(s.com_drop_m, 0.5 * h - r, 2e-4);
  EXPECT_NEAR(s.rest_tilt_rad, 0.5 * kPi, 2.0 * kPi / 180.0);
  EXPECT_NEAR(s.fall_direction_O.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.fall_direction_O.z(), 0.0, 1e-12);
}

TEST(StandsTest, ARolyPolyWithItsMassLowRightsItself) {
  // The centre of mass 10 mm up, below the round end's centre of curvature (20 mm up): every
  // tilt raises it (but for the facets of the 5 deg vertex grid: it may settle onto the facet
  // next to the lowest vertex).
  const StandCheck s = CheckStandsUpright(Capsule(0.02, 0.15), Vector3d(0.0, 0.0, 0.01));
  EXPECT_TRUE(s.stands);
  EXPECT_LT(s.com_drop_m, 1e-4);
  EXPECT_LT(s.rest_tilt_rad, 5.0 * kPi / 180.0);
}

TEST(StandsTest, ABallRestsAnywhere) {
  std::vector<Vector3d> v;
  AddSphere(Vector3d(0, 0, 0.045), 0.045, 24, &v);
  const StandCheck s = CheckStandsUpright(v, Vector3d(0, 0, 0.045));
  EXPECT_TRUE(s.stands);
  EXPECT_LT(s.com_drop_m, 1e-4);  // the facets' own relief only
}

TEST(StandsTest, RejectsEmptyAndNonFiniteInput) {
  EXPECT_THROW((void)CheckStandsUpright({}, Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW((void)CheckStandsUpright({Vector3d(NAN, 0, 0)}, Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW((void)CheckStandsUpright({Vector3d::Zero()}, Vector3d::Zero(), 0.0),
               std::invalid_argument);
}

TEST(StandsTest, ThePlannerDoesNotGraspACapsuleStandingOnItsRoundEndUpright) {
  const model::TriangleMesh mesh = test::CapsuleMesh(0.02, 0.15, 12, 32);
  ASSERT_TRUE(model::ValidateMesh(mesh).ok());
  const model::Object capsule = model::MakeObject("capsule", mesh, 0.085, 0.0, 0.5);
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  PlanRequest request;
  request.timeout_s = 600.0;  // not what this is about (sanitizer builds are slow)
  const PlanResult r = PlanGrasp(hand.hand, capsule, request);
  EXPECT_NE(r.status, PlanStatus::kDoesNotStand) << r.message;
  EXPECT_EQ(r.message.rfind("does not stand upright; planned in its rest pose, tilted 90 deg, "
                            "centre of mass 55.",
                            0),
            0u)
      << r.message;
  // Planned lying: the object's up axis (z of its mesh frame) horizontal in the plan.
  if (r.plan) {
    const Eigen::Matrix3d R_WO = (r.plan->arm.X_WH_grasp * r.plan->X_HO).linear();
    EXPECT_NEAR((R_WO * Vector3d::UnitZ()).z(), 0.0, 0.01);
  }
  EXPECT_EQ(ToString(PlanStatus::kDoesNotStand), "object does not stand");
}

}  // namespace
}  // namespace vsg::planner
