#pragma once
/// @file
/// The built-in example grasp plans (compiled into the library from datasets/plans/**.json),
/// loading a plan by built-in name or from a JSON file, and checking a plan against the hand it
/// is run with.
///
/// Built-in names have the form "builtin:<hand>/<object>/<set-up>", e.g.
/// "builtin:dlr-hit-ii/glue-stick/3-finger-top": the file datasets/plans/<hand>/<object>/
/// <set-up>.json of the source tree. tools/make_example_plans.cc writes those files.

#include <string>
#include <string_view>
#include <vector>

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
};

/// Loads a built-in plan ("builtin:<hand>/<object>/<set-up>") or a plan JSON file, and checks
/// it with model::GraspPlanFromJson (the schema and the plan's own consistency rules).
/// @throws std::invalid_argument "plan 'NAME': …" for an unknown built-in (listing the known
///         ones), a missing or unreadable file, and every schema violation (naming the field).
LoadedPlan LoadPlan(std::string_view name_or_path);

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

}  // namespace vsg::datasets
