// Building the plant's Simbody system. Compiled as C++17 without NDEBUG (see sim/CMakeLists.txt).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/disjoint_sets.h"
#include "sim/contact_trackers.h"
#include "sim/mesh_proximity.h"
#include "sim/mesh_refine.h"
#include "sim/plant_internal.h"

namespace vsg::sim {
namespace internal {

// Spheres that fill a URDF collision shape (the hand's contact geometry is all spheres).
std::vector<std::pair<Vec3, double>> SpheresForShape(const model::CollisionShape& c) {
  std::vector<std::pair<Vec3, double>> out;
  const Transform X_LG = ToTransform(c.X_LG);
  auto along = [](double length, double r) {
    // Centres from −(L/2 − r) to +(L/2 − r), at most r apart.
    std::vector<double> xs;
    const double span = std::max(0.0, length - 2.0 * r);
    const int count = span <= 0.0 ? 1 : static_cast<int>(std::ceil(span / r)) + 1;
    for (int i = 0; i < count; ++i) {
      xs.push_back(count == 1 ? 0.0 : -0.5 * span + span * i / (count - 1));
    }
    return xs;
  };
  switch (c.kind) {
    case model::CollisionShape::Kind::kSphere:
      out.emplace_back(X_LG.p(), c.radius_m);
      break;
    case model::CollisionShape::Kind::kCylinder:
      for (double z : along(c.length_m, c.radius_m)) {
        out.emplace_back(X_LG * Vec3(0, 0, z), c.radius_m);
      }
      break;
    case model::CollisionShape::Kind::kBox: {
      const Eigen::Vector3d s = c.box_size_m;
      int thin = 0;
      for (int i = 1; i < 3; ++i)
        if (s[i] < s[thin]) thin = i;
      const double r = 0.5 * s[thin];
      const int a1 = (thin + 1) % 3, a2 = (thin + 2) % 3;
      // Palm-sized boxes: spheres touching each other (2r apart) keep the count low.
      auto grid = [&](double length) {
        std::vector<double> xs;
        const double span = std::max(0.0, length - 2.0 * r);
        const int count = span <= 0.0 ? 1 : static_cast<int>(std::ceil(span / (2.0 * r))) + 1;
        for (int i = 0; i < count; ++i) {
          xs.push_back(count == 1 ? 0.0 : -0.5 * span + span * i / (count - 1));
        }
        return xs;
      };
      for (double u : grid(s[a1])) {
        for (double v : grid(s[a2])) {
          Vec3 p(0);
          p[a1] = u;
          p[a2] = v;
          out.emplace_back(X_LG * p, r);
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace internal

using namespace internal;  // NOLINT: the Simbody names of plant_internal.h

void Plant::Impl::InitializeIntegrator(const State& s) {
  if (stepper) {
    stepper->Initialize(s, cfg.control_period_s);
  } else {
    integ->initialize(s);
  }
}

std::unique_ptr<internal::PlantStepper> Plant::Impl::MakeStepper() const {
  if (!drives->guts().hand_locked()) {
    Bad("PlantConfig.integrator kPlantRungeKutta3 (and its inverse-dynamics derivative) needs "
        "the locked hand: prescribe_hand_accelerations with coupling projected or "
        "elastic_wire");
  }
  return std::make_unique<internal::PlantStepper>(
      system, matter, drives->guts(), arm, bodies[0].getMobilizedBodyIndex(),
      object_body.getMobilizedBodyIndex(), cfg.integrator_accuracy);
}

Plant::Impl::Impl(const model::Hand& h, const model::Object& o, const PlantConfig& c,
                  const PlantInitialState& init, int pool)
    : hand(h), object(o), cfg(c), arm(init.X_WH.translation()), rng(c.noise_seed) {
  pool_pairs = pool;
  initial = init;
  cfg.Validate();
  mu = PairFriction(cfg.contact, object.friction);
  RequirePositive(object.mass.mass_kg, "object mass_kg");
  if (!object.mass.p_OCm_m.allFinite() || !object.mass.I_Cm_kg_m2.allFinite()) {
    Bad("object '" + object.name + "': mass properties must be finite");
  }
  if (!init.X_WH.matrix().allFinite() || !init.X_WO.matrix().allFinite()) {
    Bad("plant initial state: X_WH and X_WO must be finite");
  }
  R_WH = init.X_WH.linear();
  Build(init);
}

void Plant::Impl::Build(const PlantInitialState& init) {
  const int n = hand.num_coordinates();
  model::HandVector q0 = init.q;
  if (q0.size() == 0) {
    q0.resize(n);
    for (int k = 0; k < n; ++k) {
      const double lo = hand.lower_limits()[k], hi = hand.upper_limits()[k];
      q0[k] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
    }
  }
  if (q0.size() != n) {
    Bad("plant initial state: q has " + std::to_string(q0.size()) + " entries, the hand has " +
        std::to_string(n) + " coordinates");
  }
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(q0[k]) || q0[k] < hand.lower_limits()[k] - 1e-9 ||
        q0[k] > hand.upper_limits()[k] + 1e-9) {
      Bad("plant initial state: q[" + std::to_string(k) + "] (joint '" +
          hand.coordinate_joint(k).name + "') = " + std::to_string(q0[k]) +
          " is not finite or outside the joint limits");
    }
  }

  // 1. Which Simbody body carries each link: fixed joints merge the child into the parent.
  const auto& links = hand.links();
  const auto& joints = hand.joints();
  const int num_links = static_cast<int>(links.size());
  std::vector<int> topo;  // joints, parents first
  {
    std::vector<bool> placed(num_links, false), done(joints.size(), false);
    for (int l = 0; l < num_links; ++l) placed[l] = links[l].parent_joint < 0;
    for (bool progress = true; progress;) {
      progress = false;
      for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
        if (done[j] || !placed[joints[j].parent_link]) continue;
        topo.push_back(j);
        done[j] = placed[joints[j].child_link] = true;
        progress = true;
      }
    }
  }
  link_body.assign(num_links, -1);
  X_BL.assign(num_links, Transform());
  joint_body.assign(joints.size(), -1);
  int root = 0;
  for (int l = 0; l < num_links; ++l)
    if (links[l].parent_joint < 0) root = l;
  link_body[root] = 0;
  int num_bodies = 1;
  std::vector<int> body_link{root};  // representative link (its frame is the body frame)
  for (int j : topo) {
    const model::Joint& joint = joints[j];
    if (joint.type == model::JointType::kFixed) {
      link_body[joint.child_link] = link_body[joint.parent_link];
      X_BL[joint.child_link] = X_BL[joint.parent_link] * ToTransform(joint.X_PJ);
    } else {
      link_body[joint.child_link] = num_bodies++;
      body_link.push_back(joint.child_link);
      joint_body[j] = link_body[joint.child_link];
    }
  }
  body_finger.assign(num_bodies, -1);
  for (int f = 0; f < hand.num_fingers(); ++f) {
    for (int j : hand.fingers()[f].chain) {
      const int b = link_body[joints[j].child_link];
      if (b > 0) body_finger[b] = f;
    }
  }

  // 2. Mass properties per body (merged links), about the body origin.
  std::vector<double> mass(num_bodies, 0.0);
  std::vector<Vec3> first_moment(num_bodies, Vec3(0));
  std::vector<SimTK::Mat33> inertia(num_bodies, SimTK::Mat33(0));
  for (int l = 0; l < num_links; ++l) {
    const model::Link& link = links[l];
    if (!(link.mass_kg > 0.0)) continue;
    const int b = link_body[l];
    const Rotation& R = X_BL[l].R();
    const Vec3 c = X_BL[l] * ToVec3(link.p_LCm);
    SimTK::Mat33 I_L;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) I_L(i, k) = link.I_Cm_L(i, k);
    const SimTK::Mat33 I_B = R * I_L * ~R;
    const double m = link.mass_kg;
    const SimTK::Mat33 shift = m * ((~c * c) * SimTK::Mat33(1) - c * ~c);
    mass[b] += m;
    first_moment[b] += m * c;
    inertia[b] += I_B + shift;
  }

  // 3. Bodies and mobilizers. The palm follows the arm (prescribed translation, fixed
  //    orientation R_WH); each revolute joint is a Pin about its URDF axis, each prismatic joint
  //    a Slider along it.
  bodies.resize(num_bodies);
  std::vector<Stop> stops;
  auto make_body = [&](int b) {
    double m = mass[b];
    Vec3 com(0);
    SimTK::Mat33 I = inertia[b];
    if (!(m > 1e-6)) {
      // A massless link between two joint axes (URDF allows it, Simbody's articulated inertia
      // does not): 0.1 g with the inertia of a 5 mm sphere at the body origin.
      m = 1e-4;
      I = SimTK::Mat33(1) * (0.4 * 1e-4 * 0.005 * 0.005);
    } else {
      com = first_moment[b] / m;
    }
    // Symmetrise against round-off before Simbody checks the inertia.
    const SimTK::Mat33 Is = 0.5 * (I + ~I);
    return SimTK::Body::Rigid(SimTK::MassProperties(
        m, com, SimTK::Inertia(SimTK::SymMat33(Is(0, 0), Is(1, 0), Is(1, 1), Is(2, 0), Is(2, 1),
                                               Is(2, 2)))));
  };
  {
    // Translation: X_GB = (I, q) · X_MB with X_BM = (R_WHᵀ, 0), so q is p_WH in W.
    SimTK::MobilizedBody::Translation palm(matter.Ground(), Transform(), make_body(0),
                                           Transform(ToRotation(R_WH.transpose())));
    SimTK::Motion::Custom(palm, new ArmMotionImpl(&arm));
    bodies[0] = palm;
  }
  for (int j : topo) {
    const model::Joint& joint = joints[j];
    if (joint.type == model::JointType::kFixed) continue;
    const int b = joint_body[j];
    const int pb = link_body[joint.parent_link];
    const Transform X_PJ = X_BL[joint.parent_link] * ToTransform(joint.X_PJ);
    const bool slider = joint.type == model::JointType::kPrismatic;
    Rotation R_JA;
    if (slider) {
      R_JA.setRotationFromOneAxis(SimTK::UnitVec3(ToVec3(joint.axis)), SimTK::XAxis);
    } else {
      R_JA.setRotationFromOneAxis(SimTK::UnitVec3(ToVec3(joint.axis)), SimTK::ZAxis);
    }
    const Transform X_PF(X_PJ.R() * R_JA, X_PJ.p());
    const Transform X_BM(R_JA, Vec3(0));
    if (slider) {
      bodies[b] = SimTK::MobilizedBody::Slider(bodies[pb], X_PF, make_body(b), X_BM);
    } else {
      bodies[b] = SimTK::MobilizedBody::Pin(bodies[pb], X_PF, make_body(b), X_BM);
    }
    if (joint.type != model::JointType::kContinuous) {
      stops.push_back({bodies[b].getMobilizedBodyIndex(), joint.lower, joint.upper});
    }
  }

  // 4. Coupling of mimic joints.
  std::vector<Wire> wires;
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    const model::Joint& joint = joints[j];
    if (!joint.is_mimic || joint.type == model::JointType::kFixed) continue;
    const int lead_joint = hand.FindJoint(hand.coordinate_joint(joint.coordinate).name).value();
    const MobilizedBody& lead = bodies[joint_body[lead_joint]];
    const MobilizedBody& fol = bodies[joint_body[j]];
    switch (cfg.coupling) {
      case CouplingModel::kCoordinateCoupler: {
        Vector coef(3);
        coef[0] = -joint.mimic_multiplier;
        coef[1] = 1.0;
        coef[2] = -joint.mimic_offset;
        SimTK::Array_<MobilizedBodyIndex> mb{lead.getMobilizedBodyIndex(),
                                             fol.getMobilizedBodyIndex()};
        SimTK::Array_<MobilizerQIndex> qi{MobilizerQIndex(0), MobilizerQIndex(0)};
        SimTK::Constraint::CoordinateCoupler(matter, new SimTK::Function::Linear(coef), mb, qi);
        break;
      }
      case CouplingModel::kLinearConstraint:
        SimTK::Constraint::Custom(new LinearCouplerImpl(matter, lead, fol, joint.mimic_multiplier,
                                                        joint.mimic_offset));
        break;
      case CouplingModel::kElasticWire:
        wires.push_back({lead.getMobilizedBodyIndex(), fol.getMobilizedBodyIndex(),
                         joint.mimic_multiplier, joint.mimic_offset});
        break;
      case CouplingModel::kProjected:  // by the hand subsystem's projection alone
        break;
    }
  }

  // 5. Object, table and contact: the plant's element (analytic shapes for the primitives, the
  // triangle mesh, MeshProximity, for the rest and for capsules), Simbody's when asked for.
  pending_roles.assign(num_bodies + 1, {});
  plant_contact = cfg.contact.engine == ContactEngine::kPlant &&
                  cfg.contact.object_model == ObjectContactModel::kAuto;
  AddObjectAndTable();
  if (plant_contact) {
    AddPlantContactPairs();
  } else {
    AddHandSurfaces();
  }

  // 6. Drives, the coupled-joint blocks, joint forces, gravity.
  std::vector<MobilizedBodyIndex> lead;
  std::vector<double> effort;
  for (int k = 0; k < n; ++k) {
    const int j = hand.FindJoint(hand.coordinate_joint(k).name).value();
    lead.push_back(bodies[joint_body[j]].getMobilizedBodyIndex());
    effort.push_back(hand.effort_limits()[k]);
  }
  std::vector<JointBlock> blocks;
  {
    // Movable joints in the same finger chain, or coupled, share a block (union–find).
    const int nj = static_cast<int>(joints.size());
    model::internal::DisjointSets sets(static_cast<std::size_t>(nj));
    auto find = [&](int a) { return sets.Find(a); };
    auto join = [&](int a, int b) { sets.Union(a, b); };
    for (const model::Finger& f : hand.fingers()) {
      int prev = -1;
      for (int j : f.chain) {
        if (joint_body[j] < 0) continue;
        if (prev >= 0) join(prev, j);
        prev = j;
      }
    }
    for (int j = 0; j < nj; ++j) {
      if (joint_body[j] < 0 || !joints[j].is_mimic) continue;
      join(j, hand.FindJoint(hand.coordinate_joint(joints[j].coordinate).name).value());
    }
    std::vector<int> block_of(nj, -1);
    std::vector<std::vector<int>> columns;  // per block: hand coordinate per column, −1 wire
    for (int j = 0; j < nj; ++j) {
      if (joint_body[j] < 0) continue;
      const int root = find(j);
      if (block_of[root] < 0) {
        block_of[root] = static_cast<int>(blocks.size());
        blocks.emplace_back();
        columns.emplace_back();
      }
      const int b = block_of[root];
      JointBlock& blk = blocks[b];
      const model::Joint& joint = joints[j];
      const bool own_column = joint.is_mimic && cfg.coupling == CouplingModel::kElasticWire;
      int col = -1;
      if (!own_column) {
        for (int c = 0; c < static_cast<int>(columns[b].size()); ++c) {
          if (columns[b][c] == joint.coordinate) col = c;
        }
      }
      if (col < 0) {
        col = static_cast<int>(columns[b].size());
        columns[b].push_back(own_column ? -1 : joint.coordinate);
        blk.armature.push_back(own_column ? 0.0 : cfg.actuator.rotor_inertia_kg_m2);
      }
      blk.mob.push_back(bodies[joint_body[j]].getMobilizedBodyIndex());
      blk.column.push_back(col);
      blk.g.push_back(own_column ? 1.0 : joint.mimic_multiplier);
    }
  }
  num_frictional = static_cast<int>(std::count_if(
      pairs.begin(), pairs.end(), [](const internal::ContactPair& p) { return p.mu > 0.0; }));
  if (!plant_contact) num_frictional = 0;
  lazy_z = plant_contact && cfg.lazy_bristle_states;
  if (lazy_z) {
    pool_pairs = std::clamp(pool_pairs, 1, std::max(1, num_frictional));
    free_slots.clear();
    for (int k = pool_pairs - 1; k >= 0; --k) free_slots.push_back(k);  // slot 0 first
  }
  const int num_z = internal::kBristleStates * (lazy_z ? pool_pairs : num_frictional);
  auto* guts = new HandGuts(&matter, cfg.actuator, lead, effort, blocks, num_z);
  guts->set_has_contact_model(plant_contact);
  // Without a Simbody constraint on the hand its forward dynamics is replaced anyway: lock the
  // hand at zero acceleration and take the prescribed-motion forces (sim/plant_internal.h).
  const bool lock_hand = cfg.prescribe_hand_accelerations &&
                         (cfg.coupling == CouplingModel::kProjected ||
                          cfg.coupling == CouplingModel::kElasticWire);
  guts->set_hand_locked(lock_hand);
  drives = std::make_unique<HandSubsystem>(system, guts);
  SimTK::Force::Custom(forces, new JointForceImpl(&matter, wires, cfg.wire_stiffness_N_m_per_rad,
                                                  cfg.wire_damping_N_m_s_per_rad, stops,
                                                  cfg.joint_limit_stiffness_N_m_per_rad,
                                                  cfg.joint_limit_dissipation));
  if (plant_contact) {
    internal::FrictionParams fp;
    fp.stiffness_ratio = cfg.contact.tangential_stiffness_ratio;
    fp.damping_time_s = cfg.contact.tangential_damping_time_s;
    fp.relaxation_time_s = cfg.contact.friction_relaxation_time_s;
    fp.torsion_scale = cfg.contact.patch_torsion_scale;
    contact_force =
        new ContactForceImpl(&matter, drives.get(), pairs, fp, cfg.gravity_m_per_s2);
    SimTK::Force::Custom(forces, contact_force);
  }
  if (cfg.gravity_m_per_s2 > 0.0 && !plant_contact) {  // the plant's element applies it itself
    SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, cfg.gravity_m_per_s2);
  }

  // 7. State: joints at q0 at rest, object at X_WO.
  system.realizeTopology();
  State s = system.getDefaultState();
  if (lock_hand) {
    for (std::size_t b = 1; b < bodies.size(); ++b) bodies[b].lock(s, SimTK::Motion::Acceleration);
  }
  SetJointQs(s, q0);
  object_body.setQToFitTransform(s, ToTransform(init.X_WO));
  if (lazy_z) {
    // How far each body's contact spheres (or its primitive) reach from its origin.
    body_reach.assign(matter.getNumBodies(), 0.0);
    for (const internal::ContactPair& p : pairs) {
      body_reach[p.body1] = std::max(body_reach[p.body1], p.p1_B.norm() + p.r1);
      const double r2 = p.shape == internal::PairShape::kSphere ? p.p2_B.norm() + p.r2 : p.bound;
      if (p.shape != internal::PairShape::kTablePlane) {
        body_reach[p.body2] = std::max(body_reach[p.body2], r2);
      }
    }
  }
  if (plant_contact && num_z > 0) {
    // Simbody's error norm is the RMS over z. Lazy states: weights sqrt(pool / all) give the
    // norm of the always-on states (the states left out are exactly 0 and have no error). The
    // twist θ [rad] is weighed by the arc it turns at a 1 mm patch radius (1e-3 m/rad; the
    // fingertips' Hertz radius is 1–1.5 mm at 1–2 N), so an error of both bristles counts alike.
    const double w = lazy_z ? std::sqrt(static_cast<double>(pool_pairs) /
                                        static_cast<double>(num_frictional))
                            : 1.0;
    Vector weights(num_z, w);
    for (int k = 3; k < num_z; k += internal::kBristleStates) weights[k] = 1e-3 * w;
    s.updZWeights() = weights;
  }
  // Surface roles in the tracker's numbering: bodies in MobilizedBodyIndex order, then surfaces
  // in the order they were added.
  if (!plant_contact) {
    std::vector<std::pair<int, int>> order;  // (mobilized body index, pending slot)
    for (int b = 0; b < num_bodies; ++b)
      order.emplace_back(static_cast<int>(bodies[b].getMobilizedBodyIndex()), b);
    order.emplace_back(static_cast<int>(object_body.getMobilizedBodyIndex()), num_bodies);
    std::sort(order.begin(), order.end());
    // Ground (index 0) carries the table and comes first.
    surface_role.emplace_back(SurfaceKind::kTable, -1);
    for (const auto& [mbx, slot] : order) {
      for (const auto& role : pending_roles[slot]) surface_role.push_back(role);
    }
  }
  IntegratorKind kind = cfg.integrator;
  if (kind == IntegratorKind::kAuto) {
    kind = !plant_contact ? IntegratorKind::kCPodes
           : lock_hand    ? IntegratorKind::kPlantRungeKutta3
                          : IntegratorKind::kRungeKutta3;
  }
  switch (kind) {
    case IntegratorKind::kPlantRungeKutta3:
      stepper = MakeStepper();
      break;
    case IntegratorKind::kRungeKuttaMerson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
      break;
    case IntegratorKind::kRungeKutta3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
      break;
    case IntegratorKind::kSemiExplicitEuler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
      break;
    case IntegratorKind::kAuto:
    case IntegratorKind::kCPodes:
      integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF,
                                                        SimTK::CPodes::Newton);
      break;
  }
  if (integ) {
    integ->setAccuracy(cfg.integrator_accuracy);
    integ->setAllowInterpolation(false);
    integ->setInternalStepLimit(
        static_cast<int>(std::min<long>(cfg.max_steps_per_tick, 1L << 30)));
  }
  // The arm's prescribed motion applied to the initial state, so that the palm stands where the
  // arm puts it from t = 0 (the hand-object gap at the trial start, Trials' start_overlap check,
  // measures this state with or without the lazy pool).
  system.realize(s, Stage::Time);
  system.prescribeQ(s);
  system.realize(s, Stage::Position);
  system.prescribeU(s);
  if (lazy_z) {
    // Slots for the pairs within reach at the start.
    if (!UpdateBristleSlots(s, false)) {
      pool_overflow = true;  // Plant's constructor builds again with a larger pool
      return;
    }
  }
  InitializeIntegrator(s);
  tau_ext_filtered.setZero(n);
  if (tracker.getNumSurfaces() != static_cast<int>(surface_role.size())) {
    Bad("internal: contact surface bookkeeping mismatch");
  }
  Sample();
}

void Plant::Impl::AddSurface(int body, const Transform& X_BS, const ContactGeometry& geo,
                             const ContactMaterial& mat, SurfaceKind kind, int finger,
                             const std::vector<ContactCliqueId>& cliques, double thickness) {
  ContactSurface surface(geo, mat, thickness);
  for (const ContactCliqueId& c : cliques) surface.joinClique(c);
  MobilizedBody& mb = body < static_cast<int>(bodies.size()) ? bodies[body] : object_body;
  mb.updBody().addContactSurface(X_BS, surface);
  pending_roles[body].emplace_back(kind, finger);
}

void Plant::Impl::AddHandSurfaces() {
  const double mu_h = surface_mu.hand;
  const ContactMaterial mat(cfg.contact.hand_modulus_Pa, cfg.contact.dissipation_s_per_m, mu_h,
                            mu_h, 0.0);
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    const int f = body_finger[b];
    std::vector<ContactCliqueId> cliques;
    if (f >= 0) {
      cliques.push_back(finger_cliques[f]);
    } else {
      cliques = finger_cliques;  // the palm never touches its own fingers
    }
    if (!cfg.contact.fingertip_table_contact) cliques.push_back(no_table_clique);
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      if (link_body[l] != b) continue;
      for (const model::CollisionShape& c : hand.links()[l].collisions) {
        const bool tip = c.name == "fingertip" && c.kind == model::CollisionShape::Kind::kSphere &&
                         f >= 0 && hand.fingers()[f].tip_link == l;
        if (!tip && !cfg.contact.link_contacts) continue;
        std::vector<ContactCliqueId> cl = cliques;
        if (!tip && f >= 0) cl.push_back(links_clique);  // no link–link contact across fingers
        if (!tip && !cfg.contact.link_table_contact && cfg.contact.fingertip_table_contact) {
          cl.push_back(no_table_clique);
        }
        const SurfaceKind kind = tip ? SurfaceKind::kFingertip
                                 : f >= 0 ? SurfaceKind::kFingerLink
                                          : SurfaceKind::kPalm;
        for (const auto& [p_L, r] : SpheresForShape(c)) {
          AddSurface(b, Transform(X_BL[l] * p_L), ContactGeometry::Sphere(r), mat, kind, f, cl);
        }
      }
    }
  }
}

void Plant::Impl::AddObjectAndTable() {
  for (int f = 0; f < hand.num_fingers(); ++f) {
    finger_cliques.push_back(ContactSurface::createNewContactClique());
  }
  links_clique = ContactSurface::createNewContactClique();
  table_exclusion_clique = ContactSurface::createNewContactClique();
  no_table_clique = ContactSurface::createNewContactClique();

  // Object body: a free body at its origin O.
  const model::MassProperties& mp = object.mass;
  const Vec3 c = ToVec3(mp.p_OCm_m);
  SimTK::Mat33 I;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) I(i, k) = mp.I_Cm_kg_m2(i, k);
  I += mp.mass_kg * ((~c * c) * SimTK::Mat33(1) - c * ~c);
  const SimTK::Mat33 Is = 0.5 * (I + ~I);
  SimTK::Body::Rigid body(SimTK::MassProperties(
      mp.mass_kg, c,
      SimTK::Inertia(SimTK::SymMat33(Is(0, 0), Is(1, 0), Is(1, 1), Is(2, 0), Is(2, 1), Is(2, 2)))));
  object_body = SimTK::MobilizedBody::Free(matter.Ground(), Transform(), body, Transform());
  const int ob = static_cast<int>(bodies.size());
  if (plant_contact) return;  // the plant's element: AddPlantContactPairs

  // Per-surface coefficients whose pairwise combinations are the pair values: a cylinder or
  // box touches the table with its own support spheres, a sphere or mesh with its surface.
  {
    const std::optional<model::Primitive>& p = object.primitive;
    const bool supports =
        cfg.contact.object_model == ObjectContactModel::kAuto && p &&
        (p->kind == model::Primitive::Kind::kCylinder || p->kind == model::Primitive::Kind::kBox);
    surface_mu = SimbodySurfaceFrictions(mu, supports);
  }
  const double mu_t = surface_mu.table, mu_o = surface_mu.object, mu_s = surface_mu.support;

  // Table: a half-space filling z < table_height (Simbody's fills local x > 0).
  {
    ContactSurface table(ContactGeometry::HalfSpace(),
                         ContactMaterial(cfg.contact.table_modulus_Pa,
                                         cfg.contact.dissipation_s_per_m, mu_t, mu_t, 0.0));
    table.joinClique(table_exclusion_clique);
    table.joinClique(no_table_clique);
    matter.Ground().updBody().addContactSurface(
        Transform(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0, 0, cfg.table_height_m)), table);
  }

  const ContactMaterial mat(cfg.contact.object_modulus_Pa, cfg.contact.dissipation_s_per_m, mu_o,
                            mu_o, 0.0);
  const ContactMaterial support_mat(cfg.contact.support_modulus_Pa, cfg.contact.dissipation_s_per_m,
                                    mu_s, mu_s, 0.0);
  const double rho = cfg.contact.edge_radius_m;
  const std::vector<ContactCliqueId>& support_cliques = finger_cliques;  // table only
  const std::optional<model::Primitive>& prim = object.primitive;
  const bool analytic = cfg.contact.object_model == ObjectContactModel::kAuto && prim &&
                        prim->kind != model::Primitive::Kind::kCapsule;
  if (analytic && prim->kind == model::Primitive::Kind::kCylinder) {
    const double R = prim->radius_m, h = 0.5 * prim->height_m;
    if (!(R > 2.0 * rho) || !(h > 2.0 * rho)) {
      Bad("object '" + object.name + "': cylinder smaller than twice the edge radius");
    }
    tracker.adoptContactTracker(new internal::SphereFiniteCylinderTracker(h, rho));
    AddSurface(ob, Transform(), ContactGeometry::Cylinder(R), mat, SurfaceKind::kObject, -1,
               {table_exclusion_clique});
    const int k = cfg.contact.cylinder_rim_points;
    for (int end = -1; end <= 1; end += 2) {
      for (int i = 0; i < k; ++i) {
        const double phi = 2.0 * SimTK::Pi * (i + 0.5) / k;
        AddSurface(ob, Transform(Vec3((R - rho) * std::cos(phi), (R - rho) * std::sin(phi),
                                      end * (h - rho))),
                   ContactGeometry::Sphere(rho), support_mat, SurfaceKind::kObjectSupport, -1,
                   support_cliques);
      }
    }
  } else if (analytic && prim->kind == model::Primitive::Kind::kBox) {
    const Vec3 e = 0.5 * ToVec3(prim->box_size_m);
    if (!(std::min({e[0], e[1], e[2]}) > 2.0 * rho)) {
      Bad("object '" + object.name + "': box smaller than twice the edge radius");
    }
    tracker.adoptContactTracker(new internal::SphereRoundedBoxTracker(rho));
    AddSurface(ob, Transform(), ContactGeometry::Brick(e), mat, SurfaceKind::kObject, -1,
               {table_exclusion_clique});
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p((corner & 1 ? 1 : -1) * (e[0] - rho), (corner & 2 ? 1 : -1) * (e[1] - rho),
                   (corner & 4 ? 1 : -1) * (e[2] - rho));
      AddSurface(ob, Transform(p), ContactGeometry::Sphere(rho), support_mat,
                 SurfaceKind::kObjectSupport, -1, support_cliques);
    }
  } else if (analytic && prim->kind == model::Primitive::Kind::kSphere) {
    AddSurface(ob, Transform(), ContactGeometry::Sphere(prim->radius_m), mat, SurfaceKind::kObject,
               -1, {});
  } else {
    const model::TriangleMesh fine = internal::RefineMesh(object.mesh, cfg.contact.mesh_cell_m);
    SimTK::PolygonalMesh pm;
    for (const Eigen::Vector3d& v : fine.vertices) pm.addVertex(ToVec3(v));
    for (const auto& t : fine.triangles) {
      SimTK::Array_<int> face{t[0], t[1], t[2]};
      pm.addFace(face);
    }
    // Elastic foundation: pressure = E·depth/thickness per face; the modulus here is chosen so
    // a fingertip pressed by a few newtons sinks a few tenths of a millimetre, as with Hertz.
    const ContactMaterial mesh_mat(cfg.contact.object_modulus_Pa, cfg.contact.dissipation_s_per_m,
                                   mu_o, mu_o, 0.0);
    AddSurface(ob, Transform(), ContactGeometry::TriangleMesh(pm), mesh_mat, SurfaceKind::kObject,
               -1, {}, cfg.contact.mesh_thickness_m);
  }
  contact.setTransitionVelocity(cfg.contact.transition_velocity_m_per_s);
}

void Plant::Impl::AddPlantContactPairs() {
  const bool analytic =
      object.primitive && object.primitive->kind != model::Primitive::Kind::kCapsule;
  const model::Primitive prim = analytic ? *object.primitive : model::Primitive{};
  if (!analytic) mesh_proximity = internal::SharedMeshProximity(object.mesh);
  const double rho = cfg.contact.edge_radius_m;
  const double E_hand_object =
      internal::CombinedModulus(cfg.contact.hand_modulus_Pa, cfg.contact.object_modulus_Pa);
  const double E_hand_table =
      internal::CombinedModulus(cfg.contact.hand_modulus_Pa, cfg.contact.table_modulus_Pa);
  const double E_hand_hand =
      internal::CombinedModulus(cfg.contact.hand_modulus_Pa, cfg.contact.hand_modulus_Pa);
  const double E_support =
      internal::CombinedModulus(cfg.contact.support_modulus_Pa, cfg.contact.table_modulus_Pa);
  const double c = cfg.contact.dissipation_s_per_m;
  const MobilizedBodyIndex ground = matter.Ground().getMobilizedBodyIndex();
  const MobilizedBodyIndex obx = object_body.getMobilizedBodyIndex();
  int num_z = 0;
  // friction: the pair's coefficient, 0 for a frictionless pair (no state).
  auto add = [&](internal::ContactPair p, SurfaceKind k1, int f1, SurfaceKind k2, double friction) {
    p.dissipation_s_per_m = c;
    p.mu = friction;
    // Lazy states: slots are handed out by UpdateBristleSlots.
    p.z_offset = friction > 0.0 && !cfg.lazy_bristle_states ? num_z : -1;
    if (friction > 0.0) num_z += internal::kBristleStates;
    pairs.push_back(p);
    pair_roles.push_back({k1, f1, k2});
  };
  // The object primitive as the second member of a pair.
  internal::ContactPair object_pair;
  object_pair.body2 = obx;
  object_pair.modulus_Pa = E_hand_object;
  switch (analytic ? prim.kind : model::Primitive::Kind::kCapsule) {
    case model::Primitive::Kind::kCapsule:  // the mesh
      object_pair.shape = internal::PairShape::kMesh;
      object_pair.mesh = mesh_proximity.get();
      object_pair.bound = mesh_proximity->bound_radius_m();
      break;
    case model::Primitive::Kind::kCylinder: {
      const double R = prim.radius_m, h = 0.5 * prim.height_m;
      if (!(R > 2.0 * rho) || !(h > 2.0 * rho)) {
        Bad("object '" + object.name + "': cylinder smaller than twice the edge radius");
      }
      object_pair.shape = internal::PairShape::kRoundedCylinder;
      object_pair.r2 = R;
      object_pair.half_height = h;
      object_pair.edge_radius = rho;
      object_pair.bound = std::sqrt(R * R + h * h);
      break;
    }
    case model::Primitive::Kind::kBox: {
      const Vec3 e = 0.5 * ToVec3(prim.box_size_m);
      if (!(std::min({e[0], e[1], e[2]}) > 2.0 * rho)) {
        Bad("object '" + object.name + "': box smaller than twice the edge radius");
      }
      object_pair.shape = internal::PairShape::kRoundedBox;
      object_pair.half_lengths = e;
      object_pair.edge_radius = rho;
      object_pair.bound = e.norm();
      break;
    }
    default:  // sphere (capsules take the mesh path)
      object_pair.shape = internal::PairShape::kSphere;
      object_pair.r2 = prim.radius_m;
      object_pair.bound = prim.radius_m;
      break;
  }
  // Hand spheres against the object and the table.
  struct HandSphere {
    MobilizedBodyIndex body;
    Vec3 p_B;
    double r;
    SurfaceKind kind;
    int finger;
  };
  std::vector<HandSphere> spheres;
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    const int f = body_finger[b];
    for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
      if (link_body[l] != b) continue;
      for (const model::CollisionShape& cs : hand.links()[l].collisions) {
        const bool tip = cs.name == "fingertip" &&
                         cs.kind == model::CollisionShape::Kind::kSphere && f >= 0 &&
                         hand.fingers()[f].tip_link == l;
        if (!tip && !cfg.contact.link_contacts) continue;
        const SurfaceKind kind = tip ? SurfaceKind::kFingertip
                                 : f >= 0 ? SurfaceKind::kFingerLink
                                          : SurfaceKind::kPalm;
        for (const auto& [p_L, r] : SpheresForShape(cs)) {
          spheres.push_back({bodies[b].getMobilizedBodyIndex(), X_BL[l] * p_L, r, kind, f});
        }
      }
    }
  }
  for (const HandSphere& hs : spheres) {
    internal::ContactPair p = object_pair;
    p.body1 = hs.body;
    p.p1_B = hs.p_B;
    p.r1 = hs.r;
    add(p, hs.kind, hs.finger, SurfaceKind::kObject, mu.finger_object);
    const bool table = cfg.contact.fingertip_table_contact &&
                       (hs.kind == SurfaceKind::kFingertip || cfg.contact.link_table_contact);
    if (table) {
      internal::ContactPair t;
      t.body1 = hs.body;
      t.p1_B = hs.p_B;
      t.r1 = hs.r;
      t.body2 = ground;
      t.shape = internal::PairShape::kTablePlane;
      t.plane_height = cfg.table_height_m;
      t.modulus_Pa = E_hand_table;
      add(t, hs.kind, hs.finger, SurfaceKind::kTable, mu.hand_table);
    }
  }
  // Fingertips against the other fingers (frictionless).
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (spheres[i].kind != SurfaceKind::kFingertip) continue;
    for (std::size_t j = 0; j < spheres.size(); ++j) {
      const HandSphere& o = spheres[j];
      if (j == i || o.finger < 0 || o.finger == spheres[i].finger) continue;
      if (o.kind == SurfaceKind::kFingertip && j < i) continue;  // each tip pair once
      internal::ContactPair p;
      p.body1 = spheres[i].body;
      p.p1_B = spheres[i].p_B;
      p.r1 = spheres[i].r;
      p.body2 = o.body;
      p.shape = internal::PairShape::kSphere;
      p.p2_B = o.p_B;
      p.r2 = o.r;
      p.modulus_Pa = E_hand_hand;
      add(p, SurfaceKind::kFingertip, spheres[i].finger, o.kind, 0.0);
    }
  }
  // The object on the table: rim rounding spheres (cylinder), corners (box), or the sphere.
  auto support = [&](const Vec3& p_O, double r, double E) {
    internal::ContactPair t;
    t.body1 = obx;
    t.p1_B = p_O;
    t.r1 = r;
    t.body2 = ground;
    t.shape = internal::PairShape::kTablePlane;
    t.plane_height = cfg.table_height_m;
    t.modulus_Pa = E;
    add(t, SurfaceKind::kObjectSupport, -1, SurfaceKind::kTable, mu.object_table);
  };
  if (!analytic) {
    // A mesh stands on the vertices of its convex hull: the extreme vertex in each of
    // mesh_support_directions directions (each a hull vertex), rounded from inside by a sphere
    // of the edge radius (MeshProximity::InscribedCentre), as the primitives stand on their rim
    // and corner spheres. The directions are spread about the table's normal as the object
    // starts (its down in O): an object placed lying (a plan of its rest pose,
    // planner/rest_pose.h) gets as many support points on the side it lies on as an upright
    // one on its base (with O's −z, 128 directions left a lying capsule's face one long edge
    // and it rolled 7 deg off it alone on the table). Upright (a yaw at most) they stay exactly
    // the upright set.
    const Eigen::Vector3d down_O = initial.X_WO.linear().transpose() * Eigen::Vector3d(0, 0, -1);
    const Eigen::Matrix3d R_OT =
        (down_O - Eigen::Vector3d(0, 0, -1)).norm() <= 1e-9
            ? Eigen::Matrix3d::Identity()
            : Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, -1), down_O)
                  .normalized()
                  .toRotationMatrix();
    std::vector<int> supports =
        mesh_proximity->SupportVertices(cfg.contact.mesh_support_directions, R_OT);
    if (!R_OT.isIdentity(0.0)) {
      // Tilted: also the vertices it rests on (ContactConfig::mesh_rest_support_band_m).
      const std::vector<Eigen::Vector3d>& vs = mesh_proximity->mesh().vertices;
      std::vector<char> used(vs.size(), 0);
      for (const auto& t : mesh_proximity->mesh().triangles) {
        for (int v : t) used[static_cast<std::size_t>(v)] = 1;
      }
      double h_max = -std::numeric_limits<double>::infinity();
      for (std::size_t v = 0; v < vs.size(); ++v) {
        if (used[v]) h_max = std::max(h_max, vs[v].dot(down_O));
      }
      for (std::size_t v = 0; v < vs.size(); ++v) {
        const int iv = static_cast<int>(v);
        if (used[v] && vs[v].dot(down_O) >= h_max - cfg.contact.mesh_rest_support_band_m &&
            std::find(supports.begin(), supports.end(), iv) == supports.end()) {
          supports.push_back(iv);
        }
      }
    }
    for (int v : supports) {
      support(ToVec3(mesh_proximity->InscribedCentre(v, rho)), rho, E_support);
    }
  } else if (prim.kind == model::Primitive::Kind::kCylinder) {
    const double R = prim.radius_m, h = 0.5 * prim.height_m;
    const int k = cfg.contact.cylinder_rim_points;
    for (int end = -1; end <= 1; end += 2) {
      for (int i = 0; i < k; ++i) {
        const double phi = 2.0 * SimTK::Pi * (i + 0.5) / k;
        support(Vec3((R - rho) * std::cos(phi), (R - rho) * std::sin(phi), end * (h - rho)), rho,
                E_support);
      }
    }
  } else if (prim.kind == model::Primitive::Kind::kBox) {
    const Vec3 e = 0.5 * ToVec3(prim.box_size_m);
    for (int corner = 0; corner < 8; ++corner) {
      support(Vec3((corner & 1 ? 1 : -1) * (e[0] - rho), (corner & 2 ? 1 : -1) * (e[1] - rho),
                   (corner & 4 ? 1 : -1) * (e[2] - rho)),
              rho, E_support);
    }
  } else {
    support(Vec3(0), prim.radius_m,
            internal::CombinedModulus(cfg.contact.object_modulus_Pa, cfg.contact.table_modulus_Pa));
  }
}

}  // namespace vsg::sim
