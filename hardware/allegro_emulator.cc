#include "hardware/allegro_emulator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <variant>

namespace vsg::hardware {

void ModelAllegroPlantConfig::Validate() const {
  if (!std::isfinite(rotor_inertia_kg_m2) || rotor_inertia_kg_m2 < 0.0) {
    throw std::invalid_argument("ModelAllegroPlantConfig.rotor_inertia_kg_m2 must be finite, ≥ 0");
  }
  if (!std::isfinite(viscous_friction_N_m_s_per_rad) || viscous_friction_N_m_s_per_rad < 0.0) {
    throw std::invalid_argument(
        "ModelAllegroPlantConfig.viscous_friction_N_m_s_per_rad must be finite, ≥ 0");
  }
  for (int b = 0; b < kAllegroJoints; ++b) {
    if (!std::isfinite(initial_q_rad[b])) {
      throw std::invalid_argument("ModelAllegroPlantConfig.initial_q_rad[" + std::to_string(b) +
                                  "] must be finite");
    }
  }
  if (!g_H.allFinite()) throw std::invalid_argument("ModelAllegroPlantConfig.g_H must be finite");
}

ModelAllegroPlant::ModelAllegroPlant(const model::Hand& hand,
                                     const ModelAllegroPlantConfig& config)
    : hand_(&hand), config_(config), dynamics_(hand) {
  config_.Validate();
  const int n = hand.num_coordinates();
  if (n != kAllegroJoints) {
    throw std::invalid_argument("ModelAllegroPlant: hand '" + hand.name() + "' has " +
                                std::to_string(n) + " coordinates, an Allegro has 16");
  }
  q_.setZero(n);
  qd_.setZero(n);
  tau_.setZero(n);
  tau_g_.setZero(n);
  tau_ext_.setZero(n);
  rhs_.setZero(n);
  A_.setZero(n, n);
  for (int b = 0; b < kAllegroJoints; ++b) {
    const auto k = hand.FindCoordinate(config_.joint_names[b]);
    if (!k) {
      throw std::invalid_argument("ModelAllegroPlantConfig.joint_names[" + std::to_string(b) +
                                  "] = '" + config_.joint_names[b] + "': not an actuated joint of '" +
                                  hand.name() + "'");
    }
    coord_[b] = *k;
    q_[*k] = std::clamp(config_.initial_q_rad[b], hand.lower_limits()[*k],
                        hand.upper_limits()[*k]);
  }
  ldlt_.compute(A_ + model::HandMatrix::Identity(n, n));  // sizes the factorisation once
}

void ModelAllegroPlant::Step(double dt_s, const AllegroJointArray& tau_Nm) noexcept {
  if (!(dt_s > 0.0)) return;
  for (int b = 0; b < kAllegroJoints; ++b) tau_[coord_[b]] = std::isfinite(tau_Nm[b]) ? tau_Nm[b] : 0.0;
  dynamics_.Update(q_, qd_, config_.g_H, /*momentum=*/false, /*mass_matrix=*/true);
  dynamics_.CalcMassMatrix(&A_);
  tau_g_ = dynamics_.tau_g();
  // (M + I_r + dt b) q̇⁺ = (M + I_r) q̇ + dt (τ + τ_g + τ_ext): damping implicit.
  A_.diagonal().array() += config_.rotor_inertia_kg_m2;
  rhs_.noalias() = A_ * qd_;
  rhs_ += dt_s * (tau_ + tau_g_ + tau_ext_);
  A_.diagonal().array() += dt_s * config_.viscous_friction_N_m_s_per_rad;
  ldlt_.compute(A_);
  qd_ = ldlt_.solve(rhs_);
  q_ += dt_s * qd_;
  const model::HandVector& lo = hand_->lower_limits();
  const model::HandVector& hi = hand_->upper_limits();
  for (int k = 0; k < q_.size(); ++k) {
    if (q_[k] < lo[k]) {
      q_[k] = lo[k];
      qd_[k] = std::max(qd_[k], 0.0);
    } else if (q_[k] > hi[k]) {
      q_[k] = hi[k];
      qd_[k] = std::min(qd_[k], 0.0);
    }
  }
}

ScriptedAllegroPlant::ScriptedAllegroPlant(const AllegroJointArray& initial_q_rad,
                                           double inertia_kg_m2, double damping_N_m_s_per_rad,
                                           double lower_rad, double upper_rad)
    : inertia_(inertia_kg_m2), damping_(damping_N_m_s_per_rad), lower_(lower_rad),
      upper_(upper_rad) {
  if (!std::isfinite(inertia_) || inertia_ <= 0.0 || !std::isfinite(damping_) || damping_ < 0.0 ||
      !std::isfinite(lower_) || !std::isfinite(upper_) || !(lower_ < upper_)) {
    throw std::invalid_argument(
        "ScriptedAllegroPlant: inertia must be > 0, damping ≥ 0, lower < upper (finite)");
  }
  for (int b = 0; b < kAllegroJoints; ++b) q_[b] = std::clamp(initial_q_rad[b], lower_, upper_);
}

void ScriptedAllegroPlant::Step(double dt_s, const AllegroJointArray& tau_Nm) noexcept {
  if (!(dt_s > 0.0)) return;
  for (int b = 0; b < kAllegroJoints; ++b) {
    const double tau = (std::isfinite(tau_Nm[b]) ? tau_Nm[b] : 0.0) + tau_ext_[b];
    qd_[b] = (inertia_ * qd_[b] + dt_s * tau) / (inertia_ + dt_s * damping_);  // implicit damping
    q_[b] += dt_s * qd_[b];
    if (q_[b] < lower_) {
      q_[b] = lower_;
      qd_[b] = std::max(qd_[b], 0.0);
    } else if (q_[b] > upper_) {
      q_[b] = upper_;
      qd_[b] = std::min(qd_[b], 0.0);
    }
  }
}

void AllegroEmulatorConfig::Validate() const {
  if (device_id < 0 || device_id > 3) {
    throw std::invalid_argument("AllegroEmulatorConfig.device_id must be 0..3");
  }
  torque_scaling.Validate();
  if (!std::isfinite(substep_s) || substep_s <= 0.0 || substep_s > 0.01) {
    throw std::invalid_argument("AllegroEmulatorConfig.substep_s = " + std::to_string(substep_s) +
                                ": must lie in (0, 0.01] s");
  }
}

AllegroEmulator::AllegroEmulator(CanBus* bus, AllegroPlant* plant, AllegroEmulatorConfig config,
                                 const Clock* clock)
    : bus_(bus),
      plant_(plant),
      config_((config.Validate(), std::move(config))),
      clock_(clock),
      codec_(config_.device_id) {
  if (bus_ == nullptr || plant_ == nullptr || clock_ == nullptr) {
    throw std::invalid_argument("AllegroEmulator: bus, plant and clock must not be null");
  }
  for (auto& finger : temperature_) finger.fill(config_.joint_temperature_C);
  plant_time_ns_ = clock_->now_ns();
}

uint8_t AllegroEmulator::StatusBits() const noexcept {
  return static_cast<uint8_t>((servo_on_ ? kAllegroStatusServoOn : 0) | extra_status_);
}

void AllegroEmulator::SendPositions(int finger_or_all) noexcept {
  for (int f = 0; f < kAllegroFingers; ++f) {
    if (finger_or_all >= 0 && f != finger_or_all) continue;
    if (silent_[f]) continue;
    std::array<int16_t, kAllegroJointsPerFinger> counts{};
    for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
      counts[j] = AllegroRadiansToCounts(plant_->q(f * kAllegroJointsPerFinger + j));
    }
    CanFrame frame;
    (void)codec_.EncodePosition(f, counts, &frame);
    (void)bus_->Send(frame);
  }
}

void AllegroEmulator::SendTemperature(int finger) noexcept {
  CanFrame frame;
  if (codec_.EncodeTemperature(finger, temperature_[finger], &frame) == CodecStatus::kOk) {
    (void)bus_->Send(frame);
  }
}

void AllegroEmulator::Handle(const CanFrame& frame) noexcept {
  if (frame.error) return;
  AllegroMessage m;
  if (codec_.Decode(frame, &m) != CodecStatus::kOk) {
    ++stats_.bad_frames;
    return;
  }
  if (std::holds_alternative<AllegroServoOn>(m)) {
    servo_on_ = true;
    ++stats_.servo_on;
  } else if (std::holds_alternative<AllegroServoOff>(m)) {
    servo_on_ = false;
    pwm_.fill(0);
    ++stats_.servo_off;
  } else if (const auto* t = std::get_if<AllegroSetTorque>(&m)) {
    ++stats_.torque_frames;
    bool nonzero = false;
    for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
      const int b = t->finger * kAllegroJointsPerFinger + j;
      pwm_[b] = t->pwm[j];
      stats_.max_abs_pwm[b] = std::max(stats_.max_abs_pwm[b], std::abs(int{t->pwm[j]}));
      nonzero = nonzero || t->pwm[j] != 0;
    }
    if (!servo_on_ && nonzero) ++stats_.torque_while_servo_off;
  } else if (const auto* p = std::get_if<AllegroPeriodicRead>(&m)) {
    periods_ = *p;
    const int64_t now = clock_->now_ns();
    next_position_ns_ = now + int64_t{p->position_ms} * 1'000'000;
    next_temperature_ns_ = now + int64_t{p->temperature_ms} * 1'000'000;
  } else if (std::holds_alternative<AllegroConfigWrite>(m)) {
    ++stats_.config_writes;
  } else if (const auto* r = std::get_if<AllegroRequest>(&m)) {
    ++stats_.requests;
    switch (r->what) {
      case AllegroRequestKind::kInformation: {
        AllegroInformation info = config_.information;
        info.status = StatusBits();
        (void)bus_->Send(codec_.EncodeInformation(info));
        break;
      }
      case AllegroRequestKind::kSerial: (void)bus_->Send(codec_.EncodeSerial(config_.serial)); break;
      case AllegroRequestKind::kPosition: SendPositions(r->finger); break;
      case AllegroRequestKind::kImu: (void)bus_->Send(codec_.EncodeImu(AllegroImu{{16384, 0, 0, 0}})); break;
      case AllegroRequestKind::kTemperature: SendTemperature(r->finger); break;
      case AllegroRequestKind::kStatus: (void)bus_->Send(codec_.EncodeStatus(StatusBits())); break;
    }
  }
  // Frames a hand sends (positions from another hand, …) are ignored.
}

void AllegroEmulator::Step() noexcept {
  const int64_t now = clock_->now_ns();
  // Integrate up to now with the torque that was in force, then take the new frames.
  const double per_count = config_.torque_scaling.full_scale_torque_Nm / kAllegroPwmFullScale;
  AllegroJointArray tau{};
  for (int b = 0; b < kAllegroJoints; ++b) tau[b] = servo_on_ ? pwm_[b] * per_count : 0.0;
  const int64_t step_ns = static_cast<int64_t>(config_.substep_s * 1e9);
  if (now - plant_time_ns_ > 1'000'000'000) plant_time_ns_ = now - 1'000'000'000;  // cap catch-up
  while (plant_time_ns_ + step_ns <= now) {
    plant_->Step(config_.substep_s, tau);
    plant_time_ns_ += step_ns;
  }
  CanFrame f;
  while (bus_->Receive(&f, 0) == BusStatus::kOk) Handle(f);

  if (periods_.position_ms != 0 && now >= next_position_ns_) {
    SendPositions(-1);
    ++stats_.position_sets;
    const int64_t period = int64_t{periods_.position_ms} * 1'000'000;
    next_position_ns_ += period;
    if (now - next_position_ns_ > 10 * period) next_position_ns_ = now + period;
  }
  if (periods_.temperature_ms != 0 && now >= next_temperature_ns_) {
    for (int finger = 0; finger < kAllegroFingers; ++finger) SendTemperature(finger);
    const int64_t period = int64_t{periods_.temperature_ms} * 1'000'000;
    next_temperature_ns_ += period;
    if (now - next_temperature_ns_ > 10 * period) next_temperature_ns_ = now + period;
  }
  if (status_period_ns_ > 0 && now >= next_status_ns_) {
    (void)bus_->Send(codec_.EncodeStatus(StatusBits()));
    next_status_ns_ = now + status_period_ns_;
  }
}

void AllegroEmulator::Run(double duration_s, const std::atomic<bool>* stop) {
  const int64_t start = clock_->now_ns();
  const int64_t end = duration_s > 0.0 ? start + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  while ((stop == nullptr || !stop->load(std::memory_order_relaxed)) && clock_->now_ns() < end) {
    Step();
    const int64_t now = clock_->now_ns();
    int64_t wait = 1'000'000;
    if (periods_.position_ms != 0) wait = std::min(wait, next_position_ns_ - now);
    if (wait > 0) {
      CanFrame f;
      if (bus_->Receive(&f, wait) == BusStatus::kOk) Handle(f);
    }
  }
}

}  // namespace vsg::hardware
