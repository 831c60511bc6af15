#include "datasets/plans.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/sha256.h"

namespace vsg::datasets {
namespace internal {
// Defined in the file generated from datasets/plans/**.json (embed_plans.cmake): pairs of
// (name without the "builtin:" prefix, JSON text), sorted by name.
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinPlanJsons();
}  // namespace internal

namespace {

std::string Shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string Short(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

std::string Quote(std::string_view text) { return "\"" + std::string(text) + "\""; }

bool IsPlainKey(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// The JSON path of a preshape entry, written as model::GraspPlanFromJson writes it.
std::string PreshapePath(std::string_view joint) {
  if (IsPlainKey(joint)) return "preshape." + std::string(joint);
  return "preshape[" + Quote(joint) + "]";
}

[[noreturn]] void Fail(std::string_view source, const std::string& path, const std::string& rule) {
  throw std::invalid_argument("plan '" + std::string(source) + "': " + path + ": " + rule);
}

std::string KnownPlans() {
  std::string s;
  for (const std::string& name : BuiltinPlanNames()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

std::string_view StripPrefix(std::string_view name) {
  if (name.substr(0, kBuiltinPlanPrefix.size()) == kBuiltinPlanPrefix) {
    name.remove_prefix(kBuiltinPlanPrefix.size());
  }
  return name;
}

}  // namespace

std::vector<std::string> BuiltinPlanNames() {
  std::vector<std::string> names;
  for (const auto& [name, json] : internal::BuiltinPlanJsons()) {
    names.push_back(std::string(kBuiltinPlanPrefix) + std::string(name));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string_view BuiltinPlanJson(std::string_view name) {
  const std::string_view bare = StripPrefix(name);
  for (const auto& [n, json] : internal::BuiltinPlanJsons()) {
    if (n == bare) return json;
  }
  throw std::invalid_argument("plan '" + std::string(name) +
                              "': no such built-in plan (built-in plans: " + KnownPlans() +
                              "; or give the path of a plan JSON file)");
}

LoadedPlan LoadPlan(std::string_view name_or_path) {
  if (name_or_path.substr(0, kBuiltinPlanPrefix.size()) == kBuiltinPlanPrefix) {
    const std::string_view json = BuiltinPlanJson(name_or_path);
    const std::string name(name_or_path);
    return {model::GraspPlanFromJson(json, name), name, model::Sha256Hex(json)};
  }
  const std::filesystem::path path(name_or_path);
  const std::string shown = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument("plan '" + shown +
                                "': no such file (built-in plans: " + KnownPlans() + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("plan '" + shown + "': cannot open the file for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::invalid_argument("plan '" + shown + "': read error");
  return {model::GraspPlanFromJson(bytes, shown), shown, model::Sha256Hex(bytes), path};
}

namespace {

bool IsBuiltinObject(std::string_view name) {
  for (const CatalogueEntry& e : BuiltinObjects()) {
    if (e.name == name) return true;
  }
  return false;
}

std::string FileSha256(const std::filesystem::path& path, std::string_view plan,
                       std::string_view field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Fail(plan, std::string(field),
         "mesh '" + path.string() + "': cannot open the file for reading");
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) Fail(plan, std::string(field), "mesh '" + path.string() + "': read error");
  return model::Sha256Hex(bytes);
}

// The mesh file `mesh` checked against the plan's hash, then loaded.
LoadedObject LoadCheckedMesh(const LoadedPlan& loaded, const std::filesystem::path& mesh,
                             const std::string& field, const std::string& how,
                             const ObjectOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(mesh, ec)) {
    Fail(loaded.name, field, "mesh '" + mesh.string() + "': no such file (" + how + ")");
  }
  const std::string& planned = loaded.plan.object.sha256;
  const std::string actual = FileSha256(mesh, loaded.name, field);
  if (actual != planned) {
    Fail(loaded.name, "object.sha256",
         "mesh '" + mesh.string() + "' has SHA-256 " + actual.substr(0, 16) +
             "…, the plan was made for " + planned.substr(0, 16) +
             "… (the mesh changed since planning: re-plan, or give the mesh explicitly)");
  }
  LoadedObject object = LoadObject(mesh.string(), options);
  if (object.sha256 != planned) {  // changed between the check and the load
    Fail(loaded.name, "object.sha256", "mesh '" + mesh.string() + "' changed while loading");
  }
  return object;
}

}  // namespace

LoadedObject LoadPlanObject(const LoadedPlan& loaded, const ObjectOptions& given) {
  const model::PlannedAsset& asset = loaded.plan.object;
  // The object as planned: the plan's mass and friction unless the caller gives its own.
  ObjectOptions options = given;
  if (!options.mass_kg && asset.mass_kg) {
    options.mass_kg = asset.mass_kg;
    options.mass_source = "the plan's object.mass_kg";
  }
  if (!options.friction && asset.friction) options.friction = asset.friction;
  // The plan's folder with symbolic links resolved, as PlanObjectRecord computed the path.
  std::error_code canonical_ec;
  std::filesystem::path folder =
      loaded.file.empty() ? std::filesystem::path()
                          : std::filesystem::weakly_canonical(
                                std::filesystem::absolute(loaded.file, canonical_ec), canonical_ec)
                                .parent_path();
  if (canonical_ec) folder = loaded.file.parent_path();
  if (!asset.path.empty()) {
    const std::filesystem::path relative(asset.path);
    const std::filesystem::path mesh =
        relative.is_absolute() ? relative : (folder / relative).lexically_normal();
    return LoadCheckedMesh(
        loaded, mesh, "object.path",
        relative.is_absolute()
            ? std::string("the plan's object.path")
            : "the plan's object.path " + Quote(asset.path) +
                  (loaded.file.empty() ? std::string(", relative to the working folder")
                                       : ", relative to the plan's folder"),
        options);
  }
  if (IsBuiltinObject(asset.name)) return LoadObject(asset.name, options);
  // Version 1: a mesh named by its file name only.
  std::error_code ec;
  if (!loaded.file.empty()) {
    const std::filesystem::path beside = folder / asset.name;
    if (std::filesystem::is_regular_file(beside, ec)) {
      return LoadCheckedMesh(loaded, beside, "object.name", "beside the plan", options);
    }
  }
  return LoadCheckedMesh(
      loaded, asset.name, "object.name",
      "a version-1 plan names its mesh by file name only; looked beside the plan and in the "
      "working folder; re-plan with `vsgrasp plan -o` to record the mesh's path, or give "
      "--object",
      options);
}

model::PlannedAsset PlanObjectRecord(const LoadedObject& object,
                                     const std::filesystem::path& plan_file) {
  model::PlannedAsset record{object.name, object.sha256, {}};
  // The mass and friction planned with, unless they are a built-in's own (a built-in plan then
  // stays schema version 1, byte for byte).
  if (!object.builtin_properties) {
    record.mass_kg = object.object.mass.mass_kg;
    record.friction = object.object.friction;
  }
  if (object.file.empty()) return record;
  // Symbolic links resolved first, so the relative path holds for the file system, not only
  // lexically (LoadPlanObject resolves it from the plan's canonical folder).
  std::error_code ec;
  // (absolute first: weakly_canonical leaves a relative path of a file not yet written as is)
  const std::filesystem::path mesh =
      std::filesystem::weakly_canonical(std::filesystem::absolute(object.file, ec), ec);
  const std::filesystem::path folder =
      std::filesystem::weakly_canonical(std::filesystem::absolute(plan_file, ec), ec).parent_path();
  std::filesystem::path relative = mesh.lexically_relative(folder);
  if (ec || mesh.empty() || folder.empty()) {
    record.path = std::filesystem::absolute(object.file).lexically_normal().generic_string();
  } else {
    record.path = relative.empty() ? mesh.generic_string() : relative.generic_string();
  }
  return record;
}

void CheckPlanAgainstHand(const model::GraspPlan& plan, const model::Hand& hand,
                          std::string_view source) {
  const std::string hand_name = "hand '" + hand.name() + "'";
  for (std::size_t i = 0; i < plan.fingers.size(); ++i) {
    const std::string& name = plan.fingers[i].name;
    if (!hand.FindFinger(name)) {
      std::string known;
      for (const model::Finger& f : hand.fingers()) known += (known.empty() ? "" : ", ") + f.name;
      Fail(source, "fingers[" + std::to_string(i) + "].name",
           Quote(name) + " is not a finger of " + hand_name + " (its fingers: " + known + ")");
    }
  }
  std::vector<bool> given(hand.num_coordinates(), false);
  for (const auto& [joint_name, value] : plan.preshape) {
    const std::string path = PreshapePath(joint_name);
    const std::optional<int> joint_index = hand.FindJoint(joint_name);
    if (!joint_index) Fail(source, path, "no joint " + Quote(joint_name) + " in " + hand_name);
    const model::Joint& joint = hand.joints()[*joint_index];
    if (joint.type == model::JointType::kFixed) {
      Fail(source, path,
           "joint " + Quote(joint_name) + " of " + hand_name +
               " is fixed; the preshape gives actuated joints only");
    }
    if (joint.is_mimic) {
      Fail(source, path,
           "joint " + Quote(joint_name) + " of " + hand_name + " is coupled to " +
               Quote(hand.coordinate_joint(joint.coordinate).name) +
               " (mimic); the preshape gives actuated joints only");
    }
    const int k = joint.coordinate;
    if (given[k]) Fail(source, path, "joint " + Quote(joint_name) + " is given twice");
    given[k] = true;
    if (!std::isfinite(value)) Fail(source, path, "must be finite, got " + Shortest(value));
    if (value < hand.lower_limits()[k] || value > hand.upper_limits()[k]) {
      Fail(source, path,
           Shortest(value) + " is outside the limits [" + Short(hand.lower_limits()[k]) + ", " +
               Short(hand.upper_limits()[k]) + "] of joint " + Quote(joint_name) + " of " +
               hand_name);
    }
    for (const model::Joint& coupled : hand.joints()) {
      if (!coupled.is_mimic || coupled.coordinate != k) continue;
      const double theta = coupled.mimic_multiplier * value + coupled.mimic_offset;
      if (theta < coupled.lower || theta > coupled.upper) {
        Fail(source, path,
             Shortest(value) + " puts the coupled joint " + Quote(coupled.name) + " at " +
                 Shortest(theta) + ", outside its limits [" + Short(coupled.lower) + ", " +
                 Short(coupled.upper) + "] (" + hand_name + ")");
      }
    }
  }
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    if (!given[k]) {
      Fail(source, "preshape",
           "actuated joint " + Quote(hand.coordinate_joint(k).name) + " of " + hand_name +
               " is missing (the preshape must give every actuated joint)");
    }
  }
}

std::vector<std::string> HandChanges(const model::GraspPlan& plan, const LoadedHand& hand,
                                     std::string_view source) {
  const auto short_hash = [](const std::string& h) { return h.substr(0, 12) + "…"; };
  std::vector<std::string> out;
  const std::string made = "plan '" + std::string(source) + "' was made ";
  if (plan.hand.sha256 != hand.sha256) {
    out.push_back(made + "for hand '" + plan.hand.name + "' with URDF SHA-256 " +
                  short_hash(plan.hand.sha256) + ", the hand loaded now ('" + hand.name +
                  "') has " + short_hash(hand.sha256) + ": its geometry or joints may differ");
  }
  if (!plan.hand.traits_sha256.empty()) {
    const std::string now = model::HandTraitsSha256(hand.hand.traits());
    if (now != plan.hand.traits_sha256) {
      out.push_back(made + "with the traits of hand '" + plan.hand.name + "' hashing to " +
                    short_hash(plan.hand.traits_sha256) + ", the traits loaded now (" +
                    hand.hand.traits().source + ") hash to " + short_hash(now) +
                    ": its thumb, torque sensing or noise, bus or position resolution differ");
    }
  }
  return out;
}

}  // namespace vsg::datasets
