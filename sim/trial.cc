#include "sim/trial.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>
#include <random>
#include <stdexcept>
#include <utility>

#include "executor/executor.h"
#include "model/chain_dynamics.h"
#include "model/format.h"
#include "model/kinematics.h"
#include "model/validate.h"
#include "sim/sim_hand.h"

namespace vsg::sim {
namespace internal {
namespace {

constexpr model::CheckMessage kRule = model::CheckMessage::kRule;  // "f: must be … (got v)"

// Uniform in [0, 1) from the top 53 bits (std:: distributions are not specified bit for bit).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double UniformSpread(std::mt19937_64& rng, double spread) {
  return 1.0 + spread * (2.0 * Uniform01(rng) - 1.0);
}
// Standard normal (Box–Muller), truncated at ±3.
double TruncatedNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  return std::clamp(z, -3.0, 3.0);
}

double TiltAngle(const Eigen::Vector3d& up_O, const Eigen::Isometry3d& X_WO) {
  return std::acos(std::clamp((X_WO.linear() * up_O).z(), -1.0, 1.0));
}

}  // namespace
}  // namespace internal

std::string_view ToString(TrialOutcome outcome) { return kTrialOutcomeNames.Name(outcome); }

TrialOutcome TrialOutcomeFromString(std::string_view text) {
  if (const std::optional<TrialOutcome> o = kTrialOutcomeNames.Find(text)) return *o;
  throw std::invalid_argument("trial outcome '" + std::string(text) +
                              "': unknown, expected one of " + kTrialOutcomeNames.List());
}

void TrialConfig::Validate() const {
  using namespace internal;
  plant.Validate();
  model::RequireInRange("trial config", "friction_spread", friction_spread, 0.0, 1.0,
                        model::Interval::kRightOpen, kRule);
  model::RequireInRange("trial config", "mass_spread", mass_spread, 0.0, 1.0,
                        model::Interval::kRightOpen, kRule);
  model::RequireInRange("trial config", "sensor_noise_spread", sensor_noise_spread, 0.0, 1.0,
                        model::Interval::kRightOpen, kRule);
  model::RequireNonNegative("trial config", "pose_noise_m", pose_noise_m, kRule);
  model::RequireNonNegative("trial config", "yaw_noise_rad", yaw_noise_rad, kRule);
  model::RequirePositive("trial config", "grasp_timeout_s", grasp_timeout_s, kRule);
  model::RequirePositive("trial config", "rest_joint_speed_rad_per_s", rest_joint_speed_rad_per_s,
                         kRule);
  model::RequirePositive("trial config", "rest_object_speed_m_per_s", rest_object_speed_m_per_s,
                         kRule);
  model::RequirePositive("trial config", "rest_object_angular_speed_rad_per_s",
                         rest_object_angular_speed_rad_per_s, kRule);
  model::RequirePositive("trial config", "no_grasp_clearance_m", no_grasp_clearance_m, kRule);
  model::RequirePositive("trial config", "preshape_stiffness_N_m_per_rad",
                         preshape_stiffness_N_m_per_rad, kRule);
  model::RequireNonNegative("trial config", "preshape_damping_N_m_s_per_rad",
                            preshape_damping_N_m_s_per_rad, kRule);
  model::RequirePositive("trial config", "contact_force_N", contact_force_N, kRule);
  model::RequirePositive("trial config", "tip_angle_rad", tip_angle_rad, kRule);
  if (tip_angle_rad > M_PI)
    model::FailField("trial config", "tip_angle_rad", tip_angle_rad, "must be <= pi", kRule);
  model::RequirePositive("trial config", "pushed_away_m", pushed_away_m, kRule);
  model::RequirePositive("trial config", "slip_tolerance_m", slip_tolerance_m, kRule);
  model::RequirePositive("trial config", "drop_lag_m", drop_lag_m, kRule);
  if (drop_lag_m <= slip_tolerance_m) {
    model::FailField("trial config", "drop_lag_m", drop_lag_m,
                     "must be > slip_tolerance_m (" + model::FormatG(slip_tolerance_m) + ")",
                     kRule);
  }
  model::RequirePositive("trial config", "log_period_s", log_period_s, kRule);
  model::RequirePositive("trial config", "stall_window_s", stall_window_s, kRule);
  model::RequirePositive("trial config", "stall_steps_per_ms", stall_steps_per_ms, kRule);
  model::RequirePositive("trial config", "disturb_weights", disturb_weights, kRule);
  model::RequirePositive("trial config", "disturb_hold_s", disturb_hold_s, kRule);
  model::RequirePositive("trial config", "disturb_max_displacement_m", disturb_max_displacement_m,
                         kRule);
}

std::array<Eigen::Vector3d, kNumDisturbances> DisturbanceForces(double mass_kg,
                                                                double gravity_m_per_s2,
                                                                double weights) {
  const double f = weights * mass_kg * gravity_m_per_s2;
  return {Eigen::Vector3d(f, 0, 0),  Eigen::Vector3d(-f, 0, 0), Eigen::Vector3d(0, f, 0),
          Eigen::Vector3d(0, -f, 0), Eigen::Vector3d(0, 0, f),  Eigen::Vector3d(0, 0, -f)};
}

void TrialSpec::Validate() const {
  model::RequireFinite("trial spec", "error_x_m", error_x_m, internal::kRule);
  model::RequireFinite("trial spec", "error_y_m", error_y_m, internal::kRule);
  model::RequireFinite("trial spec", "error_yaw_rad", error_yaw_rad, internal::kRule);
}

TrialPerturbation DrawPerturbation(const TrialConfig& config, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  TrialPerturbation p;
  p.friction_scale = internal::UniformSpread(rng, config.friction_spread);
  p.mass_scale = internal::UniformSpread(rng, config.mass_spread);
  p.sensor_noise_scale = internal::UniformSpread(rng, config.sensor_noise_spread);
  p.dx_m = config.pose_noise_m * internal::TruncatedNormal(rng);
  p.dy_m = config.pose_noise_m * internal::TruncatedNormal(rng);
  p.dyaw_rad = config.yaw_noise_rad * internal::TruncatedNormal(rng);
  p.noise_seed = rng();
  return p;
}

namespace {

enum class Stage { kArmApproach, kGrasp, kLift };

void WriteCsvHeader(std::ostream& out, const model::Hand& hand, int num_thumb_springs) {
  out << "t_s,phase";
  for (const model::Finger& f : hand.fingers()) {
    out << ',' << f.name << "_tip_x," << f.name << "_tip_y," << f.name << "_tip_z," << f.name
        << "_contact," << f.name << "_force_N";
  }
  for (int i = 0; i < num_thumb_springs; ++i) {
    out << ",spring" << i << "_length_m,spring" << i << "_spring_N,spring" << i << "_damping_N";
  }
  out << ",obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy,obj_qz";
  // Per actuated coordinate, named by its joint: the position (a prismatic joint's in m) and
  // the executor's external-torque estimate, what contact detection thresholds (0 in the arm
  // approach, before the executor runs).
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    const model::Joint& j = hand.coordinate_joint(k);
    const bool prismatic = j.type == model::JointType::kPrismatic;
    out << ',' << j.name << (prismatic ? "_q_m," : "_q_rad,") << j.name
        << (prismatic ? "_f_ext_N" : "_tau_ext_N_m");
  }
  out << '\n';
}

bool SameBits(const model::HandVector& a, const model::HandVector& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// An arm move a branch asks the plant for at this tick.
struct ArmRequest {
  bool move{false};
  Eigen::Vector3d p_target_WH_m{Eigen::Vector3d::Zero()};
  double duration_s{0.0};
  bool operator==(const ArmRequest& o) const {
    return move == o.move &&
           (!move || (p_target_WH_m == o.p_target_WH_m && duration_s == o.duration_s));
  }
};

// One controller's run. While the controllers give the plant the same inputs they share one
// plant (Trials::Run); from the first tick where they would differ, each continues on its own
// fork of it.
struct Branch {
  Branch(const model::Hand& hand, executor::ExecutorConfig config, std::ostream* csv_log,
         model::PoseTrack* pose_track, bool keep)
      : ecfg(std::move(config)), exec(hand, ecfg), log(csv_log), track(pose_track), wanted(keep) {}
  executor::ExecutorConfig ecfg;
  executor::GraspExecutor exec;
  std::ostream* log;
  model::PoseTrack* track;  // the pose track, or null
  bool wanted;  // its result is returned (else it only shadows the other until they part)
  bool active{true};
  bool command_ready{false};  // tau holds this tick's command (computed before a fork)
  TrialResult r;
  Stage stage{Stage::kArmApproach};
  double t_exec0{0.0};
  double z_obj0{0.0};
  double z_hand0{0.0};
  // The largest normal force the table put on the object during the hold, and when [N], [s].
  double hold_table_force_N{0.0};
  double hold_table_time_s{0.0};
  double next_log_s{0.0};
  // The stall guard's current window: its start (simulated time) and the plant's step count
  // then.
  double stall_t0_s{0.0};
  long stall_steps0{0};
  std::shared_ptr<Plant> plant;
  std::unique_ptr<SimHand> io;
  executor::HandState state;
  model::HandVector tau;
  ArmRequest arm_request;
  double wall_s{0.0};  // this branch's own part plus its share of the common part
};

// The trial runner for one or both controllers (see RunTrial and RunTrialPair).
class Trials {
 public:
  Trials(const model::Hand& hand, const model::Object& object, const model::GraspPlan& plan,
         const TrialSpec& spec, const TrialConfig& config);
  // Adds a controller; `keep`: its result is wanted.
  void Add(executor::Strategy strategy, std::ostream* csv_log, bool keep,
           model::PoseTrack* track = nullptr);
  void Run();
  TrialResult& result(int i) { return branches_[i]->r; }

 private:
  void Command(Branch& b);
  void WriteAndAdvance(Branch& b);
  void Monitor(Branch& b);
  void ApplyArmRequest(Branch& b);
  void Settle(Branch& b, TrialOutcome outcome, std::string detail);
  bool SettleStartOverlap(Plant& plant);
  std::string Where(const Branch& b) const;
  void Finalize(Branch& b);
  void Disturb(Branch& b);
  bool HeldByThumbAndFinger(const Branch& b, const Plant& plant) const;
  void Fork(const std::shared_ptr<Plant>& common);
  bool NoGraspSettled(const Branch& b, double t, std::string* detail) const;
  void WriteLogRow(Branch& b, double t, const Eigen::Isometry3d& X_WO);
  void RecordTrackSample(Branch& b);
  std::vector<Branch*> Active() const;

  const model::Hand& hand_;
  const model::GraspPlan& plan_;
  const TrialConfig& config_;
  model::Object object_;
  PlantConfig pcfg_;
  SimHandSensing sensing_;
  TrialPerturbation pert_;
  double friction_{0.0};
  Eigen::Isometry3d X_WO0_;
  /// The object's centre of mass in W at pose X_WO. Rise and displacement are measured there,
  /// not at the frame origin, which a mesh file puts anywhere (the YCB pitcher's lies 123 mm
  /// below its centre of mass, so a hold's 0.02 rad swing moved it ±2.5 mm while the centre of
  /// mass stood still); for the built-in primitives the two coincide.
  Eigen::Vector3d Com_W(const Eigen::Isometry3d& X_WO) const { return X_WO * object_.mass.p_OCm_m; }
  Eigen::Vector3d up_O_;
  PlantInitialState init_;
  std::vector<std::unique_ptr<Branch>> branches_;
  model::HandKinematics kin_;
  model::ChainDynamics dyn_;
  model::HandVector tau_g_;
  double dt_{0.0};
  double t_max_{0.0};
  double paths_end_s_{0.0};
};

Trials::Trials(const model::Hand& hand, const model::Object& object, const model::GraspPlan& plan,
               const TrialSpec& spec, const TrialConfig& config)
    : hand_(hand), plan_(plan), config_(config), object_(object), kin_(hand), dyn_(hand) {
  config.Validate();
  spec.Validate();
  pert_ = DrawPerturbation(config, spec.seed);
  // Perturbed object and plant.
  object_.mass.mass_kg *= pert_.mass_scale;
  object_.mass.I_Cm_kg_m2 *= pert_.mass_scale;
  pcfg_ = config.plant;
  // Every pair's coefficient scaled by the one seeded factor (the pairs resolved first, so a
  // pair that takes the object's or the common coefficient is scaled once).
  const PairFrictions mu = PairFriction(pcfg_.contact, object_.friction);
  object_.friction *= pert_.friction_scale;
  pcfg_.contact.finger_object_friction = mu.finger_object * pert_.friction_scale;
  pcfg_.contact.object_table_friction = mu.object_table * pert_.friction_scale;
  pcfg_.contact.hand_table_friction = mu.hand_table * pert_.friction_scale;
  friction_ = pcfg_.contact.finger_object_friction;
  pcfg_.actuator.torque_noise_N_m *= pert_.sensor_noise_scale;
  pcfg_.noise_seed = pert_.noise_seed;
  // The hand senses as its traits say (or as the config overrides), with the perturbed drives.
  sensing_ = SensingFor(hand, pcfg_.actuator, config.torque_kind);
  sensing_.ideal_estimate = config.ideal_external_torque;
  // Poses: the plan's expected object pose, moved by the error and the noise.
  const model::ArmMotion& arm = plan.arm;
  const Eigen::Isometry3d X_WO_expected = arm.X_WH_grasp * plan.X_HO;
  X_WO0_ = X_WO_expected;
  X_WO0_.linear() = Eigen::AngleAxisd(spec.error_yaw_rad + pert_.dyaw_rad, Eigen::Vector3d::UnitZ())
                        .toRotationMatrix() *
                    X_WO_expected.linear();
  X_WO0_.translation() +=
      Eigen::Vector3d(spec.error_x_m + pert_.dx_m, spec.error_y_m + pert_.dy_m, 0);
  up_O_ = X_WO0_.linear().transpose() * Eigen::Vector3d::UnitZ();
  init_.X_WH = arm.X_WH_grasp;
  init_.X_WH.translation() -= arm.approach_distance_m * arm.approach_direction_W;
  init_.X_WO = X_WO0_;
  tau_g_.resize(hand.num_coordinates());
  dt_ = pcfg_.control_period_s;
  t_max_ = arm.approach_duration_s + config.grasp_timeout_s + arm.lift_duration_s +
           arm.hold_duration_s + 1.0;
}

void Trials::Add(executor::Strategy strategy, std::ostream* csv_log, bool keep,
                 model::PoseTrack* track) {
  executor::ExecutorConfig ecfg =
      executor::BuildExecutorConfig(plan_, hand_, strategy, sensing_.kind, "trial plan");
  // The executor compensates the drive friction the simulated hand has (its drive model).
  ecfg.drive_friction.viscous_N_m_s_per_rad.setConstant(
      hand_.num_coordinates(), pcfg_.actuator.viscous_friction_N_m_s_per_rad);
  ecfg.drive_friction.coulomb_N_m.setConstant(hand_.num_coordinates(),
                                              pcfg_.actuator.coulomb_friction_N_m);
  ecfg.drive_friction.coulomb_velocity_rad_per_s = pcfg_.actuator.coulomb_velocity_rad_per_s;
  auto b = std::make_unique<Branch>(hand_, std::move(ecfg), csv_log, track, keep);
  if (track != nullptr) *track = model::PoseTrack{};
  b->r.perturbation = pert_;
  b->r.friction = friction_;
  b->r.object_mass_kg = object_.mass.mass_kg;
  b->r.torque_sensing = sensing_.kind;
  b->r.torque_noise_N_m =
      sensing_.kind == model::TorqueSensing::kJointTorqueSensor || sensing_.ideal_estimate
          ? pcfg_.actuator.torque_noise_N_m
          : 0.0;
  b->r.peak_finger_force_N.assign(hand_.num_fingers(), 0.0);
  b->state = executor::MakeHandState(hand_.num_coordinates(), sensing_.kind);
  b->tau = model::HandVector::Zero(hand_.num_coordinates());
  // The executor's paths end (with the overshoot) this long after its start [s].
  double end_s = 0.0;
  for (const executor::FingerConfig& f : b->ecfg.fingers) {
    if (!f.approach_path.empty()) end_s = std::max(end_s, f.approach_path.back().t_s);
  }
  if (b->ecfg.overshoot_m > 0.0) end_s += b->ecfg.overshoot_duration_s;
  paths_end_s_ = std::max(paths_end_s_, end_s);
  branches_.push_back(std::move(b));
}

std::vector<Branch*> Trials::Active() const {
  std::vector<Branch*> out;
  for (const auto& b : branches_) {
    if (b->active) out.push_back(b.get());
  }
  return out;
}

void Trials::Settle(Branch& b, TrialOutcome outcome, std::string detail) {
  b.r.outcome = outcome;
  b.r.detail = std::move(detail);
  Finalize(b);
}

void Trials::Finalize(Branch& b) {
  b.active = false;
  const Plant& plant = *b.plant;
  const Eigen::Isometry3d X_WO = plant.X_WO();
  if (X_WO.matrix().allFinite()) {
    b.r.X_WO_final = X_WO;
    if (b.r.lifted) b.r.object_rise_m = Com_W(X_WO).z() - b.z_obj0;
    b.r.tilt_rad = internal::TiltAngle(up_O_, X_WO);
  }
  b.r.final_finger_force_N = plant.contacts().finger_force_N;
  b.r.sim_time_s = plant.time_s();
  b.r.stats = plant.stats();
  // The final instant closes the track (unless a sample was just taken at it).
  if (b.track != nullptr && X_WO.matrix().allFinite() &&
      (b.track->samples.empty() || b.track->samples.back().t_s < plant.time_s())) {
    RecordTrackSample(b);
  }
}

bool Trials::HeldByThumbAndFinger(const Branch& b, const Plant& plant) const {
  const ContactSummary& c = plant.contacts();
  int thumb_touch = 0;
  int other_touch = 0;
  for (const executor::FingerConfig& fc : b.ecfg.fingers) {
    if (!(c.finger_force_N[fc.finger] > config_.contact_force_N)) continue;
    (hand_.fingers()[fc.finger].is_thumb ? thumb_touch : other_touch) += 1;
  }
  return thumb_touch > 0 && other_touch > 0;
}

// The disturbance test (see TrialDisturbance): on a fork of the branch's plant, its executor in
// the loop, the six forces in turn. The branch has settled; its plant is not changed.
void Trials::Disturb(Branch& b) {
  TrialDisturbance& d = b.r.disturbance;
  d = TrialDisturbance{};
  d.tested = true;
  const std::unique_ptr<Plant> plant = b.plant->Fork();
  SimHand io(*b.io, *plant);
  const double t0 = plant->time_s();
  const Eigen::Vector3d p_held = plant->X_WO().translation();
  const auto forces =
      DisturbanceForces(object_.mass.mass_kg, pcfg_.gravity_m_per_s2, config_.disturb_weights);
  d.force_N = forces[0].norm();
  const long ticks = std::max(1L, std::lround(config_.disturb_hold_s / dt_));
  std::string failure;
  // One control tick of the controller on the fork (see tick).
  auto step_once = [&](const std::string& name) {
    (void)io.Read(&b.state);
    const executor::ExecutorStatus st = b.exec.Update(b.state, &b.tau);
    if (executor::IsFault(st)) {
      failure = name + ": executor " + std::string(executor::ToString(st));
    } else if (io.Write(b.tau) != executor::HandIoStatus::kOk) {
      failure = name + ": the simulated hand rejected the command";
    } else if (io.Advance() != StepStatus::kOk) {
      failure = name + ": plant: " + plant->last_error();
    } else if (!plant->X_WO().matrix().allFinite()) {
      failure = name + ": non-finite object pose";
    }
    return failure.empty();
  };
  auto tick = [&](const std::string& name) {
    try {
      return step_once(name);
    } catch (const std::exception& e) {
      // A plant error ends the test (not held, the error named) instead of losing the trial's
      // result.
      std::string what = e.what();
      std::replace(what.begin(), what.end(), '\n', ' ');
      failure = name + ": plant error: " + what;
      return false;
    }
  };
  for (int k = 0; k < kNumDisturbances && failure.empty(); ++k) {
    const std::string name(kDisturbanceNames[static_cast<std::size_t>(k)]);
    double max_m = 0.0;
    try {
      plant->SetObjectForce(forces[static_cast<std::size_t>(k)]);
    } catch (const std::exception& e) {
      failure = name + ": plant error: " + e.what();
    }
    for (long i = 0; i < ticks && failure.empty(); ++i) {
      if (tick(name)) {
        max_m = std::max(max_m, (plant->X_WO().translation() - p_held).norm());
        if (max_m >= config_.disturb_max_displacement_m) {
          failure = name + ": the object moved " + model::FormatG(max_m) +
                    " m from the held pose at t " + model::FormatG(plant->time_s() - t0) +
                    " s of the test";
        }
      }
    }
    d.displacement_m[static_cast<std::size_t>(k)] = max_m;
    if (failure.empty() && !HeldByThumbAndFinger(b, *plant)) {
      failure = name + ": not held between the thumb and a finger after " +
                model::FormatG(config_.disturb_hold_s) + " s (moved " + model::FormatG(max_m) +
                " m)";
    }
    d.held[static_cast<std::size_t>(k)] = failure.empty();
  }
  d.passed = failure.empty();
  d.detail =
      d.passed ? "held under all six forces of " + model::FormatG(d.force_N) + " N" : failure;
  d.sim_time_s = plant->time_s() - t0;
}

void Trials::Fork(const std::shared_ptr<Plant>& common) {
  for (Branch* b : Active()) {
    b->r.controllers_part_time_s = common->time_s();
    if (!b->wanted) {
      b->active = false;  // a shadow ends where the controllers part
      continue;
    }
    b->plant = std::shared_ptr<Plant>(common->Fork());
    b->io = std::make_unique<SimHand>(*b->io, *b->plant);  // the sensing state carries over
  }
}

void Trials::Command(Branch& b) {
  Plant& plant = *b.plant;
  if (b.stage == Stage::kArmApproach) {
    // The fingers hold the preshape (joint PD with gravity compensation).
    const PlantSample& s = plant.sample();
    dyn_.Update(s.q, s.qd, plant.g_H(), /*momentum=*/false, /*mass_matrix=*/false);
    tau_g_ = dyn_.tau_g();
    b.tau = config_.preshape_stiffness_N_m_per_rad * (b.ecfg.q_preshape - s.q) -
            config_.preshape_damping_N_m_s_per_rad * s.qd - tau_g_;
    return;
  }
  (void)b.io->Read(&b.state);
  const executor::ExecutorStatus st = b.exec.Update(b.state, &b.tau);
  if (executor::IsFault(st)) {
    Settle(b, TrialOutcome::kControllerFault,
           "executor: " + std::string(executor::ToString(st)) + " (coordinate " +
               std::to_string(b.exec.fault_coordinate()) + ")");
  }
}

void Trials::WriteAndAdvance(Branch& b) {
  // Every active branch on this plant ends the same way here.
  std::vector<Branch*> on_plant;
  for (Branch* o : Active()) {
    if (o->plant == b.plant) on_plant.push_back(o);
  }
  const executor::HandIoStatus written = b.io->Write(b.tau);
  if (b.stage != Stage::kArmApproach && written != executor::HandIoStatus::kOk) {
    for (Branch* o : on_plant) {
      Settle(*o, TrialOutcome::kControllerFault, "the simulated hand rejected the command");
    }
    return;
  }
  const StepStatus advanced = b.io->Advance();
  if (advanced == StepStatus::kStalled) {
    const std::string why = "plant: " + b.plant->last_error() + ", " + Where(b);
    for (Branch* o : on_plant) Settle(*o, TrialOutcome::kSimStalled, why);
    return;
  }
  if (advanced != StepStatus::kOk) {
    const std::string why = "plant: " + b.plant->last_error();
    for (Branch* o : on_plant) Settle(*o, TrialOutcome::kSimulationDiverged, why);
    return;
  }
  if (!b.plant->X_WO().matrix().allFinite()) {
    for (Branch* o : on_plant) {
      Settle(*o, TrialOutcome::kSimulationDiverged, "non-finite object pose");
    }
    return;
  }
  // The stall guard (TrialConfig::stall_steps_per_ms), per branch (a fork inherits the steps).
  const double t = b.plant->time_s();
  const long steps = b.plant->stats().steps;
  std::string stalled;
  for (Branch* o : on_plant) {
    const double span_s = t - o->stall_t0_s;
    const long taken = steps - o->stall_steps0;
    const double rate = static_cast<double>(taken) / (1e3 * span_s);
    // Over the limit once the window's step budget is spent, even before the window ends.
    if (static_cast<double>(taken) > config_.stall_steps_per_ms * 1e3 * config_.stall_window_s) {
      o->r.peak_steps_per_ms = std::max(o->r.peak_steps_per_ms, rate);
      if (stalled.empty()) {
        stalled = "integrator stalled: " + std::to_string(taken) + " steps in " +
                  model::FormatG(1e3 * span_s) + " ms simulated (" + model::FormatG(rate) +
                  " steps per simulated ms, limit " + model::FormatG(config_.stall_steps_per_ms) +
                  " over " + model::FormatG(1e3 * config_.stall_window_s) +
                  " ms) to t = " + model::FormatG(t) + " s, " + Where(b);
      }
      continue;
    }
    if (span_s < config_.stall_window_s - 0.5 * dt_) continue;
    o->r.peak_steps_per_ms = std::max(o->r.peak_steps_per_ms, rate);
    o->stall_t0_s = t;
    o->stall_steps0 = steps;
  }
  if (!stalled.empty()) {
    for (Branch* o : on_plant) Settle(*o, TrialOutcome::kSimStalled, stalled);
  }
}

// Where a branch is: its stage and the hand part nearest the object (for a stall's detail).
std::string Trials::Where(const Branch& b) const {
  std::string out = "in the ";
  out += b.stage == Stage::kArmApproach ? std::string("arm approach")
         : b.stage == Stage::kGrasp
             ? "grasp (executor " + std::string(executor::ToString(b.exec.hand_phase())) + ")"
             : std::string("lift");
  try {
    const Plant::NearestHandPart near = b.plant->CalcNearestHandPart();
    if (std::isfinite(near.gap_m)) {
      out += near.gap_m < 0.0 ? "; the " + near.part + " is " + model::FormatG(-1e3 * near.gap_m) +
                                    " mm inside the object"
                              : "; the nearest hand part, the " + near.part + ", is " +
                                    model::FormatG(1e3 * near.gap_m) + " mm from the object";
    }
  } catch (const std::exception&) {
    // the state is not usable (diverged): the stage alone
  }
  return out;
}

// Settles every branch as start_overlap when the preshaped hand at the approach start overlaps
// the placed object (TrialConfig::check_start_overlap). True when it did.
bool Trials::SettleStartOverlap(Plant& plant) {
  if (!config_.check_start_overlap) return false;
  const Plant::NearestHandPart near = plant.CalcNearestHandPart();
  if (!(near.gap_m < 0.0)) return false;  // clear, or NaN: not measurable (Simbody's contact)
  const std::string detail =
      "the placed object overlaps the preshaped hand at the start of the arm approach: the " +
      near.part + " is " + model::FormatG(-1e3 * near.gap_m) +
      " mm inside it (the hand would have struck it on its way down; not simulated)";
  for (Branch* b : Active()) Settle(*b, TrialOutcome::kStartOverlap, detail);
  return true;
}

void Trials::WriteLogRow(Branch& b, double t, const Eigen::Isometry3d& X_WO) {
  const Plant& plant = *b.plant;
  const ContactSummary& c = plant.contacts();
  std::ostream& out = *b.log;
  out << model::FormatG(t) << ','
      << (b.stage == Stage::kArmApproach ? std::string_view("arm_approach")
                                         : executor::ToString(b.exec.hand_phase()));
  kin_.Update(plant.sample().q);
  const Eigen::Isometry3d X_WH = plant.X_WH();
  for (int f = 0; f < hand_.num_fingers(); ++f) {
    const Eigen::Vector3d p_W = X_WH * kin_.p_HS(f);
    const bool detected = b.stage != Stage::kArmApproach && b.exec.contact_detector().in_contact(f);
    out << ',' << model::FormatG(p_W.x()) << ',' << model::FormatG(p_W.y()) << ','
        << model::FormatG(p_W.z()) << ',' << (detected ? 1 : 0) << ','
        << model::FormatG(c.finger_force_N[f]);
  }
  for (int i = 0; i < b.exec.springs().num_thumb_springs(); ++i) {
    const executor::SpringReading& sr = b.exec.springs().thumb_reading(i);
    out << ',' << model::FormatG(sr.length_m) << ',' << model::FormatG(sr.spring_force_N) << ','
        << model::FormatG(sr.damping_force_N);
  }
  const Eigen::Quaterniond q_WO(X_WO.linear());
  out << ',' << model::FormatG(X_WO.translation().x()) << ','
      << model::FormatG(X_WO.translation().y()) << ',' << model::FormatG(X_WO.translation().z())
      << ',' << model::FormatG(q_WO.w()) << ',' << model::FormatG(q_WO.x()) << ','
      << model::FormatG(q_WO.y()) << ',' << model::FormatG(q_WO.z());
  const model::HandVector& q = plant.sample().q;
  const model::HandVector& tau_ext = b.exec.contact_detector().tau_ext_N_m();
  const bool estimating = b.stage != Stage::kArmApproach;
  for (int k = 0; k < hand_.num_coordinates(); ++k) {
    out << ',' << model::FormatG(q[k]) << ',' << model::FormatG(estimating ? tau_ext[k] : 0.0);
  }
  out << '\n';
}

void Trials::RecordTrackSample(Branch& b) {
  const Plant& plant = *b.plant;
  const ContactSummary& c = plant.contacts();
  model::PoseTrack& track = *b.track;
  const std::string_view phase = b.stage == Stage::kArmApproach
                                     ? std::string_view("arm_approach")
                                     : executor::ToString(b.exec.hand_phase());
  const auto it = std::find(track.phase_names.begin(), track.phase_names.end(), phase);
  model::PoseSample s;
  s.phase = static_cast<int>(it - track.phase_names.begin());
  if (it == track.phase_names.end()) track.phase_names.emplace_back(phase);
  s.t_s = plant.time_s();
  s.X_WH = plant.X_WH();
  s.q = plant.sample().q;
  s.X_WO = plant.X_WO();
  // The force the finger puts on the object: the opposite of the object's on the finger.
  s.F_on_object_W_N.reserve(c.finger_force_W_N.size());
  for (const Eigen::Vector3d& F : c.finger_force_W_N) s.F_on_object_W_N.push_back(-F);
  s.p_contact_W_m = c.finger_contact_point_W_m;
  s.detected.resize(static_cast<std::size_t>(hand_.num_fingers()));
  for (int f = 0; f < hand_.num_fingers(); ++f) {
    s.detected[static_cast<std::size_t>(f)] =
        b.stage != Stage::kArmApproach && b.exec.contact_detector().in_contact(f);
  }
  for (int i = 0; i < b.exec.springs().num_thumb_springs(); ++i) {
    const executor::SpringReading& sr = b.exec.springs().thumb_reading(i);
    s.spring_length_m.push_back(sr.length_m);
    s.spring_force_N.push_back(sr.spring_force_N);
  }
  track.samples.push_back(std::move(s));
}

bool Trials::NoGraspSettled(const Branch& b, double t, std::string* detail) const {
  const Plant& plant = *b.plant;
  if (!config_.settle_no_grasp_at_rest || b.exec.first_contact_finger() >= 0 ||
      t - b.t_exec0 < paths_end_s_) {
    return false;
  }
  for (double f : plant.contacts().finger_force_N) {
    if (f > 0.0) return false;
  }
  if (plant.contacts().palm_force_N > 0.0 ||
      plant.sample().qd.cwiseAbs().maxCoeff() >= config_.rest_joint_speed_rad_per_s ||
      plant.v_WO().norm() >= config_.rest_object_speed_m_per_s ||
      plant.w_WO().norm() >= config_.rest_object_angular_speed_rad_per_s) {
    return false;
  }
  const double gap_m = plant.CalcHandObjectGap();
  if (!(gap_m > config_.no_grasp_clearance_m)) return false;  // NaN: not measurable
  *detail = "no finger touches the object: the hand rests at the end of its paths " +
            model::FormatG(gap_m * 1e3) + " mm from it (settled at " + model::FormatG(t) +
            " s, before the " + model::FormatG(config_.grasp_timeout_s) + " s grasp timeout)";
  return true;
}

void Trials::Monitor(Branch& b) {
  b.arm_request = ArmRequest{};
  const Plant& plant = *b.plant;
  TrialResult& r = b.r;
  const model::ArmMotion& arm = plan_.arm;
  const double t = plant.time_s();
  const Eigen::Isometry3d X_WO = plant.X_WO();
  const ContactSummary& c = plant.contacts();
  auto touching = [&](int f) { return c.finger_force_N[f] > config_.contact_force_N; };
  for (int f = 0; f < hand_.num_fingers(); ++f) {
    r.peak_finger_force_N[f] = std::max(r.peak_finger_force_N[f], c.finger_force_N[f]);
    if (r.first_touch_finger < 0 && touching(f)) {
      r.first_touch_finger = f;
      r.first_touch_time_s = t;
    }
  }
  if (r.first_contact_finger < 0 && b.exec.first_contact_finger() >= 0) {
    r.first_contact_finger = b.exec.first_contact_finger();
    r.first_contact_time_s = b.exec.first_contact_time_s();  // HandState time is plant time
    r.displacement_at_detection_m = (Com_W(X_WO) - Com_W(X_WO0_)).head<2>().norm();
  }
  if ((b.log != nullptr || b.track != nullptr) && t + 0.5 * dt_ >= b.next_log_s) {
    b.next_log_s += config_.log_period_s;
    if (b.log != nullptr) WriteLogRow(b, t, X_WO);
    if (b.track != nullptr) RecordTrackSample(b);
  }

  const double displacement_m = (Com_W(X_WO) - Com_W(X_WO0_)).head<2>().norm();
  const double tilt_rad = internal::TiltAngle(up_O_, X_WO);
  if (b.stage != Stage::kLift) {
    r.displacement_before_lift_m = displacement_m;
    if (tilt_rad > config_.tip_angle_rad) {
      Settle(b, TrialOutcome::kTippedOver, "tilt " + model::FormatG(tilt_rad) + " rad");
      return;
    }
    if (displacement_m > config_.pushed_away_m) {
      Settle(b, TrialOutcome::kPushedAway, "displaced " + model::FormatG(displacement_m) + " m");
      return;
    }
  }

  if (b.stage == Stage::kArmApproach) {
    if (!plant.arm_moving()) {
      b.stage = Stage::kGrasp;
      b.t_exec0 = t;
    }
  } else if (b.stage == Stage::kGrasp) {
    bool lift = false;
    std::string detail;
    if (b.exec.hand_phase() == executor::HandPhase::kGraspComplete) {
      r.grasp_completed = true;
      r.grasp_complete_time_s = b.exec.grasp_complete_time_s();
      bool any = false;
      for (int f = 0; f < hand_.num_fingers(); ++f) any = any || touching(f);
      if (!any) {
        // The executor completed on contacts that are not the object (fingertips closing onto
        // each other with the object out of reach): lifting would lift nothing.
        Settle(b, TrialOutcome::kNoGrasp,
               "the grasp completed at t " + model::FormatG(r.grasp_complete_time_s) +
                   " s with no finger on the object (the fingers closed on each other)");
        return;
      }
      (void)b.exec.RequestLift();
      lift = true;
    } else if (t - b.t_exec0 >= config_.grasp_timeout_s) {
      bool any = false;
      for (int f = 0; f < hand_.num_fingers(); ++f) any = any || touching(f);
      if (!any) {
        Settle(
            b, TrialOutcome::kNoGrasp,
            "no finger touches the object after " + model::FormatG(config_.grasp_timeout_s) + " s");
        return;
      }
      lift = true;
    } else if (NoGraspSettled(b, t, &detail)) {
      Settle(b, TrialOutcome::kNoGrasp, std::move(detail));
      return;
    }
    if (lift) {
      b.stage = Stage::kLift;
      r.lifted = true;
      r.lift_start_time_s = t;
      b.z_obj0 = Com_W(X_WO).z();
      b.z_hand0 = plant.X_WH().translation().z();
      b.arm_request.move = true;
      b.arm_request.p_target_WH_m =
          plant.X_WH().translation() + arm.lift_height_m * Eigen::Vector3d::UnitZ();
      b.arm_request.duration_s = arm.lift_duration_s;
    }
  } else {
    const double hand_rise = plant.X_WH().translation().z() - b.z_hand0;
    const double obj_rise = Com_W(X_WO).z() - b.z_obj0;
    if (hand_rise - obj_rise > config_.drop_lag_m) {
      Settle(b, TrialOutcome::kDroppedOnLift,
             "object " + model::FormatG(hand_rise - obj_rise) + " m below the hand at t " +
                 model::FormatG(t) + " s");
      return;
    }
    // The hold: the arm has stopped at the lift height; a lifted object no longer touches the
    // table (TrialOutcome::kSuccess).
    if (t >= r.lift_start_time_s + arm.lift_duration_s - 0.5 * dt_ &&
        c.object_table_force_N > b.hold_table_force_N) {
      b.hold_table_force_N = c.object_table_force_N;
      b.hold_table_time_s = t;
    }
    if (t >= r.lift_start_time_s + arm.lift_duration_s + arm.hold_duration_s - 0.5 * dt_) {
      // Classify: risen with the hand and held by the thumb and at least one other finger.
      const std::string rose = "object rose " + model::FormatG(obj_rise) + " m of " +
                               model::FormatG(arm.lift_height_m) + " m (settled " +
                               model::FormatG(hand_rise - obj_rise) + " m in the fingers)";
      if (obj_rise < arm.lift_height_m - config_.slip_tolerance_m) {
        Settle(b, TrialOutcome::kDroppedOnLift,
               rose + ", more than the slip tolerance " + model::FormatG(config_.slip_tolerance_m) +
                   " m");
      } else if (b.hold_table_force_N > config_.contact_force_N) {
        Settle(b, TrialOutcome::kDroppedOnLift,
               rose + ", but it still rests on the table during the hold (the table pushes " +
                   model::FormatG(b.hold_table_force_N) + " N on it at t " +
                   model::FormatG(b.hold_table_time_s) +
                   " s): it turned in the fingers rather than leave the table");
      } else if (!HeldByThumbAndFinger(b, plant)) {
        Settle(b, TrialOutcome::kDroppedOnLift, rose + ", not held between the thumb and a finger");
      } else {
        Settle(b, TrialOutcome::kSuccess, rose);
        if (config_.disturb && b.wanted) Disturb(b);
      }
    }
  }
}

void Trials::ApplyArmRequest(Branch& b) {
  if (b.active && b.arm_request.move) {
    (void)b.plant->MoveArm(b.arm_request.p_target_WH_m, b.arm_request.duration_s);
  }
}

void Trials::Run() {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  auto lap = [&t0]() {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - t0).count();
    t0 = now;
    return s;
  };
  PlantInitialState init = init_;
  init.q = branches_.front()->ecfg.q_preshape;
  const auto common = std::make_shared<Plant>(hand_, object_, pcfg_, init);
  for (const auto& b : branches_) {
    b->plant = common;
    b->io = std::make_unique<SimHand>(*common, sensing_);
    if (b->log != nullptr) WriteCsvHeader(*b->log, hand_, b->exec.springs().num_thumb_springs());
  }
  (void)common->MoveArm(plan_.arm.X_WH_grasp.translation(), plan_.arm.approach_duration_s);
  if (SettleStartOverlap(*common)) {
    const double s = lap();
    double wanted = 0.0;
    for (const auto& b : branches_) wanted += b->wanted ? 1.0 : 0.0;
    for (const auto& b : branches_) b->r.wall_time_s = b->wanted ? s / wanted : 0.0;
    return;
  }

  // Lock step on the common plant while every active branch gives it the same inputs (the
  // same command bits, the same arm moves); at the first difference the plant is forked.
  auto any_wanted = [this] {
    for (const Branch* b : Active()) {
      if (b->wanted) return true;
    }
    return false;
  };
  // Each tick's wall time goes in equal shares to the wanted branches running in it.
  std::vector<Branch*> charged;  // the plant's construction: shared
  for (const auto& b : branches_) {
    if (b->wanted) charged.push_back(b.get());
  }
  auto charge = [&] {
    const double s = lap();
    for (Branch* b : charged) b->wall_s += s / static_cast<double>(charged.size());
    charged.clear();
  };
  for (;;) {
    charge();
    std::vector<Branch*> act = Active();
    if (!any_wanted() || common->time_s() >= t_max_) break;
    for (Branch* b : act) {
      if (b->wanted) charged.push_back(b);
    }
    bool shared = true;
    for (Branch* b : act) shared = shared && b->plant == common;
    if (!shared) break;
    for (Branch* b : act) Command(*b);
    act = Active();
    if (act.empty()) break;
    if (act.size() == 2 && !SameBits(act[0]->tau, act[1]->tau)) {
      for (Branch* b : act) b->command_ready = true;
      Fork(common);
      break;
    }
    WriteAndAdvance(*act.front());
    for (Branch* b : Active()) Monitor(*b);
    act = Active();
    if (act.size() == 2 && !(act[0]->arm_request == act[1]->arm_request)) {
      Fork(common);
      for (Branch* b : Active()) ApplyArmRequest(*b);
      break;
    }
    if (!act.empty()) ApplyArmRequest(*act.front());
  }
  charge();
  // Each wanted branch on its own plant (or the common one, if the other has ended) to its end;
  // a shadow whose wanted branch has ended stops.
  for (Branch* b : Active()) {
    if (!b->wanted) {
      b->active = false;
      continue;
    }
    while (b->active && b->plant->time_s() < t_max_) {
      if (!b->command_ready) Command(*b);
      b->command_ready = false;
      if (!b->active) break;
      WriteAndAdvance(*b);
      if (!b->active) break;
      Monitor(*b);
      ApplyArmRequest(*b);
    }
    if (b->active) {
      b->r.outcome = TrialOutcome::kNoGrasp;
      b->r.detail = "ran out of time (t_max " + model::FormatG(t_max_) + " s)";
      Finalize(*b);
    }
    b->wall_s += lap();
  }
  for (const auto& b : branches_) b->r.wall_time_s = b->wall_s;
}

}  // namespace

TrialResult RunTrial(const model::Hand& hand, const model::Object& object,
                     const model::GraspPlan& plan, executor::Strategy strategy,
                     const TrialSpec& spec, const TrialConfig& config, std::ostream* csv_log) {
  // The other controller shadows this one until their inputs to the plant part, so that this
  // trial takes the same course as in RunTrialPair (where the plant is forked there).
  const executor::Strategy other = strategy == executor::Strategy::kAdaptive
                                       ? executor::Strategy::kNonAdaptive
                                       : executor::Strategy::kAdaptive;
  Trials trials(hand, object, plan, spec, config);
  trials.Add(strategy, csv_log, /*keep=*/true);
  trials.Add(other, nullptr, /*keep=*/false);
  trials.Run();
  return std::move(trials.result(0));
}

TrialPair RunTrialPair(const model::Hand& hand, const model::Object& object,
                       const model::GraspPlan& plan, const TrialSpec& spec,
                       const TrialConfig& config, std::ostream* csv_log_adaptive,
                       std::ostream* csv_log_non_adaptive) {
  Trials trials(hand, object, plan, spec, config);
  trials.Add(executor::Strategy::kAdaptive, csv_log_adaptive, /*keep=*/true);
  trials.Add(executor::Strategy::kNonAdaptive, csv_log_non_adaptive, /*keep=*/true);
  trials.Run();
  TrialPair pair;
  pair.adaptive = std::move(trials.result(0));
  pair.non_adaptive = std::move(trials.result(1));
  return pair;
}

TrialResult RunTrialWithTrack(const model::Hand& hand, const model::Object& object,
                              const model::GraspPlan& plan, executor::Strategy strategy,
                              const TrialSpec& spec, const TrialConfig& config,
                              model::PoseTrack* track, std::ostream* csv_log) {
  const executor::Strategy other = strategy == executor::Strategy::kAdaptive
                                       ? executor::Strategy::kNonAdaptive
                                       : executor::Strategy::kAdaptive;
  Trials trials(hand, object, plan, spec, config);
  trials.Add(strategy, csv_log, /*keep=*/true, track);
  trials.Add(other, nullptr, /*keep=*/false);
  trials.Run();
  return std::move(trials.result(0));
}

TrialPair RunTrialPairWithTracks(const model::Hand& hand, const model::Object& object,
                                 const model::GraspPlan& plan, const TrialSpec& spec,
                                 const TrialConfig& config, model::PoseTrack* adaptive,
                                 model::PoseTrack* non_adaptive, std::ostream* csv_log_adaptive,
                                 std::ostream* csv_log_non_adaptive) {
  Trials trials(hand, object, plan, spec, config);
  trials.Add(executor::Strategy::kAdaptive, csv_log_adaptive, /*keep=*/true, adaptive);
  trials.Add(executor::Strategy::kNonAdaptive, csv_log_non_adaptive, /*keep=*/true, non_adaptive);
  trials.Run();
  TrialPair pair;
  pair.adaptive = std::move(trials.result(0));
  pair.non_adaptive = std::move(trials.result(1));
  return pair;
}

}  // namespace vsg::sim
