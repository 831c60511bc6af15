#pragma once
/// @file
/// Joint-state estimation for hands without joint torque sensors (the Allegro): a first-order
/// velocity filter on position differences, and a generalised-momentum observer that
/// estimates the external joint torque from the commanded torque and the joint motion
/// (De Luca & Mattone, ICRA 2003; Haddadin et al., IEEE T-RO 33(6), 2017, §IV).
///
/// Model: d/dt (M(q) q̇) = τ_m + τ_g(q) + C(q, q̇)ᵀq̇ − b q̇ − τ_c tanh(q̇/ω_c) + τ_ext, with M
/// the link mass matrix plus a rotor inertia on the diagonal, τ_g the generalised gravity
/// forces, Cᵀq̇ = ∂T/∂q the links' velocity-product torque (T their kinetic energy), b a viscous
/// and τ_c a Coulomb drive friction (smoothed at rest as in the simulated drive, sim/plant.h
/// ActuatorConfig). The link terms come from model::ChainDynamics in one pass (p = M q̇ by its
/// momentum recursion, without forming M). With p = M q̇ the observer
///
///     r(t) = K_O [ p(t) − p(0) − ∫₀ᵗ (τ_m + τ_g + Cᵀq̇ − b q̇ − τ_c tanh(q̇/ω_c) + r) ds ]
///
/// obeys ṙ = K_O (τ_ext − r): r is τ_ext low-passed with time constant 1/K_O. Discretised
/// with the integral over each sample interval (explicit Euler), stable for K_O Δt < 2.
///
/// The simulator runs this same observer for a hand whose traits say kExternalEstimate
/// (sim/sim_hand.h), so a simulated Allegro senses contact as the driver does.
///
/// Noise and delay (measured through the whole chain — emulator, CAN frames with positions
/// quantised to 8.9e-5 rad, the driver's 40 Hz velocity filter, K_O = 60 /s, 333 Hz; see
/// tests/hardware/momentum_observer_test.cc): at rest under a hold controller the estimate's
/// standard deviation is 2.2e-4 N·m with peaks of 1.9e-3 N·m; after a step of external
/// torque it reaches 63 % in 21 ms and 95 % in 42 ms (1/K_O = 16.7 ms plus the filter's lag).
/// On the exact model plant without quantisation the estimate is within 2e-3 N·m at rest.
/// The real error on a hand is the model error: the PWM-to-torque factor
/// (AllegroTorqueScaling), gear friction and the link inertias; it shows as a bias of the
/// estimate in free motion that contact thresholds must exceed.

#include "model/hand.h"
#include "model/chain_dynamics.h"
#include "model/types.h"

namespace vsg::executor {

/// First-order low-pass of finite-difference velocities, per coordinate.
class VelocityFilter {
 public:
  /// cutoff_Hz > 0 and finite; throws std::invalid_argument otherwise.
  VelocityFilter(int num_coordinates, double cutoff_Hz);
  /// Forgets the history; the next Update only initialises.
  void Reset() noexcept;
  /// One position sample of coordinate k taken dt_s (> 0) after its previous one: raw
  /// velocity (q − q_prev)/dt, then v += α (raw − v) with α = 1 − exp(−2π f_c dt) (exact for
  /// any dt). A non-positive or non-finite dt leaves the velocity unchanged.
  /// @note real-time safe
  void Update(int k, double q, double dt_s) noexcept;
  /// Filtered velocity of coordinate k [rad/s]. @note real-time safe
  [[nodiscard]] double velocity(int k) const noexcept { return v_[k]; }
  [[nodiscard]] const model::HandVector& velocities() const noexcept { return v_; }

 private:
  double cutoff_Hz_;
  model::HandVector q_prev_;
  model::HandVector v_;
  Eigen::Matrix<bool, Eigen::Dynamic, 1, 0, model::kMaxHandDofs, 1> initialised_;
};

/// Parameters of the momentum observer.
struct MomentumObserverConfig {
  double gain_per_s = 60.0;                        ///< K_O [1/s], > 0
  double rotor_inertia_kg_m2 = 0.0;                ///< added to every diagonal entry of M, ≥ 0
  double viscous_friction_N_m_s_per_rad = 0.0;     ///< b, ≥ 0
  double coulomb_friction_N_m = 0.0;               ///< τ_c, ≥ 0 (0: not modelled)
  double coulomb_velocity_rad_per_s = 0.1;         ///< ω_c of the tanh, > 0 [rad/s]
  /// Throws std::invalid_argument naming the field for a non-finite or out-of-range value.
  void Validate() const;
};

/// Generalised-momentum observer of the external joint torque.
class MomentumObserver {
 public:
  /// Sizes every buffer for `hand` (which must outlive the observer); validates `config`.
  /// @note not real-time safe
  MomentumObserver(const model::Hand& hand, const MomentumObserverConfig& config);

  /// A copy of `other` (its configuration and state) whose model is `hand` (which must outlive
  /// it): for a copy of the plant it observes, with an equal hand of its own.
  /// @throws std::invalid_argument when `hand` has another number of coordinates.
  /// @note not real-time safe
  MomentumObserver(const MomentumObserver& other, const model::Hand& hand);

  /// Forgets the history; the next Update only initialises p(0).
  /// @note real-time safe
  void Reset() noexcept;

  /// One sample at joint positions q and (filtered) velocities qd, dt_s after the previous
  /// one; tau_applied_N_m is the motor torque applied during that interval, g_H gravity in
  /// the hand frame. Non-finite inputs or dt ≤ 0 reset the observer (estimate 0) and return
  /// false. @note real-time safe
  bool Update(double dt_s, const Eigen::Ref<const model::HandVector>& q,
              const Eigen::Ref<const model::HandVector>& qd,
              const Eigen::Ref<const model::HandVector>& tau_applied_N_m,
              const Eigen::Vector3d& g_H) noexcept;

  /// The estimate r ≈ τ_ext [N·m]. @note real-time safe
  [[nodiscard]] const model::HandVector& tau_ext_N_m() const noexcept { return r_; }
  /// Gravity forces τ_g at the last sample (a controller compensates with −τ_g).
  [[nodiscard]] const model::HandVector& tau_gravity_N_m() const noexcept { return tau_g_; }

 private:
  MomentumObserverConfig config_;
  model::ChainDynamics dynamics_;
  model::HandVector p0_;
  model::HandVector integral_;
  model::HandVector r_;
  model::HandVector tau_g_;
  model::HandVector p_;
  bool initialised_ = false;
};

}  // namespace vsg::executor
