#pragma once
/// @file
/// Triangle meshes, their validation and the exact mass properties of closed polyhedra.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "model/types.h"

namespace vsg::model {

/// An indexed triangle mesh in metres. Triangles are counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// One rule a mesh can break. Each has its own message.
enum class MeshDefect {
  kEmpty,                 ///< no vertices or no triangles
  kNonFiniteVertex,       ///< a coordinate is NaN or infinite
  kBadIndex,              ///< a triangle index is out of range or repeats within a triangle
  kDegenerateTriangle,    ///< zero (or near-zero) area
  kOpen,                  ///< boundary edges: the surface is not closed
  kNonManifoldEdge,       ///< an edge shared by more than two triangles
  kInconsistentOrientation,  ///< two neighbours traverse their shared edge the same way
  kMultipleShells,        ///< more than one connected component
  kNonPositiveVolume,     ///< signed volume ≤ 0 (inside out, or flat)
  kImplausibleSize,       ///< far too large or too small for a graspable object
};

/// Returns a stable identifier, e.g. "open", "non_manifold_edge".
std::string_view ToString(MeshDefect defect);

/// A defect with a human-readable explanation ("12 boundary edges, the object must be closed").
struct MeshIssue {
  MeshDefect defect{MeshDefect::kEmpty};
  std::string message;
};

/// Summary statistics and the verdict of ValidateMesh().
struct MeshReport {
  int num_vertices{0};
  int num_triangles{0};
  int num_edges{0};
  int boundary_edges{0};
  int non_manifold_edges{0};
  int inconsistent_edges{0};
  int degenerate_triangles{0};
  int shells{0};
  Eigen::Vector3d min_corner_m{Eigen::Vector3d::Zero()};  ///< axis-aligned bounds [m]
  Eigen::Vector3d max_corner_m{Eigen::Vector3d::Zero()};
  double signed_volume_m3{0.0};
  double surface_area_m2{0.0};
  std::vector<MeshIssue> issues;  ///< empty when the mesh is valid
  bool ok() const { return issues.empty(); }
};

/// Checks every MeshDefect rule. Size is plausible when the largest extent is within
/// [1 mm, 2 m]; above that the message suggests the file is in millimetres when dividing by
/// 1000 would make it plausible. Never throws.
MeshReport ValidateMesh(const TriangleMesh& mesh);

/// Mass properties of a closed, consistently oriented polyhedron of uniform density.
struct MassProperties {
  double volume_m3{0.0};
  double mass_kg{0.0};
  Eigen::Vector3d p_OCm_m{Eigen::Vector3d::Zero()};       ///< centre of mass in the mesh frame
  Eigen::Matrix3d I_Cm_kg_m2{Eigen::Matrix3d::Zero()};    ///< inertia about Cm, mesh axes
};

/// Exact mass properties (divergence theorem over the signed tetrahedra of each face).
/// Precondition: ValidateMesh(mesh).ok().
MassProperties CalcMassPropertiesFromDensity(const TriangleMesh& mesh, double density_kg_per_m3);
/// Same, scaled to a total mass.
MassProperties CalcMassPropertiesFromMass(const TriangleMesh& mesh, double mass_kg);

}  // namespace vsg::model
