#pragma once
/// @file
/// A supervised session of the real-time loop: connect (open the bus, build a driver),
/// configure, activate, run the loop (rt_loop.h); when the loop stops on a communication fault
/// (bus-off, error-passive, an interface that went down or vanished, stale frames, unknown
/// frames past their limit) the driver is closed (zero torque, servo off), and the session
/// reconnects: it opens the bus anew, builds a new driver and re-runs the whole lifecycle,
/// retrying until the hand answers again or the reconnect timeout passes. Other stops (the
/// duration, a signal, a controller fault, an over-temperature or a hand-reported fault) end
/// the session. Every step is logged with the interface and the reason.
/// @note not real-time safe itself; the cycle inside is RunRtLoop's

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hardware/can_bus.h"
#include "hardware/can_hand_driver.h"
#include "hardware/rt_loop.h"

namespace vsg::hardware {

/// One connection to a hand: the buses a driver uses (kept alive in order) and the driver.
/// The driver is destroyed first (its destructor sends servo off over the buses).
struct HandLink {
  std::vector<std::shared_ptr<CanBus>> buses;
  std::unique_ptr<CanHandDriver> driver;
  ~HandLink() { driver.reset(); }
};

/// Opens a new connection; on failure returns null and says why in *why (e.g. the interface
/// does not exist yet). May throw std::exception, which counts as a failed attempt.
using ConnectFn = std::function<std::unique_ptr<HandLink>(std::string* why)>;
/// The controller of run `run` (0 first, then one per reconnect); the caller owns it and may
/// build a fresh one per run (a grasp starts over after the hand was stopped).
using ControllerFn = std::function<CycleController*(int run)>;

/// Reconnect policy.
struct ReconnectConfig {
  int max_reconnects = 0;            ///< reconnects after communication faults; 0: none
  double retry_period_s = 0.5;       ///< wait between connection attempts
  double reconnect_timeout_s = 30.0;  ///< give up when the hand is not back within this long
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// What a supervised session did.
struct SupervisedReport {
  std::vector<RtLoopReport> runs;  ///< one per activated run
  int reconnects = 0;              ///< runs started after a communication fault
  int failed_attempts = 0;         ///< connection or lifecycle attempts that failed
  bool started = false;            ///< the first run was activated
  std::string stop_reason;         ///< why the session ended
  executor::HandFault fault = executor::HandFault::kNone;  ///< of the last run
};

/// Runs the session (see the file comment). The loop's duration (config.duration_s, 0: until
/// stopped) is the session's: later runs get what is left. `log` receives lifecycle messages
/// ("configure: …", "reconnect 1 of 3: …"); may be null.
[[nodiscard]] SupervisedReport RunSupervised(const ConnectFn& connect,
                                             const ControllerFn& controller,
                                             const RtLoopConfig& config,
                                             const ReconnectConfig& reconnect,
                                             const std::atomic<bool>* stop = nullptr,
                                             const std::function<void(const std::string&)>& log =
                                                 nullptr);

}  // namespace vsg::hardware
