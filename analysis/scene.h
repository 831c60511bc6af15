#pragma once
/// @file
/// The scene of a coverage sweep as a report draws it (paper Fig. 5): the object's outline seen
/// from above at its expected place, the planned fingertip contacts and approach directions,
/// and the error grid, as JSON stored with the sweep (SweepInfo::scene_json).

#include <array>
#include <string>
#include <vector>

#include "analysis/sweep.h"
#include "model/grasp_plan.h"
#include "model/object.h"

namespace vsg::analysis {

/// The scene JSON of a sweep of `plan` on `object` over `grid`:
/// `{"hand": NAME, "object": NAME, "controllers": ["adaptive","non_adaptive"],
///   "object_footprint_m": [[x,y],...], "fingertips": [{"finger": NAME, "contact_m": [x,y,z],
///   "approach_m": [x,y,z]}, ...], "grid": {GridSpec fields}}`.
/// Frame: world axes (z up) with the origin at the expected object position
/// p_WO = (X_WH_grasp · X_HO).translation(), the frame of the error grid, metres.
/// object_footprint_m is the convex hull of the object's mesh vertices projected on x/y at the
/// expected pose. contact_m is the planned contact point; approach_m the unit direction from
/// the first to the last point of the finger's planned approach path (the contact normal when
/// the path does not move). Names come from the plan (plan.hand.name, plan.object.name).
/// Numbers are written in the shortest form that reads back to the same double.
/// @throws std::invalid_argument if the grid is invalid or the object mesh has no vertices.
[[nodiscard]] std::string MakeSceneJson(const model::GraspPlan& plan, const model::Object& object,
                                        const GridSpec& grid);

/// The "grid" object of the scene JSON: {"range_x_m", "range_y_m", "step_m", "yaw_rad": [...],
/// "trials_per_cell", "base_seed", "refine_levels"}.
[[nodiscard]] std::string GridJson(const GridSpec& grid);

/// `text` as a JSON string literal (quotes, backslash and control characters escaped).
[[nodiscard]] std::string JsonString(const std::string& text);

/// `value` as a JSON number in the shortest round-trip form. @throws std::invalid_argument
/// for a non-finite value (JSON has none).
[[nodiscard]] std::string JsonNumber(double value);

}  // namespace vsg::analysis
