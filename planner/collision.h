#pragma once
/// @file
/// Collision checking of a hand against the object to grasp and the table, for preshapes and
/// approach paths (FCL, the Flexible Collision Library: J. Pan, S. Chitta, D. Manocha, "FCL: a
/// general purpose library for collision and proximity queries", ICRA 2012).
///
/// Geometry: every `<collision>` shape of every hand link (spheres, boxes, cylinders; the
/// fingertip contact spheres among them), the object as an FCL bounding-volume hierarchy of
/// oriented boxes / rectangle-swept spheres (fcl::BVHModel<OBBRSS>) over its triangle mesh, and
/// optionally the table as the half-space z ≤ table_z_m of the world frame W.
///
/// - A link shape collides with the object when FCL finds it intersecting the surface, or when
///   it lies wholly inside the object (FCL tests surfaces only; the centre of a shape that
///   touches no triangle is tested against the closed mesh with ObjectGeometry::Contains()).
/// - The table is exact and analytic: a shape collides when its lowest point (its support point
///   in −z: sphere z − r, box z − Σ |R₂ₖ| sₖ/2, cylinder z − |a_z| l/2 − r √(1 − a_z²)) is below
///   the table top. (FCL 0.7 has dedicated half-space routines for intersection only; its
///   half-space distance falls back to GJK, which needs a bounded shape.)
/// - Fingertip contacts are intended: a query may name the fingers whose fingertip sphere may
///   touch the object; such a sphere is allowed while it penetrates the object by at most
///   the tolerance (its centre's signed distance to the surface ≥ r − tolerance), and is left
///   out of the minimum distance. All other shapes of those fingers are checked as usual.
/// - Self-collision between fingers is not checked here (the executor keeps fingers apart with
///   its collision springs).

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "model/enum_names.h"
#include "model/hand.h"
#include "model/types.h"
#include "planner/geometry.h"

namespace vsg::planner {

/// Parameters fixed when a checker is built.
struct CollisionConfig {
  /// Check the table half-space z ≤ table_z_m of W.
  bool table{true};
  /// Height of the table top in W [m] (finite).
  double table_z_m{0.0};
};

/// Checks every field. @throws std::invalid_argument "CollisionConfig: table_z_m = inf must be
///         finite".
void ValidateCollisionConfig(const CollisionConfig& config);

/// What a query allows and how much it computes.
struct CollisionQuery {
  /// contact_fingers[f]: finger f's (thumb first, Hand::fingers() order) fingertip sphere may
  /// touch the object. Entries at or beyond Hand::num_fingers() must be false.
  std::array<bool, model::kMaxFingers> contact_fingers{};
  /// Largest penetration of an allowed fingertip sphere into the object [m] (finite, ≥ 0).
  double contact_tolerance_m{0.002};
  /// Stop at the first collision found (CollisionReport::pairs then holds one pair).
  bool stop_at_first{false};
};

/// Checks every field against the hand. @throws std::invalid_argument naming the field
///         ("CollisionQuery: contact_fingers[5] is set but the hand has 5 fingers").
void ValidateCollisionQuery(const CollisionQuery& query, const model::Hand& hand);

/// The body a hand shape meets.
enum class CollisionBody { kObject, kTable };
/// The names of CollisionBody in files, flags and messages (model/enum_names.h).
inline constexpr auto kCollisionBodyNames = model::MakeEnumTable<CollisionBody>({
    {CollisionBody::kObject, "object"},
    {CollisionBody::kTable, "table"},
});

/// Returns "object" or "table".
std::string_view ToString(CollisionBody body);

/// One hand shape against the object or the table.
struct CollisionPair {
  int link{-1};           ///< index into Hand::links()
  int shape{-1};          ///< index into that link's collisions
  int finger{-1};         ///< finger whose joints move the link, -1 for the palm
  bool fingertip{false};  ///< the shape is that finger's fingertip contact sphere
  CollisionBody body{CollisionBody::kObject};
};

/// Result of HandCollisionChecker::CheckCollision().
struct CollisionReport {
  /// The colliding pairs, in link order (only the first with CollisionQuery::stop_at_first).
  std::vector<CollisionPair> pairs;
  /// For each finger named in CollisionQuery::contact_fingers: the signed gap between its
  /// fingertip sphere and the object surface, signed distance of the centre minus the radius
  /// (negative: penetration) [m]; NaN for the other fingers.
  std::array<double, model::kMaxFingers> fingertip_gap_m{};
  bool in_collision() const { return !pairs.empty(); }
};

/// Result of HandCollisionChecker::CalcMinimumDistance().
struct DistanceReport {
  /// Smallest distance between a checked hand shape and the object or the table [m]; 0 when
  /// some pair is in collision; +inf when nothing is checked (no table and every shape is an
  /// allowed fingertip).
  double distance_m{std::numeric_limits<double>::infinity()};
  /// The pair attaining it.
  CollisionPair closest;
  /// Nearest points on the hand shape and on the other body, in W [m] (equal when colliding).
  Eigen::Vector3d p_W_hand_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_W_other_m{Eigen::Vector3d::Zero()};
};

/// Result of HandCollisionChecker::CalcFingerClearance().
struct FingerClearanceReport {
  /// Smallest distance between two shapes on different fingers [m]; 0 when some pair
  /// overlaps; +inf when the hand has fewer than two fingers with shapes.
  double distance_m{std::numeric_limits<double>::infinity()};
  /// The pair attaining it (CollisionPair::body is not used).
  CollisionPair a;
  CollisionPair b;
};

/// Describes a finger-finger pair: "link 'index_link3' collision 'distal' vs link
/// 'middle_tip' collision 'fingertip' 0.1 mm apart".
std::string Describe(const model::Hand& hand, const FingerClearanceReport& report);

/// A point of a hand path: the actuated coordinates and the pose of the hand base H in W.
struct HandWaypoint {
  model::HandVector q;
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};
};

/// Sampling of a path between waypoints: each segment is cut into the fewest equal steps such
/// that no coordinate moves more than max_step_rad (or max_step_m for prismatic joints), the
/// hand base moves at most max_step_m and turns at most max_step_rad per step. Joint values
/// and the base position are interpolated linearly, the base orientation by slerp.
struct PathResolution {
  double max_step_m{0.002};   ///< > 0, finite
  double max_step_rad{0.02};  ///< > 0, finite
};

/// Result of HandCollisionChecker::CheckPath().
struct PathCheckResult {
  bool collision_free{true};
  int samples_checked{0};
  /// First colliding sample: its segment (waypoint index of its start), its fraction along the
  /// segment, the sample itself and its report. segment = −1 when the path is free.
  int segment{-1};
  double fraction{0.0};
  HandWaypoint sample;
  CollisionReport report;
};

/// Describes a pair for messages: "link 'index_link1' collision 'proximal' vs table".
std::string Describe(const model::Hand& hand, const CollisionPair& pair);

/// Collision and distance queries of one hand against one object (and the table).
/// Construction builds the FCL geometry (not real-time). Queries keep a workspace (kinematics,
/// FCL object poses), so a checker serves one thread at a time; use one checker per thread.
/// The hand and the object geometry must outlive the checker.
class HandCollisionChecker {
 public:
  /// @throws std::invalid_argument if the configuration is invalid, or a link shape has a
  ///         non-positive or non-finite dimension.
  HandCollisionChecker(const model::Hand& hand, const ObjectGeometry& object,
                       const CollisionConfig& config = {});
  ~HandCollisionChecker();
  HandCollisionChecker(HandCollisionChecker&&) noexcept;
  HandCollisionChecker& operator=(HandCollisionChecker&&) noexcept;
  HandCollisionChecker(const HandCollisionChecker&) = delete;
  HandCollisionChecker& operator=(const HandCollisionChecker&) = delete;

  const model::Hand& hand() const;
  const CollisionConfig& config() const;
  /// Number of hand shapes checked (all links' collision shapes).
  int num_shapes() const;

  /// Which hand shapes collide with the object (at pose X_WO in W) or the table, with the hand
  /// at coordinates q and base pose X_WH.
  /// @throws std::invalid_argument if q has the wrong size or is not finite, a pose is not a
  ///         finite rigid transform (rotation orthonormal within 1e-9), or the query is invalid.
  CollisionReport CheckCollision(const Eigen::Ref<const model::HandVector>& q,
                                 const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO,
                                 const CollisionQuery& query = {});

  /// Smallest distance from the hand shapes (allowed fingertips excluded) to the object and
  /// the table, with the pair and the nearest points. Shapes are visited by ascending
  /// bounding-box distance and skipped once that lower bound exceeds the best distance.
  /// @throws std::invalid_argument as CheckCollision().
  DistanceReport CalcMinimumDistance(const Eigen::Ref<const model::HandVector>& q,
                                     const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO,
                                     const CollisionQuery& query = {});

  /// Smallest distance between the shapes of two different fingers (fingertip spheres
  /// included, palm shapes excluded) at coordinates q: the self-collision margin the
  /// object and table checks leave out. Shape pairs are visited by ascending bounding-box
  /// distance and skipped once that lower bound exceeds the best distance.
  /// @throws std::invalid_argument if q has the wrong size or is not finite.
  FingerClearanceReport CalcFingerClearance(const Eigen::Ref<const model::HandVector>& q);

  /// Checks the path through the waypoints (at least one) sampled at `resolution`, both ends
  /// included, in order, and reports the first colliding sample.
  /// @throws std::invalid_argument as CheckCollision() for any waypoint, or if the resolution
  ///         is not finite and positive, or the path is empty.
  PathCheckResult CheckPath(std::span<const HandWaypoint> path, const Eigen::Isometry3d& X_WO,
                            const CollisionQuery& query = {},
                            const PathResolution& resolution = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsg::planner
