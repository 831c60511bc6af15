#include "planner/springs.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace vsg::planner {
namespace {

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream s;
    s << "SpringRequest: " << field << " = " << value << " must be finite and positive";
    throw std::invalid_argument(s.str());
  }
}

void RequireNonNegative(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream s;
    s << "SpringRequest: " << field << " = " << value << " must be finite and non-negative";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

std::string_view ToString(TorqueSensing sensing) {
  switch (sensing) {
    case TorqueSensing::kAuto:
      return "auto";
    case TorqueSensing::kJointTorqueSensor:
      return "joint_torque_sensor";
    case TorqueSensing::kExternalEstimate:
      return "external_estimate";
  }
  return "auto";
}

TorqueSensing TorqueSensingFromString(std::string_view text) {
  for (TorqueSensing s : {TorqueSensing::kAuto, TorqueSensing::kJointTorqueSensor,
                          TorqueSensing::kExternalEstimate}) {
    if (text == ToString(s)) return s;
  }
  throw std::invalid_argument("torque sensing '" + std::string(text) +
                              "': expected one of auto, joint_torque_sensor, external_estimate");
}

TorqueSensing ResolveTorqueSensing(TorqueSensing sensing, const model::Hand& hand) {
  if (sensing != TorqueSensing::kAuto) return sensing;
  return hand.name() == "allegro-v4" ? TorqueSensing::kExternalEstimate
                                     : TorqueSensing::kJointTorqueSensor;
}

void SpringRequest::Validate() const {
  RequirePositive("thumb_stiffness_N_per_m", thumb_stiffness_N_per_m);
  RequireNonNegative("thumb_damping_N_s_per_m", thumb_damping_N_s_per_m);
  if (thumb_damping_ratio) RequirePositive("thumb_damping_ratio", *thumb_damping_ratio);
  RequirePositive("collision_stiffness_N_per_m", collision_stiffness_N_per_m);
  RequireNonNegative("collision_damping_N_s_per_m", collision_damping_N_s_per_m);
  if (collision_damping_ratio) RequirePositive("collision_damping_ratio", *collision_damping_ratio);
  RequirePositive("collision_margin_m", collision_margin_m);
  RequirePositive("min_grip_force_N", min_grip_force_N);
  if (!std::isfinite(grip_safety_factor) || grip_safety_factor < 1.0) {
    std::ostringstream s;
    s << "SpringRequest: grip_safety_factor = " << grip_safety_factor
      << " must be finite and at least 1";
    throw std::invalid_argument(s.str());
  }
  RequirePositive("sensor_noise_N_m", sensor_noise_N_m);
  RequirePositive("estimate_noise_N_m", estimate_noise_N_m);
  RequirePositive("threshold_sigmas", threshold_sigmas);
  RequirePositive("impedance_stiffness_N_per_m", impedance_stiffness_N_per_m);
  RequirePositive("impedance_damping_ratio", impedance_damping_ratio);
}

double CalcGripForce(const SpringRequest& request, int num_fingers, double friction,
                     double mass_kg) {
  if (num_fingers < 2) throw std::invalid_argument("CalcGripForce: at least 2 fingers");
  if (!std::isfinite(friction) || friction <= 0.0) {
    throw std::invalid_argument("CalcGripForce: friction must be finite and positive");
  }
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    throw std::invalid_argument("CalcGripForce: mass_kg must be finite and positive");
  }
  const double needed = request.grip_safety_factor * mass_kg * model::kStandardGravity_m_per_s2 /
                        (2.0 * friction * (num_fingers - 1));
  return std::max(request.min_grip_force_N, needed);
}

double CalcRestLength(double contact_distance_m, double grip_force_N, double stiffness_N_per_m) {
  for (double v : {contact_distance_m, grip_force_N, stiffness_N_per_m}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(
          "CalcRestLength: the contact distance, grip force and stiffness must be finite and "
          "positive");
    }
  }
  const double rest = contact_distance_m - grip_force_N / stiffness_N_per_m;
  if (rest <= 0.0) {
    std::ostringstream s;
    s << "CalcRestLength: a squeeze of " << grip_force_N / stiffness_N_per_m
      << " m is not shorter than the contact distance " << contact_distance_m << " m";
    throw std::invalid_argument(s.str());
  }
  return rest;
}

double CalcEffectiveMass(const model::HandKinematics& kinematics, int finger,
                         const Eigen::Vector3d& u_H) {
  const model::Hand& hand = kinematics.hand();
  if (finger < 0 || finger >= hand.num_fingers()) {
    throw std::invalid_argument("CalcEffectiveMass: finger index out of range");
  }
  if (!u_H.allFinite() || std::abs(u_H.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("CalcEffectiveMass: u_H must be a unit vector");
  }
  model::HandMatrix M;
  kinematics.CalcMassMatrix(&M);
  const model::Finger& f = hand.fingers()[static_cast<std::size_t>(finger)];
  const Eigen::MatrixXd Mf =
      M.block(f.first_coordinate, f.first_coordinate, f.num_coordinates, f.num_coordinates);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Mf);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 1e-15) {
    throw std::runtime_error("CalcEffectiveMass: finger '" + f.name +
                             "' has a singular mass matrix");
  }
  const Eigen::VectorXd Jtu = kinematics.J_S(finger).transpose() * u_H;
  const double inv = Jtu.dot(ldlt.solve(Jtu));
  if (!(inv > 0.0)) {
    throw std::runtime_error("CalcEffectiveMass: finger '" + f.name +
                             "' cannot move its fingertip along u (singular Jacobian)");
  }
  return 1.0 / inv;
}

double CalcDamping(double damping_ratio, double stiffness_N_per_m, double mass_kg) {
  for (double v : {damping_ratio, stiffness_N_per_m, mass_kg}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(
          "CalcDamping: ratio, stiffness and mass must be finite and "
          "positive");
    }
  }
  return 2.0 * damping_ratio * std::sqrt(stiffness_N_per_m * mass_kg);
}

double CalcDampingRatio(double damping_N_s_per_m, double stiffness_N_per_m, double mass_kg) {
  return damping_N_s_per_m / (2.0 * std::sqrt(stiffness_N_per_m * mass_kg));
}

}  // namespace vsg::planner
