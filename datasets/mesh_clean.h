#pragma once
/// @file
/// Cleaning a validated mesh for contact: zero-area triangles removed by CGAL's Polygon Mesh
/// Processing, the surface kept closed. Mass properties are not recomputed from the result: a
/// zero-area triangle encloses nothing, and LoadObject keeps those of the validated original.

#include <string>
#include <vector>

#include "model/mesh.h"

namespace vsg::datasets {

struct CleanedMesh {
  model::TriangleMesh mesh;
  int removed_triangles{0};          ///< triangles fewer than the input
  int degenerate_before{0};          ///< model::IsDegenerateTriangle before
  int degenerate_after{0};           ///< and after (near-zero area CGAL's exact test keeps)
  bool closed{true};                 ///< the result is closed (it was, and stays)
  std::vector<std::string> changes;  ///< what changed, for the user
};

/// Removes the triangles of exactly zero area (CGAL::Polygon_mesh_processing::
/// remove_degenerate_faces: edge collapses and flips, so the surface stays closed and manifold)
/// and reports the near-zero ones that remain (contact code skips those, see
/// model::IsDegenerateTriangle). A mesh without degenerate triangles is returned unchanged.
/// When CGAL cannot build a manifold surface from the input or the result would not be closed,
/// the input is returned unchanged with the reason in `changes`.
CleanedMesh RemoveDegenerateTriangles(const model::TriangleMesh& mesh);

}  // namespace vsg::datasets
