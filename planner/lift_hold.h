#pragma once
/// @file
/// Whether the fingers can keep the springs' squeeze and carry the object's weight at once,
/// within their joint torque limits: the lift check of a designed plan.
///
/// Why: CalcJointLimitedHoldFactor (hold.h) asks whether *some* contact forces within the
/// joint limits hold the weight; it is free to choose small normal forces. The executor does
/// not choose them: the thumb springs press every contact with their designed grip from the
/// first contact on, in the lift too, and the joint torque that squeeze takes is not available
/// for the weight. Measured (session 12, the DLR/HIT II's 3-finger grasp of the YCB bleach
/// bottle's cap, 1.131 kg, 10.8 N per spring): the squeeze alone took 88 % of the thumb's joint
/// torque limit; in the lift the thumb, carrying 60 % of the weight (the centre of mass lies
/// nearer to it than to the two fingers), saturated its drives 0.1 s in, slid up the cap and
/// both controllers dropped the bottle, also with the springs fully engaged before the lift,
/// while the joint-limited hold factor of the same contacts was 1.56.
///
/// The program (quality.h's pyramid, m edges f_k = n + μ (cos θ_k t1 + sin θ_k t2), normal part
/// 1 per unit coefficient): max s s.t. the contact forces balance s × the weight and its
/// moment about the centre of mass (for two contacts only across their line: two point contacts
/// leave the object free to turn about it, as hold.h takes it), each contact's normal part is
/// at least its squeeze, and
/// every joint stays within its effort limit, −τ ≤ J_iᵀ f_i ≤ τ (statics, the finger's own
/// weight left out: the executor compensates it). Solved exactly by CGAL's LP solver (Gmpzf):
/// it runs once per plan, not per candidate.
///
/// The bound is pessimistic: it keeps every contact at its squeeze, where the normal forces of
/// a real lift relax as a saturating drive yields (measured: an Allegro V4 grasp of an 85 mm
/// box at 0.89 lifts). PlanGrasp refuses a plan only when this bound is below 1 and the best
/// normal forces (CalcJointLimitedHoldFactor with the moment) hold less than the grip's safety
/// factor (plan.cc, "the springs' squeeze").

#include <Eigen/Core>
#include <vector>

#include "model/kinematics.h"

namespace vsg::planner {

/// The grasp at its touch configuration, all vectors in one frame (e.g. W), gravity along −up.
struct LiftHoldQuery {
  std::vector<Eigen::Vector3d> points_m;    ///< contact points on the object [m]
  std::vector<Eigen::Vector3d> normals_in;  ///< unit inward normals, one per contact
  /// The normal force the springs press each contact with [N] (≥ 0): a lower bound.
  std::vector<double> squeeze_normal_N;
  /// Per contact the 3 × k_i Jacobian [m/rad] of the point the finger pushes through, in the
  /// frame of the points, and its joints' effort limits [N·m] (k_i entries, > 0).
  std::vector<Eigen::MatrixXd> joint_jacobians;
  std::vector<Eigen::VectorXd> effort_limits_N_m;
  Eigen::Vector3d center_of_mass_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d up{Eigen::Vector3d::UnitZ()};
  double weight_N{0.0};  ///< > 0
  double friction{0.5};  ///< Coulomb μ > 0
  int cone_edges{8};     ///< ≥ 3
};

/// The result of CalcLiftHoldFactor.
struct LiftHoldResult {
  /// The largest s: the fingers squeeze and hold s × the weight with its moment, within their
  /// joint limits (the object is lifted iff s ≥ 1). 0 when infeasible already at s = 0 (the
  /// squeeze alone exceeds a joint limit or cannot be balanced); +inf when nothing bounds it.
  double factor{0.0};
  /// False when even the squeeze alone, without the weight, is not within the joint limits
  /// and the friction cones (factor 0).
  bool squeeze_feasible{false};
};

/// Solves the program of the file comment.
/// @throws std::invalid_argument for no contact, mismatched sizes, non-finite or non-unit
///         vectors, a negative or non-finite squeeze, a non-positive weight or friction, fewer
///         than 3 cone edges, or a Jacobian that is not 3 × k with k positive finite limits.
/// @throws std::runtime_error when the solver reports neither an optimum, unboundedness nor
///         infeasibility.
LiftHoldResult CalcLiftHoldFactor(const LiftHoldQuery& query);

/// The lift check of a designed plan. fingers: hand finger indices, thumb first; the
/// kinematics updated at the touch configuration; touch_W the fingertip sphere centres there
/// and contact_W / normals_in_W the contacts, all in W (R_WH rotates the Jacobians from H);
/// spring_force_N the planned force of each thumb spring (one per non-thumb finger, in order).
/// The squeeze: spring i pulls finger i towards the thumb along u_i = (x_1 − x_i)/‖x_1 − x_i‖
/// with F_i, which presses contact i with F_i max(0, u_i · n_i), and the thumb with
/// max(0, −Σ F_i u_i · n_1). The joints are each finger's actuated coordinates with the hand's
/// effort limits. *squeeze_N (optional) receives the squeeze per contact.
/// @throws std::invalid_argument as CalcLiftHoldFactor, or for mismatched sizes.
LiftHoldResult CalcPlanLiftHold(const model::HandKinematics& kinematics,
                                const std::vector<int>& fingers, const Eigen::Matrix3d& R_WH,
                                const std::vector<Eigen::Vector3d>& touch_W,
                                const std::vector<Eigen::Vector3d>& contact_W,
                                const std::vector<Eigen::Vector3d>& normals_in_W,
                                const std::vector<double>& spring_force_N,
                                const Eigen::Vector3d& center_of_mass_W, double weight_N,
                                double friction, std::vector<double>* squeeze_N = nullptr);

}  // namespace vsg::planner
