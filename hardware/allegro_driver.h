#pragma once
/// @file
/// The Allegro Hand V4 driver: the generic CAN hand driver (can_hand_driver.h: lifecycle,
/// watchdogs, clamping, statistics) over the Allegro V4 protocol (allegro_protocol.h), with
/// the Allegro's configuration in one struct and its information and serial replies typed.
///
/// See can_hand_driver.h for the lifecycle and the safety rules; the Allegro specifics:
/// position frames every 3 ms, the information reply (hardware and firmware version, side,
/// palm temperature) and the serial reply are requested at configure and logged, never
/// required; the effort limits come from the model and the configured PWM caps.

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "hardware/allegro_codec.h"
#include "hardware/allegro_protocol.h"
#include "hardware/can_hand_driver.h"

namespace vsg::hardware {

/// Configuration of an Allegro driver: the generic driver's settings (CanHandDriverConfig:
/// deadlines, watchdog, observer, temperature limit, polling, unknown-frame rule, gravity)
/// and the protocol's (device id, PWM caps, torque scaling). joint_names starts as the
/// Allegro's 16 model joints (finger f = index, middle, ring, thumb; joint j = 0..3).
struct AllegroDriverConfig : CanHandDriverConfig {
  AllegroDriverConfig();
  int device_id = 0;                     ///< 0..3, the low two bits of every identifier
  AllegroPwmCaps pwm_caps{};             ///< per-joint caps (vendor values by default)
  AllegroTorqueScaling torque_scaling{};  ///< N·m ↔ PWM duty
  /// Throws std::invalid_argument naming the field and the rule.
  void Validate() const;
  /// The protocol's part and the generic driver's part of this configuration.
  [[nodiscard]] AllegroV4ProtocolConfig protocol() const;
  [[nodiscard]] const CanHandDriverConfig& generic() const noexcept { return *this; }
};

/// Counters of one driver (see CanHandDriverStats).
using AllegroDriverStats = CanHandDriverStats;

/// The driver. Not copyable; the bus, the hand and the clock must outlive it.
class AllegroDriver final : public CanHandDriver {
 public:
  /// Resolves the joint names in `hand` (16 coordinates), computes the limits. `clock` is the
  /// monotonic time base of deadlines and the watchdog; `log` receives human-readable lines
  /// from lifecycle calls and ReportDiagnostics (never from Read/Write); may be null.
  /// Throws std::invalid_argument for an invalid config or a hand without those joints.
  /// @note not real-time safe
  AllegroDriver(CanBus* bus, const model::Hand& hand, const AllegroDriverConfig& config,
                const Clock* clock = &DefaultMonotonicClock(),
                std::function<void(const std::string&)> log = nullptr);

  /// Information and serial replies, when they arrived.
  [[nodiscard]] bool has_information() const noexcept { return has_identity(); }
  [[nodiscard]] AllegroInformation information() const noexcept;
  [[nodiscard]] AllegroSerial serial() const noexcept;
};

}  // namespace vsg::hardware
