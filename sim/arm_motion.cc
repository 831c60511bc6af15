#include "sim/arm_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vsg::sim {

ArmTrajectory::ArmTrajectory(const Eigen::Vector3d& p_WH_m) : start_(p_WH_m) {
  if (!p_WH_m.allFinite()) {
    throw std::invalid_argument("arm trajectory: the start position must be finite");
  }
}

double ArmTrajectory::AppendMove(double t_now_s, const Eigen::Vector3d& p_target_WH_m,
                                 double duration_s) {
  if (!std::isfinite(t_now_s) || !p_target_WH_m.allFinite()) {
    throw std::invalid_argument("arm move: time and target must be finite");
  }
  if (!std::isfinite(duration_s) || !(duration_s > 0.0)) {
    throw std::invalid_argument("arm move: duration_s must be finite and > 0 (got " +
                                std::to_string(duration_s) + ")");
  }
  Move m;
  m.t0 = std::max(t_now_s, end_time_s());
  m.T = duration_s;
  m.p0 = final_target_m();
  m.p1 = p_target_WH_m;
  moves_.push_back(m);
  return m.t0 + m.T;
}

ArmSample ArmTrajectory::Evaluate(double t_s) const {
  ArmSample out;
  out.p_WH_m = start_;
  // Moves are in time order and do not overlap: the last one that has started decides.
  for (auto it = moves_.rbegin(); it != moves_.rend(); ++it) {
    if (t_s < it->t0) continue;
    const double tau = std::min((t_s - it->t0) / it->T, 1.0);
    const double t2 = tau * tau, t3 = t2 * tau;
    const double s = t3 * (10.0 + tau * (-15.0 + 6.0 * tau));
    const double ds = tau < 1.0 ? 30.0 * t2 * (1.0 - tau) * (1.0 - tau) / it->T : 0.0;
    const double dds =
        tau < 1.0 ? 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (it->T * it->T) : 0.0;
    const Eigen::Vector3d d = it->p1 - it->p0;
    out.p_WH_m = it->p0 + s * d;
    out.v_WH_m_per_s = ds * d;
    out.a_WH_m_per_s2 = dds * d;
    return out;
  }
  return out;
}

}  // namespace vsg::sim
