#include "model/object.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "model/format.h"
#include "model/validate.h"

namespace vsg::model {
namespace {

// How far a primitive's mesh may differ from the analytic bounding box (relative).
constexpr double kPrimitiveBoxTolerance = 0.05;

double PrimitiveVolume(const Primitive& p) {
  constexpr double kPi = std::numbers::pi;
  switch (p.kind) {
    case Primitive::Kind::kCylinder:
      return kPi * p.radius_m * p.radius_m * p.height_m;
    case Primitive::Kind::kBox:
      return p.box_size_m.prod();
    case Primitive::Kind::kSphere:
      return 4.0 / 3.0 * kPi * std::pow(p.radius_m, 3);
    case Primitive::Kind::kCapsule:
      return kPi * p.radius_m * p.radius_m * p.height_m + 4.0 / 3.0 * kPi * std::pow(p.radius_m, 3);
  }
  return 0.0;
}

Eigen::Vector3d PrimitiveExtent(const Primitive& p) {
  switch (p.kind) {
    case Primitive::Kind::kCylinder:
      return {2 * p.radius_m, 2 * p.radius_m, p.height_m};
    case Primitive::Kind::kBox:
      return p.box_size_m;
    case Primitive::Kind::kSphere:
      return Eigen::Vector3d::Constant(2 * p.radius_m);
    case Primitive::Kind::kCapsule:
      return {2 * p.radius_m, 2 * p.radius_m, p.height_m + 2 * p.radius_m};
  }
  return Eigen::Vector3d::Zero();
}

// Inertia about the centre (the origin) for a given mass.
Eigen::Matrix3d PrimitiveInertia(const Primitive& p, double m) {
  const double r2 = p.radius_m * p.radius_m;
  const double h = p.height_m;
  switch (p.kind) {
    case Primitive::Kind::kCylinder: {
      const double t = m * (3 * r2 + h * h) / 12.0;
      return Eigen::Vector3d(t, t, m * r2 / 2.0).asDiagonal();
    }
    case Primitive::Kind::kBox: {
      const Eigen::Vector3d s2 = p.box_size_m.cwiseProduct(p.box_size_m);
      return Eigen::Vector3d(m * (s2.y() + s2.z()) / 12.0, m * (s2.x() + s2.z()) / 12.0,
                             m * (s2.x() + s2.y()) / 12.0)
          .asDiagonal();
    }
    case Primitive::Kind::kSphere:
      return (0.4 * m * r2) * Eigen::Matrix3d::Identity();
    case Primitive::Kind::kCapsule: {
      // Split the mass by volume: the cylinder part and two hemispheres. A hemisphere's centre
      // of mass is 3r/8 from its flat face; about it, its transverse inertia is 83/320 m r².
      const double r = p.radius_m;
      const double v_cyl = std::numbers::pi * r2 * h;
      const double v_hemi = 2.0 / 3.0 * std::numbers::pi * r2 * r;
      const double density = m / (v_cyl + 2 * v_hemi);
      const double m_cyl = density * v_cyl;
      const double m_hemi = density * v_hemi;
      const double arm = h / 2.0 + 3.0 * r / 8.0;
      const double axial = m_cyl * r2 / 2.0 + 2.0 * (0.4 * m_hemi * r2);
      const double transverse =
          m_cyl * (3 * r2 + h * h) / 12.0 + 2.0 * (83.0 / 320.0 * m_hemi * r2 + m_hemi * arm * arm);
      return Eigen::Vector3d(transverse, transverse, axial).asDiagonal();
    }
  }
  return Eigen::Matrix3d::Zero();
}

}  // namespace

std::string_view ToString(Primitive::Kind kind) { return kPrimitiveKindNames.Name(kind); }

void ValidatePrimitive(const Primitive& p) {
  const std::string where = "primitive " + std::string(ToString(p.kind));
  switch (p.kind) {
    case Primitive::Kind::kCylinder:
      RequirePositive(where, "radius_m", p.radius_m);
      RequirePositive(where, "height_m", p.height_m);
      return;
    case Primitive::Kind::kBox:
      RequirePositive(where, "box_size_m.x", p.box_size_m.x());
      RequirePositive(where, "box_size_m.y", p.box_size_m.y());
      RequirePositive(where, "box_size_m.z", p.box_size_m.z());
      return;
    case Primitive::Kind::kSphere:
      RequirePositive(where, "radius_m", p.radius_m);
      return;
    case Primitive::Kind::kCapsule:
      RequirePositive(where, "radius_m", p.radius_m);
      if (!std::isfinite(p.height_m) || p.height_m < 0.0) {
        throw std::invalid_argument(where + ": height_m = " + FormatG(p.height_m) +
                                    " must be finite and non-negative");
      }
      return;
  }
  throw std::invalid_argument("primitive: unknown kind " +
                              std::to_string(static_cast<int>(p.kind)));
}

MassProperties CalcMassPropertiesFromMass(const Primitive& primitive, double mass_kg) {
  ValidatePrimitive(primitive);
  RequirePositive("primitive " + std::string(ToString(primitive.kind)), "mass_kg", mass_kg);
  MassProperties out;
  out.volume_m3 = PrimitiveVolume(primitive);
  out.mass_kg = mass_kg;
  out.I_Cm_kg_m2 = PrimitiveInertia(primitive, mass_kg);
  return out;
}

MassProperties CalcMassPropertiesFromDensity(const Primitive& primitive, double density_kg_per_m3) {
  ValidatePrimitive(primitive);
  RequirePositive("primitive " + std::string(ToString(primitive.kind)), "density_kg_per_m3",
                  density_kg_per_m3);
  return CalcMassPropertiesFromMass(primitive, density_kg_per_m3 * PrimitiveVolume(primitive));
}

Object MakeObject(std::string name, TriangleMesh mesh, double mass_kg, double density_kg_per_m3,
                  double friction, std::optional<Primitive> primitive) {
  const std::string where = "object '" + name + "'";
  RequirePositive(where, "friction", friction);
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) {
    throw std::invalid_argument(where + ": mass_kg = " + FormatG(mass_kg) +
                                " must be finite and positive (or 0 to use the density)");
  }
  if (mass_kg == 0.0) {
    RequirePositive(where, "density_kg_per_m3", density_kg_per_m3);
  } else if (!std::isfinite(density_kg_per_m3)) {
    throw std::invalid_argument(where + ": density_kg_per_m3 = " + FormatG(density_kg_per_m3) +
                                " must be finite");
  }
  const MeshReport report = ValidateMesh(mesh);
  if (!report.ok()) {
    std::string why;
    for (const MeshIssue& issue : report.issues) {
      if (!why.empty()) why += "; ";
      why += issue.message;
    }
    throw std::invalid_argument(where + ": " + why);
  }

  Object object;
  if (primitive) {
    try {
      ValidatePrimitive(*primitive);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    const Eigen::Vector3d expected = PrimitiveExtent(*primitive);
    const Eigen::Vector3d actual = report.max_corner_m - report.min_corner_m;
    const Eigen::Vector3d centre = 0.5 * (report.max_corner_m + report.min_corner_m);
    const double tol = kPrimitiveBoxTolerance * expected.maxCoeff();
    if ((actual - expected).cwiseAbs().maxCoeff() > tol || centre.norm() > tol) {
      std::ostringstream s;
      s.precision(4);
      s << where << ": the mesh (extent " << actual.transpose() << " m, centred at "
        << centre.transpose() << ") does not match the " << ToString(primitive->kind)
        << " primitive (extent " << expected.transpose() << " m, centred at the origin) within 5 %";
      throw std::invalid_argument(s.str());
    }
    object.mass = mass_kg > 0.0 ? CalcMassPropertiesFromMass(*primitive, mass_kg)
                                : CalcMassPropertiesFromDensity(*primitive, density_kg_per_m3);
  } else {
    object.mass = mass_kg > 0.0 ? CalcMassPropertiesFromMass(mesh, mass_kg)
                                : CalcMassPropertiesFromDensity(mesh, density_kg_per_m3);
  }
  object.name = std::move(name);
  object.mesh = std::move(mesh);
  object.friction = friction;
  object.primitive = primitive;
  return object;
}

}  // namespace vsg::model
