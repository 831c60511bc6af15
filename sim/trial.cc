#include "sim/trial.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <random>
#include <stdexcept>
#include <utility>

#include "executor/executor.h"
#include "model/kinematics.h"
#include "sim/sim_hand.h"

namespace vsg::sim {
namespace internal {
namespace {

constexpr std::array<std::pair<TrialOutcome, std::string_view>, 7> kOutcomeNames{{
    {TrialOutcome::kSuccess, "success"},
    {TrialOutcome::kDroppedOnLift, "dropped_on_lift"},
    {TrialOutcome::kTippedOver, "tipped_over"},
    {TrialOutcome::kPushedAway, "pushed_away"},
    {TrialOutcome::kNoGrasp, "no_grasp"},
    {TrialOutcome::kSimulationDiverged, "simulation_diverged"},
    {TrialOutcome::kControllerFault, "controller_fault"},
}};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

[[noreturn]] void Bad(std::string_view where, std::string_view field, std::string_view rule,
                      double value) {
  throw std::invalid_argument(std::string(where) + ": " + std::string(field) + ": " +
                              std::string(rule) + " (got " + Num(value) + ")");
}

void RequireFinite(std::string_view where, std::string_view field, double v) {
  if (!std::isfinite(v)) Bad(where, field, "must be finite", v);
}
void RequirePositive(std::string_view field, double v) {
  RequireFinite("trial config", field, v);
  if (v <= 0.0) Bad("trial config", field, "must be > 0", v);
}
void RequireNonNegative(std::string_view field, double v) {
  RequireFinite("trial config", field, v);
  if (v < 0.0) Bad("trial config", field, "must be >= 0", v);
}
void RequireSpread(std::string_view field, double v) {
  RequireFinite("trial config", field, v);
  if (v < 0.0 || v >= 1.0) Bad("trial config", field, "must be in [0, 1)", v);
}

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

std::string_view ToString(TrialOutcome outcome) {
  for (const auto& [value, name] : internal::kOutcomeNames) {
    if (value == outcome) return name;
  }
  return "unknown";
}

TrialOutcome TrialOutcomeFromString(std::string_view text) {
  std::string known;
  for (const auto& [value, name] : internal::kOutcomeNames) {
    if (name == text) return value;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  throw std::invalid_argument("trial outcome '" + std::string(text) +
                              "': unknown, expected one of " + known);
}

void TrialConfig::Validate() const {
  using namespace internal;
  plant.Validate();
  RequireSpread("friction_spread", friction_spread);
  RequireSpread("mass_spread", mass_spread);
  RequireSpread("sensor_noise_spread", sensor_noise_spread);
  RequireNonNegative("pose_noise_m", pose_noise_m);
  RequireNonNegative("yaw_noise_rad", yaw_noise_rad);
  RequirePositive("grasp_timeout_s", grasp_timeout_s);
  RequirePositive("preshape_stiffness_N_m_per_rad", preshape_stiffness_N_m_per_rad);
  RequireNonNegative("preshape_damping_N_m_s_per_rad", preshape_damping_N_m_s_per_rad);
  RequirePositive("contact_force_N", contact_force_N);
  RequirePositive("tip_angle_rad", tip_angle_rad);
  if (tip_angle_rad > M_PI) Bad("trial config", "tip_angle_rad", "must be <= pi", tip_angle_rad);
  RequirePositive("pushed_away_m", pushed_away_m);
  RequirePositive("slip_tolerance_m", slip_tolerance_m);
  RequirePositive("drop_lag_m", drop_lag_m);
  if (drop_lag_m <= slip_tolerance_m) {
    Bad("trial config", "drop_lag_m", "must be > slip_tolerance_m (" + Num(slip_tolerance_m) + ")",
        drop_lag_m);
  }
  RequirePositive("log_period_s", log_period_s);
}

void TrialSpec::Validate() const {
  internal::RequireFinite("trial spec", "error_x_m", error_x_m);
  internal::RequireFinite("trial spec", "error_y_m", error_y_m);
  internal::RequireFinite("trial spec", "error_yaw_rad", error_yaw_rad);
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
  out << ",obj_x,obj_y,obj_z,obj_qw,obj_qx,obj_qy,obj_qz\n";
}

}  // namespace

TrialResult RunTrial(const model::Hand& hand, const model::Object& object,
                     const model::GraspPlan& plan, executor::Strategy strategy,
                     const TrialSpec& spec, const TrialConfig& config, std::ostream* csv_log) {
  using internal::Num;
  config.Validate();
  spec.Validate();
  const auto wall0 = std::chrono::steady_clock::now();
  TrialResult r;
  r.perturbation = DrawPerturbation(config, spec.seed);
  const TrialPerturbation& pert = r.perturbation;

  // Perturbed object and plant.
  model::Object obj = object;
  obj.mass.mass_kg *= pert.mass_scale;
  obj.mass.I_Cm_kg_m2 *= pert.mass_scale;
  PlantConfig pcfg = config.plant;
  if (pcfg.contact.friction > 0.0) {
    pcfg.contact.friction *= pert.friction_scale;
    r.friction = pcfg.contact.friction;
  } else {
    obj.friction *= pert.friction_scale;
    r.friction = obj.friction;
  }
  r.object_mass_kg = obj.mass.mass_kg;
  pcfg.actuator.torque_noise_N_m *= pert.sensor_noise_scale;
  pcfg.noise_seed = pert.noise_seed;

  executor::ExecutorConfig ecfg =
      executor::BuildExecutorConfig(plan, hand, strategy, config.torque_kind, "trial plan");

  // Poses: the plan's expected object pose, moved by the error and the noise.
  const model::ArmMotion& arm = plan.arm;
  const Eigen::Isometry3d X_WO_expected = arm.X_WH_grasp * plan.X_HO;
  Eigen::Isometry3d X_WO0 = X_WO_expected;
  X_WO0.linear() = Eigen::AngleAxisd(spec.error_yaw_rad + pert.dyaw_rad, Eigen::Vector3d::UnitZ())
                       .toRotationMatrix() *
                   X_WO_expected.linear();
  X_WO0.translation() += Eigen::Vector3d(spec.error_x_m + pert.dx_m, spec.error_y_m + pert.dy_m, 0);
  PlantInitialState init;
  init.X_WH = arm.X_WH_grasp;
  init.X_WH.translation() -= arm.approach_distance_m * arm.approach_direction_W;
  init.X_WO = X_WO0;
  init.q = ecfg.q_preshape;

  Plant plant(hand, obj, pcfg, init);
  SimHand sim(plant, config.torque_kind);
  executor::GraspExecutor exec(hand, ecfg);
  const int n = hand.num_coordinates();
  const int num_fingers = hand.num_fingers();
  executor::HandState state = executor::MakeHandState(n, config.torque_kind);
  model::HandVector tau = model::HandVector::Zero(n);
  model::HandVector tau_g(n);
  model::HandKinematics kin(hand);
  r.peak_finger_force_N.assign(num_fingers, 0.0);

  const Eigen::Vector3d up_O = X_WO0.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double dt = pcfg.control_period_s;
  Stage stage = Stage::kArmApproach;
  (void)plant.MoveArm(arm.X_WH_grasp.translation(), arm.approach_duration_s);
  double t_exec0 = 0.0;
  double z_obj0 = 0.0;
  double z_hand0 = 0.0;
  double next_log_s = 0.0;
  const int num_springs = exec.springs().num_thumb_springs();
  if (csv_log != nullptr) WriteCsvHeader(*csv_log, hand, num_springs);
  const double t_max = arm.approach_duration_s + config.grasp_timeout_s + arm.lift_duration_s +
                       arm.hold_duration_s + 1.0;
  bool settled = false;
  auto settle = [&](TrialOutcome outcome, std::string detail) {
    r.outcome = outcome;
    r.detail = std::move(detail);
    settled = true;
  };
  auto touching = [&](int f) {
    return plant.contacts().finger_force_N[f] > config.contact_force_N;
  };

  while (!settled && plant.time_s() < t_max) {
    // Control.
    if (stage == Stage::kArmApproach) {
      const PlantSample& s = plant.sample();
      kin.Update(s.q);
      kin.CalcGravityForces(plant.g_H(), &tau_g);
      tau = config.preshape_stiffness_N_m_per_rad * (ecfg.q_preshape - s.q) -
            config.preshape_damping_N_m_s_per_rad * s.qd - tau_g;
      (void)sim.Write(tau);
    } else {
      (void)sim.Read(&state);
      const executor::ExecutorStatus st = exec.Update(state, &tau);
      if (executor::IsFault(st)) {
        settle(TrialOutcome::kControllerFault, "executor: " + std::string(executor::ToString(st)) +
                                                   " (coordinate " +
                                                   std::to_string(exec.fault_coordinate()) + ")");
        break;
      }
      if (sim.Write(tau) != executor::HandIoStatus::kOk) {
        settle(TrialOutcome::kControllerFault, "the simulated hand rejected the command");
        break;
      }
    }
    if (sim.Advance() != StepStatus::kOk) {
      settle(TrialOutcome::kSimulationDiverged, "plant: " + plant.last_error());
      break;
    }
    const double t = plant.time_s();
    const Eigen::Isometry3d X_WO = plant.X_WO();
    if (!X_WO.matrix().allFinite()) {
      settle(TrialOutcome::kSimulationDiverged, "non-finite object pose");
      break;
    }

    // Monitors.
    const ContactSummary& c = plant.contacts();
    for (int f = 0; f < num_fingers; ++f) {
      r.peak_finger_force_N[f] = std::max(r.peak_finger_force_N[f], c.finger_force_N[f]);
      if (r.first_touch_finger < 0 && touching(f)) {
        r.first_touch_finger = f;
        r.first_touch_time_s = t;
      }
    }
    if (r.first_contact_finger < 0 && exec.first_contact_finger() >= 0) {
      r.first_contact_finger = exec.first_contact_finger();
      // HandState time is plant time.
      r.first_contact_time_s = exec.first_contact_time_s();
    }

    if (csv_log != nullptr && t + 0.5 * dt >= next_log_s) {
      next_log_s += config.log_period_s;
      std::ostream& out = *csv_log;
      out << internal::Num(t) << ','
          << (stage == Stage::kArmApproach ? std::string_view("arm_approach")
                                           : executor::ToString(exec.hand_phase()));
      kin.Update(plant.sample().q);
      const Eigen::Isometry3d X_WH = plant.X_WH();
      for (int f = 0; f < num_fingers; ++f) {
        const Eigen::Vector3d p_W = X_WH * kin.p_HS(f);
        const bool detected = stage != Stage::kArmApproach && exec.contact_detector().in_contact(f);
        out << ',' << internal::Num(p_W.x()) << ',' << internal::Num(p_W.y()) << ','
            << internal::Num(p_W.z()) << ',' << (detected ? 1 : 0) << ','
            << Num(c.finger_force_N[f]);
      }
      for (int i = 0; i < num_springs; ++i) {
        const executor::SpringReading& sr = exec.springs().thumb_reading(i);
        out << ',' << Num(sr.length_m) << ',' << Num(sr.spring_force_N) << ','
            << Num(sr.damping_force_N);
      }
      const Eigen::Quaterniond q_WO(X_WO.linear());
      out << ',' << Num(X_WO.translation().x()) << ',' << Num(X_WO.translation().y()) << ','
          << Num(X_WO.translation().z()) << ',' << Num(q_WO.w()) << ',' << Num(q_WO.x()) << ','
          << Num(q_WO.y()) << ',' << Num(q_WO.z()) << '\n';
    }

    const double displacement_m = (X_WO.translation() - X_WO0.translation()).head<2>().norm();
    const double tilt_rad = internal::TiltAngle(up_O, X_WO);
    if (stage != Stage::kLift) {
      r.displacement_before_lift_m = displacement_m;
      if (tilt_rad > config.tip_angle_rad) {
        settle(TrialOutcome::kTippedOver, "tilt " + internal::Num(tilt_rad) + " rad");
        break;
      }
      if (displacement_m > config.pushed_away_m) {
        settle(TrialOutcome::kPushedAway, "displaced " + internal::Num(displacement_m) + " m");
        break;
      }
    }

    if (stage == Stage::kArmApproach) {
      if (!plant.arm_moving()) {
        stage = Stage::kGrasp;
        t_exec0 = t;
      }
    } else if (stage == Stage::kGrasp) {
      bool lift = false;
      if (exec.hand_phase() == executor::HandPhase::kGraspComplete) {
        r.grasp_completed = true;
        r.grasp_complete_time_s = exec.grasp_complete_time_s();
        (void)exec.RequestLift();
        lift = true;
      } else if (t - t_exec0 >= config.grasp_timeout_s) {
        bool any = false;
        for (int f = 0; f < num_fingers; ++f) any = any || touching(f);
        if (!any) {
          settle(TrialOutcome::kNoGrasp, "no finger touches the object after " +
                                             internal::Num(config.grasp_timeout_s) + " s");
          break;
        }
        lift = true;
      }
      if (lift) {
        stage = Stage::kLift;
        r.lifted = true;
        r.lift_start_time_s = t;
        z_obj0 = X_WO.translation().z();
        z_hand0 = plant.X_WH().translation().z();
        (void)plant.MoveArm(
            plant.X_WH().translation() + arm.lift_height_m * Eigen::Vector3d::UnitZ(),
            arm.lift_duration_s);
      }
    } else {
      const double hand_rise = plant.X_WH().translation().z() - z_hand0;
      const double obj_rise = X_WO.translation().z() - z_obj0;
      if (hand_rise - obj_rise > config.drop_lag_m) {
        settle(TrialOutcome::kDroppedOnLift, "object " + internal::Num(hand_rise - obj_rise) +
                                                 " m below the hand at t " + internal::Num(t) +
                                                 " s");
        break;
      }
      if (t >= r.lift_start_time_s + arm.lift_duration_s + arm.hold_duration_s - 0.5 * dt) {
        // Classify: risen with the hand and held by the thumb and at least one other finger.
        int thumb_touch = 0;
        int other_touch = 0;
        for (const executor::FingerConfig& fc : ecfg.fingers) {
          if (!touching(fc.finger)) continue;
          (hand.fingers()[fc.finger].is_thumb ? thumb_touch : other_touch) += 1;
        }
        if (obj_rise < arm.lift_height_m - config.slip_tolerance_m) {
          settle(TrialOutcome::kDroppedOnLift, "object rose " + internal::Num(obj_rise) + " m of " +
                                                   internal::Num(arm.lift_height_m) + " m");
        } else if (thumb_touch == 0 || other_touch == 0) {
          settle(TrialOutcome::kDroppedOnLift, "not held between the thumb and a finger");
        } else {
          settle(TrialOutcome::kSuccess, "object rose " + internal::Num(obj_rise) + " m");
        }
        break;
      }
    }
  }
  if (!settled) {
    r.outcome = TrialOutcome::kNoGrasp;
    r.detail = "ran out of time (t_max " + internal::Num(t_max) + " s)";
  }

  const Eigen::Isometry3d X_WO = plant.X_WO();
  if (X_WO.matrix().allFinite()) {
    if (r.lifted) r.object_rise_m = X_WO.translation().z() - z_obj0;
    r.tilt_rad = internal::TiltAngle(up_O, X_WO);
  }
  r.final_finger_force_N = plant.contacts().finger_force_N;
  r.sim_time_s = plant.time_s();
  r.stats = plant.stats();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

TrialPair RunTrialPair(const model::Hand& hand, const model::Object& object,
                       const model::GraspPlan& plan, const TrialSpec& spec,
                       const TrialConfig& config, std::ostream* csv_log_adaptive,
                       std::ostream* csv_log_non_adaptive) {
  TrialPair pair;
  pair.adaptive = RunTrial(hand, object, plan, executor::Strategy::kAdaptive, spec, config,
                           csv_log_adaptive);
  pair.non_adaptive = RunTrial(hand, object, plan, executor::Strategy::kNonAdaptive, spec, config,
                               csv_log_non_adaptive);
  return pair;
}

}  // namespace vsg::sim
