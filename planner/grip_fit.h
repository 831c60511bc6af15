#pragma once
/// @file
/// Whether the thumb springs of a reachable grasp fit the fingertips' force limits: the grip
/// force the plan would give these contacts (CalcGripForce's count, raised by the friction-cone
/// hold rule CalcHoldGripForce) and ChooseThumbStiffness on the planned chords (no rest-length
/// margin), as the plan's spring design does with SpringRequest::margin_rest_lengths off.
///
/// Why per grasp: the planner checked the springs only at the one grasp it chose, and refused
/// the object when they did not fit there, though the other reachable grasps were never asked
/// (measured: the Allegro V4 on the YCB bleach bottle, "object too heavy for the thumb springs"
/// at the first-ranked grasp). The fingertip force limit along a spring depends on the contact
/// configuration (CalcFingertipForceLimit), so another grasp of the same object may fit.

#include <Eigen/Geometry>
#include <vector>

#include "model/hand.h"
#include "model/types.h"
#include "planner/springs.h"

namespace vsg::planner {

/// The grasp whose springs are checked, in the world frame W.
struct GripFitQuery {
  /// The fingers (hand order, the thumb first) and the hand's configuration at the contacts.
  std::vector<int> fingers;
  model::HandVector q_touch;
  /// The palm pose in W.
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};
  /// Fingertip sphere centres at the contacts [m] and the outward surface normals there (unit),
  /// one per finger, in W; gravity along −z of W.
  std::vector<Eigen::Vector3d> touch_W;
  std::vector<Eigen::Vector3d> normals_out_W;
  double friction{0.5};  ///< μ > 0
  double mass_kg{0.0};   ///< > 0
};

/// The result of FitThumbSprings.
struct GripFit {
  /// The grip force per thumb spring the plan asks for [N]: the larger of CalcGripForce and
  /// CalcHoldGripForce at these contacts (CalcGripForce alone where the hold rule finds no hold).
  double grip_force_N{0.0};
  /// ChooseThumbStiffness at the planned chords: ok, the stiffness, or the rule that failed with
  /// its numbers (e.g. the grip above a fingertip limit, the springs' hold there < 1).
  StiffnessChoice stiffness;
};

/// @throws std::invalid_argument for fewer than 2 fingers, mismatched sizes, a finger index out
///         of range, coincident touch points or a non-positive mass or friction.
GripFit FitThumbSprings(const model::Hand& hand, const SpringRequest& request,
                        const GripFitQuery& query);

}  // namespace vsg::planner
