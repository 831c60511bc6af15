// The catalogue: built-in hands and objects by name, files by path, and the messages for
// names and files that are not there.

#include "datasets/catalogue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "datasets/mesh_io.h"
#include "datasets/primitives.h"
#include "model/sha256.h"
#include "tests/expect_throws.h"

namespace vsg::datasets {
namespace {

std::filesystem::path TempDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vsgrasp_catalogue_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using vsg::testing::ThrownMessage;

TEST(CatalogueTest, BuiltinHandsLoadWithTheirCounts) {
  const auto hands = BuiltinHands();
  ASSERT_EQ(hands.size(), 2u);
  const LoadedHand dlr = LoadHand("dlr-hit-ii");
  EXPECT_EQ(dlr.hand.num_fingers(), 5);
  EXPECT_EQ(dlr.hand.num_movable_joints(), 20);
  EXPECT_EQ(dlr.hand.num_coordinates(), 15);
  EXPECT_EQ(dlr.sha256, model::Sha256Hex(BuiltinHandUrdf("dlr-hit-ii")));
  const LoadedHand allegro = LoadHand("allegro-v4");
  EXPECT_EQ(allegro.hand.num_fingers(), 4);
  EXPECT_EQ(allegro.hand.num_coordinates(), 16);
  EXPECT_EQ(allegro.hand.fingers()[0].name, "thumb");
}

TEST(CatalogueTest, HandFromFileHasTheSameHashAsTheBuiltin) {
  const auto path = TempDir() / "dlr.urdf";
  std::ofstream(path, std::ios::binary) << BuiltinHandUrdf("dlr-hit-ii");
  const LoadedHand from_file = LoadHand(path.string());
  EXPECT_EQ(from_file.sha256, LoadHand("dlr-hit-ii").sha256);
  EXPECT_EQ(from_file.name, "dlr.urdf");
  EXPECT_EQ(from_file.hand.source(), path.string());
}

// The built-in hands carry their traits from datasets/hands/<name>.traits.json: the facts the
// planner and the CLI act on (hands.md: the Allegro V4 has no joint torque sensors and a CAN
// bus; the DLR/HIT II has joint torque sensors and is simulated only).
TEST(CatalogueTest, BuiltinHandsCarryTheirTraits) {
  const LoadedHand dlr_hand = LoadHand("dlr-hit-ii");
  const model::HandTraits& dlr = dlr_hand.hand.traits();
  EXPECT_TRUE(dlr.from_file);
  EXPECT_EQ(dlr.source, "builtin:dlr-hit-ii.traits.json");
  EXPECT_EQ(dlr.thumb_finger, "thumb");
  EXPECT_EQ(dlr.torque_sensing, model::TorqueSensing::kJointTorqueSensor);
  EXPECT_EQ(dlr.torque_noise_N_m, 0.005);
  EXPECT_EQ(dlr.bus_protocol, "");
  const LoadedHand allegro_hand = LoadHand("allegro-v4");
  const model::HandTraits& allegro = allegro_hand.hand.traits();
  EXPECT_TRUE(allegro.from_file);
  EXPECT_EQ(allegro.torque_sensing, model::TorqueSensing::kExternalEstimate);
  EXPECT_EQ(allegro.torque_noise_N_m, 0.002);
  EXPECT_EQ(allegro.bus_protocol, "allegro-v4");
  EXPECT_EQ(BuiltinHandTraits("allegro-v4").bus_protocol, "allegro-v4");
  EXPECT_NE(ThrownMessage([] { BuiltinHandTraits("shadow-hand"); }).find("unknown hand"),
            std::string::npos);
}

// A URDF file gets the sidecar beside it; without one, the stated defaults.
TEST(CatalogueTest, HandFileReadsItsTraitsSidecar) {
  const auto dir = TempDir() / "sidecar";
  std::filesystem::create_directories(dir);
  const auto urdf = dir / "hand.urdf";
  std::ofstream(urdf, std::ios::binary) << BuiltinHandUrdf("allegro-v4");
  EXPECT_EQ(HandTraitsPath(urdf), dir / "hand.traits.json");
  std::filesystem::remove(dir / "hand.traits.json");
  const LoadedHand bare = LoadHand(urdf.string());
  EXPECT_FALSE(bare.hand.traits().from_file);
  EXPECT_EQ(bare.hand.traits().torque_sensing, model::TorqueSensing::kJointTorqueSensor);
  EXPECT_NE(bare.hand.traits().DefaultsNote(urdf.string()).find("has no traits file"),
            std::string::npos);

  std::ofstream(dir / "hand.traits.json", std::ios::binary) << BuiltinHandTraitsText("allegro-v4");
  const LoadedHand with = LoadHand(urdf.string());
  EXPECT_TRUE(with.hand.traits().from_file);
  EXPECT_EQ(with.hand.traits().source, (dir / "hand.traits.json").string());
  EXPECT_EQ(with.hand.traits().torque_sensing, model::TorqueSensing::kExternalEstimate);
  EXPECT_EQ(with.hand.traits().bus_protocol, "allegro-v4");
  // The hash is of the URDF bytes alone (plans keep matching the hand they were made for).
  EXPECT_EQ(with.sha256, bare.sha256);

  // A bad sidecar is bad input naming the sidecar, the element and the rule.
  std::ofstream(dir / "hand.traits.json", std::ios::binary)
      << R"({"schema": 1, "thumb": {"finger": "pinky", "source": "s"},
             "torque_sensing": {"kind": "joint_torque_sensor", "noise_N_m": 0.005, "source": "s"},
             "bus": {"protocol": null, "source": "s"}})";
  EXPECT_EQ(ThrownMessage([&] { LoadHand(urdf.string()); }),
            "URDF '" + urdf.string() +
                "': the thumb 'pinky' (hand traits: " + (dir / "hand.traits.json").string() +
                ") needs exactly one fingertip link 'pinky_tip' (found 0)");
  std::ofstream(dir / "hand.traits.json", std::ios::binary) << R"({"schema": 1})";
  EXPECT_EQ(ThrownMessage([&] { LoadHand(urdf.string()); }),
            "hand traits '" + (dir / "hand.traits.json").string() +
                "': document.thumb: required member is missing");
}

TEST(CatalogueTest, UnknownHandNamesTheKnownOnes) {
  const std::string msg = ThrownMessage([] { LoadHand("shadow-hand"); });
  EXPECT_NE(msg.find("unknown hand 'shadow-hand'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("dlr-hit-ii, allegro-v4"), std::string::npos) << msg;
  const std::string missing = ThrownMessage([] { LoadHand("/no/such/hand.urdf"); });
  EXPECT_EQ(missing, "URDF '/no/such/hand.urdf': no such file");
}

TEST(CatalogueTest, BadUrdfFileNamesTheFile) {
  const auto path = TempDir() / "broken.urdf";
  std::ofstream(path) << "<robot name='x'><link name='palm'/>";
  const std::string msg = ThrownMessage([&] { LoadHand(path.string()); });
  EXPECT_EQ(msg.rfind("URDF '" + path.string() + "'", 0), 0u) << msg;
}

TEST(CatalogueTest, BuiltinObjectsHaveThePapersDimensionsAndMasses) {
  const LoadedObject glue = LoadObject("glue-stick");
  ASSERT_TRUE(glue.object.primitive.has_value());
  EXPECT_EQ(glue.object.primitive->kind, model::Primitive::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(glue.object.primitive->radius_m, 0.015);
  EXPECT_DOUBLE_EQ(glue.object.primitive->height_m, 0.100);
  EXPECT_NEAR(glue.object.mass.mass_kg, 0.040, 1e-12);
  EXPECT_TRUE(glue.report.ok());
  const LoadedObject spray = LoadObject("spray-bottle");
  EXPECT_DOUBLE_EQ(spray.object.primitive->radius_m, 0.025);
  EXPECT_NEAR(spray.object.mass.mass_kg, 0.350, 1e-12);
  // Mass and friction overrides.
  ObjectOptions options;
  options.mass_kg = 0.1;
  options.friction = 0.8;
  const LoadedObject heavy = LoadObject("glue-stick", options);
  EXPECT_NEAR(heavy.object.mass.mass_kg, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(heavy.object.friction, 0.8);
  // The identity of a built-in depends on its parameters only.
  EXPECT_EQ(LoadObject("glue-stick").sha256, glue.sha256);
  EXPECT_NE(glue.sha256, spray.sha256);
  for (const auto& entry : BuiltinObjects()) {
    EXPECT_TRUE(LoadObject(entry.name).report.ok()) << entry.name;
  }
}

TEST(CatalogueTest, ObjectFromMeshFileUsesDensityOrMass) {
  const auto path = TempDir() / "box.stl";
  const Eigen::Vector3d size(0.04, 0.05, 0.06);
  WriteMesh(path, MakeBoxMesh(size), MeshFormat::kStl, true);
  ObjectOptions by_density;
  by_density.density_kg_per_m3 = 1000.0;
  const LoadedObject a = LoadObject(path.string(), by_density);
  // Binary STL stores float32 coordinates: agreement to 1e-6 relative.
  EXPECT_NEAR(a.object.mass.volume_m3, size.prod(), 1e-6 * size.prod());
  EXPECT_NEAR(a.object.mass.mass_kg, 1000.0 * size.prod(), 1e-6 * 1000.0 * size.prod());
  EXPECT_EQ(a.sha256, model::Sha256Hex(ReadBytes(path)));
  ObjectOptions by_mass;
  by_mass.mass_kg = 0.5;
  const LoadedObject b = LoadObject(path.string(), by_mass);
  EXPECT_NEAR(b.object.mass.mass_kg, 0.5, 1e-12);
  // I = m (b² + c²) / 12 about x.
  const double Ixx = 0.5 * (0.05 * 0.05 + 0.06 * 0.06) / 12.0;
  EXPECT_NEAR(b.object.mass.I_Cm_kg_m2(0, 0), Ixx, 1e-6 * Ixx);
}

// A mesh file of a known object set takes the set's weighed mass (a scan's closed surface
// makes density × volume wrong for hollow objects); a given mass still wins, and the lookup
// can be turned off. Named by the file stem or by a folder, as the YCB downloads lay them out.
TEST(CatalogueTest, PublishedMassOfAYcbObjectByFileOrFolderName) {
  const auto mug = PublishedObjectMass("/data/ycb/025_mug.ply");
  ASSERT_TRUE(mug.has_value());
  EXPECT_EQ(mug->mass_kg, 0.118);
  EXPECT_NE(mug->source.find("025_mug"), std::string::npos) << mug->source;
  const auto drill = PublishedObjectMass("ycb/035_power_drill/google_16k/textured.obj");
  ASSERT_TRUE(drill.has_value());
  EXPECT_EQ(drill->mass_kg, 0.895);
  EXPECT_FALSE(PublishedObjectMass("mug.ply").has_value());
  EXPECT_FALSE(PublishedObjectMass("1025_mug.ply").has_value());
  EXPECT_FALSE(PublishedObjectMass("025_mug_copy.ply").has_value());

  const auto dir = TempDir() / "ycb" / "011_banana";
  std::filesystem::create_directories(dir);
  const auto path = dir / "textured.stl";
  const Eigen::Vector3d size(0.03, 0.04, 0.18);
  WriteMesh(path, MakeBoxMesh(size), MeshFormat::kStl, true);
  const LoadedObject published = LoadObject(path.string());
  EXPECT_EQ(published.object.mass.mass_kg, 0.066);
  EXPECT_NE(published.mass_source.find("011_banana"), std::string::npos)
      << published.mass_source;
  // The mass properties follow the mass: I = m (b² + c²) / 12 about x, for 66 g.
  const double Ixx = 0.066 * (0.04 * 0.04 + 0.18 * 0.18) / 12.0;
  EXPECT_NEAR(published.object.mass.I_Cm_kg_m2(0, 0), Ixx, 1e-6 * Ixx);
  ObjectOptions given;
  given.mass_kg = 0.2;
  given.mass_source = "--mass-kg";
  const LoadedObject heavier = LoadObject(path.string(), given);
  EXPECT_EQ(heavier.object.mass.mass_kg, 0.2);
  EXPECT_EQ(heavier.mass_source, "--mass-kg");
  ObjectOptions by_density;
  by_density.use_published_mass = false;
  by_density.density_kg_per_m3 = 1000.0;
  const LoadedObject solid = LoadObject(path.string(), by_density);
  EXPECT_NEAR(solid.object.mass.mass_kg, 1000.0 * size.prod(), 1e-6 * 1000.0 * size.prod());
  EXPECT_NE(solid.mass_source.find("density 1000 kg/m³"), std::string::npos)
      << solid.mass_source;
  // A built-in keeps its own mass and says so.
  const LoadedObject stick = LoadObject("glue-stick");
  EXPECT_EQ(stick.mass_source, "built-in");
  EXPECT_TRUE(stick.builtin_properties);
}

TEST(CatalogueTest, InvalidMeshFileIsRejectedWithItsDefect) {
  const auto path = TempDir() / "open.obj";
  std::ofstream(path) << "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 2 3 4\n";
  const std::string msg = ThrownMessage([&] { LoadObject(path.string()); });
  EXPECT_EQ(msg.rfind("mesh '" + path.string() + "': ", 0), 0u) << msg;
  EXPECT_NE(msg.find("boundary edge"), std::string::npos) << msg;
  const MeshInspection inspection = InspectMeshFile(path);
  EXPECT_FALSE(inspection.report.ok());
  EXPECT_EQ(inspection.format, "obj");
}

TEST(CatalogueTest, UnknownObjectNamesTheKnownOnes) {
  const std::string msg = ThrownMessage([] { LoadObject("teapot"); });
  EXPECT_NE(msg.find("unknown object 'teapot'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("glue-stick, spray-bottle, box, sphere"), std::string::npos) << msg;
  EXPECT_EQ(ThrownMessage([] { LoadObject("/no/such/mesh.ply"); }),
            "mesh '/no/such/mesh.ply': no such file");
}

}  // namespace
}  // namespace vsg::datasets
