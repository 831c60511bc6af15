// Nearest points on a closed triangle mesh (see sim/mesh_proximity.h).
#include "sim/mesh_proximity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "model/closest_point.h"

namespace vsg::sim::internal {
namespace {

using Eigen::Vector3d;

constexpr int kLeafFaces = 4;
constexpr int kMaxDepth = 64;

// The closest point of triangle (a, b, c) to p (model::ClosestPointOnTriangle). `feature`:
// 0-2 the vertex a, b, c; 3-5 the edge ab, bc, ca; 6 the interior.
Vector3d ClosestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c, int* feature) {
  int region = 0;
  const Vector3d q = model::ClosestPointOnTriangle(p, a, b, c, &region);
  *feature = region == 0 ? 6 : region - 1;
  return q;
}

double BoxDistanceSq(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d2 += d * d;
  }
  return d2;
}

double Angle(const Vector3d& u, const Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace

MeshProximity::MeshProximity(const model::TriangleMesh& mesh) : mesh_(mesh) {
  const int nv = static_cast<int>(mesh_.vertices.size());
  const int nt = static_cast<int>(mesh_.triangles.size());
  for (const Vector3d& v : mesh_.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("mesh proximity: a vertex is not finite");
  }
  face_normal_.assign(nt, Vector3d::Zero());
  vertex_normal_.assign(nv, Vector3d::Zero());
  centroid_.assign(nt, Vector3d::Zero());
  for (int t = 0; t < nt; ++t) {
    const std::array<int, 3>& f = mesh_.triangles[t];
    if (std::any_of(f.begin(), f.end(), [nv](int v) { return v < 0 || v >= nv; })) {
      throw std::invalid_argument("mesh proximity: triangle " + std::to_string(t) +
                                  " has a vertex index out of range");
    }
    const Vector3d &a = mesh_.vertices[f[0]], &b = mesh_.vertices[f[1]], &c = mesh_.vertices[f[2]];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || model::IsDegenerateTriangle(a, b, c)) {
      ++degenerate_;
      continue;
    }
    face_normal_[t] = (b - a).cross(c - a).normalized();
    centroid_[t] = (a + b + c) / 3.0;
    faces_.push_back(t);
    // Angle-weighted vertex pseudo-normals.
    vertex_normal_[f[0]] += Angle(b - a, c - a) * face_normal_[t];
    vertex_normal_[f[1]] += Angle(c - b, a - b) * face_normal_[t];
    vertex_normal_[f[2]] += Angle(a - c, b - c) * face_normal_[t];
  }
  if (faces_.empty()) throw std::invalid_argument("mesh proximity: no face of non-zero area");
  for (Vector3d& n : vertex_normal_) {
    const double len = n.norm();
    n = len > 0.0 ? Vector3d(n / len) : Vector3d::Zero();
  }
  // Edge pseudo-normals: the sum of the normals of the kept faces on each undirected edge.
  std::unordered_map<std::uint64_t, Vector3d> edge_sum;
  auto key = [](int u, int v) {
    return (static_cast<std::uint64_t>(std::min(u, v)) << 32) |
           static_cast<std::uint32_t>(std::max(u, v));
  };
  for (int t : faces_) {
    const std::array<int, 3>& f = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = edge_sum.try_emplace(key(f[k], f[(k + 1) % 3]), Vector3d::Zero());
      it->second += face_normal_[t];
    }
  }
  edge_normal_.assign(nt, {Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero()});
  for (int t : faces_) {
    const std::array<int, 3>& f = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) edge_normal_[t][k] = edge_sum.at(key(f[k], f[(k + 1) % 3]));
  }
  // Neighbours across edges (a closed manifold edge has two faces; others keep −1) and the
  // faces around each vertex.
  std::unordered_map<std::uint64_t, std::pair<int, int>> edge_faces;
  for (int t : faces_) {
    const std::array<int, 3>& f = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = edge_faces.try_emplace(key(f[k], f[(k + 1) % 3]), t, -1);
      if (!fresh) it->second.second = it->second.second < 0 ? t : -2;  // −2: non-manifold
    }
  }
  edge_neighbor_.assign(nt, {-1, -1, -1});
  for (int t : faces_) {
    const std::array<int, 3>& f = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int>& e = edge_faces.at(key(f[k], f[(k + 1) % 3]));
      if (e.second >= 0) edge_neighbor_[t][k] = e.first == t ? e.second : e.first;
    }
  }
  vertex_first_.assign(nv + 1, 0);
  for (int t : faces_) {
    for (int v : mesh_.triangles[t]) ++vertex_first_[v + 1];
  }
  for (int v = 0; v < nv; ++v) vertex_first_[v + 1] += vertex_first_[v];
  vertex_faces_.assign(vertex_first_[nv], -1);
  {
    std::vector<int> fill(vertex_first_.begin(), vertex_first_.end() - 1);
    for (int t : faces_) {
      for (int v : mesh_.triangles[t]) vertex_faces_[fill[v]++] = t;
    }
  }
  for (int t : faces_) {
    for (int v : mesh_.triangles[t]) bound_ = std::max(bound_, mesh_.vertices[v].norm());
  }
  nodes_.reserve(2 * faces_.size() / kLeafFaces + 2);
  Build(0, static_cast<int>(faces_.size()));
  centroid_.clear();
  centroid_.shrink_to_fit();
}

Vector3d MeshProximity::ClosestOnFace(const Vector3d& p, int t, int* feature) const {
  const std::array<int, 3>& f = mesh_.triangles[t];
  return ClosestOnTriangle(p, mesh_.vertices[f[0]], mesh_.vertices[f[1]], mesh_.vertices[f[2]],
                           feature);
}

int MeshProximity::Build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vector3d clo = lo, chi = hi;
  for (int i = first; i < first + count; ++i) {
    const int t = faces_[i];
    for (int v : mesh_.triangles[t]) {
      lo = lo.cwiseMin(mesh_.vertices[v]);
      hi = hi.cwiseMax(mesh_.vertices[v]);
    }
    clo = clo.cwiseMin(centroid_[t]);
    chi = chi.cwiseMax(centroid_[t]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafFaces) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(faces_.begin() + first, faces_.begin() + first + half,
                   faces_.begin() + first + count,
                   [&](int s, int t) { return centroid_[s][axis] < centroid_[t][axis]; });
  const int left = Build(first, half);
  const int right = Build(first + half, count - half);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

bool MeshProximity::FindNearest(const Vector3d& p, double max_distance_m, Nearest* out) const {
  double best = max_distance_m * max_distance_m;
  int best_face = -1, best_feature = -1;
  Vector3d best_point = Vector3d::Zero();
  std::array<int, kMaxDepth> stack{};
  int top = 0;
  if (BoxDistanceSq(p, nodes_[0].lo, nodes_[0].hi) >= best) return false;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (BoxDistanceSq(p, n.lo, n.hi) >= best) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int t = faces_[i];
        int feature = 0;
        const Vector3d c = ClosestOnFace(p, t, &feature);
        const double d2 = (p - c).squaredNorm();
        if (d2 < best) {
          best = d2;
          best_face = t;
          best_feature = feature;
          best_point = c;
        }
      }
      continue;
    }
    // Nearer child on top of the stack (visited first).
    const double dl = BoxDistanceSq(p, nodes_[n.left].lo, nodes_[n.left].hi);
    const double dr = BoxDistanceSq(p, nodes_[n.right].lo, nodes_[n.right].hi);
    const int near = dl <= dr ? n.left : n.right, far = dl <= dr ? n.right : n.left;
    if (std::max(dl, dr) < best && top < kMaxDepth) stack[top++] = far;
    if (std::min(dl, dr) < best && top < kMaxDepth) stack[top++] = near;
  }
  if (best_face < 0) return false;
  const std::array<int, 3>& f = mesh_.triangles[best_face];
  Vector3d pseudo;
  if (best_feature <= 2) {
    pseudo = vertex_normal_[f[best_feature]];
  } else if (best_feature <= 5) {
    pseudo = edge_normal_[best_face][best_feature - 3];
  } else {
    pseudo = face_normal_[best_face];
  }
  out->point = best_point;
  out->distance_m = std::sqrt(best);
  out->inside = (p - best_point).dot(pseudo) < 0.0;
  out->face = best_face;
  return true;
}

int MeshProximity::FindContacts(const Vector3d& p, double r, Contact* out,
                                double* nearest_m) const {
  // 1. Every kept face closer than r, with its closest point and feature.
  struct Hit {
    int face, feature;
    Vector3d point;
    double d2;
  };
  constexpr int kMaxHits = 128;
  std::array<Hit, kMaxHits> hits;
  int nh = 0;
  const double r2 = r * r;
  double nearest2 = r2;
  std::array<int, kMaxDepth> stack{};
  int top = 0;
  if (BoxDistanceSq(p, nodes_[0].lo, nodes_[0].hi) < r2) stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (BoxDistanceSq(p, n.lo, n.hi) >= r2) continue;
    if (n.left >= 0) {
      if (top + 2 <= kMaxDepth) {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
      continue;
    }
    for (int i = n.first; i < n.first + n.count; ++i) {
      const int t = faces_[i];
      int feature = 0;
      const Vector3d c = ClosestOnFace(p, t, &feature);
      const double d2 = (p - c).squaredNorm();
      if (d2 >= r2) continue;
      nearest2 = std::min(nearest2, d2);
      if (nh < kMaxHits) {
        hits[nh++] = {t, feature, c, d2};
      } else {  // keep the nearest (a sphere this much larger than the faces is not expected)
        auto worst = std::max_element(hits.begin(), hits.end(),
                                      [](const Hit& a, const Hit& b) { return a.d2 < b.d2; });
        if (d2 < worst->d2) *worst = {t, feature, c, d2};
      }
    }
  }
  *nearest_m = std::sqrt(nearest2);
  if (nh == 0) return 0;
  // 2. Local minima: an interior point always; an edge or vertex point when the faces around
  // that feature have their closest point there too (else one of them is nearer inside).
  constexpr double kSame = 1e-9;  // [m]
  auto closest_on = [&](int t) {
    int feature = 0;
    return ClosestOnFace(p, t, &feature);
  };
  std::array<Contact, kMaxHits> minima;
  std::array<double, kMaxHits> dist;
  int nm = 0;
  for (int i = 0; i < nh; ++i) {
    const Hit& h = hits[i];
    const std::array<int, 3>& f = mesh_.triangles[h.face];
    bool minimum = true;
    Vector3d pseudo = face_normal_[h.face];
    if (h.feature >= 3 && h.feature <= 5) {
      const int k = h.feature - 3;
      const int t2 = edge_neighbor_[h.face][k];
      if (t2 >= 0) minimum = (closest_on(t2) - h.point).squaredNorm() <= kSame * kSame;
      pseudo = edge_normal_[h.face][k];
    } else if (h.feature <= 2) {
      const int v = f[h.feature];
      for (int j = vertex_first_[v]; j < vertex_first_[v + 1] && minimum; ++j) {
        const int t2 = vertex_faces_[j];
        if (t2 != h.face) minimum = (closest_on(t2) - h.point).squaredNorm() <= kSame * kSame;
      }
      pseudo = vertex_normal_[v];
    }
    if (!minimum) continue;
    const double d = std::sqrt(h.d2);
    const Vector3d off = p - h.point;
    const bool inside = off.dot(pseudo) < 0.0;
    Contact c;
    c.point = h.point;
    c.normal = d > 1e-12 ? Vector3d((inside ? -1.0 : 1.0) * off / d) : face_normal_[h.face];
    c.depth_m = inside ? r + d : r - d;
    minima[nm] = c;
    dist[nm] = inside ? -d : d;
    ++nm;
  }
  // 3. Deepest first; a minimum within 30° of a kept one's normal is the same patch.
  std::array<int, kMaxHits> order;
  for (int i = 0; i < nm; ++i) order[i] = i;
  std::sort(order.begin(), order.begin() + nm, [&](int a, int b) {
    return minima[a].depth_m > minima[b].depth_m ||
           (minima[a].depth_m == minima[b].depth_m && dist[a] < dist[b]);
  });
  // A merged minimum is blended into the patch's contact (its normal and point), weighted by
  // w = depth − kBlendFloor × the patch's deepest depth when positive: the deepest alone
  // decides while the others are shallower than that fraction, and when two minima of one
  // patch come to the same depth they weigh the same, so the contact normal turns through
  // their mean instead of jumping from one to the other where their depths cross. (Keeping
  // the deepest alone did jump: a 14 mm Allegro fingertip on the YCB large marker's scan had
  // two minima 13° apart at 0.129 mm; the pinched marker rocked across their crossing and the
  // normal flipped between them several times per millisecond: a discontinuous force that
  // kept the Runge–Kutta steps at 6–60 µs until the stall guard ended the trial.) The depth
  // stays the deepest one's (continuous: the largest of continuous functions).
  constexpr double kBlendFloor = 0.5;
  const double cos_merge = std::cos(30.0 * std::numbers::pi / 180.0);
  std::array<int, kMaxContacts> kept{};
  std::array<Vector3d, kMaxContacts> normal_sum, point_sum;
  std::array<double, kMaxContacts> weight_sum{};
  int nc = 0;
  for (int i = 0; i < nm; ++i) {
    const Contact& c = minima[order[i]];
    int patch = -1;
    for (int j = 0; j < nc && patch < 0; ++j) {
      if (minima[kept[j]].normal.dot(c.normal) > cos_merge) patch = j;
    }
    if (patch < 0) {
      if (nc == kMaxContacts) continue;
      patch = nc++;
      kept[patch] = order[i];
      normal_sum[patch].setZero();
      point_sum[patch].setZero();
      weight_sum[patch] = 0.0;
    }
    const double w = c.depth_m - kBlendFloor * minima[kept[patch]].depth_m;
    if (!(w > 0.0)) continue;
    normal_sum[patch] += w * c.normal;
    point_sum[patch] += w * c.point;
    weight_sum[patch] += w;
  }
  for (int j = 0; j < nc; ++j) {
    out[j] = minima[kept[j]];
    const double len = normal_sum[j].norm();
    if (weight_sum[j] > 0.0 && len > 0.0) {
      out[j].normal = normal_sum[j] / len;
      out[j].point = point_sum[j] / weight_sum[j];
    }
  }
  return nc;
}

Vector3d MeshProximity::InscribedCentre(int v, double rho) const {
  const Vector3d& n = vertex_normal_[v];
  double c = 1.0;
  for (int j = vertex_first_[v]; j < vertex_first_[v + 1]; ++j) {
    c = std::min(c, n.dot(face_normal_[vertex_faces_[j]]));
  }
  return mesh_.vertices[v] - (rho / std::max(c, 0.25)) * n;
}

std::vector<int> MeshProximity::SupportVertices(int directions, const Eigen::Matrix3d& R_OT) const {
  std::vector<char> used(mesh_.vertices.size(), 0);
  for (int t : faces_) {
    for (int v : mesh_.triangles[t]) used[v] = 1;
  }
  std::vector<int> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < directions; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / directions;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    // Azimuths off the axes (a generic offset of 0.5 rad): an axis-aligned direction ties the
    // vertices along a box edge, none of them a corner.
    const double phi = golden * i + 0.5;
    const Vector3d d = R_OT * Vector3d(r * std::cos(phi), r * std::sin(phi), z);
    int best = -1;
    double best_h = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < static_cast<int>(mesh_.vertices.size()); ++v) {
      if (!used[v]) continue;
      const double h = d.dot(mesh_.vertices[v]);
      if (h > best_h) {
        best_h = h;
        best = v;
      }
    }
    if (best >= 0 && std::find(out.begin(), out.end(), best) == out.end()) out.push_back(best);
  }
  return out;
}

std::shared_ptr<const MeshProximity> SharedMeshProximity(const model::TriangleMesh& mesh) {
  // FNV-1a over the vertex and triangle bytes; a hit is confirmed by comparing the meshes.
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  };
  mix(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vector3d));
  mix(mesh.triangles.data(), mesh.triangles.size() * sizeof(std::array<int, 3>));
  static std::mutex mutex;
  static std::multimap<std::uint64_t, std::weak_ptr<const MeshProximity>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (auto [it, end] = cache.equal_range(h); it != end;) {
    std::shared_ptr<const MeshProximity> p = it->second.lock();
    if (!p) {
      it = cache.erase(it);
      continue;
    }
    if (p->mesh().vertices == mesh.vertices && p->mesh().triangles == mesh.triangles) return p;
    ++it;
  }
  auto p = std::make_shared<const MeshProximity>(mesh);
  cache.emplace(h, p);
  return p;
}

}  // namespace vsg::sim::internal
