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

/// Configuration of an Allegro driver.
struct AllegroDriverConfig {
  int device_id = 0;                     ///< 0..3, the low two bits of every identifier
  AllegroPwmCaps pwm_caps{};             ///< per-joint caps (vendor values by default)
  AllegroTorqueScaling torque_scaling{};  ///< N·m ↔ PWM duty
  /// Model joint of each bus joint (finger f = index, middle, ring, thumb; joint j = 0..3).
  std::array<std::string, kAllegroJoints> joint_names = {
      "index_j0",  "index_j1",  "index_j2",  "index_j3",  "middle_j0", "middle_j1",
      "middle_j2", "middle_j3", "ring_j0",   "ring_j1",   "ring_j2",   "ring_j3",
      "thumb_j0",  "thumb_j1",  "thumb_j2",  "thumb_j3"};
  /// A cycle starts this long after the previous one even when a finger's frame is missing.
  double cycle_deadline_s = 0.0045;
  /// A finger without a plausible position frame for this long is stale (≈ 3 periods).
  double watchdog_timeout_s = 0.010;
  double info_timeout_s = 0.2;      ///< Configure waits this long for information and serial
  double startup_timeout_s = 0.5;   ///< Activate waits this long for all four fingers
  double velocity_cutoff_Hz = 40.0;  ///< VelocityFilter cut-off
  MomentumObserverConfig observer{};
  /// Position jumps faster than this are discarded as corrupt [rad/s].
  double max_plausible_speed_rad_per_s = 30.0;
  double max_temperature_C = 70.0;        ///< a joint or palm hotter than this stops the hand
  uint16_t temperature_period_ms = 100;   ///< periodic temperature frames, 0 = off
  double status_poll_period_s = 0.1;      ///< status requested (RTR) this often, 0 = never
  int max_consecutive_tx_failures = 3;    ///< more failed torque sends in a row: fault
  /// More unknown frames than this within 1 s stop the hand; 0: count only (see
  /// CanHandDriverConfig).
  int max_unknown_frames_per_s = 0;
  Eigen::Vector3d g_H{0.0, 0.0, -model::kStandardGravity_m_per_s2};  ///< gravity in H
  /// Throws std::invalid_argument naming the field and the rule.
  void Validate() const;
  /// The protocol's part and the generic driver's part of this configuration.
  [[nodiscard]] AllegroV4ProtocolConfig protocol() const;
  [[nodiscard]] CanHandDriverConfig generic() const;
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
