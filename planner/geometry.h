#pragma once
/// @file
/// Geometry analysis of an object mesh for grasp planning: principal axes, an oriented bounding
/// box, the shape primitive that fits best (Miller, Knoop, Christensen, Allen, "Automatic grasp
/// planning using shape primitives", ICRA 2003: plan on a cylinder, box or sphere standing in
/// for the object), ray casting, closest points with outward normals, cross-section widths and
/// the torque scale ρ of the grasp quality measures.
///
/// Everything is expressed in the object frame O of the mesh, in metres. An ObjectGeometry is
/// built once (not real-time: about 0.1 s of CPU for a 16k-triangle scan) and is immutable;
/// its const queries may run concurrently from several threads.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "model/mesh.h"
#include "model/object.h"
#include "model/types.h"

namespace vsg::planner {

/// Parameters of ObjectGeometry.
struct GeometryConfig {
  /// A primitive is accepted as the object's stand-in when its normalised residual (RMS surface
  /// distance divided by the smallest half-extent of the oriented bounding box) is at most
  /// this (≥ 0). 0.05 accepts the built-in primitives (residual ≈ their tessellation error,
  /// below 0.01) and, of the 12 YCB scans, only the cracker box (box, 0.043); the nearest
  /// misses are the apple (cylinder 0.068), the potted-meat can (box 0.14, rounded edges) and
  /// the large marker (cylinder 0.11, its tapered cap); banana 0.76, drill 0.48.
  double max_primitive_residual{0.05};
  /// Seed of CGAL's oriented-bounding-box optimiser (a genetic algorithm), so that the box and
  /// everything derived from it are reproducible.
  std::uint32_t obb_seed{20030914u};
};

/// Checks every field. @throws std::invalid_argument "GeometryConfig: max_primitive_residual =
///         nan must be finite and non-negative".
void ValidateGeometryConfig(const GeometryConfig& config);

/// Principal axes of the solid of uniform density bounded by the mesh (its PCA: the covariance
/// of the volume is (tr(I)/2 · 1 − I)/V for the inertia I about the centroid).
struct PrincipalAxes {
  /// Volume centroid (the centre of mass at uniform density) [m].
  Eigen::Vector3d p_OCm_m{Eigen::Vector3d::Zero()};
  /// Columns: unit principal axes, in O; right-handed. Ordered by ascending moment, so column 0
  /// is the axis of least inertia (a long object's length).
  Eigen::Matrix3d R_OA{Eigen::Matrix3d::Identity()};
  /// Principal moments of inertia per unit density, ascending [m⁵] (kg·m² per kg/m³).
  Eigen::Vector3d moments_per_density_m5{Eigen::Vector3d::Zero()};
  /// Enclosed volume [m³].
  double volume_m3{0.0};
};

/// An oriented box: full sizes along the axes of its frame B, B centred in the box.
struct OrientedBox {
  /// Pose of B in O; B's axes are ordered by decreasing size (x longest, z shortest) and
  /// right-handed.
  Eigen::Isometry3d X_OB{Eigen::Isometry3d::Identity()};
  /// Full sizes along B's x, y, z, decreasing [m].
  Eigen::Vector3d size_m{Eigen::Vector3d::Zero()};
  double volume_m3() const { return size_m.prod(); }
};

/// One primitive fitted to the mesh.
struct PrimitiveCandidate {
  /// Kind (cylinder, box or sphere) and dimensions, in the primitive frame P (model::Primitive
  /// conventions: centred, cylinder axis along P's z).
  model::Primitive primitive;
  /// Pose of P in O.
  Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};
  /// Area-weighted RMS distance from the mesh surface to the primitive's surface [m]: each
  /// triangle contributes its centroid (weight A/2) and its corners (A/6 each).
  double rms_distance_m{0.0};
  /// rms_distance_m divided by the smallest half-extent of the oriented bounding box.
  double normalized_residual{0.0};
};

/// The best-fitting primitive, and every candidate evaluated.
struct PrimitiveFit {
  /// The candidate with the lowest normalised residual if that is at most
  /// GeometryConfig::max_primitive_residual; nullopt ("none": no primitive stands in for it).
  std::optional<PrimitiveCandidate> best;
  /// The best cylinder, box and sphere, by ascending normalised residual.
  std::vector<PrimitiveCandidate> candidates;
};

/// Returns "cylinder", "box", "sphere", or "none" for a fit without an accepted primitive.
std::string_view DescribeFit(const PrimitiveFit& fit);

/// The first surface point on a ray.
struct RayHit {
  Eigen::Vector3d p_O_m{Eigen::Vector3d::Zero()};  ///< hit point [m]
  /// Unit normal of the hit triangle pointing out of the object.
  Eigen::Vector3d normal_O{Eigen::Vector3d::UnitZ()};
  double distance_m{0.0};  ///< from the ray origin along the unit direction [m]
  int triangle{-1};        ///< index into the mesh's triangles
  bool entering{true};     ///< the ray enters the object here (direction · normal < 0)
};

/// The surface point nearest to a query point.
struct ClosestPoint {
  Eigen::Vector3d p_O_m{Eigen::Vector3d::Zero()};  ///< nearest surface point [m]
  /// Unit outward normal at that point: the face normal inside a triangle, the (angle-weighted)
  /// pseudo-normal on an edge or a vertex (Bærentzen & Aanæs, "Signed distance computation
  /// using the angle weighted pseudonormal", IEEE TVCG 2005).
  Eigen::Vector3d normal_O{Eigen::Vector3d::UnitZ()};
  double distance_m{0.0};         ///< unsigned distance [m]
  double signed_distance_m{0.0};  ///< negative when the query point is inside the object [m]
  int triangle{-1};               ///< a triangle containing the nearest point
};

/// The object's extent along a direction u, for fingers closing along u.
struct CrossSection {
  /// The slice: the intersection of the surface with the plane through p that contains u and
  /// has the given normal. False when the plane misses the object (the numbers are then 0).
  bool slice_hit{false};
  /// Offsets along u from p of the slice's extreme points, and the slice width max − min [m].
  double slice_min_m{0.0};
  double slice_max_m{0.0};
  double slice_width_m{0.0};
  /// The line p + s·u: false when it misses the object.
  bool line_hit{false};
  /// Offsets s of the first and last surface point on the line, and their distance [m]: the
  /// opening two opposing fingertips moving along this line close on.
  double line_min_m{0.0};
  double line_max_m{0.0};
  double line_width_m{0.0};
};

/// A straight line on which two opposing fingertips can pinch the object (an antipodal pair
/// within the friction cones, Nguyen 1988): it enters the surface at `entry` and leaves it at
/// `exit`, and the line makes at most GraspLineQuery::max_cone_angle_rad with the inward normal
/// at both ends, so equal and opposite fingertip forces along it hold by friction.
struct GraspLine {
  Eigen::Vector3d entry_O_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d entry_normal_O{Eigen::Vector3d::UnitX()};  ///< outward unit normal
  Eigen::Vector3d exit_O_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d exit_normal_O{-Eigen::Vector3d::UnitX()};  ///< outward unit normal
  Eigen::Vector3d direction_O{-Eigen::Vector3d::UnitX()};    ///< unit, entry → exit
  double width_m{0.0};                                       ///< ‖exit − entry‖ [m]
  double cone_angle_rad{0.0};  ///< the larger angle of the line to an inward normal [rad]
};

/// The grasp line from `entry_O_m` to `exit_O_m` with the outward unit normals there, when it
/// has a length and both inward normals lie within the cone about it whose half-angle has the
/// cosine `cos_max_cone`; nullopt otherwise.
inline std::optional<GraspLine> MakeGraspLine(const Eigen::Vector3d& entry_O_m,
                                              const Eigen::Vector3d& entry_normal_O,
                                              const Eigen::Vector3d& exit_O_m,
                                              const Eigen::Vector3d& exit_normal_O,
                                              double cos_max_cone) {
  const Eigen::Vector3d v = exit_O_m - entry_O_m;
  const double width = v.norm();
  if (!(width > 0.0)) return std::nullopt;
  const Eigen::Vector3d d = v / width;
  const double cos_entry = -d.dot(entry_normal_O), cos_exit = d.dot(exit_normal_O);
  if (cos_entry < cos_max_cone || cos_exit < cos_max_cone) return std::nullopt;
  GraspLine line;
  line.entry_O_m = entry_O_m;
  line.entry_normal_O = entry_normal_O;
  line.exit_O_m = exit_O_m;
  line.exit_normal_O = exit_normal_O;
  line.direction_O = d;
  line.width_m = width;
  line.cone_angle_rad = std::acos(std::clamp(std::min(cos_entry, cos_exit), -1.0, 1.0));
  return line;
}

/// Where FindGraspLines looks.
struct GraspLineQuery {
  /// Surface points sampled, area-weighted, from a seeded generator (≥ 1).
  int samples{1500};
  /// Widths kept [m]: min_width_m ≤ width ≤ max_width_m.
  double min_width_m{0.002};
  double max_width_m{0.1};
  /// Largest angle between the line and either inward normal [rad] (0 < angle < π/2); for a
  /// friction coefficient μ the cone half-angle is atan μ.
  double max_cone_angle_rad{0.4};
  /// From each sample two lines are tried: along the inward normal, and along its horizontal
  /// part (−n with n_z removed, for fingers closing level above a table: the chord of a lying
  /// cylinder above its axis). +z of O is taken as up.
  std::uint32_t seed{20260101u};
};

/// Geometry analysis of one closed triangle mesh. Degenerate (zero-area) triangles are skipped
/// by every surface query; they add nothing to the surface.
class ObjectGeometry {
 public:
  /// Builds every structure (mass properties, principal axes, oriented bounding box by
  /// CGAL::oriented_bounding_box refined against the principal-axes box, primitive fits, the
  /// CGAL AABB tree with its distance-query acceleration, pseudo-normals). Not real-time.
  /// @throws std::invalid_argument "object geometry: <issues>" when model::ValidateMesh()
  ///         reports issues (open, inconsistently oriented, non-finite, …), or when the
  ///         configuration is invalid.
  explicit ObjectGeometry(model::TriangleMesh mesh, const GeometryConfig& config = {});
  ~ObjectGeometry();
  ObjectGeometry(ObjectGeometry&&) noexcept;
  ObjectGeometry& operator=(ObjectGeometry&&) noexcept;
  ObjectGeometry(const ObjectGeometry&) = delete;
  ObjectGeometry& operator=(const ObjectGeometry&) = delete;

  const model::TriangleMesh& mesh() const;
  const GeometryConfig& config() const;
  const PrincipalAxes& principal_axes() const;
  /// The smallest-volume box found around the vertices (CGAL's optimiser, or the principal-axes
  /// box when that is smaller).
  const OrientedBox& oriented_box() const;
  const PrimitiveFit& primitive_fit() const;
  /// Axis-aligned bounds of the vertices in O [m].
  const Eigen::Vector3d& min_corner_m() const;
  const Eigen::Vector3d& max_corner_m() const;
  double surface_area_m2() const;
  /// GraspIt's torque scale ρ: the largest distance from the volume centroid to the surface
  /// (at a vertex: a point's farthest point on a triangle is a corner) [m].
  double torque_scale_m() const;

  /// Largest distance from p_O to the surface [m] (ρ about another centre of mass, e.g. the
  /// analytic one of a primitive object). @throws std::invalid_argument if p_O is not finite.
  double CalcMaxSurfaceDistance(const Eigen::Vector3d& p_O) const;

  /// First intersection of the ray origin + t·direction, 0 ≤ t ≤ max_distance_m, with the
  /// surface; nullopt when it misses. A ray starting on the surface hits there (t = 0).
  /// @throws std::invalid_argument if the origin or direction is not finite, the direction has
  ///         zero length, or max_distance_m is negative or NaN (+inf is allowed).
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin_O, const Eigen::Vector3d& direction_O,
                                double max_distance_m = kUnlimited) const;

  /// Nearest surface point to p_O, with the outward normal there and the signed distance.
  /// @throws std::invalid_argument if p_O is not finite.
  ClosestPoint FindClosestPoint(const Eigen::Vector3d& p_O) const;

  /// True when p_O is strictly inside the object (signed distance < 0).
  /// @throws std::invalid_argument if p_O is not finite.
  bool Contains(const Eigen::Vector3d& p_O) const;

  /// Width of the object along u through p (see CrossSection); the slice plane has the normal
  /// plane_normal_O, typically the approach direction (an overhead grasp of a standing cylinder
  /// slices horizontally). u and the normal are normalised here.
  /// @throws std::invalid_argument if an input is not finite, a direction has zero length, or
  ///         u and the normal are not perpendicular (|û·n̂| > 1e-6).
  CrossSection CalcCrossSection(const Eigen::Vector3d& p_O, const Eigen::Vector3d& u_O,
                                const Eigen::Vector3d& plane_normal_O) const;

  /// Pinch lines of the object (see GraspLine): each sampled surface point p with outward
  /// normal n is the entry of a line along −n and of one along −n's horizontal part; the line's
  /// exit is the next surface point (a ray cast from just inside). Lines outside the width range
  /// or the cone angle are dropped. Sorted by ascending cone angle. Not real-time (≈ 2 ray casts
  /// per sample). @throws std::invalid_argument for an invalid query (names the field).
  std::vector<GraspLine> FindGraspLines(const GraspLineQuery& query) const;

  static constexpr double kUnlimited = std::numeric_limits<double>::infinity();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsg::planner
