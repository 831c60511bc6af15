#pragma once
/// @file
/// Internal to vsgrasp::sim: conforming refinement of a closed triangle mesh for
/// elastic-foundation contact (springs sit at face centroids, so faces must be smaller than the
/// contact patch).

#include "model/mesh.h"

namespace vsg::sim::internal {

/// Splits every edge longer than max_edge_m at its midpoint, re-triangulating each face by the
/// number of its split edges (2, 3 or 4 children, orientation kept), until no edge is longer.
/// Shared edges are split once, so a closed mesh stays closed. Precondition: max_edge_m > 0.
model::TriangleMesh RefineMesh(const model::TriangleMesh& mesh, double max_edge_m);

}  // namespace vsg::sim::internal
