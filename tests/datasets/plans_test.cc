#include "datasets/plans.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "model/kinematics.h"
#include "model/sha256.h"
#include "planner/ik.h"
#include "planner/springs.h"
#include "tests/expect_throws.h"
#include "tests/model/coupled_hand_urdf.h"

namespace vsg::datasets {
namespace {

using model::HandVector;

const std::vector<std::string> kExpectedPlans = {
    "builtin:allegro-v4/glue-stick/2-finger-top",
    "builtin:dlr-hit-ii/glue-stick/2-finger-top",
    "builtin:dlr-hit-ii/glue-stick/3-finger-top",
    "builtin:dlr-hit-ii/spray-bottle/5-finger-top",
};

// Thumb springs of the built-in plans whose rest length is shorter than the two fingertip
// radii (a spring that would press the fingertips together once the object is gone), a
// defect of the planner's plain rest length d − F/K (planner/plan.cc) on the 5-finger
// spray-bottle grasp, where the hold rule raises F to 3.84 N at a 35.1 mm chord: 17.7 mm < 2 × 9.3 mm. The margin
// rest lengths with their two-radii floor (planner::CalcMarginRestLengths, which the hand-made
// plans used) are moving into the planner (issue 16); when the regenerated plan meets the
// floor, the check below fails and asks for this entry to go.
// (The spray bottle's thumb-index, 17.7 mm, was fixed by the planner's rest-length floor of the
// two fingertip radii, planner::ChooseThumbStiffness.)
const std::vector<std::string> kKnownShortRestLengths = {};

// The source tree's datasets/plans/ (VSG_TEST_DATA_DIR is tests/datasets/data).
std::filesystem::path CommittedPlanFile(const std::string& name) {
  return std::filesystem::path(VSG_TEST_DATA_DIR) / ".." / ".." / ".." / "datasets" / "plans" /
         (name.substr(kBuiltinPlanPrefix.size()) + ".json");
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using vsg::testing::ExpectThrowsWith;

HandVector PreshapeOf(const model::GraspPlan& plan, const model::Hand& hand) {
  HandVector q = HandVector::Zero(hand.num_coordinates());
  for (const auto& [joint, value] : plan.preshape) q[*hand.FindCoordinate(joint)] = value;
  return q;
}

TEST(PlansTest, BuiltinNames) {
  EXPECT_EQ(BuiltinPlanNames(), kExpectedPlans);
  EXPECT_EQ(BuiltinPlanJson("dlr-hit-ii/glue-stick/2-finger-top"),
            BuiltinPlanJson("builtin:dlr-hit-ii/glue-stick/2-finger-top"));
}

TEST(PlansTest, BuiltinsAreTheCommittedFiles) {
  for (const std::string& name : BuiltinPlanNames()) {
    const LoadedPlan builtin = LoadPlan(name);
    EXPECT_EQ(builtin.name, name);
    EXPECT_EQ(builtin.sha256, model::Sha256Hex(BuiltinPlanJson(name)));
    const std::filesystem::path file = CommittedPlanFile(name);
    ASSERT_TRUE(std::filesystem::is_regular_file(file)) << file;
    EXPECT_EQ(ReadFile(file), BuiltinPlanJson(name));
    const LoadedPlan from_file = LoadPlan(file.string());
    EXPECT_EQ(from_file.name, file.string());
    EXPECT_EQ(from_file.sha256, builtin.sha256);
    EXPECT_EQ(model::ToJson(from_file.plan), model::ToJson(builtin.plan));
    // The files are written by ToJson: reading and writing gives the same bytes.
    EXPECT_EQ(model::ToJson(builtin.plan), BuiltinPlanJson(name));
  }
}

// Every geometric and physical promise of the built-in plans, checked against the built-in
// hand and object. The plans are the planner's output for datasets/plan_requests/ (the CTest
// test builtin_plans_reproducible checks that byte for byte); what is checked here holds for any
// plan the planner may write for these requests, not the numbers of one version of it. (The
// hand-assembled plans of tools/make_example_plans.cc, retired in issue 16, were also checked
// for their own construction: all contacts at one height, 9 path points over 1.6 s, the paper's
// 120 mm opening, 5 N·s/m damping, a 0.05 m/s engagement and the filtered-noise threshold.
// The planner's contacts are ray hits and pinch lines on the mesh (the 5-finger ramp raises the
// later fingers), its paths are timed by its own rule, its opening is what the joint limits
// allow (46–128 mm in these plans) and its springs and threshold are its spring design's, which
// tests/planner/ checks.)
TEST(PlansTest, BuiltinPlansAreConsistentWithTheHandAndTheObject) {
  for (const std::string& name : BuiltinPlanNames()) {
    SCOPED_TRACE(name);
    const LoadedPlan loaded = LoadPlan(name);
    const model::GraspPlan& plan = loaded.plan;
    const LoadedHand hand = LoadHand(plan.hand.name);
    const LoadedObject object = LoadObject(plan.object.name);
    EXPECT_EQ(plan.hand.sha256, hand.sha256);
    EXPECT_EQ(plan.object.sha256, object.sha256);
    EXPECT_NO_THROW(CheckPlanAgainstHand(plan, hand.hand, name));
    ASSERT_TRUE(object.object.primitive.has_value());
    const double r = object.object.primitive->radius_m;
    const double h = object.object.primitive->height_m;
    // The name says the set-up: <hand>/<object>/<n>-finger-top.
    EXPECT_EQ(name, std::string(kBuiltinPlanPrefix) + plan.hand.name + "/" + plan.object.name +
                        "/" + std::to_string(plan.fingers.size()) + "-finger-top");

    // The object stands upright on the table at the origin of W's xy when the hand is at the
    // grasp pose, and the hand comes down onto it from above.
    const Eigen::Isometry3d X_WO = plan.arm.X_WH_grasp * plan.X_HO;
    EXPECT_LT((X_WO.translation() - Eigen::Vector3d(0, 0, h / 2)).norm(), 1e-9);
    EXPECT_LT((X_WO.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    EXPECT_NEAR(plan.arm.approach_direction_W.norm(), 1.0, 1e-9);
    EXPECT_LT(plan.arm.approach_direction_W.z(), 0.0);
    EXPECT_EQ(plan.approach, model::Approach::kTop);

    const HandVector q_pre = PreshapeOf(plan, hand.hand);
    model::HandKinematics fk(hand.hand);
    fk.Update(q_pre);
    planner::InverseKinematics ik(hand.hand);
    const Eigen::Isometry3d X_OH = plan.X_HO.inverse();
    std::vector<Eigen::Vector3d> touch;
    std::vector<Eigen::Vector3d> pre;
    std::vector<double> radii;
    for (const model::PlannedFinger& finger : plan.fingers) {
      SCOPED_TRACE(finger.name);
      const int f = *hand.hand.FindFinger(finger.name);
      const double rs = hand.hand.fingers()[f].sphere_radius_m;
      // The preshape puts the sphere centre on the first path point.
      EXPECT_LT((fk.p_HS(f) - finger.approach_path.front().p_H_m).norm(), 1e-6);
      // The contact point lies on the cylinder side (the built-in mesh's facets are within
      // 0.2 mm of the cylinder), the normal points into it, nearly radially.
      const Eigen::Vector3d p_O = X_OH * finger.contact_point_H_m;
      const double rho = std::hypot(p_O.x(), p_O.y());
      EXPECT_NEAR(rho, r, 2e-4);
      EXPECT_LT(std::abs(p_O.z()), h / 2);
      const Eigen::Vector3d n_O = X_OH.linear() * finger.contact_normal_H;
      EXPECT_NEAR(n_O.norm(), 1.0, 1e-9);
      EXPECT_GT(n_O.dot(Eigen::Vector3d(-p_O.x() / rho, -p_O.y() / rho, 0.0)), 0.99);
      // The path ends where the sphere touches the contact (within the planner's 0.1 mm IK
      // tolerance).
      const Eigen::Vector3d last = finger.approach_path.back().p_H_m;
      EXPECT_LT((last - (finger.contact_point_H_m - rs * finger.contact_normal_H)).norm(), 1e-4);
      // Timed from 0, closing in on the touch point monotonically, each point reachable within
      // the joint limits (IK continued from the previous point's solution, the first from the
      // preshape), the sphere outside the object until it touches.
      ASSERT_GE(finger.approach_path.size(), 2u);
      EXPECT_EQ(finger.approach_path.front().t_s, 0.0);
      HandVector seed = q_pre;
      double previous_distance = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < finger.approach_path.size(); ++k) {
        const model::PathPoint& point = finger.approach_path[k];
        SCOPED_TRACE("path point " + std::to_string(k));
        if (k > 0) {
          EXPECT_GT(point.t_s, finger.approach_path[k - 1].t_s);
        }
        const double distance = (point.p_H_m - last).norm();
        EXPECT_LT(distance, previous_distance + 1e-12);
        previous_distance = distance;
        const planner::IkResult res = ik.SolveFinger(f, point.p_H_m, seed);
        EXPECT_LT(res.residual_m, 1e-5);
        for (int c = 0; c < res.q.size(); ++c) {
          EXPECT_GE(res.q[c], hand.hand.lower_limits()[c]);
          EXPECT_LE(res.q[c], hand.hand.upper_limits()[c]);
        }
        seed = res.q;
        const Eigen::Vector3d p = X_OH * point.p_H_m;
        EXPECT_TRUE(std::hypot(p.x(), p.y()) > r + rs - 5e-4 || p.z() > h / 2 + rs)
            << "sphere centre " << p.transpose() << " in O";
      }
      touch.push_back(last);
      pre.push_back(fk.p_HS(f));
      radii.push_back(rs);
    }
    // The preshape opens the hand: every thumb–finger distance grows from the contact distance.
    for (std::size_t i = 1; i < plan.fingers.size(); ++i) {
      const double at_contact = (touch[0] - touch[i]).norm();
      const double opened = (pre[0] - pre[i]).norm();
      EXPECT_GT(opened, at_contact + 0.005) << plan.fingers[i].name;
    }
    // Non-participating fingers are parked off the object.
    for (int f = 0; f < hand.hand.num_fingers(); ++f) {
      const std::string& finger_name = hand.hand.fingers()[f].name;
      if (std::any_of(plan.fingers.begin(), plan.fingers.end(),
                      [&](const model::PlannedFinger& p) { return p.name == finger_name; })) {
        continue;
      }
      const Eigen::Vector3d p_O = X_OH * fk.p_HS(f);
      EXPECT_TRUE(std::hypot(p_O.x(), p_O.y()) > r + hand.hand.fingers()[f].sphere_radius_m ||
                  p_O.z() > h / 2 + hand.hand.fingers()[f].sphere_radius_m)
          << finger_name;
    }
    // Springs: n − 1 thumb springs (thumb to each other finger, in the plan's order) and n − 2
    // collision springs between neighbours. The hold rule: at the planned contacts each spring
    // pulls with at least the force with which friction carries twice the weight, F = 2 m g /
    // C, C the upward friction per newton of spring force (planner::CalcHoldCapacity, checked
    // against the analytic pinch in tests/planner/springs_test.cc), and its rest length is at
    // least the two fingertip radii (a shorter one would press the fingertips together).
    const std::size_t n = plan.fingers.size();
    std::vector<Eigen::Vector3d> normals;
    for (const model::PlannedFinger& finger : plan.fingers)
      normals.push_back(finger.contact_normal_H);
    const Eigen::Vector3d up_H =
        plan.arm.X_WH_grasp.linear().transpose() * Eigen::Vector3d::UnitZ();
    const double capacity = planner::CalcHoldCapacity(touch, normals, up_H, object.object.friction);
    const double two_weights = 2.0 * object.object.mass.mass_kg * model::kStandardGravity_m_per_s2;
    ASSERT_GT(capacity, 0.0);
    ASSERT_EQ(plan.thumb_springs.size(), n - 1);
    ASSERT_EQ(plan.collision_springs.size(), n - 2);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const model::ThumbSpring& s = plan.thumb_springs[i];
      EXPECT_EQ(s.finger, plan.fingers[i + 1].name);
      EXPECT_GT(s.stiffness_N_per_m, 0.0);
      const double d = (touch[0] - touch[i + 1]).norm();
      // (The planner applies the rule at its IK targets; the path ends, the forward kinematics
      // of its solution, lie within its 0.1 mm IK tolerance of them: K × 0.1 mm of slack.)
      EXPECT_GE(s.stiffness_N_per_m * (d - s.rest_length_m),
                two_weights / capacity - s.stiffness_N_per_m * 1e-4)
          << s.finger;
      const bool short_rest = s.rest_length_m < radii[0] + radii[i + 1] - 1e-9;
      const std::string spring = name + " thumb-" + s.finger;
      if (std::find(kKnownShortRestLengths.begin(), kKnownShortRestLengths.end(), spring) ==
          kKnownShortRestLengths.end()) {
        EXPECT_FALSE(short_rest) << spring << ": rest length " << s.rest_length_m
                                 << " m is shorter than the two fingertip radii";
      } else {
        EXPECT_TRUE(short_rest) << spring << " is fixed: remove it from kKnownShortRestLengths";
      }
    }
    for (std::size_t j = 0; j + 2 < n; ++j) {
      const model::CollisionSpring& s = plan.collision_springs[j];
      EXPECT_EQ(s.finger_a, plan.fingers[j + 1].name);
      EXPECT_EQ(s.finger_b, plan.fingers[j + 2].name);
      // At rest the neighbouring fingertip spheres would not overlap.
      EXPECT_GT(s.safe_distance_m, radii[j + 1] + radii[j + 2]);
      // At the planned contacts the spheres do not overlap either.
      EXPECT_GT((touch[j + 1] - touch[j + 2]).norm(), radii[j + 1] + radii[j + 2]);
    }
    // The detection threshold is above the noise it sees: with joint torque sensors (the
    // DLR/HIT II, σ 0.005 N·m, DESIGN.md) at least 5 σ of the noise after the 50 Hz filter at
    // 1 kHz (planner::CalcFilteredNoise, 1.84e-3 N·m). (The Allegro's external-torque estimate
    // has its own noise model, planner::SpringRequest::estimate_noise_N_m.)
    if (plan.hand.name == "dlr-hit-ii") {
      EXPECT_GE(plan.contact_detection.threshold_N_m,
                5 * planner::CalcFilteredNoise(0.005, plan.contact_detection.filter_cutoff_Hz,
                                               1e-3) - 1e-12);
      EXPECT_EQ(plan.torque_feedback.k_tau, 1.5);
    } else {
      EXPECT_GT(plan.contact_detection.threshold_N_m, 0.0);
      EXPECT_EQ(plan.torque_feedback.k_tau, 1.0) << "no torque sensors, no torque feedback";
    }
    // Arm motion as the issue gives it.
    EXPECT_EQ(plan.arm.approach_distance_m, 0.05);
    EXPECT_EQ(plan.arm.approach_duration_s, 0.5);
    EXPECT_EQ(plan.arm.lift_height_m, 0.05);
    EXPECT_EQ(plan.arm.lift_duration_s, 0.5);
    EXPECT_EQ(plan.arm.hold_duration_s, 1.0);
    // Point contacts with friction: two cannot resist a torque about the line through them, so a
    // 2-finger grasp is not force closure in 6-D (ε = 0); three or more around the cylinder are.
    EXPECT_EQ(plan.quality.force_closure, n >= 3);
    EXPECT_EQ(plan.quality.epsilon > 0.0, n >= 3);
    EXPECT_FALSE(plan.rationale.empty());
  }
}

TEST(PlansTest, LoadPlanErrors) {
  ExpectThrowsWith([] { (void)LoadPlan("builtin:dlr-hit-ii/mug/2-finger-top"); },
                   "plan 'builtin:dlr-hit-ii/mug/2-finger-top': no such built-in plan (built-in "
                   "plans: builtin:allegro-v4/glue-stick/2-finger-top, "
                   "builtin:dlr-hit-ii/glue-stick/2-finger-top, ");
  ExpectThrowsWith([] { (void)LoadPlan("/nonexistent/plan.json"); },
                   "plan '/nonexistent/plan.json': no such file (built-in plans: ");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsg_plans_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path bad = dir / "bad.json";
  {
    std::string text(BuiltinPlanJson(kExpectedPlans[0]));
    text.replace(text.find("\"approach\": \"top\""), 17, "\"approach\": \"up\"");
    std::ofstream(bad, std::ios::binary) << text;
  }
  ExpectThrowsWith(
      [&] { (void)LoadPlan(bad.string()); },
      "plan '" + bad.string() + "': approach: must be \"top\" or \"side\", got \"up\"");
  std::filesystem::remove_all(dir);
}

// A plan records the hashes of the hand's URDF and of its traits; HandChanges names each that
// differs in the hand loaded to run it. The Allegro's built-in plan against copies of its URDF
// and traits in a folder of their own, as a user keeps a hand's files.
TEST(PlansTest, HandChangesNamesTheUrdfOrTheTraitsThatDiffer) {
  const LoadedPlan loaded = LoadPlan("builtin:allegro-v4/glue-stick/2-finger-top");
  const model::GraspPlan& plan = loaded.plan;
  ASSERT_EQ(plan.hand.traits_sha256, model::HandTraitsSha256(BuiltinHandTraits("allegro-v4")));
  EXPECT_TRUE(HandChanges(plan, LoadHand("allegro-v4"), "p.json").empty());

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsg_hand_changes_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path urdf = dir / "allegro.urdf";
  const std::filesystem::path traits = dir / "allegro.traits.json";
  const std::string urdf_text(BuiltinHandUrdf("allegro-v4"));
  const std::string traits_text(BuiltinHandTraitsText("allegro-v4"));
  std::ofstream(urdf, std::ios::binary) << urdf_text;
  // The same values with other sources and layout: the same traits.
  {
    std::string text = traits_text;
    for (std::size_t at = text.find("\"source\""); at != std::string::npos;
         at = text.find("\"source\"", at + 1)) {
      const std::size_t open = text.find('"', text.find(':', at) + 1);
      const std::size_t close = text.find('"', open + 1);
      text.replace(open, close - open + 1, "\"our lab's copy\"");
    }
    std::ofstream(traits, std::ios::binary) << "\n\n" << text;
  }
  EXPECT_TRUE(HandChanges(plan, LoadHand(urdf.string()), "p.json").empty());

  // Another torque noise: the traits differ, named with both hashes.
  {
    std::string text = traits_text;
    const std::string noise = "\"noise_N_m\": 0.002";
    const std::size_t at = text.find(noise);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, noise.size(), "\"noise_N_m\": 0.003");
    std::ofstream(traits, std::ios::binary) << text;
  }
  const LoadedHand noisier = LoadHand(urdf.string());
  ASSERT_EQ(noisier.hand.traits().torque_noise_N_m, 0.003);
  std::vector<std::string> changes = HandChanges(plan, noisier, "p.json");
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0],
            "plan 'p.json' was made with the traits of hand 'allegro-v4' hashing to " +
                plan.hand.traits_sha256.substr(0, 12) + "…, the traits loaded now (" +
                traits.string() + ") hash to " +
                model::HandTraitsSha256(noisier.hand.traits()).substr(0, 12) +
                "…: its thumb, torque sensing or noise, bus or position resolution differ");

  // No sidecar: the defaults (joint torque sensors, no bus) are other traits too.
  std::filesystem::remove(traits);
  changes = HandChanges(plan, LoadHand(urdf.string()), "p.json");
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_NE(changes[0].find("the traits loaded now (defaults)"), std::string::npos) << changes[0];

  // A plan that does not record its traits is not checked for them; a changed URDF is named.
  model::GraspPlan unrecorded = plan;
  unrecorded.hand.traits_sha256.clear();
  EXPECT_TRUE(HandChanges(unrecorded, LoadHand("allegro-v4"), "p.json").empty());
  std::ofstream(urdf, std::ios::binary) << urdf_text << "<!-- recalibrated -->\n";
  std::ofstream(traits, std::ios::binary) << traits_text;
  const LoadedHand edited = LoadHand(urdf.string());
  changes = HandChanges(plan, edited, "p.json");
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0], "plan 'p.json' was made for hand 'allegro-v4' with URDF SHA-256 " +
                            plan.hand.sha256.substr(0, 12) +
                            "…, the hand loaded now ('allegro.urdf') has " +
                            edited.sha256.substr(0, 12) + "…: its geometry or joints may differ");
  std::filesystem::remove_all(dir);
}

// Applies `change` to the 3-finger plan and expects CheckPlanAgainstHand to reject it.
void ExpectRejected(const std::function<void(model::GraspPlan&)>& change, const std::string& text) {
  model::GraspPlan plan = LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top").plan;
  change(plan);
  const LoadedHand hand = LoadHand("dlr-hit-ii");
  ExpectThrowsWith([&] { CheckPlanAgainstHand(plan, hand.hand, "p.json"); }, text);
}

void SetPreshape(model::GraspPlan& plan, const std::string& joint, double value) {
  for (auto& [name, v] : plan.preshape) {
    if (name == joint) v = value;
  }
}

TEST(PlansTest, CheckPlanAgainstHandNamesTheField) {
  ExpectRejected([](model::GraspPlan& p) { p.fingers[2].name = "pinky"; },
                 "plan 'p.json': fingers[2].name: \"pinky\" is not a finger of hand 'dlr-hit-ii' "
                 "(its fingers: thumb, index, middle, ring, little)");
  ExpectRejected([](model::GraspPlan& p) { p.preshape[4].first = "index_j9"; },
                 "plan 'p.json': preshape.index_j9: no joint \"index_j9\" in hand 'dlr-hit-ii'");
  ExpectRejected([](model::GraspPlan& p) { p.preshape[0].first = "joint 1"; },
                 "plan 'p.json': preshape[\"joint 1\"]: no joint \"joint 1\"");
  ExpectRejected([](model::GraspPlan& p) { p.preshape[5].first = "index_j3"; },
                 "plan 'p.json': preshape.index_j3: joint \"index_j3\" of hand 'dlr-hit-ii' is "
                 "coupled to \"index_j2\" (mimic); the preshape gives actuated joints only");
  ExpectRejected([](model::GraspPlan& p) { p.preshape[5].first = "index_tip_joint"; },
                 "plan 'p.json': preshape.index_tip_joint: joint \"index_tip_joint\" of hand "
                 "'dlr-hit-ii' is fixed; the preshape gives actuated joints only");
  ExpectRejected([](model::GraspPlan& p) { SetPreshape(p, "index_j1", 1.6); },
                 "plan 'p.json': preshape.index_j1: 1.6 is outside the limits [0, "
                 "1.483529864] of joint \"index_j1\" of hand 'dlr-hit-ii'");
  ExpectRejected([](model::GraspPlan& p) { SetPreshape(p, "ring_j0", -0.3); },
                 "plan 'p.json': preshape.ring_j0: -0.3 is outside the limits [-0.2617993878, "
                 "0.2617993878]");
  ExpectRejected([](model::GraspPlan& p) { p.preshape.pop_back(); },
                 "plan 'p.json': preshape: actuated joint \"little_j2\" of hand 'dlr-hit-ii' is "
                 "missing (the preshape must give every actuated joint)");
  ExpectRejected([](model::GraspPlan& p) { p.preshape[1].first = "thumb_j0"; },
                 "plan 'p.json': preshape.thumb_j0: joint \"thumb_j0\" is given twice");
}

// The coupled hand: θ1 = 2 q0 with θ1 in [-0.5, 0.5].
TEST(PlansTest, CheckPlanAgainstHandChecksCoupledJointLimits) {
  const model::Hand hand = model::Hand::FromUrdf(vsg::testing::kCoupledHandUrdf, "coupled.urdf");
  model::GraspPlan plan = LoadPlan("builtin:dlr-hit-ii/glue-stick/2-finger-top").plan;
  plan.preshape = {{"thumb_j0", 0.2}, {"index_j0", 0.0}};
  EXPECT_NO_THROW(CheckPlanAgainstHand(plan, hand, "c.json"));
  plan.preshape = {{"thumb_j0", 0.3}, {"index_j0", 0.0}};
  ExpectThrowsWith([&] { CheckPlanAgainstHand(plan, hand, "c.json"); },
                   "plan 'c.json': preshape.thumb_j0: 0.3 puts the coupled joint \"thumb_j1\" at "
                   "0.6, outside its limits [-0.5, 0.5] (hand 'coupled')");
}

}  // namespace
}  // namespace vsg::datasets
