#pragma once
/// @file
/// The trial runner: one simulated grasp attempt, plan + controller + object pose error + seed →
/// outcome.
///
/// Sequence (simulated time, 1 kHz control through SimHand):
///  1. The object is placed at the pose the plan expects, X_WO = X_WH_grasp · X_HO, moved by
///     the pose error (x, y in W; yaw about the vertical through the object origin) and by the
///     seeded pose noise. The palm starts approach_distance_m back along the plan's approach
///     direction, the fingers at the preshape.
///  2. Arm approach (plan.arm.approach_duration_s): the fingers hold the preshape (joint PD with
///     gravity compensation; the executor has not started).
///  3. The executor runs (its path time 0 is the end of the arm approach) until the grasp is
///     complete or grasp_timeout_s passes.
///  4. Lift by plan.arm.lift_height_m in lift_duration_s, hold hold_duration_s, classify.
/// A trial stops as soon as its outcome is settled (tipped over, pushed away, dropped, fault,
/// divergence, no contact at the timeout or, earlier, with the hand at rest away from the
/// object at the end of its paths: TrialConfig::settle_no_grasp_at_rest).
///
/// The two controllers run the same course until their commands to the plant first differ
/// (the arm approach, the closing until a contact is detected; all of a trial where nothing is
/// touched). RunTrialPair simulates that common part once and forks the plant there
/// (Plant::Fork); RunTrial runs the other controller as a shadow up to that tick and forks
/// there too, so both give the same trial bit for bit.
///
/// Seeded perturbations (DrawPerturbation): friction and object mass scale factors, the torque
/// sensor noise level and stream, a small object pose noise. The same seed gives the same trial,
/// bit for bit; different seeds give different trials.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "executor/config.h"
#include "model/enum_names.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"
#include "model/pose_track.h"
#include "sim/plant.h"

namespace vsg::sim {

/// How a trial ended.
enum class TrialOutcome : std::uint8_t {
  /// After lift and hold the object rose with the hand, held by the tips, and did not touch
  /// the table during the hold (a lying rod pinched off its centre of mass can turn up on its
  /// end in the fingers, its centre of mass risen the lift height, and stand on the table:
  /// measured on the YCB banana and marker in session 12).
  kSuccess,
  kDroppedOnLift,       ///< the object did not follow the hand during lift or hold
  kTippedOver,          ///< the object tilted past tip_angle_rad before the lift
  kPushedAway,          ///< the object slid further than pushed_away_m before the lift
  kNoGrasp,             ///< no finger touched the object by the grasp timeout
  kSimulationDiverged,  ///< the integrator failed
  kControllerFault,     ///< the executor latched a fault
  /// The placed object overlaps the preshaped hand at the start of the arm approach (the hand
  /// would have struck it on its way down to that pose, which the trial does not simulate).
  /// Not simulated; the same for both controllers. TrialConfig::check_start_overlap.
  kStartOverlap,
  /// The integrator needed more steps per simulated millisecond than TrialConfig allows
  /// (stall_steps_per_ms over stall_window_s, or PlantConfig::max_steps_per_tick in one tick):
  /// the trial ends there instead of running for hours. The detail gives the rate, the time,
  /// the stage and the hand part nearest the object.
  kSimStalled,
};
/// The names of TrialOutcome in files, flags and messages (model/enum_names.h).
inline constexpr auto kTrialOutcomeNames = model::MakeEnumTable<TrialOutcome>({
    {TrialOutcome::kSuccess, "success"},
    {TrialOutcome::kDroppedOnLift, "dropped_on_lift"},
    {TrialOutcome::kTippedOver, "tipped_over"},
    {TrialOutcome::kPushedAway, "pushed_away"},
    {TrialOutcome::kNoGrasp, "no_grasp"},
    {TrialOutcome::kSimulationDiverged, "simulation_diverged"},
    {TrialOutcome::kControllerFault, "controller_fault"},
    {TrialOutcome::kStartOverlap, "start_overlap"},
    {TrialOutcome::kSimStalled, "sim_stalled"},
});

/// Returns "success", "dropped_on_lift", "tipped_over", "pushed_away", "no_grasp",
/// "simulation_diverged", "controller_fault", "start_overlap" or "sim_stalled".
std::string_view ToString(TrialOutcome outcome);
/// Inverse of ToString. @throws std::invalid_argument naming the text and the accepted values.
TrialOutcome TrialOutcomeFromString(std::string_view text);

/// Seeded perturbation ranges and the classification thresholds.
struct TrialConfig {
  /// The plant (its noise_seed is replaced by one drawn from the trial seed; every pair's
  /// friction coefficient, sim::PairFriction, is scaled by the trial's friction factor).
  PlantConfig plant;
  /// Torque sensing the simulated hand has (and the executor expects); unset: the hand's traits'
  /// (model::HandTraits::torque_sensing), so an Allegro senses through the momentum observer its
  /// driver runs and a DLR/HIT II through its joint torque sensors (sim/sim_hand.h). Set it only
  /// to study another sensing on the same hand.
  std::optional<model::TorqueSensing> torque_kind;
  /// A test reference for kExternalEstimate: the plant's ideal external-torque observer instead
  /// of the driver's (SimHandSensing::ideal_estimate).
  bool ideal_external_torque{false};
  /// Friction coefficient scale, uniform in [1 − s, 1 + s]. In [0, 1).
  double friction_spread{0.1};
  /// Object mass (and inertia) scale, uniform in [1 − s, 1 + s]. In [0, 1).
  double mass_spread{0.1};
  /// Torque sensor noise σ scale, uniform in [1 − s, 1 + s]. In [0, 1).
  double sensor_noise_spread{0.2};
  /// σ of the seeded object position noise along W x and y [m], ≥ 0 (truncated at 3σ).
  double pose_noise_m{0.001};
  /// σ of the seeded object yaw noise [rad], ≥ 0 (truncated at 3σ).
  double yaw_noise_rad{0.01};
  /// The executor gets this long (from its start) to complete the grasp; then the arm lifts
  /// anyway if any finger touches the object, else the outcome is no_grasp. > 0 [s].
  double grasp_timeout_s{3.0};
  /// Settle no_grasp before the timeout once nothing can change any more: the executor's paths
  /// (with the overshoot) have ended, it never detected a contact, nothing of the hand touches
  /// the object, every hand joint and the object are at rest (below the speeds below) and the
  /// hand is farther than no_grasp_clearance_m from the object (the targets are constant from
  /// then on, so the timeout would find the same). Saves about a third of a no-grasp trial.
  bool settle_no_grasp_at_rest{true};
  double rest_joint_speed_rad_per_s{0.02};           ///< > 0
  double rest_object_speed_m_per_s{1.0e-3};          ///< > 0
  double rest_object_angular_speed_rad_per_s{0.02};  ///< > 0
  double no_grasp_clearance_m{0.003};                ///< > 0
  /// Joint PD that holds the preshape during the arm approach. > 0 and ≥ 0.
  double preshape_stiffness_N_m_per_rad{1.0};
  double preshape_damping_N_m_s_per_rad{0.02};
  /// A finger touches the object when the object pushes on it with more than this [N]. > 0.
  double contact_force_N{0.05};
  /// Tipped over: the object's initial up axis tilts more than this before the lift. (0, π].
  double tip_angle_rad{0.5};
  /// Pushed away: the object's centre of mass moves more than this horizontally before the
  /// lift. > 0 [m].
  /// The default is half the paper's 120 mm opening: an object pushed back into the hand and
  /// then lifted counts as a success (the paper's criterion), one pushed this far is out of
  /// the hand's reach.
  double pushed_away_m{0.06};
  /// Success: at the end of the hold the object's centre of mass rose by at least lift − this
  /// (since session 13 at the centre of mass, not at the frame origin a mesh file puts
  /// anywhere). > 0 [m].
  /// A definition without a source: the paper counts a trial "grasped and stably lifted up"
  /// (§4). It decides counts: held YCB grasps settle 0.4–20 mm in the fingers as the lift loads
  /// them (measured in session 11 on the planner's plans, both hands, both controllers; the
  /// detail of each outcome says how far), and a 0.2 s rest test does not separate them (held
  /// objects wobble 0.1–1.6 mm there). Settable for a study; README, status.
  double slip_tolerance_m{0.01};
  /// Dropped (checked throughout lift and hold, the trial stops): hand rise − object rise above
  /// this. > slip_tolerance_m [m].
  double drop_lag_m{0.025};
  /// Before the first step, settle start_overlap when a hand sphere overlaps the object (the
  /// plant's own contact geometry, Plant::CalcNearestHandPart; not checked with
  /// ContactEngine::kSimbody, which has no pair list). Physically the displaced object stands
  /// on the table before the hand arrives: a hand pose at the approach start that intersects it
  /// cannot be reached without a collision on the way down. Simulating from there starts with
  /// the sphere centres inside the object (through a mug's 5 mm wall, the contact normal flips
  /// and the integrator takes ≈ 16 steps per ms: issue 15's mug stall).
  bool check_start_overlap{true};
  /// The stall guard: the trial ends as sim_stalled when, within a window of stall_window_s of
  /// simulated time (consecutive windows from t = 0), the integrator takes more than
  /// stall_steps_per_ms × the window's length in ms steps (checked every tick, so it ends as
  /// soon as the window's budget is spent). Measured: a trial takes about 1 step per 1 ms tick
  /// (the step is capped by the tick: 5002 steps in 5 s for the 5-finger spray bottle; 2988 in
  /// 2.86 s for the YCB mug at zero error); collisions of a fingertip with a displaced YCB object
  /// during the arm approach took 12-27 steps per ms for some 10-20 ms (the apple, the potted
  /// meat can) and are real events, simulated as measured; the mug started inside the hand took
  /// 427 per ms in its first 20 ms (47,575 steps in 0.105 s, 16 s of CPU, before the guard). 50
  /// per ms (1000 steps in 20 ms where a normal trial takes 20) lies between the two; a trial
  /// held just under it would run at ≈ 15 ms of CPU per simulated ms (0.3 ms a step with a
  /// mesh), about 45 s for a whole trial, slow but not a hang. Counted in steps, not wall time,
  /// so the guard is deterministic for a seed.
  double stall_window_s{0.02};      ///< > 0 [s]
  double stall_steps_per_ms{50.0};  ///< > 0
  /// Rows of the CSV log are written every this many seconds of simulated time. > 0 [s].
  double log_period_s{0.01};
  /// The stricter success test after a successful lift (off by default): DexGraspBench's
  /// disturbance protocol, as issue 15 states it: six forces along ±x, ±y, ±z of W, each 10 ×
  /// the object's weight, held 2 s at its mass centre; held when the object moves less than
  /// 10 cm. See TrialDisturbance. Only successful lifts are disturbed; the lift result
  /// (outcome, rise, forces, sim_time_s) is the same with the test on or off.
  bool disturb{false};
  /// Force magnitude in object weights (perturbed mass × plant.gravity_m_per_s2). > 0.
  /// DexGraspBench: 10.
  double disturb_weights{10.0};
  /// Each force is held this long [s]. > 0. DexGraspBench: 2 s.
  double disturb_hold_s{2.0};
  /// Held: the object origin stays closer than this to its held pose [m]. > 0. DexGraspBench:
  /// 0.1 m.
  double disturb_max_displacement_m{0.10};
  /// @throws std::invalid_argument "trial config: FIELD: RULE (got VALUE)".
  void Validate() const;
};

/// The commanded part of a trial: the object pose error and the seed. analysis::TrialSpec
/// holds one of these (its member `trial`) rather than repeating the fields.
struct TrialSpec {
  double error_x_m{0.0};      ///< object position error along W x [m]
  double error_y_m{0.0};      ///< object position error along W y [m]
  double error_yaw_rad{0.0};  ///< object yaw error about W z [rad]
  std::uint64_t seed{1};      ///< perturbation seed
  /// @throws std::invalid_argument "trial spec: FIELD: must be finite (got VALUE)".
  void Validate() const;

  // C++20 defaulted comparison: no Simbody (C++17) unit includes this header.
  friend bool operator==(const TrialSpec&, const TrialSpec&) = default;
};

/// The seeded perturbation of one trial.
struct TrialPerturbation {
  double friction_scale{1.0};
  double mass_scale{1.0};
  double sensor_noise_scale{1.0};
  double dx_m{0.0};  ///< pose noise along W x
  double dy_m{0.0};  ///< pose noise along W y
  double dyaw_rad{0.0};
  std::uint64_t noise_seed{1};  ///< the plant's torque-noise stream
};

/// Draws the perturbation for `seed` (a std::mt19937_64 stream; deterministic across runs).
/// Precondition: config.Validate() passes.
TrialPerturbation DrawPerturbation(const TrialConfig& config, std::uint64_t seed);

/// The directions of the disturbance test, in the order they are applied.
inline constexpr int kNumDisturbances = 6;
/// "+x", "-x", "+y", "-y", "+z", "-z" (W axes).
inline constexpr std::array<std::string_view, kNumDisturbances> kDisturbanceNames{"+x", "-x", "+y",
                                                                                  "-y", "+z", "-z"};
/// The six disturbance forces [N, W]: weights × mass_kg × gravity_m_per_s2 along +x, −x, +y,
/// −y, +z, −z.
std::array<Eigen::Vector3d, kNumDisturbances> DisturbanceForces(double mass_kg,
                                                                double gravity_m_per_s2,
                                                                double weights);

/// The disturbance test of one trial (TrialConfig::disturb).
///
/// Protocol as simulated: at the end of the lift's hold the plant is forked (the trial's own
/// plant, and so its lift result, is left as it was), the trial's controller keeps running on
/// the fork (its executor, still in kLift, holding the grasp; the arm at rest), and the six
/// forces act one after another at the object's mass centre, each for disturb_hold_s, with no
/// pause between. Sequential on one fork rather than one fork per direction: the executor is
/// the controller under test and is not copyable (its filters, contact detector and spring
/// state are its memory), so a fork per direction would have to run the hand without it (the
/// last torque held, which is not the controller). The displacement is always measured from the
/// held pose (the object pose at the end of the lift's hold), so the sequence is the stricter
/// of the two: drift left by one direction counts against the next.
///
/// A direction is held when, throughout its disturb_hold_s, the object origin stays closer
/// than disturb_max_displacement_m to the held pose, and at its end the object is still between
/// the fingers: touched (force > contact_force_N) by the thumb and another finger of the plan,
/// the lift's own success rule. The second rule is needed because the table lies only about
/// 5 cm below the lifted object: an object dropped by the hand lands within 10 cm of where it
/// was held and the displacement alone would call it held. After a direction fails the object
/// is lost, so the test stops (later directions: held false, displacement −1).
struct TrialDisturbance {
  bool tested{false};   ///< the test ran (config.disturb and the lift succeeded)
  bool passed{false};   ///< held under all six directions
  double force_N{0.0};  ///< the magnitude applied [N]
  std::array<bool, kNumDisturbances> held{};  ///< per direction (kDisturbanceNames order)
  /// Largest distance of the object origin from the held pose during each direction [m]; −1
  /// for a direction not applied.
  std::array<double, kNumDisturbances> displacement_m{-1.0, -1.0, -1.0, -1.0, -1.0, -1.0};
  std::string detail;      ///< the first failure (direction, measured value) or "held"
  double sim_time_s{0.0};  ///< simulated time of the test [s]
};

/// What happened in a trial. Times are plant (simulated) times from the trial start [s].
struct TrialResult {
  TrialOutcome outcome{TrialOutcome::kNoGrasp};
  std::string detail;  ///< one line explaining the outcome (the fault, the measured value)
  TrialPerturbation perturbation;
  /// The finger–object friction coefficient in force (perturbed; the object–table and
  /// hand–table ones are their PairFriction values times perturbation.friction_scale).
  double friction{0.0};
  double object_mass_kg{0.0};  ///< the perturbed mass
  /// How the hand sensed torque (TrialConfig::torque_kind or the hand's traits) and the σ of the
  /// white noise on that signal [N·m]: the perturbed sensor noise for joint torque sensors (and
  /// the ideal-estimate reference); 0 for the driver's observer, which adds no random noise (its
  /// error is its lag and the rounding of the positions it reads).
  model::TorqueSensing torque_sensing{model::TorqueSensing::kJointTorqueSensor};
  double torque_noise_N_m{0.0};
  /// First finger the executor detected in contact (index into hand.fingers(), −1 for none)
  /// and the detection time.
  int first_contact_finger{-1};
  double first_contact_time_s{0.0};
  /// First finger that physically touched the object (force above contact_force_N) and when.
  int first_touch_finger{-1};
  double first_touch_time_s{0.0};
  /// Horizontal displacement of the object's centre of mass from its placed pose at the first detection
  /// [m] (0 without one): how far the touch moved the object before the executor knew of it.
  double displacement_at_detection_m{0.0};
  bool grasp_completed{false};  ///< the executor reached kGraspComplete
  double grasp_complete_time_s{0.0};
  bool lifted{false};  ///< the lift started
  double lift_start_time_s{0.0};
  /// Horizontal displacement of the object's centre of mass from its placed pose at the lift start (or at
  /// the end, when there was no lift) [m].
  double displacement_before_lift_m{0.0};
  double object_rise_m{0.0};  ///< rise of the object's centre of mass, lift start to end [m]
  /// The object pose at the end of the trial, in W.
  Eigen::Isometry3d X_WO_final{Eigen::Isometry3d::Identity()};
  double tilt_rad{0.0};       ///< tilt of the object's initial up axis at the end [rad]
  std::vector<double> peak_finger_force_N;   ///< per finger of the hand, over the whole trial
  std::vector<double> final_finger_force_N;  ///< per finger at the end
  /// When the two controllers' inputs to the plant first differed, so that the plant was
  /// forked (see RunTrialPair) [s]; −1 when they never did while this trial ran (it settled in
  /// the common part).
  double controllers_part_time_s{-1.0};
  double sim_time_s{0.0};
  /// Highest integrator step rate over the stall guard's completed windows
  /// (TrialConfig::stall_window_s), or over the part of the window that tripped the guard
  /// [steps per simulated ms]; 0 before the first window ends.
  double peak_steps_per_ms{0.0};
  /// This trial's wall time [s]; in a pair, each tick of the common part counts half to each.
  double wall_time_s{0.0};
  PlantStats stats;
  /// The disturbance test (config.disturb; tested only after a success).
  TrialDisturbance disturbance;
};

/// Runs one trial (see the file comment). `csv_log`, when given, receives a header and a row
/// every config.log_period_s: t_s, phase, per finger of the hand tip_x/y/z (fingertip sphere
/// centre in W, from the measured q) and contact (0/1, the executor's detection) and force_N,
/// per thumb spring length_m, spring_N, damping_N, the object pose (x, y, z, qw, qx, qy, qz in
/// W), then per actuated coordinate <joint>_q_rad (the measured q) and <joint>_tau_ext_N_m (the
/// executor's external-torque estimate; _q_m and _f_ext_N for a prismatic joint).
/// @throws std::invalid_argument for an invalid config or spec, a plan the executor rejects
///         for this hand (BuildExecutorConfig), or a plant the Plant constructor rejects.
/// @note not real-time safe
TrialResult RunTrial(const model::Hand& hand, const model::Object& object,
                     const model::GraspPlan& plan, executor::Strategy strategy,
                     const TrialSpec& spec, const TrialConfig& config,
                     std::ostream* csv_log = nullptr);

/// Both controllers on the same trial.
struct TrialPair {
  TrialResult adaptive;
  TrialResult non_adaptive;
};

/// Runs the adaptive and the non-adaptive trial of `spec`: the same as RunTrial with
/// executor::Strategy::kAdaptive and with kNonAdaptive (field for field, trajectory for
/// trajectory), the logs as RunTrial writes them.
/// @throws what RunTrial throws.
/// @note not real-time safe
TrialPair RunTrialPair(const model::Hand& hand, const model::Object& object,
                       const model::GraspPlan& plan, const TrialSpec& spec,
                       const TrialConfig& config, std::ostream* csv_log_adaptive = nullptr,
                       std::ostream* csv_log_non_adaptive = nullptr);

/// RunTrial that also records the trial's pose track into `track` (model::PoseTrack: at the CSV
/// log's instants and at the end). The trial is the same as without it, bit for bit.
/// @throws what RunTrial throws.
/// @note not real-time safe
TrialResult RunTrialWithTrack(const model::Hand& hand, const model::Object& object,
                              const model::GraspPlan& plan, executor::Strategy strategy,
                              const TrialSpec& spec, const TrialConfig& config,
                              model::PoseTrack* track, std::ostream* csv_log = nullptr);

/// RunTrialPair that also records each controller's pose track (either pointer may be null).
/// @throws what RunTrial throws.
/// @note not real-time safe
TrialPair RunTrialPairWithTracks(const model::Hand& hand, const model::Object& object,
                                 const model::GraspPlan& plan, const TrialSpec& spec,
                                 const TrialConfig& config, model::PoseTrack* adaptive,
                                 model::PoseTrack* non_adaptive,
                                 std::ostream* csv_log_adaptive = nullptr,
                                 std::ostream* csv_log_non_adaptive = nullptr);

}  // namespace vsg::sim
