#pragma once
/// @file
/// ExecutorConfig: everything the grasp executor needs, with names resolved to indices, built
/// from a GraspPlan and a Hand (BuildExecutorConfig) and checked in one place
/// (ValidateExecutorConfig). Building and validating are not real-time safe; the executor
/// copies the config at construction.

#include <optional>
#include <string_view>
#include <vector>

#include "model/enum_names.h"
#include "executor/hand_interface.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/types.h"

namespace vsg::executor {

/// Which controller runs after the first contact.
enum class Strategy : std::uint8_t {
  /// The paper's adaptive compliant grasp: reactive control of the first finger in contact and
  /// the virtual-spring frame for all fingers (phases 1–5).
  kAdaptive,
  /// The non-adaptive baseline (DESIGN.md): every finger keeps following its planned path to
  /// the planned contact point (and the overshoot beyond it); contact detection only declares
  /// completion.
  kNonAdaptive,
};
/// The names of Strategy in files, flags and messages (model/enum_names.h).
inline constexpr auto kStrategyNames = model::MakeEnumTable<Strategy>({
    {Strategy::kAdaptive, "adaptive"},
    {Strategy::kNonAdaptive, "non_adaptive"},
});

/// Returns "adaptive" or "non_adaptive".
std::string_view ToString(Strategy strategy);
/// Parses "adaptive" / "non_adaptive". @throws std::invalid_argument naming the accepted values.
Strategy StrategyFromString(std::string_view text);

/// One participating finger.
struct FingerConfig {
  int finger{-1};  ///< index into Hand::fingers()
  /// Fingertip-sphere-centre path in H; times strictly increasing from 0 (the approach start).
  std::vector<model::PathPoint> approach_path;
  /// Unit inward surface normal at the planned contact, in H (direction of the overshoot).
  Eigen::Vector3d contact_normal_H{Eigen::Vector3d::UnitX()};
};

/// One virtual spring between two fingertip sphere centres a and b.
/// Thumb springs (eq. 2–4): a is the thumb, b finger i; two-sided, rest length l_0.
/// Collision springs (eq. 8–10): a, b adjacent non-thumb fingers; one-sided, acts only while
/// ‖x_a − x_b‖ ≤ l_safe (= length_m).
struct SpringConfig {
  int finger_a{-1};                 ///< index into Hand::fingers()
  int finger_b{-1};                 ///< index into Hand::fingers()
  double length_m{0.05};            ///< l_0 (thumb spring) or l_safe (collision spring) [m]
  double stiffness_N_per_m{220.0};  ///< K along the spring
  /// D along the spring (used when damping_ratio is unset). The default is the paper's value;
  /// it is a damping ratio near 17 for the ≈ 0.04 kg the simulated DLR/HIT II fingertips show
  /// along a spring (link and reflected rotor inertia, k_τ = 1.5) and, fed back on the link
  /// velocity through the flexible drives at 1 kHz, it is unstable there (measured: 10 N·s/m
  /// stable, 20 N·s/m not, on the 3-finger glue-stick grasp: the thumb's damping force then
  /// alternated by ±140–270 N within 10 ms and tipped the object). The planner's plans use
  /// 5 N·s/m (planner::SpringRequest). The thumb gets the damping of all n − 1 springs.
  double damping_N_s_per_m{100.0};
  /// When set, the executor replaces damping_N_s_per_m at construction by
  /// D = 2 ζ √(K m_eff), m_eff the effective mass along the spring at the preshape
  /// (see GraspExecutor and virtual_springs.h for how this relates to double diagonalisation).
  std::optional<double> damping_ratio;
  /// Thumb springs only: how the spring engages when phase 4 starts [m/s], ≥ 0.
  /// 0 is the paper's law as written: the rest length is l_0 from the first instant, so a
  /// spring stretched by s from the preshape pulls with K s at once (about 15 N for the 70 mm
  /// a 120 mm preshape opening leaves around a φ30 mm object at 220 N/m).
  /// > 0 engages it without a force step (bumpless transfer): the rest length starts at the
  /// thumb–finger distance at the first contact (never below l_0) and moves to l_0 at this
  /// speed, so the free finger closes at about this speed and the finger in contact feels
  /// only the small lag force instead of being yanked. The final law (rest length l_0) is the
  /// paper's. Collision springs ignore it.
  double engage_speed_m_per_s{0.0};
};

/// Contact detection on the external joint torque (paper phase 2).
struct ContactDetectionConfig {
  /// |filtered τ_ext| threshold per coordinate [N·m] (hand.num_coordinates() entries; only the
  /// participating fingers' entries are used). A finger is in contact when any of its joints
  /// exceeds its threshold continuously for min_duration_s.
  HandVector threshold_N_m;
  double filter_cutoff_Hz{100.0};  ///< first-order low-pass (the observer bandwidth) [Hz]
  double min_duration_s{0.002};    ///< [s], ≥ 0
  /// The current contact state (ContactDetector::touching, what caging and completion use)
  /// ends when every joint of the finger stays below release_fraction × its threshold for
  /// release_duration_s without interruption: a hysteresis band, so that noise on a light
  /// contact does not flicker it. 0.5 puts the release 2.5 σ of the filtered noise under a
  /// 5 σ threshold, and 20 ms is six time constants of the 50 Hz filter (3.2 ms): a contact
  /// force that really fell away is seen within 20–25 ms, a noise dip never lasts that long.
  /// In (0, 1] and ≥ 0 [s].
  double release_fraction{0.5};
  double release_duration_s{0.020};
  /// A joint at its mechanical stop feels the stop's torque as external, like a contact: the
  /// stop acts on the link, not through the drive or the torque sensor. So a coordinate whose
  /// position is within this band of a limit does not count towards detection (onset or
  /// touching) while its estimate has the sign the stop pushes with (positive at the lower
  /// limit, negative at the upper); the finger's other joints still sense a fingertip force.
  /// Measured (the built-in 3-finger glue-stick plan, DLR/HIT II, stick 30 mm towards the
  /// fingers, seed 1): the thumb, drawn in by the springs, struck its distal joint's lower stop
  /// 1.2 mm short of the stick; the estimate there rose to 0.054 N·m (6 x the 0.0092 N·m
  /// threshold) within 10 ms and the thumb was declared in contact at 0 N, so the grasp caged
  /// and lifted without it. The joint rebounded 6.8 mrad off the stop within the 10 ms the
  /// filtered estimate took to fall back under the threshold: the band is 10 mrad. ≥ 0 [rad]
  /// (metres for a prismatic joint); 0 counts every estimate.
  double stop_band_rad{0.010};
};

/// Feed-forward compensation of the drive friction (the paper's §4 "friction compensation"),
/// per coordinate, added to the motor command after eq. 11:
///   τ_f = b q̇ + τ_c tanh(q̇ / ω_c),
/// the drive model the hand's data give (URDF <dynamics damping friction>): a drive that
/// loses exactly this to friction then delivers the commanded torque to the link. Zero
/// entries (the default) compensate nothing.
struct DriveFrictionCompensation {
  HandVector viscous_N_m_s_per_rad;  ///< b per coordinate (empty = none), ≥ 0
  HandVector coulomb_N_m;            ///< τ_c per coordinate (empty = none), ≥ 0
  /// ω_c of the tanh that smooths the Coulomb term at rest [rad/s], > 0.
  double coulomb_velocity_rad_per_s{0.1};
};

/// Joint-space gains of the parts of the law that are not in the plan.
struct JointGains {
  /// Joint damping on every coordinate in every phase [N·m·s/rad]: damps the finger null space
  /// (a 4-joint finger has one joint more than the 3-D fingertip task). ≥ 0.
  double damping_N_m_s_per_rad{0.002};
  /// Fingers not in the grasp hold the preshape with this joint impedance. > 0 and ≥ 0.
  double idle_stiffness_N_m_per_rad{0.5};
  double idle_damping_N_m_s_per_rad{0.01};
  /// The first finger in contact (phase 3, q_d = q(t_c), k_p = 0) gets this joint damping. ≥ 0.
  double reactive_damping_N_m_s_per_rad{0.01};
  /// Null-space posture stiffness [N·m/rad], both controllers alike: from the cycle a grasping
  /// finger is declared in contact, τ += k_ns P_c (q_c − q) with q_c its coordinates then and
  /// P_c = I − J⁺J, taken at q_c and held fixed (so τ is the gradient of a potential), the
  /// projector onto the motions that leave its fingertip sphere centre where it is (J the
  /// centre's 3 × m Jacobian; only fingers with m > 3 have such motions, e.g. the Allegro's
  /// 4-joint fingers). At q_c it puts no force on the fingertip; it resists the
  /// fingertip's roll about its centre, which the contact's friction moment drives and which
  /// only the joint damping resisted before (measured, docs/lift-drops.md: the YCB banana
  /// rolled off the Allegro's thumb and middle finger, their last joints turning 0.3–0.6 rad
  /// while the fingertip centres stayed within 0.5 mm). Default: the joint stiffness the idle
  /// fingers hold their preshape with (0.5 N·m/rad); at it the friction moment μ f_n r of a
  /// 3.4 N grip on a 14 mm fingertip sphere, 0.024 N·m, turns the fingertip by 0.05 rad. ≥ 0;
  /// 0 leaves the null space to the joint damping alone.
  double null_space_stiffness_N_m_per_rad{0.5};
};

/// Safety limits inside the controller.
struct SafetyConfig {
  /// A joint further than this outside [lower, upper] of the hand model latches a fault [rad].
  double joint_limit_margin_rad{0.05};
  /// Commanded torques are clamped to this fraction of the model's effort limit, in (0, 1].
  double effort_limit_fraction{1.0};
};

/// Everything the executor needs. Field names follow GraspPlan where they come from it.
struct ExecutorConfig {
  Strategy strategy{Strategy::kAdaptive};
  /// The kind of torque the hand back end reports (HandInterface::torque_kind()); not kNone
  /// (contact detection needs a torque signal). Every
  /// HandState passed to Update must carry this kind.
  TorqueSensing torque_kind{TorqueSensing::kJointTorqueSensor};
  /// Participating fingers, thumb first (n ≥ 2).
  std::vector<FingerConfig> fingers;
  /// n − 1 springs thumb → finger i (finger_a = the thumb), one per non-thumb finger.
  std::vector<SpringConfig> thumb_springs;
  /// n − 2 springs between non-thumb participating fingers that are adjacent in the hand's
  /// finger order.
  std::vector<SpringConfig> collision_springs;
  /// Preshape, every coordinate [rad]; the idle fingers hold it.
  HandVector q_preshape;
  /// Cartesian impedance of the approach (phase 1), isotropic.
  model::ApproachImpedance impedance;
  /// eq. 11 gain k_τ ≥ 1 per coordinate (hand.num_coordinates() entries); all 1 disables the
  /// torque feedback. Must be all 1 for TorqueSensing::kExternalEstimate.
  HandVector k_tau;
  ContactDetectionConfig contact_detection;
  /// Drive-friction feed-forward; BuildExecutorConfig takes it from the hand's joints
  /// (model::Joint::damping, friction: the URDF's <dynamics>).
  DriveFrictionCompensation drive_friction;
  model::Completion completion;
  JointGains joint_gains;
  SafetyConfig safety;
  /// The approach path is extended past its last point by this distance along the contact
  /// normal, reached overshoot_duration_s after the path ends, for both strategies (so the
  /// approach phase is identical and the baseline really pushes into where the object was
  /// expected). ≥ 0. BuildExecutorConfig sets it to the thumb springs' mean force at the
  /// planned contacts over K_c, so that the baseline squeezes as hard as the springs (300 N/m
  /// × 7.3 mm = 2.2 N for a 10 mm squeeze at 220 N/m; the fixed 10 mm before gave it 3 N).
  double overshoot_m{0.01};
  double overshoot_duration_s{0.1};  ///< > 0 when overshoot_m > 0
  /// Gravity compensation g(θ) in every phase (eq. 1, 5).
  bool gravity_compensation{true};
  /// Adaptive strategy, from the first contact on: every participating fingertip (the first
  /// one in contact only once every finger touches) keeps following the vertical component
  /// (along −g, from HandState::g_H) of its planned path
  /// with the approach impedance, and the centroid hold of a caged grasp acts only across it.
  /// The object's position error lies in the table plane, so the springs adapt the grasp in
  /// that plane, while the contact heights stay the planned ones: a finger that touched early
  /// on a path rising from below slides up to its planned height as the baseline's does,
  /// instead of the thumb springs pulling along a tilted line (which tilts the object and
  /// slips the contacts). Off, or g_H = 0: the paper's law as written (springs only) and a
  /// full 3-D centroid hold.
  bool keep_planned_height{true};
  /// With keep_planned_height, the first finger in contact gets its vertical target once the
  /// grasp is caged: it starts at the height the fingertip has then (no force step) and moves
  /// to the planned height at this speed [m/s] (> 0). 0.05 is the thumb springs' engagement
  /// speed of the built-in plans: the target's change per 1 ms cycle adds K_c v Δt = 0.015 N at
  /// 300 N/m, a quasi-static slide along the object instead of the K_c Δz ≈ 8–9 N jump of a
  /// target set to the planned height at once (issue 16), and 25–30 mm take 0.5–0.6 s.
  double first_finger_height_speed_m_per_s{0.05};
  /// Adaptive strategy, from caging on (every participating finger touching at once): hold
  /// the fingertip configuration's shape in the coordinates nothing else in the law defines,
  /// with the approach impedance K_c, D_c. Stacking the n fingertip positions into X (3n), the
  /// springs set the n − 1 thumb–finger distances (and the active collision springs theirs),
  /// the planned heights the n vertical positions and the centroid hold the translation; what
  /// is left (for 3 fingers: the triangle's rotation about the vertical and the change of the
  /// index–middle distance, for 2 fingers the rotation of the thumb–finger line) had no
  /// stiffness at all, so a caged grasp turned and deformed under any tangential load: a
  /// finger pulled by its spring slid around a curved object until the spring relaxed, and the
  /// arm's acceleration in the lift turned the fingertip triangle about the vertical until a
  /// finger lost the object (measured: vsgrasp plans of a φ50 mm ball and a φ45 mm can on
  /// the DLR/HIT II). With P the orthogonal projector onto the complement of those directions
  /// at the caging configuration (fixed from then on), the hold is the potential
  /// V_shape = ½ K_c ‖P (X − X_c)‖² and the damping −D_c P Ẋ: passive, and it leaves the
  /// squeeze, the heights and the centroid to their own terms. It is the object-level part of
  /// a grasp impedance (the "virtual object frame" held by an impedance in the intrinsically
  /// passive controller of Wimböck, Ott and Hirzinger, DLR, whose springs between the
  /// fingertips are the paper's §3 frame); the paper leaves the law after phase 4 open. Off:
  /// the law before this hold (springs, heights and centroid only).
  bool hold_grasp_shape{true};
  /// Adaptive strategy, thumb springs with engage_speed_m_per_s > 0 whose planned chord d_p
  /// (the distance between the thumb's and the finger's planned contacts, the approach paths'
  /// last points) exceeds l_0: the spring keeps the squeeze it was designed for,
  /// K (d_p − l_0), at whatever chord the grasp closes on. Its rest length moves at the
  /// engage speed towards min(l_0, max(l_min, l − (d_p − l_0))), l the current thumb–finger
  /// distance and l_min the sum of the two fingertip sphere radii (the tips touching), so
  ///  - at the planned chord it is l_0, the paper's law;
  ///  - at a longer chord it stays l_0 (more squeeze, as without this);
  ///  - at a shorter chord, which a displaced object gives, it shortens, and a finger the
  ///    springs have drawn in but that has not reached the object keeps closing, as the
  ///    paper's phase 5 has it ("the remaining fingers would then move in until every finger
  ///    makes contact with the object").
  /// Measured on the planner's 3-finger glue-stick plan (DLR/HIT II, stick 25 mm towards the
  /// fingers, seed 1) before this: the index and middle touched first and pushed the stick
  /// 11 mm back; the thumb, drawn in, stopped where the thumb–index spring was at 35.8 mm
  /// against its 34.6 mm rest length (0.26–0.30 N, within the thumb's drive friction), about
  /// 1 mm short of the stick, and the stick was lifted between the index and the middle with
  /// the thumb at 0 N. The baseline's squeeze is its approach impedance times the overshoot,
  /// sized to the same planned force, so both controllers grip with the planned force. The rest
  /// length changes at the engage speed only (no force step).
  /// The latch: from the first cycle a held spring pulls with its planned squeeze (l − rest ≥
  /// d_p − l_0, the thumb pressing the object), every held spring's target is min(l_0, its rest
  /// length then), so a chord that shortens later (a finger sliding round the object, or one
  /// whose line passes beside it closing onto the thumb) draws nothing further in.
  /// Off: the rest length stays l_0 after the engagement.
  bool hold_planned_squeeze{true};
};

/// Builds the config for `hand` from `plan`: resolves finger and joint names to indices, copies
/// springs, thresholds (one per coordinate), gains and the preshape, then validates the result
/// with ValidateExecutorConfig. Fields the plan does not carry keep their defaults; change them
/// on the result and construct the executor, which validates again.
/// `source` names the plan in messages.
/// @throws std::invalid_argument "plan 'SOURCE': FIELD: RULE" naming the plan field (e.g.
///   `fingers[2].name`, `preshape[4]`) or the config field for value rules.
/// @note not real-time safe
ExecutorConfig BuildExecutorConfig(const model::GraspPlan& plan, const model::Hand& hand,
                                   Strategy strategy = Strategy::kAdaptive,
                                   TorqueSensing torque_kind = TorqueSensing::kJointTorqueSensor,
                                   std::string_view source = "plan");

/// Checks every rule of ExecutorConfig against `hand`: indices in range, thumb first, finger
/// and spring topology (n − 1 thumb springs, n − 2 collision springs between adjacent fingers),
/// finite and positive gains, path times, vector sizes, k_τ ≥ 1 (= 1 for an external-torque
/// estimate), preshape within the joint limits.
/// @throws std::invalid_argument "executor config: FIELD: RULE (got VALUE)".
/// @note not real-time safe
void ValidateExecutorConfig(const ExecutorConfig& config, const model::Hand& hand);

}  // namespace vsg::executor
