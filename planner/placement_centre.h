#pragma once
/// @file
/// Chords across the part of the object that holds its centre of mass, for grasps of three or
/// more fingers whose moment about the centre of mass is nearly nil.
///
/// Why: a precision grasp holds the weight's moment about itself only by friction couples
/// (point contacts: no torsional friction), and the couple a fingertip pair gives grows with
/// its normal forces, which the joints bound. The planner's other candidates meet the object
/// where the sampled pinch lines lie (ObjectGeometry::FindGraspLines: from one facet along its
/// normal) and around the vertical axis through the centroid (the first surface from outside).
/// On the YCB power drill lying on its side (035) neither reaches the centre of mass: it lies
/// inside the handle where it joins the body, the axis rays meet the body and battery 80-115 mm
/// away, and the sampled line nearest it is 24 mm off (a scan's facet normals scatter, so the
/// lines through it fail the cone test at one facet or the other). Measured on main 88fd01f:
/// the DLR/HIT II's reachable 3-finger grasps there held at most 0.48 x the weight with its
/// moment within the joint torque limits, 1.51 x without it. These chords go through the centre
/// of mass itself (and points near it), and their ends are where a fingertip sphere closing
/// along the chord comes to rest (fingertip_touch.h), with the normal it meets.

#include <Eigen/Core>
#include <vector>

#include "planner/geometry.h"

namespace vsg::planner {

/// Where FindCentreOfMassChords looks. Lengths [m], angles [rad].
struct CentreOfMassChordQuery {
  /// Horizontal chord directions over half a turn (a chord and its reverse are one), ≥ 1.
  int directions{12};
  /// Offsets of the chord's point from the centre of mass, vertical and horizontal across the
  /// chord; every combination is tried, in this order (the centre of mass itself first).
  /// The default: the centre of mass and 8 mm either way (a fingertip sphere's radius): 9
  /// points, 108 chords tried.
  std::vector<double> height_offsets_m{0.0, -0.008, 0.008};
  std::vector<double> lateral_offsets_m{0.0, -0.008, 0.008};
  /// Radius of the fingertip spheres that close along the chord [m] (> 0).
  double sphere_radius_m{0.01};
  /// Widths kept, between the two rest contacts: min_width_m ≤ width ≤ max_width_m.
  double min_width_m{0.002};
  double max_width_m{0.1};
  /// Largest angle between the chord and the inward rest normal at either end (0 < a < π/2).
  double max_cone_angle_rad{0.35};
};

/// The horizontal chords (O's +z up) through the points centre of mass + offsets that lie
/// inside the object: from the point the surface is found along the chord both ways (the first
/// surface each way, so the chord is the one across the part that holds the point, not the
/// first-to-last surface of the whole line), then a sphere of sphere_radius_m closes along the
/// chord onto each end, starting 5 mm beyond its radius outside it (a start inside another part
/// of the object drops the chord: no fingertip closes there). GraspLine convention, entry →
/// exit, at the spheres' rest contacts with their outward normals; in the order tried (height
/// offsets outermost, directions innermost). Empty when the centre of mass and the offset
/// points lie outside the object (a mug's, in its cavity).
/// @throws std::invalid_argument for a non-finite centre of mass or an invalid query (names
///         the field).
std::vector<GraspLine> FindCentreOfMassChords(const ObjectGeometry& geometry,
                                              const Eigen::Vector3d& com_O_m,
                                              const CentreOfMassChordQuery& query);

}  // namespace vsg::planner
