#pragma once
/// @file
/// Internal to vsgrasp::sim (no Simbody): the nearest point of a closed triangle mesh to a point,
/// for the plant's sphere–mesh contact (sim/contact_model.h, PairShape::kMesh).
///
/// Why not Simbody's ContactGeometry::TriangleMesh::findNearestPoint: measured on this machine
/// with the Debian library (assertions on) on the 16,384-triangle YCB banana, 31 µs per query
/// near the surface and 0.43 s to build its OBB tree, and it refuses meshes with a zero-area
/// face (the mustard bottle's face 13154). A fingertip in contact needs a query per derivative
/// evaluation (≈ 3 per 1 ms tick), so 10 touching spheres would cost ~1 ms per simulated ms.
/// This bounding-volume hierarchy answers in about a microsecond, is built in milliseconds and
/// skips zero-area faces (they add no surface).
///
/// Structure: an axis-aligned bounding-box tree over the faces (median split of the face
/// centroids along the widest axis, up to 4 faces a leaf), visited nearer child first and pruned
/// by the box distance. Closest point on a triangle by its Voronoi regions (vertex, edge or face
/// interior). Inside/outside from the angle-weighted pseudo-normal of the closest feature
/// (Bærentzen & Aanæs 2005: the sign of (p − c)·n is exact for a closed, consistently oriented
/// mesh): the face normal, the sum of an edge's two face normals, or the angle-weighted sum of
/// a vertex's face normals.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "model/mesh.h"

namespace vsg::sim::internal {

class MeshProximity {
 public:
  /// The mesh in its own frame [m]. Faces with zero area (relative to their longest edge, as
  /// model::IsDegenerateTriangle) are left out. @throws std::invalid_argument when no face is
  /// left or a vertex is not finite.
  explicit MeshProximity(const model::TriangleMesh& mesh);

  struct Nearest {
    Eigen::Vector3d point{Eigen::Vector3d::Zero()};  ///< on the surface [m]
    double distance_m{0.0};                          ///< |p − point|, ≥ 0
    bool inside{false};                              ///< p lies inside the closed surface
    int face{-1};                                    ///< index into the mesh's triangles
  };

  /// The nearest surface point to p when it is closer than max_distance_m (then true);
  /// otherwise false and `out` is untouched. No allocation.
  bool FindNearest(const Eigen::Vector3d& p, double max_distance_m, Nearest* out) const;

  /// A contact of a sphere with the surface: a local minimum of the distance from the sphere's
  /// centre over the surface, closer than the radius.
  struct Contact {
    Eigen::Vector3d point{Eigen::Vector3d::Zero()};   ///< on the surface [m]
    Eigen::Vector3d normal{Eigen::Vector3d::Zero()};  ///< unit, from the surface to the centre
    double depth_m{0.0};  ///< radius − distance (radius + distance when the centre is inside)
  };
  static constexpr int kMaxContacts = 4;

  /// The contacts of a sphere (centre p, radius r) with the surface, deepest first, at most
  /// kMaxContacts; returns their number. Every local minimum of the distance within r is found
  /// (a face's interior point, or an edge or vertex point that the faces around it share);
  /// minima whose normals lie within 30° of a deeper one are the same smooth patch (a scan's
  /// tessellation bends by a few degrees between faces) and are merged into it, so a sphere on a
  /// flat or convex part has one contact and one in a concave corner (a handle's root, a
  /// trigger) has one per wall, each continuous in p. `nearest_m` receives the distance of the
  /// nearest surface point when it is within r, else a lower bound of it (≥ r). No allocation.
  int FindContacts(const Eigen::Vector3d& p, double r, Contact* out, double* nearest_m) const;

  /// The largest distance of a vertex from the frame origin [m].
  double bound_radius_m() const { return bound_; }
  int num_faces() const { return static_cast<int>(faces_.size()); }
  /// Faces left out for zero area.
  int num_degenerate_faces() const { return degenerate_; }
  /// Vertex v's angle-weighted pseudo-normal (unit; zero for a vertex of no kept face).
  const Eigen::Vector3d& vertex_normal(int v) const { return vertex_normal_[v]; }
  /// Triangle t's outward unit normal (zero for a face left out).
  const Eigen::Vector3d& face_normal(int t) const { return face_normal_[t]; }
  const model::TriangleMesh& mesh() const { return mesh_; }

  /// The centre of a sphere of radius rho rounding vertex v from inside: moved in along the
  /// vertex's pseudo-normal n until it is rho inside the plane of every face around v, i.e. by
  /// rho / min_f (n · n_f) (a box corner: rho √3, to (e − rho) on each axis, as the analytic
  /// box's corner spheres; a smooth vertex: rho). The divisor is at least 0.25 (a spike's
  /// sphere sits at most 4 rho in).
  Eigen::Vector3d InscribedCentre(int v, double rho) const;

  /// The mesh vertices that are extreme in `directions` evenly spread directions (a
  /// Fibonacci sphere about O's z axis, turned by R_OT: d_O = R_OT · d), each one a vertex of
  /// the convex hull, without repeats. The plant turns the sphere's pole −z onto the object's
  /// initial "down" (the table's normal in O), so an object placed lying gets the pattern of
  /// support directions about its table that an upright one gets about its base.
  std::vector<int> SupportVertices(int directions,
                                   const Eigen::Matrix3d& R_OT = Eigen::Matrix3d::Identity()) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first{0}, count{0};  // a leaf: faces order_[first, first + count)
    int left{-1}, right{-1};
  };
  int Build(int first, int count);
  // The closest point of kept face t to p, and its feature (see the .cc).
  Eigen::Vector3d ClosestOnFace(const Eigen::Vector3d& p, int t, int* feature) const;

  model::TriangleMesh mesh_;
  std::vector<int> faces_;  // kept faces (indices into mesh_.triangles), in tree order
  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> face_normal_;  // per mesh triangle (zero when left out)
  // Per kept face and edge k (vertices k, k+1): the edge's pseudo-normal (unnormalised sum).
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normal_;
  std::vector<Eigen::Vector3d> vertex_normal_;
  // Per kept face and edge k: the kept face on the other side, or −1.
  std::vector<std::array<int, 3>> edge_neighbor_;
  // The kept faces around each vertex: vertex_faces_[vertex_first_[v] .. vertex_first_[v + 1]).
  std::vector<int> vertex_first_, vertex_faces_;
  std::vector<Eigen::Vector3d> centroid_;  // scratch of the build, per mesh triangle
  double bound_{0.0};
  int degenerate_{0};
};

/// One MeshProximity per distinct mesh, shared by every plant (and fork) that simulates it:
/// built on the first request, kept while a plant holds it. Thread-safe.
std::shared_ptr<const MeshProximity> SharedMeshProximity(const model::TriangleMesh& mesh);

}  // namespace vsg::sim::internal
