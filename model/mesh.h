#pragma once
/// @file
/// Triangle meshes, their validation and the exact mass properties of closed polyhedra.
/// Plain C++ (no CGAL): file I/O and repair live in datasets/mesh_io.h.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "model/enum_names.h"
#include "model/types.h"

namespace vsg::model {

/// An indexed triangle mesh in metres. Triangles are counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// One rule a mesh can break. Each has its own message.
enum class MeshDefect {
  kEmpty,                    ///< no vertices or no triangles
  kNonFiniteVertex,          ///< a coordinate is NaN or infinite
  kBadIndex,                 ///< a triangle index is out of range or repeats within a triangle
  kDegenerateTriangle,       ///< zero (or near-zero) area, see IsDegenerateTriangle() (a warning)
  kOpen,                     ///< boundary edges: the surface is not closed
  kNonManifoldEdge,          ///< an edge shared by more than two triangles
  kInconsistentOrientation,  ///< two neighbours traverse their shared edge the same way
  kMultipleShells,           ///< more than one edge-connected component (a warning, see MeshReport)
  kNonPositiveVolume,        ///< signed volume ≤ 0 (inside out, or flat), or a shell facing
                             ///< the wrong way for its nesting (solids out, cavities in)
  kImplausibleSize,          ///< far too large or too small for a graspable object
};
/// The names of MeshDefect in files, flags and messages (model/enum_names.h).
inline constexpr auto kMeshDefectNames = MakeEnumTable<MeshDefect>({
    {MeshDefect::kEmpty, "empty"},
    {MeshDefect::kNonFiniteVertex, "non_finite_vertex"},
    {MeshDefect::kBadIndex, "bad_index"},
    {MeshDefect::kDegenerateTriangle, "degenerate_triangle"},
    {MeshDefect::kOpen, "open"},
    {MeshDefect::kNonManifoldEdge, "non_manifold_edge"},
    {MeshDefect::kInconsistentOrientation, "inconsistent_orientation"},
    {MeshDefect::kMultipleShells, "multiple_shells"},
    {MeshDefect::kNonPositiveVolume, "non_positive_volume"},
    {MeshDefect::kImplausibleSize, "implausible_size"},
});

/// Returns a stable identifier: "empty", "non_finite_vertex", "bad_index",
/// "degenerate_triangle", "open", "non_manifold_edge", "inconsistent_orientation",
/// "multiple_shells", "non_positive_volume", "implausible_size".
std::string_view ToString(MeshDefect defect);

/// A defect with a human-readable explanation ("12 boundary edges: the surface must be closed").
struct MeshIssue {
  MeshDefect defect{MeshDefect::kEmpty};
  std::string message;
};

/// Smallest accepted largest extent of a mesh [m].
inline constexpr double kMinPlausibleExtent_m = 1e-3;
/// Largest accepted largest extent of a mesh [m].
inline constexpr double kMaxPlausibleExtent_m = 2.0;

/// Summary statistics and the verdict of ValidateMesh().
struct MeshReport {
  int num_vertices{0};
  int num_triangles{0};
  int num_edges{0};           ///< distinct undirected edges of the well-indexed triangles
  int boundary_edges{0};      ///< edges used by one triangle
  int non_manifold_edges{0};  ///< edges used by more than two triangles
  int inconsistent_edges{0};  ///< two-triangle edges traversed the same way by both
  int degenerate_triangles{0};
  int bad_index_triangles{0};
  int non_finite_vertices{0};
  int shells{0};                         ///< edge-connected components of the triangles
  std::vector<int> shell_triangles;      ///< triangles per shell, largest first
  std::vector<double> shell_volumes_m3;  ///< signed volume per shell, same order
  Eigen::Vector3d min_corner_m{Eigen::Vector3d::Zero()};  ///< bounds of referenced vertices [m]
  Eigen::Vector3d max_corner_m{Eigen::Vector3d::Zero()};
  double signed_volume_m3{0.0};
  double surface_area_m2{0.0};
  std::vector<MeshIssue> issues;  ///< rules broken; empty when the mesh is valid
  /// Findings that do not make the mesh invalid because the enclosed solid (and so its mass
  /// properties) is still well defined:
  /// - kMultipleShells: disjoint shells move as one rigid object (YCB 022_windex_bottle has
  ///   two); a consumer that needs a single shell must check `shells` and say so.
  /// - kDegenerateTriangle: zero-area triangles add nothing to the surface or the volume, but
  ///   have no normal; consumers that use face normals must skip them (IsDegenerateTriangle).
  ///   Five YCB scans have such slivers (2 to 6 each, on zero-length edges whose collapse
  ///   would make the surface non-manifold).
  std::vector<MeshIssue> warnings;
  bool ok() const { return issues.empty(); }
};

/// True when a triangle has zero or near-zero area: twice its area is at most 1e-10 times the
/// square of its longest edge (its height is below 1e-10 of its length), or it has a
/// non-finite corner.
bool IsDegenerateTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c);

/// Checks every MeshDefect rule; O(n log n) in the number of triangles. Broken rules go to
/// MeshReport::issues, findings that leave the solid well defined (several shells, zero-area
/// triangles) to MeshReport::warnings. Size is plausible when
/// the largest extent is within [kMinPlausibleExtent_m, kMaxPlausibleExtent_m]; above that the
/// message says the mesh is probably in millimetres when dividing by 1000 would make it
/// plausible. Volume is judged only when the surface is closed, manifold and consistently
/// oriented (otherwise it means nothing). Never throws.
MeshReport ValidateMesh(const TriangleMesh& mesh);

/// Mass properties of a closed, consistently oriented polyhedron of uniform density.
struct MassProperties {
  double volume_m3{0.0};
  double mass_kg{0.0};
  Eigen::Vector3d p_OCm_m{Eigen::Vector3d::Zero()};     ///< centre of mass in the mesh frame
  Eigen::Matrix3d I_Cm_kg_m2{Eigen::Matrix3d::Zero()};  ///< inertia about Cm, mesh axes
};

/// Exact mass properties by the divergence theorem: the solid is the signed sum of the
/// tetrahedra (Cm, a, b, c) over the faces, whose volume, first and second moments have closed
/// forms. Computed in two passes about the centroid so large offsets do not cost precision.
/// Precondition: ValidateMesh(mesh).ok() (closed, consistently oriented); only cheap checks are
/// repeated here.
/// @throws std::invalid_argument if the density is not finite and positive, a vertex is
///         non-finite, an index is out of range, or the signed volume is not positive.
MassProperties CalcMassPropertiesFromDensity(const TriangleMesh& mesh, double density_kg_per_m3);
/// Same, scaled to a total mass. @throws std::invalid_argument as above, or if the mass is not
///         finite and positive.
MassProperties CalcMassPropertiesFromMass(const TriangleMesh& mesh, double mass_kg);

}  // namespace vsg::model
