// Mesh files: formats, round trips, malformed input, repair, and the YCB meshes.

#include "datasets/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "datasets/primitives.h"
#include "model/object.h"

namespace vsg::datasets {
namespace {

namespace fs = std::filesystem;
using model::MeshDefect;
using model::MeshReport;
using model::TriangleMesh;
using model::ValidateMesh;

fs::path Data(const std::string& name) { return fs::path(VSG_TEST_DATA_DIR) / name; }

// A fresh folder per test under the system temp dir.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("vsg_mesh_io_" + std::string(info->test_suite_name()) +
                                         "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

std::string ReadError(const fs::path& path) {
  try {
    ReadMesh(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

std::string Prefix(const fs::path& path) { return "mesh '" + path.string() + "': "; }

std::string FileBytes(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool IsText(const std::string& bytes) {
  return std::all_of(bytes.begin(), bytes.end(), [](unsigned char c) {
    return c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127);
  });
}

bool HasDefect(const std::vector<model::MeshIssue>& list, MeshDefect d) {
  return std::any_of(list.begin(), list.end(), [d](const auto& i) { return i.defect == d; });
}

const std::vector<Eigen::Vector3d> kCubeCorners{{-0.025, -0.025, -0.025}, {0.025, -0.025, -0.025},
                                                {0.025, 0.025, -0.025},   {-0.025, 0.025, -0.025},
                                                {-0.025, -0.025, 0.025},  {0.025, -0.025, 0.025},
                                                {0.025, 0.025, 0.025},    {-0.025, 0.025, 0.025}};

// ---------------------------------------------------------------------------------------------
// Formats.

TEST(MeshFormatTest, FromPathByExtensionIgnoringCase) {
  EXPECT_EQ(MeshFormatFromPath("a/b/mug.obj"), MeshFormat::kObj);
  EXPECT_EQ(MeshFormatFromPath("mug.PLY"), MeshFormat::kPly);
  EXPECT_EQ(MeshFormatFromPath("mug.Stl"), MeshFormat::kStl);
  EXPECT_EQ(MeshFormatFromPath("x.y.off"), MeshFormat::kOff);
  EXPECT_EQ(ToString(MeshFormat::kObj), "obj");
  EXPECT_EQ(ToString(MeshFormat::kPly), "ply");
  EXPECT_EQ(ToString(MeshFormat::kStl), "stl");
  EXPECT_EQ(ToString(MeshFormat::kOff), "off");
}

TEST(MeshFormatTest, UnsupportedExtensionListsTheSupportedOnes) {
  try {
    MeshFormatFromPath("scan.xyz");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "mesh 'scan.xyz': unsupported extension '.xyz' (supported: .obj, .ply, .stl, "
                 ".off)");
  }
  try {
    MeshFormatFromPath("README");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mesh 'README': no file extension (supported: .obj, .ply, .stl, .off)");
  }
  EXPECT_EQ(ReadError("mug.3mf"),
            "mesh 'mug.3mf': unsupported extension '.3mf' (supported: .obj, .ply, .stl, .off)");
}

// ---------------------------------------------------------------------------------------------
// Hand-written files.

TEST(ReadMeshTest, AsciiObjCube) {
  std::vector<std::string> notes;
  const TriangleMesh m = ReadMesh(Data("cube.obj"), &notes);
  EXPECT_TRUE(notes.empty());
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(m.vertices[i], kCubeCorners[i]) << i;
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 2, 1}));
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_NEAR(r.signed_volume_m3, 1.25e-4, 1e-18);
}

TEST(ReadMeshTest, QuadrilateralsAreTriangulatedAndReported) {
  std::vector<std::string> notes;
  const TriangleMesh m = ReadMesh(Data("cube_quads.obj"), &notes);
  EXPECT_EQ(notes, (std::vector<std::string>{
                       "triangulated 6 quadrilaterals (ear clipping) into 12 triangles in all"}));
  EXPECT_EQ(m.triangles.size(), 12u);
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.signed_volume_m3, 1.25e-4, 1e-18);
  EXPECT_NO_THROW(ReadMesh(Data("cube_quads.obj")));  // notes are optional
}

TEST(ReadMeshTest, NonConvexPolygonsAreEarClipped) {
  std::vector<std::string> notes;
  const TriangleMesh m = ReadMesh(Data("l_prism.obj"), &notes);
  EXPECT_EQ(notes, (std::vector<std::string>{
                       "triangulated 6 quadrilaterals and 2 polygons with more than 4 corners "
                       "(ear clipping) into 20 triangles in all"}));
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.signed_volume_m3, 0.0012 * 0.03, 1e-18);
  // Every cap triangle keeps the cap's orientation (a fan would put one over the notch,
  // clockwise); the signed volume alone would not notice.
  int caps = 0;
  for (const auto& t : m.triangles) {
    const auto& a = m.vertices[static_cast<std::size_t>(t[0])];
    const auto& b = m.vertices[static_cast<std::size_t>(t[1])];
    const auto& c = m.vertices[static_cast<std::size_t>(t[2])];
    if (a.z() != b.z() || b.z() != c.z()) continue;
    ++caps;
    const double nz = (b - a).cross(c - a).z();
    EXPECT_GT(a.z() > 0.01 ? nz : -nz, 0.0);
    const Eigen::Vector3d centroid = (a + b + c) / 3;
    EXPECT_FALSE(centroid.x() > 0.02 && centroid.y() > 0.02) << "triangle over the notch";
  }
  EXPECT_EQ(caps, 8);
}

TEST(ReadMeshTest, OpenOffIsReadAndReportedOpen) {
  const MeshReport r = ValidateMesh(ReadMesh(Data("open_box.off")));
  EXPECT_EQ(r.num_triangles, 10);
  EXPECT_EQ(r.boundary_edges, 4);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].message,
            "4 boundary edges: the surface must be closed (every edge shared by exactly two "
            "triangles)");
}

TEST(ReadMeshTest, NonManifoldObjIsReadAndReported) {
  const MeshReport r = ValidateMesh(ReadMesh(Data("non_manifold.obj")));
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_TRUE(HasDefect(r.issues, MeshDefect::kNonManifoldEdge));
}

TEST(ReadMeshTest, FlippedFaceIsReportedNotFixed) {
  const TriangleMesh m = ReadMesh(Data("flipped_face.obj"));
  EXPECT_EQ(ValidateMesh(m).inconsistent_edges, 3);
}

TEST(ReadMeshTest, AsciiStlCornersAreMergedExactly) {
  const TriangleMesh m = ReadMesh(Data("tetra_ascii.stl"));
  EXPECT_EQ(m.vertices.size(), 4u);  // 12 corners in the file
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.signed_volume_m3, std::pow(0.05, 3) / 6, 1e-18);
}

TEST(ReadMeshTest, AsciiPlyWithExtraProperties) {
  const TriangleMesh m = ReadMesh(Data("cube_ascii.ply"));
  ASSERT_EQ(m.vertices.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    // "property float": the values pass through single precision.
    EXPECT_LT((m.vertices[i] - kCubeCorners[i]).cwiseAbs().maxCoeff(), 0.025 * 0x1p-24) << i;
  }
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.signed_volume_m3, 1.25e-4, 1e-11);
}

// ---------------------------------------------------------------------------------------------
// Round trips.

struct RoundTripCase {
  MeshFormat format;
  bool binary;
  const char* name;
};

void PrintTo(const RoundTripCase& c, std::ostream* os) { *os << c.name; }

class RoundTripTest : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTripTest, PrimitiveSurvivesWriteAndRead) {
  const RoundTripCase c = GetParam();
  TempDir dir;
  TriangleMesh original = MakeCapsuleMesh(0.02, 0.03, 0.004);
  for (auto& v : original.vertices) v += Eigen::Vector3d(0.1, -0.05, 1.0 / 3.0);
  const fs::path path = dir / ("capsule." + std::string(ToString(c.format)));
  WriteMesh(path, original, c.format, c.binary);
  const std::string bytes = FileBytes(path);
  const std::size_t nt = original.triangles.size();
  switch (c.format) {
    case MeshFormat::kObj:  // ASCII whatever `binary` says
      EXPECT_TRUE(IsText(bytes));
      EXPECT_NE(bytes.find("\nv "), std::string::npos);
      break;
    case MeshFormat::kOff:
      EXPECT_TRUE(IsText(bytes));
      EXPECT_EQ(bytes.rfind("OFF", 0), 0u);
      break;
    case MeshFormat::kPly:
      EXPECT_NE(bytes.find(c.binary ? "format binary_little_endian 1.0" : "format ascii 1.0"),
                std::string::npos);
      break;
    case MeshFormat::kStl:
      if (c.binary) {
        EXPECT_EQ(bytes.size(), 84 + 50 * nt);
      } else {
        EXPECT_TRUE(IsText(bytes));
        EXPECT_EQ(bytes.rfind("solid", 0), 0u);
      }
      break;
  }

  const TriangleMesh read = ReadMesh(path);
  ASSERT_EQ(read.vertices.size(), original.vertices.size());
  ASSERT_EQ(read.triangles.size(), nt);
  const MeshReport r0 = ValidateMesh(original);
  const MeshReport r1 = ValidateMesh(read);
  EXPECT_TRUE(r1.ok());
  EXPECT_EQ(r1.num_edges, r0.num_edges);
  EXPECT_EQ(r1.shells, 1);
  const bool single_precision = c.format == MeshFormat::kStl && c.binary;
  if (c.format != MeshFormat::kStl) {
    // Same indexing; ASCII has 17 digits and binary PLY stores doubles: bit-exact.
    EXPECT_EQ(read.triangles, original.triangles);
    for (std::size_t i = 0; i < original.vertices.size(); ++i) {
      ASSERT_EQ(read.vertices[i], original.vertices[i]) << i;
    }
  } else {
    // STL re-indexes the corners in order of appearance; compare triangle by triangle.
    double worst = 0.0;
    for (std::size_t t = 0; t < nt; ++t) {
      for (std::size_t k = 0; k < 3; ++k) {
        const Eigen::Vector3d& p =
            original.vertices[static_cast<std::size_t>(original.triangles[t][k])];
        const Eigen::Vector3d& q = read.vertices[static_cast<std::size_t>(read.triangles[t][k])];
        for (int a = 0; a < 3; ++a) {
          const double allowed = single_precision ? std::abs(p[a]) * 0x1p-24 : 0.0;
          EXPECT_LE(std::abs(q[a] - p[a]), allowed);
          worst = std::max(worst, std::abs(q[a] - p[a]));
        }
      }
    }
    std::printf("[ round trip ] %s: largest coordinate change %.3g m\n", c.name, worst);
  }
  EXPECT_NEAR(r1.signed_volume_m3, r0.signed_volume_m3,
              (single_precision ? 1e-6 : 1e-14) * r0.signed_volume_m3);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTripTest,
                         ::testing::Values(RoundTripCase{MeshFormat::kObj, true, "obj"},
                                           RoundTripCase{MeshFormat::kOff, true, "off"},
                                           RoundTripCase{MeshFormat::kPly, false, "ply_ascii"},
                                           RoundTripCase{MeshFormat::kPly, true, "ply_binary"},
                                           RoundTripCase{MeshFormat::kStl, false, "stl_ascii"},
                                           RoundTripCase{MeshFormat::kStl, true, "stl_binary"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(WriteMeshTest, RejectsBadMeshesAndUnwritablePaths) {
  TempDir dir;
  TriangleMesh m = MakeBoxMesh({0.05, 0.05, 0.05}, 1.0);
  const fs::path nowhere = dir / "no/such/folder/box.ply";
  try {
    WriteMesh(nowhere, m, MeshFormat::kPly);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), Prefix(nowhere) + "cannot open the file for writing");
  }
  m.triangles[3][1] = 8;
  const fs::path p = dir / "box.stl";
  try {
    WriteMesh(p, m, MeshFormat::kStl);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              Prefix(p) + "cannot write triangle 3: vertex index 8 is out of range [0, 8)");
  }
  m.triangles[3][1] = 0;
  m.vertices[2].x() = NAN;
  try {
    WriteMesh(p, m, MeshFormat::kStl);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              Prefix(p) + "cannot write vertex 2: it has a non-finite coordinate");
  }
}

// ---------------------------------------------------------------------------------------------
// Malformed files: each throws, naming the file.

TEST(MalformedMeshTest, MissingFileAndFolder) {
  TempDir dir;
  const fs::path missing = dir / "nope.obj";
  EXPECT_EQ(ReadError(missing), Prefix(missing) + "no such file");
  const fs::path folder = dir / "folder.ply";
  fs::create_directories(folder);
  EXPECT_EQ(ReadError(folder), Prefix(folder) + "not a regular file");
}

TEST(MalformedMeshTest, EmptyFiles) {
  EXPECT_EQ(ReadError(Data("empty.stl")), Prefix(Data("empty.stl")) + "the file is empty");
  EXPECT_EQ(ReadError(Data("blank.obj")), Prefix(Data("blank.obj")) + "the file is empty");
}

TEST(MalformedMeshTest, GarbageObj) {
  EXPECT_EQ(ReadError(Data("garbage.obj")),
            Prefix(Data("garbage.obj")) +
                "not a valid OBJ file: CGAL's reader rejected it (an unrecognised or malformed "
                "line, a bad face index, or no vertices or faces)");
}

TEST(MalformedMeshTest, FaceIndexOutOfRange) {
  EXPECT_EQ(ReadError(Data("bad_index.obj")),
            Prefix(Data("bad_index.obj")) +
                "face 4 refers to vertex 5, but the file has 4 vertices (numbered from 1)");
}

TEST(MalformedMeshTest, OffWithMissingFaces) {
  EXPECT_EQ(ReadError(Data("short.off")),
            Prefix(Data("short.off")) +
                "the OFF header declares 4 vertices and 4 faces, but only 6 lines follow");
}

TEST(MalformedMeshTest, OffFaceWithTooFewIndices) {
  TempDir dir;
  const fs::path p = dir / "face.off";
  WriteBytes(p, "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n400000000 0 1\n");
  EXPECT_EQ(ReadError(p), Prefix(p) +
                              "OFF face 1 declares '400000000' corners but its line "
                              "lists 2 numbers");
  WriteBytes(p, "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 7\n");
  EXPECT_EQ(ReadError(p), Prefix(p) +
                              "not a valid OFF file: CGAL's reader rejected it (a bad header, too "
                              "few vertex or face lines for the declared counts, or a bad face "
                              "index)");
}

TEST(MalformedMeshTest, UnterminatedAsciiStl) {
  const std::string msg = ReadError(Data("unterminated.stl"));
  EXPECT_EQ(msg, Prefix(Data("unterminated.stl")) +
                     "not a valid ASCII STL file: CGAL's reader rejected it (a facet without "
                     "exactly three vertices, a malformed number, or no 'endsolid')");
}

TEST(MalformedMeshTest, TruncatedBinaryPly) {
  TempDir dir;
  const fs::path good = dir / "cube.ply";
  WriteMesh(good, ReadMesh(Data("cube.obj")), MeshFormat::kPly, true);
  const std::string bytes = FileBytes(good);
  const std::size_t header = bytes.find("end_header\n") + 11;
  // 8 vertices × 3 doubles + 12 faces × (1 + 3 × 4) bytes.
  ASSERT_EQ(bytes.size() - header, 8u * 24 + 12u * 13);
  const fs::path cut = dir / "cut.ply";
  WriteBytes(cut, bytes.substr(0, bytes.size() - 20));
  EXPECT_EQ(ReadError(cut), Prefix(cut) +
                                "truncated binary PLY: the header declares 'element vertex 8', "
                                "'element face 12', which need at least 348 bytes after the "
                                "header, but the file has only 328");
  const fs::path headless = dir / "headless.ply";
  WriteBytes(headless, bytes.substr(0, header - 15));
  EXPECT_EQ(ReadError(headless), Prefix(headless) + "malformed PLY header: no 'end_header' line");
  const fs::path not_ply = dir / "text.ply";
  WriteBytes(not_ply, "hello\nworld\n");
  EXPECT_EQ(ReadError(not_ply), Prefix(not_ply) + "not a PLY file (the first line must be 'ply')");
}

TEST(MalformedMeshTest, BinaryStlWithWrongTriangleCount) {
  TempDir dir;
  const fs::path good = dir / "cube.stl";
  WriteMesh(good, ReadMesh(Data("cube.obj")), MeshFormat::kStl, true);
  std::string bytes = FileBytes(good);
  ASSERT_EQ(bytes.size(), 84u + 50u * 12);
  ASSERT_NO_THROW(ReadMesh(good));
  for (const std::uint32_t count : {17u, 11u}) {
    for (int i = 0; i < 4; ++i)
      bytes[80 + static_cast<std::size_t>(i)] = static_cast<char>((count >> (8 * i)) & 0xff);
    const fs::path bad = dir / ("count" + std::to_string(count) + ".stl");
    WriteBytes(bad, bytes);
    EXPECT_EQ(ReadError(bad), Prefix(bad) + "binary STL header declares " + std::to_string(count) +
                                  " triangles (" + std::to_string(84 + 50 * count) +
                                  " bytes) but the file has 684 bytes");
  }
  const fs::path tiny = dir / "tiny.stl";
  WriteBytes(tiny, bytes.substr(0, 40));
  EXPECT_EQ(ReadError(tiny),
            Prefix(tiny) +
                "truncated binary STL: 40 bytes, the header and triangle count alone "
                "need 84");
}

TEST(MalformedMeshTest, BinaryStlWhoseHeaderSaysSolidIsStillBinary) {
  TempDir dir;
  const fs::path p = dir / "solid.stl";
  WriteMesh(p, ReadMesh(Data("cube.obj")), MeshFormat::kStl, true);
  std::string bytes = FileBytes(p);
  bytes.replace(0, 6, "solid ");  // what some CAD exporters write in binary headers
  WriteBytes(p, bytes);
  const TriangleMesh m = ReadMesh(p);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_TRUE(ValidateMesh(m).ok());
}

// Random corruptions of valid files of every format: ReadMesh either returns a mesh (which
// ValidateMesh and RepairMesh then handle) or throws std::invalid_argument naming the file.
TEST(MalformedMeshTest, RandomCorruptionsThrowInvalidArgumentOrParse) {
  TempDir dir;
  const TriangleMesh box = MakeBoxMesh({0.05, 0.04, 0.03}, 0.03);
  const std::vector<std::pair<MeshFormat, bool>> formats{
      {MeshFormat::kObj, false}, {MeshFormat::kOff, false}, {MeshFormat::kPly, false},
      {MeshFormat::kPly, true},  {MeshFormat::kStl, false}, {MeshFormat::kStl, true}};
  std::mt19937 rng(20240611);
  for (const auto& [format, binary] : formats) {
    const std::string ext(ToString(format));
    const fs::path base = dir / ("base." + ext);
    WriteMesh(base, box, format, binary);
    const std::string bytes = FileBytes(base);
    int parsed = 0, rejected = 0;
    for (int trial = 0; trial < 150; ++trial) {
      std::string b = bytes;
      auto pos = [&](std::size_t n) {
        return std::uniform_int_distribution<std::size_t>(0, n == 0 ? 0 : n - 1)(rng);
      };
      switch (trial % 4) {
        case 0:  // overwrite a few bytes
          for (int k = 0; k < 1 + trial % 3; ++k) {
            b[pos(b.size())] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
          }
          break;
        case 1:  // truncate
          b.resize(pos(b.size()));
          break;
        case 2: {  // insert digits or a sign
          const char* junk[] = {"9", "-1", "99999", "1e300", "nan", " ", "\n", "#"};
          b.insert(pos(b.size()), junk[trial % 8]);
          break;
        }
        default: {  // duplicate a slice
          const std::size_t from = pos(b.size());
          const std::size_t len = std::min<std::size_t>(b.size() - from, 1 + pos(40));
          b.insert(pos(b.size()), b.substr(from, len));
          break;
        }
      }
      const fs::path p = dir / ("fuzz." + ext);
      WriteBytes(p, b);
      try {
        TriangleMesh m = ReadMesh(p);
        ValidateMesh(m);
        RepairMesh(&m);
        ValidateMesh(m);
        ++parsed;
      } catch (const std::invalid_argument& e) {
        ++rejected;
        EXPECT_EQ(std::string(e.what()).rfind(Prefix(p), 0), 0u) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << ext << " trial " << trial << ": unexpected exception " << e.what();
      }
    }
    std::printf("[ fuzz ] %s%s: %d parsed, %d rejected\n", ext.c_str(), binary ? " binary" : "",
                parsed, rejected);
  }
}

// ---------------------------------------------------------------------------------------------
// Repair.

TEST(RepairMeshTest, NothingToDoOnAValidMesh) {
  TriangleMesh m = MakeCylinderMesh(0.02, 0.05);
  const TriangleMesh before = m;
  EXPECT_TRUE(RepairMesh(&m).empty());
  EXPECT_EQ(m.triangles, before.triangles);
  EXPECT_EQ(m.vertices, before.vertices);
  EXPECT_THROW(RepairMesh(nullptr), std::invalid_argument);
}

TEST(RepairMeshTest, WeldsATriangleSoup) {
  const TriangleMesh box = MakeBoxMesh({0.1, 0.06, 0.04}, 1.0);
  TriangleMesh soup;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-9, 1e-9);
  for (const auto& t : box.triangles) {
    std::array<int, 3> s{};
    for (std::size_t k = 0; k < 3; ++k) {
      s[k] = static_cast<int>(soup.vertices.size());
      soup.vertices.push_back(box.vertices[static_cast<std::size_t>(t[k])] +
                              Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
    }
    soup.triangles.push_back(s);
  }
  EXPECT_EQ(ValidateMesh(soup).boundary_edges, 36);
  const std::vector<std::string> changes = RepairMesh(&soup);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(
      changes[0].rfind("welded 36 near-coincident boundary vertices into 8 (tolerance 1.2", 0), 0u)
      << changes[0];
  EXPECT_EQ(changes[1], "removed 28 unused vertices");
  const MeshReport r = ValidateMesh(soup);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.num_vertices, 8);
  EXPECT_NEAR(r.signed_volume_m3, 0.1 * 0.06 * 0.04, 1e-12);
}

TEST(RepairMeshTest, FlipsAFaceAgainstItsNeighbours) {
  TriangleMesh m = ReadMesh(Data("flipped_face.obj"));
  EXPECT_EQ(RepairMesh(&m),
            (std::vector<std::string>{"flipped 1 triangle to agree with their neighbours"}));
  EXPECT_TRUE(ValidateMesh(m).ok());
  EXPECT_EQ(m.triangles, ReadMesh(Data("cube.obj")).triangles);
}

TEST(RepairMeshTest, TurnsAnInsideOutMeshOutward) {
  TriangleMesh m = ReadMesh(Data("cube.obj"));
  for (auto& t : m.triangles) std::swap(t[0], t[1]);
  EXPECT_EQ(RepairMesh(&m),
            (std::vector<std::string>{"reversed 1 shell (12 triangles) so that outer surfaces "
                                      "face outward and cavities inward"}));
  EXPECT_NEAR(ValidateMesh(m).signed_volume_m3, 1.25e-4, 1e-18);
}

TEST(RepairMeshTest, CavitiesFaceInward) {
  TriangleMesh outer = MakeBoxMesh({0.1, 0.1, 0.1}, 1.0);
  const TriangleMesh inner = MakeBoxMesh({0.04, 0.04, 0.04}, 1.0);  // outward: wrong for a hole
  const int offset = static_cast<int>(outer.vertices.size());
  TriangleMesh hollow = outer;
  hollow.vertices.insert(hollow.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (auto t : inner.triangles)
    hollow.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  EXPECT_EQ(RepairMesh(&hollow),
            (std::vector<std::string>{"reversed 1 shell (12 triangles) so that outer surfaces "
                                      "face outward and cavities inward"}));
  const MeshReport r = ValidateMesh(hollow);
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.signed_volume_m3, 1e-3 - 6.4e-5, 1e-16);
  // Inner shell reversed: its triangles now face the centre.
  const auto& t = hollow.triangles.back();
  const Eigen::Vector3d n = (hollow.vertices[static_cast<std::size_t>(t[1])] -
                             hollow.vertices[static_cast<std::size_t>(t[0])])
                                .cross(hollow.vertices[static_cast<std::size_t>(t[2])] -
                                       hollow.vertices[static_cast<std::size_t>(t[0])]);
  EXPECT_LT(n.dot(hollow.vertices[static_cast<std::size_t>(t[0])]), 0.0);
}

// Corner tetrahedron with edge 0-1 split at `m` on one side and the crack closed by the
// degenerate triangle (0, 1, m).
TriangleMesh TetrahedronWithSplitEdge(double where) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}, {0, 0, 0.05}};
  m.triangles = {{0, 2, 1}, {0, 4, 3}, {0, 3, 2}, {1, 2, 3}, {4, 1, 3}, {0, 1, 4}};
  m.vertices.push_back((1 - where) * m.vertices[0] + where * m.vertices[1]);
  return m;
}

TEST(RepairMeshTest, SplitsTheNeighbourOfANeedle) {
  TriangleMesh m = TetrahedronWithSplitEdge(0.5);
  ASSERT_EQ(ValidateMesh(m).degenerate_triangles, 1);
  EXPECT_EQ(RepairMesh(&m), (std::vector<std::string>{
                                "removed 1 needle triangle and split the neighbour of each at the "
                                "needle's apex to keep the surface closed"}));
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.num_triangles, 6);
  EXPECT_NEAR(r.signed_volume_m3, std::pow(0.05, 3) / 6, 1e-18);
}

TEST(RepairMeshTest, CollapsesAZeroLengthEdge) {
  TriangleMesh m = TetrahedronWithSplitEdge(1.0);  // the split point sits on vertex 1
  ASSERT_EQ(ValidateMesh(m).degenerate_triangles, 2);
  EXPECT_EQ(RepairMesh(&m),
            (std::vector<std::string>{"collapsed 1 zero-length edge of degenerate triangles",
                                      "removed 1 unused vertex"}));
  const MeshReport r = ValidateMesh(m);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.num_triangles, 4);
  EXPECT_NEAR(r.signed_volume_m3, std::pow(0.05, 3) / 6, 1e-18);
}

TEST(RepairMeshTest, DropsUnusableTriangles) {
  TriangleMesh m = ReadMesh(Data("cube.obj"));
  m.triangles.push_back({0, 0, 1});
  m.triangles.push_back({0, 1, 42});
  const std::vector<std::string> changes = RepairMesh(&m);
  ASSERT_FALSE(changes.empty());
  EXPECT_EQ(changes[0], "dropped 2 triangles with an out-of-range or repeated vertex index");
  EXPECT_TRUE(ValidateMesh(m).ok());
}

// ---------------------------------------------------------------------------------------------
// The YCB meshes.

TEST(YcbMeshTest, AllTwelveLoadAndValidate) {
  const char* env = std::getenv("VSG_YCB_DIR");
  if (env == nullptr || *env == '\0') GTEST_SKIP() << "VSG_YCB_DIR is not set; YCB meshes skipped";
  const fs::path dir(env);
  if (!fs::is_directory(dir)) GTEST_SKIP() << "VSG_YCB_DIR='" << env << "' is not a folder";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".ply") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 12u);
  double worst_ms = 0;
  std::uintmax_t largest_size = 0;
  double largest_ms = 0;
  std::string largest_name;
  for (const fs::path& path : files) {
    SCOPED_TRACE(path.filename().string());
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> notes;
    const TriangleMesh mesh = ReadMesh(path, &notes);
    const MeshReport r = ValidateMesh(mesh);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    worst_ms = std::max(worst_ms, ms);
    if (fs::file_size(path) > largest_size) {
      largest_size = fs::file_size(path);
      largest_ms = ms;
      largest_name = path.filename().string();
    }
    EXPECT_TRUE(notes.empty());
    EXPECT_EQ(r.boundary_edges, 0);
    EXPECT_EQ(r.non_manifold_edges, 0);
    EXPECT_EQ(r.inconsistent_edges, 0);
    EXPECT_EQ(r.bad_index_triangles, 0);
    EXPECT_EQ(r.non_finite_vertices, 0);
    // 022_windex_bottle is two closed shells (body and spray head, see ATTRIBUTION.md).
    const bool windex = path.filename() == "022_windex_bottle.ply";
    EXPECT_EQ(r.shells, windex ? 2 : 1);
    EXPECT_GT(r.signed_volume_m3, 0.0);
    for (double v : r.shell_volumes_m3) EXPECT_GT(v, 0.0);
    EXPECT_FALSE(HasDefect(r.issues, MeshDefect::kImplausibleSize));
    EXPECT_TRUE(r.ok());
    for (const auto& issue : r.issues) ADD_FAILURE() << issue.message;
    // Nothing to repair that would not damage it (the zero-length edges fail the link test).
    TriangleMesh copy = mesh;
    EXPECT_TRUE(RepairMesh(&copy).empty());
    // An object: positive-definite inertia, centre of mass inside the bounds.
    const model::Object o = model::MakeObject(path.stem().string(), mesh, 0.0, 500.0, 0.5);
    EXPECT_NEAR(o.mass.volume_m3, r.signed_volume_m3, 1e-12 * r.signed_volume_m3);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(o.mass.I_Cm_kg_m2);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    EXPECT_TRUE((o.mass.p_OCm_m.array() > r.min_corner_m.array()).all());
    EXPECT_TRUE((o.mass.p_OCm_m.array() < r.max_corner_m.array()).all());
    const Eigen::Vector3d size_mm = 1000 * (r.max_corner_m - r.min_corner_m);
    std::printf(
        "[ ycb ] %-26s %5d triangles %5d vertices  volume %8.2f cm^3  %5.1f x %5.1f x %5.1f mm  "
        "%zu warning(s)  read+validate %.1f ms\n",
        path.filename().string().c_str(), r.num_triangles, r.num_vertices, 1e6 * r.signed_volume_m3,
        size_mm.x(), size_mm.y(), size_mm.z(), r.warnings.size(), ms);
  }
  std::printf("[ ycb ] largest file %s (%ju bytes): read+validate %.1f ms; slowest %.1f ms\n",
              largest_name.c_str(), largest_size, largest_ms, worst_ms);
}

}  // namespace
}  // namespace vsg::datasets
