#pragma once
/// @file
/// `vsgrasp view PLAN [-o plan.html]`: the plan in 3D (reports::MakeViewerPage): the object at
/// the expected pose, the table, the hand's links at the preshape, the planned contacts and
/// normals, the approach paths and the virtual springs. One self-contained HTML file.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "datasets/catalogue.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/mesh.h"

namespace vsg::cli {

/// Options of `vsgrasp view`.
struct ViewOptions {
  std::string plan;                   ///< "builtin:<hand>/<object>/<set-up>" or a plan JSON file
  std::string output{"plan.html"};    ///< the HTML file to write
  std::optional<std::string> hand;    ///< hand override (name or URDF); default: the plan's
  std::optional<std::string> object;  ///< object override (name or mesh); default: the plan's
};

/// The folder three.js is read from: $VSG_THREE_JS_DIR when set (tests), else
/// reports::kThreeJsDir.
std::string ThreeJsDir();

/// The viewer legend's line on the object mesh: the object drawn is the one the simulator gets
/// for contact (datasets::LoadObject simplifies a scan beyond datasets::kContactTriangleBudget),
/// e.g. "object big.off: 19998 triangles, the simulator's contact mesh (simplified for contact
/// speed: 119400 -> 19998 triangles …)"; a mesh left unsimplified beyond the budget says why
/// and that the page is large.
[[nodiscard]] std::string ObjectMeshLegend(const datasets::LoadedObject& object);

/// Writes `page` to `path` (through a temporary beside it, so a failed run leaves no half
/// file). `flag` names the option in messages.
/// @throws std::invalid_argument "FLAG: cannot write 'PATH': REASON".
void WritePage(const std::string& path, const std::string& page, const std::string& flag);

/// Writes the page and prints "wrote PATH (N kB)".
/// @return kExitOk; kExitFailed with a message on `err` when three.js is not installed.
/// @throws std::invalid_argument (exit 3 through main) for a missing or invalid plan, hand or
///         object (the plan loader's messages), or an output that cannot be written.
/// @note not real-time safe
int RunView(const ViewOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `view` subcommand; its callback sets `run`.
void AddViewCommand(CLI::App& app, std::function<int()>& run);

}  // namespace vsg::cli
