#pragma once
/// @file
/// SimHand: the simulated plant behind the executor's HandInterface. One control cycle is
/// Read → executor Update → Write → Advance (the plant integrates one control period with the
/// written torques held; the integrator is not restarted, see Plant).

#include "executor/hand_interface.h"
#include "sim/plant.h"

namespace vsg::sim {

/// HandInterface over a Plant (which must outlive it). With TorqueSensing::kJointTorqueSensor the
/// state carries the noisy joint torque sensor τ_s (the DLR/HIT II); with kExternalEstimate the
/// noisy ideal-observer external torque (a hand without torque sensors, e.g. the Allegro).
class SimHand final : public executor::HandInterface {
 public:
  explicit SimHand(Plant& plant,
                   model::TorqueSensing kind = model::TorqueSensing::kJointTorqueSensor);

  int num_coordinates() const noexcept override;
  model::TorqueSensing torque_kind() const noexcept override { return kind_; }
  const executor::HandLimits& limits() const noexcept override { return limits_; }
  /// The plant's latest sample; kNoNewSample if the plant has not advanced since the last Read,
  /// kFault after the plant diverged.
  /// @note real-time safe
  executor::HandIoStatus Read(executor::HandState* state) noexcept override;
  /// Rejects a wrong size or a non-finite entry; clamps to the effort limits.
  /// @note real-time safe
  executor::HandIoStatus Write(const Eigen::Ref<const model::HandVector>& tau_cmd_N_m) noexcept
      override;
  /// kInternal once the plant diverged, else kNone.
  executor::HandFault fault() const noexcept override { return fault_; }

  /// Advances the plant one control period (the "wait for the next cycle" of a real loop).
  /// @note not real-time safe (it is the simulation)
  StepStatus Advance();

  Plant& plant() { return *plant_; }

 private:
  Plant* plant_;
  model::TorqueSensing kind_;
  executor::HandLimits limits_;
  model::HandVector clamped_;
  double last_read_t_s_{-1.0};
  executor::HandFault fault_{executor::HandFault::kNone};
};

}  // namespace vsg::sim
