#pragma once
/// @file
/// Whether a 2-finger pinch keeps its squeeze inside the friction cones through the lift
/// (issue 15: the Allegro's lying YCB marker, dropped by both controllers).
///
/// Two fingertips squeeze the object along the line between their sphere centres (the one thumb
/// spring). Each contact must carry that squeeze by friction: at an angle a between the line and
/// the inward normal, the squeeze alone asks tan(a) of the friction coefficient, before any of
/// the weight. Two point contacts leave the object free to turn about their line (no torsional
/// friction), and the lift turns it: the normals under the fingertips then tilt against the
/// line, and the angle grows. The planner keeps the same margin it keeps for a face's tilt
/// (planner/contact_support.h) and for the grip: the squeeze within the friction cone reduced
/// by the grip's safety factor s, atan(mu / s), at the planned contacts and where each
/// fingertip rests after rising along its face by the lift's sag allowance.
///
/// Measured (vsgrasp simulate --log, 2026-12-24, allegro-v4 on 040_large_marker, seed 1 with the
/// pose noise off, angles from the logged poses and the mesh): the 14 mm fingertips rest 12-16
/// deg above the marker's 9.5 mm axis to clear the table; the line was 15-17 deg off the
/// normals at rest, the marker turned 15 deg about the line in the lift, the angle grew to 21-23
/// deg and the thumb slid over the top at the cone (26.6 deg for mu = 0.5); at mu = 1.0 it
/// lifted. The DLR/HIT II's 9.3 mm fingertips pinch it 4 deg above the axis: 2.5-9 deg at rest,
/// 10 deg at most in the lift, held.

#include <Eigen/Geometry>
#include <array>

#include "planner/geometry.h"

namespace vsg::planner {

/// A 2-finger pinch, frame W (+z up), the thumb first.
struct PinchMarginQuery {
  /// The fingertip sphere centres [m]; the squeeze runs along the line between them.
  std::array<Eigen::Vector3d, 2> centre_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  /// Where each sphere touches the surface [m] (its radius is the distance to its centre).
  std::array<Eigen::Vector3d, 2> contact_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  /// The outward unit surface normals there.
  std::array<Eigen::Vector3d, 2> normal_out_W{-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX()};
  /// How far each fingertip rises along its face relative to the object in the lift [m] (≥ 0):
  /// CalcLiftSagAllowance (planner/contact_support.h).
  double sag_m{0.0};
  /// The largest angle allowed between the squeeze and an inward normal [rad], in (0, π/2):
  /// atan(mu / s) in the planner.
  double max_angle_rad{0.4636};
};

/// The result of CheckPinchMargin.
struct PinchMargin {
  bool holds{true};  ///< both angles within max_angle_rad
  /// Per fingertip (thumb first): the angle between its squeeze on the object (from its centre
  /// towards the other one) and the inward normal, the larger of the planned contact's and the
  /// one after the sag [rad].
  std::array<double, 2> angle_rad{0.0, 0.0};
  /// The same at the planned contacts alone, and after the sag alone [rad].
  std::array<double, 2> contact_angle_rad{0.0, 0.0};
  std::array<double, 2> sagged_angle_rad{0.0, 0.0};
};

/// The angles of the file comment: each fingertip moved up along its face by sag_m relative to
/// the object, its new normal from the nearest surface point to the moved centre
/// (CheckFaceSupport), the squeeze line kept (the spring holds the fingertips' distance and both
/// rise together). X_OW maps W into the frame of `geometry`.
/// @throws std::invalid_argument for a non-finite input, coincident centres, a contact at its
///         centre, a normal that is not unit, a negative sag or an angle outside (0, π/2).
PinchMargin CheckPinchMargin(const ObjectGeometry& geometry, const Eigen::Isometry3d& X_OW,
                             const PinchMarginQuery& query);

}  // namespace vsg::planner
