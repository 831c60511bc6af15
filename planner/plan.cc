#include "planner/plan.h"

#include "model/format.h"
#include "planner/plan_stages.h"

namespace vsg::planner {
namespace {

using namespace internal;  // the stages of planner/plan_stages.h

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

PlanResult PlanGrasp(const model::Hand& hand, const model::Object& object,
                     const PlanRequest& request) {
  request.Validate();
  const Clock::time_point start = Clock::now();
  const double cpu_start = ThreadCpuSeconds();
  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    result.cpu_s = ThreadCpuSeconds() - cpu_start;
    return result;
  };
  std::optional<ObjectGeometry> geometry;
  try {
    geometry.emplace(object.mesh);
  } catch (const std::invalid_argument& e) {
    return finish(PlanStatus::kInvalidMesh, "object '" + object.name + "': " + e.what());
  }
  if (hand.num_fingers() < 2 || !hand.fingers()[0].is_thumb) {
    throw std::invalid_argument("hand '" + hand.name() + "': needs a thumb and another finger");
  }
  // The planner puts the object upright on the table (Planner: X_WO a translation). One that
  // falls over from there is planned where it comes to rest (planner/rest_pose.h): turned onto
  // that rest, planned, the plan's object pose composed with the turn; refused only when that
  // rest is not verified (a grasp would close on a falling object).
  if (const RestPose rest =
          FindRestPose(object.mesh.vertices, geometry->principal_axes().p_OCm_m);
      !rest.stands_upright) {
    if (!rest.verified) return finish(PlanStatus::kDoesNotStand, DescribeUnverifiedRest(rest));
    PlanRequest at_rest = request;
    if (at_rest.object_asset.sha256.empty()) at_rest.object_asset.sha256 = HashMesh(object.mesh);
    result = PlanGrasp(hand, RotateObject(object, rest.R_RO), at_rest);
    ComposeRestPose(rest, &result);
    return finish(result.status, std::move(result.message));
  }
  // The hand's workspace and the finger form.
  std::vector<Workspace> workspace = SampleWorkspaces(hand);
  std::vector<GraspLine> lines;
  result.finger_form = ChooseFingerFormWith(hand, object, *geometry, request, workspace, &lines);
  if (result.finger_form.too_large) {
    return finish(PlanStatus::kObjectTooLarge, "object too large: " + result.finger_form.reason);
  }
  Planner planner(hand, object, request, *geometry, result.finger_form.object_width_m,
                  std::move(workspace), start);
  result.X_WO = planner.X_WO();
  // A lying, elongated object: the pinch lines straight above its centre of mass first
  // (planner/thin_parts.h), for the hand's largest fingertip sphere, with FindPinchLines' width
  // and cone limits.
  std::vector<GraspLine> centre_lines;
  if (IsLyingElongated(*geometry) && planner.friction() > 0.0) {
    CentrePinchQuery cq;
    cq.sphere_radius_m = 0.0;
    for (const model::Finger& finger : hand.fingers()) {
      cq.sphere_radius_m = std::max(cq.sphere_radius_m, finger.sphere_radius_m);
    }
    cq.max_width_m = std::max(1e-3, result.finger_form.hand_opening_m - 2 * request.min_back_off_m);
    cq.max_cone_angle_rad = 0.75 * std::atan(planner.friction());
    centre_lines = FindCentrePinchLines(*geometry, cq);
  }
  planner.SetLines(lines, centre_lines);

  // The search: candidates, feasibility, ranking.
  const SearchOutcome search = SearchGrasps(planner, hand, object, request, result.finger_form);
  result.form_rejections = search.form_rejections;
  for (const auto& [count, why] : search.failed_forms) {
    result.fallbacks.push_back(std::to_string(count) + "-finger form: no reachable grasp (" + why +
                               ")");
  }
  result.candidates_generated = planner.generated();
  result.candidates_checked = planner.checked();
  result.collision_samples = planner.samples();
  for (const auto& [why, count] : planner.rejections()) result.rejections.emplace_back(why, count);
  std::stable_sort(result.rejections.begin(), result.rejections.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  if (!search.chosen) {
    auto [status, message] =
        DescribeNoGrasp(search, planner, hand, object, request, *geometry, result.finger_form);
    return finish(status, std::move(message));
  }

  // The plan's design and its rationale.
  const Feasible& f = *search.chosen;
  const std::vector<int>& fingers = search.chosen_fingers;
  PlanDesign design = DesignPlan(planner, hand, object, request, *geometry, f, fingers);
  result.grip_force_N = design.grip_force_N;
  if (!design.ok) return finish(design.status, std::move(design.refusal));
  for (const ThumbSpringDesign& s : design.thumb_springs) {
    result.effective_mass_kg.push_back(s.effective_mass_kg);
    result.thumb_damping_ratio.push_back(s.damping_ratio);
  }
  design.search_note = search.deeper_search;
  design.plan.rationale = DescribePlan(design, f, object, request, result);
  model::ValidateGraspPlan(design.plan, "planner");
  result.plan = std::move(design.plan);
  result.approach = f.c.approach;
  result.epsilon = design.quality.epsilon;
  result.ik_residual_m = f.ik_residual_m;
  result.predicted_tolerance_m = PredictedTolerance(f);
  result.placement.contact_height_m = f.c.c_W.z();
  result.placement.pitch_rad = f.c.pitch_rad;
  result.placement.yaw_rad = PlacementYaw(f.c);
  result.placement.standoff_m = (f.c.c_W - f.X_WH.translation()).dot(f.c.R_WG.col(2));
  result.cage_tolerance_m = f.cage_min_m;
  result.mean_cage_tolerance_m = f.cage_mean_m;
  result.preshape_opening_m = f.opening_m;
  result.preshape_hand_clearance_m = f.clearance_m;
  result.fingertip_clearance_m = f.back_off_m;
  result.fingertip_clearance_tilt_deg = f.tilt_deg;
  result.fingertip_clearance_limit = f.back_off_limit;
  result.finger_clearance_m = f.finger_clearance_m;
  result.straight_fingertip_paths = f.paths.straight;
  result.q_contact = f.q_touch;
  result.approach_q_path = f.paths.q_path;
  if (request.plan_arm_transit) {
    // The arm's transit from its start pose to the approach start, the hand in the preshape.
    model::ArmMotion& arm = result.plan->arm;
    const ArmTransit transit = PlanTransitToApproach(planner, hand, request, arm.X_WH_grasp,
                                                     arm.approach_direction_W, f.q_pre);
    result.arm_transit_message = transit.message;
    if (!transit.solved) {
      result.plan.reset();
      return finish(PlanStatus::kNoArmPath,
                    "no collision-free arm transit from the start pose: " + transit.message);
    }
    arm.transit = transit.waypoints;
    result.arm_transit_clearance_m = transit.min_clearance_m;
    result.straight_arm_transit = transit.straight;
    result.plan->rationale += " Arm transit: " + std::to_string(transit.waypoints.size()) +
                              " poses over " + model::FormatG(transit.duration_s, 3) + " s, " +
                              transit.message + ", clearance " + Mm(transit.min_clearance_m) +
                              " mm (at least " + Mm(transit.required_clearance_m) + ").";
    model::ValidateGraspPlan(*result.plan, "planner");
  }
  return finish(PlanStatus::kSolved, DescribeSolved(f, static_cast<int>(fingers.size()),
                                                    design.quality.epsilon, search));
}

}  // namespace vsg::planner
