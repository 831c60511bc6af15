#pragma once
/// @file
/// The object to grasp: a validated closed triangle mesh with mass properties and friction,
/// plus, for primitives, the analytic shape the simulator uses for exact contact.

#include <optional>
#include <string>

#include "model/mesh.h"

namespace vsg::model {

/// An analytic description of a primitive object, in the object frame O.
/// Cylinder and capsule: axis along O's z, centred at the origin (base at z = -height/2).
/// Box: centred at the origin, full sizes. Sphere: centred at the origin.
struct Primitive {
  enum class Kind { kCylinder, kBox, kSphere, kCapsule };
  Kind kind{Kind::kCylinder};
  double radius_m{0.0};                                  ///< cylinder, sphere, capsule
  double height_m{0.0};                                  ///< cylinder; capsule's cylinder part
  Eigen::Vector3d box_size_m{Eigen::Vector3d::Zero()};   ///< box
};

/// Returns "cylinder", "box", "sphere" or "capsule".
std::string_view ToString(Primitive::Kind kind);

/// A graspable object.
struct Object {
  std::string name;
  TriangleMesh mesh;                   ///< in O, metres
  MassProperties mass;
  double friction{0.5};                ///< Coulomb coefficient against fingertips and table
  std::optional<Primitive> primitive;  ///< set for built-in primitives
};

/// Builds an Object from a mesh and a mass (or density when mass_kg <= 0).
/// @throws std::invalid_argument "object 'NAME': <first issue message>" if the mesh is invalid,
///         or if friction/mass/density are not finite and positive.
Object MakeObject(std::string name, TriangleMesh mesh, double mass_kg, double density_kg_per_m3,
                  double friction, std::optional<Primitive> primitive = std::nullopt);

}  // namespace vsg::model
