#pragma once
/// @file
/// HandProtocol: what a CAN hand's wire protocol tells the generic driver (can_hand_driver.h),
/// kept apart from the driver's lifecycle, watchdogs, clamping and statistics. A protocol
/// encodes host → hand commands and decodes hand → host frames into typed, protocol-neutral
/// messages (joint positions of a group, status faults, temperatures, identity with the
/// firmware version, serial number), says which frames a dry run must withhold or zero, and
/// reports every frame it does not know as kUnknown or kMalformed.
///
/// The hand's joints are numbered on the bus: `groups()` groups (fingers) of
/// `joints_per_group()` joints each, bus joint b = group × joints_per_group + joint. A group is
/// the unit of one position frame and one torque frame.
///
/// Implementations: AllegroV4Protocol (allegro_protocol.h). Everything after construction is
/// real-time safe unless marked otherwise: no allocation, lock, log or throw.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hardware/can_frame.h"

namespace vsg::hardware {

/// Largest group (finger) a protocol may declare.
inline constexpr int kMaxJointsPerGroup = 8;
/// Most groups a protocol may declare.
inline constexpr int kMaxProtocolGroups = 8;

/// What a decoded frame is.
enum class HandMessageKind : uint8_t {
  kJointPositions,  ///< positions of one group [rad] in `values`
  kStatus,          ///< hand status; `fault` says whether it reports a fault
  kTemperatures,    ///< joint temperatures of one group [°C] in `values`
  kIdentity,        ///< hardware / firmware version, side, board temperature, status fault
  kSerial,          ///< serial number text
  kIgnored,         ///< a valid hand → host message the driver does not use (e.g. an IMU)
  kHostCommand,     ///< a valid host → hand command: another node is commanding the hand
  kOtherDevice,     ///< a message of this protocol for another hand on the bus
  kUnknown,         ///< no message of this protocol (unknown identifier, 29-bit frame)
  kMalformed,       ///< an identifier of this protocol with a wrong length or RTR bit
};
/// The names of HandMessageKind in logs and messages (model/enum_names.h).
inline constexpr auto kHandMessageKindNames = model::MakeEnumTable<HandMessageKind>({
    {HandMessageKind::kJointPositions, "joint positions"},
    {HandMessageKind::kStatus, "status"},
    {HandMessageKind::kTemperatures, "temperatures"},
    {HandMessageKind::kIdentity, "identity"},
    {HandMessageKind::kSerial, "serial"},
    {HandMessageKind::kIgnored, "ignored"},
    {HandMessageKind::kHostCommand, "host command"},
    {HandMessageKind::kOtherDevice, "other device"},
    {HandMessageKind::kUnknown, "unknown"},
    {HandMessageKind::kMalformed, "malformed"},
});

/// Name of a message kind ("joint positions", "unknown", …) (a name of the table: a literal, so
/// null-terminated; "unknown" outside the enumeration).
/// @note real-time safe
[[nodiscard]] const char* ToString(HandMessageKind kind) noexcept;

/// A fault the hand itself reports (status frame or identity reply).
enum class ReportedFault : uint8_t { kNone, kOverTemperature, kCommunication };

/// One decoded frame. Only the fields of its kind are meaningful.
struct HandMessage {
  HandMessageKind kind = HandMessageKind::kUnknown;
  int group = 0;  ///< kJointPositions, kTemperatures
  int count = 0;  ///< entries of `values` in use (joints_per_group)
  std::array<double, kMaxJointsPerGroup> values{};  ///< [rad] or [°C]
  /// kStatus / kIdentity: the fault the hand reports and why (a constant string).
  ReportedFault fault = ReportedFault::kNone;
  const char* fault_text = "";
  // kIdentity
  uint32_t hardware_version = 0;
  uint32_t firmware_version = 0;
  bool left_hand = false;
  double board_temperature_C = 0.0;  ///< e.g. the Allegro's palm
  // kSerial: text, NUL-padded (not NUL-terminated when all 16 bytes are used)
  std::array<char, 16> serial{};
  /// kUnknown / kMalformed / kOtherDevice: why the frame is not one of ours (a constant string).
  const char* reason = "";
};

/// What a dry run does with a host → hand frame (DryRunBus in the CLI).
enum class DryRunAction : uint8_t {
  kPass,      ///< harmless: send as is
  kWithhold,  ///< enables motion (servo on): report as sent, do not send
  kReplace,   ///< a motion command (torque): send the replacement (zero torque) instead
};

/// A CAN hand's wire protocol. Not copyable through the interface; one instance per hand.
class HandProtocol {
 public:
  virtual ~HandProtocol() = default;

  /// Human name of the protocol, e.g. "Allegro Hand V4".
  [[nodiscard]] virtual const char* name() const noexcept = 0;
  [[nodiscard]] virtual int groups() const noexcept = 0;
  [[nodiscard]] virtual int joints_per_group() const noexcept = 0;
  [[nodiscard]] int joints() const noexcept { return groups() * joints_per_group(); }
  /// Name of a group for messages ("index", …, "thumb").
  [[nodiscard]] virtual const char* group_name(int group) const noexcept = 0;
  /// Name of the identity reply and of the board whose temperature it carries, for messages
  /// ("information reply", "palm").
  [[nodiscard]] virtual const char* identity_name() const noexcept = 0;
  [[nodiscard]] virtual const char* board_name() const noexcept = 0;
  /// Model joint name of bus joint b by the hand's convention. @note not real-time safe
  [[nodiscard]] virtual std::string default_joint_name(int bus_joint) const = 0;
  /// Period of the hand's position stream the driver requests [s].
  [[nodiscard]] virtual double position_period_s() const noexcept = 0;
  /// Largest torque the protocol will put on the wire for bus joint b [N·m] (its cap).
  [[nodiscard]] virtual double max_torque_N_m(int bus_joint) const noexcept = 0;

  // host → hand
  [[nodiscard]] virtual CanFrame EncodeServo(bool on) const noexcept = 0;
  /// Torque frame of `group` from joint torques tau_N_m[0..joints_per_group) (already within
  /// the driver's effort limits): rounded and clamped to the wire's caps; applied_N_m receives
  /// the torque actually encoded. Returns true when any value was clamped or zeroed.
  virtual bool EncodeTorque(int group, const double* tau_N_m, CanFrame* out,
                            double* applied_N_m) const noexcept = 0;
  /// Zero-torque frame of `group` (watchdog, deactivate, dry run).
  virtual void EncodeZeroTorque(int group, CanFrame* out) const noexcept = 0;
  /// Starts (or with positions_on false: stops) the hand's periodic streams; the temperature
  /// stream at temperature_period_ms (0: off) where the protocol has one.
  [[nodiscard]] virtual CanFrame EncodeStreams(bool positions_on,
                                               uint16_t temperature_period_ms) const noexcept = 0;
  /// Identity request (hardware / firmware version); false when the protocol has none.
  virtual bool EncodeIdentityRequest(CanFrame* out) const noexcept = 0;
  /// Serial-number request; false when the protocol has none.
  virtual bool EncodeSerialRequest(CanFrame* out) const noexcept = 0;
  /// Status request; false when the protocol has none.
  virtual bool EncodeStatusRequest(CanFrame* out) const noexcept = 0;

  // hand → host (and any frame on the bus)
  /// Decodes any frame (not error frames: the driver handles those). Never fails: a frame that
  /// is not this hand's message gets kUnknown, kMalformed or kOtherDevice with a reason.
  virtual void Decode(const CanFrame& frame, HandMessage* out) const noexcept = 0;

  /// What a dry run does with `frame`; for kReplace, *replacement is what to send instead.
  virtual DryRunAction DryRun(const CanFrame& frame, CanFrame* replacement) const noexcept = 0;

  /// Receive filters that pass this hand's hand → host messages. @note not real-time safe
  [[nodiscard]] virtual std::vector<CanFilter> HandToHostFilters() const = 0;
};

}  // namespace vsg::hardware
