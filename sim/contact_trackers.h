#pragma once
/// @file
/// Internal to vsgrasp::sim (includes Simbody; not installed): contact trackers Simbody 3.7 lacks.
/// Each returns a CircularPointContact, so Simbody's HertzCircular generator supplies Hertz
/// force, Hunt–Crossley dissipation and friction.
///
/// Edges and corners of the primitives are rounded with radius ρ: the solid is the Minkowski sum
/// of a smaller core solid and a ball of radius ρ, so the outer size is the nominal one. The
/// contact normal is the direction from the closest core point to the sphere centre. The Hertz
/// radius is the geometric mean of the principal relative radii at the contact (side of a
/// cylinder: 1/R₁ = 1/r + 1/R, 1/R₂ = 1/r; rounded edge: the edge radius ρ enters instead).

#include <SimTKsimbody.h>

namespace vsg::sim::internal {

struct ClosestFeature;

/// Sphere (surface 1) against a rounded primitive (surface 2): the shared part of the trackers —
/// the bounding-sphere reject, the change of frame and the CircularPointContact. A subclass
/// gives the primitive's bounding radius and the closest feature.
class SphereRoundedPrimitiveTracker : public SimTK::ContactTracker {
 public:
  SphereRoundedPrimitiveTracker(SimTK::ContactGeometryTypeId primitive, double edge_radius_m);
  bool trackContact(const SimTK::Contact& prior, const SimTK::Transform& X_GS1,
                    const SimTK::ContactGeometry& surface1, const SimTK::Transform& X_GS2,
                    const SimTK::ContactGeometry& surface2, SimTK::Real cutoff,
                    SimTK::Contact& current) const override;

 protected:
  double rho() const { return rho_; }

 private:
  /// Bounding radius of the primitive about its frame origin.
  virtual double Bound(const SimTK::ContactGeometry& primitive) const = 0;
  /// Radius of the primitive surface for CircularPointContact (∞ for flat faces).
  virtual double SurfaceRadius(const SimTK::ContactGeometry& primitive) const = 0;
  virtual ClosestFeature Feature(const SimTK::Vec3& p_P, double r,
                                 const SimTK::ContactGeometry& primitive) const = 0;
  double rho_;
};

/// Sphere (surface 1) against a finite cylinder (surface 2) represented by an (infinite)
/// ContactGeometry::Cylinder of radius R with axis z; the tracker knows the half height.
class SphereFiniteCylinderTracker final : public SphereRoundedPrimitiveTracker {
 public:
  SphereFiniteCylinderTracker(double half_height_m, double edge_radius_m);

 private:
  double Bound(const SimTK::ContactGeometry& primitive) const override;
  double SurfaceRadius(const SimTK::ContactGeometry& primitive) const override;
  ClosestFeature Feature(const SimTK::Vec3& p_P, double r,
                         const SimTK::ContactGeometry& primitive) const override;
  double half_height_;
};

/// Sphere (surface 1) against a box with rounded edges (ContactGeometry::Brick, surface 2).
class SphereRoundedBoxTracker final : public SphereRoundedPrimitiveTracker {
 public:
  explicit SphereRoundedBoxTracker(double edge_radius_m);

 private:
  double Bound(const SimTK::ContactGeometry& primitive) const override;
  double SurfaceRadius(const SimTK::ContactGeometry& primitive) const override;
  ClosestFeature Feature(const SimTK::Vec3& p_P, double r,
                         const SimTK::ContactGeometry& primitive) const override;
};

/// Geometry of a sphere against a rounded convex primitive, in the primitive frame P.
struct ClosestFeature {
  SimTK::Vec3 n_P;       ///< unit normal from the primitive towards the sphere centre
  double depth{0.0};     ///< penetration (> 0) or separation (< 0)
  double radius{0.0};    ///< effective Hertz radius
};

/// Sphere centre p_P (radius r) against a cylinder (radius R, half height h, edge radius ρ).
/// Exposed for tests.
ClosestFeature SphereVsRoundedCylinder(const SimTK::Vec3& p_P, double r, double R, double h,
                                       double rho);
/// Sphere centre p_P (radius r) against a box (half lengths e, edge radius ρ).
ClosestFeature SphereVsRoundedBox(const SimTK::Vec3& p_P, double r, const SimTK::Vec3& e,
                                  double rho);

}  // namespace vsg::sim::internal
