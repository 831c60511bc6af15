#pragma once
/// @file
/// AllegroV4Protocol: the Allegro Hand V4 CAN protocol (allegro_codec.h) behind the generic
/// HandProtocol interface, the first protocol of the generic CAN hand driver.
///
/// Protocol facts (Wonik "Allegro Hand V4 User's Manual 1.1", chapter "CAN Protocol",
/// pp. 12-16, and the vendor drivers that agree with it; details in allegro_codec.h):
///  - wire id = (message id << 2) | device id; four groups (fingers: index, middle, ring,
///    thumb) of four joints; position frames every 3 ms once "set periodic read" asks.
///  - torque is a PWM duty, counts = τ / 0.70 N·m × 1200, with per-joint vendor caps.
///  - identity: the information reply (RTR 0x80) carries hardware and firmware version,
///    side, palm temperature and the status bits; the serial reply (RTR 0x88) 8 ASCII bytes.
///  - status bits b1 joint over-temperature and b4 palm over-temperature are faults
///    (over-temperature), b3 joint communication timeout a fault (communication).
///  - servo on (0x40) enables the motors; a dry run withholds it and sends every set-torque
///    frame (0x60 + f) as zero torque.

#include <string_view>

#include "hardware/allegro_codec.h"
#include "hardware/hand_protocol.h"

namespace vsg::hardware {

/// Settings of the Allegro V4 protocol.
struct AllegroV4ProtocolConfig {
  int device_id = 0;                      ///< 0..3, the low two bits of every identifier
  AllegroPwmCaps pwm_caps{};              ///< per-joint caps (vendor values by default)
  AllegroTorqueScaling torque_scaling{};  ///< N·m ↔ PWM duty
  /// Throws std::invalid_argument naming the field and the rule.
  void Validate() const;
};

class AllegroV4Protocol final : public HandProtocol {
 public:
  /// Throws std::invalid_argument for an invalid config.
  explicit AllegroV4Protocol(AllegroV4ProtocolConfig config = {});

  [[nodiscard]] const AllegroV4ProtocolConfig& config() const noexcept { return config_; }
  [[nodiscard]] const AllegroCodec& codec() const noexcept { return codec_; }

  /// The bus protocol name a hand's traits give for this protocol (model::HandTraits::
  /// bus_protocol, datasets/hands/allegro-v4.traits.json).
  static constexpr std::string_view kTraitsName = "allegro-v4";

  const char* name() const noexcept override { return "Allegro Hand V4"; }
  int groups() const noexcept override { return kAllegroFingers; }
  int joints_per_group() const noexcept override { return kAllegroJointsPerFinger; }
  const char* group_name(int group) const noexcept override;
  const char* identity_name() const noexcept override { return "information reply"; }
  const char* board_name() const noexcept override { return "palm"; }
  std::string default_joint_name(int bus_joint) const override;
  double position_period_s() const noexcept override { return kAllegroPositionPeriod_ms * 1e-3; }
  double max_torque_N_m(int bus_joint) const noexcept override;

  CanFrame EncodeServo(bool on) const noexcept override;
  bool EncodeTorque(int group, const double* tau_N_m, CanFrame* out,
                    double* applied_N_m) const noexcept override;
  void EncodeZeroTorque(int group, CanFrame* out) const noexcept override;
  CanFrame EncodeStreams(bool positions_on, uint16_t temperature_period_ms) const noexcept override;
  bool EncodeIdentityRequest(CanFrame* out) const noexcept override;
  bool EncodeSerialRequest(CanFrame* out) const noexcept override;
  bool EncodeStatusRequest(CanFrame* out) const noexcept override;
  void Decode(const CanFrame& frame, HandMessage* out) const noexcept override;
  DryRunAction DryRun(const CanFrame& frame, CanFrame* replacement) const noexcept override;
  std::vector<CanFilter> HandToHostFilters() const override;

 private:
  AllegroV4ProtocolConfig config_;
  AllegroCodec codec_;
  double per_count_N_m_;
};

}  // namespace vsg::hardware
