// Zero-area triangles removed for contact (see datasets/mesh_clean.h).
#include "datasets/mesh_clean.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cstdio>
#include <vector>

namespace vsg::datasets {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;

// The mesh as a CGAL surface; false when the triangles do not form a manifold surface.
bool ToSurface(const model::TriangleMesh& mesh, Surface* sm) {
  std::vector<Surface::Vertex_index> vx;
  vx.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) {
    vx.push_back(sm->add_vertex(Point(v.x(), v.y(), v.z())));
  }
  for (const auto& t : mesh.triangles) {
    if (sm->add_face(vx[t[0]], vx[t[1]], vx[t[2]]) == Surface::null_face()) return false;
  }
  return true;
}

model::TriangleMesh FromSurface(Surface& sm) {
  sm.collect_garbage();
  model::TriangleMesh out;
  out.vertices.reserve(sm.number_of_vertices());
  for (Surface::Vertex_index v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  out.triangles.reserve(sm.number_of_faces());
  for (Surface::Face_index f : sm.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (Surface::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) tri[k] = static_cast<int>(v.idx());
      ++k;
    }
    if (k == 3) out.triangles.push_back(tri);
  }
  return out;
}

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
  if (!ToSurface(mesh, &sm)) {
    out.changes.push_back("zero-area triangles kept: the triangles do not form a manifold surface");
    return out;
  }
  const bool was_closed = CGAL::is_closed(sm);
  CGAL::Polygon_mesh_processing::remove_degenerate_faces(sm);
  if (was_closed && !CGAL::is_closed(sm)) {
    out.changes.push_back("zero-area triangles kept: removing them would open the surface");
    return out;
  }
  model::TriangleMesh cleaned = FromSurface(sm);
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

SimplifiedMesh SimplifyForContact(const model::TriangleMesh& mesh, int budget, int target) {
  SimplifiedMesh out;
  out.mesh = mesh;
  out.triangles_before = static_cast<int>(mesh.triangles.size());
  out.triangles_after = out.triangles_before;
  if (out.triangles_before <= budget) return out;
  Surface original;
  if (!ToSurface(mesh, &original) || !CGAL::is_closed(original)) {
    out.changes.push_back("not simplified for contact: not a closed manifold surface");
    return out;
  }
  Surface sm = original;
  namespace SMS = CGAL::Surface_mesh_simplification;
  // edge_collapse stops at a number of edges: a closed triangle mesh has 3/2 edges per face.
  SMS::Count_stop_predicate<Surface> stop(static_cast<std::size_t>(target) * 3 / 2);
  SMS::edge_collapse(sm, stop);
  if (!CGAL::is_closed(sm)) {
    out.changes.push_back("not simplified for contact: the collapse opened the surface");
    return out;
  }
  namespace PMP = CGAL::Polygon_mesh_processing;
  // Points sampled on both surfaces (a grid of 1 per 0.25 mm² of each face, as CGAL's
  // grid sampling), each measured against the other surface.
  out.hausdorff_m = PMP::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
      original, sm, PMP::parameters::number_of_points_per_area_unit(4.0e6),
      PMP::parameters::number_of_points_per_area_unit(4.0e6));
  out.mesh = FromSurface(sm);
  out.simplified = true;
  out.triangles_after = static_cast<int>(out.mesh.triangles.size());
  char err[64];
  std::snprintf(err, sizeof err, "%.1f um", 1e6 * out.hausdorff_m);
  out.changes.push_back("simplified for contact speed: " + std::to_string(out.triangles_before) +
                        " -> " + std::to_string(out.triangles_after) +
                        " triangles by edge collapse (CGAL, Lindstrom-Turk), geometric error " +
                        err + " (symmetric Hausdorff distance); mass properties from the original");
  return out;
}

}  // namespace vsg::datasets
