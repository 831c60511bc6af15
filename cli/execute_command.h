#pragma once
/// @file
/// `vsgrasp execute --plan PLAN --hand allegro-v4 --can IFACE [--record FILE.log] [--dry-run]
/// [--duration-s T] [--device N] [--strategy adaptive|non_adaptive] [--reconnect
/// [--max-reconnects N] [--reconnect-timeout-s T]] [--max-unknown-frames-per-s N]
/// [--joint-damping D] [--idle-stiffness K] [--idle-damping D] [--reactive-damping D]
/// [--null-space-stiffness K]`: runs a grasp plan on an Allegro Hand V4 over SocketCAN.
///
/// Lifecycle: the plan is loaded and checked against the hand (a plan made for another hand,
/// or for a different model of this one, is refused: exit 3); the raw socket is opened on IFACE;
/// the driver configures (servo off, information request), activates (position frames every
/// 3 ms, servo on, holding the current pose) and the real-time loop runs the grasp executor
/// (driver Read → executor Update → clamp → four torque frames) until --duration-s passed (0:
/// until stopped), SIGINT/SIGTERM, a driver fault or an executor fault; then deactivates and
/// closes (zero torque, servo off — always). The hand is taken to be at the plan's grasp pose:
/// gravity in H is the plan's (its X_WH_grasp); moving the arm is not this command's job.
///
/// --dry-run does everything but enable the servos: the servo-on frame is not sent and every
/// torque frame goes out as zero torque (the executor still computes its commands on the
/// streamed positions). The driver's momentum observer still assumes its commands were applied,
/// so with the fingers not moving it reports the commanded torque as an external one and the
/// executor "detects contact" within a few cycles: a dry run checks the bus, the lifecycle, the
/// loop timing and the plan, not the grasp. --record writes every frame sent and received (what
/// went on the wire, i.e. after the dry-run substitution) in the candump -l format.
///
/// Robustness: bus-off, error-passive, an interface that goes down or vanishes, stale position
/// frames and (with --max-unknown-frames-per-s) a flood of unknown frames stop the hand (zero
/// torque, servo off) with a message naming the interface, the frame and the rule. With
/// --reconnect the command then reopens the socket and re-runs the lifecycle (configure with
/// the information request, which logs the firmware version; activate; servo on), retrying
/// every 0.5 s until the hand answers or --reconnect-timeout-s passed, at most
/// --max-reconnects times; the grasp starts over with a fresh executor; the session's duration
/// is the total. Faults of the hand itself (over-temperature, status faults) are never
/// reconnected. The socket normally filters for the hand's messages in the kernel, so unknown
/// identifiers never arrive; with --max-unknown-frames-per-s > 0 it receives every frame so
/// that the rule can see them.
///
/// Exit codes: 0 the loop ran to the duration; 3 bad input (plan, hand, interface, flags);
/// 4 activation failed or the loop stopped on a fault; 130 stopped by a signal after the clean
/// shutdown.

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "datasets/catalogue.h"
#include "hardware/can_bus.h"
#include "hardware/hand_protocol.h"

namespace CLI {
class App;
}

namespace vsg::cli {

/// Options of `vsgrasp execute`.
/// Throws std::invalid_argument "FLAG 'HAND': its traits (SOURCE) give …" unless the hand's
/// traits name a bus protocol vsgrasp drives (hardware::AllegroV4Protocol::kTraitsName);
/// `what` ends the message ("driven over CAN", "emulated").
void RequireCanProtocol(const datasets::LoadedHand& hand, std::string_view flag,
                        std::string_view what);

struct ExecuteOptions {
  std::string plan;                 ///< built-in name or JSON file
  std::string hand = "allegro-v4";  ///< the hand on the bus (only the Allegro V4 speaks CAN)
  std::string can;                  ///< interface, e.g. can0, vcan0
  std::string record;               ///< candump -l log to write; empty: none
  bool dry_run = false;
  double duration_s = 0.0;          ///< ≥ 0, 0 = until stopped
  int device_id = 0;                ///< 0..3
  std::string strategy = "adaptive";
  bool reconnect = false;             ///< reconnect after communication faults
  int max_reconnects = 3;             ///< ≥ 1; with reconnect
  double reconnect_timeout_s = 30.0;  ///< > 0; with reconnect
  int max_unknown_frames_per_s = 0;   ///< ≥ 0; 0 = count only
  /// Executor joint-space gains (executor::JointGains); unset: the defaults. The plan has no
  /// field for them (its springs carry the task-space gains), so they are flags only.
  std::optional<double> joint_damping;     ///< [N·m·s/rad] ≥ 0
  std::optional<double> idle_stiffness;    ///< [N·m/rad] > 0
  std::optional<double> idle_damping;      ///< [N·m·s/rad] ≥ 0
  std::optional<double> reactive_damping;  ///< [N·m·s/rad] ≥ 0
  std::optional<double> null_space_stiffness;  ///< [N·m/rad] ≥ 0
  /// Throws std::invalid_argument naming the flag.
  void Validate() const;
};

/// Runs the command (see the file comment); writes progress to `out`, problems to `err`.
/// Throws std::invalid_argument for bad input. @note not real-time safe (the loop inside is)
int RunExecute(const ExecuteOptions& options, std::ostream& out, std::ostream& err);

/// Registers `execute` on `app`; its callback sets `run`.
void AddExecuteCommand(CLI::App& app, std::function<int()>& run);

/// A CanBus decorator for --dry-run: what the hand's protocol says enables motion (the
/// Allegro's servo on) is swallowed (reported as sent) and every motion command (torque frame)
/// is replaced by the protocol's zero-torque frame; all else passes (HandProtocol::DryRun).
/// @note real-time safe
class DryRunBus final : public hardware::CanBus {
 public:
  /// `inner` and `protocol` must outlive this object.
  DryRunBus(hardware::CanBus* inner, const hardware::HandProtocol* protocol);
  hardware::BusStatus Send(const hardware::CanFrame& frame) noexcept override;
  hardware::BusStatus Receive(hardware::CanFrame* frame, int64_t timeout_ns) noexcept override {
    return inner_->Receive(frame, timeout_ns);
  }
  hardware::BusHealth health() const noexcept override { return inner_->health(); }
  const char* interface_name() const noexcept override { return inner_->interface_name(); }
  hardware::BusStatus Restart() noexcept override { return inner_->Restart(); }
  /// Servo-on frames swallowed and torque frames zeroed so far.
  [[nodiscard]] uint64_t servo_on_swallowed() const noexcept { return servo_on_swallowed_; }
  [[nodiscard]] uint64_t torque_zeroed() const noexcept { return torque_zeroed_; }

 private:
  hardware::CanBus* inner_;
  const hardware::HandProtocol* protocol_;
  uint64_t servo_on_swallowed_ = 0;
  uint64_t torque_zeroed_ = 0;
};

}  // namespace vsg::cli
