#include "reports/report_data.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "model/format.h"

namespace vsg::reports {
namespace internal {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& what, const std::string& message) {
  throw std::invalid_argument(what + ": " + message);
}

const json& Field(const json& object, const std::string& what, const std::string& where,
                  const std::string& name) {
  const auto it = object.find(name);
  if (it == object.end()) Fail(what, where + "missing field '" + name + "'");
  return *it;
}

std::string Text(const json& value, const std::string& what, const std::string& field) {
  if (!value.is_string()) Fail(what, field + " must be a string");
  return value.get<std::string>();
}

double Number(const json& value, const std::string& what, const std::string& field) {
  if (!value.is_number()) Fail(what, field + " must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) Fail(what, field + " must be finite");
  return x;
}

template <std::size_t N>
std::array<double, N> Vector(const json& value, const std::string& what, const std::string& field) {
  if (!value.is_array() || value.size() != N) {
    Fail(what, field + " must be an array of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> v{};
  for (std::size_t i = 0; i < N; ++i) {
    v[i] = Number(value[i], what, field + "[" + std::to_string(i) + "]");
  }
  return v;
}

std::vector<std::string_view> SplitLine(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

bool ParseDouble(std::string_view text, double& value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

// Benchmark sweeps (vsgrasp benchmark) mark their scene JSON with "kind": "benchmark".
bool IsBenchmark(const analysis::SweepInfo& sweep) {
  if (sweep.scene_json.empty()) return false;
  const json doc = json::parse(sweep.scene_json, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) return false;
  const auto it = doc.find("kind");
  return it != doc.end() && it->is_string() && it->get<std::string>() == "benchmark";
}

}  // namespace
}  // namespace internal

SceneInfo ParseSceneJson(std::string_view json_text, const std::string& what) {
  using internal::Field;
  using internal::Number;
  using internal::Text;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    internal::Fail(what, std::string("scene is not valid JSON (") + e.what() + ")");
  }
  if (!doc.is_object()) internal::Fail(what, "scene must be a JSON object");
  SceneInfo scene;
  scene.hand = Text(Field(doc, what, "scene: ", "hand"), what, "scene.hand");
  scene.object = Text(Field(doc, what, "scene: ", "object"), what, "scene.object");
  if (const auto it = doc.find("controllers"); it != doc.end()) {
    if (!it->is_array()) internal::Fail(what, "scene.controllers must be an array of strings");
    for (std::size_t i = 0; i < it->size(); ++i) {
      scene.controllers.push_back(
          Text((*it)[i], what, "scene.controllers[" + std::to_string(i) + "]"));
    }
  }
  const auto& footprint = Field(doc, what, "scene: ", "object_footprint_m");
  if (!footprint.is_array() || footprint.size() < 3) {
    internal::Fail(what, "scene.object_footprint_m must be an array of at least 3 [x, y] points");
  }
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    scene.object_footprint_m.push_back(internal::Vector<2>(
        footprint[i], what, "scene.object_footprint_m[" + std::to_string(i) + "]"));
  }
  const auto& tips = Field(doc, what, "scene: ", "fingertips");
  if (!tips.is_array()) internal::Fail(what, "scene.fingertips must be an array");
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const std::string where = "scene.fingertips[" + std::to_string(i) + "]";
    if (!tips[i].is_object()) internal::Fail(what, where + " must be an object");
    FingertipMark mark;
    mark.finger = Text(Field(tips[i], what, where + ": ", "finger"), what, where + ".finger");
    mark.contact_m = internal::Vector<3>(Field(tips[i], what, where + ": ", "contact_m"), what,
                                         where + ".contact_m");
    mark.approach_m = internal::Vector<3>(Field(tips[i], what, where + ": ", "approach_m"), what,
                                          where + ".approach_m");
    scene.fingertips.push_back(std::move(mark));
  }
  if (const auto it = doc.find("geometric_envelope"); it != doc.end()) {
    const std::string where = "scene.geometric_envelope";
    if (!it->is_object()) internal::Fail(what, where + " must be an object");
    const auto& nx = Field(*it, what, where + ": ", "cells_x");
    const auto& ny = Field(*it, what, where + ": ", "cells_y");
    const auto& inside = Field(*it, what, where + ": ", "inside");
    if (!nx.is_number_integer() || !ny.is_number_integer() || nx.get<long long>() < 1 ||
        ny.get<long long>() < 1 || nx.get<long long>() * ny.get<long long>() > 1'000'000) {
      internal::Fail(what, where + ".cells_x and .cells_y must be integers >= 1 (at most 10^6 cells)");
    }
    const std::size_t n = nx.get<std::size_t>() * ny.get<std::size_t>();
    if (!inside.is_array() || inside.size() != n) {
      internal::Fail(what, where + ".inside must be an array of cells_x x cells_y entries");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!inside[i].is_number_integer() || (inside[i] != 0 && inside[i] != 1)) {
        internal::Fail(what, where + ".inside[" + std::to_string(i) + "] must be 0 or 1");
      }
      scene.envelope_inside.push_back(inside[i].get<int>());
    }
    scene.envelope_cells_x = nx.get<int>();
    scene.envelope_cells_y = ny.get<int>();
  }
  return scene;
}

const SeriesColumn* TrialSeries::Find(std::string_view name) const {
  for (const SeriesColumn& c : columns) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

int TrialSeries::spring_count() const {
  int n = 0;
  while (true) {
    const std::string p = "spring" + std::to_string(n);
    if (Find(p + "_length_m") == nullptr || Find(p + "_spring_N") == nullptr ||
        Find(p + "_damping_N") == nullptr) {
      return n;
    }
    ++n;
  }
}

TrialSeries ParseTrialCsv(std::string_view csv_text, const std::string& what,
                          const analysis::TrialSpec& spec) {
  TrialSeries series;
  series.spec = spec;
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < csv_text.size()) {
    std::size_t end = csv_text.find('\n', start);
    if (end == std::string_view::npos) end = csv_text.size();
    std::string_view line = csv_text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.empty()) internal::Fail(what, "time series CSV is empty (no header)");
  const std::vector<std::string_view> header = internal::SplitLine(lines[0]);
  int t_col = -1;
  int phase_col = -1;
  std::vector<int> numeric_cols;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "t_s") {
      t_col = static_cast<int>(c);
    } else if (header[c] == "phase") {
      phase_col = static_cast<int>(c);
    } else {
      numeric_cols.push_back(static_cast<int>(c));
      series.columns.push_back(SeriesColumn{std::string(header[c]), {}});
    }
  }
  if (t_col < 0) internal::Fail(what, "time series CSV line 1: no 't_s' column in the header");
  if (phase_col < 0) {
    internal::Fail(what, "time series CSV line 1: no 'phase' column in the header");
  }
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const std::string where = "time series CSV line " + std::to_string(l + 1);
    const std::vector<std::string_view> fields = internal::SplitLine(lines[l]);
    if (fields.size() != header.size()) {
      internal::Fail(what, where + ": " + std::to_string(fields.size()) +
                               " fields, the header has " + std::to_string(header.size()));
    }
    double t = 0.0;
    if (!internal::ParseDouble(fields[t_col], t)) {
      internal::Fail(what, where + ", column 't_s': '" + std::string(fields[t_col]) +
                               "' is not a finite number");
    }
    series.t_s.push_back(t);
    series.phase.emplace_back(fields[phase_col]);
    for (std::size_t k = 0; k < numeric_cols.size(); ++k) {
      double v = 0.0;
      if (!internal::ParseDouble(fields[numeric_cols[k]], v)) {
        internal::Fail(what, where + ", column '" + series.columns[k].name + "': '" +
                                 std::string(fields[numeric_cols[k]]) + "' is not a finite number");
      }
      series.columns[k].values.push_back(v);
    }
  }
  return series;
}

void ComputeLayers(ReportData& data) {
  data.sweep.grid.Validate();
  data.layers.clear();
  for (int k = 0; k < static_cast<int>(data.sweep.grid.yaw_rad.size()); ++k) {
    data.layers.push_back(analysis::CalcCoverage(data.sweep.grid, data.records, k));
  }
}

ReportData LoadReportData(const analysis::ResultsStore& store, const LoadOptions& options) {
  const std::string what = "results '" + store.file().string() + "'";
  ReportData data;
  data.store_file = store.file().string();
  data.generator_version = options.generator_version;
  if (options.sweep_id) {
    data.sweep = store.LoadSweep(*options.sweep_id);
  } else {
    const std::vector<analysis::SweepInfo> sweeps = store.ListSweeps();
    if (sweeps.empty()) internal::Fail(what, "the store has no sweep");
    const analysis::SweepInfo* last = nullptr;
    for (const analysis::SweepInfo& s : sweeps) {
      if (!internal::IsBenchmark(s)) last = &s;
    }
    if (last == nullptr) {
      internal::Fail(what, "the store has only benchmark sweeps (" + std::to_string(sweeps.size()) +
                               "), no coverage sweep");
    }
    data.sweep = *last;
  }
  if (internal::IsBenchmark(data.sweep)) {
    internal::Fail(what, "sweep " + std::to_string(data.sweep.id) +
                             " is an object-set benchmark, not a coverage sweep: it has no map");
  }
  data.records = store.LoadTrials(data.sweep.id);
  data.plan_json = data.sweep.plan_json;
  const std::string sweep_what = what + " sweep " + std::to_string(data.sweep.id);
  if (!data.sweep.scene_json.empty()) {
    data.scene = ParseSceneJson(data.sweep.scene_json, sweep_what);
  }
  const std::vector<std::pair<analysis::TrialSpec, std::string>> logs =
      store.GetTimeSeries(data.sweep.id);
  if (options.series_index) {
    const int k = *options.series_index;
    if (k < 0 || k >= static_cast<int>(logs.size())) {
      internal::Fail(sweep_what, "time series " + std::to_string(k) + " does not exist (" +
                                     std::to_string(logs.size()) + " stored)");
    }
    data.series = ParseTrialCsv(logs[k].second, sweep_what, logs[k].first);
  } else if (!logs.empty()) {
    std::size_t pick = 0;
    for (std::size_t k = 0; k < logs.size(); ++k) {
      if (logs[k].first.controller == analysis::Controller::kAdaptive) {
        pick = k;
        break;
      }
    }
    data.series = ParseTrialCsv(logs[pick].second, sweep_what, logs[pick].first);
  }
  ComputeLayers(data);
  std::set<int> cells;
  for (const analysis::TrialSpec& t : store.TrackSpecs(data.sweep.id)) cells.insert(t.cell_index);
  data.track_cells.assign(cells.begin(), cells.end());
  return data;
}

ReportData LoadReportData(const std::filesystem::path& results_file, const LoadOptions& options) {
  const analysis::ResultsStore store(results_file, analysis::StoreAccess::kReadOnly);
  return LoadReportData(store, options);
}

std::string_view ToString(CellPaint paint) { return kCellPaintNames.Name(paint); }

CellStyle ClassifyCell(double adaptive_rate, double non_adaptive_rate) {
  if (adaptive_rate > 0.0 && non_adaptive_rate > 0.0) {
    return {CellPaint::kBoth, std::min(adaptive_rate, non_adaptive_rate)};
  }
  if (adaptive_rate > 0.0) return {CellPaint::kAdaptiveOnly, adaptive_rate};
  if (non_adaptive_rate > 0.0) return {CellPaint::kNonAdaptiveOnly, non_adaptive_rate};
  return {};
}

std::string ReproduceCommand(const ReportData& data) {
  const analysis::GridSpec& g = data.sweep.grid;
  std::string cmd = "vsgrasp coverage --plan plan.json";
  cmd += " --range-mm " + model::FormatG(1000.0 * std::max(g.range_x_m, g.range_y_m));
  cmd += " --step-mm " + model::FormatG(1000.0 * g.step_m);
  cmd += " --trials " + std::to_string(g.trials_per_cell);
  if (g.refine_levels > 0) cmd += " --refine --refine-levels " + std::to_string(g.refine_levels);
  if (g.base_seed != 1) cmd += " --seed " + std::to_string(g.base_seed);
  cmd += " --db results.sqlite";
  return cmd;
}

std::string ReproduceCaveat(const ReportData& data) {
  const analysis::GridSpec& g = data.sweep.grid;
  std::string caveat;
  if (g.range_x_m != g.range_y_m) {
    caveat += "the sweep has different x and y ranges (" + model::FormatG(1000.0 * g.range_x_m) +
              " and " + model::FormatG(1000.0 * g.range_y_m) +
              " mm), which --range-mm cannot express";
  }
  if (g.yaw_rad.size() != 1 || g.yaw_rad[0] != 0.0) {
    caveat += std::string(caveat.empty() ? "" : "; ") +
              "the sweep has yaw errors, which the coverage command cannot express";
  }
  if (data.plan_json.empty()) {
    caveat += std::string(caveat.empty() ? "" : "; ") +
              "the store holds no plan JSON: plan.json must be the plan with SHA-256 " +
              data.sweep.plan_sha256;
  }
  if (!caveat.empty()) caveat = "The command is approximate: " + caveat + ".";
  return caveat;
}

std::string CellViewId(double error_x_m, double error_y_m, int yaw_index) {
  auto mm = [](double v_m) {
    const double tenths = std::round(v_m * 1e4);  // 0.1 mm
    std::ostringstream s;
    s << (tenths == 0.0 ? 0.0 : tenths / 10.0);
    return s.str();
  };
  std::string id = mm(error_x_m) + "," + mm(error_y_m);
  if (yaw_index > 0) id += "@" + std::to_string(yaw_index);
  return id;
}

}  // namespace vsg::reports
