#include "cli/view_command.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli/commands.h"
#include "datasets/catalogue.h"
#include "datasets/mesh_clean.h"
#include "datasets/plans.h"
#include "reports/viewer.h"

namespace vsg::cli {

std::string ThreeJsDir() {
  if (const char* env = std::getenv("VSG_THREE_JS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return std::string(reports::kThreeJsDir);
}

std::string ObjectMeshLegend(const datasets::LoadedObject& object) {
  const std::size_t n = object.object.mesh.triangles.size();
  std::string line = "object " + object.name + ": " + std::to_string(n) +
                     " triangles, the simulator's contact mesh";
  for (const std::string& r : object.repairs) {
    const bool simplified = r.rfind("simplified for contact", 0) == 0;
    const bool refused = r.rfind("not simplified for contact", 0) == 0;
    if (simplified || (refused && n > static_cast<std::size_t>(datasets::kContactTriangleBudget))) {
      line += " (" + r + (refused ? "; a large page" : "") + ")";
    }
  }
  return line;
}

void WritePage(const std::string& path, const std::string& page, const std::string& flag) {
  const std::filesystem::path target(path);
  const std::filesystem::path temp = target.string() + ".tmp";
  {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    if (!file) {
      throw std::invalid_argument(flag + ": cannot write '" + path + "': " + std::strerror(errno));
    }
    file << page;
    file.close();
    if (!file) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      throw std::invalid_argument(flag + ": cannot write '" + path + "': write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw std::invalid_argument(flag + ": cannot write '" + path + "': " + ec.message());
  }
}

int RunView(const ViewOptions& options, std::ostream& out, std::ostream& err) {
  const datasets::LoadedPlan loaded = datasets::LoadPlan(options.plan);
  const model::GraspPlan& plan = loaded.plan;
  const datasets::LoadedHand hand = datasets::LoadHand(options.hand.value_or(plan.hand.name));
  datasets::CheckPlanAgainstHand(plan, hand.hand, loaded.name);
  // The object as `simulate` finds it: relative to the plan file, checked by hash.
  const datasets::LoadedObject object =
      options.object ? datasets::LoadObject(*options.object) : datasets::LoadPlanObject(loaded);
  reports::ViewerScene scene = reports::MakePlanScene(hand.hand, object.object.mesh, plan);
  scene.title = "plan " + loaded.name;
  scene.legend_lines = {"hand " + hand.name, ObjectMeshLegend(object),
                        "drag: orbit, wheel: zoom, right drag: pan"};
  std::string page;
  try {
    page = reports::MakeViewerPage(hand.hand, scene, {}, ThreeJsDir());
  } catch (const std::runtime_error& e) {
    err << "vsgrasp view: error: " << e.what() << "\n";
    return kExitFailed;
  }
  WritePage(options.output, page, "-o");
  out << "wrote " << options.output << " (" << (page.size() + 512) / 1024 << " kB)\n";
  return kExitOk;
}

void AddViewCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "The plan in 3D: one self-contained HTML page (three.js, no network) with the "
      "object, the table, the preshaped hand, the contacts, approach paths and springs");
  sub->add_option("plan", options->plan, "builtin:<hand>/<object>/<set-up> or a plan JSON file")
      ->required();
  sub->add_option("-o,--output", options->output, "HTML file to write (default plan.html)");
  sub->add_option("--hand", options->hand, "Hand name or URDF (default: the plan's)");
  sub->add_option("--object", options->object, "Object name or mesh (default: the plan's)");
  sub->callback(
      [&run, options] { run = [options] { return RunView(*options, std::cout, std::cerr); }; });
}

}  // namespace vsg::cli
