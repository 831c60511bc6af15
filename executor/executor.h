#pragma once
/// @file
/// GraspExecutor: the virtual-spring adaptive compliant grasp controller of Chen, Ott and Lii
/// (paper §2–3, eq. 1–11) and the non-adaptive baseline, behind one interface.
///
/// Phases (hand): kApproach → (first contact) kAdaptive → (all in contact, tips at rest for
/// the hold time) kGraspComplete → (RequestLift) kLift. The baseline skips kAdaptive.
/// Any fault → kFault, latched, zero torque from then on.
/// A finger out of reach: a participating finger other than the thumb that is not touching and
/// whose fingertip has been at rest (Completion::rest_speed_m_per_s) for the completion hold
/// time has reached its law's equilibrium short of the object and will go no further: caging
/// and completion count it as done as long as the thumb and another finger touch. Measured on
/// the built-in 3-finger glue-stick plan, both with the thumb and the middle holding the stick:
///  - stick 20 mm towards the thumb and 10 mm towards the middle: the index, drawn by its
///    spring, stopped at its abduction stop 13 mm from the stick;
///  - stick 10 mm towards the thumb and 15 mm towards the middle: the index came to rest
///    relaxed at its spring's rest length l_0 from the thumb (the holds latched when the thumb
///    pressed with the middle), the stick beside the thumb–index line;
/// in both the grasp never completed and the arm lifted at the grasp timeout with the fingers
/// still in the adaptive phase (dropped). The thumb always has to touch: a thumb that slid off
/// holds up the grasp as before. Both controllers.
///
/// The law, per cycle, in actuated coordinates (coupling folded in by the model):
///  - approach (phase 1), each participating finger on its planned path x_d(t) (piecewise
///    linear in time, held at its end, extended by the overshoot):
///      τ_i = J_iᵀ (K_c (x_d − x_i) − D_c ẋ_i)
///  - reactive compliant control (phase 3), the first finger in contact, from t_c on:
///      joint impedance with q_d = q(t_c), k_p = 0: τ_i = k_p (q_d − q_i) − d_r q̇_i
///  - adaptive grasp (phase 4), from the first contact on, every participating finger:
///      τ_frame = −∂V/∂θ − D(θ) θ̇, V = Σ V_1i + Σ V_ic (eq. 2–10, virtual_springs.h)
///    (the first finger gets the frame torque on top of its reactive law: it is one end of
///    the springs, which is what squeezes the object between it and the others). With
///    SpringConfig::engage_speed_m_per_s > 0 a thumb spring's rest length starts at the
///    distance of the first contact and moves to l_0 at that speed (no force step).
///  - squeeze hold (adaptive, ExecutorConfig::hold_planned_squeeze, engaging springs): a
///    spring whose chord is shorter than planned keeps its planned squeeze K (d_p − l_0), its
///    rest length following the chord down at the engage speed (never below the fingertips
///    touching), so a finger drawn in keeps closing until it presses (the paper's phase 5);
///    the first cycle a held spring pulls with that squeeze the holds latch, and each held
///    rest length stays where it is (at most l_0), so a finger sliding round the object then
///    relaxes its spring (VirtualSpringFrame::AdvanceEngagement).
///  - planned heights (adaptive, ExecutorConfig::keep_planned_height, from the first contact
///    on): every participating finger but the first in contact tracks the vertical component
///    of its planned path x_p (the path held at the planned contact, without the baseline's
///    overshoot), τ_i += J_iᵀ û ûᵀ (K_c (x_p − x_i) − D_c ẋ_i), û = −g_H / ‖g_H‖. (With the
///    overshoot in it, the target lay overshoot × n_z past the contact along the vertical, a
///    push of K_c times that the planner's grip never counted: 1.2 N down on the DLR/HIT II
///    banana's top from the thumb, which tipped it out of the grasp in the lift.) The first
///    finger stays vertically compliant (phase 3) until the grasp is caged; from then on
///    τ_1 += J_1ᵀ û ûᵀ (K_c (z_1 − x_1) − D_c ẋ_1) with a target z_1 that starts at the height
///    the fingertip has at caging and moves to its planned height (x_p's) at
///    ExecutorConfig::first_finger_height_speed_m_per_s. The planned heights are what the
///    grip was designed for (planner::CalcHoldGripForce assumes the contacts at one height),
///    but setting the target there at once was a step of K_c Δz ≈ 8–9 N in one cycle for a
///    finger that touched 25–30 mm low, which made it lurch 12 mm up and lose the object. The
///    ramp keeps the force continuous (zero at caging but for the damping of the vertical
///    speed) and slides the finger quasi-statically. (Holding the height of the caging
///    instant instead, tried too, tilted the glue stick 0.32 rad at zero error: the first
///    finger, compliant until caging, had drifted from its planned height by then.)
///  - caged (adaptive, from the first instant every participating finger touches at once,
///    ContactDetector::touching — the current state, not the latched one — on):
///    the springs keep the squeeze, and the centroid x̄ of the participating fingertips is held
///    where it was at that instant by the approach impedance, each finger getting
///    τ_i += J_iᵀ (K_c (x̄_c − x̄) − D_c x̄̇) / n (its vertical component removed when the
///    planned heights are kept). The spring frame only sets distances, so
///    without it the whole caged grasp drifts under any imbalance and sags under the load in
///    the lift; the centroid term leaves the squeeze (the relative motion) untouched. (The
///    paper leaves the law after phase 4 open; the baseline keeps its approach law, which
///    anchors every finger.)
///  - shape hold (adaptive, ExecutorConfig::hold_grasp_shape, from caging on): with X the
///    participants' fingertip positions stacked (3n), X_c their values at caging and P the
///    orthogonal projector, fixed at caging, onto the complement of the directions the law
///    above defines (the thumb-spring and active collision-spring lines, the translations, and
///    each finger's vertical when the planned heights are kept), every participant gets
///    τ += J_iᵀ [P (K_c (X_c − X) − D_c Ẋ)]_i, i.e. −∂V/∂θ of V = ½ K_c ‖P (X − X_c)‖² plus
///    a damping. It holds what had no stiffness at all (for 3 fingers the turn of the
///    fingertip triangle about the vertical and the index–middle spread) and nothing else;
///    see config.h for the measurements that called for it and for where it comes from.
///  - null-space posture (both controllers, JointGains::null_space_stiffness_N_m_per_rad): a
///    grasping finger with more coordinates than its 3-D fingertip task holds, from its
///    detected contact on, the coordinates it had then in the motions that leave its
///    fingertip sphere centre in place: τ_i += k_ns P_c (q_c − q) with P_c = I − J_i⁺J_i,
///    J_i⁺ = J_iᵀ(J_iJ_iᵀ)⁻¹, taken at q_c and then held fixed, so the torque is the gradient of
///    the potential ½ k_ns (q − q_c)ᵀ P_c (q − q_c) and the controller stays passive. It resists
///    the fingertip's roll under the contact's friction moment; at q_c it puts no force on the
///    fingertip (to first order in q − q_c none while the tip moves).
///  - fingers not in the grasp hold the preshape: τ = k_idle (q_pre − q) − d_idle q̇
///  - every coordinate: joint damping −d_j q̇ and gravity compensation −τ_g(q) (eq. 1, 5).
///  - torque feedback (eq. 11), for a joint torque sensor: τ_m = K_τ τ + (I − K_τ) τ_s.
///  - drive-friction feed-forward (ExecutorConfig::drive_friction, the paper's §4 friction
///    compensation): τ_m += b q̇ + τ_c tanh(q̇ / ω_c), the hand's own drive friction model.
///    Without it the first finger (k_p = 0), pulled by the springs, moves the thumb only
///    against the thumb's drive friction and shoves the object meanwhile.
///  - clamp to the model's effort limits (status kTorqueLimited when it acts).
/// The baseline runs the approach law on every participating finger in every phase.
///
/// Contact detection (phase 2) runs on every participating finger in every phase, on the
/// external joint torque: for a joint torque sensor it comes from a momentum observer on τ_s
/// (not from τ_s − τ_cmd, which stays near zero in a quasi-static contact), for a hand that
/// reports an external-torque estimate that estimate is used; see contact_detector.h.
/// Fingertip positions, Jacobians, gravity forces and the momentum come from
/// model::ChainDynamics (chain_dynamics.h), a one-pass recursion equal to
/// model::HandKinematics (tested) and cheap enough for the 2 µs budget.

#include <cstdint>
#include <string_view>
#include <vector>

#include "model/chain_dynamics.h"
#include "executor/config.h"
#include "executor/contact_detector.h"
#include "executor/hand_interface.h"
#include "executor/virtual_springs.h"
#include "model/enum_names.h"
#include "model/hand.h"
#include "model/types.h"

namespace vsg::executor {

/// Result of GraspExecutor::Update. The kFault* values latch: once returned, every later
/// Update returns the same value and commands zero torque until Reset().
enum class [[nodiscard]] ExecutorStatus : std::uint8_t{
    kOk,
    kTorqueLimited,            ///< at least one command was clamped to its effort limit
    kFaultInvalidState,        ///< HandState::valid was false
    kFaultBadInputSize,        ///< a HandState vector does not have n entries
    kFaultTorqueKindMismatch,  ///< HandState::tau_kind differs from ExecutorConfig::torque_kind
    kFaultNonFiniteInput,      ///< NaN or Inf in t_s, q, qd, tau_measured or g_H
    kFaultTimeNotIncreasing,   ///< t_s did not increase since the last Update
    kFaultJointLimit,          ///< a joint is outside its limits by more than the margin
    kFaultNonFiniteOutput,     ///< the computed command was not finite
};
/// The names of ExecutorStatus in logs and messages (model/enum_names.h).
inline constexpr auto kExecutorStatusNames = model::MakeEnumTable<ExecutorStatus>({
    {ExecutorStatus::kOk, "ok"},
    {ExecutorStatus::kTorqueLimited, "torque_limited"},
    {ExecutorStatus::kFaultInvalidState, "fault_invalid_state"},
    {ExecutorStatus::kFaultBadInputSize, "fault_bad_input_size"},
    {ExecutorStatus::kFaultTorqueKindMismatch, "fault_torque_kind_mismatch"},
    {ExecutorStatus::kFaultNonFiniteInput, "fault_non_finite_input"},
    {ExecutorStatus::kFaultTimeNotIncreasing, "fault_time_not_increasing"},
    {ExecutorStatus::kFaultJointLimit, "fault_joint_limit"},
    {ExecutorStatus::kFaultNonFiniteOutput, "fault_non_finite_output"},
});

/// Returns "ok", "torque_limited", "fault_invalid_state", "fault_bad_input_size",
/// "fault_torque_kind_mismatch", "fault_non_finite_input", "fault_time_not_increasing",
/// "fault_joint_limit" or "fault_non_finite_output".
std::string_view ToString(ExecutorStatus status);

/// True for the kFault* values.
constexpr bool IsFault(ExecutorStatus s) {
  return s != ExecutorStatus::kOk && s != ExecutorStatus::kTorqueLimited;
}

/// Phase of the whole hand.
enum class HandPhase : std::uint8_t {
  kApproach,       ///< phase 1 (and 2: detection runs throughout)
  kAdaptive,       ///< phases 3–4: the first contact was detected (adaptive strategy only)
  kGraspComplete,  ///< phase 5: every finger in contact, tips at rest for the hold time
  kLift,           ///< the caller reported the arm lifting / holding; springs stay on
  kFault,          ///< latched fault, zero torque
};
/// The names of HandPhase in logs and messages (model/enum_names.h).
inline constexpr auto kHandPhaseNames = model::MakeEnumTable<HandPhase>({
    {HandPhase::kApproach, "approach"},
    {HandPhase::kAdaptive, "adaptive"},
    {HandPhase::kGraspComplete, "grasp_complete"},
    {HandPhase::kLift, "lift"},
    {HandPhase::kFault, "fault"},
});

/// Returns "approach", "adaptive", "grasp_complete", "lift" or "fault".
std::string_view ToString(HandPhase phase);

/// Phase of one finger.
enum class FingerPhase : std::uint8_t {
  kIdle,      ///< not in the grasp: holds the preshape
  kApproach,  ///< following its planned path (and, in the baseline, after its contact too)
  kReactive,  ///< the first finger in contact: q_d = q(t_c), k_p = 0 (phase 3), plus springs
  kAdaptive,  ///< driven by the virtual springs, no contact yet (phase 4)
  kContact,   ///< in contact (after the first finger), still under the spring law (adaptive)
              ///< or the approach law (baseline)
};
/// The names of FingerPhase in logs and messages (model/enum_names.h).
inline constexpr auto kFingerPhaseNames = model::MakeEnumTable<FingerPhase>({
    {FingerPhase::kIdle, "idle"},
    {FingerPhase::kApproach, "approach"},
    {FingerPhase::kReactive, "reactive"},
    {FingerPhase::kAdaptive, "adaptive"},
    {FingerPhase::kContact, "contact"},
});

/// Returns "idle", "approach", "reactive", "adaptive" or "contact".
std::string_view ToString(FingerPhase phase);

/// The executor. Construction (not real-time safe) validates the config, resolves damping
/// ratios and sizes every buffer; Update() is real-time safe.
class GraspExecutor {
 public:
  /// @throws std::invalid_argument from ValidateExecutorConfig, or "executor config:
  ///   thumb_springs[i].damping_ratio: ..." when the effective mass along that spring is
  ///   undefined at the preshape. The Hand must outlive the executor.
  /// @note not real-time safe
  GraspExecutor(const model::Hand& hand, ExecutorConfig config);

  GraspExecutor(const GraspExecutor&) = delete;
  GraspExecutor& operator=(const GraspExecutor&) = delete;

  /// One control cycle: reads `state`, advances the phase machine and writes the joint torque
  /// command (hand.num_coordinates() entries, [N·m]) to *tau_cmd. The first call after
  /// construction or Reset() marks the start of the approach (path time 0). On a fault the
  /// command is zero. Precondition: tau_cmd != nullptr.
  /// Allocates nothing, takes no lock, logs nothing, never throws.
  /// @note real-time safe
  ExecutorStatus Update(const HandState& state, model::HandVector* tau_cmd) noexcept;

  /// Tells the executor the arm starts lifting (phase kGraspComplete → kLift). The control
  /// law is unchanged (the springs and the centroid hold stay on). Returns false, and does
  /// nothing, in any other phase.
  /// @note real-time safe
  bool RequestLift() noexcept;

  /// Back to the state after construction (clears a latched fault too).
  /// @note real-time safe
  void Reset() noexcept;

  // Observability, valid after Update(); none of these allocate.
  const model::Hand& hand() const { return *hand_; }
  const ExecutorConfig& config() const { return config_; }
  Strategy strategy() const { return config_.strategy; }
  HandPhase hand_phase() const { return hand_phase_; }
  /// The latched fault (kOk while healthy) and the coordinate it concerns (-1 when none).
  ExecutorStatus fault() const { return fault_; }
  int fault_coordinate() const { return fault_coordinate_; }
  /// Phase of finger f (index into hand.fingers()).
  FingerPhase finger_phase(int finger) const { return finger_phase_[finger]; }
  /// The first finger in contact (index into hand.fingers()) and its contact time t_c [s]
  /// (HandState time), or -1 before any contact.
  int first_contact_finger() const { return first_contact_finger_; }
  double first_contact_time_s() const { return first_contact_time_s_; }
  /// Time the grasp completed [s] (meaningful in kGraspComplete and kLift).
  double grasp_complete_time_s() const { return complete_time_s_; }
  /// Whether finger f runs a joint impedance law (idle fingers, the reactive finger), its
  /// joint stiffness k_p [N·m/rad] and desired position q_d (its own coordinates).
  bool has_joint_impedance(int finger) const { return joint_impedance_[finger]; }
  double joint_stiffness_N_m_per_rad(int finger) const { return k_p_[finger]; }
  const model::FingerVector& q_desired(int finger) const { return q_d_[finger]; }
  /// Desired fingertip position of the approach law [m, H] (last value computed): the planned
  /// path, then the overshoot past its end along the contact normal.
  const Eigen::Vector3d& x_desired_H(int finger) const { return x_d_[finger]; }
  /// The same without the overshoot: the planned path, held at its last point (the planned
  /// contact) [m, H]. The heights the adaptive law keeps (keep_planned_height) are its vertical
  /// component (last value computed).
  const Eigen::Vector3d& x_planned_H(int finger) const { return x_p_[finger]; }
  /// The springs (with damping resolved) and their readings (length, spring force, damping
  /// force, energy: the paper's Fig. 3 and 4 time series). The readings are evaluated every
  /// cycle from the first Update on; the forces act only while springs_active().
  const VirtualSpringFrame& springs() const { return frame_; }
  /// Adaptive: every participating finger has touched at once (the centroid hold of the file
  /// comment is on), and the fingertip centroid held then [m, H].
  bool caged() const { return caged_; }
  const Eigen::Vector3d& centroid_hold_H() const { return x_centroid_hold_H_; }
  /// The shape hold of a caged grasp (ExecutorConfig::hold_grasp_shape): the fingertip
  /// positions at caging stacked slot by slot (participants, thumb first; 3 entries each,
  /// zero beyond) [m, H], the projector P onto the coordinates it holds (same layout) and the
  /// number of those coordinates (the rank of P; 0 when off or not caged).
  using ShapeVector = Eigen::Matrix<double, 3 * model::kMaxFingers, 1>;
  using ShapeMatrix = Eigen::Matrix<double, 3 * model::kMaxFingers, 3 * model::kMaxFingers>;
  const ShapeVector& shape_hold_H() const { return shape_hold_H_; }
  const ShapeMatrix& shape_projector() const { return shape_projector_; }
  int shape_free_dims() const { return shape_free_dims_; }
  /// The null-space posture of `finger` (JointGains::null_space_stiffness_N_m_per_rad):
  /// whether it is held (from the finger's detected contact on), the coordinates q_c it holds
  /// [rad] and the projector P_c = I − J⁺J taken there (m × m; applied only for m > 3).
  bool null_space_held(int finger) const { return null_space_hold_[finger]; }
  const model::FingerVector& null_space_q(int finger) const { return q_null_space_[finger]; }
  const model::FingerMatrix& null_space_projector(int finger) const {
    return P_null_space_[finger];
  }
  /// Whether the spring frame drives the fingers (adaptive strategy, after the first contact).
  bool springs_active() const {
    return config_.strategy == Strategy::kAdaptive && first_contact_finger_ >= 0 &&
           hand_phase_ != HandPhase::kFault;
  }
  /// Filtered external torque estimate and per-finger detection (contact_detector.h).
  const ContactDetector& contact_detector() const { return detector_; }
  /// The parts of the last command: the spring frame torque, the gravity compensation (−τ_g),
  /// the command before eq. 11 (τ_adam + τ_col + the rest), and before clamping (after eq. 11).
  const model::HandVector& tau_spring_frame() const { return tau_frame_; }
  const model::HandVector& tau_gravity_compensation() const { return tau_gravity_; }
  const model::HandVector& tau_before_feedback() const { return tau_ctrl_; }
  const model::HandVector& tau_unclamped() const { return tau_unclamped_; }
  /// Fingertip speed ‖ẋ_i‖ of finger f in the last Update [m/s].
  double tip_speed_m_per_s(int finger) const { return tip_speed_[finger]; }
  /// How long every participating finger has been touching (ContactDetector::touching) or out
  /// of reach (file comment) and at rest [s].
  double rest_time_s() const { return rest_time_s_; }
  /// Whether finger f is out of reach (file comment) in the last Update.
  bool out_of_reach(int finger) const {
    return rest_without_contact_s_[finger] >= config_.completion.hold_time_s - 1e-9;
  }

 private:
  ExecutorStatus Fault(ExecutorStatus status, int coordinate, model::HandVector* tau_cmd) noexcept;
  ExecutorStatus CheckInput(const HandState& state) noexcept;
  void AdvancePhases(const HandState& state) noexcept;
  void ComputeLaw(const HandState& state) noexcept;
  // The approach impedance force K_c (x_d − x) − D_c ẋ on a fingertip [N, H].
  Eigen::Vector3d ApproachForce(int finger) const noexcept;
  // K_c (target − x) − D_c ẋ on the fingertip of `finger` [N, H].
  Eigen::Vector3d ImpedanceForce(int finger, const Eigen::Vector3d& target_H) const noexcept;
  // Starts the null-space posture of `finger` at its coordinates now (q_c) and the projector
  // P_c = I − J⁺J there.
  void HoldNullSpacePosture(int finger, const HandState& state) noexcept;
  // τ_f += k_ns P_c (q_c − q) for a finger holding its null-space posture.
  void AddNullSpacePosture(int finger, const HandState& state) noexcept;
  // τ += J_fᵀ F for a force F on the fingertip sphere centre of `finger`.
  void AddTipForce(int finger, const Eigen::Vector3d& F_H) noexcept;
  Eigen::Vector3d DesiredTip(int slot, double t_path_s) noexcept;
  // Captures X_c and P at caging (ExecutorConfig::hold_grasp_shape); up_H as in ComputeLaw.
  void CaptureShapeHold(const Eigen::Vector3d& up_H) noexcept;

  const model::Hand* hand_;
  ExecutorConfig config_;
  model::ChainDynamics dyn_;
  VirtualSpringFrame frame_;
  ContactDetector detector_;
  std::vector<int> participants_;    // hand finger indices, thumb first
  std::vector<int> slot_of_finger_;  // hand finger → index into participants_, or -1
  std::vector<std::vector<model::PathPoint>> paths_;  // per participant, overshoot appended
  std::vector<std::size_t> path_cursor_;              // per participant: current segment
  std::vector<std::size_t> planned_end_;  // per participant: index of the plan's last point
  model::HandVector effort_limit_;
  bool viscous_compensation_{false};  // drive-friction feed-forward with non-zero entries
  bool coulomb_compensation_{false};

  // Phase machine.
  bool started_{false};
  double t0_s_{0.0};
  double t_prev_s_{0.0};
  HandPhase hand_phase_{HandPhase::kApproach};
  ExecutorStatus fault_{ExecutorStatus::kOk};
  int fault_coordinate_{-1};
  std::vector<FingerPhase> finger_phase_;
  int first_contact_finger_{-1};
  double first_contact_time_s_{0.0};
  double complete_time_s_{0.0};
  double rest_time_s_{0.0};
  std::vector<bool> joint_impedance_;
  std::vector<double> k_p_;
  std::vector<double> d_p_;
  std::vector<model::FingerVector> q_d_;
  // The null-space posture (JointGains::null_space_stiffness_N_m_per_rad): held from the
  // finger's detected contact on, at its coordinates then.
  std::vector<bool> null_space_hold_;
  std::vector<model::FingerVector> q_null_space_;
  std::vector<model::FingerMatrix> P_null_space_;
  std::vector<Eigen::Vector3d> x_d_;
  std::vector<Eigen::Vector3d> x_p_;  // the planned path without the overshoot (x_planned_H)
  bool caged_{false};  // adaptive: every participating finger has been in contact
  Eigen::Vector3d x_centroid_hold_H_{Eigen::Vector3d::Zero()};    // fingertip centroid then
  Eigen::Vector3d first_height_hold_H_{Eigen::Vector3d::Zero()};  // first finger's target
  bool first_height_fresh_{false};  // set in the caging cycle: the target starts there
  // The shape hold (ExecutorConfig::hold_grasp_shape): the stacked fingertip positions at
  // caging (slot-major, 3 per participant) and the projector P onto the free coordinates.
  ShapeVector shape_hold_H_{ShapeVector::Zero()};
  ShapeMatrix shape_projector_{ShapeMatrix::Zero()};
  int shape_free_dims_{0};
  std::vector<double> tip_speed_;
  // Per finger: how long it has been at rest, not touching [s].
  std::vector<double> rest_without_contact_s_;

  // Workspace.
  Fingertips tips_;
  model::HandVector tau_gravity_;
  model::HandVector tau_frame_;
  model::HandVector tau_ctrl_;
  model::HandVector tau_unclamped_;
};

}  // namespace vsg::executor
