#include "planner/contact_support.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vsg::planner {

double CalcLiftSagAllowance(double weight_N, double impedance_stiffness_N_per_m,
                            double grip_safety_factor) {
  if (!std::isfinite(weight_N) || !std::isfinite(impedance_stiffness_N_per_m) ||
      !std::isfinite(grip_safety_factor) || weight_N < 0.0 ||
      !(impedance_stiffness_N_per_m > 0.0) || grip_safety_factor < 1.0) {
    throw std::invalid_argument(
        "CalcLiftSagAllowance: the weight must be finite and >= 0, the stiffness finite and > 0, "
        "the safety factor finite and >= 1");
  }
  return std::min(kLiftSagAllowance_m, grip_safety_factor * weight_N / impedance_stiffness_N_per_m);
}

FaceSupport CheckFaceSupport(const ObjectGeometry& geometry, const Eigen::Isometry3d& X_OW,
                             const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W, double r_m,
                             double sag_m, double max_tilt_rad) {
  if (!p_W.allFinite() || !n_W.allFinite() || !std::isfinite(r_m) || !std::isfinite(sag_m) ||
      !std::isfinite(max_tilt_rad) || r_m < 0.0 || sag_m < 0.0 || max_tilt_rad < 0.0 ||
      n_W.norm() < 0.5) {
    throw std::invalid_argument(
        "CheckFaceSupport: non-finite input, a negative radius, sag or tilt, or no normal");
  }
  const Eigen::Vector3d n = n_W.normalized();
  // Up along the face: +z with its normal part removed.
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - n.z() * n;
  FaceSupport out;
  out.normal_W = n;
  if (up.norm() < 1e-6 || sag_m == 0.0) return out;
  const Eigen::Vector3d centre_W = p_W + r_m * n + sag_m * up.normalized();
  const ClosestPoint cp = geometry.FindClosestPoint(X_OW * centre_W);
  // The moved sphere meets the surface before its radius: the face bends towards the finger.
  if (cp.signed_distance_m < r_m - 1e-6) return out;
  const Eigen::Vector3d to_centre_W = centre_W - X_OW.inverse() * cp.p_O_m;
  const double d = to_centre_W.norm();
  if (d <= 0.0) return out;
  out.normal_W = to_centre_W / d;
  out.tilt_rad = std::acos(std::clamp(out.normal_W.dot(n), -1.0, 1.0));
  out.supported = out.tilt_rad <= max_tilt_rad;
  return out;
}

}  // namespace vsg::planner
