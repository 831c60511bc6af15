// Tests of the grasp planner (planner/plan.h) and its spring choice (planner/springs.h).
// Oracles: the analytic antipodal grasp of a cylinder, forward kinematics of the planned
// configurations, an independent FCL re-check of the plan as written (preshape, arm approach,
// fingertip paths re-solved by IK at 1 mm steps), the rest-length formula, the minimum kinetic
// energy characterisation of the effective mass, and the plan's JSON round trip into the
// executor config.

#include "planner/plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "model/kinematics.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/ik.h"
#include "planner/plan_internal.h"
#include "planner/springs.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using model::HandVector;

struct Fixture {
  datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  datasets::LoadedObject object = datasets::LoadObject("glue-stick");
};

// Planning takes ~0.5 s in Release but 10-30x longer under the sanitizers; the default 10 s
// wall-clock timeout is not what these tests are about (TimeoutIsAStatus tests it).
constexpr double kTestTimeout_s = 600.0;

PlanResult Plan(const Fixture& fx, FingerForm form,
                std::optional<model::Approach> side = model::Approach::kTop) {
  PlanRequest r;
  r.timeout_s = kTestTimeout_s;
  r.fingers = form;
  r.approach = side;
  return PlanGrasp(fx.hand.hand, fx.object.object, r);
}

// The result of one plan per form, computed once (planning takes ~0.5 s).
const PlanResult& Cached(FingerForm form) {
  static const Fixture fx;
  static const PlanResult two = Plan(fx, FingerForm::kTwo);
  static const PlanResult three = Plan(fx, FingerForm::kThree);
  return form == FingerForm::kTwo ? two : three;
}

HandVector Preshape(const model::Hand& hand, const model::GraspPlan& plan) {
  HandVector q = HandVector::Zero(hand.num_coordinates());
  for (const auto& [name, value] : plan.preshape) q[*hand.FindCoordinate(name)] = value;
  return q;
}

Vector3d Touch(const model::Hand& hand, const model::PlannedFinger& f) {
  const double r =
      hand.fingers()[static_cast<std::size_t>(*hand.FindFinger(f.name))].sphere_radius_m;
  return f.contact_point_H_m - r * f.contact_normal_H;
}

TEST(SpringsTest, RestLengthIsContactDistanceMinusSqueeze) {
  EXPECT_DOUBLE_EQ(CalcRestLength(0.0474, 2.2, 220.0), 0.0474 - 0.01);
  EXPECT_DOUBLE_EQ(CalcRestLength(0.05, 1.0, 100.0), 0.04);
  try {
    (void)CalcRestLength(0.005, 2.2, 220.0);
    FAIL() << "a squeeze longer than the distance must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is not shorter than the contact distance"),
              std::string::npos)
        << e.what();
  }
}

TEST(SpringsTest, GripForceCarriesTheWeightBySafetyFactor) {
  SpringRequest r;
  // 40 g, μ 0.5, 3 fingers: s m g / (2 μ (n − 1)) = 2 · 0.04 · 9.80665 / 2 = 0.39 N < 2.2 N.
  EXPECT_DOUBLE_EQ(CalcGripForce(r, 3, 0.5, 0.04), 2.2);
  // 1 kg: 2 · 9.80665 / (2 · 0.5 · 2) = 9.80665 N.
  EXPECT_NEAR(CalcGripForce(r, 3, 0.5, 1.0), 9.80665, 1e-12);
  EXPECT_THROW((void)CalcGripForce(r, 1, 0.5, 1.0), std::invalid_argument);
}

TEST(SpringsTest, DampingFromRatioAndBack) {
  EXPECT_DOUBLE_EQ(CalcDamping(1.0, 220.0, 0.05), 2.0 * std::sqrt(11.0));
  EXPECT_NEAR(CalcDampingRatio(CalcDamping(0.7, 160.0, 0.02), 160.0, 0.02), 0.7, 1e-15);
  SpringRequest r;
  r.thumb_damping_ratio = -1.0;
  try {
    r.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "SpringRequest: thumb_damping_ratio = -1 must be finite and positive");
  }
}

// m_u = 1 / (uᵀ J M⁻¹ Jᵀ u) is the smallest kinetic energy ×2 of a joint motion that moves the
// fingertip with unit speed along u; random such motions never go below it.
TEST(SpringsTest, EffectiveMassIsMinimumKineticEnergy) {
  const model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  model::HandKinematics kin(hand);
  HandVector q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  kin.Update(q);
  model::HandMatrix M;
  M = model::testing::ReferenceMassMatrix(kin);
  const int f = 1;
  const model::Finger& finger = hand.fingers()[1];
  const Eigen::MatrixXd Mf = M.block(finger.first_coordinate, finger.first_coordinate,
                                     finger.num_coordinates, finger.num_coordinates);
  const Eigen::MatrixXd J = kin.J_S(f);
  const Vector3d u = Vector3d(1, 2, -0.5).normalized();
  const double m = CalcEffectiveMass(kin, f, u);
  EXPECT_GT(m, 0.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd qd(finger.num_coordinates);
    for (int i = 0; i < qd.size(); ++i) qd[i] = n01(rng);
    const double speed = u.dot(J * qd);
    if (std::abs(speed) < 1e-6) continue;
    qd /= speed;  // unit fingertip speed along u
    EXPECT_GE(qd.dot(Mf * qd), m * (1 - 1e-12));
  }
  const Eigen::VectorXd best = Mf.ldlt().solve(J.transpose() * u);
  const Eigen::VectorXd qd = best / u.dot(J * best);
  EXPECT_NEAR(qd.dot(Mf * qd), m, 1e-12 * m);
}

TEST(PlanTest, StatusAndFormNamesRoundTrip) {
  for (FingerForm f : {FingerForm::kAuto, FingerForm::kTwo, FingerForm::kThree, FingerForm::kFive})
    EXPECT_EQ(FingerFormFromString(ToString(f)), f);
  EXPECT_EQ(ApproachRequestFromString("auto"), std::nullopt);
  for (model::Approach a : {model::Approach::kTop, model::Approach::kSide})
    EXPECT_EQ(ApproachRequestFromString(ToString(a)), a);
  EXPECT_THROW(ApproachRequestFromString("below"), std::invalid_argument);
  EXPECT_EQ(ToString(PlanStatus::kObjectTooLarge), "object too large");
  try {
    (void)FingerFormFromString("4");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "finger form '4': expected one of auto, 2, 3, 5");
  }
}

// Glue stick (cylinder φ30 mm), 2 fingers from above: the contacts are antipodal across the
// diameter, at one height, on the surface.
TEST(PlanTest, GlueStickTwoFingerTopIsAntipodal) {
  const PlanResult& r = Cached(FingerForm::kTwo);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  ASSERT_EQ(p.fingers.size(), 2u);
  EXPECT_EQ(p.fingers[0].name, "thumb");
  EXPECT_EQ(p.fingers[1].name, "index");
  const Isometry3d X_OH = p.X_HO.inverse();
  const Vector3d a = X_OH * p.fingers[0].contact_point_H_m;
  const Vector3d b = X_OH * p.fingers[1].contact_point_H_m;
  const Vector3d na = X_OH.linear() * p.fingers[0].contact_normal_H;
  const Vector3d nb = X_OH.linear() * p.fingers[1].contact_normal_H;
  // The mesh is a prism over a regular N-gon of circumradius 15 mm: a ray towards the axis meets
  // it between the apothem R cos(π/N) and R, with a facet normal within π/N of the radial line.
  const model::TriangleMesh& mesh = Fixture{}.object.object.mesh;
  int N = 0;  // vertices on the rim of the top face
  for (const Vector3d& v : mesh.vertices) {
    N += v.z() > 0.05 - 1e-9 && std::abs(std::hypot(v.x(), v.y()) - 0.015) < 1e-9;
  }
  ASSERT_GE(N, 16);
  const double half = std::numbers::pi / N;
  for (const Vector3d& c : {a, b}) {
    EXPECT_GE(std::hypot(c.x(), c.y()), 0.015 * std::cos(half) - 1e-9);
    EXPECT_LE(std::hypot(c.x(), c.y()), 0.015 + 1e-9);
  }
  EXPECT_NEAR(a.z(), b.z(), 1e-9);  // one height
  // Across the diameter, normals opposite within the facets: through the axis (the axis
  // generator's rays) or a pinch line (planner/geometry.h FindGraspLines) whose facet normals
  // are antipodal within π/N, so its midpoint is off the axis by at most R sin(π/N).
  EXPECT_GE((a - b).head<2>().norm(), 0.030 * std::cos(half) - 1e-9);
  EXPECT_LE((a - b).head<2>().norm(), 0.030 + 1e-9);
  EXPECT_LT((0.5 * (a + b)).head<2>().norm(), 0.015 * std::sin(half) + 1e-9);
  EXPECT_LE((na + nb).norm(), 2 * std::sin(half) + 1e-9);
  EXPECT_NEAR(na.z(), 0.0, 1e-9);  // horizontal (side wall)
  EXPECT_NEAR(nb.z(), 0.0, 1e-9);
  EXPECT_GE(std::abs(na.dot((b - a).normalized())), std::cos(half) - 1e-9);
  EXPECT_GE(std::abs(nb.dot((b - a).normalized())), std::cos(half) - 1e-9);
  EXPECT_EQ(p.approach, model::Approach::kTop);
  EXPECT_EQ(p.arm.approach_direction_W, Vector3d(0, 0, -1));
  EXPECT_TRUE(p.collision_springs.empty());
  EXPECT_EQ(p.quality.epsilon, 0.0);  // two point contacts: no torque about their line
}

TEST(PlanTest, ThreeFingerTopIsForceClosure) {
  const PlanResult& r = Cached(FingerForm::kThree);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  EXPECT_TRUE(r.plan->quality.force_closure);
  EXPECT_GT(r.plan->quality.epsilon, 0.01);
  EXPECT_EQ(r.plan->fingers.size(), 3u);
  ASSERT_EQ(r.plan->collision_springs.size(), 1u);
  EXPECT_EQ(r.plan->collision_springs[0].finger_a, "index");
  EXPECT_EQ(r.plan->collision_springs[0].finger_b, "middle");
  EXPECT_NEAR(r.plan->collision_springs[0].safe_distance_m, 0.03, 1e-12);  // 2 · 9.3 + 11.4 mm
  EXPECT_NE(r.plan->rationale.find("3 fingers as requested"), std::string::npos);
}

// Every fingertip sphere touches its contact within 1 mm at the planned contact configuration,
// and the approach paths start at the preshape and end at the touch points.
TEST(PlanTest, IkResidualWithinOneMillimetre) {
  const Fixture fx;
  for (FingerForm form : {FingerForm::kTwo, FingerForm::kThree}) {
    const PlanResult& r = Cached(form);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    const model::Hand& hand = fx.hand.hand;
    model::HandKinematics kin(hand);
    kin.Update(r.q_contact);
    const HandVector q_pre = Preshape(hand, *r.plan);
    model::HandKinematics kin_pre(hand);
    kin_pre.Update(q_pre);
    EXPECT_LE(r.ik_residual_m, 1e-3);
    for (const model::PlannedFinger& f : r.plan->fingers) {
      const int i = *hand.FindFinger(f.name);
      const Vector3d touch = Touch(hand, f);
      EXPECT_LE((kin.p_HS(i) - touch).norm(), 1e-3) << f.name;
      EXPECT_LE((f.approach_path.back().p_H_m - touch).norm(), 1e-3) << f.name;
      EXPECT_LE((f.approach_path.front().p_H_m - kin_pre.p_HS(i)).norm(), 1e-6) << f.name;
      EXPECT_EQ(f.approach_path.front().t_s, 0.0);
    }
  }
}

// The plan as written, re-checked with FCL: the preshape free of object and table at the grasp
// pose and at 0.5 mm steps of the arm approach, and the fingertip paths free (fingertips may
// touch the object) at 1 mm steps, re-solved by IK from the preshape.
TEST(PlanTest, PreshapeAndApproachAreCollisionFree) {
  const Fixture fx;
  const model::Hand& hand = fx.hand.hand;
  const ObjectGeometry geometry(fx.object.object.mesh);
  for (FingerForm form : {FingerForm::kTwo, FingerForm::kThree}) {
    const PlanResult& r = Cached(form);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    const model::GraspPlan& p = *r.plan;
    HandCollisionChecker checker(hand, geometry);
    const Isometry3d X_WO = p.arm.X_WH_grasp * p.X_HO;
    EXPECT_NEAR(X_WO.translation().z() + geometry.min_corner_m().z(), 0.0, 1e-9);  // on the table
    const HandVector q_pre = Preshape(hand, p);
    for (int k = 0; k <= 100; ++k) {
      Isometry3d X_WH = p.arm.X_WH_grasp;
      X_WH.translation() -= (p.arm.approach_distance_m * k / 100.0) * p.arm.approach_direction_W;
      const CollisionReport c = checker.CheckCollision(q_pre, X_WH, X_WO);
      ASSERT_FALSE(c.in_collision())
          << "arm approach sample " << k << ": " << Describe(hand, c.pairs.front());
    }
    CollisionQuery touching;
    for (const model::PlannedFinger& f : p.fingers)
      touching.contact_fingers[static_cast<std::size_t>(*hand.FindFinger(f.name))] = true;
    InverseKinematics ik(hand);
    HandVector q = q_pre;
    for (std::size_t s = 0; s + 1 < p.fingers[0].approach_path.size(); ++s) {
      for (int k = 1; k <= 10; ++k) {
        for (const model::PlannedFinger& f : p.fingers) {
          const Vector3d a = f.approach_path[s].p_H_m, b = f.approach_path[s + 1].p_H_m;
          const IkResult ikr =
              ik.SolveFinger(*hand.FindFinger(f.name), a + (k / 10.0) * (b - a), q);
          ASSERT_EQ(ikr.status, IkStatus::kConverged) << f.name;
          q = ikr.q;
        }
        const CollisionReport c = checker.CheckCollision(q, p.arm.X_WH_grasp, X_WO, touching);
        ASSERT_FALSE(c.in_collision()) << "fingertip path segment " << s << " step " << k << ": "
                                       << Describe(hand, c.pairs.front());
      }
    }
  }
}

// The planner designs for tolerance (issue 16 item 6): the preshape of the 3-finger glue-stick
// grasp from above starts every fingertip sphere far from its touch point, measured from the
// written plan (forward kinematics of the preshape against the contact, not the planner's
// report). Before the placement was chosen for the fingertip travel the smallest back-off was
// 10 mm (DLR/HIT II, the joint limits) and 24 mm (Allegro); with the back-offs along the
// normals only, 14 mm (the DLR/HIT II thumb); opened in joint space (PlanRequest::
// open_in_joint_space, session 10) 35 mm each (measured). The fingertips start at the contact
// height along the normals, at most half a sphere radius below it opened in joint space (the
// opening's rule, Planner::OpenFingerInJointSpace), so the closing paths sweep at about it.
TEST(PlanTest, PreshapeOpensWideAlongTheClosingDirection) {
  const Fixture fx;
  const datasets::LoadedHand allegro = datasets::LoadHand("allegro-v4");
  for (const bool joint_space : {false, true})
  for (const auto& [hand, least_m] :
       {std::pair<const model::Hand*, double>{&fx.hand.hand, joint_space ? 0.030 : 0.014},
        {&allegro.hand, 0.030}}) {
    SCOPED_TRACE(joint_space ? "opened in joint space" : "along the normals");
    PlanRequest r;
    r.open_in_joint_space = joint_space;
    r.timeout_s = kTestTimeout_s;
    r.fingers = FingerForm::kThree;
    r.approach = model::Approach::kTop;
    const PlanResult res = PlanGrasp(*hand, fx.object.object, r);
    ASSERT_EQ(res.status, PlanStatus::kSolved) << res.message;
    const model::GraspPlan& p = *res.plan;
    model::HandKinematics kin(*hand);
    kin.Update(Preshape(*hand, p));
    const Isometry3d& X_WH = p.arm.X_WH_grasp;
    for (const model::PlannedFinger& f : p.fingers) {
      const int fi = *hand->FindFinger(f.name);
      const Vector3d pre_W = X_WH * kin.p_HS(fi);
      const Vector3d touch_W = X_WH * Touch(*hand, f);
      // At least least_m horizontally, towards the object, never from below the contact.
      EXPECT_GE((pre_W - touch_W).head<2>().norm(), least_m - 1e-4)
          << hand->name() << " " << f.name;
      const double r = hand->fingers()[static_cast<std::size_t>(fi)].sphere_radius_m;
      EXPECT_GE(pre_W.z(), touch_W.z() - (joint_space ? 0.5 * r + 1e-6 : 1e-3))
          << hand->name() << " " << f.name;
    }
    EXPECT_GE(res.cage_tolerance_m, least_m - 1e-4) << hand->name();
    double least_back_off = res.cage_tolerance_m;
    for (double b : res.fingertip_clearance_m) least_back_off = std::min(least_back_off, b);
    EXPECT_DOUBLE_EQ(res.predicted_tolerance_m, least_back_off) << hand->name();
  }
}

// Rest lengths with margin on the planner's own plan (issue 16, "grip without margin"), checked
// against the glue stick's analytic geometry (a φ30 mm × 100 mm cylinder about O's z; the planner
// used its triangle mesh): for each tolerated object shift e (the cage, ToleratedErrors, as the
// planner samples it), each fingertip sphere moves along its planned straight path and touches
// where its centre first lies R + r from the shifted axis (a quadratic per segment), the
// inward normals are radial, and the hold rule (CalcHoldCapacity) gives the force F(e) the
// springs must make there, at least the 2.2 N minimum. The spring must pull with ≥ F(e) at the
// chord L(e): K (L_i(e) − l₀,ᵢ) ≥ F(e) at every shift where the grasp holds within the 10 N
// fingertip limit and the fingertips stay apart. Before (main fa7830b) the rest length was
// d − 2.2 N / K at the planned chord d: the test checks that rule would fail at one of these
// shifts, so the margin is what makes it pass. The threshold is 5 σ_f, σ_f the 0.005 N·m sensor
// noise after the 50 Hz first-order low-pass at 1 kHz of the momentum observer, in closed form
// σ √(α/2), α = 1 − exp(−2π f_c Δt) (was 5 × the raw σ = 0.025 N·m).
TEST(PlanTest, MarginRestLengthsHoldAtEveryToleratedShiftOfTheCylinder) {
  const Fixture fx;
  const model::Hand& hand = fx.hand.hand;
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  req.fingers = FingerForm::kThree;
  req.approach = model::Approach::kTop;
  req.springs.margin_rest_lengths = true;
  const PlanResult r = PlanGrasp(hand, fx.object.object, req);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  constexpr double R = 0.015, half = 0.05, mu = 0.5, m = 0.04, s = 2.0, f_min = 2.2;
  const Isometry3d X_OH = p.X_HO.inverse();
  const ObjectDistance cylinder = [&](const Vector3d& p_H) {
    const Vector3d q = X_OH * p_H;
    const double radial = std::hypot(q.x(), q.y()) - R, axial = std::abs(q.z()) - half;
    if (radial > 0.0 && axial > 0.0) return std::hypot(radial, axial);
    return std::max(radial, axial);
  };
  std::vector<std::vector<Vector3d>> paths;
  std::vector<double> radii;
  for (const model::PlannedFinger& f : p.fingers) {
    std::vector<Vector3d> path;
    for (const model::PathPoint& pp : f.approach_path) path.push_back(pp.p_H_m);
    paths.push_back(path);
    radii.push_back(hand.fingers()[static_cast<std::size_t>(*hand.FindFinger(f.name))]
                        .sphere_radius_m);
  }
  const Eigen::Matrix3d R_HW = p.arm.X_WH_grasp.linear().transpose();
  const Vector3d up_H = R_HW * Vector3d::UnitZ();
  const SpringRequest defaults;
  std::vector<Vector3d> errors =
      ToleratedErrors(paths, radii, cylinder, R_HW * Vector3d::UnitX(), R_HW * Vector3d::UnitY(),
                      defaults.max_margin_shift_m, defaults.margin_directions,
                      defaults.margin_rings);
  errors.insert(errors.begin(), Vector3d::Zero());
  // First touch of sphere k on the straight segments of a polyline with the axis shifted by e.
  auto touch_on = [&](const std::vector<Vector3d>& path, std::size_t k,
                      const Vector3d& e) -> std::optional<Vector3d> {
    const double c = R + radii[k];
    for (std::size_t j = 1; j < path.size(); ++j) {
      const Vector3d a = X_OH * (path[j - 1] - e), b = X_OH * (path[j] - e);
      const Eigen::Vector2d a2 = a.head<2>(), d2 = (b - a).head<2>();
      // |a2 + t d2|² = c², the smallest t in [0, 1].
      const double A = d2.squaredNorm(), B = 2 * a2.dot(d2), C = a2.squaredNorm() - c * c;
      if (C <= 0.0) return path[j - 1];
      const double disc = B * B - 4 * A * C;
      if (A < 1e-18 || disc < 0.0) continue;
      const double t = (-B - std::sqrt(disc)) / (2 * A);
      if (t >= 0.0 && t <= 1.0) return path[j - 1] + t * (path[j] - path[j - 1]);
    }
    return std::nullopt;
  };
  // The model's touches (springs.h CalcMarginRestLengths): on the path, else on along the
  // spring's pull from the path's end for up to 0.12 m — the thumb towards the mean of the
  // fingers' points, a finger towards the thumb's touch.
  auto along = [&](std::size_t k, const Vector3d& to, const Vector3d& e) {
    const Vector3d from = paths[k].back();
    return touch_on({from, from + 0.12 * (to - from).normalized()}, k, e);
  };
  int checked = 0, old_rule_fails = 0;
  for (const Vector3d& e : errors) {
    std::vector<std::optional<Vector3d>> x(paths.size());
    for (std::size_t k = 0; k < paths.size(); ++k) x[k] = touch_on(paths[k], k, e);
    if (!x[0]) {
      Vector3d mean = Vector3d::Zero();
      for (std::size_t i = 1; i < paths.size(); ++i) mean += x[i] ? *x[i] : paths[i].back();
      x[0] = along(0, mean / static_cast<double>(paths.size() - 1), e);
    }
    if (!x[0]) continue;
    for (std::size_t i = 1; i < paths.size(); ++i) {
      if (!x[i]) x[i] = along(i, *x[0], e);
    }
    std::vector<Vector3d> centres, normals_in;
    for (std::size_t k = 0; k < paths.size() && x[k]; ++k) {
      const Vector3d q = X_OH * (*x[k] - e);
      if (std::abs(q.z()) > half) break;  // over the end face: not the wall's analytic case
      centres.push_back(*x[k]);
      normals_in.push_back(-(X_OH.linear().transpose() * Vector3d(q.x(), q.y(), 0).normalized()));
    }
    if (centres.size() != paths.size()) continue;
    bool clear = true;  // two overlapping thumb–finger spheres: no grasp (the model's rule too)
    for (std::size_t i = 1; i < centres.size(); ++i) {
      clear = clear && (centres[0] - centres[i]).norm() >= radii[0] + radii[i];
    }
    if (!clear) continue;
    const double capacity = CalcHoldCapacity(centres, normals_in, up_H, mu);
    if (!(capacity > 1e-9)) continue;
    const double F = std::max(f_min, s * m * model::kStandardGravity_m_per_s2 / capacity);
    if (F > 10.0) continue;
    bool apart = true;
    for (std::size_t i = 1; i < centres.size(); ++i) {
      apart = apart && (centres[0] - centres[i]).norm() - F / p.thumb_springs[i - 1].stiffness_N_per_m >=
                           radii[0] + radii[i];
    }
    if (!apart) continue;
    ++checked;
    bool old_ok = true;
    for (std::size_t i = 1; i < centres.size(); ++i) {
      const model::ThumbSpring& spring = p.thumb_springs[i - 1];
      const double K = spring.stiffness_N_per_m;
      const double L = (centres[0] - centres[i]).norm();
      // 0.03 N: the mesh's facets (the planner's chords) against the true cylinder.
      EXPECT_GE(K * (L - spring.rest_length_m), F - 0.03) << spring.finger << " at " << e.transpose();
      const double d = (Touch(hand, p.fingers[0]) - Touch(hand, p.fingers[i])).norm();
      old_ok = old_ok && 220.0 * (L - (d - 2.2 / 220.0)) >= F - 0.03;
    }
    if (!old_ok) ++old_rule_fails;
  }
  std::printf("margin check: %d of %zu shifts checked, the rest length without margin fails at %d\n",
              checked, errors.size(), old_rule_fails);
  EXPECT_GE(checked, 3) << "the check must not be vacuous";
  EXPECT_GE(old_rule_fails, 1) << "the rest length without margin would hold at every shift";
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * 50.0 * 1e-3);
  EXPECT_NEAR(p.contact_detection.threshold_N_m, 5 * 0.005 * std::sqrt(alpha / 2), 1e-12);
  EXPECT_NEAR(p.contact_detection.filter_cutoff_Hz, 50.0, 0.0);
}

// A heavy object (the glue stick at 0.4 kg instead of 40 g): the planner chooses a stiffness
// above the paper's 220 N/m so that the squeeze F / K stays within half of each chord
// (SpringRequest::max_squeeze_fraction), the rest lengths above the two fingertip radii, and the
// damping follows K (D = 5 √(K / 220) N·s/m, the default ratio kept) within the sampled-loop
// bound K Δt ≤ D. Before (main fa7830b) K was 220 N/m for every object.
TEST(PlanTest, HeavyObjectGetsAStifferSpringWithinTheSqueezeBound) {
  const Fixture fx;
  datasets::ObjectOptions heavy;
  heavy.mass_kg = 0.4;
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  req.fingers = FingerForm::kThree;
  req.approach = model::Approach::kTop;
  const PlanResult r =
      PlanGrasp(fx.hand.hand, datasets::LoadObject("glue-stick", heavy).object, req);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  const model::Hand& hand = fx.hand.hand;
  // The hold rule's force is at least CalcGripForce's count: s m g / (2 μ (n − 1)) = 3.92 N.
  EXPECT_GE(r.grip_force_N, 2.0 * 0.4 * model::kStandardGravity_m_per_s2 / (2 * 0.5 * 2) - 1e-9);
  const Vector3d thumb = Touch(hand, p.fingers[0]);
  for (std::size_t i = 0; i < p.thumb_springs.size(); ++i) {
    const model::ThumbSpring& s = p.thumb_springs[i];
    const double d = (thumb - Touch(hand, p.fingers[i + 1])).norm();
    EXPECT_GT(s.stiffness_N_per_m, 220.0) << s.finger;
    EXPECT_LE(r.grip_force_N / s.stiffness_N_per_m, 0.5 * d + 1e-9) << s.finger;
    // The smallest K on the 5 % grid: one step softer would break the squeeze bound.
    EXPECT_GT(r.grip_force_N / (s.stiffness_N_per_m / 1.05), 0.5 * d - 1e-9) << s.finger;
    EXPECT_GE(s.rest_length_m, 2 * 0.0093 - 1e-9) << s.finger;
    // 1 mN: d from the contact points, the planner's from the IK touch (µm apart).
    EXPECT_GE(s.stiffness_N_per_m * (d - s.rest_length_m), r.grip_force_N - 1e-3) << s.finger;
    EXPECT_NEAR(s.damping_N_s_per_m, 5.0 * std::sqrt(s.stiffness_N_per_m / 220.0), 1e-9);
    EXPECT_LE(s.stiffness_N_per_m * 1e-3, s.damping_N_s_per_m);
  }
  EXPECT_NE(p.rationale.find("Stiffness: K "), std::string::npos) << p.rationale;
}

// A grip force per spring above a finger's fingertip force limit (the joint effort limits along
// the spring at the contact configuration; DLR/HIT II about 10 N) is capped at the limit, with
// the margin it keeps stated (springs.h ChooseThumbStiffness; main 09ef1a1 refused it).
TEST(PlanTest, GripForceAboveTheFingertipLimitIsCappedWithItsMarginStated) {
  const Fixture fx;
  datasets::ObjectOptions heavy;
  // 1 kg: the hold rule at the planned contacts needs about 13 N per spring, above the index's
  // ≈ 11.6 N: capped there, the springs keep about 2 × 11.6 / 13 ≈ 1.8 of the margin 2.
  heavy.mass_kg = 1.0;
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  req.fingers = FingerForm::kThree;
  req.approach = model::Approach::kTop;
  const PlanResult r =
      PlanGrasp(fx.hand.hand, datasets::LoadObject("glue-stick", heavy).object, req);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const std::string& why = r.plan->rationale;
  const std::size_t at = why.find("exceeds the fingertip force limit");
  ASSERT_NE(at, std::string::npos) << why;
  EXPECT_NE(why.find("capped there, the springs hold ", at), std::string::npos) << why;
  // The capped grip: at most the index limit (about 11.6 N), below the 13 N asked for.
  for (const model::ThumbSpring& s : r.plan->thumb_springs) EXPECT_GT(s.rest_length_m, 0.0);
  EXPECT_LT(r.grip_force_N, 12.5);
}

TEST(PlanTest, DampingRatioSetsDampingFromEffectiveMass) {
  const Fixture fx;
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  req.fingers = FingerForm::kThree;
  req.approach = model::Approach::kTop;
  req.springs.thumb_damping_ratio = 1.0;
  const PlanResult r = PlanGrasp(fx.hand.hand, fx.object.object, req);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  ASSERT_EQ(r.effective_mass_kg.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(r.plan->thumb_springs[i].damping_N_s_per_m,
                2.0 * std::sqrt(220.0 * r.effective_mass_kg[i]), 1e-12);
    EXPECT_NEAR(r.thumb_damping_ratio[i], 1.0, 1e-12);
    EXPECT_GT(r.effective_mass_kg[i], 1e-3);  // grams, not zero
    EXPECT_LT(r.effective_mass_kg[i], 0.5);
  }
  // The default fixed 5 N·s/m is near critical for these fingertips (link inertia only, so
  // above the ~0.85 it is with the rotor inertia the simulation adds); the paper's 100 N·s/m
  // would be 20 times that.
  const double zeta = Cached(FingerForm::kThree).thumb_damping_ratio[0];
  EXPECT_GT(zeta, 0.5);
  EXPECT_LT(zeta, 3.0);
  EXPECT_GT(CalcDampingRatio(100.0, 220.0, Cached(FingerForm::kThree).effective_mass_kg[0]), 10.0);
}

TEST(PlanTest, RoundTripsThroughJsonAndTheExecutorAcceptsIt) {
  const Fixture fx;
  for (FingerForm form : {FingerForm::kTwo, FingerForm::kThree}) {
    const PlanResult& r = Cached(form);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    const std::string json = model::ToJson(*r.plan);
    const model::GraspPlan back = model::GraspPlanFromJson(json, "planned.json");
    EXPECT_EQ(model::ToJson(back), json);
    ASSERT_EQ(back.fingers.size(), r.plan->fingers.size());
    for (std::size_t i = 0; i < back.fingers.size(); ++i) {
      EXPECT_EQ(back.fingers[i].contact_point_H_m, r.plan->fingers[i].contact_point_H_m);
    }
    const executor::ExecutorConfig config = executor::BuildExecutorConfig(back, fx.hand.hand);
    EXPECT_EQ(config.fingers.size(), back.fingers.size());
    EXPECT_EQ(config.thumb_springs.size(), back.fingers.size() - 1);
    EXPECT_NO_THROW(executor::ValidateExecutorConfig(config, fx.hand.hand));
  }
}

TEST(PlanTest, TooLargeObjectIsReported) {
  const Fixture fx;
  const model::Object big = datasets::MakeSphereObject("ball-300mm", 0.15, 0.5, 0.5);
  const PlanResult r = PlanGrasp(fx.hand.hand, big, PlanRequest{});
  EXPECT_EQ(r.status, PlanStatus::kObjectTooLarge);
  EXPECT_TRUE(r.finger_form.too_large);
  EXPECT_FALSE(r.plan);
  // The width at the grasp heights (0.5, 0.65, 0.8 of the height): the chord at 0.8,
  // 2 √(0.15² − 0.09²) = 0.24 m, within the tessellation.
  EXPECT_NEAR(r.finger_form.object_width_m, 0.24, 0.003);
  EXPECT_GT(r.finger_form.object_width_m, r.finger_form.hand_opening_m);
  EXPECT_EQ(r.message.rfind("object too large: object width 2", 0), 0u) << r.message;
  EXPECT_NE(r.message.find(": too large for the hand"), std::string::npos) << r.message;
}

// 50 kg: no reachable grasp holds it within the joint torque limits (hold.h
// CalcJointLimitedHoldFactor), which the status says with the most any of them held.
TEST(PlanTest, TooHeavyObjectIsReported) {
  const Fixture fx;
  datasets::ObjectOptions heavy;
  heavy.mass_kg = 50.0;
  PlanRequest req;
  req.timeout_s = kTestTimeout_s;
  const PlanResult r =
      PlanGrasp(fx.hand.hand, datasets::LoadObject("glue-stick", heavy).object, req);
  EXPECT_EQ(r.status, PlanStatus::kObjectTooHeavy);
  EXPECT_NE(r.message.find("joint torque limits hold at most"), std::string::npos) << r.message;
}

TEST(PlanTest, InvalidMeshIsAStatusNotACrash) {
  const Fixture fx;
  model::Object broken = fx.object.object;
  broken.mesh.triangles.pop_back();  // a hole: the mesh is open
  const PlanResult r = PlanGrasp(fx.hand.hand, broken);
  EXPECT_EQ(r.status, PlanStatus::kInvalidMesh);
  EXPECT_NE(r.message.find("object 'glue-stick': object geometry:"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("boundary edge"), std::string::npos) << r.message;
}

TEST(PlanTest, TimeoutIsReported) {
  const Fixture fx;
  PlanRequest req;
  req.timeout_s = 1e-9;
  const PlanResult r = PlanGrasp(fx.hand.hand, fx.object.object, req);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_NE(r.message.find("timeout after"), std::string::npos) << r.message;
}

TEST(PlanTest, FingerFormChoiceExplainsItself) {
  const Fixture fx;
  const ObjectGeometry glue(fx.object.object.mesh);
  const FingerFormChoice c = ChooseFingerForm(fx.hand.hand, fx.object.object, glue, PlanRequest{});
  ASSERT_FALSE(c.order.empty());
  EXPECT_EQ(c.order[0], 3);
  EXPECT_NEAR(c.object_width_m, 0.030, 4e-4);
  EXPECT_NE(c.reason.find("3 fingers: the thumb opposes two fingers"), std::string::npos)
      << c.reason;
  const datasets::LoadedObject bottle = datasets::LoadObject("spray-bottle");
  const ObjectGeometry g(bottle.object.mesh);
  const FingerFormChoice b = ChooseFingerForm(fx.hand.hand, bottle.object, g, PlanRequest{});
  ASSERT_FALSE(b.order.empty());
  EXPECT_EQ(b.order[0], 5);
  EXPECT_NE(b.reason.find("wider than 40 % of the opening"), std::string::npos) << b.reason;
  PlanRequest five;
  five.fingers = FingerForm::kFive;
  const model::Hand allegro = datasets::LoadHand("allegro-v4").hand;
  try {
    (void)ChooseFingerForm(allegro, fx.object.object, glue, five);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 4 fingers"), std::string::npos) << e.what();
  }
}

TEST(PlanTest, RejectsBadRequest) {
  PlanRequest r;
  r.ik_tolerance_m = 0.002;
  try {
    r.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "PlanRequest: ik_tolerance_m = 0.002 must be at most 0.001 (1 mm)");
  }
  r = PlanRequest{};
  r.friction = std::nan("");
  EXPECT_THROW(r.Validate(), std::invalid_argument);
}

// Two implementations of the opening table's direction bin agree: random unit vectors, the
// vectors on and 1e-12 / 1e-7 beside every bin boundary, the axes.
TEST(PlanTest, OpeningBinMatchesTheTrigonometricOne) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  int checked = 0;
  auto check = [&](const Vector3d& v) {
    const Vector3d u = v.normalized();
    ASSERT_EQ(internal::OpeningBin(u), internal::OpeningBinReference(u))
        << u.transpose().format(Eigen::IOFormat(17));
    ++checked;
  };
  for (int i = 0; i < 200000; ++i) check(Vector3d(n01(rng), n01(rng), n01(rng)));
  const double pi = std::numbers::pi;
  for (int k = 0; k <= 60; ++k) {
    for (int j = 0; j <= 120; ++j) {
      for (double dt : {0.0, 1e-12, -1e-12, 1e-7, -1e-7}) {
        for (double dp : {0.0, 1e-12, -1e-12, 1e-7, -1e-7}) {
          const double theta = k * pi / 60 + dt, phi = j * 2 * pi / 120 + dp - pi;
          check(Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                         std::cos(theta)));
        }
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    check(Vector3d::Unit(axis));
    check(-Vector3d::Unit(axis));
  }
  EXPECT_GT(checked, 200000);
}

// The thumb-to-finger tables are shared between plans with the same hand in one process
// (planner/plan.cc HandTableCache): a plan with another hand in between must not change a
// plan, and that hand's plan must be its own (the Allegro's grasp differs from the DLR/HIT II's).
TEST(PlanTest, HandTablesSharedAcrossPlansStayPerHand) {
  const Fixture fx;
  const datasets::LoadedHand allegro = datasets::LoadHand("allegro-v4");
  PlanRequest r;
  r.timeout_s = kTestTimeout_s;
  r.fingers = FingerForm::kThree;
  r.approach = model::Approach::kTop;
  const PlanResult a = PlanGrasp(fx.hand.hand, fx.object.object, r);
  const PlanResult b = PlanGrasp(allegro.hand, fx.object.object, r);
  const PlanResult c = PlanGrasp(fx.hand.hand, fx.object.object, r);
  const PlanResult d = PlanGrasp(allegro.hand, fx.object.object, r);
  ASSERT_EQ(a.status, PlanStatus::kSolved) << a.message;
  ASSERT_EQ(b.status, PlanStatus::kSolved) << b.message;
  ASSERT_TRUE(c.plan && d.plan);
  EXPECT_EQ(model::ToJson(*a.plan), model::ToJson(*c.plan));
  EXPECT_EQ(model::ToJson(*b.plan), model::ToJson(*d.plan));
  EXPECT_NE(a.plan->hand.name, b.plan->hand.name);
}

TEST(PlanTest, RejectsBadPlacement) {
  PlanRequest r;
  r.placement.pitch_rad = 2.0;
  try {
    r.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "PlanRequest: placement.pitch_rad = 2 must be finite and within ±π/2");
  }
  r = PlanRequest{};
  r.placement.contact_height_m = -0.01;
  EXPECT_THROW(r.Validate(), std::invalid_argument);
  r = PlanRequest{};
  r.placement.yaw_rad = std::nan("");
  EXPECT_THROW(r.Validate(), std::invalid_argument);
  r = PlanRequest{};
  r.placement.standoff_m = 0.7;
  EXPECT_THROW(r.Validate(), std::invalid_argument);
}

// A placement the planner's own search does not visit (contact height 65 mm, yaw 15 deg, the
// hand 3 mm closer than the unconstrained choice's standoff): the plan as written puts the contacts
// at that height, the thumb-finger axis at that azimuth and the hand's origin that far above the
// contact height (read back from the plan's poses, not from the planner's report).
TEST(PlanTest, PlacementRequestFixesTheHandPlacement) {
  const Fixture fx;
  const PlanResult& free = Cached(FingerForm::kTwo);
  ASSERT_EQ(free.status, PlanStatus::kSolved) << free.message;
  PlanRequest r;
  r.timeout_s = kTestTimeout_s;
  r.fingers = FingerForm::kTwo;
  r.approach = model::Approach::kTop;
  // 65 mm: above the 100 mm stick's centre of mass (a 2-finger pinch below it would turn the
  // stick over about the pinch line, planner/hold.h; this test used 31 mm before that rule),
  // and between the heights the search visits (85, 78, 70, 60 mm).
  r.placement.contact_height_m = 0.065;
  r.placement.yaw_rad = 15 * std::numbers::pi / 180;
  r.placement.pitch_rad = free.placement.pitch_rad;
  r.placement.standoff_m = free.placement.standoff_m - 0.003;
  const PlanResult res = PlanGrasp(fx.hand.hand, fx.object.object, r);
  ASSERT_EQ(res.status, PlanStatus::kSolved) << res.message;
  const model::GraspPlan& p = *res.plan;
  const Isometry3d X_WH = p.arm.X_WH_grasp;
  std::vector<Vector3d> c_W;
  for (const model::PlannedFinger& f : p.fingers) c_W.push_back(X_WH * f.contact_point_H_m);
  ASSERT_EQ(c_W.size(), 2u);
  for (const Vector3d& c : c_W) EXPECT_NEAR(c.z(), 0.065, r.placement.height_tolerance_m);
  const Vector3d axis = c_W[0] - c_W[1];  // fingers -> thumb
  const double yaw = std::atan2(axis.y(), axis.x());
  // The axis through the contacts is within the N-gon's facet half-angle of the yaw
  // requested (the rays meet a facet, the contacts lie on its plane).
  EXPECT_LT(std::abs(std::remainder(yaw - *r.placement.yaw_rad, 2 * std::numbers::pi)),
            std::numbers::pi / 16 + 1e-6);
  const double c_z = 0.5 * (c_W[0].z() + c_W[1].z());
  EXPECT_NEAR(X_WH.translation().z() - c_z, *r.placement.standoff_m, 1e-6);
  EXPECT_NEAR(res.placement.contact_height_m, 0.065, r.placement.height_tolerance_m);
  EXPECT_NEAR(res.placement.standoff_m, *r.placement.standoff_m, 1e-9);
  EXPECT_NEAR(res.placement.pitch_rad, *r.placement.pitch_rad, 1e-12);
}

}  // namespace
}  // namespace vsg::planner
