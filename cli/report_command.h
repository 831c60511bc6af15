#pragma once
/// @file
/// `vsgrasp report RESULTS.sqlite -o REPORT.html [--sweep ID] [--trial K] [--csv FILE]
/// [--json FILE]`: the coverage report of one sweep of a results store (reports::WriteHtmlReport)
/// and, on request, its CSV and JSON summaries. Rebuilt from the file alone, nothing simulated.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace vsg::cli {

/// Options of `vsgrasp report`.
struct ReportOptions {
  std::string results;                ///< the SQLite results store (must exist)
  std::string output;                 ///< the HTML file to write
  std::optional<std::int64_t> sweep;  ///< sweep id; default: the store's last sweep
  std::optional<int> trial;           ///< index of the stored time series to plot
  std::string csv;                    ///< CSV summary file; empty: none
  std::string json;                   ///< JSON summary file; empty: none
  /// The object-set benchmark report (reports::WriteBenchmarkHtml) instead of a coverage
  /// report; also chosen when the store has benchmark runs and no coverage sweep.
  bool benchmark{false};
};

/// Writes the report (and summaries) and prints one line per file written to `out`. The results
/// file is opened read-only (reports::LoadReportData(path)): it stays byte-identical, and a
/// version-1 store is reported without being migrated.
/// @return kExitOk. @throws std::invalid_argument (exit 3 through main) naming the file when the
/// results file does not exist, is not a vsgrasp store or has a schema version this build cannot
/// read, the store has no sweep or no sweep with the id, the trial index is out of range, or an
/// output file cannot be written.
/// @note not real-time safe
int RunReport(const ReportOptions& options, std::ostream& out);

/// Registers the `report` subcommand; its callback sets `run`.
void AddReportCommand(CLI::App& app, std::function<int()>& run);

}  // namespace vsg::cli
