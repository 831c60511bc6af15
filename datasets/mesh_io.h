#pragma once
/// @file
/// Reading and writing triangle meshes (OBJ, PLY, STL, OFF) through CGAL's polygon-soup I/O, and
/// an explicit, reporting mesh repair. Reading never repairs: ValidateMesh() reports what is
/// wrong and RepairMesh() fixes what it can on request.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "model/enum_names.h"
#include "model/mesh.h"

namespace vsg::datasets {

/// A mesh file format.
enum class MeshFormat { kObj, kPly, kStl, kOff };
/// The names of MeshFormat in files, flags and messages (model/enum_names.h).
inline constexpr auto kMeshFormatNames = model::MakeEnumTable<MeshFormat>({
    {MeshFormat::kObj, "obj"},
    {MeshFormat::kPly, "ply"},
    {MeshFormat::kStl, "stl"},
    {MeshFormat::kOff, "off"},
});

/// Returns "obj", "ply", "stl" or "off".
std::string_view ToString(MeshFormat format);

/// The format named by a path's extension (case-insensitive: .obj, .ply, .stl, .off).
/// @throws std::invalid_argument "mesh 'FILE': unsupported extension '.xyz' (supported: ...)".
MeshFormat MeshFormatFromPath(const std::filesystem::path& path);

/// Reads a mesh file (format from the extension) exactly as indexed: no vertex welding, no
/// re-orientation. Polygons with more than three corners are triangulated by ear clipping in
/// their best-fit plane and counted in `notes` ("triangulated 6 quadrilaterals"). STL stores
/// every triangle's corners separately; corners with equal coordinates become one vertex, so a
/// closed STL reads as a closed mesh. Geometric defects (open, non-manifold, NaN, ...) are not
/// thrown: ValidateMesh() reports them.
/// @param notes if not null, receives what reading changed (triangulation); else nothing.
/// @throws std::invalid_argument "mesh 'FILE': ..." when the file is missing, unreadable, empty,
///         truncated or malformed (including a binary STL whose triangle count does not match
///         its size, a face index out of range, or a face with fewer than three corners).
model::TriangleMesh ReadMesh(const std::filesystem::path& path,
                             std::vector<std::string>* notes = nullptr);

/// Writes a mesh. OBJ and OFF are always ASCII (`binary` is ignored); PLY and STL are binary
/// (little-endian) or ASCII. ASCII coordinates have 17 significant digits (exact round trip);
/// binary PLY stores doubles, binary STL single-precision floats.
/// @throws std::invalid_argument "mesh 'FILE': ..." if the mesh has an out-of-range index or
///         the file cannot be written.
void WriteMesh(const std::filesystem::path& path, const model::TriangleMesh& mesh,
               MeshFormat format, bool binary = true);

/// Repairs what can be repaired without guessing, in this order, and returns one line per kind
/// of change (empty when nothing changed):
/// 1. drops triangles with an out-of-range or repeated index;
/// 2. merges near-coincident vertices on boundary edges (within 1e-6 of the bounding-box
///    diagonal), which closes seams and STL-like soups. Vertices of an already closed
///    neighbourhood are never welded: some valid meshes (several YCB scans) have coincident
///    vertex pairs that would become non-manifold;
/// 3. removes degenerate triangles (model::IsDegenerateTriangle) where that keeps the surface
///    closed and manifold: collapses a zero-length edge when the link condition holds, or
///    drops a needle and splits its neighbour across the long edge at the needle's apex;
///    degenerate triangles on a boundary are dropped. Others are left (ValidateMesh() warns;
///    five YCB scans have such zero-length edges whose collapse would pinch the surface);
/// 4. orients every shell consistently (breadth-first over manifold edges) and outward: a shell
///    nested in an odd number of other shells is a cavity and faces inward, any other encloses
///    positive volume;
/// 5. removes vertices no triangle uses.
/// Non-finite vertices, non-manifold edges and holes are left for ValidateMesh() to report.
/// @throws std::invalid_argument if mesh is null.
std::vector<std::string> RepairMesh(model::TriangleMesh* mesh);

}  // namespace vsg::datasets
