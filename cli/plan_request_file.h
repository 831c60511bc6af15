#pragma once
/// @file
/// Plan request files: what `vsgrasp plan --request FILE` plans, as data. The built-in plans
/// (datasets/plans/<hand>/<object>/<set-up>.json) are the planner's output for the requests in
/// datasets/plan_requests/<hand>/<object>/<set-up>.json; `cmake --build B --target
/// vsgrasp_update_builtin_plans` runs `vsgrasp plan --request` on each of them (tools/).
///
/// Format (JSON object, SI units; every field but `schema`, `hand` and `object` optional, the
/// defaults those of `vsgrasp plan` and planner::PlanRequest):
///
///     {
///       "schema": "vsgrasp.plan_request/1",
///       "hand": "dlr-hit-ii",             // built-in name, or a URDF path
///       "object": "glue-stick",           // built-in name, or a mesh path
///       "fingers": "3",                   // "auto", "2", "3", "5" (or the number)
///       "approach": "top",                // "auto", "top", "side"
///       "friction": 0.5,                  // μ (> 0), default the object's
///       "mass_kg": 0.04,                  // (> 0), default the object's
///       "density_kg_per_m3": 500,         // mesh files without a mass (> 0)
///       "damping_ratio": 1.0,             // thumb-spring ζ (> 0) instead of the fixed damping
///       "preshape_clearance_m": 0.035,    // (0, 0.1]
///       "timeout_s": 600,                 // wall-clock planning budget (> 0, ≤ 86400)
///       "plan_arm_transit": true,
///       "open_in_joint_space": true,      // PlanRequest::open_in_joint_space (default false)
///       "margin_rest_lengths": true,      // SpringRequest::margin_rest_lengths (default false)
///       "placement": {                    // planner::PlacementRequest: pins of the search
///         "contact_height_m": 0.075, "pitch_rad": 0, "standoff_m": 0.17, "yaw_rad": 0,
///         "height_tolerance_m": 0.003, "angle_tolerance_rad": 0.09, "standoff_tolerance_m": 0.004
///       },
///       "note": "why this request (free text; not used by the planner)"
///     }
///
/// A hand or object that is not a built-in name is a path relative to the folder of the
/// request file (absolute paths as they are), so a request travels with its mesh.

#include <filesystem>
#include <string>

#include "cli/plan_command.h"

namespace vsg::cli {

/// Reads `path` into `options` (the fields the file gives; the others keep their values),
/// checking every element's type and range.
/// @throws std::invalid_argument "request 'PATH': ELEMENT: RULE" for an unreadable file,
///         malformed JSON, a wrong schema, an unknown field (listing the known ones), a value
///         of the wrong type or out of range.
void ReadPlanRequestFile(const std::filesystem::path& path, PlanOptions* options);

/// The same for JSON text; `source` names it in messages and `base_dir` is the folder that
/// relative hand/object paths are resolved against.
void ParsePlanRequest(const std::string& text, const std::string& source,
                      const std::filesystem::path& base_dir, PlanOptions* options);

}  // namespace vsg::cli
