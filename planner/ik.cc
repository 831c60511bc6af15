#include "planner/ik.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/format.h"

namespace vsg::planner {
namespace {

using model::FingerJacobian;
using model::FingerVector;
using model::HandVector;

// A coordinate within this of a limit counts as at the limit for the projection.
constexpr double kAtLimit = 1e-12;
// A step shorter than this (in coordinates) ends an attempt: nothing moves any more.
constexpr double kTinyStep = 1e-15;

}  // namespace

std::string_view ToString(IkStatus status) { return kIkStatusNames.Name(status); }

void IkConfig::Validate() const {
  auto fail = [](const char* field, double v, const char* rule) {
    throw std::invalid_argument(std::string("IkConfig: ") + field + " = " + model::FormatG(v, 17) +
                                " must be " + rule);
  };
  if (!(std::isfinite(tolerance_m) && tolerance_m > 0.0)) {
    fail("tolerance_m", tolerance_m, "finite and > 0");
  }
  if (max_iterations < 1) fail("max_iterations", max_iterations, ">= 1");
  if (num_restarts < 0) fail("num_restarts", num_restarts, ">= 0");
  if (!(std::isfinite(initial_damping_m) && initial_damping_m > 0.0)) {
    fail("initial_damping_m", initial_damping_m, "finite and > 0");
  }
  if (!(std::isfinite(min_damping_m) && min_damping_m > 0.0 &&
        min_damping_m <= initial_damping_m)) {
    fail("min_damping_m", min_damping_m, "finite, > 0 and <= initial_damping_m");
  }
  if (!(std::isfinite(max_damping_m) && max_damping_m >= initial_damping_m)) {
    fail("max_damping_m", max_damping_m, "finite and >= initial_damping_m");
  }
  if (!(std::isfinite(max_step) && max_step > 0.0)) fail("max_step", max_step, "finite and > 0");
}

InverseKinematics::InverseKinematics(const model::Hand& hand, const IkConfig& config)
    : hand_(&hand), config_(config), kinematics_(hand), engine_(config.seed) {
  config_.Validate();
  const int n = hand.num_coordinates();
  lower_ = hand.lower_limits();
  upper_ = hand.upper_limits();
  for (int k = 0; k < n; ++k) {
    // Continuous joints have infinite limits; restarts sample them in one turn.
    if (!std::isfinite(lower_[k])) lower_[k] = -std::numbers::pi;
    if (!std::isfinite(upper_[k])) upper_[k] = std::numbers::pi;
  }
  // A coupled joint θ = m·q + offset with its own limits restricts its actuated coordinate.
  for (const model::Joint& joint : hand.joints()) {
    if (!joint.is_mimic || joint.coordinate < 0 || joint.mimic_multiplier == 0.0) continue;
    if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper)) continue;
    const double a = (joint.lower - joint.mimic_offset) / joint.mimic_multiplier;
    const double b = (joint.upper - joint.mimic_offset) / joint.mimic_multiplier;
    const int k = joint.coordinate;
    lower_[k] = std::max(lower_[k], std::min(a, b));
    upper_[k] = std::min(upper_[k], std::max(a, b));
    if (lower_[k] > upper_[k]) {
      throw std::invalid_argument("hand '" + hand.name() + "': joint '" + joint.name +
                                  "' coupled to '" + hand.coordinate_joint(k).name +
                                  "' leaves it no range within both joints' limits");
    }
  }
}

double InverseKinematics::NextUniform() {
  // 53 random bits → [0, 1); std::uniform_real_distribution is not specified bit for bit.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

Eigen::Vector3d InverseKinematics::CalcSphereCentre(int finger,
                                                    const Eigen::Ref<const HandVector>& q) {
  if (q.size() != hand_->num_coordinates()) {
    throw std::invalid_argument("CalcSphereCentre: q has " + std::to_string(q.size()) +
                                " entries, the hand has " +
                                std::to_string(hand_->num_coordinates()) + " coordinates");
  }
  if (finger < 0 || finger >= hand_->num_fingers()) {
    throw std::invalid_argument("CalcSphereCentre: finger index " + std::to_string(finger) +
                                " out of range [0, " + std::to_string(hand_->num_fingers()) + ")");
  }
  kinematics_.Update(q);
  return kinematics_.p_HS(finger);
}

InverseKinematics::Attempt InverseKinematics::RunAttempt(int finger, const Eigen::Vector3d& target,
                                                         HandVector* q) {
  const model::Finger& f = hand_->fingers()[finger];
  const int first = f.first_coordinate;
  const int n = f.num_coordinates;
  Attempt out;
  kinematics_.Update(*q);
  Eigen::Vector3d e = target - kinematics_.p_HS(finger);
  double err = e.norm();
  FingerJacobian J = kinematics_.J_S(finger);
  double lambda = config_.initial_damping_m;
  HandVector q_try = *q;
  FingerJacobian Jf(3, n);
  FingerVector dq(n);
  std::array<bool, model::kMaxFingerDofs> locked{};
  while (err > config_.tolerance_m && out.iterations < config_.max_iterations) {
    ++out.iterations;
    // Projected DLS step: drop the coordinates that sit at a limit and would be pushed out.
    locked.fill(false);
    for (int pass = 0; pass <= n; ++pass) {
      Jf = J;
      for (int i = 0; i < n; ++i) {
        if (locked[i]) Jf.col(i).setZero();
      }
      const Eigen::Matrix3d A =
          Jf * Jf.transpose() + (lambda * lambda) * Eigen::Matrix3d::Identity();
      dq.noalias() = Jf.transpose() * A.ldlt().solve(e);
      bool newly_locked = false;
      for (int i = 0; i < n; ++i) {
        if (locked[i]) continue;
        const double qi = (*q)[first + i];
        if ((qi <= lower_[first + i] + kAtLimit && dq[i] < 0.0) ||
            (qi >= upper_[first + i] - kAtLimit && dq[i] > 0.0)) {
          locked[i] = true;
          newly_locked = true;
        }
      }
      if (!newly_locked) break;
    }
    for (int i = 0; i < n; ++i) {
      if (locked[i]) dq[i] = 0.0;
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > config_.max_step) dq *= config_.max_step / largest;
    if (dq.cwiseAbs().maxCoeff() < kTinyStep) break;  // stuck against the limits
    q_try = *q;
    for (int i = 0; i < n; ++i) {
      const int k = first + i;
      q_try[k] = std::clamp((*q)[k] + dq[i], lower_[k], upper_[k]);
    }
    kinematics_.Update(q_try);
    const Eigen::Vector3d e_try = target - kinematics_.p_HS(finger);
    const double err_try = e_try.norm();
    if (err_try < err) {
      *q = q_try;
      e = e_try;
      err = err_try;
      J = kinematics_.J_S(finger);
      lambda = std::max(lambda * 0.25, config_.min_damping_m);
    } else {
      lambda *= 8.0;
      if (lambda > config_.max_damping_m) break;  // no descent left: a local minimum
    }
  }
  out.residual_m = err;
  return out;
}

IkResult InverseKinematics::Solve(std::span<const FingertipTarget> targets,
                                  const Eigen::Ref<const HandVector>& q_seed) {
  const int n = hand_->num_coordinates();
  if (q_seed.size() != n) {
    throw std::invalid_argument("IK: the seed has " + std::to_string(q_seed.size()) +
                                " entries, hand '" + hand_->name() + "' has " + std::to_string(n) +
                                " coordinates");
  }
  if (!q_seed.allFinite()) throw std::invalid_argument("IK: the seed has a non-finite entry");
  std::array<bool, model::kMaxFingers> seen{};
  for (const FingertipTarget& t : targets) {
    if (t.finger < 0 || t.finger >= hand_->num_fingers()) {
      throw std::invalid_argument("IK: finger index " + std::to_string(t.finger) +
                                  " out of range [0, " + std::to_string(hand_->num_fingers()) +
                                  ")");
    }
    const std::string& name = hand_->fingers()[t.finger].name;
    if (seen[t.finger]) throw std::invalid_argument("IK: finger '" + name + "' targeted twice");
    seen[t.finger] = true;
    if (!t.p_HS.allFinite()) {
      throw std::invalid_argument("IK: the target of finger '" + name + "' is not finite");
    }
  }
  engine_.seed(config_.seed);
  IkResult result;
  result.status = IkStatus::kConverged;
  result.q = q_seed.cwiseMax(lower_).cwiseMin(upper_);
  HandVector q_try;
  HandVector q_best;
  for (const FingertipTarget& t : targets) {
    const model::Finger& f = hand_->fingers()[t.finger];
    const int first = f.first_coordinate;
    const int m = f.num_coordinates;
    double best = std::numeric_limits<double>::infinity();
    q_best = result.q;
    for (int attempt = 0; attempt <= config_.num_restarts; ++attempt) {
      q_try = result.q;
      if (attempt > 0) {
        for (int k = first; k < first + m; ++k) {
          q_try[k] = lower_[k] + (upper_[k] - lower_[k]) * NextUniform();
        }
      }
      const Attempt a = RunAttempt(t.finger, t.p_HS, &q_try);
      ++result.attempts;
      result.iterations += a.iterations;
      if (a.residual_m < best) {
        best = a.residual_m;
        q_best.segment(first, m) = q_try.segment(first, m);
      }
      if (best <= config_.tolerance_m) break;
    }
    result.q.segment(first, m) = q_best.segment(first, m);
    result.finger_residual_m[t.finger] = best;
    result.residual_m = std::max(result.residual_m, best);
    if (best > config_.tolerance_m) result.status = IkStatus::kUnreachable;
  }
  return result;
}

IkResult InverseKinematics::SolveFinger(int finger, const Eigen::Vector3d& p_HS,
                                        const Eigen::Ref<const HandVector>& q_seed) {
  const FingertipTarget target{finger, p_HS};
  return Solve(std::span<const FingertipTarget>(&target, 1), q_seed);
}

}  // namespace vsg::planner
