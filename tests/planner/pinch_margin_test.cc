// CheckPinchMargin against the analytic angles of a pinch across a lying cylinder, and the
// planner's refusal of the Allegro's pinch of a lying 19 mm rod (planner/pinch_margin.h).

#include "planner/pinch_margin.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "planner/plan.h"
#include "tests/expect_throws.h"
#include "tests/planner/mesh_off.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRod = 0.0095;  // rod radius [m] (the YCB large marker: 18.9-21 mm across)
constexpr double kTip = 0.014;   // the Allegro V4 fingertip sphere [m]

// A cylinder of radius kRod lying along y, its axis on the x-y plane of O.
model::TriangleMesh LyingRod(double length_m, double max_edge_m) {
  model::TriangleMesh m = datasets::MakeCylinderMesh(kRod, length_m, max_edge_m);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitX()).matrix();
  for (Vector3d& v : m.vertices) v = R * v;
  return m;
}

// Two spheres of radius kTip touching the rod at elevation phi above its axis on either side
// (x < 0 the thumb), centres on one horizontal line. Analytic: each inward normal makes phi with
// the line; a sphere moved up along its face by s (perpendicular to its radius from the axis)
// sits at elevation phi + atan(s / (R + r)), and the nearest surface point lies along that
// radius, so the angle after the sag is phi + atan(s / (R + r)).
PinchMarginQuery AcrossTheRod(double phi, double sag_m, double max_angle_rad) {
  PinchMarginQuery q;
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? -1.0 : 1.0;
    const Vector3d n(side * std::cos(phi), 0.0, std::sin(phi));
    q.normal_out_W[i] = n;
    q.contact_W[i] = kRod * n;
    q.centre_W[i] = (kRod + kTip) * n;
  }
  q.sag_m = sag_m;
  q.max_angle_rad = max_angle_rad;
  return q;
}

TEST(PinchMarginTest, AnglesAcrossALyingRodAreTheAnalyticOnes) {
  const double edge = 0.0003;
  const ObjectGeometry rod(LyingRod(0.04, edge));
  for (double phi_deg : {0.0, 5.0, 12.0, 16.0}) {
    for (double sag : {0.0, 0.001, 0.004}) {
      SCOPED_TRACE(::testing::Message() << "phi " << phi_deg << " deg, sag " << sag * 1e3 << " mm");
      const double phi = phi_deg * kDeg;
      const PinchMargin m =
          CheckPinchMargin(rod, Isometry3d::Identity(), AcrossTheRod(phi, sag, 14.0 * kDeg));
      const double want = phi + std::atan(sag / (kRod + kTip));
      // Nearest a facet's inside the normal is the facet's, off the radial by at most about
      // half the facet's angular size, edge / R.
      const double tol = 0.5 * edge / kRod + 1e-9;
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(m.sagged_angle_rad[i], want, tol) << "fingertip " << i;
        EXPECT_NEAR(m.contact_angle_rad[i], phi, 1e-9);
        EXPECT_NEAR(m.angle_rad[i], std::max(phi, m.sagged_angle_rad[i]), 1e-12);
      }
      EXPECT_EQ(m.holds, m.angle_rad[0] <= 14.0 * kDeg && m.angle_rad[1] <= 14.0 * kDeg);
    }
  }
  // The measured failure: the Allegro's pinch 13-16 deg above the marker's axis with the 1 mm
  // sag of its weight (2 W / K_c) leaves atan(0.5 / 2) = 14.0 deg; 4 deg above it (the DLR/HIT
  // II's) keeps it.
  EXPECT_FALSE(CheckPinchMargin(rod, Isometry3d::Identity(),
                                AcrossTheRod(13.0 * kDeg, 0.001, std::atan(0.25)))
                   .holds);
  EXPECT_TRUE(CheckPinchMargin(rod, Isometry3d::Identity(),
                               AcrossTheRod(4.0 * kDeg, 0.001, std::atan(0.25)))
                  .holds);
}

// The object's pose is honoured (X_OW), and a tilted line counts against each end by its own
// angle: the same rod turned 90 deg about z and shifted, the finger's sphere 2 mm lower.
TEST(PinchMarginTest, HonoursThePoseAndEachEndsOwnAngle) {
  const ObjectGeometry rod(LyingRod(0.04, 0.0003));
  Isometry3d X_WO = Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Vector3d(0.2, -0.1, kRod);
  PinchMarginQuery q = AcrossTheRod(10.0 * kDeg, 0.0, 14.0 * kDeg);
  for (int i = 0; i < 2; ++i) {
    q.normal_out_W[i] = X_WO.linear() * q.normal_out_W[i];
    q.contact_W[i] = X_WO * q.contact_W[i];
    q.centre_W[i] = X_WO * q.centre_W[i];
  }
  const PinchMargin level = CheckPinchMargin(rod, X_WO.inverse(), q);
  EXPECT_NEAR(level.angle_rad[0], 10.0 * kDeg, 1e-9);
  EXPECT_NEAR(level.angle_rad[1], 10.0 * kDeg, 1e-9);
  // Lower the finger's centre by 2 mm (the contact and its normal kept, as given): the line
  // tilts by t = atan(2 mm / its length), towards the thumb's normal at the thumb's end (10 - t
  // there: the thumb's normal points down towards the finger) and away from it at the finger's.
  q.centre_W[1].z() -= 0.002;
  const double len = (q.centre_W[1] - q.centre_W[0]).norm();
  const double t = std::asin(0.002 / len);
  const PinchMargin tilted = CheckPinchMargin(rod, X_WO.inverse(), q);
  EXPECT_NEAR(tilted.angle_rad[0], 10.0 * kDeg - t, 1e-9);
  EXPECT_NEAR(tilted.angle_rad[1], 10.0 * kDeg + t, 1e-9);
}

TEST(PinchMarginTest, RejectsInvalidQueries) {
  const ObjectGeometry rod(LyingRod(0.04, 0.001));
  PinchMarginQuery q = AcrossTheRod(0.1, 0.001, 0.2);
  q.sag_m = -1e-3;
  testing::ExpectThrowsWith([&] { (void)CheckPinchMargin(rod, Isometry3d::Identity(), q); },
                            "sag_m must be finite and >= 0");
  q = AcrossTheRod(0.1, 0.001, std::numbers::pi / 2);
  testing::ExpectThrowsWith([&] { (void)CheckPinchMargin(rod, Isometry3d::Identity(), q); },
                            "max_angle_rad must lie in (0, pi/2)");
  q = AcrossTheRod(0.1, 0.001, 0.2);
  q.normal_out_W[1] *= 2.0;
  testing::ExpectThrowsWith([&] { (void)CheckPinchMargin(rod, Isometry3d::Identity(), q); },
                            "a normal that is not unit");
  q = AcrossTheRod(0.1, 0.001, 0.2);
  q.centre_W[0] = q.contact_W[0];
  testing::ExpectThrowsWith([&] { (void)CheckPinchMargin(rod, Isometry3d::Identity(), q); },
                            "a contact at its centre");
  q = AcrossTheRod(0.1, 0.001, 0.2);
  q.contact_W[1].x() = std::nan("");
  testing::ExpectThrowsWith([&] { (void)CheckPinchMargin(rod, Isometry3d::Identity(), q); },
                            "non-finite");
}

// A lying rod of 19 mm diameter and 120 mm (an OFF file the test writes), planned for the
// Allegro V4: its 14 mm fingertips clear the table only 12 deg or more above the rod's axis,
// and with the sag the pinch line leaves atan(mu / 2). Before this rule the planner pinched it
// there and both controllers dropped it at every seed tried (1, 2; seed 1 with the pose noise
// off too): the rod turned about the line and a fingertip slid over its top. Now the refusal
// names the rule and the angles. The DLR/HIT II, pinching 4 deg above the axis, still plans it.
TEST(PinchMarginTest, PlannerRefusesTheAllegrosPinchOfALyingRodWithTheRule) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("vsgrasp_pinch_margin_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "lying_rod.off";
  {
    model::TriangleMesh m = LyingRod(0.12, 0.001);
    for (Vector3d& v : m.vertices) v.z() += kRod;  // on the table
    test::WriteMeshOff(file, m);
  }
  const datasets::LoadedObject object = datasets::LoadObject(file.string());
  std::filesystem::remove_all(dir);
  PlanRequest request;
  request.timeout_s = 60.0;  // the budget is measured by BM_PlanYcb, not here
  request.fingers = FingerForm::kTwo;
  const PlanResult allegro = PlanGrasp(datasets::LoadHand("allegro-v4").hand, object.object,
                                       request);
  EXPECT_EQ(allegro.status, PlanStatus::kNoReachableGrasp) << allegro.message;
  std::string forms;
  for (const std::string& f : allegro.form_rejections) forms += f + "\n";
  EXPECT_NE(forms.find("x a 2-finger pinch whose line leaves the friction cone over the grip's "
                       "safety factor at a contact or after the lift's sag (the object turns "
                       "about the line), the nearest: the line "),
            std::string::npos)
      << forms;
  EXPECT_NE(forms.find("more than atan(mu / 2) = 14.0 deg"), std::string::npos) << forms;
  const PlanResult dlr = PlanGrasp(datasets::LoadHand("dlr-hit-ii").hand, object.object, request);
  ASSERT_EQ(dlr.status, PlanStatus::kSolved) << dlr.message;
  ASSERT_EQ(dlr.plan->fingers.size(), 2u);
}

}  // namespace
}  // namespace vsg::planner
