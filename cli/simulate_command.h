#pragma once
/// @file
/// `vsgrasp simulate`: one simulated grasp trial of a plan (sim::RunTrial) at a given object
/// position error, with either controller.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "cli/physics_flags.h"

namespace vsg::cli {

/// Options of `vsgrasp simulate`.
struct SimulateOptions {
  std::string plan;               ///< "builtin:<hand>/<object>/<set-up>" or a plan JSON file
  std::string error_mm{"0,0"};    ///< "X,Y": object position error in the world frame [mm]
  double yaw_deg{0.0};            ///< object yaw error about the vertical [deg]
  std::string controller{"adaptive"};  ///< "adaptive" or "non-adaptive"
  std::uint64_t seed{1};          ///< perturbation seed
  std::string log_path;           ///< CSV time series; empty: none
  /// The trial in 3D (both controllers' tracks, cli/trial_view.h) to this HTML file; empty: none.
  std::string view_path;
  std::optional<std::string> hand;    ///< hand override (name or URDF); default: the plan's
  std::optional<std::string> object;  ///< object override (name or mesh); default: the plan's
  bool json{false};
  PhysicsFlags physics;  ///< --physics, --set (analysis/physics_params.h)
};

/// Runs the trial and prints the outcome, the first contact, the displacement before the lift,
/// the peak forces, the simulated and wall time and the real-time factor.
/// @return kExitOk on success, kExitFailed when the grasp did not succeed; bad input throws
///         std::invalid_argument (mapped to kExitBadInput by main) naming the flag or file.
/// @note not real-time safe
int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `simulate` subcommand; its callback sets `run`.
void AddSimulateCommand(CLI::App& app, std::function<int()>& run);

}  // namespace vsg::cli
