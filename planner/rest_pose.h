#pragma once
/// @file
/// The pose an object that does not stand upright rests in on the table (planner/stands.h),
/// as a rotation of its mesh frame, verified to be a rest: the planner plans it there
/// (PlanGrasp) instead of refusing it.
///
/// The descent of U(n) (planner/stands.h) from upright ends at the plane normal n_O, the
/// object's "down" at rest, in its own frame O (moved on to a lower rest when a nudge of a few
/// degrees finds one: RestPoseConfig::nudge_rad). The rest frame R is O turned by R_RO, the
/// rotation of least angle that maps n_O to −z (the rule for the yaw about the vertical, which
/// the table leaves free: the object tipped straight over about a horizontal axis, as it falls
/// from upright, its long axis ending along the direction it fell). A point of the object is
/// p_R = R_RO · p_O; the planner's object pose is X_WO = X_WR · R_RO.
///
/// A rest is verified two ways: the rotated object passes CheckStandsUpright (the descent
/// from the rest moves the centre of mass down by at most max_drop_m), and the vertical through
/// the centre of mass meets the table inside the support polygon (the convex hull of the
/// vertices within support_band_m of the lowest) at least min_support_margin_m from its
/// edges.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/object.h"
#include "planner/plan.h"
#include "planner/stands.h"

namespace vsg::planner {

/// Parameters of FindRestPose; every field has a default.
struct RestPoseConfig {
  /// CheckStandsUpright's max_drop_m, for the upright object and for the rest [m] (> 0).
  double max_drop_m{0.005};
  /// Vertices within this height of the lowest one count as touching the table at the rest [m]
  /// (> 0, ≤ 0.01). The descent ends within its last step, 0.05 deg, of the true rest, which
  /// leaves a support vertex up to extent × 0.05 deg ≈ 0.3 mm above the lowest on a 300 mm
  /// object; 0.5 mm takes those in (the simulated table's compliance sinks a resting object by
  /// a comparable depth).
  double support_band_m{0.0005};
  /// The centre of mass's projection at least this far inside the support polygon [m] (≥ 0):
  /// a rest that a push of a millimetre rolls off is no rest to plan on.
  double min_support_margin_m{0.001};
  /// The rest is nudged this far [rad] (> 0, ≤ π/4) in 8 directions about it, and the descent
  /// run from each; one that ends more than 0.1 mm lower replaces it, until none does (at most
  /// 10 times). A rest a nudge of a few degrees leaves for a lower one is no rest to plan on:
  /// the YCB windex bottle, left where the descent from upright ends (lying, 91 deg), rolled
  /// 0.41 rad about its long axis in 1 s alone on the simulated table, its centre of mass 1.3 mm
  /// lower. 5 deg: about what setting an object down by hand or the fingers' first touch turn it
  /// by (no source; a stated choice).
  double nudge_rad{5.0 * 3.14159265358979323846 / 180.0};
  /// @throws std::invalid_argument "RestPoseConfig: FIELD = VALUE must be …".
  void Validate() const;
};

/// The object's rest pose and the measurements that verify it.
struct RestPose {
  /// The upright check (planner/stands.h) the rest comes from.
  StandCheck upright;
  /// True when the object stands upright: R_RO is the identity, nothing else is set.
  bool stands_upright{true};
  /// The rest verified (both tests of the file comment passed); when false, `why_not` says
  /// which failed, with the values.
  bool verified{true};
  std::string why_not;
  Eigen::Matrix3d R_RO{Eigen::Matrix3d::Identity()};  ///< rest frame R from O (file comment)
  Eigen::Vector3d down_O{0.0, 0.0, -1.0};             ///< n_O, unit
  double tilt_rad{0.0};                               ///< angle of R_RO [rad]
  /// How many times a nudge found a lower rest (RestPoseConfig::nudge_rad).
  int deepened{0};
  /// Centre-of-mass height above the table at the rest [m], and its drop from upright [m].
  double com_height_m{0.0};
  double com_drop_m{0.0};
  /// CheckStandsUpright of the rotated object.
  StandCheck at_rest;
  /// Vertices within support_band_m of the lowest, the corners of their convex hull, and the
  /// signed distance of the centre of mass's projection from the hull's edges [m] (> 0 inside;
  /// ≤ 0 for a hull of fewer than 3 corners: minus the distance to the segment or point).
  int support_vertices{0};
  int support_corners{0};
  double support_margin_m{0.0};
};

/// Finds the rest pose of an object given by its vertices and centre of mass, in O [m].
/// @throws std::invalid_argument as CheckStandsUpright, or for a bad config.
RestPose FindRestPose(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& com_O,
                      const RestPoseConfig& config = {});

/// The object turned into frame R: its vertices p_R = R_RO · p_O, its centre of mass likewise,
/// its inertia about the centre of mass R_RO · I · R_ROᵀ; name, mass, friction kept; the
/// primitive dropped unless R_RO is the identity (a primitive is axis-aligned in its frame).
/// The mass properties are rotated, not recomputed, so they stay the validated ones.
/// @throws std::invalid_argument when R_RO is not a rotation (orthonormal, det +1, to 1e-9).
model::Object RotateObject(const model::Object& object, const Eigen::Matrix3d& R_RO);

/// "does not stand upright; planned in its rest pose, tilted 91 deg, centre of mass 68.6 mm
/// lower (12 vertices on the table, the centre of mass 3.2 mm inside their hull)" (the values
/// of `rest`), the words PlanGrasp puts before its message and
/// the plan's rationale for an object planned at its rest.
std::string DescribeRestPose(const RestPose& rest);

/// Turns a result planned on RotateObject(object, rest.R_RO) back into the object's own frame:
/// X_WO = X_WR · R_RO and the plan's X_HO = X_HR · R_RO (the simulator loads the mesh in O
/// and so places it lying), and DescribeRestPose before the message and the rationale.
void ComposeRestPose(const RestPose& rest, PlanResult* result);

}  // namespace vsg::planner
