#pragma once
/// @file
/// HandInterface: what every hand back end (the Simbody plant in `sim`, the CAN drivers and the
/// emulator in `hardware`, test doubles) provides to the executor once per control cycle.
///
/// One cycle is: `Read(&state)` → executor `Update(state, &tau)` → `Write(tau)`.
/// Everything is in the hand's actuated coordinates (coupled joints folded in, the order of
/// model::Hand::coordinate_joint()), SI units, the hand base frame H.

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

#include "model/enum_names.h"
#include "model/hand_traits.h"
#include "model/types.h"

namespace vsg::executor {

using model::HandVector;

/// What HandState::tau_measured holds is a model::TorqueSensing (model/hand_traits.h: the one
/// enum for it, shared with the planner); a back end reports kJointTorqueSensor or
/// kExternalEstimate, never kNone.
using model::TorqueSensing;

/// One sample of the hand, as read at the start of a cycle.
/// Every vector has hand.num_coordinates() entries; HandVector is heap-free (bounded storage),
/// so copying and resizing a HandState never allocates.
struct HandState {
  double t_s{0.0};          ///< monotonic sample time [s]; strictly increasing across cycles
  HandVector q;             ///< actuated joint positions [rad] (or [m] for prismatic joints)
  HandVector qd;            ///< actuated joint velocities [rad/s]
  HandVector tau_measured;  ///< joint torques [N·m], meaning given by tau_kind
  TorqueSensing tau_kind{TorqueSensing::kJointTorqueSensor};
  /// Gravity expressed in H [m/s²]; changes as the arm moves the hand.
  Eigen::Vector3d g_H{0.0, 0.0, -model::kStandardGravity_m_per_s2};
  /// False when the back end has no fresh, complete sample this cycle (a stale or missing
  /// position frame). The executor faults on an invalid state.
  bool valid{false};
};

/// Returns a HandState of the right size for n coordinates, zeroed, valid = false.
/// @note real-time safe (no allocation: HandVector has bounded storage)
HandState MakeHandState(int num_coordinates,
                        TorqueSensing kind = TorqueSensing::kJointTorqueSensor);

/// Result of a HandInterface call.
enum class HandIoStatus : std::uint8_t {
  kOk,           ///< the sample was read / the command was accepted
  kNoNewSample,  ///< Read: no sample newer than the last one (state->valid is set false)
  kInactive,     ///< the back end is not active (not configured, deactivated, servo off)
  kRejected,     ///< Write: the command was refused (wrong size, non-finite); nothing was sent
  kFault,        ///< the back end is in a fault; see HandInterface::fault()
};
/// The names of HandIoStatus in logs and messages (model/enum_names.h).
inline constexpr auto kHandIoStatusNames = model::MakeEnumTable<HandIoStatus>({
    {HandIoStatus::kOk, "ok"},
    {HandIoStatus::kNoNewSample, "no_new_sample"},
    {HandIoStatus::kInactive, "inactive"},
    {HandIoStatus::kRejected, "rejected"},
    {HandIoStatus::kFault, "fault"},
});

/// Returns "ok", "no_new_sample", "inactive", "rejected" or "fault".
std::string_view ToString(HandIoStatus status);

/// Why a back end is in a fault (HandInterface::fault()). kNone while healthy.
enum class HandFault : std::uint8_t {
  kNone,
  kCommunication,  ///< bus off, error passive, lost link, stale frames past the watchdog
  kJointLimit,     ///< a joint left its limits (as the back end measures them)
  kTorqueLimit,    ///< a command exceeded what the back end can apply
  kOverTemperature,
  kEmergencyStop,
  kInternal,  ///< any other back-end failure (the back end logs the details)
};
/// The names of HandFault in logs and messages (model/enum_names.h).
inline constexpr auto kHandFaultNames = model::MakeEnumTable<HandFault>({
    {HandFault::kNone, "none"},
    {HandFault::kCommunication, "communication"},
    {HandFault::kJointLimit, "joint_limit"},
    {HandFault::kTorqueLimit, "torque_limit"},
    {HandFault::kOverTemperature, "over_temperature"},
    {HandFault::kEmergencyStop, "emergency_stop"},
    {HandFault::kInternal, "internal"},
});

/// Returns "none", "communication", "joint_limit", "torque_limit", "over_temperature",
/// "emergency_stop" or "internal".
std::string_view ToString(HandFault fault);

/// Limits a back end enforces, in actuated coordinates. The executor applies the model's
/// limits itself; a back end may be stricter (e.g. conservative limits before calibration).
struct HandLimits {
  HandVector lower_rad;           ///< position lower limits
  HandVector upper_rad;           ///< position upper limits
  HandVector effort_N_m;          ///< |τ| it will apply, per coordinate (> 0)
  HandVector velocity_rad_per_s;  ///< |q̇| it tolerates; 0 = not enforced
};

/// A hand back end. Implementations: sim (Simbody plant), hardware (CAN drivers, emulator),
/// test doubles. The caller owns the control loop and calls Read, then Write, once per cycle
/// from one thread.
class HandInterface {
 public:
  virtual ~HandInterface() = default;

  /// Number of actuated coordinates (the size of every vector exchanged).
  /// @note real-time safe
  virtual int num_coordinates() const noexcept = 0;

  /// What kind of torque this back end reports in HandState::tau_measured.
  /// @note real-time safe
  virtual TorqueSensing torque_kind() const noexcept = 0;

  /// The limits the back end enforces.
  /// @note real-time safe
  virtual const HandLimits& limits() const noexcept = 0;

  /// Fills *state with the newest sample. Precondition: state != nullptr and its vectors have
  /// num_coordinates() entries (MakeHandState). On kOk, state->valid is true and every field is
  /// set; on any other status state->valid is false and the rest is unspecified.
  /// Never blocks longer than one cycle, allocates nothing, never throws.
  /// @note real-time safe
  virtual HandIoStatus Read(HandState* state) noexcept = 0;

  /// Sends the joint torque command τ_cmd [N·m] (num_coordinates() entries). A back end rejects
  /// (kRejected) a command of the wrong size or with a non-finite entry, and clamps every entry
  /// to limits().effort_N_m before it reaches the actuators.
  /// Allocates nothing, never throws.
  /// @note real-time safe
  virtual HandIoStatus Write(const Eigen::Ref<const HandVector>& tau_cmd_N_m) noexcept = 0;

  /// The current fault, kNone while healthy. A fault stays until the back end is restarted.
  /// @note real-time safe
  virtual HandFault fault() const noexcept = 0;
};

}  // namespace vsg::executor
