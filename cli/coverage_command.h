#pragma once
/// @file
/// `vsgrasp coverage`: the tolerated position-error region of a grasp plan, adaptive against
/// non-adaptive (DESIGN.md "Coverage", paper Fig. 5), simulated over an error grid on all cores
/// or under MPI, stored in an SQLite results store as trials finish.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "analysis/metrics.h"
#include "analysis/results_store.h"
#include "cli/physics_flags.h"

namespace vsg::cli {

/// Options of `vsgrasp coverage`.
struct CoverageOptions {
  std::string plan{"builtin:dlr-hit-ii/glue-stick/3-finger-top"};  ///< built-in name or file
  /// Where the plan's hand is (a built-in name or a URDF file); default the plan's
  /// `hand.name`, which for a URDF file is its bare file name, found from the working folder.
  /// It must be the plan's own hand: its URDF and traits hashes those the plan records.
  std::optional<std::string> hand;
  double range_mm{60.0};        ///< largest |error| of a cell centre along x and y [mm], ≥ 0
  double step_mm{5.0};          ///< cell size [mm], > 0; range a whole multiple of it
  int trials{10};               ///< seeded trials per cell and controller, ≥ 1
  bool refine{false};           ///< adaptive refinement (analysis/refine.h)
  int refine_levels{0};         ///< with refine: levels; 0 picks the largest ≤ 3 that fits
  std::string db{"results.sqlite"};  ///< results store (created if missing)
  bool resume{false};           ///< continue the newest matching sweep of the store
  int jobs{0};                  ///< threads per process; 0: all cores
  std::uint64_t seed{1};        ///< base seed of the sweep
  bool json{false};             ///< JSON summary on stdout
  bool progress{true};          ///< progress on stderr
  bool time_series{true};       ///< record the chosen trial's time series after the sweep
  /// Which trials keep their pose tracks (analysis::RecordTracks): "all", "boundary", "none".
  std::string record_tracks{"boundary"};
  PhysicsFlags physics;         ///< --physics, --set (analysis/physics_params.h)
};

/// Runs the sweep (resuming with options.resume) and prints per controller the covered area,
/// trials and successes and the largest tolerated ±x/±y error, then the area ratio and the
/// increase in percent. Under mpirun every rank runs its share; rank 0 prints.
/// @return kExitOk when the sweep is complete; bad input throws std::invalid_argument naming
/// the flag or file (the store keeps every finished trial).
/// @note not real-time safe
int RunCoverageCommand(const CoverageOptions& options, std::ostream& out, std::ostream& err);

/// The error grid the options ask for (refine levels resolved).
/// @throws std::invalid_argument naming the flag when the options are invalid.
[[nodiscard]] analysis::GridSpec CoverageGrid(const CoverageOptions& options);

/// Where `vsgrasp demo` writes (relative to the working folder).
inline constexpr const char* kDemoFolder = "vsgrasp-demo";

/// `vsgrasp demo`: the main job on the built-in default plan
/// (builtin:dlr-hit-ii/glue-stick/3-finger-top): a coarse coverage sweep with both controllers
/// (±40 mm in 10 mm steps, 1 seed per cell: 162 trials, a few minutes on 2 cores), resumed
/// when kDemoFolder/demo.sqlite already holds it, then the metrics as text (coverage.txt), JSON
/// (coverage.json) and CSV (coverage.csv) and the HTML report (report.html) in kDemoFolder.
/// With `json_output` stdout gets the metrics JSON instead of the text.
/// @return kExitOk. @throws std::invalid_argument / std::runtime_error on failures.
int RunCoverageDemo(bool json_output, std::ostream& out, std::ostream& err);

/// Registers the `coverage` subcommand; its callback sets `run`.
void AddCoverageCommand(CLI::App& app, std::function<int()>& run);

/// The metrics of a sweep as JSON: {"db", "sweep_id", "plan", "plan_sha256", "grid",
/// "trials", "adaptive": {...}, "non_adaptive": {...}, "area_ratio", "area_increase_percent"}
/// (ratio and increase null when the non-adaptive area is 0).
[[nodiscard]] nlohmann::ordered_json CoverageJson(const analysis::SweepInfo& sweep,
                                                  const analysis::CoverageReport& report,
                                                  const std::string& db);

/// The metrics as text lines (the `coverage` output).
void PrintCoverage(const analysis::SweepInfo& sweep, const analysis::CoverageReport& report,
                   std::ostream& out);

/// The per-cell rates as CSV: header "error_x_m,error_y_m,yaw_rad,adaptive_trials,
/// adaptive_successes,adaptive_rate,non_adaptive_trials,non_adaptive_successes,
/// non_adaptive_rate,inferred", one row per cell of the layer.
[[nodiscard]] std::string CoverageCsv(const analysis::CoverageReport& report);

}  // namespace vsg::cli
