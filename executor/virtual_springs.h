#pragma once
/// @file
/// The n-finger virtual spring frame of the paper (§3): n − 1 thumb springs (eq. 2–4) and
/// n − 2 collision-avoidance springs between adjacent fingers (eq. 8–10), summed (eq. 5–7, 9)
/// and mapped to joint torques through the fingertip Jacobians.
///
/// Conventions for a spring between fingertip sphere centres x_a and x_b (thumb spring: a = the
/// thumb, b = finger i; collision spring: a = finger i, b = finger i + 1):
///   l = ‖x_a − x_b‖, u = (x_a − x_b) / l, l̇ = uᵀ(ẋ_a − ẋ_b),
///   F   = K (l − l_0)          (thumb spring, eq. 3; positive = tension)
///   F   = K (l − l_safe) ≤ 0   (collision spring while l ≤ l_safe, eq. 10; negative = repulsion)
///   F_d = D l̇                  (damping along the spring, eq. 4; collision springs only while
///                              active)
///   τ_a −= J_aᵀ u (F + F_d),  τ_b += J_bᵀ u (F + F_d).
/// In the paper's notation J_ab = uᵀ [J_a  −J_b] (the general Jacobian of eq. 3), so the spring
/// part is −J_abᵀ F = −∂V/∂θ and the damping part is −J_abᵀ D J_ab θ̇ = −D_ab(θ) θ̇ (eq. 4).
///
/// Damping. The paper obtains D by double diagonalisation [Albu-Schäffer et al. 2004]: for a
/// stiffness matrix K and the (operational-space) inertia Λ it finds Q with Λ = Q Qᵀ,
/// K = Q diag(k_j) Qᵀ, and sets D = Q diag(2 ζ_j √k_j) Qᵀ. A virtual spring has stiffness only
/// along its own direction, a rank-one K = K u uᵀ in the coordinate l, so the generalised
/// eigenproblem has a single non-trivial pair and D reduces to the scalar
///   D = 2 ζ √(K m_eff),  1 / m_eff = uᵀ Λ_a⁻¹ u + uᵀ Λ_b⁻¹ u,  Λ_f⁻¹ = J_f M_f⁻¹ J_fᵀ,
/// m_eff being the inertia the relative coordinate l feels (the two fingers are independent
/// chains, so their inverse inertias along u add). vsgrasp evaluates m_eff once, at the
/// preshape, when a spring is configured with a damping ratio (EffectiveSpringMass), and then
/// uses the constant D: the cycle stays cheap and D ≥ 0 keeps the frame passive for any
/// configuration. The paper re-evaluates the configuration-dependent D(θ) every cycle; with
/// the small, slowly changing finger inertias in the approach the difference is a damping
/// ratio that drifts around the one set. Note that the URDF carries the link inertias only:
/// motor inertia reflected through the gears is not in m_eff.

#include <array>
#include <vector>

#include "executor/config.h"
#include "model/hand.h"
#include "model/kinematics.h"
#include "model/types.h"

namespace vsg::executor {

using model::FingerJacobian;
using model::FingerVector;
using model::HandMatrix;

/// Kind of a virtual spring.
enum class SpringKind : std::uint8_t {
  kThumb,      ///< two-sided, rest length l_0 (eq. 2)
  kCollision,  ///< one-sided, acts only for l ≤ l_safe (eq. 8)
};

/// Below this distance [m] the spring direction is undefined and the spring applies no force.
inline constexpr double kMinSpringLength_m = 1e-9;

/// The evaluated state of one spring (the paper's Fig. 3 and 4 time series).
struct SpringReading {
  double length_m{0.0};             ///< l
  double length_rate_m_per_s{0.0};  ///< l̇
  double spring_force_N{0.0};       ///< F (see the file comment for the sign)
  double damping_force_N{0.0};      ///< F_d = D l̇ while active, else 0
  double energy_J{0.0};             ///< V of eq. 2 or eq. 8
  /// The rest length in force: l_0 (or l_safe), or the engaging one (SpringConfig::
  /// engage_speed_m_per_s) [m].
  double rest_length_m{0.0};
  bool active{false};  ///< thumb springs: always; collision springs: l ≤ l_safe
  Eigen::Vector3d u_ab{Eigen::Vector3d::Zero()};  ///< unit x_a − x_b (zero when l is ~0)
};

/// Evaluates one spring from the two sphere centres and their velocities (all in H).
/// @note real-time safe
SpringReading EvalSpring(SpringKind kind, const SpringConfig& spring, const Eigen::Vector3d& x_a,
                         const Eigen::Vector3d& x_b, const Eigen::Vector3d& xd_a,
                         const Eigen::Vector3d& xd_b) noexcept;

/// The fingertip state the spring frame reads: per finger (index into Hand::fingers()) the
/// sphere centre, its velocity and its Jacobian, all in H. The Jacobians are borrowed.
struct Fingertips {
  std::array<Eigen::Vector3d, model::kMaxFingers> p_HS{};
  std::array<Eigen::Vector3d, model::kMaxFingers> v_HS{};
  std::array<const FingerJacobian*, model::kMaxFingers> J_S{};
};

/// Fills a Fingertips from a model::HandKinematics already updated at q, and the joint
/// velocities qd. The result borrows kin's Jacobians.
/// @note real-time safe
Fingertips FingertipsOf(const model::HandKinematics& kin,
                        const Eigen::Ref<const model::HandVector>& qd) noexcept;

/// The spring frame over one hand: evaluates every spring and sums the joint torques
/// τ_frame = −∂V/∂θ − D(θ) θ̇ (eq. 5–7 and 9–10, gravity not included).
class VirtualSpringFrame {
 public:
  /// Precondition: the springs' finger indices are valid for `hand` (ValidateExecutorConfig).
  /// The damping values used are the springs' damping_N_s_per_m as given (resolve damping
  /// ratios before, see EffectiveSpringMass). The Hand must outlive this object.
  /// @note not real-time safe
  VirtualSpringFrame(const model::Hand& hand, std::vector<SpringConfig> thumb_springs,
                     std::vector<SpringConfig> collision_springs);

  /// Evaluates the springs at the fingertip state `tips` and writes the frame torque
  /// (hand.num_coordinates() entries, zero on the coordinates of fingers without a spring) to
  /// *tau. `damping` false evaluates the springs without their damping forces.
  /// @note real-time safe
  void Calc(const Fingertips& tips, model::HandVector* tau, bool damping = true) noexcept;

  /// Starts the engagement of the thumb springs with engage_speed_m_per_s > 0: their rest
  /// length becomes max(l_0, ‖x_1 − x_i‖) at `tips`. Springs with speed 0 keep l_0.
  /// @note real-time safe
  void Engage(const Fingertips& tips) noexcept;
  /// Moves every engaging rest length towards its target by at most engage_speed_m_per_s ·
  /// dt_s (dt_s ≥ 0). The target is l_0, or for a spring with a squeeze hold
  /// (SetSqueezeHold) min(l_0, max(l_min, l − s)) with l its length at `tips`, until the first
  /// held spring pulls with its planned squeeze (l − rest ≥ s): the thumb then presses the
  /// object, and from that cycle on every held spring's target is min(l_0, its rest length
  /// then), so a finger that slides around the object afterwards relaxes its spring as
  /// without the hold instead of being pulled on round it.
  /// @note real-time safe
  void AdvanceEngagement(double dt_s, const Fingertips& tips) noexcept;
  /// Gives thumb spring i a squeeze hold (ExecutorConfig::hold_planned_squeeze): its rest
  /// length may shorten below l_0 to keep the stretch stretch_m (> 0) [m], never below
  /// min_rest_m [m]. Only springs with engage_speed_m_per_s > 0 use it.
  /// @note not real-time safe
  void SetSqueezeHold(int i, double stretch_m, double min_rest_m);
  /// The squeeze hold's stretch of thumb spring i [m] (0: none).
  double squeeze_hold_stretch_m(int i) const { return hold_stretch_m_[i]; }
  /// Back to the configured rest lengths (l_0).
  /// @note real-time safe
  void ResetEngagement() noexcept;
  /// The rest length thumb spring i uses now [m].
  double thumb_rest_length_m(int i) const { return thumb_rest_m_[i]; }

  int num_thumb_springs() const { return static_cast<int>(thumb_.size()); }
  int num_collision_springs() const { return static_cast<int>(collision_.size()); }
  const SpringConfig& thumb_spring(int i) const { return thumb_[i]; }
  const SpringConfig& collision_spring(int i) const { return collision_[i]; }
  /// Readings of the last Calc().
  const SpringReading& thumb_reading(int i) const { return thumb_readings_[i]; }
  const SpringReading& collision_reading(int i) const { return collision_readings_[i]; }
  /// Total stored energy V = Σ V_1i + Σ V_ic of the last Calc() [J] (eq. 6 plus eq. 8).
  double energy_J() const { return energy_J_; }

 private:
  void Apply(SpringKind kind, const SpringConfig& s, double length_m, const Fingertips& tips,
             bool damping, SpringReading* reading, model::HandVector* tau) noexcept;

  const model::Hand* hand_;
  std::vector<SpringConfig> thumb_;
  std::vector<SpringConfig> collision_;
  std::vector<SpringReading> thumb_readings_;
  std::vector<SpringReading> collision_readings_;
  std::vector<double> thumb_rest_m_;  // rest length in force per thumb spring
  std::vector<double> hold_stretch_m_;  // squeeze hold per thumb spring (0: none)
  std::vector<double> hold_min_rest_m_;
  // The squeeze holds' latch (AdvanceEngagement): set when a held spring first pulls with its
  // planned squeeze; from then on each held spring's target is its rest length (≤ l_0).
  bool hold_latched_{false};
  double energy_J_{0.0};
};

/// Effective mass m_eff [kg] of the relative coordinate l = ‖x_a − x_b‖ of two fingertips at
/// the kinematic state of `kin`, from the joint-space mass matrix M of the same state:
/// 1 / m_eff = uᵀ J_a M_a⁻¹ J_aᵀ u + uᵀ J_b M_b⁻¹ J_bᵀ u (see the file comment).
/// Returns 0 when it is undefined (coincident tips, a singular mass block, or both tips unable
/// to move along u).
/// @note not real-time safe (factorises the mass blocks)
double EffectiveSpringMass(const model::HandKinematics& kin, const HandMatrix& M, int finger_a,
                           int finger_b);

}  // namespace vsg::executor
