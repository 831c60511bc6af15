#pragma once
/// @file
/// Coverage metrics of a sweep (DESIGN.md "Coverage", paper Fig. 5 and §4): covered area per
/// controller, their ratio and increase, the largest tolerated error along the axes, the outline
/// of the success region and success counts over an object set.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/sweep.h"

namespace vsg::analysis {

/// Success rate threshold of the tolerated-error rule and of the outline.
inline constexpr double kSuccessRateThreshold = 0.5;

/// Trials and successes of one cell for one controller.
struct CellRate {
  Cell cell;
  int trials = 0;
  int successes = 0;
  /// Set in an adaptively refined sweep (GridSpec::refine_levels > 0) for a cell whose rate is
  /// inferred from its decided neighbourhood without trials (analysis/refine.h).
  bool inferred = false;
  double inferred_rate = 0.0;  ///< the inferred rate (0 or 1) when inferred
  /// successes / trials; the inferred rate for inferred cells; 0 when the cell has no trial yet.
  [[nodiscard]] double rate() const {
    if (inferred) return inferred_rate;
    return trials > 0 ? static_cast<double>(successes) / trials : 0.0;
  }
};

/// A polyline in the error plane [m]; closed outlines repeat their first point at the end.
struct Polyline {
  std::vector<double> x_m;
  std::vector<double> y_m;
};

/// Largest tolerated error along the four half axes [m], see CalcCoverage for the rule.
/// std::nullopt when even the zero-error cell has a success rate below the threshold.
struct ToleratedError {
  std::optional<double> plus_x_m;
  std::optional<double> minus_x_m;
  std::optional<double> plus_y_m;
  std::optional<double> minus_y_m;
};

/// Metrics of one controller on one yaw layer of the grid.
struct ControllerCoverage {
  Controller controller = Controller::kAdaptive;
  std::vector<CellRate> cells;    ///< the layer's cells, row-major (x fastest)
  double area_m2 = 0.0;           ///< Σ cells success rate × cell area [m²]
  ToleratedError tolerated;       ///< largest tolerated error along ±x, ±y
  std::vector<Polyline> outline;  ///< closed contours of success rate = 0.5
  int trials = 0;                 ///< trials found on the layer
  int successes = 0;              ///< successful trials on the layer
  int missing_trials = 0;         ///< trials the grid asks for that have no record
  int inferred_cells = 0;         ///< refined sweeps: cells whose rate is inferred
};

/// Both controllers on one yaw layer and their comparison.
struct CoverageReport {
  int yaw_index = 0;
  double yaw_rad = 0.0;
  ControllerCoverage adaptive;
  ControllerCoverage non_adaptive;
  /// adaptive.area / non_adaptive.area; std::nullopt when the non-adaptive area is 0 (the ratio
  /// and the increase are then undefined and reported as such, never as ∞ or NaN).
  std::optional<double> area_ratio;
  /// (A_adaptive − A_non_adaptive) / A_non_adaptive × 100 [%]; std::nullopt when A_na = 0.
  std::optional<double> area_increase_percent;
};

/// One yaw layer of a grid: its cells are MakeCells() indices first_cell … first_cell + cells − 1,
/// row-major with cells_x columns and cells_y rows.
struct YawLayer {
  int cells_x = 0;
  int cells_y = 0;
  int cells = 0;       ///< cells_x · cells_y
  int first_cell = 0;  ///< yaw_index · cells
};

/// The cells of yaw layer `yaw_index` of `grid`. Precondition: grid.Validate() passes.
/// @throws std::invalid_argument "<who>: yaw_index k is outside the grid's n yaw values" when
/// yaw_index is not an index into grid.yaw_rad (`who` names the caller, e.g. "coverage").
[[nodiscard]] YawLayer MakeYawLayer(const GridSpec& grid, int yaw_index, std::string_view who);

/// Computes the coverage metrics of yaw layer `yaw_index` from the records of one sweep.
///
/// - Cell rate = successes / trials of the records of that cell and controller; a cell without
///   records counts as rate 0 and its absent trials are counted in missing_trials. In a refined
///   sweep (grid.refine_levels > 0) the cells AnalyseRefinement infers take the inferred rate
///   and ask for no trials.
/// - Area = Σ rate × step² (paper Fig. 5).
/// - Tolerated error along +x: walk the cells of the row y = 0 from the zero-error cell outwards;
///   the result is |error_x| of the farthest cell such that it and every cell between it and the
///   centre have rate ≥ 0.5 (0 when only the centre passes, nullopt when the centre fails).
///   Likewise −x, and ±y along the column x = 0.
/// - Outline: marching squares on the rate field sampled at the cell centres, padded by a ring
///   of rate-0 samples so every contour closes, at level 0.5 (inside: rate ≥ 0.5), with linear
///   interpolation on the edges and saddles resolved by the mean of the four corners.
///
/// @throws std::invalid_argument if the grid is invalid, yaw_index is out of range, or a record
/// does not fit the grid (cell index out of range, errors or yaw differing from its cell
/// centre, trial index ≥ trials_per_cell, or more records of a cell than trials_per_cell).
[[nodiscard]] CoverageReport CalcCoverage(const GridSpec& grid,
                                          const std::vector<TrialRecord>& records,
                                          int yaw_index = 0);

/// Largest tolerated error along the four half axes of a rate field (the rule of CalcCoverage).
/// `rate` is row-major with nx columns and ny rows, nx and ny odd, the centre is the zero error.
/// @throws std::invalid_argument if the sizes do not match or are even.
[[nodiscard]] ToleratedError CalcToleratedError(const std::vector<double>& rate, int nx, int ny,
                                                double step_m);

/// Closed contours at `level` of a row-major rate field sampled at (x0 + ix·step, y0 + iy·step),
/// by marching squares with a padding ring of 0 (of level − 1 when level ≤ 0), see CalcCoverage.
/// Contours keep the inside on their left: outer ones run counter-clockwise, holes clockwise.
/// @throws std::invalid_argument if the sizes do not match.
[[nodiscard]] std::vector<Polyline> CalcOutline(const std::vector<double>& rate, int nx, int ny,
                                                double x0_m, double y0_m, double step_m,
                                                double level = kSuccessRateThreshold);

/// Signed area of a closed polyline (shoelace formula) [m²], positive counter-clockwise.
[[nodiscard]] double PolylineArea(const Polyline& polyline);

/// Successes and trials of one plan (object) per controller.
struct PlanCount {
  int adaptive_successes = 0;  ///< lifted (the paper's count)
  int adaptive_trials = 0;
  int non_adaptive_successes = 0;
  int non_adaptive_trials = 0;
  /// Successes that went through the disturbance test (TrialRecord::disturb_tested) and, of
  /// those, the ones held under all six forces: "lifted and held under disturbance".
  int adaptive_disturbed = 0;
  int adaptive_held = 0;
  int non_adaptive_disturbed = 0;
  int non_adaptive_held = 0;
};

/// Success counts over an object set, the paper's "231/240 vs 188/240".
struct ObjectSetCounts {
  std::map<std::string, PlanCount> per_plan;  ///< keyed by plan SHA-256
  PlanCount total;
};

/// Counts successes and trials per plan and controller, and in total (and the disturbance
/// test's tested and held trials).
[[nodiscard]] ObjectSetCounts CountByPlan(const std::vector<TrialRecord>& records);

}  // namespace vsg::analysis
