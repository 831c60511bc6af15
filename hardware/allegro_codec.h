#pragma once
/// @file
/// The Allegro Hand V4 CAN protocol as a pure codec: frames ↔ typed messages, with the
/// scaling of reference/allegro-v4-can.md. Nothing here touches a bus, allocates or throws
/// after construction; every function returns a status.
///
/// Wire identifier = (message id << 2) | device id. Fingers on the bus: 0 index, 1 middle,
/// 2 ring, 3 thumb; joint j of finger f is hand joint 4 f + j.

#include <array>
#include <cstdint>
#include <numbers>
#include <variant>

#include "hardware/can_frame.h"

namespace vsg::hardware {

/// Fingers of an Allegro hand.
inline constexpr int kAllegroFingers = 4;
/// Joints of one Allegro finger.
inline constexpr int kAllegroJointsPerFinger = 4;
/// Joints of an Allegro hand.
inline constexpr int kAllegroJoints = kAllegroFingers * kAllegroJointsPerFinger;
/// Index of the thumb on the bus.
inline constexpr int kAllegroThumb = 3;
/// Joint angle of one position count [rad]: 333.3/65536 degrees (what every driver uses).
inline constexpr double kAllegroRadPerCount = 333.3 / 65536.0 * std::numbers::pi / 180.0;
/// PWM counts of full duty at 12 V (V4), the global cap.
inline constexpr int kAllegroPwmFullScale = 1200;
/// Joint torque at full duty per the manual [N·m]; the PWM value is a duty, not a torque.
inline constexpr double kAllegroFullScaleTorque_Nm = 0.70;
/// Period of the hand's position frames the driver requests [ms].
inline constexpr uint16_t kAllegroPositionPeriod_ms = 3;

/// Message identifiers (before the shift by two and the device id).
enum class AllegroMessageId : uint16_t {
  kStatus = 0x10,         ///< hand → host, DLC 1
  kPosition = 0x20,       ///< + finger; hand → host, DLC 8
  kImu = 0x30,            ///< hand → host, DLC 8
  kTemperature = 0x38,    ///< + finger; hand → host, DLC 4
  kServoOn = 0x40,        ///< host → hand, DLC 0
  kServoOff = 0x41,       ///< host → hand, DLC 0
  kSetTorque = 0x60,      ///< + finger; host → hand, DLC 8
  kConfig = 0x68,         ///< host → hand, DLC 6; writes non-volatile memory, never sent
  kInformation = 0x80,    ///< RTR → reply, DLC 7
  kSetPeriodicRead = 0x81,  ///< host → hand, DLC 6 (drivers) or 8 (manual)
  kSerial = 0x88,         ///< RTR → reply, DLC 8
  kSetPosition = 0xE0,    ///< + finger; host → hand, DLC 8 (manual: "not implemented yet")
};

/// Status bits (status frame and information reply), manual p. 15.
inline constexpr uint8_t kAllegroStatusServoOn = 0x01;
inline constexpr uint8_t kAllegroStatusJointOverTemperature = 0x02;  ///< fault
inline constexpr uint8_t kAllegroStatusJointThrottling = 0x04;       ///< temperature throttling
inline constexpr uint8_t kAllegroStatusJointCommTimeout = 0x08;      ///< fault
inline constexpr uint8_t kAllegroStatusPalmOverTemperature = 0x10;   ///< fault
/// The status bits that stop the hand.
inline constexpr uint8_t kAllegroStatusFaultMask = kAllegroStatusJointOverTemperature |
                                                   kAllegroStatusJointCommTimeout |
                                                   kAllegroStatusPalmOverTemperature;

/// Outcome of an encode or decode. Decoding never throws: a frame that is not a valid
/// Allegro V4 message of this device gets one of the failure values.
enum class CodecStatus : uint8_t {
  kOk,
  kClamped,         ///< Encoded, with at least one value clamped or zeroed (see the function).
  kBadFinger,       ///< Finger index outside 0..3.
  kErrorFrame,      ///< An error frame, not a protocol message.
  kExtendedId,      ///< A 29-bit identifier; the Allegro uses 11-bit ones only.
  kOtherDevice,     ///< The device-id bits name another hand on the bus.
  kUnknownId,       ///< No Allegro V4 message has this identifier.
  kWrongDlc,        ///< The payload length does not match the message.
  kUnexpectedRtr,   ///< A remote frame for a message that cannot be requested.
};
/// The descriptions of CodecStatus in logs and messages (model/enum_names.h).
inline constexpr auto kCodecStatusNames = model::MakeEnumTable<CodecStatus>({
    {CodecStatus::kOk, "ok"},
    {CodecStatus::kClamped, "encoded with values clamped to their limits"},
    {CodecStatus::kBadFinger, "finger index outside 0..3"},
    {CodecStatus::kErrorFrame, "error frame, not an Allegro message"},
    {CodecStatus::kExtendedId, "29-bit identifier; Allegro V4 uses 11-bit ones"},
    {CodecStatus::kOtherDevice, "Allegro message for another device id"},
    {CodecStatus::kUnknownId, "identifier of no Allegro V4 message"},
    {CodecStatus::kWrongDlc, "payload length (DLC) wrong for the message"},
    {CodecStatus::kUnexpectedRtr, "remote frame for a message that cannot be requested"},
});

/// A clear, constant description of a status ("wrong DLC for the message", …) (a name of the table:
/// a literal, so null-terminated; "unknown" outside the enumeration).
/// @note real-time safe
[[nodiscard]] const char* ToString(CodecStatus status) noexcept;

/// What a remote (RTR) request asks for.
enum class AllegroRequestKind : uint8_t {
  kInformation, kSerial, kPosition, kImu, kTemperature, kStatus,
};

/// host → hand: servo on (DLC 0).
struct AllegroServoOn {};
/// host → hand: servo off (DLC 0).
struct AllegroServoOff {};
/// host → hand: torque command of one finger in PWM counts, joints 0..3.
struct AllegroSetTorque {
  int finger = 0;
  std::array<int16_t, kAllegroJointsPerFinger> pwm{};
};
/// host → hand: position command of one finger in position counts (unsupported by firmware).
struct AllegroSetPosition {
  int finger = 0;
  std::array<int16_t, kAllegroJointsPerFinger> counts{};
};
/// host → hand: periods of the hand's periodic frames [ms]; 0 turns a stream off.
struct AllegroPeriodicRead {
  uint16_t position_ms = 0;
  uint16_t imu_ms = 0;
  uint16_t temperature_ms = 0;
  uint16_t status_ms = 0;       ///< Sent only when include_status (DLC 8, the manual's form).
  bool include_status = false;  ///< false: DLC 6, the form every vendor driver sends.
};
/// host → hand: a configuration write (decoded to be recognised; the codec never encodes it).
struct AllegroConfigWrite {
  std::array<uint8_t, 6> bytes{};
};
/// host → hand: a remote request (RTR, DLC 0).
struct AllegroRequest {
  AllegroRequestKind what = AllegroRequestKind::kStatus;
  int finger = 0;  ///< For kPosition and kTemperature.
};
/// hand → host: information reply.
struct AllegroInformation {
  uint16_t hardware_version = 0;
  uint16_t firmware_version = 0;
  uint8_t hand_side = 0;           ///< 0 right, otherwise left (raw byte kept).
  int8_t palm_temperature_C = 0;
  uint8_t status = 0;              ///< kAllegroStatus* bits.
  [[nodiscard]] bool is_left() const noexcept { return hand_side != 0; }
};
/// hand → host: serial number, 8 ASCII bytes (not NUL-terminated when all 8 are used).
struct AllegroSerial {
  std::array<char, 8> text{};
};
/// hand → host: joint positions of one finger in counts (see AllegroCountsToRadians).
struct AllegroPosition {
  int finger = 0;
  std::array<int16_t, kAllegroJointsPerFinger> counts{};
};
/// hand → host: IMU quaternion W X Y Z, raw int16 (manual; scale undocumented).
struct AllegroImu {
  std::array<int16_t, 4> wxyz{};
};
/// hand → host: joint temperatures of one finger [°C].
struct AllegroTemperature {
  int finger = 0;
  std::array<int8_t, kAllegroJointsPerFinger> joint_C{};
};
/// hand → host: status bits.
struct AllegroStatus {
  uint8_t bits = 0;
  [[nodiscard]] bool servo_on() const noexcept { return (bits & kAllegroStatusServoOn) != 0; }
  [[nodiscard]] bool fault() const noexcept { return (bits & kAllegroStatusFaultMask) != 0; }
  [[nodiscard]] bool throttling() const noexcept {
    return (bits & kAllegroStatusJointThrottling) != 0;
  }
};

/// Any Allegro V4 message.
using AllegroMessage =
    std::variant<AllegroServoOn, AllegroServoOff, AllegroSetTorque, AllegroSetPosition,
                 AllegroPeriodicRead, AllegroConfigWrite, AllegroRequest, AllegroInformation,
                 AllegroSerial, AllegroPosition, AllegroImu, AllegroTemperature, AllegroStatus>;

/// Per-joint PWM caps [counts], hand joint order (index, middle, ring, thumb × 4).
struct AllegroPwmCaps {
  /// Vendor caps: fingers roll 375, near 675, middle 450, far 285; thumb 525, 405, 270, 270.
  std::array<int16_t, kAllegroJoints> counts = {375, 675, 450, 285, 375, 675, 450, 285,
                                                375, 675, 450, 285, 525, 405, 270, 270};
  /// Throws std::invalid_argument naming the joint when a cap is outside 0..1200.
  void Validate() const;
};

/// Conversion from joint torque [N·m] to PWM duty counts: counts = τ / full_scale × 1200.
struct AllegroTorqueScaling {
  double full_scale_torque_Nm = kAllegroFullScaleTorque_Nm;  ///< Torque at 1200 counts.
  /// Throws std::invalid_argument unless full_scale_torque_Nm is finite and positive.
  void Validate() const;
};

/// Joint angle [rad] of a position count. @note real-time safe
[[nodiscard]] constexpr double AllegroCountsToRadians(int16_t counts) noexcept {
  return counts * kAllegroRadPerCount;
}

/// Position count nearest `angle_rad`, saturated to the int16 range; a non-finite angle gives
/// 0. Sets `*clamped` (if given) when it saturated or zeroed. @note real-time safe
[[nodiscard]] int16_t AllegroRadiansToCounts(double angle_rad, bool* clamped = nullptr) noexcept;

/// PWM counts of one finger for joint torques [N·m]: rounded, clamped to the joint's cap (and
/// the global 1200); a non-finite torque on any joint zeroes the whole finger. Returns
/// kClamped when anything was clamped or zeroed, kBadFinger (and zeros) for a finger outside
/// 0..3. A non-finite or non-positive scaling gives zeros and kClamped. @note real-time safe
[[nodiscard]] CodecStatus AllegroTorqueToPwm(
    int finger, const std::array<double, kAllegroJointsPerFinger>& torque_Nm,
    const AllegroPwmCaps& caps, const AllegroTorqueScaling& scaling,
    std::array<int16_t, kAllegroJointsPerFinger>* pwm) noexcept;

/// Encoder/decoder for one hand (device id 0..3) on a bus.
class AllegroCodec {
 public:
  /// Throws std::invalid_argument when device_id is outside 0..3.
  explicit AllegroCodec(int device_id = 0);

  [[nodiscard]] int device_id() const noexcept { return device_id_; }

  /// Wire identifier of a message id (+ finger offset). @note real-time safe
  [[nodiscard]] uint32_t WireId(AllegroMessageId id, int finger = 0) const noexcept;

  // host → hand. All @note real-time safe.
  [[nodiscard]] CanFrame EncodeServoOn() const noexcept;
  [[nodiscard]] CanFrame EncodeServoOff() const noexcept;
  /// Torque frame of `finger`; each count is clamped to ±caps (kClamped if any was).
  [[nodiscard]] CodecStatus EncodeSetTorque(
      int finger, const std::array<int16_t, kAllegroJointsPerFinger>& pwm,
      const AllegroPwmCaps& caps, CanFrame* out) const noexcept;
  /// Zero-torque frame of `finger` (the watchdog's and deactivate's command).
  [[nodiscard]] CodecStatus EncodeZeroTorque(int finger, CanFrame* out) const noexcept;
  [[nodiscard]] CodecStatus EncodeSetPosition(
      int finger, const std::array<int16_t, kAllegroJointsPerFinger>& counts,
      CanFrame* out) const noexcept;
  [[nodiscard]] CanFrame EncodePeriodicRead(const AllegroPeriodicRead& periods) const noexcept;
  /// Remote request (RTR, DLC 0); `finger` is used by kPosition and kTemperature.
  [[nodiscard]] CodecStatus EncodeRequest(AllegroRequestKind what, int finger,
                                          CanFrame* out) const noexcept;

  // hand → host (the emulator's side). All @note real-time safe.
  [[nodiscard]] CanFrame EncodeInformation(const AllegroInformation& info) const noexcept;
  [[nodiscard]] CanFrame EncodeSerial(const AllegroSerial& serial) const noexcept;
  [[nodiscard]] CodecStatus EncodePosition(
      int finger, const std::array<int16_t, kAllegroJointsPerFinger>& counts,
      CanFrame* out) const noexcept;
  [[nodiscard]] CanFrame EncodeImu(const AllegroImu& imu) const noexcept;
  [[nodiscard]] CodecStatus EncodeTemperature(
      int finger, const std::array<int8_t, kAllegroJointsPerFinger>& joint_C,
      CanFrame* out) const noexcept;
  [[nodiscard]] CanFrame EncodeStatus(uint8_t bits) const noexcept;

  /// Decodes any Allegro V4 frame of this device, in either direction. On failure `*out` is
  /// left unchanged and the status says why. @note real-time safe
  [[nodiscard]] CodecStatus Decode(const CanFrame& frame, AllegroMessage* out) const noexcept;

  /// Receive filters that pass exactly the hand → host messages of this device (status,
  /// positions, IMU, temperatures, information, serial).
  [[nodiscard]] std::array<CanFilter, 6> HandToHostFilters() const noexcept;

 private:
  int device_id_ = 0;
};

}  // namespace vsg::hardware
