#include "executor/momentum_observer.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/validate.h"

namespace vsg::executor {

VelocityFilter::VelocityFilter(int num_coordinates, double cutoff_Hz) : cutoff_Hz_(cutoff_Hz) {
  model::RequirePositive("VelocityFilter", "cutoff_Hz", cutoff_Hz);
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
  constexpr const char* kWhere = "MomentumObserverConfig";
  model::RequirePositive(kWhere, "gain_per_s", gain_per_s);
  model::RequireNonNegative(kWhere, "rotor_inertia_kg_m2", rotor_inertia_kg_m2);
  model::RequireNonNegative(kWhere, "viscous_friction_N_m_s_per_rad",
                            viscous_friction_N_m_s_per_rad);
  model::RequireNonNegative(kWhere, "coulomb_friction_N_m", coulomb_friction_N_m);
  model::RequirePositive(kWhere, "coulomb_velocity_rad_per_s", coulomb_velocity_rad_per_s);
}

MomentumObserver::MomentumObserver(const model::Hand& hand, const MomentumObserverConfig& config)
    : config_(config), dynamics_(hand) {
  config_.Validate();
  const int n = hand.num_coordinates();
  p0_.setZero(n);
  integral_.setZero(n);
  r_.setZero(n);
  tau_g_.setZero(n);
  p_.setZero(n);
}

MomentumObserver::MomentumObserver(const MomentumObserver& other, const model::Hand& hand)
    : MomentumObserver(other) {
  if (hand.num_coordinates() != other.r_.size()) {
    throw std::invalid_argument("MomentumObserver: the copy's hand '" + hand.name() + "' has " +
                                std::to_string(hand.num_coordinates()) + " coordinates, not " +
                                std::to_string(other.r_.size()));
  }
  dynamics_ = model::ChainDynamics(hand);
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
  // p = M q̇ (the links' momentum by the chain recursion, plus the rotors'), the gravity forces
  // and the velocity-product torque Cᵀq̇ = ∂T/∂q of the links, all in one pass.
  dynamics_.Update(q, qd, g_H, /*momentum=*/true, /*mass_matrix=*/false);
  tau_g_ = dynamics_.tau_g();
  p_ = dynamics_.momentum() + config_.rotor_inertia_kg_m2 * qd;
  if (!initialised_) {
    p0_ = p_;
    integral_.setZero();
    r_.setZero();
    initialised_ = true;
    return true;
  }
  integral_ += dt_s * (tau_applied_N_m + tau_g_ + dynamics_.velocity_product() -
                       config_.viscous_friction_N_m_s_per_rad * qd + r_);
  if (config_.coulomb_friction_N_m > 0.0) {
    integral_.array() -= dt_s * config_.coulomb_friction_N_m *
                         (qd.array() / config_.coulomb_velocity_rad_per_s).tanh();
  }
  r_ = config_.gain_per_s * (p_ - p0_ - integral_);
  return true;
}

}  // namespace vsg::executor
