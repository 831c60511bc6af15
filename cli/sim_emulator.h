#pragma once
/// @file
/// The Allegro Hand V4 emulator backed by the Simbody plant (hardware in the loop), composed
/// here because `hardware` does not link `sim`: hardware::AllegroEmulator speaks the protocol on
/// a bus (position frames every 3 ms, servo on/off, torque frames), and SimAllegroPlant turns
/// its torques into drive torque commands of a sim::Plant with the built-in Allegro model, the
/// palm carried by the simulated arm and an object standing on the table.
///
/// Also the demo grasp this emulator is set up for: MakeAllegroGraspPlan builds a two-finger
/// (thumb–index) pinch from above of an upright cylinder (the glue stick) with planner IK, the
/// Allegro counterpart of tools/make_example_plans.cc (there is no built-in Allegro plan).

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

/// Version string written into the plans MakeAllegroGraspPlan builds.
inline constexpr char kAllegroPlanVersion[] = "vsgrasp cli/sim_emulator allegro pinch 1";

/// Builds the thumb–index pinch from above of the upright cylinder `object` (its primitive)
/// for the Allegro `hand` (catalogue name and hash in `hand_name`/`hand_sha256`, likewise the
/// object). World W: z up, table top z = 0, the object axis at the origin of xy. The palm faces
/// down (x_H = −z_W) with the fingers horizontal (z_H = x_W), so the thumb (at −z_H of the
/// object) opposes the index (at +z_H) across the object; the contacts lie 25 mm under the top
/// face. The object position in H is searched on a 2 mm grid for the touch configurations with
/// the largest joint-limit margin (IK of the fingertip-sphere centres), the preshape backs each
/// sphere off 25 mm along its outward normal (the whole segment reachable), middle and ring are
/// parked straight. Springs: thumb spring 220 N/m, 100 N·s/m (paper §4), rest length = the
/// touch distance − 10 mm. Writes what it chose to `log` if not null.
/// @throws std::invalid_argument when the object is not a cylinder primitive or the hand has no
///         "thumb"/"index"/"middle"/"ring" fingers; std::runtime_error when no placement works.
/// @note not real-time safe
[[nodiscard]] model::GraspPlan MakeAllegroGraspPlan(const model::Hand& hand,
                                                    const std::string& hand_sha256,
                                                    const model::Object& object,
                                                    const std::string& object_sha256,
                                                    std::ostream* log = nullptr);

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
