#pragma once
/// @file
/// Inverse kinematics of the fingertip-sphere centres of a hand, in the hand base frame H.
///
/// Method: damped least squares (Levenberg–Marquardt, C. W. Wampler, "Manipulator inverse
/// kinematic solutions based on vector formulations and damped least-squares methods", IEEE
/// SMC 1986; S. R. Buss, "Introduction to inverse kinematics with Jacobian transpose,
/// pseudoinverse and damped least squares methods", 2004, eq. 10):
///     Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e,   e = p_target − p_HS(q),
/// on one finger's actuated coordinates (the model's Jacobians have the coupling folded in, so
/// coupled joints such as the DLR/HIT II distal = medial joint stay coupled by construction).
/// Joint limits are enforced by projection every iteration: a coordinate at a limit whose step
/// would leave the box is removed from the step (its Jacobian column is zeroed and the step is
/// recomputed), and the new configuration is clamped into the box. λ adapts: it shrinks after a
/// step that lowers the residual and grows after one that does not (the step is then
/// rejected). Each finger is solved from the seed first and then from seeded random starts
/// inside the limits until one converges; the best attempt is returned otherwise.
///
/// Fingers do not share coordinates (no palm DOF), so a multi-finger target is solved finger by
/// finger.

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string_view>

#include "model/enum_names.h"
#include "model/hand.h"
#include "model/kinematics.h"
#include "model/types.h"

namespace vsg::planner {

/// Outcome of an IK solve.
enum class [[nodiscard]] IkStatus{
    kConverged,    ///< every target reached within IkConfig::tolerance_m
    kUnreachable,  ///< some target was not reached by any attempt; the best residual is reported
};
/// The names of IkStatus in files, flags and messages (model/enum_names.h).
inline constexpr auto kIkStatusNames = model::MakeEnumTable<IkStatus>({
    {IkStatus::kConverged, "converged"},
    {IkStatus::kUnreachable, "unreachable"},
});

/// Returns "converged" or "unreachable".
std::string_view ToString(IkStatus status);

/// Parameters of the IK solver.
struct IkConfig {
  /// A target counts as reached when ‖p_HS(q) − p_target‖ ≤ this [m] (> 0).
  double tolerance_m{1e-9};
  /// DLS iterations per attempt (≥ 1); a rejected step counts as an iteration.
  int max_iterations{200};
  /// Random restarts after the attempt from the seed (≥ 0).
  int num_restarts{12};
  /// Initial damping λ [m] (> 0); adapted within [min_damping_m, max_damping_m].
  double initial_damping_m{1e-2};
  double min_damping_m{1e-9};  ///< > 0 and ≤ initial_damping_m
  double max_damping_m{10.0};  ///< ≥ initial_damping_m; an attempt stops when λ exceeds it
  /// Largest step of one coordinate per iteration [rad] / [m] (> 0).
  double max_step{0.3};
  /// Seed of the random restarts. Every Solve call restarts the engine from this seed, so a
  /// result depends only on the inputs and the configuration.
  std::uint64_t seed{0x5eed1c0ffee5eedULL};

  /// @throws std::invalid_argument "IkConfig: FIELD = VALUE must be …" at the first bad field.
  void Validate() const;
};

/// Desired fingertip-sphere centre of one finger, in H [m].
struct FingertipTarget {
  int finger{0};                                  ///< index into Hand::fingers()
  Eigen::Vector3d p_HS{Eigen::Vector3d::Zero()};  ///< target sphere centre [m]
};

/// Result of an IK solve.
struct IkResult {
  IkStatus status{IkStatus::kUnreachable};
  /// Configuration (all actuated coordinates), always within the effective limits
  /// (InverseKinematics::lower_limits()/upper_limits()). Coordinates of fingers without a target
  /// are the seed's, clamped into the limits.
  model::HandVector q;
  /// Largest ‖p_HS(q) − p_target‖ over the targets [m].
  double residual_m{0.0};
  /// Per finger (index into Hand::fingers()): its residual [m]; 0 for fingers without a target.
  std::array<double, model::kMaxFingers> finger_residual_m{};
  /// DLS iterations over all attempts and fingers.
  int iterations{0};
  /// Attempts (seed start + random restarts) over all fingers.
  int attempts{0};
};

/// Damped-least-squares IK of fingertip-sphere centres. Holds a HandKinematics workspace;
/// Solve() performs no heap allocation. The Hand must outlive this object. Not thread-safe (one
/// solver per thread).
class InverseKinematics {
 public:
  /// @throws std::invalid_argument if the config is invalid, or if a coupled joint's limits
  ///         leave its actuated coordinate no range ("hand 'H': joint 'J' coupled to 'K' ...").
  explicit InverseKinematics(const model::Hand& hand, const IkConfig& config = {});

  const model::Hand& hand() const { return *hand_; }
  const IkConfig& config() const { return config_; }
  /// Effective per-coordinate limits: the actuated joint's limits intersected with those of
  /// every joint coupled to it (θ = m·q + offset); continuous joints are sampled in [−π, π].
  const model::HandVector& lower_limits() const { return lower_; }
  const model::HandVector& upper_limits() const { return upper_; }

  /// Moves the sphere centres of the targeted fingers to their targets. `q_seed` (size
  /// hand().num_coordinates(), finite) is the first start; it is clamped into the limits.
  /// @throws std::invalid_argument for a wrong seed size, a non-finite seed or target, a finger
  ///         index out of range, or a finger given twice.
  IkResult Solve(std::span<const FingertipTarget> targets,
                 const Eigen::Ref<const model::HandVector>& q_seed);

  /// One finger; same as Solve with a single target.
  IkResult SolveFinger(int finger, const Eigen::Vector3d& p_HS,
                       const Eigen::Ref<const model::HandVector>& q_seed);

  /// Sphere centre of finger f at q (forward kinematics through the solver's workspace).
  /// @throws std::invalid_argument for a wrong size or a finger index out of range.
  Eigen::Vector3d CalcSphereCentre(int finger, const Eigen::Ref<const model::HandVector>& q);

 private:
  struct Attempt {
    double residual_m{0.0};
    int iterations{0};
  };
  // Runs DLS on finger f from q (its block is overwritten with the attempt's end point).
  Attempt RunAttempt(int finger, const Eigen::Vector3d& target, model::HandVector* q);
  double NextUniform();

  const model::Hand* hand_;
  IkConfig config_;
  model::HandKinematics kinematics_;
  model::HandVector lower_;
  model::HandVector upper_;
  std::mt19937_64 engine_;  // fully specified by the standard: same sequence everywhere
};

}  // namespace vsg::planner
