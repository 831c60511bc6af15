// PlanRequest validation and the planner's enum names (planner/plan.h).

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planner/plan.h"

namespace vsg::planner {
namespace {

std::string Num(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream s;
    s << "PlanRequest: " << field << " = " << value << " must be finite and positive";
    throw std::invalid_argument(s.str());
  }
}

void PlacementError(const char* field, double value, const char* rule) {
  throw std::invalid_argument("PlanRequest: placement." + std::string(field) + " = " + Num(value) +
                              " must be " + rule);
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
  for (FingerForm f :
       {FingerForm::kAuto, FingerForm::kTwo, FingerForm::kThree, FingerForm::kFive}) {
    if (text == ToString(f)) return f;
  }
  throw std::invalid_argument("finger form '" + std::string(text) +
                              "': expected one of auto, 2, 3, 5");
}

std::optional<model::Approach> ApproachRequestFromString(std::string_view text) {
  if (text == "auto") return std::nullopt;
  if (const std::optional<model::Approach> a = model::kApproachNames.Find(text)) return a;
  throw std::invalid_argument("approach '" + std::string(text) + "': expected one of auto, " +
                              model::kApproachNames.List());
}

void PlanRequest::Validate() const {
  if (friction) RequirePositive("friction", *friction);
  if (!std::isfinite(max_opening_m) || max_opening_m < 0.0) {
    throw std::invalid_argument("PlanRequest: max_opening_m = " + Num(max_opening_m) +
                                " must be finite and non-negative (0: measured)");
  }
  springs.Validate();
  fingertip_paths.Validate();
  placement.Validate();
  RequirePositive("ik_tolerance_m", ik_tolerance_m);
  if (ik_tolerance_m > 0.001) {
    throw std::invalid_argument("PlanRequest: ik_tolerance_m = " + Num(ik_tolerance_m) +
                                " must be at most 0.001 (1 mm)");
  }
  RequirePositive("preshape_clearance_m", preshape_clearance_m);
  if (preshape_clearance_m > 0.1) {
    throw std::invalid_argument("PlanRequest: preshape_clearance_m = " + Num(preshape_clearance_m) +
                                " must be at most 0.1 (100 mm)");
  }
  RequirePositive("min_back_off_m", min_back_off_m);
  if (min_back_off_m > preshape_clearance_m) {
    throw std::invalid_argument(
        "PlanRequest: min_back_off_m = " + Num(min_back_off_m) +
        " must not exceed preshape_clearance_m = " + Num(preshape_clearance_m));
  }
  if (!std::isfinite(min_finger_clearance_m) || min_finger_clearance_m < 0.0) {
    throw std::invalid_argument("PlanRequest: min_finger_clearance_m = " +
                                Num(min_finger_clearance_m) + " must be finite and non-negative");
  }
  RequirePositive("arm_approach_distance_m", arm_approach_distance_m);
  RequirePositive("arm_approach_duration_s", arm_approach_duration_s);
  RequirePositive("transit_rise_m", transit_rise_m);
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
  RequirePositive("timeout_s", timeout_s);
  if (planner_version.empty()) throw std::invalid_argument("PlanRequest: planner_version is empty");
}

}  // namespace vsg::planner
