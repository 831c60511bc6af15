#include "datasets/primitives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "model/format.h"
#include "model/validate.h"

namespace vsg::datasets {
namespace {

using model::TriangleMesh;
constexpr double kPi = std::numbers::pi;
// Each refinement round shrinks the grid spacing by this factor until no edge is too long.
constexpr double kRefineFactor = 0.97;
constexpr int kMaxRefineRounds = 60;

// Rejects a resolution that would need more than kMaxPrimitiveTriangles triangles.
void CheckTriangleBudget(const char* what, double area_m2, double max_edge_m) {
  const double spacing = max_edge_m / std::sqrt(2.0);
  const double estimate = 2.0 * area_m2 / (spacing * spacing);
  if (estimate > kMaxPrimitiveTriangles) {
    throw std::invalid_argument(std::string(what) + ": max_edge_m = " + model::FormatG(max_edge_m) +
                                " would need about " + model::FormatG(estimate) +
                                " triangles (limit " + std::to_string(kMaxPrimitiveTriangles) +
                                "); use a larger max_edge_m");
  }
}

double MaxEdgeLength(const TriangleMesh& mesh) {
  double longest_sq = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto& a = mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      const auto& b =
          mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>((k + 1) % 3)])];
      longest_sq = std::max(longest_sq, (a - b).squaredNorm());
    }
  }
  return std::sqrt(longest_sq);
}

// Calls make(spacing) with a shrinking spacing until no edge exceeds max_edge_m.
template <typename Make>
TriangleMesh Refine(double max_edge_m, Make make) {
  double spacing = max_edge_m / std::sqrt(2.0);
  for (int round = 0; round < kMaxRefineRounds; ++round) {
    TriangleMesh mesh = make(spacing);
    if (MaxEdgeLength(mesh) <= max_edge_m) return mesh;
    spacing *= kRefineFactor;
  }
  throw std::logic_error("primitive mesh: edge-length refinement did not converge");
}

int CeilToInt(double x) { return static_cast<int>(std::ceil(x - 1e-9)); }

// A ring of a surface of revolution about z: n vertices at radius r and height z, vertex j at
// the angle 2π (j + phase) / n. A ring with n = 1 is a pole on the axis.
struct Ring {
  double r;
  double z;
  int n;
  double phase;
};

double RingAngle(const Ring& ring, int j) {
  return 2.0 * kPi * (static_cast<double>(j) + ring.phase) / ring.n;
}

// Meshes the surface through the rings, listed along the profile from the bottom pole to the
// top pole. Consecutive rings are zipped by angle. With e_θ the ring direction and t the profile
// direction, the outward normal is e_θ × t, hence the vertex orders below.
TriangleMesh MeshRevolution(const std::vector<Ring>& rings) {
  TriangleMesh mesh;
  std::vector<int> first;
  for (const Ring& ring : rings) {
    first.push_back(static_cast<int>(mesh.vertices.size()));
    for (int j = 0; j < ring.n; ++j) {
      const double a = RingAngle(ring, j);
      mesh.vertices.emplace_back(ring.r * std::cos(a), ring.r * std::sin(a), ring.z);
    }
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    const Ring& A = rings[k];
    const Ring& B = rings[k + 1];
    auto a = [&](int i) { return first[k] + i % A.n; };
    auto b = [&](int j) { return first[k + 1] + j % B.n; };
    if (A.n == 1) {
      for (int j = 0; j < B.n; ++j) mesh.triangles.push_back({a(0), b(j + 1), b(j)});
      continue;
    }
    if (B.n == 1) {
      for (int i = 0; i < A.n; ++i) mesh.triangles.push_back({a(i), a(i + 1), b(0)});
      continue;
    }
    int i = 0;
    int j = 0;
    while (i < A.n || j < B.n) {
      const bool advance_a = j == B.n || (i < A.n && RingAngle(A, i + 1) <= RingAngle(B, j + 1));
      if (advance_a) {
        mesh.triangles.push_back({a(i), a(i + 1), b(j)});
        ++i;
      } else {
        mesh.triangles.push_back({a(i), b(j + 1), b(j)});
        ++j;
      }
    }
  }
  return mesh;
}

// Rim vertex count so that the chord 2 r sin(π / n) is at most the spacing.
int RimCount(double radius_m, double spacing_m) {
  const double half_angle = std::asin(std::min(1.0, spacing_m / (2.0 * radius_m)));
  return std::max(8, CeilToInt(kPi / half_angle));
}

// Concentric cap rings strictly inside the rim, from the centre outwards (centre excluded).
// Alternate rings are staggered by half a step so the triangles are close to equilateral.
std::vector<Ring> CapRings(double radius_m, double z, int rim_count, double spacing_m) {
  const int k_rim = std::max(1, CeilToInt(radius_m / spacing_m));
  std::vector<Ring> rings;
  for (int k = 1; k < k_rim; ++k) {
    const int n = std::max(3, CeilToInt(static_cast<double>(rim_count) * k / k_rim));
    rings.push_back({radius_m * k / k_rim, z, n, ((k_rim - k) % 2 == 1) ? 0.5 : 0.0});
  }
  return rings;
}

// Latitude rings of a hemisphere strictly between pole and equator, from the pole outwards.
std::vector<Ring> HemisphereRings(double radius_m, double z_centre, double z_sign, int rim_count,
                                  double spacing_m) {
  const int k_eq = std::max(2, CeilToInt(0.5 * kPi * radius_m / spacing_m));
  std::vector<Ring> rings;
  for (int k = 1; k < k_eq; ++k) {
    const double polar = 0.5 * kPi * k / k_eq;
    const int n = std::max(3, CeilToInt(rim_count * std::sin(polar)));
    rings.push_back({radius_m * std::sin(polar), z_centre + z_sign * radius_m * std::cos(polar), n,
                     ((k_eq - k) % 2 == 1) ? 0.5 : 0.0});
  }
  return rings;
}

// Side rings from z0 to z1 inclusive, all unstaggered at the rim count.
void AppendSide(std::vector<Ring>* rings, double radius_m, double z0, double z1, int rim_count,
                double spacing_m) {
  const int rows = std::max(1, CeilToInt((z1 - z0) / spacing_m));
  for (int m = 0; m <= rows; ++m) {
    rings->push_back({radius_m, z0 + (z1 - z0) * m / rows, rim_count, 0.0});
  }
}

TriangleMesh CylinderAtSpacing(double radius_m, double height_m, double spacing_m) {
  const int rim = RimCount(radius_m, spacing_m);
  const double zb = -0.5 * height_m;
  const double zt = 0.5 * height_m;
  std::vector<Ring> rings{{0.0, zb, 1, 0.0}};
  for (const Ring& ring : CapRings(radius_m, zb, rim, spacing_m)) rings.push_back(ring);
  AppendSide(&rings, radius_m, zb, zt, rim, spacing_m);
  std::vector<Ring> top = CapRings(radius_m, zt, rim, spacing_m);
  rings.insert(rings.end(), top.rbegin(), top.rend());
  rings.push_back({0.0, zt, 1, 0.0});
  return MeshRevolution(rings);
}

TriangleMesh CapsuleAtSpacing(double radius_m, double cylinder_height_m, double spacing_m) {
  const int rim = RimCount(radius_m, spacing_m);
  const double zb = -0.5 * cylinder_height_m;
  const double zt = 0.5 * cylinder_height_m;
  std::vector<Ring> rings{{0.0, zb - radius_m, 1, 0.0}};
  for (const Ring& ring : HemisphereRings(radius_m, zb, -1.0, rim, spacing_m)) {
    rings.push_back(ring);
  }
  if (cylinder_height_m > 0.0) {
    AppendSide(&rings, radius_m, zb, zt, rim, spacing_m);
  } else {
    rings.push_back({radius_m, 0.0, rim, 0.0});
  }
  std::vector<Ring> top = HemisphereRings(radius_m, zt, 1.0, rim, spacing_m);
  rings.insert(rings.end(), top.rbegin(), top.rend());
  rings.push_back({0.0, zt + radius_m, 1, 0.0});
  return MeshRevolution(rings);
}

TriangleMesh BoxAtSpacing(const Eigen::Vector3d& size_m, double spacing_m) {
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a)
    n[static_cast<std::size_t>(a)] = std::max(1, CeilToInt(size_m[a] / spacing_m));
  TriangleMesh mesh;
  std::unordered_map<long long, int> index;
  auto vertex = [&](const std::array<int, 3>& ijk) {
    const long long key =
        (static_cast<long long>(ijk[0]) * (n[1] + 1) + ijk[1]) * (n[2] + 1) + ijk[2];
    auto [it, inserted] = index.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        // The last lattice point lands exactly on +size/2.
        p[a] = ijk[sa] == n[sa] ? 0.5 * size_m[a]
                                : size_m[a] * (static_cast<double>(ijk[sa]) / n[sa] - 0.5);
      }
      mesh.vertices.push_back(p);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int u = 0; u < n[static_cast<std::size_t>(b)]; ++u) {
        for (int v = 0; v < n[static_cast<std::size_t>(c)]; ++v) {
          auto at = [&](int du, int dv) {
            std::array<int, 3> ijk{};
            ijk[static_cast<std::size_t>(a)] = side == 0 ? 0 : n[static_cast<std::size_t>(a)];
            ijk[static_cast<std::size_t>(b)] = u + du;
            ijk[static_cast<std::size_t>(c)] = v + dv;
            return vertex(ijk);
          };
          const int p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          // (b, c) is right-handed about +a, so counter-clockwise in (b, c) faces +a.
          if (side == 1) {
            mesh.triangles.push_back({p00, p10, p11});
            mesh.triangles.push_back({p00, p11, p01});
          } else {
            mesh.triangles.push_back({p00, p11, p10});
            mesh.triangles.push_back({p00, p01, p11});
          }
        }
      }
    }
  }
  return mesh;
}

// Icosahedron subdivided f times along each edge, projected on the sphere.
TriangleMesh Icosphere(double radius_m, int f) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::array<Eigen::Vector3d, 12> corner{{{-1, g, 0},
                                                {1, g, 0},
                                                {-1, -g, 0},
                                                {1, -g, 0},
                                                {0, -1, g},
                                                {0, 1, g},
                                                {0, -1, -g},
                                                {0, 1, -g},
                                                {g, 0, -1},
                                                {g, 0, 1},
                                                {-g, 0, -1},
                                                {-g, 0, 1}}};
  const std::array<std::array<int, 3>, 20> faces{
      {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
       {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}}};
  TriangleMesh mesh;
  // A lattice point is identified by its corners and integer barycentric weights, so points on
  // shared edges and corners are created once.
  std::map<std::array<int, 6>, int> index;
  for (auto face : faces) {
    const Eigen::Vector3d& A = corner[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3d& B = corner[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3d& C = corner[static_cast<std::size_t>(face[2])];
    if ((B - A).cross(C - A).dot(A + B + C) < 0.0) std::swap(face[1], face[2]);
    auto point = [&](int i, int j) {
      std::array<std::pair<int, int>, 3> w{{{face[0], f - i - j}, {face[1], i}, {face[2], j}}};
      for (auto& p : w) {
        if (p.second == 0) p.first = -1;
      }
      std::sort(w.begin(), w.end());
      const std::array<int, 6> key{w[0].first,  w[0].second, w[1].first,
                                   w[1].second, w[2].first,  w[2].second};
      auto [it, inserted] = index.emplace(key, static_cast<int>(mesh.vertices.size()));
      if (inserted) {
        const Eigen::Vector3d& a = corner[static_cast<std::size_t>(face[0])];
        const Eigen::Vector3d& b = corner[static_cast<std::size_t>(face[1])];
        const Eigen::Vector3d& c = corner[static_cast<std::size_t>(face[2])];
        const Eigen::Vector3d p = (static_cast<double>(f - i - j) * a + static_cast<double>(i) * b +
                                   static_cast<double>(j) * c) /
                                  static_cast<double>(f);
        mesh.vertices.push_back(radius_m * p.normalized());
      }
      return it->second;
    };
    for (int i = 0; i < f; ++i) {
      for (int j = 0; i + j < f; ++j) {
        mesh.triangles.push_back({point(i, j), point(i + 1, j), point(i, j + 1)});
        if (i + j + 2 <= f) {
          mesh.triangles.push_back({point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)});
        }
      }
    }
  }
  return mesh;
}

model::Object Finish(const std::string& name, model::TriangleMesh mesh, double mass_kg,
                     double friction, const model::Primitive& primitive) {
  return model::MakeObject(name, std::move(mesh), mass_kg, 0.0, friction, primitive);
}

void CheckObjectArgs(const std::string& name, const model::Primitive& primitive, double mass_kg,
                     double friction, double max_edge_m) {
  const std::string where = "object '" + name + "'";
  try {
    model::ValidatePrimitive(primitive);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  model::RequirePositive(where, "mass_kg", mass_kg);
  model::RequirePositive(where, "friction", friction);
  model::RequirePositive(where, "max_edge_m", max_edge_m);
}

}  // namespace

TriangleMesh MakeCylinderMesh(double radius_m, double height_m, double max_edge_m) {
  constexpr const char* kWhat = "cylinder mesh";
  model::RequirePositive(kWhat, "radius_m", radius_m);
  model::RequirePositive(kWhat, "height_m", height_m);
  model::RequirePositive(kWhat, "max_edge_m", max_edge_m);
  CheckTriangleBudget(kWhat, 2 * kPi * radius_m * (radius_m + height_m), max_edge_m);
  return Refine(max_edge_m, [&](double s) { return CylinderAtSpacing(radius_m, height_m, s); });
}

TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size_m, double max_edge_m) {
  constexpr const char* kWhat = "box mesh";
  model::RequirePositive(kWhat, "size_m.x", size_m.x());
  model::RequirePositive(kWhat, "size_m.y", size_m.y());
  model::RequirePositive(kWhat, "size_m.z", size_m.z());
  model::RequirePositive(kWhat, "max_edge_m", max_edge_m);
  CheckTriangleBudget(
      kWhat, 2 * (size_m.x() * size_m.y() + size_m.y() * size_m.z() + size_m.z() * size_m.x()),
      max_edge_m);
  return Refine(max_edge_m, [&](double s) { return BoxAtSpacing(size_m, s); });
}

TriangleMesh MakeSphereMesh(double radius_m, double max_edge_m) {
  constexpr const char* kWhat = "sphere mesh";
  model::RequirePositive(kWhat, "radius_m", radius_m);
  model::RequirePositive(kWhat, "max_edge_m", max_edge_m);
  CheckTriangleBudget(kWhat, 4 * kPi * radius_m * radius_m, max_edge_m);
  // The icosahedron's edge is 1.0515 times its circumradius; projection stretches subdivided
  // edges near the face centres by up to 1/0.795 = 1.26. Start a little below that bound.
  int f = std::max(1, CeilToInt(1.2 * 1.0515 * radius_m / max_edge_m));
  for (int round = 0; round < 10 * kMaxRefineRounds; ++round, ++f) {
    TriangleMesh mesh = Icosphere(radius_m, f);
    if (MaxEdgeLength(mesh) <= max_edge_m) return mesh;
  }
  throw std::logic_error("sphere mesh: edge-length refinement did not converge");
}

TriangleMesh MakeCapsuleMesh(double radius_m, double cylinder_height_m, double max_edge_m) {
  constexpr const char* kWhat = "capsule mesh";
  model::RequirePositive(kWhat, "radius_m", radius_m);
  if (!std::isfinite(cylinder_height_m) || cylinder_height_m < 0.0) {
    throw std::invalid_argument(std::string(kWhat) +
                                ": cylinder_height_m = " + model::FormatG(cylinder_height_m) +
                                " must be finite and non-negative");
  }
  model::RequirePositive(kWhat, "max_edge_m", max_edge_m);
  CheckTriangleBudget(kWhat, 2 * kPi * radius_m * (cylinder_height_m + 2 * radius_m), max_edge_m);
  return Refine(max_edge_m,
                [&](double s) { return CapsuleAtSpacing(radius_m, cylinder_height_m, s); });
}

model::Object MakeCylinderObject(std::string name, double radius_m, double height_m, double mass_kg,
                                 double friction, double max_edge_m) {
  model::Primitive p;
  p.kind = model::Primitive::Kind::kCylinder;
  p.radius_m = radius_m;
  p.height_m = height_m;
  CheckObjectArgs(name, p, mass_kg, friction, max_edge_m);
  return Finish(name, MakeCylinderMesh(radius_m, height_m, max_edge_m), mass_kg, friction, p);
}

model::Object MakeBoxObject(std::string name, const Eigen::Vector3d& size_m, double mass_kg,
                            double friction, double max_edge_m) {
  model::Primitive p;
  p.kind = model::Primitive::Kind::kBox;
  p.box_size_m = size_m;
  CheckObjectArgs(name, p, mass_kg, friction, max_edge_m);
  return Finish(name, MakeBoxMesh(size_m, max_edge_m), mass_kg, friction, p);
}

model::Object MakeSphereObject(std::string name, double radius_m, double mass_kg, double friction,
                               double max_edge_m) {
  model::Primitive p;
  p.kind = model::Primitive::Kind::kSphere;
  p.radius_m = radius_m;
  CheckObjectArgs(name, p, mass_kg, friction, max_edge_m);
  return Finish(name, MakeSphereMesh(radius_m, max_edge_m), mass_kg, friction, p);
}

model::Object MakeCapsuleObject(std::string name, double radius_m, double cylinder_height_m,
                                double mass_kg, double friction, double max_edge_m) {
  model::Primitive p;
  p.kind = model::Primitive::Kind::kCapsule;
  p.radius_m = radius_m;
  p.height_m = cylinder_height_m;
  CheckObjectArgs(name, p, mass_kg, friction, max_edge_m);
  return Finish(name, MakeCapsuleMesh(radius_m, cylinder_height_m, max_edge_m), mass_kg, friction,
                p);
}

model::TriangleMesh SubdivideMesh(const model::TriangleMesh& m) {
  model::TriangleMesh out;
  out.vertices = m.vertices;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    auto [it, fresh] = mid.try_emplace(std::minmax(a, b), static_cast<int>(out.vertices.size()));
    if (fresh) out.vertices.push_back(0.5 * (m.vertices[a] + m.vertices[b]));
    return it->second;
  };
  out.triangles.reserve(4 * m.triangles.size());
  for (const auto& t : m.triangles) {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

}  // namespace vsg::datasets
