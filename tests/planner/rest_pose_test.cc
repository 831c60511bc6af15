// The rest pose of an object that does not stand upright (planner/rest_pose.h), and PlanGrasp
// planning it there, on a capsule mesh written here: a 16-sided prism of radius r capped by two
// hemispheres, standing on its round end. Upright its centre of mass lies above the end's
// centre of curvature, so it falls onto its side; lying, it rests on one of the 16 side faces,
// whose outward normal is (cos φ_k, sin φ_k, 0), φ_k = (k + ½) 2π / 16: the analytic rest
// rotation is the quarter turn taking that normal to −z, the centre of mass at the face's
// distance r cos(π/16) from the axis above the table and r sin(π/16) inside the face's long
// edges. The support counts the vertices within 0.5 mm of the table: the face's 4 corners (the
// caps' equator rings) and the 4 of the caps' next rings (82.5 deg from the poles: radius
// r sin 82.5°, 0.17 mm above the table; the ring at 75 deg is 0.66 mm above), 8 in all, the
// hull's 8 corners.
#include "planner/rest_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "datasets/catalogue.h"
#include "model/mesh.h"
#include "model/object.h"
#include "plan_checks.h"
#include "planner/plan.h"
#include "tests/planner/capsule_mesh.h"

namespace vsg::planner {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.02, kH = 0.15;  // [m]
constexpr int kSides = 16;

// The side face whose outward normal is nearest `down_O`, and that normal.
Vector3d NearestFaceNormal(const Vector3d& down_O) {
  Vector3d best = Vector3d::Zero();
  for (int k = 0; k < kSides; ++k) {
    const double phi = (k + 0.5) * 2.0 * kPi / kSides;
    const Vector3d n(std::cos(phi), std::sin(phi), 0.0);
    if (n.dot(down_O) > best.dot(down_O)) best = n;
  }
  return best;
}

// The analytic rest rotation: the quarter turn about the horizontal axis n × (−z) taking the
// face normal n to −z (written out, not from Eigen's FromTwoVectors that the code uses).
Matrix3d QuarterTurn(const Vector3d& n) {
  const Vector3d axis = n.cross(Vector3d(0, 0, -1)).normalized();
  return Eigen::AngleAxisd(kPi / 2, axis).toRotationMatrix();
}

double AngleBetween(const Matrix3d& a, const Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

model::Object Capsule() {
  const model::TriangleMesh mesh = test::CapsuleMesh(kR, kH, 12, kSides);
  EXPECT_TRUE(model::ValidateMesh(mesh).ok());
  return model::MakeObject("capsule", mesh, 0.085, 0.0, 0.5);
}

TEST(RestPoseTest, ACapsuleOnItsRoundEndRestsOnASideFace) {
  const model::Object capsule = Capsule();
  const RestPose rest = FindRestPose(capsule.mesh.vertices, capsule.mass.p_OCm_m);
  ASSERT_FALSE(rest.stands_upright);
  EXPECT_FALSE(rest.upright.stands);
  ASSERT_TRUE(rest.verified) << rest.why_not;
  const Vector3d n = NearestFaceNormal(rest.down_O);
  // The descent ends within its last step (0.05 deg) of the face's normal.
  EXPECT_LT(std::acos(std::clamp(n.dot(rest.down_O), -1.0, 1.0)), 0.1 * kPi / 180) << rest.down_O;
  EXPECT_LT(AngleBetween(rest.R_RO, QuarterTurn(n)), 0.1 * kPi / 180);
  EXPECT_NEAR(rest.tilt_rad, kPi / 2, 0.1 * kPi / 180);
  EXPECT_LT((rest.R_RO * rest.down_O - Vector3d(0, 0, -1)).norm(), 1e-12);
  // Centre of mass: h/2 high upright, r cos(π/16) lying.
  EXPECT_NEAR(rest.upright.upright_com_height_m, kH / 2, 1e-9);
  EXPECT_NEAR(rest.com_height_m, kR * std::cos(kPi / kSides), 5e-5);
  EXPECT_NEAR(rest.com_drop_m, kH / 2 - kR * std::cos(kPi / kSides), 5e-5);
  EXPECT_TRUE(rest.at_rest.stands);
  EXPECT_LT(rest.at_rest.com_drop_m, 1e-4);
  // The face and the next cap rings carry it; the centre of mass half the face's width inside.
  EXPECT_EQ(rest.support_vertices, 8);
  EXPECT_EQ(rest.support_corners, 8);
  EXPECT_NEAR(rest.support_margin_m, kR * std::sin(kPi / kSides), 1e-4);
}

TEST(RestPoseTest, AnUprightObjectKeepsItsFrame) {
  std::vector<Vector3d> box;
  for (double x : {-0.02, 0.02})
    for (double y : {-0.02, 0.02})
      for (double z : {0.0, 0.15}) box.emplace_back(x, y, z);
  const RestPose rest = FindRestPose(box, Vector3d(0, 0, 0.075));
  EXPECT_TRUE(rest.stands_upright);
  EXPECT_TRUE(rest.verified);
  EXPECT_TRUE(rest.R_RO.isIdentity(0.0));
}

TEST(RestPoseTest, ARestTooNarrowForTheMarginIsNotVerified) {
  const model::Object capsule = Capsule();
  RestPoseConfig config;
  config.min_support_margin_m = 0.01;  // the face is 7.8 mm wide: 3.9 mm each side
  const RestPose rest = FindRestPose(capsule.mesh.vertices, capsule.mass.p_OCm_m, config);
  EXPECT_FALSE(rest.stands_upright);
  EXPECT_FALSE(rest.verified);
  EXPECT_NE(rest.why_not.find("inside the support polygon (8 corners of the 8 vertices within "
                              "0.5 mm of the table), less than the 10 mm required"),
            std::string::npos)
      << rest.why_not;
  config.support_band_m = 0.0;
  EXPECT_THROW((void)FindRestPose(capsule.mesh.vertices, capsule.mass.p_OCm_m, config),
               std::invalid_argument);
}

// Two independent routes to the turned object's mass properties: rotated (RotateObject) and
// recomputed from the turned mesh by the divergence theorem (MakeObject).
TEST(RestPoseTest, TheTurnedObjectHasTheMassPropertiesOfItsTurnedMesh) {
  const model::Object capsule = Capsule();
  const RestPose rest = FindRestPose(capsule.mesh.vertices, capsule.mass.p_OCm_m);
  const model::Object turned = RotateObject(capsule, rest.R_RO);
  const model::Object recomputed = model::MakeObject("capsule", turned.mesh, 0.085, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(turned.mass.mass_kg, capsule.mass.mass_kg);
  EXPECT_DOUBLE_EQ(turned.mass.volume_m3, capsule.mass.volume_m3);
  EXPECT_LT((turned.mass.p_OCm_m - recomputed.mass.p_OCm_m).norm(), 1e-12);
  EXPECT_LT((turned.mass.I_Cm_kg_m2 - recomputed.mass.I_Cm_kg_m2).norm(),
            1e-9 * recomputed.mass.I_Cm_kg_m2.norm());
  EXPECT_THROW((void)RotateObject(capsule, 2.0 * Matrix3d::Identity()), std::invalid_argument);
  EXPECT_THROW((void)RotateObject(capsule, -Matrix3d::Identity()), std::invalid_argument);
}

class RestPosePlanTest : public ::testing::TestWithParam<std::string> {};

// PlanGrasp plans the capsule lying: the plan's object pose turns the mesh (in its own frame,
// as the simulator loads it) onto its side face, resting on the table, and the contacts lie on
// that placed mesh.
TEST_P(RestPosePlanTest, ACapsuleThatFallsIsPlannedLyingOnItsSide) {
  const model::Object capsule = Capsule();
  const datasets::LoadedHand hand = datasets::LoadHand(GetParam());
  PlanRequest request;
  request.timeout_s = 600.0;  // not what this is about (sanitizer builds are slow)
  const PlanResult r = PlanGrasp(hand.hand, capsule, request);
  std::printf("%-12s %s\n", GetParam().c_str(), r.message.c_str());
  EXPECT_NE(r.status, PlanStatus::kDoesNotStand);
  EXPECT_EQ(r.message.rfind("does not stand upright; planned in its rest pose, tilted 90 deg, "
                            "centre of mass 55.4 mm lower (8 vertices on the table, the centre "
                            "of mass 3.9 mm inside their hull): ",
                            0),
            0u)
      << r.message;
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& plan = *r.plan;
  EXPECT_EQ(plan.rationale.rfind("The object does not stand upright; planned in its rest pose", 0),
            0u);
  const Eigen::Isometry3d X_WO = plan.arm.X_WH_grasp * plan.X_HO;
  EXPECT_LT((X_WO.matrix() - r.X_WO.matrix()).norm(), 1e-9);
  const RestPose rest = FindRestPose(capsule.mesh.vertices, capsule.mass.p_OCm_m);
  EXPECT_LT(AngleBetween(X_WO.linear(), rest.R_RO), 1e-9);
  EXPECT_LT(AngleBetween(X_WO.linear(), QuarterTurn(NearestFaceNormal(rest.down_O))),
            0.1 * kPi / 180);
  // Placed so: its lowest point on the table, its centre of mass r cos(π/16) above it.
  double z_min = 1.0;
  for (const Vector3d& v : capsule.mesh.vertices) z_min = std::min(z_min, (X_WO * v).z());
  EXPECT_NEAR(z_min, 0.0, 1e-9);
  EXPECT_NEAR((X_WO * capsule.mass.p_OCm_m).z(), kR * std::cos(kPi / kSides), 5e-5);
  EXPECT_EQ(plan.object.name, "capsule");
  test::ExpectPhysicallyValidPlan(hand.hand, capsule, r);
}

INSTANTIATE_TEST_SUITE_P(BothHands, RestPosePlanTest,
                         ::testing::Values("dlr-hit-ii", "allegro-v4"));

}  // namespace
}  // namespace vsg::planner
