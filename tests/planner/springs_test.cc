#include "planner/springs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "model/types.h"
#include "tests/expect_throws.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;
using vsg::testing::ExpectThrowsWith;

constexpr double kDeg = std::numbers::pi / 180.0;
const Vector3d kUp = Vector3d::UnitZ();

// Sphere centre and inward normal of a fingertip touching an upright cylinder (axis z through
// the origin, radius R, sphere radius r) at azimuth phi and height z.
struct Tip {
  Vector3d centre;
  Vector3d normal_in;
};
Tip OnCylinder(double phi, double z, double R = 0.025, double r = 0.0093) {
  const Vector3d out(std::cos(phi), std::sin(phi), 0.0);
  return {(R + r) * out + z * kUp, -out};
}

double Capacity(const std::vector<Tip>& tips, double mu) {
  std::vector<Vector3d> c, n;
  for (const Tip& t : tips) {
    c.push_back(t.centre);
    n.push_back(t.normal_in);
  }
  return CalcHoldCapacity(c, n, kUp, mu);
}

// Two antipodal tips: both spring forces are normal, each contact gives μ per newton, and the
// grip force equals CalcGripForce's count (the two rules agree where that count is exact).
// The torque sensing a plan is made for: the hand's traits unless the request overrides them;
// a hand without a torque signal and an overridden kind without its noise are refused.
TEST(SpringsTest, SensingComesFromTheTraitsUnlessTheRequestSetsIt) {
  const std::string urdf = R"(<robot name="pinch">
    <link name="palm"/>
    <joint name="a_j" type="revolute"><parent link="palm"/><child link="a_tip"/>
      <origin xyz="0.02 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <link name="a_tip"><collision name="fingertip"><geometry><sphere radius="0.01"/></geometry>
      </collision></link>
    <joint name="b_j" type="revolute"><parent link="palm"/><child link="b_tip"/>
      <origin xyz="-0.02 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <link name="b_tip"><collision name="fingertip"><geometry><sphere radius="0.01"/></geometry>
      </collision></link>
  </robot>)";
  model::HandTraits traits;
  traits.thumb_finger = "a";
  traits.torque_sensing = TorqueSensing::kExternalEstimate;
  traits.torque_noise_N_m = 0.004;
  traits.source = "t.traits.json";
  const model::Hand hand = model::Hand::FromUrdf(urdf, "pinch.urdf", traits);
  SpringRequest request;
  SensingChoice c = ResolveSensing(request, hand);
  EXPECT_EQ(c.kind, TorqueSensing::kExternalEstimate);
  EXPECT_EQ(c.noise_N_m, 0.004);
  request.torque_noise_N_m = 0.001;
  c = ResolveSensing(request, hand);
  EXPECT_EQ(c.kind, TorqueSensing::kExternalEstimate);
  EXPECT_EQ(c.noise_N_m, 0.001);
  request.torque_sensing = TorqueSensing::kJointTorqueSensor;
  c = ResolveSensing(request, hand);
  EXPECT_EQ(c.kind, TorqueSensing::kJointTorqueSensor);
  EXPECT_EQ(c.noise_N_m, 0.001);
  request.torque_noise_N_m.reset();
  ExpectThrowsWith([&] { ResolveSensing(request, hand); },
                   "SpringRequest: torque_sensing joint_torque_sensor differs from the traits of "
                   "hand 'pinch' (external_estimate): give torque_noise_N_m for it too");
  traits.torque_sensing = TorqueSensing::kNone;
  traits.torque_noise_N_m = 0.0;
  const model::Hand numb = model::Hand::FromUrdf(urdf, "pinch.urdf", traits);
  ExpectThrowsWith([&] { ResolveSensing(SpringRequest{}, numb); },
                   "hand 'pinch' (traits: t.traits.json): torque sensing \"none\": the "
                   "executor's contact detection needs joint torque sensors or an external-torque "
                   "estimate");
  request = SpringRequest{};
  request.torque_noise_N_m = 0.0;
  ExpectThrowsWith([&] { request.Validate(); }, "torque_noise_N_m = 0 must be finite and positive");
}

TEST(SpringsTest, AntipodalPairCapacityIsTwoMu) {
  const std::vector<Tip> tips = {OnCylinder(0.0, 0.05), OnCylinder(std::numbers::pi, 0.05)};
  EXPECT_NEAR(Capacity(tips, 0.5), 1.0, 1e-12);
  SpringRequest r;
  r.min_grip_force_N = 0.1;
  const std::vector<Vector3d> c = {tips[0].centre, tips[1].centre};
  const std::vector<Vector3d> n = {tips[0].normal_in, tips[1].normal_in};
  EXPECT_NEAR(CalcHoldGripForce(r, c, n, kUp, 0.5, 0.35), CalcGripForce(r, 2, 0.5, 0.35), 1e-12);
  // F = s m g / (2 μ) = 2 · 0.35 · 9.80665 / 1.
  EXPECT_NEAR(CalcHoldGripForce(r, c, n, kUp, 0.5, 0.35), 0.7 * model::kStandardGravity_m_per_s2,
              1e-12);
}

// A pair φ apart on the circle: the spring line (the chord) makes β = 90° − φ/2 with each
// normal, so each contact has a = cos β normal and sin β horizontal tangential per newton, and
// the friction left for the vertical is √(μ² cos² β − sin² β) — nothing once tan β > μ.
TEST(SpringsTest, ChordPairCapacityFollowsTheFrictionCone) {
  for (double phi_deg : {180.0, 170.0, 150.0, 130.0, 127.0}) {
    SCOPED_TRACE(phi_deg);
    const double beta = (90.0 - phi_deg / 2) * kDeg;
    const double mu = 0.5;
    const double expected = 2 * std::sqrt(std::max(0.0, mu * mu * std::cos(beta) * std::cos(beta) -
                                                            std::sin(beta) * std::sin(beta)));
    EXPECT_NEAR(Capacity({OnCylinder(0.3, 0.1), OnCylinder(0.3 + phi_deg * kDeg, 0.1)}, mu),
                expected, 1e-12);
  }
  // tan β = tan 40° = 0.84 > μ: the tips slide along the surface, the springs cannot hold.
  EXPECT_EQ(Capacity({OnCylinder(0.0, 0.1), OnCylinder(100 * kDeg, 0.1)}, 0.5), 0.0);
  SpringRequest r;
  const Tip a = OnCylinder(0.0, 0.1), b = OnCylinder(100 * kDeg, 0.1);
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldGripForce(r, {a.centre, b.centre}, {a.normal_in, b.normal_in}, kUp, 0.5,
                                0.35);
      },
      "CalcHoldGripForce: the thumb springs cannot hold the object by friction at these "
      "contacts");
}

// Contacts at different heights: the spring line tilts by h over the horizontal 2 (R + r);
// its vertical part pushes the lower tip up and the upper one down by the same amount, so the
// sum is μ times the two normal components, 2 μ · 2 (R + r) / L.
TEST(SpringsTest, HeightDifferenceLeavesTheNormalShareOnly) {
  const double h = 0.02, d = 2 * (0.025 + 0.0093);
  const double L = std::hypot(d, h);
  const double mu = 0.5;
  EXPECT_NEAR(Capacity({OnCylinder(0.0, h), OnCylinder(std::numbers::pi, 0.0)}, mu), 2 * mu * d / L,
              1e-12);
}

// A finger whose spring line is outside its friction cone slides until its spring relaxes: it
// adds nothing and takes its pull off the thumb, so the capacity equals that of the grasp
// without it (here: an antipodal pair plus a finger 90 deg from the thumb, β = 45 deg).
TEST(SpringsTest, FingerOutsideItsConeIsLeftOut) {
  const std::vector<Tip> pair = {OnCylinder(0.0, 0.1), OnCylinder(std::numbers::pi, 0.1)};
  std::vector<Tip> three = pair;
  three.push_back(OnCylinder(0.5 * std::numbers::pi, 0.1));
  EXPECT_NEAR(Capacity(three, 0.5), Capacity(pair, 0.5), 1e-12);
  EXPECT_NEAR(Capacity(three, 0.5), 1.0, 1e-12);
  // With μ = 1.2 (> tan 45°) the third finger holds: it adds √(μ² − 1) / 2 (a = t = 1/√2) and
  // turns the thumb's force by 45 deg: thumb a = 1 + 1/√2, t = 1/√2.
  const double mu = 1.2;
  const double third = std::sqrt(mu * mu * 0.5 - 0.5);
  const double a1 = 1.0 + std::sqrt(0.5);
  const double thumb = std::sqrt(mu * mu * a1 * a1 - 0.5);
  EXPECT_NEAR(Capacity(three, mu), mu + third + thumb, 1e-12);
}

// The spray-bottle contacts of the built-in 5-finger plan (azimuths 56, 132, 168, 204, 241 deg,
// one height): the thumb star's lines are far from the normals, so per newton the five
// contacts give much less than the μ · 2 (n − 1) = 4 N of CalcGripForce's count; the index
// and middle lines are outside their friction cones (β = 52° and 34° > atan μ = 26.6°): only
// the thumb, the ring (β = 16°) and the little (β = 2.5°) hold, as the simulation shows
// (tests/sim/five_finger_trial_test.cc).
TEST(SpringsTest, SprayBottleFiveFingerCapacity) {
  const std::vector<double> az = {56, 132, 168, 204, 241};
  std::vector<Tip> tips;
  for (double a : az) tips.push_back(OnCylinder(a * kDeg, 0.17));
  const double c = Capacity(tips, 0.5);
  EXPECT_GT(c, 1.0);
  EXPECT_LT(c, 2.0);
  // The same as the thumb, ring and little alone.
  EXPECT_NEAR(c, Capacity({tips[0], tips[3], tips[4]}, 0.5), 1e-12);
  // The index (thumb–index chord 76° → β = 52°) is outside its cone.
  const Vector3d u_index = (tips[0].centre - tips[1].centre).normalized();
  EXPECT_LT(u_index.dot(tips[1].normal_in), std::cos(std::atan(0.5)));
  SpringRequest r;
  r.min_grip_force_N = 2.2;
  std::vector<Vector3d> centres, normals;
  for (const Tip& t : tips) {
    centres.push_back(t.centre);
    normals.push_back(t.normal_in);
  }
  const double F = CalcHoldGripForce(r, centres, normals, kUp, 0.5, 0.35);
  EXPECT_NEAR(F * c, 2 * 0.35 * model::kStandardGravity_m_per_s2, 1e-9);
  // The old count would ask 1.72 N (→ the 2.2 N floor): 60 % of what these contacts need.
  EXPECT_NEAR(CalcGripForce(r, 5, 0.5, 0.35), 2.2, 1e-12);
  EXPECT_GT(F, 1.5 * 2.2);
}

TEST(SpringsTest, HoldCapacityRejectsBadInput) {
  const Tip a = OnCylinder(0.0, 0.1), b = OnCylinder(std::numbers::pi, 0.1);
  ExpectThrowsWith([&] { (void)CalcHoldCapacity({a.centre}, {a.normal_in}, kUp, 0.5); },
                   "CalcHoldCapacity: at least 2 sphere centres and one inward normal per centre");
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldCapacity({a.centre, b.centre}, {a.normal_in}, kUp, 0.5);
      },
      "CalcHoldCapacity: at least 2 sphere centres and one inward normal per centre");
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldCapacity({a.centre, b.centre}, {a.normal_in, 2 * b.normal_in}, kUp, 0.5);
      },
      "CalcHoldCapacity: contact 1: non-finite centre or non-unit normal");
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldCapacity({a.centre, a.centre}, {a.normal_in, b.normal_in}, kUp, 0.5);
      },
      "CalcHoldCapacity: finger 1 sphere centre coincides with the thumb's");
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldCapacity({a.centre, b.centre}, {a.normal_in, b.normal_in}, kUp, 0.0);
      },
      "CalcHoldCapacity: friction must be finite and positive");
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldCapacity({a.centre, b.centre}, {a.normal_in, b.normal_in}, 2 * kUp, 0.5);
      },
      "CalcHoldCapacity: up must be a unit vector");
  SpringRequest r;
  ExpectThrowsWith(
      [&] {
        (void)CalcHoldGripForce(r, {a.centre, b.centre}, {a.normal_in, b.normal_in}, kUp, 0.5,
                                -1.0);
      },
      "CalcHoldGripForce: mass_kg must be finite and positive");
}


// Rest lengths with margin (CalcMarginRestLengths) against the analytic two-finger pinch of a
// vertical cylinder: thumb and finger move along the x axis towards each other at z = 0, their
// paths ending at the planned touches x = ±(R + r). Shifting the cylinder by t across the line
// (along y) makes them touch at x = ±√((R + r)² − t²): the chord 2√((R + r)² − t²), the
// inward normals tilted by θ = asin(t / (R + r)) from the line, and each contact's most upward
// friction √(μ² cos²θ − sin²θ) per newton of spring force, so the hold needs
// F(t) = s m g / (2 √(μ² cos²θ − sin²θ)). Shifting it along the line (x) keeps the chord
// 2 (R + r): the finger on the far side runs past its path's end, on towards the thumb.
TEST(MarginRestLengthsTest, TwoFingerPinchOfACylinderMatchesTheAnalyticChordAndHold) {
  constexpr double R = 0.015, r = 0.0093, mu = 0.5, m = 0.04, K = 220.0, s = 2.0;
  const double c = R + r;
  const ObjectDistance cylinder = [](const Eigen::Vector3d& p) {
    const double radial = std::hypot(p.x(), p.y()) - R, axial = std::abs(p.z()) - 0.05;
    if (radial > 0.0 && axial > 0.0) return std::hypot(radial, axial);
    return std::max(radial, axial);
  };
  const std::vector<std::vector<Eigen::Vector3d>> paths = {
      {{0.07, 0, 0}, {0.05, 0, 0}, {c, 0, 0}}, {{-0.07, 0, 0}, {-0.04, 0, 0}, {-c, 0, 0}}};
  const std::vector<double> radii = {r, r};
  SpringRequest request;
  request.thumb_stiffness_N_per_m = K;
  request.grip_safety_factor = s;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double g = model::kStandardGravity_m_per_s2;
  auto hold = [&](double t) {
    const double th = std::asin(t / c);
    return s * m * g / (2 * std::sqrt(mu * mu * std::cos(th) * std::cos(th) -
                                      std::sin(th) * std::sin(th)));
  };
  auto chord = [&](double t) { return 2 * std::sqrt(c * c - t * t); };

  // No errors: the planned chord less the planned hold force over K.
  MarginRestLengths none =
      CalcMarginRestLengths(request, paths, radii, cylinder, {}, up, mu, m, 10.0);
  ASSERT_EQ(none.rest_length_m.size(), 1u);
  EXPECT_NEAR(none.planned_chord_m[0], 2 * c, 1e-5);
  EXPECT_NEAR(none.planned_grip_force_N, s * m * g / (2 * mu), 1e-9);
  EXPECT_NEAR(none.rest_length_m[0], 2 * c - s * m * g / (2 * mu) / K, 1e-5);

  // Lateral shifts of 5 and 8 mm (θ = 12 and 19 deg, inside the 26.6 deg cone) and a shift
  // along the line: the margin comes from the largest lateral shift.
  const std::vector<Eigen::Vector3d> errors = {
      {0, 0.005, 0}, {0, -0.008, 0}, {0.006, 0, 0}, {-0.004, 0, 0}};
  MarginRestLengths margin =
      CalcMarginRestLengths(request, paths, radii, cylinder, errors, up, mu, m, 10.0);
  EXPECT_EQ(margin.errors_counted, 4);
  EXPECT_NEAR(margin.min_chord_m[0], chord(0.008), 2e-5);
  const double expected = std::min({2 * c - hold(0.0) / K, chord(0.005) - hold(0.005) / K,
                                    chord(0.008) - hold(0.008) / K});
  EXPECT_NEAR(margin.rest_length_m[0], expected, 2e-5);
  EXPECT_NEAR(margin.planned_force_N[0], K * (2 * c - expected), 5e-3);
  // The spring pulls with at least the hold force at every counted shift.
  for (double t : {0.0, 0.005, 0.008}) {
    EXPECT_GE(K * (chord(t) - margin.rest_length_m[0]), hold(t) - 5e-3) << t;
  }

  // 12 mm across (θ = 30 deg) is outside the friction cone: no squeeze holds there, the shift
  // is not counted and does not shorten the rest length.
  MarginRestLengths outside = CalcMarginRestLengths(request, paths, radii, cylinder,
                                                    {{0, 0.012, 0}}, up, mu, m, 10.0);
  EXPECT_EQ(outside.errors_counted, 0);
  EXPECT_NEAR(outside.rest_length_m[0], none.rest_length_m[0], 1e-9);
}

// The cage (ToleratedErrors): preshaped fingertips at x = ±0.07 m beside a φ30 mm cylinder
// stay clear of it while it moves 0.07 − (R + r) towards either of them, and as far as asked
// (max_shift) across.
TEST(MarginRestLengthsTest, ToleratedErrorsAreTheShiftsThatKeepThePreshapeClear) {
  constexpr double R = 0.015, r = 0.0093;
  const ObjectDistance cylinder = [](const Eigen::Vector3d& p) {
    return std::hypot(p.x(), p.y()) - R;
  };
  const std::vector<std::vector<Eigen::Vector3d>> paths = {{{0.07, 0, 0}, {R + r, 0, 0}},
                                                           {{-0.07, 0, 0}, {-R - r, 0, 0}}};
  const std::vector<Eigen::Vector3d> e = ToleratedErrors(
      paths, {r, r}, cylinder, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 0.06, 4, 2);
  ASSERT_EQ(e.size(), 8u);
  EXPECT_NEAR(e[1].x(), 0.07 - R - r, 1e-4);   // towards the thumb, full shift
  EXPECT_NEAR(e[0].x(), (0.07 - R - r) / 2, 1e-4);
  EXPECT_NEAR(e[3].y(), 0.06, 1e-12);          // across: as far as asked
  EXPECT_NEAR(e[5].x(), -(0.07 - R - r), 1e-4);  // towards the finger
  ExpectThrowsWith(
      [&] {
        (void)ToleratedErrors(paths, {r}, cylinder, Eigen::Vector3d::UnitX(),
                              Eigen::Vector3d::UnitY(), 0.06, 4, 2);
      },
      "ToleratedErrors: at least 1 approach paths and one sphere radius per path");
}

}  // namespace
}  // namespace vsg::planner

namespace vsg::planner {
namespace {

// ChooseThumbStiffness on hand-made chords, against the closed forms of its rules. One spring,
// planned chord 50 mm, fingertip radii 9.3 mm, links-only masses 16 g, fingertip limits 10 N.
MarginChords OneChord(double force_N) {
  MarginChords c;
  c.planned_chord_m = {0.05};
  c.planned_force_N = force_N;
  c.contact_radius_sum_m = {2 * 0.0093};
  return c;
}

SpringBodies OneSpring(double limit_N) {
  SpringBodies b;
  b.thumb_mass_kg = {0.016};
  b.finger_mass_kg = {0.016};
  b.reduced_mass_kg = {0.008};
  b.finger_force_limit_N = {limit_N};
  b.thumb_force_limit_N = limit_N;
  b.spring_unit_H = {Eigen::Vector3d::UnitX()};
  return b;
}

// 6 N at a 50 mm chord: 220 N/m would squeeze 27.3 mm, more than half the chord; the smallest K
// on the 5 % grid with 6 / K ≤ 25 mm (K ≥ 240 N/m) is 220 × 1.05² = 242.55 N/m. The damping
// follows K, 5 √(K / 220) N·s/m, below its cap min(m_1 / ((n − 1) Δt), m_i / Δt) = 16 N·s/m;
// the stiffness bound is where K Δt = D(K): D reaches the cap at 220 (16 / 5)² = 2253 N/m, so
// K_max is the last grid point ≤ 16 / 1e-3 = 16000 N/m.
TEST(ChooseThumbStiffnessTest, SmallestGridStiffnessWithinTheSqueezeBoundAndTheDampingFollows) {
  const SpringRequest request;
  const StiffnessChoice c = ChooseThumbStiffness(request, OneChord(6.0), OneSpring(10.0));
  ASSERT_TRUE(c.ok) << c.why;
  EXPECT_NEAR(c.stiffness_N_per_m, 220.0 * 1.05 * 1.05, 1e-9);
  EXPECT_LE(6.0 / c.stiffness_N_per_m, 0.025);
  EXPECT_GT(6.0 / (c.stiffness_N_per_m / 1.05), 0.025);
  ASSERT_EQ(c.damping_N_s_per_m.size(), 1u);
  EXPECT_NEAR(c.damping_N_s_per_m[0], 5.0 * 1.05, 1e-12);
  EXPECT_LE(c.max_stiffness_N_per_m, 16000.0);
  EXPECT_GT(c.max_stiffness_N_per_m * 1.05, 16000.0);
  ASSERT_EQ(c.rest.rest_length_m.size(), 1u);
  EXPECT_NEAR(c.rest.rest_length_m[0], 0.05 - 6.0 / c.stiffness_N_per_m, 1e-12);
  EXPECT_NEAR(c.thumb_push_N, 6.0, 1e-9);
  // A light object keeps the paper's 220 N/m and the fixed 5 N·s/m; the force floor is 2.2 N.
  const StiffnessChoice light = ChooseThumbStiffness(request, OneChord(0.5), OneSpring(10.0));
  ASSERT_TRUE(light.ok) << light.why;
  EXPECT_EQ(light.stiffness_N_per_m, 220.0);
  EXPECT_EQ(light.damping_N_s_per_m[0], 5.0);
  EXPECT_NEAR(light.rest.rest_length_m[0], 0.05 - 2.2 / 220.0, 1e-12);
}

// A counted error with a 44 mm chord and 3 N: the margin rest length is
// min(50 mm − F0/K, 44 mm − 3/K); the spring then pulls ≥ 3 N there and ≥ F0 at the plan.
TEST(ChooseThumbStiffnessTest, MarginRestLengthsGiveTheForceAtEveryCountedChord) {
  MarginChords c = OneChord(2.5);
  c.chord_m = {{0.044}, {0.048}};
  c.force_N = {3.0, 2.0};
  const MarginRestLengths m = MarginRestLengthsAt(c, 220.0, 2.2);
  ASSERT_EQ(m.rest_length_m.size(), 1u);
  EXPECT_EQ(m.errors_counted, 2);
  EXPECT_NEAR(m.rest_length_m[0], std::min(0.05 - 2.5 / 220.0, 0.044 - 3.0 / 220.0), 1e-12);
  EXPECT_GE(220.0 * (0.044 - m.rest_length_m[0]), 3.0 - 1e-12);
  EXPECT_GE(220.0 * (0.048 - m.rest_length_m[0]), 2.2 - 1e-12);
  EXPECT_NEAR(m.min_chord_m[0], 0.044, 1e-12);
  // A planned-force limit of 4 N cuts the 44 mm chord (it would need 220 (50 − 30.4) mm =
  // 4.3 N at the plan) and keeps the 48 mm one.
  const MarginRestLengths cut = MarginRestLengthsAt(c, 220.0, 2.2, {4.0});
  EXPECT_EQ(cut.errors_counted, 1);
  EXPECT_NEAR(cut.rest_length_m[0], std::min(0.05 - 2.5 / 220.0, 0.048 - 2.2 / 220.0), 1e-12);
  EXPECT_LE(cut.planned_force_N[0], 4.0 + 1e-12);
}

// The thumb's push bounds the margin: two springs 30 deg either side of x (the thumb pushes with
// 2 cos 30° = 1.732 × the mean pull). Planned chords 50 mm, F0 2.2 N (push 3.81 N); an error with
// 40 mm chords would set the rest lengths to 30 mm (4.4 N each, push 7.62 N). A thumb limit of
// 6 N cuts it (the Allegro potted-meat can: a margin push of 22 N against 8.2 N shoved the
// object away); 8 N keeps it.
TEST(ChooseThumbStiffnessTest, ThumbPushLimitCutsTheMarginErrors) {
  MarginChords c;
  c.planned_chord_m = {0.05, 0.05};
  c.planned_force_N = 2.2;
  c.contact_radius_sum_m = {0.0186, 0.0186};
  c.chord_m = {{0.04, 0.04}};
  c.force_N = {2.2};
  const double c30 = std::cos(std::numbers::pi / 6), s30 = std::sin(std::numbers::pi / 6);
  const std::vector<Eigen::Vector3d> u = {{c30, s30, 0.0}, {c30, -s30, 0.0}};
  const MarginRestLengths cut = MarginRestLengthsAt(c, 220.0, 2.2, {10.0, 10.0}, u, 6.0);
  EXPECT_EQ(cut.errors_counted, 0);
  EXPECT_NEAR(cut.rest_length_m[0], 0.05 - 0.01, 1e-12);
  const MarginRestLengths kept = MarginRestLengthsAt(c, 220.0, 2.2, {10.0, 10.0}, u, 8.0);
  EXPECT_EQ(kept.errors_counted, 1);
  EXPECT_NEAR(kept.rest_length_m[0], 0.04 - 0.01, 1e-12);
  EXPECT_NEAR(kept.planned_force_N[0], 4.4, 1e-9);
}

// The named rules: a grip force above a finger's fingertip force limit is refused before any
// squeeze is computed; a thumb that pushes with the sum of two spring pulls above its limit is
// reported (saturation), not refused.
// A grip above the fingertip limit is capped there with the margin it keeps, s × limit / F:
// 12 N wanted at s = 2 against a 10 N limit keeps 2 × 10 / 12 = 1.67 × the weight; 25 N keeps
// 0.8 and is refused by name (main 09ef1a1 refused both).
TEST(ChooseThumbStiffnessTest, FingertipForceLimitCapsTheGripAndTheThumbSumIsReported) {
  const SpringRequest request;
  const StiffnessChoice over = ChooseThumbStiffness(request, OneChord(12.0), OneSpring(10.0));
  ASSERT_TRUE(over.ok) << over.why;
  EXPECT_NEAR(over.grip_safety_factor, 2.0 * 10.0 / 12.0, 1e-12);
  EXPECT_NEAR(over.rest.planned_grip_force_N, 10.0, 1e-12);
  EXPECT_NEAR(over.rest.planned_force_N[0], 10.0, 1e-9);
  EXPECT_NE(over.why.find("exceeds the fingertip force limit 10 N"), std::string::npos)
      << over.why;
  EXPECT_NE(over.why.find("the springs hold 1.67 x the weight"), std::string::npos) << over.why;
  const StiffnessChoice far = ChooseThumbStiffness(request, OneChord(25.0), OneSpring(10.0));
  EXPECT_FALSE(far.ok);
  EXPECT_NE(far.why.find("exceeds the fingertip force limit 10 N"), std::string::npos)
      << far.why;
  EXPECT_NE(far.why.find("at the limit the springs hold 0.8 x the weight"), std::string::npos)
      << far.why;
  // Within the limit the margin is the request's.
  EXPECT_NEAR(ChooseThumbStiffness(request, OneChord(6.0), OneSpring(10.0)).grip_safety_factor,
              2.0, 0.0);
  MarginChords two;
  two.planned_chord_m = {0.05, 0.05};
  two.planned_force_N = 6.0;
  two.contact_radius_sum_m = {0.0186, 0.0186};
  SpringBodies b;
  b.thumb_mass_kg = b.finger_mass_kg = {0.016, 0.016};
  b.reduced_mass_kg = {0.008, 0.008};
  b.finger_force_limit_N = {10.0, 10.0};
  b.thumb_force_limit_N = 10.0;
  const double c30 = std::cos(std::numbers::pi / 6), s30 = std::sin(std::numbers::pi / 6);
  b.spring_unit_H = {{c30, s30, 0.0}, {c30, -s30, 0.0}};
  const StiffnessChoice sum = ChooseThumbStiffness(request, two, b);
  ASSERT_TRUE(sum.ok) << sum.why;
  EXPECT_NEAR(sum.thumb_push_N, 2 * c30 * 6.0, 1e-9);  // 10.4 N > 10 N: saturates
  EXPECT_GT(sum.thumb_push_N, sum.thumb_force_limit_N);
  // The thumb carries both springs' damping: cap m_1 / (2 Δt) = 8 N·s/m.
  EXPECT_LE(sum.damping_N_s_per_m[0], 8.0);
}

}  // namespace
}  // namespace vsg::planner
