// `vsgrasp canlog` (alias `can-replay`): decodes a candump -l log through the Allegro V4 codec.

#include <iostream>
#include <string>

#include "cli/commands.h"
#include "hardware/allegro_replay.h"
#include "hardware/can_log.h"

namespace vsg::cli {

int RunCanReplay(const CanReplayOptions& options, Io io) {
  const auto records = hardware::ReadCandumpLog(options.log_path);  // throws invalid_argument
  const hardware::AllegroCodec codec(options.device_id);             // throws invalid_argument
  const hardware::AllegroLogReport report = hardware::ReplayAllegroLog(
      records, codec, hardware::AllegroPwmCaps{}, options.list ? &io.out : nullptr);
  io.out << hardware::FormatAllegroLogReport(report);
  const bool clean = report.torque_over_cap == 0 && report.status_faults == 0 &&
                     report.last_command_servo_off;
  return clean ? kExitOk : kExitFailed;
}

}  // namespace vsg::cli
