#include "reports/summary.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "model/format.h"
#include "reports/paper_reference.h"

namespace vsg::reports {
namespace internal {
namespace {

using nlohmann::json;

void RequireLayers(const ReportData& data, const char* who) {
  if (data.layers.empty()) {
    throw std::invalid_argument(std::string(who) +
                                ": no coverage layer computed (call ComputeLayers first)");
  }
}

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json ControllerJson(const analysis::ControllerCoverage& c) {
  return json{{"area_m2", c.area_m2},
              {"trials", c.trials},
              {"successes", c.successes},
              {"missing_trials", c.missing_trials},
              {"tolerated_m",
               {{"plus_x", Optional(c.tolerated.plus_x_m)},
                {"minus_x", Optional(c.tolerated.minus_x_m)},
                {"plus_y", Optional(c.tolerated.plus_y_m)},
                {"minus_y", Optional(c.tolerated.minus_y_m)}}},
              {"outline_contours", c.outline.size()}};
}

}  // namespace
}  // namespace internal

void WriteCsvSummary(const ReportData& data, std::ostream& out) {
  internal::RequireLayers(data, "CSV summary");
  out << "yaw_index,yaw_rad,ix,iy,error_x_mm,error_y_mm,adaptive_trials,adaptive_successes,"
         "adaptive_rate,non_adaptive_trials,non_adaptive_successes,non_adaptive_rate,paint,"
         "opacity,inferred\n";
  for (const analysis::CoverageReport& layer : data.layers) {
    for (std::size_t i = 0; i < layer.adaptive.cells.size(); ++i) {
      const analysis::CellRate& a = layer.adaptive.cells[i];
      const analysis::CellRate& b = layer.non_adaptive.cells.at(i);
      const CellStyle style = ClassifyCell(a.rate(), b.rate());
      out << layer.yaw_index << ',' << model::FormatShortest(layer.yaw_rad) << ',' << a.cell.ix
          << ',' << a.cell.iy << ',' << model::FormatShortest(a.cell.error_x_m * 1000.0) << ','
          << model::FormatShortest(a.cell.error_y_m * 1000.0) << ',' << a.trials << ','
          << a.successes << ',' << model::FormatShortest(a.rate()) << ',' << b.trials << ','
          << b.successes << ',' << model::FormatShortest(b.rate()) << ',' << ToString(style.paint)
          << ',' << model::FormatShortest(style.opacity) << ','
          << (a.inferred || b.inferred ? 1 : 0) << '\n';
    }
  }
}

void WriteJsonSummary(const ReportData& data, std::ostream& out) {
  using nlohmann::json;
  internal::RequireLayers(data, "JSON summary");
  const analysis::SweepInfo& w = data.sweep;
  json doc;
  doc["schema"] = 1;
  doc["sweep"] = {{"id", w.id},
                  {"results_file", data.store_file},
                  {"plan_sha256", w.plan_sha256},
                  {"created_utc", w.created_utc},
                  {"software_version", w.software_version},
                  {"grid",
                   {{"range_x_m", w.grid.range_x_m},
                    {"range_y_m", w.grid.range_y_m},
                    {"step_m", w.grid.step_m},
                    {"yaw_rad", w.grid.yaw_rad},
                    {"trials_per_cell", w.grid.trials_per_cell},
                    {"base_seed", w.grid.base_seed},
                    {"cells_x", w.grid.cells_x()},
                    {"cells_y", w.grid.cells_y()}}},
                  {"records", data.records.size()}};
  if (data.scene) {
    doc["sweep"]["hand"] = data.scene->hand;
    doc["sweep"]["object"] = data.scene->object;
    doc["sweep"]["fingers"] = data.scene->fingertips.size();
  }
  json layers = json::array();
  for (const analysis::CoverageReport& layer : data.layers) {
    layers.push_back({{"yaw_index", layer.yaw_index},
                      {"yaw_rad", layer.yaw_rad},
                      {"adaptive", internal::ControllerJson(layer.adaptive)},
                      {"non_adaptive", internal::ControllerJson(layer.non_adaptive)},
                      {"area_ratio", internal::Optional(layer.area_ratio)},
                      {"area_increase_percent", internal::Optional(layer.area_increase_percent)}});
  }
  doc["layers"] = layers;
  const analysis::ObjectSetCounts counts = analysis::CountByPlan(data.records);
  doc["counts"] = {{"adaptive_successes", counts.total.adaptive_successes},
                   {"adaptive_trials", counts.total.adaptive_trials},
                   {"non_adaptive_successes", counts.total.non_adaptive_successes},
                   {"non_adaptive_trials", counts.total.non_adaptive_trials}};
  json paper = json::array();
  for (const PaperCoverageFigure& p : kPaperCoverageFigures) {
    paper.push_back({{"setup", std::string(p.setup)},
                     {"fingers", p.fingers},
                     {"area_increase_percent", p.area_increase_percent},
                     {"non_adaptive", std::string(p.non_adaptive)},
                     {"adaptive", std::string(p.adaptive)}});
  }
  doc["paper"] = {{"coverage", paper},
                  {"object_set",
                   {{"objects", kPaperObjectSet.objects},
                    {"trials", kPaperObjectSet.trials},
                    {"adaptive_successes", kPaperObjectSet.adaptive_successes},
                    {"non_adaptive_successes", kPaperObjectSet.non_adaptive_successes}}}};
  doc["command"] = ReproduceCommand(data);
  if (data.series) {
    const analysis::TrialSpec& s = data.series->spec;
    doc["series"] = {{"controller", std::string(executor::ToString(s.controller))},
                     {"error_x_m", s.trial.error_x_m},
                     {"error_y_m", s.trial.error_y_m},
                     {"yaw_rad", s.trial.error_yaw_rad},
                     {"seed", s.trial.seed},
                     {"rows", data.series->t_s.size()}};
  }
  out << doc.dump(2) << '\n';
}

}  // namespace vsg::reports
