#include "hardware/momentum_observer.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vsg::hardware {

VelocityFilter::VelocityFilter(int num_coordinates, double cutoff_Hz) : cutoff_Hz_(cutoff_Hz) {
  if (!std::isfinite(cutoff_Hz) || cutoff_Hz <= 0.0) {
    throw std::invalid_argument("VelocityFilter: cutoff " + std::to_string(cutoff_Hz) +
                                " Hz must be finite and positive");
  }
  if (num_coordinates < 0 || num_coordinates > model::kMaxHandDofs) {
    throw std::invalid_argument("VelocityFilter: " + std::to_string(num_coordinates) +
                                " coordinates, at most " + std::to_string(model::kMaxHandDofs));
  }
  q_prev_.setZero(num_coordinates);
  v_.setZero(num_coordinates);
  initialised_.setConstant(num_coordinates, false);
}

void VelocityFilter::Reset() noexcept {
  v_.setZero();
  initialised_.setConstant(false);
}

void VelocityFilter::Update(int k, double q, double dt_s) noexcept {
  if (!initialised_[k]) {
    q_prev_[k] = q;
    initialised_[k] = true;
    return;
  }
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !std::isfinite(q)) return;
  const double raw = (q - q_prev_[k]) / dt_s;
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_Hz_ * dt_s);
  v_[k] += alpha * (raw - v_[k]);
  q_prev_[k] = q;
}

void MomentumObserverConfig::Validate() const {
  if (!std::isfinite(gain_per_s) || gain_per_s <= 0.0) {
    throw std::invalid_argument("MomentumObserverConfig.gain_per_s = " +
                                std::to_string(gain_per_s) + ": must be finite and > 0");
  }
  if (!std::isfinite(rotor_inertia_kg_m2) || rotor_inertia_kg_m2 < 0.0) {
    throw std::invalid_argument("MomentumObserverConfig.rotor_inertia_kg_m2 = " +
                                std::to_string(rotor_inertia_kg_m2) + ": must be finite and ≥ 0");
  }
  if (!std::isfinite(viscous_friction_N_m_s_per_rad) || viscous_friction_N_m_s_per_rad < 0.0) {
    throw std::invalid_argument("MomentumObserverConfig.viscous_friction_N_m_s_per_rad = " +
                                std::to_string(viscous_friction_N_m_s_per_rad) +
                                ": must be finite and ≥ 0");
  }
}

MomentumObserver::MomentumObserver(const model::Hand& hand, const MomentumObserverConfig& config)
    : config_(config), dynamics_(hand) {
  config_.Validate();
  const int n = hand.num_coordinates();
  M_.setZero(n, n);
  p0_.setZero(n);
  integral_.setZero(n);
  r_.setZero(n);
  tau_g_.setZero(n);
  p_.setZero(n);
}

void MomentumObserver::Reset() noexcept {
  initialised_ = false;
  integral_.setZero();
  r_.setZero();
}

bool MomentumObserver::Update(double dt_s, const Eigen::Ref<const model::HandVector>& q,
                              const Eigen::Ref<const model::HandVector>& qd,
                              const Eigen::Ref<const model::HandVector>& tau_applied_N_m,
                              const Eigen::Vector3d& g_H) noexcept {
  if (!q.allFinite() || !qd.allFinite() || !tau_applied_N_m.allFinite() || !g_H.allFinite() ||
      (initialised_ && !(dt_s > 0.0 && std::isfinite(dt_s)))) {
    Reset();
    return false;
  }
  dynamics_.Update(q, qd, g_H, /*momentum=*/false, /*mass_matrix=*/true);
  dynamics_.CalcMassMatrix(&M_);
  M_.diagonal().array() += config_.rotor_inertia_kg_m2;
  tau_g_ = dynamics_.tau_g();
  p_.noalias() = M_ * qd;
  if (!initialised_) {
    p0_ = p_;
    integral_.setZero();
    r_.setZero();
    initialised_ = true;
    return true;
  }
  integral_ += dt_s * (tau_applied_N_m + tau_g_ - config_.viscous_friction_N_m_s_per_rad * qd + r_);
  r_ = config_.gain_per_s * (p_ - p0_ - integral_);
  return true;
}

}  // namespace vsg::hardware
