// The `vsgrasp` command: the only place that parses flags.

#include <CLI/CLI.hpp>

#include <exception>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>

#include "cli/benchmark_command.h"
#include "cli/commands.h"
#include "cli/coverage_command.h"
#include "cli/emulate_command.h"
#include "cli/execute_command.h"
#include "cli/physics_flags.h"
#include "cli/plan_command.h"
#include "cli/quality_command.h"
#include "cli/report_command.h"
#include "cli/simulate_command.h"
#include "cli/view_command.h"

namespace {

using vsg::cli::Io;

// Runs one subcommand, mapping exceptions to the documented exit codes.
int Guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << "vsgrasp: error: " << e.what() << "\n";
    return vsg::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "vsgrasp: internal error: " << e.what() << "\n";
    return vsg::cli::kExitInternal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp: virtual-spring adaptive compliant grasps for multi-finger hands\n"
               "(plan preshapes from meshes, simulate coverage, execute on hardware)"};
  app.set_version_flag("--version", std::string("vsgrasp ") + VSG_VERSION);
  app.require_subcommand(1);
  Io io{std::cout, std::cerr};
  std::function<int()> run;

  bool json = false;
  auto add_json = [&](CLI::App* sub) {
    sub->add_flag("--json", json, "Machine-readable JSON output on stdout");
  };

  CLI::App* hands = app.add_subcommand("hands", "List the built-in hands");
  add_json(hands);
  hands->callback([&] { run = [&] { return vsg::cli::RunHands(json, io); }; });

  CLI::App* objects = app.add_subcommand("objects", "List the built-in objects");
  add_json(objects);
  objects->callback([&] { run = [&] { return vsg::cli::RunObjects(json, io); }; });

  vsg::cli::InspectOptions inspect;
  double inspect_mass_kg = 0.0;
  CLI::App* insp = app.add_subcommand(
      "inspect", "Summarise a hand (fingers, joints, DOF, limits, kinematics) or an object mesh "
                 "(statistics, validation verdict, dimensions, mass properties)");
  insp->add_option("target", inspect.target,
                   "Built-in hand or object name, a .urdf file, or an OBJ/PLY/STL/OFF mesh")
      ->required();
  insp->add_option("--joints", inspect.joints,
                   "Hands: configuration NAME=RAD,... (others at 0 clamped into their limits)");
  insp->add_option("--mass-kg", inspect_mass_kg, "Objects: scale mass properties to this mass [kg]")
      ->check(CLI::PositiveNumber);
  insp->add_option("--density", inspect.density_kg_per_m3,
                   "Mesh files: density for the mass properties [kg/m³] (default 500)")
      ->check(CLI::PositiveNumber);
  insp->add_flag("--repair", inspect.repair,
                 "Mesh files: merge coincident vertices and re-orient before validating");
  add_json(insp);
  insp->callback([&] {
    if (inspect_mass_kg > 0.0) inspect.mass_kg = inspect_mass_kg;
    inspect.json = json;
    run = [&] { return vsg::cli::RunInspect(inspect, io); };
  });

  CLI::App* demo = app.add_subcommand(
      "demo", "The main job on the built-in default hand and object");
  add_json(demo);
  demo->callback([&] { run = [&] { return vsg::cli::RunDemo(json, io); }; });

  vsg::cli::CanReplayOptions replay;
  CLI::App* rep = app.add_subcommand(
      "canlog", "Decode a recorded CAN session (candump -l log) through the Allegro V4 codec");
  rep->alias("can-replay");
  rep->add_option("log", replay.log_path, "candump -l log file")->required()->check(CLI::ExistingFile);
  rep->add_option("--device", replay.device_id, "Allegro device id 0..3")->check(CLI::Range(0, 3));
  rep->add_flag("--list", replay.list, "Print every frame as a decoded message");
  rep->callback([&] { run = [&] { return vsg::cli::RunCanReplay(replay, io); }; });

  std::string quality_path;
  CLI::App* qual = app.add_subcommand(
      "quality", "Ferrari-Canny epsilon (L1 grasp wrench space), hull volume and force closure of "
                 "given contacts (JSON, SI units; format in cli/quality_command.h)");
  // Not CLI::ExistingFile: a missing file is bad input (exit 3) with the file named, like every
  // other input error, not a usage error.
  qual->add_option("contacts", quality_path, "Contacts JSON file")->required();
  add_json(qual);
  qual->callback([&] {
    run = [&] { return vsg::cli::RunQualityCommand(quality_path, json, std::cout, std::cerr); };
  });

  CLI::App* phys = app.add_subcommand(
      "physics", "List the physical parameters of a simulated trial that simulate, coverage and "
                 "benchmark take by --physics FILE.json or --set NAME=VALUE: defaults, SI units, "
                 "bounds, and where each default comes from");
  add_json(phys);
  phys->callback([&] { run = [&] { return vsg::cli::RunPhysicsList(json, std::cout); }; });

  vsg::cli::AddSimulateCommand(app, run);
  vsg::cli::AddExecuteCommand(app, run);
  vsg::cli::AddEmulateCommand(app, run);
  vsg::cli::AddCoverageCommand(app, run);
  vsg::cli::AddReportCommand(app, run);
  vsg::cli::AddBenchmarkCommand(app, run);
  vsg::cli::AddPlanCommand(app, run);
  vsg::cli::AddViewCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? vsg::cli::kExitOk : vsg::cli::kExitUsage;
  }
  return Guarded(run);
}
