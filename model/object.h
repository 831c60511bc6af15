#pragma once
/// @file
/// The object to grasp: a validated closed triangle mesh with mass properties and friction,
/// plus, for primitives, the analytic shape the simulator uses for exact contact.

#include <optional>
#include <string>
#include <string_view>

#include "model/enum_names.h"
#include "model/mesh.h"

namespace vsg::model {

/// An analytic description of a primitive object, in the object frame O.
/// Cylinder and capsule: axis along O's z, centred at the origin (base at z = -height/2; a
/// capsule's hemispheres are centred at z = ±height/2). Box: centred at the origin, full sizes
/// along O's axes. Sphere: centred at the origin.
struct Primitive {
  enum class Kind { kCylinder, kBox, kSphere, kCapsule };
  Kind kind{Kind::kCylinder};
  double radius_m{0.0};                                 ///< cylinder, sphere, capsule
  double height_m{0.0};                                 ///< cylinder; capsule's cylinder part
  Eigen::Vector3d box_size_m{Eigen::Vector3d::Zero()};  ///< box
};

/// The names of Primitive::Kind (model/enum_names.h).
inline constexpr auto kPrimitiveKindNames = MakeEnumTable<Primitive::Kind>({
    {Primitive::Kind::kCylinder, "cylinder"},
    {Primitive::Kind::kBox, "box"},
    {Primitive::Kind::kSphere, "sphere"},
    {Primitive::Kind::kCapsule, "capsule"},
});
/// Returns "cylinder", "box", "sphere" or "capsule".
std::string_view ToString(Primitive::Kind kind);

/// Checks a primitive's dimensions: finite and positive (a capsule's cylinder part may be 0).
/// @throws std::invalid_argument "primitive cylinder: height_m = -1 must be ..." naming the field.
void ValidatePrimitive(const Primitive& primitive);

/// Exact mass properties of the analytic solid (cylinder m r²/2 and m(3r² + h²)/12, box
/// m(b² + c²)/12, sphere 2/5 m r², capsule = cylinder + two hemispheres by the parallel-axis
/// theorem), centre of mass at the origin.
/// @throws std::invalid_argument if the primitive or the mass is invalid.
MassProperties CalcMassPropertiesFromMass(const Primitive& primitive, double mass_kg);
/// Same from a density. @throws std::invalid_argument if the primitive or density is invalid.
MassProperties CalcMassPropertiesFromDensity(const Primitive& primitive, double density_kg_per_m3);

/// A graspable object.
struct Object {
  std::string name;
  TriangleMesh mesh;                   ///< in O, metres
  MassProperties mass;                 ///< of the analytic shape for primitives, else the mesh
  double friction{0.5};                ///< Coulomb coefficient against fingertips and table (the simulation: the default of every contact pair, sim::ContactConfig)
  std::optional<Primitive> primitive;  ///< set for built-in primitives
};

/// Builds an Object from a mesh and a mass, or from a density when mass_kg == 0. With a
/// primitive, the mass properties are the primitive's exact ones (the mesh approximates it and
/// must match its bounding box within 5 %); otherwise the mesh's (divergence theorem).
/// @throws std::invalid_argument "object 'NAME': <issue messages joined by '; '>" if
///         ValidateMesh() finds issues (warnings such as several shells are accepted), or
///         "object 'NAME': friction = nan must be finite and positive" (likewise mass_kg,
///         density_kg_per_m3 — a non-finite density is rejected even when the mass is given),
///         or when the primitive is invalid or does not match the mesh.
Object MakeObject(std::string name, TriangleMesh mesh, double mass_kg, double density_kg_per_m3,
                  double friction, std::optional<Primitive> primitive = std::nullopt);

}  // namespace vsg::model
