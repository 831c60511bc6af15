#pragma once
/// @file
/// HandTraits: what a hand is, beyond its kinematics, that planning, the executor and the
/// hardware need to know: which finger is the thumb, how the hand senses joint torque (and how
/// noisy that is), and which bus protocol drives it. The data of the hand, not of the code: no
/// module outside `datasets` tests a hand's name (DESIGN.md "Where the newer pieces go").
///
/// The carrier is a sidecar JSON file next to the URDF (`<stem>.traits.json` beside
/// `<stem>.urdf`), read by datasets::LoadHand and parsed here (README "Hand URDF conventions"):
///
///     {
///       "schema": 1,
///       "thumb": {"finger": "thumb", "source": "..."},
///       "torque_sensing": {"kind": "joint_torque_sensor", "noise_N_m": 0.005, "source": "..."},
///       "bus": {"protocol": "allegro-v4", "source": "..."},  // protocol null: no bus
///       "joint_position": {"resolution_rad": 8.88e-5, "source": "..."}  // optional
///     }
///
/// Every member but `joint_position` is required (so a fact is never guessed), each with the
/// source of the fact; unknown members are rejected. `joint_position` gives the resolution of
/// the joint positions the controller reads (the simulator quantises its readings to it);
/// without it the readings are taken as exact. A URDF without a sidecar gets HandTraits{} (the defaults
/// documented on each field) with `from_file = false`, and the loaders say so in one line.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "model/enum_names.h"

namespace vsg::model {

/// How a hand senses joint torque for contact detection. The one enum for it: the planner
/// (threshold σ, torque feedback), the executor (what HandState::tau_measured holds) and the
/// hand back ends all use it. Sign convention: positive along the joint axis (the direction in
/// which a positive joint torque command moves the joint).
enum class TorqueSensing : std::uint8_t {
  /// Joint torque sensors measure the total joint torque τ_s the drive transmits to the link
  /// (the DLR/HIT II); the τ of paper eq. 11. Held still without contact, τ_s = −τ_g(q). The
  /// executor derives the external torque from it with a momentum observer
  /// (executor/contact_detector.h).
  kJointTorqueSensor,
  /// No torque sensors: the back end estimates the external joint torque τ_ext alone from the
  /// commanded torque (motor current) and the joint motion with a generalised-momentum
  /// observer (the Allegro, executor/momentum_observer.h). About 0 in free motion; used as is
  /// for contact detection; eq. 11 torque feedback needs τ_s and is not available with it.
  kExternalEstimate,
  /// No torque information at all: the executor's contact detection cannot run (the executor
  /// and the planner refuse such a hand with a message saying so).
  kNone,
};

/// The one name table of TorqueSensing (ToString and TorqueSensingFromString read it).
inline constexpr auto kTorqueSensingNames = MakeEnumTable<TorqueSensing>({
    {TorqueSensing::kJointTorqueSensor, "joint_torque_sensor"},
    {TorqueSensing::kExternalEstimate, "external_estimate"},
    {TorqueSensing::kNone, "none"},
});

/// "joint_torque_sensor", "external_estimate" or "none".
std::string_view ToString(TorqueSensing sensing);
/// The inverse of ToString. @throws std::invalid_argument naming the text and the accepted
/// values.
TorqueSensing TorqueSensingFromString(std::string_view text);

/// What the hand's description says about the hand besides its kinematics.
struct HandTraits {
  /// Name of the thumb finger (its fingertip link is `<thumb_finger>_tip`). Default "thumb":
  /// the convention for URDFs without traits.
  std::string thumb_finger{"thumb"};
  /// Default kJointTorqueSensor with DESIGN.md's σ = 0.005 N·m: what the simulator models
  /// (sim/plant.h), stated as an assumption in the loaders' note for a hand without traits.
  TorqueSensing torque_sensing{TorqueSensing::kJointTorqueSensor};
  /// σ of the torque signal the hand delivers [N·m], > 0 (0 for kNone): the joint torque
  /// sensors' noise, or the peak noise at rest of the external-torque estimate.
  double torque_noise_N_m{0.005};
  /// The bus protocol that drives the real hand, e.g. "allegro-v4"; empty: not driven over a
  /// bus by vsgrasp (simulation only). Default empty.
  std::string bus_protocol;
  /// Resolution of the joint position readings the controller gets [rad], > 0; 0: exact (no
  /// `joint_position` in the sidecar). The simulated hand rounds its readings to it.
  double joint_position_resolution_rad{0.0};
  /// True when read from a traits file; false for the defaults above.
  bool from_file{false};
  /// Where the traits came from, for messages: the sidecar's name, or "defaults".
  std::string source{"defaults"};

  /// The one-line note a loader prints for a hand without traits (empty when from_file).
  std::string DefaultsNote(std::string_view hand_source) const;
};

/// Parses a traits sidecar (the schema in the file comment). `source` names it in messages.
/// @throws std::invalid_argument "hand traits 'SOURCE': ELEMENT: RULE" for malformed JSON, a
///         missing or unknown member, a wrong type, an unknown torque sensing kind, a
///         non-finite or non-positive noise (0 is required for "none") or position resolution,
///         an empty name or source (the bus protocol may be null: a hand vsgrasp does not drive
///         over a bus).
HandTraits HandTraitsFromJson(std::string_view json, std::string_view source);

/// Lowercase hex SHA-256 of what the traits say about the hand: the thumb, the torque sensing
/// and its noise, the bus protocol and the joint position resolution, written canonically (so
/// the sidecar's layout, its `source` texts and whether the values came from a file or the
/// defaults do not change it; any changed value does). A plan records it (GraspPlan
/// `hand.traits_sha256`) beside the URDF's hash: the planner's threshold and grip follow from
/// these values, and a plan made for other traits is not the plan for this hand.
std::string HandTraitsSha256(const HandTraits& traits);

}  // namespace vsg::model
