#pragma once
/// @file
/// How much of its weight a vessel wider than the hand's opening (a bowl, a wide cup) can be held
/// by when the only part of it that fits between the fingertips is its wall (issue 15: "objects
/// wider than the hand's opening grasped at a part that fits").
///
/// The mechanics. The executor grips with thumb–finger springs (DESIGN.md, the control law):
/// each finger is pulled towards the thumb along the line between their fingertips, and it
/// presses on the object without slipping only when that line lies in the friction cone at its
/// contact. Across a wall of thickness w that is the finger straight opposite the thumb: a second
/// finger beside it, s = 2 r + the collision margin away along the wall, is pulled atan(s / w)
/// off its normal (88 deg for the YCB bowl's 1 mm wall and the DLR/HIT II's 9.3 mm fingertips),
/// far outside any friction cone, as is any finger on the thumb's side. So the grip of a wall is
/// two point contacts about w apart, and the weight's moment about them, W d with d the
/// horizontal distance from the contacts to the centre of mass, must be balanced by their
/// friction couple over w: with equal and opposite friction forces of at most μ F at a vertical
/// wall (normal force F), s W (1/2 + d / w) ≤ μ F, i.e. the largest weight factor held is
/// s* = 2 μ F w / (W (w + 2 d)). For the bowl (w ≈ 1 mm, d ≈ 51–72 mm, W = 1.44 N, μ = 0.5,
/// F = 11.1 N) that is 0.05–0.08: the fingertips would need 13–20 times the force the hand has.
/// Measured with BoundWallPinchHold on the YCB bowl (2026-12-24): 592 crossings 0.5–3.3 mm thick,
/// at most 0.115 x the weight (at its rolled lip, 3.3 mm thick and 78.5 mm out) with the DLR/HIT
/// II's 11.1 N, 0.067 x with the Allegro's 6.49 N.
///
/// What a different grip could do (measured with CalcHoldFactor on the YCB bowl, 2026-12-24,
/// forces free in the cones, 11.1 N per contact): the thumb inside the wall 46 mm up and two
/// fingers outside it 6 mm up, 43 mm either side, would hold 10 x the weight, the normals of the
/// flared wall meeting above the centre of mass; but each thumb-finger line there is 60-78 deg off
/// the fingers' normals, so the springs would slide the fingertips along the wall: it needs
/// fingertip forces that are not along the springs, which the executor does not make.
///
/// BoundWallPinchHold finds the walls around the vertical axis through the centre of mass (a
/// horizontal ray from a point of that axis in the open enters the material once and leaves it
/// for good within a thin wall) and computes, for each crossing, the hold factor of the two
/// contacts there with the hold linear program (planner/hold.h CalcHoldFactor: force and moment,
/// free about the line through the contacts, friction pyramids, each normal force at most F).
/// The forces' directions are free within the cones, not only along the springs' line, so the
/// figure bounds what the springs can give at those contacts from above.

#include <limits>
#include <string>

#include "planner/geometry.h"

namespace vsg::planner {

/// Where BoundWallPinchHold looks and with what forces.
struct WallPinchQuery {
  /// A wall is thinner than this [m] (> 0): the crossing of a ray through the material from
  /// entering to leaving. Two fingertips side by side cannot both press across a wall thinner
  /// than their spacing over μ (see the file comment).
  double max_thickness_m{0.01};
  /// The largest normal force a fingertip presses with [N] (> 0, finite).
  double max_normal_force_N{10.0};
  double friction{0.5};  ///< Coulomb μ (> 0, finite)
  double weight_N{1.0};  ///< the object's weight (> 0, finite)
  /// Horizontal directions from the axis, evenly spaced over 360 deg (≥ 1).
  int azimuth_steps{24};
  /// Heights of the rays above the lowest point of the mesh, from height_step_m up to its top in
  /// steps of height_step_m [m] (> 0, finite).
  double height_step_m{0.002};
};

/// The result of BoundWallPinchHold; crossings 0 when no ray from the axis crosses a thin wall
/// (a solid object, or an axis inside the material).
struct WallPinchBound {
  int crossings{0};
  /// crossings / (azimuth_steps x the heights sampled): how much of the object's height and
  /// circumference thin walls surround its axis (0-1).
  double coverage{0.0};
  double min_thickness_m{std::numeric_limits<double>::infinity()};  ///< over the crossings [m]
  double max_thickness_m{0.0};                                      ///< over the crossings [m]
  /// The largest hold factor over the crossings (1: the weight with its moment held exactly)
  /// and that crossing's wall thickness, its midpoint's horizontal distance from the centre of
  /// mass and height above the lowest point of the mesh [m].
  double hold_factor{0.0};
  double thickness_m{0.0};
  double com_distance_m{0.0};
  double height_m{0.0};
  /// The horizontal distances of the crossings' midpoints from the centre of mass [m].
  double min_com_distance_m{std::numeric_limits<double>::infinity()};
  double max_com_distance_m{0.0};
};

/// The walls around the vertical axis through the volume centroid of `geometry` (frame O, +z
/// up, the object resting on z = min z) and the most a 2-contact pinch across them holds (see
/// the file comment). @throws std::invalid_argument for an invalid query (names the field).
WallPinchBound BoundWallPinchHold(const ObjectGeometry& geometry, const WallPinchQuery& query);

/// Whether the walls surround the axis as a vessel's do: coverage at least 0.5 (measured: the
/// YCB bowl 0.91, the mug 0.94; the YCB pitcher, a closed scan whose axis lies in its material
/// but for a recess under its base, 0.002; the power drill 0.17).
bool IsVessel(const WallPinchBound& bound);

/// Why no pinch of the walls holds the object, with the numbers of `bound` and `query`: "" when
/// the walls are no vessel's (IsVessel) or one crossing holds the weight (hold_factor >= 1).
std::string DescribeWallPinchRefusal(const WallPinchBound& bound, const WallPinchQuery& query);

}  // namespace vsg::planner
