#pragma once
/// @file
/// The closest point of a triangle to a point: the planner's closest points on the object and
/// the simulation's sphere–mesh contact use this one routine.

#include <Eigen/Core>

namespace vsg::model {

/// The point of triangle (a, b, c) closest to p, by the triangle's Voronoi regions (C. Ericson,
/// "Real-Time Collision Detection", 2005, §5.1.5). `region` receives 0 inside the face, 1..3 at
/// vertex a, b, c, 4..6 on edge ab, bc, ca. A zero-area triangle gives a non-finite point for
/// the interior region: callers skip such faces (model::IsDegenerateTriangle).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       int* region);

}  // namespace vsg::model
