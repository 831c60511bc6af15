/// @file
/// The expanding polytope behind CalcGraspQuality: an incremental (beneath–beyond) simplicial
/// convex hull that only grows where the answer is decided.
///
/// Phase 1 seeds a full-dimensional simplex of input points and, while some facet has the origin
/// on its outer side, adds the input point furthest along that facet's normal; if no point lies
/// beyond such a facet, the facet's hyperplane separates the origin from the hull (ε = 0).
/// Phase 2 (origin strictly inside) repeatedly takes the facet nearest the origin, evaluates the
/// support function h(u) = max_i u·w_i in its normal direction u and either stops (h(u) equals
/// the facet distance, so that hyperplane supports the full hull and no facet is nearer because
/// the current polytope lies inside the hull) or adds the support point. This is the
/// expanding-polytope algorithm (G. van den Bergen, "Proximity queries and penetration depth
/// computation on 3D game objects", GDC 2001) in d dimensions; ε is exact up to the stopping
/// tolerance, since ε ∈ [facet distance, h(u)].
///
/// What makes it fast (5 contacts × 8 edges: ~18 of the 40 points, ~500 facets made): facets
/// live in a pool reused across calls; a new facet's hyperplane comes from the pencil of its two
/// neighbours' hyperplanes in O(d) with a propagated bound on its roundoff (QR only when that
/// bound or the measured distances exceed kPlaneRelTol); new facets are linked across ridges by
/// exact vertex bit sets in a hash table (pivoting around (d−3)-faces above 64 points); the
/// visibility tests and the ridge matching, whose outcomes are coin flips, select by masks
/// instead of branching (mispredicted branches were most of the time); and the search for the
/// nearest facet skips facets beyond the best support value seen.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "planner/quality_internal.h"

namespace vsg::planner::internal {
namespace {

template <int D>
using Point = Eigen::Matrix<double, D, 1>;

/// a · b (Eigen's fixed-size dot: SIMD, unrolled).
template <int D>
inline double Dot(const Point<D>& a, const Point<D>& b) {
  return a.dot(b);
}

/// A facet hyperplane is trusted when the bound on its vertices' distances from it is below
/// this (relative to the largest point norm); a QR fit gets ~1e-15, a plane from the pencil
/// inherits its parents' bounds (see PlaneFromPencil) and is refitted by QR beyond this.
constexpr double kPlaneRelTol = 5e-13;

/// Number of set bits of 0 … 63 (std::popcount is a library call without -mpopcnt).
constexpr std::array<int8_t, 64> kBitCount = [] {
  std::array<int8_t, 64> count{};
  for (int i = 1; i < 64; ++i) count[i] = static_cast<int8_t>(count[i >> 1] + (i & 1));
  return count;
}();

/// A simplicial facet: D vertices, the neighbour across the ridge opposite each vertex and the
/// outward hyperplane normal · x = offset.
template <int D>
struct Facet {
  // What a visibility test reads first, together.
  Point<D> normal{Point<D>::Zero()};
  double offset{0.0};
  /// During an insertion: signed distance of the new point from this facet's hyperplane (set
  /// when tested).
  double test_distance{0.0};
  int visible_stamp{0};
  int tested_stamp{0};
  /// Upper bound on |normal · vertex − offset| over the vertices (roundoff of the plane).
  double residual{0.0};
  std::array<int, D> nb{};
  std::array<int, D> v{};
  /// Bit set of the vertices (when there are at most 64 points).
  uint64_t mask{0};
  /// back[q]: the position of this facet in facets[nb[q]].nb.
  std::array<int8_t, D> back{};
};

/// A hash-table slot for matching the ridges of new facets (valid when stamp is current):
/// the ridge's vertex bit set and facet · 8 + position of the first facet on it (−1 once the
/// second one has been linked to it).
struct RidgeSlot {
  uint64_t key{0};
  int facet{-1};
  int stamp{0};
};

/// A new facet with unlinked ridges: bit k of `positions` is set when the ridge opposite its
/// vertex k is still to be matched.
struct OpenFacet {
  int facet{0};
  unsigned positions{0};
};

template <int D>
class ExpandingHull {
 public:
  HullStatus Run(const double* points, int n, bool full_hull, double epsilon_floor,
                 HullQuality* out, HullStats* stats) {
    stats_ = stats;
    pts_.resize(static_cast<size_t>(n));
    scale_ = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < D; ++k) {
        pts_[i][k] = points[static_cast<size_t>(i) * D + k];
      }
      scale_ = std::max(scale_, std::sqrt(Dot<D>(pts_[i], pts_[i])));
    }
    tol_ = kHullRelTol * scale_;
    roundoff_ = (D + 2) * std::numeric_limits<double>::epsilon() * scale_;
    num_facets_ = 0;
    NewFacet();  // slot 0: never a facet, the target of discarded links (LinkByRidgeMasks)
    alive_[0] = 0;
    inserted_.assign(static_cast<size_t>(n), 0);
    // Stamps keep growing over runs (new facets start at 0, table slots keep theirs), so
    // nothing needs clearing; restart them long before they could overflow.
    if (stamp_ > (1 << 30)) {
      stamp_ = 0;
      for (RidgeSlot& r : table_) r.stamp = 0;
      for (Facet<D>& f : facets_) f.visible_stamp = f.tested_stamp = 0;
    }
    use_masks_ = n <= 64;
    if (!use_masks_) horizon_new_.resize(facets_.size());
    const double not_computed = std::numeric_limits<double>::quiet_NaN();
    *out = HullQuality{};
    out->volume = full_hull ? 0.0 : not_computed;

    std::array<int, D + 1> simplex{};
    if (scale_ == 0.0 || !ChooseInitialSimplex(&simplex)) {
      return HullStatus::kOk;  // flat: origin not strictly inside, zero volume, no facets
    }
    if (!MakeInitialFacets(simplex)) return HullStatus::kNumericalFailure;

    // Every support value h(u) = max_i u·w_i bounds ε from above: the hull lies in the half-space
    // u·x ≤ h(u), whose boundary is at distance h(u) from the origin. So h(u) ≤ tol proves that the
    // origin is not strictly inside, and (ε only) h(u) below the caller's floor that ε is.
    const double floor = full_hull ? tol_ : std::max(tol_, epsilon_floor);
    auto below_floor = [&](double h) { return h <= tol_ || h < floor; };

    // Phase 1: grow towards the origin until it is strictly inside.
    bool inside = false;
    while (true) {
      int worst = -1;
      for (int f = 0; f < num_facets_; ++f) {
        if (alive_[f] && (worst < 0 || facets_[f].offset < facets_[worst].offset)) {
          worst = f;
        }
      }
      if (facets_[worst].offset > tol_) {
        inside = true;
        break;
      }
      double h = 0.0;
      const int p = Support(facets_[worst].normal, &h);
      if (h - facets_[worst].offset <= tol_) break;  // separating hyperplane: origin not inside
      if (below_floor(h)) {
        stats_->stopped_below_floor = true;
        break;
      }
      if (inserted_[p] || !Insert(p, worst)) return HullStatus::kNumericalFailure;
      ++stats_->seed_insertions;
    }

    // Phase 2: expand the facet nearest the origin until it is a facet of the full hull.
    if (inside) {
      num_candidates_ = 0;
      upper_bound_ = std::numeric_limits<double>::infinity();
      ReserveCandidates(static_cast<size_t>(num_facets_));
      for (int f = 0; f < num_facets_; ++f) {
        if (alive_[f]) {
          cand_id_[num_candidates_] = f;
          cand_offset_[num_candidates_] = facets_[f].offset;
          ++num_candidates_;
        }
      }
      // Every support value is an upper bound on ε, and the loop ends at a facet no further
      // than ε, so facets beyond the smallest support value seen (plus the tolerance) need not
      // be candidates.
      while (true) {
        const int f = NearestCandidate();
        if (f < 0) return HullStatus::kNumericalFailure;
        double h = 0.0;
        const int p = Support(facets_[f].normal, &h);
        upper_bound_ = std::min(upper_bound_, h);
        if (below_floor(upper_bound_)) {
          stats_->stopped_below_floor = true;
          break;
        }
        // ε lies between this facet's distance (no facet of the polytope, which is inside the
        // hull, is nearer) and every support value seen.
        if (upper_bound_ - facets_[f].offset <= tol_) {
          out->epsilon = facets_[f].offset;
          out->origin_inside = true;
          break;
        }
        if (inserted_[p] || !Insert(p, f)) return HullStatus::kNumericalFailure;
        AddCandidates();
      }
    }

    if (full_hull) {
      for (int p = 0; p < n; ++p) {
        if (inserted_[p]) continue;
        for (int f = num_facets_ - 1; f >= 0; --f) {
          if (alive_[f] && Distance(facets_[f], p) > tol_) {
            if (!Insert(p, f)) return HullStatus::kNumericalFailure;
            break;
          }
        }
      }
      out->volume = Volume();
      out->num_facets = CountFacets();
    }
    return HullStatus::kOk;
  }

 private:
  /// A facet slot from the pool. Slots are reused over runs without re-initialisation: every
  /// field is set before it is read, and stale stamps are older than the current one. Growing
  /// the pool invalidates references into it.
  int NewFacet() {
    if (num_facets_ == static_cast<int>(facets_.size())) {
      facets_.resize(std::max<size_t>(256, 2 * facets_.size()));
      alive_.resize(facets_.size());
      if (!use_masks_) horizon_new_.resize(facets_.size());
    }
    alive_[num_facets_] = 1;
    return num_facets_++;
  }

  /// Room for `extra` more candidates after the first num_candidates_.
  void ReserveCandidates(size_t extra) {
    if (cand_id_.size() < num_candidates_ + extra) {
      const size_t size = std::max({size_t{256}, 2 * cand_id_.size(), num_candidates_ + extra});
      cand_id_.resize(size);
      cand_offset_.resize(size);
    }
  }

  /// Adds the facets made by the last insertion that are no further than the best support
  /// value seen (appends unconditionally, keeps by a count: the test is a coin flip).
  void AddCandidates() {
    ReserveCandidates(created_.size());
    size_t count = num_candidates_;
    int* const id = cand_id_.data();
    double* const offset = cand_offset_.data();
    const double limit = upper_bound_ + tol_;
    for (const int g : created_) {
      const double o = facets_[g].offset;
      id[count] = g;
      offset[count] = o;
      count += o <= limit ? 1 : 0;
    }
    num_candidates_ = count;
  }

  /// The live candidate facet nearest the origin (a linear scan that also drops dead facets and
  /// those beyond the best support value; cheaper than a heap here, where most facets die
  /// young, and written without data-dependent branches). −1 when none is left.
  int NearestCandidate() {
    const double limit = upper_bound_ + tol_;
    const size_t size = num_candidates_;
    int* const id = cand_id_.data();
    double* const offset = cand_offset_.data();
    const uint8_t* const alive = alive_.data();
    size_t kept = 0;
    int best = -1;
    double best_offset = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < size; ++i) {
      const int f = id[i];
      const double o = offset[i];
      const bool keep = (alive[f] != 0) & (o <= limit);
      id[kept] = f;
      offset[kept] = o;
      kept += keep ? 1 : 0;
      const bool better = keep & (o < best_offset);
      best = better ? f : best;
      best_offset = better ? o : best_offset;
    }
    num_candidates_ = kept;
    return best;
  }

  double Distance(const Facet<D>& f, int p) const { return Dot<D>(f.normal, pts_[p]) - f.offset; }

  /// h(u) = max_i u·w_i and its argmax (the first of equals).
  int Support(const Point<D>& u, double* h) const {
    ++stats_->support_queries;
    int best = 0;
    double best_h = Dot<D>(u, pts_[0]);
    for (int i = 1; i < static_cast<int>(pts_.size()); ++i) {
      const double s = Dot<D>(u, pts_[i]);
      if (s > best_h) {
        best_h = s;
        best = i;
      }
    }
    *h = best_h;
    return best;
  }

  /// Greedy well-conditioned simplex: the point furthest from the centroid, then repeatedly the
  /// point furthest from the affine hull of those chosen. False when the points are flat.
  bool ChooseInitialSimplex(std::array<int, D + 1>* simplex) {
    const int n = static_cast<int>(pts_.size());
    Point<D> centroid = Point<D>::Zero();
    for (const auto& p : pts_) centroid += p;
    centroid /= n;
    int first = 0;
    double best = -1.0;
    for (int i = 0; i < n; ++i) {
      const double s = (pts_[i] - centroid).squaredNorm();
      if (s > best) {
        best = s;
        first = i;
      }
    }
    (*simplex)[0] = first;
    residual_.resize(pts_.size());
    for (int i = 0; i < n; ++i) residual_[i] = pts_[i] - pts_[first];
    // Residual norms are updated by Pythagoras (‖r − (r·b) b‖² = ‖r‖² − (r·b)²), which is
    // only good for choosing; the chosen residual's norm is recomputed, and when that says
    // flat every norm is recomputed before concluding so.
    residual_norm2_.resize(pts_.size());
    for (int i = 0; i < n; ++i) residual_norm2_[i] = Dot<D>(residual_[i], residual_[i]);
    const double flat = kFlatRelTol * scale_;
    for (int dim = 1; dim <= D; ++dim) {
      int pick = 0;
      for (int i = 1; i < n; ++i) {
        if (residual_norm2_[i] > residual_norm2_[pick]) pick = i;
      }
      double pick_norm2 = Dot<D>(residual_[pick], residual_[pick]);
      if (!(std::sqrt(pick_norm2) > flat)) {
        for (int i = 0; i < n; ++i) {
          residual_norm2_[i] = Dot<D>(residual_[i], residual_[i]);
          if (residual_norm2_[i] > residual_norm2_[pick]) pick = i;
        }
        pick_norm2 = residual_norm2_[pick];
        if (!(std::sqrt(pick_norm2) > flat)) return false;
      }
      (*simplex)[dim] = pick;
      if (dim == D) break;
      const Point<D> b = residual_[pick] / std::sqrt(pick_norm2);
      for (int i = 0; i < n; ++i) {
        const double s = Dot<D>(residual_[i], b);
        residual_[i] -= s * b;
        residual_norm2_[i] -= s * s;
      }
    }
    return true;
  }

  /// The D + 1 facets of the simplex, neighbours of each other; the interior point is its
  /// centroid.
  bool MakeInitialFacets(const std::array<int, D + 1>& simplex) {
    interior_.fill(0.0);
    for (const int s : simplex) {
      for (int k = 0; k < D; ++k) interior_[k] += pts_[s][k] / (D + 1);
    }
    const int first = num_facets_;  // the facets are first + 0 … first + D
    for (int j = 0; j <= D; ++j) {
      Facet<D>& f = facets_[NewFacet()];
      f.mask = 0;
      int q = 0;
      for (int i = 0; i <= D; ++i) {
        if (i == j) continue;
        f.v[q] = simplex[i];
        f.nb[q] = first + i;  // the facet without simplex[i] is across the ridge opposite it
        // In facet i, this facet j is opposite simplex[j], at position j or j − 1.
        f.back[q] = static_cast<int8_t>(j < i ? j : j - 1);
        ++q;
      }
      for (int k = 0; k < D; ++k) f.mask |= uint64_t{1} << (f.v[k] & 63);
      if (!ComputePlane(&f)) return false;
      ++stats_->facets_created;
    }
    for (const int s : simplex) inserted_[s] = 1;
    stats_->insertions += D + 1;
    return true;
  }

  /// Hyperplane through the facet's vertices by a Householder QR of the D × (D−1) matrix of edge
  /// vectors: the last column of Q is the normal. Oriented away from the interior point.
  bool ComputePlane(Facet<D>* f) const {
    ++stats_->qr_planes;
    const Point<D>& base = pts_[f->v[0]];
    std::array<Point<D>, D - 1> a;
    for (int j = 0; j < D - 1; ++j) {
      for (int i = 0; i < D; ++i) a[j][i] = pts_[f->v[j + 1]][i] - base[i];
    }
    std::array<Point<D>, D - 1> hv;
    std::array<double, D - 1> hv_scale;
    const double degenerate = 1e-3 * tol_;
    for (int k = 0; k < D - 1; ++k) {
      double norm2 = 0.0;
      for (int i = k; i < D; ++i) norm2 += a[k][i] * a[k][i];
      const double norm = std::sqrt(norm2);
      if (!(norm > degenerate)) return false;
      const double alpha = a[k][k] > 0.0 ? -norm : norm;
      Point<D>& v = hv[k];
      for (int i = 0; i < k; ++i) v[i] = 0.0;
      for (int i = k; i < D; ++i) v[i] = a[k][i];
      v[k] -= alpha;
      const double vnorm2 = norm2 - a[k][k] * a[k][k] + v[k] * v[k];
      hv_scale[k] = 2.0 / vnorm2;
      for (int j = k + 1; j < D - 1; ++j) {
        const double s = Dot<D>(v, a[j]) * hv_scale[k];
        for (int i = k; i < D; ++i) a[j][i] -= s * v[i];
      }
    }
    Point<D> u = Point<D>::Zero();
    u[D - 1] = 1.0;
    for (int k = D - 2; k >= 0; --k) {
      const double s = Dot<D>(hv[k], u) * hv_scale[k];
      for (int i = k; i < D; ++i) u[i] -= s * hv[k][i];
    }
    const double unorm = std::sqrt(Dot<D>(u, u));
    for (int i = 0; i < D; ++i) u[i] /= unorm;
    double offset = 0.0;
    for (int j = 0; j < D; ++j) offset += Dot<D>(u, pts_[f->v[j]]);
    offset /= D;
    double residual = 0.0;
    for (int j = 0; j < D; ++j) {
      residual = std::max(residual, std::abs(Dot<D>(u, pts_[f->v[j]]) - offset));
    }
    const double side = Dot<D>(u, interior_) - offset;
    if (side == 0.0 || !std::isfinite(side)) return false;
    if (side > 0.0) {
      for (int i = 0; i < D; ++i) u[i] = -u[i];
      offset = -offset;
    }
    f->normal = u;
    f->offset = offset;
    f->residual = residual + roundoff_;
    return true;
  }

  /// The new facet's hyperplane contains the horizon ridge, so it is in the pencil of the
  /// hyperplanes H_V, H_N of the visible and the hidden facet on either side of that ridge; the
  /// member through p is s_V(p)·H_N − s_N(p)·H_V, s the signed distances. O(D) instead of a QR.
  /// A ridge vertex r is within δ_V of H_V and δ_N of H_N, and p is on the combination up to
  /// the roundoff η of s_V, s_N, so every vertex is within
  /// δ = (|s_V| (δ_N + η) + |s_N| (δ_V + η)) / ‖s_V n_N − s_N n_V‖ + η of the new plane; the
  /// plane is kept (with that bound) when δ is below kPlaneRelTol; otherwise the distances are
  /// measured, and only when they are too large does the caller refit the plane by QR.
  bool PlaneFromPencil(const Facet<D>& visible, const Facet<D>& hidden, Facet<D>* f) const {
    const double sv = visible.test_distance;
    const double sn = hidden.test_distance;
    const Point<D> u = sv * hidden.normal - sn * visible.normal;
    const double norm = u.norm();
    if (!(norm > 0.0)) return false;
    const double inv = 1.0 / norm;
    const double residual =
        (sv * (hidden.residual + roundoff_) + std::abs(sn) * (visible.residual + roundoff_)) * inv +
        roundoff_;
    const double limit = kPlaneRelTol * scale_;
    f->normal = u * inv;
    f->offset = (sv * hidden.offset - sn * visible.offset) * inv;
    f->residual = residual;
    // With s_N ≤ 0 both coefficients are ≥ 0 and the plane faces away from the interior; p a
    // hair (≤ tol) beyond the hidden facet (coplanar with it) needs the check.
    if (sn > 0.0 && !(Dot<D>(f->normal, interior_) - f->offset < 0.0)) return false;
    if (residual <= limit) return true;
    // The bound is pessimistic (it compounds over generations): measure instead.
    double measured = 0.0;
    for (int j = 0; j < D; ++j) {
      measured = std::max(measured, std::abs(Dot<D>(f->normal, pts_[f->v[j]]) - f->offset));
    }
    f->residual = measured + roundoff_;
    return f->residual <= limit;
  }

  /// Index of `value` in `list`, −1 if absent (branch-free, unrolled).
  static int PositionOf(const std::array<int, D>& list, int value) {
    return PositionOfImpl(list, value, std::make_index_sequence<D>());
  }
  template <size_t... I>
  static int PositionOfImpl(const std::array<int, D>& list, int value, std::index_sequence<I...>) {
    int position = -1;
    ((position = list[I] == value ? static_cast<int>(I) : position), ...);
    return position;
  }

  /// Links the new facets of an insertion to each other. The ridge of new facet G = F ∪ {a, p}
  /// opposite a is F ∪ {p}; its other facet is the new facet on the next horizon ridge around
  /// the (D−3)-face F, found by pivoting through the visible facets around F. Both ends of a
  /// link are set at once. Works for any number of points.
  bool LinkByPivoting() {
    const int max_steps = num_visible_ + 1;
    for (size_t c = 0; c < created_.size(); ++c) {
      const int gid = created_[c];
      const auto [vid, q] = created_from_[c];
      for (int k = 0; k < D; ++k) {
        if (k == q || facets_[gid].nb[k] >= 0) continue;
        // Facet cur holds F and the vertices at px (left through) and py (the other one).
        int cur = vid;
        int px = k;
        int y = facets_[vid].v[q];
        int target = -1;
        for (int step = 0; step <= max_steps; ++step) {
          const Facet<D>& c_facet = facets_[cur];
          const int next = c_facet.nb[px];
          if (facets_[next].visible_stamp != stamp_) {
            target = horizon_new_[cur][px];
            break;
          }
          const int z = facets_[next].v[c_facet.back[px]];
          px = PositionOf(facets_[next].v, y);
          if (px < 0) return false;
          y = z;
          cur = next;
        }
        if (target < 0 || target == gid) return false;
        // target = F ∪ {y, p}: its ridge F ∪ {p} is opposite y.
        const int back = PositionOf(facets_[target].v, y);
        if (back < 0 || facets_[target].nb[back] >= 0) return false;
        facets_[gid].nb[k] = target;
        facets_[gid].back[k] = static_cast<int8_t>(back);
        facets_[target].nb[back] = gid;
        facets_[target].back[back] = static_cast<int8_t>(k);
      }
    }
    return true;
  }

  /// The same by matching ridges: with at most 64 points a ridge is exactly the bit set of its
  /// vertices, and the two new facets sharing a ridge meet in a small hash table.
  bool LinkByRidgeMasks() {
    if (num_facets_ > std::numeric_limits<int>::max() / 8) return false;  // facet · 8 + position
    const size_t entries = open_entries_;
    int bits = 4;
    while ((size_t{1} << bits) < 4 * entries) ++bits;
    const size_t size = size_t{1} << bits;
    if (table_.size() < size) table_.resize(size);
    const size_t slot_mask = size - 1;
    const int shift = 64 - bits;
    const int stamp = stamp_;
    Facet<D>* const facets = facets_.data();
    RidgeSlot* const table = table_.data();
    size_t matched = 0;
    bool bad = false;
    for (const OpenFacet& e : open_) {
      Facet<D>& g = facets[e.facet];
      const uint64_t mask = g.mask;
      for (unsigned open = e.positions; open != 0; open &= open - 1) {
        const int k = std::countr_zero(open);
        const uint64_t key = mask & ~(uint64_t{1} << g.v[k]);
        size_t slot = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
        // A slot is free (stale stamp: its key reads as 0), holds this ridge, or holds another
        // one: every key has exactly D − 1 bits (distinct vertices), so (other key & ~key) ≠ 0
        // exactly then (rare: at most one slot in 8 is in use). Then selects by masks instead
        // of branches that go either way half the time (first or second facet on a ridge):
        // the first one's links go to facet slot 0, which is never a facet.
        while ((table[slot].key &
                (uint64_t{0} - static_cast<uint64_t>(table[slot].stamp == stamp)) & ~key) != 0) {
          slot = (slot + 1) & slot_mask;
        }
        RidgeSlot& r = table[slot];
        const int seen = static_cast<int>(r.stamp == stamp);
        const int first = static_cast<int>(r.facet >= 0);
        const int match = seen & first;
        bad |= (seen & (first ^ 1)) != 0;  // a third facet on one ridge
        const int m = -match;              // all ones when matched
        const int other = std::max(r.facet, 0) >> 3;
        const int other_position = r.facet & 7 & m;
        g.nb[k] = (other & m) | ~m;
        g.back[k] = static_cast<int8_t>(other_position);
        Facet<D>* const target = facets + (other & m);  // slot 0 when not matched
        target->nb[other_position] = e.facet;
        target->back[other_position] = static_cast<int8_t>(k);
        r.key = key;
        r.stamp = stamp;
        r.facet = ((e.facet * 8 + k) & ~m) | m;  // facet · 8 + position; −1 once matched
        matched += static_cast<size_t>(match);
      }
    }
    return !bad && 2 * matched == entries;
  }

  /// Adds point p, which facet `seed` sees. The visible facets (connected through `seed`) are
  /// replaced by the cone from p over their horizon ridges. False on an inconsistency.
  bool Insert(int p, int seed) {
    ++stamp_;
    const int stamp = stamp_;
    created_.clear();
    created_from_.clear();
    open_.clear();
    open_entries_ = 0;
    // Each facet is listed at most once and new facets are never visited; the loop below
    // writes one entry past the list before deciding whether to keep it.
    if (visible_.size() <= static_cast<size_t>(num_facets_)) visible_.resize(num_facets_ + 1);
    int* const visible = visible_.data();
    int num_visible = 0;
    {
      Facet<D>& s = facets_[seed];
      s.visible_stamp = stamp;
      s.tested_stamp = stamp;
      s.test_distance = Distance(s, p);
    }
    visible[num_visible++] = seed;
    const double tol = tol_;
    const Point<D> point = pts_[p];
    // Breadth-first over the visible facets; each horizon ridge (to a hidden neighbour) gets
    // its new facet as soon as it is found.
    for (int i = 0; i < num_visible; ++i) {
      const int vid = visible[i];
      // Test the neighbours without data-dependent branches (a repeated test gives the same
      // distance): bit q of `hidden` is set when the neighbour across ridge q is not visible.
      unsigned hidden = 0;
      {
        Facet<D>* const facets = facets_.data();
        const Facet<D>& v = facets[vid];
        for (int q = 0; q < D; ++q) {
          Facet<D>& nb = facets[v.nb[q]];
          const int tested = static_cast<int>(nb.tested_stamp == stamp);
          const int was_visible = static_cast<int>(nb.visible_stamp == stamp);
          const double distance = Dot<D>(nb.normal, point) - nb.offset;
          const int beyond = static_cast<int>(distance > tol);
          const int now_visible = (tested ^ 1) & beyond;
          const int is_visible = (tested & was_visible) | now_visible;
          nb.tested_stamp = stamp;
          nb.test_distance = distance;
          nb.visible_stamp = stamp & -is_visible;  // any other value means not visible
          visible[num_visible] = v.nb[q];
          num_visible += now_visible;
          hidden |= static_cast<unsigned>(is_visible ^ 1) << q;
        }
      }
      if (hidden == 0) continue;
      std::array<int, D> made_q;  // positions q of V with a new facet, and those facets
      std::array<int, D> made_id;
      int made = 0;
      for (unsigned bits = hidden; bits != 0; bits &= bits - 1) {
        const int q = std::countr_zero(bits);
        const int nid = facets_[vid].nb[q];
        const int gid = NewFacet();  // may move the pool: no references held across it
        Facet<D>& g = facets_[gid];
        const Facet<D>& v = facets_[vid];
        Facet<D>& nb = facets_[nid];
        g.v = v.v;
        g.v[q] = p;
        g.mask = (v.mask & ~(uint64_t{1} << (v.v[q] & 63))) | (uint64_t{1} << (p & 63));
        g.nb.fill(-1);
        g.nb[q] = nid;
        g.back[q] = v.back[q];
        nb.nb[v.back[q]] = gid;
        if (!PlaneFromPencil(v, nb, &g) && !ComputePlane(&g)) return false;
        made_q[made] = q;
        made_id[made] = gid;
        ++made;
        created_.push_back(gid);
        if (!use_masks_) {  // what LinkByPivoting needs
          horizon_new_[vid][q] = gid;
          created_from_.emplace_back(vid, q);
        }
      }
      // New facets on two horizon ridges of one visible facet V share V's vertices but those
      // two and p: link them directly.
      for (int a = 0; a < made; ++a) {
        for (int b = a + 1; b < made; ++b) {
          const int qa = made_q[a];
          const int qb = made_q[b];
          Facet<D>& ga = facets_[made_id[a]];
          Facet<D>& gb = facets_[made_id[b]];
          ga.nb[qb] = made_id[b];
          ga.back[qb] = static_cast<int8_t>(qa);
          gb.nb[qa] = made_id[a];
          gb.back[qa] = static_cast<int8_t>(qb);
        }
      }
      if (use_masks_) {
        // Their other ridges are opposite V's vertices at the positions without a new facet;
        // LinkByRidgeMasks matches them.
        const unsigned open = ((1u << D) - 1) & ~hidden;
        if (open != 0) {
          for (int a = 0; a < made; ++a) open_.push_back(OpenFacet{made_id[a], open});
          open_entries_ += static_cast<size_t>(made * kBitCount[open]);
        }
      }
    }
    num_visible_ = num_visible;
    stats_->facets_created += static_cast<int>(created_.size());
    if (!(use_masks_ ? LinkByRidgeMasks() : LinkByPivoting())) return false;
    for (int i = 0; i < num_visible; ++i) alive_[visible[i]] = 0;
    inserted_[p] = 1;
    ++stats_->insertions;
    return true;
  }

  double Volume() const {
    double factorial = 1.0;
    for (int k = 2; k <= D; ++k) factorial *= k;
    double volume = 0.0;
    for (int g = 0; g < num_facets_; ++g) {
      if (!alive_[g]) continue;
      const Facet<D>& f = facets_[g];
      Eigen::Matrix<double, D, D> m;
      for (int j = 0; j < D; ++j) {
        for (int i = 0; i < D; ++i) m(j, i) = pts_[f.v[j]][i] - interior_[i];
      }
      volume += std::abs(m.determinant());
    }
    return volume / factorial;
  }

  /// Facets of the hull: simplicial facets joined across ridges where the hyperplanes agree.
  int CountFacets() {
    const int count = num_facets_;
    parent_.resize(static_cast<size_t>(count));
    for (int f = 0; f < count; ++f) parent_[f] = f;
    auto find = [this](int f) {
      while (parent_[f] != f) {
        parent_[f] = parent_[parent_[f]];
        f = parent_[f];
      }
      return f;
    };
    for (int f = 0; f < count; ++f) {
      if (!alive_[f]) continue;
      for (const int g : facets_[f].nb) {
        double diff2 = 0.0;
        for (int i = 0; i < D; ++i) {
          const double d = facets_[f].normal[i] - facets_[g].normal[i];
          diff2 += d * d;
        }
        if (diff2 <= 1e-16) parent_[find(f)] = find(g);
      }
    }
    int facets = 0;
    for (int f = 0; f < count; ++f) {
      if (alive_[f] && find(f) == f) ++facets;
    }
    return facets;
  }

  std::vector<Point<D>> pts_;
  std::vector<Point<D>> residual_;
  std::vector<double> residual_norm2_;
  std::vector<Facet<D>> facets_;
  std::vector<uint8_t> alive_;  // per facet slot: 1 while it is a facet of the polytope
  /// Per facet slot, used by LinkByPivoting during an insertion, for a visible facet: the new
  /// facet built on the horizon ridge opposite v[q] (only valid where nb[q] is not visible).
  std::vector<std::array<int, D>> horizon_new_;
  int num_facets_{0};
  std::vector<int> visible_;
  std::vector<int> created_;
  std::vector<std::pair<int, int>> created_from_;
  std::vector<char> inserted_;
  std::vector<RidgeSlot> table_;
  std::vector<OpenFacet> open_;
  size_t open_entries_{0};
  int num_visible_{0};
  bool use_masks_{false};
  /// Phase-2 candidate facets and their offsets: the first num_candidates_ entries.
  std::vector<double> cand_offset_;
  std::vector<int> cand_id_;
  size_t num_candidates_{0};
  std::vector<int> parent_;
  Point<D> interior_{Point<D>::Zero()};
  double scale_{0.0};
  double tol_{0.0};
  /// Smallest support value seen in phase 2 (an upper bound on ε).
  double upper_bound_{0.0};
  /// Roundoff η of a D-term dot product of magnitudes up to the largest point norm.
  double roundoff_{0.0};
  int stamp_{0};
  HullStats* stats_{nullptr};
};

template <int D>
HullStatus RunWithWorkspace(const double* points, int n, bool full_hull, double epsilon_floor,
                            HullQuality* out, HullStats* stats) {
  // Reached through a pointer loaded once: in a shared library every use of a thread_local's
  // address may otherwise become a __tls_get_addr call inside the hot loops.
  thread_local std::unique_ptr<ExpandingHull<D>> workspace;
  if (!workspace) workspace = std::make_unique<ExpandingHull<D>>();
  ExpandingHull<D>* const hull = workspace.get();
  return hull->Run(points, n, full_hull, epsilon_floor, out, stats);
}

thread_local HullStats last_stats;

}  // namespace

HullQuality HullQuality1D(const double* points, int n) {
  double lo = points[0];
  double hi = points[0];
  double scale = 0.0;
  for (int i = 0; i < n; ++i) {
    lo = std::min(lo, points[i]);
    hi = std::max(hi, points[i]);
    scale = std::max(scale, std::abs(points[i]));
  }
  HullQuality q;
  if (hi - lo <= kFlatRelTol * scale || scale == 0.0) return q;
  q.volume = hi - lo;
  q.num_facets = 2;
  const double tol = kHullRelTol * scale;
  if (lo < -tol && hi > tol) {
    q.origin_inside = true;
    q.epsilon = std::min(hi, -lo);
  }
  return q;
}

HullStatus RunExpandingHull(const double* points, int d, int n, bool full_hull,
                            double epsilon_floor, HullQuality* out, HullStats* stats) {
  *stats = HullStats{};
  switch (d) {
    case 1:
      *out = HullQuality1D(points, n);
      if (!full_hull) {
        out->volume = std::numeric_limits<double>::quiet_NaN();
        out->num_facets = 0;
      }
      return HullStatus::kOk;
    case 2:
      return RunWithWorkspace<2>(points, n, full_hull, epsilon_floor, out, stats);
    case 3:
      return RunWithWorkspace<3>(points, n, full_hull, epsilon_floor, out, stats);
    case 4:
      return RunWithWorkspace<4>(points, n, full_hull, epsilon_floor, out, stats);
    case 5:
      return RunWithWorkspace<5>(points, n, full_hull, epsilon_floor, out, stats);
    case 6:
      return RunWithWorkspace<6>(points, n, full_hull, epsilon_floor, out, stats);
    default:
      return HullStatus::kNumericalFailure;
  }
}

void SetLastHullStats(const HullStats& stats) { last_stats = stats; }

HullStats LastHullStats() { return last_stats; }

}  // namespace vsg::planner::internal
