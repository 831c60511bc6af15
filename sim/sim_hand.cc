#include "sim/sim_hand.h"

#include <algorithm>

namespace vsg::sim {

SimHand::SimHand(Plant& plant, model::TorqueSensing kind) : plant_(&plant), kind_(kind) {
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
}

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
  last_read_t_s_ = s.t_s;
  state->t_s = s.t_s;
  state->q = s.q;
  state->qd = s.qd;
  state->tau_measured =
      kind_ == model::TorqueSensing::kJointTorqueSensor ? s.tau_sensor : s.tau_ext_estimate;
  state->tau_kind = kind_;
  state->g_H = plant_->g_H();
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
