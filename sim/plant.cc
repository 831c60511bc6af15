// The Simbody plant: configuration checks, the run (integrator, bristle slots, sensing) and the
// public API. Building the Simbody system is in sim/plant_builder.cc, its elements in
// sim/plant_drives.cc and sim/plant_stepper.cc. Compiled as C++17 without NDEBUG (see
// sim/CMakeLists.txt).
#include "sim/plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/validate.h"
#include "sim/plant_impl.h"
#include "sim/plant_internal.h"

namespace vsg::sim {

namespace internal {

Rotation ToRotation(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return Rotation(m);  // re-orthonormalises
}
Eigen::Matrix3d ToEigen(const Rotation& R) {
  const SimTK::Mat33& M = R.asMat33();
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = M(i, j);
  return m;
}
Eigen::Isometry3d ToIsometry(const Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = ToEigen(X.R());
  out.translation() = ToEigen(X.p());
  return out;
}

bool AllFinite(const Vector& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

[[noreturn]] void Bad(const std::string& what) { throw std::invalid_argument(what); }

std::string_view ToString(CouplingModel model) { return kCouplingModelNames.Name(model); }

void ReferenceOptions::Validate() const {
  model::RequirePositive("ReferenceOptions", "wire_stiffness_N_m_per_rad",
                         wire_stiffness_N_m_per_rad, model::CheckMessage::kRule);
  model::RequireNonNegative("ReferenceOptions", "wire_damping_N_m_s_per_rad",
                            wire_damping_N_m_s_per_rad, model::CheckMessage::kRule);
  model::RequirePositive("ReferenceOptions", "transition_velocity_m_per_s",
                         transition_velocity_m_per_s, model::CheckMessage::kRule);
  model::RequirePositive("ReferenceOptions", "mesh_cell_m", mesh_cell_m,
                         model::CheckMessage::kRule);
  model::RequirePositive("ReferenceOptions", "mesh_thickness_m", mesh_thickness_m,
                         model::CheckMessage::kRule);
}

const ReferenceOptions& Reference(const PlantConfig& cfg) {
  static const ReferenceOptions kProduct;
  return cfg.reference ? *cfg.reference : kProduct;
}

PlantConfig WithReference(PlantConfig cfg, const ReferenceOptions& options) {
  cfg.reference = std::make_shared<const ReferenceOptions>(options);
  return cfg;
}
}  // namespace internal

using namespace internal;  // NOLINT: the Simbody names of plant_internal.h

// ---------------------------------------------------------------------------------------------

void ContactConfig::Validate() const {
  model::RequirePositive("ContactConfig", "hand_modulus_Pa", hand_modulus_Pa,
                         model::CheckMessage::kRule);
  model::RequirePositive("ContactConfig", "object_modulus_Pa", object_modulus_Pa,
                         model::CheckMessage::kRule);
  model::RequirePositive("ContactConfig", "table_modulus_Pa", table_modulus_Pa,
                         model::CheckMessage::kRule);
  model::RequirePositive("ContactConfig", "support_modulus_Pa", support_modulus_Pa,
                         model::CheckMessage::kRule);
  model::RequireNonNegative("ContactConfig", "dissipation_s_per_m", dissipation_s_per_m,
                            model::CheckMessage::kRule);
  model::RequireNonNegative("ContactConfig", "tangential_stiffness_ratio",
                            tangential_stiffness_ratio, model::CheckMessage::kRule);
  model::RequireNonNegative("ContactConfig", "tangential_damping_time_s", tangential_damping_time_s,
                            model::CheckMessage::kRule);
  model::RequirePositive("ContactConfig", "friction_relaxation_time_s", friction_relaxation_time_s,
                         model::CheckMessage::kRule);
  if (!std::isfinite(friction)) Bad("contact.friction must be finite");
  if (!std::isfinite(finger_object_friction)) Bad("contact.finger_object_friction must be finite");
  if (!std::isfinite(object_table_friction)) Bad("contact.object_table_friction must be finite");
  if (!std::isfinite(hand_table_friction)) Bad("contact.hand_table_friction must be finite");
  if (!(patch_torsion_scale >= 0.0) || !(patch_torsion_scale <= 1.0)) {
    Bad("contact.patch_torsion_scale must be in [0, 1] (got " +
        std::to_string(patch_torsion_scale) + ")");
  }
  model::RequirePositive("ContactConfig", "edge_radius_m", edge_radius_m,
                         model::CheckMessage::kRule);
  if (cylinder_rim_points < 3) {
    Bad("contact.cylinder_rim_points must be >= 3 (got " + std::to_string(cylinder_rim_points) +
        ")");
  }
  if (!(mesh_rest_support_band_m > 0.0) || !(mesh_rest_support_band_m <= 0.01)) {
    Bad("contact.mesh_rest_support_band_m must be in (0, 0.01] m (got " +
        std::to_string(mesh_rest_support_band_m) + ")");
  }
  if (mesh_support_directions < 4) {
    Bad("contact.mesh_support_directions must be >= 4 (got " +
        std::to_string(mesh_support_directions) + ")");
  }
}

PairFrictions PairFriction(const ContactConfig& contact, double object_friction) {
  const double fallback = contact.friction > 0.0 ? contact.friction : object_friction;
  auto pick = [&](double own) { return own > 0.0 ? own : fallback; };
  PairFrictions p;
  p.finger_object = pick(contact.finger_object_friction);
  p.object_table = pick(contact.object_table_friction);
  p.hand_table = pick(contact.hand_table_friction);
  model::RequirePositive("PairFrictions", "finger_object (the contact's or the object's friction)",
                         p.finger_object, model::CheckMessage::kRule);
  model::RequirePositive("PairFrictions", "object_table (the contact's or the object's friction)",
                         p.object_table, model::CheckMessage::kRule);
  model::RequirePositive("PairFrictions", "hand_table (the contact's or the object's friction)",
                         p.hand_table, model::CheckMessage::kRule);
  return p;
}

SurfaceFrictions SimbodySurfaceFrictions(const PairFrictions& pairs, bool separate_support) {
  // x = 1/μ per surface; each pair asks x₁ + x₂ = 2/μ₁₂.
  const double a = 2.0 / pairs.finger_object;  // x_hand + x_object
  const double b = 2.0 / pairs.object_table;   // x_support + x_table
  const double c = 2.0 / pairs.hand_table;     // x_hand + x_table
  double x_hand = 0.0;
  if (separate_support) {
    // x_object = a − x_hand > 0, x_table = c − x_hand > 0, x_support = b − c + x_hand > 0.
    const double lo = std::max(0.0, c - b), hi = std::min(a, c);
    x_hand = 0.5 * (lo + hi);
    if (!(hi > lo)) x_hand = -1.0;
  } else {
    // Three surfaces, three pairs (object = support): the unique solution.
    x_hand = 0.5 * (a + c - b);
  }
  SurfaceFrictions s;
  const double x_object = a - x_hand, x_table = c - x_hand;
  const double x_support = separate_support ? b - x_table : x_object;
  if (!(x_hand > 0.0) || !(x_object > 0.0) || !(x_table > 0.0) || !(x_support > 0.0)) {
    std::ostringstream m;
    m << "contact friction: Simbody's contact (ContactEngine::kSimbody) combines the two "
         "surfaces' coefficients of a pair as 2 mu1 mu2 / (mu1 + mu2), and no positive "
         "per-surface coefficients give finger-object "
      << pairs.finger_object << ", object-table " << pairs.object_table << ", hand-table "
      << pairs.hand_table
      << (separate_support ? "" : " (the object touches the hand and the table with one surface)")
      << "; use the plant's contact or closer values";
    Bad(m.str());
  }
  s.hand = 1.0 / x_hand;
  s.object = 1.0 / x_object;
  s.support = 1.0 / x_support;
  s.table = 1.0 / x_table;
  return s;
}

void ActuatorConfig::Validate() const {
  model::RequireNonNegative("ActuatorConfig", "rotor_inertia_kg_m2", rotor_inertia_kg_m2,
                            model::CheckMessage::kRule);
  model::RequireNonNegative("ActuatorConfig", "viscous_friction_N_m_s_per_rad",
                            viscous_friction_N_m_s_per_rad, model::CheckMessage::kRule);
  model::RequireNonNegative("ActuatorConfig", "coulomb_friction_N_m", coulomb_friction_N_m,
                            model::CheckMessage::kRule);
  model::RequirePositive("ActuatorConfig", "coulomb_velocity_rad_per_s", coulomb_velocity_rad_per_s,
                         model::CheckMessage::kRule);
  model::RequireNonNegative("ActuatorConfig", "torque_noise_N_m", torque_noise_N_m,
                            model::CheckMessage::kRule);
  model::RequirePositive("ActuatorConfig", "observer_bandwidth_rad_per_s",
                         observer_bandwidth_rad_per_s, model::CheckMessage::kRule);
}

void PlantConfig::Validate() const {
  contact.Validate();
  actuator.Validate();
  model::RequirePositive("PlantConfig", "joint_limit_stiffness_N_m_per_rad",
                         joint_limit_stiffness_N_m_per_rad, model::CheckMessage::kRule);
  model::RequireNonNegative("PlantConfig", "joint_limit_dissipation", joint_limit_dissipation,
                            model::CheckMessage::kRule);
  model::RequirePositive("PlantConfig", "control_period_s", control_period_s,
                         model::CheckMessage::kRule);
  model::RequirePositive("PlantConfig", "integrator_accuracy", integrator_accuracy,
                         model::CheckMessage::kRule);
  if (max_steps_per_tick < 1) {
    Bad("max_steps_per_tick must be >= 1 (got " + std::to_string(max_steps_per_tick) + ")");
  }
  if (bristle_pool_pairs < 1) {
    Bad("bristle_pool_pairs must be >= 1 (got " + std::to_string(bristle_pool_pairs) + ")");
  }
  model::RequireNonNegative("PlantConfig", "gravity_m_per_s2", gravity_m_per_s2,
                            model::CheckMessage::kRule);
  if (!std::isfinite(table_height_m)) Bad("table_height_m must be finite");
  if (reference) reference->Validate();
}

Plant::Impl::Impl(const model::Hand& h, const model::Object& o, const PlantConfig& c,
                  const PlantInitialState& init, int pool_slots)
    : hand(h), object(o), cfg(c), initial(init), arm(init.X_WH.translation()), rng(c.noise_seed) {
  internal::BuiltPlant built =
      internal::PlantBuilder(hand, object, cfg, initial, &arm).Build(pool_slots);
  sys = std::move(built.system);
  bristles = std::move(built.pool);
  MakeIntegrator();
  // Slots for the pairs within reach at the start.
  if (bristles.lazy() && !UpdateBristleSlots(built.state, false)) {
    pool_overflow = true;  // Plant's constructor builds again with a larger pool
    return;
  }
  InitializeIntegrator(built.state);
  tau_ext_filtered.setZero(hand.num_coordinates());
  if (sys->tracker.getNumSurfaces() != static_cast<int>(sys->surface_role.size())) {
    Bad("internal: contact surface bookkeeping mismatch");
  }
  Sample();
}

void Plant::Impl::MakeIntegrator() {
  switch (sys->integrator) {
    case IntegratorKind::kPlantRungeKutta3:
      stepper = MakeStepper();
      break;
    case IntegratorKind::kRungeKuttaMerson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys->system);
      break;
    case IntegratorKind::kRungeKutta3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(sys->system);
      break;
    case IntegratorKind::kSemiExplicitEuler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(sys->system);
      break;
    case IntegratorKind::kAuto:
    case IntegratorKind::kCPodes:
      integ = std::make_unique<SimTK::CPodesIntegrator>(sys->system, SimTK::CPodes::BDF,
                                                        SimTK::CPodes::Newton);
      break;
  }
  if (integ) {
    integ->setAccuracy(cfg.integrator_accuracy);
    integ->setAllowInterpolation(false);
    integ->setInternalStepLimit(static_cast<int>(std::min<long>(cfg.max_steps_per_tick, 1L << 30)));
  }
}

void Plant::Impl::InitializeIntegrator(const State& s) {
  if (stepper) {
    stepper->Initialize(s, cfg.control_period_s);
  } else {
    integ->initialize(s);
  }
}

std::unique_ptr<internal::PlantStepper> Plant::Impl::MakeStepper() const {
  if (!sys->drives->guts().hand_locked()) {
    Bad("ReferenceOptions.integrator kPlantRungeKutta3 (and its inverse-dynamics derivative) "
        "needs the locked hand: ReferenceOptions.prescribe_hand_accelerations with coupling "
        "projected or elastic_wire");
  }
  return std::make_unique<internal::PlantStepper>(
      sys->system, sys->matter, sys->drives->guts(), arm, sys->bodies[0].getMobilizedBodyIndex(),
      sys->object_body.getMobilizedBodyIndex(), cfg.integrator_accuracy);
}

void Plant::Impl::Sample() {
  const State& s = state();
  sys->system.realize(s, Stage::Dynamics);
  const HandGuts& g = sys->drives->guts();
  const int n = g.n();
  sample.t_s = s.getTime();
  sample.q.resize(n);
  sample.qd.resize(n);
  sample.tau_sensor.resize(n);
  sample.tau_applied.resize(n);
  const double sigma = cfg.actuator.torque_noise_N_m;
  // The state's contiguous q, u and command (one lookup each, not one per coordinate).
  const double* q_all = s.getQ().getContiguousScalarData();
  const double* u_all = s.getU().getContiguousScalarData();
  const double* cmd = g.Command(s).getContiguousScalarData();
  for (int k = 0; k < n; ++k) {
    const double q = g.indexed() ? q_all[g.lead_q(k)] : g.LinkQ(s, k);
    const double u = g.indexed() ? u_all[g.lead_u(k)] : g.LinkU(s, k);
    sample.q[k] = q;
    const double qd_before = tick > 0 ? sample.qd[k] : u;
    sample.qd[k] = u;
    const double mean_qdd = (u - qd_before) / cfg.control_period_s;
    // The sensor: g.SensorTorque with the values read above.
    sample.tau_sensor[k] = g.DriveTorque(cmd[k], u, k) -
                           cfg.actuator.rotor_inertia_kg_m2 * mean_qdd + sigma * normal(rng);
    sample.tau_applied[k] = g.Saturate(cmd[k], k);
  }
  Summarize();
  sample.tau_ext_estimate.resize(n);
  for (int k = 0; k < n; ++k) sample.tau_ext_estimate[k] = tau_ext_filtered[k] + sigma * normal(rng);
}

void Plant::Impl::Summarize() {
  const State& s = state();
  sys->system.realize(s, Stage::Dynamics);
  // Every tick: the buffers keep their sizes (no allocation after the first tick).
  summary.finger_force_N.assign(hand.num_fingers(), 0.0);
  summary.finger_normal_force_N.assign(hand.num_fingers(), 0.0);
  summary.palm_force_N = summary.object_table_force_N = summary.hand_table_force_N = 0.0;
  summary.num_contacts = 0;
  SimTK::Vector_<SpatialVec>& F_hand = F_hand_scratch;
  F_hand.resize(sys->matter.getNumBodies());
  F_hand.setToZero();
  finger_sum_scratch.assign(hand.num_fingers(), Vec3(0));
  finger_point_sum_scratch.assign(hand.num_fingers(), Vec3(0));
  finger_weight_scratch.assign(hand.num_fingers(), 0.0);
  if (sys->plant_contact) {
    SummarizePlant(F_hand);
  } else {
    SummarizeSimbody(F_hand);
  }
  for (const ExternalForce& e : external_forces) {
    if (e.body < 0) continue;  // on the object: not a force on the hand
    const MobilizedBody& mb = sys->bodies[e.body];
    const Vec3 r = mb.getBodyRotation(s) * e.p_B;
    F_hand[mb.getMobilizedBodyIndex()] += SpatialVec(r % e.f_G, e.f_G);
  }
  // True external joint torque: Jᵀ F over all mobilities, folded into actuated coordinates.
  Vector& f_u = f_u_scratch;
  sys->matter.multiplyBySystemJacobianTranspose(s, F_hand, f_u);
  const int n = hand.num_coordinates();
  model::HandVector tau_ext = model::HandVector::Zero(n);
  for (int j = 0; j < static_cast<int>(hand.joints().size()); ++j) {
    if (sys->joint_body[j] < 0) continue;
    const model::Joint& joint = hand.joints()[j];
    const MobilizedBody& mb = sys->bodies[sys->joint_body[j]];
    tau_ext[joint.coordinate] += joint.mimic_multiplier * f_u[mb.getFirstUIndex(s)];
  }
  const double alpha = 1.0 - std::exp(-cfg.actuator.observer_bandwidth_rad_per_s *
                                      cfg.control_period_s);
  tau_ext_filtered += alpha * (tau_ext - tau_ext_filtered);
}

void Plant::Impl::SummarizeFingerForces() {
  const int nf = hand.num_fingers();
  summary.finger_force_W_N.resize(static_cast<std::size_t>(nf));
  summary.finger_contact_point_W_m.resize(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const Vec3& F = finger_sum_scratch[f];
    summary.finger_force_W_N[f] = Eigen::Vector3d(F[0], F[1], F[2]);
    const double w = finger_weight_scratch[f];
    const Vec3 p = w > 0.0 ? finger_point_sum_scratch[f] / w : Vec3(0);
    summary.finger_contact_point_W_m[f] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
}

void Plant::Impl::SummarizePlant(SimTK::Vector_<SpatialVec>& F_hand) {
  const State& s = state();
  const internal::ContactCache& cache = sys->drives->guts().Cache(s);
  std::vector<Vec3>& finger_sum = finger_sum_scratch;
  const Transform* X = internal::BodyTransforms(sys->matter, s);
  for (std::size_t i = 0; i < sys->pairs.size(); ++i) {
    const internal::PairResult& r = cache.pairs[i];
    if (!r.active) continue;
    ++summary.num_contacts;
    const internal::ContactPair& p = sys->pairs[i];
    const internal::PairRole& role = sys->pair_roles[i];
    // Forces on hand bodies (for the external-torque observer): body 1, and body 2 if a hand.
    auto on_hand = [&](MobilizedBodyIndex b, const Vec3& F) {
      const Vec3 rr =
          r.p_G -
          (X != nullptr ? X[b].p() : sys->matter.getMobilizedBody(b).getBodyOriginLocation(s));
      F_hand[b] += SpatialVec(rr % F, F);
    };
    if (IsHand(role.kind1)) on_hand(p.body1, r.F1_G);
    if (IsHand(role.kind2)) on_hand(p.body2, -r.F1_G);
    if (role.kind2 == SurfaceKind::kObject) {  // hand sphere on the object: F1 is the object's push
      if (role.kind1 == SurfaceKind::kPalm) {
        summary.palm_force_N += r.F1_G.norm();
      } else if (role.finger1 >= 0) {
        finger_sum[role.finger1] += r.F1_G;
        summary.finger_normal_force_N[role.finger1] += r.normal_N;
        const double w = r.F1_G.norm();
        finger_point_sum_scratch[role.finger1] += w * r.p_G;
        finger_weight_scratch[role.finger1] += w;
      }
    } else if (role.kind2 == SurfaceKind::kTable) {
      if (IsObject(role.kind1)) {
        summary.object_table_force_N += r.normal_N;
      } else {
        summary.hand_table_force_N += r.normal_N;
      }
    }
  }
  for (int f = 0; f < hand.num_fingers(); ++f) summary.finger_force_N[f] = finger_sum[f].norm();
  SummarizeFingerForces();
}

void Plant::Impl::SummarizeSimbody(SimTK::Vector_<SpatialVec>& F_hand) {
  const State& s = state();
  std::vector<Vec3>& finger_sum = finger_sum_scratch;
  const SimTK::ContactSnapshot& snap = sys->tracker.getActiveContacts(s);
  const int nf = sys->contact.getNumContactForces(s);
  summary.num_contacts = nf;
  const auto is_object = IsObject;
  const auto is_hand = IsHand;
  for (int i = 0; i < nf; ++i) {
    const SimTK::ContactForce& cf = sys->contact.getContactForce(s, i);
    const SimTK::Contact& c = snap.getContactById(cf.getContactId());
    const int s1 = c.getSurface1(), s2 = c.getSurface2();
    const auto [k1, f1] = sys->surface_role[s1];
    const auto [k2, f2] = sys->surface_role[s2];
    const Vec3 F2 = cf.getForceOnSurface2()[1];  // on surface 2, in G
    // Normal direction (surface 1 → 2) for point contacts.
    Vec3 n_G(0);
    if (SimTK::CircularPointContact::isInstance(c)) {
      const MobilizedBody& mb1 = sys->tracker.getMobilizedBody(SimTK::ContactSurfaceIndex(s1));
      const Transform X_GS1 = mb1.getBodyTransform(s) * sys->tracker.getContactSurfaceTransform(
                                                            SimTK::ContactSurfaceIndex(s1));
      n_G = X_GS1.R() * Vec3(SimTK::CircularPointContact::getAs(c).getNormal());
    }
    const double fn = n_G.norm() > 0.0 ? std::abs(~F2 * n_G) : F2.norm();
    // Forces on hand bodies (for the external-torque observer).
    for (int side = 0; side < 2; ++side) {
      const int sx = side == 0 ? s1 : s2;
      const SurfaceKind k = side == 0 ? k1 : k2;
      if (!is_hand(k)) continue;
      const MobilizedBody& mb = sys->tracker.getMobilizedBody(SimTK::ContactSurfaceIndex(sx));
      const Vec3 F = side == 0 ? Vec3(-F2) : F2;
      const Vec3 M = side == 0 ? Vec3(-cf.getForceOnSurface2()[0]) : cf.getForceOnSurface2()[0];
      const Vec3 r = cf.getContactPoint() - mb.getBodyOriginLocation(s);
      F_hand[mb.getMobilizedBodyIndex()] += SpatialVec(M + r % F, F);
    }
    const bool obj1 = is_object(k1), obj2 = is_object(k2);
    if (obj1 != obj2) {
      const SurfaceKind other = obj1 ? k2 : k1;
      const int finger = obj1 ? f2 : f1;
      const Vec3 F_on_other = obj1 ? F2 : Vec3(-F2);
      if (other == SurfaceKind::kTable) {
        summary.object_table_force_N += fn;
      } else if (other == SurfaceKind::kPalm) {
        summary.palm_force_N += F_on_other.norm();
      } else if (finger >= 0) {
        finger_sum[finger] += F_on_other;
        summary.finger_normal_force_N[finger] += fn;
        const double w = F_on_other.norm();
        finger_point_sum_scratch[finger] += w * cf.getContactPoint();
        finger_weight_scratch[finger] += w;
      }
    } else if ((k1 == SurfaceKind::kTable && is_hand(k2)) ||
               (k2 == SurfaceKind::kTable && is_hand(k1))) {
      summary.hand_table_force_N += fn;
    }
  }
  for (int f = 0; f < hand.num_fingers(); ++f) summary.finger_force_N[f] = finger_sum[f].norm();
  SummarizeFingerForces();
}

// ---------------------------------------------------------------------------------------------
Plant::Plant(const model::Hand& hand, const model::Object& object, const PlantConfig& config,
             const PlantInitialState& initial) {
  for (int pool = config.bristle_pool_pairs;; pool *= 2) {
    impl_ = std::make_unique<Impl>(hand, object, config, initial, pool);
    if (!impl_->pool_overflow) break;
  }
}

// ---------------------------------------------------------------------------------------------
bool Plant::Impl::UpdateBristleSlots(const State& s, bool release) {
  if (!bristles.lazy()) return true;
  sys->system.realize(s, Stage::Velocity);  // a no-op after a step; needed after a restart
  const Transform* X = internal::BodyTransforms(sys->matter, s);
  const SpatialVec* V = internal::BodyVelocities(sys->matter, s);
  std::vector<Transform> X_copy;
  std::vector<SpatialVec> V_copy;
  if (X == nullptr || V == nullptr) {  // not one array each: copy body by body
    for (MobilizedBodyIndex b(0); b < sys->matter.getNumBodies(); ++b) {
      X_copy.push_back(sys->matter.getMobilizedBody(b).getBodyTransform(s));
      V_copy.push_back(sys->matter.getMobilizedBody(b).getBodyVelocity(s));
    }
    X = X_copy.data();
    V = V_copy.data();
  }
  const HandGuts& g = sys->drives->guts();
  const Vector& z = g.Z(s);
  const bool fits =
      bristles.Update(X, V, sys->contact_force->upd_pairs(), sys->contact_force->groups(),
                      z.size() > 0 ? &z[0] : nullptr, release);
  if (!bristles.to_zero().empty()) {
    // A free slot holds exactly 0 (the next pair to take it starts unstretched).
    Vector& zs = g.UpdZ(upd_state());
    for (int offset : bristles.to_zero()) {
      for (int k = 0; k < internal::kBristleStates; ++k) zs[offset + k] = 0.0;
    }
  }
  return fits;
}

void Plant::Impl::AdoptRunState(const Impl& old, bool pool_grown) {
  arm = old.arm;
  // Slots: the old mapping, the new slots free (the plant's contact element only: Simbody's
  // contact keeps no slots).
  const bool both = sys->contact_force != nullptr && old.sys->contact_force != nullptr;
  bristles.Adopt(old.bristles, both ? &old.sys->contact_force->pairs() : nullptr,
                 both ? &sys->contact_force->upd_pairs() : nullptr, pool_grown);
  // Simbody state: time, q, u, z, the torque command and the external forces.
  const State& os = old.state();
  State s = state();
  s.updTime() = os.getTime();
  s.updQ() = os.getQ();
  s.updU() = os.getU();
  Vector z(s.getZ().size(), 0.0);  // the lazy pool's slots (or every pair's states)
  const Vector& oz = os.getZ();
  if (oz.size() > z.size()) Bad("internal: a plant cannot take over a larger bristle state");
  for (int k = 0; k < oz.size(); ++k) z[k] = oz[k];
  s.updZ() = z;
  sys->drives->guts().UpdCommand(s) = old.sys->drives->guts().Command(os);
  external_forces = old.external_forces;
  // A force on a body point is re-expressed through the body's pose: Stage::Position first.
  sys->system.realize(s, Stage::Position);
  sys->external.clearAllBodyForces(s);
  for (const ExternalForce& e : external_forces) {
    sys->external.addForceToBodyPoint(s, e.body < 0 ? sys->object_body : sys->bodies[e.body], e.p_B,
                                      e.f_G);
  }
  InitializeIntegrator(s);
  // A fresh fork answers pose queries and takes forces before its first step.
  sys->system.realize(state(), Stage::Position);
  // The step size carries over: a fork continues as the original would.
  if (stepper && old.stepper) stepper->set_step_size_s(old.stepper->step_size_s());
  // Counters and sensing.
  tick = old.tick;
  restarts = old.restarts + 1;
  diverged = old.diverged;
  last_error = old.last_error;
  rng = old.rng;
  normal = old.normal;
  sample = old.sample;
  summary = old.summary;
  tau_ext_filtered = old.tau_ext_filtered;
  base.steps = old.base.steps + old.IntegratorSteps();
  base.realizations = old.base.realizations + old.IntegratorEvaluations();
  base.error_test_failures = old.base.error_test_failures + old.IntegratorErrorTestFailures();
  base.convergence_failures = old.base.convergence_failures + old.IntegratorConvergenceFailures();
  base.bristle_misses = old.base.bristle_misses +
                        (old.sys->contact_force != nullptr ? old.sys->contact_force->misses() : 0);
}

Plant::Plant(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Plant::~Plant() = default;

std::unique_ptr<Plant> Plant::Fork() const {
  const Impl& old = *impl_;
  auto copy = std::make_unique<Impl>(old.hand, old.object, old.cfg, old.initial, old.pool_slots());
  copy->AdoptRunState(old, /*pool_grown=*/false);
  return std::unique_ptr<Plant>(new Plant(std::move(copy)));
}

double Plant::CalcHandObjectGap() const { return CalcNearestHandPart().gap_m; }

Plant::NearestHandPart Plant::CalcNearestHandPart() const {
  const Impl& m = *impl_;
  NearestHandPart out;
  if (!m.sys->plant_contact) {
    out.gap_m = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const State& s = m.state();
  m.sys->system.realize(s, Stage::Position);
  const Transform* X = internal::BodyTransforms(m.sys->matter, s);
  std::vector<Transform> copy;
  if (X == nullptr) {  // not one array: copy body by body
    for (SimTK::MobilizedBodyIndex b(0); b < m.sys->matter.getNumBodies(); ++b) {
      copy.push_back(m.sys->matter.getMobilizedBody(b).getBodyTransform(s));
    }
    X = copy.data();
  }
  double gap = std::numeric_limits<double>::infinity();
  int nearest = -1;
  for (std::size_t i = 0; i < m.sys->pairs.size(); ++i) {
    const internal::PairRole& role = m.sys->pair_roles[i];
    if (internal::IsHand(role.kind1) && internal::IsObject(role.kind2)) {
      const double g = internal::PairGap(X, m.sys->pairs[i]);
      if (g < gap) {
        gap = g;
        nearest = static_cast<int>(i);
      }
    }
  }
  out.gap_m = gap;
  if (nearest >= 0) {
    const internal::PairRole& role = m.sys->pair_roles[static_cast<std::size_t>(nearest)];
    const std::string finger =
        role.finger1 >= 0 ? m.hand.fingers()[static_cast<std::size_t>(role.finger1)].name : "";
    switch (role.kind1) {
      case internal::SurfaceKind::kFingertip:
        out.part = finger + " fingertip";
        break;
      case internal::SurfaceKind::kFingerLink:
        out.part = finger + " link";
        break;
      default:
        out.part = "palm";
        break;
    }
  }
  return out;
}

const model::Hand& Plant::hand() const { return impl_->hand; }
const PlantConfig& Plant::config() const { return impl_->cfg; }
double Plant::time_s() const { return impl_->state().getTime(); }

bool Plant::SetTorqueCommand(const Eigen::Ref<const model::HandVector>& tau_N_m) {
  Impl& m = *impl_;
  const int n = m.hand.num_coordinates();
  if (tau_N_m.size() != n || !tau_N_m.allFinite()) return false;
  Vector& cmd = m.sys->drives->guts().UpdCommand(m.upd_state());
  for (int k = 0; k < n; ++k) cmd[k] = tau_N_m[k];
  // The command is a discrete input read by the derivative function: CPodes keeps its history
  // (no restart) unless asked to, for the equivalence test.
  if (internal::Reference(m.cfg).restart_integrator_each_tick) m.Restart(Stage::Dynamics);
  return true;
}

StepStatus Plant::Step() {
  if (impl_->diverged) return StepStatus::kDiverged;
  if (impl_->bristles.lazy() && !impl_->UpdateBristleSlots(impl_->state(), true)) {
    // The pool ran out: build the plant again with twice the slots and carry the run over,
    // doubling until the pairs within reach fit (more than twice the pool can come within
    // reach in one tick: an object dropped onto its corners).
    const int all_pairs = static_cast<int>(impl_->sys->pairs.size());
    bool fits = false;
    while (!fits) {
      Impl& old = *impl_;
      if (old.bristles.slots() >= all_pairs) {
        old.last_error = "internal: the bristle pool cannot hold the pairs within reach";
        old.diverged = true;
        return StepStatus::kDiverged;
      }
      std::unique_ptr<Impl> grown;
      for (int pool = 2 * old.bristles.slots(); !grown || grown->pool_overflow; pool *= 2) {
        grown = std::make_unique<Impl>(old.hand, old.object, old.cfg, old.initial, pool);
      }
      grown->AdoptRunState(old, /*pool_grown=*/true);
      impl_ = std::move(grown);
      fits = impl_->UpdateBristleSlots(impl_->state(), true);
    }
  }
  Impl& m = *impl_;
  const double t_next = static_cast<double>(m.tick + 1) * m.cfg.control_period_s;
  try {
    if (m.stepper) {
      m.stepper->StepTo(t_next, m.cfg.max_steps_per_tick);
    } else {
      // The first call after (re)initialisation only reports the start of a continuous
      // interval.
      for (int i = 0; i < 8 && m.integ->getTime() < t_next - 1e-12; ++i) {
        if (m.integ->stepTo(t_next, t_next) ==
            SimTK::Integrator::SuccessfulStepStatus::ReachedStepLimit) {
          throw internal::StepLimitReached(m.integ->getTime(), m.cfg.max_steps_per_tick);
        }
      }
    }
  } catch (const internal::StepLimitReached& e) {
    m.last_error = e.what();
    m.diverged = true;
    return StepStatus::kStalled;
  } catch (const std::exception& e) {
    m.last_error = e.what();
    m.diverged = true;
    return StepStatus::kDiverged;
  }
  const State& s = m.state();
  if (std::abs(s.getTime() - t_next) > 1e-9 || !AllFinite(s.getQ()) || !AllFinite(s.getU()) ||
      !AllFinite(s.getZ())) {
    m.last_error = "integrator stopped at t = " + std::to_string(s.getTime()) + " s (wanted " +
                   std::to_string(t_next) + " s) or the state is not finite";
    m.diverged = true;
    return StepStatus::kDiverged;
  }
  ++m.tick;
  m.Sample();
  return StepStatus::kOk;
}

StepStatus Plant::AdvanceBy(double duration_s) {
  const long ticks = std::lround(duration_s / impl_->cfg.control_period_s);
  for (long i = 0; i < ticks; ++i) {
    const StepStatus st = Step();
    if (st != StepStatus::kOk) return st;
  }
  return StepStatus::kOk;
}

const PlantSample& Plant::sample() const { return impl_->sample; }
const ContactSummary& Plant::contacts() const { return impl_->summary; }

double Plant::MoveArm(const Eigen::Vector3d& p_target_WH_m, double duration_s) {
  Impl& m = *impl_;
  const double end = m.arm.AppendMove(time_s(), p_target_WH_m, duration_s);
  m.Restart(Stage::Time);
  return end;
}

bool Plant::arm_moving() const { return time_s() < impl_->arm.end_time_s(); }

void Plant::SetExternalForce(int link, const Eigen::Vector3d& p_L_m,
                             const Eigen::Vector3d& f_W_N) {
  Impl& m = *impl_;
  if (link < 0 || link >= static_cast<int>(m.hand.links().size())) {
    Bad("external force: link index " + std::to_string(link) + " out of range");
  }
  if (!p_L_m.allFinite() || !f_W_N.allFinite()) Bad("external force: point and force must be finite");
  const int b = m.sys->link_body[link];
  const Vec3 p_B = m.sys->X_BL[link] * ToVec3(p_L_m);
  m.external_forces.erase(
      std::remove_if(m.external_forces.begin(), m.external_forces.end(),
                     [&](const Impl::ExternalForce& e) {
                       return e.body == b && (e.p_B - p_B).norm() < 1e-12;
                     }),
      m.external_forces.end());
  m.external_forces.push_back({b, p_B, ToVec3(f_W_N)});
  State& s = m.upd_state();
  m.sys->external.clearAllBodyForces(s);
  for (const Impl::ExternalForce& e : m.external_forces) {
    m.sys->external.addForceToBodyPoint(s, e.body < 0 ? m.sys->object_body : m.sys->bodies[e.body],
                                        e.p_B, e.f_G);
  }
  if (internal::Reference(m.cfg).restart_integrator_each_tick) m.Restart(Stage::Dynamics);
}

void Plant::SetObjectForce(const Eigen::Vector3d& f_W_N) {
  Impl& m = *impl_;
  if (!f_W_N.allFinite()) Bad("object force: the force must be finite");
  m.external_forces.erase(std::remove_if(m.external_forces.begin(), m.external_forces.end(),
                                         [](const Impl::ExternalForce& e) { return e.body < 0; }),
                          m.external_forces.end());
  if (f_W_N.norm() > 0.0) {
    m.external_forces.push_back({-1, ToVec3(m.object.mass.p_OCm_m), ToVec3(f_W_N)});
  }
  State& s = m.upd_state();
  m.sys->external.clearAllBodyForces(s);
  for (const Impl::ExternalForce& e : m.external_forces) {
    m.sys->external.addForceToBodyPoint(s, e.body < 0 ? m.sys->object_body : m.sys->bodies[e.body],
                                        e.p_B, e.f_G);
  }
  if (internal::Reference(m.cfg).restart_integrator_each_tick) m.Restart(Stage::Dynamics);
}

void Plant::ClearExternalForces() {
  Impl& m = *impl_;
  m.external_forces.clear();
  m.sys->external.clearAllBodyForces(m.upd_state());
  if (internal::Reference(m.cfg).restart_integrator_each_tick) m.Restart(Stage::Dynamics);
}

Eigen::Isometry3d Plant::X_WH() const {
  return ToIsometry(impl_->sys->bodies[0].getBodyTransform(impl_->state()));
}
Eigen::Isometry3d Plant::X_WO() const {
  return ToIsometry(impl_->sys->object_body.getBodyTransform(impl_->state()));
}
Eigen::Vector3d Plant::w_WO() const {
  return ToEigen(impl_->sys->object_body.getBodyAngularVelocity(impl_->state()));
}
Eigen::Vector3d Plant::v_WO() const {
  return ToEigen(impl_->sys->object_body.getBodyOriginVelocity(impl_->state()));
}
Eigen::Isometry3d Plant::X_WL(int link) const {
  const Impl& m = *impl_;
  if (link < 0 || link >= static_cast<int>(m.hand.links().size())) {
    Bad("X_WL: link index " + std::to_string(link) + " out of range");
  }
  return ToIsometry(m.sys->bodies[m.sys->link_body[link]].getBodyTransform(m.state()) *
                    m.sys->X_BL[link]);
}

std::vector<double> Plant::joint_positions() const {
  const Impl& m = *impl_;
  std::vector<double> out(m.hand.joints().size(), 0.0);
  for (std::size_t j = 0; j < out.size(); ++j) {
    if (m.sys->joint_body[j] >= 0)
      out[j] = m.sys->bodies[m.sys->joint_body[j]].getOneQ(m.state(), 0);
  }
  return out;
}

model::HandVector Plant::drive_positions() const {
  const HandGuts& g = impl_->sys->drives->guts();
  model::HandVector out(g.n());
  for (int k = 0; k < g.n(); ++k) out[k] = g.LinkQ(impl_->state(), k);
  return out;
}

Eigen::Vector3d Plant::g_H() const {
  return impl_->sys->R_WH.transpose() * Eigen::Vector3d(0, 0, -impl_->cfg.gravity_m_per_s2);
}

void Plant::CalcFingertipKinematics(const Eigen::Ref<const model::HandVector>& q, int finger,
                                    Eigen::Vector3d* p_HS, model::FingerJacobian* J_S) const {
  const Impl& m = *impl_;
  if (q.size() != m.hand.num_coordinates()) Bad("CalcFingertipKinematics: q has the wrong size");
  if (finger < 0 || finger >= m.hand.num_fingers()) {
    Bad("CalcFingertipKinematics: finger index " + std::to_string(finger) + " out of range");
  }
  State s = m.state();
  m.sys->SetJointQs(m.hand, s, q);
  m.sys->system.realize(s, Stage::Position);
  const model::Finger& f = m.hand.fingers()[finger];
  const int b = m.sys->link_body[f.tip_link];
  const Vec3 station = m.sys->X_BL[f.tip_link] * ToVec3(f.p_TS);
  const Transform X_WH = m.sys->bodies[0].getBodyTransform(s);
  const Vec3 p_W = m.sys->bodies[b].findStationLocationInGround(s, station);
  *p_HS = ToEigen(~X_WH * p_W);
  SimTK::RowVector_<Vec3> JS;
  m.sys->matter.calcStationJacobian(s, m.sys->bodies[b].getMobilizedBodyIndex(), station, JS);
  J_S->setZero(3, f.num_coordinates);
  for (int j : f.chain) {
    if (m.sys->joint_body[j] < 0) continue;
    const model::Joint& joint = m.hand.joints()[j];
    const int u = m.sys->bodies[m.sys->joint_body[j]].getFirstUIndex(s);
    J_S->col(joint.coordinate - f.first_coordinate) +=
        joint.mimic_multiplier * ToEigen(~X_WH.R() * JS[u]);
  }
}

double Plant::CalcEnergy() const {
  const Impl& m = *impl_;
  m.sys->system.realize(m.state(), Stage::Dynamics);
  double rotor = 0.0;
  const HandGuts& g = m.sys->drives->guts();
  for (int k = 0; k < g.n(); ++k) {
    const double w = g.LinkU(m.state(), k);
    rotor += 0.5 * m.cfg.actuator.rotor_inertia_kg_m2 * w * w;
  }
  return m.sys->system.calcEnergy(m.state()) + rotor;
}

Eigen::VectorXd Plant::CalcStateDerivative(Derivative how) const {
  const Impl& m = *impl_;
  State s = m.state();
  Eigen::VectorXd ydot(s.getNY());
  if (how == Derivative::kSimbodyForwardDynamics) {
    m.sys->system.realize(s, Stage::Acceleration);
    const Vector& yd = s.getYDot();
    for (int i = 0; i < yd.size(); ++i) ydot[i] = yd[i];
    return ydot;
  }
  const std::unique_ptr<internal::PlantStepper> stepper = m.MakeStepper();
  stepper->Initialize(s, m.cfg.control_period_s);
  stepper->CalcDerivatives(s, ydot.data());
  return ydot;
}

PlantStats Plant::stats() const {
  const Impl& m = *impl_;
  PlantStats st;
  st.steps = m.base.steps + m.IntegratorSteps();
  st.realizations = m.base.realizations + m.IntegratorEvaluations();
  st.error_test_failures = m.base.error_test_failures + m.IntegratorErrorTestFailures();
  st.convergence_failures = m.base.convergence_failures + m.IntegratorConvergenceFailures();
  st.restarts = m.restarts;
  st.bristle_states = m.sys->drives->guts().num_z();
  st.bristle_pool_growths = m.bristles.growths();
  st.bristle_assignments = m.bristles.assignments();
  st.bristle_peak_pairs = m.bristles.peak_used();
  st.bristle_misses = m.base.bristle_misses +
                      (m.sys->contact_force != nullptr ? m.sys->contact_force->misses() : 0);
  return st;
}

const std::string& Plant::last_error() const { return impl_->last_error; }

int Plant::num_contact_surfaces() const { return impl_->sys->tracker.getNumSurfaces(); }

}  // namespace vsg::sim
