#include "sim/contact_trackers.h"

#include <algorithm>
#include <cmath>

namespace vsg::sim::internal {
namespace {

using SimTK::Vec3;

double EdgeRadius(double r, double rho, double along) {
  // Relative principal curvatures 1/r + 1/ρ (across the edge) and 1/r + 1/along.
  return 1.0 / std::sqrt((1.0 / r + 1.0 / rho) * (1.0 / r + 1.0 / along));
}

bool Emit(const SimTK::Contact& prior, const SimTK::Transform& X_GS1, double r,
          const SimTK::Transform& X_GS2, double radius2, const ClosestFeature& f,
          SimTK::Real cutoff, SimTK::Contact& current) {
  if (f.depth <= -cutoff) {
    current.clear();
    return true;
  }
  const SimTK::Transform X_S1S2 = ~X_GS1 * X_GS2;
  // Normal from surface 1 (the sphere) towards surface 2, expressed in S1.
  const SimTK::UnitVec3 normal_S1(X_S1S2.R() * (-f.n_P));
  const Vec3 origin_S1 = (r - 0.5 * f.depth) * Vec3(normal_S1);
  current = SimTK::CircularPointContact(prior.getSurface1(), r, prior.getSurface2(), radius2,
                                        X_S1S2, f.radius, f.depth, origin_S1, normal_S1);
  return true;
}

}  // namespace

ClosestFeature SphereVsRoundedCylinder(const Vec3& p, double r, double R, double h, double rho) {
  const double a = R - rho;  // core radius
  const double b = h - rho;  // core half height
  const double rxy = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  const Vec3 e_r = rxy > 1e-12 ? Vec3(p[0] / rxy, p[1] / rxy, 0.0) : Vec3(1.0, 0.0, 0.0);
  const double sz = p[2] >= 0.0 ? 1.0 : -1.0;
  const bool out_r = rxy > a;
  const bool out_z = std::abs(p[2]) > b;
  ClosestFeature f;
  double dist = 0.0;
  if (out_r && out_z) {  // rounded rim (torus)
    const Vec3 d = p - Vec3(a * e_r[0], a * e_r[1], sz * b);
    dist = d.norm();
    f.n_P = dist > 1e-15 ? d / dist : e_r;
    f.radius = EdgeRadius(r, rho, R);
  } else if (out_r) {  // side
    dist = rxy - a;
    f.n_P = e_r;
    f.radius = 1.0 / std::sqrt((1.0 / r + 1.0 / R) * (1.0 / r));
  } else if (out_z) {  // flat end
    dist = std::abs(p[2]) - b;
    f.n_P = Vec3(0.0, 0.0, sz);
    f.radius = r;
  } else {  // centre inside the core: leave through the nearer face
    const double to_side = a - rxy, to_cap = b - std::abs(p[2]);
    if (to_side < to_cap) {
      dist = -to_side;
      f.n_P = e_r;
      f.radius = 1.0 / std::sqrt((1.0 / r + 1.0 / R) * (1.0 / r));
    } else {
      dist = -to_cap;
      f.n_P = Vec3(0.0, 0.0, sz);
      f.radius = r;
    }
  }
  f.depth = r + rho - dist;
  return f;
}

ClosestFeature SphereVsRoundedBox(const Vec3& p, double r, const Vec3& e, double rho) {
  Vec3 q;
  int outside = 0;
  for (int i = 0; i < 3; ++i) {
    const double c = e[i] - rho;
    q[i] = std::clamp(p[i], -c, c);
    if (std::abs(p[i]) > c) ++outside;
  }
  ClosestFeature f;
  double dist = 0.0;
  if (outside > 0) {
    const Vec3 d = p - q;
    dist = d.norm();
    f.n_P = d / dist;
    f.radius = outside == 1 ? r
               : outside == 2 ? 1.0 / std::sqrt((1.0 / r + 1.0 / rho) * (1.0 / r))
                              : 1.0 / (1.0 / r + 1.0 / rho);
  } else {
    int axis = 0;
    double best = e[0] - rho - std::abs(p[0]);
    for (int i = 1; i < 3; ++i) {
      const double m = e[i] - rho - std::abs(p[i]);
      if (m < best) {
        best = m;
        axis = i;
      }
    }
    dist = -best;
    f.n_P = Vec3(0.0);
    f.n_P[axis] = p[axis] >= 0.0 ? 1.0 : -1.0;
    f.radius = r;
  }
  f.depth = r + rho - dist;
  return f;
}

SphereRoundedPrimitiveTracker::SphereRoundedPrimitiveTracker(
    SimTK::ContactGeometryTypeId primitive, double edge_radius_m)
    : SimTK::ContactTracker(SimTK::ContactGeometry::Sphere::classTypeId(), primitive),
      rho_(edge_radius_m) {}

bool SphereRoundedPrimitiveTracker::trackContact(const SimTK::Contact& prior,
                                                 const SimTK::Transform& X_GS1,
                                                 const SimTK::ContactGeometry& surface1,
                                                 const SimTK::Transform& X_GS2,
                                                 const SimTK::ContactGeometry& surface2,
                                                 SimTK::Real cutoff,
                                                 SimTK::Contact& current) const {
  const double r = SimTK::ContactGeometry::Sphere::getAs(surface1).getRadius();
  const Vec3 p_P = ~X_GS2 * X_GS1.p();
  const double reach = r + Bound(surface2) + cutoff;
  if (p_P.normSqr() > reach * reach) {
    current.clear();
    return true;
  }
  return Emit(prior, X_GS1, r, X_GS2, SurfaceRadius(surface2), Feature(p_P, r, surface2), cutoff,
              current);
}

SphereFiniteCylinderTracker::SphereFiniteCylinderTracker(double half_height_m, double edge_radius_m)
    : SphereRoundedPrimitiveTracker(SimTK::ContactGeometry::Cylinder::classTypeId(),
                                    edge_radius_m),
      half_height_(half_height_m) {}

double SphereFiniteCylinderTracker::SurfaceRadius(const SimTK::ContactGeometry& g) const {
  return SimTK::ContactGeometry::Cylinder::getAs(g).getRadius();
}
double SphereFiniteCylinderTracker::Bound(const SimTK::ContactGeometry& g) const {
  const double R = SurfaceRadius(g);
  return std::sqrt(R * R + half_height_ * half_height_);
}
ClosestFeature SphereFiniteCylinderTracker::Feature(const Vec3& p_P, double r,
                                                    const SimTK::ContactGeometry& g) const {
  return SphereVsRoundedCylinder(p_P, r, SurfaceRadius(g), half_height_, rho());
}

SphereRoundedBoxTracker::SphereRoundedBoxTracker(double edge_radius_m)
    : SphereRoundedPrimitiveTracker(SimTK::ContactGeometry::Brick::classTypeId(), edge_radius_m) {}

double SphereRoundedBoxTracker::SurfaceRadius(const SimTK::ContactGeometry&) const {
  return SimTK::Infinity;
}
double SphereRoundedBoxTracker::Bound(const SimTK::ContactGeometry& g) const {
  return SimTK::ContactGeometry::Brick::getAs(g).getHalfLengths().norm();
}
ClosestFeature SphereRoundedBoxTracker::Feature(const Vec3& p_P, double r,
                                                const SimTK::ContactGeometry& g) const {
  return SphereVsRoundedBox(p_P, r, SimTK::ContactGeometry::Brick::getAs(g).getHalfLengths(),
                            rho());
}

}  // namespace vsg::sim::internal
