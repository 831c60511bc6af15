// Everyday shapes the planner had not seen, written by the test as mesh files and loaded the way
// a user's file is (datasets::LoadObject): a φ66 mm can, a 140 × 70 × 70 mm box lying on its
// long face, and a φ130 mm cup, wider than either hand opens, grasped at its 4 mm rim. Each
// must be planned with both built-in hands (the DLR/HIT II box excepted, with its stated rule), and
// each plan passes the checks an engineer makes (tests/planner/plan_checks.h): the fingertips on
// the mesh surface by an independent closest-point computation, opposing normals, the preshape
// clear of the object and the table. Before the pinch-line candidates (planner/geometry.h
// FindGraspLines) the can and the box got "no reachable grasp" and the cup "object too large"
// (issue 15).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/mesh_io.h"
#include "datasets/primitives.h"
#include "model/mesh.h"
#include "planner/geometry.h"
#include "planner/plan.h"
#include "tests/planner/plan_checks.h"
#include "tests/planner/plan_scene_cache.h"
#include "tests/planner/revolve_mesh.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

struct Shape {
  std::string file;
  model::TriangleMesh mesh;
  double mass_kg;
};

std::vector<Shape> Shapes() {
  std::vector<Shape> out;
  // A φ66 mm, 115 mm can (a soda can's size), 350 g.
  out.push_back({"can-66mm.off", datasets::MakeCylinderMesh(0.033, 0.115, 0.006), 0.35});
  // A 140 × 70 × 70 mm box lying on a long face, 250 g.
  out.push_back(
      {"box-lying-140x70x70mm.off", datasets::MakeBoxMesh(Vector3d(0.14, 0.07, 0.07), 0.01), 0.25});
  // A φ130 mm, 80 mm tall cup: 4 mm wall, 5 mm bottom, 150 g. Profile from the bottom centre,
  // out along the bottom, up the outside, over the rim, down the inside, back to the axis.
  out.push_back(
      {"cup-130mm.off",
       test::Revolve(
           {{0.0, 0.0}, {0.065, 0.0}, {0.065, 0.080}, {0.061, 0.080}, {0.061, 0.005}, {0.0, 0.005}},
           96),
       0.15});
  return out;
}

class PlanEverydayTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PlanEverydayTest, EveryShapeIsPlannedWithPhysicallyValidContacts) {
  const datasets::LoadedHand hand = datasets::LoadHand(GetParam());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsg_plan_everyday_" + GetParam());
  std::filesystem::create_directories(dir);
  for (const Shape& shape : Shapes()) {
    SCOPED_TRACE(GetParam() + " / " + shape.file);
    const std::filesystem::path file = dir / shape.file;
    datasets::WriteMesh(file, shape.mesh, datasets::MeshFormat::kOff);
    datasets::ObjectOptions options;
    options.mass_kg = shape.mass_kg;
    const datasets::LoadedObject object = datasets::LoadObject(file.string(), options);
    PlanRequest request;
    request.timeout_s = test::kTestTimeout_s;
    const PlanResult r = PlanGrasp(hand.hand, object.object, request);
    std::printf("%-12s %-28s %-18s %.3f s CPU  %s\n", GetParam().c_str(), shape.file.c_str(),
                std::string(ToString(r.status)).c_str(), r.cpu_s, r.message.c_str());
    // The DLR/HIT II does not pinch the 70 mm box: at 88.6 mm between its fingertip-sphere
    // centres a distal link meets the flat face, or the thumb cannot back off the 8 mm the
    // preshape needs (measured; the rule is in form_rejections, checked here).
    if (GetParam() == "dlr-hit-ii" && shape.file.rfind("box", 0) == 0 && !r.plan) {
      EXPECT_EQ(r.status, PlanStatus::kNoReachableGrasp) << r.message;
      EXPECT_FALSE(r.form_rejections.empty());
      for (const std::string& f : r.form_rejections) {
        EXPECT_TRUE(f.find("most often: ") != std::string::npos ||
                    f.find("no candidates: ") != std::string::npos)
            << f;
      }
      continue;
    }
    // The cup's rim (a 4 mm wall 63 mm from the centre of mass) is found and fits, but no
    // grip of it holds the cup's weight with its moment (planner/hold.h: friction holds 0.02-0.03
    // x the weight there, as at the YCB bowl's rim, whose pinch dropped in simulation): refused
    // with that rule named per form (before the moment rule this test took the rim pinch).
    if (shape.file.rfind("cup", 0) == 0) {
      EXPECT_EQ(r.status, PlanStatus::kNoReachableGrasp) << r.message;
      EXPECT_GT(r.finger_form.object_width_m, r.finger_form.hand_opening_m);
      EXPECT_TRUE(r.finger_form.part_grasp);
      EXPECT_NEAR(r.finger_form.narrowest_pinch_m, 0.004, 0.0005);
      bool named = false;
      for (const std::string& f : r.form_rejections) {
        named = named || f.find("the grip does not hold the weight with its moment") !=
                             std::string::npos;
      }
      EXPECT_TRUE(named) << r.message;
      if (r.status != PlanStatus::kSolved) continue;
    }
    EXPECT_EQ(r.status, PlanStatus::kSolved) << r.message;
    if (r.status != PlanStatus::kSolved) continue;
    test::ExpectPhysicallyValidPlan(hand.hand, object.object, r);
    if (shape.file.rfind("cup", 0) == 0) {
      // Wider than the opening: grasped at the rim (a 4 mm pinch line).
      EXPECT_GT(r.finger_form.object_width_m, r.finger_form.hand_opening_m);
      EXPECT_TRUE(r.finger_form.part_grasp);
      EXPECT_NEAR(r.finger_form.narrowest_pinch_m, 0.004, 0.0005);
      for (const model::PlannedFinger& f : r.plan->fingers) {
        const Vector3d p_W = r.plan->arm.X_WH_grasp * f.contact_point_H_m;
        EXPECT_GT(
            std::hypot(p_W.x() - r.X_WO.translation().x(), p_W.y() - r.X_WO.translation().y()),
            0.060)
            << "a contact off the rim wall";
      }
    }
  }
  std::filesystem::remove_all(dir);
}

// A lying φ18 mm, 120 mm cylinder (a marker's size), 16 g. With point contacts a 2-finger pinch
// lets the object turn about the pinch line until its centre of mass hangs below it: a pinch at
// the centre's height, or off it along the axis, turns it (the YCB marker pinched at its centre's
// height swung 60 deg into the table in the lift, the arm stalled). So a 2-finger plan must
// hang the centre of mass below the contacts' line, within the pinch-turn rule's 20 deg: the
// lines straight above the centre of mass of planner/thin_parts.h (the DLR/HIT II plans one
// since; before, no 2-finger pinch passed the rule and it planned 3 fingers). The Allegro's is
// refused by the pinch's friction margin (below).
TEST_P(PlanEverydayTest, ALyingCylinderIsPinchedByTwoFingersOnlyAboveItsCentreOfMass) {
  const datasets::LoadedHand hand = datasets::LoadHand(GetParam());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsg_plan_lying_" + GetParam());
  std::filesystem::create_directories(dir);
  model::TriangleMesh mesh = datasets::MakeCylinderMesh(0.009, 0.12, 0.004);
  for (Vector3d& v : mesh.vertices) v = Vector3d(v.x(), v.z(), -v.y());  // axis along y
  const std::filesystem::path file = dir / "lying-cylinder-18x120mm.off";
  datasets::WriteMesh(file, mesh, datasets::MeshFormat::kOff);
  datasets::ObjectOptions options;
  options.mass_kg = 0.016;
  const datasets::LoadedObject object = datasets::LoadObject(file.string(), options);
  PlanRequest request;
  request.timeout_s = test::kTestTimeout_s;
  const PlanResult r = PlanGrasp(hand.hand, object.object, request);
  std::printf("%-12s lying cylinder %-18s %.3f s CPU  %s\n", GetParam().c_str(),
              std::string(ToString(r.status)).c_str(), r.cpu_s, r.message.c_str());
  if (GetParam() == "allegro-v4") {
    // The Allegro's 14 mm fingertips clear the table only 12 deg or more above the axis, where
    // the pinch line leaves the friction cone over the grip's safety factor with the lift's sag
    // (planner/pinch_margin.h; planned before, both controllers dropped it): refused by that rule.
    EXPECT_EQ(r.status, PlanStatus::kNoReachableGrasp) << r.message;
    std::string forms;
    for (const std::string& f : r.form_rejections) forms += f + "\n";
    EXPECT_NE(forms.find("a 2-finger pinch whose line leaves the friction cone"),
              std::string::npos)
        << forms;
    std::filesystem::remove_all(dir);
    return;
  }
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  test::ExpectPhysicallyValidPlan(hand.hand, object.object, r);
  ASSERT_EQ(r.plan->fingers.size(), 2u) << r.plan->rationale;
  // The turn about the contacts' line (planner/plan.cc HoldRule), from the plan as written.
  const Vector3d com_W = r.X_WO * object.object.mass.p_OCm_m;
  const Vector3d a = r.plan->arm.X_WH_grasp * r.plan->fingers[0].contact_point_H_m;
  const Vector3d b = r.plan->arm.X_WH_grasp * r.plan->fingers[1].contact_point_H_m;
  const Vector3d u = (b - a).normalized();
  Vector3d across = com_W - a;
  across -= across.dot(u) * u;
  Vector3d down(0, 0, -1);
  down -= down.dot(u) * u;
  const double cos_turn = std::clamp(across.normalized().dot(down.normalized()), -1.0, 1.0);
  EXPECT_LT(std::acos(cos_turn) * 180 / std::numbers::pi, 20.0)
      << "centre of mass " << 1e3 * across.norm() << " mm from the line";
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BothHands, PlanEverydayTest,
                         ::testing::Values(std::string("dlr-hit-ii"), std::string("allegro-v4")));

// FindGraspLines on a box: every line is across one of its three widths (a line along the inward
// normal of a face meets the opposite face), and the horizontal lines of a lying cylinder are
// chords above or below the axis whose ends are symmetric.
TEST(GraspLinesTest, BoxLinesSpanItsWidthsAndCylinderChordsAreSymmetric) {
  const ObjectGeometry box(datasets::MakeBoxMesh(Vector3d(0.06, 0.04, 0.02), 0.01));
  GraspLineQuery q;
  q.max_width_m = 0.1;
  q.max_cone_angle_rad = 0.3;
  const std::vector<GraspLine> lines = box.FindGraspLines(q);
  ASSERT_GT(lines.size(), 100u);
  for (const GraspLine& l : lines) {
    const double w = l.width_m;
    EXPECT_TRUE(std::abs(w - 0.06) < 1e-9 || std::abs(w - 0.04) < 1e-9 || std::abs(w - 0.02) < 1e-9)
        << w;
    EXPECT_NEAR((l.exit_O_m - l.entry_O_m).norm(), w, 1e-9);
    EXPECT_NEAR(l.entry_normal_O.dot(l.exit_normal_O), -1.0, 1e-9);
  }
  // A lying φ20 mm cylinder (axis along x): horizontal chords across it at height h above the
  // axis have width 2 √(r² − h²), and the normals at both ends tilt by asin(h / r).
  model::TriangleMesh cyl = datasets::MakeCylinderMesh(0.010, 0.1, 0.001);
  for (Vector3d& v : cyl.vertices) v = Vector3d(v.z(), v.y(), -v.x());  // axis z → x
  const ObjectGeometry lying(cyl);
  q.max_cone_angle_rad = 0.45;
  int horizontal = 0;
  for (const GraspLine& l : lying.FindGraspLines(q)) {
    if (std::abs(l.direction_O.z()) > 1e-9 || std::abs(l.direction_O.x()) > 1e-6) continue;
    ++horizontal;
    const double h = 0.5 * (l.entry_O_m.z() + l.exit_O_m.z());
    EXPECT_NEAR(l.entry_O_m.z(), l.exit_O_m.z(), 1e-9);
    EXPECT_NEAR(l.width_m, 2 * std::sqrt(0.010 * 0.010 - h * h), 2e-4);  // tessellation
    EXPECT_LE(l.cone_angle_rad, 0.45 + 1e-12);
  }
  EXPECT_GT(horizontal, 20);
}

}  // namespace
}  // namespace vsg::planner
