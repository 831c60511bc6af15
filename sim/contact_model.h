#pragma once
/// @file
/// Internal to vsgrasp::sim (includes Simbody; not installed): the plant's own contact force
/// element for analytic objects. Every candidate pair is a sphere (a hand sphere or a rounding
/// sphere of an object's rim or corner) against a primitive (the object's rounded cylinder, box
/// or sphere, another hand sphere, or the table plane); the pairs are fixed when the plant is
/// built and grouped by their two bodies (GroupPairs), so an evaluation is a loop over the groups
/// with one bounding-sphere reject per group and per pair, no broad phase, no allocation.
///
/// Normal law (Hertz with Hunt–Crossley dissipation, as Simbody's HertzCircular):
///   f_n = 4/3 · E* · √R · d^{3/2} · (1 + 3/2 · c · ḋ),  f_n ≥ 0,
/// E* = (E₁^{−2/3} + E₂^{−2/3})^{−3/2}, c = the dissipations weighted like Simbody's, d the
/// penetration, R the effective radius of the pair (sim/contact_trackers.h).
///
/// Friction (an elasto-plastic "bristle" model, true stiction, no creep): each frictional pair
/// carries a tangential displacement state z (3 continuous states, World axes). With v_t the
/// tangential slip velocity of the sphere relative to the primitive,
///   trial force  f* = −k_t z_t − c_t v_t,   k_t = κ · 2 E* √(R d)   (Mindlin, κ = 4G*/E*),
///                                           c_t = k_t · t_d,
///   friction     f_t = f* when |f*| ≤ μ f_n, else μ f_n f*/|f*|   (Coulomb cone),
///   ż = v_t − max(0, |z_t| − μ f_n/k_t)·ẑ_t / τ_r − (z·n) n / τ_r   in contact,
///   ż = −z / τ_r                                                       out of contact.
/// Below the cone the contact sticks (a spring of Mindlin stiffness); at the cone it slides with
/// the Coulomb force and z relaxes onto the cone with time constant τ_r. Forces are continuous
/// in the state, and the stiffest rates are √(k/m) and 1/τ_r, so an explicit integrator can take
/// steps near the 1 ms control period (a velocity-regularised Coulomb law with transition
/// velocity v_t has rate μ f_n / (m v_t), ≈ 10⁴–10⁵ s⁻¹ for a fingertip, and needs an implicit
/// integrator).
/// Torsion (a soft-finger contact): the Hertz patch of radius a = √(R d) also resists spin about
/// the normal. A fourth state θ (rad) per frictional pair is the twist of the patch, with ω_n the
/// relative spin rate about n,
///   trial torque τ* = −k_θ θ − k_θ t_d ω_n,   k_θ = 16/3 · G* a³ = 4/3 · κ E* a³
///                                            (Lubkin's elastic twist of a Hertz contact,
///                                            G* = κ E*/4 as for k_t above),
///   torque       τ = τ* when |τ*| ≤ τ_max = 3π/16 · μ a f_n, else τ_max · sign(τ*)
///                (full slip under the Hertz pressure p ∝ √(1 − r²/a²): the friction
///                μ p(r) at lever r integrated over the patch; K. L. Johnson, Contact
///                Mechanics, 1985, § 7.5),
///   θ̇ = ω_n − max(0, |θ| − τ_max/k_θ)·sign(θ) / τ_r in contact,  θ̇ = −θ / τ_r out of contact.
/// It adds no parameter: a, μ, E*, κ, t_d and τ_r are the normal and tangential laws' own. A mesh
/// pair's touches add in parallel (k_θ ∝ Σ a_i³, τ_max ∝ Σ a_i f_n,i) about the resultant's
/// normal. Without it two fingertips pinching a rod are a hinge about their line: any offset of
/// the centre of mass from that line turns the rod however hard it is squeezed, which a real
/// pad's patch resists (1–2 mN·m for a ≈ 10 mm fingertip at 2 N).
/// Hand–hand pairs (fingertips against other fingers) are frictionless and carry no state.

#include <SimTKsimbody.h>

#include <vector>

#include "sim/mesh_proximity.h"

namespace vsg::sim::internal {

/// Continuous states per frictional pair: the tangential bristle z (3, World axes, m) and the
/// patch's twist θ (rad).
inline constexpr int kBristleStates = 4;

/// Effective modulus of two Hertz materials, combined as Simbody's HertzCircular does.
double CombinedModulus(double E1_Pa, double E2_Pa);

/// Shape of the second member of a pair (the first is always a sphere).
/// kMesh: the object's closed triangle mesh (MeshProximity::FindContacts). The sphere touches
/// the mesh at each local minimum of its centre's distance within r1 (one on a flat or convex
/// part, one per wall in a concave corner: a single nearest point would jump between the walls
/// and the force with it): depth = r1 − distance (r1 + distance when the centre is inside), the
/// normal along the centre's offset from that point (continuous in the sphere's position, also
/// across edges and vertices), and the Hertz radius r1, the sphere against a locally flat face
/// (the mesh carries no curvature; on a convex part the real patch is smaller and stiffer).
/// The touches' normal forces act at their own points; the pair keeps one bristle (below) on
/// the plane normal to their resultant, with the cone μ Σ f_n.
enum class PairShape { kSphere, kRoundedCylinder, kRoundedBox, kTablePlane, kMesh };

/// One candidate pair. Body 1 carries the sphere (centre p1_B, radius r1), body 2 the primitive
/// (its frame = body frame; for kTablePlane body 2 is Ground and the plane is z = height).
struct ContactPair {
  SimTK::MobilizedBodyIndex body1, body2;
  SimTK::Vec3 p1_B{0.0};
  double r1{0.0};
  PairShape shape{PairShape::kSphere};
  SimTK::Vec3 p2_B{0.0};     ///< kSphere: centre of sphere 2 in body 2
  double r2{0.0};            ///< kSphere: radius; kRoundedCylinder: radius R
  double half_height{0.0};   ///< kRoundedCylinder
  SimTK::Vec3 half_lengths{0.0};  ///< kRoundedBox
  double edge_radius{0.0};   ///< kRoundedCylinder, kRoundedBox
  double plane_height{0.0};  ///< kTablePlane
  double bound{0.0};         ///< bounding radius of the primitive about its frame origin
  double modulus_Pa{0.0};    ///< E*, combined
  double dissipation_s_per_m{0.0};
  double mu{0.0};            ///< ≤ 0: frictionless, no state
  /// First of the kBristleStates states (z then θ); −1 when frictionless or, for a frictional pair
  /// with lazily allocated states (sim/bristle_pool.h), while it holds no slot of the pool.
  int z_offset{-1};
  int tag{0};                ///< caller's bookkeeping (who touches whom)
  const MeshProximity* mesh{nullptr};  ///< kMesh: the object's mesh (outlives the pair)
  /// kMesh: the last exact query, a bound for the next one. The distance to a surface is
  /// 1-Lipschitz, so at a point p the distance is at least mesh_last_m − |p − mesh_last_P|: when
  /// that exceeds r1 the pair is apart without a query. A pure cache (the result never depends
  /// on it); mutable because the contact element's evaluation is const.
  mutable SimTK::Vec3 mesh_last_P{0.0};
  mutable double mesh_last_m{-1.0};
};

/// Friction parameters shared by all pairs.
struct FrictionParams {
  double stiffness_ratio{0.82};  ///< κ
  double damping_time_s{1.0e-3};  ///< t_d
  double relaxation_time_s{1.0e-3};  ///< τ_r
  double torsion_scale{1.0};  ///< factor on k_θ and τ_max (1: the patch; 0: point contacts)
};

/// What one pair does at one state.
struct PairResult {
  bool active{false};
  SimTK::Vec3 p_G{0.0};   ///< contact point (World)
  SimTK::Vec3 n_G{0.0};   ///< unit normal from the primitive towards the sphere
  SimTK::Vec3 F1_G{0.0};  ///< total force on body 1 at p_G (on body 2: the opposite)
  double normal_N{0.0};
  double potential_J{0.0};
};

/// Per-evaluation results, kept in the State's cache (Stage::Dynamics).
struct ContactCache {
  std::vector<PairResult> pairs;
  std::vector<double> zdot;
  /// Frictional pairs found touching without bristle states in this evaluation (their friction
  /// is computed with z = 0). The lazy pool's margin makes this 0; a non-zero count is a gating
  /// miss the plant reports (PlantStats::bristle_misses).
  int misses{0};
};

/// The pairs that share their two bodies and the kind of primitive, with bounding spheres: one
/// around every body-1 sphere of the group (centre in body 1, radius reaching the far side of
/// each sphere), and one around every body-2 member (kSphere: its spheres; a primitive: its
/// bound about the body origin; kTablePlane: none). A group whose bounds do not overlap is
/// skipped at once.
struct PairGroup {
  SimTK::MobilizedBodyIndex body1, body2;
  PairShape shape{PairShape::kSphere};
  SimTK::Vec3 c1_B{0.0};
  double r1{0.0};
  SimTK::Vec3 c2_B{0.0};
  double r2{0.0};
  double plane_height{0.0};  ///< kTablePlane
  std::vector<int> pairs;    ///< indices into the pair list
};

/// Groups `pairs` (every pair in exactly one group; kTablePlane pairs group by plane height).
std::vector<PairGroup> GroupPairs(const std::vector<ContactPair>& pairs);

/// X_GB: the body poses, an array indexed by MobilizedBodyIndex.
/// A lower bound of the separation of the group's bounding spheres (≤ every member pair's
/// PairGap; negative when they overlap) [m].
double GroupGap(const SimTK::Transform* X_GB, const PairGroup& g);
/// The separation of a pair's surfaces (negative: penetration) where it is below the distance
/// of the sphere from the primitive's bounding sphere, and that distance (a lower bound of the
/// separation) beyond it [m].
double PairGap(const SimTK::Transform* X_GB, const ContactPair& c);

/// Computes every pair from the body poses X_GB and spatial velocities V_GB (World, arrays
/// indexed by MobilizedBodyIndex), adds the forces into F_G (one SpatialVec per mobilized body,
/// about the body origin, World axes) and fills cache (results and the bristle state derivatives, zero
/// for states no pair holds), reading z (the bristle states, 3 per frictional pair holding a
/// slot; cache.zdot must have z's size). Precondition: groups == GroupPairs(pairs).
void EvalContacts(const SimTK::Transform* X_GB, const SimTK::SpatialVec* V_GB,
                  const std::vector<ContactPair>& pairs, const std::vector<PairGroup>& groups,
                  const FrictionParams& friction, const double* z, SimTK::SpatialVec* F_G,
                  ContactCache& cache);

}  // namespace vsg::sim::internal
