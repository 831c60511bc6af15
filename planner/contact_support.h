#pragma once

/// @file
/// Whether the face under a fingertip carries it through the lift: a contact just below an
/// object's top edge is lost when the object sags a few millimetres in the grip, because the
/// fingertip then rides onto the edge, whose normal tilts up and pushes the object down out of
/// the fingers. Measured (vsgrasp simulate, both controllers, DLR/HIT II, 2026-12-24): a 40 mm
/// box pinched 0.4 mm below its top edge dropped in the lift; pinned 3 mm or more below it, it
/// lifted.

#include <Eigen/Geometry>

#include "planner/geometry.h"

namespace vsg::planner {

/// How far a fingertip may move up along its face relative to the object while the object is
/// lifted and held [m]: the smaller of kLiftSagAllowance_m and grip_safety_factor x W / K_c,
/// W the object's weight and K_c the fingertips' impedance stiffness. Measured (largest rise of
/// a touching fingertip's centre relative to the object in lift + hold, vsgrasp simulate --log,
/// 2026-12-24): 1.2-2.0 mm for a 0.71 N box with the DLR/HIT II and 1.9-3.7 mm for a 1.33 N box
/// with the Allegro, both at K_c = 300 N/m, i.e. about W / K_c (2.4 and 4.4 mm); light objects
/// move less (the 0.155 N YCB marker, pinched 2 mm above its axis, lifts). kLiftSagAllowance_m
/// bounds it where the planner's grip stiffens with the weight.
inline constexpr double kLiftSagAllowance_m = 0.005;
double CalcLiftSagAllowance(double weight_N, double impedance_stiffness_N_per_m,
                            double grip_safety_factor);

struct FaceSupport {
  bool supported{true};
  /// The contact normal's tilt after the sag, from the planned normal [rad] (0 on a face that
  /// goes on, or when the sag runs along the normal).
  double tilt_rad{0.0};
  /// The outward unit normal at the contact after the sag, W (n_W when the fingertip is not
  /// moved or the face bends towards the finger).
  Eigen::Vector3d normal_W{Eigen::Vector3d::UnitZ()};
};

/// The fingertip sphere of radius r_m touching the object at p_W with outward normal n_W
/// (unit; W with +z up; X_OW maps W into the object frame of `geometry`), moved up along the
/// face by sag_m relative to the object (the object sagging in the grip): the contact there is
/// the surface point nearest the moved sphere centre, and its normal the direction from that
/// point to the centre. Supported when that normal stays within max_tilt_rad of n_W (the
/// friction cone reduced by the grip's safety factor: the fingertip force along the new normal
/// still holds the weight by friction), or when the moved sphere meets the surface sooner (the
/// face bends towards the finger). A contact whose normal is vertical (a top or bottom face)
/// is not moved: the sag runs along its normal.
/// @throws std::invalid_argument if an input is not finite or r_m, sag_m, max_tilt_rad < 0.
FaceSupport CheckFaceSupport(const ObjectGeometry& geometry, const Eigen::Isometry3d& X_OW,
                             const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W, double r_m,
                             double sag_m, double max_tilt_rad);

}  // namespace vsg::planner
