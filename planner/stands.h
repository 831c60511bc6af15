#pragma once
/// @file
/// Whether an object stands on the table in the pose the planner first puts it in: its mesh
/// frame upright, resting on its lowest points (Planner: X_WO a translation). One that does not
/// is planned at the rest the descent below ends in (planner/rest_pose.h).
///
/// A rigid body resting on a plane has its centre of mass at the height
///   U(n) = h(n) − n·c,  h(n) = max over the mesh's vertices v of n·v,
/// above the plane, n the plane's normal out of the body (the body's "down") in its own frame,
/// h the support function (that of the convex hull) and c the centre of mass. The rest poses
/// are the local minima of U over the unit sphere. From the upright pose n = −z the object
/// rolls down U until it reaches one: when that lowers the centre of mass by more than a few
/// millimetres the object falls over onto another face rather than settle, and a grasp planned
/// on the upright object would close on an object that is falling: it is planned lying there.
///
/// Measured on the YCB 022_windex_bottle (its scanned base is rounded): tilting 1 deg towards
/// −y lowers its centre of mass 0.71 mm; the descent ends lying on its side, 91 deg over, the
/// centre of mass 68.6 mm lower; simulated alone on the table (the hand 250 mm away) it tips
/// 0.5 rad within 0.44 s. The other eleven YCB meshes settle within a degree of upright.

#include <vector>

#include <Eigen/Core>

namespace vsg::planner {

/// The outcome of CheckStandsUpright.
struct StandCheck {
  bool stands{true};
  /// The pose the descent from upright ends in: the tilt from upright [rad] and the drop of the
  /// centre of mass [m] (≥ 0).
  double rest_tilt_rad{0.0};
  double com_drop_m{0.0};
  /// Centre-of-mass height above the table upright and at that rest [m].
  double upright_com_height_m{0.0};
  double rest_com_height_m{0.0};
  /// The direction of the first descent step from upright (unit, horizontal, object frame):
  /// the way it starts to fall (zero when it does not move).
  Eigen::Vector3d fall_direction_O{Eigen::Vector3d::Zero()};
  /// The plane normal out of the body where the descent ends (unit, object frame): the
  /// object's "down" at that rest (−z when it does not move; planner/rest_pose.h turns it
  /// into the rest pose).
  Eigen::Vector3d rest_down_O{0.0, 0.0, -1.0};
};

/// Descends U(n) from n = −z (the file comment): steps on the unit sphere along the two
/// tangent axes, the step halved from 2 deg down to 0.05 deg when no step lowers U. The object
/// stands when the descent lowers the centre of mass by at most `max_drop_m` (settling onto a
/// facet next to the lowest vertex of a scan moves it by fractions of a millimetre; a ball, for
/// which U is the same everywhere, does not move). `vertices` and `com_O` in the object frame
/// [m]. @throws std::invalid_argument when vertices is empty or a value is not finite, or
/// max_drop_m is not > 0.
StandCheck CheckStandsUpright(const std::vector<Eigen::Vector3d>& vertices,
                              const Eigen::Vector3d& com_O, double max_drop_m = 0.005);

/// The descent of CheckStandsUpright from the plane normal `down_O` (any non-zero direction,
/// object frame) instead of −z: returns the unit normal it ends at. When `first_step_O` is
/// given it receives the first move (zero when none). @throws std::invalid_argument for empty
/// vertices or a non-finite com or down, or a zero down.
Eigen::Vector3d DescendToRest(const std::vector<Eigen::Vector3d>& vertices,
                              const Eigen::Vector3d& com_O, const Eigen::Vector3d& down_O,
                              Eigen::Vector3d* first_step_O = nullptr);

/// U(n) of the file comment for the plane normal `down_O` (normalised here) [m].
double CalcComHeight(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& com_O,
                     const Eigen::Vector3d& down_O);

}  // namespace vsg::planner
