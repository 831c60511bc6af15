#include "executor/virtual_springs.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <utility>

namespace vsg::executor {

SpringReading EvalSpring(SpringKind kind, const SpringConfig& spring, const Eigen::Vector3d& x_a,
                         const Eigen::Vector3d& x_b, const Eigen::Vector3d& xd_a,
                         const Eigen::Vector3d& xd_b) noexcept {
  SpringReading r;
  const Eigen::Vector3d d = x_a - x_b;
  r.length_m = d.norm();
  if (r.length_m >= kMinSpringLength_m) r.u_ab = d / r.length_m;
  r.length_rate_m_per_s = r.u_ab.dot(xd_a - xd_b);
  const double stretch = r.length_m - spring.length_m;
  r.rest_length_m = spring.length_m;
  r.active = kind == SpringKind::kThumb || r.length_m <= spring.length_m;
  if (!r.active) return r;
  r.spring_force_N = spring.stiffness_N_per_m * stretch;
  r.damping_force_N = spring.damping_N_s_per_m * r.length_rate_m_per_s;
  r.energy_J = 0.5 * spring.stiffness_N_per_m * stretch * stretch;
  return r;
}

VirtualSpringFrame::VirtualSpringFrame(const model::Hand& hand,
                                       std::vector<SpringConfig> thumb_springs,
                                       std::vector<SpringConfig> collision_springs)
    : hand_(&hand),
      thumb_(std::move(thumb_springs)),
      collision_(std::move(collision_springs)),
      thumb_readings_(thumb_.size()),
      collision_readings_(collision_.size()),
      thumb_rest_m_(thumb_.size(), 0.0),
      hold_stretch_m_(thumb_.size(), 0.0),
      hold_min_rest_m_(thumb_.size(), 0.0) {
  ResetEngagement();
}

void VirtualSpringFrame::ResetEngagement() noexcept {
  for (std::size_t i = 0; i < thumb_.size(); ++i) thumb_rest_m_[i] = thumb_[i].length_m;
  hold_latched_ = false;
}

void VirtualSpringFrame::Engage(const Fingertips& tips) noexcept {
  hold_latched_ = false;
  for (std::size_t i = 0; i < thumb_.size(); ++i) {
    const SpringConfig& s = thumb_[i];
    thumb_rest_m_[i] = s.length_m;
    if (!(s.engage_speed_m_per_s > 0.0)) continue;
    const double l = (tips.p_HS[s.finger_a] - tips.p_HS[s.finger_b]).norm();
    if (std::isfinite(l) && l > s.length_m) thumb_rest_m_[i] = l;
  }
}

void VirtualSpringFrame::SetSqueezeHold(int i, double stretch_m, double min_rest_m) {
  hold_stretch_m_[i] = stretch_m > 0.0 ? stretch_m : 0.0;
  hold_min_rest_m_[i] = std::max(0.0, min_rest_m);
}

void VirtualSpringFrame::AdvanceEngagement(double dt_s, const Fingertips& tips) noexcept {
  if (!(dt_s > 0.0)) return;
  // 1 µm: a numerical tolerance for "pulls with the planned squeeze" (the rest length reaches
  // l − s exactly when the chord stays put, and the chord moves by far more than this per
  // cycle while a finger is still closing).
  constexpr double kReached_m = 1e-6;
  // The held springs' lengths at `tips`, once per cycle and only until the latch (it is all
  // they are used for); thumb_.size() < kMaxFingers.
  std::array<double, model::kMaxFingers> l{};
  for (std::size_t i = 0; i < thumb_.size() && !hold_latched_; ++i) {
    const SpringConfig& s = thumb_[i];
    if (!(s.engage_speed_m_per_s > 0.0) || !(hold_stretch_m_[i] > 0.0)) continue;
    l[i] = (tips.p_HS[s.finger_a] - tips.p_HS[s.finger_b]).norm();
    if (l[i] - thumb_rest_m_[i] >= hold_stretch_m_[i] - kReached_m) hold_latched_ = true;
  }
  for (std::size_t i = 0; i < thumb_.size(); ++i) {
    const SpringConfig& s = thumb_[i];
    if (!(s.engage_speed_m_per_s > 0.0)) continue;
    double target = s.length_m;
    if (hold_stretch_m_[i] > 0.0) {
      if (hold_latched_) {
        // The rest length it has, at most l_0: the rest length only moves towards its target,
        // so this is the rest length at the latch (or l_0 for one still engaging from above).
        target = std::min(s.length_m, thumb_rest_m_[i]);
      } else if (std::isfinite(l[i])) {
        target = std::min(s.length_m, std::max(hold_min_rest_m_[i], l[i] - hold_stretch_m_[i]));
      }
    }
    const double step = s.engage_speed_m_per_s * dt_s;
    double& rest = thumb_rest_m_[i];
    rest = rest > target ? std::max(target, rest - step) : std::min(target, rest + step);
  }
}

Fingertips FingertipsOf(const model::HandKinematics& kin,
                        const Eigen::Ref<const model::HandVector>& qd) noexcept {
  Fingertips tips;
  for (int f = 0; f < kin.hand().num_fingers(); ++f) {
    const model::Finger& finger = kin.hand().fingers()[f];
    tips.p_HS[f] = kin.p_HS(f);
    tips.J_S[f] = &kin.J_S(f);
    tips.v_HS[f] = kin.J_S(f) * qd.segment(finger.first_coordinate, finger.num_coordinates);
  }
  return tips;
}

void VirtualSpringFrame::Apply(SpringKind kind, const SpringConfig& s, double length_m,
                               const Fingertips& tips, bool damping, SpringReading* reading,
                               model::HandVector* tau) noexcept {
  const int a = s.finger_a, b = s.finger_b;
  SpringConfig in_force = s;
  in_force.length_m = length_m;
  *reading = EvalSpring(kind, in_force, tips.p_HS[a], tips.p_HS[b], tips.v_HS[a], tips.v_HS[b]);
  if (!damping) reading->damping_force_N = 0.0;
  energy_J_ += reading->energy_J;
  if (!reading->active) return;
  // τ_a −= J_aᵀ u (F + F_d), τ_b += J_bᵀ u (F + F_d).
  const Eigen::Vector3d f_a = -(reading->spring_force_N + reading->damping_force_N) * reading->u_ab;
  const FingerJacobian& J_a = *tips.J_S[a];
  const FingerJacobian& J_b = *tips.J_S[b];
  const int first_a = hand_->fingers()[a].first_coordinate;
  const int first_b = hand_->fingers()[b].first_coordinate;
  for (int k = 0; k < J_a.cols(); ++k) (*tau)[first_a + k] += J_a.col(k).dot(f_a);
  for (int k = 0; k < J_b.cols(); ++k) (*tau)[first_b + k] -= J_b.col(k).dot(f_a);
}

void VirtualSpringFrame::Calc(const Fingertips& tips, model::HandVector* tau,
                              bool damping) noexcept {
  tau->setZero(hand_->num_coordinates());
  energy_J_ = 0.0;
  for (std::size_t i = 0; i < thumb_.size(); ++i) {
    Apply(SpringKind::kThumb, thumb_[i], thumb_rest_m_[i], tips, damping, &thumb_readings_[i], tau);
  }
  for (std::size_t i = 0; i < collision_.size(); ++i) {
    Apply(SpringKind::kCollision, collision_[i], collision_[i].length_m, tips, damping,
          &collision_readings_[i], tau);
  }
}

namespace {

// uᵀ J_f M_f⁻¹ J_fᵀ u for finger f; nullopt-like negative value when M_f is not positive
// definite.
double InverseInertiaAlong(const model::HandKinematics& kin, const HandMatrix& M, int finger,
                           const Eigen::Vector3d& u) {
  const model::Finger& f = kin.hand().fingers()[finger];
  const Eigen::MatrixXd M_f =
      M.block(f.first_coordinate, f.first_coordinate, f.num_coordinates, f.num_coordinates);
  const Eigen::LLT<Eigen::MatrixXd> llt(M_f);
  if (llt.info() != Eigen::Success) return -1.0;
  const Eigen::VectorXd Jtu = kin.J_S(finger).transpose() * u;
  return Jtu.dot(llt.solve(Jtu));
}

}  // namespace

double EffectiveSpringMass(const model::HandKinematics& kin, const HandMatrix& M, int finger_a,
                           int finger_b) {
  const Eigen::Vector3d d = kin.p_HS(finger_a) - kin.p_HS(finger_b);
  const double l = d.norm();
  if (!(l >= kMinSpringLength_m)) return 0.0;
  const Eigen::Vector3d u = d / l;
  const double ia = InverseInertiaAlong(kin, M, finger_a, u);
  const double ib = InverseInertiaAlong(kin, M, finger_b, u);
  if (ia < 0.0 || ib < 0.0) return 0.0;
  const double inv = ia + ib;
  if (!(inv > 0.0) || !std::isfinite(inv)) return 0.0;
  return 1.0 / inv;
}

}  // namespace vsg::executor
