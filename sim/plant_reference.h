#pragma once
/// @file
/// Internal to vsgrasp::sim (Simbody-free, C++17; not installed): the plant's reference
/// formulations. Each speed-up of the plant replaced a formulation that is slower but plainly
/// right (a Simbody constraint for the coupled joints, Simbody's integrators, Simbody's
/// contact, a state per friction pair from the start, the hand's forward dynamics, a restart at
/// every tick); the old one is kept here so that tests can pin the product's formulation to it
/// and the bench can time both (docs/sim-performance.md). A product run never sets these: the
/// CLI, the analysis and the hardware emulator use PlantConfig alone.
///
/// Set them on a PlantConfig with SetReference; a Plant built from that config, and every
/// trial run with it (TrialConfig::plant), uses them.

#include <memory>
#include <string_view>

#include "model/enum_names.h"
#include "sim/plant.h"

namespace vsg::sim::internal {

/// How a mimic joint follows its actuated joint (θ = m·q + offset).
enum class CouplingModel {
  kCoordinateCoupler,  ///< Simbody Constraint::CoordinateCoupler (exact, slowest)
  kLinearConstraint,   ///< a hand-written linear holonomic constraint (exact)
  kElasticWire,        ///< a stiff spring–damper between the two joints (the steel wire)
  /// The equations of motion projected onto the actuated coordinates (sim/plant.h, "Drive
  /// model"): exact, no constraint, no stiff spring; the fastest and the product's.
  kProjected,
};
/// The names of CouplingModel in messages and bench labels (model/enum_names.h).
inline constexpr auto kCouplingModelNames = model::MakeEnumTable<CouplingModel>({
    {CouplingModel::kCoordinateCoupler, "coordinate_coupler"},
    {CouplingModel::kLinearConstraint, "linear_constraint"},
    {CouplingModel::kElasticWire, "elastic_wire"},
    {CouplingModel::kProjected, "projected"},
});

/// Returns "coordinate_coupler", "linear_constraint", "elastic_wire" or "projected".
std::string_view ToString(CouplingModel model);

/// Contact geometry choice for the object.
enum class ObjectContactModel {
  kAuto,  ///< the object as it is: analytic primitives, its triangle mesh otherwise
  /// Always the refined triangle mesh with Simbody's elastic foundation (Simbody's contact,
  /// whatever ContactEngine says).
  kMesh,
};

/// Who computes contact forces.
enum class ContactEngine {
  /// The plant's own element with bristle friction (sim/contact_model.h), every object; the
  /// product's.
  kPlant,
  /// Simbody's CompliantContactSubsystem: HertzCircular with custom trackers for sphere–finite
  /// cylinder and sphere–rounded box, elastic foundation for meshes (and capsules), friction
  /// regularised with transition_velocity_m_per_s (creep; stiff, so CPodes).
  kSimbody,
};

/// Integrator. kAuto: kPlantRungeKutta3 with ContactEngine::kPlant and the locked hand
/// (prescribe_hand_accelerations), Simbody's kRungeKutta3 with ContactEngine::kPlant otherwise,
/// kCPodes with Simbody's contact. kPlantRungeKutta3 is the plant's own integrator: the same
/// Runge–Kutta 3 tableau and step control as Simbody's, on a derivative formed from Simbody's
/// kinematics, forces and inverse dynamics without its forward dynamics (sim/plant_internal.h,
/// PlantStepper); it needs the locked hand.
enum class IntegratorKind {
  kAuto,
  kRungeKuttaMerson,
  kRungeKutta3,
  kSemiExplicitEuler2,
  kCPodes,
  kPlantRungeKutta3,
};

/// The reference switches and the parameters only they read. The defaults are the product's
/// formulation (what a PlantConfig without reference options gives).
struct ReferenceOptions {
  CouplingModel coupling{CouplingModel::kProjected};
  double wire_stiffness_N_m_per_rad{200.0};  ///< kElasticWire
  double wire_damping_N_m_s_per_rad{0.02};   ///< kElasticWire
  IntegratorKind integrator{IntegratorKind::kAuto};
  ContactEngine engine{ContactEngine::kPlant};
  ObjectContactModel object_model{ObjectContactModel::kAuto};
  /// Simbody's contact: friction transition (creep) velocity; no true stiction, creep ≈
  /// vt·(f_t / μ f_n). [m/s]
  double transition_velocity_m_per_s{1.0e-3};
  /// Simbody's contact with a mesh: refine until every edge is shorter [m].
  double mesh_cell_m{1.5e-3};
  /// Simbody's contact with a mesh: elastic-foundation layer thickness [m].
  double mesh_thickness_m{5.0e-3};
  /// Restart the integrator at every tick (slow; checks that not restarting is exact).
  bool restart_integrator_each_tick{false};
  /// ContactEngine::kPlant: frictional pairs take their bristle states from a pool when they
  /// come within reach (sim/plant.h, "Lazy bristle states"); false gives every frictional pair
  /// its own states from the start (the reference of tests/sim/speed_guard_test.cc).
  bool lazy_bristle_states{true};
  /// CouplingModel::kProjected and kElasticWire: lock the hand's mobilizers at zero
  /// acceleration in Simbody and form the projection's right-hand side from Simbody's
  /// prescribed-motion forces; false takes it from Simbody's forward dynamics of the unlocked
  /// hand (the reference of tests/sim/speed_guard_test.cc). The same equations.
  bool prescribe_hand_accelerations{true};
  /// @throws std::invalid_argument naming the field and its rule.
  void Validate() const;
};

/// The reference options cfg carries, or the defaults (the product's formulation).
const ReferenceOptions& Reference(const PlantConfig& cfg);
/// cfg with a copy of `options` as its reference options.
PlantConfig WithReference(PlantConfig cfg, const ReferenceOptions& options);

}  // namespace vsg::sim::internal
