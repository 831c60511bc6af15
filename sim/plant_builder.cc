// Building the plant's Simbody system (sim/plant_builder.h). Compiled as C++17 without NDEBUG
// (see sim/CMakeLists.txt).
#include "sim/plant_builder.h"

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
#include "model/validate.h"
#include "sim/contact_trackers.h"
#include "sim/mesh_proximity.h"
#include "sim/mesh_refine.h"

namespace vsg::sim::internal {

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

void PlantSystem::SetJointQs(const model::Hand& hand, State& s,
                             const Eigen::Ref<const model::HandVector>& q) const {
  for (int j = 0; j < static_cast<int>(hand.joints().size()); ++j) {
    const model::Joint& joint = hand.joints()[j];
    if (joint_body[j] < 0) continue;
    bodies[joint_body[j]].setOneQ(
        s, 0, joint.mimic_multiplier * q[joint.coordinate] + joint.mimic_offset);
    bodies[joint_body[j]].setOneU(s, 0, 0.0);
  }
}

PlantBuilder::PlantBuilder(const model::Hand& hand, const model::Object& object,
                           const PlantConfig& cfg, const PlantInitialState& init,
                           const ArmTrajectory* arm)
    : hand_(hand), object_(object), cfg_(cfg), ref_(Reference(cfg)), init_(init), arm_(arm) {
  cfg_.Validate();
  mu_ = PairFriction(cfg_.contact, object_.friction);
  model::RequirePositive("Plant object", "mass_kg", object_.mass.mass_kg,
                         model::CheckMessage::kRule);
  if (!object_.mass.p_OCm_m.allFinite() || !object_.mass.I_Cm_kg_m2.allFinite()) {
    Bad("object '" + object_.name + "': mass properties must be finite");
  }
  if (!init_.X_WH.matrix().allFinite() || !init_.X_WO.matrix().allFinite()) {
    Bad("plant initial state: X_WH and X_WO must be finite");
  }
}

BuiltPlant PlantBuilder::Build(int pool_slots) {
  const model::HandVector q0 = InitialQ();
  sys_ = std::make_unique<PlantSystem>();
  PlantSystem& sys = *sys_;
  sys.R_WH = init_.X_WH.linear();
  MapBodies();
  AddBodies();
  AddCoupling();
  // Object, table and contact: the plant's element (analytic shapes for the primitives, the
  // triangle mesh, MeshProximity, for the rest and for capsules), Simbody's when asked for.
  pending_roles_.assign(body_finger_.size() + 1, {});
  sys.plant_contact =
      ref_.engine == ContactEngine::kPlant && ref_.object_model == ObjectContactModel::kAuto;
  AddObjectAndTable();
  if (sys.plant_contact) {
    AddPlantContactPairs();
  } else {
    AddHandSurfaces();
  }

  AddDrivesAndForces(pool_slots);
  BuiltPlant out;
  out.state = InitialState(q0);
  ChooseIntegrator();
  if (lazy_) {
    // How far each body's contact spheres (or its primitive) reach from its origin.
    std::vector<double> body_reach(sys.matter.getNumBodies(), 0.0);
    for (const ContactPair& p : sys.pairs) {
      body_reach[p.body1] = std::max(body_reach[p.body1], p.p1_B.norm() + p.r1);
      const double r2 = p.shape == PairShape::kSphere ? p.p2_B.norm() + p.r2 : p.bound;
      if (p.shape != PairShape::kTablePlane) {
        body_reach[p.body2] = std::max(body_reach[p.body2], r2);
      }
    }
    out.pool = BristlePool(pool_slots_, std::move(body_reach), cfg_.control_period_s);
  }
  out.system = std::move(sys_);
  return out;
}

model::HandVector PlantBuilder::InitialQ() const {
  const int n = hand_.num_coordinates();
  model::HandVector q0 = init_.q;
  if (q0.size() == 0) {
    q0.resize(n);
    for (int k = 0; k < n; ++k) {
      const double lo = hand_.lower_limits()[k], hi = hand_.upper_limits()[k];
      q0[k] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
    }
  }
  if (q0.size() != n) {
    Bad("plant initial state: q has " + std::to_string(q0.size()) + " entries, the hand has " +
        std::to_string(n) + " coordinates");
  }
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(q0[k]) || q0[k] < hand_.lower_limits()[k] - 1e-9 ||
        q0[k] > hand_.upper_limits()[k] + 1e-9) {
      Bad("plant initial state: q[" + std::to_string(k) + "] (joint '" +
          hand_.coordinate_joint(k).name + "') = " + std::to_string(q0[k]) +
          " is not finite or outside the joint limits");
    }
  }
  return q0;
}

// Which Simbody body carries each link: fixed joints merge the child into the parent.
void PlantBuilder::MapBodies() {
  PlantSystem& sys = *sys_;
  const auto& links = hand_.links();
  const auto& joints = hand_.joints();
  const int num_links = static_cast<int>(links.size());
  {
    std::vector<bool> placed(num_links, false), done(joints.size(), false);
    for (int l = 0; l < num_links; ++l) placed[l] = links[l].parent_joint < 0;
    for (bool progress = true; progress;) {
      progress = false;
      for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
        if (done[j] || !placed[joints[j].parent_link]) continue;
        topo_.push_back(j);
        done[j] = placed[joints[j].child_link] = true;
        progress = true;
      }
    }
  }
  sys.link_body.assign(num_links, -1);
  sys.X_BL.assign(num_links, Transform());
  sys.joint_body.assign(joints.size(), -1);
  int root = 0;
  for (int l = 0; l < num_links; ++l)
    if (links[l].parent_joint < 0) root = l;
  sys.link_body[root] = 0;
  int num_bodies = 1;
  for (int j : topo_) {
    const model::Joint& joint = joints[j];
    if (joint.type == model::JointType::kFixed) {
      sys.link_body[joint.child_link] = sys.link_body[joint.parent_link];
      sys.X_BL[joint.child_link] = sys.X_BL[joint.parent_link] * ToTransform(joint.X_PJ);
    } else {
      sys.link_body[joint.child_link] = num_bodies++;
      sys.joint_body[j] = sys.link_body[joint.child_link];
    }
  }
  body_finger_.assign(num_bodies, -1);
  for (int f = 0; f < hand_.num_fingers(); ++f) {
    for (int j : hand_.fingers()[f].chain) {
      const int b = sys.link_body[joints[j].child_link];
      if (b > 0) body_finger_[b] = f;
    }
  }
}

void PlantBuilder::AddBodies() {
  PlantSystem& sys = *sys_;
  // Mass properties per body (merged links), about the body origin.
  const auto& links = hand_.links();
  const auto& joints = hand_.joints();
  const int num_links = static_cast<int>(links.size());
  const int num_bodies = static_cast<int>(body_finger_.size());
  std::vector<double> mass(num_bodies, 0.0);
  std::vector<Vec3> first_moment(num_bodies, Vec3(0));
  std::vector<SimTK::Mat33> inertia(num_bodies, SimTK::Mat33(0));
  for (int l = 0; l < num_links; ++l) {
    const model::Link& link = links[l];
    if (!(link.mass_kg > 0.0)) continue;
    const int b = sys.link_body[l];
    const Rotation& R = sys.X_BL[l].R();
    const Vec3 c = sys.X_BL[l] * ToVec3(link.p_LCm);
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

  // Bodies and mobilizers. The palm follows the arm (prescribed translation, fixed orientation
  // R_WH); each revolute joint is a Pin about its URDF axis, each prismatic joint a Slider
  // along it.
  sys.bodies.resize(num_bodies);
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
    return SimTK::Body::Rigid(
        SimTK::MassProperties(m, com,
                              SimTK::Inertia(SimTK::SymMat33(Is(0, 0), Is(1, 0), Is(1, 1), Is(2, 0),
                                                             Is(2, 1), Is(2, 2)))));
  };
  {
    // Translation: X_GB = (I, q) · X_MB with X_BM = (R_WHᵀ, 0), so q is p_WH in W.
    SimTK::MobilizedBody::Translation palm(sys.matter.Ground(), Transform(), make_body(0),
                                           Transform(ToRotation(sys.R_WH.transpose())));
    SimTK::Motion::Custom(palm, new ArmMotionImpl(arm_));
    sys.bodies[0] = palm;
  }
  for (int j : topo_) {
    const model::Joint& joint = joints[j];
    if (joint.type == model::JointType::kFixed) continue;
    const int b = sys.joint_body[j];
    const int pb = sys.link_body[joint.parent_link];
    const Transform X_PJ = sys.X_BL[joint.parent_link] * ToTransform(joint.X_PJ);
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
      sys.bodies[b] = SimTK::MobilizedBody::Slider(sys.bodies[pb], X_PF, make_body(b), X_BM);
    } else {
      sys.bodies[b] = SimTK::MobilizedBody::Pin(sys.bodies[pb], X_PF, make_body(b), X_BM);
    }
    if (joint.type != model::JointType::kContinuous) {
      stops_.push_back({sys.bodies[b].getMobilizedBodyIndex(), joint.lower, joint.upper});
    }
  }
}

// The coupling of mimic joints: a Simbody constraint, a wire (joint force), or nothing (the
// projection).
void PlantBuilder::AddCoupling() {
  PlantSystem& sys = *sys_;
  const auto& joints = hand_.joints();
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    const model::Joint& joint = joints[j];
    if (!joint.is_mimic || joint.type == model::JointType::kFixed) continue;
    const int lead_joint = hand_.FindJoint(hand_.coordinate_joint(joint.coordinate).name).value();
    const MobilizedBody& lead = sys.bodies[sys.joint_body[lead_joint]];
    const MobilizedBody& fol = sys.bodies[sys.joint_body[j]];
    switch (ref_.coupling) {
      case CouplingModel::kCoordinateCoupler: {
        Vector coef(3);
        coef[0] = -joint.mimic_multiplier;
        coef[1] = 1.0;
        coef[2] = -joint.mimic_offset;
        SimTK::Array_<MobilizedBodyIndex> mb{lead.getMobilizedBodyIndex(),
                                             fol.getMobilizedBodyIndex()};
        SimTK::Array_<MobilizerQIndex> qi{MobilizerQIndex(0), MobilizerQIndex(0)};
        SimTK::Constraint::CoordinateCoupler(sys.matter, new SimTK::Function::Linear(coef), mb, qi);
        break;
      }
      case CouplingModel::kLinearConstraint:
        SimTK::Constraint::Custom(new LinearCouplerImpl(
            sys.matter, lead, fol, joint.mimic_multiplier, joint.mimic_offset));
        break;
      case CouplingModel::kElasticWire:
        wires_.push_back({lead.getMobilizedBodyIndex(), fol.getMobilizedBodyIndex(),
                          joint.mimic_multiplier, joint.mimic_offset});
        break;
      case CouplingModel::kProjected:  // by the hand subsystem's projection alone
        break;
    }
  }
}

void PlantBuilder::AddObjectAndTable() {
  PlantSystem& sys = *sys_;
  for (int f = 0; f < hand_.num_fingers(); ++f) {
    finger_cliques_.push_back(ContactSurface::createNewContactClique());
  }
  links_clique_ = ContactSurface::createNewContactClique();
  table_exclusion_clique_ = ContactSurface::createNewContactClique();
  no_table_clique_ = ContactSurface::createNewContactClique();

  // Object body: a free body at its origin O.
  const model::MassProperties& mp = object_.mass;
  const Vec3 c = ToVec3(mp.p_OCm_m);
  SimTK::Mat33 I;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) I(i, k) = mp.I_Cm_kg_m2(i, k);
  I += mp.mass_kg * ((~c * c) * SimTK::Mat33(1) - c * ~c);
  const SimTK::Mat33 Is = 0.5 * (I + ~I);
  SimTK::Body::Rigid body(SimTK::MassProperties(
      mp.mass_kg, c,
      SimTK::Inertia(SimTK::SymMat33(Is(0, 0), Is(1, 0), Is(1, 1), Is(2, 0), Is(2, 1), Is(2, 2)))));
  sys.object_body = SimTK::MobilizedBody::Free(sys.matter.Ground(), Transform(), body, Transform());
  const int ob = static_cast<int>(sys.bodies.size());
  if (sys.plant_contact) return;  // the plant's element: AddPlantContactPairs

  // Per-surface coefficients whose pairwise combinations are the pair values: a cylinder or
  // box touches the table with its own support spheres, a sphere or mesh with its surface.
  {
    const std::optional<model::Primitive>& p = object_.primitive;
    const bool supports =
        ref_.object_model == ObjectContactModel::kAuto && p &&
        (p->kind == model::Primitive::Kind::kCylinder || p->kind == model::Primitive::Kind::kBox);
    surface_mu_ = SimbodySurfaceFrictions(mu_, supports);
  }
  const double mu_t = surface_mu_.table, mu_o = surface_mu_.object, mu_s = surface_mu_.support;

  // Table: a half-space filling z < table_height (Simbody's fills local x > 0).
  {
    ContactSurface table(ContactGeometry::HalfSpace(),
                         ContactMaterial(cfg_.contact.table_modulus_Pa,
                                         cfg_.contact.dissipation_s_per_m, mu_t, mu_t, 0.0));
    table.joinClique(table_exclusion_clique_);
    table.joinClique(no_table_clique_);
    sys.matter.Ground().updBody().addContactSurface(
        Transform(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0, 0, cfg_.table_height_m)), table);
  }

  const ContactMaterial mat(cfg_.contact.object_modulus_Pa, cfg_.contact.dissipation_s_per_m, mu_o,
                            mu_o, 0.0);
  const ContactMaterial support_mat(cfg_.contact.support_modulus_Pa,
                                    cfg_.contact.dissipation_s_per_m, mu_s, mu_s, 0.0);
  const double rho = cfg_.contact.edge_radius_m;
  const std::vector<ContactCliqueId>& support_cliques = finger_cliques_;  // table only
  const std::optional<model::Primitive>& prim = object_.primitive;
  const bool analytic = ref_.object_model == ObjectContactModel::kAuto && prim &&
                        prim->kind != model::Primitive::Kind::kCapsule;
  if (analytic && prim->kind == model::Primitive::Kind::kCylinder) {
    const double R = prim->radius_m, h = 0.5 * prim->height_m;
    if (!(R > 2.0 * rho) || !(h > 2.0 * rho)) {
      Bad("object '" + object_.name + "': cylinder smaller than twice the edge radius");
    }
    sys.tracker.adoptContactTracker(new SphereFiniteCylinderTracker(h, rho));
    AddSurface(ob, Transform(), ContactGeometry::Cylinder(R), mat, SurfaceKind::kObject, -1,
               {table_exclusion_clique_});
    const int k = cfg_.contact.cylinder_rim_points;
    for (int end = -1; end <= 1; end += 2) {
      for (int i = 0; i < k; ++i) {
        const double phi = 2.0 * SimTK::Pi * (i + 0.5) / k;
        AddSurface(
            ob,
            Transform(Vec3((R - rho) * std::cos(phi), (R - rho) * std::sin(phi), end * (h - rho))),
            ContactGeometry::Sphere(rho), support_mat, SurfaceKind::kObjectSupport, -1,
            support_cliques);
      }
    }
  } else if (analytic && prim->kind == model::Primitive::Kind::kBox) {
    const Vec3 e = 0.5 * ToVec3(prim->box_size_m);
    if (!(std::min({e[0], e[1], e[2]}) > 2.0 * rho)) {
      Bad("object '" + object_.name + "': box smaller than twice the edge radius");
    }
    sys.tracker.adoptContactTracker(new SphereRoundedBoxTracker(rho));
    AddSurface(ob, Transform(), ContactGeometry::Brick(e), mat, SurfaceKind::kObject, -1,
               {table_exclusion_clique_});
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
    const model::TriangleMesh fine = RefineMesh(object_.mesh, ref_.mesh_cell_m);
    SimTK::PolygonalMesh pm;
    for (const Eigen::Vector3d& v : fine.vertices) pm.addVertex(ToVec3(v));
    for (const auto& t : fine.triangles) {
      SimTK::Array_<int> face{t[0], t[1], t[2]};
      pm.addFace(face);
    }
    // Elastic foundation: pressure = E·depth/thickness per face; the modulus here is chosen so
    // a fingertip pressed by a few newtons sinks a few tenths of a millimetre, as with Hertz.
    const ContactMaterial mesh_mat(cfg_.contact.object_modulus_Pa, cfg_.contact.dissipation_s_per_m,
                                   mu_o, mu_o, 0.0);
    AddSurface(ob, Transform(), ContactGeometry::TriangleMesh(pm), mesh_mat, SurfaceKind::kObject,
               -1, {}, ref_.mesh_thickness_m);
  }
  sys.contact.setTransitionVelocity(ref_.transition_velocity_m_per_s);
}

void PlantBuilder::AddSurface(int body, const Transform& X_BS, const ContactGeometry& geo,
                              const ContactMaterial& mat, SurfaceKind kind, int finger,
                              const std::vector<ContactCliqueId>& cliques, double thickness) {
  PlantSystem& sys = *sys_;
  ContactSurface surface(geo, mat, thickness);
  for (const ContactCliqueId& c : cliques) surface.joinClique(c);
  MobilizedBody& mb =
      body < static_cast<int>(sys.bodies.size()) ? sys.bodies[body] : sys.object_body;
  mb.updBody().addContactSurface(X_BS, surface);
  pending_roles_[body].emplace_back(kind, finger);
}

void PlantBuilder::AddHandSurfaces() {
  PlantSystem& sys = *sys_;
  const double mu_h = surface_mu_.hand;
  const ContactMaterial mat(cfg_.contact.hand_modulus_Pa, cfg_.contact.dissipation_s_per_m, mu_h,
                            mu_h, 0.0);
  for (int b = 0; b < static_cast<int>(sys.bodies.size()); ++b) {
    const int f = body_finger_[b];
    std::vector<ContactCliqueId> cliques;
    if (f >= 0) {
      cliques.push_back(finger_cliques_[f]);
    } else {
      cliques = finger_cliques_;  // the palm never touches its own fingers
    }
    if (!cfg_.contact.fingertip_table_contact) cliques.push_back(no_table_clique_);
    for (int l = 0; l < static_cast<int>(hand_.links().size()); ++l) {
      if (sys.link_body[l] != b) continue;
      for (const model::CollisionShape& c : hand_.links()[l].collisions) {
        const bool tip = c.name == "fingertip" && c.kind == model::CollisionShape::Kind::kSphere &&
                         f >= 0 && hand_.fingers()[f].tip_link == l;
        if (!tip && !cfg_.contact.link_contacts) continue;
        std::vector<ContactCliqueId> cl = cliques;
        if (!tip && f >= 0) cl.push_back(links_clique_);  // no link–link contact across fingers
        if (!tip && !cfg_.contact.link_table_contact && cfg_.contact.fingertip_table_contact) {
          cl.push_back(no_table_clique_);
        }
        const SurfaceKind kind = tip      ? SurfaceKind::kFingertip
                                 : f >= 0 ? SurfaceKind::kFingerLink
                                          : SurfaceKind::kPalm;
        for (const auto& [p_L, r] : SpheresForShape(c)) {
          AddSurface(b, Transform(sys.X_BL[l] * p_L), ContactGeometry::Sphere(r), mat, kind, f, cl);
        }
      }
    }
  }
}

void PlantBuilder::AddPlantContactPairs() {
  PlantSystem& sys = *sys_;
  const bool analytic =
      object_.primitive && object_.primitive->kind != model::Primitive::Kind::kCapsule;
  const model::Primitive prim = analytic ? *object_.primitive : model::Primitive{};
  if (!analytic) sys.mesh_proximity = SharedMeshProximity(object_.mesh);
  const double rho = cfg_.contact.edge_radius_m;
  const double E_hand_object =
      CombinedModulus(cfg_.contact.hand_modulus_Pa, cfg_.contact.object_modulus_Pa);
  const double E_hand_table =
      CombinedModulus(cfg_.contact.hand_modulus_Pa, cfg_.contact.table_modulus_Pa);
  const double E_hand_hand =
      CombinedModulus(cfg_.contact.hand_modulus_Pa, cfg_.contact.hand_modulus_Pa);
  const double E_support =
      CombinedModulus(cfg_.contact.support_modulus_Pa, cfg_.contact.table_modulus_Pa);
  const double c = cfg_.contact.dissipation_s_per_m;
  const MobilizedBodyIndex ground = sys.matter.Ground().getMobilizedBodyIndex();
  const MobilizedBodyIndex obx = sys.object_body.getMobilizedBodyIndex();
  int num_z = 0;
  // friction: the pair's coefficient, 0 for a frictionless pair (no state).
  auto add = [&](ContactPair p, SurfaceKind k1, int f1, SurfaceKind k2, double friction) {
    p.dissipation_s_per_m = c;
    p.mu = friction;
    // Lazy states: slots are handed out by UpdateBristleSlots.
    p.z_offset = friction > 0.0 && !ref_.lazy_bristle_states ? num_z : -1;
    if (friction > 0.0) num_z += kBristleStates;
    sys.pairs.push_back(p);
    sys.pair_roles.push_back({k1, f1, k2});
  };
  // The object primitive as the second member of a pair.
  ContactPair object_pair;
  object_pair.body2 = obx;
  object_pair.modulus_Pa = E_hand_object;
  switch (analytic ? prim.kind : model::Primitive::Kind::kCapsule) {
    case model::Primitive::Kind::kCapsule:  // the mesh
      object_pair.shape = PairShape::kMesh;
      object_pair.mesh = sys.mesh_proximity.get();
      object_pair.bound = sys.mesh_proximity->bound_radius_m();
      break;
    case model::Primitive::Kind::kCylinder: {
      const double R = prim.radius_m, h = 0.5 * prim.height_m;
      if (!(R > 2.0 * rho) || !(h > 2.0 * rho)) {
        Bad("object '" + object_.name + "': cylinder smaller than twice the edge radius");
      }
      object_pair.shape = PairShape::kRoundedCylinder;
      object_pair.r2 = R;
      object_pair.half_height = h;
      object_pair.edge_radius = rho;
      object_pair.bound = std::sqrt(R * R + h * h);
      break;
    }
    case model::Primitive::Kind::kBox: {
      const Vec3 e = 0.5 * ToVec3(prim.box_size_m);
      if (!(std::min({e[0], e[1], e[2]}) > 2.0 * rho)) {
        Bad("object '" + object_.name + "': box smaller than twice the edge radius");
      }
      object_pair.shape = PairShape::kRoundedBox;
      object_pair.half_lengths = e;
      object_pair.edge_radius = rho;
      object_pair.bound = e.norm();
      break;
    }
    default:  // sphere (capsules take the mesh path)
      object_pair.shape = PairShape::kSphere;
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
  for (int b = 0; b < static_cast<int>(sys.bodies.size()); ++b) {
    const int f = body_finger_[b];
    for (int l = 0; l < static_cast<int>(hand_.links().size()); ++l) {
      if (sys.link_body[l] != b) continue;
      for (const model::CollisionShape& cs : hand_.links()[l].collisions) {
        const bool tip = cs.name == "fingertip" &&
                         cs.kind == model::CollisionShape::Kind::kSphere && f >= 0 &&
                         hand_.fingers()[f].tip_link == l;
        if (!tip && !cfg_.contact.link_contacts) continue;
        const SurfaceKind kind = tip      ? SurfaceKind::kFingertip
                                 : f >= 0 ? SurfaceKind::kFingerLink
                                          : SurfaceKind::kPalm;
        for (const auto& [p_L, r] : SpheresForShape(cs)) {
          spheres.push_back({sys.bodies[b].getMobilizedBodyIndex(), sys.X_BL[l] * p_L, r, kind, f});
        }
      }
    }
  }
  for (const HandSphere& hs : spheres) {
    ContactPair p = object_pair;
    p.body1 = hs.body;
    p.p1_B = hs.p_B;
    p.r1 = hs.r;
    add(p, hs.kind, hs.finger, SurfaceKind::kObject, mu_.finger_object);
    const bool table = cfg_.contact.fingertip_table_contact &&
                       (hs.kind == SurfaceKind::kFingertip || cfg_.contact.link_table_contact);
    if (table) {
      ContactPair t;
      t.body1 = hs.body;
      t.p1_B = hs.p_B;
      t.r1 = hs.r;
      t.body2 = ground;
      t.shape = PairShape::kTablePlane;
      t.plane_height = cfg_.table_height_m;
      t.modulus_Pa = E_hand_table;
      add(t, hs.kind, hs.finger, SurfaceKind::kTable, mu_.hand_table);
    }
  }
  // Fingertips against the other fingers (frictionless).
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (spheres[i].kind != SurfaceKind::kFingertip) continue;
    for (std::size_t j = 0; j < spheres.size(); ++j) {
      const HandSphere& o = spheres[j];
      if (j == i || o.finger < 0 || o.finger == spheres[i].finger) continue;
      if (o.kind == SurfaceKind::kFingertip && j < i) continue;  // each tip pair once
      ContactPair p;
      p.body1 = spheres[i].body;
      p.p1_B = spheres[i].p_B;
      p.r1 = spheres[i].r;
      p.body2 = o.body;
      p.shape = PairShape::kSphere;
      p.p2_B = o.p_B;
      p.r2 = o.r;
      p.modulus_Pa = E_hand_hand;
      add(p, SurfaceKind::kFingertip, spheres[i].finger, o.kind, 0.0);
    }
  }
  // The object on the table: rim rounding spheres (cylinder), corners (box), or the sphere.
  auto support = [&](const Vec3& p_O, double r, double E) {
    ContactPair t;
    t.body1 = obx;
    t.p1_B = p_O;
    t.r1 = r;
    t.body2 = ground;
    t.shape = PairShape::kTablePlane;
    t.plane_height = cfg_.table_height_m;
    t.modulus_Pa = E;
    add(t, SurfaceKind::kObjectSupport, -1, SurfaceKind::kTable, mu_.object_table);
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
    const Eigen::Vector3d down_O = init_.X_WO.linear().transpose() * Eigen::Vector3d(0, 0, -1);
    const Eigen::Matrix3d R_OT =
        (down_O - Eigen::Vector3d(0, 0, -1)).norm() <= 1e-9
            ? Eigen::Matrix3d::Identity()
            : Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, -1), down_O)
                  .normalized()
                  .toRotationMatrix();
    std::vector<int> supports =
        sys.mesh_proximity->SupportVertices(cfg_.contact.mesh_support_directions, R_OT);
    if (!R_OT.isIdentity(0.0)) {
      // Tilted: also the vertices it rests on (ContactConfig::mesh_rest_support_band_m).
      const std::vector<Eigen::Vector3d>& vs = sys.mesh_proximity->mesh().vertices;
      std::vector<char> used(vs.size(), 0);
      for (const auto& t : sys.mesh_proximity->mesh().triangles) {
        for (int v : t) used[static_cast<std::size_t>(v)] = 1;
      }
      double h_max = -std::numeric_limits<double>::infinity();
      for (std::size_t v = 0; v < vs.size(); ++v) {
        if (used[v]) h_max = std::max(h_max, vs[v].dot(down_O));
      }
      for (std::size_t v = 0; v < vs.size(); ++v) {
        const int iv = static_cast<int>(v);
        if (used[v] && vs[v].dot(down_O) >= h_max - cfg_.contact.mesh_rest_support_band_m &&
            std::find(supports.begin(), supports.end(), iv) == supports.end()) {
          supports.push_back(iv);
        }
      }
    }
    for (int v : supports) {
      support(ToVec3(sys.mesh_proximity->InscribedCentre(v, rho)), rho, E_support);
    }
  } else if (prim.kind == model::Primitive::Kind::kCylinder) {
    const double R = prim.radius_m, h = 0.5 * prim.height_m;
    const int k = cfg_.contact.cylinder_rim_points;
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
            CombinedModulus(cfg_.contact.object_modulus_Pa, cfg_.contact.table_modulus_Pa));
  }
}

// Movable joints in the same finger chain, or coupled, share a block (union–find).
std::vector<JointBlock> PlantBuilder::JointBlocks() const {
  const PlantSystem& sys = *sys_;
  const auto& joints = hand_.joints();
  std::vector<JointBlock> blocks;
  {
    // Movable joints in the same finger chain, or coupled, share a block (union–find).
    const int nj = static_cast<int>(joints.size());
    model::internal::DisjointSets sets(static_cast<std::size_t>(nj));
    auto find = [&](int a) { return sets.Find(a); };
    auto join = [&](int a, int b) { sets.Union(a, b); };
    for (const model::Finger& f : hand_.fingers()) {
      int prev = -1;
      for (int j : f.chain) {
        if (sys.joint_body[j] < 0) continue;
        if (prev >= 0) join(prev, j);
        prev = j;
      }
    }
    for (int j = 0; j < nj; ++j) {
      if (sys.joint_body[j] < 0 || !joints[j].is_mimic) continue;
      join(j, hand_.FindJoint(hand_.coordinate_joint(joints[j].coordinate).name).value());
    }
    std::vector<int> block_of(nj, -1);
    std::vector<std::vector<int>> columns;  // per block: hand coordinate per column, −1 wire
    for (int j = 0; j < nj; ++j) {
      if (sys.joint_body[j] < 0) continue;
      const int root = find(j);
      if (block_of[root] < 0) {
        block_of[root] = static_cast<int>(blocks.size());
        blocks.emplace_back();
        columns.emplace_back();
      }
      const int b = block_of[root];
      JointBlock& blk = blocks[b];
      const model::Joint& joint = joints[j];
      const bool own_column = joint.is_mimic && ref_.coupling == CouplingModel::kElasticWire;
      int col = -1;
      if (!own_column) {
        for (int c = 0; c < static_cast<int>(columns[b].size()); ++c) {
          if (columns[b][c] == joint.coordinate) col = c;
        }
      }
      if (col < 0) {
        col = static_cast<int>(columns[b].size());
        columns[b].push_back(own_column ? -1 : joint.coordinate);
        blk.armature.push_back(own_column ? 0.0 : cfg_.actuator.rotor_inertia_kg_m2);
      }
      blk.mob.push_back(sys.bodies[sys.joint_body[j]].getMobilizedBodyIndex());
      blk.column.push_back(col);
      blk.g.push_back(own_column ? 1.0 : joint.mimic_multiplier);
    }
  }
  return blocks;
}

// The drives and the coupled-joint blocks (the hand subsystem), the joint forces (wires,
// stops), the plant's contact element, gravity.
void PlantBuilder::AddDrivesAndForces(int pool_slots) {
  PlantSystem& sys = *sys_;
  // The drives (each coordinate's lead mobilizer and effort limit) and the coupled-joint blocks.
  const int n = hand_.num_coordinates();
  std::vector<MobilizedBodyIndex> lead;
  std::vector<double> effort;
  for (int k = 0; k < n; ++k) {
    const int j = hand_.FindJoint(hand_.coordinate_joint(k).name).value();
    lead.push_back(sys.bodies[sys.joint_body[j]].getMobilizedBodyIndex());
    effort.push_back(hand_.effort_limits()[k]);
  }
  const std::vector<JointBlock> blocks = JointBlocks();
  num_frictional_ = static_cast<int>(std::count_if(
      sys.pairs.begin(), sys.pairs.end(), [](const ContactPair& p) { return p.mu > 0.0; }));
  if (!sys.plant_contact) num_frictional_ = 0;
  lazy_ = sys.plant_contact && ref_.lazy_bristle_states;
  pool_slots_ = lazy_ ? std::clamp(pool_slots, 1, std::max(1, num_frictional_)) : 0;
  num_z_ = kBristleStates * (lazy_ ? pool_slots_ : num_frictional_);
  auto* guts = new HandGuts(&sys.matter, cfg_.actuator, lead, effort, blocks, num_z_);
  guts->set_has_contact_model(sys.plant_contact);
  // Without a Simbody constraint on the hand its forward dynamics is replaced anyway: lock the
  // hand at zero acceleration and take the prescribed-motion forces (sim/plant_internal.h).
  const bool lock_hand =
      ref_.prescribe_hand_accelerations &&
      (ref_.coupling == CouplingModel::kProjected || ref_.coupling == CouplingModel::kElasticWire);
  guts->set_hand_locked(lock_hand);
  sys.drives = std::make_unique<HandSubsystem>(sys.system, guts);
  SimTK::Force::Custom(
      sys.forces,
      new JointForceImpl(&sys.matter, wires_, ref_.wire_stiffness_N_m_per_rad,
                         ref_.wire_damping_N_m_s_per_rad, stops_,
                         cfg_.joint_limit_stiffness_N_m_per_rad, cfg_.joint_limit_dissipation));
  if (sys.plant_contact) {
    FrictionParams fp;
    fp.stiffness_ratio = cfg_.contact.tangential_stiffness_ratio;
    fp.damping_time_s = cfg_.contact.tangential_damping_time_s;
    fp.relaxation_time_s = cfg_.contact.friction_relaxation_time_s;
    fp.torsion_scale = cfg_.contact.patch_torsion_scale;
    sys.contact_force =
        new ContactForceImpl(&sys.matter, sys.drives.get(), sys.pairs, fp, cfg_.gravity_m_per_s2);
    SimTK::Force::Custom(sys.forces, sys.contact_force);
  }
  if (cfg_.gravity_m_per_s2 > 0.0 && !sys.plant_contact) {  // the plant's element applies it itself
    SimTK::Force::Gravity(sys.forces, sys.matter, -SimTK::ZAxis, cfg_.gravity_m_per_s2);
  }
}

State PlantBuilder::InitialState(const model::HandVector& q0) {
  PlantSystem& sys = *sys_;
  // Joints at q0 at rest, object at X_WO.
  const int num_bodies = static_cast<int>(body_finger_.size());
  const bool lock_hand = sys.drives->guts().hand_locked();
  sys.system.realizeTopology();
  State s = sys.system.getDefaultState();
  if (lock_hand) {
    for (std::size_t b = 1; b < sys.bodies.size(); ++b)
      sys.bodies[b].lock(s, SimTK::Motion::Acceleration);
  }
  sys.SetJointQs(hand_, s, q0);
  sys.object_body.setQToFitTransform(s, ToTransform(init_.X_WO));
  if (sys.plant_contact && num_z_ > 0) {
    // Simbody's error norm is the RMS over z. Lazy states: weights sqrt(pool / all) give the
    // norm of the always-on states (the states left out are exactly 0 and have no error). The
    // twist θ [rad] is weighed by the arc it turns at a 1 mm patch radius (1e-3 m/rad; the
    // fingertips' Hertz radius is 1–1.5 mm at 1–2 N), so an error of both bristles counts alike.
    const double w =
        lazy_ ? std::sqrt(static_cast<double>(pool_slots_) / static_cast<double>(num_frictional_))
              : 1.0;
    Vector weights(num_z_, w);
    for (int k = 3; k < num_z_; k += kBristleStates) weights[k] = 1e-3 * w;
    s.updZWeights() = weights;
  }
  // Surface roles in the tracker's numbering: bodies in MobilizedBodyIndex order, then surfaces
  // in the order they were added.
  if (!sys.plant_contact) {
    std::vector<std::pair<int, int>> order;  // (mobilized body index, pending slot)
    for (int b = 0; b < num_bodies; ++b)
      order.emplace_back(static_cast<int>(sys.bodies[b].getMobilizedBodyIndex()), b);
    order.emplace_back(static_cast<int>(sys.object_body.getMobilizedBodyIndex()), num_bodies);
    std::sort(order.begin(), order.end());
    // Ground (index 0) carries the table and comes first.
    sys.surface_role.emplace_back(SurfaceKind::kTable, -1);
    for (const auto& [mbx, slot] : order) {
      for (const auto& role : pending_roles_[slot]) sys.surface_role.push_back(role);
    }
  }
  // The arm's prescribed motion applied to the initial state, so that the palm stands where the
  // arm puts it from t = 0 (the hand-object gap at the trial start, Trials' start_overlap check,
  // measures this state with or without the lazy pool).
  sys.system.realize(s, Stage::Time);
  sys.system.prescribeQ(s);
  sys.system.realize(s, Stage::Position);
  sys.system.prescribeU(s);
  return s;
}

// The integrator: kAuto resolved (sim/plant_reference.h).
void PlantBuilder::ChooseIntegrator() {
  const bool lock_hand = sys_->drives->guts().hand_locked();
  IntegratorKind kind = ref_.integrator;
  if (kind == IntegratorKind::kAuto) {
    kind = !sys_->plant_contact ? IntegratorKind::kCPodes
           : lock_hand          ? IntegratorKind::kPlantRungeKutta3
                                : IntegratorKind::kRungeKutta3;
  }
  sys_->integrator = kind;
}

}  // namespace vsg::sim::internal
