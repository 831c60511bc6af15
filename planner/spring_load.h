#pragma once
/// @file
/// The friction each contact of a thumb-spring grasp needs in the lift with the contact forces
/// the executor produces, instead of the best ones a linear program may choose.
///
/// Why: the hold rules (hold.h CalcHoldFactor on the springs' normal forces, plan_feasibility
/// CheckHold) let every contact carry whatever tangential force in its cone balances the
/// weight best. The executor does not choose: each non-thumb fingertip pushes the object along
/// its spring line with the spring's force F_i u_i (u_i from finger i to the thumb, fingertip
/// sphere centres), the thumb with −Σ F_i u_i; a spring line off the contact normal already
/// uses part of that contact's friction cone before the lift. In the lift the weight is carried
/// by the fingertips' height impedances (executor.h "planned heights": one vertical stiffness
/// K_c for every participating finger), so the object, a rigid body on n equal vertical
/// springs, loads contact i with v_i = K_c (δ + a·(r_i·e1) + b·(r_i·e2)) for its sag δ and
/// tilts a, b: the vertical forces lie in the row space of the balance equations, i.e. they are
/// the least-norm solution of Σ v_i = W and the moment about the centre of mass about both
/// horizontal axes (the springs' own moment included). Measured (session 16, the Allegro V4's
/// 4-finger top grasp of the YCB cracker box, 0.411 kg, 3.38 N per thumb spring): the index's
/// spring line lay 24.5 deg off its normal (90 % of its cone, μ 0.5), its share of the weight
/// 1.29 N took it to 127 %, and in the lift the index slid 16.7 mm up the box (the ring, at
/// 86 %, 3.3 mm, the middle at 44 % 8.3 mm as the box turned 13 deg about the pinch direction):
/// the box settled 10.8 mm in the fingers, past the trial's 10 mm slip tolerance, though the
/// hold factors of the same contacts were above 1 (the joint-limited one 1.60).

#include <Eigen/Core>
#include <vector>

namespace vsg::planner {

/// A thumb-spring grasp at its contacts, all vectors in one frame, gravity along −up.
struct SpringLoadQuery {
  /// Fingertip sphere centres [m], thumb first: the springs' ends (at least 2).
  std::vector<Eigen::Vector3d> touch_m;
  /// Contact points on the object [m] and unit inward normals, one per fingertip.
  std::vector<Eigen::Vector3d> points_m;
  std::vector<Eigen::Vector3d> normals_in;
  /// The force of each thumb spring [N] (≥ 0), one per non-thumb fingertip, in order.
  std::vector<double> spring_force_N;
  Eigen::Vector3d center_of_mass_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d up{Eigen::Vector3d::UnitZ()};
  double weight_N{0.0};  ///< > 0
  double friction{0.5};  ///< Coulomb μ > 0
};

/// The result of CalcSpringLoadFriction, per contact in the query's order.
struct SpringLoadResult {
  /// Each contact's share of the weight along up [N] (the height impedances' force; negative:
  /// the fingertip pushes the object down).
  std::vector<double> vertical_N;
  /// The contact force's normal part [N] and its tangential magnitude over μ times it: ≤ 1
  /// inside the cone, +inf when the force does not press the contact (normal part ≤ 0).
  std::vector<double> normal_N;
  std::vector<double> friction_use;
  /// The same for the springs' force alone (before the weight).
  std::vector<double> squeeze_friction_use;
  double max_use{0.0};  ///< the largest friction_use
  int worst{-1};        ///< its contact
};

/// The contact forces of the file comment and the friction they use.
/// @throws std::invalid_argument for fewer than 2 fingertips, mismatched sizes, non-finite or
///         non-unit vectors, coincident sphere centres, a negative or non-finite spring force,
///         a non-positive weight or friction.
SpringLoadResult CalcSpringLoadFriction(const SpringLoadQuery& query);

}  // namespace vsg::planner
