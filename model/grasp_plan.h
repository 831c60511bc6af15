#pragma once
/// @file
/// GraspPlan: the contract between planning and execution (DESIGN.md "Data flow").
///
/// Frames: H is the hand base (palm root link) frame; W is the world frame, z up, the table
/// top at z = 0; O is the object frame (the mesh's own frame). Units SI throughout.
/// The JSON form is versioned by the `schema` field (kGraspPlanSchema); parsing is strict:
/// unknown fields, duplicate fields, missing fields, wrong types and non-finite numbers are
/// errors that name the field by its JSON path (e.g. `fingers[2].approach_path[0].t_s`).
/// docs/grasp-plan.md documents every field of the JSON form with its unit and rule.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/enum_names.h"
#include "model/types.h"

namespace vsg::model {

/// Schema identifier of the current version, which adds `object.path` (a mesh found relative to
/// the plan file), `object.mass_kg`, `object.friction` and `hand.traits_sha256`. ToJson writes
/// the lowest version that holds the plan: kGraspPlanSchemaV1 when it records none of the four,
/// so a version-1 plan reads back and writes out byte for byte.
inline constexpr std::string_view kGraspPlanSchema = "vsgrasp.grasp_plan/2";
/// The first version, still read and written (for plans without `object.path`).
inline constexpr std::string_view kGraspPlanSchemaV1 = "vsgrasp.grasp_plan/1";

/// Tolerance on the norm of unit vectors and quaternions: |‖v‖ − 1| ≤ this.
inline constexpr double kGraspPlanUnitTolerance = 1e-6;

/// Where the hand comes from: from above (the palm travelling down) or from the side.
enum class Approach : std::uint8_t { kTop, kSide };
/// The names in a plan file and on the command line ("top", "side").
inline constexpr auto kApproachNames =
    MakeEnumTable<Approach>({{Approach::kTop, "top"}, {Approach::kSide, "side"}});
inline std::string_view ToString(Approach approach) { return kApproachNames.Name(approach); }
/// @throws std::invalid_argument naming the accepted values.
Approach ApproachFromString(std::string_view text);

/// A file the plan was made for, by name and content hash.
struct PlannedAsset {
  std::string name;    ///< catalogue name ("dlr-hit-ii") or file name
  std::string sha256;  ///< lowercase hex SHA-256 of the URDF / mesh bytes (64 characters)
  /// Objects only (schema version 2, optional): the mesh file relative to the folder of the
  /// plan file, '/'-separated (an absolute path is allowed). Empty: none (a built-in object,
  /// or a version-1 plan, which names its mesh by `name` only). datasets::LoadPlanObject
  /// resolves it and checks `sha256`.
  std::string path{};
  /// Objects only (schema version 2, optional): the object's mass [kg] and Coulomb friction
  /// the plan was made for, so that simulating the plan uses the same object. Unset: the mass
  /// and friction the object loader gives (a built-in's own; for a mesh file its published
  /// mass, else density × volume, datasets::LoadObject). Both finite and > 0 when set.
  std::optional<double> mass_kg{};
  std::optional<double> friction{};
  /// Hands only (schema version 2, optional): HandTraitsSha256 of the traits the plan was made
  /// with (its thumb, torque sensing and noise, bus), 64 lowercase hex characters. Empty: not
  /// recorded (a version-1 plan, or one written before session 19), and not checked.
  std::string traits_sha256{};
};

/// A timed waypoint of a fingertip sphere centre in H.
struct PathPoint {
  double t_s{0.0};                                 ///< time since the approach start [s]
  Eigen::Vector3d p_H_m{Eigen::Vector3d::Zero()};  ///< position in H [m]
};

/// One participating finger.
struct PlannedFinger {
  std::string name;  ///< a finger of the hand (thumb first in GraspPlan::fingers)
  /// Planned contact point on the object surface, in H [m].
  Eigen::Vector3d contact_point_H_m{Eigen::Vector3d::Zero()};
  /// Inward surface normal at the contact (unit, pointing into the object), in H.
  Eigen::Vector3d contact_normal_H{Eigen::Vector3d::UnitX()};
  /// Fingertip-sphere-centre path from the preshape to the planned contact; times strictly
  /// increasing, first at t = 0 (the preshape), last where the sphere touches the contact.
  std::vector<PathPoint> approach_path;
};

/// Thumb → finger spring (paper eq. 2–4).
struct ThumbSpring {
  std::string finger;               ///< the non-thumb end
  double rest_length_m{0.05};       ///< l_0
  double stiffness_N_per_m{220.0};  ///< K_1i
  double damping_N_s_per_m{100.0};  ///< D_1i along the spring
  /// Engagement of the spring when phase 4 starts [m/s], ≥ 0 (JSON: optional, written only
  /// when > 0). 0: the paper's law as written, the rest length is l_0 from the first instant.
  /// > 0: the rest length starts at the thumb–finger distance of that instant (no force step)
  /// and moves to l_0 at this speed, so the free fingers close at about this speed and the
  /// finger in contact is not yanked (see executor::SpringConfig::engage_speed_m_per_s).
  double engage_speed_m_per_s{0.0};
};

/// Collision-avoidance spring between adjacent non-thumb fingers (paper eq. 8–10).
/// collision_springs[j] joins fingers[j + 1] (finger_a) and fingers[j + 2] (finger_b).
struct CollisionSpring {
  std::string finger_a;
  std::string finger_b;
  double safe_distance_m{0.03};     ///< l_safe
  double stiffness_N_per_m{160.0};  ///< K_ic
  double damping_N_s_per_m{80.0};   ///< D_ic
};

/// Contact detection on the external joint torque (paper phase 2).
struct ContactDetection {
  double threshold_N_m{0.05};      ///< |filtered τ_ext| above this on any joint of the finger
  double filter_cutoff_Hz{100.0};  ///< first-order low-pass on τ_ext
  double min_duration_s{0.002};    ///< the threshold must be exceeded this long
};

/// Cartesian impedance of the approach phase (phase 1).
struct ApproachImpedance {
  double stiffness_N_per_m{300.0};  ///< K_c, isotropic
  double damping_N_s_per_m{6.0};    ///< D_c, isotropic
};

/// Torque feedback, eq. 11: τ_m = K_τ (τ_adam + τ_col) + (I − K_τ) τ_s.
struct TorqueFeedback {
  double k_tau{1.0};  ///< k_τ ≥ 1 on every joint; 1 disables the feedback
};

/// When the grasp counts as complete (phase 5).
struct Completion {
  double rest_speed_m_per_s{0.01};  ///< every fingertip slower than this ...
  double hold_time_s{0.2};          ///< ... for this long, with every finger in contact
};

/// The hand carried by the arm: pose at the grasp and the approach / lift motion in W.
/// One pose of the palm on the arm's transit from its start pose to the start of the approach
/// (ArmMotion::transit). Position and quaternion are kept as written, so a plan file reads back
/// and writes out byte for byte.
struct ArmWaypoint {
  double t_s{0.0};                                   ///< from the transit start [s]
  Eigen::Vector3d p_WH_m{Eigen::Vector3d::Zero()};   ///< origin of H in W [m]
  std::array<double, 4> q_WH_wxyz{1.0, 0.0, 0.0, 0.0};  ///< H's orientation in W, unit [w, x, y, z]
  /// The pose (the quaternion normalised).
  Eigen::Isometry3d X_WH() const;
};

struct ArmMotion {
  /// Pose of H in W at the end of the approach (the grasp pose).
  Eigen::Isometry3d X_WH_grasp{Eigen::Isometry3d::Identity()};
  /// Unit direction in W the palm travels along during the arm approach (e.g. (0,0,-1) from
  /// above); the palm starts `approach_distance_m` back along it.
  Eigen::Vector3d approach_direction_W{0.0, 0.0, -1.0};
  double approach_distance_m{0.05};  ///< ≥ 0 [m]
  double approach_duration_s{0.5};   ///< > 0 [s]
  double lift_height_m{0.05};        ///< > 0 [m], along +z of W
  double lift_duration_s{0.5};       ///< > 0 [s]
  double hold_duration_s{1.0};       ///< > 0 [s], holding after the lift
  /// Optional collision-free transit of the palm (the hand in its preshape) from the arm's
  /// start pose to the approach start, X_WH_grasp moved approach_distance_m back along
  /// approach_direction_W: for the arm's own controller, which interpolates linearly in
  /// position and by slerp in orientation between waypoints. Empty: none planned. When given:
  /// at least 2 waypoints, t_s from 0 strictly increasing, the last one at the approach start
  /// (within 1e-6 m and 1e-6 rad). The simulation starts at the approach start.
  std::vector<ArmWaypoint> transit;
};

/// Predicted grasp quality of the planned contacts.
struct PredictedQuality {
  double epsilon{0.0};  ///< Ferrari–Canny ε, L1 grasp wrench space (≥ 0)
  double volume{0.0};   ///< hull volume (≥ 0)
  bool force_closure{false};
  std::string
      convention;  ///< e.g. "L1 GWS, 8-edge pyramids, mu=0.5, torque/rho, rho=max radius 0.051 m"
};

/// The quaternions [w, x, y, z] GraspPlanFromJson read for the plan's two poses. A rotation
/// matrix does not determine the double-precision quaternion it came from, so ToJson writes
/// these digits back as long as the pose's rotation is still exactly the one they produce;
/// once code changes the rotation, ToJson writes the quaternion of the new rotation. Planners
/// and other code building plans can ignore this; it is not validated.
struct QuaternionsAsRead {
  std::array<double, 4> X_HO_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 4> X_WH_grasp_wxyz{1.0, 0.0, 0.0, 0.0};
};

/// A complete precision-grasp plan.
struct GraspPlan {
  std::string planner_version;
  PlannedAsset hand;
  PlannedAsset object;
  /// Object pose in H that the plan assumes (at the grasp pose of the arm).
  Eigen::Isometry3d X_HO{Eigen::Isometry3d::Identity()};
  /// Where the hand comes from (informative; the motion is ArmMotion); "top" / "side" in JSON.
  Approach approach{Approach::kTop};
  ArmMotion arm;
  /// Participating fingers, thumb first.
  std::vector<PlannedFinger> fingers;
  /// Preshape: every actuated joint of the hand by name [rad] / [m], in the order given.
  std::vector<std::pair<std::string, double>> preshape;
  std::vector<ThumbSpring> thumb_springs;          ///< n − 1 springs, one per non-thumb finger
  std::vector<CollisionSpring> collision_springs;  ///< n − 2 springs, see CollisionSpring
  ContactDetection contact_detection;
  ApproachImpedance impedance;
  TorqueFeedback torque_feedback;
  Completion completion;
  PredictedQuality quality;
  /// Free-text explanation of the planner's choices (finger form, springs).
  std::string rationale;
  /// Set by GraspPlanFromJson, used by ToJson (see QuaternionsAsRead).
  QuaternionsAsRead quaternions_as_read;
};

/// Serialises a valid plan to the JSON form (pretty-printed, 2-space indent, fields in the
/// documented order, numbers in the shortest form that reads back to the same double).
/// Rotations are written as unit quaternions with w ≥ 0 (w = 0: first non-zero component
/// positive), or as the digits they were read from (QuaternionsAsRead). So
/// GraspPlanFromJson(ToJson(p)) equals p field by field (rotation matrices to within a few
/// 1e-15), and ToJson of that is byte-identical to ToJson(p).
/// @throws std::invalid_argument "plan '<in memory>': FIELD: RULE" if ValidateGraspPlan fails.
std::string ToJson(const GraspPlan& plan);

/// Parses and validates the JSON form (then calls ValidateGraspPlan). `source` names the
/// document in messages (usually the file name).
/// @throws std::invalid_argument "plan 'SOURCE': FIELD: RULE" on any schema violation, and
///         "plan 'SOURCE': line L, column C: malformed JSON: …" on a syntax error.
GraspPlan GraspPlanFromJson(std::string_view json, std::string_view source);

/// Checks the plan's internal consistency: 2…kMaxFingers fingers, thumb first, unique names,
/// n − 1 thumb springs naming each non-thumb finger once, n − 2 collision springs between
/// consecutive non-thumb fingers, positive stiffness, non-negative damping, paths starting at
/// t = 0 with strictly increasing times, unit normals, k_tau ≥ 1, finite numbers, … (the full
/// list is in docs/grasp-plan.md). It does not compare the plan with a hand or object model.
/// @throws std::invalid_argument "plan 'SOURCE': FIELD: RULE" at the first violation.
void ValidateGraspPlan(const GraspPlan& plan, std::string_view source);

}  // namespace vsg::model
