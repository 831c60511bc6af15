// Side grasps (PlanRequest::approach = kSide, `vsgrasp plan --approach side`) of every built-in
// object with both built-in hands (planner/plan.h; issue 5).
// Oracles, each independent of the numbers the planner reports about its own plan: a brute-force
// point-triangle distance from every written contact to the object mesh, the mesh's own facet
// normals, forward kinematics (model::HandKinematics) of the contact configuration and the
// written preshape, an FCL re-check of the hand against the object and the table at the
// contacts, the preshape, 101 samples of the arm approach and the fingertip paths re-solved by
// IK, a second table check from the link frames, ε recomputed from the written contacts, and the
// plan's JSON round trip into the executor.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "model/kinematics.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/ik.h"
#include "planner/plan.h"
#include "planner/quality.h"
#include "tests/planner/approach_continuity.h"
#include "tests/planner/plan_scene_cache.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using model::HandVector;

using test::kTestTimeout_s;
using test::Load;
using test::Loaded;

// One side plan per hand, object and finger form, computed once (each takes 0.2-7 s).
const PlanResult& SidePlan(const std::string& hand, const std::string& object,
                           FingerForm form = FingerForm::kAuto) {
  static std::map<std::string, PlanResult> cache;
  const std::string key = hand + "/" + object + "/" + std::string(ToString(form));
  auto it = cache.find(key);
  if (it == cache.end()) {
    const Loaded& l = Load(hand, object);
    PlanRequest r;
    r.timeout_s = kTestTimeout_s;
    r.fingers = form;
    r.approach = model::Approach::kSide;
    it = cache.emplace(key, PlanGrasp(l.hand.hand, l.object.object, r)).first;
  }
  return it->second;
}

HandVector Preshape(const model::Hand& hand, const model::GraspPlan& plan) {
  HandVector q = HandVector::Zero(hand.num_coordinates());
  for (const auto& [name, value] : plan.preshape) q[*hand.FindCoordinate(name)] = value;
  return q;
}

double SphereRadius(const model::Hand& hand, const std::string& finger) {
  return hand.fingers()[static_cast<std::size_t>(*hand.FindFinger(finger))].sphere_radius_m;
}

// Closest point of triangle abc to p (C. Ericson, Real-Time Collision Detection, §5.1.5).
Vector3d ClosestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct MeshHit {
  double distance_m{std::numeric_limits<double>::infinity()};
  Vector3d facet_normal_O{Vector3d::Zero()};  // outward normal of the nearest triangle
};

// Brute force over every triangle of the mesh (in O).
MeshHit NearestOnMesh(const model::TriangleMesh& mesh, const Vector3d& p_O) {
  MeshHit best;
  for (const auto& t : mesh.triangles) {
    const Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const double d = (ClosestOnTriangle(p_O, a, b, c) - p_O).norm();
    if (d < best.distance_m) {
      best.distance_m = d;
      best.facet_normal_O = (b - a).cross(c - a).normalized();
    }
  }
  return best;
}

// A solved side plan, checked as written (see the file comment). `upright_walls`: the object
// is a cylinder or a box standing on the table, so side contacts have horizontal normals.
void ExpectValidSidePlan(const std::string& label, const model::Hand& hand,
                         const model::Object& object, const PlanResult& r, bool upright_walls,
                         model::TorqueSensing torque) {
  SCOPED_TRACE(label);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  ASSERT_TRUE(r.plan.has_value());
  const model::GraspPlan& p = *r.plan;
  const std::size_t n = p.fingers.size();
  ASSERT_GE(n, 2u);
  EXPECT_EQ(p.approach, model::Approach::kSide);
  EXPECT_EQ(r.approach, model::Approach::kSide);
  EXPECT_EQ(p.fingers[0].name, "thumb");
  EXPECT_NE(p.rationale.find("precision grasp from the side"), std::string::npos) << p.rationale;

  const Isometry3d& X_WH = p.arm.X_WH_grasp;
  const Isometry3d X_WO = X_WH * p.X_HO;
  const Isometry3d X_OH = p.X_HO.inverse();
  const ObjectGeometry geometry(object.mesh);
  // The object stands upright on the table (its own orientation, lowest vertex at z = 0).
  EXPECT_LE((X_WO.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -z_min;
  for (const Vector3d& v : object.mesh.vertices) {
    z_min = std::min(z_min, (X_WO * v).z());
    z_max = std::max(z_max, (X_WO * v).z());
  }
  EXPECT_NEAR(z_min, 0.0, 1e-9);
  // The vertical axis through the volume centroid, in W.
  const Vector3d com_W = X_WO * geometry.principal_axes().p_OCm_m;

  // Arm approach: horizontal, unit, and towards the object (the object's axis lies ahead of the
  // preshaped fingertips at the start and the hand ends nearer to it).
  const Vector3d& a_W = p.arm.approach_direction_W;
  EXPECT_NEAR(a_W.norm(), 1.0, 1e-9);
  EXPECT_LE(std::abs(a_W.z()), 1e-6);
  EXPECT_GT(p.arm.approach_distance_m, 0.0);
  const HandVector q_pre = Preshape(hand, p);
  model::HandKinematics kin_pre(hand);
  kin_pre.Update(q_pre);
  Vector3d tips_H = Vector3d::Zero();
  for (const model::PlannedFinger& f : p.fingers) tips_H += kin_pre.p_HS(*hand.FindFinger(f.name));
  tips_H /= static_cast<double>(n);
  Isometry3d X_WH_start = X_WH;
  X_WH_start.translation() -= p.arm.approach_distance_m * a_W;
  const Vector3d tips_start_W = X_WH_start * tips_H, tips_end_W = X_WH * tips_H;
  EXPECT_GT((com_W - tips_start_W).head<2>().dot(a_W.head<2>()), 0.0);
  EXPECT_LT((com_W - tips_end_W).head<2>().norm(), (com_W - tips_start_W).head<2>().norm());
  EXPECT_NEAR(X_WH_start.translation().z(), X_WH.translation().z(), 1e-12);  // no rise or fall
  // The hand is beside the object, not over it: the preshaped fingertips' centre is within the
  // object's height.
  EXPECT_GT(tips_end_W.z(), z_min);
  EXPECT_LT(tips_end_W.z(), z_max);

  // Contacts on the surface (brute-force distance to the mesh ≤ 0.5 mm), the written inward
  // normal against the nearest facet's, horizontal on upright walls, and pointing into the
  // object towards its vertical axis.
  std::vector<Vector3d> p_W(n), n_in_W(n);
  for (std::size_t i = 0; i < n; ++i) {
    const model::PlannedFinger& f = p.fingers[i];
    const Vector3d p_O = X_OH * f.contact_point_H_m;
    const MeshHit hit = NearestOnMesh(object.mesh, p_O);
    EXPECT_LE(hit.distance_m, 5e-4) << f.name;
    const Vector3d n_in_O = X_OH.linear() * f.contact_normal_H;
    EXPECT_NEAR(n_in_O.norm(), 1.0, 1e-9) << f.name;
    EXPECT_GE(-n_in_O.dot(hit.facet_normal_O), 0.95) << f.name;
    p_W[i] = X_WH * f.contact_point_H_m;
    n_in_W[i] = X_WH.linear() * f.contact_normal_H;
    if (upright_walls) {
      EXPECT_LE(std::abs(n_in_W[i].z()), 0.05) << f.name;
    }
    const Vector3d to_axis = com_W - p_W[i];
    EXPECT_GT(n_in_W[i].head<2>().dot(to_axis.head<2>()), 0.0) << f.name;
  }
  // The thumb opposes the other fingers: their inward normals are nearly opposite and their
  // contacts on the other side of the object's axis.
  for (std::size_t i = 1; i < n; ++i) {
    EXPECT_LE(n_in_W[0].dot(n_in_W[i]), -0.7) << p.fingers[i].name;
    EXPECT_LT((p_W[0] - com_W).head<2>().dot((p_W[i] - com_W).head<2>()), 0.0) << p.fingers[i].name;
  }

  // IK residual by forward kinematics: at the contact configuration every fingertip sphere centre
  // is one radius out from its contact along the normal (≤ 1 mm); the written fingertip paths
  // start at the preshape's sphere centres and end at those points.
  model::HandKinematics kin(hand);
  kin.Update(r.q_contact);
  for (const model::PlannedFinger& f : p.fingers) {
    const int fi = *hand.FindFinger(f.name);
    const Vector3d centre_H = f.contact_point_H_m - SphereRadius(hand, f.name) * f.contact_normal_H;
    EXPECT_LE((kin.p_HS(fi) - centre_H).norm(), 1e-3) << f.name;
    ASSERT_GE(f.approach_path.size(), 2u) << f.name;
    EXPECT_LE((f.approach_path.front().p_H_m - kin_pre.p_HS(fi)).norm(), 1e-3) << f.name;
    EXPECT_LE((f.approach_path.back().p_H_m - centre_H).norm(), 1e-3) << f.name;
  }
  // One continuous joint motion from the preshape to the contacts (no IK branch change).
  test::ExpectContinuousApproach(label, hand, r);
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    EXPECT_GE(q_pre[k], hand.lower_limits()[k] - 1e-12);
    EXPECT_LE(q_pre[k], hand.upper_limits()[k] + 1e-12);
  }

  // No collision with the object or the table (FCL): at the contacts (the fingertip spheres may
  // touch within 1 mm), at the preshape, along the arm approach, and along the fingertip paths.
  HandCollisionChecker checker(hand, geometry);
  CollisionQuery touching;
  for (const model::PlannedFinger& f : p.fingers)
    touching.contact_fingers[static_cast<std::size_t>(*hand.FindFinger(f.name))] = true;
  touching.contact_tolerance_m = 0.001;
  const CollisionReport at_contact = checker.CheckCollision(r.q_contact, X_WH, X_WO, touching);
  EXPECT_FALSE(at_contact.in_collision()) << Describe(hand, at_contact.pairs.front());
  for (const model::PlannedFinger& f : p.fingers) {
    const int fi = *hand.FindFinger(f.name);
    EXPECT_LE(std::abs(at_contact.fingertip_gap_m[static_cast<std::size_t>(fi)]), 1e-3) << f.name;
  }
  for (int k = 0; k <= 100; ++k) {
    Isometry3d X = X_WH;
    X.translation() -= (p.arm.approach_distance_m * k / 100.0) * a_W;
    const CollisionReport c = checker.CheckCollision(q_pre, X, X_WO);
    ASSERT_FALSE(c.in_collision())
        << "arm approach sample " << k << ": " << Describe(hand, c.pairs.front());
  }
  // The joint path, for fingers with at most 3 coordinates (a 3-D fingertip target fixes their
  // joints): each finger's written fingertip path followed by IK in steps of at most 1 mm,
  // continued from the previous step without random restarts as the planner marches, ending at
  // the contact configuration; checked by FCL at 0.5 mm / 0.005 rad, 4x finer than the planner
  // samples it. A finger with more coordinates (the Allegro's 4) has a family of joint paths for
  // one fingertip path, which the plan does not fix (the executor's Cartesian impedance leaves
  // the null space to the dynamics); for such a hand the fingertip spheres are checked along the
  // written paths instead: no deeper than 1 mm into the object, above the table.
  bool redundant = false;
  for (const model::PlannedFinger& f : p.fingers) {
    redundant =
        redundant ||
        hand.fingers()[static_cast<std::size_t>(*hand.FindFinger(f.name))].num_coordinates > 3;
  }
  for (const model::PlannedFinger& f : p.fingers) {
    const double radius = SphereRadius(hand, f.name);
    for (std::size_t s = 0; s + 1 < f.approach_path.size(); ++s) {
      for (int k = 0; k <= 10; ++k) {
        const Vector3d c_H = f.approach_path[s].p_H_m +
                             (k / 10.0) * (f.approach_path[s + 1].p_H_m - f.approach_path[s].p_H_m);
        const Vector3d c_O = X_OH * c_H;
        const double d = NearestOnMesh(object.mesh, c_O).distance_m;
        const bool inside = geometry.Contains(c_O);
        EXPECT_TRUE(!inside && d >= radius - 1e-3)
            << f.name << " fingertip sphere, path segment " << s << " step " << k << ": centre "
            << (inside ? "inside" : "outside") << ", " << d * 1000 << " mm from the surface";
        EXPECT_GT((X_WH * c_H).z(), radius) << f.name;
      }
    }
  }
  if (!redundant) {
    IkConfig march;
    march.tolerance_m = 1e-5;
    march.max_iterations = 40;
    march.num_restarts = 0;
    InverseKinematics ik(hand, march);
    HandVector q = q_pre;
    std::vector<HandWaypoint> waypoints{{q_pre, X_WH}};
    for (std::size_t s = 0; s + 1 < p.fingers[0].approach_path.size(); ++s) {
      double longest = 0.0;
      for (const model::PlannedFinger& f : p.fingers) {
        ASSERT_EQ(f.approach_path.size(), p.fingers[0].approach_path.size());
        longest =
            std::max(longest, (f.approach_path[s + 1].p_H_m - f.approach_path[s].p_H_m).norm());
      }
      const int steps = std::max(1, static_cast<int>(std::ceil(longest / 0.001)));
      for (int k = 1; k <= steps; ++k) {
        for (const model::PlannedFinger& f : p.fingers) {
          const Vector3d a = f.approach_path[s].p_H_m, b = f.approach_path[s + 1].p_H_m;
          const IkResult ikr =
              ik.SolveFinger(*hand.FindFinger(f.name), a + (double(k) / steps) * (b - a), q);
          ASSERT_EQ(ikr.status, IkStatus::kConverged) << f.name << " segment " << s;
          q = ikr.q;
        }
        waypoints.push_back({q, X_WH});
      }
    }
    waypoints.push_back({r.q_contact, X_WH});
    PathResolution fine;
    fine.max_step_m = 0.0005;
    fine.max_step_rad = 0.005;
    const PathCheckResult path = checker.CheckPath(waypoints, X_WO, touching, fine);
    EXPECT_TRUE(path.collision_free)
        << "fingertip paths, waypoint " << path.segment << " of " << waypoints.size() << ": "
        << Describe(hand, path.report.pairs.front());
  }
  // A second table check without FCL: every link frame origin and every fingertip sphere of the
  // hand is above the table top, at the contacts and at the preshape.
  for (const HandVector* qq : {&r.q_contact, &q_pre}) {
    model::HandKinematics k2(hand);
    k2.Update(*qq);
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      EXPECT_GT((X_WH * k2.X_HL(l).translation()).z(), 0.0) << hand.links()[l].name;
    }
    for (int fi = 0; fi < hand.num_fingers(); ++fi) {
      EXPECT_GT((X_WH * k2.p_HS(fi)).z(),
                hand.fingers()[static_cast<std::size_t>(fi)].sphere_radius_m)
          << hand.fingers()[static_cast<std::size_t>(fi)].name;
    }
  }

  // ε from the written contacts (in O, torques about the volume centroid): > 0 for 3 or more
  // fingers and what the plan states.
  std::vector<ContactPoint> contacts;
  for (const model::PlannedFinger& f : p.fingers) {
    const Vector3d nin = X_OH.linear() * f.contact_normal_H;
    contacts.push_back({X_OH * f.contact_point_H_m, nin, nin.unitOrthogonal()});
  }
  QualityConfig qc;
  qc.friction = object.friction;
  qc.torque_scale_m = geometry.torque_scale_m();
  qc.center_of_mass_m = geometry.principal_axes().p_OCm_m;
  const GraspQuality quality = CalcGraspQuality(contacts, qc);
  EXPECT_NEAR(quality.epsilon, p.quality.epsilon, 1e-6);
  if (n >= 3) {
    EXPECT_GT(quality.epsilon, 0.0);
    EXPECT_TRUE(quality.force_closure);
  }

  // The JSON round trip and the executor's acceptance.
  const std::string json = model::ToJson(p);
  const model::GraspPlan back = model::GraspPlanFromJson(json, label + ".json");
  EXPECT_EQ(model::ToJson(back), json);
  EXPECT_EQ(back.approach, model::Approach::kSide);
  EXPECT_EQ(back.arm.approach_direction_W, p.arm.approach_direction_W);
  ASSERT_EQ(back.fingers.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(back.fingers[i].contact_point_H_m, p.fingers[i].contact_point_H_m);
  }
  EXPECT_NO_THROW(
      (void)executor::BuildExecutorConfig(back, hand, executor::Strategy::kAdaptive, torque));
}

model::TorqueSensing TorqueOf(const std::string& hand) {
  return datasets::LoadHand(hand).hand.traits().torque_sensing;
}

// Every built-in object with both built-in hands, `auto` fingers, from the side: a plan that
// passes every check above, or a status with a reason that names the side attempts and the
// last rejection. The pairs known to have a side grasp must keep it.
TEST(PlanSideTest, EveryBuiltinObjectAndHandGivesAValidSidePlanOrAReason) {
  const std::vector<std::string> solvable{"dlr-hit-ii/glue-stick",   "dlr-hit-ii/spray-bottle",
                                          "dlr-hit-ii/box",          "allegro-v4/glue-stick",
                                          "allegro-v4/spray-bottle", "allegro-v4/sphere"};
  int solved = 0;
  for (const datasets::CatalogueEntry& h : datasets::BuiltinHands()) {
    for (const datasets::CatalogueEntry& o : datasets::BuiltinObjects()) {
      const std::string label = h.name + "/" + o.name;
      const Loaded& l = Load(h.name, o.name);
      const PlanResult& r = SidePlan(h.name, o.name);
      const bool must = std::find(solvable.begin(), solvable.end(), label) != solvable.end();
      if (must) {
        EXPECT_EQ(r.status, PlanStatus::kSolved) << label << ": " << r.message;
      }
      if (r.status == PlanStatus::kSolved) {
        ++solved;
        ExpectValidSidePlan(label, l.hand.hand, l.object.object, r, o.name != "sphere",
                            TorqueOf(h.name));
      } else {
        EXPECT_EQ(r.status, PlanStatus::kNoReachableGrasp) << label << ": " << r.message;
        EXPECT_EQ(r.message.rfind("no reachable grasp (", 0), 0u) << label << ": " << r.message;
        EXPECT_NE(r.message.find("-finger side: "), std::string::npos) << r.message;
        EXPECT_EQ(r.message.find("-finger top: "), std::string::npos) << r.message;
        EXPECT_NE(r.message.find("; last rejection: "), std::string::npos) << r.message;
        EXPECT_FALSE(r.plan.has_value());
      }
    }
  }
  EXPECT_GE(solved, static_cast<int>(solvable.size()));
}

// The paper's 2- and 3-finger side grasps (§4.2): the glue stick with 3 fingers of either hand
// and with 2 Allegro fingers, the box with 3 DLR/HIT II fingers and 2 Allegro fingers, all
// valid as written.
TEST(PlanSideTest, TwoAndThreeFingerSideGraspsAreValid) {
  struct Case {
    const char* hand;
    const char* object;
    FingerForm form;
    std::size_t fingers;
  };
  for (const Case& c : {Case{"dlr-hit-ii", "glue-stick", FingerForm::kThree, 3},
                        Case{"dlr-hit-ii", "box", FingerForm::kThree, 3},
                        Case{"allegro-v4", "glue-stick", FingerForm::kThree, 3},
                        Case{"allegro-v4", "glue-stick", FingerForm::kTwo, 2},
                        Case{"allegro-v4", "box", FingerForm::kTwo, 2}}) {
    const std::string label =
        std::string(c.hand) + "/" + c.object + "/" + std::string(ToString(c.form));
    const Loaded& l = Load(c.hand, c.object);
    const PlanResult& r = SidePlan(c.hand, c.object, c.form);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << label << ": " << r.message;
    EXPECT_EQ(r.plan->fingers.size(), c.fingers) << label;
    EXPECT_TRUE(r.fallbacks.empty()) << label;
    ExpectValidSidePlan(label, l.hand.hand, l.object.object, r, true, TorqueOf(c.hand));
    if (c.fingers == 2) {
      EXPECT_EQ(r.plan->quality.epsilon, 0.0) << label;  // two point contacts
      EXPECT_NE(r.plan->rationale.find("antipodality"), std::string::npos);
    }
  }
}

// The DLR/HIT II stacks its fingers index (top) to little; upright, a 3-finger side grasp of the
// 90 mm box puts the unused ring and little fingers and the palm below the grasp, into the
// table. The planner also tries the grasp frame rolled 180 deg about the approach (the unused
// fingers above), which is the one that fits; the rationale says so, and the lowest point of the
// hand at the contacts is above the table.
TEST(PlanSideTest, BoxSideGraspRollsTheHandSoTheUnusedFingersAreAbove) {
  const Loaded& l = Load("dlr-hit-ii", "box");
  const PlanResult& r = SidePlan("dlr-hit-ii", "box", FingerForm::kThree);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  EXPECT_NE(p.rationale.find("rolled 180 deg about the approach"), std::string::npos)
      << p.rationale;
  const model::Hand& hand = l.hand.hand;
  model::HandKinematics kin(hand);
  kin.Update(r.q_contact);
  const Isometry3d& X_WH = p.arm.X_WH_grasp;
  // The unused fingers' spheres are above the participating ones'.
  double used_top = -1.0;
  for (const model::PlannedFinger& f : p.fingers) {
    used_top = std::max(used_top, (X_WH * kin.p_HS(*hand.FindFinger(f.name))).z());
  }
  for (const char* unused : {"ring", "little"}) {
    const std::optional<int> fi = hand.FindFinger(unused);
    ASSERT_TRUE(fi.has_value()) << unused;
    EXPECT_GT((X_WH * kin.p_HS(*fi)).z(), used_top) << unused;
  }
}

// Three contacts that are not force closure are no 3-finger plan: the Allegro's 3-finger side
// grasp of the box is either force closure or reported as not found.
TEST(PlanSideTest, ThreeFingerSideGraspIsForceClosureOrNone) {
  const PlanResult& r = SidePlan("allegro-v4", "box", FingerForm::kThree);
  if (r.status == PlanStatus::kSolved) {
    EXPECT_GT(r.plan->quality.epsilon, 0.0);
    EXPECT_TRUE(r.plan->quality.force_closure);
  } else {
    EXPECT_EQ(r.status, PlanStatus::kNoReachableGrasp);
    EXPECT_EQ(r.message.rfind("no reachable grasp (3-finger side: ", 0), 0u) << r.message;
  }
}

// The cage tolerance of a side grasp is about the object's horizontal position errors (across
// and along the approach), not the vertical: shifted by the reported worst-case tolerance less
// 0.5 mm in each of 8 horizontal directions, the object stays clear (brute-force distance to the
// mesh ≥ r − 0.5 mm) of every preshaped fingertip sphere at 5 points of the arm approach.
TEST(PlanSideTest, CageToleranceIsAboutHorizontalShifts) {
  const Loaded& l = Load("dlr-hit-ii", "glue-stick");
  const PlanResult& r = SidePlan("dlr-hit-ii", "glue-stick", FingerForm::kThree);
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const model::GraspPlan& p = *r.plan;
  const model::Hand& hand = l.hand.hand;
  const Vector3d a = p.arm.approach_direction_W;
  const Vector3d across = Vector3d::UnitZ().cross(a).normalized();
  const Isometry3d X_WO = p.arm.X_WH_grasp * p.X_HO;
  ASSERT_GT(r.cage_tolerance_m, 0.001);
  EXPECT_LE(r.cage_tolerance_m, r.mean_cage_tolerance_m);
  const double shift = r.cage_tolerance_m - 5e-4;
  for (int k = 0; k < 8; ++k) {
    const double phi = 2 * std::numbers::pi * k / 8;
    const Vector3d e = std::cos(phi) * across + std::sin(phi) * a;
    Isometry3d X_WO_shifted = X_WO;
    X_WO_shifted.translation() += shift * e;
    const Isometry3d X_OW = X_WO_shifted.inverse();
    for (const model::PlannedFinger& f : p.fingers) {
      const double radius = SphereRadius(hand, f.name);
      for (int j = 0; j <= 4; ++j) {
        const Vector3d c_W = p.arm.X_WH_grasp * f.approach_path.front().p_H_m -
                             (p.arm.approach_distance_m * j / 4.0) * a;
        EXPECT_GE(NearestOnMesh(l.object.object.mesh, X_OW * c_W).distance_m, radius - 5e-4)
            << f.name << " direction " << k * 45 << " deg, arm approach sample " << j;
      }
    }
  }
}

// The DLR/HIT II's four fingers stacked from the side, l_safe apart, span about 100 mm, and the
// thumb opposite their middle is out of reach: the 5-finger side grasp of the spray bottle is a
// kinematic limit of the hand, and the message says so; `auto` falls back to 3 fingers and
// names the 5-finger form's most frequent rejection.
TEST(PlanSideTest, FiveFingerSideGraspIsAStatedKinematicLimit) {
  const PlanResult& five = SidePlan("dlr-hit-ii", "spray-bottle", FingerForm::kFive);
  ASSERT_EQ(five.status, PlanStatus::kNoReachableGrasp) << five.message;
  EXPECT_EQ(five.message.rfind("no reachable grasp (5-finger side: ", 0), 0u) << five.message;
  ASSERT_FALSE(five.rejections.empty());
  EXPECT_NE(five.rejections.front().first.find("a kinematic limit"), std::string::npos)
      << five.rejections.front().first;
  const PlanResult& fallback = SidePlan("dlr-hit-ii", "spray-bottle");
  ASSERT_EQ(fallback.status, PlanStatus::kSolved) << fallback.message;
  EXPECT_EQ(fallback.plan->fingers.size(), 3u);
  ASSERT_FALSE(fallback.fallbacks.empty());
  EXPECT_EQ(
      fallback.fallbacks.front().rfind("5-finger form: no reachable grasp (5-finger side: ", 0), 0u)
      << fallback.fallbacks.front();
  EXPECT_NE(fallback.fallbacks.front().find("most often: no hand placement"), std::string::npos)
      << fallback.fallbacks.front();
  EXPECT_NE(fallback.fallbacks.front().find("a kinematic limit"), std::string::npos)
      << fallback.fallbacks.front();
}

}  // namespace
}  // namespace vsg::planner
