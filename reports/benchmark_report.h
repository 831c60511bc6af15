#pragma once
/// @file
/// The object-set benchmark report (`vsgrasp benchmark --html`, `vsgrasp report --benchmark`):
/// per run (hand and settings) one table with every object — its status and reason, its plan
/// (fingers, approach, planned contacts, ε) and both controllers' success counts and outcomes —
/// and the totals beside the paper's 231/240 (adaptive) vs 188/240 (non-adaptive).
///
/// Element ids a reader (or a test) can rely on: `benchmark-run-<k>` (the table of run k),
/// `benchmark-total-<k>` (its totals row), `paper-object-set`. Object rows are
/// `<tr class="object <status>" data-object="<name>">`; count cells carry `data-successes`
/// and `data-trials`. A run that ran the disturbance test (`benchmark --disturb`) has two more
/// columns, "lifted and held under disturbance" per controller: cells of class `disturb`
/// with `data-held`, `data-lifted` and `data-trials`.

#include <array>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "analysis/results_store.h"

namespace vsg::reports {

/// One object of a benchmark run, with its plan summary and trial counts.
struct BenchmarkObjectRow {
  analysis::BenchmarkObjectRecord record;
  bool has_plan = false;                            ///< the sweep stored a plan that parses
  std::string approach;                             ///< the plan's approach label ("top", "side")
  std::vector<std::string> fingers;                 ///< participating fingers, thumb first
  std::vector<std::array<double, 3>> contacts_H_m;  ///< planned contact points in H [m]
  double epsilon = 0.0;                             ///< the plan's predicted ε
  bool force_closure = false;
  analysis::PlanCount count;                         ///< success counts of the object's trials
  std::map<std::string, int> adaptive_outcomes;      ///< outcome → trials (adaptive)
  std::map<std::string, int> non_adaptive_outcomes;  ///< outcome → trials (non-adaptive)
};

/// One benchmark run: the objects that share run settings.
struct BenchmarkRunReport {
  std::string run_json;  ///< the run's settings (see analysis::BenchmarkObjectRecord)
  std::string hand;      ///< from run_json ("" when it has none)
  int poses = 0;         ///< from run_json (0 when it has none)
  std::vector<BenchmarkObjectRow> objects;  ///< in object order
  analysis::PlanCount total;                ///< sum over the objects
};

/// Everything the benchmark report shows.
struct BenchmarkReportData {
  std::string store_file;
  std::vector<BenchmarkRunReport> runs;  ///< in order of their first object row
  std::string generator_version;
};

/// Reads every benchmark run of `store`: its benchmark object rows, and, for benchmark sweeps
/// no row names (stores written before object rows existed), one "ok" row per sweep, grouped
/// by the sweep's hand and pose count.
/// @throws std::invalid_argument naming the file when the store has no benchmark object or
///         sweep, or stored JSON does not parse.
[[nodiscard]] BenchmarkReportData LoadBenchmarkReportData(const analysis::ResultsStore& store);

/// Writes the report as one self-contained HTML document (polyglot: also well-formed XML).
void WriteBenchmarkHtml(const BenchmarkReportData& data, std::ostream& out);

}  // namespace vsg::reports
