#include "planner/placement_centre.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "planner/fingertip_touch.h"

namespace vsg::planner {

using Eigen::Vector3d;

namespace {

void Validate(const CentreOfMassChordQuery& q) {
  auto bad = [](const std::string& field, const std::string& rule) {
    return std::invalid_argument("CentreOfMassChordQuery: " + field + " must be " + rule);
  };
  if (q.directions < 1) throw bad("directions", ">= 1");
  for (const auto* offsets : {&q.height_offsets_m, &q.lateral_offsets_m}) {
    const std::string name =
        offsets == &q.height_offsets_m ? "height_offsets_m" : "lateral_offsets_m";
    if (offsets->empty()) throw bad(name, "non-empty");
    for (double o : *offsets) {
      if (!std::isfinite(o)) throw bad(name, "finite");
    }
  }
  if (!(q.sphere_radius_m > 0.0) || !std::isfinite(q.sphere_radius_m)) {
    throw bad("sphere_radius_m", "finite and > 0");
  }
  if (!(q.min_width_m >= 0.0) || !(q.max_width_m >= q.min_width_m) ||
      !std::isfinite(q.max_width_m)) {
    throw bad("min_width_m, max_width_m", "finite with 0 <= min_width_m <= max_width_m");
  }
  if (!(q.max_cone_angle_rad > 0.0) || !(q.max_cone_angle_rad < 0.5 * std::numbers::pi)) {
    throw bad("max_cone_angle_rad", "in (0, pi/2)");
  }
}

}  // namespace

std::vector<GraspLine> FindCentreOfMassChords(const ObjectGeometry& geometry,
                                              const Vector3d& com_O_m,
                                              const CentreOfMassChordQuery& query) {
  if (!com_O_m.allFinite()) {
    throw std::invalid_argument("FindCentreOfMassChords: the centre of mass is not finite");
  }
  Validate(query);
  const double r = query.sphere_radius_m;
  const double cos_max = std::cos(query.max_cone_angle_rad);
  std::vector<GraspLine> out;
  for (double dz : query.height_offsets_m) {
    for (double lateral : query.lateral_offsets_m) {
      for (int k = 0; k < query.directions; ++k) {
        const double a = std::numbers::pi * k / query.directions;
        const Vector3d d(std::cos(a), std::sin(a), 0.0);
        const Vector3d across(-d.y(), d.x(), 0.0);
        const Vector3d p = com_O_m + dz * Vector3d::UnitZ() + lateral * across;
        if (!geometry.Contains(p)) continue;
        // From inside, the first surface each way is where the chord leaves the part.
        const std::optional<RayHit> ahead = geometry.CastRay(p, d);
        const std::optional<RayHit> behind = geometry.CastRay(p, -d);
        if (!ahead || !behind || ahead->entering || behind->entering) continue;
        // A fingertip sphere closing along the chord onto each end: from 5 mm beyond its radius
        // outside the end, at most to 5 mm inside it (a rest farther in is another surface).
        auto rest = [&](const RayHit& end, const Vector3d& closing) {
          return TouchFingertip(geometry, end.p_O_m - (r + 0.005) * closing, closing, r,
                                r + 0.010);
        };
        const std::optional<FingertipTouch> entry = rest(*behind, d);
        const std::optional<FingertipTouch> exit = rest(*ahead, -d);
        if (!entry || !exit) continue;
        const std::optional<GraspLine> line =
            MakeGraspLine(entry->contact_O_m, entry->normal_out_O, exit->contact_O_m,
                          exit->normal_out_O, cos_max);
        if (!line || line->width_m < query.min_width_m || line->width_m > query.max_width_m) {
          continue;
        }
        out.push_back(*line);
      }
    }
  }
  return out;
}

}  // namespace vsg::planner
