#pragma once
/// @file
/// The Allegro Hand V4 driver: a lifecycle like ros2_control's hardware components
/// (configure → activate → cycle → deactivate → close) on any CanBus, implementing the
/// executor's HandInterface.
///
///  - Configure: flush the bus, servo off, request information and serial (their replies are
///    logged, never required), limits from the model and the configured PWM caps, which do not
///    depend on the information reply.
///  - Activate: position frames every 3 ms, wait for all four fingers, zero torque, servo on;
///    the activation pose is what a hold controller keeps (HoldController in rt_loop.h).
///  - Cycle: Read gathers the position frames of one period — a cycle starts when all four
///    fingers' frames have arrived or on a deadline — and returns q, filtered q̇ and a
///    momentum-observer estimate of the external torque; Write clamps and sends four torque
///    frames.
///  - Deactivate: zero torque, servo off. Close: the same, then the position stream off.
///
/// Safety: per-finger staleness watchdog (stale → zero torque in the same cycle, then servo
/// off); non-finite commands are never sent (zero torque instead), every command is clamped to
/// the effort limits and the per-joint PWM caps; implausible position jumps are discarded;
/// status faults, over-temperature, error-passive and bus-off stop the hand; unknown frames
/// are counted and reported at a bounded rate by ReportDiagnostics().

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "executor/hand_interface.h"
#include "hardware/allegro_codec.h"
#include "hardware/can_bus.h"
#include "hardware/clock.h"
#include "hardware/momentum_observer.h"
#include "model/hand.h"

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
  Eigen::Vector3d g_H{0.0, 0.0, -model::kStandardGravity_m_per_s2};  ///< gravity in H
  /// Throws std::invalid_argument naming the field and the rule.
  void Validate() const;
};

/// Lifecycle state.
enum class DriverState : uint8_t { kUnconfigured, kInactive, kActive, kFault, kClosed };
[[nodiscard]] const char* ToString(DriverState state) noexcept;

/// Outcome of a lifecycle transition (not in the cycle path; the message is for people).
struct LifecycleResult {
  bool ok = false;
  std::string message;
};

/// Counters of one driver (all since construction).
struct AllegroDriverStats {
  uint64_t cycles = 0;              ///< Read calls that returned a sample
  uint64_t complete_cycles = 0;     ///< cycles started by the fourth finger's frame
  uint64_t deadline_cycles = 0;     ///< cycles started by the deadline (a finger late)
  uint64_t position_frames = 0;
  uint64_t implausible_frames = 0;  ///< position frames discarded as corrupt
  uint64_t unknown_frames = 0;      ///< unknown identifiers (and 29-bit frames)
  uint64_t other_device_frames = 0;
  uint64_t foreign_commands = 0;    ///< host → hand commands from another node
  uint64_t bad_frames = 0;          ///< Allegro identifiers with a wrong DLC or RTR
  uint64_t error_frames = 0;
  uint64_t status_frames = 0;
  uint64_t temperature_frames = 0;
  uint64_t torque_frames = 0;
  uint64_t tx_failures = 0;
  uint64_t commands_clamped = 0;    ///< Write calls with at least one value clamped
  uint64_t commands_rejected = 0;   ///< Write calls refused (size, non-finite)
  CanFrame last_unknown{};          ///< most recent unknown / bad frame
};

/// The driver. Not copyable; the bus, the hand and the clock must outlive it.
class AllegroDriver final : public executor::HandInterface {
 public:
  /// Resolves the joint names in `hand` (16 coordinates), computes the limits. `clock` is the
  /// monotonic time base of deadlines and the watchdog; `log` receives human-readable lines
  /// from lifecycle calls and ReportDiagnostics (never from Read/Write); may be null.
  /// Throws std::invalid_argument for an invalid config or a hand without those joints.
  /// @note not real-time safe
  AllegroDriver(CanBus* bus, const model::Hand& hand, AllegroDriverConfig config,
                const Clock* clock = &DefaultMonotonicClock(),
                std::function<void(const std::string&)> log = nullptr);
  /// Closes the driver (servo off) unless already closed.
  ~AllegroDriver() override;
  AllegroDriver(const AllegroDriver&) = delete;
  AllegroDriver& operator=(const AllegroDriver&) = delete;

  // Lifecycle. @note not real-time safe
  LifecycleResult Configure();
  LifecycleResult Activate();
  LifecycleResult Deactivate();
  /// Zero torque, servo off, position stream off; always ends with the hand's servo off
  /// (as far as the bus lets frames out). Idempotent.
  void Close() noexcept;

  // HandInterface. @note real-time safe
  int num_coordinates() const noexcept override { return kAllegroJoints; }
  executor::TorqueKind torque_kind() const noexcept override {
    return executor::TorqueKind::kExternalEstimate;
  }
  const executor::HandLimits& limits() const noexcept override { return limits_; }
  /// Gathers one cycle of position frames (waiting at most until the cycle deadline), runs
  /// the watchdog, and fills q, q̇ and τ̂_ext. kNoNewSample when no frame arrived before the
  /// deadline; kFault once a fault latched (zero torque and servo off were sent).
  executor::HandIoStatus Read(executor::HandState* state) noexcept override;
  /// Clamps τ_cmd to the effort limits and PWM caps and sends the four torque frames.
  /// A wrong size or a non-finite entry: zero torque is sent instead, kRejected.
  executor::HandIoStatus Write(const Eigen::Ref<const model::HandVector>& tau_cmd_N_m) noexcept
      override;
  executor::HandFault fault() const noexcept override { return fault_; }

  /// Sets gravity in the hand frame (the arm moved the hand). @note real-time safe
  void set_gravity_H(const Eigen::Vector3d& g_H) noexcept { config_.g_H = g_H; }

  [[nodiscard]] DriverState state() const noexcept { return state_; }
  /// Why the driver faulted ("finger 2 (ring): no position frame for 10.0 ms", …), "" if not.
  [[nodiscard]] const char* fault_reason() const noexcept { return fault_reason_; }
  [[nodiscard]] const AllegroDriverStats& stats() const noexcept { return stats_; }
  /// Information and serial replies, when they arrived.
  [[nodiscard]] bool has_information() const noexcept { return has_information_; }
  [[nodiscard]] const AllegroInformation& information() const noexcept { return information_; }
  [[nodiscard]] const AllegroSerial& serial() const noexcept { return serial_; }
  /// Joint positions [rad] when Activate succeeded (the pose to hold).
  [[nodiscard]] const model::HandVector& activation_q() const noexcept { return activation_q_; }
  /// Model coordinate of bus joint b (4 f + j).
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
  void ProcessPosition(const AllegroPosition& p, const CanFrame& frame) noexcept;
  void Fault(executor::HandFault kind, const char* reason) noexcept;
  void EmergencyStop() noexcept;
  bool SendZeroTorque() noexcept;
  bool SendFrame(const CanFrame& frame) noexcept;
  bool AllFresh() const noexcept;
  void Log(const std::string& line) const noexcept;
  void PumpFor(double seconds, const std::function<bool()>& done);

  CanBus* bus_;
  const model::Hand* hand_;
  AllegroDriverConfig config_;
  const Clock* clock_;
  std::function<void(const std::string&)> log_;
  AllegroCodec codec_;
  std::array<int, kAllegroJoints> coordinate_{};
  executor::HandLimits limits_;
  VelocityFilter velocity_;
  MomentumObserver observer_;

  DriverState state_ = DriverState::kUnconfigured;
  executor::HandFault fault_ = executor::HandFault::kNone;
  const char* fault_reason_ = "";
  char fault_text_[96] = {};
  bool servo_on_ = false;

  model::HandVector q_;
  model::HandVector tau_applied_;
  model::HandVector activation_q_;
  std::array<bool, kAllegroFingers> fresh_{};
  std::array<bool, kAllegroFingers> seen_{};
  std::array<int64_t, kAllegroFingers> last_frame_ns_{};    // monotonic, driver clock
  std::array<int64_t, kAllegroFingers> last_frame_ts_ns_{};  // frame timestamps
  int64_t cycle_start_ns_ = 0;
  int64_t last_sample_ns_ = 0;
  int64_t last_status_request_ns_ = 0;
  int64_t latest_rx_wall_ns_ = 0;
  int64_t cycle_rx_wall_ns_ = 0;
  int64_t cycle_tx_wall_ns_ = 0;
  int consecutive_tx_failures_ = 0;

  bool has_information_ = false;
  bool has_serial_ = false;
  AllegroInformation information_{};
  AllegroSerial serial_{};
  AllegroDriverStats stats_{};
  AllegroDriverStats reported_{};
  int64_t last_report_ns_ = 0;
};

}  // namespace vsg::hardware
