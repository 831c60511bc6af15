#include "executor/executor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/chain_dynamics.h"
#include "model/kinematics.h"

namespace vsg::executor {
namespace {

// Validates the config and replaces every damping ratio by its damping value,
// D = 2 ζ √(K m_eff) with m_eff along the spring at the preshape (virtual_springs.h).
ExecutorConfig Resolve(const model::Hand& hand, ExecutorConfig config) {
  ValidateExecutorConfig(config, hand);
  model::HandKinematics kin(hand);
  kin.Update(config.q_preshape);
  model::ChainDynamics dyn(hand);
  dyn.Update(config.q_preshape, model::HandVector::Zero(hand.num_coordinates()),
             Eigen::Vector3d::Zero(), /*momentum=*/false, /*mass_matrix=*/true);
  model::HandMatrix M;
  dyn.CalcMassMatrix(&M);
  auto resolve = [&](std::vector<SpringConfig>* springs, const char* name) {
    for (std::size_t i = 0; i < springs->size(); ++i) {
      SpringConfig& s = (*springs)[i];
      if (!s.damping_ratio) continue;
      const double m = EffectiveSpringMass(kin, M, s.finger_a, s.finger_b);
      if (!(m > 0.0) || !std::isfinite(m)) {
        throw std::invalid_argument(
            std::string("executor config: ") + name + "[" + std::to_string(i) +
            "].damping_ratio: the effective mass along the spring between '" +
            hand.fingers()[s.finger_a].name + "' and '" + hand.fingers()[s.finger_b].name +
            "' is undefined at the preshape (coincident fingertips, massless links or a "
            "singular configuration); give damping_N_s_per_m instead");
      }
      s.damping_N_s_per_m = 2.0 * *s.damping_ratio * std::sqrt(s.stiffness_N_per_m * m);
    }
  };
  resolve(&config.thumb_springs, "thumb_springs");
  resolve(&config.collision_springs, "collision_springs");
  return config;
}

std::vector<int> Participants(const ExecutorConfig& config) {
  std::vector<int> p;
  for (const FingerConfig& f : config.fingers) p.push_back(f.finger);
  return p;
}

bool AllFinite(const model::HandVector& v) { return v.allFinite(); }

}  // namespace

std::string_view ToString(ExecutorStatus status) { return kExecutorStatusNames.Name(status); }

std::string_view ToString(HandPhase phase) { return kHandPhaseNames.Name(phase); }

std::string_view ToString(FingerPhase phase) { return kFingerPhaseNames.Name(phase); }

GraspExecutor::GraspExecutor(const model::Hand& hand, ExecutorConfig config)
    : hand_(&hand),
      config_(Resolve(hand, std::move(config))),
      dyn_(hand),
      frame_(hand, config_.thumb_springs, config_.collision_springs),
      detector_(hand, config_.contact_detection, config_.torque_kind, Participants(config_)),
      participants_(Participants(config_)),
      slot_of_finger_(hand.fingers().size(), -1),
      path_cursor_(config_.fingers.size(), 0),
      finger_phase_(hand.fingers().size(), FingerPhase::kIdle),
      joint_impedance_(hand.fingers().size(), false),
      k_p_(hand.fingers().size(), 0.0),
      d_p_(hand.fingers().size(), 0.0),
      q_d_(hand.fingers().size()),
      null_space_hold_(hand.fingers().size(), false),
      q_null_space_(hand.fingers().size()),
      P_null_space_(hand.fingers().size()),
      x_d_(hand.fingers().size(), Eigen::Vector3d::Zero()),
      x_p_(hand.fingers().size(), Eigen::Vector3d::Zero()),
      tip_speed_(hand.fingers().size(), 0.0),
      rest_without_contact_s_(hand.fingers().size(), 0.0) {
  const int n = hand.num_coordinates();
  for (std::size_t s = 0; s < participants_.size(); ++s) {
    slot_of_finger_[participants_[s]] = static_cast<int>(s);
    std::vector<model::PathPoint> path = config_.fingers[s].approach_path;
    planned_end_.push_back(path.size() - 1);
    if (config_.overshoot_m > 0.0) {
      model::PathPoint end = path.back();
      end.t_s += config_.overshoot_duration_s;
      end.p_H_m += config_.overshoot_m * config_.fingers[s].contact_normal_H;
      path.push_back(end);
    }
    paths_.push_back(std::move(path));
  }
  if (config_.hold_planned_squeeze && config_.strategy == Strategy::kAdaptive) {
    for (int i = 0; i < frame_.num_thumb_springs(); ++i) {
      const SpringConfig& sp = frame_.thumb_spring(i);
      const int sa = slot_of_finger_[sp.finger_a];
      const int sb = slot_of_finger_[sp.finger_b];
      if (sa < 0 || sb < 0) continue;
      const double d_p_m =
          (paths_[sa][planned_end_[sa]].p_H_m - paths_[sb][planned_end_[sb]].p_H_m).norm();
      frame_.SetSqueezeHold(i, d_p_m - sp.length_m,
                            hand.fingers()[sp.finger_a].sphere_radius_m +
                                hand.fingers()[sp.finger_b].sphere_radius_m);
    }
  }
  effort_limit_ = hand.effort_limits() * config_.safety.effort_limit_fraction;
  const DriveFrictionCompensation& df = config_.drive_friction;
  viscous_compensation_ =
      df.viscous_N_m_s_per_rad.size() == n && (df.viscous_N_m_s_per_rad.array() != 0.0).any();
  coulomb_compensation_ = df.coulomb_N_m.size() == n && (df.coulomb_N_m.array() != 0.0).any();
  for (int f = 0; f < hand.num_fingers(); ++f) tips_.J_S[f] = &dyn_.J_S(f);
  tau_gravity_.setZero(n);
  tau_frame_.setZero(n);
  tau_ctrl_.setZero(n);
  tau_unclamped_.setZero(n);
  Reset();
}

void GraspExecutor::Reset() noexcept {
  started_ = false;
  t0_s_ = 0.0;
  t_prev_s_ = 0.0;
  hand_phase_ = HandPhase::kApproach;
  caged_ = false;
  x_centroid_hold_H_.setZero();
  first_height_hold_H_.setZero();
  first_height_fresh_ = false;
  shape_hold_H_.setZero();
  shape_projector_.setZero();
  shape_free_dims_ = 0;
  fault_ = ExecutorStatus::kOk;
  fault_coordinate_ = -1;
  first_contact_finger_ = -1;
  first_contact_time_s_ = 0.0;
  complete_time_s_ = 0.0;
  rest_time_s_ = 0.0;
  detector_.Reset();
  frame_.ResetEngagement();
  std::fill(path_cursor_.begin(), path_cursor_.end(), 0);
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    const model::Finger& finger = hand_->fingers()[f];
    const int slot = slot_of_finger_[f];
    tip_speed_[f] = 0.0;
    rest_without_contact_s_[f] = 0.0;
    null_space_hold_[f] = false;
    q_null_space_[f].setZero(finger.num_coordinates);
    P_null_space_[f].setZero(finger.num_coordinates, finger.num_coordinates);
    if (slot < 0) {
      finger_phase_[f] = FingerPhase::kIdle;
      joint_impedance_[f] = true;
      k_p_[f] = config_.joint_gains.idle_stiffness_N_m_per_rad;
      d_p_[f] = config_.joint_gains.idle_damping_N_m_s_per_rad;
      q_d_[f] = config_.q_preshape.segment(finger.first_coordinate, finger.num_coordinates);
      x_d_[f].setZero();
      x_p_[f].setZero();
    } else {
      finger_phase_[f] = FingerPhase::kApproach;
      joint_impedance_[f] = false;
      k_p_[f] = 0.0;
      d_p_[f] = 0.0;
      q_d_[f].setZero(finger.num_coordinates);
      x_d_[f] = paths_[slot].front().p_H_m;
      x_p_[f] = x_d_[f];
    }
  }
  tau_gravity_.setZero();
  tau_frame_.setZero();
  tau_ctrl_.setZero();
  tau_unclamped_.setZero();
}

bool GraspExecutor::RequestLift() noexcept {
  if (hand_phase_ != HandPhase::kGraspComplete) return false;
  hand_phase_ = HandPhase::kLift;
  return true;
}

ExecutorStatus GraspExecutor::Fault(ExecutorStatus status, int coordinate,
                                    model::HandVector* tau_cmd) noexcept {
  fault_ = status;
  fault_coordinate_ = coordinate;
  hand_phase_ = HandPhase::kFault;
  tau_cmd->setZero(hand_->num_coordinates());
  return status;
}

ExecutorStatus GraspExecutor::CheckInput(const HandState& state) noexcept {
  const int n = hand_->num_coordinates();
  fault_coordinate_ = -1;
  if (!state.valid) return ExecutorStatus::kFaultInvalidState;
  if (state.q.size() != n || state.qd.size() != n || state.tau_measured.size() != n) {
    return ExecutorStatus::kFaultBadInputSize;
  }
  if (state.tau_kind != config_.torque_kind) return ExecutorStatus::kFaultTorqueKindMismatch;
  if (!std::isfinite(state.t_s) || !state.g_H.allFinite()) {
    return ExecutorStatus::kFaultNonFiniteInput;
  }
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(state.q[k]) || !std::isfinite(state.qd[k]) ||
        !std::isfinite(state.tau_measured[k])) {
      fault_coordinate_ = k;
      return ExecutorStatus::kFaultNonFiniteInput;
    }
  }
  if (started_ && !(state.t_s > t_prev_s_)) return ExecutorStatus::kFaultTimeNotIncreasing;
  const double margin = config_.safety.joint_limit_margin_rad;
  for (int k = 0; k < n; ++k) {
    if (state.q[k] < hand_->lower_limits()[k] - margin ||
        state.q[k] > hand_->upper_limits()[k] + margin) {
      fault_coordinate_ = k;
      return ExecutorStatus::kFaultJointLimit;
    }
  }
  return ExecutorStatus::kOk;
}

Eigen::Vector3d GraspExecutor::DesiredTip(int slot, double t_path_s) noexcept {
  const std::vector<model::PathPoint>& path = paths_[slot];
  std::size_t& k = path_cursor_[slot];
  while (k + 1 < path.size() && t_path_s >= path[k + 1].t_s) ++k;
  if (k + 1 >= path.size() || t_path_s <= path[k].t_s) return path[k].p_H_m;
  const double s = (t_path_s - path[k].t_s) / (path[k + 1].t_s - path[k].t_s);
  return path[k].p_H_m + s * (path[k + 1].p_H_m - path[k].p_H_m);
}

void GraspExecutor::AdvancePhases(const HandState& state) noexcept {
  const double t = state.t_s;
  const double dt = t - t_prev_s_;
  if (hand_phase_ == HandPhase::kApproach) {
    int first = -1;
    for (int f : participants_) {
      if (detector_.new_contact(f) &&
          (first < 0 || detector_.threshold_ratio(f) > detector_.threshold_ratio(first))) {
        first = f;
      }
    }
    if (first >= 0) {
      first_contact_finger_ = first;
      first_contact_time_s_ = t;
      if (config_.strategy == Strategy::kAdaptive) {
        // Phase 3: the first finger stays compliantly where it touched, q_d = q(t_c), k_p = 0.
        const model::Finger& ff = hand_->fingers()[first];
        q_d_[first] = state.q.segment(ff.first_coordinate, ff.num_coordinates);
        k_p_[first] = 0.0;
        d_p_[first] = config_.joint_gains.reactive_damping_N_m_s_per_rad;
        joint_impedance_[first] = true;
        for (int f : participants_) {
          finger_phase_[f] = f == first                ? FingerPhase::kReactive
                             : detector_.in_contact(f) ? FingerPhase::kContact
                                                       : FingerPhase::kAdaptive;
        }
        hand_phase_ = HandPhase::kAdaptive;
        frame_.Engage(tips_);
      }
    }
  }
  for (int f : participants_) {
    if (detector_.new_contact(f) && (finger_phase_[f] == FingerPhase::kApproach ||
                                     finger_phase_[f] == FingerPhase::kAdaptive)) {
      finger_phase_[f] = FingerPhase::kContact;
    }
  }
  // Fingers out of reach (file comment); the thumb (participants_[0]) never is.
  const int thumb = participants_.front();
  const auto at_rest = [&](int f) { return tip_speed_[f] < config_.completion.rest_speed_m_per_s; };
  int others_touching = 0;
  for (int f : participants_) {
    if (f == thumb) continue;
    if (detector_.touching(f)) ++others_touching;
    const bool resting_short = !detector_.touching(f) && at_rest(f);
    rest_without_contact_s_[f] = resting_short ? rest_without_contact_s_[f] + dt : 0.0;
  }
  const bool held = detector_.touching(thumb) && others_touching > 0;
  auto done = [&](int f) {
    return detector_.touching(f) || (held && f != thumb && out_of_reach(f));
  };
  if (!caged_ && hand_phase_ == HandPhase::kAdaptive) {
    bool all = true;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int f : participants_) {
      all = all && done(f);
      centroid += tips_.p_HS[f];
    }
    if (all) {
      caged_ = true;
      x_centroid_hold_H_ = centroid / static_cast<double>(participants_.size());
      // The first finger keeps the height it holds the object at (file comment).
      if (first_contact_finger_ >= 0) {
        first_height_hold_H_ = tips_.p_HS[first_contact_finger_];
        first_height_fresh_ = true;
      }
      if (config_.hold_grasp_shape) {
        const double g_norm = state.g_H.norm();
        const Eigen::Vector3d up_H = config_.keep_planned_height && g_norm > 0.0
                                         ? Eigen::Vector3d(-state.g_H / g_norm)
                                         : Eigen::Vector3d::Zero();
        CaptureShapeHold(up_H);
      }
    }
  }
  // Phase 5: every finger in contact and every fingertip at rest for the hold time.
  if (hand_phase_ == HandPhase::kApproach || hand_phase_ == HandPhase::kAdaptive) {
    bool settled = true;
    for (int f : participants_) {
      settled = settled && done(f) && at_rest(f);
    }
    rest_time_s_ = settled ? rest_time_s_ + dt : 0.0;
    if (settled && rest_time_s_ >= config_.completion.hold_time_s - 1e-9) {
      hand_phase_ = HandPhase::kGraspComplete;
      complete_time_s_ = t;
    }
  }
}

void GraspExecutor::CaptureShapeHold(const Eigen::Vector3d& up_H) noexcept {
  // The directions the rest of the law defines, stacked like X (slot-major), orthonormalised
  // by modified Gram–Schmidt; P = I − Σ q qᵀ over the 3n coordinates of the participants.
  const int n = static_cast<int>(participants_.size());
  const int dim = 3 * n;
  std::array<ShapeVector, 3 * model::kMaxFingers> basis;
  int m = 0;
  const auto add = [&](ShapeVector v) {
    const double scale = v.norm();
    for (int k = 0; k < m; ++k) v -= basis[k].dot(v) * basis[k];
    const double norm = v.norm();
    // Directions dependent on those already in (e.g. the vertical translation, the sum of
    // the per-finger verticals) add nothing.
    if (m < dim && scale > 0.0 && norm > 1e-6 * scale) basis[m++] = v / norm;
  };
  const auto pair = [&](int finger_a, int finger_b, double l_active_m) {
    const int sa = slot_of_finger_[finger_a], sb = slot_of_finger_[finger_b];
    if (sa < 0 || sb < 0) return;
    const Eigen::Vector3d d = tips_.p_HS[finger_a] - tips_.p_HS[finger_b];
    const double l = d.norm();
    if (!(l >= kMinSpringLength_m) || l > l_active_m) return;
    ShapeVector v = ShapeVector::Zero();
    v.segment<3>(3 * sa) = d / l;
    v.segment<3>(3 * sb) = -d / l;
    add(v);
  };
  for (int i = 0; i < frame_.num_thumb_springs(); ++i) {
    const SpringConfig& sp = frame_.thumb_spring(i);
    pair(sp.finger_a, sp.finger_b, std::numeric_limits<double>::infinity());
  }
  for (int i = 0; i < frame_.num_collision_springs(); ++i) {
    const SpringConfig& sp = frame_.collision_spring(i);
    pair(sp.finger_a, sp.finger_b, sp.length_m);
  }
  for (int axis = 0; axis < 3; ++axis) {  // the translations (the centroid hold)
    ShapeVector v = ShapeVector::Zero();
    for (int s = 0; s < n; ++s) v[3 * s + axis] = 1.0;
    add(v);
  }
  if (!up_H.isZero()) {  // each finger's height (keep_planned_height)
    for (int s = 0; s < n; ++s) {
      ShapeVector v = ShapeVector::Zero();
      v.segment<3>(3 * s) = up_H;
      add(v);
    }
  }
  shape_projector_.setZero();
  shape_projector_.topLeftCorner(dim, dim).setIdentity();
  for (int k = 0; k < m; ++k) shape_projector_ -= basis[k] * basis[k].transpose();
  shape_free_dims_ = dim - m;
  shape_hold_H_.setZero();
  for (int s = 0; s < n; ++s) shape_hold_H_.segment<3>(3 * s) = tips_.p_HS[participants_[s]];
}

Eigen::Vector3d GraspExecutor::ImpedanceForce(int finger,
                                              const Eigen::Vector3d& target_H) const noexcept {
  return config_.impedance.stiffness_N_per_m * (target_H - dyn_.p_HS(finger)) -
         config_.impedance.damping_N_s_per_m * dyn_.v_HS(finger);
}

Eigen::Vector3d GraspExecutor::ApproachForce(int finger) const noexcept {
  return ImpedanceForce(finger, x_d_[finger]);
}

void GraspExecutor::HoldNullSpacePosture(int finger, const HandState& state) noexcept {
  const model::Finger& f = hand_->fingers()[finger];
  const int m = f.num_coordinates;
  null_space_hold_[finger] = true;
  q_null_space_[finger] = state.q.segment(f.first_coordinate, m);
  // P_c = I − J⁺J at q_c, J⁺ = Jᵀ (J Jᵀ)⁻¹: the orthogonal projector onto the null space of
  // the fingertip centre's 3 × m Jacobian there (0 for m ≤ 3 away from singular
  // configurations; there the regularisation 1e-12 m² keeps J Jᵀ invertible).
  const model::FingerJacobian& J = dyn_.J_S(finger);
  const Eigen::Matrix3d A = J * J.transpose() + 1e-12 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, model::kMaxFingerDofs> AinvJ =
      A.llt().solve(J);
  model::FingerMatrix P = model::FingerMatrix::Identity(m, m);
  P.noalias() -= J.transpose() * AinvJ;
  P = 0.5 * (P + P.transpose()).eval();  // symmetric to rounding: the torque is a gradient
  P_null_space_[finger] = P;
}

void GraspExecutor::AddNullSpacePosture(int finger, const HandState& state) noexcept {
  const model::Finger& f = hand_->fingers()[finger];
  const double k = config_.joint_gains.null_space_stiffness_N_m_per_rad;
  if (f.num_coordinates <= 3 || k == 0.0) return;  // no motion leaves the tip centre in place
  // τ = −∂/∂q ½ k (q − q_c)ᵀ P_c (q − q_c), P_c fixed: a potential, so passive.
  tau_ctrl_.segment(f.first_coordinate, f.num_coordinates).noalias() +=
      k * P_null_space_[finger] *
      (q_null_space_[finger] - state.q.segment(f.first_coordinate, f.num_coordinates));
}

void GraspExecutor::AddTipForce(int finger, const Eigen::Vector3d& F_H) noexcept {
  const model::Finger& f = hand_->fingers()[finger];
  const model::FingerJacobian& J = dyn_.J_S(finger);
  for (int k = 0; k < f.num_coordinates; ++k)
    tau_ctrl_[f.first_coordinate + k] += J.col(k).dot(F_H);
}

void GraspExecutor::ComputeLaw(const HandState& state) noexcept {
  const double t_path = state.t_s - t0_s_;
  const bool springs_on =
      config_.strategy == Strategy::kAdaptive && hand_phase_ != HandPhase::kApproach;
  tau_ctrl_.setZero(hand_->num_coordinates());
  if (springs_on) frame_.AdvanceEngagement(state.t_s - t_prev_s_, tips_);
  frame_.Calc(tips_, &tau_frame_);
  if (springs_on) {
    tau_ctrl_ += tau_frame_;
  } else {
    tau_frame_.setZero();
  }
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    const model::Finger& finger = hand_->fingers()[f];
    const int a = finger.first_coordinate;
    const int m = finger.num_coordinates;
    const int slot = slot_of_finger_[f];
    if (slot >= 0) {
      x_d_[f] = DesiredTip(slot, t_path);
      // The planned path without the overshoot: once the cursor is on the appended overshoot
      // segment (or past it), the planned contact, the path's own last point.
      const std::size_t end = planned_end_[slot];
      x_p_[f] = path_cursor_[slot] >= end ? paths_[slot][end].p_H_m : x_d_[f];
    }
    if (joint_impedance_[f]) {
      // Idle fingers (preshape) and the reactive finger (q_d = q(t_c), k_p = 0).
      tau_ctrl_.segment(a, m) +=
          k_p_[f] * (q_d_[f] - state.q.segment(a, m)) - d_p_[f] * state.qd.segment(a, m);
    } else if (!springs_on) {
      AddTipForce(f, ApproachForce(f));  // phase 1 Cartesian impedance along the planned path
    }
  }
  // The vertical in H (unit, along −g) when the planned heights are kept, else zero.
  Eigen::Vector3d up_H = Eigen::Vector3d::Zero();
  const double g_norm = state.g_H.norm();
  if (springs_on && config_.keep_planned_height && g_norm > 0.0) up_H = -state.g_H / g_norm;
  if (!up_H.isZero()) {
    for (int f : participants_) {
      if (f != first_contact_finger_) {
        AddTipForce(f, up_H.dot(ImpedanceForce(f, x_p_[f])) * up_H);
      } else if (caged_) {
        // The first finger's height target: from its height at caging (no force step) to the
        // planned one at a bounded speed, from the cycle after caging on.
        if (!first_height_fresh_) {
          const double max_step =
              config_.first_finger_height_speed_m_per_s * (state.t_s - t_prev_s_);
          const double dz =
              std::clamp(up_H.dot(x_p_[f] - first_height_hold_H_), -max_step, max_step);
          first_height_hold_H_ += dz * up_H;
        }
        first_height_fresh_ = false;
        const Eigen::Vector3d F =
            config_.impedance.stiffness_N_per_m * (first_height_hold_H_ - dyn_.p_HS(f)) -
            config_.impedance.damping_N_s_per_m * dyn_.v_HS(f);
        AddTipForce(f, up_H.dot(F) * up_H);
      }
    }
  }
  if (springs_on && caged_) {
    const double n_inv = 1.0 / static_cast<double>(participants_.size());
    Eigen::Vector3d x_bar = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_bar = Eigen::Vector3d::Zero();
    for (int f : participants_) {
      x_bar += n_inv * dyn_.p_HS(f);
      v_bar += n_inv * dyn_.v_HS(f);
    }
    const double K_c = config_.impedance.stiffness_N_per_m;
    const double D_c = config_.impedance.damping_N_s_per_m;
    Eigen::Vector3d F = n_inv * (K_c * (x_centroid_hold_H_ - x_bar) - D_c * v_bar);
    F -= up_H.dot(F) * up_H;  // across the vertical only, when the heights are kept
    for (int f : participants_) AddTipForce(f, F);
    if (config_.hold_grasp_shape && shape_free_dims_ > 0) {
      // −∂V_shape/∂X − D_c P Ẋ, V_shape = ½ K_c ‖P (X − X_c)‖² (ExecutorConfig).
      ShapeVector e = ShapeVector::Zero();
      for (std::size_t s = 0; s < participants_.size(); ++s) {
        const int f = participants_[s];
        e.segment<3>(3 * s) = K_c * (shape_hold_H_.segment<3>(3 * s) -
                                     dyn_.p_HS(f)) -
                              D_c * dyn_.v_HS(f);
      }
      const ShapeVector F_shape = shape_projector_ * e;
      for (std::size_t s = 0; s < participants_.size(); ++s) {
        AddTipForce(participants_[s], F_shape.segment<3>(3 * s));
      }
    }
  }
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    if (null_space_hold_[f]) AddNullSpacePosture(f, state);
  }
  tau_ctrl_ -= config_.joint_gains.damping_N_m_s_per_rad * state.qd;
  if (config_.gravity_compensation) {
    tau_gravity_ = -dyn_.tau_g();
    tau_ctrl_ += tau_gravity_;
  } else {
    tau_gravity_.setZero();
  }
}

ExecutorStatus GraspExecutor::Update(const HandState& state, model::HandVector* tau_cmd) noexcept {
  const int n = hand_->num_coordinates();
  if (IsFault(fault_)) {
    tau_cmd->setZero(n);
    return fault_;
  }
  const ExecutorStatus input = CheckInput(state);
  if (input != ExecutorStatus::kOk) return Fault(input, fault_coordinate_, tau_cmd);
  if (!started_) {
    started_ = true;
    t0_s_ = state.t_s;
    t_prev_s_ = state.t_s;
  }

  const bool sensor = config_.torque_kind == TorqueSensing::kJointTorqueSensor;
  dyn_.Update(state.q, state.qd, state.g_H, sensor, false);
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    tips_.p_HS[f] = dyn_.p_HS(f);
    tips_.v_HS[f] = dyn_.v_HS(f);
    tip_speed_[f] = slot_of_finger_[f] >= 0 ? tips_.v_HS[f].norm() : 0.0;
  }
  detector_.Update(state.t_s, state.q, dyn_.momentum(), dyn_.velocity_product(), state.tau_measured,
                   dyn_.tau_g());

  // A grasping finger holds its null-space posture from its detected contact on.
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    if (slot_of_finger_[f] >= 0 && !null_space_hold_[f] && detector_.in_contact(f)) {
      HoldNullSpacePosture(f, state);
    }
  }
  AdvancePhases(state);
  ComputeLaw(state);

  // eq. 11: τ_m = K_τ τ + (I − K_τ) τ_s (k_τ = 1 for an external-torque estimate).
  if (sensor) {
    tau_unclamped_ = config_.k_tau.cwiseProduct(tau_ctrl_) +
                     (1.0 - config_.k_tau.array()).matrix().cwiseProduct(state.tau_measured);
  } else {
    tau_unclamped_ = tau_ctrl_;
  }
  // Drive-friction feed-forward on the motor command (after eq. 11: the friction is on the
  // drive side of the torque sensor, so it is cancelled there, not scaled by K_τ).
  const DriveFrictionCompensation& df = config_.drive_friction;
  if (viscous_compensation_) tau_unclamped_ += df.viscous_N_m_s_per_rad.cwiseProduct(state.qd);
  if (coulomb_compensation_) {
    const double w_inv = 1.0 / df.coulomb_velocity_rad_per_s;
    for (int k = 0; k < n; ++k)
      tau_unclamped_[k] += df.coulomb_N_m[k] * std::tanh(state.qd[k] * w_inv);
  }
  t_prev_s_ = state.t_s;
  if (!AllFinite(tau_unclamped_)) {
    int k = 0;
    while (k < n && std::isfinite(tau_unclamped_[k])) ++k;
    return Fault(ExecutorStatus::kFaultNonFiniteOutput, k, tau_cmd);
  }
  bool limited = false;
  tau_cmd->resize(n);
  for (int k = 0; k < n; ++k) {
    const double lim = effort_limit_[k];
    const double v = tau_unclamped_[k];
    limited = limited || v > lim || v < -lim;
    (*tau_cmd)[k] = std::clamp(v, -lim, lim);
  }
  return limited ? ExecutorStatus::kTorqueLimited : ExecutorStatus::kOk;
}

}  // namespace vsg::executor
