#pragma once
/// @file
/// SimHand: the simulated plant behind the executor's HandInterface. One control cycle is
/// Read → executor Update → Write → Advance (the plant integrates one control period with the
/// written torques held; the integrator is not restarted, see Plant).

#include <optional>

#include "executor/hand_interface.h"
#include "executor/momentum_observer.h"
#include "sim/plant.h"

namespace vsg::sim {

/// What the simulated hand's sensing delivers to the controller, as the real hand's would.
struct SimHandSensing {
  /// kJointTorqueSensor: the plant's noisy joint torque sensor τ_s (the DLR/HIT II).
  /// kExternalEstimate: no torque sensor; the external torque is estimated from the joint
  /// positions and the applied torque by the momentum observer a CAN driver runs
  /// (executor/momentum_observer.h), the velocities are that driver's filtered position
  /// differences (the Allegro). kNone is refused (nothing to detect contact with).
  model::TorqueSensing kind{model::TorqueSensing::kJointTorqueSensor};
  /// The readings' joint position resolution [rad], ≥ 0; 0: exact. The positions the controller
  /// (and, for kExternalEstimate, the velocity filter) gets are rounded to multiples of it.
  double position_resolution_rad{0.0};
  /// kExternalEstimate: the velocity filter's cut-off [Hz], the CAN driver's default
  /// (hardware/can_hand_driver.h CanHandDriverConfig::velocity_cutoff_Hz).
  double velocity_cutoff_Hz{40.0};
  /// kExternalEstimate: the observer. Its K_O is the driver's default (60 /s); its drive model
  /// should be the plant's (SensingFor sets it so), as a driver is configured with the hand's
  /// drive model: the estimate then errs by its lag, the position rounding and the plant terms
  /// the observer neglects (Coriolis), not by a drive model error a real hand would add.
  executor::MomentumObserverConfig observer{};
  /// kExternalEstimate, a test reference: the plant's ideal observer instead (its first-order
  /// low-pass of the true external torque plus the sensor noise, PlantSample::tau_ext_estimate)
  /// with the exact velocities: what the true external torque says, for comparison.
  bool ideal_estimate{false};
  /// @throws std::invalid_argument naming the field and its rule.
  void Validate() const;
};

/// The sensing of `hand` as its traits describe it (kind, position resolution), with the
/// observer modelling `actuator` (the plant's drives). `kind` overrides the traits' kind.
/// @throws std::invalid_argument when the kind is kNone, naming the hand and its traits' source.
SimHandSensing SensingFor(const model::Hand& hand, const ActuatorConfig& actuator,
                          std::optional<model::TorqueSensing> kind = std::nullopt);

/// HandInterface over a Plant (which must outlive it), sensing as SimHandSensing says.
class SimHand final : public executor::HandInterface {
 public:
  /// Exact positions; kExternalEstimate with the observer modelling the plant's drives.
  explicit SimHand(Plant& plant,
                   model::TorqueSensing kind = model::TorqueSensing::kJointTorqueSensor);
  /// @throws std::invalid_argument for an invalid `sensing` (SimHandSensing::Validate).
  SimHand(Plant& plant, const SimHandSensing& sensing);
  /// A copy of `other`'s sensing state (velocity filter, observer) reading `plant` instead: for
  /// a fork of other's plant, so the estimate continues across the fork as on one hand.
  SimHand(const SimHand& other, Plant& plant);
  SimHand(const SimHand&) = delete;
  SimHand& operator=(const SimHand&) = delete;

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
  SimHandSensing sensing_;
  model::TorqueSensing kind_;
  executor::HandLimits limits_;
  executor::VelocityFilter velocity_;
  executor::MomentumObserver observer_;
  model::HandVector q_read_;
  model::HandVector clamped_;
  double last_read_t_s_{-1.0};
  executor::HandFault fault_{executor::HandFault::kNone};
};

}  // namespace vsg::sim
