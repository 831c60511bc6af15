// The Simbody elements of the plant (sim/plant_internal.h). Compiled as C++17 without NDEBUG
// (see sim/CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <utility>

#include "sim/plant_internal.h"

namespace vsg::sim::internal {

// ---------------------------------------------------------------------------------------------
const Transform* BodyTransforms(const SimTK::SimbodyMatterSubsystem& matter, const State& s) {
  const int nb = matter.getNumBodies();
  const Transform* first = &matter.getMobilizedBody(MobilizedBodyIndex(0)).getBodyTransform(s);
  const Transform* last =
      &matter.getMobilizedBody(MobilizedBodyIndex(nb - 1)).getBodyTransform(s);
  return last == first + (nb - 1) ? first : nullptr;
}

const SpatialVec* BodyVelocities(const SimTK::SimbodyMatterSubsystem& matter, const State& s) {
  const int nb = matter.getNumBodies();
  const SpatialVec* first = &matter.getMobilizedBody(MobilizedBodyIndex(0)).getBodyVelocity(s);
  const SpatialVec* last =
      &matter.getMobilizedBody(MobilizedBodyIndex(nb - 1)).getBodyVelocity(s);
  return last == first + (nb - 1) ? first : nullptr;
}

bool BodyArraysContiguous(const SimTK::SimbodyMatterSubsystem& matter, const State& s) {
  const Transform* X = BodyTransforms(matter, s);
  const SpatialVec* V = BodyVelocities(matter, s);
  if (X == nullptr || V == nullptr) return false;
  for (MobilizedBodyIndex b(0); b < matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    if (&mb.getBodyTransform(s) != X + b || &mb.getBodyVelocity(s) != V + b) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
void ArmMotionImpl::calcPrescribedPosition(const State& s, int nq, Real* q) const {
  const Eigen::Vector3d p = arm_->Evaluate(s.getTime()).p_WH_m;
  for (int i = 0; i < nq; ++i) q[i] = p[i];
}
void ArmMotionImpl::calcPrescribedPositionDot(const State& s, int nq, Real* qd) const {
  const Eigen::Vector3d v = arm_->Evaluate(s.getTime()).v_WH_m_per_s;
  for (int i = 0; i < nq; ++i) qd[i] = v[i];
}
void ArmMotionImpl::calcPrescribedPositionDotDot(const State& s, int nq, Real* qdd) const {
  const Eigen::Vector3d a = arm_->Evaluate(s.getTime()).a_WH_m_per_s2;
  for (int i = 0; i < nq; ++i) qdd[i] = a[i];
}

// ---------------------------------------------------------------------------------------------
namespace {

// Solves A x = b for a small symmetric positive definite A by Cholesky, overwriting A with its
// factor (no allocation; A = GᵀMG + B is positive definite for B > 0 or a non-degenerate M).
void CholeskySolveInPlace(Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const int n = static_cast<int>(A.rows());
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0.0)) Bad("internal: the joint block mass matrix is not positive definite");
    const double l = std::sqrt(d);
    A(j, j) = l;
    for (int i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= A(i, k) * A(j, k);
      A(i, j) = v / l;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= A(i, k) * x[k];
    x[i] = v / A(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    double v = x[i];
    for (int k = i + 1; k < n; ++k) v -= A(k, i) * x[k];
    x[i] = v / A(i, i);
  }
}

}  // namespace

HandGuts::HandGuts(const SimTK::SimbodyMatterSubsystem* matter, ActuatorConfig a,
                   std::vector<MobilizedBodyIndex> lead, std::vector<double> effort,
                   std::vector<JointBlock> blocks, int num_bristle_states)
    : SimTK::Subsystem::Guts("vsg hand", "3"),
      matter_(matter),
      a_(a),
      lead_(std::move(lead)),
      effort_(std::move(effort)),
      blocks_(std::move(blocks)),
      num_z_(num_bristle_states) {
  drive_block_.assign(lead_.size(), -1);
  drive_row_.assign(lead_.size(), -1);
  for (std::size_t k = 0; k < lead_.size(); ++k) {
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
      for (std::size_t r = 0; r < blocks_[bi].mob.size(); ++r) {
        if (blocks_[bi].mob[r] == lead_[k]) {
          drive_block_[k] = static_cast<int>(bi);
          drive_row_[k] = static_cast<int>(r);
        }
      }
    }
    if (drive_block_[k] < 0) Bad("internal: actuated coordinate outside every joint block");
  }
}

int HandGuts::realizeSubsystemTopologyImpl(State& s) const {
  auto* self = const_cast<HandGuts*>(this);
  // The command enters at the acceleration stage (the projection), so changing it keeps the
  // forces of the Dynamics stage valid.
  self->tau_ = allocateDiscreteVariable(s, Stage::Acceleration,
                                        new SimTK::Value<Vector>(Vector(n(), 0.0)));
  if (num_z_ > 0) self->z_ = allocateZ(s, Vector(num_z_, 0.0));
  self->cache_ = allocateCacheEntry(s, Stage::Dynamics, new SimTK::Value<ContactCache>());
  return 0;
}

int HandGuts::realizeSubsystemAccelerationImpl(const State& s) const {
  ProjectAccelerations(s);
  if (num_z_ > 0) {
    Vector& zd = updZDot(s);
    double* out = zd.updContiguousScalarData();
    if (has_contact_model_) {
      const ContactCache& c = Cache(s);
      std::copy(c.zdot.begin(), c.zdot.end(), out);
    } else {
      std::fill(out, out + num_z_, 0.0);
    }
  }
  return 0;
}

void HandGuts::IndexState(const State& s) const {
  u_.clear();
  m_.clear();
  a_mat_.clear();
  rhs_.clear();
  sol_.clear();
  qdd0_.clear();
  h_.clear();
  p_joint_.clear();
  for (const JointBlock& b : blocks_) {
    std::vector<int> us;
    for (const MobilizedBodyIndex& m : b.mob) {
      us.push_back(matter_->getMobilizedBody(m).getFirstUIndex(s));
    }
    u_.push_back(us);
    const int k = static_cast<int>(b.mob.size());
    const int cols = static_cast<int>(b.armature.size());
    m_.emplace_back(k, k);
    a_mat_.emplace_back(cols, cols);
    rhs_.emplace_back(cols);
    sol_.emplace_back(cols);
    qdd0_.emplace_back(k);
    h_.emplace_back(k);
    p_joint_.emplace_back(k);
  }
  lead_u_.clear();
  lead_q_.clear();
  for (const MobilizedBodyIndex& m : lead_) {
    lead_u_.push_back(matter_->getMobilizedBody(m).getFirstUIndex(s));
    lead_q_.push_back(matter_->getMobilizedBody(m).getFirstQIndex(s));
  }
  // Every body moved by a block joint (its own or an outboard one).
  terms_.clear();
  std::size_t max_rows = 0;
  for (SimTK::MobilizedBodyIndex b(1); b < matter_->getNumBodies(); ++b) {
    BodyTerm t;
    t.body = b;
    for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
      for (std::size_t r = 0; r < blocks_[bi].mob.size(); ++r) {
        for (MobilizedBodyIndex a = b; a != SimTK::GroundIndex;
             a = matter_->getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex()) {
          if (a == blocks_[bi].mob[r]) {
            t.rows.emplace_back(static_cast<int>(bi), static_cast<int>(r));
            break;
          }
        }
      }
    }
    if (t.rows.empty()) continue;
    const SimTK::MassProperties& mp = matter_->getMobilizedBody(b).getBodyMassProperties(s);
    t.mass = mp.getMass();
    t.com_B = mp.getMassCenter();
    t.I_cm_B = mp.calcCentralInertia().toMat33();
    for (int i = 0; i < 3; ++i) {
      t.c[i] = t.com_B[i];
      for (int j = 0; j < 3; ++j) t.I[3 * i + j] = t.I_cm_B(i, j);
    }
    max_rows = std::max(max_rows, t.rows.size());
    terms_.push_back(std::move(t));
  }
  w_.assign(max_rows, Vec3(0));
  v_.assign(max_rows, Vec3(0));
  X_term_.assign(terms_.size(), nullptr);
  // H in the body frame, from this (position-realised) state.
  h_B_.clear();
  row_term_.clear();
  for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
    h_B_.emplace_back();
    row_term_.emplace_back();
    for (const MobilizedBodyIndex& m : blocks_[bi].mob) {
      const MobilizedBody& mb = matter_->getMobilizedBody(m);
      if (mb.getNumU(s) != 1 || mb.getNumQ(s) != 1) Bad("internal: a hand joint is not 1-dof");
      const Rotation& R_GB = mb.getBodyRotation(s);
      const SpatialVec H = mb.getHCol(s, SimTK::MobilizerUIndex(0));
      h_B_[bi].push_back(SpatialVec(~R_GB * H[0], ~R_GB * H[1]));
      int term = -1;
      for (std::size_t t = 0; t < terms_.size(); ++t) {
        if (terms_[t].body == m) term = static_cast<int>(t);
      }
      if (term < 0) Bad("internal: a hand joint's body has no mass term");
      row_term_[bi].push_back(term);
    }
  }
  contiguous_ = BodyArraysContiguous(*matter_, s);
  {
    // AssembleMassBlocks reads rotations as 9 doubles: SimTK's Mat33 is column-major.
    const SimTK::Mat33& R = matter_->getMobilizedBody(MobilizedBodyIndex(0)).getBodyRotation(s)
                                .asMat33();
    if (&R(1, 0) != &R(0, 0) + 1 || &R(0, 1) != &R(0, 0) + 3 || &R(2, 2) != &R(0, 0) + 8) {
      Bad("internal: unexpected SimTK::Mat33 layout");
    }
  }
  indexed_ = true;
}

void HandGuts::AssembleMassBlocks(const State& s) const {
  const Transform* X = contiguous_ ? BodyTransforms(*matter_, s) : nullptr;
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    X_term_[t] = X != nullptr ? X + terms_[t].body
                              : &matter_->getMobilizedBody(terms_[t].body).getBodyTransform(s);
  }
  // Plain arithmetic on doubles (SimTK's small-matrix element access is not inlined in this
  // build; rotations are column-major, checked at IndexState): this runs at every evaluation.
  auto rot = [](const Transform& X_GB) { return &X_GB.R().asMat33()(0, 0); };
  // H_G = R_GB H_B for Pin and Slider (H_FM constant in M; the hand's joints are these).
  for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
    m_[bi].setZero();
    for (std::size_t r = 0; r < blocks_[bi].mob.size(); ++r) {
      const Transform& X_GB = *X_term_[row_term_[bi][r]];
      const double* R = rot(X_GB);  // R(i, j) = R[i + 3 j]
      const double* hb = &h_B_[bi][r][0][0];  // (w_B, v_B)
      double* h = &h_[bi][r][0][0];
      for (int i = 0; i < 3; ++i) {
        h[i] = R[i] * hb[0] + R[i + 3] * hb[1] + R[i + 6] * hb[2];
        h[3 + i] = R[i] * hb[3] + R[i + 3] * hb[4] + R[i + 6] * hb[5];
      }
      const double* p = &X_GB.p()[0];
      double* pj = &p_joint_[bi][r][0];
      for (int i = 0; i < 3; ++i) pj[i] = p[i];
    }
  }
  for (std::size_t ti = 0; ti < terms_.size(); ++ti) {
    const BodyTerm& t = terms_[ti];
    const Transform& X_GB = *X_term_[ti];
    const double* R = rot(X_GB);
    const double* p = &X_GB.p()[0];
    const double* I = t.I;
    const double* c_B = t.c;
    double p_com[3];
    for (int i = 0; i < 3; ++i) {
      p_com[i] = p[i] + R[i] * c_B[0] + R[i + 3] * c_B[1] + R[i + 6] * c_B[2];
    }
    const int nr = static_cast<int>(t.rows.size());
    for (int k = 0; k < nr; ++k) {
      const auto [bi, r] = t.rows[k];
      const double* H = &h_[bi][r][0][0];
      const double* pj = &p_joint_[bi][r][0];
      const double* w = H;
      const double d[3] = {p_com[0] - pj[0], p_com[1] - pj[1], p_com[2] - pj[2]};
      // Mass-centre velocity per unit u (World), angular velocity in the body frame (Rᵀ w).
      double* v = &v_[k][0];
      v[0] = H[3] + w[1] * d[2] - w[2] * d[1];
      v[1] = H[4] + w[2] * d[0] - w[0] * d[2];
      v[2] = H[5] + w[0] * d[1] - w[1] * d[0];
      double* wb = &w_[k][0];
      for (int i = 0; i < 3; ++i) wb[i] = R[3 * i] * w[0] + R[3 * i + 1] * w[1] + R[3 * i + 2] * w[2];
    }
    for (int i = 0; i < nr; ++i) {
      const double* wi = &w_[i][0];
      const double Iw[3] = {I[0] * wi[0] + I[1] * wi[1] + I[2] * wi[2],
                            I[3] * wi[0] + I[4] * wi[1] + I[5] * wi[2],
                            I[6] * wi[0] + I[7] * wi[1] + I[8] * wi[2]};
      const double* vi = &v_[i][0];
      for (int j = 0; j <= i; ++j) {
        if (t.rows[j].first != t.rows[i].first) continue;
        const double* wj = &w_[j][0];
        const double* vj = &v_[j][0];
        const double e = t.mass * (vi[0] * vj[0] + vi[1] * vj[1] + vi[2] * vj[2]) +
                         wj[0] * Iw[0] + wj[1] * Iw[1] + wj[2] * Iw[2];
        Eigen::MatrixXd& M = m_[t.rows[i].first];
        M(t.rows[i].second, t.rows[j].second) += e;
        if (j != i) M(t.rows[j].second, t.rows[i].second) += e;
      }
    }
  }
}

void HandGuts::ProjectAccelerations(const State& s) const {
  if (blocks_.empty()) return;
  // Right-hand sides Gᵀ M q̈₀ (Simbody's accelerations carry every force but the drives), or
  // Gᵀ τ_p for a locked hand (the same, see above).
  const double* tau_p = nullptr;
  if (hand_locked_) {
    matter_->findMotionForces(s, motion_forces_);
    tau_p = motion_forces_.getContiguousScalarData();
  }
  Project(s, tau_p, 1.0, s.updUDot().updContiguousScalarData(),
          s.updQDotDot().updContiguousScalarData());
}

void HandGuts::Project(const State& s, const double* tau_p, double tau_sign, double* udot,
                       double* qdotdot) const {
  if (blocks_.empty()) return;
  if (!indexed_) IndexState(s);
  AssembleMassBlocks(s);
  // Right-hand sides Gᵀ τ_p, or Gᵀ M q̈₀ from the udot given, plus the drive torques
  // Gᵀ e_lead τ_k.
  for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
    const JointBlock& b = blocks_[bi];
    const std::vector<int>& us = u_[bi];
    const int k = static_cast<int>(b.mob.size());
    Eigen::VectorXd& rhs = rhs_[bi];
    Eigen::MatrixXd& A = a_mat_[bi];
    rhs.setZero();
    A.setZero();
    const Eigen::MatrixXd& M = m_[bi];
    if (tau_p != nullptr) {
      for (int r = 0; r < k; ++r) rhs[b.column[r]] += b.g[r] * tau_sign * tau_p[us[r]];
    } else {
      Eigen::VectorXd& qdd0 = qdd0_[bi];
      for (int r = 0; r < k; ++r) qdd0[r] = udot[us[r]];
      for (int r = 0; r < k; ++r) rhs[b.column[r]] += b.g[r] * M.row(r).dot(qdd0);
    }
    for (int r = 0; r < k; ++r) {
      const int cr = b.column[r];
      for (int r2 = 0; r2 < k; ++r2) A(cr, b.column[r2]) += b.g[r] * b.g[r2] * M(r, r2);
    }
    for (int c = 0; c < static_cast<int>(b.armature.size()); ++c) A(c, c) += b.armature[c];
  }
  const Vector& cmd = Command(s);
  const double* u = s.getU().getContiguousScalarData();
  for (int k = 0; k < n(); ++k) {
    const int bi = drive_block_[k], r = drive_row_[k];
    const JointBlock& b = blocks_[bi];
    rhs_[bi][b.column[r]] += b.g[r] * DriveTorque(cmd[k], u[lead_u_[k]], k);
  }
  for (std::size_t bi = 0; bi < blocks_.size(); ++bi) {
    const JointBlock& b = blocks_[bi];
    const std::vector<int>& us = u_[bi];
    CholeskySolveInPlace(a_mat_[bi], rhs_[bi], sol_[bi]);
    for (int r = 0; r < static_cast<int>(b.mob.size()); ++r) {
      const double qdd = b.g[r] * sol_[bi][b.column[r]];
      udot[us[r]] = qdd;
      if (qdotdot != nullptr) qdotdot[us[r]] = qdd;  // Pin and Slider: q̇ = u
    }
  }
}

// ---------------------------------------------------------------------------------------------
void JointForceImpl::IndexState(const State& s) const {
  auto qi = [&](MobilizedBodyIndex b) {
    return int(matter_->getMobilizedBody(b).getFirstQIndex(s));
  };
  for (const Wire& w : wires_) {
    wire_lead_.push_back(qi(w.lead));
    wire_follower_.push_back(qi(w.follower));
  }
  for (const Stop& st : stops_) stop_index_.push_back(qi(st.body));
  // Single-mobility joints (Pin, Slider) with q̇ = u: the q and u indices agree.
  auto same = [&](MobilizedBodyIndex b) {
    const MobilizedBody& mb = matter_->getMobilizedBody(b);
    if (int(mb.getFirstUIndex(s)) != int(mb.getFirstQIndex(s))) {
      Bad("internal: joint q and u indices differ");
    }
  };
  for (const Stop& st : stops_) same(st.body);
  for (const Wire& w : wires_) {
    same(w.lead);
    same(w.follower);
  }
  indexed_ = true;
}

void JointForceImpl::calcForce(const State& s, SimTK::Vector_<SpatialVec>&,
                               SimTK::Vector_<Vec3>&, Vector& mobility) const {
  if (!indexed_) IndexState(s);
  const double* q = s.getQ().getContiguousScalarData();
  const double* u = s.getU().getContiguousScalarData();
  double* f_u = mobility.updContiguousScalarData();
  for (std::size_t i = 0; i < wires_.size(); ++i) {
    const Wire& w = wires_[i];
    const int l = wire_lead_[i], fo = wire_follower_[i];
    const double e = q[fo] - w.multiplier * q[l] - w.offset;
    const double ed = u[fo] - w.multiplier * u[l];
    const double f = -k_ * e - d_ * ed;  // generalised force on the follower
    f_u[fo] += f;
    f_u[l] -= w.multiplier * f;
  }
  for (std::size_t i = 0; i < stops_.size(); ++i) {
    const Stop& st = stops_[i];
    const int j = stop_index_[i];
    if (q[j] > st.upper) {
      f_u[j] += std::min(-k_stop_ * (q[j] - st.upper) * (1.0 + d_stop_ * u[j]), 0.0);
    } else if (q[j] < st.lower) {
      f_u[j] += std::max(k_stop_ * (st.lower - q[j]) * (1.0 - d_stop_ * u[j]), 0.0);
    }
  }
}

Real JointForceImpl::calcPotentialEnergy(const State& s) const {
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

// ---------------------------------------------------------------------------------------------
ContactForceImpl::ContactForceImpl(const SimTK::SimbodyMatterSubsystem* matter,
                                   const HandSubsystem* hand, std::vector<ContactPair> pairs,
                                   FrictionParams friction, double g_m_per_s2)
    : matter_(matter),
      hand_(hand),
      pairs_(std::move(pairs)),
      friction_(friction),
      groups_(GroupPairs(pairs_)),
      g_(g_m_per_s2) {}

void ContactForceImpl::IndexMasses(const State& s) const {
  const int nb = matter_->getNumBodies();
  mass_.assign(nb, 0.0);
  com_B_.assign(nb, Vec3(0));
  for (SimTK::MobilizedBodyIndex b(1); b < nb; ++b) {
    const SimTK::MassProperties& mp = matter_->getMobilizedBody(b).getBodyMassProperties(s);
    mass_[b] = mp.getMass();
    com_B_[b] = mp.getMassCenter();
  }
  contiguous_ = BodyArraysContiguous(*matter_, s);
}

void ContactForceImpl::calcForce(const State& s, SimTK::Vector_<SpatialVec>& F_G,
                                 SimTK::Vector_<Vec3>&, Vector&) const {
  const HandGuts& g = hand_->guts();
  const int nb = matter_->getNumBodies();
  if (static_cast<int>(mass_.size()) != nb) IndexMasses(s);
  const Transform* X = contiguous_ ? BodyTransforms(*matter_, s) : nullptr;
  const SpatialVec* V = contiguous_ ? BodyVelocities(*matter_, s) : nullptr;
  if (X == nullptr || V == nullptr) {
    X_.resize(nb);
    V_.resize(nb);
    for (SimTK::MobilizedBodyIndex b(0); b < nb; ++b) {
      const MobilizedBody& mb = matter_->getMobilizedBody(b);
      X_[b] = mb.getBodyTransform(s);
      V_[b] = mb.getBodyVelocity(s);
    }
    X = X_.data();
    V = V_.data();
  }
  SpatialVec* F = ContiguousData(F_G);
  if (F == nullptr) Bad("internal: the body force vector is not contiguous");
  if (g_ > 0.0) {  // gravity m g at the mass centre, as Simbody's Force::Gravity
    for (int b = 1; b < nb; ++b) {
      const Vec3 f(0.0, 0.0, -mass_[b] * g_);
      F[b] += SpatialVec((X[b].R() * com_B_[b]) % f, f);
    }
  }
  ContactCache& cache = g.UpdCache(s);
  const Vector& z = g.Z(s);
  cache.zdot.resize(z.size());
  EvalContacts(X, V, pairs_, groups_, friction_, z.size() > 0 ? &z[0] : nullptr, F, cache);
  if (cache.misses > 0) ++misses_;
}

Real ContactForceImpl::calcPotentialEnergy(const State& s) const {
  double pe = 0.0;
  for (const PairResult& r : hand_->guts().Cache(s).pairs) pe += r.potential_J;
  const int nb = matter_->getNumBodies();
  if (static_cast<int>(mass_.size()) != nb) IndexMasses(s);
  for (SimTK::MobilizedBodyIndex b(1); b < nb; ++b) {  // gravity, zero at z = 0
    pe += mass_[b] * g_ * (matter_->getMobilizedBody(b).getBodyTransform(s) * com_B_[b])[2];
  }
  return pe;
}

// ---------------------------------------------------------------------------------------------
LinearCouplerImpl::LinearCouplerImpl(SimTK::SimbodyMatterSubsystem& matter,
                                     const MobilizedBody& lead, const MobilizedBody& follower,
                                     double multiplier, double offset)
    : Implementation(matter, 1, 0, 0), m_(multiplier), o_(offset) {
  lead_ = addConstrainedMobilizer(lead);
  follower_ = addConstrainedMobilizer(follower);
}

void LinearCouplerImpl::calcPositionErrors(
    const State& s, const SimTK::Array_<Transform, SimTK::ConstrainedBodyIndex>&,
    const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& q, SimTK::Array_<Real>& err) const {
  err[0] = getOneQ(s, q, follower_, MobilizerQIndex(0)) -
           m_ * getOneQ(s, q, lead_, MobilizerQIndex(0)) - o_;
}

void LinearCouplerImpl::calcPositionDotErrors(
    const State& s, const SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qd, SimTK::Array_<Real>& err) const {
  err[0] = getOneQDot(s, qd, follower_, MobilizerQIndex(0)) -
           m_ * getOneQDot(s, qd, lead_, MobilizerQIndex(0));
}

void LinearCouplerImpl::calcPositionDotDotErrors(
    const State& s, const SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qdd, SimTK::Array_<Real>& err) const {
  err[0] = getOneQDotDot(s, qdd, follower_, MobilizerQIndex(0)) -
           m_ * getOneQDotDot(s, qdd, lead_, MobilizerQIndex(0));
}

void LinearCouplerImpl::addInPositionConstraintForces(
    const State& s, const SimTK::Array_<Real>& lambda,
    SimTK::Array_<SpatialVec, SimTK::ConstrainedBodyIndex>&,
    SimTK::Array_<Real, SimTK::ConstrainedQIndex>& qf) const {
  addInOneQForce(s, follower_, MobilizerQIndex(0), lambda[0], qf);
  addInOneQForce(s, lead_, MobilizerQIndex(0), -m_ * lambda[0], qf);
}

}  // namespace vsg::sim::internal
