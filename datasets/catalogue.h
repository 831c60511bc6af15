#pragma once
/// @file
/// The catalogue of built-in hands and objects, and loading a hand or an object by catalogue
/// name or by file path.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/hand.h"
#include "model/object.h"

namespace vsg::datasets {

/// A catalogue entry, for listings.
struct CatalogueEntry {
  std::string name;
  std::string description;
};

/// Built-in hands: "dlr-hit-ii", "allegro-v4".
std::vector<CatalogueEntry> BuiltinHands();
/// Built-in objects: "glue-stick", "spray-bottle", "box", "sphere".
std::vector<CatalogueEntry> BuiltinObjects();

/// The default hand and object of the main job.
inline constexpr std::string_view kDefaultHand = "dlr-hit-ii";
inline constexpr std::string_view kDefaultObject = "glue-stick";

/// URDF text of a built-in hand. @throws std::invalid_argument for an unknown name, listing
/// the known ones.
std::string_view BuiltinHandUrdf(std::string_view name);

/// The traits sidecar of a hand URDF is `<stem>.traits.json` beside `<stem>.urdf`
/// (model/hand_traits.h has its schema; README "Hand URDF conventions").
inline constexpr std::string_view kHandTraitsSuffix = ".traits.json";

/// Where LoadHand looks for the traits of the URDF at `urdf_path`.
std::filesystem::path HandTraitsPath(const std::filesystem::path& urdf_path);

/// The traits sidecar text of a built-in hand (datasets/hands/<name>.traits.json, compiled in).
/// @throws std::invalid_argument for an unknown name, listing the known ones.
std::string_view BuiltinHandTraitsText(std::string_view name);
/// The traits of a built-in hand, parsed from BuiltinHandTraitsText.
/// @throws std::invalid_argument for an unknown name, listing the known ones.
model::HandTraits BuiltinHandTraits(std::string_view name);

/// A loaded hand with the identity of the bytes it came from.
struct LoadedHand {
  model::Hand hand;
  std::string name;    ///< catalogue name, or the file name
  std::string sha256;  ///< of the URDF bytes
};

/// Loads a built-in hand by name, or a URDF file when `name_or_path` names an existing file
/// (or contains a '/' or ends in ".urdf"), with its traits: the built-in's, the file's sidecar
/// (HandTraitsPath) when it exists, else the defaults (hand.traits().from_file is false; print
/// hand.traits().DefaultsNote(...) to say so). The sha256 is of the URDF bytes alone.
/// @throws std::invalid_argument with the file, element and rule on bad input (the URDF's or
///         the sidecar's, "hand traits 'FILE': ELEMENT: RULE").
LoadedHand LoadHand(std::string_view name_or_path);

/// How to turn a mesh into an object.
struct ObjectOptions {
  /// Default: the built-in's own; for a mesh file its published mass when the file is a known
  /// object set's (PublishedObjectMass), else density × the mesh's volume.
  std::optional<double> mass_kg;
  /// Where `mass_kg` comes from, for messages (default "given").
  std::string mass_source{"given"};
  /// For mesh files without a mass or a published one. 500 kg/m³ is a guess for a filled
  /// household object (a scan closes its surface: hollow objects come out far too heavy, e.g.
  /// the YCB pitcher as 1.27 kg solid against 0.178 kg weighed); give --mass-kg for real ones.
  double density_kg_per_m3{500.0};
  /// Look the file up in PublishedObjectMass when no mass is given.
  bool use_published_mass{true};
  std::optional<double> friction;       ///< default: the built-in's own, 0.5 for files
  bool repair{false};                   ///< merge coincident vertices and re-orient first
};

/// A mesh file read and validated, before it becomes an object.
struct MeshInspection {
  std::string name;                  ///< file name or built-in name
  std::string format;                ///< "obj", "ply", "stl", "off", or "builtin"
  std::string sha256;                ///< of the file bytes
  model::TriangleMesh mesh;
  model::MeshReport report;
  std::vector<std::string> repairs;  ///< what repair changed, when requested
};

/// Reads and validates a mesh file. Geometric defects are reported, not thrown.
/// @throws std::invalid_argument "mesh 'FILE': ..." for unreadable or malformed files.
MeshInspection InspectMeshFile(const std::filesystem::path& path, bool repair = false);

/// A loaded object with the identity of the bytes it came from.
struct LoadedObject {
  model::Object object;
  std::string name;
  std::string sha256;  ///< of the mesh file bytes; of the canonical description for built-ins
  std::filesystem::path file{};  ///< the mesh file as given; empty for a built-in object
  model::MeshReport report;
  std::vector<std::string> repairs;
  /// How the mass was chosen, e.g. "given", "the YCB object set's published mass of
  /// 025_mug (Calli et al. 2015)", "density 500 kg/m³ × mesh volume", "built-in".
  std::string mass_source{};
  /// A built-in object with its own mass and friction (nothing overridden).
  bool builtin_properties{false};
};

/// A published mass for an object of a known object set, from a mesh file's path: any
/// component of `path` (the file stem, then its folders, e.g. ycb/025_mug/google_16k/
/// textured.obj) that is a YCB object id such as "025_mug". Returns the mass [kg] and its
/// source, or nothing.
struct PublishedMass {
  double mass_kg;
  std::string source;
};
std::optional<PublishedMass> PublishedObjectMass(const std::filesystem::path& path);

/// Loads a built-in object by name, or a mesh file (OBJ, PLY, STL, OFF) when `name_or_path`
/// names a file.
/// @throws std::invalid_argument naming the file and the rule when the mesh is invalid.
LoadedObject LoadObject(std::string_view name_or_path, const ObjectOptions& options = {});

}  // namespace vsg::datasets
