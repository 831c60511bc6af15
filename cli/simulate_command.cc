#include "cli/simulate_command.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "analysis/physics_params.h"
#include "cli/commands.h"
#include "cli/trial_view.h"
#include "cli/view_command.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/config.h"
#include "sim/trial.h"

namespace vsg::cli {
namespace {

// One finite number from `text`, the whole of it.
double ParseNumber(std::string_view text, std::string_view flag, std::string_view whole) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && *first == ' ') ++first;
  while (last > first && last[-1] == ' ') --last;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || end != last || first == last || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(flag) + ": '" + std::string(whole) +
                                "' is not X,Y with two finite numbers in millimetres");
  }
  return value;
}

// "X,Y" [mm] → metres.
std::pair<double, double> ParseErrorMm(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw std::invalid_argument("--error-mm: '" + text +
                                "' is not X,Y with two finite numbers in millimetres");
  }
  const double x = ParseNumber(std::string_view(text).substr(0, comma), "--error-mm", text);
  const double y = ParseNumber(std::string_view(text).substr(comma + 1), "--error-mm", text);
  return {x * 1e-3, y * 1e-3};
}

executor::Strategy ParseController(const std::string& text) {
  if (text == "adaptive") return executor::Strategy::kAdaptive;
  if (text == "non-adaptive") return executor::Strategy::kNonAdaptive;
  throw std::invalid_argument("--controller: '" + text +
                              "' is not one of: adaptive, non-adaptive");
}

std::string FingerName(const model::Hand& hand, int index) {
  if (index < 0) return "none";
  return hand.fingers().at(static_cast<std::size_t>(index)).name;
}

}  // namespace

int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  // Every input is checked before the simulation starts.
  const auto [error_x_m, error_y_m] = ParseErrorMm(options.error_mm);
  if (!std::isfinite(options.yaw_deg)) {
    throw std::invalid_argument("--yaw-deg: must be finite");
  }
  const executor::Strategy strategy = ParseController(options.controller);
  const datasets::LoadedPlan loaded = datasets::LoadPlan(options.plan);
  const model::GraspPlan& plan = loaded.plan;
  const datasets::LoadedHand hand = datasets::LoadHand(options.hand.value_or(plan.hand.name));
  if (!hand.hand.traits().from_file) {
    err << hand.hand.traits().DefaultsNote(hand.name) << "\n";  // the traits assumed
  }
  if (!options.hand) {  // a hand given by --hand is the user's choice
    for (const std::string& change : datasets::HandChanges(plan, hand, loaded.name)) {
      err << "vsgrasp simulate: warning: " << change << "; re-plan for this hand\n";
    }
  }
  datasets::CheckPlanAgainstHand(plan, hand.hand, loaded.name);
  // The plan's own object is found relative to the plan file and checked by hash.
  const datasets::LoadedObject object =
      options.object ? datasets::LoadObject(*options.object) : datasets::LoadPlanObject(loaded);

  std::ofstream log;
  if (!options.log_path.empty()) {
    log.open(options.log_path, std::ios::out | std::ios::trunc);
    if (!log) {
      throw std::invalid_argument("--log: cannot write '" + options.log_path +
                                  "': " + std::strerror(errno));
    }
  }

  if (!options.view_path.empty()) {
    // Checked before the simulation (the page is written after it).
    const std::filesystem::path folder = std::filesystem::path(options.view_path).parent_path();
    std::error_code ec;
    if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
      throw std::invalid_argument("--view: cannot write '" + options.view_path + "': no folder '" +
                                  folder.string() + "'");
    }
    const std::filesystem::path three =
        std::filesystem::path(ThreeJsDir()) / "build" / "three.min.js";
    if (!std::filesystem::exists(three)) {
      err << "vsgrasp simulate: error: --view: three.js script '" << three.string()
          << "' is missing: install libjs-three (apt-get install libjs-three; "
             "scripts/install-deps.sh installs it)\n";
      return kExitFailed;
    }
  }

  sim::TrialSpec spec;
  spec.error_x_m = error_x_m;
  spec.error_y_m = error_y_m;
  spec.error_yaw_rad = options.yaw_deg * std::numbers::pi / 180.0;
  spec.seed = options.seed;
  const sim::TrialConfig config = ApplyPhysicsFlags(options.physics, sim::TrialConfig{});
  std::ostream* csv = log.is_open() ? &log : nullptr;
  sim::TrialResult result;
  std::size_t view_bytes = 0;
  if (options.view_path.empty()) {
    result = sim::RunTrial(hand.hand, object.object, plan, strategy, spec, config, csv);
  } else {
    // Both controllers on the same trial (RunTrialPair: each the same as its RunTrial), so the
    // view can show them side by side.
    const bool adaptive = strategy == executor::Strategy::kAdaptive;
    model::PoseTrack track_a, track_n;
    const sim::TrialPair pair = sim::RunTrialPairWithTracks(
        hand.hand, object.object, plan, spec, config, &track_a, &track_n,
        adaptive ? csv : nullptr, adaptive ? nullptr : csv);
    result = adaptive ? pair.adaptive : pair.non_adaptive;
    std::ostringstream error;
    error << std::fixed << std::setprecision(1) << error_x_m * 1e3 << ", " << error_y_m * 1e3
          << " mm, yaw " << options.yaw_deg << " deg, seed " << options.seed;
    const std::string page = MakeTrialViewPage(
        hand.hand, object.object.mesh, plan, "trial of " + loaded.name,
        {"object error " + error.str(), "hand " + hand.name, ObjectMeshLegend(object),
         "drag: orbit, wheel: zoom, right drag: pan; #t=end, #track=K in the URL"},
        {{"adaptive", &pair.adaptive, &track_a}, {"non-adaptive", &pair.non_adaptive, &track_n}},
        ThreeJsDir());
    WritePage(options.view_path, page, "--view");
    view_bytes = page.size();
  }
  if (log.is_open()) {
    log.flush();
    if (!log) throw std::runtime_error("--log: writing '" + options.log_path + "' failed");
  }

  const double rtf = result.wall_time_s > 0.0 ? result.sim_time_s / result.wall_time_s : 0.0;
  const bool success = result.outcome == sim::TrialOutcome::kSuccess;
  if (options.json) {
    nlohmann::ordered_json j;
    j["plan"] = loaded.name;
    j["plan_sha256"] = loaded.sha256;
    j["controller"] = options.controller;
    j["error_m"] = {error_x_m, error_y_m};
    j["yaw_rad"] = spec.error_yaw_rad;
    j["seed"] = options.seed;
    j["outcome"] = std::string(sim::ToString(result.outcome));
    j["physics_changes"] = analysis::PhysicsChanges(config);
    j["detail"] = result.detail;
    j["first_contact_finger"] = FingerName(hand.hand, result.first_contact_finger);
    j["first_contact_time_s"] = result.first_contact_time_s;
    j["first_touch_finger"] = FingerName(hand.hand, result.first_touch_finger);
    j["first_touch_time_s"] = result.first_touch_time_s;
    j["grasp_completed"] = result.grasp_completed;
    j["displacement_before_lift_m"] = result.displacement_before_lift_m;
    j["object_rise_m"] = result.object_rise_m;
    j["tilt_rad"] = result.tilt_rad;
    nlohmann::ordered_json peaks = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < result.peak_finger_force_N.size(); ++i) {
      peaks[hand.hand.fingers()[i].name] = result.peak_finger_force_N[i];
    }
    j["peak_force_N"] = peaks;
    j["friction"] = result.friction;
    j["object_mass_kg"] = result.object_mass_kg;
    j["controllers_part_time_s"] = result.controllers_part_time_s;
    j["sim_time_s"] = result.sim_time_s;
    j["wall_time_s"] = result.wall_time_s;
    j["real_time_factor"] = rtf;
    j["integrator"] = {{"steps", result.stats.steps},
                       {"evaluations", result.stats.realizations},
                       {"error_test_failures", result.stats.error_test_failures},
                       {"restarts", result.stats.restarts},
                       {"bristle_states", result.stats.bristle_states},
                       {"peak_steps_per_ms", result.peak_steps_per_ms}};
    if (!options.log_path.empty()) j["log"] = options.log_path;
    {
      const Eigen::Quaterniond q(result.X_WO_final.linear());
      const Eigen::Vector3d& p = result.X_WO_final.translation();
      j["final_object_pose_W"] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
    }
    if (!options.view_path.empty()) {
      j["view"] = options.view_path;
      j["view_bytes"] = view_bytes;
    }
    out << j.dump(2) << "\n";
  } else {
    out << std::fixed;
    out << "plan              " << loaded.name << " (" << options.controller << ")\n";
    out << "object error      " << std::setprecision(1) << error_x_m * 1e3 << ", "
        << error_y_m * 1e3 << " mm, yaw " << options.yaw_deg << " deg, seed " << options.seed
        << "\n";
    out << "outcome           " << sim::ToString(result.outcome) << ": " << result.detail << "\n";
    out << "first touch       " << FingerName(hand.hand, result.first_touch_finger);
    if (result.first_touch_finger >= 0) {
      out << " at " << std::setprecision(3) << result.first_touch_time_s << " s";
    }
    out << "\nfirst detected    " << FingerName(hand.hand, result.first_contact_finger);
    if (result.first_contact_finger >= 0) {
      out << " at " << std::setprecision(3) << result.first_contact_time_s << " s";
    }
    out << "\ndisplaced         " << std::setprecision(1)
        << result.displacement_before_lift_m * 1e3 << " mm before the lift\n";
    out << "peak force        ";
    for (std::size_t i = 0; i < result.peak_finger_force_N.size(); ++i) {
      out << (i ? ", " : "") << hand.hand.fingers()[i].name << " " << std::setprecision(2)
          << result.peak_finger_force_N[i] << " N";
    }
    out << "\ntime              " << std::setprecision(2) << result.sim_time_s
        << " s simulated in " << result.wall_time_s << " s wall (" << rtf
        << "x real time)\n";
    if (!options.log_path.empty()) out << "log               " << options.log_path << "\n";
    if (!options.view_path.empty()) {
      out << "view              " << options.view_path << " (" << (view_bytes + 512) / 1024
          << " kB, both controllers)\n";
    }
  }
  return success ? kExitOk : kExitFailed;
}

void AddSimulateCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate one grasp trial of a plan (Simbody) at an object position error");
  sub->add_option("--plan", options->plan,
                  "builtin:<hand>/<object>/<set-up> or a plan JSON file")
      ->required();
  sub->add_option("--error-mm", options->error_mm,
                  "Object position error X,Y in the world frame [mm] (default 0,0)");
  sub->add_option("--yaw-deg", options->yaw_deg, "Object yaw error [deg] (default 0)");
  sub->add_option("--controller", options->controller,
                  "adaptive (the virtual-spring grasp) or non-adaptive (the baseline)");
  sub->add_option("--seed", options->seed, "Perturbation seed (default 1)");
  sub->add_option("--log", options->log_path, "Write the time series to this CSV file");
  sub->add_option("--view", options->view_path,
                  "Write the trial in 3D (both controllers, play/scrub) to this HTML file");
  sub->add_option("--hand", options->hand, "Hand name or URDF (default: the plan's)");
  sub->add_option("--object", options->object, "Object name or mesh (default: the plan's)");
  AddPhysicsFlags(sub, &options->physics);
  sub->add_flag("--json", options->json, "Machine-readable JSON output on stdout");
  sub->callback([&run, options] {
    run = [options] { return RunSimulate(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
