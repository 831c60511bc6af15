#include "sim/sim_hand.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/validate.h"

namespace vsg::sim {

void SimHandSensing::Validate() const {
  if (kind == model::TorqueSensing::kNone) {
    throw std::invalid_argument(
        "SimHandSensing: kind = none: a hand without torque sensing cannot detect contact");
  }
  model::RequireNonNegative("SimHandSensing", "position_resolution_rad", position_resolution_rad);
  model::RequirePositive("SimHandSensing", "velocity_cutoff_Hz", velocity_cutoff_Hz);
  observer.Validate();
}

SimHandSensing SensingFor(const model::Hand& hand, const ActuatorConfig& actuator,
                          std::optional<model::TorqueSensing> kind) {
  const model::HandTraits& traits = hand.traits();
  SimHandSensing s;
  s.kind = kind.value_or(traits.torque_sensing);
  if (s.kind == model::TorqueSensing::kNone) {
    throw std::invalid_argument("hand '" + hand.name() + "': torque sensing is 'none' (traits " +
                                traits.source +
                                "): the executor cannot detect contact, so it cannot be simulated");
  }
  s.position_resolution_rad = traits.joint_position_resolution_rad;
  // The driver is configured with the hand's drive model; in simulation that model is the
  // plant's own, so the observer neglects only what its model leaves out (the Coriolis terms).
  s.observer.rotor_inertia_kg_m2 = actuator.rotor_inertia_kg_m2;
  s.observer.viscous_friction_N_m_s_per_rad = actuator.viscous_friction_N_m_s_per_rad;
  s.observer.coulomb_friction_N_m = actuator.coulomb_friction_N_m;
  s.observer.coulomb_velocity_rad_per_s = actuator.coulomb_velocity_rad_per_s;
  return s;
}

namespace {

SimHandSensing DefaultSensing(const Plant& plant, model::TorqueSensing kind) {
  return SensingFor(plant.hand(), plant.config().actuator, kind);
}

}  // namespace

SimHand::SimHand(Plant& plant, model::TorqueSensing kind)
    : SimHand(plant, DefaultSensing(plant, kind)) {
  sensing_.position_resolution_rad = 0.0;  // this constructor reads exact positions
}

SimHand::SimHand(Plant& plant, const SimHandSensing& sensing)
    : plant_(&plant),
      sensing_(sensing),
      kind_(sensing.kind),
      velocity_(plant.hand().num_coordinates(), sensing.velocity_cutoff_Hz),
      observer_(plant.hand(), sensing.observer) {
  sensing_.Validate();
  const model::Hand& hand = plant.hand();
  const int n = hand.num_coordinates();
  limits_.lower_rad = hand.lower_limits();
  limits_.upper_rad = hand.upper_limits();
  limits_.effort_N_m = hand.effort_limits();
  limits_.velocity_rad_per_s.resize(n);
  for (int k = 0; k < n; ++k) {
    limits_.velocity_rad_per_s[k] = hand.coordinate_joint(k).velocity_limit;
  }
  clamped_.setZero(n);
  q_read_.setZero(n);
}

SimHand::SimHand(const SimHand& other, Plant& plant)
    : plant_(&plant),
      sensing_(other.sensing_),
      kind_(other.kind_),
      limits_(other.limits_),
      velocity_(other.velocity_),
      observer_(other.observer_, plant.hand()),
      q_read_(other.q_read_),
      clamped_(other.clamped_),
      last_read_t_s_(other.last_read_t_s_),
      fault_(other.fault_) {}

int SimHand::num_coordinates() const noexcept { return plant_->hand().num_coordinates(); }

executor::HandIoStatus SimHand::Read(executor::HandState* state) noexcept {
  if (fault_ != executor::HandFault::kNone) {
    state->valid = false;
    return executor::HandIoStatus::kFault;
  }
  const PlantSample& s = plant_->sample();
  if (s.t_s <= last_read_t_s_) {
    state->valid = false;
    return executor::HandIoStatus::kNoNewSample;
  }
  const double dt_s = last_read_t_s_ >= 0.0 ? s.t_s - last_read_t_s_ : 0.0;
  last_read_t_s_ = s.t_s;
  const double res = sensing_.position_resolution_rad;
  for (int k = 0; k < q_read_.size(); ++k) {
    q_read_[k] = res > 0.0 ? res * std::round(s.q[k] / res) : s.q[k];
  }
  state->t_s = s.t_s;
  state->q = q_read_;
  state->g_H = plant_->g_H();
  if (kind_ == model::TorqueSensing::kJointTorqueSensor) {
    state->qd = s.qd;
    state->tau_measured = s.tau_sensor;
  } else if (sensing_.ideal_estimate) {
    state->qd = s.qd;
    state->tau_measured = s.tau_ext_estimate;
  } else {
    // As a CAN driver does it (hardware/can_hand_driver.cc): the velocity from the rounded
    // positions, the observer on the torque applied over the interval that just ended.
    for (int k = 0; k < q_read_.size(); ++k) velocity_.Update(k, q_read_[k], dt_s);
    (void)observer_.Update(dt_s, q_read_, velocity_.velocities(), s.tau_applied, state->g_H);
    state->qd = velocity_.velocities();
    state->tau_measured = observer_.tau_ext_N_m();
  }
  state->tau_kind = kind_;
  state->valid = true;
  return executor::HandIoStatus::kOk;
}

executor::HandIoStatus SimHand::Write(const Eigen::Ref<const model::HandVector>& tau) noexcept {
  if (fault_ != executor::HandFault::kNone) return executor::HandIoStatus::kFault;
  if (tau.size() != clamped_.size() || !tau.allFinite()) return executor::HandIoStatus::kRejected;
  for (int k = 0; k < clamped_.size(); ++k) {
    clamped_[k] = std::clamp(tau[k], -limits_.effort_N_m[k], limits_.effort_N_m[k]);
  }
  return plant_->SetTorqueCommand(clamped_) ? executor::HandIoStatus::kOk
                                            : executor::HandIoStatus::kRejected;
}

StepStatus SimHand::Advance() {
  const StepStatus st = plant_->Step();
  if (st != StepStatus::kOk) fault_ = executor::HandFault::kInternal;
  return st;
}

}  // namespace vsg::sim
