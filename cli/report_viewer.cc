#include "cli/report_viewer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "cli/view_command.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/format.h"
#include "model/grasp_plan.h"
#include "reports/html_report.h"
#include "reports/viewer.h"

namespace vsg::cli {
namespace {

// [mm], rounded to 0.1 mm (+0.0: no "-0"), in the cell ids' form ("10", "-12.5").
std::string Mm(double v_m) { return model::FormatG(std::round(v_m * 1e4) / 10.0 + 0.0); }

int YawIndex(const analysis::GridSpec& grid, double yaw_rad) {
  for (std::size_t k = 0; k < grid.yaw_rad.size(); ++k) {
    if (grid.yaw_rad[k] == yaw_rad) return static_cast<int>(k);
  }
  return 0;
}

}  // namespace

void AddReportViewer(const analysis::ResultsStore& store, reports::ReportData* data,
                     const std::string& three_dir) {
  const std::vector<std::pair<analysis::TrialSpec, std::string>> stored =
      store.GetTracks(data->sweep.id);
  if (stored.empty()) return;
  const std::string count = std::to_string(stored.size()) + " pose tracks are stored";
  if (data->sweep.plan_json.empty()) {
    data->viewer_note = count + ", but not the plan they ran (a sweep stored before plans were)";
    return;
  }
  datasets::LoadedPlan loaded;
  loaded.name = "the plan stored with sweep " + std::to_string(data->sweep.id);
  loaded.sha256 = data->sweep.plan_sha256;
  std::optional<datasets::LoadedHand> loaded_hand;
  std::optional<datasets::LoadedObject> loaded_object;
  try {
    loaded.plan = model::GraspPlanFromJson(data->sweep.plan_json, loaded.name);
    loaded_hand.emplace(datasets::LoadHand(loaded.plan.hand.name));
    datasets::CheckPlanAgainstHand(loaded.plan, loaded_hand->hand, loaded.name);
    loaded_object.emplace(datasets::LoadPlanObject(loaded));
  } catch (const std::invalid_argument& e) {
    data->viewer_note =
        count + ", but the plan's hand or object cannot be loaded from here (" + e.what() + ")";
    return;
  }

  const model::Hand& hand = loaded_hand->hand;
  const std::string& hand_name = loaded_hand->name;
  const datasets::LoadedObject& object = *loaded_object;

  // The outcome of every trial, by the store's key.
  using Key = std::tuple<int, double, double, double, std::uint64_t>;
  auto key = [](const analysis::TrialSpec& s) {
    return Key{static_cast<int>(s.controller), s.trial.error_x_m, s.trial.error_y_m,
               s.trial.error_yaw_rad, s.trial.seed};
  };
  std::map<Key, std::string> outcome;
  for (const analysis::TrialRecord& r : data->records) outcome[key(r.spec)] = r.outcome;

  // One set per (cell, trial index), adaptive first (GetTracks' order: cell, trial,
  // controller); a map click shows the cell's lowest trial index.
  reports::ViewerSets sets;
  std::map<std::pair<int, int>, std::size_t> set_of;
  for (const auto& [spec, bytes] : stored) {
    const auto at = std::make_pair(spec.cell_index, spec.trial_index);
    auto it = set_of.find(at);
    if (it == set_of.end()) {
      const int yaw = YawIndex(data->sweep.grid, spec.trial.error_yaw_rad);
      reports::ViewerTrackSet set;
      set.id = reports::CellViewId(spec.trial.error_x_m, spec.trial.error_y_m, yaw);
      bool first_of_cell = true;
      for (const auto& [k, index] : set_of) first_of_cell = first_of_cell && k.first != at.first;
      if (!first_of_cell) set.id += "/" + std::to_string(spec.trial_index);
      set.label = "cell x " + Mm(spec.trial.error_x_m) + " mm, y " + Mm(spec.trial.error_y_m) +
                  " mm" + (yaw > 0 ? ", yaw layer " + std::to_string(yaw) : "") + ", trial " +
                  std::to_string(spec.trial_index) + " (seed " + std::to_string(spec.trial.seed) +
                  ")";
      it = set_of.emplace(at, sets.sets.size()).first;
      sets.sets.push_back(std::move(set));
    }
    const auto o = outcome.find(key(spec));
    sets.sets[it->second].tracks.push_back(
        {std::string(executor::ToString(spec.controller)),
         o != outcome.end() ? o->second : std::string("(no trial row)"), bytes});
  }
  sets.initial = sets.sets.front().id;
  if (data->series) {
    const auto it = set_of.find({data->series->spec.cell_index, data->series->spec.trial_index});
    if (it != set_of.end()) sets.initial = sets.sets[it->second].id;
  }

  reports::ViewerScene scene =
      reports::MakePlanScene(hand, object.object.mesh, loaded.plan, loaded.plan.arm.lift_height_m);
  scene.title = "sweep " + std::to_string(data->sweep.id) + ": " + hand_name + " / " + object.name;
  scene.legend_lines = {ObjectMeshLegend(object),
                        std::to_string(stored.size()) + " stored tracks in " +
                            std::to_string(sets.sets.size()) + " cells/trials",
                        "drag: orbit, wheel: zoom, right drag: pan"};
  std::string page;
  try {
    page = reports::MakeViewerPage(hand, scene, {}, three_dir, sets);
  } catch (const std::runtime_error& e) {
    data->viewer_note = count + ", but the viewer cannot be written: " + e.what();
    return;
  } catch (const std::invalid_argument& e) {
    data->viewer_note = count + ", but they do not fit the plan's hand: " + e.what();
    return;
  }
  data->viewer_html =
      "<iframe id=\"viewer-frame\" title=\"3D viewer\" width=\"100%\" "
      "height=\"640\" style=\"border: 1px solid #ccc\" srcdoc=\"" +
      reports::internal::EscapeXml(page) + "\"></iframe>";
}

}  // namespace vsg::cli
