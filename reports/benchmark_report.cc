#include "reports/benchmark_report.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <utility>

#include "model/format.h"
#include "model/grasp_plan.h"
#include "reports/html_report.h"
#include "reports/paper_reference.h"

namespace vsg::reports {
namespace {

using internal::EscapeXml;

std::string Percent(int successes, int trials) {
  if (trials <= 0) return "\u2013";
  return model::FormatFixed(100.0 * successes / static_cast<double>(trials), 1) + " %";
}

bool IsBenchmarkScene(const std::string& scene_json) {
  if (scene_json.empty()) return false;
  const nlohmann::json j = nlohmann::json::parse(scene_json, nullptr, false);
  return j.is_object() && j.value("kind", std::string()) == "benchmark";
}

// Plan summary and counts of `row` from its sweep (when it has one).
void FillFromSweep(const analysis::ResultsStore& store, BenchmarkObjectRow* row) {
  const std::int64_t id = row->record.sweep_id;
  if (id < 0) return;
  const analysis::SweepInfo sweep = store.LoadSweep(id);
  if (!sweep.plan_json.empty()) {
    const model::GraspPlan plan = model::GraspPlanFromJson(
        sweep.plan_json, store.file().string() + " sweep " + std::to_string(id));
    row->has_plan = true;
    row->approach = std::string(ToString(plan.approach));
    for (const model::PlannedFinger& f : plan.fingers) {
      row->fingers.push_back(f.name);
      row->contacts_H_m.push_back(
          {f.contact_point_H_m.x(), f.contact_point_H_m.y(), f.contact_point_H_m.z()});
    }
    row->epsilon = plan.quality.epsilon;
    row->force_closure = plan.quality.force_closure;
  }
  const std::vector<analysis::TrialRecord> trials = store.LoadTrials(id);
  row->count = analysis::CountByPlan(trials).total;
  for (const analysis::TrialRecord& t : trials) {
    auto& outcomes = t.spec.controller == analysis::Controller::kAdaptive
                         ? row->adaptive_outcomes
                         : row->non_adaptive_outcomes;
    ++outcomes[t.outcome];
  }
}

void Add(analysis::PlanCount* total, const analysis::PlanCount& c) {
  total->adaptive_successes += c.adaptive_successes;
  total->adaptive_trials += c.adaptive_trials;
  total->non_adaptive_successes += c.non_adaptive_successes;
  total->non_adaptive_trials += c.non_adaptive_trials;
  total->adaptive_disturbed += c.adaptive_disturbed;
  total->adaptive_held += c.adaptive_held;
  total->non_adaptive_disturbed += c.non_adaptive_disturbed;
  total->non_adaptive_held += c.non_adaptive_held;
}

std::string Outcomes(const std::map<std::string, int>& outcomes) {
  std::string s;
  for (const auto& [name, n] : outcomes) {
    s += (s.empty() ? "" : ", ") + name + " " + std::to_string(n);
  }
  return s.empty() ? "\u2013" : s;
}

constexpr std::string_view kCss = R"css(
body { font-family: system-ui, "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #222; }
h1 { font-size: 22px; margin: 0 0 4px 0; }
h2 { font-size: 17px; margin: 22px 0 8px 0; }
table { border-collapse: collapse; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 3px 6px; vertical-align: top; text-align: left; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.object.ok td.status { color: #1a7f37; }
tr.object td.status { color: #b42318; font-weight: 600; }
tr.total td { font-weight: 600; background: #fafafa; }
.note { color: #555; font-size: 13px; max-width: 980px; }
.msg { color: #555; font-size: 12px; max-width: 420px; word-break: break-word; }
)css";

// "Lifted and held under disturbance": held of trials, beside the lifted count.
void HeldCells(std::ostream& out, int held, int lifted, int trials) {
  out << "<td class=\"num disturb\" data-held=\"" << held << "\" data-lifted=\"" << lifted
      << "\" data-trials=\"" << trials << "\">" << held << "/" << trials << " ("
      << Percent(held, trials) << ")</td>";
}

void CountCells(std::ostream& out, int successes, int trials) {
  out << "<td class=\"num\" data-successes=\"" << successes << "\" data-trials=\"" << trials
      << "\">" << successes << "/" << trials << " (" << Percent(successes, trials) << ")</td>";
}

}  // namespace

BenchmarkReportData LoadBenchmarkReportData(const analysis::ResultsStore& store) {
  BenchmarkReportData data;
  data.store_file = store.file().string();
  std::map<std::string, std::size_t> run_index;
  auto run_of = [&](const std::string& run_json) -> BenchmarkRunReport& {
    const auto [it, added] = run_index.emplace(run_json, data.runs.size());
    if (added) {
      BenchmarkRunReport run;
      run.run_json = run_json;
      const nlohmann::json j = nlohmann::json::parse(run_json, nullptr, false);
      if (j.is_object()) {
        run.hand = j.value("hand", std::string());
        run.poses = j.value("poses", 0);
      }
      data.runs.push_back(std::move(run));
    }
    return data.runs[it->second];
  };
  std::set<std::int64_t> named_sweeps;
  for (const analysis::BenchmarkObjectRecord& r : store.ListBenchmarkObjects()) {
    BenchmarkObjectRow row;
    row.record = r;
    FillFromSweep(store, &row);
    if (r.sweep_id >= 0) named_sweeps.insert(r.sweep_id);
    run_of(r.run_json).objects.push_back(std::move(row));
  }
  // Benchmark sweeps without an object row (stores from before object rows existed).
  for (const analysis::SweepInfo& s : store.ListSweeps()) {
    if (named_sweeps.count(s.id) != 0 || !IsBenchmarkScene(s.scene_json)) continue;
    const nlohmann::json scene = nlohmann::json::parse(s.scene_json);
    BenchmarkObjectRow row;
    row.record.run_json = nlohmann::json{{"kind", "benchmark_run"},
                                         {"hand", scene.value("hand", std::string())},
                                         {"poses", scene.value("poses", 0)}}
                              .dump();
    row.record.object_index = scene.value("object_index", 0);
    row.record.object = scene.value("object", std::string());
    row.record.source = row.record.object;
    row.record.status = "ok";
    row.record.message = "recorded before object rows existed (sweep " + std::to_string(s.id) + ")";
    row.record.sweep_id = s.id;
    FillFromSweep(store, &row);
    run_of(row.record.run_json).objects.push_back(std::move(row));
  }
  if (data.runs.empty()) {
    throw std::invalid_argument("results store '" + data.store_file +
                                "' has no benchmark run (`vsgrasp benchmark --db` writes one)");
  }
  for (BenchmarkRunReport& run : data.runs) {
    std::stable_sort(run.objects.begin(), run.objects.end(),
                     [](const BenchmarkObjectRow& a, const BenchmarkObjectRow& b) {
                       return a.record.object_index < b.record.object_index;
                     });
    for (const BenchmarkObjectRow& row : run.objects) Add(&run.total, row.count);
  }
  return data;
}

void WriteBenchmarkHtml(const BenchmarkReportData& data, std::ostream& out) {
  const std::string title = "vsgrasp object-set benchmark";
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>"
      << EscapeXml(title) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n";
  out << "<h1>" << EscapeXml(title) << "</h1>\n<p class=\"note\">Each object is planned by the "
      << "planner (or its built-in plan), then placed at random poses around the planned one; "
      << "both controllers run identical seeded trials. An object that could not be loaded, "
      << "planned or simulated is listed with its status and reason; trials finished before a "
      << "failure are counted. Store: " << EscapeXml(data.store_file) << ".</p>\n";
  const PaperObjectSetFigure& paper = kPaperObjectSet;
  out << "<table id=\"paper-object-set\"><tr><th>paper (Chen, Ott and Lii)</th><th>adaptive</th>"
      << "<th>non-adaptive</th></tr><tr><td>" << paper.objects
      << " everyday objects at random poses</td>";
  CountCells(out, paper.adaptive_successes, paper.trials);
  CountCells(out, paper.non_adaptive_successes, paper.trials);
  out << "</tr></table>\n";
  for (std::size_t k = 0; k < data.runs.size(); ++k) {
    const BenchmarkRunReport& run = data.runs[k];
    out << "<h2>" << EscapeXml(run.hand.empty() ? std::string("run") : run.hand) << ", "
        << run.poses << " poses per object</h2>\n";
    out << "<p class=\"note\">Settings: <code>" << EscapeXml(run.run_json) << "</code></p>\n";
    out << "<table id=\"benchmark-run-" << k << "\">\n<tr><th>#</th><th>object</th><th>status"
        << "</th><th>plan</th><th>fingers</th><th>approach</th><th>planned contacts in H "
        << "[mm]</th><th>\u03b5</th><th>adaptive</th><th>non-adaptive</th><th>adaptive "
        << "outcomes</th><th>non-adaptive outcomes</th><th>wall [s]</th>";
    // The disturbance test (DexGraspBench: six forces of 10 x the weight along +-x, +-y, +-z,
    // 2 s each, < 10 cm), shown for a run that ran it.
    const bool disturbed = run.total.adaptive_disturbed + run.total.non_adaptive_disturbed > 0;
    if (disturbed) {
      out << "<th>adaptive lifted and held under disturbance</th><th>non-adaptive lifted and "
          << "held under disturbance</th>";
    }
    out << "</tr>\n";
    for (const BenchmarkObjectRow& row : run.objects) {
      const analysis::BenchmarkObjectRecord& r = row.record;
      out << "<tr class=\"object " << EscapeXml(r.status) << "\" data-object=\""
          << EscapeXml(r.object) << "\"><td class=\"num\">" << r.object_index << "</td><td>"
          << EscapeXml(r.object) << "<div class=\"msg\">" << EscapeXml(r.source)
          << "</div></td><td class=\"status\">" << EscapeXml(r.status);
      if (!r.message.empty()) out << "<div class=\"msg\">" << EscapeXml(r.message) << "</div>";
      out << "</td><td>" << EscapeXml(r.plan_source.empty() ? "\u2013" : r.plan_source) << "</td>";
      if (row.has_plan) {
        std::string fingers;
        std::string contacts;
        for (std::size_t f = 0; f < row.fingers.size(); ++f) {
          fingers += (f ? ", " : "") + row.fingers[f];
          const auto& c = row.contacts_H_m[f];
          contacts += (f ? "; " : "") + row.fingers[f] + " (" + model::FormatFixed(1e3 * c[0], 1) +
                      ", " + model::FormatFixed(1e3 * c[1], 1) + ", " +
                      model::FormatFixed(1e3 * c[2], 1) + ")";
        }
        out << "<td>" << row.fingers.size() << ": " << EscapeXml(fingers) << "</td><td>"
            << EscapeXml(row.approach) << "</td><td class=\"msg\">" << EscapeXml(contacts)
            << "</td><td class=\"num\">" << model::FormatFixed(row.epsilon, 4)
            << (row.force_closure ? "" : " (no force closure)") << "</td>";
      } else {
        out << "<td>\u2013</td><td>\u2013</td><td>\u2013</td><td>\u2013</td>";
      }
      CountCells(out, row.count.adaptive_successes, row.count.adaptive_trials);
      CountCells(out, row.count.non_adaptive_successes, row.count.non_adaptive_trials);
      out << "<td class=\"msg\">" << EscapeXml(Outcomes(row.adaptive_outcomes))
          << "</td><td class=\"msg\">" << EscapeXml(Outcomes(row.non_adaptive_outcomes))
          << "</td><td class=\"num\">" << model::FormatFixed(r.wall_time_s, 1) << "</td>";
      if (disturbed) {
        HeldCells(out, row.count.adaptive_held, row.count.adaptive_successes,
                  row.count.adaptive_trials);
        HeldCells(out, row.count.non_adaptive_held, row.count.non_adaptive_successes,
                  row.count.non_adaptive_trials);
      }
      out << "</tr>\n";
    }
    int ok = 0;
    for (const BenchmarkObjectRow& row : run.objects) ok += row.record.status == "ok" ? 1 : 0;
    out << "<tr class=\"total\" id=\"benchmark-total-" << k << "\"><td></td><td>total</td><td>"
        << ok << " of " << run.objects.size()
        << " ok</td><td></td><td></td><td></td><td></td><td></td>";
    CountCells(out, run.total.adaptive_successes, run.total.adaptive_trials);
    CountCells(out, run.total.non_adaptive_successes, run.total.non_adaptive_trials);
    out << "<td></td><td></td><td></td>";
    if (disturbed) {
      HeldCells(out, run.total.adaptive_held, run.total.adaptive_successes,
                run.total.adaptive_trials);
      HeldCells(out, run.total.non_adaptive_held, run.total.non_adaptive_successes,
                run.total.non_adaptive_trials);
    }
    out << "</tr>\n</table>\n";
    if (disturbed) {
      out << "<p class=\"note\">Held under disturbance: of the lifted trials, those that kept "
          << "the object within 10 cm of its held pose, between the thumb and a finger, under "
          << "six forces of 10 \u00d7 its weight along \u00b1x, \u00b1y, \u00b1z, each 2 s "
          << "(DexGraspBench's protocol; the paper counts lifts only).</p>\n";
    }
  }
  out << "<p class=\"note\">Written by vsgrasp " << EscapeXml(data.generator_version)
      << ".</p>\n</body>\n</html>\n";
}

}  // namespace vsg::reports
