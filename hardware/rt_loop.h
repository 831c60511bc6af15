#pragma once
/// @file
/// The real-time loop of a CAN hand driver (can_hand_driver.h, any protocol): driven by the
/// hand's position frames (the driver's Read returns when every finger's frame arrived or on
/// its deadline; 333 Hz on the Allegro), then the controller's Update, then the driver's Write
/// (clamp, one torque frame per finger). SCHED_FIFO and
/// locked memory where permitted; per-cycle latency (position frame received → last torque
/// frame sent) and period jitter are measured and reported. A clean shutdown on SIGINT or
/// SIGTERM always ends with servo off (CanHandDriver::Close).
///
/// Also: a CanBus decorator that records every frame of a session in the candump -l format.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "executor/executor.h"
#include "executor/hand_interface.h"
#include "hardware/can_hand_driver.h"
#include "hardware/can_bus.h"
#include "hardware/can_log.h"
#include "model/chain_dynamics.h"
#include "model/hand.h"

namespace vsg::hardware {

/// What computes the torque command in each cycle.
class CycleController {
 public:
  virtual ~CycleController() = default;
  /// Computes tau (num_coordinates entries) from a valid state. Returns false on a fault
  /// (the loop then stops; tau is ignored). @note real-time safe
  virtual bool Update(const executor::HandState& state, model::HandVector* tau) noexcept = 0;
};

/// Holds a pose: τ = −τ_g(q) + K (q_hold − q) − D q̇. The pose is the first state it sees
/// (the activation pose) unless set.
class HoldController final : public CycleController {
 public:
  /// Gains ≥ 0 and finite, else std::invalid_argument. The hand must outlive the controller.
  HoldController(const model::Hand& hand, double stiffness_N_m_per_rad = 0.3,
                 double damping_N_m_s_per_rad = 0.005);
  bool Update(const executor::HandState& state, model::HandVector* tau) noexcept override;
  /// Sets the pose to hold (num_coordinates entries). @note real-time safe
  void set_target(const Eigen::Ref<const model::HandVector>& q) noexcept {
    target_ = q;
    has_target_ = true;
  }
  [[nodiscard]] const model::HandVector& target() const noexcept { return target_; }

 private:
  model::ChainDynamics dynamics_;
  double k_;
  double d_;
  bool has_target_ = false;
  model::HandVector target_;
};

/// Runs the grasp executor as the cycle's controller.
class ExecutorController final : public CycleController {
 public:
  explicit ExecutorController(executor::GraspExecutor* executor) : executor_(executor) {}
  bool Update(const executor::HandState& state, model::HandVector* tau) noexcept override {
    last_status_ = executor_->Update(state, tau);
    return !executor::IsFault(last_status_);
  }
  [[nodiscard]] executor::ExecutorStatus last_status() const noexcept { return last_status_; }

 private:
  executor::GraspExecutor* executor_;
  executor::ExecutorStatus last_status_ = executor::ExecutorStatus::kOk;
};

/// Options of the loop.
struct RtLoopConfig {
  double duration_s = 0.0;          ///< stop after this long; 0 = until stopped
  bool realtime = true;             ///< try SCHED_FIFO and mlockall
  int priority = 80;                ///< SCHED_FIFO priority 1..99
  double diagnostics_period_s = 1.0;  ///< driver diagnostics logged at most this often
  /// A period longer than this many nominal periods (the protocol's position period, 3 ms on
  /// the Allegro) counts as a missed cycle.
  double missed_period_factor = 1.5;
  size_t max_samples = 1 << 17;     ///< latency/period samples kept (preallocated)
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// What the loop measured.
struct RtLoopReport {
  uint64_t cycles = 0;          ///< controller updates and writes
  uint64_t missed_cycles = 0;   ///< periods > factor × period, deadline cycles, empty reads
  double duration_s = 0.0;
  double period_mean_ms = 0.0;
  double period_jitter_us = 0.0;   ///< standard deviation of the period
  double period_max_ms = 0.0;
  double latency_p50_us = 0.0;     ///< position frame received → last torque frame sent
  double latency_p99_us = 0.0;
  double latency_max_us = 0.0;
  bool realtime_scheduling = false;
  bool memory_locked = false;
  std::string realtime_note;       ///< why SCHED_FIFO / mlockall were not possible
  std::string stop_reason;         ///< "duration reached", "signal", "controller fault", …
  executor::HandFault fault = executor::HandFault::kNone;
};

/// Multi-line text of a report.
[[nodiscard]] std::string FormatRtLoopReport(const RtLoopReport& report);

/// Runs the loop on an active driver until the duration passed, *stop became true, the
/// driver faulted or the controller failed; then deactivates and closes the driver (servo
/// off). @note not real-time safe itself; the cycle inside allocates nothing
[[nodiscard]] RtLoopReport RunRtLoop(CanHandDriver* driver, CycleController* controller,
                                     const RtLoopConfig& config,
                                     const std::atomic<bool>* stop = nullptr);

/// Catches SIGINT and SIGTERM for its lifetime and raises requested(); restores the previous
/// handlers on destruction. Only one instance may exist at a time (std::logic_error).
class ShutdownSignals {
 public:
  ShutdownSignals();
  ~ShutdownSignals();
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;
  [[nodiscard]] const std::atomic<bool>& requested() const noexcept;
  /// The signal number that arrived, 0 if none.
  [[nodiscard]] int signal_number() const noexcept;
};

/// A CanBus that forwards to another and records every frame sent (with the wall-clock send
/// time) and received (with its receive timestamp) to a CanRecorder, so a session can be
/// replayed with canplayer or `vsgrasp` later. @note real-time safe (the recorder never blocks)
class RecordingBus final : public CanBus {
 public:
  /// `inner` and `recorder` must outlive this object.
  RecordingBus(CanBus* inner, CanRecorder* recorder) : inner_(inner), recorder_(recorder) {}
  BusStatus Send(const CanFrame& frame) noexcept override;
  BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept override;
  BusHealth health() const noexcept override { return inner_->health(); }
  const char* interface_name() const noexcept override { return inner_->interface_name(); }
  BusStatus Restart() noexcept override { return inner_->Restart(); }

 private:
  CanBus* inner_;
  CanRecorder* recorder_;
};

}  // namespace vsg::hardware
