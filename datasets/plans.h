#pragma once
/// @file
/// The built-in example grasp plans (compiled into the library from datasets/plans/**.json),
/// loading a plan by built-in name or from a JSON file, and checking a plan against the hand it
/// is run with.
///
/// Built-in names have the form "builtin:<hand>/<object>/<set-up>", e.g.
/// "builtin:dlr-hit-ii/glue-stick/3-finger-top": the file datasets/plans/<hand>/<object>/
/// <set-up>.json of the source tree: the planner's output for the requests in
/// datasets/plan_requests/ (the target vsgrasp_update_builtin_plans writes those files).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "datasets/catalogue.h"
#include "model/grasp_plan.h"
#include "model/hand.h"

namespace vsg::datasets {

/// Prefix of the built-in plan names.
inline constexpr std::string_view kBuiltinPlanPrefix = "builtin:";

/// Names of the built-in plans, prefix included ("builtin:dlr-hit-ii/glue-stick/2-finger-top",
/// …), sorted.
std::vector<std::string> BuiltinPlanNames();

/// JSON text of a built-in plan (name with or without the "builtin:" prefix).
/// @throws std::invalid_argument for an unknown name, listing the built-in ones.
std::string_view BuiltinPlanJson(std::string_view name);

/// A loaded plan with the identity of the bytes it came from.
struct LoadedPlan {
  model::GraspPlan plan;
  std::string name;    ///< the built-in name ("builtin:…"), or the path as given
  std::string sha256;  ///< lowercase hex SHA-256 of the JSON bytes
  std::filesystem::path file{};  ///< the plan file as given; empty for a built-in plan
};

/// Loads a built-in plan ("builtin:<hand>/<object>/<set-up>") or a plan JSON file, and checks
/// it with model::GraspPlanFromJson (the schema and the plan's own consistency rules).
/// @throws std::invalid_argument "plan 'NAME': …" for an unknown built-in (listing the known
///         ones), a missing or unreadable file, and every schema violation (naming the field).
LoadedPlan LoadPlan(std::string_view name_or_path);

/// The object a loaded plan was made for, found from any working folder and checked by hash:
/// - `object.path` (schema version 2): the mesh at that path, relative to the folder of the
///   plan file (of the working folder for a built-in plan);
/// - else a built-in object named `object.name`;
/// - else (a version-1 plan naming a mesh file) `object.name` beside the plan file, then
///   relative to the working folder.
/// A mesh file's SHA-256 must equal `object.sha256`. `options` as for LoadObject.
/// @throws std::invalid_argument naming the plan and the mesh path: "plan 'P': object.path:
///         mesh 'M': no such file (…)", "plan 'P': object.sha256: mesh 'M' has SHA-256 …, the
///         plan was made for …", and LoadObject's messages for an invalid mesh.
LoadedObject LoadPlanObject(const LoadedPlan& plan, const ObjectOptions& options = {});

/// The object record a plan written to `plan_file` keeps for `object`: its name and hash, and
/// for a mesh file its path relative to the folder of `plan_file` ('/'-separated; absolute
/// when the two share no root).
model::PlannedAsset PlanObjectRecord(const LoadedObject& object,
                                     const std::filesystem::path& plan_file);

/// Checks what model::ValidateGraspPlan cannot without the hand: every planned finger is a
/// finger of `hand`; every preshape entry names an actuated joint of `hand` (not a coupled or
/// fixed one) and lies within its limits, and puts every joint coupled to it within that
/// joint's limits; every actuated joint of `hand` is given. `source` names the plan in
/// messages.
/// @throws std::invalid_argument "plan 'SOURCE': FIELD: RULE" at the first violation, e.g.
///         `plan 'p.json': preshape.index_j1: 1.6 is outside the limits
///         [0.0872664626, 1.4835298642] of joint "index_j1" of hand 'dlr-hit-ii'` (keys that are
///         not plain identifiers are quoted: `preshape["joint 1"]`, as in
///         model::GraspPlanFromJson).
void CheckPlanAgainstHand(const model::GraspPlan& plan, const model::Hand& hand,
                          std::string_view source);

/// What differs between the hand a plan was made for and `hand`, the one loaded to run it: one
/// message per differing hash, the URDF's (`hand.sha256`) and the traits' (`hand.traits_sha256`,
/// model::HandTraitsSha256; not compared when the plan does not record it), each naming the plan
/// (`source`), the hand and both hashes' first 12 characters, e.g. `plan 'p.json' was made
/// with the traits of hand 'h.urdf' hashing to 3f2a…, the traits loaded now (h.traits.json) hash
/// to 9c41…: its thumb, torque sensing or noise, bus or position resolution differ`. Empty: the
/// same hand. `simulate` and `coverage` print them as warnings; `execute` refuses the plan.
std::vector<std::string> HandChanges(const model::GraspPlan& plan, const LoadedHand& hand,
                                     std::string_view source);

}  // namespace vsg::datasets
