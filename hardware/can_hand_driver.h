#pragma once
/// @file
/// The generic CAN hand driver: a lifecycle like ros2_control's hardware components
/// (configure → activate → cycle → deactivate → close) on any CanBus and any HandProtocol
/// (hand_protocol.h), implementing the executor's HandInterface. The protocol says what goes
/// on the wire; this driver owns everything else.
///
///  - Configure: flush the bus, servo off, request identity and serial where the protocol
///    offers them (their replies are logged, the firmware version among them, never
///    required); limits from the model and the protocol's torque caps, which do not depend on
///    the replies.
///  - Activate: start the position stream, wait for every group (finger), zero torque, servo
///    on; the activation pose is what a hold controller keeps (HoldController in rt_loop.h).
///  - Cycle: Read gathers the position frames of one period — a cycle starts when every
///    group's frame has arrived or on a deadline — and returns q, filtered q̇ and a
///    momentum-observer estimate of the external torque; Write clamps and sends one torque
///    frame per group.
///  - Deactivate: zero torque, servo off. Close: the same, then the position stream off.
///
/// Safety: per-group staleness watchdog (stale → zero torque in the same cycle, then servo
/// off); non-finite commands are never sent (zero torque instead), every command is clamped to
/// the effort limits and the protocol's caps; implausible position jumps are discarded;
/// hand-reported faults, over-temperature, error-passive and bus-off stop the hand, and so does
/// an interface that goes down or vanishes (a receive or send refused with kNetworkDown,
/// kNoDevice, kClosed or kIoError); unknown frames are counted and reported at a bounded rate
/// by ReportDiagnostics(), and stop the hand past max_unknown_frames_per_s when that is set.
/// Every fault that comes from the bus names the interface ("can0: …") in fault_reason().
/// A stopped driver is not restarted: a new driver re-runs the lifecycle (RunSupervised in
/// rt_supervisor.h does so on a communication fault).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "executor/hand_interface.h"
#include "hardware/can_bus.h"
#include "hardware/clock.h"
#include "hardware/hand_protocol.h"
#include "executor/momentum_observer.h"
#include "model/hand.h"

namespace vsg::hardware {

/// Configuration of the generic driver (the protocol's own settings live with the protocol).
struct CanHandDriverConfig {
  /// Model joint of each bus joint (bus joint b = group × joints_per_group + joint); empty:
  /// the protocol's default names.
  std::vector<std::string> joint_names;
  /// A cycle starts this long after the previous one even when a group's frame is missing.
  double cycle_deadline_s = 0.0045;
  /// A group without a plausible position frame for this long is stale (≈ 3 periods).
  double watchdog_timeout_s = 0.010;
  double info_timeout_s = 0.2;      ///< Configure waits this long for identity and serial
  double startup_timeout_s = 0.5;   ///< Activate waits this long for every group
  double velocity_cutoff_Hz = 40.0;  ///< VelocityFilter cut-off
  executor::MomentumObserverConfig observer{};
  /// Position jumps faster than this are discarded as corrupt [rad/s].
  double max_plausible_speed_rad_per_s = 30.0;
  double max_temperature_C = 70.0;        ///< a joint or board hotter than this stops the hand
  uint16_t temperature_period_ms = 100;   ///< periodic temperature frames, 0 = off
  double status_poll_period_s = 0.1;      ///< status requested this often, 0 = never
  int max_consecutive_tx_failures = 3;    ///< more failed torque sends in a row: fault
  /// More unknown frames (identifiers of no message of the protocol, 29-bit frames) than this
  /// within one second stop the hand (a communication fault naming the last frame and this
  /// rule); 0: they are only counted and reported (ReportDiagnostics).
  int max_unknown_frames_per_s = 0;
  Eigen::Vector3d g_H{0.0, 0.0, -model::kStandardGravity_m_per_s2};  ///< gravity in H
  /// Throws std::invalid_argument naming the field and the rule; `prefix` names the struct
  /// in the message ("CanHandDriverConfig", "AllegroDriverConfig").
  void Validate(const char* prefix = "CanHandDriverConfig") const;
};

/// Lifecycle state.
enum class DriverState : uint8_t { kUnconfigured, kInactive, kActive, kFault, kClosed };
/// The names of DriverState in logs and messages (model/enum_names.h).
inline constexpr auto kDriverStateNames = model::MakeEnumTable<DriverState>({
    {DriverState::kUnconfigured, "unconfigured"},
    {DriverState::kInactive, "inactive"},
    {DriverState::kActive, "active"},
    {DriverState::kFault, "fault"},
    {DriverState::kClosed, "closed"},
});
/// Name of a state ("unconfigured", "inactive", "active", "fault", "closed") (a name of the table:
/// a literal, so null-terminated; "unknown" outside the enumeration).
/// @note real-time safe
[[nodiscard]] const char* ToString(DriverState state) noexcept;

/// Outcome of a lifecycle transition (not in the cycle path; the message is for people).
struct LifecycleResult {
  bool ok = false;
  std::string message;
};

/// Counters of one driver (all since construction).
struct CanHandDriverStats {
  uint64_t cycles = 0;              ///< Read calls that returned a sample
  uint64_t complete_cycles = 0;     ///< cycles started by the last group's frame
  uint64_t deadline_cycles = 0;     ///< cycles started by the deadline (a group late)
  uint64_t position_frames = 0;
  uint64_t implausible_frames = 0;  ///< position frames discarded as corrupt
  uint64_t unknown_frames = 0;      ///< unknown identifiers (and 29-bit frames)
  uint64_t other_device_frames = 0;
  uint64_t foreign_commands = 0;    ///< host → hand commands from another node
  uint64_t bad_frames = 0;          ///< protocol identifiers with a wrong DLC or RTR
  uint64_t error_frames = 0;
  uint64_t status_frames = 0;
  uint64_t temperature_frames = 0;
  uint64_t torque_frames = 0;
  uint64_t tx_failures = 0;
  uint64_t commands_clamped = 0;    ///< Write calls with at least one value clamped
  uint64_t commands_rejected = 0;   ///< Write calls refused (size, non-finite)
  CanFrame last_unknown{};          ///< most recent unknown / bad frame
};

/// What the identity reply said (when it arrived).
struct HandIdentity {
  uint32_t hardware_version = 0;
  uint32_t firmware_version = 0;
  bool left_hand = false;
  double board_temperature_C = 0.0;
};

/// The driver. Not copyable; the bus, the hand and the clock must outlive it.
class CanHandDriver : public executor::HandInterface {
 public:
  /// Resolves the joint names in `hand`, computes the limits. `clock` is the monotonic time
  /// base of deadlines and the watchdog; `log` receives human-readable lines from lifecycle
  /// calls and ReportDiagnostics (never from Read/Write); may be null. Throws
  /// std::invalid_argument for an invalid config, a null protocol or a hand whose
  /// coordinates do not match the protocol's joints. @note not real-time safe
  CanHandDriver(CanBus* bus, const model::Hand& hand, std::unique_ptr<HandProtocol> protocol,
                CanHandDriverConfig config, const Clock* clock = &DefaultMonotonicClock(),
                std::function<void(const std::string&)> log = nullptr,
                const char* config_name = "CanHandDriverConfig");
  /// Closes the driver (servo off) unless already closed.
  ~CanHandDriver() override;
  CanHandDriver(const CanHandDriver&) = delete;
  CanHandDriver& operator=(const CanHandDriver&) = delete;

  // Lifecycle. @note not real-time safe
  LifecycleResult Configure();
  LifecycleResult Activate();
  LifecycleResult Deactivate();
  /// Zero torque, servo off, position stream off; always ends with the hand's servo off
  /// (as far as the bus lets frames out). Idempotent.
  void Close() noexcept;

  /// What the driver reports as measured torque: its momentum observer's external-torque
  /// estimate, for every protocol (the CAN hands it drives have no joint torque sensors).
  /// Build the executor's config with this kind.
  static constexpr model::TorqueSensing kTorqueKind = model::TorqueSensing::kExternalEstimate;

  // HandInterface. @note real-time safe
  int num_coordinates() const noexcept override { return joints_; }
  model::TorqueSensing torque_kind() const noexcept override { return kTorqueKind; }
  const executor::HandLimits& limits() const noexcept override { return limits_; }
  /// Gathers one cycle of position frames (waiting at most until the cycle deadline), runs
  /// the watchdog, and fills q, q̇ and τ̂_ext. kNoNewSample when no frame arrived before the
  /// deadline; kFault once a fault latched (zero torque and servo off were sent).
  executor::HandIoStatus Read(executor::HandState* state) noexcept override;
  /// Clamps τ_cmd to the effort limits and the protocol's caps and sends one torque frame per
  /// group. A wrong size or a non-finite entry: zero torque is sent instead, kRejected.
  executor::HandIoStatus Write(const Eigen::Ref<const model::HandVector>& tau_cmd_N_m) noexcept
      override;
  executor::HandFault fault() const noexcept override { return fault_; }

  /// Sets gravity in the hand frame (the arm moved the hand). @note real-time safe
  void set_gravity_H(const Eigen::Vector3d& g_H) noexcept { config_.g_H = g_H; }

  [[nodiscard]] const HandProtocol& protocol() const noexcept { return *protocol_; }
  [[nodiscard]] CanBus* bus() const noexcept { return bus_; }
  [[nodiscard]] DriverState state() const noexcept { return state_; }
  /// Why the driver faulted ("finger 2 (ring): no position frame for 10.0 ms", …), "" if not.
  [[nodiscard]] const char* fault_reason() const noexcept { return fault_reason_; }
  [[nodiscard]] const CanHandDriverStats& stats() const noexcept { return stats_; }
  /// Identity and serial replies, when they arrived.
  [[nodiscard]] bool has_identity() const noexcept { return has_identity_; }
  [[nodiscard]] const HandIdentity& identity() const noexcept { return identity_; }
  [[nodiscard]] bool has_serial() const noexcept { return has_serial_; }
  /// Serial text up to its first NUL ("" when no reply). @note not real-time safe
  [[nodiscard]] std::string serial_text() const;
  [[nodiscard]] const std::array<char, 16>& serial_bytes() const noexcept { return serial_; }
  /// Joint positions [rad] when Activate succeeded (the pose to hold).
  [[nodiscard]] const model::HandVector& activation_q() const noexcept { return activation_q_; }
  /// Model coordinate of bus joint b.
  [[nodiscard]] int coordinate_of(int bus_joint) const noexcept { return coordinate_[bus_joint]; }
  /// Wall-clock receive time of the frame that started the last cycle [ns] and the time the
  /// last torque frame of the cycle was sent [ns]; their difference is the cycle latency.
  [[nodiscard]] int64_t cycle_rx_wall_ns() const noexcept { return cycle_rx_wall_ns_; }
  [[nodiscard]] int64_t cycle_tx_wall_ns() const noexcept { return cycle_tx_wall_ns_; }
  /// Torque actually commanded in the last cycle, after clamping [N·m].
  [[nodiscard]] const model::HandVector& tau_applied_N_m() const noexcept { return tau_applied_; }

  /// Logs (through the log callback) what changed since the previous report: unknown and bad
  /// frames with the last one, implausible frames, deadline cycles, tx failures. Call it at a
  /// bounded rate (the real-time loop does so once a second). @note not real-time safe
  void ReportDiagnostics();

 private:
  void Process(const CanFrame& frame) noexcept;
  void ProcessPosition(const HandMessage& m, const CanFrame& frame) noexcept;
  void Fault(executor::HandFault kind, const char* reason) noexcept;
  /// A communication fault from the bus: "IFACE: what[: status]".
  void BusFault(const char* what, BusStatus status) noexcept;
  void CountUnknown(const CanFrame& frame, const char* reason) noexcept;
  void EmergencyStop() noexcept;
  bool SendZeroTorque() noexcept;
  bool SendFrame(const CanFrame& frame) noexcept;
  bool AllFresh() const noexcept;
  bool AnyFresh() const noexcept;
  void Log(const std::string& line) const noexcept;
  void PumpFor(double seconds, const std::function<bool()>& done);

  CanBus* bus_;
  const model::Hand* hand_;
  std::unique_ptr<HandProtocol> protocol_;
  CanHandDriverConfig config_;
  const Clock* clock_;
  std::function<void(const std::string&)> log_;
  int groups_ = 0;
  int per_group_ = 0;
  int joints_ = 0;
  std::array<int, model::kMaxHandDofs> coordinate_{};
  executor::HandLimits limits_;
  executor::VelocityFilter velocity_;
  executor::MomentumObserver observer_;

  DriverState state_ = DriverState::kUnconfigured;
  executor::HandFault fault_ = executor::HandFault::kNone;
  const char* fault_reason_ = "";
  char fault_text_[160] = {};
  bool servo_on_ = false;

  model::HandVector q_;
  model::HandVector tau_applied_;
  model::HandVector activation_q_;
  std::array<bool, kMaxProtocolGroups> fresh_{};
  std::array<bool, kMaxProtocolGroups> seen_{};
  std::array<int64_t, kMaxProtocolGroups> last_frame_ns_{};    // monotonic, driver clock
  std::array<int64_t, kMaxProtocolGroups> last_frame_ts_ns_{};  // frame timestamps
  int64_t cycle_start_ns_ = 0;
  int64_t last_sample_ns_ = 0;
  int64_t last_status_request_ns_ = 0;
  int64_t latest_rx_wall_ns_ = 0;
  int64_t cycle_rx_wall_ns_ = 0;
  int64_t cycle_tx_wall_ns_ = 0;
  int consecutive_tx_failures_ = 0;
  int64_t unknown_window_start_ns_ = 0;
  int unknown_in_window_ = 0;

  bool has_identity_ = false;
  bool has_serial_ = false;
  HandIdentity identity_{};
  std::array<char, 16> serial_{};
  CanHandDriverStats stats_{};
  CanHandDriverStats reported_{};
  int64_t last_report_ns_ = 0;
};

}  // namespace vsg::hardware
