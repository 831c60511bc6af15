#pragma once
/// @file
/// Replays a recorded CAN session (candump -l log) through the Allegro V4 codec: a listing of
/// every frame as a typed message and a summary a user can check a session with (message
/// counts, decode failures by reason, position-frame periods and gaps per finger, torque
/// commands beyond the PWM caps). Used by the `vsgrasp` CLI. @note not real-time safe

#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "hardware/allegro_codec.h"
#include "hardware/can_log.h"

namespace vsg::hardware {

/// Number of CodecStatus values (for per-status counters).
inline constexpr int kCodecStatusCount = 9;

/// Summary of a replayed session.
struct AllegroLogReport {
  uint64_t frames = 0;           ///< Lines in the log.
  uint64_t decoded = 0;          ///< Frames decoded as Allegro messages of this device.
  uint64_t error_frames = 0;     ///< Controller error frames.
  /// Frames per CodecStatus (index = status value).
  std::array<uint64_t, kCodecStatusCount> by_status{};
  uint64_t position_frames = 0;
  uint64_t torque_frames = 0;
  uint64_t servo_on = 0;
  uint64_t servo_off = 0;
  uint64_t status_faults = 0;    ///< Status/information frames with a fault bit set.
  uint64_t torque_over_cap = 0;  ///< Torque frames with a count beyond its joint's cap.
  double duration_s = 0.0;       ///< Last timestamp − first timestamp.
  /// Per finger: mean and largest interval between consecutive position frames [s].
  std::array<double, kAllegroFingers> position_period_mean_s{};
  std::array<double, kAllegroFingers> position_gap_max_s{};
  /// Largest |PWM count| commanded per joint.
  std::array<int, kAllegroJoints> max_abs_pwm{};
  bool last_command_servo_off = false;  ///< The session ended with servo off after the last
                                        ///< torque frame (a clean shutdown).
};

/// One-line text of a decoded message, e.g. "position finger 2 [rad] 0.1234 …".
[[nodiscard]] std::string DescribeAllegroMessage(const AllegroMessage& message);

/// Decodes every record with `codec`, writes a listing line per frame to `listing` if it is
/// not null ("(time) iface id#data  → message" or "→ <decode failure text>"), and returns
/// the summary. `caps` decides what counts as over the cap.
[[nodiscard]] AllegroLogReport ReplayAllegroLog(const std::vector<CanLogRecord>& records,
                                                const AllegroCodec& codec,
                                                const AllegroPwmCaps& caps,
                                                std::ostream* listing);

/// Multi-line human-readable form of a report.
[[nodiscard]] std::string FormatAllegroLogReport(const AllegroLogReport& report);

}  // namespace vsg::hardware
