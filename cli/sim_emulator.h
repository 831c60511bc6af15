#pragma once
/// @file
/// The Allegro Hand V4 emulator backed by the Simbody plant (hardware in the loop), composed
/// here because `hardware` does not link `sim`: hardware::AllegroEmulator speaks the protocol on
/// a bus (position frames every 3 ms, servo on/off, torque frames), and SimAllegroPlant turns
/// its torques into drive torque commands of a sim::Plant with the built-in Allegro model, the
/// palm carried by the simulated arm and an object standing on the table.
///
/// The grasp it is set up for comes from the planner: by default the built-in plan
/// builtin:allegro-v4/glue-stick/2-finger-top (datasets/plan_requests/ holds its request).

#include <array>
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "hardware/allegro_emulator.h"
#include "hardware/can_bus.h"
#include "hardware/clock.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"
#include "sim/plant.h"

namespace vsg::cli {

/// Plant parameters for an Allegro in the simulation: the drive model matched to what the
/// driver's momentum observer assumes (rotor inertia 1e-4 kg·m², viscous friction 0.01 N·m·s/rad,
/// small Coulomb friction), 0.5 ms control period (the emulator's integration step).
[[nodiscard]] sim::PlantConfig AllegroSimPlantConfig();

/// hardware::AllegroPlant over a sim::Plant (which must outlive it): Step sets the drive torque
/// command (bus order → model coordinates) and advances the plant by whole control periods;
/// q reads the plant's latest sample. The simulation does not advance before the first call
/// with a non-zero torque (the servo came on): the time the driver spends configuring would
/// otherwise let the fingers sag under gravity before the grasp starts.
class SimAllegroPlant final : public hardware::AllegroPlant {
 public:
  /// Resolves `joint_names` (bus order) in the plant's hand. Throws std::invalid_argument for a
  /// joint the hand does not actuate.
  SimAllegroPlant(sim::Plant* plant,
                  const std::array<std::string, hardware::kAllegroJoints>& joint_names);
  /// @note not real-time safe (it runs the simulation)
  void Step(double dt_s, const hardware::AllegroJointArray& tau_Nm) noexcept override;
  [[nodiscard]] double q(int bus_joint) const noexcept override;
  /// True once the plant failed to integrate (it stays frozen from then on).
  [[nodiscard]] bool diverged() const noexcept { return diverged_; }
  [[nodiscard]] bool started() const noexcept { return started_; }

 private:
  sim::Plant* plant_;
  std::array<int, hardware::kAllegroJoints> coordinate_{};
  model::HandVector tau_;
  double pending_s_ = 0.0;
  bool started_ = false;
  bool diverged_ = false;
};

/// Parameters of a SimEmulator.
struct SimEmulatorConfig {
  sim::PlantConfig plant = AllegroSimPlantConfig();
  hardware::AllegroEmulatorConfig emulator{};  ///< substep_s is set to plant.control_period_s
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};  ///< palm pose
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< object pose
  model::HandVector q_initial;  ///< joint positions at the start; empty: mid-range
  double lift_height_m = 0.05;      ///< StartLift moves the palm up by this, > 0
  double lift_duration_s = 0.5;     ///< … in this long, > 0
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The scene of `plan`: palm at plan.arm.X_WH_grasp, the object where the plan expects it
/// (X_WH · X_HO), the fingers at the preshape, the plan's lift. Throws std::invalid_argument
/// for a preshape joint the hand does not have.
[[nodiscard]] SimEmulatorConfig SimEmulatorConfigFromPlan(const model::GraspPlan& plan,
                                                          const model::Hand& hand);

/// The emulated Allegro on a bus, backed by the Simbody plant.
class SimEmulator {
 public:
  /// The bus, hand and clock must outlive the emulator. Throws std::invalid_argument for an
  /// invalid config, a plant the sim rejects, or a hand without the Allegro joints.
  SimEmulator(hardware::CanBus* bus, const model::Hand& hand, const model::Object& object,
              SimEmulatorConfig config, const hardware::Clock* clock = &hardware::DefaultMonotonicClock());
  ~SimEmulator();
  SimEmulator(const SimEmulator&) = delete;
  SimEmulator& operator=(const SimEmulator&) = delete;

  /// Handles received frames, advances the simulation to the clock, sends due frames.
  /// @note not real-time safe
  void Step() noexcept;
  /// Steps in real time until duration_s passed (0: forever) or *stop is set.
  void Run(double duration_s, const std::atomic<bool>* stop = nullptr);
  /// Starts the arm's lift (config lift height and duration) from the current palm pose.
  void StartLift();

  [[nodiscard]] hardware::AllegroEmulator& emulator() noexcept { return *emulator_; }
  [[nodiscard]] sim::Plant& plant() noexcept { return *plant_; }
  [[nodiscard]] const SimAllegroPlant& allegro_plant() const noexcept { return *adapter_; }
  /// Object origin rise since the start [m] and horizontal displacement [m].
  [[nodiscard]] double object_rise_m() const;
  [[nodiscard]] double object_displacement_m() const;
  /// Palm rise since the start [m].
  [[nodiscard]] double palm_rise_m() const;

 private:
  SimEmulatorConfig config_;
  std::unique_ptr<sim::Plant> plant_;
  std::unique_ptr<SimAllegroPlant> adapter_;
  std::unique_ptr<hardware::AllegroEmulator> emulator_;
  Eigen::Vector3d p_WO0_;
  Eigen::Vector3d p_WH0_;
};

}  // namespace vsg::cli
