#include "datasets/mesh_io.h"

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "model/format.h"
#include "model/mesh_topology.h"

namespace vsg::datasets {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Soup = std::vector<std::vector<std::size_t>>;
using model::TriangleMesh;
using model::internal::DisjointSets;
using model::internal::EdgeKey;
using model::internal::EdgeRange;
using model::internal::EdgeUse;
using model::internal::SortedEdgeUses;

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw std::invalid_argument("mesh '" + path.string() + "': " + what);
}

std::string Plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// ---------------------------------------------------------------------------------------------
// Pre-checks that give precise messages where CGAL's readers only say "false".

std::string ReadPrefix(const std::filesystem::path& path, std::size_t n) {
  std::ifstream is(path, std::ios::binary);
  if (!is) Fail(path, "cannot open the file for reading");
  std::string bytes(n, '\0');
  is.read(bytes.data(), static_cast<std::streamsize>(n));
  bytes.resize(static_cast<std::size_t>(is.gcount()));
  return bytes;
}

bool AllWhitespace(const std::string& bytes) {
  return std::all_of(bytes.begin(), bytes.end(),
                     [](unsigned char c) { return std::isspace(c) != 0; });
}

int PlyTypeSize(const std::string& type) {
  static const std::map<std::string, int> kSizes{
      {"char", 1},   {"int8", 1},    {"uchar", 1},  {"uint8", 1},  {"short", 2}, {"int16", 2},
      {"ushort", 2}, {"uint16", 2},  {"int", 4},    {"int32", 4},  {"uint", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kSizes.find(type);
  return it == kSizes.end() ? -1 : it->second;
}

// Parses a PLY header; for binary files checks that the body can hold the declared elements
// (faces counted as triangles, the least a triangle mesh needs).
void CheckPlyHeader(const std::filesystem::path& path, std::uintmax_t file_size) {
  const std::string head = ReadPrefix(path, 1 << 16);
  std::istringstream lines(head);
  std::string line;
  std::getline(lines, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "ply") Fail(path, "not a PLY file (the first line must be 'ply')");
  std::string format;
  std::getline(lines, line);
  {
    std::istringstream words(line);
    std::string keyword, version;
    words >> keyword >> format >> version;
    if (keyword != "format" || version.empty()) {
      Fail(path,
           "malformed PLY header: the second line must be 'format <ascii|binary_little_endian"
           "|binary_big_endian> 1.0'");
    }
  }
  struct Element {
    std::string name;
    double count{0};
    double min_bytes{0};  // binary
    double min_chars{0};  // ASCII: a digit and a separator per number
    bool known{true};
  };
  std::vector<Element> elements;
  bool ended = false;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "element") {
      Element e;
      words >> e.name >> e.count;
      if (!words || e.count < 0 || e.count != std::floor(e.count)) {
        Fail(path, "malformed PLY header line '" + line + "'");
      }
      elements.push_back(e);
    } else if (keyword == "property") {
      // (CGAL's reader dereferences the last element here: it must exist.)
      if (elements.empty()) {
        Fail(path, "malformed PLY header: a 'property' line before any 'element' line");
      }
      Element& e = elements.back();
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type, name;
        words >> count_type >> item_type >> name;
        const int cs = PlyTypeSize(count_type);
        const int is = PlyTypeSize(item_type);
        if (cs < 0 || is < 0) {
          e.known = false;
          continue;
        }
        const bool corners =
            e.name == "face" && (name == "vertex_indices" || name == "vertex_index");
        e.min_bytes += cs + (corners ? 3 * is : 0);
        e.min_chars += 2 + (corners ? 6 : 0);
      } else {
        const int size = PlyTypeSize(type);
        if (size < 0) e.known = false;
        e.min_bytes += size;
        e.min_chars += 2;
      }
    } else if (keyword == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) Fail(path, "malformed PLY header: no 'end_header' line");
  const bool binary = format == "binary_little_endian" || format == "binary_big_endian";
  if (!binary && format != "ascii") Fail(path, "unknown PLY format '" + format + "'");
  const std::streamoff header_bytes = lines.tellg();
  if (header_bytes < 0) return;
  double needed = 0.0;
  for (const Element& e : elements) {
    if (!e.known) return;
    needed += e.count * (binary ? e.min_bytes : e.min_chars);
  }
  const double body = static_cast<double>(file_size) - static_cast<double>(header_bytes);
  if (body < needed) {
    std::string declared;
    for (const Element& e : elements) {
      if (!declared.empty()) declared += ", ";
      declared += "'element " + e.name + " " + model::FormatG(e.count, 4) + "'";
    }
    Fail(path, std::string("truncated ") + (binary ? "binary" : "ASCII") +
                   " PLY: the header declares " + declared + ", which need at least " +
                   model::FormatG(needed, 4) + " bytes after the header, but the file has only " +
                   model::FormatG(body, 4));
  }
}

// Checks an ASCII OFF file's declared counts against its lines before CGAL sizes its arrays
// from them: the header's vertex and face counts must fit in the lines that follow, and each
// face line must list as many indices as it declares. Binary OFF and unusual layouts are left
// to CGAL.
void CheckOff(const std::filesystem::path& path, std::uintmax_t file_size) {
  constexpr std::uintmax_t kMaxChecked = 256u << 20;
  if (file_size > kMaxChecked) return;
  const std::string text = ReadPrefix(path, static_cast<std::size_t>(file_size));
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    if (!tokens.empty()) lines.push_back(std::move(tokens));
  }
  if (lines.empty()) return;
  // The optional keyword ([ST][C][N][4][n]OFF [BINARY]) and the counts, possibly on one line.
  std::vector<std::string> header = lines[0];
  std::size_t next = 1;
  std::size_t skip = 0;
  const std::string& key = header[0];
  if (key.size() >= 3 && key.compare(key.size() - 3, 3, "OFF") == 0) {
    if (std::find(header.begin(), header.end(), "BINARY") != header.end()) return;
    skip = 1 + (key.find('n') != std::string::npos ? 1 : 0);  // nOFF: a dimension follows
  }
  std::vector<std::string> counts(
      header.begin() + static_cast<std::ptrdiff_t>(std::min(skip, header.size())), header.end());
  while (counts.size() < 2 && next < lines.size()) {
    counts.insert(counts.end(), lines[next].begin(), lines[next].end());
    ++next;
  }
  if (counts.size() < 2) return;
  auto to_count = [](const std::string& w, unsigned long long* out) {
    if (w.empty() || w.find_first_not_of("0123456789") != std::string::npos || w.size() > 12) {
      return false;
    }
    *out = std::stoull(w);
    return true;
  };
  unsigned long long nv = 0, nf = 0;
  if (!to_count(counts[0], &nv) || !to_count(counts[1], &nf)) return;
  const std::size_t available = lines.size() - next;
  if (nv + nf > available) {
    Fail(path, "the OFF header declares " + Plural(nv, "vertex", "vertices") + " and " +
                   Plural(nf, "face", "faces") + ", but only " +
                   Plural(available, "line follows", "lines follow"));
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& tokens = lines[next + nv + f];
    unsigned long long k = 0;
    if (!to_count(tokens[0], &k) || k + 1 > tokens.size()) {
      Fail(path, "OFF face " + std::to_string(f) + " declares '" + tokens[0] +
                     "' corners but its line lists " + std::to_string(tokens.size() - 1) +
                     " numbers");
    }
  }
}

// Returns true for a binary STL; throws when a binary STL's size contradicts its count.
bool CheckStl(const std::filesystem::path& path, std::uintmax_t file_size) {
  const std::string head = ReadPrefix(path, 84);
  const std::size_t start = head.find_first_not_of(" \t\r\n");
  const bool says_solid = start != std::string::npos && head.compare(start, 5, "solid") == 0;
  if (head.size() == 84) {
    std::uint32_t count = 0;
    for (int i = 3; i >= 0; --i) {
      count = (count << 8) | static_cast<unsigned char>(head[80 + static_cast<std::size_t>(i)]);
    }
    const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(count);
    if (expected == file_size) return true;
    if (!says_solid) {
      Fail(path, "binary STL header declares " + Plural(count, "triangle", "triangles") + " (" +
                     std::to_string(expected) + " bytes) but the file has " +
                     std::to_string(file_size) + " bytes");
    }
    return false;
  }
  if (!says_solid) {
    Fail(path, "truncated binary STL: " + std::to_string(file_size) +
                   " bytes, the header and triangle count alone need 84");
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Polygons to triangles.

double Orient2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Ear clipping in the polygon's Newell plane. Returns false if no ear can be found.
bool Triangulate(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& polygon,
                 std::vector<std::array<int, 3>>* out) {
  const std::size_t n = polygon.size();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = vertices[static_cast<std::size_t>(polygon[i])];
    const Eigen::Vector3d& q = vertices[static_cast<std::size_t>(polygon[(i + 1) % n])];
    normal += p.cross(q);
  }
  if (!normal.allFinite() || normal.norm() == 0.0) return false;
  normal.normalize();
  const Eigen::Vector3d e1 = normal.unitOrthogonal();
  const Eigen::Vector3d e2 = normal.cross(e1);
  std::vector<Eigen::Vector2d> p2(n);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = vertices[static_cast<std::size_t>(polygon[i])];
    p2[i] = {p.dot(e1), p.dot(e2)};
    scale = std::max(scale, (p2[i] - p2[0]).squaredNorm());
  }
  const double eps = 1e-14 * scale;
  std::vector<std::size_t> ring(n);
  std::iota(ring.begin(), ring.end(), 0);
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::size_t a = ring[(k + ring.size() - 1) % ring.size()];
      const std::size_t b = ring[k];
      const std::size_t c = ring[(k + 1) % ring.size()];
      if (Orient2(p2[a], p2[b], p2[c]) <= eps) continue;
      bool empty = true;
      for (std::size_t m : ring) {
        if (m == a || m == b || m == c) continue;
        if (p2[m] == p2[a] || p2[m] == p2[b] || p2[m] == p2[c]) continue;
        if (Orient2(p2[a], p2[b], p2[m]) >= 0 && Orient2(p2[b], p2[c], p2[m]) >= 0 &&
            Orient2(p2[c], p2[a], p2[m]) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out->push_back({polygon[a], polygon[b], polygon[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
      break;
    }
    if (!clipped) return false;
  }
  out->push_back({polygon[ring[0]], polygon[ring[1]], polygon[ring[2]]});
  return true;
}

// `index_base` is how the format numbers vertices in messages (OBJ counts from 1).
TriangleMesh SoupToMesh(const std::filesystem::path& path, const std::vector<Point>& points,
                        const Soup& polygons, int index_base, std::vector<std::string>* notes) {
  if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    Fail(path, "too many vertices (" + std::to_string(points.size()) + ")");
  }
  TriangleMesh mesh;
  mesh.vertices.reserve(points.size());
  for (const Point& p : points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  mesh.triangles.reserve(polygons.size());
  std::size_t quads = 0;
  std::size_t larger = 0;
  std::vector<int> polygon;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& face = polygons[f];
    if (face.size() < 3) {
      Fail(path, "face " + std::to_string(f + static_cast<std::size_t>(index_base)) + " has " +
                     Plural(face.size(), "corner", "corners") + "; a face needs at least 3");
    }
    polygon.clear();
    for (std::size_t v : face) {
      if (v >= points.size()) {
        Fail(path, "face " + std::to_string(f + static_cast<std::size_t>(index_base)) +
                       " refers to vertex " +
                       std::to_string(v + static_cast<std::size_t>(index_base)) +
                       ", but the file has " + Plural(points.size(), "vertex", "vertices") +
                       " (numbered from " + std::to_string(index_base) + ")");
      }
      polygon.push_back(static_cast<int>(v));
    }
    if (polygon.size() == 3) {
      mesh.triangles.push_back({polygon[0], polygon[1], polygon[2]});
      continue;
    }
    if (!Triangulate(mesh.vertices, polygon, &mesh.triangles)) {
      Fail(path, "face " + std::to_string(f + static_cast<std::size_t>(index_base)) +
                     " (a polygon with " + std::to_string(polygon.size()) +
                     " corners) cannot be triangulated: it is degenerate or self-intersecting");
    }
    (polygon.size() == 4 ? quads : larger) += 1;
  }
  if (notes != nullptr && quads + larger > 0) {
    std::string what;
    if (quads > 0) what = Plural(quads, "quadrilateral", "quadrilaterals");
    if (larger > 0) {
      what += (what.empty() ? "" : " and ") + Plural(larger, "polygon with more than 4 corners",
                                                     "polygons with more than 4 corners");
    }
    notes->push_back("triangulated " + what + " (ear clipping) into " +
                     Plural(mesh.triangles.size(), "triangle", "triangles") + " in all");
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Repair helpers (plain C++).

bool Repeats(const std::array<int, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

const Eigen::Vector3d& At(const TriangleMesh& m, int v) {
  return m.vertices[static_cast<std::size_t>(v)];
}

// Replaces every vertex by its set's representative and drops triangles that collapse.
std::size_t ApplyMerge(TriangleMesh* mesh, DisjointSets* sets) {
  for (auto& t : mesh->triangles) {
    for (int& v : t) v = sets->Find(v);
  }
  const std::size_t before = mesh->triangles.size();
  std::erase_if(mesh->triangles, Repeats);
  return before - mesh->triangles.size();
}

std::string WeldBoundary(TriangleMesh* mesh, double tol) {
  const std::vector<EdgeUse> uses = SortedEdgeUses(*mesh);
  std::vector<char> on_boundary(mesh->vertices.size(), 0);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 1) {
      on_boundary[uses[i].key >> 32] = 1;
      on_boundary[uses[i].key & 0xffffffffu] = 1;
    }
    i = j;
  }
  struct CellHash {
    std::size_t operator()(const std::array<long long, 3>& c) const {
      return static_cast<std::size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
    }
  };
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
  auto cell = [tol](const Eigen::Vector3d& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / tol)),
                                    static_cast<long long>(std::floor(p.y() / tol)),
                                    static_cast<long long>(std::floor(p.z() / tol))};
  };
  DisjointSets sets(mesh->vertices.size());
  for (std::size_t v = 0; v < mesh->vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh->vertices[v];
    if (!on_boundary[v] || !p.allFinite()) continue;
    const auto c = cell(p);
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int w : it->second) {
            if ((At(*mesh, w) - p).norm() <= tol) sets.Union(static_cast<int>(v), w);
          }
        }
      }
    }
    grid[c].push_back(static_cast<int>(v));
  }
  std::size_t merged = 0;
  std::vector<char> is_target(mesh->vertices.size(), 0);
  for (std::size_t v = 0; v < mesh->vertices.size(); ++v) {
    const int r = sets.Find(static_cast<int>(v));
    if (r != static_cast<int>(v)) {
      ++merged;
      is_target[static_cast<std::size_t>(r)] = 1;
    }
  }
  if (merged == 0) return {};
  const std::size_t targets =
      static_cast<std::size_t>(std::count(is_target.begin(), is_target.end(), 1));
  const std::size_t collapsed = ApplyMerge(mesh, &sets);
  std::string msg = "welded " + std::to_string(merged + targets) +
                    " near-coincident boundary vertices into " + std::to_string(targets) +
                    " (tolerance " + model::FormatG(tol, 4) + " m)";
  if (collapsed > 0) {
    msg += ", which collapsed " + Plural(collapsed, "triangle", "triangles");
  }
  return msg;
}

// Vertices adjacent to each vertex and triangles around it (compressed rows).
struct Incidence {
  std::vector<std::size_t> tri_start;
  std::vector<int> tris;
  std::vector<std::vector<int>> neighbours;
};

Incidence BuildIncidence(const TriangleMesh& mesh, const std::vector<EdgeUse>& uses) {
  Incidence inc;
  const std::size_t nv = mesh.vertices.size();
  inc.tri_start.assign(nv + 1, 0);
  for (const auto& t : mesh.triangles) {
    for (int v : t) ++inc.tri_start[static_cast<std::size_t>(v) + 1];
  }
  std::partial_sum(inc.tri_start.begin(), inc.tri_start.end(), inc.tri_start.begin());
  inc.tris.resize(inc.tri_start.back());
  std::vector<std::size_t> fill(inc.tri_start.begin(), inc.tri_start.end() - 1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int v : mesh.triangles[t])
      inc.tris[fill[static_cast<std::size_t>(v)]++] = static_cast<int>(t);
  }
  inc.neighbours.resize(nv);
  for (std::size_t i = 0; i < uses.size(); ++i) {
    if (i > 0 && uses[i].key == uses[i - 1].key) continue;
    const int u = static_cast<int>(uses[i].key >> 32);
    const int v = static_cast<int>(uses[i].key & 0xffffffffu);
    inc.neighbours[static_cast<std::size_t>(u)].push_back(v);
    inc.neighbours[static_cast<std::size_t>(v)].push_back(u);
  }
  for (auto& n : inc.neighbours) std::sort(n.begin(), n.end());
  return inc;
}

// The link condition: collapsing edge a–b keeps the surface manifold only if the vertices
// adjacent to both are exactly the apexes of the triangles on a–b.
bool CanCollapse(const TriangleMesh& mesh, const std::vector<EdgeUse>& uses, const Incidence& inc,
                 int a, int b) {
  const auto [lo, hi] = EdgeRange(uses, EdgeKey(a, b));
  std::vector<int> apexes;
  for (std::size_t i = lo; i < hi; ++i) {
    for (int v : mesh.triangles[static_cast<std::size_t>(uses[i].triangle)]) {
      if (v != a && v != b) apexes.push_back(v);
    }
  }
  std::sort(apexes.begin(), apexes.end());
  std::vector<int> common;
  const auto& na = inc.neighbours[static_cast<std::size_t>(a)];
  const auto& nb = inc.neighbours[static_cast<std::size_t>(b)];
  std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
  return hi - lo == 2 && common == apexes;
}

// One pass over the degenerate triangles; each change keeps the surface manifold, and triangles
// near a change wait for the next pass. Returns false when nothing changed.
bool FixDegenerate(TriangleMesh* mesh, std::size_t* collapsed_edges, std::size_t* needles,
                   std::size_t* dropped) {
  auto& tris = mesh->triangles;
  const std::vector<EdgeUse> uses = SortedEdgeUses(*mesh);
  const Incidence inc = BuildIncidence(*mesh, uses);
  std::vector<char> touched(tris.size(), 0);
  std::vector<char> remove(tris.size(), 0);
  std::vector<std::array<int, 3>> added;
  DisjointSets sets(mesh->vertices.size());
  bool collapsed_any = false;
  bool changed = false;
  auto around_free = [&](int v) {
    for (std::size_t i = inc.tri_start[static_cast<std::size_t>(v)];
         i < inc.tri_start[static_cast<std::size_t>(v) + 1]; ++i) {
      if (touched[static_cast<std::size_t>(inc.tris[i])]) return false;
    }
    return true;
  };
  auto touch_around = [&](int v) {
    for (std::size_t i = inc.tri_start[static_cast<std::size_t>(v)];
         i < inc.tri_start[static_cast<std::size_t>(v) + 1]; ++i) {
      touched[static_cast<std::size_t>(inc.tris[i])] = 1;
    }
  };
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto tri = tris[t];
    const Eigen::Vector3d& a = At(*mesh, tri[0]);
    const Eigen::Vector3d& b = At(*mesh, tri[1]);
    const Eigen::Vector3d& c = At(*mesh, tri[2]);
    if (touched[t] || !a.allFinite() || !b.allFinite() || !c.allFinite() ||
        !model::IsDegenerateTriangle(a, b, c)) {
      continue;
    }
    std::array<double, 3> len{};  // len[k]: edge tri[k] → tri[k+1]
    for (std::size_t k = 0; k < 3; ++k) {
      len[k] = (At(*mesh, tri[(k + 1) % 3]) - At(*mesh, tri[k])).norm();
    }
    const std::size_t longest =
        static_cast<std::size_t>(std::max_element(len.begin(), len.end()) - len.begin());
    const std::size_t shortest =
        static_cast<std::size_t>(std::min_element(len.begin(), len.end()) - len.begin());
    if (len[shortest] <= 1e-6 * len[longest]) {
      // A zero-length edge: merge its ends (the triangles on it vanish).
      const int u = tri[shortest];
      const int v = tri[(shortest + 1) % 3];
      if (!around_free(u) || !around_free(v) || !CanCollapse(*mesh, uses, inc, u, v)) continue;
      touch_around(u);
      touch_around(v);
      sets.Union(u, v);
      collapsed_any = true;
      changed = true;
      ++*collapsed_edges;
      continue;
    }
    // A needle: its apex p lies on the long edge u–v. Split the neighbour across u–v at p.
    const int u = tri[longest];
    const int v = tri[(longest + 1) % 3];
    const int p = tri[(longest + 2) % 3];
    const auto [lo, hi] = EdgeRange(uses, EdgeKey(u, v));
    if (hi - lo != 2) {
      if (hi - lo == 1) {  // on a boundary: dropping it only widens the hole
        touched[t] = 1;
        remove[t] = 1;
        changed = true;
        ++*dropped;
      }
      continue;
    }
    const int other =
        uses[lo].triangle == static_cast<int>(t) ? uses[lo + 1].triangle : uses[lo].triangle;
    if (touched[static_cast<std::size_t>(other)]) continue;
    auto n = tris[static_cast<std::size_t>(other)];
    while (!((n[0] == u || n[0] == v) && (n[1] == u || n[1] == v))) {
      std::rotate(n.begin(), n.begin() + 1, n.end());
    }
    const auto& np = inc.neighbours[static_cast<std::size_t>(p)];
    if (n[2] == p || std::binary_search(np.begin(), np.end(), n[2])) continue;  // p–w exists
    touched[t] = 1;
    touched[static_cast<std::size_t>(other)] = 1;
    remove[t] = 1;
    remove[static_cast<std::size_t>(other)] = 1;
    added.push_back({n[0], p, n[2]});
    added.push_back({p, n[1], n[2]});
    changed = true;
    ++*needles;
  }
  if (!changed) return false;
  std::vector<std::array<int, 3>> kept;
  kept.reserve(tris.size() + added.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (!remove[t]) kept.push_back(tris[t]);
  }
  kept.insert(kept.end(), added.begin(), added.end());
  tris = std::move(kept);
  if (collapsed_any) ApplyMerge(mesh, &sets);
  return true;
}

// Orients each shell consistently, then outward (cavities inward). Appends messages.
void Orient(TriangleMesh* mesh, std::vector<std::string>* changes) {
  auto& tris = mesh->triangles;
  const std::size_t nt = tris.size();
  const std::vector<EdgeUse> uses = SortedEdgeUses(*mesh);
  // Neighbours across manifold edges, with whether the two traverse the edge the same way.
  std::vector<std::vector<std::pair<int, bool>>> next(nt);
  std::vector<char> closed_edge_ok(nt, 1);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 2) {
      const bool same = uses[i].forward == uses[i + 1].forward;
      next[static_cast<std::size_t>(uses[i].triangle)].push_back({uses[i + 1].triangle, same});
      next[static_cast<std::size_t>(uses[i + 1].triangle)].push_back({uses[i].triangle, same});
    } else {
      for (std::size_t k = i; k < j; ++k)
        closed_edge_ok[static_cast<std::size_t>(uses[k].triangle)] = 0;
    }
    i = j;
  }
  std::vector<int> shell(nt, -1);
  std::vector<char> flip(nt, 0);
  std::vector<std::vector<int>> members;
  std::vector<char> shell_closed;
  std::vector<char> orientable;
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (shell[seed] >= 0) continue;
    const int id = static_cast<int>(members.size());
    members.emplace_back();
    shell_closed.push_back(1);
    orientable.push_back(1);
    std::vector<int> queue{static_cast<int>(seed)};
    shell[seed] = id;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int t = queue[q];
      members.back().push_back(t);
      if (!closed_edge_ok[static_cast<std::size_t>(t)] ||
          next[static_cast<std::size_t>(t)].size() != 3) {
        shell_closed.back() = 0;
      }
      for (const auto& [n, same] : next[static_cast<std::size_t>(t)]) {
        const char want = static_cast<char>(flip[static_cast<std::size_t>(t)] ^ (same ? 1 : 0));
        if (shell[static_cast<std::size_t>(n)] < 0) {
          shell[static_cast<std::size_t>(n)] = id;
          flip[static_cast<std::size_t>(n)] = want;
          queue.push_back(n);
        } else if (flip[static_cast<std::size_t>(n)] != want) {
          orientable.back() = 0;
        }
      }
    }
    std::size_t flipped = 0;
    for (int t : members.back()) flipped += flip[static_cast<std::size_t>(t)] ? 1 : 0;
    if (!orientable.back()) {
      // Non-orientable (Möbius-like): leave it as it was for ValidateMesh() to report.
      for (int t : members.back()) flip[static_cast<std::size_t>(t)] = 0;
    } else if (2 * flipped > members.back().size()) {
      // Keep the majority orientation; the outward pass below decides the final one.
      for (int t : members.back()) flip[static_cast<std::size_t>(t)] ^= 1;
    }
  }
  std::size_t flipped = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (flip[t]) {
      std::swap(tris[t][1], tris[t][2]);
      ++flipped;
    }
  }
  if (flipped > 0) {
    changes->push_back("flipped " + Plural(flipped, "triangle", "triangles") +
                       " to agree with their neighbours");
  }

  // Outward: a closed shell inside an odd number of other closed shells is a cavity.
  const std::size_t ns = members.size();
  std::vector<double> volume(ns, 0.0);
  std::vector<Eigen::Vector3d> lo(
      ns, Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));
  std::vector<Eigen::Vector3d> hi(ns, -lo[0]);
  for (std::size_t s = 0; s < ns; ++s) {
    const Eigen::Vector3d ref = At(*mesh, tris[static_cast<std::size_t>(members[s][0])][0]);
    for (int t : members[s]) {
      const auto& tri = tris[static_cast<std::size_t>(t)];
      const Eigen::Vector3d a = At(*mesh, tri[0]) - ref;
      const Eigen::Vector3d b = At(*mesh, tri[1]) - ref;
      const Eigen::Vector3d c = At(*mesh, tri[2]) - ref;
      volume[s] += a.dot(b.cross(c)) / 6.0;
      for (int v : tri) {
        lo[s] = lo[s].cwiseMin(At(*mesh, v));
        hi[s] = hi[s].cwiseMax(At(*mesh, v));
      }
    }
  }
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5377, 0.3134, 0.7826).normalized();
  std::size_t reversed_shells = 0;
  std::size_t reversed_triangles = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    if (!shell_closed[s] || !orientable[s] || !std::isfinite(volume[s]) || volume[s] == 0.0) {
      continue;
    }
    const auto& t0 = tris[static_cast<std::size_t>(members[s][0])];
    const Eigen::Vector3d q = (At(*mesh, t0[0]) + At(*mesh, t0[1]) + At(*mesh, t0[2])) / 3.0;
    int depth = 0;
    for (std::size_t o = 0; o < ns; ++o) {
      if (o == s || !shell_closed[o] || !orientable[o]) continue;
      if ((q.array() < lo[o].array()).any() || (q.array() > hi[o].array()).any()) continue;
      int hits = 0;
      for (int t : members[o]) {
        const auto& tri = tris[static_cast<std::size_t>(t)];
        hits += model::internal::RayCrossesTriangle(q, dir, At(*mesh, tri[0]), At(*mesh, tri[1]),
                                                    At(*mesh, tri[2]))
                    ? 1
                    : 0;
      }
      depth += hits % 2;
    }
    const bool want_positive = depth % 2 == 0;
    if ((volume[s] > 0.0) != want_positive) {
      for (int t : members[s])
        std::swap(tris[static_cast<std::size_t>(t)][1], tris[static_cast<std::size_t>(t)][2]);
      ++reversed_shells;
      reversed_triangles += members[s].size();
    }
  }
  if (reversed_shells > 0) {
    changes->push_back("reversed " + Plural(reversed_shells, "shell", "shells") + " (" +
                       Plural(reversed_triangles, "triangle", "triangles") +
                       ") so that outer surfaces face outward and cavities inward");
  }
}

}  // namespace

std::string_view ToString(MeshFormat format) { return kMeshFormatNames.Name(format); }

MeshFormat MeshFormatFromPath(const std::filesystem::path& path) {
  const std::string ext = LowerExtension(path);
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  if (ext == ".off") return MeshFormat::kOff;
  Fail(path,
       (ext.empty() ? std::string("no file extension") : "unsupported extension '" + ext + "'") +
           " (supported: .obj, .ply, .stl, .off)");
}

TriangleMesh ReadMesh(const std::filesystem::path& path, std::vector<std::string>* notes) {
  const MeshFormat format = MeshFormatFromPath(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) Fail(path, "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) Fail(path, "cannot read the file size (" + ec.message() + ")");
  if (size == 0 || (size < 4096 && AllWhitespace(ReadPrefix(path, 4096)))) {
    Fail(path, "the file is empty");
  }
  std::ifstream is(path, std::ios::binary);
  if (!is) Fail(path, "cannot open the file for reading");

  std::vector<Point> points;
  Soup polygons;
  const auto quiet = CGAL::parameters::verbose(false);
  std::string rejected;
  bool binary_stl = false;
  switch (format) {
    case MeshFormat::kObj:
      rejected =
          "not a valid OBJ file: CGAL's reader rejected it (an unrecognised or malformed "
          "line, a bad face index, or no vertices or faces)";
      break;
    case MeshFormat::kOff:
      CheckOff(path, size);
      rejected =
          "not a valid OFF file: CGAL's reader rejected it (a bad header, too few vertex "
          "or face lines for the declared counts, or a bad face index)";
      break;
    case MeshFormat::kPly:
      CheckPlyHeader(path, size);
      rejected =
          "not a valid PLY file: CGAL's reader rejected it (truncated or malformed data, "
          "or no vertex x, y, z properties)";
      break;
    case MeshFormat::kStl:
      binary_stl = CheckStl(path, size);
      rejected = binary_stl
                     ? "not a valid binary STL file: CGAL's reader rejected it"
                     : "not a valid ASCII STL file: CGAL's reader rejected it (a facet without "
                       "exactly three vertices, a malformed number, or no 'endsolid')";
      break;
  }
  bool ok = false;
  try {
    switch (format) {
      case MeshFormat::kObj:
        ok = CGAL::IO::read_OBJ(is, points, polygons, quiet);
        break;
      case MeshFormat::kOff:
        ok = CGAL::IO::read_OFF(is, points, polygons, quiet);
        break;
      case MeshFormat::kPly:
        CGAL::IO::set_mode(is, CGAL::IO::BINARY);
        ok = CGAL::IO::read_PLY(is, points, polygons, quiet);
        break;
      case MeshFormat::kStl:
        CGAL::IO::set_mode(is, CGAL::IO::BINARY);
        ok = CGAL::IO::read_STL(is, points, polygons, quiet);
        break;
    }
  } catch (const std::exception& e) {  // e.g. std::bad_alloc for an absurd declared count
    Fail(path, rejected + ": " + e.what());
  }
  if (!ok) Fail(path, rejected);
  return SoupToMesh(path, points, polygons, format == MeshFormat::kObj ? 1 : 0, notes);
}

void WriteMesh(const std::filesystem::path& path, const TriangleMesh& mesh, MeshFormat format,
               bool binary) {
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    if (!p.allFinite()) {
      Fail(path, "cannot write vertex " + std::to_string(i) + ": it has a non-finite coordinate");
    }
    points.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<std::array<std::size_t, 3>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::array<std::size_t, 3> tri{};
    for (std::size_t k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (v < 0 || v >= nv) {
        Fail(path, "cannot write triangle " + std::to_string(t) + ": vertex index " +
                       std::to_string(v) + " is out of range [0, " + std::to_string(nv) + ")");
      }
      tri[k] = static_cast<std::size_t>(v);
    }
    triangles.push_back(tri);
  }
  const bool use_binary = binary && (format == MeshFormat::kPly || format == MeshFormat::kStl);
  std::ofstream os(path, use_binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!os) Fail(path, "cannot open the file for writing");
  CGAL::IO::set_mode(os, use_binary ? CGAL::IO::BINARY : CGAL::IO::ASCII);
  const auto precise = CGAL::parameters::stream_precision(17);
  bool ok = false;
  switch (format) {
    case MeshFormat::kObj:
      ok = CGAL::IO::write_OBJ(os, points, triangles, precise);
      break;
    case MeshFormat::kOff:
      ok = CGAL::IO::write_OFF(os, points, triangles, precise);
      break;
    case MeshFormat::kPly:
      ok = CGAL::IO::write_PLY(os, points, triangles, precise);
      break;
    case MeshFormat::kStl:
      ok = CGAL::IO::write_STL(os, points, triangles, precise);
      break;
  }
  os.close();
  if (!ok || !os) Fail(path, "writing failed (disk full or I/O error?)");
}

std::vector<std::string> RepairMesh(TriangleMesh* mesh) {
  if (mesh == nullptr) throw std::invalid_argument("RepairMesh: mesh is null");
  std::vector<std::string> changes;
  auto& tris = mesh->triangles;
  const int nv = static_cast<int>(mesh->vertices.size());

  // 1. Unusable triangles.
  const std::size_t before = tris.size();
  std::erase_if(tris, [nv](const std::array<int, 3>& t) {
    return Repeats(t) || std::any_of(t.begin(), t.end(), [nv](int v) { return v < 0 || v >= nv; });
  });
  if (tris.size() != before) {
    changes.push_back("dropped " + Plural(before - tris.size(), "triangle", "triangles") +
                      " with an out-of-range or repeated vertex index");
  }
  if (tris.empty()) return changes;

  // 2. Weld boundary vertices.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& t : tris) {
    for (int v : t) {
      if (!At(*mesh, v).allFinite()) continue;
      lo = lo.cwiseMin(At(*mesh, v));
      hi = hi.cwiseMax(At(*mesh, v));
    }
  }
  const double tol = (hi - lo).allFinite() ? 1e-6 * (hi - lo).norm() : 0.0;
  if (tol > 0.0) {
    const std::string weld = WeldBoundary(mesh, tol);
    if (!weld.empty()) changes.push_back(weld);
  }

  // 3. Degenerate triangles.
  std::size_t collapsed = 0, needles = 0, dropped = 0;
  for (int pass = 0; pass < 8; ++pass) {
    if (!FixDegenerate(mesh, &collapsed, &needles, &dropped)) break;
  }
  if (collapsed > 0) {
    changes.push_back("collapsed " + Plural(collapsed, "zero-length edge", "zero-length edges") +
                      " of degenerate triangles");
  }
  if (needles > 0) {
    changes.push_back("removed " + Plural(needles, "needle triangle", "needle triangles") +
                      " and split the neighbour of each at the needle's apex to keep the "
                      "surface closed");
  }
  if (dropped > 0) {
    changes.push_back("dropped " + Plural(dropped, "degenerate triangle", "degenerate triangles") +
                      " on the boundary");
  }

  // 4. Orientation.
  if (!tris.empty()) Orient(mesh, &changes);

  // 5. Unused vertices.
  std::vector<int> remap(mesh->vertices.size(), -1);
  for (const auto& t : tris) {
    for (int v : t) remap[static_cast<std::size_t>(v)] = 0;
  }
  std::vector<Eigen::Vector3d> kept;
  for (std::size_t v = 0; v < mesh->vertices.size(); ++v) {
    if (remap[v] < 0) continue;
    remap[v] = static_cast<int>(kept.size());
    kept.push_back(mesh->vertices[v]);
  }
  const std::size_t unused = mesh->vertices.size() - kept.size();
  if (unused > 0) {
    for (auto& t : tris) {
      for (int& v : t) v = remap[static_cast<std::size_t>(v)];
    }
    mesh->vertices = std::move(kept);
    changes.push_back("removed " + Plural(unused, "unused vertex", "unused vertices"));
  }
  return changes;
}

}  // namespace vsg::datasets
