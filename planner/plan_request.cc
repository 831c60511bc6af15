// PlanRequest validation and the planner's enum names (planner/plan.h).

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/format.h"
#include "model/validate.h"
#include "planner/plan.h"

namespace vsg::planner {
namespace {

void PlacementError(const char* field, double value, const char* rule) {
  throw std::invalid_argument("PlanRequest: placement." + std::string(field) + " = " +
                              model::FormatG(value, 3) + " must be " + rule);
}

}  // namespace

void PlacementRequest::Validate() const {
  if (contact_height_m && (!std::isfinite(*contact_height_m) || *contact_height_m <= 0.0)) {
    PlacementError("contact_height_m", *contact_height_m, "finite and positive (above the table)");
  }
  if (pitch_rad && (!std::isfinite(*pitch_rad) || std::abs(*pitch_rad) > 0.5 * std::numbers::pi)) {
    PlacementError("pitch_rad", *pitch_rad, "finite and within ±π/2");
  }
  if (standoff_m && (!std::isfinite(*standoff_m) || std::abs(*standoff_m) > 0.5)) {
    PlacementError("standoff_m", *standoff_m, "finite and within ±0.5 m");
  }
  if (yaw_rad && !std::isfinite(*yaw_rad)) PlacementError("yaw_rad", *yaw_rad, "finite");
  if (!std::isfinite(height_tolerance_m) || height_tolerance_m <= 0.0 ||
      height_tolerance_m > 0.05) {
    PlacementError("height_tolerance_m", height_tolerance_m, "in (0, 0.05] m");
  }
  if (!std::isfinite(angle_tolerance_rad) || angle_tolerance_rad <= 0.0 ||
      angle_tolerance_rad > std::numbers::pi) {
    PlacementError("angle_tolerance_rad", angle_tolerance_rad, "in (0, π] rad");
  }
  if (!std::isfinite(standoff_tolerance_m) || standoff_tolerance_m <= 0.0 ||
      standoff_tolerance_m > 0.05) {
    PlacementError("standoff_tolerance_m", standoff_tolerance_m, "in (0, 0.05] m");
  }
}

std::string_view ToString(PlanStatus status) { return kPlanStatusNames.Name(status); }

std::string_view ToString(FingerForm form) { return kFingerFormNames.Name(form); }

FingerForm FingerFormFromString(std::string_view text) {
  if (const std::optional<FingerForm> f = kFingerFormNames.Find(text)) return *f;
  throw std::invalid_argument("finger form '" + std::string(text) + "': expected one of " +
                              kFingerFormNames.List());
}

std::optional<model::Approach> ApproachRequestFromString(std::string_view text) {
  if (text == "auto") return std::nullopt;
  if (const std::optional<model::Approach> a = model::kApproachNames.Find(text)) return a;
  throw std::invalid_argument("approach '" + std::string(text) + "': expected one of auto, " +
                              model::kApproachNames.List());
}

void PlanRequest::Validate() const {
  if (friction) model::RequirePositive("PlanRequest", "friction", *friction);
  if (!std::isfinite(max_opening_m) || max_opening_m < 0.0) {
    throw std::invalid_argument("PlanRequest: max_opening_m = " + model::FormatG(max_opening_m, 3) +
                                " must be finite and non-negative (0: measured)");
  }
  springs.Validate();
  fingertip_paths.Validate();
  placement.Validate();
  model::RequirePositive("PlanRequest", "ik_tolerance_m", ik_tolerance_m);
  if (ik_tolerance_m > 0.001) {
    throw std::invalid_argument(
        "PlanRequest: ik_tolerance_m = " + model::FormatG(ik_tolerance_m, 3) +
        " must be at most 0.001 (1 mm)");
  }
  model::RequirePositive("PlanRequest", "preshape_clearance_m", preshape_clearance_m);
  if (preshape_clearance_m > 0.1) {
    throw std::invalid_argument(
        "PlanRequest: preshape_clearance_m = " + model::FormatG(preshape_clearance_m, 3) +
        " must be at most 0.1 (100 mm)");
  }
  model::RequirePositive("PlanRequest", "min_back_off_m", min_back_off_m);
  if (min_back_off_m > preshape_clearance_m) {
    throw std::invalid_argument(
        "PlanRequest: min_back_off_m = " + model::FormatG(min_back_off_m, 3) +
        " must not exceed preshape_clearance_m = " + model::FormatG(preshape_clearance_m, 3));
  }
  if (!std::isfinite(min_finger_clearance_m) || min_finger_clearance_m < 0.0) {
    throw std::invalid_argument(
        "PlanRequest: min_finger_clearance_m = " + model::FormatG(min_finger_clearance_m, 3) +
        " must be finite and non-negative");
  }
  model::RequirePositive("PlanRequest", "arm_approach_distance_m", arm_approach_distance_m);
  model::RequirePositive("PlanRequest", "arm_approach_duration_s", arm_approach_duration_s);
  model::RequirePositive("PlanRequest", "transit_rise_m", transit_rise_m);
  arm_transit.Validate();
  if (arm_start_position_W_m && !arm_start_position_W_m->allFinite()) {
    throw std::invalid_argument("PlanRequest: arm_start_position_W_m must be finite");
  }
  if (arm_start_orientation_W && (!arm_start_orientation_W->coeffs().allFinite() ||
                                  std::abs(arm_start_orientation_W->norm() - 1.0) > 1e-6)) {
    throw std::invalid_argument(
        "PlanRequest: arm_start_orientation_W must be a unit quaternion (norm within 1e-6 of 1)");
  }
  if (max_checked_candidates < 1 || feasible_candidates_compared < 1 ||
      requested_form_checked_candidates < 1) {
    throw std::invalid_argument(
        "PlanRequest: max_checked_candidates, requested_form_checked_candidates and "
        "feasible_candidates_compared must be at least 1");
  }
  model::RequirePositive("PlanRequest", "timeout_s", timeout_s);
  if (planner_version.empty()) throw std::invalid_argument("PlanRequest: planner_version is empty");
}

}  // namespace vsg::planner
