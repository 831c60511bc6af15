// `vsgrasp coverage`: the tolerated position-error region of a plan, adaptive vs non-adaptive.

#include "cli/coverage_command.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "analysis/coverage.h"
#include "analysis/envelope.h"
#include "analysis/mpi_cluster.h"
#include "analysis/physics_params.h"
#include "analysis/refine.h"
#include "analysis/runner.h"
#include "analysis/scene.h"
#include "analysis/sim_trial.h"
#include "cli/commands.h"
#include "cli/report_viewer.h"
#include "cli/terminal_progress.h"
#include "cli/view_command.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/format.h"
#include "model/sha256.h"
#include "reports/html_report.h"
#include "reports/report_data.h"

namespace vsg::cli {
namespace {

using analysis::Controller;

std::string ReadPlanText(const datasets::LoadedPlan& loaded, const std::string& name) {
  std::string text;
  if (name.rfind(datasets::kBuiltinPlanPrefix, 0) == 0) {
    text = std::string(datasets::BuiltinPlanJson(name));
  } else {
    std::ifstream in(name, std::ios::binary);
    if (!in) {
      throw std::invalid_argument("plan '" + name + "': cannot read: " + std::strerror(errno));
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  if (model::Sha256Hex(text) != loaded.sha256) {
    throw std::invalid_argument("plan '" + name + "' changed while it was being read");
  }
  return text;
}

std::string Mm(const std::optional<double>& v) { return v ? model::FormatFixed(*v * 1e3, 1) : "-"; }

nlohmann::ordered_json ControllerJson(const analysis::ControllerCoverage& c) {
  nlohmann::ordered_json j;
  j["trials"] = c.trials;
  j["successes"] = c.successes;
  j["missing_trials"] = c.missing_trials;
  j["inferred_cells"] = c.inferred_cells;
  j["area_m2"] = c.area_m2;
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  j["tolerated_m"] = {{"plus_x", opt(c.tolerated.plus_x_m)},
                      {"minus_x", opt(c.tolerated.minus_x_m)},
                      {"plus_y", opt(c.tolerated.plus_y_m)},
                      {"minus_y", opt(c.tolerated.minus_y_m)}};
  return j;
}

int AutoRefineLevels(const analysis::GridSpec& grid) {
  const int hx = static_cast<int>(std::lround(grid.range_x_m / grid.step_m));
  const int hy = static_cast<int>(std::lround(grid.range_y_m / grid.step_m));
  int levels = 3;
  while (levels > 0 && (hx % (1 << levels) != 0 || hy % (1 << levels) != 0)) --levels;
  return levels;
}

// What UpdateTracks did.
struct TrackUpdate {
  std::int64_t stored = 0;       // tracks of the sweep in the store afterwards
  std::int64_t removed = 0;      // tracks deleted (not asked for)
  std::int64_t resimulated = 0;  // trials run again for a missing track
};

// Leaves exactly the tracks `mode` asks for in the sweep: deletes the others (the sweep
// records every trial's track while it runs, the boundary is known only at the end) and
// re-simulates the trials that have none (stored by an earlier run without recording: the same
// seed gives the same trial bit for bit), pairs together, on `jobs` threads.
TrackUpdate UpdateTracks(analysis::ResultsStore& store, const analysis::SweepInfo& sweep,
                         const std::vector<analysis::TrialRecord>& records,
                         analysis::RecordTracks mode, const analysis::SimTrialRunner& runner,
                         int jobs) {
  TrackUpdate u;
  const std::vector<analysis::TrialSpec> keep = analysis::TracksToKeep(mode, sweep, records);
  const std::vector<analysis::TrialSpec> have = store.TrackSpecs(sweep.id);
  // The store's key of a trial: controller, errors, yaw, seed.
  using Key = std::tuple<int, double, double, double, std::uint64_t>;
  auto key = [](const analysis::TrialSpec& s) {
    return Key{static_cast<int>(s.controller), s.trial.error_x_m, s.trial.error_y_m,
               s.trial.error_yaw_rad, s.trial.seed};
  };
  std::set<Key> keep_keys, have_keys;
  for (const analysis::TrialSpec& s : keep) keep_keys.insert(key(s));
  for (const analysis::TrialSpec& s : have) have_keys.insert(key(s));
  std::vector<analysis::TrialSpec> drop, missing;
  for (const analysis::TrialSpec& s : have) {
    if (keep_keys.count(key(s)) == 0) drop.push_back(s);
  }
  for (const analysis::TrialSpec& s : keep) {
    if (have_keys.count(key(s)) == 0) missing.push_back(s);
  }
  u.removed = store.DeleteTracks(sweep.id, drop);
  if (u.removed > 0) store.Vacuum();
  const std::vector<analysis::SweepTask> tasks = analysis::GroupByTrialKey(missing);
  std::vector<std::vector<analysis::TrialRecord>> done(tasks.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (std::size_t k = next.fetch_add(1); k < tasks.size(); k = next.fetch_add(1)) {
      try {
        const analysis::SweepTask& t = tasks[k];
        if (t.is_pair()) {
          analysis::RecordPair p = runner.RunPair(t.specs[0], nullptr, nullptr, true);
          done[k] = {std::move(p.adaptive), std::move(p.non_adaptive)};
        } else {
          done[k] = {runner.Run(t.specs[0], nullptr, true)};
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(jobs, static_cast<int>(tasks.size())); ++t) {
    pool.emplace_back(worker);
  }
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  std::vector<std::pair<analysis::TrialSpec, std::string>> put;
  for (const auto& records_of_task : done) {
    for (const analysis::TrialRecord& r : records_of_task) {
      put.emplace_back(r.spec, r.pose_track);
      ++u.resimulated;
    }
  }
  store.PutTracks(sweep.id, put);
  u.stored = static_cast<std::int64_t>(store.TrackSpecs(sweep.id).size());
  return u;
}

}  // namespace

nlohmann::ordered_json CoverageJson(const analysis::SweepInfo& sweep,
                                    const analysis::CoverageReport& report, const std::string& db) {
  nlohmann::ordered_json j;
  j["db"] = db;
  j["sweep_id"] = sweep.id;
  j["plan_sha256"] = sweep.plan_sha256;
  j["grid"] = nlohmann::ordered_json::parse(analysis::GridJson(sweep.grid));
  j["yaw_rad"] = report.yaw_rad;
  j["adaptive"] = ControllerJson(report.adaptive);
  j["non_adaptive"] = ControllerJson(report.non_adaptive);
  j["area_ratio"] =
      report.area_ratio ? nlohmann::ordered_json(*report.area_ratio) : nlohmann::ordered_json();
  j["area_increase_percent"] = report.area_increase_percent
                                   ? nlohmann::ordered_json(*report.area_increase_percent)
                                   : nlohmann::ordered_json();
  return j;
}

void PrintCoverage(const analysis::SweepInfo& sweep, const analysis::CoverageReport& report,
                   std::ostream& out) {
  const analysis::GridSpec& g = sweep.grid;
  std::ostringstream head;
  head << std::fixed << std::setprecision(1) << "grid              ±" << g.range_x_m * 1e3
       << " mm x ±" << g.range_y_m * 1e3 << " mm, step " << g.step_m * 1e3 << " mm ("
       << g.cells_x() << " x " << g.cells_y() << " cells), " << g.trials_per_cell
       << " trials per cell and controller";
  if (g.refine_levels > 0) {
    head << ", refined: " << g.refine_levels << " levels, " << report.adaptive.inferred_cells
         << " cells inferred";
  }
  out << head.str() << "\n";
  out << "controller      trials  successes  area [cm^2]   tolerated error [mm]: +x    -x    "
         "+y    -y\n";
  for (const analysis::ControllerCoverage* c : {&report.adaptive, &report.non_adaptive}) {
    char line[200];
    std::snprintf(line, sizeof line, "%-14s %7d %10d %12.2f %28s %5s %5s %5s",
                  std::string(executor::ToString(c->controller)).c_str(), c->trials, c->successes,
                  c->area_m2 * 1e4, Mm(c->tolerated.plus_x_m).c_str(),
                  Mm(c->tolerated.minus_x_m).c_str(), Mm(c->tolerated.plus_y_m).c_str(),
                  Mm(c->tolerated.minus_y_m).c_str());
    out << line << "\n";
  }
  if (report.area_ratio) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "area ratio        %.3f (adaptive / non-adaptive), increase %+.1f %%",
                  *report.area_ratio, *report.area_increase_percent);
    out << line << "\n";
  } else {
    out << "area ratio        undefined: the non-adaptive area is 0\n";
  }
  const int missing = report.adaptive.missing_trials + report.non_adaptive.missing_trials;
  if (missing > 0) out << "missing trials    " << missing << " (resume with --resume)\n";
}

std::string CoverageCsv(const analysis::CoverageReport& report) {
  std::ostringstream out;
  out << "error_x_m,error_y_m,yaw_rad,adaptive_trials,adaptive_successes,adaptive_rate,"
         "non_adaptive_trials,non_adaptive_successes,non_adaptive_rate,inferred\n";
  out << std::setprecision(17);
  for (std::size_t k = 0; k < report.adaptive.cells.size(); ++k) {
    const analysis::CellRate& a = report.adaptive.cells[k];
    const analysis::CellRate& n = report.non_adaptive.cells[k];
    out << a.cell.error_x_m << ',' << a.cell.error_y_m << ',' << a.cell.yaw_rad << ','
        << a.trials << ',' << a.successes << ',' << a.rate() << ',' << n.trials << ','
        << n.successes << ',' << n.rate() << ',' << (a.inferred ? 1 : 0) << '\n';
  }
  return out.str();
}

analysis::GridSpec CoverageGrid(const CoverageOptions& o) {
  if (!std::isfinite(o.range_mm) || o.range_mm < 0.0) {
    throw std::invalid_argument("--range-mm: must be finite and >= 0 (got " +
                                std::to_string(o.range_mm) + ")");
  }
  if (!std::isfinite(o.step_mm) || o.step_mm <= 0.0) {
    throw std::invalid_argument("--step-mm: must be finite and > 0 (got " +
                                std::to_string(o.step_mm) + ")");
  }
  if (o.trials < 1) {
    throw std::invalid_argument("--trials: must be >= 1 (got " + std::to_string(o.trials) + ")");
  }
  if (o.refine_levels < 0) {
    throw std::invalid_argument("--refine-levels: must be >= 0 (got " +
                                std::to_string(o.refine_levels) + ")");
  }
  analysis::GridSpec grid;
  grid.range_x_m = grid.range_y_m = o.range_mm * 1e-3;
  grid.step_m = o.step_mm * 1e-3;
  grid.trials_per_cell = o.trials;
  grid.base_seed = o.seed;
  try {
    grid.Validate();
    if (o.refine) {
      grid.refine_levels = o.refine_levels > 0 ? o.refine_levels : AutoRefineLevels(grid);
      if (grid.refine_levels == 0) {
        throw std::invalid_argument("--refine: the range is an odd number of steps, so there is "
                                    "no coarser grid; use a range of an even number of steps");
      }
    }
    grid.Validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("--refine", 0) == 0) throw;
    throw std::invalid_argument("--range-mm/--step-mm/--refine-levels: " + what);
  }
  return grid;
}

int RunCoverageCommand(const CoverageOptions& o, std::ostream& out, std::ostream& err) {
  if (o.jobs < 0) {
    throw std::invalid_argument("--jobs: must be >= 1, or 0 for all cores (got " +
                                std::to_string(o.jobs) + ")");
  }
  const analysis::GridSpec grid = CoverageGrid(o);
  analysis::RecordTracks record_tracks = analysis::RecordTracks::kBoundary;
  try {
    record_tracks = analysis::RecordTracksFromString(o.record_tracks);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--record-tracks: ") + e.what());
  }
  const bool record = record_tracks != analysis::RecordTracks::kNone;
  const int jobs =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  // Every input is checked before the first trial.
  const datasets::LoadedPlan loaded = datasets::LoadPlan(o.plan);
  const std::string plan_text = ReadPlanText(loaded, o.plan);
  const datasets::LoadedHand hand = datasets::LoadHand(o.hand.value_or(loaded.plan.hand.name));
  const std::vector<std::string> changes = datasets::HandChanges(loaded.plan, hand, loaded.name);
  // --hand only says where the plan's hand is: a map of another hand under this plan would mix
  // two hands in one sweep of the store.
  if (o.hand && !changes.empty()) {
    throw std::invalid_argument("--hand '" + *o.hand + "': " + changes.front() +
                                "; --hand locates the plan's own hand (re-plan for another)");
  }
  for (const std::string& change : changes) {
    err << "vsgrasp coverage: warning: " << change << "; re-plan for this hand\n";
  }
  datasets::CheckPlanAgainstHand(loaded.plan, hand.hand, loaded.name);
  const datasets::LoadedObject object = datasets::LoadPlanObject(loaded);
  const sim::TrialConfig physics = ApplyPhysicsFlags(o.physics, sim::TrialConfig{});
  const std::string physics_json = analysis::PhysicsJson(physics);
  const analysis::SimTrialRunner runner(hand.hand, object.object, loaded.plan, loaded.sha256,
                                        physics);

  std::unique_ptr<analysis::Cluster> cluster = analysis::MakeCluster();
  const bool root = cluster->rank() == 0;

  // Rank 0 finds or creates the sweep; every rank learns its id (−1: rank 0 failed).
  std::int64_t sweep_id = -1;
  std::exception_ptr setup_error;
  if (root) {
    try {
      analysis::ResultsStore store(o.db);
      if (o.resume) {
        for (const analysis::SweepInfo& s : store.ListSweeps()) {
          // The same physics (compared as configurations: a sweep stored by a version with
          // fewer parameters, e.g. the single contact.friction, reads with the defaults of the
          // rest), or a sweep stored before they were recorded, run now with the defaults.
          const bool same_physics = analysis::SameStoredPhysics(s.physics_json, physics);
          if (s.plan_sha256 == loaded.sha256 && s.grid == grid && same_physics) sweep_id = s.id;
        }
        if (sweep_id < 0) {
          throw std::invalid_argument("--resume: '" + o.db + "' has no sweep of plan '" +
                                      loaded.name +
                                      "' with this grid (range, step, trials, seed, refinement) and physics; "
                                      "run without --resume to start one");
        }
      } else {
        analysis::SweepInfo info;
        info.plan_sha256 = loaded.sha256;
        info.grid = grid;
        info.software_version = std::string(analysis::SoftwareVersion());
        info.plan_json = plan_text;
        info.scene_json = analysis::AddGeometricEnvelope(
            analysis::MakeSceneJson(loaded.plan, object.object, grid), loaded.plan, hand.hand,
            object.object, grid);
        info.physics_json = physics_json;
        sweep_id = store.CreateSweep(info);
      }
    } catch (...) {
      setup_error = std::current_exception();
      sweep_id = -1;
    }
  }
  sweep_id = cluster->Broadcast(sweep_id);
  if (setup_error) std::rethrow_exception(setup_error);
  if (sweep_id < 0) return kExitBadInput;  // rank 0 reported it

  TerminalProgress progress(err, IsTerminal(stderr));
  if (root && !o.json) {
    out << "coverage of " << loaded.name << ": sweep " << sweep_id << " in " << o.db << ", "
        << jobs << " threads" << (cluster->size() > 1 ? " per rank, " : "")
        << (cluster->size() > 1 ? std::to_string(cluster->size()) + " MPI ranks" : "") << "\n"
        << std::flush;
  }
  const analysis::CoverageRunSummary summary = analysis::RunCoverage(
      o.db, sweep_id, [&](const analysis::TrialSpec& s) { return runner.Run(s, nullptr, record); },
      [&](const analysis::TrialSpec& s) { return runner.RunPair(s, nullptr, nullptr, record); },
      jobs, root && o.progress ? &progress : nullptr, cluster.get());
  if (!root) return kExitOk;

  analysis::ResultsStore store(o.db);
  const analysis::SweepInfo sweep = store.LoadSweep(sweep_id);
  const std::vector<analysis::TrialRecord> records = store.LoadTrials(sweep_id);
  const analysis::CoverageReport report = analysis::CalcCoverage(sweep.grid, records);
  const TrackUpdate tracks = UpdateTracks(store, sweep, records, record_tracks, runner, jobs);

  std::optional<analysis::TrialSpec> series_spec;
  if (o.time_series) {
    series_spec = analysis::ChooseTimeSeriesTrial(sweep, records);
    bool have = false;
    for (const auto& [spec, csv] : store.GetTimeSeries(sweep_id)) have = have || spec == *series_spec;
    if (!have) {
      std::string csv;
      (void)runner.Run(*series_spec, &csv);
      store.PutTimeSeries(sweep_id, *series_spec, csv);
    }
  }

  if (o.json) {
    nlohmann::ordered_json j = CoverageJson(sweep, report, o.db);
    j["plan"] = loaded.name;
    j["run"] = {{"trials_run", summary.run},
                {"trials_resumed", summary.skipped},
                {"rounds", summary.rounds},
                {"trials_in_store", summary.total_in_store},
                {"ranks", cluster->size()},
                {"jobs", jobs}};
    j["tracks"] = {{"record", o.record_tracks},
                   {"stored", tracks.stored},
                   {"removed", tracks.removed},
                   {"resimulated", tracks.resimulated}};
    if (series_spec) {
      j["time_series"] = {{"controller", std::string(executor::ToString(series_spec->controller))},
                          {"error_m", {series_spec->trial.error_x_m, series_spec->trial.error_y_m}},
                          {"seed", series_spec->trial.seed}};
    }
    out << j.dump(2) << "\n";
  } else {
    out << "trials            " << summary.run << " run now, " << summary.skipped
        << " resumed from the store, " << summary.total_in_store << " in the sweep\n";
    PrintCoverage(sweep, report, out);
    out << "pose tracks       " << tracks.stored << " stored (--record-tracks " << o.record_tracks
        << ")";
    if (tracks.resimulated > 0)
      out << ", " << tracks.resimulated << " trials re-simulated for them";
    out << "\n";
    if (series_spec) {
      out << std::fixed << std::setprecision(1) << "time series       "
          << executor::ToString(series_spec->controller) << " trial at ("
          << series_spec->trial.error_x_m * 1e3 << ", " << series_spec->trial.error_y_m * 1e3
          << ") mm, seed " << series_spec->trial.seed << ", stored in the results file\n";
    }
  }
  return kExitOk;
}

int RunCoverageDemo(bool json_output, std::ostream& out, std::ostream& err) {
  const std::filesystem::path dir = kDemoFolder;
  std::filesystem::create_directories(dir);
  CoverageOptions o;
  o.plan = "builtin:" + std::string(datasets::kDefaultHand) + "/" +
           std::string(datasets::kDefaultObject) + "/3-finger-top";
  o.range_mm = 40.0;
  o.step_mm = 10.0;
  o.trials = 1;
  o.db = (dir / "demo.sqlite").string();
  o.json = false;
  // Resume the demo's own sweep when it is there (a second `vsgrasp demo` only reports).
  const std::string plan_sha = datasets::LoadPlan(o.plan).sha256;
  const analysis::GridSpec grid = CoverageGrid(o);
  if (std::filesystem::exists(o.db)) {
    const analysis::ResultsStore store(o.db);
    for (const analysis::SweepInfo& s : store.ListSweeps()) {
      o.resume = o.resume || (s.plan_sha256 == plan_sha && s.grid == grid);
    }
  }
  if (!json_output) {
    out << "vsgrasp demo: coverage of the built-in default plan " << o.plan
        << ", adaptive vs non-adaptive (paper Fig. 5), results in " << dir.string() << "/\n";
  }
  std::ostringstream text;
  const int rc = RunCoverageCommand(o, text, err);
  if (rc != kExitOk) return rc;

  analysis::ResultsStore store(o.db);
  const analysis::SweepInfo sweep = store.ListSweeps().back();
  const analysis::CoverageReport report =
      analysis::CalcCoverage(sweep.grid, store.LoadTrials(sweep.id));
  nlohmann::ordered_json j = CoverageJson(sweep, report, o.db);
  j["plan"] = o.plan;
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
    f << content;
    f.flush();
    if (!f) throw std::runtime_error("demo: cannot write '" + (dir / name).string() + "'");
  };
  write("coverage.txt", text.str());
  write("coverage.json", j.dump(2) + "\n");
  write("coverage.csv", CoverageCsv(report));

  // The HTML report, from the results file alone.
  reports::LoadOptions load;
  load.sweep_id = sweep.id;
  load.generator_version = std::string(analysis::SoftwareVersion());
  std::ostringstream html;
  reports::ReportData report_data = reports::LoadReportData(store, load);
  AddReportViewer(store, &report_data, ThreeJsDir());
  reports::WriteHtmlReport(report_data, html);
  write("report.html", html.str());

  if (json_output) {
    j["files"] = {(dir / "coverage.txt").string(), (dir / "coverage.json").string(),
                  (dir / "coverage.csv").string(), (dir / "report.html").string()};
    out << j.dump(2) << "\n";
  } else {
    out << text.str() << "wrote             " << (dir / "coverage.txt").string() << ", "
        << (dir / "coverage.json").string() << ", " << (dir / "coverage.csv").string() << ", "
        << (dir / "report.html").string() << "\n";
  }
  return kExitOk;
}

void AddCoverageCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<CoverageOptions>();
  CLI::App* sub = app.add_subcommand(
      "coverage",
      "Tolerated object position-error region of a plan, adaptive vs non-adaptive (paper Fig. 5): "
      "simulate an error grid on all cores (or under mpirun), store every trial in SQLite");
  sub->add_option("--plan", options->plan,
                  "Built-in plan (builtin:<hand>/<object>/<set-up>) or a plan JSON file")
      ->capture_default_str();
  sub->add_option("--range-mm", options->range_mm, "Largest |error| along x and y [mm]")
      ->capture_default_str();
  sub->add_option("--step-mm", options->step_mm, "Cell size [mm]")->capture_default_str();
  sub->add_option("--trials", options->trials, "Seeded trials per cell and controller")
      ->capture_default_str();
  sub->add_flag("--refine", options->refine,
                "Adaptive refinement: coarse pass, then trials only on the success boundary");
  sub->add_option("--refine-levels", options->refine_levels,
                  "With --refine: levels (coarse step = step x 2^levels); 0 picks up to 3");
  sub->add_option("--hand", options->hand,
                  "Where the plan's hand is: built-in name or URDF file (default: the plan's "
                  "hand.name from the working folder); its hashes must be the plan's");
  sub->add_option("--db", options->db, "Results store (SQLite)")->capture_default_str();
  sub->add_flag("--resume", options->resume, "Continue the newest matching sweep of --db");
  sub->add_option("--jobs", options->jobs, "Threads per process (default: all cores)");
  sub->add_option("--seed", options->seed, "Base seed of the sweep")->capture_default_str();
  sub->add_flag("--json", options->json, "Machine-readable JSON output on stdout");
  AddPhysicsFlags(sub, &options->physics);
  sub->add_flag("!--no-progress", options->progress, "No progress on stderr");
  sub->add_option(
         "--record-tracks", options->record_tracks,
         "Which trials keep their 3D pose track for the report's viewer: all, boundary "
         "(cells whose outcome differs from a neighbour's, and the report's trial) or none")
      ->capture_default_str();
  sub->add_flag("!--no-time-series", options->time_series,
                "Do not record the chosen trial's time series after the sweep");
  sub->callback([options, &run] {
    run = [options] { return RunCoverageCommand(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
