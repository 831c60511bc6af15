// `vsgrasp benchmark`: success counts of both controllers over an object set at random poses.

#include "cli/benchmark_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "analysis/metrics.h"
#include "analysis/results_store.h"
#include "analysis/runner.h"
#include "analysis/scene.h"
#include "analysis/sim_trial.h"
#include "cli/commands.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/sha256.h"
#include "planner/plan.h"

namespace vsg::cli {
namespace {

using analysis::Controller;

bool IsMeshFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off";
}

std::vector<std::string> ObjectList(const std::string& text) {
  std::vector<std::string> names;
  std::error_code ec;
  if (std::filesystem::is_directory(text, ec)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(text, ec)) {
      if (entry.is_regular_file() && IsMeshFile(entry.path())) {
        names.push_back(entry.path().string());
      }
    }
    std::sort(names.begin(), names.end());
    if (names.empty()) {
      throw std::invalid_argument("--objects: folder '" + text +
                                  "' has no mesh file (.obj, .ply, .stl, .off)");
    }
    return names;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) {
      throw std::invalid_argument("--objects: '" + text + "' has an empty name");
    }
    names.push_back(item);
  }
  if (names.empty()) throw std::invalid_argument("--objects: no object given");
  return names;
}

// Uniform in [0, 1) from a trial seed and a stream number.
double Uniform(std::uint64_t seed, std::uint64_t stream) {
  return static_cast<double>(analysis::SplitMix64(seed ^ (stream * 0x9e3779b97f4a7c15ULL)) >>
                             11) *
         0x1.0p-53;
}

struct ObjectPlan {
  std::string name;
  std::optional<model::GraspPlan> plan;
  std::string plan_json;
  std::string source;  // "planner", "built-in …", or why there is none
  std::optional<model::Object> object;
};

// The built-in plan for hand/object, preferring the 3-finger set-up; empty if none.
std::string BuiltinPlanFor(const std::string& hand, const std::string& object) {
  const std::string prefix = std::string(datasets::kBuiltinPlanPrefix) + hand + "/" + object + "/";
  std::string chosen;
  for (const std::string& name : datasets::BuiltinPlanNames()) {
    if (name.rfind(prefix, 0) != 0) continue;
    if (chosen.empty() || name.find("3-finger") != std::string::npos) chosen = name;
  }
  return chosen;
}

}  // namespace

int RunBenchmarkCommand(const BenchmarkOptions& o, std::ostream& out, std::ostream& err) {
  if (o.poses < 1) {
    throw std::invalid_argument("--poses: must be >= 1 (got " + std::to_string(o.poses) + ")");
  }
  if (!std::isfinite(o.max_error_mm) || o.max_error_mm < 0.0) {
    throw std::invalid_argument("--max-error-mm: must be finite and >= 0");
  }
  if (!std::isfinite(o.max_yaw_deg) || o.max_yaw_deg < 0.0 || o.max_yaw_deg > 180.0) {
    throw std::invalid_argument("--max-yaw-deg: must be in [0, 180]");
  }
  if (o.jobs < 0) throw std::invalid_argument("--jobs: must be >= 1, or 0 for all cores");
  const int jobs =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const datasets::LoadedHand hand = datasets::LoadHand(o.hand);
  const std::vector<std::string> names = ObjectList(o.objects);
  analysis::ResultsStore store(o.db);
  const std::vector<analysis::SweepInfo> existing = store.ListSweeps();

  analysis::GridSpec grid;
  grid.range_x_m = grid.range_y_m = 0.0;
  grid.step_m = std::max(o.max_error_mm, 1.0) * 1e-3;
  grid.trials_per_cell = o.poses;
  grid.base_seed = o.seed;

  nlohmann::ordered_json j_objects = nlohmann::ordered_json::array();
  analysis::PlanCount total;
  int planned = 0;
  if (!o.json) {
    out << "benchmark of " << names.size() << " object(s) with " << hand.name << ", " << o.poses
        << " random poses each (error <= " << o.max_error_mm << " mm, yaw <= ±"
        << o.max_yaw_deg << " deg), " << jobs << " threads, store " << o.db << "\n";
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    ObjectPlan op;
    op.name = names[i];
    const datasets::LoadedObject object = datasets::LoadObject(names[i]);
    op.object = object.object;
    std::ostringstream scene;
    scene << "{\"kind\": \"benchmark\", \"hand\": " << analysis::JsonString(hand.name)
          << ", \"object\": " << analysis::JsonString(object.name)
          << ", \"object_index\": " << i << ", \"poses\": " << o.poses
          << ", \"max_error_m\": " << analysis::JsonNumber(o.max_error_mm * 1e-3)
          << ", \"max_yaw_rad\": " << analysis::JsonNumber(o.max_yaw_deg * std::numbers::pi / 180)
          << "}";
    const std::string scene_json = scene.str();

    // Resume: a sweep of this object with the same settings keeps its plan.
    std::int64_t sweep_id = -1;
    if (o.resume) {
      for (const analysis::SweepInfo& s : existing) {
        if (s.scene_json == scene_json && s.grid == grid && !s.plan_json.empty()) {
          sweep_id = s.id;
          op.plan_json = s.plan_json;
          op.plan = model::GraspPlanFromJson(s.plan_json, o.db);
          op.source = "stored plan (resumed)";
        }
      }
    }
    if (!op.plan) {
      std::string why;
      try {
        planner::PlanRequest request;
        request.timeout_s = o.plan_timeout_s;
        request.hand_asset = {hand.name, hand.sha256};
        request.object_asset = {object.name, object.sha256};
        planner::PlanResult result = planner::PlanGrasp(hand.hand, object.object, request);
        if (result.status == planner::PlanStatus::kSolved && result.plan) {
          datasets::CheckPlanAgainstHand(*result.plan, hand.hand, "planner");
          op.plan = std::move(result.plan);
          op.plan_json = model::ToJson(*op.plan);
          op.source = "planner";
        } else {
          why = std::string(planner::ToString(result.status)) + ": " + result.message;
        }
      } catch (const std::invalid_argument& e) {
        why = e.what();
      }
      if (!op.plan) {
        const std::string builtin = BuiltinPlanFor(hand.name, object.name);
        if (!builtin.empty()) {
          op.plan_json = std::string(datasets::BuiltinPlanJson(builtin));
          op.plan = datasets::LoadPlan(builtin).plan;
          op.source = builtin + " (planner: " + why + ")";
        } else {
          op.source = "not planned: " + why;
        }
      }
    }
    analysis::PlanCount count;
    nlohmann::ordered_json jo;
    jo["object"] = object.name;
    jo["plan_source"] = op.source;
    if (op.plan) {
      ++planned;
      const std::string sha = model::Sha256Hex(op.plan_json);
      if (sweep_id < 0) {
        analysis::SweepInfo info;
        info.plan_sha256 = sha;
        info.grid = grid;
        info.software_version = std::string(analysis::SoftwareVersion());
        info.plan_json = op.plan_json;
        info.scene_json = scene_json;
        sweep_id = store.CreateSweep(info);
      }
      std::vector<analysis::TrialSpec> specs;
      const double r_max = o.max_error_mm * 1e-3;
      const double yaw_max = o.max_yaw_deg * std::numbers::pi / 180.0;
      for (int k = 0; k < o.poses; ++k) {
        const std::uint64_t seed = analysis::TrialSeed(o.seed, static_cast<int>(i), k);
        const double r = r_max * std::sqrt(Uniform(seed, 1));
        const double phi = 2.0 * std::numbers::pi * Uniform(seed, 2);
        for (Controller c : analysis::kBothControllers) {
          analysis::TrialSpec s;
          s.plan_sha256 = sha;
          s.controller = c;
          s.error_x_m = r * std::cos(phi);
          s.error_y_m = r * std::sin(phi);
          s.yaw_rad = yaw_max * (2.0 * Uniform(seed, 3) - 1.0);
          s.seed = seed;
          s.cell_index = 0;
          s.trial_index = k;
          specs.push_back(s);
        }
      }
      const analysis::SimTrialRunner runner(hand.hand, *op.object, *op.plan, sha);
      analysis::TerminalProgress progress(err, analysis::TerminalProgress::IsTerminal(stderr));
      // Both controllers of a pose are one pair task (one shared simulation).
      (void)analysis::RunSweep(
          store, sweep_id, specs, [&](const analysis::TrialSpec& s) { return runner.Run(s); },
          [&](const analysis::TrialSpec& s) { return runner.RunPair(s); }, jobs,
          o.progress ? &progress : nullptr);
      count = analysis::CountByPlan(store.LoadTrials(sweep_id)).total;
      jo["sweep_id"] = sweep_id;
    }
    total.adaptive_successes += count.adaptive_successes;
    total.adaptive_trials += count.adaptive_trials;
    total.non_adaptive_successes += count.non_adaptive_successes;
    total.non_adaptive_trials += count.non_adaptive_trials;
    jo["adaptive"] = {{"successes", count.adaptive_successes}, {"trials", count.adaptive_trials}};
    jo["non_adaptive"] = {{"successes", count.non_adaptive_successes},
                          {"trials", count.non_adaptive_trials}};
    j_objects.push_back(jo);
    if (!o.json) {
      out << std::left << std::setw(24) << object.name << std::right << " adaptive "
          << std::setw(4) << count.adaptive_successes << "/" << std::left << std::setw(4)
          << count.adaptive_trials << std::right << " non-adaptive " << std::setw(4)
          << count.non_adaptive_successes << "/" << std::left << std::setw(4)
          << count.non_adaptive_trials << std::right << "  plan: " << op.source << "\n";
    }
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["hand"] = hand.name;
    j["db"] = o.db;
    j["poses"] = o.poses;
    j["objects"] = j_objects;
    j["objects_planned"] = planned;
    j["total"] = {{"adaptive", {{"successes", total.adaptive_successes},
                                {"trials", total.adaptive_trials}}},
                  {"non_adaptive", {{"successes", total.non_adaptive_successes},
                                    {"trials", total.non_adaptive_trials}}}};
    out << j.dump(2) << "\n";
  } else {
    out << "total: adaptive " << total.adaptive_successes << "/" << total.adaptive_trials
        << " vs non-adaptive " << total.non_adaptive_successes << "/"
        << total.non_adaptive_trials << " (paper, 10 objects: 231/240 vs 188/240); " << planned
        << " of " << names.size() << " objects planned\n";
  }
  return kExitOk;
}

void AddBenchmarkCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<BenchmarkOptions>();
  CLI::App* sub = app.add_subcommand(
      "benchmark",
      "Object-set benchmark: plan each object, run both controllers at N random poses, count "
      "successes per object and in total (paper: 231/240 vs 188/240)");
  sub->add_option("--hand", options->hand, "Built-in hand or URDF file")->capture_default_str();
  sub->add_option("--objects", options->objects,
                  "Comma-separated built-in objects or mesh files, or a folder of meshes")
      ->capture_default_str();
  sub->add_option("--poses", options->poses, "Random poses per object")->capture_default_str();
  sub->add_option("--max-error-mm", options->max_error_mm,
                  "Pose position error: uniform in a disc of this radius [mm]")
      ->capture_default_str();
  sub->add_option("--max-yaw-deg", options->max_yaw_deg, "Pose yaw error: uniform in ±this [deg]")
      ->capture_default_str();
  sub->add_option("--db", options->db, "Results store (SQLite)")->capture_default_str();
  sub->add_flag("--resume", options->resume, "Continue matching benchmark sweeps of --db");
  sub->add_option("--jobs", options->jobs, "Threads (default: all cores)");
  sub->add_option("--seed", options->seed, "Base seed")->capture_default_str();
  sub->add_option("--plan-timeout-s", options->plan_timeout_s, "Planner budget per object [s]")
      ->capture_default_str();
  sub->add_flag("--json", options->json, "Machine-readable JSON output on stdout");
  sub->add_flag("!--no-progress", options->progress, "No progress on stderr");
  sub->callback([options, &run] {
    run = [options] { return RunBenchmarkCommand(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
