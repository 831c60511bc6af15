#include "datasets/catalogue.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "datasets/mesh_clean.h"
#include "datasets/mesh_io.h"
#include "datasets/primitives.h"
#include "model/sha256.h"

namespace vsg::datasets {
namespace internal {
// Defined in the file generated from datasets/hands/*.urdf (embed_urdfs.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinHandUrdfs();
// Defined in the file generated from datasets/hands/*.traits.json (embed_texts.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinHandTraitsJsons();
}  // namespace internal

namespace {

// The built-in objects. Numbers: glue stick and spray bottle from the paper (φ30 mm and φ50 mm
// cylinders; lengths and masses are typical of such products, our choice); box and sphere are
// ours. Friction 0.5 is a typical fingertip-rubber-on-plastic value (an estimate).
struct BuiltinObject {
  std::string_view name;
  std::string_view description;
  model::Primitive primitive;
  double mass_kg;
  double friction;
};

const std::vector<BuiltinObject>& Objects() {
  using K = model::Primitive::Kind;
  static const std::vector<BuiltinObject> kObjects = {
      {"glue-stick", "cylinder φ30 mm × 100 mm, 40 g (the paper's 2- and 3-finger object)",
       {K::kCylinder, 0.015, 0.100, Eigen::Vector3d::Zero()}, 0.040, 0.5},
      {"spray-bottle", "cylinder φ50 mm × 200 mm, 350 g (the paper's 5-finger object)",
       {K::kCylinder, 0.025, 0.200, Eigen::Vector3d::Zero()}, 0.350, 0.5},
      {"box", "box 50 × 40 × 90 mm, 120 g",
       {K::kBox, 0.0, 0.0, Eigen::Vector3d(0.050, 0.040, 0.090)}, 0.120, 0.5},
      {"sphere", "sphere φ60 mm, 100 g", {K::kSphere, 0.030, 0.0, Eigen::Vector3d::Zero()},
       0.100, 0.5},
  };
  return kObjects;
}

std::string ReadFileBytes(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(std::string(what) + " '" + path.string() +
                                "': cannot open the file for reading");
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    throw std::invalid_argument(std::string(what) + " '" + path.string() + "': read error");
  }
  return bytes;
}

std::string KnownNames(const std::vector<CatalogueEntry>& entries) {
  std::string s;
  for (const auto& e : entries) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

std::string CanonicalDescription(const BuiltinObject& o) {
  std::ostringstream s;
  s.precision(17);
  s << "vsgrasp builtin object v1 " << o.name << ' ' << model::ToString(o.primitive.kind)
    << " r=" << o.primitive.radius_m << " h=" << o.primitive.height_m << " box="
    << o.primitive.box_size_m.transpose() << " m=" << o.mass_kg << " mu=" << o.friction;
  return s.str();
}

}  // namespace

std::vector<CatalogueEntry> BuiltinHands() {
  return {
      {"dlr-hit-ii", "DLR/HIT Hand II: 5 fingers, 20 joints, 15 DOF (distal joint coupled 1:1)"},
      {"allegro-v4", "Wonik Allegro Hand V4: 4 fingers, 16 joints, 16 DOF, CAN bus"},
  };
}

std::vector<CatalogueEntry> BuiltinObjects() {
  std::vector<CatalogueEntry> out;
  for (const auto& o : Objects()) out.push_back({std::string(o.name), std::string(o.description)});
  return out;
}

std::string_view BuiltinHandUrdf(std::string_view name) {
  for (const auto& [n, urdf] : internal::BuiltinHandUrdfs()) {
    if (n == name) return urdf;
  }
  throw std::invalid_argument("unknown hand '" + std::string(name) +
                              "' (built-in hands: " + KnownNames(BuiltinHands()) +
                              "; or give the path of a .urdf file)");
}

std::string_view BuiltinHandTraitsText(std::string_view name) {
  BuiltinHandUrdf(name);  // throws the "unknown hand" message
  for (const auto& [n, json] : internal::BuiltinHandTraitsJsons()) {
    if (n == name) return json;
  }
  throw std::logic_error("built-in hand '" + std::string(name) + "' has no datasets/hands/" +
                         std::string(name) + ".traits.json");
}

model::HandTraits BuiltinHandTraits(std::string_view name) {
  return model::HandTraitsFromJson(BuiltinHandTraitsText(name),
                                   "builtin:" + std::string(name) + ".traits.json");
}

std::filesystem::path HandTraitsPath(const std::filesystem::path& urdf_path) {
  return urdf_path.parent_path() / (urdf_path.stem().string() + std::string(kHandTraitsSuffix));
}

LoadedHand LoadHand(std::string_view name_or_path) {
  for (const auto& [n, urdf] : internal::BuiltinHandUrdfs()) {
    if (n == name_or_path) {
      return {model::Hand::FromUrdf(urdf, "builtin:" + std::string(n), BuiltinHandTraits(n)),
              std::string(n), model::Sha256Hex(urdf)};
    }
  }
  const std::filesystem::path path(name_or_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (name_or_path.find('/') != std::string_view::npos || path.extension() == ".urdf") {
      throw std::invalid_argument("URDF '" + path.string() + "': no such file");
    }
    BuiltinHandUrdf(name_or_path);  // throws the "unknown hand" message
  }
  const std::string bytes = ReadFileBytes(path, "URDF");
  model::HandTraits traits;
  const std::filesystem::path traits_path = HandTraitsPath(path);
  if (std::filesystem::exists(traits_path, ec)) {
    traits =
        model::HandTraitsFromJson(ReadFileBytes(traits_path, "hand traits"), traits_path.string());
  }
  return {model::Hand::FromUrdf(bytes, path.string(), traits), path.filename().string(),
          model::Sha256Hex(bytes)};
}

MeshInspection InspectMeshFile(const std::filesystem::path& path, bool repair) {
  MeshInspection out;
  out.name = path.filename().string();
  out.format = std::string(ToString(MeshFormatFromPath(path)));
  out.sha256 = model::Sha256Hex(ReadFileBytes(path, "mesh"));
  out.mesh = ReadMesh(path);
  if (repair) out.repairs = RepairMesh(&out.mesh);
  out.report = model::ValidateMesh(out.mesh);
  return out;
}

namespace {

// Masses of YCB objects as weighed and published with the set: B. Calli et al., "Benchmarking
// in Manipulation Research: The YCB Object and Model Set and Benchmarking Protocols", IEEE
// Robotics & Automation Magazine 22(3), 2015, the object table (grams there, kg here). A scan
// closes the object's outer surface, so density × volume is meaningless for hollow objects
// (pitcher, bowl, mug) and bottles part filled; the weighed mass is what the hand must hold.
struct YcbMass {
  std::string_view id;
  double mass_kg;
};
constexpr std::array<YcbMass, 29> kYcbMasses{{
    {"003_cracker_box", 0.411},
    {"004_sugar_box", 0.514},       {"005_tomato_soup_can", 0.349},
    {"006_mustard_bottle", 0.603},  {"007_tuna_fish_can", 0.171},
    {"008_pudding_box", 0.187},     {"009_gelatin_box", 0.097},
    {"010_potted_meat_can", 0.370}, {"011_banana", 0.066},
    {"012_strawberry", 0.018},      {"013_apple", 0.068},
    {"014_lemon", 0.029},           {"015_peach", 0.033},
    {"016_pear", 0.049},            {"017_orange", 0.047},
    {"018_plum", 0.025},            {"019_pitcher_base", 0.178},
    {"021_bleach_cleanser", 1.131}, {"022_windex_bottle", 1.022},
    {"024_bowl", 0.147},            {"025_mug", 0.118},
    {"026_sponge", 0.0062},         {"029_plate", 0.279},
    {"035_power_drill", 0.895},     {"036_wood_block", 0.729},
    {"037_scissors", 0.082},        {"040_large_marker", 0.0158},
    {"051_large_clamp", 0.125},     {"052_extra_large_clamp", 0.202},
}};


}  // namespace

std::optional<PublishedMass> PublishedObjectMass(const std::filesystem::path& path) {
  // The file stem first, then the folders from the innermost out.
  std::vector<std::string> names{path.stem().string()};
  for (std::filesystem::path p = path.parent_path(); p.has_filename(); p = p.parent_path()) {
    names.push_back(p.filename().string());
  }
  for (const std::string& name : names) {
    for (const YcbMass& m : kYcbMasses) {
      if (name == m.id) {
        return PublishedMass{m.mass_kg, "the YCB object set's published mass of " +
                                            std::string(m.id) + " (Calli et al. 2015)"};
      }
    }
  }
  return std::nullopt;
}

LoadedObject LoadObject(std::string_view name_or_path, const ObjectOptions& options) {
  for (const BuiltinObject& o : Objects()) {
    if (o.name != name_or_path) continue;
    const double mass = options.mass_kg.value_or(o.mass_kg);
    const double mu = options.friction.value_or(o.friction);
    const std::string name(o.name);
    model::Object object = [&] {
      switch (o.primitive.kind) {
        case model::Primitive::Kind::kCylinder:
          return MakeCylinderObject(name, o.primitive.radius_m, o.primitive.height_m, mass, mu);
        case model::Primitive::Kind::kBox:
          return MakeBoxObject(name, o.primitive.box_size_m, mass, mu);
        case model::Primitive::Kind::kSphere:
          return MakeSphereObject(name, o.primitive.radius_m, mass, mu);
        case model::Primitive::Kind::kCapsule:
          return MakeCapsuleObject(name, o.primitive.radius_m, o.primitive.height_m, mass, mu);
      }
      throw std::logic_error("unhandled primitive");
    }();
    LoadedObject out{
        std::move(object), name, model::Sha256Hex(CanonicalDescription(o)), {}, {}, {}};
    out.report = model::ValidateMesh(out.object.mesh);
    out.mass_source = options.mass_kg ? options.mass_source : "built-in";
    out.builtin_properties = !options.mass_kg && !options.friction;
    return out;
  }
  const std::filesystem::path path(name_or_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (name_or_path.find('/') != std::string_view::npos || path.has_extension()) {
      throw std::invalid_argument("mesh '" + path.string() + "': no such file");
    }
    throw std::invalid_argument("unknown object '" + std::string(name_or_path) +
                                "' (built-in objects: " + KnownNames(BuiltinObjects()) +
                                "; or give the path of an OBJ, PLY, STL or OFF file)");
  }
  MeshInspection inspection = InspectMeshFile(path, options.repair);
  if (!inspection.report.ok()) {
    std::string why;
    for (const auto& issue : inspection.report.issues) why += (why.empty() ? "" : "; ") + issue.message;
    throw std::invalid_argument("mesh '" + path.string() + "': " + why);
  }
  std::optional<double> mass_kg = options.mass_kg;
  std::string mass_source = options.mass_source;
  if (!mass_kg && options.use_published_mass) {
    if (const std::optional<PublishedMass> published = PublishedObjectMass(path)) {
      mass_kg = published->mass_kg;
      mass_source = published->source;
    }
  }
  model::Object object =
      model::MakeObject(inspection.name, inspection.mesh, mass_kg.value_or(0.0),
                        options.density_kg_per_m3, options.friction.value_or(0.5));
  if (!mass_kg) {
    char density[48];
    std::snprintf(density, sizeof density, "density %g kg/m³ × mesh volume",
                  options.density_kg_per_m3);
    mass_source = density;
  }
  // Zero-area triangles (scans have a few) have no normal: removed for contact and planning,
  // the mass properties kept from the validated mesh.
  CleanedMesh cleaned = RemoveDegenerateTriangles(object.mesh);
  object.mesh = std::move(cleaned.mesh);
  for (std::string& c : cleaned.changes) inspection.repairs.push_back(std::move(c));
  // Scans finer than contact needs are simplified, the geometric error stated.
  SimplifiedMesh simplified = SimplifyForContact(object.mesh);
  object.mesh = std::move(simplified.mesh);
  for (std::string& c : simplified.changes) inspection.repairs.push_back(std::move(c));
  LoadedObject out{std::move(object), inspection.name,   inspection.sha256, path,
                   inspection.report, inspection.repairs};
  out.mass_source = std::move(mass_source);
  return out;
}

}  // namespace vsg::datasets
