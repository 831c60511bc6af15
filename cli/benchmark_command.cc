// `vsgrasp benchmark`: success counts of both controllers over an object set at random poses.
//
// Every object runs in a child process of its own (analysis::RunInChildProcess): loading,
// planning and simulating it. Whatever goes wrong with one object — a mesh that does not load,
// no grasp found, an exception in the simulation, even a crash (a signal) — ends only that
// object, which is reported with its status and reason (and stored, benchmark_objects), and
// the run goes on to the next.

#include "cli/benchmark_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "analysis/isolate.h"
#include "analysis/metrics.h"
#include "analysis/physics_params.h"
#include "analysis/results_store.h"
#include "analysis/runner.h"
#include "analysis/scene.h"
#include "analysis/sim_trial.h"
#include "cli/commands.h"
#include "cli/terminal_progress.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/sha256.h"
#include "planner/plan.h"
#include "reports/benchmark_report.h"
#include "reports/paper_reference.h"

namespace vsg::cli {
namespace {

using analysis::Controller;

bool IsMeshFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off";
}

struct ObjectList {
  std::vector<std::string> names;    // built-in names or mesh paths, in run order
  std::vector<std::string> skipped;  // files of a folder that are not meshes (by extension)
};

ObjectList ListObjects(const std::string& text) {
  ObjectList list;
  std::error_code ec;
  if (std::filesystem::is_directory(text, ec)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(text, ec)) {
      if (!entry.is_regular_file()) continue;
      (IsMeshFile(entry.path()) ? list.names : list.skipped).push_back(entry.path().string());
    }
    std::sort(list.names.begin(), list.names.end());
    std::sort(list.skipped.begin(), list.skipped.end());
    if (list.names.empty()) {
      throw std::invalid_argument("--objects: folder '" + text +
                                  "' has no mesh file (.obj, .ply, .stl, .off)");
    }
    return list;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) {
      throw std::invalid_argument("--objects: '" + text + "' has an empty name");
    }
    list.names.push_back(item);
  }
  if (list.names.empty()) throw std::invalid_argument("--objects: no object given");
  return list;
}

// Uniform in [0, 1) from a trial seed and a stream number.
double Uniform(std::uint64_t seed, std::uint64_t stream) {
  return static_cast<double>(analysis::SplitMix64(seed ^ (stream * 0x9e3779b97f4a7c15ULL)) >> 11) *
         0x1.0p-53;
}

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

// The name an object is shown by before it is loaded: a built-in name, or a file name.
std::string ShownName(const std::string& name_or_path) {
  const std::filesystem::path p(name_or_path);
  return p.has_filename() ? p.filename().string() : name_or_path;
}

using internal::ObjectResult;

nlohmann::json ToJson(const ObjectResult& r) {
  return {{"object", r.object},
          {"status", r.status},
          {"message", r.message},
          {"plan_source", r.plan_source},
          {"sweep_id", r.sweep_id}};
}

ObjectResult ObjectResultFromJson(const nlohmann::json& j) {
  ObjectResult r;
  r.object = j.at("object").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.message = j.at("message").get<std::string>();
  r.plan_source = j.at("plan_source").get<std::string>();
  r.sweep_id = j.at("sweep_id").get<std::int64_t>();
  return r;
}

struct RunContext {
  const BenchmarkOptions& o;
  const datasets::LoadedHand& hand;
  const analysis::GridSpec& grid;
  int jobs;
  std::ostream& err;
  /// The trials' configuration with --physics/--set applied (read once, before any object).
  const sim::TrialConfig& physics;
};

// Loads, plans and simulates object `i` (`name`), storing its sweep in its own connection to
// the store. Reports its stage as it goes ("stage loading", "stage planning", "stage
// simulating <sweep id>"), the plan's source ("plan <source>") and its result ("result
// <json>") through `send`. Every exception of a stage becomes that stage's status; only a
// crash leaves without a result.
void RunObject(const RunContext& ctx, int i, const std::string& name,
               const analysis::ChildSend& send) {
  const BenchmarkOptions& o = ctx.o;
  ObjectResult result;
  result.object = ShownName(name);
  auto finish = [&](std::string status, std::string message) {
    result.status = std::move(status);
    result.message = std::move(message);
    send("result " + ToJson(result).dump());
  };
  send("stage loading");
  std::optional<datasets::LoadedObject> object;
  try {
    object = datasets::LoadObject(name);
    result.object = object->name;
  } catch (const std::exception& e) {
    return finish("not_loaded", e.what());
  }
  std::ostringstream scene;
  scene << "{\"kind\": \"benchmark\", \"hand\": " << analysis::JsonString(ctx.hand.name)
        << ", \"object\": " << analysis::JsonString(object->name) << ", \"object_index\": " << i
        << ", \"poses\": " << o.poses
        << ", \"max_error_m\": " << analysis::JsonNumber(o.max_error_mm * 1e-3)
        << ", \"max_yaw_rad\": " << analysis::JsonNumber(o.max_yaw_deg * std::numbers::pi / 180)
        << (o.disturb ? ", \"disturb\": true" : "") << "}";
  const std::string scene_json = scene.str();
  analysis::ResultsStore store(o.db);  // this process's own connection

  // Resume: a sweep of this object with the same settings keeps its plan.
  std::optional<model::GraspPlan> plan;
  std::string plan_json;
  std::int64_t sweep_id = -1;
  if (o.resume) {
    for (const analysis::SweepInfo& s : store.ListSweeps()) {
      if (s.scene_json == scene_json && s.grid == ctx.grid && !s.plan_json.empty()) {
        sweep_id = s.id;
        plan_json = s.plan_json;
        plan = model::GraspPlanFromJson(s.plan_json, o.db);
        result.plan_source = "stored plan (resumed)";
      }
    }
  }
  if (!plan) {
    send("stage planning");
    std::string why;
    std::string failed;  // an exception of the planner, not a "no grasp" answer
    try {
      planner::PlanRequest request;
      request.timeout_s = o.plan_timeout_s;
      request.hand_asset = {ctx.hand.name, ctx.hand.sha256, {}};
      request.object_asset = {object->name, object->sha256, {}};
      planner::PlanResult planned = planner::PlanGrasp(ctx.hand.hand, object->object, request);
      if (planned.status == planner::PlanStatus::kSolved && planned.plan) {
        datasets::CheckPlanAgainstHand(*planned.plan, ctx.hand.hand, "planner");
        plan = std::move(planned.plan);
        plan_json = model::ToJson(*plan);
        result.plan_source = "planner";
      } else {
        why = std::string(planner::ToString(planned.status)) + ": " + planned.message;
      }
    } catch (const std::exception& e) {
      failed = e.what();
      why = failed;
    }
    if (!plan) {
      const std::string builtin = BuiltinPlanFor(ctx.hand.name, object->name);
      if (!builtin.empty()) {
        plan_json = std::string(datasets::BuiltinPlanJson(builtin));
        plan = datasets::LoadPlan(builtin).plan;
        result.plan_source = builtin + " (planner: " + why + ")";
      } else {
        return finish(failed.empty() ? "not_planned" : "planning_failed", why);
      }
    }
  }
  const std::string sha = model::Sha256Hex(plan_json);
  if (sweep_id < 0) {
    analysis::SweepInfo info;
    info.plan_sha256 = sha;
    info.grid = ctx.grid;
    info.software_version = std::string(analysis::SoftwareVersion());
    info.plan_json = plan_json;
    info.scene_json = scene_json;
    info.physics_json = analysis::PhysicsJson(ctx.physics);
    sweep_id = store.CreateSweep(info);
  }
  result.sweep_id = sweep_id;
  send("plan " + result.plan_source);  // kept by the parent should the simulation crash
  send("stage simulating " + std::to_string(sweep_id));
  std::vector<analysis::TrialSpec> specs;
  const double r_max = o.max_error_mm * 1e-3;
  const double yaw_max = o.max_yaw_deg * std::numbers::pi / 180.0;
  for (int k = 0; k < o.poses; ++k) {
    const std::uint64_t seed = analysis::TrialSeed(o.seed, i, k);
    const double r = r_max * std::sqrt(Uniform(seed, 1));
    const double phi = 2.0 * std::numbers::pi * Uniform(seed, 2);
    for (Controller c : analysis::kBothControllers) {
      analysis::TrialSpec s;
      s.plan_sha256 = sha;
      s.controller = c;
      s.trial.error_x_m = r * std::cos(phi);
      s.trial.error_y_m = r * std::sin(phi);
      s.trial.error_yaw_rad = yaw_max * (2.0 * Uniform(seed, 3) - 1.0);
      s.trial.seed = seed;
      s.cell_index = 0;
      s.trial_index = k;
      specs.push_back(s);
    }
  }
  try {
    sim::TrialConfig config = ctx.physics;
    config.disturb = o.disturb;  // DexGraspBench's defaults (sim/trial.h)
    const analysis::SimTrialRunner runner(ctx.hand.hand, object->object, *plan, sha, config);
    TerminalProgress progress(ctx.err, IsTerminal(stderr));
    // Both controllers of a pose are one pair task (one shared simulation).
    (void)analysis::RunSweep(
        store, sweep_id, specs, [&](const analysis::TrialSpec& s) { return runner.Run(s); },
        [&](const analysis::TrialSpec& s) { return runner.RunPair(s); }, ctx.jobs,
        o.progress ? &progress : nullptr);
  } catch (const std::exception& e) {
    return finish("simulation_failed", e.what());
  }
  finish("ok", "");
}

// One controller's counts for the JSON output: successes (lifted) and trials, and with the
// disturbance test the lifts that went through it and those held under it.
nlohmann::ordered_json Counts(const analysis::PlanCount& c, Controller controller, bool disturb) {
  const bool a = controller == Controller::kAdaptive;
  nlohmann::ordered_json j;
  j["successes"] = a ? c.adaptive_successes : c.non_adaptive_successes;
  j["trials"] = a ? c.adaptive_trials : c.non_adaptive_trials;
  if (disturb) {
    j["lifted"] = a ? c.adaptive_successes : c.non_adaptive_successes;
    j["disturbed"] = a ? c.adaptive_disturbed : c.non_adaptive_disturbed;
    j["held_under_disturbance"] = a ? c.adaptive_held : c.non_adaptive_held;
  }
  return j;
}

std::string Rate(int successes, int trials) {
  if (trials <= 0) return "   -  ";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << std::setw(5)
    << 100.0 * successes / static_cast<double>(trials) << "%";
  return s.str();
}

}  // namespace

namespace internal {

ObjectResult ResultFromChild(const std::string& name, const analysis::ChildOutcome& child) {
  ObjectResult result;
  result.object = ShownName(name);
  std::string stage = "starting";
  std::istringstream lines(child.messages);
  std::string line;
  bool have_result = false;
  while (std::getline(lines, line)) {
    try {
      if (line.rfind("stage ", 0) == 0) {
        stage = line.substr(6);
        if (stage.rfind("simulating ", 0) == 0) {
          result.sweep_id = std::stoll(stage.substr(11));
          stage = "simulating";
        }
      } else if (line.rfind("plan ", 0) == 0) {
        result.plan_source = line.substr(5);
      } else if (line.rfind("result ", 0) == 0) {
        result = ObjectResultFromJson(nlohmann::json::parse(line.substr(7)));
        have_result = true;
      }
    } catch (const std::exception& e) {  // a message cut short by the crash: not a result
      stage += " (unreadable message from the object's process: " + std::string(e.what()) + ")";
    }
  }
  if (have_result && child.exited && child.exit_code == 0) return result;
  result.status = "crashed";
  result.message = "the object's process ended while " + stage + ": " + child.Describe();
  return result;
}

}  // namespace internal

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
  const ObjectList list = ListObjects(o.objects);
  const std::vector<std::string>& names = list.names;
  // Opened (created, migrated) once here, before any object runs in its own process.
  analysis::ResultsStore store(o.db);

  analysis::GridSpec grid;
  grid.range_x_m = grid.range_y_m = 0.0;
  grid.step_m = std::max(o.max_error_mm, 1.0) * 1e-3;
  grid.trials_per_cell = o.poses;
  grid.base_seed = o.seed;
  grid.Validate();
  nlohmann::json run_settings{{"kind", "benchmark_run"},
                              {"hand", hand.name},
                              {"hand_sha256", hand.sha256},
                              {"poses", o.poses},
                              {"max_error_m", o.max_error_mm * 1e-3},
                              {"max_yaw_rad", o.max_yaw_deg * std::numbers::pi / 180.0},
                              {"seed", o.seed}};
  // A run with the disturbance test is another run (its trials carry more); without it the
  // settings are those of the runs before the test existed, so --resume still finds them.
  if (o.disturb) run_settings["disturb"] = true;
  // Likewise physics other than the defaults make another run.
  const sim::TrialConfig physics = ApplyPhysicsFlags(o.physics, sim::TrialConfig{});
  const std::string physics_changes = analysis::PhysicsChanges(physics);
  if (!physics_changes.empty()) run_settings["physics"] = physics_changes;
  const std::string run_json = run_settings.dump();
  const RunContext ctx{o, hand, grid, jobs, err, physics};

  nlohmann::ordered_json j_objects = nlohmann::ordered_json::array();
  analysis::PlanCount total;
  int planned = 0;
  std::map<std::string, int> by_status;
  const auto run_start = std::chrono::steady_clock::now();
  if (!o.json) {
    out << "benchmark of " << names.size() << " object(s) with " << hand.name << ", " << o.poses
        << " random poses each (error <= " << o.max_error_mm << " mm, yaw <= ±" << o.max_yaw_deg
        << " deg), " << jobs << " threads, store " << o.db << (o.isolate ? "" : ", in one process")
        << "\n";
    for (const std::string& s : list.skipped) {
      out << "skipped " << s << ": not a mesh file (.obj, .ply, .stl, .off)\n";
    }
    out << std::flush;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    ObjectResult r;
    if (o.isolate) {
      out << std::flush;
      err << std::flush;
      const analysis::ChildOutcome child =
          analysis::RunInChildProcess([&](const analysis::ChildSend& send) {
            RunObject(ctx, static_cast<int>(i), names[i], send);
          });
      r = internal::ResultFromChild(names[i], child);
    } else {
      std::string messages;
      try {
        RunObject(ctx, static_cast<int>(i), names[i],
                  [&](std::string_view m) { messages += std::string(m) + "\n"; });
        analysis::ChildOutcome same;
        same.exited = true;
        same.exit_code = 0;
        same.messages = messages;
        r = internal::ResultFromChild(names[i], same);
      } catch (const std::exception& e) {
        analysis::ChildOutcome threw;
        threw.exited = true;
        threw.exit_code = 70;
        threw.messages = messages + "exception: " + e.what() + "\n";
        r = internal::ResultFromChild(names[i], threw);
      }
    }
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    analysis::BenchmarkObjectRecord rec;
    rec.run_json = run_json;
    rec.object_index = static_cast<int>(i);
    rec.object = r.object;
    rec.source = names[i];
    rec.status = r.status;
    rec.message = r.message;
    rec.plan_source = r.plan_source;
    rec.sweep_id = r.sweep_id;
    rec.wall_time_s = wall_s;
    (void)store.PutBenchmarkObject(rec);

    analysis::PlanCount count;
    // Outcomes per controller (every outcome its own entry: sim_stalled, start_overlap, ...).
    std::map<std::string, int> outcomes_a, outcomes_n;
    if (r.sweep_id >= 0) {
      ++planned;
      const std::vector<analysis::TrialRecord> trials = store.LoadTrials(r.sweep_id);
      count = analysis::CountByPlan(trials).total;
      for (const analysis::TrialRecord& t : trials) {
        ++(t.spec.controller == Controller::kAdaptive ? outcomes_a : outcomes_n)[t.outcome];
      }
    }
    ++by_status[r.status];
    total.adaptive_successes += count.adaptive_successes;
    total.adaptive_trials += count.adaptive_trials;
    total.non_adaptive_successes += count.non_adaptive_successes;
    total.non_adaptive_trials += count.non_adaptive_trials;
    total.adaptive_disturbed += count.adaptive_disturbed;
    total.adaptive_held += count.adaptive_held;
    total.non_adaptive_disturbed += count.non_adaptive_disturbed;
    total.non_adaptive_held += count.non_adaptive_held;
    nlohmann::ordered_json jo;
    jo["object"] = r.object;
    jo["source"] = names[i];
    jo["status"] = r.status;
    jo["message"] = r.message;
    jo["plan_source"] = r.plan_source;
    if (r.sweep_id >= 0) jo["sweep_id"] = r.sweep_id;
    jo["adaptive"] = Counts(count, Controller::kAdaptive, o.disturb);
    jo["non_adaptive"] = Counts(count, Controller::kNonAdaptive, o.disturb);
    jo["adaptive"]["outcomes"] = outcomes_a;
    jo["non_adaptive"]["outcomes"] = outcomes_n;
    jo["wall_time_s"] = wall_s;
    j_objects.push_back(jo);
    if (!o.json) {
      out << std::left << std::setw(28) << r.object << std::setw(18) << r.status << std::right
          << " adaptive " << std::setw(4) << count.adaptive_successes << "/" << std::left
          << std::setw(4) << count.adaptive_trials << std::right << " non-adaptive " << std::setw(4)
          << count.non_adaptive_successes << "/" << std::left << std::setw(4)
          << count.non_adaptive_trials << std::right << " " << std::fixed << std::setprecision(1)
          << std::setw(7) << wall_s << " s";
      if (o.disturb) {
        out << "  held under disturbance: adaptive " << count.adaptive_held << "/"
            << count.adaptive_trials << " non-adaptive " << count.non_adaptive_held << "/"
            << count.non_adaptive_trials;
      }
      if (!r.plan_source.empty()) out << "  plan: " << r.plan_source;
      if (r.sweep_id >= 0) {
        auto list_outcomes = [&out](const std::map<std::string, int>& m) {
          bool first = true;
          for (const auto& [name, n] : m) {
            out << (first ? " " : ", ") << name << " " << n;
            first = false;
          }
        };
        out << "\n    outcomes: adaptive";
        list_outcomes(outcomes_a);
        out << "; non-adaptive";
        list_outcomes(outcomes_n);
      }
      if (!r.message.empty()) {
        std::string indented = r.message;  // a multi-line reason (a SimTK exception) indented
        for (std::size_t at = indented.find('\n'); at != std::string::npos;
             at = indented.find('\n', at + 1)) {
          indented.insert(at + 1, "    ");
        }
        out << "\n    " << indented;
      }
      out << "\n" << std::flush;
    }
  }
  const double run_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
  const auto& paper = reports::kPaperObjectSet;
  if (o.json) {
    nlohmann::ordered_json j;
    j["hand"] = hand.name;
    j["db"] = o.db;
    j["poses"] = o.poses;
    j["objects"] = j_objects;
    j["skipped"] = list.skipped;
    j["objects_planned"] = planned;
    j["status_counts"] = by_status;
    j["disturb"] = o.disturb;
    j["total"] = {{"adaptive", Counts(total, Controller::kAdaptive, o.disturb)},
                  {"non_adaptive", Counts(total, Controller::kNonAdaptive, o.disturb)}};
    j["paper"] = {
        {"objects", paper.objects},
        {"adaptive", {{"successes", paper.adaptive_successes}, {"trials", paper.trials}}},
        {"non_adaptive", {{"successes", paper.non_adaptive_successes}, {"trials", paper.trials}}}};
    j["wall_time_s"] = run_wall_s;
    out << j.dump(2) << "\n";
  } else {
    out << "total: adaptive " << total.adaptive_successes << "/" << total.adaptive_trials << " ("
        << Rate(total.adaptive_successes, total.adaptive_trials) << ") vs non-adaptive "
        << total.non_adaptive_successes << "/" << total.non_adaptive_trials << " ("
        << Rate(total.non_adaptive_successes, total.non_adaptive_trials) << "); paper, "
        << paper.objects << " objects: " << paper.adaptive_successes << "/" << paper.trials << " ("
        << Rate(paper.adaptive_successes, paper.trials) << ") vs " << paper.non_adaptive_successes
        << "/" << paper.trials << " (" << Rate(paper.non_adaptive_successes, paper.trials) << ")\n";
    if (o.disturb) {
      out << "total lifted and held under disturbance (DexGraspBench: 6 forces of 10 x weight, "
             "2 s each, < 10 cm): adaptive "
          << total.adaptive_held << "/" << total.adaptive_trials << " ("
          << Rate(total.adaptive_held, total.adaptive_trials) << ") vs non-adaptive "
          << total.non_adaptive_held << "/" << total.non_adaptive_trials << " ("
          << Rate(total.non_adaptive_held, total.non_adaptive_trials) << "); lifted: adaptive "
          << total.adaptive_successes << " vs non-adaptive " << total.non_adaptive_successes
          << " (the paper's " << paper.adaptive_successes << "/" << paper.trials << " vs "
          << paper.non_adaptive_successes << "/" << paper.trials << " counts lifts)\n";
    }
    out << planned << " of " << names.size() << " objects planned;";
    for (const auto& [status, n] : by_status) out << " " << status << " " << n << ";";
    out << " wall time " << std::fixed << std::setprecision(1) << run_wall_s << " s\n";
  }
  if (!o.html.empty()) {
    const analysis::ResultsStore reader(o.db, analysis::StoreAccess::kReadOnly);
    reports::BenchmarkReportData data = reports::LoadBenchmarkReportData(reader);
    data.generator_version = VSG_VERSION;
    std::ostringstream html;
    reports::WriteBenchmarkHtml(data, html);
    std::ofstream file(o.html, std::ios::binary | std::ios::trunc);
    file << html.str();
    file.close();
    if (!file) throw std::invalid_argument("--html '" + o.html + "': cannot write the report");
    if (!o.json) out << "report: " << o.html << "\n";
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
  AddPhysicsFlags(sub, &options->physics);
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
  sub->add_option("--html", options->html,
                  "Also write the HTML benchmark report of the store to this file");
  sub->add_flag("!--in-process", options->isolate,
                "Run every object in this process (a crash then ends the run; for debugging)");
  sub->add_flag("--json", options->json, "Machine-readable JSON output on stdout");
  sub->add_flag("!--no-progress", options->progress, "No progress on stderr");
  sub->add_flag("--disturb", options->disturb,
                "After each lift, DexGraspBench's disturbance test (six forces of 10 x the "
                "object's weight along +-x, +-y, +-z, 2 s each, held if it moves < 10 cm); "
                "counts 'lifted and held under disturbance' beside the lifts");
  sub->callback([options, &run] {
    run = [options] { return RunBenchmarkCommand(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
