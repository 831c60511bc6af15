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

/// A scan too fine for contact speed, and what simplifying it cost.
struct SimplifiedMesh {
  model::TriangleMesh mesh;
  bool simplified{false};
  int triangles_before{0};
  int triangles_after{0};
  /// Symmetric Hausdorff distance between the input and the result (CGAL PMP
  /// approximate_symmetric_Hausdorff_distance over sampled points of both surfaces) [m].
  double hausdorff_m{0.0};
  std::vector<std::string> changes;
};

/// The triangle count above which a mesh is simplified for contact. Measured
/// (vsgrasp_bench --benchmark_filter=MeshContacts, VSG_YCB_DIR set): one fingertip-sphere contact
/// query on the YCB banana costs 5.6 µs CPU at 16,384 triangles, 12.8 µs at 65,536 and 47 µs at
/// 262,144 (the faces within the sphere's reach grow with the resolution), while a trial touching
/// with ~5 spheres makes ~15 queries per simulated millisecond: beyond ~50k triangles the queries
/// alone take the 5× real-time budget of a YCB trial. The scans' own resolution (16k) keeps ~10×.
inline constexpr int kContactTriangleBudget = 50000;
/// The triangle count a simplified mesh is brought to (the YCB scans' resolution).
inline constexpr int kContactTriangleTarget = 20000;

/// Simplifies a closed mesh of more than `budget` triangles to about `target` by edge collapse
/// (CGAL Surface_mesh_simplification, Lindstrom–Turk cost and placement, which keep the
/// volume), and measures the geometric error it made (the symmetric Hausdorff distance, stated
/// in `changes`). A mesh within the budget, or one CGAL cannot simplify while keeping it closed,
/// is returned unchanged (the reason in `changes`).
SimplifiedMesh SimplifyForContact(const model::TriangleMesh& mesh,
                                  int budget = kContactTriangleBudget,
                                  int target = kContactTriangleTarget);

}  // namespace vsg::datasets
