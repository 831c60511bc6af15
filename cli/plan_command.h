#pragma once
/// @file
/// `vsgrasp plan --hand HAND --object NAME|FILE [--fingers auto|2|3|5] [--approach auto|top|side]
/// [--friction MU] [--damping-ratio ZETA] [--preshape-clearance-mm MM] [-o plan.json] [--json]`
/// or `vsgrasp plan --request FILE [-o plan.json] [--json]` (the request as a JSON file,
/// cli/plan_request_file.h, with placement pins the flags do not offer; the flags that it
/// replaces are refused beside it): plans a precision grasp (planner::PlanGrasp) and prints the
/// chosen grasp, ε, the spring parameters and why; writes the GraspPlan JSON with -o. Exit
/// codes: 0 solved, 4 no plan (the status and the reason are printed), 3 bad input (unknown
/// hand / object, invalid flag value or request file, unwritable output).
///
/// With `--optimize-tolerance [--budget-min M] [--search-record FILE] [--max-evaluations N]
/// [--search-range-mm R] [--search-step-mm S] [--jobs J]` (needs -o) the plan is then designed
/// for tolerance with the simulator in the loop (analysis::SearchToleranceDesign): the best plan
/// goes to -o, the record of the search (JSON) to --search-record (default: the plan's path with
/// `.search.json` for `.json`) and every evaluation's trials to the results store beside it
/// (`.search.sqlite`, one sweep per evaluated plan, for `vsgrasp report`). Progress on stderr.
/// Exit 0 when at least one evaluation was measured, 4 when none was (budget too small), 3 for
/// bad input.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "planner/plan.h"

namespace vsg::cli {

/// Options of `vsgrasp plan`.
struct PlanOptions {
  /// A plan request file (cli/plan_request_file.h) giving the request instead of the flags
  /// below; empty: none. RunPlanCommand reads it over these options.
  std::string request;
  std::string hand;                     ///< built-in name or URDF file
  std::string object;                   ///< built-in name or mesh file
  std::string fingers{"auto"};          ///< auto, 2, 3, 5
  std::string approach{"auto"};         ///< auto, top, side
  std::optional<double> friction;       ///< μ, default the object's
  /// The object's mass [kg] (> 0); default: a built-in's own, a mesh file's published mass
  /// (datasets::PublishedObjectMass), else density_kg_per_m3 × the mesh's volume.
  std::optional<double> mass_kg;
  double density_kg_per_m3{500.0};  ///< for a mesh file without a mass [kg/m³] (> 0)
  std::optional<double> damping_ratio;  ///< thumb-spring ζ instead of the fixed damping
  double timeout_s{10.0};               ///< wall-clock planning budget [s]
  /// PlanRequest::preshape_clearance_m in millimetres (> 0, ≤ 100).
  double preshape_clearance_mm{35.0};
  /// The same in metres from a request file (takes precedence over the millimetres).
  std::optional<double> preshape_clearance_m;
  /// Placement pins of the planner's search (a request file's `placement`); default none.
  planner::PlacementRequest placement;
  bool open_joint_space{false};  ///< PlanRequest::open_in_joint_space
  /// planner::SpringRequest::margin_rest_lengths: rest lengths designed with margin for the
  /// tolerated object shifts instead of at the planned chords alone (default off, as there).
  bool margin_rest_lengths{false};
  /// Arm transit start: "X,Y,Z" of H in W [m] and "ROLL,PITCH,YAW" of H in W [deg] (fixed
  /// axes x, y, z); empty: the defaults of planner::PlanRequest. no_arm_transit: none planned.
  std::string arm_start_m;
  std::string arm_start_rpy_deg;
  bool no_arm_transit{false};
  std::string output;  ///< plan JSON file, empty: none
  bool json{false};    ///< print a JSON summary instead of text
  /// The tolerance design search (analysis/tolerance_design.h) and its settings.
  bool optimize_tolerance{false};
  double budget_min{9.0};        ///< wall-clock budget of the search [min], > 0, ≤ 1440
  std::string search_record;     ///< record JSON; empty: beside the plan (.search.json)
  int max_evaluations{40};       ///< ≥ 1
  double search_range_mm{40.0};  ///< coverage grid of an evaluation: ±range [mm], ≥ 0
  double search_step_mm{10.0};   ///< its cell size [mm], > 0; range / step even (one level)
  int jobs{0};                   ///< threads for the trials; 0: all cores
};

/// The record and store paths of a search writing its plan to `plan_file`: `record` when not
/// empty, else the plan path with its `.json` extension (if any) replaced by `.search.json`;
/// the store is the record path with `.json` replaced by `.sqlite` (appended when the record
/// does not end in `.json`).
struct SearchPaths {
  std::string record;
  std::string store;
};
[[nodiscard]] SearchPaths MakeSearchPaths(const std::string& plan_file, const std::string& record);

/// Runs the planner and prints the result to `out`.
/// @return 0 when a plan was found, 4 when the planner reports a status other than solved.
/// @throws std::invalid_argument for bad input (the caller maps it to exit code 3).
/// @note not real-time safe
int RunPlanCommand(const PlanOptions& options, std::ostream& out);

/// Registers the `plan` subcommand on `app`; its callback sets `run`.
void AddPlanCommand(CLI::App& app, std::function<int()>& run);

}  // namespace vsg::cli
