// Zero-area triangles removed for contact (see datasets/mesh_clean.h).
#include "datasets/mesh_clean.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <vector>

namespace vsg::datasets {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;

int CountDegenerate(const model::TriangleMesh& m) {
  int n = 0;
  for (const auto& t : m.triangles) {
    n += model::IsDegenerateTriangle(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
  }
  return n;
}

}  // namespace

CleanedMesh RemoveDegenerateTriangles(const model::TriangleMesh& mesh) {
  CleanedMesh out;
  out.mesh = mesh;
  out.degenerate_before = CountDegenerate(mesh);
  out.degenerate_after = out.degenerate_before;
  if (out.degenerate_before == 0) return out;

  Surface sm;
  std::vector<Surface::Vertex_index> vx;
  vx.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices)
    vx.push_back(sm.add_vertex(Point(v.x(), v.y(), v.z())));
  for (const auto& t : mesh.triangles) {
    if (sm.add_face(vx[t[0]], vx[t[1]], vx[t[2]]) == Surface::null_face()) {
      out.changes.push_back(
          "zero-area triangles kept: the triangles do not form a manifold surface");
      return out;
    }
  }
  const bool was_closed = CGAL::is_closed(sm);
  CGAL::Polygon_mesh_processing::remove_degenerate_faces(sm);
  sm.collect_garbage();
  if (was_closed && !CGAL::is_closed(sm)) {
    out.changes.push_back("zero-area triangles kept: removing them would open the surface");
    return out;
  }
  model::TriangleMesh cleaned;
  cleaned.vertices.reserve(sm.number_of_vertices());
  for (Surface::Vertex_index v : sm.vertices()) {
    const Point& p = sm.point(v);
    cleaned.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  cleaned.triangles.reserve(sm.number_of_faces());
  for (Surface::Face_index f : sm.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (Surface::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) tri[k] = static_cast<int>(v.idx());
      ++k;
    }
    if (k == 3) cleaned.triangles.push_back(tri);
  }
  out.removed_triangles = static_cast<int>(mesh.triangles.size() - cleaned.triangles.size());
  out.degenerate_after = CountDegenerate(cleaned);
  out.closed = CGAL::is_closed(sm);
  out.mesh = std::move(cleaned);
  out.changes.push_back(
      "for contact: " + std::to_string(out.degenerate_before) +
      " zero-area triangle(s) removed by CGAL Polygon Mesh Processing (" +
      std::to_string(out.removed_triangles) + " triangle(s) fewer, the surface still closed)" +
      (out.degenerate_after > 0 ? "; " + std::to_string(out.degenerate_after) +
                                      " near-zero-area triangle(s) remain, which contact skips"
                                : "") +
      "; mass properties from the validated original");
  return out;
}

}  // namespace vsg::datasets
