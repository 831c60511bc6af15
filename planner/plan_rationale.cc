// The planner's rationale (planner/plan_stages.h): refusals and choices in words.
#include "model/format.h"
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

std::string CentreAccountText(const Planner::CentreAccount& a, std::size_t candidates,
                              const std::map<std::string, int>& why_before,
                              const std::map<std::string, int>& why_after) {
  std::string t = "through the centre of mass: ";
  if (a.chords == 0) {
    return t +
           "no chord across the part that holds it within the opening less the back-offs and "
           "the friction cone";
  }
  t += std::to_string(a.chords) + (a.chords == 1 ? " chord " : " chords ") +
       (a.chords == 1 ? Mm(a.min_width_m) : Mm(a.min_width_m) + "-" + Mm(a.max_width_m)) +
       " mm across the part that holds it, " + std::to_string(candidates) + " candidates";
  if (candidates == 0) {
    std::string parts;
    auto add = [&parts](int count, const char* what) {
      if (count > 0) parts += (parts.empty() ? "" : ", ") + std::to_string(count) + " x " + what;
    };
    add(a.unrested, "a fingertip sphere closing along the chord starts in the object or misses it");
    add(a.off_line,
        "a fingertip rests on a face turned more than 60 deg from its closing line "
        "or on the table");
    const std::string sag = "a fingertip's face too short above its contact: after a " +
                            Mm(a.sag_m) + " mm sag in the lift its normal tilts up to " +
                            model::FormatFixed(a.unsupported_tilt_rad / kDeg, 0) +
                            " deg, past the friction cone over the safety factor";
    add(a.unsupported, sag.c_str());
    add(a.unclosed, "the contacts not in force closure");
    add(a.beyond_reach, "touch points farther apart than the fingers reach");
    if (!parts.empty()) t += " (" + parts + ")";
    return t;
  }
  std::string top;
  int top_count = 0;
  for (const auto& [why, count] : why_after) {
    const auto it = why_before.find(why);
    const int here = count - (it == why_before.end() ? 0 : it->second);
    if (here > top_count) {
      top = why;
      top_count = here;
    }
  }
  if (top_count > 0) t += ", most often: " + top + " (" + std::to_string(top_count) + " x)";
  return t;
}

}  // namespace vsg::planner::internal

namespace vsg::planner::internal {

std::string DescribeApproachRefusal(const ApproachTally& t, const Planner& planner,
                                    bool part_grasp) {
  std::string rule =
      std::to_string(t.fingers) + "-finger " + std::string(ToString(t.approach)) + ": ";
  if (t.candidates == 0) {
    rule += "no candidates: ";
    if (planner.lines() == 0) {
      rule += "no pinch line up to the opening less the back-offs within the friction cone";
    } else if (planner.reach_rejected() > 0) {
      rule += std::to_string(planner.reach_rejected()) +
              " pinch candidates with touch points farther apart than the fingers reach "
              "(nearest miss " +
              Mm(planner.reach_miss_m()) + " mm)";
    } else {
      rule +=
          "no contacts in force closure with the fingertip spheres clear of the surface and "
          "the table";
    }
    if (planner.unsupported() > 0) {
      rule += " (" + std::to_string(planner.unsupported()) +
              " x a fingertip's face too short above its contact: after a " +
              Mm(planner.sag_allowance_m()) + " mm sag in the lift its normal tilts up to " +
              model::FormatFixed(planner.unsupported_tilt_rad() / kDeg, 0) +
              " deg, past the friction cone over the safety factor)";
    }
    if (!part_grasp) rule += "; none about the centroid axis either";
  } else {
    rule += std::to_string(t.candidates) + " candidates (" + std::to_string(t.axis) +
            " about the centroid axis, " + std::to_string(t.local) + " from pinch lines" +
            (t.centre_account ? ", " + std::to_string(t.centre) + " through the centre of mass"
                              : std::string()) +
            "), " + std::to_string(std::min<int>(t.checked, static_cast<int>(t.candidates))) +
            " checked, 0 feasible";
    const auto top = std::max_element(t.why.begin(), t.why.end(), [](const auto& a, const auto& b) {
      return a.second < b.second;
    });
    if (top != t.why.end()) {
      rule += "; most often: " + top->first + " (" + std::to_string(top->second) + " x)";
      const auto d = t.detail.find(top->first);
      if (d != t.detail.end()) rule += ", e.g. " + d->second;
    }
    if (t.pinch_refused > 0) {
      rule += "; " + std::to_string(t.pinch_refused) + " x " + kPinchMarginRule +
              ", the nearest: " + t.pinch_best_detail;
    }
  }
  if (t.centre_account) {
    rule += "; " + CentreAccountText(*t.centre_account, t.centre, t.why_before_centre, t.why);
  }
  return rule;
}

std::pair<PlanStatus, std::string> DescribeNoGrasp(const SearchOutcome& s, const Planner& planner,
                                                   const model::Hand& hand,
                                                   const model::Object& object,
                                                   const PlanRequest& request,
                                                   const ObjectGeometry& geometry,
                                                   const FingerFormChoice& form) {
  const std::string centre = s.centre_notes.empty() ? "" : "; " + s.centre_notes;
  if (s.timed_out) {
    std::string heavy;
    if (s.springs_refused > 0) {
      heavy = "; " + std::to_string(s.springs_refused) +
              " reachable grasps the joint torque limits hold had thumb springs that do not fit "
              "the fingertip force limits (the first: " +
              s.springs_refusal + ")";
    }
    if (s.joint_refused > 0) {
      heavy += "; " + std::to_string(s.joint_refused) +
               " reachable grasps refused by the fingertips' joint torque limits (at most " +
               model::FormatFixed(s.best_joint_hold, 2) + " x the weight)";
    }
    return {PlanStatus::kTimeout, "timeout after " + model::FormatG(request.timeout_s, 3) + " s (" +
                                      s.tried + "); last rejection: " + s.last_why + heavy};
  }
  if (!s.start_pose_blocked.empty()) {
    return {PlanStatus::kNoArmPath,
            "no collision-free arm transit from the start pose: " + s.start_pose_blocked};
  }
  if (s.springs_refused > 0) {
    return {PlanStatus::kObjectTooHeavy,
            "object too heavy for the thumb springs: " + std::to_string(s.springs_refused) +
                " reachable grasps the joint torque limits hold, none whose springs fit the "
                "fingertip force limits (the first: " +
                s.springs_refusal + "; " + s.tried + ")" +
                (s.joint_refused > 0
                     ? "; " + std::to_string(s.joint_refused) +
                           " more refused by the fingertips' joint torque limits (at most " +
                           model::FormatFixed(s.best_joint_hold, 2) + " x the weight)"
                     : std::string())};
  }
  if (s.joint_refused > 0) {
    return {PlanStatus::kObjectTooHeavy,
            "object too heavy: " + std::to_string(s.joint_refused) +
                " reachable grasps, the fingertips' joint torque limits hold at most " +
                model::FormatFixed(s.best_joint_hold, 2) + " x the weight at their contacts (" +
                s.tried + "); last rejection: " + s.last_why + centre};
  }
  // A vessel wider than the opening whose only parts that fit are its walls: whether any pinch
  // of them can hold it at all (planner/wall_pinch.h), the reason when none can.
  if (form.part_grasp && planner.friction() > 0.0) {
    double r_max = 0.0;
    for (const model::Finger& finger : hand.fingers()) {
      r_max = std::max(r_max, finger.sphere_radius_m);
    }
    WallPinchQuery wq;
    wq.max_thickness_m = (2 * r_max + request.springs.collision_margin_m) / planner.friction();
    wq.max_normal_force_N = form.max_fingertip_force_N;
    wq.friction = planner.friction();
    wq.weight_N = object.mass.mass_kg * model::kStandardGravity_m_per_s2;
    const std::string wall = DescribeWallPinchRefusal(BoundWallPinchHold(geometry, wq), wq);
    if (!wall.empty()) {
      return {PlanStatus::kNoReachableGrasp,
              "no reachable grasp: " + wall + " (" + s.tried + "); last rejection: " + s.last_why};
    }
  }
  return {PlanStatus::kNoReachableGrasp,
          "no reachable grasp (" + s.tried + "); last rejection: " + s.last_why + centre};
}

std::string DescribeUnverifiedRest(const RestPose& rest) {
  const StandCheck& stand = rest.upright;
  return "object does not stand: upright on the table its centre of mass (" +
         model::FormatFixed(1e3 * stand.upright_com_height_m, 1) + " mm high) falls by " +
         model::FormatFixed(1e3 * stand.com_drop_m, 1) + " mm as it tips over " +
         model::FormatFixed(stand.rest_tilt_rad * 180.0 / std::numbers::pi, 0) + " deg towards (" +
         model::FormatFixed(stand.fall_direction_O.x(), 2) + ", " +
         model::FormatFixed(stand.fall_direction_O.y(), 2) +
         ") of its mesh frame (its base does not carry it), and where it ends no rest is "
         "verified: " +
         rest.why_not +
         ". A scan's underside is often rounded or open: give a mesh whose base is flat where "
         "the object stands";
}

}  // namespace vsg::planner::internal

namespace vsg::planner::internal {

std::string DescribePlan(const PlanDesign& d, const Feasible& f, const model::Object& object,
                         const PlanRequest& request, const PlanResult& result) {
  const model::GraspPlan& plan = d.plan;
  const SpringRequest& sr = request.springs;
  const int n = static_cast<int>(plan.fingers.size());
  const GraspQuality& quality = d.quality;
  const double K = d.stiffness.stiffness_N_per_m;
  std::ostringstream why;
  why << n << "-finger precision grasp from "
      << (f.c.approach == model::Approach::kTop ? "above" : "the side") << " of '" << object.name
      << "'. Finger form: " << result.finger_form.reason << ". ";
  for (const std::string& fallback : result.fallbacks) why << fallback << "; ";
  if (!result.fallbacks.empty()) why << "fell back to " << n << " fingers. ";
  if (!d.search_note.empty()) {
    why << "Found by " << d.search_note << ". ";
  }
  if (f.c.local) {
    why << "Contacts on a pinch line of the mesh " << Mm(f.c.line_width_m)
        << " mm wide (within the friction cone at both ends), thumb-finger axis at yaw "
        << model::FormatFixed(f.c.yaw_rad / kDeg, 0) << " deg, " << Mm(f.c.height_m)
        << " mm above the table, approach tilted " << model::FormatFixed(f.c.tilt_deg, 0)
        << " deg from straight down, hand turned " << model::FormatFixed(f.c.hand_yaw_rad / kDeg, 0)
        << " deg about the approach and pitched " << model::FormatFixed(f.c.pitch_rad / kDeg, 0)
        << " deg about the grasp frame's y (the best supported by the sampled thumb-to-finger "
           "displacements)";
    if (n > 2) why << ", fingers side by side " << Mm(f.c.spread) << " mm apart";
  } else {
    why << "Contacts by ray casting on the mesh, "
        << (f.c.approach == model::Approach::kTop ? "at yaw " : "approach yaw ")
        << model::FormatFixed(f.c.yaw_rad / kDeg, 0) << " deg, " << Mm(f.c.height_m)
        << " mm above the table, "
        << "hand pitched " << model::FormatFixed(f.c.pitch_rad / kDeg, 0)
        << " deg about the grasp frame's y";
  }
  if (f.c.rolled) {
    why << ", grasp frame rolled 180 deg about the approach (the fingers stacked downwards, the "
           "unused ones and the palm beyond them above the grasp)";
  }
  if (n > 2 && !f.c.local) {
    why << (f.c.approach == model::Approach::kTop ? ", fingers +-" : ", fingers stacked ")
        << (f.c.approach == model::Approach::kTop
                ? model::FormatFixed(f.c.spread / kDeg * (n > 3 ? 1.5 : 1.0), 0) +
                      " deg about the axis"
                : Mm(f.c.spread) + " mm apart");
  }
  why << "; epsilon " << model::FormatG(quality.epsilon, 3) << " (" << quality.convention << ")";
  if (n == 2)
    why << ", antipodality " << model::FormatG(f.c.antipodality, 3)
        << " (2 contacts cannot resist torque about their line)";
  why << ". Chosen of " << result.candidates_checked
      << " checked candidates by epsilon and the cage "
      << "tolerance: the object may shift " << Mm(f.cage_min_m)
      << " mm (worst of 8 directions, mean " << Mm(f.cage_mean_m)
      << " mm) before it meets a preshaped fingertip during the approach. ";
  why << "IK residual " << model::FormatG(f.ik_residual_m * 1000, 2) << " mm; preshape clearance "
      << Mm(request.preshape_clearance_m) << " mm requested, fingertips start";
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    why << (i > 0 ? "," : "") << " " << plan.fingers[ii].name << " " << Mm(f.back_off_m[ii])
        << " mm";
    if (f.tilt_deg[ii] < 0.0)
      why << " opened in joint space";
    else if (f.tilt_deg[ii] != 0.0)
      why << " at " << model::FormatFixed(f.tilt_deg[ii], 0) << " deg to the palm";
    else
      why << " along the normal";
    if (!f.back_off_limit[ii].empty()) why << " (limited by " << f.back_off_limit[ii] << ")";
  }
  why << " from their contacts; finger-finger clearance " << Mm(f.finger_clearance_m)
      << " mm; opening " << Mm(f.opening_m) << " mm, clearance " << Mm(f.clearance_m)
      << " mm (FCL, arm approach " << Mm(request.arm_approach_distance_m) << " mm checked); "
      << "fingertip paths: ";
  if (f.paths.direct && !f.paths.straight) {
    // PlanFingertipApproach's given joint paths are the joint-space openings reversed.
    std::string opened, lines;
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      std::string& list = f.opening_paths[ii].empty() ? lines : opened;
      list += (list.empty() ? "" : ", ") + plan.fingers[ii].name;
    }
    why << "the joint-space openings reversed for " << opened
        << (lines.empty() ? "" : ", straight lines for " + lines);
  } else {
    why << f.paths.message;
  }
  why << ", " << model::FormatG(f.paths.duration_s, 3) << " s. ";
  if (!f.parked.empty()) {
    why << "Parked:";
    for (const std::string& p : f.parked) why << " " << p;
    why << ". ";
  }
  why << "Springs: grip force " << model::FormatG(d.grip_force_N, 3) << " N per thumb spring"
      << d.hold_note << d.safety_note << " (K " << model::FormatG(K, 3) << " N/m, squeeze "
      << Mm(d.grip_force_N / K) << " mm at the planned chord without margin): ";
  for (std::size_t i = 0; i < d.thumb_springs.size(); ++i) {
    const ThumbSpringDesign& s = d.thumb_springs[i];
    why << (i > 0 ? "; " : "") << "thumb-" << s.finger << " " << Mm(s.chord_m)
        << " mm at contact (down to " << Mm(s.min_chord_m) << " mm over the counted errors), rest "
        << Mm(s.rest_m) << " mm, " << model::FormatG(s.force_N, 3)
        << " N at the planned chord (fingertip limit " << model::FormatG(s.force_limit_N, 3)
        << " N), D " << model::FormatG(s.damping_N_s_per_m, 3)
        << " N s/m = " << model::FormatG(s.damping_ratio, 3) << " x critical for m_eff "
        << model::FormatG(s.effective_mass_kg * 1000, 3) << " g";
  }
  const StiffnessChoice& stiffness = d.stiffness;
  why << "; rest lengths with margin at " << stiffness.rest.errors_counted << " of "
      << d.errors_given << " tolerated object shifts (cage in " << sr.margin_directions
      << " directions x " << sr.margin_rings << " rings, each rest length the smallest chord "
      << "less the force the hold rule needs there, at least "
      << model::FormatG(sr.min_grip_force_N, 3) << " N, over K)" << d.margin_note
      << ". Stiffness: " << stiffness.why << ". The thumb pushes with "
      << model::FormatG(stiffness.thumb_push_N, 3)
      << " N (the sum of the spring pulls), its fingertip force limit along it "
      << model::FormatG(stiffness.thumb_force_limit_N, 3) << " N";
  if (stiffness.thumb_push_N > stiffness.thumb_force_limit_N) {
    why << ": its drives saturate, and the hold's safety factor is "
        << model::FormatG(stiffness.grip_safety_factor * stiffness.thumb_force_limit_N /
                              stiffness.thumb_push_N,
                          3)
        << " instead of " << model::FormatG(stiffness.grip_safety_factor, 3);
  }
  if (n > 2) {
    why << ". Collision springs K " << model::FormatG(sr.collision_stiffness_N_per_m, 3)
        << " N/m, l_safe = 2 r + " << Mm(sr.collision_margin_m) << " mm: ";
    for (std::size_t i = 0; i < d.collision_springs.size(); ++i) {
      const CollisionSpringDesign& c = d.collision_springs[i];
      why << (i > 0 ? "; " : "") << c.finger_a << "-" << c.finger_b << " " << Mm(c.distance_m)
          << " mm apart at contact"
          << (c.distance_m < c.safe_m ? " (inside l_safe: the spring pushes them apart there)"
                                      : "");
    }
  }
  const bool sensor = d.sensing.kind == TorqueSensing::kJointTorqueSensor;
  why << ". Torque sensing: " << ToString(d.sensing.kind) << "; contact threshold "
      << model::FormatG(plan.contact_detection.threshold_N_m, 3)
      << " N m = " << model::FormatG(sr.threshold_sigmas, 3) << " x sigma "
      << model::FormatG(d.noise_N_m, 3) << " N m"
      << (sensor ? " (joint torque sensor noise " + model::FormatG(d.sensing.noise_N_m, 3) +
                       " N m after the " + model::FormatG(sr.contact_filter_cutoff_Hz, 3) +
                       " Hz low-pass of the momentum observer)"
                 : std::string(" (external-torque estimate noise)"))
      << ", torque feedback k_tau " << model::FormatG(plan.torque_feedback.k_tau, 3)
      << "; impedance " << model::FormatG(plan.impedance.stiffness_N_per_m, 3) << " N/m, D_c "
      << model::FormatG(plan.impedance.damping_N_s_per_m, 3) << " N s/m (zeta "
      << model::FormatG(sr.impedance_damping_ratio, 3) << ", fingertip mass "
      << model::FormatG(d.fingertip_mass_kg * 1000, 3) << " g).";
  return why.str();
}

std::string DescribeSolved(const Feasible& f, int fingers, double epsilon,
                           const SearchOutcome& search) {
  std::string fell_back;
  if (!search.failed_forms.empty()) {
    fell_back = " (fell back from the " + std::to_string(search.failed_forms.front().first) +
                "-finger form: no reachable grasp)";
  }
  if (!search.deeper_search.empty()) fell_back += " (by the deeper search)";
  return std::to_string(fingers) + "-finger " + std::string(ToString(f.c.approach)) + " grasp" +
         fell_back + ", epsilon " + model::FormatG(epsilon, 3) + ", cage tolerance " +
         Mm(f.cage_min_m) + " mm (mean " + Mm(f.cage_mean_m) + " mm)";
}

}  // namespace vsg::planner::internal
