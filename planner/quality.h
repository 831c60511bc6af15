#pragma once
/// @file
/// Grasp quality: the Ferrari–Canny ε on the L1 grasp wrench space, the volume of that space and
/// force closure (C. Ferrari, J. Canny, "Planning optimal grasps", ICRA 1992, §3; the L1 space
/// is the convex hull of the union of the contact wrench sets, their eq. for W_L1).
///
/// Conventions (stated in GraspQuality::convention with the numbers used):
///  - point contact with friction; contact i's friction cone is approximated by a pyramid of m
///    edges f_k = n + μ (cos θ_k t1 + sin θ_k t2), θ_k = 2πk/m, t2 = n × t1, unit normal part;
///  - the wrench of an edge is (f, (p − c) × f / ρ), c the centre of mass, ρ the torque scale;
///  - the task space is the unit ball of the selected wrench coordinates (a subset of
///    fx fy fz τx τy τz);
///  - ε is the distance from the origin to the nearest facet of the convex hull of all edge
///    wrenches, 0 when the origin is not strictly inside that hull;
///  - the volume is the d-dimensional volume of that hull, d the number of selected coordinates.
///
/// Two implementations: CalcGraspQuality (an expanding polytope that builds only the part of the
/// hull near the origin; exact) and CalcGraspQualityQhull (the full hull by qhull, the reference).

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>

namespace vsg::planner {

/// One contact on the object. All contacts and the centre of mass are expressed in one frame.
struct ContactPoint {
  /// Contact position [m].
  Eigen::Vector3d p_m{Eigen::Vector3d::Zero()};
  /// Unit contact normal pointing into the object (the direction the finger pushes).
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
  /// Unit first tangent t1, perpendicular to the normal; t2 = normal × t1.
  Eigen::Vector3d tangent{Eigen::Vector3d::UnitX()};
};

/// Wrench coordinates, in the order of QualityConfig::wrench_dims.
inline constexpr std::array<const char*, 6> kWrenchDimNames = {"fx", "fy", "fz", "tx", "ty", "tz"};

/// Parameters of the grasp quality metrics.
struct QualityConfig {
  /// Coulomb friction coefficient μ (> 0).
  double friction{0.5};
  /// Number m of friction-pyramid edges per contact (≥ 3).
  int cone_edges{8};
  /// Torque scale ρ [m] (> 0): torques are divided by it. GraspIt uses the largest distance
  /// from the centre of mass to the object surface. There is no default; 0 is rejected.
  double torque_scale_m{0.0};
  /// Centre of mass c [m], in the frame of the contacts.
  Eigen::Vector3d center_of_mass_m{Eigen::Vector3d::Zero()};
  /// Which wrench coordinates span the task space (fx fy fz τx τy τz); at least one.
  std::array<bool, 6> wrench_dims{true, true, true, true, true, true};
  /// Compute the hull volume as well. ε alone needs only the hull near the origin, so turning
  /// this off makes CalcGraspQuality ~15–20× faster (5 contacts × 8 edges); GraspQuality::volume
  /// is then NaN.
  bool compute_volume{true};
  /// A grasp with ε below this is reported as not force closure (ε = 0): 1e-6 absorbs the
  /// roundoff of a wrench set that lies in a hyperplane through the origin.
  double force_closure_threshold{1e-6};
};

/// Checks every field of `config`.
/// @throws std::invalid_argument naming the field and the rule (non-finite or non-positive μ,
///         m < 3 or m > 1024, non-finite or non-positive ρ, non-finite centre of mass, no wrench
///         coordinate selected, negative or non-finite threshold).
void ValidateQualityConfig(const QualityConfig& config);

/// Checks each contact: finite position, finite unit normal, finite unit tangent perpendicular
/// to the normal (tolerance 1e-6 on the norms and on n·t1).
/// @throws std::invalid_argument naming the contact index and the field ("contact 2: normal
///         has norm 0.5, it must be a unit vector"); also when `contacts` is empty.
void ValidateContacts(std::span<const ContactPoint> contacts);

/// Result of a grasp quality evaluation.
struct GraspQuality {
  /// Ferrari–Canny ε: distance from the origin to the nearest facet of the grasp wrench space;
  /// 0 when the grasp is not force closure.
  double epsilon{0.0};
  /// Volume of the grasp wrench space (0 when it is not full-dimensional; NaN when
  /// QualityConfig::compute_volume is false).
  double volume{0.0};
  /// The origin is strictly inside the grasp wrench space with ε ≥ the threshold.
  bool force_closure{false};
  /// The convention the numbers are in: metric, wrench space, m, μ, ρ, selected coordinates.
  std::string convention;
};

/// Builds the edge wrenches of all contacts: a d × (contacts · m) matrix, d the number of
/// selected wrench coordinates, column i·m + k the wrench of edge k of contact i.
/// @throws std::invalid_argument as ValidateQualityConfig and ValidateContacts.
Eigen::MatrixXd CalcContactWrenches(std::span<const ContactPoint> contacts,
                                    const QualityConfig& config);

/// Returns the convention string for `config` (what GraspQuality::convention holds).
/// @throws std::invalid_argument as ValidateQualityConfig.
std::string DescribeQualityConvention(const QualityConfig& config);

/// The fast exact ε (and, when config.compute_volume, the volume): an expanding polytope seeded
/// by a full-dimensional simplex of edge wrenches, grown towards the origin until it contains
/// it, then growing only its facet nearest the origin by the support point of the wrench set in
/// that facet's normal direction, until the support value equals the facet distance (relative
/// tolerance 1e-12 of the largest wrench norm). Matches CalcGraspQualityQhull to ~1e-12. Every
/// support value bounds ε from above, so without the volume the run stops as soon as one is below
/// config.force_closure_threshold (ε is then reported as 0, as it would be anyway; see
/// internal::HullStats::stopped_below_floor). Should the polytope ever become numerically
/// inconsistent (not seen in testing) the result comes from the qhull reference instead
/// (internal::LastHullStats().used_fallback). Thread-safe (one workspace per thread, reused
/// between calls).
/// @note not real-time safe (the workspace grows on first use).
/// @throws std::invalid_argument as ValidateQualityConfig and ValidateContacts;
///         std::runtime_error only from a qhull fallback that fails.
GraspQuality CalcGraspQuality(std::span<const ContactPoint> contacts, const QualityConfig& config);

/// ε and force closure alone: what the planner's inner loop needs.
struct EpsilonResult {
  /// Ferrari–Canny ε as GraspQuality::epsilon (0 when not force closure).
  double epsilon{0.0};
  /// As GraspQuality::force_closure.
  bool force_closure{false};
};

/// CalcGraspQuality with config.compute_volume taken as false, without the convention string:
/// the same ε and force closure, and no heap allocation once the calling thread's workspace has
/// grown to the problem size (one warm-up call; a qhull fallback would allocate).
/// @note not real-time safe (the workspace grows on first use).
/// @throws std::invalid_argument as CalcGraspQuality; std::runtime_error only from a qhull
///         fallback that fails.
EpsilonResult CalcEpsilon(std::span<const ContactPoint> contacts, const QualityConfig& config);

/// The reference: the full convex hull of the edge wrenches by qhull (default options: merged
/// facets, Qx in 5-D and up), ε the smallest facet distance, the volume qhull's totvol. About
/// 200× slower than CalcGraspQuality (ε only) for 5 contacts × 8 edges; use it in tests.
/// @throws std::invalid_argument as CalcGraspQuality; std::runtime_error when qhull fails for a
///         reason other than a flat (not full-dimensional) wrench set.
GraspQuality CalcGraspQualityQhull(std::span<const ContactPoint> contacts,
                                   const QualityConfig& config);

/// ε, volume and facet count of the convex hull of a point set with respect to the origin.
struct HullQuality {
  /// Distance from the origin to the nearest facet; 0 when the origin is not strictly inside.
  double epsilon{0.0};
  /// d-dimensional volume (0 when the points are not full-dimensional; NaN when not computed).
  double volume{0.0};
  /// Number of facets (coplanar simplices merged into one facet; 0 when not computed).
  int num_facets{0};
  /// The origin is strictly inside the hull (by the relative tolerance 1e-12).
  bool origin_inside{false};
};

/// The hull primitive behind CalcGraspQuality: ε of the convex hull of the columns of `points`
/// (d × N, 1 ≤ d ≤ 6) w.r.t. the origin by the expanding polytope; when `full_hull`, also the
/// volume and the facet count (the whole hull is then built).
/// @throws std::invalid_argument when d is outside 1…6, N is 0, or a coordinate is not finite
///         (naming the column).
HullQuality CalcHullQuality(const Eigen::Ref<const Eigen::MatrixXd>& points, bool full_hull = true);

/// The same by qhull (ε from all facets, volume qhull's totvol, facets qhull's merged facets).
/// A 1-D point set is handled directly (qhull needs d ≥ 2).
/// @throws std::invalid_argument as CalcHullQuality; std::runtime_error when qhull fails for a
///         reason other than flat input.
HullQuality CalcHullQualityQhull(const Eigen::Ref<const Eigen::MatrixXd>& points);

namespace internal {

/// Counters of the last CalcHullQuality / CalcGraspQuality / CalcEpsilon call on this thread
/// (for tests and benchmarks).
struct HullStats {
  int insertions{0};       ///< points added to the polytope
  int facets_created{0};   ///< simplicial facets made
  int support_queries{0};  ///< support-function evaluations
  int seed_insertions{0};  ///< points added before the origin was inside (phase 1)
  int qr_planes{0};        ///< facet hyperplanes fitted by QR (the rest come from the pencil)
  /// ε only: a support value proved ε below the force-closure threshold (reported as 0), or the
  /// origin not strictly inside, before the polytope was done.
  bool stopped_below_floor{false};
  /// The expanding polytope hit a numerical inconsistency and the result came from qhull.
  bool used_fallback{false};
};

/// The counters of the last fast evaluation on the calling thread.
HullStats LastHullStats();

}  // namespace internal

}  // namespace vsg::planner
