// The plant's contact force element. Compiled as C++17 without NDEBUG (see sim/CMakeLists.txt).
#include "sim/contact_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sim/contact_trackers.h"

namespace vsg::sim::internal {

using SimTK::SpatialVec;
using SimTK::Vec3;

double CombinedModulus(double E1, double E2) {
  // Simbody combines E^{2/3} in series: k = k1 k2 / (k1 + k2), E* = k^{3/2}.
  const double k1 = std::cbrt(E1 * E1), k2 = std::cbrt(E2 * E2);
  const double k = k1 * k2 / (k1 + k2);
  return k * std::sqrt(k);
}

namespace {

// Geometry of a pair: normal (primitive → sphere, in World), depth, effective radius.
bool PairGeometry(const ContactPair& c, const Vec3& p1_G, const SimTK::Transform& X_G2,
                  Vec3* n_G, double* depth, double* radius) {
  switch (c.shape) {
    case PairShape::kTablePlane: {
      *depth = c.r1 - (p1_G[2] - c.plane_height);
      if (*depth <= 0.0) return false;
      *n_G = Vec3(0, 0, 1);
      *radius = c.r1;
      return true;
    }
    case PairShape::kSphere: {
      const Vec3 d = p1_G - X_G2 * c.p2_B;
      const double reach = c.r1 + c.r2;
      const double dd = d.normSqr();
      if (dd >= reach * reach) return false;
      const double dist = std::sqrt(dd);
      *depth = reach - dist;
      *n_G = dist > 1e-15 ? d / dist : Vec3(0, 0, 1);
      *radius = c.r1 * c.r2 / reach;
      return true;
    }
    case PairShape::kRoundedCylinder:
    case PairShape::kRoundedBox: {
      const Vec3 p_P = ~X_G2 * p1_G;
      const double reach = c.r1 + c.bound;
      if (p_P.normSqr() >= reach * reach) return false;
      const ClosestFeature f =
          c.shape == PairShape::kRoundedCylinder
              ? SphereVsRoundedCylinder(p_P, c.r1, c.r2, c.half_height, c.edge_radius)
              : SphereVsRoundedBox(p_P, c.r1, c.half_lengths, c.edge_radius);
      if (f.depth <= 0.0) return false;
      *depth = f.depth;
      *n_G = X_G2.R() * f.n_P;
      *radius = f.radius;
      return true;
    }
    case PairShape::kMesh:  // several touches: MeshTouches
      return false;
  }
  return false;
}

}  // namespace

std::vector<PairGroup> GroupPairs(const std::vector<ContactPair>& pairs) {
  std::vector<PairGroup> groups;
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
    const ContactPair& c = pairs[i];
    PairGroup* g = nullptr;
    for (PairGroup& h : groups) {
      if (h.body1 == c.body1 && h.body2 == c.body2 && h.shape == c.shape &&
          (c.shape != PairShape::kTablePlane || h.plane_height == c.plane_height)) {
        g = &h;
      }
    }
    if (g == nullptr) {
      groups.emplace_back();
      g = &groups.back();
      g->body1 = c.body1;
      g->body2 = c.body2;
      g->shape = c.shape;
      g->plane_height = c.plane_height;
    }
    g->pairs.push_back(i);
  }
  // Bounds: the centroid of the member centres, the farthest sphere surface from it.
  for (PairGroup& g : groups) {
    Vec3 c1(0), c2(0);
    for (int i : g.pairs) {
      c1 += pairs[i].p1_B;
      c2 += pairs[i].p2_B;
    }
    c1 /= static_cast<double>(g.pairs.size());
    c2 /= static_cast<double>(g.pairs.size());
    g.c1_B = c1;
    g.r1 = 0.0;
    for (int i : g.pairs) g.r1 = std::max(g.r1, (pairs[i].p1_B - c1).norm() + pairs[i].r1);
    if (g.shape == PairShape::kSphere) {
      g.c2_B = c2;
      g.r2 = 0.0;
      for (int i : g.pairs) g.r2 = std::max(g.r2, (pairs[i].p2_B - c2).norm() + pairs[i].r2);
    } else {
      g.c2_B = Vec3(0);
      g.r2 = 0.0;
      for (int i : g.pairs) g.r2 = std::max(g.r2, pairs[i].bound);
    }
  }
  return groups;
}

double GroupGap(const SimTK::Transform* X_GB, const PairGroup& g) {
  const Vec3 c1_G = X_GB[g.body1] * g.c1_B;
  if (g.shape == PairShape::kTablePlane) return c1_G[2] - g.plane_height - g.r1;
  return (c1_G - X_GB[g.body2] * g.c2_B).norm() - g.r1 - g.r2;
}

double PairGap(const SimTK::Transform* X_GB, const ContactPair& c) {
  const Vec3 p1_G = X_GB[c.body1] * c.p1_B;
  const SimTK::Transform& X_G2 = X_GB[c.body2];
  switch (c.shape) {
    case PairShape::kTablePlane:
      return p1_G[2] - c.plane_height - c.r1;
    case PairShape::kSphere:
      return (p1_G - X_G2 * c.p2_B).norm() - c.r1 - c.r2;
    case PairShape::kRoundedCylinder:
    case PairShape::kRoundedBox: {
      const Vec3 p_P = ~X_G2 * p1_G;
      const double outside = p_P.norm() - c.r1 - c.bound;
      if (outside > 0.0) return outside;
      const ClosestFeature f =
          c.shape == PairShape::kRoundedCylinder
              ? SphereVsRoundedCylinder(p_P, c.r1, c.r2, c.half_height, c.edge_radius)
              : SphereVsRoundedBox(p_P, c.r1, c.half_lengths, c.edge_radius);
      return -f.depth;
    }
    case PairShape::kMesh: {
      const Vec3 p_P = ~X_G2 * p1_G;
      const double outside = p_P.norm() - c.r1 - c.bound;
      if (outside > 0.0) return outside;
      MeshProximity::Nearest q;
      const Eigen::Vector3d p(p_P[0], p_P[1], p_P[2]);
      if (!c.mesh->FindNearest(p, std::numeric_limits<double>::infinity(), &q)) return 0.0;
      return (q.inside ? -q.distance_m : q.distance_m) - c.r1;
    }
  }
  return 0.0;
}

namespace {

// The touching points of one pair: one for the analytic shapes, up to
// MeshProximity::kMaxContacts for a mesh (one per wall of a concave corner).
struct Touch {
  Vec3 n_G{0};  // unit, primitive → sphere
  double depth{0.0}, radius{0.0};
};

// kMesh: the sphere's contacts with the mesh (see contact_model.h); false when apart. The last
// query's distance bounds the next from below (the distance is 1-Lipschitz), which spares the
// query while the sphere is farther than its radius.
int MeshTouches(const ContactPair& c, const Vec3& p1_G, const SimTK::Transform& X_G2,
                Touch* touches) {
  const Vec3 p_P = ~X_G2 * p1_G;
  const double reach = c.r1 + c.bound;
  if (p_P.normSqr() >= reach * reach) return 0;
  if (c.mesh_last_m >= 0.0 && c.mesh_last_m - (p_P - c.mesh_last_P).norm() >= c.r1) return 0;
  std::array<MeshProximity::Contact, MeshProximity::kMaxContacts> mc;
  double nearest = 0.0;
  const int n = c.mesh->FindContacts(Eigen::Vector3d(p_P[0], p_P[1], p_P[2]), c.r1, mc.data(),
                                     &nearest);
  c.mesh_last_P = p_P;
  c.mesh_last_m = n > 0 ? 0.0 : nearest;
  for (int i = 0; i < n; ++i) {
    touches[i].n_G = X_G2.R() * Vec3(mc[i].normal[0], mc[i].normal[1], mc[i].normal[2]);
    touches[i].depth = mc[i].depth_m;
    touches[i].radius = c.r1;
  }
  return n;
}

// A pair out of contact: its bristle states, if it holds any, relax to 0 with τ_r.
void RelaxBristle(const ContactPair& c, const double* z, double inv_tau, ContactCache& cache) {
  if (c.z_offset < 0) return;
  for (int k = 0; k < kBristleStates; ++k) {
    cache.zdot[c.z_offset + k] = -z[c.z_offset + k] * inv_tau;
  }
}

// One pair (see EvalContacts). Each touching point gets its Hertz–Hunt–Crossley normal force
// at the middle of its overlap; the pair's friction is one bristle on the plane normal to the
// resultant of the normal forces, at their centre, with the touches' tangential stiffnesses in
// parallel and the cone μ Σ f_n (with one touch: the single-point law of the file comment).
void EvalPair(const SimTK::Transform* X_GB, const SpatialVec* V_GB, const ContactPair& c,
              const FrictionParams& fp, double inv_tau, const double* z, SpatialVec* F_G,
              PairResult& out, ContactCache& cache) {
  out = PairResult{};
  const SimTK::Transform& X_G1 = X_GB[c.body1];
  const SimTK::Transform& X_G2 = X_GB[c.body2];
  const Vec3 p1_G = X_G1 * c.p1_B;
  std::array<Touch, MeshProximity::kMaxContacts> touch;
  int nt = 0;
  if (c.shape == PairShape::kMesh) {
    nt = MeshTouches(c, p1_G, X_G2, touch.data());
  } else if (PairGeometry(c, p1_G, X_G2, &touch[0].n_G, &touch[0].depth, &touch[0].radius)) {
    nt = 1;
  }
  if (nt == 0) {
    RelaxBristle(c, z, inv_tau, cache);
    return;
  }
  const SpatialVec& V1 = V_GB[c.body1];
  const SpatialVec& V2 = V_GB[c.body2];
  Vec3 F_normal(0), p_sum(0), n_sum(0);
  double fn_sum = 0.0, potential = 0.0, sqrt_a2_sum = 0.0;
  double a_fn_sum = 0.0, a3_sum = 0.0;  // torsion: Σ a_i f_n,i [m·N], Σ a_i³ [m³]
  for (int i = 0; i < nt; ++i) {
    const Vec3& n = touch[i].n_G;
    const double d = touch[i].depth;
    // Contact point half-way into the overlap; velocities of both bodies' stations there.
    const Vec3 p_G = p1_G - (c.r1 - 0.5 * d) * n;
    const Vec3 r1 = p_G - X_G1.p(), r2 = p_G - X_G2.p();
    const Vec3 v_rel = (V1[1] + V1[0] % r1) - (V2[1] + V2[0] % r2);  // sphere w.r.t. primitive
    const double d_dot = -(~v_rel * n);
    const double a2 = touch[i].radius * d;  // contact radius squared
    const double fH = (4.0 / 3.0) * c.modulus_Pa * d * std::sqrt(a2);
    const double fn = std::max(0.0, fH * (1.0 + 1.5 * c.dissipation_s_per_m * d_dot));
    const Vec3 F = fn * n;
    if (nt > 1) {  // one touch: applied with the friction below, in one sum as before
      F_G[c.body1] += SpatialVec(r1 % F, F);
      F_G[c.body2] -= SpatialVec(r2 % F, F);
    }
    F_normal += F;
    fn_sum += fn;
    potential += 0.4 * fH * d;
    const double a = std::sqrt(a2);
    sqrt_a2_sum += a;
    a_fn_sum += a * fn;
    a3_sum += a * a2;
    if (nt == 1) {
      p_sum = p_G;
      n_sum = n;
    } else {
      p_sum += fn * p_G;
      n_sum += F;
    }
  }
  // The friction point and plane.
  Vec3 p_G = p_sum, n = n_sum;
  if (nt > 1) {
    p_G = fn_sum > 0.0 ? p_sum / fn_sum : p1_G - (c.r1 - 0.5 * touch[0].depth) * touch[0].n_G;
    const double len = n_sum.norm();
    n = len > 0.0 ? n_sum / len : touch[0].n_G;
  }
  const Vec3 r1 = p_G - X_G1.p(), r2 = p_G - X_G2.p();
  Vec3 F_t(0);
  const bool has_z = c.z_offset >= 0;
  if (c.mu > 0.0 && !has_z) ++cache.misses;  // touching without states: friction with z = 0
  if (c.mu > 0.0) {
    const Vec3 v_rel = (V1[1] + V1[0] % r1) - (V2[1] + V2[0] % r2);
    const Vec3 zv = has_z ? Vec3(z[c.z_offset], z[c.z_offset + 1], z[c.z_offset + 2]) : Vec3(0);
    const double zn = ~zv * n;
    const Vec3 z_t = zv - zn * n;
    const Vec3 v_t = v_rel - (~v_rel * n) * n;
    const double k_t = fp.stiffness_ratio * 2.0 * c.modulus_Pa * sqrt_a2_sum;
    const Vec3 trial = -k_t * z_t - (k_t * fp.damping_time_s) * v_t;
    const double limit = c.mu * fn_sum;
    const double trial_norm = trial.norm();
    F_t = trial_norm > limit && trial_norm > 0.0 ? (limit / trial_norm) * trial : trial;
    if (nt > 1) {
      F_G[c.body1] += SpatialVec(r1 % F_t, F_t);
      F_G[c.body2] -= SpatialVec(r2 % F_t, F_t);
    }
    // Bristle rate: follow the slip, flow back onto the cone when stretched beyond it, and
    // drop any normal component.
    Vec3 zd = v_t - (zn * inv_tau) * n;
    const double z_norm = z_t.norm();
    const double z_max = k_t > 0.0 ? limit / k_t : 0.0;
    if (z_norm > z_max && z_norm > 0.0) zd -= ((z_norm - z_max) * inv_tau / z_norm) * z_t;
    // Torsion of the patch about n (file comment): equal and opposite torques on both bodies.
    const double w_n = ~(V1[0] - V2[0]) * n;
    const double theta = has_z ? z[c.z_offset + 3] : 0.0;
    const double k_r =
        fp.torsion_scale * (4.0 / 3.0) * fp.stiffness_ratio * c.modulus_Pa * a3_sum;
    const double tau_trial = -k_r * theta - (k_r * fp.damping_time_s) * w_n;
    const double tau_limit = fp.torsion_scale * (3.0 * SimTK::Pi / 16.0) * c.mu * a_fn_sum;
    const double tau = std::clamp(tau_trial, -tau_limit, tau_limit);
    const Vec3 M = tau * n;
    F_G[c.body1] += SpatialVec(M, Vec3(0));
    F_G[c.body2] -= SpatialVec(M, Vec3(0));
    double theta_dot = w_n;
    const double theta_max = k_r > 0.0 ? tau_limit / k_r : 0.0;
    if (std::abs(theta) > theta_max) {
      theta_dot -= (std::abs(theta) - theta_max) * inv_tau * (theta > 0.0 ? 1.0 : -1.0);
    }
    if (has_z) {
      for (int k = 0; k < 3; ++k) cache.zdot[c.z_offset + k] = zd[k];
      cache.zdot[c.z_offset + 3] = theta_dot;
    }
  }
  const Vec3 F = F_normal + F_t;
  if (nt == 1) {
    F_G[c.body1] += SpatialVec(r1 % F, F);
    F_G[c.body2] -= SpatialVec(r2 % F, F);
  }
  out.active = true;
  out.p_G = p_G;
  out.n_G = n;
  out.F1_G = F;
  out.normal_N = fn_sum;
  out.potential_J = potential;
}

}  // namespace

void EvalContacts(const SimTK::Transform* X_GB, const SpatialVec* V_GB,
                  const std::vector<ContactPair>& pairs, const std::vector<PairGroup>& groups,
                  const FrictionParams& fp, const double* z, SpatialVec* F_G,
                  ContactCache& cache) {
  cache.pairs.resize(pairs.size());
  std::fill(cache.zdot.begin(), cache.zdot.end(), 0.0);  // free pool slots stay at z = 0
  cache.misses = 0;
  const double inv_tau = 1.0 / fp.relaxation_time_s;
  for (const PairGroup& g : groups) {
    const Vec3 c1_G = X_GB[g.body1] * g.c1_B;
    bool apart = false;
    if (g.shape == PairShape::kTablePlane) {
      apart = c1_G[2] - g.plane_height >= g.r1;
    } else {
      const double reach = g.r1 + g.r2;
      apart = (c1_G - X_GB[g.body2] * g.c2_B).normSqr() >= reach * reach;
    }
    if (!apart) {
      for (int i : g.pairs) {
        EvalPair(X_GB, V_GB, pairs[i], fp, inv_tau, z, F_G, cache.pairs[i], cache);
      }
      continue;
    }
    for (int i : g.pairs) {
      cache.pairs[i] = PairResult{};
      const ContactPair& c = pairs[i];
      RelaxBristle(c, z, inv_tau, cache);
    }
  }
}

}  // namespace vsg::sim::internal
