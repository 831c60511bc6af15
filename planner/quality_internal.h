#pragma once
/// @file
/// Internals shared by the grasp quality translation units (not installed).

#include "planner/quality.h"

namespace vsg::planner::internal {

/// Relative tolerance of the hull computations: a point is beyond a facet when it is more than
/// kHullRelTol · (largest point norm) outside the facet's hyperplane, and the expanding polytope
/// stops when the support value exceeds the facet distance by no more than that.
inline constexpr double kHullRelTol = 1e-12;
/// A point set is flat (not full-dimensional) when every point is within
/// kFlatRelTol · (largest point norm) of the hyperplane through a greedily chosen simplex.
inline constexpr double kFlatRelTol = 1e-10;

/// Outcome of the expanding polytope.
enum class HullStatus {
  kOk,                ///< `out` holds the result
  kNumericalFailure,  ///< an inconsistency was detected; `out` is not valid
};

/// Expanding-polytope ε (and, when `full_hull`, volume and facet count) of the convex hull of
/// the `n` points stored column-major in `points` (d coordinates each, 1 ≤ d ≤ 6, n ≥ 1,
/// all finite). Uses a per-thread workspace. Fills `stats`.
/// Without `full_hull`, the run stops as soon as a support value (an upper bound on ε) is below
/// `epsilon_floor`, and then reports the origin as not inside (ε = 0, stats->stopped_below_floor):
/// exact for callers to whom ε below the floor means 0 (the force-closure threshold).
HullStatus RunExpandingHull(const double* points, int d, int n, bool full_hull,
                            double epsilon_floor, HullQuality* out, HullStats* stats);

/// The qhull reference on the same input (d ≥ 2).
/// @throws std::runtime_error when qhull fails for a reason other than flat input.
HullQuality RunQhull(const double* points, int d, int n);

/// The 1-D hull [min, max] w.r.t. the origin (both implementations use it).
HullQuality HullQuality1D(const double* points, int n);

/// Records the counters of the last fast evaluation on this thread.
void SetLastHullStats(const HullStats& stats);

}  // namespace vsg::planner::internal
