#pragma once
/// @file
/// Where a fingertip sphere closing along a line comes to rest on a scanned surface, and the
/// contact normal it meets there.
///
/// Why: a contact taken as the point a ray hits, with that one triangle's normal, and the sphere
/// put one radius out along it, is the contact of a sphere on a smooth surface. A scan is not
/// smooth at the fingertip's scale: measured on the YCB power drill's handle (035, lying), the
/// facet normals along one closing ray scatter by 3 to 48 deg, and a 9.3 mm sphere put out
/// along one facet's normal cuts the neighbouring bumps by 0.2 to 0.6 mm (the planner then
/// drops the contact as "not clear of the surface"), or keeps it with a normal the sphere never
/// meets (the springs' friction-cone test then says the grip holds nothing). A rigid sphere
/// moved towards the surface stops at the first point of the surface one radius from its
/// centre, and the contact force acts along the line from that point to the centre (the
/// sphere–mesh contact the simulator computes, sim/). That point and that normal are the
/// contact here.

#include <Eigen/Core>
#include <optional>

#include "planner/geometry.h"

namespace vsg::planner {

/// A fingertip sphere at rest on the surface. Frame O of the geometry.
struct FingertipTouch {
  Eigen::Vector3d centre_O_m{Eigen::Vector3d::Zero()};   ///< the sphere's centre [m]
  Eigen::Vector3d contact_O_m{Eigen::Vector3d::Zero()};  ///< its nearest surface point [m]
  Eigen::Vector3d normal_out_O{Eigen::Vector3d::UnitZ()};  ///< unit, contact → centre
  double travel_m{0.0};  ///< how far the centre moved from `from_O_m` [m]
};

/// Moves a sphere of radius radius_m with its centre from from_O_m along the unit direction
/// direction_O until it first touches the surface (sphere tracing, Hart 1996: the distance to
/// the surface is 1-Lipschitz, so a step of distance − radius never passes through it),
/// within 1 µm. nullopt when the start lies inside the object or within the radius of its
/// surface (the sphere would start in contact: the line is blocked there), when the centre
/// travels max_travel_m without a touch, or when 96 steps do not reach the surface (a sphere
/// grazing the surface, whose contact normal lies across the closing line).
/// @throws std::invalid_argument for a non-finite start, a direction that is not a unit vector,
///         a radius that is not finite and > 0, or a negative or non-finite max_travel_m.
std::optional<FingertipTouch> TouchFingertip(const ObjectGeometry& geometry,
                                             const Eigen::Vector3d& from_O_m,
                                             const Eigen::Vector3d& direction_O, double radius_m,
                                             double max_travel_m);

}  // namespace vsg::planner
