#pragma once
/// @file
/// The simulated plant: a Simbody model of the hand (from model::Hand), the prescribed-motion
/// "arm" carrying the palm, the object (a free body from model::Object) and the table, with
/// compliant contact and Coulomb friction, joint drives with rotor inertia, friction and torque
/// limits, and joint torque sensors with noise. This header is Simbody-free (pimpl).
///
/// World frame W: z up, the table top is the plane z = table_height_m, gravity along −z.
///
/// Drive model (one per actuated coordinate k; rigid gear, numbers are DLR/HIT II estimates, see
/// ActuatorConfig):
///   (Gᵀ M(q) G + B) q̈ = Gᵀ (τ_joint − c(q, q̇)) with, on coordinate k,
///   τ_k = sat(τ_cmd,k) − b q̇_k − τ_c tanh(q̇_k / ω_c)                (drive torque),
///   τ_s,k = τ_k − B q̄̈_k                                               (torque sensor),
/// B the rotor inertia reflected through the gear (I_rotor·N², on the diagonal of the mass
/// matrix, which Simbody lacks: the plant solves the equations above itself), G the coupling of
/// mimic joints (q_joint = G q; exact, without a constraint), b and τ_c viscous and Coulomb
/// friction, sat() the URDF effort limit, q̄̈ the mean acceleration over the last control
/// period. The sensor measures what the drive transmits to the link (commanded torque minus
/// what the rotor inertia and the friction take) plus white noise: the setting of the paper's
/// eq. 11, where τ_m = K_τ τ_d + (I − K_τ) τ_s makes the link see τ_s = τ_d − (B q̈ +
/// friction)/K_τ, the apparent rotor inertia and friction scaled by 1/K_τ.
///
/// Contact: the plant's own force element, sim/contact_model.h — analytic sphere against
/// rounded cylinder, box or sphere, or against the object's triangle mesh (any other object,
/// capsules too); rounding spheres of the object's rim (cylinder), corners (box) or hull
/// vertices (mesh) and every hand sphere against the table plane; Hertz normal force with
/// Hunt–Crossley dissipation (the moduli and dissipation below, combined as Simbody does), and
/// Coulomb friction by an elasto-plastic bristle with Mindlin stiffness and a twist of the
/// Hertz patch: true stiction below the cone (no creep), Coulomb sliding on it. Objects slide,
/// tip and fall. Hand geometry is a set of spheres: the fingertip spheres plus spheres filling
/// each link collision shape (box, cylinder, sphere). Fingertips against other fingers'
/// spheres: frictionless Hertz.
///
/// Integration: explicit, error-controlled Runge–Kutta 3 (PlantConfig::integrator_accuracy),
/// the plant's own (Simbody's tableau and step control; sim/plant_internal.h, PlantStepper) on
/// a derivative formed from one inverse-dynamics pass: the hand's mobilizers are locked in
/// Simbody at zero acceleration, so Simbody solves only the object and returns the torques
/// that hold the joints, the right-hand side of the drive model above. The integrator is not
/// restarted at the 1 kHz ticks: the torque command is a discrete input the derivative reads
/// from the state, at the acceleration stage (a new command costs no force re-evaluation).
///
/// Lazy bristle states: most of the ≈ 170 frictional pairs of a DLR/HIT II hand (every link
/// sphere against the object and the table) never touch in a trial. A pair out of contact with
/// zero bristle stays at z = 0 exactly, so its states are left out until it comes near: at
/// every tick, before the step, each frictional pair without states whose surfaces are closer
/// than a margin (2 mm plus 3 ticks of the two bodies' fastest point speed) takes a free slot
/// of a pool (z = 0), and a pair farther than twice the margin whose bristle has relaxed below
/// 1e-12 m gives its slot back (z set to 0; sim/bristle_pool.h). A pool that runs out doubles
/// (the plant is rebuilt and the integrator restarted once). The error norm's weights on the
/// bristle states make it, and with it the step sizes, that of states held by every pair from
/// the start. A pair found touching without states in an evaluation is a miss (counted in
/// PlantStats; friction with z = 0 for it).
///
/// Each of these formulations replaced a slower reference that tests still compare it with
/// (sim/plant_reference.h); what each bought, measured, is in docs/sim-performance.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "model/hand.h"
#include "model/object.h"
#include "model/types.h"
#include "sim/arm_motion.h"

namespace vsg::sim {
namespace internal {
struct ReferenceOptions;  // sim/plant_reference.h
}  // namespace internal

/// Contact parameters. Moduli combine in series per Hertz pair (both 2e7 Pa give ≈ 7e6 Pa).
struct ContactConfig {
  double hand_modulus_Pa{2.0e7};      ///< fingertip pads and links
  double object_modulus_Pa{2.0e7};
  double table_modulus_Pa{2.0e8};
  /// The small rounding spheres an object stands on (its rim, corners or hull vertices). At
  /// 3.5e7 Pa a 40 g glue stick on its 16 rim points bounces at ≈ 1.15 krad/s, slow enough for
  /// 1 ms Runge–Kutta 3 steps without rejections, and a 0.3 kg box on 4 corners sinks ≈ 90 µm
  /// (PlantTest bounds it by 0.1 mm). How the value was chosen: docs/sim-performance.md.
  double support_modulus_Pa{3.5e7};
  double dissipation_s_per_m{2.0};  ///< Hunt–Crossley c, all materials
  /// kPlant bristle friction: tangential/normal Hertz–Mindlin stiffness ratio κ = 4G*/E*
  /// (0.82 for ν = 0.3), the damping time t_d (c_t = k_t·t_d; 0.2 ms keeps c_t/m below
  /// ≈ 1000 s⁻¹ for a 40 g object on its rim) and the relaxation time τ_r of the bristle onto
  /// the friction cone and of a released contact.
  double tangential_stiffness_ratio{0.82};
  double tangential_damping_time_s{2.0e-4};
  double friction_relaxation_time_s{1.0e-3};
  /// kPlant: the Hertz patch's resistance to spin about the normal (sim/contact_model.h:
  /// k_θ = 4/3 κ E* a³, τ_max = 3π/16 μ a f_n, Johnson 1985 § 7.5), scaled by this factor:
  /// 1 (the default) is the patch the normal law already assumes, 0 the point contacts of
  /// sessions 1–12 (a pinch is a hinge about the fingertips' line). For sensitivity studies.
  double patch_torsion_scale{1.0};
  /// Coulomb coefficients of friction, one per pair of materials (issue 16 asks for the
  /// sensitivity to "friction object–table and finger–object" separately). Each pair takes,
  /// in this order, its own field when > 0, else `friction` when > 0, else the object's own
  /// (model::Object::friction: a plan's `object.friction`, else the catalogue's 0.5 for
  /// built-ins and mesh files, "a typical fingertip-rubber-on-plastic value (an estimate)" —
  /// no project file or hand source gives the DLR/HIT II fingertip material, so all pairs
  /// default to that one previous coefficient, not to a measurement). See PairFriction.
  ///
  /// `friction`: every pair not set by its own field (the single coefficient of sessions
  /// 1–8; a physics file or stored sweep with `contact.friction` alone behaves as before).
  double friction{0.0};
  /// The hand (fingertips, finger links, palm) against the object. ≤ 0: see above.
  double finger_object_friction{0.0};
  /// The object (its rim, corner or support spheres; a sphere or mesh object itself) against
  /// the table. ≤ 0: see above.
  double object_table_friction{0.0};
  /// The hand's spheres against the table. ≤ 0: see above (the object's friction, as before
  /// the split: the pair existed with the single coefficient).
  double hand_table_friction{0.0};
  double edge_radius_m{1.0e-3};       ///< rounding of primitive edges and corners
  int cylinder_rim_points{16};        ///< table-contact spheres per cylinder end (≥ 3)
  /// Mesh objects: the table-contact spheres sit at the hull vertices extreme in this many
  /// evenly spread directions (repeats merged; ≥ 4). 128 gives a flat-bottomed can about as
  /// many points on its rim as half the directions (the lower hemisphere's), the order of the
  /// cylinder's 16 per end times two, and costs one plane test each per evaluation.
  int mesh_support_directions{128};
  /// Mesh objects that start tilted (a plan of an object's rest pose, planner/rest_pose.h:
  /// a bottle lying on its curved side touches the table within a narrow strip that few of
  /// the directions above find): also the vertices within this height of the lowest one at
  /// the start [m] (> 0, ≤ 0.01), the ones it rests and rocks on. Converged, not fitted: the
  /// YCB windex bottle alone at its rest for 1 s rolled 0.41 rad at 0.5 mm (the planner's
  /// support band), and ran the same trajectory to the last digit at 2, 5 and 10 mm (no vertex
  /// beyond 2 mm comes down to the table). An object starting upright (at most yawed) keeps
  /// exactly the directions' set.
  double mesh_rest_support_band_m{2.0e-3};
  bool link_contacts{true};           ///< finger link and palm shapes touch the object/table
  bool fingertip_table_contact{true}; ///< fingertip spheres touch the table
  /// Finger link and palm spheres touch the table too.
  bool link_table_contact{true};
  /// @throws std::invalid_argument naming the field and its rule.
  void Validate() const;
};

/// The friction coefficient in force for each pair of materials.
struct PairFrictions {
  double finger_object{0.0};  ///< hand (tips, links, palm) – object
  double object_table{0.0};   ///< object – table
  double hand_table{0.0};     ///< hand spheres – table
};
/// The coefficients `contact` gives with an object of friction `object_friction` (the
/// precedence of ContactConfig::friction). @throws std::invalid_argument when one is not
/// finite and > 0.
PairFrictions PairFriction(const ContactConfig& contact, double object_friction);

/// Simbody's CompliantContactSubsystem combines the two surfaces' coefficients of a pair by
/// μ = 2 μ₁ μ₂ / (μ₁ + μ₂) (Simbody 3.7, CompliantContactSubsystem.cpp, Hertz and elastic
/// foundation alike). The per-surface coefficients that make each pair's combination the
/// wanted one (ContactEngine::kSimbody): with x = 1/μ the rule is x₁ + x₂ = 2/μ₁₂, linear.
struct SurfaceFrictions {
  double hand{0.0};
  double object{0.0};   ///< the object surface the hand touches
  double support{0.0};  ///< the object's table-contact spheres (== object when it has none)
  double table{0.0};
};
/// `separate_support`: the object touches the table through its own support spheres
/// (cylinder, box: four surfaces, three pairs, one free choice: x_hand is put in the middle of
/// the interval that keeps every coefficient positive, which gives all four equal when the
/// pairs are) or with the same surface the hand touches (sphere, mesh: the unique solution).
/// @throws std::invalid_argument when no positive per-surface coefficients exist (e.g. a
/// sphere object with object–table friction far below both others), naming the three values.
SurfaceFrictions SimbodySurfaceFrictions(const PairFrictions& pairs, bool separate_support);

/// Drive parameters, the same for every actuated coordinate (numbers: DLR/HIT II estimates,
/// no public data sheet gives them). See the file comment for the model.
struct ActuatorConfig {
  /// B: a flat brushless motor rotor of ≈ 0.4 g·cm² through a 100:1 harmonic drive, reflected
  /// to the joint. [kg·m²] An estimate without a source: no public DLR/HIT II document found
  /// gives the motor's rotor inertia (searched for issue 16). The nearest published data are
  /// the DLR Hand II's (the hand the DLR/HIT II descends from, not the same drives): Harmonic
  /// Drive 100:1 in every joint plus a tooth belt of 1.2:1 (proximal) or 2:1 (medial), motors of
  /// 11–24 mN·m (DLR data sheet "Data sheet of DLR Hand II"). With the same rotor those ratios
  /// would give 5.8e-4–1.6e-3 kg·m², the wave generator's own inertia not included; the value is
  /// left as it is until a source for the DLR/HIT II's rotor exists.
  double rotor_inertia_kg_m2{4.0e-4};
  /// b, at the output. [N·m·s/rad]
  double viscous_friction_N_m_s_per_rad{0.01};
  /// τ_c, ≈ 5 % of the 0.6 N·m joint limit, typical of a small harmonic drive. [N·m]
  double coulomb_friction_N_m{0.03};
  /// ω_c of the tanh that smooths the Coulomb term (full τ_c above ≈ 2 ω_c; a smaller ω_c makes
  /// the drive stiff for the explicit integrator: rate τ_c / (ω_c B)). [rad/s]
  double coulomb_velocity_rad_per_s{0.1};
  /// σ of the white noise on each torque sensor reading (paper: < 0.01 N·m). [N·m]
  double torque_noise_N_m{0.005};
  /// Bandwidth of the ideal external-torque observer (a generalised-momentum observer with a
  /// perfect model is a first-order low-pass of the true external torque), the test reference
  /// PlantSample::tau_ext_estimate; the simulated hands without torque sensors run their
  /// driver's observer instead (sim/sim_hand.h). [rad/s]
  double observer_bandwidth_rad_per_s{100.0};
  /// @throws std::invalid_argument naming the field and its rule.
  void Validate() const;
};

/// Plant parameters.
struct PlantConfig {
  ContactConfig contact;
  ActuatorConfig actuator;
  /// Penalty stops at the URDF limits: the finger's mechanical stops. 500 N·m/rad (was 20): a
  /// stop is rigid next to the executor's 0.05 rad fault margin past a limit
  /// (executor::SafetyConfig), and the 20 N·m/rad stop let the drive alone (1.15 N·m effort)
  /// push a joint 0.058 rad past it and a 25 N approach collision carry the DLR/HIT II's middle
  /// abduction further: the executor latched fault_joint_limit on its first update (the mesh
  /// benchmark's controller_fault trials, issue 15). At 500 N·m/rad the full drive torque
  /// sits 2.3 mrad past the stop; the stop mode on the reflected rotor inertia (4e-4 kg·m²),
  /// √(500 / 4e-4) ≈ 1.1 krad/s, keeps h·ω ≈ 1.1 at the 1 ms step, inside Runge–Kutta 3's
  /// stability bound on the imaginary axis (√3), so the step need not shrink at a stop.
  /// tests/sim/joint_stop_test.cc.
  double joint_limit_stiffness_N_m_per_rad{500.0};
  double joint_limit_dissipation{1.0};        ///< Simbody MobilityLinearStop dissipation
  double control_period_s{1.0e-3};            ///< torques are held for one period
  double integrator_accuracy{3.0e-3};         ///< relative accuracy of the integrator
  /// A control period that needs more integrator steps than this ends the run
  /// (StepStatus::kStalled) instead of grinding on: a step size collapsing towards the
  /// stepper's 1e-12 s floor would otherwise take up to 1e9 steps for one 1 ms tick. 1000 steps
  /// (a 1 µs mean step) is 1000× a normal tick (1 step per tick, see "Speed") and, at the
  /// ≈ 0.1–0.3 ms of CPU a step costs with a mesh object, 0.1–0.3 s for one tick. ≥ 1.
  /// Simbody's integrators get it as their internal step limit.
  long max_steps_per_tick{1000};
  /// Initial size of the bristle pool [pairs] (see the file comment, "Lazy bristle states";
  /// ≥ 1; it doubles, with one integrator restart, when it runs out).
  int bristle_pool_pairs{48};
  double gravity_m_per_s2{model::kStandardGravity_m_per_s2};
  double table_height_m{0.0};
  std::uint64_t noise_seed{1};                ///< torque-sensor noise stream
  /// Tests and the bench only: the reference formulations the plant is checked and timed
  /// against (sim/plant_reference.h; set with internal::WithReference). Null, the default: the
  /// product's formulation.
  std::shared_ptr<const internal::ReferenceOptions> reference;
  /// @throws std::invalid_argument naming the field and its rule (also of `reference`).
  void Validate() const;
};

/// Initial conditions.
struct PlantInitialState {
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};  ///< palm pose (orientation kept)
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< object pose
  model::HandVector q;  ///< actuated coordinates; empty = the midpoint of the limits
};

/// One sensor sample, taken at the end of the last tick.
struct PlantSample {
  double t_s{0.0};
  model::HandVector q;              ///< actuated joint positions (link side) [rad]
  model::HandVector qd;             ///< actuated joint velocities [rad/s]
  model::HandVector tau_sensor;     ///< τ_s + noise [N·m]
  model::HandVector tau_ext_estimate;  ///< ideal-observer external torque + noise [N·m]
  model::HandVector tau_applied;    ///< saturated drive torque in force [N·m]
};

/// Contact forces at the end of the last tick.
struct ContactSummary {
  /// Per finger (model order): magnitude of the total force the object exerts on the finger's
  /// bodies [N], and the normal part of it summed over contacts [N].
  std::vector<double> finger_force_N;
  std::vector<double> finger_normal_force_N;
  /// Per finger: the total force the object exerts on the finger's bodies, in W [N] (its norm
  /// is finger_force_N), and the contact point of that force in W [m]: the mean of the
  /// finger's contact points weighted by their force magnitudes (zero without a contact).
  std::vector<Eigen::Vector3d> finger_force_W_N;
  std::vector<Eigen::Vector3d> finger_contact_point_W_m;
  double palm_force_N{0.0};          ///< object on the palm
  double object_table_force_N{0.0};  ///< normal force table → object
  double hand_table_force_N{0.0};    ///< normal force table → hand
  int num_contacts{0};
};

/// Result of advancing the plant.
enum class [[nodiscard]] StepStatus {
  kOk,
  kDiverged,  ///< the integrator failed or the state stopped being finite (last_error())
  /// One control period took more than PlantConfig::max_steps_per_tick integrator steps: the
  /// plant stops there (as after a divergence; last_error() gives the count and the time).
  kStalled,
};

/// Integrator counters.
struct PlantStats {
  long steps{0};
  long realizations{0};
  long error_test_failures{0};
  long convergence_failures{0};
  long restarts{0};
  int bristle_states{0};        ///< continuous bristle states in the Simbody state (4 per slot: z, θ)
  int bristle_pool_growths{0};  ///< times the lazy pool grew (each a plant rebuild and restart)
  long bristle_assignments{0};  ///< slots handed to pairs coming within reach
  int bristle_peak_pairs{0};    ///< most slots held at once
  long bristle_misses{0};       ///< evaluations with a touching frictional pair holding no slot
};

/// The plant. Not copyable; one per trial; not thread safe (one thread per plant).
class Plant {
 public:
  /// Builds the Simbody system. The hand and object are copied.
  /// @throws std::invalid_argument for an invalid config, a q of the wrong size or non-finite
  ///         or outside the limits, a non-finite pose, or an object whose mass is not positive.
  Plant(const model::Hand& hand, const model::Object& object, const PlantConfig& config,
        const PlantInitialState& initial);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  const model::Hand& hand() const;
  const PlantConfig& config() const;
  double time_s() const;

  /// Sets the drive torque command, held from now on (saturated at the URDF effort limits).
  /// Precondition: size hand().num_coordinates(). Non-finite entries are rejected (false).
  bool SetTorqueCommand(const Eigen::Ref<const model::HandVector>& tau_N_m);

  /// Advances one control period, then samples the sensors.
  StepStatus Step();
  /// Advances `duration_s` in control periods (rounded to whole periods), torques held.
  StepStatus AdvanceBy(double duration_s);

  /// The latest sample (sensor noise drawn once per tick).
  const PlantSample& sample() const;
  /// Contact forces at the latest tick.
  const ContactSummary& contacts() const;

  /// Queues an arm move of the palm origin to p_WH (see ArmTrajectory::AppendMove); returns its
  /// end time. Restarts the integrator once.
  /// @throws std::invalid_argument for a non-finite target or non-positive duration.
  double MoveArm(const Eigen::Vector3d& p_target_WH_m, double duration_s);
  /// True while a queued arm move is still running.
  bool arm_moving() const;

  /// Applies a constant force f_W [N] (world axes) at point p_L of `link` (model index, link
  /// frame), until cleared or replaced. Several links may carry forces at once.
  /// @throws std::invalid_argument for an unknown link or non-finite input.
  void SetExternalForce(int link, const Eigen::Vector3d& p_L_m, const Eigen::Vector3d& f_W_N);
  /// Applies a constant force f_W [N] (world axes) at the object's mass centre, until replaced
  /// (a zero force removes it) or cleared: the disturbance of a held object.
  /// @throws std::invalid_argument for non-finite input.
  void SetObjectForce(const Eigen::Vector3d& f_W_N);
  /// Removes every external force (on the hand and on the object).
  void ClearExternalForces();

  /// Palm pose in W (the prescribed arm).
  Eigen::Isometry3d X_WH() const;
  /// Object pose, spatial velocity (angular; linear of the object origin) in W.
  Eigen::Isometry3d X_WO() const;
  Eigen::Vector3d w_WO() const;
  Eigen::Vector3d v_WO() const;
  /// Pose of a model link in W (from Simbody).
  Eigen::Isometry3d X_WL(int link) const;
  /// All joint values (model joint order, fixed joints 0), from Simbody.
  std::vector<double> joint_positions() const;
  /// Drive output angles (actuated coordinates; the gear is rigid, so these are the link q).
  model::HandVector drive_positions() const;
  /// Gravity expressed in the palm frame H.
  Eigen::Vector3d g_H() const;

  /// Simbody's fingertip sphere centre of finger f in H and its 3×n_f Jacobian with respect to
  /// the finger's actuated coordinates (coupled joints folded in), at configuration q; computed
  /// on a scratch copy of the state (the simulation is not disturbed).
  /// @throws std::invalid_argument for a wrong size or finger index.
  void CalcFingertipKinematics(const Eigen::Ref<const model::HandVector>& q, int finger,
                               Eigen::Vector3d* p_HS, model::FingerJacobian* J_S) const;

  /// An independent copy of this plant's run: the Simbody state (time, q, u, bristle states, the
  /// torque command, external forces), the arm's queued moves, the bristle slots, the sensor
  /// noise stream, the latest sample and the counters. The copy's integrator starts from that
  /// state (one restart in its stats; this plant is not changed; kPlantRungeKutta3 carries the
  /// step size over, so the copy continues as the original would; Simbody's integrators start
  /// afresh), so two forks of one plant given the same inputs run bit for bit alike — what
  /// RunTrialPair relies on.
  /// @note not real-time safe (builds a Simbody system)
  [[nodiscard]] std::unique_ptr<Plant> Fork() const;
  /// Smallest gap between a contact surface of the hand and the object at the latest tick [m]
  /// (negative when they overlap); NaN with ContactEngine::kSimbody (no pair list to measure).
  double CalcHandObjectGap() const;
  /// The hand part nearest the object at the latest tick: its gap (as CalcHandObjectGap: the
  /// smallest over the part's spheres; negative when they overlap) and a name such as
  /// "index fingertip", "thumb link" or "palm". Gap NaN and the name empty with
  /// ContactEngine::kSimbody.
  struct NearestHandPart {
    double gap_m{0.0};
    std::string part;
  };
  NearestHandPart CalcNearestHandPart() const;

  /// How CalcStateDerivative forms the accelerations.
  enum class Derivative {
    kSimbodyForwardDynamics,  ///< Simbody's realize(Stage::Acceleration)
    kInverseDynamics,         ///< IntegratorKind::kPlantRungeKutta3's (needs the locked hand)
  };
  /// ẏ = (q̇, u̇, ż) of the Simbody state at the latest tick (Simbody's y order: q, u, z), on a
  /// copy of the state. For tests that check one formulation against the other.
  /// @throws std::invalid_argument for kInverseDynamics without the locked hand.
  Eigen::VectorXd CalcStateDerivative(Derivative how) const;

  /// Total mechanical energy (link and rotor kinetic, gravity, springs, Hertz contact) [J].
  double CalcEnergy() const;
  PlantStats stats() const;
  /// Why the plant diverged (the integrator's message), empty while healthy.
  const std::string& last_error() const;
  /// Number of contact surfaces (hand spheres, object, table).
  int num_contact_surfaces() const;

 private:
  struct Impl;
  explicit Plant(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsg::sim
