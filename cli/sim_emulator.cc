// The Simbody-backed Allegro emulator and the Allegro demo pinch plan (see sim_emulator.h).

#include "cli/sim_emulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "planner/ik.h"

namespace vsg::cli {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kBelowTop_m = 0.025;    // contact height under the object's top face
constexpr double kBackOff_m = 0.025;     // preshape: each sphere backs off this far
constexpr double kSqueeze_m = 0.010;     // spring rest length = touch distance − this
constexpr double kPathDuration_s = 0.8;  // fingertip approach
constexpr int kPathPoints = 5;
constexpr double kMinTouchMargin_rad = 5.0 * kDeg;

int FingerIndex(const model::Hand& hand, const char* name) {
  const std::optional<int> f = hand.FindFinger(name);
  if (!f) {
    throw std::invalid_argument("MakeAllegroGraspPlan: hand '" + hand.name() + "' has no finger '" +
                                name + "'");
  }
  return *f;
}

double FingerMargin(const planner::InverseKinematics& ik, const model::HandVector& q, int f) {
  const model::Finger& finger = ik.hand().fingers()[f];
  double m = std::numeric_limits<double>::infinity();
  for (int k = finger.first_coordinate; k < finger.first_coordinate + finger.num_coordinates; ++k) {
    m = std::min({m, q[k] - ik.lower_limits()[k], ik.upper_limits()[k] - q[k]});
  }
  return m;
}

// IK along the straight segment from `from` to `to` (sphere centres), continued point by point
// from `q`; false when a point is out of reach or the solution jumps.
bool SegmentReachable(planner::InverseKinematics& ik, int f, const Vector3d& from,
                      const Vector3d& to, model::HandVector* q, double* margin) {
  constexpr int kSteps = 10;
  for (int s = 0; s <= kSteps; ++s) {
    const Vector3d p = from + (to - from) * (static_cast<double>(s) / kSteps);
    const planner::IkResult r = ik.SolveFinger(f, p, *q);
    if (r.status != planner::IkStatus::kConverged) return false;
    const model::Finger& finger = ik.hand().fingers()[f];
    const double jump = (r.q - *q).segment(finger.first_coordinate, finger.num_coordinates)
                            .cwiseAbs()
                            .maxCoeff();
    if (s > 0 && jump > 0.2) return false;
    *q = r.q;
    *margin = std::min(*margin, FingerMargin(ik, *q, f));
  }
  return true;
}

std::vector<model::PathPoint> SmoothPath(const Vector3d& from, const Vector3d& to) {
  std::vector<model::PathPoint> path;
  for (int k = 0; k < kPathPoints; ++k) {
    const double u = static_cast<double>(k) / (kPathPoints - 1);
    const double s = u * u * (3.0 - 2.0 * u);
    path.push_back({u * kPathDuration_s, k == kPathPoints - 1 ? to : Vector3d(from + s * (to - from))});
  }
  return path;
}

}  // namespace

model::GraspPlan MakeAllegroGraspPlan(const model::Hand& hand, const std::string& hand_sha256,
                                      const model::Object& object,
                                      const std::string& object_sha256, std::ostream* log) {
  if (!object.primitive || object.primitive->kind != model::Primitive::Kind::kCylinder) {
    throw std::invalid_argument("MakeAllegroGraspPlan: object '" + object.name +
                                "' is not a cylinder primitive (the pinch is planned for an "
                                "upright cylinder such as the glue stick)");
  }
  const double r = object.primitive->radius_m;
  const double h = object.primitive->height_m;
  const int thumb = FingerIndex(hand, "thumb");
  const int index = FingerIndex(hand, "index");
  const int middle = FingerIndex(hand, "middle");
  const int ring = FingerIndex(hand, "ring");
  const double rs_thumb = hand.fingers()[thumb].sphere_radius_m;
  const double rs_index = hand.fingers()[index].sphere_radius_m;

  planner::IkConfig ik_config;
  ik_config.tolerance_m = 1e-7;
  ik_config.num_restarts = 4;
  ik_config.max_iterations = 150;
  planner::InverseKinematics ik(hand, ik_config);

  // Seed: index flexed towards +x_H, thumb opposed (found by hand with `vsgrasp inspect`).
  model::HandVector seed = (ik.lower_limits() + ik.upper_limits()) / 2;
  auto set = [&](const char* joint, double value) {
    const std::optional<int> k = hand.FindCoordinate(joint);
    if (!k) {
      throw std::invalid_argument("MakeAllegroGraspPlan: hand '" + hand.name() +
                                  "' has no actuated joint '" + joint + "'");
    }
    seed[*k] = std::clamp(value, ik.lower_limits()[*k], ik.upper_limits()[*k]);
  };
  for (const char* f : {"index", "middle", "ring"}) {
    const std::string p(f);
    set((p + "_j0").c_str(), 0.0);
    set((p + "_j1").c_str(), 0.8);
    set((p + "_j2").c_str(), 0.5);
    set((p + "_j3").c_str(), 0.3);
  }
  set("thumb_j0", 1.2);
  set("thumb_j1", 0.3);
  set("thumb_j2", 0.5);
  set("thumb_j3", 0.5);

  // Search the object axis (y, z in H) and the contact depth x_H along the palm normal.
  struct Best {
    double score = -1.0;
    double xc = 0, yc = 0, zc = 0;
    model::HandVector q_touch, q_pre;
  } best;
  const Vector3d n_thumb_in = Vector3d::UnitZ();  // inward normal at the thumb contact
  for (double xc = 0.080; xc <= 0.120 + 1e-9; xc += 0.004) {
    for (double yc = 0.030; yc <= 0.060 + 1e-9; yc += 0.003) {
      for (double zc = 0.000; zc <= 0.040 + 1e-9; zc += 0.004) {
        const Vector3d axis(xc, yc, zc);
        const Vector3d s_thumb = axis - (r + rs_thumb) * n_thumb_in;
        const Vector3d s_index = axis + (r + rs_index) * n_thumb_in;
        model::HandVector q = seed;
        double margin = std::numeric_limits<double>::infinity();
        bool ok = true;
        for (const auto& [f, p] : {std::pair{thumb, s_thumb}, std::pair{index, s_index}}) {
          const planner::IkResult res = ik.SolveFinger(f, p, q);
          if (res.status != planner::IkStatus::kConverged) {
            ok = false;
            break;
          }
          q = res.q;
          margin = std::min(margin, FingerMargin(ik, q, f));
        }
        if (!ok || margin < kMinTouchMargin_rad || margin <= best.score) continue;
        // The preshape: back off along the outward normals, the whole segment reachable.
        model::HandVector q_pre = q;
        double pre_margin = margin;
        if (!SegmentReachable(ik, thumb, s_thumb, s_thumb - kBackOff_m * n_thumb_in, &q_pre,
                              &pre_margin) ||
            !SegmentReachable(ik, index, s_index, s_index + kBackOff_m * n_thumb_in, &q_pre,
                              &pre_margin)) {
          continue;
        }
        const double score = std::min(margin, 2.0 * pre_margin);
        if (score > best.score) best = {score, xc, yc, zc, q, q_pre};
      }
    }
  }
  if (best.score < 0.0) {
    throw std::runtime_error("MakeAllegroGraspPlan: no object placement lets thumb and index "
                             "reach the contacts and back off " +
                             std::to_string(kBackOff_m) + " m");
  }
  const Vector3d axis(best.xc, best.yc, best.zc);
  const Vector3d c_thumb = axis - r * n_thumb_in;
  const Vector3d c_index = axis + r * n_thumb_in;
  const Vector3d s_thumb = axis - (r + rs_thumb) * n_thumb_in;
  const Vector3d s_index = axis + (r + rs_index) * n_thumb_in;

  // Preshape: thumb and index backed off, middle and ring parked straight.
  model::HandVector q_pre = best.q_pre;
  for (int f : {middle, ring}) {
    const model::Finger& finger = hand.fingers()[f];
    for (int k = finger.first_coordinate; k < finger.first_coordinate + finger.num_coordinates; ++k) {
      q_pre[k] = std::clamp(0.0, ik.lower_limits()[k], ik.upper_limits()[k]);
    }
  }

  // World: palm down (x_H = −z_W), fingers along x_W (z_H = x_W), y_H = y_W.
  Eigen::Matrix3d R_WH;
  R_WH.col(0) = -Vector3d::UnitZ();
  R_WH.col(1) = Vector3d::UnitY();
  R_WH.col(2) = Vector3d::UnitX();
  Isometry3d X_WO = Isometry3d::Identity();
  X_WO.translation() = Vector3d(0, 0, h / 2);
  const Vector3d p_W_contact_axis(0, 0, h - kBelowTop_m);  // the axis point at contact height
  Isometry3d X_WH = Isometry3d::Identity();
  X_WH.linear() = R_WH;
  X_WH.translation() = p_W_contact_axis - R_WH * Vector3d(best.xc, best.yc, best.zc);

  model::GraspPlan plan;
  plan.planner_version = kAllegroPlanVersion;
  plan.hand = {hand.name(), hand_sha256};
  plan.object = {object.name, object_sha256};
  plan.X_HO = X_WH.inverse() * X_WO;
  plan.approach = "top";
  plan.arm.X_WH_grasp = X_WH;
  plan.arm.approach_direction_W = Vector3d(0, 0, -1);
  plan.arm.approach_distance_m = 0.05;
  plan.arm.approach_duration_s = 0.5;
  plan.arm.lift_height_m = 0.05;
  plan.arm.lift_duration_s = 0.5;
  plan.arm.hold_duration_s = 1.0;
  plan.fingers.push_back({hand.fingers()[thumb].name, c_thumb, n_thumb_in,
                          SmoothPath(s_thumb - kBackOff_m * n_thumb_in, s_thumb)});
  plan.fingers.push_back({hand.fingers()[index].name, c_index, -n_thumb_in,
                          SmoothPath(s_index + kBackOff_m * n_thumb_in, s_index)});
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    plan.preshape.emplace_back(hand.coordinate_joint(k).name,
                               std::clamp(q_pre[k], hand.lower_limits()[k], hand.upper_limits()[k]));
  }
  const double touch = (s_thumb - s_index).norm();
  // Stiffness as in the paper; the damping is far below its 100 N·s/m: an Allegro fingertip
  // has an effective mass of ≈ 0.02 kg and the loop runs at 333 Hz, where 100 N·s/m would be
  // unstable (D·dt/m ≫ 2); 3 N·s/m is about 0.7 of critical.
  plan.thumb_springs.push_back({hand.fingers()[index].name, touch - kSqueeze_m, 220.0, 3.0});
  plan.contact_detection = {0.06, 30.0, 0.006};
  plan.impedance = {200.0, 2.0};
  plan.torque_feedback = {1.0};  // no torque sensors: eq. 11 is not available
  plan.completion = {0.01, 0.2};
  plan.quality = {0.0, 0.0, false,
                  "not computed: two point contacts cannot resist a torque about the line "
                  "through them (epsilon 0 in 6-D)"};
  std::ostringstream why;
  why << "Two-finger (thumb-index) pinch from above of the " << object.name << " (cylinder "
      << 2000 * r << " mm x " << 1000 * h << " mm) with the Allegro Hand V4, written by "
      << kAllegroPlanVersion << ". Palm down, fingers horizontal; thumb and index opposed along "
      << "z_H, contacts " << 1000 * kBelowTop_m << " mm under the top face. Object axis in H ("
      << 1000 * best.xc << ", " << 1000 * best.yc << ", " << 1000 * best.zc
      << ") mm, chosen on a grid for the largest joint-limit margin (" << best.score / kDeg
      << " deg). Preshape: each sphere backed off " << 1000 * kBackOff_m
      << " mm along its outward normal; middle and ring parked straight. Thumb spring 220 N/m "
      << "(paper), rest length = touch distance - 10 mm (about 2.2 N squeeze), damping 3 N s/m "
      << "(the paper's 100 N s/m is unstable at 333 Hz on fingertips of about 0.02 kg). "
      << "Contact threshold 0.06 N m on the driver's momentum-observer estimate; K_c 200 N/m, "
      << "D_c 2 N s/m; no torque feedback (no torque sensors).";
  plan.rationale = why.str();
  model::ValidateGraspPlan(plan, "allegro pinch");
  if (log != nullptr) {
    *log << "allegro pinch of " << object.name << ": object axis in H (" << 1000 * best.xc << ", "
         << 1000 * best.yc << ", " << 1000 * best.zc << ") mm, joint margin "
         << best.score / kDeg << " deg, touch distance " << 1000 * touch << " mm\n";
  }
  return plan;
}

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
