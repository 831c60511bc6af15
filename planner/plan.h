#pragma once
/// @file
/// The grasp planner's entry point: a hand and an object in, a GraspPlan (model/grasp_plan.h)
/// or a stated reason out (DESIGN.md "Data flow"; issue 5).
///
/// Pipeline (every number below is a PlanRequest field):
///  1. Geometry (planner/geometry.h): the mesh is validated and analysed; it rests on the table
///     (z = 0 of W) in its own orientation, its volume centroid over the origin of W's xy. An
///     object that falls over from there (planner/stands.h) is turned onto the rest it comes to
///     (planner/rest_pose.h) and planned there, the turn composed into X_WO and the plan's X_HO.
///  2. Finger form (`auto`, ChooseFingerForm): the object's smallest width across the grasp
///     against the hand's opening, its weight against the friction the fingertip forces can
///     raise, and the room for two fingertips side by side; explained in the plan's rationale.
///  3. Contact synthesis: the hand's approach geometry (its opposition axis thumb → fingers and
///     its palm normal, from the model) is placed from above (`top`) or from the side (`side`)
///     at a set of yaws and heights; each fingertip's contact is the first hit of a ray cast
///     from outside towards the grasp axis (top: azimuths about the vertical axis through the
///     centroid; side: fingers stacked vertically, closing horizontally, the grasp frame also
///     rolled 180 deg about the approach so the unused fingers and the palm beyond them can be
///     above the grasp instead of in the table) on the real surface; with 3 or more fingers only
///     force-closure contacts (ε > 0) are candidates.
///     Four side-by-side fingers (5-finger form) also get arcs as tight as the fingertip
///     spheres allow, the thumb 48 deg off the opposition on the index side (the
///     tests/model/dlr_reach_test.cc set-up) and each next finger 4 or 8 mm higher, since at one
///     height a distal link comes within 0.4 mm of the next fingertip on the φ50 mm bottle.
///     Candidates are ranked by the Ferrari–Canny ε (planner/quality.h; 2-finger grasps by the
///     antipodality of the normals, their 6-D ε being 0); the checked ones alternate two of the
///     0 / ±20 deg hand pitches and one of ±45 deg (the Allegro's short thumb needs −45).
///  4. Reachability: the hand base position is found on voxelised fingertip workspaces (each
///     touch point and a back-off point outside it inside every finger's workspace); the
///     placements whose voxels predict the longest fingertip travel outwards along the contact
///     normals (the closing direction) are tried first and the best of them compared with the
///     first of the others (deepest in the workspaces) by the predicted tolerance of step 7; a
///     feasible grasp is also re-checked at the hand pitch (±60°, 5° steps) whose placements
///     predict a longer travel (the contacts do not depend on the pitch). Then each
///     fingertip-sphere centre is put one sphere radius out along the contact normal by the
///     damped-least-squares IK (planner/ik.h), residual ≤ ik_tolerance_m; a finger with more
///     coordinates than 3 (the Allegro's) is solved from up to 12 nearby workspace samples, the
///     first whose links stay free winning. The fingers must keep min_finger_clearance_m
///     apart (FCL, HandCollisionChecker::CalcFingerClearance).
///  5. Preshape: each fingertip backs off along its outward contact normal (tilted towards the
///     palm only when that line is blocked) up to preshape_clearance_m, as far as the IK, the
///     joint limits and the links allow, the achieved distance and what limited it reported;
///     the other fingers are parked; the preshape must be free of the object and the table
///     (FCL, planner/collision.h) at the grasp pose and along the arm's straight approach, and
///     keep the finger clearance.
///  6. Fingertip paths preshape → contacts (planner/approach.h: straight lines or OMPL),
///     continuous in joint space (no IK branch change), collision-checked densely and timed.
///  7. The fingertip cage's tolerance: the largest object shift in each of 8 horizontal
///     directions (from above: perpendicular to the approach; from the side: across and along
///     it) before the object meets a preshape fingertip while the hand approaches (rays from
///     the swept sphere centres, capped at 60 mm). The predicted tolerance is the smaller of the
///     smallest fingertip back-off (the travel along the paths that accommodates a position
///     error) and the smallest cage shift; the best of the first feasible candidates by
///     ε (normalised to the best) + predicted tolerance / 10 mm is chosen.
///  8. Springs (planner/springs.h): the grip force (the larger of CalcGripForce's count and the
///     friction-cone hold rule at the contacts), refused by name above a finger's fingertip
///     force limit along its spring (joint efforts at the contact configuration); the
///     stiffness from it (ChooseThumbStiffness: ≥ the paper's 220 N/m, squeeze F/K ≤ half the
///     chord, within the sampled 1 kHz loop's bound, the damping following K); rest lengths
///     with margin for the tolerated shifts (CalcMarginChords on the mesh's signed distance,
///     the thumb's push kept within its limit); safe distances; contact threshold 5 σ of the
///     filtered noise of the hand's torque sensing (CalcFilteredNoise for joint torque sensors,
///     the estimate's own noise for an external-torque estimate,
///     SpringRequest::torque_sensing) and torque feedback k_τ 1.5 with sensors, 1 without.
/// With `auto`, finger forms are tried in FingerFormChoice::order; a form that gives no plan is
/// named in PlanResult::fallbacks and in the rationale ("5-finger form: no reachable grasp
/// (…); fell back to 3 fingers"). A requested form is planned with exactly its fingers or
/// gives a status (kObjectTooHeavy when its fingers cannot hold the weight within their joint
/// torque limits at any grasp the hand reaches: CalcJointLimitedHoldFactor).
/// Expected failures are PlanStatus values, never exceptions.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/enum_names.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"
#include "planner/approach.h"
#include "planner/arm_path.h"
#include "planner/geometry.h"
#include "planner/springs.h"

namespace vsg::planner {

/// Outcome of PlanGrasp.
enum class [[nodiscard]] PlanStatus{
    kSolved,            ///< PlanResult::plan holds a checked plan
    kNoReachableGrasp,  ///< no candidate passed reachability, collision and path checks
    kObjectTooLarge,    ///< the object is wider than the hand opens
    kObjectTooHeavy,    ///< the fingertips' joint torques cannot hold it where the hand reaches
    kInvalidMesh,       ///< the mesh fails validation (open, non-manifold, non-finite, …)
    kTimeout,           ///< PlanRequest::timeout_s passed before a grasp was found
    kNoArmPath,         ///< no collision-free arm transit from the requested start pose
    kDoesNotStand,      ///< falls over upright, no rest verified where it ends (rest_pose.h)
};
/// The names of PlanStatus in files, flags and messages (model/enum_names.h).
inline constexpr auto kPlanStatusNames = model::MakeEnumTable<PlanStatus>({
    {PlanStatus::kSolved, "solved"},
    {PlanStatus::kNoReachableGrasp, "no reachable grasp"},
    {PlanStatus::kObjectTooLarge, "object too large"},
    {PlanStatus::kObjectTooHeavy, "object too heavy"},
    {PlanStatus::kInvalidMesh, "invalid mesh"},
    {PlanStatus::kTimeout, "timeout"},
    {PlanStatus::kNoArmPath, "no arm path"},
    {PlanStatus::kDoesNotStand, "object does not stand"},
});

/// "solved", "no reachable grasp", "object too large", "object too heavy", "invalid mesh",
/// "timeout", "no arm path", "object does not stand".
std::string_view ToString(PlanStatus status);

/// Which fingers to use: auto or 2, 3, 5 (the thumb and the first 1, 2, 4 other fingers).
enum class FingerForm { kAuto, kTwo, kThree, kFive };
/// The names of FingerForm in files, flags and messages (model/enum_names.h).
inline constexpr auto kFingerFormNames = model::MakeEnumTable<FingerForm>({
    {FingerForm::kAuto, "auto"},
    {FingerForm::kTwo, "2"},
    {FingerForm::kThree, "3"},
    {FingerForm::kFive, "5"},
});

/// "auto", "2", "3", "5" and back. @throws std::invalid_argument naming the accepted values.
std::string_view ToString(FingerForm form);
FingerForm FingerFormFromString(std::string_view text);
/// The approach a request names: "auto" (nullopt: both sides, from above first), "top" or
/// "side" (model::kApproachNames). @throws std::invalid_argument naming the accepted values.
std::optional<model::Approach> ApproachRequestFromString(std::string_view text);

/// A fixed hand placement for the planner's search (for a caller that chooses it, e.g. the
/// simulator-in-the-loop optimiser of analysis/): each field set restricts the search to that
/// value, each field unset leaves the planner's own search of it. The placement is of the grasp
/// frame G (planner/plan.cc: z_G the arm's travel direction, x_G the fingers → thumb axis) at
/// the grasp centre c (the point the contacts are found around); W is the world frame (z up,
/// the table at z = 0, the object's centroid over W's origin). The chosen values are reported
/// in PlanResult::placement whether requested or searched.
struct PlacementRequest {
  /// Height of the grasp centre above the table [m] (z of c in W; > 0, finite). From above
  /// and from the side the contacts are found by horizontal rays at this height (the 5-finger
  /// ramps raise the later fingers from it); a pinch-line candidate is kept when its midpoint
  /// is within height_tolerance_m of it.
  std::optional<double> contact_height_m;
  /// The hand's pitch about y_G, relative to the approach [rad] (|pitch| ≤ π/2); the planner
  /// searches 0, ±20°, ±45° (about the centroid axis) and 5° steps within ±60° (pinch lines).
  std::optional<double> pitch_rad;
  /// Distance from the origin of the hand frame H back to the grasp centre along the approach
  /// direction z_G [m] (finite, |standoff| ≤ 0.5): (c − o_H) · z_G. From above it is the height
  /// of H's origin above the contact height. The workspace placements within
  /// standoff_tolerance_m of it are kept and moved onto it exactly before the IK.
  std::optional<double> standoff_m;
  /// Azimuth about +z of W [rad] (finite; any value, taken modulo 2π): from above of the
  /// fingers → thumb axis x_G, from the side of the approach direction z_G. The planner
  /// searches 30° steps (about the centroid axis); a pinch-line candidate is kept when its
  /// azimuth is within angle_tolerance_rad.
  std::optional<double> yaw_rad;
  double height_tolerance_m{0.003};  ///< (> 0, ≤ 0.05) [m]
  double angle_tolerance_rad{0.09};  ///< for yaw and pitch matches (> 0, ≤ π) [rad]
  /// (> 0, ≤ 0.05) [m]; the default is one workspace voxel (4 mm), the placements' grain.
  double standoff_tolerance_m{0.004};

  bool any() const { return contact_height_m || pitch_rad || standoff_m || yaw_rad; }
  /// @throws std::invalid_argument "PlanRequest: placement.FIELD = VALUE must be …".
  void Validate() const;
};

/// A hand placement as chosen (PlacementRequest's quantities, same frames and units).
struct HandPlacement {
  double contact_height_m{0.0};
  double pitch_rad{0.0};
  double standoff_m{0.0};
  double yaw_rad{0.0};  ///< in (−π, π]
};

/// What to plan; every field has a default.
struct PlanRequest {
  FingerForm fingers{FingerForm::kAuto};
  /// Where the hand comes from; unset: from above, then from the side.
  std::optional<model::Approach> approach;
  /// Coulomb friction μ for ε and the grip force; default the object's.
  std::optional<double> friction;
  /// Thumb–finger opening of the hand [m] for the finger-form check; 0: measured on the model
  /// (the largest gap between the thumb and index fingertip spheres over sampled joint angles).
  double max_opening_m{0.0};
  SpringRequest springs;
  ApproachConfig fingertip_paths;
  /// Fixed hand placement (unset fields: searched).
  PlacementRequest placement;
  /// IK residual allowed at the contacts [m] (> 0, ≤ 0.001).
  double ik_tolerance_m{1e-4};
  /// Preshape opening: each fingertip sphere starts this far from its touch point [m] (> 0,
  /// ≤ 0.1), along the contact normal, as far as the IK, the joint limits and the links allow
  /// (tilted towards the palm by 15, 30 or 50 deg only when the normal line is blocked
  /// earlier). The default 0.035 is the paper's: the hand opens 120 mm thumb–finger around the
  /// φ30 mm glue stick, about 35 mm per side, so position errors along the fingertips' planned
  /// paths are tolerated. The achieved value per finger is PlanResult::fingertip_clearance_m.
  double preshape_clearance_m{0.035};
  /// When the straight normal line (and its tilts) stops short of preshape_clearance_m, open
  /// the finger in joint space instead: Jacobian-transpose steps away from the contact, 0.03
  /// rad inside the joint limits, the fingertip within 60 deg of the outward normal and at
  /// most half its sphere radius below the contact height; the fingertip path then follows the
  /// opening reversed (PlanFingertipApproach's FingerJointPath: continuous by construction,
  /// no IK along it, ending exactly at the contact configuration), written at one point per
  /// kJointPathSpacing_m or closer. It opens the DLR/HIT II glue-stick grasp from 14 to 35 mm
  /// per fingertip (measured; the built-in DLR/HIT II plans' requests turn it on). Off by
  /// default: on, the YCB pipeline at zero error lifts 4 of 8 planned DLR/HIT II meshes (6
  /// along the normals) and 5 of 6 Allegro ones (6), measured in session 10.
  bool open_in_joint_space{false};
  /// Shortest acceptable back-off [m] (> 0, ≤ preshape_clearance_m).
  double min_back_off_m{0.008};
  /// Smallest distance between the links of two different fingers at the contacts and at the
  /// preshape [m] (≥ 0, finite); the object and table checks do not cover self-collision.
  double min_finger_clearance_m{0.003};
  /// The arm's straight approach to the grasp pose [m] (> 0) and its duration [s] (> 0).
  double arm_approach_distance_m{0.05};
  double arm_approach_duration_s{0.5};
  /// Plan the arm's transit (ArmMotion::transit, planner/arm_path.h) from arm_start_W to the
  /// approach start, the hand in its preshape.
  bool plan_arm_transit{true};
  /// Start of the transit: position of H's origin in W [m] (finite; unset: the approach start
  /// raised by transit_rise_m along +z of W, the arm coming down from above) and orientation
  /// of H in W (a unit quaternion; unset: the grasp orientation).
  std::optional<Eigen::Vector3d> arm_start_position_W_m;
  std::optional<Eigen::Quaterniond> arm_start_orientation_W;
  double transit_rise_m{0.2};  ///< > 0 [m]
  ArmTransitConfig arm_transit;
  /// Candidates that get the full reachability / collision / path check (≥ 1) per finger form
  /// and approach, for each of the two candidate sources (rays towards the centroid axis, the
  /// object's pinch lines; a candidate beyond the workspaces' reach is not counted), and how
  /// many feasible ones are compared by their cage tolerance before choosing (≥ 1).
  int max_checked_candidates{48};
  /// The same budget when `fingers` names one form (not auto) [≥ 1]: that form is then the
  /// only one tried, and its grasps may rank far down by ε (the 5-finger DLR/HIT II grasp of
  /// the spray bottle is about the 800th of 900 candidates). The larger of the two is used.
  int requested_form_checked_candidates{1000};
  int feasible_candidates_compared{3};
  /// Wall-clock budget [s] (> 0).
  double timeout_s{10.0};
  /// Identity written into the plan. An empty sha256 is replaced by the SHA-256 of the hand's
  /// source name and URDF-derived name (hand) or of the mesh's vertex and triangle bytes
  /// (object); the CLI passes the files' hashes. An empty name: the hand / object name.
  model::PlannedAsset hand_asset;
  model::PlannedAsset object_asset;
  /// Written to GraspPlan::planner_version.
  std::string planner_version{"vsgrasp planner 0.1"};

  /// @throws std::invalid_argument "PlanRequest: FIELD = VALUE must be …" at the first bad
  ///         field (also the nested SpringRequest and ApproachConfig).
  void Validate() const;
};

/// The finger-form decision and its reasons.
struct FingerFormChoice {
  /// Finger counts to try, preferred first (2, 3, 5 or fewer for a hand with fewer fingers).
  std::vector<int> order;
  double object_width_m{0.0};  ///< smallest width across the grasp at the grasp heights
  double hand_opening_m{0.0};  ///< PlanRequest::max_opening_m or measured
  double weight_N{0.0};
  /// A scalar estimate from the effort limits (the worst direction's at mid-range joints): it
  /// orders the forms, it refuses none (the weight is held to the joint torque limits at each
  /// grasp's contacts: CalcJointLimitedHoldFactor).
  double max_fingertip_force_N{0.0};
  bool too_large{false};
  /// Wider than the opening across its centre, but some part of it fits: grasped there (a
  /// mug's handle or rim, a bowl's rim) by the pinch lines of ObjectGeometry::FindGraspLines.
  bool part_grasp{false};
  /// Pinch lines found with a width up to the opening less both back-offs, and the narrowest.
  int pinch_lines{0};
  double narrowest_pinch_m{0.0};
  std::string reason;
};

/// Decides the finger form for `hand` and `object` (object width over the yaws and grasp
/// heights of `approach`, computed on `geometry`). A requested form (not kAuto) is the only one
/// in `order`, never replaced by another. The count μ · 2 (n − 1) · max_fingertip_force_N
/// against grip_safety_factor · weight_N orders the forms (those short of it last, the most
/// fingers first) and refuses none: PlanGrasp holds each reachable grasp to the joint torque
/// limits at its contacts (kObjectTooHeavy when every reachable one fails that).
/// @throws std::invalid_argument when the requested form needs more fingers than the hand has.
FingerFormChoice ChooseFingerForm(const model::Hand& hand, const model::Object& object,
                                  const ObjectGeometry& geometry, const PlanRequest& request);

/// A plan or the reason there is none, with what the planner measured.
struct PlanResult {
  PlanStatus status{PlanStatus::kNoReachableGrasp};
  /// One line: what was chosen, or why nothing was.
  std::string message;
  std::optional<model::GraspPlan> plan;
  FingerFormChoice finger_form;
  /// Of the chosen grasp (0 without a plan):
  model::Approach approach{model::Approach::kTop};
  double epsilon{0.0};                ///< also plan->quality.epsilon
  double ik_residual_m{0.0};          ///< largest fingertip residual at the contacts
  HandPlacement placement;            ///< where the hand was placed
  double cage_tolerance_m{0.0};       ///< smallest over the 8 directions
  double mean_cage_tolerance_m{0.0};  ///< mean over the 8 directions
  /// min(smallest fingertip back-off, cage_tolerance_m): the tolerance the ranking predicts
  double predicted_tolerance_m{0.0};
  double preshape_opening_m{0.0};         ///< smallest thumb–finger distance, preshape
  double preshape_hand_clearance_m{0.0};  ///< hand to object / table, preshape (FCL)
  /// Per plan finger: how far its fingertip sphere starts from its touch point [m] (the
  /// achieved PlanRequest::preshape_clearance_m), the tilt of that line from the contact
  /// normal towards the palm [deg] (−1: no straight line, the finger opened in joint space
  /// along its Jacobian-transpose direction), and what stopped it short ("" when it reached the
  /// request).
  std::vector<double> fingertip_clearance_m;
  std::vector<double> fingertip_clearance_tilt_deg;
  std::vector<std::string> fingertip_clearance_limit;
  double finger_clearance_m{0.0};  ///< smallest finger–finger distance, contacts and preshape
  /// The finger forms tried before the chosen one, and why each gave no plan ("5-finger form:
  /// no reachable grasp (…)"); empty when the first form was planned.
  std::vector<std::string> fallbacks;
  bool straight_fingertip_paths{false};     ///< else OMPL's
  bool straight_arm_transit{false};         ///< else OMPL's (when a transit was planned)
  double arm_transit_clearance_m{0.0};      ///< smallest hand distance along the transit
  std::string arm_transit_message;          ///< how the transit was found, or why not
  std::vector<double> effective_mass_kg;    ///< per thumb spring, along it
  std::vector<double> thumb_damping_ratio;  ///< the ratio the chosen damping amounts to
  double grip_force_N{0.0};  ///< per thumb spring at e = 0, at least min_grip_force_N [N]
  model::HandVector q_contact;  ///< configuration at the contacts
  /// The joint path of the fingertip approach (all coordinates), preshape (as written, within
  /// the joint limits) → q_contact: one continuous motion, no coordinate of two consecutive
  /// configurations more than fingertip_paths.max_joint_jump_rad apart (planner/approach.h);
  /// the plan's fingertip paths are its forward kinematics. Empty when no grasp was chosen.
  std::vector<model::HandVector> approach_q_path;
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< object on the table
  /// Per grasp form tried without a plan (finger count x approach): the rule that failed,
  /// e.g. "3-finger top: 40 candidates (12 about the axis, 28 from pinch lines), 40 checked,
  /// 0 feasible; most often: the IK does not reach every touch point (31 x), e.g. IK miss
  /// 4.2 mm for the thumb at yaw 30 deg, …" or "2-finger side: no candidates: …".
  std::vector<std::string> form_rejections;
  /// Why checked candidates were rejected, with counts, most frequent first.
  std::vector<std::pair<std::string, int>> rejections;
  int candidates_generated{0};
  int candidates_checked{0};
  int collision_samples{0};
  double elapsed_s{0.0};  ///< wall-clock time [s]
  double cpu_s{0.0};      ///< CPU time of the calling thread [s] (the budget is on one core)
};

/// Plans a precision grasp of `object` with `hand` (see the file comment).
/// @throws std::invalid_argument only for an invalid request (bad field, a finger form the hand
///         does not have); every planning failure is a PlanStatus.
PlanResult PlanGrasp(const model::Hand& hand, const model::Object& object,
                     const PlanRequest& request = {});

}  // namespace vsg::planner
