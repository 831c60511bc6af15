#pragma once
/// @file
/// `vsgrasp quality CONTACTS.json [--json]`: the Ferrari–Canny ε, the volume of the grasp wrench
/// space and force closure of a set of contacts read from a JSON file.
///
/// Input (every field required unless marked; unknown or repeated fields are rejected):
/// @code{.json}
/// {
///   "friction": 0.5,                 // μ > 0
///   "cone_edges": 8,                 // m ≥ 3, an integer
///   "torque_scale_m": 0.05,          // ρ > 0 [m]
///   "center_of_mass_m": [0, 0, 0],   // [m]
///   "wrench_dims": ["fx", "fy", "fz", "tx", "ty", "tz"],  // optional, default all six
///   "contacts": [
///     {"position_m": [0.05, 0, 0], "normal": [-1, 0, 0], "tangent": [0, 1, 0]}
///   ]
/// }
/// @endcode
/// Normals are unit vectors into the object, tangents unit vectors perpendicular to them; all
/// in one frame with the centre of mass.

#include <ostream>
#include <string>

namespace vsg::cli {

/// Reads `contacts_json_path`, evaluates planner::CalcGraspQuality (ε and volume) and prints
/// `epsilon`, `volume`, `force_closure` and `convention` to `out`, as text or (with
/// `json_output`) as one JSON object.
/// @return 0 on success; 3 when the file cannot be read or is not valid input (the message on
///         `err` names the file, the field and the rule); 1 on an internal error.
/// @note not real-time safe
int RunQualityCommand(const std::string& contacts_json_path, bool json_output, std::ostream& out,
                      std::ostream& err);

}  // namespace vsg::cli
