#pragma once
// Writes a mesh the test built to an OFF file, for the tests that load it back through the
// user's path (datasets::LoadObject).

#include <filesystem>
#include <fstream>

#include "model/mesh.h"

namespace vsg::planner::test {

inline void WriteMeshOff(const std::filesystem::path& path, const model::TriangleMesh& m) {
  std::ofstream o(path);
  o.precision(17);
  o << "OFF\n" << m.vertices.size() << " " << m.triangles.size() << " 0\n";
  for (const auto& v : m.vertices) o << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

}  // namespace vsg::planner::test
