#pragma once
/// @file
/// Internal to vsgrasp::sim (includes Simbody; compiled as C++17 without NDEBUG, see
/// sim/CMakeLists.txt): the Simbody elements of the plant (the prescribed arm, the drive and
/// coupled-joint subsystem, the plant's own integrator, joint forces, the plant's contact force
/// element, a linear coupler constraint) and the conversions between Eigen and Simbody. Built
/// into a system by sim/plant_builder.h, run by Plant::Impl (sim/plant_impl.h); implemented in
/// sim/plant.cc (helpers), sim/plant_drives.cc and sim/plant_stepper.cc.

#include <SimTKsimbody.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/arm_motion.h"
#include "sim/contact_model.h"
#include "sim/plant.h"
#include "sim/plant_reference.h"

namespace vsg::sim::internal {

using SimTK::ContactCliqueId;
using SimTK::ContactGeometry;
using SimTK::ContactMaterial;
using SimTK::ContactSurface;
using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::MobilizerQIndex;
using SimTK::Real;
using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Transform;
using SimTK::Vec3;
using SimTK::Vector;

inline Vec3 ToVec3(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d ToEigen(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }
/// Re-orthonormalises.
Rotation ToRotation(const Eigen::Matrix3d& R);
Eigen::Matrix3d ToEigen(const Rotation& R);
inline Transform ToTransform(const Eigen::Isometry3d& X) {
  return Transform(ToRotation(X.linear()), ToVec3(X.translation()));
}
Eigen::Isometry3d ToIsometry(const Transform& X);
bool AllFinite(const Vector& v);
/// @throws std::invalid_argument with `what`.
[[noreturn]] void Bad(const std::string& what);

/// Simbody keeps the bodies' poses X_GB and spatial velocities V_GB of a State each in one array
/// indexed by MobilizedBodyIndex. These return the start of that array in s (Stage::Position,
/// Stage::Velocity), checked by the address of the last body's entry, or nullptr when it is not
/// laid out so (callers then use the per-body getters). One lookup instead of one per body: each
/// getter costs a subsystem and a cache-entry downcast in this Simbody build.
const Transform* BodyTransforms(const SimTK::SimbodyMatterSubsystem& matter, const State& s);
const SpatialVec* BodyVelocities(const SimTK::SimbodyMatterSubsystem& matter, const State& s);
/// True when BodyTransforms and BodyVelocities give every body's entry (checked body by body).
bool BodyArraysContiguous(const SimTK::SimbodyMatterSubsystem& matter, const State& s);
/// The contiguous SpatialVec elements of v, or nullptr.
inline SpatialVec* ContiguousData(SimTK::Vector_<SpatialVec>& v) {
  return v.size() > 0 && v.hasContiguousData()
             ? reinterpret_cast<SpatialVec*>(v.updContiguousScalarData())
             : nullptr;
}

/// Arm: prescribed translation of the palm along an ArmTrajectory.
class ArmMotionImpl : public SimTK::Motion::Custom::Implementation {
 public:
  explicit ArmMotionImpl(const ArmTrajectory* arm) : arm_(arm) {}
  Implementation* clone() const override { return new ArmMotionImpl(*this); }
  SimTK::Motion::Level getLevel(const State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const State& s, int nq, Real* q) const override;
  void calcPrescribedPositionDot(const State& s, int nq, Real* qd) const override;
  void calcPrescribedPositionDotDot(const State& s, int nq, Real* qdd) const override;

 private:
  const ArmTrajectory* arm_;
};

// ---------------------------------------------------------------------------------------------
// Drives (rigid, with reflected rotor inertia) and the coupled-joint projection.
//
// Simbody has no joint armature. The hand's equations of motion with rotor inertia B (one
// diagonal entry per actuated coordinate) and the coupling q_joint = G q_a (mimic joints follow
// their lead, eq. of the model) are
//   (Gᵀ M G + B) q̈_a = Gᵀ (τ − c(q, q̇) − M_fp a_palm),
// while Simbody's forward dynamics solves M q̈₀ = τ₀ − c − M_fp a_palm for the unconstrained
// joints, τ₀ every joint force but the drives (stops, wires, contact, gravity). Hence
// Gᵀ M q̈₀ + τ_drive is the right-hand side and the exact accelerations are
//   q̈_joint = G (GᵀMG + B)⁻¹ (Gᵀ M q̈₀ + τ_drive),
// one small dense solve per group of coupled joints (a finger; the prescribed palm decouples
// the fingers). The blocks of M are assembled from the bodies' mass properties, poses and
// hinge columns (no multiplyByM). This subsystem is realised after the matter subsystem and
// replaces the hand's udot with it. The drive torques enter only here, so the torque command
// invalidates Stage::Acceleration and a new command at a tick re-uses the forces already
// computed for the sample. Runge–Kutta methods preserve linear invariants, so
// q_follower − m q_lead stays at its initial value up to round-off: the coupling is exact
// without a constraint.
// A Simbody constraint (kLinearConstraint, kCoordinateCoupler) adds forces in the null space of
// Gᵀ, so the same formula holds with it. kElasticWire gives each mimic joint its own column
// (no rotor inertia), coupled by the wire spring.
// Locked hand (ReferenceOptions::prescribe_hand_accelerations, kProjected and kElasticWire):
// Simbody's forward dynamics of the hand is thrown away, so every hand mobilizer is locked at zero
// acceleration (MobilizedBody::lock, Motion::Acceleration: q and u stay free states). Simbody then
// solves only the object and returns, for the locked joints, the prescribed-motion forces of
// its equations M u̇ + τ_p = f (SimbodyMatterSubsystem: "M udot + tau = f"), with q̈_hand = 0
//   τ_p = τ₀ − c − M_fp a_palm              (its inverse dynamics),
// so Gᵀ M q̈₀ = Gᵀ τ_p: the same right-hand side, without the articulated-body factorisation
// of the hand (a composite-inertia shift per body instead).
struct JointBlock {
  std::vector<MobilizedBodyIndex> mob;  // one mobility each
  std::vector<int> column;              // column of G per mobility
  std::vector<double> g;                // the G entry per mobility
  std::vector<double> armature;         // B per column
};


/// The drive and coupled-joint subsystem: holds the torque command (a discrete variable that
/// invalidates Stage::Acceleration only, so a new command at a tick costs no force
/// re-evaluation), the bristle states z of the plant's contact element and its cache, and
/// replaces the hand's udot with the projected accelerations (the drive torques enter there,
/// as the right-hand side Gᵀ τ_drive).
class HandGuts : public SimTK::Subsystem::Guts {
 public:
  HandGuts(const SimTK::SimbodyMatterSubsystem* matter, ActuatorConfig a,
           std::vector<MobilizedBodyIndex> lead, std::vector<double> effort,
           std::vector<JointBlock> blocks, int num_bristle_states);
  HandGuts* cloneImpl() const override { return new HandGuts(*this); }

  int n() const { return static_cast<int>(lead_.size()); }

  int realizeSubsystemTopologyImpl(State& s) const override;
  int realizeSubsystemAccelerationImpl(const State& s) const override;
  /// The hand's mobilizers are locked at zero acceleration (see above): the right-hand side
  /// comes from Simbody's prescribed-motion forces instead of its accelerations.
  void set_hand_locked(bool v) { hand_locked_ = v; }
  bool hand_locked() const { return hand_locked_; }

  const Vector& Command(const State& s) const {
    return SimTK::Value<Vector>::downcast(getDiscreteVariable(s, tau_));
  }
  Vector& UpdCommand(State& s) const {
    return SimTK::Value<Vector>::updDowncast(updDiscreteVariable(s, tau_));
  }
  double Saturated(const State& s, int k) const { return Saturate(Command(s)[k], k); }
  double Saturate(double command, int k) const {
    return std::clamp(command, -effort_[k], effort_[k]);
  }
  /// Once the first evaluation has indexed the state (indexed()): the Q and U index of
  /// coordinate k's lead mobilizer, for reading the state's contiguous q and u.
  bool indexed() const { return indexed_; }
  int lead_q(int k) const { return lead_q_[k]; }
  int lead_u(int k) const { return lead_u_[k]; }
  const MobilizedBody& Lead(int k) const { return matter_->getMobilizedBody(lead_[k]); }
  double LinkQ(const State& s, int k) const { return Lead(k).getOneQ(s, 0); }
  double LinkU(const State& s, int k) const { return Lead(k).getOneU(s, 0); }
  /// Drive torque on the link side of the gear before the rotor inertia: τ_m − b q̇ − τ_c(q̇).
  double DriveTorque(double command, double w, int k) const {
    return std::clamp(command, -effort_[k], effort_[k]) - a_.viscous_friction_N_m_s_per_rad * w -
           a_.coulomb_friction_N_m * std::tanh(w / a_.coulomb_velocity_rad_per_s);
  }
  double DriveTorque(const State& s, int k) const {
    return DriveTorque(Command(s)[k], LinkU(s, k), k);
  }
  /// The joint torque sensor: what the drive transmits to the link, τ_m − friction − B q̈, with
  /// q̈ the mean link acceleration over the last control period (the sensor averages over its
  /// sampling period; this also spares a derivative evaluation per tick).
  double SensorTorque(const State& s, int k, double mean_qdd) const {
    return DriveTorque(s, k) - a_.rotor_inertia_kg_m2 * mean_qdd;
  }
  const MobilizedBodyIndex& lead(int k) const { return lead_[k]; }

  const Vector& Z(const State& s) const {
    static const Vector kEmpty;
    return num_z_ > 0 ? getZ(s) : kEmpty;
  }
  /// Precondition: num_z() > 0. Invalidates Stage::Dynamics of s.
  Vector& UpdZ(State& s) const { return updZ(s); }
  int num_z() const { return num_z_; }
  const ContactCache& Cache(const State& s) const {
    return SimTK::Value<ContactCache>::downcast(getCacheEntry(s, cache_));
  }
  ContactCache& UpdCache(const State& s) const {
    return SimTK::Value<ContactCache>::updDowncast(updCacheEntry(s, cache_));
  }
  bool has_contact_model() const { return has_contact_model_; }
  void set_has_contact_model(bool v) { has_contact_model_ = v; }

  /// The projected accelerations of the hand's coordinates, written to udot (and qdotdot when
  /// not null; both indexed by UIndex, the other entries untouched). With tau_p, the right-hand
  /// side is Gᵀ (tau_sign · tau_p) + the drive torques, tau_p indexed by UIndex (the locked
  /// hand's prescribed-motion forces, or minus the residual of an inverse dynamics with the
  /// hand's udot = 0); without, Gᵀ M udot₀ + the drive torques with udot₀ read from udot
  /// (Simbody's forward dynamics of the free hand). s at Stage::Position or later (the command
  /// and the link speeds are read from it).
  void Project(const State& s, const double* tau_p, double tau_sign, double* udot,
               double* qdotdot) const;

 private:
  void ProjectAccelerations(const State& s) const;
  void AssembleMassBlocks(const State& s) const;
  void IndexState(const State& s) const;

  const SimTK::SimbodyMatterSubsystem* matter_;
  ActuatorConfig a_;
  std::vector<MobilizedBodyIndex> lead_;  // mobilizer of each actuated coordinate
  std::vector<double> effort_;
  std::vector<JointBlock> blocks_;
  std::vector<int> drive_block_, drive_row_;  // where coordinate k's lead sits in the blocks
  int num_z_{0};
  bool has_contact_model_{false};
  bool hand_locked_{false};
  SimTK::DiscreteVariableIndex tau_;
  SimTK::ZIndex z_;
  SimTK::CacheEntryIndex cache_;
  // Scratch, sized once (no allocation per evaluation).
  mutable bool indexed_{false};
  mutable std::vector<std::vector<int>> u_;  // UIndex per block entry
  mutable std::vector<int> lead_u_;          // UIndex of each coordinate's lead
  mutable std::vector<int> lead_q_;          // QIndex of each coordinate's lead
  // The blocks of M are assembled from the bodies (M_rc = Σ_b S_rᵀ Φ_b S_c over the bodies b
  // outboard of both joints r and c, S the velocity of b's mass centre per unit u): per body,
  // its mass properties and the block rows whose joints move it.
  struct BodyTerm {
    MobilizedBodyIndex body;
    double mass{0.0};
    Vec3 com_B{0.0};
    SimTK::Mat33 I_cm_B{0.0};
    double I[9]{};  // I_cm_B row-major, and com_B, as plain doubles for the per-evaluation loop
    double c[3]{};
    std::vector<std::pair<int, int>> rows;  // (block, row)
  };
  mutable std::vector<BodyTerm> terms_;
  // Per block row: its H column (Simbody's H_PB_G) in its own body frame, constant for the
  // Pin and Slider joints of the hand, and the term of its body.
  mutable std::vector<std::vector<SpatialVec>> h_B_;
  mutable std::vector<std::vector<int>> row_term_;
  mutable std::vector<std::vector<SpatialVec>> h_;  // H column of each block row, in G
  mutable std::vector<std::vector<Vec3>> p_joint_;  // origin of each block row's body, in G
  mutable std::vector<const Transform*> X_term_;     // body pose of each term
  mutable std::vector<Vec3> w_, v_;                 // per row of one body term
  mutable std::vector<Eigen::MatrixXd> m_, a_mat_;
  mutable std::vector<Eigen::VectorXd> rhs_, sol_, qdd0_;
  mutable Vector motion_forces_;  // τ_p in u-space (locked hand)
  mutable bool contiguous_{false};  // BodyArraysContiguous, checked at IndexState
};

class HandSubsystem : public SimTK::Subsystem {
 public:
  HandSubsystem(SimTK::MultibodySystem& system, HandGuts* guts) {
    adoptSubsystemGuts(guts);
    system.adoptSubsystem(*this);
  }
  const HandGuts& guts() const { return static_cast<const HandGuts&>(getSubsystemGuts()); }
  HandGuts& upd_guts() { return static_cast<HandGuts&>(updSubsystemGuts()); }
};

/// Thrown when one control period needs more integrator steps than allowed
/// (PlantConfig::max_steps_per_tick).
class StepLimitReached : public std::runtime_error {
 public:
  StepLimitReached(double t_s, long max_steps)
      : std::runtime_error("integrator stalled: more than " + std::to_string(max_steps) +
                           " steps in one control period at t = " + std::to_string(t_s) + " s") {}
};

/// The plant's own integrator (IntegratorKind::kPlantRungeKutta3): Kutta's third-order
/// Runge–Kutta method (the tableau of Simbody's RungeKutta3Integrator, with its embedded
/// second-order midpoint estimate for step control and local extrapolation) over the
/// contiguous state y = (q, u, z), on a derivative that never realizes Stage::Acceleration.
///
/// Why: with the hand locked (HandGuts::hand_locked) the only free body Simbody's forward
/// dynamics solves is the object, yet its articulated-body pass runs over every body of the
/// hand; it and the integrator's own vector arithmetic were about 40 % of an evaluation. Here
/// each evaluation realizes Stage::Dynamics (kinematics and forces, the arm prescribed) and
/// forms the accelerations from one inverse-dynamics pass instead:
///   r = M u̇* + c − f   (SimbodyMatterSubsystem::calcResidualForceIgnoringConstraints, O(n))
/// with u̇* = 0 for the hand, the arm's prescribed acceleration for the palm and 0 for the
/// object. The hand and the object hang from Ground in separate subtrees, so M is block
/// diagonal between them and
///   u̇_object = −M_oo⁻¹ r_object   (M_oo: the object's spatial inertia about its origin in G,
///                                  the free mobilizer's u being (ω, v) in G),
///   τ_p = −r_hand                  (what Simbody's locked hand reports as its motion forces),
/// which HandGuts::Project turns into the hand's accelerations. q̇ is Simbody's (realized at
/// Stage::Velocity), ż the contact element's. tests/sim/plant_stepper_test.cc checks this
/// derivative against Simbody's realize(Acceleration) and the trajectories against Simbody's
/// RungeKutta3Integrator.
///
/// Step control: the error estimate |y₁ − y₁^(2)| is measured per part as an RMS — q with unit
/// weights, u and z scaled by their weights or 1/|value| when that is smaller (frozen at the
/// step start) — and the largest of the three is compared with the accuracy; a step is
/// accepted when it is within it. The next step is 0.9 h (accuracy/error)^(1/3), grown only
/// by 1.2× or more (at most 5×), shrunk to at most 0.9 h (at least 0.1 h) on a rejection, and
/// stretched to the end of the interval when within 5 % of it. The step size is carried across
/// intervals (and into a fork). The derivative at the end of a step is the next step's first
/// stage (first same as last): 3 evaluations per accepted step. The free body's quaternion is
/// normalised after each step.
class PlantStepper {
 public:
  PlantStepper(const SimTK::MultibodySystem& system, const SimTK::SimbodyMatterSubsystem& matter,
               const HandGuts& hand, const ArmTrajectory& arm, MobilizedBodyIndex palm,
               MobilizedBodyIndex object, double accuracy);

  /// Takes s (realized to Stage::Instance or later) as the current state; step_hint_s > 0 is the
  /// first step to try.
  void Initialize(const State& s, double step_hint_s);
  const State& state() const { return s_; }
  /// The current state, for changing discrete inputs (command, external forces) or z between
  /// steps: the next StepTo re-reads y and re-evaluates the derivative when the change
  /// invalidated Stage::Dynamics, and otherwise re-forms only the hand's accelerations (a new
  /// command enters there).
  State& upd_state() { return s_; }
  /// The derivative at the current state is re-evaluated in full before the next step (the
  /// arm's trajectory or the system changed).
  void Invalidate() { f0_valid_ = false; }
  /// Advances to t_end_s (> time) in at most max_steps accepted steps. @throws StepLimitReached
  /// past max_steps; std::runtime_error when the step size collapses or the state stops being
  /// finite.
  void StepTo(double t_end_s, long max_steps);
  double step_size_s() const { return h_; }
  void set_step_size_s(double h) { h_ = h; }
  long steps() const { return steps_; }
  long evaluations() const { return evaluations_; }
  long error_test_failures() const { return failures_; }

  /// ẏ = (q̇, u̇, ż) at s, into ydot (size nq + nu + nz). s is realized through Stage::Dynamics
  /// by this call (its q and u as they are: nothing is prescribed).
  void CalcDerivatives(const State& s, double* ydot) const;

 private:
  // Sets s_ to (t, y), prescribes the arm, realizes Stage::Dynamics and writes ẏ.
  void Evaluate(double t, const double* y, double* ydot);
  double ErrorNorm() const;
  // Keeps the residual of the evaluation at the current state (for re-forming the hand's
  // accelerations under a new command).
  void SaveResidual();

  const SimTK::MultibodySystem* system_;
  const SimTK::SimbodyMatterSubsystem* matter_;
  const HandGuts* hand_;
  const ArmTrajectory* arm_;
  MobilizedBodyIndex palm_, object_;
  double accuracy_;
  State s_;
  int nq_{0}, nu_{0}, nz_{0}, ny_{0};
  int palm_u_{0}, object_u_{0}, object_q_{0};
  // The object's mass properties in its body frame: mass, mass centre, inertia about the origin.
  double mass_{0.0};
  Eigen::Vector3d com_B_{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d I_o_B_{Eigen::Matrix3d::Zero()};
  double h_{1e-3};  // the next step to try [s]
  bool f0_valid_{false};
  long steps_{0}, evaluations_{0}, failures_{0};
  // Scratch, sized at Initialize (no allocation per step).
  std::vector<double> y0_, f0_, f1_, f2_, y_, err_, u_scale_, z_scale_, residual0_;
  mutable Vector known_udot_, residual_;
};

/// The elastic coupling wire of a mimic joint (CouplingModel::kElasticWire).
struct Wire {
  MobilizedBodyIndex lead, follower;
  double multiplier{1.0}, offset{0.0};
};
/// A joint-limit stop, the law of Simbody's MobilityLinearStop (f = −k x (1 + d q̇), never
/// pulling), evaluated in one loop with the wires (one force element instead of one each).
struct Stop {
  MobilizedBodyIndex body;
  double lower, upper;
};

/// Joint forces: the elastic coupling wires and the joint-limit stops (the drive torques are
/// applied by HandGuts' projection).
class JointForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  JointForceImpl(const SimTK::SimbodyMatterSubsystem* matter, std::vector<Wire> wires,
                 double k_wire, double d_wire, std::vector<Stop> stops, double k_stop,
                 double d_stop)
      : matter_(matter),
        wires_(std::move(wires)),
        k_(k_wire),
        d_(d_wire),
        stops_(std::move(stops)),
        k_stop_(k_stop),
        d_stop_(d_stop) {}
  void calcForce(const State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 Vector& mobility) const override;
  Real calcPotentialEnergy(const State& s) const override;

 private:
  void IndexState(const State& s) const;

  const SimTK::SimbodyMatterSubsystem* matter_;
  std::vector<Wire> wires_;
  double k_, d_;
  std::vector<Stop> stops_;
  double k_stop_, d_stop_;
  // Q/U index of each wire's lead and follower and of each stop (single-mobility joints).
  mutable bool indexed_{false};
  mutable std::vector<int> wire_lead_, wire_follower_, stop_index_;
};

/// The plant's contact element (sim/contact_model.h); results go to the hand subsystem's cache.
/// It also applies gravity (−z, g_m_per_s2) to every body, with the poses it reads anyway (one
/// body loop per evaluation instead of Simbody's Force::Gravity).
class ContactForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  ContactForceImpl(const SimTK::SimbodyMatterSubsystem* matter, const HandSubsystem* hand,
                   std::vector<ContactPair> pairs, FrictionParams friction, double g_m_per_s2);
  void calcForce(const State& s, SimTK::Vector_<SpatialVec>& F_G, SimTK::Vector_<Vec3>&,
                 Vector&) const override;
  Real calcPotentialEnergy(const State& s) const override;
  const std::vector<ContactPair>& pairs() const { return pairs_; }
  /// The lazy bristle pool re-assigns the pairs' z_offset between ticks.
  std::vector<ContactPair>& upd_pairs() { return pairs_; }
  const std::vector<PairGroup>& groups() const { return groups_; }
  /// Evaluations so far with a touching frictional pair holding no states.
  long misses() const { return misses_; }

 private:
  const SimTK::SimbodyMatterSubsystem* matter_;
  const HandSubsystem* hand_;
  std::vector<ContactPair> pairs_;
  FrictionParams friction_;
  std::vector<PairGroup> groups_;
  void IndexMasses(const State& s) const;

  mutable std::vector<Transform> X_;  // per-body copies when the arrays are not contiguous
  mutable std::vector<SpatialVec> V_;
  mutable bool contiguous_{false};    // BodyArraysContiguous, checked at IndexMasses
  mutable long misses_{0};
  double g_;
  mutable std::vector<double> mass_;  // per MobilizedBodyIndex (Ground 0)
  mutable std::vector<Vec3> com_B_;
};

/// θ_follower = m θ_lead + offset as a holonomic constraint written directly on the two q's.
class LinearCouplerImpl : public SimTK::Constraint::Custom::Implementation {
 public:
  LinearCouplerImpl(SimTK::SimbodyMatterSubsystem& matter, const MobilizedBody& lead,
                    const MobilizedBody& follower, double multiplier, double offset);
  Implementation* clone() const override { return new LinearCouplerImpl(*this); }
  void calcPositionErrors(const State& s,
                          const SimTK::Array_<Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& q,
                          SimTK::Array_<Real>& err) const override;
  void calcPositionDotErrors(const State& s,
                             const SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qd,
                             SimTK::Array_<Real>& err) const override;
  void calcPositionDotDotErrors(const State& s,
                                const SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qdd,
                                SimTK::Array_<Real>& err) const override;
  void addInPositionConstraintForces(const State& s, const SimTK::Array_<Real>& lambda,
                                     SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qf)
      const override;

 private:
  double m_, o_;
  SimTK::ConstrainedMobilizerIndex lead_, follower_;
};

/// Spheres that fill a URDF collision shape (the hand's contact geometry is all spheres).
std::vector<std::pair<Vec3, double>> SpheresForShape(const model::CollisionShape& c);

enum class SurfaceKind { kFingertip, kFingerLink, kPalm, kObject, kObjectSupport, kTable };
inline bool IsObject(SurfaceKind k) {
  return k == SurfaceKind::kObject || k == SurfaceKind::kObjectSupport;
}
inline bool IsHand(SurfaceKind k) {
  return k == SurfaceKind::kFingertip || k == SurfaceKind::kFingerLink || k == SurfaceKind::kPalm;
}

}  // namespace vsg::sim::internal
