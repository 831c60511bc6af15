#pragma once
/// @file
/// Contact detection per finger on the external joint torque (paper phase 2).
///
/// External torque estimate τ̂_ext, per coordinate:
///  - TorqueSensing::kJointTorqueSensor: a generalised-momentum observer on the link side. With
///    p = M(q) q̇ the link obeys ṗ = τ_s + τ_g + τ_ext + C(q, q̇)ᵀ q̇, so
///      raw_k = (p_k − p_{k−1}) / Δt − ½ [(τ_s + τ_g + Cᵀq̇)_k + (τ_s + τ_g + Cᵀq̇)_{k−1}]
///    with the velocity-product torque Cᵀ q̇ = ∂T/∂q from model::ChainDynamics (exact:
///    tests/executor/chain_dynamics_test.cc). It grows with q̇²: in the built-in plans' closings
///    the noise-free estimate stays under 0.001–0.002 N·m until the paths end with or without it
///    (measured with the object far away), in a fast swing (contact_detector_test, 8 rad/s) it
///    is what separates a 1e-4 N·m estimate from a wrong one. The sensor sits between the
///    drive and the link, so the reflected rotor inertia and the drive friction are on the
///    drive side of τ_s and have no place in this link-side balance.
///    Subtracting the previous torque command instead (τ_s − τ_cmd) would not work: in a
///    quasi-static contact the drive delivers the command, τ_s ≈ τ_cmd, whatever the contact
///    force, while the inertial torque M q̈ of a finger in free motion is not external.
///  - TorqueSensing::kExternalEstimate: the back end's estimate is used as raw_k.
/// raw is low-passed by a first-order filter, τ̂_k = τ̂_{k−1} + α (raw_k − τ̂_{k−1}),
/// α = 1 − exp(−2π f_c Δt) (exact for any Δt; for the sensor kind the pair is the classic
/// momentum observer with gain 2π f_c).
/// Filtered noise: white sensor noise σ enters raw as −½ (n_k + n_{k−1}) (sensor kind), whose
/// first-order-filtered variance is σ² α / 2 (Σ h_i² = α/(2−α) for lag 0, (1−α) α/(2−α) for lag
/// 1); as raw itself (estimate kind) it is σ² α / (2 − α). With f_c = 50 Hz at 1 kHz
/// (α = 0.270) that is 0.367 σ and 0.395 σ: 1.84e-3 and 1.97e-3 N·m for σ = 0.005 N·m
/// (tests/executor/contact_detector_test.cc measures it), which is what the planner's
/// threshold is a multiple of (planner::CalcFilteredNoise).
/// A monitored finger is declared in contact (in_contact, latched until Reset(): the phase
/// machine's "has touched") once any of its joints has |τ̂_ext| > threshold for at least
/// min_duration_s without interruption. The current contact state, touching(), starts at the
/// same moment and ends when every joint stays below release_fraction × threshold for
/// release_duration_s (hysteresis); it starts again like a new contact. Caging and completion
/// use it, so a finger that slid off no longer counts.
/// A joint at its mechanical stop: the stop's torque acts on the link and is external to both
/// estimates. A coordinate within ContactDetectionConfig::stop_band_rad of a limit whose
/// estimate has the stop's sign (positive at the lower limit, negative at the upper) is left
/// out of the finger's threshold ratio, so a finger the springs drive to a limit is not
/// declared in contact there.

#include <vector>

#include "executor/config.h"
#include "executor/hand_interface.h"
#include "model/hand.h"
#include "model/types.h"

namespace vsg::executor {

/// Per-finger contact detector with its external-torque estimate. Construction sizes every
/// buffer; Update() allocates nothing.
class ContactDetector {
 public:
  /// `fingers`: indices into hand.fingers() to monitor. Preconditions: config validated
  /// (threshold_N_m has hand.num_coordinates() entries). The Hand must outlive this object.
  /// @note not real-time safe
  ContactDetector(const model::Hand& hand, const ContactDetectionConfig& config, TorqueSensing kind,
                  const std::vector<int>& fingers);

  /// Forgets every contact and the filter state.
  /// @note real-time safe
  void Reset() noexcept;

  /// Takes one sample. q: the measured joint positions (for the stop band); momentum: the
  /// generalised momentum p = M(q) q̇, velocity_product: the
  /// velocity-product torque C(q, q̇)ᵀ q̇ = ∂T/∂q (both used for the sensor kind only); tau_g: the
  /// generalised gravity forces at q (what gravity exerts, as
  /// model::ChainDynamics::tau_g). The first sample after construction or Reset()
  /// only initialises the observer.
  /// Preconditions: t_s increases strictly from call to call; sizes match the hand.
  /// @note real-time safe
  void Update(double t_s, const Eigen::Ref<const model::HandVector>& q,
              const Eigen::Ref<const model::HandVector>& momentum,
              const Eigen::Ref<const model::HandVector>& velocity_product,
              const Eigen::Ref<const model::HandVector>& tau_measured,
              const Eigen::Ref<const model::HandVector>& tau_g) noexcept;

  /// Filtered external torque estimate τ̂_ext [N·m], every coordinate.
  const model::HandVector& tau_ext_N_m() const { return tau_ext_; }
  /// Whether finger f (index into hand.fingers()) has been in contact (latched).
  bool in_contact(int finger) const { return in_contact_[finger]; }
  /// Whether finger f is in contact now (with the release hysteresis of the file comment).
  bool touching(int finger) const { return touching_[finger]; }
  /// Whether finger f changed to in-contact in the last Update().
  bool new_contact(int finger) const { return new_contact_[finger]; }
  /// Time the contact was declared, and time the threshold was first exceeded (its onset)
  /// [s]; meaningful when in_contact(f).
  double contact_time_s(int finger) const { return contact_time_s_[finger]; }
  double onset_time_s(int finger) const { return above_since_s_[finger]; }
  /// max_j |τ̂_ext,j| / threshold_j over finger f's joints outside the stop band (file
  /// comment), from the last Update().
  double threshold_ratio(int finger) const { return ratio_[finger]; }

 private:
  const model::Hand* hand_;
  ContactDetectionConfig config_;
  TorqueSensing kind_;
  std::vector<bool> monitored_;
  bool initialised_{false};
  double t_prev_s_{0.0};
  model::HandVector p_prev_;      // momentum M q̇ of the previous sample
  model::HandVector drive_prev_;  // τ_s + τ_g + Cᵀq̇ of the previous sample
  model::HandVector raw_;
  model::HandVector tau_ext_;
  std::vector<bool> in_contact_;
  std::vector<bool> touching_;
  std::vector<bool> below_;  // touching, and every joint under the release level
  std::vector<double> below_since_s_;
  std::vector<bool> new_contact_;
  std::vector<bool> above_;
  std::vector<double> above_since_s_;
  std::vector<double> contact_time_s_;
  std::vector<double> ratio_;
};

}  // namespace vsg::executor
