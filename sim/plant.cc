// The Simbody plant. Compiled as C++17 without NDEBUG (see sim/CMakeLists.txt).
#include "sim/plant.h"

#include <SimTKsimbody.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/kinematics.h"
#include "sim/contact_model.h"
#include "sim/contact_trackers.h"
#include "sim/mesh_refine.h"

namespace vsg::sim {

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

namespace {

Vec3 ToVec3(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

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
Transform ToTransform(const Eigen::Isometry3d& X) {
  return Transform(ToRotation(X.linear()), ToVec3(X.translation()));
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

void RequirePositive(double v, const char* where) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    Bad(std::string(where) + " must be finite and > 0 (got " + std::to_string(v) + ")");
  }
}
void RequireNonNegative(double v, const char* where) {
  if (!std::isfinite(v) || v < 0.0) {
    Bad(std::string(where) + " must be finite and >= 0 (got " + std::to_string(v) + ")");
  }
}

// ---------------------------------------------------------------------------------------------
// Arm: prescribed translation of the palm.
class ArmMotionImpl : public SimTK::Motion::Custom::Implementation {
 public:
  explicit ArmMotionImpl(const ArmTrajectory* arm) : arm_(arm) {}
  Implementation* clone() const override { return new ArmMotionImpl(*this); }
  SimTK::Motion::Level getLevel(const State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const State& s, int nq, Real* q) const override {
    const Eigen::Vector3d p = arm_->Evaluate(s.getTime()).p_WH_m;
    for (int i = 0; i < nq; ++i) q[i] = p[i];
  }
  void calcPrescribedPositionDot(const State& s, int nq, Real* qd) const override {
    const Eigen::Vector3d v = arm_->Evaluate(s.getTime()).v_WH_m_per_s;
    for (int i = 0; i < nq; ++i) qd[i] = v[i];
  }
  void calcPrescribedPositionDotDot(const State& s, int nq, Real* qdd) const override {
    const Eigen::Vector3d a = arm_->Evaluate(s.getTime()).a_WH_m_per_s2;
    for (int i = 0; i < nq; ++i) qdd[i] = a[i];
  }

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
// while Simbody's forward dynamics solves M q̈₀ = τ − c − M_fp a_palm for the unconstrained
// joints. Hence Gᵀ M q̈₀ is the right-hand side and the exact accelerations are
//   q̈_joint = G (GᵀMG + B)⁻¹ Gᵀ M q̈₀,
// one small dense solve per group of coupled joints (a finger; the prescribed palm decouples
// the fingers). This subsystem is realised after the matter subsystem and replaces the hand's
// udot with it. Runge–Kutta methods preserve linear invariants, so q_follower − m q_lead stays
// at its initial value up to round-off: the coupling is exact without a constraint.
// A Simbody constraint (kLinearConstraint, kCoordinateCoupler) adds forces in the null space of
// Gᵀ, so the same formula holds with it. kElasticWire gives each mimic joint its own column
// (no rotor inertia), coupled by the wire spring.
struct JointBlock {
  std::vector<MobilizedBodyIndex> mob;  // one mobility each
  std::vector<int> column;              // column of G per mobility
  std::vector<double> g;                // the G entry per mobility
  std::vector<double> armature;         // B per column
};

// Discrete command, bristle states and the contact cache live here too.
class HandGuts : public SimTK::Subsystem::Guts {
 public:
  HandGuts(const SimTK::SimbodyMatterSubsystem* matter, ActuatorConfig a,
           std::vector<MobilizedBodyIndex> lead, std::vector<double> effort,
           std::vector<JointBlock> blocks, int num_bristle_states)
      : SimTK::Subsystem::Guts("vsg hand", "2"),
        matter_(matter),
        a_(a),
        lead_(std::move(lead)),
        effort_(std::move(effort)),
        blocks_(std::move(blocks)),
        num_z_(num_bristle_states) {
    max_block_ = 0;
    for (const JointBlock& b : blocks_) max_block_ = std::max(max_block_, int(b.mob.size()));
  }
  HandGuts* cloneImpl() const override { return new HandGuts(*this); }

  int n() const { return static_cast<int>(lead_.size()); }

  int realizeSubsystemTopologyImpl(State& s) const override {
    auto* self = const_cast<HandGuts*>(this);
    self->tau_ = allocateDiscreteVariable(s, Stage::Dynamics,
                                          new SimTK::Value<Vector>(Vector(n(), 0.0)));
    if (num_z_ > 0) self->z_ = allocateZ(s, Vector(num_z_, 0.0));
    self->cache_ = allocateCacheEntry(s, Stage::Dynamics,
                                      new SimTK::Value<internal::ContactCache>());
    return 0;
  }

  const Vector& Command(const State& s) const {
    return SimTK::Value<Vector>::downcast(getDiscreteVariable(s, tau_));
  }
  Vector& UpdCommand(State& s) const {
    return SimTK::Value<Vector>::updDowncast(updDiscreteVariable(s, tau_));
  }
  double Saturated(const State& s, int k) const {
    return std::clamp(Command(s)[k], -effort_[k], effort_[k]);
  }
  const MobilizedBody& Lead(int k) const { return matter_->getMobilizedBody(lead_[k]); }
  double LinkQ(const State& s, int k) const { return Lead(k).getOneQ(s, 0); }
  double LinkU(const State& s, int k) const { return Lead(k).getOneU(s, 0); }
  // Drive torque on the link side of the gear before the rotor inertia: τ_m − b q̇ − τ_c(q̇).
  double DriveTorque(double command, double w, int k) const {
    return std::clamp(command, -effort_[k], effort_[k]) - a_.viscous_friction_N_m_s_per_rad * w -
           a_.coulomb_friction_N_m * std::tanh(w / a_.coulomb_velocity_rad_per_s);
  }
  double DriveTorque(const State& s, int k) const {
    return DriveTorque(Command(s)[k], LinkU(s, k), k);
  }
  // The joint torque sensor: what the drive transmits to the link, τ_m − friction − B q̈, with
  // q̈ the mean link acceleration over the last control period (the sensor averages over its
  // sampling period; this also spares a derivative evaluation per tick).
  double SensorTorque(const State& s, int k, double mean_qdd) const {
    return DriveTorque(s, k) - a_.rotor_inertia_kg_m2 * mean_qdd;
  }
  const MobilizedBodyIndex& lead(int k) const { return lead_[k]; }

  const Vector& Z(const State& s) const {
    static const Vector kEmpty;
    return num_z_ > 0 ? getZ(s) : kEmpty;
  }
  const internal::ContactCache& Cache(const State& s) const {
    return SimTK::Value<internal::ContactCache>::downcast(getCacheEntry(s, cache_));
  }
  internal::ContactCache& UpdCache(const State& s) const {
    return SimTK::Value<internal::ContactCache>::updDowncast(updCacheEntry(s, cache_));
  }
  bool has_contact_model() const { return has_contact_model_; }
  void set_has_contact_model(bool v) { has_contact_model_ = v; }

  int realizeSubsystemAccelerationImpl(const State& s) const override {
    ProjectAccelerations(s);
    if (num_z_ > 0) {
      Vector& zd = updZDot(s);
      double* out = zd.updContiguousScalarData();
      if (has_contact_model_) {
        const internal::ContactCache& c = Cache(s);
        std::copy(c.zdot.begin(), c.zdot.end(), out);
      } else {
        std::fill(out, out + num_z_, 0.0);
      }
    }
    return 0;
  }

 private:
  void ProjectAccelerations(const State& s) const {
    if (blocks_.empty()) return;
    double* udot = s.updUDot().updContiguousScalarData();
    double* qdotdot = s.updQDotDot().updContiguousScalarData();
    const int nu = s.getNU();
    if (x_.size() != nu) {
      x_.resize(nu);
      y_.resize(nu);
      u_.clear();
      for (const JointBlock& b : blocks_) {
        std::vector<int> us;
        for (const MobilizedBodyIndex& m : b.mob) {
          us.push_back(matter_->getMobilizedBody(m).getFirstUIndex(s));
        }
        u_.push_back(us);
      }
    }
    // The blocks of M, a few columns at a time (blocks are decoupled, so one product serves
    // column c of every block).
    m_.resize(blocks_.size());
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const int k = static_cast<int>(blocks_[b].mob.size());
      m_[b].resize(k, k);
    }
    for (int c = 0; c < max_block_; ++c) {
      x_ = 0.0;
      double* x = x_.updContiguousScalarData();
      for (const std::vector<int>& us : u_) {
        if (c < static_cast<int>(us.size())) x[us[c]] = 1.0;
      }
      matter_->multiplyByM(s, x_, y_);
      const double* y = y_.getContiguousScalarData();
      for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
        const std::vector<int>& us = u_[bi];
        if (c >= static_cast<int>(us.size())) continue;
        for (int r = 0; r < static_cast<int>(us.size()); ++r) m_[bi](r, c) = y[us[r]];
      }
    }
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
      const JointBlock& b = blocks_[bi];
      const int k = static_cast<int>(b.mob.size());
      const int cols = static_cast<int>(b.armature.size());
      Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k, cols);
      Eigen::VectorXd qdd0(k);
      const std::vector<int>& us = u_[bi];
      for (int r = 0; r < k; ++r) {
        G(r, b.column[r]) = b.g[r];
        qdd0[r] = udot[us[r]];
      }
      Eigen::MatrixXd A = G.transpose() * m_[bi] * G;
      for (int c = 0; c < cols; ++c) A(c, c) += b.armature[c];
      const Eigen::VectorXd rhs = G.transpose() * (m_[bi] * qdd0);
      const Eigen::VectorXd qdd = G * A.llt().solve(rhs);
      for (int r = 0; r < k; ++r) {
        const int u = us[r];
        udot[u] = qdd[r];
        qdotdot[u] = qdd[r];  // Pin and Slider: q̇ = u
      }
    }
  }

  const SimTK::SimbodyMatterSubsystem* matter_;
  ActuatorConfig a_;
  std::vector<MobilizedBodyIndex> lead_;  // mobilizer of each actuated coordinate
  std::vector<double> effort_;
  std::vector<JointBlock> blocks_;
  int num_z_{0};
  int max_block_{0};
  bool has_contact_model_{false};
  SimTK::DiscreteVariableIndex tau_;
  SimTK::ZIndex z_;
  SimTK::CacheEntryIndex cache_;
  mutable Vector x_, y_;
  mutable std::vector<std::vector<int>> u_;  // UIndex per block entry
  mutable std::vector<Eigen::MatrixXd> m_;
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

// Joint forces: the drive torque on each actuated joint, and the elastic coupling wire.
struct Wire {
  MobilizedBodyIndex lead, follower;
  double multiplier{1.0}, offset{0.0};
};
// A joint-limit stop, the law of Simbody's MobilityLinearStop (f = −k x (1 + d q̇), never
// pulling), evaluated in the same loop as the drives (one force element instead of one each).
struct Stop {
  MobilizedBodyIndex body;
  double lower, upper;
};

class JointForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  JointForceImpl(const SimTK::SimbodyMatterSubsystem* matter, const HandSubsystem* hand,
                 std::vector<Wire> wires, double k_wire, double d_wire, std::vector<Stop> stops,
                 double k_stop, double d_stop)
      : matter_(matter),
        hand_(hand),
        wires_(std::move(wires)),
        k_(k_wire),
        d_(d_wire),
        stops_(std::move(stops)),
        k_stop_(k_stop),
        d_stop_(d_stop) {}

  void calcForce(const State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 Vector& mobility) const override {
    const HandGuts& g = hand_->guts();
    const Vector& cmd = g.Command(s);
    for (int k = 0; k < g.n(); ++k) {
      const MobilizedBody& lead = g.Lead(k);
      lead.applyOneMobilityForce(s, 0, g.DriveTorque(cmd[k], lead.getOneU(s, 0), k), mobility);
    }
    for (const Wire& w : wires_) {
      const MobilizedBody& lead = matter_->getMobilizedBody(w.lead);
      const MobilizedBody& fol = matter_->getMobilizedBody(w.follower);
      const double e = fol.getOneQ(s, 0) - w.multiplier * lead.getOneQ(s, 0) - w.offset;
      const double ed = fol.getOneU(s, 0) - w.multiplier * lead.getOneU(s, 0);
      const double f = -k_ * e - d_ * ed;  // generalised force on the follower
      fol.applyOneMobilityForce(s, 0, f, mobility);
      lead.applyOneMobilityForce(s, 0, -w.multiplier * f, mobility);
    }
    for (const Stop& st : stops_) {
      const MobilizedBody& mb = matter_->getMobilizedBody(st.body);
      const double q = mb.getOneQ(s, 0);
      if (q > st.upper) {
        const double f = -k_stop_ * (q - st.upper) * (1.0 + d_stop_ * mb.getOneU(s, 0));
        mb.applyOneMobilityForce(s, 0, std::min(f, 0.0), mobility);
      } else if (q < st.lower) {
        const double f = k_stop_ * (st.lower - q) * (1.0 - d_stop_ * mb.getOneU(s, 0));
        mb.applyOneMobilityForce(s, 0, std::max(f, 0.0), mobility);
      }
    }
  }
  Real calcPotentialEnergy(const State& s) const override {
    double pe = 0.0;
    for (const Wire& w : wires_) {
      const double e = matter_->getMobilizedBody(w.follower).getOneQ(s, 0) -
                       w.multiplier * matter_->getMobilizedBody(w.lead).getOneQ(s, 0) - w.offset;
      pe += 0.5 * k_ * e * e;
    }
    for (const Stop& st : stops_) {
      const double q = matter_->getMobilizedBody(st.body).getOneQ(s, 0);
      const double x = q > st.upper ? q - st.upper : q < st.lower ? st.lower - q : 0.0;
      pe += 0.5 * k_stop_ * x * x;
    }
    return pe;
  }

 private:
  const SimTK::SimbodyMatterSubsystem* matter_;
  const HandSubsystem* hand_;
  std::vector<Wire> wires_;
  double k_, d_;
  std::vector<Stop> stops_;
  double k_stop_, d_stop_;
};

// The plant's contact element (sim/contact_model.h); results go to the hand subsystem's cache.
class ContactForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  ContactForceImpl(const SimTK::SimbodyMatterSubsystem* matter, const HandSubsystem* hand,
                   std::vector<internal::ContactPair> pairs, internal::FrictionParams friction)
      : matter_(matter), hand_(hand), pairs_(std::move(pairs)), friction_(friction) {}

  void calcForce(const State& s, SimTK::Vector_<SpatialVec>& F_G, SimTK::Vector_<Vec3>&,
                 Vector&) const override {
    const HandGuts& g = hand_->guts();
    const int nb = matter_->getNumBodies();
    X_.resize(nb);
    V_.resize(nb);
    for (SimTK::MobilizedBodyIndex b(0); b < nb; ++b) {
      const MobilizedBody& mb = matter_->getMobilizedBody(b);
      X_[b] = mb.getBodyTransform(s);
      V_[b] = mb.getBodyVelocity(s);
    }
    internal::ContactCache& cache = g.UpdCache(s);
    const Vector& z = g.Z(s);
    cache.zdot.resize(z.size());
    internal::EvalContacts(X_, V_, pairs_, friction_, z.size() > 0 ? &z[0] : nullptr, F_G,
                           cache);
  }
  Real calcPotentialEnergy(const State& s) const override {
    double pe = 0.0;
    for (const internal::PairResult& r : hand_->guts().Cache(s).pairs) pe += r.potential_J;
    return pe;
  }
  const std::vector<internal::ContactPair>& pairs() const { return pairs_; }

 private:
  const SimTK::SimbodyMatterSubsystem* matter_;
  const HandSubsystem* hand_;
  std::vector<internal::ContactPair> pairs_;
  internal::FrictionParams friction_;
  mutable std::vector<Transform> X_;
  mutable std::vector<SpatialVec> V_;
};

// θ_follower = m θ_lead + offset as a holonomic constraint written directly on the two q's.
class LinearCouplerImpl : public SimTK::Constraint::Custom::Implementation {
 public:
  LinearCouplerImpl(SimTK::SimbodyMatterSubsystem& matter, const MobilizedBody& lead,
                    const MobilizedBody& follower, double multiplier, double offset)
      : Implementation(matter, 1, 0, 0), m_(multiplier), o_(offset) {
    lead_ = addConstrainedMobilizer(lead);
    follower_ = addConstrainedMobilizer(follower);
  }
  Implementation* clone() const override { return new LinearCouplerImpl(*this); }
  void calcPositionErrors(const State& s, const SimTK::Array_<Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& q,
                          SimTK::Array_<Real>& err) const override {
    err[0] = getOneQ(s, q, follower_, MobilizerQIndex(0)) -
             m_ * getOneQ(s, q, lead_, MobilizerQIndex(0)) - o_;
  }
  void calcPositionDotErrors(const State& s,
                             const SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qd,
                             SimTK::Array_<Real>& err) const override {
    err[0] = getOneQDot(s, qd, follower_, MobilizerQIndex(0)) -
             m_ * getOneQDot(s, qd, lead_, MobilizerQIndex(0));
  }
  void calcPositionDotDotErrors(const State& s,
                                const SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qdd,
                                SimTK::Array_<Real>& err) const override {
    err[0] = getOneQDotDot(s, qdd, follower_, MobilizerQIndex(0)) -
             m_ * getOneQDotDot(s, qdd, lead_, MobilizerQIndex(0));
  }
  void addInPositionConstraintForces(const State& s, const SimTK::Array_<Real>& lambda,
                                     SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qf)
      const override {
    addInOneQForce(s, follower_, MobilizerQIndex(0), lambda[0], qf);
    addInOneQForce(s, lead_, MobilizerQIndex(0), -m_ * lambda[0], qf);
  }

 private:
  double m_, o_;
  SimTK::ConstrainedMobilizerIndex lead_, follower_;
};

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

enum class SurfaceKind { kFingertip, kFingerLink, kPalm, kObject, kObjectSupport, kTable };

}  // namespace

// ---------------------------------------------------------------------------------------------
std::string_view ToString(CouplingModel model) {
  switch (model) {
    case CouplingModel::kCoordinateCoupler: return "coordinate_coupler";
    case CouplingModel::kLinearConstraint: return "linear_constraint";
    case CouplingModel::kElasticWire: return "elastic_wire";
    case CouplingModel::kProjected: return "projected";
  }
  return "unknown";
}

void ContactConfig::Validate() const {
  RequirePositive(hand_modulus_Pa, "contact.hand_modulus_Pa");
  RequirePositive(object_modulus_Pa, "contact.object_modulus_Pa");
  RequirePositive(table_modulus_Pa, "contact.table_modulus_Pa");
  RequirePositive(support_modulus_Pa, "contact.support_modulus_Pa");
  RequireNonNegative(dissipation_s_per_m, "contact.dissipation_s_per_m");
  RequirePositive(transition_velocity_m_per_s, "contact.transition_velocity_m_per_s");
  RequireNonNegative(tangential_stiffness_ratio, "contact.tangential_stiffness_ratio");
  RequireNonNegative(tangential_damping_time_s, "contact.tangential_damping_time_s");
  RequirePositive(friction_relaxation_time_s, "contact.friction_relaxation_time_s");
  if (!std::isfinite(friction)) Bad("contact.friction must be finite");
  RequirePositive(edge_radius_m, "contact.edge_radius_m");
  if (cylinder_rim_points < 3) {
    Bad("contact.cylinder_rim_points must be >= 3 (got " + std::to_string(cylinder_rim_points) +
        ")");
  }
  RequirePositive(mesh_cell_m, "contact.mesh_cell_m");
  RequirePositive(mesh_thickness_m, "contact.mesh_thickness_m");
}

void ActuatorConfig::Validate() const {
  RequireNonNegative(rotor_inertia_kg_m2, "actuator.rotor_inertia_kg_m2");
  RequireNonNegative(viscous_friction_N_m_s_per_rad, "actuator.viscous_friction_N_m_s_per_rad");
  RequireNonNegative(coulomb_friction_N_m, "actuator.coulomb_friction_N_m");
  RequirePositive(coulomb_velocity_rad_per_s, "actuator.coulomb_velocity_rad_per_s");
  RequireNonNegative(torque_noise_N_m, "actuator.torque_noise_N_m");
  RequirePositive(observer_bandwidth_rad_per_s, "actuator.observer_bandwidth_rad_per_s");
}

void PlantConfig::Validate() const {
  contact.Validate();
  actuator.Validate();
  RequirePositive(wire_stiffness_N_m_per_rad, "wire_stiffness_N_m_per_rad");
  RequireNonNegative(wire_damping_N_m_s_per_rad, "wire_damping_N_m_s_per_rad");
  RequirePositive(joint_limit_stiffness_N_m_per_rad, "joint_limit_stiffness_N_m_per_rad");
  RequireNonNegative(joint_limit_dissipation, "joint_limit_dissipation");
  RequirePositive(control_period_s, "control_period_s");
  RequirePositive(integrator_accuracy, "integrator_accuracy");
  RequireNonNegative(gravity_m_per_s2, "gravity_m_per_s2");
  if (!std::isfinite(table_height_m)) Bad("table_height_m must be finite");
}

// ---------------------------------------------------------------------------------------------
struct Plant::Impl {
  Impl(const model::Hand& h, const model::Object& o, const PlantConfig& c,
       const PlantInitialState& init);

  void Build(const PlantInitialState& init);
  void AddHandSurfaces();
  void AddObjectAndTable();
  void AddSurface(int body, const Transform& X_BS, const ContactGeometry& geo,
                  const ContactMaterial& mat, SurfaceKind kind, int finger,
                  const std::vector<ContactCliqueId>& cliques, double thickness = 1.0);
  void SetJointQs(State& s, const Eigen::Ref<const model::HandVector>& q) const;
  void Sample();
  void Summarize();
  const State& state() const { return integ->getState(); }
  State& upd_state() { return integ->updAdvancedState(); }
  void Restart(Stage stage) {
    integ->reinitialize(stage, false);
    ++restarts;
  }

  model::Hand hand;
  model::Object object;
  PlantConfig cfg;
  double mu{0.5};
  ArmTrajectory arm;
  Eigen::Matrix3d R_WH{Eigen::Matrix3d::Identity()};

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  std::unique_ptr<HandSubsystem> drives;
  SimTK::Force::DiscreteForces external{forces, matter};

  // Simbody bodies: index 0 is the palm; link_body[l] maps a model link to one of them.
  std::vector<MobilizedBody> bodies;
  std::vector<int> body_finger;  // finger owning each body, -1 for the palm
  std::vector<int> link_body;
  std::vector<Transform> X_BL;
  std::vector<int> joint_body;   // body a movable joint mobilises, -1 for fixed joints
  MobilizedBody object_body;
  std::vector<std::pair<SurfaceKind, int>> surface_role;  // by ContactSurfaceIndex
  std::vector<std::vector<std::pair<SurfaceKind, int>>> pending_roles;  // by body index

  std::unique_ptr<SimTK::Integrator> integ;
  bool plant_contact{false};  // ContactEngine::kPlant in force for this object
  ContactForceImpl* contact_force{nullptr};  // owned by the force subsystem
  std::vector<internal::ContactPair> pairs;
  // Who each pair's bodies are: (kind of body 1, finger of body 1, kind of body 2).
  struct PairRole {
    SurfaceKind kind1;
    int finger1;
    SurfaceKind kind2;
  };
  std::vector<PairRole> pair_roles;
  void AddPlantContactPairs();
  void SummarizeSimbody(SimTK::Vector_<SpatialVec>& F_hand);
  void SummarizePlant(SimTK::Vector_<SpatialVec>& F_hand);
  long tick{0};
  long restarts{0};
  bool diverged{false};
  std::string last_error;

  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  PlantSample sample;
  ContactSummary summary;
  model::HandVector tau_ext_filtered;
  struct ExternalForce {
    int body;
    Vec3 p_B;
    Vec3 f_G;
  };
  std::vector<ExternalForce> external_forces;
  std::vector<ContactCliqueId> finger_cliques;
  ContactCliqueId links_clique, table_exclusion_clique, no_table_clique;
};

Plant::Impl::Impl(const model::Hand& h, const model::Object& o, const PlantConfig& c,
                  const PlantInitialState& init)
    : hand(h), object(o), cfg(c), arm(init.X_WH.translation()), rng(c.noise_seed) {
  cfg.Validate();
  mu = cfg.contact.friction > 0.0 ? cfg.contact.friction : object.friction;
  RequirePositive(mu, "object friction");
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

  // 5. Object, table and contact: the plant's element for primitives, Simbody's otherwise.
  pending_roles.assign(num_bodies + 1, {});
  {
    const std::optional<model::Primitive>& prim = object.primitive;
    plant_contact = cfg.contact.engine == ContactEngine::kPlant &&
                    cfg.contact.object_model == ObjectContactModel::kAuto && prim &&
                    prim->kind != model::Primitive::Kind::kCapsule;
  }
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
    std::vector<int> parent(nj);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    auto join = [&](int a, int b) { parent[find(a)] = find(b); };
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
  const int num_z = plant_contact ? 3 * static_cast<int>(std::count_if(
                                            pairs.begin(), pairs.end(),
                                            [](const internal::ContactPair& p) {
                                              return p.z_offset >= 0;
                                            }))
                                  : 0;
  auto* guts = new HandGuts(&matter, cfg.actuator, lead, effort, blocks, num_z);
  guts->set_has_contact_model(plant_contact);
  drives = std::make_unique<HandSubsystem>(system, guts);
  SimTK::Force::Custom(forces, new JointForceImpl(&matter, drives.get(), wires,
                                                  cfg.wire_stiffness_N_m_per_rad,
                                                  cfg.wire_damping_N_m_s_per_rad, stops,
                                                  cfg.joint_limit_stiffness_N_m_per_rad,
                                                  cfg.joint_limit_dissipation));
  if (plant_contact) {
    internal::FrictionParams fp;
    fp.stiffness_ratio = cfg.contact.tangential_stiffness_ratio;
    fp.damping_time_s = cfg.contact.tangential_damping_time_s;
    fp.relaxation_time_s = cfg.contact.friction_relaxation_time_s;
    contact_force = new ContactForceImpl(&matter, drives.get(), pairs, fp);
    SimTK::Force::Custom(forces, contact_force);
  }
  if (cfg.gravity_m_per_s2 > 0.0) {
    SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, cfg.gravity_m_per_s2);
  }

  // 7. State: joints at q0 at rest, object at X_WO.
  system.realizeTopology();
  State s = system.getDefaultState();
  SetJointQs(s, q0);
  object_body.setQToFitTransform(s, ToTransform(init.X_WO));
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
    kind = plant_contact ? IntegratorKind::kRungeKutta3 : IntegratorKind::kCPodes;
  }
  switch (kind) {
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
  integ->setAccuracy(cfg.integrator_accuracy);
  integ->setAllowInterpolation(false);
  integ->initialize(s);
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
  const ContactMaterial mat(cfg.contact.hand_modulus_Pa, cfg.contact.dissipation_s_per_m, mu, mu,
                            0.0);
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

  // Table: a half-space filling z < table_height (Simbody's fills local x > 0).
  {
    ContactSurface table(ContactGeometry::HalfSpace(),
                         ContactMaterial(cfg.contact.table_modulus_Pa,
                                         cfg.contact.dissipation_s_per_m, mu, mu, 0.0));
    table.joinClique(table_exclusion_clique);
    table.joinClique(no_table_clique);
    matter.Ground().updBody().addContactSurface(
        Transform(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0, 0, cfg.table_height_m)), table);
  }

  const ContactMaterial mat(cfg.contact.object_modulus_Pa, cfg.contact.dissipation_s_per_m, mu, mu,
                            0.0);
  const ContactMaterial support_mat(cfg.contact.support_modulus_Pa,
                                    cfg.contact.dissipation_s_per_m, mu, mu, 0.0);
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
                                   mu, mu, 0.0);
    AddSurface(ob, Transform(), ContactGeometry::TriangleMesh(pm), mesh_mat, SurfaceKind::kObject,
               -1, {}, cfg.contact.mesh_thickness_m);
  }
  contact.setTransitionVelocity(cfg.contact.transition_velocity_m_per_s);
}

void Plant::Impl::AddPlantContactPairs() {
  const model::Primitive& prim = *object.primitive;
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
  auto add = [&](internal::ContactPair p, SurfaceKind k1, int f1, SurfaceKind k2, bool friction) {
    p.dissipation_s_per_m = c;
    p.mu = friction ? mu : 0.0;
    p.z_offset = friction ? num_z : -1;
    if (friction) num_z += 3;
    pairs.push_back(p);
    pair_roles.push_back({k1, f1, k2});
  };
  // The object primitive as the second member of a pair.
  internal::ContactPair object_pair;
  object_pair.body2 = obx;
  object_pair.modulus_Pa = E_hand_object;
  switch (prim.kind) {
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
    add(p, hs.kind, hs.finger, SurfaceKind::kObject, true);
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
      add(t, hs.kind, hs.finger, SurfaceKind::kTable, true);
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
      add(p, SurfaceKind::kFingertip, spheres[i].finger, o.kind, false);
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
    add(t, SurfaceKind::kObjectSupport, -1, SurfaceKind::kTable, true);
  };
  if (prim.kind == model::Primitive::Kind::kCylinder) {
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

void Plant::Impl::SetJointQs(State& s, const Eigen::Ref<const model::HandVector>& q) const {
  for (int j = 0; j < static_cast<int>(hand.joints().size()); ++j) {
    const model::Joint& joint = hand.joints()[j];
    if (joint_body[j] < 0) continue;
    bodies[joint_body[j]].setOneQ(s, 0, joint.mimic_multiplier * q[joint.coordinate] +
                                            joint.mimic_offset);
    bodies[joint_body[j]].setOneU(s, 0, 0.0);
  }
}

void Plant::Impl::Sample() {
  const State& s = state();
  system.realize(s, Stage::Dynamics);
  const HandGuts& g = drives->guts();
  const int n = g.n();
  sample.t_s = s.getTime();
  sample.q.resize(n);
  sample.qd.resize(n);
  sample.tau_sensor.resize(n);
  sample.tau_applied.resize(n);
  const double sigma = cfg.actuator.torque_noise_N_m;
  for (int k = 0; k < n; ++k) {
    sample.q[k] = g.LinkQ(s, k);
    const double qd_before = tick > 0 ? sample.qd[k] : g.LinkU(s, k);
    sample.qd[k] = g.LinkU(s, k);
    const double mean_qdd = (sample.qd[k] - qd_before) / cfg.control_period_s;
    sample.tau_sensor[k] = g.SensorTorque(s, k, mean_qdd) + sigma * normal(rng);
    sample.tau_applied[k] = g.Saturated(s, k);
  }
  Summarize();
  sample.tau_ext_estimate.resize(n);
  for (int k = 0; k < n; ++k) sample.tau_ext_estimate[k] = tau_ext_filtered[k] + sigma * normal(rng);
}

void Plant::Impl::Summarize() {
  const State& s = state();
  system.realize(s, Stage::Dynamics);
  summary = ContactSummary{};
  summary.finger_force_N.assign(hand.num_fingers(), 0.0);
  summary.finger_normal_force_N.assign(hand.num_fingers(), 0.0);
  SimTK::Vector_<SpatialVec> F_hand(matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  if (plant_contact) {
    SummarizePlant(F_hand);
  } else {
    SummarizeSimbody(F_hand);
  }
  for (const ExternalForce& e : external_forces) {
    const MobilizedBody& mb = bodies[e.body];
    const Vec3 r = mb.getBodyRotation(s) * e.p_B;
    F_hand[mb.getMobilizedBodyIndex()] += SpatialVec(r % e.f_G, e.f_G);
  }
  // True external joint torque: Jᵀ F over all mobilities, folded into actuated coordinates.
  Vector f_u;
  matter.multiplyBySystemJacobianTranspose(s, F_hand, f_u);
  const int n = hand.num_coordinates();
  model::HandVector tau_ext = model::HandVector::Zero(n);
  for (int j = 0; j < static_cast<int>(hand.joints().size()); ++j) {
    if (joint_body[j] < 0) continue;
    const model::Joint& joint = hand.joints()[j];
    const MobilizedBody& mb = bodies[joint_body[j]];
    tau_ext[joint.coordinate] += joint.mimic_multiplier * f_u[mb.getFirstUIndex(s)];
  }
  const double alpha = 1.0 - std::exp(-cfg.actuator.observer_bandwidth_rad_per_s *
                                      cfg.control_period_s);
  tau_ext_filtered += alpha * (tau_ext - tau_ext_filtered);
}

namespace {
bool IsObject(SurfaceKind k) { return k == SurfaceKind::kObject || k == SurfaceKind::kObjectSupport; }
bool IsHand(SurfaceKind k) {
  return k == SurfaceKind::kFingertip || k == SurfaceKind::kFingerLink || k == SurfaceKind::kPalm;
}
}  // namespace

void Plant::Impl::SummarizePlant(SimTK::Vector_<SpatialVec>& F_hand) {
  const State& s = state();
  const internal::ContactCache& cache = drives->guts().Cache(s);
  std::vector<Vec3> finger_sum(hand.num_fingers(), Vec3(0));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const internal::PairResult& r = cache.pairs[i];
    if (!r.active) continue;
    ++summary.num_contacts;
    const internal::ContactPair& p = pairs[i];
    const PairRole& role = pair_roles[i];
    // Forces on hand bodies (for the external-torque observer): body 1, and body 2 if a hand.
    auto on_hand = [&](MobilizedBodyIndex b, const Vec3& F) {
      const Vec3 rr = r.p_G - matter.getMobilizedBody(b).getBodyOriginLocation(s);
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
}

void Plant::Impl::SummarizeSimbody(SimTK::Vector_<SpatialVec>& F_hand) {
  const State& s = state();
  std::vector<Vec3> finger_sum(hand.num_fingers(), Vec3(0));
  const SimTK::ContactSnapshot& snap = tracker.getActiveContacts(s);
  const int nf = contact.getNumContactForces(s);
  summary.num_contacts = nf;
  const auto is_object = IsObject;
  const auto is_hand = IsHand;
  for (int i = 0; i < nf; ++i) {
    const SimTK::ContactForce& cf = contact.getContactForce(s, i);
    const SimTK::Contact& c = snap.getContactById(cf.getContactId());
    const int s1 = c.getSurface1(), s2 = c.getSurface2();
    const auto [k1, f1] = surface_role[s1];
    const auto [k2, f2] = surface_role[s2];
    const Vec3 F2 = cf.getForceOnSurface2()[1];  // on surface 2, in G
    // Normal direction (surface 1 → 2) for point contacts.
    Vec3 n_G(0);
    if (SimTK::CircularPointContact::isInstance(c)) {
      const MobilizedBody& mb1 = tracker.getMobilizedBody(SimTK::ContactSurfaceIndex(s1));
      const Transform X_GS1 = mb1.getBodyTransform(s) *
                              tracker.getContactSurfaceTransform(SimTK::ContactSurfaceIndex(s1));
      n_G = X_GS1.R() * Vec3(SimTK::CircularPointContact::getAs(c).getNormal());
    }
    const double fn = n_G.norm() > 0.0 ? std::abs(~F2 * n_G) : F2.norm();
    // Forces on hand bodies (for the external-torque observer).
    for (int side = 0; side < 2; ++side) {
      const int sx = side == 0 ? s1 : s2;
      const SurfaceKind k = side == 0 ? k1 : k2;
      if (!is_hand(k)) continue;
      const MobilizedBody& mb = tracker.getMobilizedBody(SimTK::ContactSurfaceIndex(sx));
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
      }
    } else if ((k1 == SurfaceKind::kTable && is_hand(k2)) ||
               (k2 == SurfaceKind::kTable && is_hand(k1))) {
      summary.hand_table_force_N += fn;
    }
  }
  for (int f = 0; f < hand.num_fingers(); ++f) summary.finger_force_N[f] = finger_sum[f].norm();
}

// ---------------------------------------------------------------------------------------------
Plant::Plant(const model::Hand& hand, const model::Object& object, const PlantConfig& config,
             const PlantInitialState& initial)
    : impl_(std::make_unique<Impl>(hand, object, config, initial)) {}

Plant::~Plant() = default;

const model::Hand& Plant::hand() const { return impl_->hand; }
const PlantConfig& Plant::config() const { return impl_->cfg; }
double Plant::time_s() const { return impl_->state().getTime(); }

bool Plant::SetTorqueCommand(const Eigen::Ref<const model::HandVector>& tau_N_m) {
  Impl& m = *impl_;
  const int n = m.hand.num_coordinates();
  if (tau_N_m.size() != n || !tau_N_m.allFinite()) return false;
  Vector& cmd = m.drives->guts().UpdCommand(m.upd_state());
  for (int k = 0; k < n; ++k) cmd[k] = tau_N_m[k];
  // The command is a discrete input read by the derivative function: CPodes keeps its history
  // (no restart) unless asked to, for the equivalence test.
  if (m.cfg.restart_integrator_each_tick) m.Restart(Stage::Dynamics);
  return true;
}

StepStatus Plant::Step() {
  Impl& m = *impl_;
  if (m.diverged) return StepStatus::kDiverged;
  const double t_next = static_cast<double>(m.tick + 1) * m.cfg.control_period_s;
  try {
    // The first call after (re)initialisation only reports the start of a continuous interval.
    for (int i = 0; i < 8 && m.integ->getTime() < t_next - 1e-12; ++i) {
      m.integ->stepTo(t_next, t_next);
    }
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
    if (Step() != StepStatus::kOk) return StepStatus::kDiverged;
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
  const int b = m.link_body[link];
  const Vec3 p_B = m.X_BL[link] * ToVec3(p_L_m);
  m.external_forces.erase(
      std::remove_if(m.external_forces.begin(), m.external_forces.end(),
                     [&](const Impl::ExternalForce& e) {
                       return e.body == b && (e.p_B - p_B).norm() < 1e-12;
                     }),
      m.external_forces.end());
  m.external_forces.push_back({b, p_B, ToVec3(f_W_N)});
  State& s = m.upd_state();
  m.external.clearAllBodyForces(s);
  for (const Impl::ExternalForce& e : m.external_forces) {
    m.external.addForceToBodyPoint(s, m.bodies[e.body], e.p_B, e.f_G);
  }
  if (m.cfg.restart_integrator_each_tick) m.Restart(Stage::Dynamics);
}

void Plant::ClearExternalForces() {
  Impl& m = *impl_;
  m.external_forces.clear();
  m.external.clearAllBodyForces(m.upd_state());
  if (m.cfg.restart_integrator_each_tick) m.Restart(Stage::Dynamics);
}

Eigen::Isometry3d Plant::X_WH() const {
  return ToIsometry(impl_->bodies[0].getBodyTransform(impl_->state()));
}
Eigen::Isometry3d Plant::X_WO() const {
  return ToIsometry(impl_->object_body.getBodyTransform(impl_->state()));
}
Eigen::Vector3d Plant::w_WO() const {
  return ToEigen(impl_->object_body.getBodyAngularVelocity(impl_->state()));
}
Eigen::Vector3d Plant::v_WO() const {
  return ToEigen(impl_->object_body.getBodyOriginVelocity(impl_->state()));
}
Eigen::Isometry3d Plant::X_WL(int link) const {
  const Impl& m = *impl_;
  if (link < 0 || link >= static_cast<int>(m.hand.links().size())) {
    Bad("X_WL: link index " + std::to_string(link) + " out of range");
  }
  return ToIsometry(m.bodies[m.link_body[link]].getBodyTransform(m.state()) * m.X_BL[link]);
}

std::vector<double> Plant::joint_positions() const {
  const Impl& m = *impl_;
  std::vector<double> out(m.hand.joints().size(), 0.0);
  for (std::size_t j = 0; j < out.size(); ++j) {
    if (m.joint_body[j] >= 0) out[j] = m.bodies[m.joint_body[j]].getOneQ(m.state(), 0);
  }
  return out;
}

model::HandVector Plant::drive_positions() const {
  const HandGuts& g = impl_->drives->guts();
  model::HandVector out(g.n());
  for (int k = 0; k < g.n(); ++k) out[k] = g.LinkQ(impl_->state(), k);
  return out;
}

Eigen::Vector3d Plant::g_H() const {
  return impl_->R_WH.transpose() * Eigen::Vector3d(0, 0, -impl_->cfg.gravity_m_per_s2);
}

void Plant::CalcFingertipKinematics(const Eigen::Ref<const model::HandVector>& q, int finger,
                                    Eigen::Vector3d* p_HS, model::FingerJacobian* J_S) const {
  const Impl& m = *impl_;
  if (q.size() != m.hand.num_coordinates()) Bad("CalcFingertipKinematics: q has the wrong size");
  if (finger < 0 || finger >= m.hand.num_fingers()) {
    Bad("CalcFingertipKinematics: finger index " + std::to_string(finger) + " out of range");
  }
  State s = m.state();
  m.SetJointQs(s, q);
  m.system.realize(s, Stage::Position);
  const model::Finger& f = m.hand.fingers()[finger];
  const int b = m.link_body[f.tip_link];
  const Vec3 station = m.X_BL[f.tip_link] * ToVec3(f.p_TS);
  const Transform X_WH = m.bodies[0].getBodyTransform(s);
  const Vec3 p_W = m.bodies[b].findStationLocationInGround(s, station);
  *p_HS = ToEigen(~X_WH * p_W);
  SimTK::RowVector_<Vec3> JS;
  m.matter.calcStationJacobian(s, m.bodies[b].getMobilizedBodyIndex(), station, JS);
  J_S->setZero(3, f.num_coordinates);
  for (int j : f.chain) {
    if (m.joint_body[j] < 0) continue;
    const model::Joint& joint = m.hand.joints()[j];
    const int u = m.bodies[m.joint_body[j]].getFirstUIndex(s);
    J_S->col(joint.coordinate - f.first_coordinate) +=
        joint.mimic_multiplier * ToEigen(~X_WH.R() * JS[u]);
  }
}

double Plant::CalcEnergy() const {
  const Impl& m = *impl_;
  m.system.realize(m.state(), Stage::Dynamics);
  double rotor = 0.0;
  const HandGuts& g = m.drives->guts();
  for (int k = 0; k < g.n(); ++k) {
    const double w = g.LinkU(m.state(), k);
    rotor += 0.5 * m.cfg.actuator.rotor_inertia_kg_m2 * w * w;
  }
  return m.system.calcEnergy(m.state()) + rotor;
}

PlantStats Plant::stats() const {
  const Impl& m = *impl_;
  PlantStats st;
  st.steps = m.integ->getNumStepsTaken();
  st.realizations = m.integ->getNumRealizations();
  st.error_test_failures = m.integ->getNumErrorTestFailures();
  st.convergence_failures = m.integ->getNumConvergenceTestFailures();
  st.restarts = m.restarts;
  return st;
}

const std::string& Plant::last_error() const { return impl_->last_error; }

int Plant::num_contact_surfaces() const { return impl_->tracker.getNumSurfaces(); }

}  // namespace vsg::sim
