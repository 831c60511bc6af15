// The Simbody-backed Allegro emulator (see sim_emulator.h).

#include "cli/sim_emulator.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace vsg::cli {

using Eigen::Isometry3d;
using Eigen::Vector3d;

sim::PlantConfig AllegroSimPlantConfig() {
  sim::PlantConfig c;
  c.actuator.rotor_inertia_kg_m2 = 1e-4;
  c.actuator.viscous_friction_N_m_s_per_rad = 0.01;
  c.actuator.coulomb_friction_N_m = 0.02;
  c.control_period_s = 0.001;
  return c;
}

SimAllegroPlant::SimAllegroPlant(sim::Plant* plant,
                                 const std::array<std::string, hardware::kAllegroJoints>& joint_names)
    : plant_(plant) {
  if (plant_ == nullptr) throw std::invalid_argument("SimAllegroPlant: plant must not be null");
  const model::Hand& hand = plant_->hand();
  for (int b = 0; b < hardware::kAllegroJoints; ++b) {
    const std::optional<int> k = hand.FindCoordinate(joint_names[b]);
    if (!k) {
      throw std::invalid_argument("SimAllegroPlant: hand '" + hand.name() +
                                  "' has no actuated joint '" + joint_names[b] + "' (bus joint " +
                                  std::to_string(b) + ")");
    }
    coordinate_[b] = *k;
  }
  tau_ = model::HandVector::Zero(hand.num_coordinates());
}

void SimAllegroPlant::Step(double dt_s, const hardware::AllegroJointArray& tau_Nm) noexcept {
  if (diverged_) return;
  bool any = false;
  for (int b = 0; b < hardware::kAllegroJoints; ++b) {
    tau_[coordinate_[b]] = tau_Nm[b];
    any = any || tau_Nm[b] != 0.0;
  }
  if (!started_) {
    if (!any) return;  // the simulation starts when the servo first applies torque
    started_ = true;
  }
  if (!plant_->SetTorqueCommand(tau_)) return;
  const double period = plant_->config().control_period_s;
  pending_s_ += dt_s;
  while (pending_s_ >= period * (1.0 - 1e-9)) {
    pending_s_ -= period;
    try {
      if (plant_->Step() != sim::StepStatus::kOk) {
        diverged_ = true;
        return;
      }
    } catch (...) {
      diverged_ = true;
      return;
    }
  }
}

double SimAllegroPlant::q(int bus_joint) const noexcept {
  return plant_->sample().q[coordinate_[bus_joint]];
}

void SimEmulatorConfig::Validate() const {
  plant.Validate();
  emulator.Validate();
  auto finite = [](const Isometry3d& X) { return X.matrix().allFinite(); };
  if (!finite(X_WH)) throw std::invalid_argument("SimEmulatorConfig.X_WH must be finite");
  if (!finite(X_WO)) throw std::invalid_argument("SimEmulatorConfig.X_WO must be finite");
  if (!q_initial.allFinite()) throw std::invalid_argument("SimEmulatorConfig.q_initial must be finite");
  if (!std::isfinite(lift_height_m) || lift_height_m <= 0.0) {
    throw std::invalid_argument("SimEmulatorConfig.lift_height_m must be finite and > 0");
  }
  if (!std::isfinite(lift_duration_s) || lift_duration_s <= 0.0) {
    throw std::invalid_argument("SimEmulatorConfig.lift_duration_s must be finite and > 0");
  }
}

SimEmulatorConfig SimEmulatorConfigFromPlan(const model::GraspPlan& plan, const model::Hand& hand) {
  SimEmulatorConfig c;
  c.X_WH = plan.arm.X_WH_grasp;
  c.X_WO = plan.arm.X_WH_grasp * plan.X_HO;
  c.q_initial = (hand.lower_limits() + hand.upper_limits()) / 2;
  for (const auto& [joint, value] : plan.preshape) {
    const std::optional<int> k = hand.FindCoordinate(joint);
    if (!k) {
      throw std::invalid_argument("plan preshape: hand '" + hand.name() +
                                  "' has no actuated joint '" + joint + "'");
    }
    c.q_initial[*k] = value;
  }
  c.lift_height_m = plan.arm.lift_height_m;
  c.lift_duration_s = plan.arm.lift_duration_s;
  return c;
}

SimEmulator::SimEmulator(hardware::CanBus* bus, const model::Hand& hand, const model::Object& object,
                         SimEmulatorConfig config, const hardware::Clock* clock)
    : config_(std::move(config)) {
  config_.emulator.substep_s = config_.plant.control_period_s;
  config_.Validate();
  sim::PlantInitialState initial;
  initial.X_WH = config_.X_WH;
  initial.X_WO = config_.X_WO;
  initial.q = config_.q_initial;
  plant_ = std::make_unique<sim::Plant>(hand, object, config_.plant, initial);
  const hardware::ModelAllegroPlantConfig names;  // the bus order of the joints
  adapter_ = std::make_unique<SimAllegroPlant>(plant_.get(), names.joint_names);
  emulator_ = std::make_unique<hardware::AllegroEmulator>(bus, adapter_.get(), config_.emulator, clock);
  p_WO0_ = plant_->X_WO().translation();
  p_WH0_ = plant_->X_WH().translation();
}

SimEmulator::~SimEmulator() = default;

void SimEmulator::Step() noexcept { emulator_->Step(); }

void SimEmulator::Run(double duration_s, const std::atomic<bool>* stop) {
  emulator_->Run(duration_s, stop);
}

void SimEmulator::StartLift() {
  const Vector3d target = plant_->X_WH().translation() + Vector3d(0, 0, config_.lift_height_m);
  (void)plant_->MoveArm(target, config_.lift_duration_s);
}

double SimEmulator::object_rise_m() const { return plant_->X_WO().translation().z() - p_WO0_.z(); }

double SimEmulator::object_displacement_m() const {
  return (plant_->X_WO().translation() - p_WO0_).head<2>().norm();
}

double SimEmulator::palm_rise_m() const { return plant_->X_WH().translation().z() - p_WH0_.z(); }

}  // namespace vsg::cli
