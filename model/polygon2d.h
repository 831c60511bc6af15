#pragma once
/// @file
/// Plane polygons shared by the planner (the geometric envelope) and the analysis (the object's
/// footprint in a sweep's scene). Coordinates in any one length unit; the result is in the same.

#include <array>
#include <vector>

namespace vsg::model {

/// Convex hull of points in the plane (Andrew's monotone chain), counter-clockwise, starting at
/// the lowest-x (then lowest-y) point, first point not repeated; collinear points dropped.
/// Fewer than three distinct points come back as they are (sorted, deduplicated).
[[nodiscard]] std::vector<std::array<double, 2>> ConvexHull2d(
    std::vector<std::array<double, 2>> points);

}  // namespace vsg::model
