// `vsgrasp report`: the HTML coverage report and summaries of a results store.

#include "cli/report_command.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "analysis/results_store.h"
#include "cli/commands.h"
#include "cli/report_viewer.h"
#include "cli/view_command.h"
#include "reports/benchmark_report.h"
#include "reports/html_report.h"
#include "reports/report_data.h"
#include "reports/summary.h"

#ifndef VSG_VERSION
#error "VSG_VERSION must be defined (the vsgrasp version)"
#endif

namespace vsg::cli {
namespace {

// Writes `text` to `path` through a temporary beside it, so a failed run leaves no half file.
void WriteFile(const std::string& path, const std::string& text, const char* what) {
  const std::filesystem::path target(path);
  const std::filesystem::path temp = target.string() + ".tmp";
  {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    if (!file) {
      throw std::invalid_argument(std::string(what) + " '" + path + "': cannot be written");
    }
    file << text;
    file.close();
    if (!file) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      throw std::invalid_argument(std::string(what) + " '" + path + "': write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw std::invalid_argument(std::string(what) + " '" + path + "': cannot be written");
  }
}

}  // namespace

int RunReport(const ReportOptions& options, std::ostream& out) {
  if (options.output.empty()) throw std::invalid_argument("report: -o REPORT.html is required");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.results, ec)) {
    throw std::invalid_argument("results file '" + options.results + "' does not exist" +
                                (std::filesystem::exists(options.results, ec)
                                     ? std::string(" as a regular file")
                                     : std::string()));
  }
  bool benchmark = options.benchmark;
  if (!benchmark && !options.sweep) {
    // A store of benchmark runs only gets the benchmark report.
    const analysis::ResultsStore store(options.results, analysis::StoreAccess::kReadOnly);
    bool coverage = false;
    for (const analysis::SweepInfo& s : store.ListSweeps()) {
      coverage = coverage || s.scene_json.find("\"kind\": \"benchmark\"") == std::string::npos;
    }
    benchmark = !coverage && (!store.ListBenchmarkObjects().empty() || !store.ListSweeps().empty());
  }
  if (benchmark) {
    if (!options.csv.empty() || !options.json.empty() || options.sweep || options.trial) {
      throw std::invalid_argument(
          "report: --csv, --json, --sweep and --trial are for coverage reports, not the "
          "benchmark report");
    }
    const analysis::ResultsStore store(options.results, analysis::StoreAccess::kReadOnly);
    reports::BenchmarkReportData data = reports::LoadBenchmarkReportData(store);
    data.generator_version = VSG_VERSION;
    std::ostringstream html;
    reports::WriteBenchmarkHtml(data, html);
    WriteFile(options.output, html.str(), "report");
    std::size_t objects = 0;
    for (const reports::BenchmarkRunReport& run : data.runs) objects += run.objects.size();
    out << "report: benchmark, " << data.runs.size() << " run(s), " << objects << " object(s) -> "
        << options.output << "\n";
    return kExitOk;
  }
  reports::LoadOptions load;
  load.sweep_id = options.sweep;
  load.series_index = options.trial;
  load.generator_version = VSG_VERSION;
  // Read-only: a report never creates, migrates or writes the results file.
  reports::ReportData data = reports::LoadReportData(std::filesystem::path(options.results), load);
  {
    const analysis::ResultsStore store(options.results, analysis::StoreAccess::kReadOnly);
    AddReportViewer(store, &data, ThreeJsDir());
  }

  std::ostringstream html;
  reports::WriteHtmlReport(data, html);
  WriteFile(options.output, html.str(), "report");
  out << "report: sweep " << data.sweep.id << " (" << data.records.size() << " trials) -> "
      << options.output << "\n";
  if (!data.viewer_html.empty()) {
    out << "viewer: " << data.track_cells.size() << " cells with 3D tracks\n";
  } else if (!data.viewer_note.empty()) {
    out << "viewer: none: " << data.viewer_note << "\n";
  }
  if (!options.csv.empty()) {
    std::ostringstream csv;
    reports::WriteCsvSummary(data, csv);
    WriteFile(options.csv, csv.str(), "CSV summary");
    out << "csv:    " << options.csv << "\n";
  }
  if (!options.json.empty()) {
    std::ostringstream json;
    reports::WriteJsonSummary(data, json);
    WriteFile(options.json, json.str(), "JSON summary");
    out << "json:   " << options.json << "\n";
  }
  return kExitOk;
}

void AddReportCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Write the HTML coverage report (Fig. 5 map, metrics beside the paper's, one "
      "trial's time series, reproducing inputs) of a results store");
  // Not CLI::ExistingFile: a missing file is bad input (exit 3) naming the file.
  sub->add_option("results", options->results, "SQLite results store (vsgrasp coverage --db)")
      ->required();
  sub->add_option("-o,--output", options->output, "HTML report file to write")->required();
  sub->add_option("--sweep", options->sweep, "Sweep id (default: the store's last sweep)");
  sub->add_option("--trial", options->trial,
                  "Index of the stored trial time series to plot (default: the first adaptive)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--csv", options->csv, "Also write the per-cell CSV summary to this file");
  sub->add_option("--json", options->json, "Also write the JSON summary to this file");
  sub->add_flag("--benchmark", options->benchmark,
                "The object-set benchmark report (default when the store holds only benchmarks)");
  sub->callback([&run, options] { run = [options] { return RunReport(*options, std::cout); }; });
}

}  // namespace vsg::cli
