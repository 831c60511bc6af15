#pragma once
/// @file
/// A hand emulator that speaks the Allegro V4 protocol on a CanBus: it answers information,
/// serial, status and position requests, streams position (and temperature) frames at the
/// requested period, obeys servo on/off and applies torque frames to a plant. Scripted faults
/// (a silent finger, status bits, temperatures) let tests exercise the driver's safety.
///
/// The plant is an interface: ModelAllegroPlant integrates the rigid-body model of a
/// model::Hand (the built-in Allegro); a plant backed by the Simbody simulation (hardware in
/// the loop) implements the same interface outside this module (`hardware` does not link
/// `sim`).

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include <Eigen/Cholesky>

#include "hardware/allegro_codec.h"
#include "hardware/can_bus.h"
#include "hardware/clock.h"
#include "model/hand.h"
#include "model/chain_dynamics.h"

namespace vsg::hardware {

/// Joint values in bus order (4 f + j).
using AllegroJointArray = std::array<double, kAllegroJoints>;

/// The dynamics behind an emulated hand, in bus joint order.
class AllegroPlant {
 public:
  virtual ~AllegroPlant() = default;
  /// Advances the plant by dt_s under motor torques tau_Nm [N·m]. @note real-time safe
  virtual void Step(double dt_s, const AllegroJointArray& tau_Nm) noexcept = 0;
  /// Joint position of bus joint b [rad]. @note real-time safe
  [[nodiscard]] virtual double q(int bus_joint) const noexcept = 0;
};

/// Parameters of ModelAllegroPlant.
struct ModelAllegroPlantConfig {
  /// Model joint of each bus joint (as AllegroDriverConfig::joint_names).
  std::array<std::string, kAllegroJoints> joint_names = {
      "index_j0",  "index_j1",  "index_j2",  "index_j3",  "middle_j0", "middle_j1",
      "middle_j2", "middle_j3", "ring_j0",   "ring_j1",   "ring_j2",   "ring_j3",
      "thumb_j0",  "thumb_j1",  "thumb_j2",  "thumb_j3"};
  AllegroJointArray initial_q_rad{};  ///< clamped into the joint limits
  double rotor_inertia_kg_m2 = 1e-4;  ///< reflected motor inertia on each joint (≥ 0)
  double viscous_friction_N_m_s_per_rad = 0.01;  ///< b (≥ 0)
  Eigen::Vector3d g_H{0.0, 0.0, -model::kStandardGravity_m_per_s2};
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Rigid-body plant of a model::Hand: (M(q) + I_r) q̈ = τ + τ_g(q) − b q̇ + τ_ext, damping
/// implicit (unconditionally stable), joint limits as inelastic stops.
class ModelAllegroPlant final : public AllegroPlant {
 public:
  /// Throws std::invalid_argument for an invalid config or a hand without the joints.
  ModelAllegroPlant(const model::Hand& hand, const ModelAllegroPlantConfig& config);
  void Step(double dt_s, const AllegroJointArray& tau_Nm) noexcept override;
  [[nodiscard]] double q(int bus_joint) const noexcept override { return q_[coord_[bus_joint]]; }
  [[nodiscard]] double qd(int bus_joint) const noexcept { return qd_[coord_[bus_joint]]; }
  /// External torque on bus joint b [N·m] from now on (a scripted contact).
  void set_external_torque(int bus_joint, double tau_Nm) noexcept {
    tau_ext_[coord_[bus_joint]] = tau_Nm;
  }
  /// Model coordinate of bus joint b.
  [[nodiscard]] int coordinate_of(int bus_joint) const noexcept { return coord_[bus_joint]; }

 private:
  const model::Hand* hand_;
  ModelAllegroPlantConfig config_;
  model::ChainDynamics dynamics_;
  std::array<int, kAllegroJoints> coord_{};
  model::HandVector q_, qd_, tau_, tau_g_, tau_ext_, rhs_;
  model::HandMatrix A_;
  Eigen::LDLT<model::HandMatrix> ldlt_;
};

/// A scripted plant: sixteen independent joints J q̈ = τ + τ_ext − b q̇ without gravity,
/// limits as stops. Cheap enough for slow machines (the qemu test) and analytic for tests.
class ScriptedAllegroPlant final : public AllegroPlant {
 public:
  /// inertia > 0, damping ≥ 0, lower < upper per joint; else std::invalid_argument.
  ScriptedAllegroPlant(const AllegroJointArray& initial_q_rad, double inertia_kg_m2 = 2e-4,
                       double damping_N_m_s_per_rad = 0.01, double lower_rad = -0.5,
                       double upper_rad = 1.7);
  void Step(double dt_s, const AllegroJointArray& tau_Nm) noexcept override;
  [[nodiscard]] double q(int bus_joint) const noexcept override { return q_[bus_joint]; }
  [[nodiscard]] double qd(int bus_joint) const noexcept { return qd_[bus_joint]; }
  void set_external_torque(int bus_joint, double tau_Nm) noexcept { tau_ext_[bus_joint] = tau_Nm; }

 private:
  AllegroJointArray q_{}, qd_{}, tau_ext_{};
  double inertia_, damping_, lower_, upper_;
};

/// Parameters of the emulator.
struct AllegroEmulatorConfig {
  int device_id = 0;
  AllegroInformation information{0x0400, 0x0100, 0, 30, 0};
  AllegroSerial serial{{'V', 'S', 'G', 'E', 'M', 'U', '0', '1'}};
  AllegroTorqueScaling torque_scaling{};  ///< how PWM counts become N·m on the plant
  double substep_s = 0.0005;              ///< plant integration step [s]
  int8_t joint_temperature_C = 35;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Counters and observations of the emulator.
struct AllegroEmulatorStats {
  uint64_t position_sets = 0;     ///< periods in which position frames were sent
  uint64_t torque_frames = 0;
  uint64_t servo_on = 0;
  uint64_t servo_off = 0;
  uint64_t requests = 0;          ///< remote requests answered
  uint64_t bad_frames = 0;        ///< frames that did not decode
  uint64_t config_writes = 0;     ///< must stay 0: nobody may write the hand's memory
  uint64_t torque_while_servo_off = 0;  ///< non-zero torque frames received with servo off
  std::array<int, kAllegroJoints> max_abs_pwm{};  ///< largest |count| received per joint
};

/// The emulated hand. Step() may run in the caller's thread (deterministic tests with a
/// ManualClock) or Run() in its own process or thread against a real clock.
class AllegroEmulator {
 public:
  /// The bus, plant and clock must outlive the emulator. Throws std::invalid_argument.
  AllegroEmulator(CanBus* bus, AllegroPlant* plant, AllegroEmulatorConfig config,
                  const Clock* clock = &DefaultMonotonicClock());

  /// Handles every received frame, advances the plant to the clock's time, and sends the
  /// periodic frames that are due. @note real-time safe
  void Step() noexcept;
  /// Calls Step() in real time until duration_s passed (0: forever) or *stop is set, waiting
  /// on the bus between periods. @note not real-time safe
  void Run(double duration_s, const std::atomic<bool>* stop = nullptr);

  // Scripted faults.
  void SilenceFinger(int finger, bool silent) noexcept { silent_[finger] = silent; }
  void SetStatusBits(uint8_t fault_bits) noexcept { extra_status_ = fault_bits; }
  void SetJointTemperature(int finger, int joint, int8_t celsius) noexcept {
    temperature_[finger][joint] = celsius;
  }
  /// Sends status frames on its own every period_s (0 = only when requested).
  void set_status_period(double period_s) noexcept { status_period_ns_ = static_cast<int64_t>(period_s * 1e9); }

  [[nodiscard]] bool servo_on() const noexcept { return servo_on_; }
  [[nodiscard]] uint16_t position_period_ms() const noexcept { return periods_.position_ms; }
  [[nodiscard]] const std::array<int16_t, kAllegroJoints>& pwm() const noexcept { return pwm_; }
  [[nodiscard]] const AllegroEmulatorStats& stats() const noexcept { return stats_; }

 private:
  void Handle(const CanFrame& frame) noexcept;
  void SendPositions(int finger_or_all) noexcept;
  void SendTemperature(int finger) noexcept;
  uint8_t StatusBits() const noexcept;

  CanBus* bus_;
  AllegroPlant* plant_;
  AllegroEmulatorConfig config_;
  const Clock* clock_;
  AllegroCodec codec_;
  bool servo_on_ = false;
  AllegroPeriodicRead periods_{};
  std::array<int16_t, kAllegroJoints> pwm_{};
  std::array<bool, kAllegroFingers> silent_{};
  std::array<std::array<int8_t, kAllegroJointsPerFinger>, kAllegroFingers> temperature_{};
  uint8_t extra_status_ = 0;
  int64_t plant_time_ns_ = 0;
  int64_t next_position_ns_ = 0;
  int64_t next_temperature_ns_ = 0;
  int64_t next_status_ns_ = 0;
  int64_t status_period_ns_ = 0;
  AllegroEmulatorStats stats_{};
};

}  // namespace vsg::hardware
