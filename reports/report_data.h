#pragma once
/// @file
/// Everything a coverage report shows, gathered from a results store (DESIGN.md "Coverage",
/// paper Fig. 5 and Figs. 3–4): the sweep, its trial records, the coverage metrics per yaw layer
/// (computed by analysis::CalcCoverage), the scene (object footprint, planned fingertip contacts
/// and approaches), one trial's time series and the inputs that reproduce the sweep.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/metrics.h"
#include "analysis/results_store.h"
#include "analysis/sweep.h"
#include "model/enum_names.h"

namespace vsg::reports {

/// One participating fingertip of the plan, in the error-grid frame (x, y horizontal, origin at
/// the expected object position) [m].
struct FingertipMark {
  std::string finger;                 ///< finger name (thumb first)
  std::array<double, 3> contact_m{};  ///< planned contact point [m]
  std::array<double, 3>
      approach_m{};  ///< unit direction of the planned approach (towards the contact)
};

/// The plan's scene as seen from above, parsed from the store's scene JSON.
struct SceneInfo {
  std::string hand;                                       ///< hand name
  std::string object;                                     ///< object name
  std::vector<std::string> controllers;                   ///< controllers of the sweep
  std::vector<std::array<double, 2>> object_footprint_m;  ///< object outline polygon [m]
  std::vector<FingertipMark> fingertips;                  ///< participating fingers, thumb first
  /// The hand model's geometric envelope (analysis/envelope.h), when the sweep stored one:
  /// 1 inside, 0 outside per cell of one yaw layer, row-major (x fastest); empty when absent.
  int envelope_cells_x{0};
  int envelope_cells_y{0};
  std::vector<double> envelope_inside;
};

/// Parses a scene JSON object
/// `{"hand","object","controllers","object_footprint_m":[[x,y],…],
///   "fingertips":[{"finger","contact_m":[x,y,z],"approach_m":[x,y,z]}],
///   optional "geometric_envelope":{"cells_x","cells_y","inside":[0|1,…]}, …}`
/// (other fields such as "grid" are ignored). `what` names the source in messages.
/// @throws std::invalid_argument naming `what`, the field and the rule (not JSON, a missing or
/// mistyped field, a non-finite number, a footprint with fewer than 3 points).
[[nodiscard]] SceneInfo ParseSceneJson(std::string_view json_text, const std::string& what);

/// One numeric column of a trial time series.
struct SeriesColumn {
  std::string name;            ///< CSV header name, e.g. "spring0_spring_N"
  std::vector<double> values;  ///< one value per row
};

/// The time series of one trial as sim::RunTrial writes it (header t_s, phase, per finger
/// *_tip_x/y/z, *_contact, *_force_N, per thumb spring spring<i>_length_m, _spring_N,
/// _damping_N, obj_x … obj_qz, then per coordinate <joint>_q_rad and <joint>_tau_ext_N_m).
struct TrialSeries {
  analysis::TrialSpec spec;           ///< the trial the series belongs to
  std::vector<double> t_s;            ///< time of each row [s]
  std::vector<std::string> phase;     ///< phase name of each row
  std::vector<SeriesColumn> columns;  ///< every other column, in header order
  /// The column called `name`, or nullptr.
  [[nodiscard]] const SeriesColumn* Find(std::string_view name) const;
  /// Number of thumb springs i with spring<i>_length_m, _spring_N and _damping_N columns
  /// (consecutive from 0).
  [[nodiscard]] int spring_count() const;
};

/// Parses the CSV text of one trial. `what` names the source in messages.
/// @throws std::invalid_argument naming `what`, the line and the column when the header lacks
/// t_s or phase, a row has a different number of fields than the header, or a numeric field is
/// not a finite number.
[[nodiscard]] TrialSeries ParseTrialCsv(std::string_view csv_text, const std::string& what,
                                        const analysis::TrialSpec& spec = {});

/// What a report shows.
struct ReportData {
  std::string store_file;                        ///< the results file (for the inputs section)
  analysis::SweepInfo sweep;                     ///< the sweep
  std::vector<analysis::TrialRecord> records;    ///< every trial row of the sweep
  std::vector<analysis::CoverageReport> layers;  ///< CalcCoverage per yaw layer, in yaw order
  std::optional<SceneInfo> scene;                ///< object footprint and fingertips, if stored
  std::string plan_json;                         ///< the plan as stored (empty when absent)
  std::optional<TrialSeries> series;             ///< the chosen trial's time series, if any
  std::string generator_version;                 ///< vsgrasp version writing the report
  /// Cells (analysis::Cell::index, ascending, unique) with a stored pose track (stores of
  /// schema version 6; none before).
  std::vector<int> track_cells;
  /// The 3D viewer section (an iframe holding the viewer page, reports/viewer.h), composed by
  /// the caller, who loads the hand and the object mesh (cli::MakeReportViewer); empty: the
  /// report says why (viewer_note) and how to record tracks.
  std::string viewer_html;
  std::string viewer_note;  ///< why there is no viewer, when there are tracks
};

/// The id the report and its viewer give a map cell: its errors in mm ("10,-20"; to 0.1 mm,
/// "2.5,0"), with "@K" appended on yaw layer K > 0. The page honours `#cell=ID`.
[[nodiscard]] std::string CellViewId(double error_x_m, double error_y_m, int yaw_index);

/// Fills `data.layers` from `data.sweep.grid` and `data.records` with analysis::CalcCoverage for
/// every yaw layer. @throws std::invalid_argument if CalcCoverage does.
void ComputeLayers(ReportData& data);

/// Options of LoadReportData.
struct LoadOptions {
  /// The sweep to report; std::nullopt: the store's last coverage (non-benchmark) sweep.
  std::optional<std::int64_t> sweep_id;
  /// Index of the stored time series to show; std::nullopt: the first adaptive one (else the
  /// first). Ignored when the sweep stored none.
  std::optional<int> series_index;
  std::string generator_version;  ///< copied into ReportData::generator_version
};

/// Reads one sweep of `store` and computes its metrics. Benchmark sweeps (scene JSON
/// "kind": "benchmark") have no map: the default skips them, asking for one is an error.
/// @throws std::invalid_argument naming the file when the store has no coverage sweep, no sweep
/// with the id, the id is a benchmark sweep, a series index out of range, or stored scene JSON /
/// CSV that does not parse.
[[nodiscard]] ReportData LoadReportData(const analysis::ResultsStore& store,
                                        const LoadOptions& options = {});

/// LoadReportData of the results file `results_file`, opened read-only
/// (analysis::StoreAccess::kReadOnly): the file is never created, migrated or written, and a
/// version-1 store is read as it is.
/// @throws std::invalid_argument naming the file when it does not exist, is not a vsgrasp store
/// or has a schema version this build cannot read, and as LoadReportData(store, options).
[[nodiscard]] ReportData LoadReportData(const std::filesystem::path& results_file,
                                        const LoadOptions& options = {});

/// How a map cell is painted (paper Fig. 5).
enum class CellPaint {
  kNone,             ///< neither controller succeeded in the cell
  kBoth,             ///< both controllers succeeded in some trials (green)
  kAdaptiveOnly,     ///< only the adaptive controller succeeded (red)
  kNonAdaptiveOnly,  ///< only the non-adaptive controller succeeded (blue)
};
/// The names of CellPaint in files (model/enum_names.h).
inline constexpr auto kCellPaintNames = model::MakeEnumTable<CellPaint>({
    {CellPaint::kNone, "none"},
    {CellPaint::kBoth, "both"},
    {CellPaint::kAdaptiveOnly, "adaptive-only"},
    {CellPaint::kNonAdaptiveOnly, "non-adaptive-only"},
});

/// "none", "both", "adaptive-only" or "non-adaptive-only".
[[nodiscard]] std::string_view ToString(CellPaint paint);

/// The paint of a cell and its opacity: kBoth when both rates are > 0, with the opacity of the
/// smaller rate (the rate both reach); kAdaptiveOnly / kNonAdaptiveOnly with that controller's
/// rate; kNone with opacity 0.
struct CellStyle {
  CellPaint paint = CellPaint::kNone;
  double opacity = 0.0;
};
/// Classifies a cell from its two success rates (each in [0, 1]).
[[nodiscard]] CellStyle ClassifyCell(double adaptive_rate, double non_adaptive_rate);

/// The `vsgrasp coverage` command that reproduces the sweep, e.g.
/// "vsgrasp coverage --plan plan.json --range-mm 60 --step-mm 5 --trials 10 --db results.sqlite"
/// (plan.json being the stored plan JSON, shown in the report; --refine, --refine-levels and
/// --seed when they differ from the defaults).
[[nodiscard]] std::string ReproduceCommand(const ReportData& data);

/// Why ReproduceCommand is not exact ("" when it is): x and y ranges that differ, yaw errors,
/// or no stored plan JSON.
[[nodiscard]] std::string ReproduceCaveat(const ReportData& data);

}  // namespace vsg::reports
