#pragma once
/// @file
/// Internal to vsgrasp::sim (includes Simbody; compiled as C++17 without NDEBUG, see
/// sim/CMakeLists.txt): building the plant's Simbody system from a model::Hand, a
/// model::Object and a PlantConfig (sim/plant_builder.cc). The builder's product is a PlantSystem
/// (what the running plant reads: the system, its subsystems and elements, the maps from model
/// links, joints and contact surfaces to Simbody's bodies), the empty bristle pool sized for it
/// and the initial state; Plant::Impl (sim/plant_internal.h) keeps the run.

#include <SimTKsimbody.h>

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "sim/bristle_pool.h"
#include "sim/plant_internal.h"

namespace vsg::sim::internal {

/// Who a contact pair's bodies are (the plant's contact element): the kind and finger of body
/// 1, the kind of body 2.
struct PairRole {
  SurfaceKind kind1;
  int finger1;
  SurfaceKind kind2;
};

/// The built Simbody system and what the running plant reads of it. Not copyable or movable
/// (the subsystems refer to the system); built by PlantBuilder only.
struct PlantSystem {
  PlantSystem() = default;
  PlantSystem(const PlantSystem&) = delete;
  PlantSystem& operator=(const PlantSystem&) = delete;

  /// Sets the joints of s to the actuated coordinates q (mimic joints from their lead) at rest.
  void SetJointQs(const model::Hand& hand, State& s,
                  const Eigen::Ref<const model::HandVector>& q) const;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  std::unique_ptr<HandSubsystem> drives;
  SimTK::Force::DiscreteForces external{forces, matter};

  // Simbody bodies: index 0 is the palm; link_body[l] maps a model link to one of them.
  std::vector<MobilizedBody> bodies;
  std::vector<int> link_body;
  std::vector<Transform> X_BL;
  std::vector<int> joint_body;  // body a movable joint mobilises, -1 for fixed joints
  MobilizedBody object_body;
  Eigen::Matrix3d R_WH{Eigen::Matrix3d::Identity()};  // the palm's fixed orientation

  /// ContactEngine::kPlant in force for this object: the plant's element (contact_force, owned
  /// by the force subsystem) over `pairs`; else Simbody's contact, surfaces by ContactSurfaceIndex
  /// in surface_role.
  bool plant_contact{false};
  ContactForceImpl* contact_force{nullptr};
  /// Mesh objects (and capsules) with the plant contact: the mesh's nearest-point structure,
  /// shared by every plant of the same mesh (the pairs point into it).
  std::shared_ptr<const MeshProximity> mesh_proximity;
  std::vector<ContactPair> pairs;
  std::vector<PairRole> pair_roles;
  std::vector<std::pair<SurfaceKind, int>> surface_role;  // by ContactSurfaceIndex

  /// The integrator to run (kAuto resolved; the hand is locked when HandGuts::hand_locked()).
  IntegratorKind integrator{IntegratorKind::kPlantRungeKutta3};
};

/// What PlantBuilder::Build produces.
struct BuiltPlant {
  std::unique_ptr<PlantSystem> system;
  /// The lazy bristle pool over the system's frictional pairs, no slot handed out yet (the
  /// default no-pool without lazy states or with Simbody's contact).
  BristlePool pool;
  /// The initial state: joints at q, at rest, the object at X_WO, the palm where the arm puts
  /// it at t = 0 (its q and u prescribed, realized through Stage::Position).
  State state;
};

/// Builds the plant's Simbody system in stages (sim/plant_builder.cc): the bodies (fixed joints
/// merged, mass properties, mobilizers, joint stops), the coupling of mimic joints, the object,
/// the table and the contact (the plant's element or Simbody's surfaces), the drives and the
/// joint forces, the initial state, the integrator choice.
class PlantBuilder {
 public:
  /// Checks the inputs (cfg.Validate(), the pair frictions, the object's mass properties, the
  /// poses). arm: the plant's arm trajectory, which the palm's prescribed motion reads (it must
  /// outlive the system).
  /// @throws std::invalid_argument for an invalid config, object or pose.
  PlantBuilder(const model::Hand& hand, const model::Object& object, const PlantConfig& cfg,
               const PlantInitialState& init, const ArmTrajectory* arm);

  /// Builds the system with a bristle pool of pool_slots slots (clamped to [1, the frictional
  /// pairs]; lazy states only). Call once.
  /// @throws std::invalid_argument for an initial q of the wrong size, non-finite or outside
  ///         the limits, or an object primitive smaller than twice the edge radius.
  BuiltPlant Build(int pool_slots);

 private:
  model::HandVector InitialQ() const;
  void MapBodies();
  void AddBodies();
  void AddCoupling();
  void AddObjectAndTable();
  void AddHandSurfaces();
  void AddSurface(int body, const Transform& X_BS, const ContactGeometry& geo,
                  const ContactMaterial& mat, SurfaceKind kind, int finger,
                  const std::vector<ContactCliqueId>& cliques, double thickness = 1.0);
  void AddPlantContactPairs();
  std::vector<JointBlock> JointBlocks() const;
  void AddDrivesAndForces(int pool_slots);
  State InitialState(const model::HandVector& q0);
  void ChooseIntegrator();

  const model::Hand& hand_;
  const model::Object& object_;
  const PlantConfig& cfg_;
  const ReferenceOptions& ref_;
  const PlantInitialState& init_;
  const ArmTrajectory* arm_;
  /// The friction coefficient of each pair (PairFriction) and, for Simbody's contact, of each
  /// surface (SimbodySurfaceFrictions).
  PairFrictions mu_;
  SurfaceFrictions surface_mu_;

  std::unique_ptr<PlantSystem> sys_;
  // Between the stages.
  std::vector<int> topo_;         // movable and fixed joints, parents first
  std::vector<int> body_finger_;  // finger owning each body, -1 for the palm
  std::vector<Stop> stops_;
  std::vector<Wire> wires_;
  std::vector<std::vector<std::pair<SurfaceKind, int>>> pending_roles_;  // by body index
  std::vector<ContactCliqueId> finger_cliques_;
  ContactCliqueId links_clique_, table_exclusion_clique_, no_table_clique_;
  bool lazy_{false};
  int pool_slots_{0};
  int num_frictional_{0};
  int num_z_{0};
};

}  // namespace vsg::sim::internal
