// The plan's design (planner/plan_stages.h): for the chosen grasp the thumb springs (grip,
// stiffness, rest lengths with margin, damping), the collision springs, the contact detection
// threshold, the approach impedance and the grasp quality.
#include "model/format.h"
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

std::string HashHand(const model::Hand& hand) {
  model::Sha256 h;
  h.Update(hand.source());
  h.Update("\n");
  h.Update(hand.name());
  return h.FinishHex();
}

std::string HashMesh(const model::TriangleMesh& mesh) {
  model::Sha256 h;
  for (const auto& v : mesh.vertices) {
    h.Update(std::string_view(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double)));
  }
  for (const auto& t : mesh.triangles) {
    h.Update(std::string_view(reinterpret_cast<const char*>(t.data()), sizeof(t)));
  }
  return h.FinishHex();
}

PlanDesign DesignPlan(Planner& planner, const model::Hand& hand, const model::Object& object,
                      const PlanRequest& request, const ObjectGeometry& geometry, const Feasible& f,
                      const std::vector<int>& fingers) {
  PlanDesign d;
  const int n = static_cast<int>(fingers.size());
  const Isometry3d X_HW = f.X_WH.inverse();
  model::HandKinematics kin(hand);
  kin.Update(f.q_touch);
  model::GraspPlan& plan = d.plan;
  plan.planner_version = request.planner_version;
  plan.hand = {request.hand_asset.name.empty() ? hand.name() : request.hand_asset.name,
               request.hand_asset.sha256.empty() ? HashHand(hand) : request.hand_asset.sha256};
  plan.hand.traits_sha256 = model::HandTraitsSha256(hand.traits());
  plan.object = {
      request.object_asset.name.empty() ? object.name : request.object_asset.name,
      request.object_asset.sha256.empty() ? HashMesh(object.mesh) : request.object_asset.sha256};
  plan.X_HO = X_HW * planner.X_WO();
  plan.approach = f.c.approach;
  plan.arm.X_WH_grasp = f.X_WH;
  plan.arm.approach_direction_W = f.c.R_WG.col(2);
  plan.arm.approach_distance_m = request.arm_approach_distance_m;
  plan.arm.approach_duration_s = request.arm_approach_duration_s;
  plan.arm.lift_height_m = 0.05;
  plan.arm.lift_duration_s = 0.5;
  plan.arm.hold_duration_s = 1.0;
  std::vector<ContactPoint> contacts;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    model::PlannedFinger pf;
    pf.name = hand.fingers()[static_cast<std::size_t>(fingers[ii])].name;
    pf.contact_point_H_m = X_HW * f.c.contact_W[ii];
    pf.contact_normal_H = -(X_HW.linear() * f.c.normal_out_W[ii]).normalized();
    pf.approach_path = f.paths.paths[ii];
    contacts.push_back(
        {f.c.contact_W[ii], -f.c.normal_out_W[ii], (-f.c.normal_out_W[ii]).unitOrthogonal()});
    plan.fingers.push_back(std::move(pf));
  }
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    plan.preshape.emplace_back(
        hand.coordinate_joint(k).name,
        std::clamp(f.q_pre[k], hand.lower_limits()[k], hand.upper_limits()[k]));
  }
  // The grip's safety factor stays the requested one (a design margin, 2 by default: no source
  // gives it) for the springs; the margin the joints have at these contacts (JointHoldRule, at
  // least 1) is stated beside it when it is less. (Lowering the springs' factor to it, tried:
  // the Allegro mustard bottle dropped where the full grip, its drives saturating, lifted.)
  const SpringRequest& sr = request.springs;
  if (f.joint_hold_factor < sr.grip_safety_factor) {
    d.safety_note = "; the fingertips' joint torque limits hold " +
                    model::FormatFixed(f.joint_hold_factor, 2) +
                    " x the weight at these contacts (of the grip's safety factor " +
                    model::FormatG(sr.grip_safety_factor, 3) + ")";
  }
  d.grip_force_N = CalcGripForce(sr, n, planner.friction(), object.mass.mass_kg);
  // The hold rule at the planned contacts (springs.h CalcHoldGripForce): fingers whose spring
  // line leaves their friction cone slide and hold nothing, so the others must squeeze harder.
  {
    std::vector<Vector3d> centres, normals_in;
    for (int i = 0; i < n; ++i) {
      centres.push_back(f.c.touch_W[static_cast<std::size_t>(i)]);
      normals_in.push_back(-f.c.normal_out_W[static_cast<std::size_t>(i)]);
    }
    try {
      const double hold = CalcHoldGripForce(sr, centres, normals_in, Vector3d::UnitZ(),
                                            planner.friction(), object.mass.mass_kg);
      if (hold > d.grip_force_N) {
        d.hold_note = " (raised from " + model::FormatG(d.grip_force_N, 3) +
                      " N by the friction-cone hold rule at these contacts)";
        d.grip_force_N = hold;
      }
    } catch (const std::invalid_argument& e) {
      d.hold_note = std::string(" (the friction-cone hold rule finds no hold at these contacts: ") +
                    e.what() + ")";
    }
  }
  // Thumb springs designed for the tolerated errors (springs.h ChooseThumbStiffness): the
  // stiffness from the grip force and the squeeze bound, the rest lengths with margin for the
  // chords the object's shifts produce (CalcMarginRestLengths' model on the mesh's signed
  // distance), the damping following K within the sampled loop's bounds.
  const Matrix3d R_HW = X_HW.linear();
  std::vector<std::vector<Vector3d>> sphere_paths;
  std::vector<double> radii;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    std::vector<Vector3d> path;
    for (const model::PathPoint& pp : plan.fingers[ii].approach_path) path.push_back(pp.p_H_m);
    sphere_paths.push_back(std::move(path));
    radii.push_back(hand.fingers()[static_cast<std::size_t>(fingers[ii])].sphere_radius_m);
  }
  std::vector<double> dists;
  std::vector<int> others;
  std::vector<Vector3d> units;
  for (int i = 1; i < n; ++i) {
    // The planned touch points (the IK reaches them within ik_tolerance_m).
    const Vector3d x1 = X_HW * f.c.touch_W[0], xi = X_HW * f.c.touch_W[static_cast<std::size_t>(i)];
    const double dist = (x1 - xi).norm();
    dists.push_back(dist);
    others.push_back(fingers[static_cast<std::size_t>(i)]);
    units.push_back((x1 - xi) / dist);
  }
  const SpringBodies bodies = CalcSpringBodies(kin, fingers[0], others, units);
  // The object's signed distance in H from the mesh (ObjectGeometry's AABB tree and
  // pseudo-normals), the plan's pose of the object.
  const Isometry3d X_OH = plan.X_HO.inverse();
  const ObjectDistance distance = [&geometry, X_OH](const Vector3d& p_H) {
    return geometry.FindClosestPoint(X_OH * p_H).signed_distance_m;
  };
  // The tolerated errors: the cage in horizontal directions (SpringRequest::margin_*).
  MarginChords chords;
  double force_cap = std::numeric_limits<double>::infinity();
  for (double lim : bodies.finger_force_limit_N) force_cap = std::min(force_cap, lim);
  try {
    if (!sr.margin_rest_lengths) throw std::invalid_argument("not requested");
    const std::vector<Vector3d> errors = ToleratedErrors(
        sphere_paths, radii, distance, R_HW * Vector3d::UnitX(), R_HW * Vector3d::UnitY(),
        sr.max_margin_shift_m, sr.margin_directions, sr.margin_rings);
    chords = CalcMarginChords(sr, sphere_paths, radii, distance, errors, R_HW * Vector3d::UnitZ(),
                              planner.friction(), object.mass.mass_kg,
                              std::isfinite(force_cap) ? force_cap : 1e9);
    // The plan's grip force stays the larger of the two hold rules (CalcGripForce's count, the
    // friction cone at the planned contacts): the model's own force at e = 0 is raised to it.
    chords.planned_force_N = std::max(chords.planned_force_N, d.grip_force_N);
  } catch (const std::invalid_argument& e) {
    // No margin model at this grasp (e.g. the hold rule on the mesh finds no hold within the
    // force limits): the planned chords alone, with the plan's grip force.
    chords = MarginChords{};
    chords.planned_chord_m = dists;
    chords.planned_force_N = d.grip_force_N;
    for (int i = 1; i < n; ++i) chords.contact_radius_sum_m.push_back(radii[0] + radii[i]);
    d.margin_note = sr.margin_rest_lengths
                        ? std::string(" (no rest-length margin: ") + e.what() + ")"
                        : std::string(" (margin not requested: the planned chords alone)");
  }
  d.errors_given = chords.errors_given;
  d.stiffness = ChooseThumbStiffness(sr, chords, bodies);
  const StiffnessChoice& stiffness = d.stiffness;
  if (!stiffness.ok) {
    d.status = PlanStatus::kObjectTooHeavy;
    d.refusal =
        "object too heavy for the thumb springs: " + stiffness.why + d.hold_note + d.safety_note;
    return d;
  }
  const double K = stiffness.stiffness_N_per_m;
  d.grip_force_N = stiffness.rest.planned_grip_force_N;
  // The springs' squeeze and the weight at once within the joint limits (lift_hold.h). Refused
  // when both bounds fail: the squeeze as designed leaves the joints short of the weight with
  // its moment (the pessimistic bound: every contact keeps its squeeze), and no squeeze lets
  // them hold the grip's safety factor times it (the optimistic one: the best normal forces,
  // CalcJointLimitedHoldFactor with the moment). Measured: the DLR/HIT II bleach (0.18, 1.09:
  // dropped by both controllers at the designed squeeze and at 0.5-0.7 of it); an Allegro
  // 85 mm box at 0.89 with 2.80 lifts (the normal forces relax from the squeeze as the drives
  // saturate), so the pessimistic bound alone is not a refusal. A squeeze beyond the joint
  // limits saturates the drives, and what presses is not the designed grip: not judged here
  // (such grasps of the YCB mustard bottle and a heavy narrow box lift).
  {
    std::vector<Vector3d> normals_in;
    for (const Vector3d& no : f.c.normal_out_W) normals_in.push_back(-no);
    const double weight_N = object.mass.mass_kg * model::kStandardGravity_m_per_s2;
    const Vector3d com_W = planner.X_WO() * geometry.principal_axes().p_OCm_m;
    std::vector<double> squeeze;
    const LiftHoldResult lift = CalcPlanLiftHold(
        kin, fingers, f.X_WH.linear(), f.c.touch_W, f.c.contact_W, normals_in,
        stiffness.rest.planned_force_N, com_W, weight_N, planner.friction(), &squeeze);
    const double any_squeeze =
        lift.squeeze_feasible && lift.factor < 1.0
            ? CalcJointLimitedHoldFactor(kin, fingers, f.X_WH.linear(), f.c.contact_W, normals_in,
                                         com_W, weight_N, planner.friction(), true)
                  .factor
            : std::numeric_limits<double>::infinity();
    if (any_squeeze < sr.grip_safety_factor) {
      std::ostringstream o;
      o << "object too heavy: the springs' squeeze (";
      for (int i = 0; i < n; ++i) {
        o << (i > 0 ? ", " : "") << hand.fingers()[static_cast<std::size_t>(fingers[i])].name << " "
          << model::FormatG(squeeze[static_cast<std::size_t>(i)], 3) << " N";
      }
      o << " normal) leaves the fingertips' joint torque limits at most "
        << model::FormatFixed(lift.factor, 2) << " x the weight " << model::FormatG(weight_N, 3)
        << " N with its moment about the centre of mass in the lift (mu "
        << model::FormatG(planner.friction(), 3) << "), and at any squeeze at most "
        << model::FormatFixed(any_squeeze, 2) << " x, short of the grip's safety factor "
        << model::FormatG(sr.grip_safety_factor, 3) << ", at the chosen " << n << "-finger grasp";
      d.status = PlanStatus::kObjectTooHeavy;
      d.refusal = o.str();
      return d;
    }
  }
  for (int i = 1; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i - 1);
    const int fi = fingers[static_cast<std::size_t>(i)];
    ThumbSpringDesign s;
    s.finger = hand.fingers()[static_cast<std::size_t>(fi)].name;
    s.chord_m = dists[ii];
    s.min_chord_m = stiffness.rest.min_chord_m[ii];
    s.rest_m = stiffness.rest.rest_length_m[ii];
    s.force_N = stiffness.rest.planned_force_N[ii];
    s.force_limit_N = bodies.finger_force_limit_N[ii];
    s.effective_mass_kg = bodies.reduced_mass_kg[ii];
    s.damping_N_s_per_m = stiffness.damping_N_s_per_m[ii];
    s.damping_ratio = CalcDampingRatio(s.damping_N_s_per_m, K, s.effective_mass_kg);
    // Bumpless engagement at the planned fingertip speed: when phase 4 starts the free fingers
    // go on closing at the speed of their phase-1 paths instead of being pulled by K times the
    // whole remaining stretch (about 15 N from a wide preshape), which yanks the finger in
    // contact and pushes a light object over.
    plan.thumb_springs.push_back(
        {s.finger, s.rest_m, K, s.damping_N_s_per_m, request.fingertip_paths.max_speed_m_per_s});
    d.thumb_springs.push_back(std::move(s));
  }
  for (int i = 1; i + 1 < n; ++i) {
    const int fa = fingers[static_cast<std::size_t>(i)],
              fb = fingers[static_cast<std::size_t>(i + 1)];
    const double r = std::max(hand.fingers()[static_cast<std::size_t>(fa)].sphere_radius_m,
                              hand.fingers()[static_cast<std::size_t>(fb)].sphere_radius_m);
    const double safe = 2 * r + sr.collision_margin_m;
    const Vector3d v = kin.p_HS(fa) - kin.p_HS(fb);
    const double Kc = sr.collision_stiffness_N_per_m;
    double D = sr.collision_damping_N_s_per_m;
    if (sr.collision_damping_ratio) {
      const Vector3d u = v.normalized();
      const double m_eff =
          1.0 / (1.0 / CalcEffectiveMass(kin, fa, u) + 1.0 / CalcEffectiveMass(kin, fb, u));
      D = CalcDamping(*sr.collision_damping_ratio, Kc, m_eff);
    }
    plan.collision_springs.push_back({hand.fingers()[static_cast<std::size_t>(fa)].name,
                                      hand.fingers()[static_cast<std::size_t>(fb)].name, safe, Kc,
                                      D});
    d.collision_springs.push_back({plan.collision_springs.back().finger_a,
                                   plan.collision_springs.back().finger_b, v.norm(), safe});
  }
  d.sensing = ResolveSensing(sr, hand);  // the request's, else the hand traits'
  const bool sensor = d.sensing.kind == TorqueSensing::kJointTorqueSensor;
  // σ_f: the joint torque sensors' noise after the momentum observer's low-pass
  // (CalcFilteredNoise, 5 σ_f: springs.h); an external-torque estimate's own noise as it is.
  d.noise_N_m = sensor ? CalcFilteredNoise(d.sensing.noise_N_m, sr.contact_filter_cutoff_Hz,
                                           sr.control_period_s, true)
                       : d.sensing.noise_N_m;
  plan.contact_detection = {sr.threshold_sigmas * d.noise_N_m, sr.contact_filter_cutoff_Hz, 0.005};
  double m_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto& path = plan.fingers[static_cast<std::size_t>(i)].approach_path;
    Vector3d u = path.back().p_H_m - path.front().p_H_m;
    u = u.norm() > 1e-9 ? Vector3d(u.normalized()) : Vector3d::UnitZ();
    m_sum += CalcEffectiveMass(kin, fingers[static_cast<std::size_t>(i)], u);
  }
  d.fingertip_mass_kg = m_sum / n;
  plan.impedance = {
      sr.impedance_stiffness_N_per_m,
      CalcDamping(sr.impedance_damping_ratio, sr.impedance_stiffness_N_per_m, d.fingertip_mass_kg)};
  // Eq. 11 needs the measured joint torque: without torque sensors k_τ = 1 (no feedback).
  plan.torque_feedback = {sensor ? 1.5 : 1.0};
  plan.completion = {0.005, 0.2};
  QualityConfig qc;
  qc.friction = planner.friction();
  qc.torque_scale_m = geometry.torque_scale_m();
  qc.center_of_mass_m = planner.X_WO() * geometry.principal_axes().p_OCm_m;
  d.quality = CalcGraspQuality(contacts, qc);
  plan.quality = {d.quality.epsilon, d.quality.volume, d.quality.force_closure,
                  d.quality.convention};
  d.ok = true;
  return d;
}

}  // namespace vsg::planner::internal
