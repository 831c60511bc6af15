#pragma once
/// @file
/// Closed, outward-oriented triangle meshes of primitive solids at a resolution fit for contact
/// simulation, and objects built from them. Frames as documented for model::Primitive: centred
/// at the origin, cylinder and capsule axes along z.
///
/// Every mesh is watertight and consistently oriented, and no edge is longer than max_edge_m.
/// Triangle sizes stay uniform: cylinder caps and capsule/sphere ends are meshed in concentric
/// rings whose vertex counts grow with the radius (no fans of slivers towards the centre).
/// The cylinder mesh is an exact prism over a regular N-gon (N = vertices on its rim).

#include <string>

#include "model/object.h"

namespace vsg::datasets {

/// Default longest edge of the primitive meshes [m].
inline constexpr double kDefaultMaxEdge_m = 0.003;
/// Largest number of triangles a primitive generator will produce.
inline constexpr int kMaxPrimitiveTriangles = 4'000'000;

/// A cylinder of the given radius and height, axis z, centred at the origin.
/// @throws std::invalid_argument if a dimension or max_edge_m is not finite and positive, or
///         the mesh would exceed kMaxPrimitiveTriangles.
model::TriangleMesh MakeCylinderMesh(double radius_m, double height_m,
                                     double max_edge_m = kDefaultMaxEdge_m);
/// A box with the given full sizes, centred at the origin, faces on regular grids.
/// @throws std::invalid_argument as MakeCylinderMesh().
model::TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size_m,
                                double max_edge_m = kDefaultMaxEdge_m);
/// A sphere centred at the origin: a geodesically subdivided icosahedron with its vertices on
/// the sphere (so its inertia is exactly isotropic).
/// @throws std::invalid_argument as MakeCylinderMesh().
model::TriangleMesh MakeSphereMesh(double radius_m, double max_edge_m = kDefaultMaxEdge_m);
/// A capsule: a cylinder part of height cylinder_height_m (may be 0) along z, centred at the
/// origin, closed by hemispheres of the same radius centred at z = ±cylinder_height_m / 2.
/// @throws std::invalid_argument as MakeCylinderMesh().
model::TriangleMesh MakeCapsuleMesh(double radius_m, double cylinder_height_m,
                                    double max_edge_m = kDefaultMaxEdge_m);
/// The same surface with every triangle split into four at its edge midpoints (shared edges
/// split once, orientation kept): 4× the triangles, for tests and benchmarks of fine meshes.
model::TriangleMesh SubdivideMesh(const model::TriangleMesh& mesh);

/// Objects whose model::Object::primitive is set and whose mass properties are the exact ones
/// of the analytic solid of the given mass.
/// @throws std::invalid_argument naming the field if a dimension, the mass or the friction is
///         not finite and positive, or as the mesh makers.
model::Object MakeCylinderObject(std::string name, double radius_m, double height_m, double mass_kg,
                                 double friction, double max_edge_m = kDefaultMaxEdge_m);
/// See MakeCylinderObject().
model::Object MakeBoxObject(std::string name, const Eigen::Vector3d& size_m, double mass_kg,
                            double friction, double max_edge_m = kDefaultMaxEdge_m);
/// See MakeCylinderObject().
model::Object MakeSphereObject(std::string name, double radius_m, double mass_kg, double friction,
                               double max_edge_m = kDefaultMaxEdge_m);
/// See MakeCylinderObject().
model::Object MakeCapsuleObject(std::string name, double radius_m, double cylinder_height_m,
                                double mass_kg, double friction,
                                double max_edge_m = kDefaultMaxEdge_m);

}  // namespace vsg::datasets
