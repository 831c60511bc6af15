#include "analysis/sweep.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/format.h"
#include "sim/trial.h"

namespace vsg::analysis {
namespace internal {
namespace {

// Shortest text that reads back to the same double.
// Number of steps from 0 to range, checking that range is a whole multiple of step.
int StepsTo(double range_m, double step_m, const char* field) {
  const double steps = range_m / step_m;
  const double rounded = std::round(steps);
  if (std::abs(steps - rounded) > 1e-6 * std::max(1.0, rounded)) {
    throw std::invalid_argument(
        "grid: " + std::string(field) + " = " + model::FormatShortest(range_m) +
        " m is not a whole multiple of step_m = " + model::FormatShortest(step_m) +
        " m (the zero-error cell must be a cell centre)");
  }
  return static_cast<int>(rounded);
}

std::string TrialName(const TrialSpec& spec) {
  return "trial (cell " + std::to_string(spec.cell_index) + ", trial " +
         std::to_string(spec.trial_index) + ", " + std::string(ToString(spec.controller)) + ")";
}

}  // namespace
}  // namespace internal

Controller ControllerFromString(std::string_view text) {
  if (const std::optional<Controller> c = executor::kStrategyNames.Find(text)) return *c;
  throw std::invalid_argument("controller '" + std::string(text) + "' is unknown, expected " +
                              executor::kStrategyNames.List());
}

void GridSpec::Validate() const {
  auto check_range = [](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument("grid: " + std::string(field) + " = " + model::FormatShortest(v) +
                                  ", must be finite and >= 0");
    }
  };
  check_range(range_x_m, "range_x_m");
  check_range(range_y_m, "range_y_m");
  if (!std::isfinite(step_m) || step_m <= 0.0) {
    throw std::invalid_argument("grid: step_m = " + model::FormatShortest(step_m) +
                                ", must be finite and > 0");
  }
  const double nx = 2.0 * internal::StepsTo(range_x_m, step_m, "range_x_m") + 1.0;
  const double ny = 2.0 * internal::StepsTo(range_y_m, step_m, "range_y_m") + 1.0;
  if (yaw_rad.empty()) {
    throw std::invalid_argument("grid: yaw_rad is empty, give at least one yaw (0 for none)");
  }
  for (std::size_t i = 0; i < yaw_rad.size(); ++i) {
    if (!std::isfinite(yaw_rad[i])) {
      throw std::invalid_argument("grid: yaw_rad[" + std::to_string(i) +
                                  "] = " + model::FormatShortest(yaw_rad[i]) + ", must be finite");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (yaw_rad[j] == yaw_rad[i]) {
        throw std::invalid_argument(
            "grid: yaw_rad[" + std::to_string(i) + "] = " + model::FormatShortest(yaw_rad[i]) +
            " repeats yaw_rad[" + std::to_string(j) + "], yaw values must be distinct");
      }
    }
  }
  if (nx * ny * static_cast<double>(yaw_rad.size()) > kMaxGridCells) {
    throw std::invalid_argument("grid: " + model::FormatShortest(nx) + " x " +
                                model::FormatShortest(ny) + " x " + std::to_string(yaw_rad.size()) +
                                " cells exceed the limit of " + std::to_string(kMaxGridCells));
  }
  if (refine_levels < 0 || refine_levels > 8) {
    throw std::invalid_argument("grid: refine_levels = " + std::to_string(refine_levels) +
                                ", must be in 0 ... 8");
  }
  if (refine_levels > 0) {
    const int unit = 1 << refine_levels;
    const int hx = internal::StepsTo(range_x_m, step_m, "range_x_m");
    const int hy = internal::StepsTo(range_y_m, step_m, "range_y_m");
    if (hx % unit != 0 || hy % unit != 0) {
      throw std::invalid_argument(
          "grid: with refine_levels = " + std::to_string(refine_levels) +
          " the ranges must be whole multiples of the coarse step " +
          model::FormatShortest(unit * step_m) +
          " m (2^refine_levels x step_m), got range_x_m = " + model::FormatShortest(range_x_m) +
          " m and range_y_m = " + model::FormatShortest(range_y_m) + " m");
    }
  }
  if (trials_per_cell < 1) {
    throw std::invalid_argument("grid: trials_per_cell = " + std::to_string(trials_per_cell) +
                                ", must be >= 1");
  }
}

int GridSpec::cells_x() const { return 2 * static_cast<int>(std::round(range_x_m / step_m)) + 1; }
int GridSpec::cells_y() const { return 2 * static_cast<int>(std::round(range_y_m / step_m)) + 1; }
int GridSpec::cell_count() const {
  return cells_x() * cells_y() * static_cast<int>(yaw_rad.size());
}

std::vector<Cell> MakeCells(const GridSpec& grid) {
  grid.Validate();
  const int nx = grid.cells_x();
  const int ny = grid.cells_y();
  const int hx = (nx - 1) / 2;
  const int hy = (ny - 1) / 2;
  std::vector<Cell> cells;
  cells.reserve(static_cast<std::size_t>(grid.cell_count()));
  for (int iyaw = 0; iyaw < static_cast<int>(grid.yaw_rad.size()); ++iyaw) {
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        Cell c;
        c.index = static_cast<int>(cells.size());
        c.ix = ix;
        c.iy = iy;
        c.iyaw = iyaw;
        c.error_x_m = (ix - hx) * grid.step_m;
        c.error_y_m = (iy - hy) * grid.step_m;
        c.yaw_rad = grid.yaw_rad[static_cast<std::size_t>(iyaw)];
        c.area_m2 = grid.step_m * grid.step_m;
        cells.push_back(c);
      }
    }
  }
  return cells;
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t TrialSeed(std::uint64_t base_seed, int cell_index, int trial_index) {
  const std::uint64_t key = (static_cast<std::uint64_t>(cell_index) << 32) |
                            static_cast<std::uint64_t>(static_cast<std::uint32_t>(trial_index));
  return SplitMix64(base_seed + key);
}

std::vector<TrialSpec> EnumerateTrials(const std::string& plan_sha256, const GridSpec& grid) {
  const bool hex =
      plan_sha256.size() == 64 && std::all_of(plan_sha256.begin(), plan_sha256.end(), [](char ch) {
        return (ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f');
      });
  if (!hex) {
    throw std::invalid_argument("plan hash '" + plan_sha256 +
                                "' is not a SHA-256 digest (64 lower-case hex digits)");
  }
  const std::vector<Cell> cells = MakeCells(grid);
  std::vector<TrialSpec> specs;
  specs.reserve(cells.size() * static_cast<std::size_t>(grid.trials_per_cell) * 2);
  for (const Cell& cell : cells) {
    for (int t = 0; t < grid.trials_per_cell; ++t) {
      for (Controller controller : kBothControllers) {
        TrialSpec s;
        s.plan_sha256 = plan_sha256;
        s.controller = controller;
        s.trial.error_x_m = cell.error_x_m;
        s.trial.error_y_m = cell.error_y_m;
        s.trial.error_yaw_rad = cell.yaw_rad;
        s.trial.seed = TrialSeed(grid.base_seed, cell.index, t);
        s.cell_index = cell.index;
        s.trial_index = t;
        specs.push_back(std::move(s));
      }
    }
  }
  return specs;
}

void ValidateRecord(const TrialRecord& r) {
  const std::string who = internal::TrialName(r.spec);
  auto fail = [&](const std::string& what) { throw std::invalid_argument(who + ": " + what); };
  if (!sim::kTrialOutcomeNames.Find(r.outcome)) {
    fail("outcome '" + r.outcome + "' is unknown");
  }
  if (r.success != (r.outcome == "success")) {
    fail("success = " + std::string(r.success ? "true" : "false") + " contradicts outcome '" +
         r.outcome + "'");
  }
  auto finite = [&](double v, const char* field) {
    if (!std::isfinite(v))
      fail(std::string(field) + " = " + model::FormatShortest(v) + " is not finite");
  };
  auto non_negative = [&](double v, const char* field) {
    finite(v, field);
    if (v < 0.0) fail(std::string(field) + " = " + model::FormatShortest(v) + ", must be >= 0");
  };
  finite(r.spec.trial.error_x_m, "error_x_m");
  finite(r.spec.trial.error_y_m, "error_y_m");
  finite(r.spec.trial.error_yaw_rad, "yaw_rad");
  if (r.spec.cell_index < 0 || r.spec.trial_index < 0) fail("cell and trial index must be >= 0");
  if (r.first_contact_finger < -1) {
    fail("first_contact_finger = " + std::to_string(r.first_contact_finger) + ", must be >= -1");
  }
  non_negative(r.first_contact_time_s, "first_contact_time_s");
  non_negative(r.first_touch_time_s, "first_touch_time_s");
  non_negative(r.displacement_at_detection_m, "displacement_at_detection_m");
  non_negative(r.displacement_before_lift_m, "displacement_before_lift_m");
  for (double f : r.peak_force_N) non_negative(f, "peak_force_N");
  non_negative(r.sim_time_s, "sim_time_s");
  non_negative(r.wall_time_s, "wall_time_s");
  non_negative(r.friction, "friction");
  non_negative(r.mass_kg, "mass_kg");
  non_negative(r.sensor_noise_N_m, "sensor_noise_N_m");
  non_negative(r.pose_noise_m, "pose_noise_m");
  constexpr int kAllHeld = (1 << 6) - 1;
  if (!r.disturb_tested) {
    if (r.disturb_passed || r.disturb_held_mask != 0 || !r.disturb_displacement_m.empty()) {
      fail(
          "disturb_passed, disturb_held_mask and disturb_displacement_m must be empty when "
          "disturb_tested is false");
    }
    return;
  }
  if (!r.success)
    fail("disturb_tested is true but the trial did not succeed (outcome '" + r.outcome +
         "'): only successful lifts are disturbed");
  if (r.disturb_displacement_m.size() != 6) {
    fail("disturb_displacement_m has " + std::to_string(r.disturb_displacement_m.size()) +
         " entries, expected 6 (+x, -x, +y, -y, +z, -z)");
  }
  for (double d : r.disturb_displacement_m) {
    finite(d, "disturb_displacement_m");
    if (d < 0.0 && d != -1.0) {
      fail("disturb_displacement_m = " + model::FormatShortest(d) +
           ", must be >= 0 or -1 (not applied)");
    }
  }
  if (r.disturb_held_mask < 0 || r.disturb_held_mask > kAllHeld) {
    fail("disturb_held_mask = " + std::to_string(r.disturb_held_mask) + ", must be in [0, 63]");
  }
  if (r.disturb_passed != (r.disturb_held_mask == kAllHeld)) {
    fail("disturb_passed contradicts disturb_held_mask = " + std::to_string(r.disturb_held_mask));
  }
}

}  // namespace vsg::analysis
