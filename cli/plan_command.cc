// `vsgrasp plan`: a precision grasp plan for a hand and an object.

#include "cli/plan_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "analysis/runner.h"
#include "analysis/tolerance_design.h"
#include "cli/commands.h"
#include "cli/plan_request_file.h"
#include "cli/terminal_progress.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/format.h"
#include "model/grasp_plan.h"
#include "model/sha256.h"
#include "planner/plan.h"

namespace vsg::cli {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// "A,B,C" → three finite numbers, or std::invalid_argument naming the flag.
Eigen::Vector3d Triple(const std::string& text, const char* flag) {
  Eigen::Vector3d v;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
    std::size_t used = 0;
    double x = 0.0;
    bool ok = (i < 2) == (comma != std::string::npos) && !part.empty();
    if (ok) {
      try {
        x = std::stod(part, &used);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || used != part.size() || !std::isfinite(x)) {
      throw std::invalid_argument(std::string(flag) + " '" + text +
                                  "': expected three finite numbers A,B,C");
    }
    v[i] = x;
    start = comma + 1;
  }
  return v;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void WriteText(const std::string& path, const std::string& text, const char* what) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) throw std::invalid_argument(std::string(what) + " '" + path + "': cannot write");
}

// The search flags, checked before anything runs. Returns the grid of an evaluation.
analysis::GridSpec CheckSearchOptions(const PlanOptions& o) {
  if (o.output.empty()) {
    throw std::invalid_argument("--optimize-tolerance: needs -o FILE for the best plan");
  }
  if (!std::isfinite(o.budget_min) || !(o.budget_min > 0.0) || o.budget_min > 1440.0) {
    throw std::invalid_argument("--budget-min " + model::FormatG(o.budget_min) +
                                ": must be in (0, 1440] minutes");
  }
  if (o.max_evaluations < 1) {
    throw std::invalid_argument("--max-evaluations " + std::to_string(o.max_evaluations) +
                                ": must be >= 1");
  }
  if (o.jobs < 0) {
    throw std::invalid_argument("--jobs " + std::to_string(o.jobs) +
                                ": must be >= 1, or 0 for all cores");
  }
  if (!std::isfinite(o.search_step_mm) || !(o.search_step_mm > 0.0)) {
    throw std::invalid_argument("--search-step-mm " + model::FormatG(o.search_step_mm) +
                                ": must be > 0");
  }
  if (!std::isfinite(o.search_range_mm) || o.search_range_mm < 0.0) {
    throw std::invalid_argument("--search-range-mm " + model::FormatG(o.search_range_mm) +
                                ": must be >= 0");
  }
  const double cells = o.search_range_mm / o.search_step_mm;
  const long whole = std::lround(cells);
  if (std::abs(cells - static_cast<double>(whole)) > 1e-9 || whole % 2 != 0) {
    throw std::invalid_argument("--search-range-mm " + model::FormatG(o.search_range_mm) +
                                " / --search-step-mm " + model::FormatG(o.search_step_mm) +
                                ": the range must be an even number of steps (one refinement "
                                "level: a coarse pass at twice the step)");
  }
  analysis::GridSpec grid;
  grid.range_x_m = grid.range_y_m = 1e-3 * o.search_range_mm;
  grid.step_m = 1e-3 * o.search_step_mm;
  grid.trials_per_cell = 1;
  grid.base_seed = 1;
  grid.refine_levels = whole > 0 ? 1 : 0;
  grid.Validate();
  const SearchPaths paths = MakeSearchPaths(o.output, o.search_record);
  if (paths.record == o.output) {
    throw std::invalid_argument("--search-record '" + paths.record +
                                "': must differ from the plan output");
  }
  return grid;
}

// The search after the planner's request is built: writes the best plan, the record, prints.
int RunSearch(const PlanOptions& options, const planner::PlanRequest& request,
              const datasets::LoadedHand& hand, const datasets::LoadedObject& object,
              std::ostream& out) {
  analysis::ToleranceSearchConfig config;
  config.grid = CheckSearchOptions(options);
  config.budget_s = 60.0 * options.budget_min;
  config.max_evaluations = options.max_evaluations;
  config.jobs = options.jobs > 0
                    ? options.jobs
                    : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const SearchPaths paths = MakeSearchPaths(options.output, options.search_record);
  config.store_file = paths.store;
  std::cerr << "tolerance search: " << analysis::ToString(config.algorithm) << " (NLopt "
            << analysis::NloptVersion() << "), at most " << config.max_evaluations
            << " evaluations in " << analysis::FormatDuration(config.budget_s) << ", grid +-"
            << model::FormatG(1e3 * config.grid.range_x_m) << " mm in "
            << model::FormatG(1e3 * config.grid.step_m) << " mm cells"
            << (config.grid.refine_levels > 0
                    ? " (coarse pass " + model::FormatG(2e3 * config.grid.step_m) +
                          " mm, refined at the boundary)"
                    : std::string())
            << ", " << config.jobs << " threads\n";
  TerminalSearchProgress progress(std::cerr, IsTerminal(stderr));
  const analysis::ToleranceSearchResult result =
      analysis::SearchToleranceDesign(hand.hand, object.object, request, config, &progress);

  model::GraspPlan best = result.best_plan;
  best.object = datasets::PlanObjectRecord(object, options.output);
  const std::string text = model::ToJson(best);
  WriteText(options.output, text, "plan output");
  WriteText(paths.record,
            analysis::SearchRecordJson(result, config, options.output, model::Sha256Hex(text)),
            "search record");

  const analysis::DesignEvaluation* start =
      result.evaluations.empty() ? nullptr : &result.evaluations.front();
  const analysis::DesignEvaluation* top =
      result.best_index >= 0 ? &result.evaluations[static_cast<std::size_t>(result.best_index)]
                             : nullptr;
  auto cm2 = [](double a) { return model::FormatFixed(1e4 * a, 1); };
  if (options.json) {
    nlohmann::json j;
    j["status"] = top != nullptr ? "searched" : "not measured";
    j["evaluations"] = result.evaluations.size();
    j["stop_reason"] = result.stop_reason;
    j["wall_time_s"] = result.wall_time_s;
    j["output"] = options.output;
    j["search_record"] = paths.record;
    j["store"] = paths.store;
    if (start != nullptr && start->status != "aborted") {
      j["start"] = {{"adaptive_area_m2", start->adaptive_area_m2},
                    {"non_adaptive_area_m2", start->non_adaptive_area_m2}};
    }
    if (top != nullptr) {
      nlohmann::json x;
      for (std::size_t i = 0; i < result.table.size(); ++i) x[result.table[i].name] = top->x[i];
      j["best"] = {{"index", top->index},
                   {"adaptive_area_m2", top->adaptive_area_m2},
                   {"non_adaptive_area_m2", top->non_adaptive_area_m2},
                   {"parameters", x}};
    }
    out << j.dump(2) << "\n";
  } else {
    out << "tolerance search: " << result.evaluations.size() << " evaluations in "
        << analysis::FormatDuration(result.wall_time_s) << "; " << result.stop_reason << "\n";
    if (start != nullptr && start->status != "aborted") {
      out << "start (#0): adaptive " << cm2(start->adaptive_area_m2) << " cm2, non-adaptive "
          << cm2(start->non_adaptive_area_m2) << " cm2\n";
    }
    if (top != nullptr) {
      out << "best (#" << top->index << "): adaptive " << cm2(top->adaptive_area_m2)
          << " cm2, non-adaptive " << cm2(top->non_adaptive_area_m2)
          << " cm2 under the same plan\n";
      for (std::size_t i = 0; i < result.table.size(); ++i) {
        out << "  " << result.table[i].name << " = " << top->x[i] << " " << result.table[i].unit
            << " (start " << result.start_x[i] << ")\n";
      }
    } else {
      out << "no evaluation finished within the budget: the start plan is written unmeasured\n";
    }
    out << "wrote " << options.output << ", " << paths.record << " and " << paths.store << "\n";
  }
  return top != nullptr ? kExitOk : kExitFailed;
}

}  // namespace

SearchPaths MakeSearchPaths(const std::string& plan_file, const std::string& record) {
  SearchPaths p;
  if (!record.empty()) {
    p.record = record;
  } else {
    const std::string stem =
        EndsWith(plan_file, ".json") ? plan_file.substr(0, plan_file.size() - 5) : plan_file;
    p.record = stem + ".search.json";
  }
  p.store = (EndsWith(p.record, ".json") ? p.record.substr(0, p.record.size() - 5) : p.record) +
            ".sqlite";
  return p;
}

int RunPlanCommand(const PlanOptions& given, std::ostream& out) {
  PlanOptions options = given;
  if (!options.request.empty()) ReadPlanRequestFile(options.request, &options);
  if (options.hand.empty() || options.object.empty()) {
    throw std::invalid_argument("plan: needs --hand and --object, or --request FILE");
  }
  if (options.optimize_tolerance) (void)CheckSearchOptions(options);
  planner::PlanRequest request;
  request.fingers = planner::FingerFormFromString(options.fingers);
  request.approach = planner::ApproachRequestFromString(options.approach);
  if (options.friction) request.friction = *options.friction;
  if (options.damping_ratio) request.springs.thumb_damping_ratio = *options.damping_ratio;
  request.timeout_s = options.timeout_s;
  if (!std::isfinite(options.preshape_clearance_mm) || options.preshape_clearance_mm <= 0.0 ||
      options.preshape_clearance_mm > 100.0) {
    throw std::invalid_argument("--preshape-clearance-mm " +
                                model::FormatG(options.preshape_clearance_mm) +
                                ": must be in (0, 100] mm");
  }
  request.preshape_clearance_m = options.preshape_clearance_m
                                     ? *options.preshape_clearance_m
                                     : 1e-3 * options.preshape_clearance_mm;
  request.open_in_joint_space = options.open_joint_space;
  request.springs.margin_rest_lengths = options.margin_rest_lengths;
  request.min_back_off_m = std::min(request.min_back_off_m, request.preshape_clearance_m);
  request.plan_arm_transit = !options.no_arm_transit;
  request.placement = options.placement;
  if (!options.arm_start_m.empty()) {
    request.arm_start_position_W_m = Triple(options.arm_start_m, "--arm-start-m");
  }
  if (!options.arm_start_rpy_deg.empty()) {
    const Eigen::Vector3d rpy =
        Triple(options.arm_start_rpy_deg, "--arm-start-rpy-deg") * (std::acos(-1.0) / 180.0);
    request.arm_start_orientation_W = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
  }
  datasets::ObjectOptions object_options;
  if (options.friction) object_options.friction = *options.friction;
  if (options.mass_kg) {
    if (!std::isfinite(*options.mass_kg) || *options.mass_kg <= 0.0) {
      throw std::invalid_argument("--mass-kg " + model::FormatG(*options.mass_kg) +
                                  ": must be > 0");
    }
    object_options.mass_kg = *options.mass_kg;
    object_options.mass_source = "--mass-kg";
  }
  if (!std::isfinite(options.density_kg_per_m3) || options.density_kg_per_m3 <= 0.0) {
    throw std::invalid_argument("--density " + model::FormatG(options.density_kg_per_m3) +
                                ": must be > 0 kg/m³");
  }
  object_options.density_kg_per_m3 = options.density_kg_per_m3;
  const datasets::LoadedHand hand = datasets::LoadHand(options.hand);
  if (!hand.hand.traits().from_file) {
    std::cerr << hand.hand.traits().DefaultsNote(hand.name) << "\n";  // the traits assumed
  }
  const datasets::LoadedObject object = datasets::LoadObject(options.object, object_options);
  request.hand_asset = {hand.name, hand.sha256};
  request.object_asset = {object.name, object.sha256};
  request.planner_version = std::string("vsgrasp ") + VSG_VERSION;
  request.Validate();
  if (options.optimize_tolerance) return RunSearch(options, request, hand, object, out);
  planner::PlanResult result = planner::PlanGrasp(hand.hand, object.object, request);

  if (result.plan && !options.output.empty()) {
    // The object record: a mesh file by its path relative to the plan file, so the plan
    // travels (datasets::LoadPlanObject finds and checks it from any working folder).
    result.plan->object = datasets::PlanObjectRecord(object, options.output);
    const std::string text = model::ToJson(*result.plan);
    std::ofstream file(options.output, std::ios::binary | std::ios::trunc);
    file << text;
    file.close();
    if (!file) throw std::invalid_argument("plan output '" + options.output + "': cannot write");
  }
  if (options.json) {
    nlohmann::json j;
    j["status"] = std::string(planner::ToString(result.status));
    j["message"] = result.message;
    j["finger_form"] = {{"reason", result.finger_form.reason},
                        {"object_width_m", result.finger_form.object_width_m},
                        {"hand_opening_m", result.finger_form.hand_opening_m},
                        {"order", result.finger_form.order}};
    j["object"] = {{"name", object.name},
                   {"mass_kg", object.object.mass.mass_kg},
                   {"mass_source", object.mass_source},
                   {"friction", object.object.friction}};
    j["elapsed_s"] = result.elapsed_s;
    j["cpu_s"] = result.cpu_s;
    j["candidates_checked"] = result.candidates_checked;
    if (result.plan) {
      const model::GraspPlan& p = *result.plan;
      j["approach"] = std::string(ToString(p.approach));
      j["epsilon"] = p.quality.epsilon;
      j["volume"] = p.quality.volume;
      j["force_closure"] = p.quality.force_closure;
      j["convention"] = p.quality.convention;
      j["ik_residual_m"] = result.ik_residual_m;
      j["cage_tolerance_m"] = result.cage_tolerance_m;
      j["mean_cage_tolerance_m"] = result.mean_cage_tolerance_m;
      j["preshape_opening_m"] = result.preshape_opening_m;
      j["preshape_clearance_requested_m"] = request.preshape_clearance_m;
      j["fingertip_clearance_m"] = result.fingertip_clearance_m;
      j["fingertip_clearance_limit"] = result.fingertip_clearance_limit;
      j["finger_clearance_m"] = result.finger_clearance_m;
      j["fallbacks"] = result.fallbacks;
      if (!p.arm.transit.empty()) {
        j["arm_transit"] = {{"poses", p.arm.transit.size()},
                            {"duration_s", p.arm.transit.back().t_s},
                            {"straight", result.straight_arm_transit},
                            {"clearance_m", result.arm_transit_clearance_m},
                            {"how", result.arm_transit_message}};
      }
      nlohmann::json fingers = nlohmann::json::array();
      for (const model::PlannedFinger& f : p.fingers) {
        fingers.push_back({{"name", f.name},
                           {"contact_point_H_m", Vec(f.contact_point_H_m)},
                           {"contact_normal_H", Vec(f.contact_normal_H)}});
      }
      j["fingers"] = fingers;
      nlohmann::json springs = nlohmann::json::array();
      for (std::size_t i = 0; i < p.thumb_springs.size(); ++i) {
        const model::ThumbSpring& s = p.thumb_springs[i];
        springs.push_back({{"finger", s.finger},
                           {"rest_length_m", s.rest_length_m},
                           {"stiffness_N_per_m", s.stiffness_N_per_m},
                           {"damping_N_s_per_m", s.damping_N_s_per_m},
                           {"damping_ratio", result.thumb_damping_ratio[i]},
                           {"effective_mass_kg", result.effective_mass_kg[i]}});
      }
      j["thumb_springs"] = springs;
      nlohmann::json col = nlohmann::json::array();
      for (const model::CollisionSpring& s : p.collision_springs) {
        col.push_back({{"finger_a", s.finger_a},
                       {"finger_b", s.finger_b},
                       {"safe_distance_m", s.safe_distance_m},
                       {"stiffness_N_per_m", s.stiffness_N_per_m},
                       {"damping_N_s_per_m", s.damping_N_s_per_m}});
      }
      j["collision_springs"] = col;
      j["contact_threshold_N_m"] = p.contact_detection.threshold_N_m;
      j["rationale"] = p.rationale;
      if (!options.output.empty()) j["output"] = options.output;
    } else {
      nlohmann::json rej = nlohmann::json::array();
      for (const auto& [why, count] : result.rejections)
        rej.push_back({{"reason", why}, {"count", count}});
      j["rejections"] = rej;
    }
    j["form_rejections"] = result.form_rejections;
    out << j.dump(2) << "\n";
  } else {
    out << "status: " << planner::ToString(result.status) << "\n" << result.message << "\n";
    out << "object: " << object.name << ", mass " << model::FormatG(object.object.mass.mass_kg, 4)
        << " kg (" << object.mass_source << "), friction "
        << model::FormatFixed(object.object.friction, 2) << "\n";
    out << "finger form: " << result.finger_form.reason << "\n";
    for (const std::string& fallback : result.fallbacks) {
      out << "  " << fallback
          << (result.plan
                  ? "; fell back to " + std::to_string(result.plan->fingers.size()) + " fingers"
                  : std::string())
          << "\n";
    }
    if (result.plan) {
      const model::GraspPlan& p = *result.plan;
      out << "approach: " << ToString(p.approach) << "\n";
      for (const model::PlannedFinger& f : p.fingers) {
        out << "  " << f.name << ": contact ("
            << model::FormatFixed(1e3 * f.contact_point_H_m.x(), 1) << ", "
            << model::FormatFixed(1e3 * f.contact_point_H_m.y(), 1) << ", "
            << model::FormatFixed(1e3 * f.contact_point_H_m.z(), 1) << ") mm in H, normal ("
            << model::FormatFixed(f.contact_normal_H.x(), 3) << ", "
            << model::FormatFixed(f.contact_normal_H.y(), 3) << ", "
            << model::FormatFixed(f.contact_normal_H.z(), 3) << ")\n";
      }
      out << "epsilon: " << p.quality.epsilon
          << " (force closure: " << (p.quality.force_closure ? "yes" : "no") << "; "
          << p.quality.convention << ")\n";
      out << "IK residual " << model::FormatFixed(1e3 * result.ik_residual_m, 4)
          << " mm; cage tolerance " << model::FormatFixed(1e3 * result.cage_tolerance_m, 1)
          << " mm (mean " << model::FormatFixed(1e3 * result.mean_cage_tolerance_m, 1)
          << " mm); preshape opening " << model::FormatFixed(1e3 * result.preshape_opening_m, 1)
          << " mm\n";
      out << "preshape clearance (requested "
          << model::FormatFixed(1e3 * request.preshape_clearance_m, 1) << " mm):";
      for (std::size_t i = 0; i < p.fingers.size(); ++i) {
        out << " " << p.fingers[i].name << " "
            << model::FormatFixed(1e3 * result.fingertip_clearance_m[i], 1) << " mm";
        if (!result.fingertip_clearance_limit[i].empty()) {
          out << " (limited by " << result.fingertip_clearance_limit[i] << ")";
        }
      }
      out << "; finger-finger clearance " << model::FormatFixed(1e3 * result.finger_clearance_m, 1)
          << " mm\n";
      for (std::size_t i = 0; i < p.thumb_springs.size(); ++i) {
        const model::ThumbSpring& s = p.thumb_springs[i];
        out << "thumb spring " << p.fingers[0].name << "-" << s.finger << ": rest "
            << model::FormatFixed(1e3 * s.rest_length_m, 1) << " mm, K " << s.stiffness_N_per_m
            << " N/m, D " << model::FormatG(s.damping_N_s_per_m, 3) << " N s/m ("
            << model::FormatG(result.thumb_damping_ratio[i], 3) << " x critical)\n";
      }
      for (const model::CollisionSpring& s : p.collision_springs) {
        out << "collision spring " << s.finger_a << "-" << s.finger_b << ": l_safe "
            << model::FormatFixed(1e3 * s.safe_distance_m, 1) << " mm, K " << s.stiffness_N_per_m
            << " N/m, D " << model::FormatG(s.damping_N_s_per_m, 3) << " N s/m\n";
      }
      out << "contact threshold " << p.contact_detection.threshold_N_m << " N m\n";
      if (!p.arm.transit.empty()) {
        const model::ArmWaypoint& a = p.arm.transit.front();
        out << "arm transit: from (" << model::FormatFixed(a.p_WH_m.x(), 3) << ", "
            << model::FormatFixed(a.p_WH_m.y(), 3) << ", " << model::FormatFixed(a.p_WH_m.z(), 3)
            << ") m, " << p.arm.transit.size() << " poses over "
            << model::FormatFixed(p.arm.transit.back().t_s, 2) << " s, clearance "
            << model::FormatFixed(1e3 * result.arm_transit_clearance_m, 1)
            << " mm: " << result.arm_transit_message << "\n";
      }
      out << "why: " << p.rationale << "\n";
      if (!options.output.empty()) out << "wrote " << options.output << "\n";
    } else {
      if (!result.arm_transit_message.empty()) {
        out << "arm transit: " << result.arm_transit_message << "\n";
      }
      for (const std::string& form : result.form_rejections) out << "  " << form << "\n";
      for (const auto& [why, count] : result.rejections)
        out << "  " << count << " x " << why << "\n";
    }
    out << "planning time " << model::FormatFixed(result.cpu_s, 3) << " s CPU, "
        << model::FormatFixed(result.elapsed_s, 3) << " s wall\n";
  }
  return result.status == planner::PlanStatus::kSolved ? kExitOk : kExitFailed;
}

void AddPlanCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<PlanOptions>();
  auto friction = std::make_shared<double>(0.0);
  auto zeta = std::make_shared<double>(0.0);
  auto mass = std::make_shared<double>(0.0);
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Plan a precision grasp (contacts, preshape, approach paths, virtual springs) for a "
      "hand and an object; prints the grasp, epsilon, the springs and why");
  sub->add_option("--request", options->request,
                  "Plan request JSON file (hand, object, fingers, approach, placement pins, ...; "
                  "schema vsgrasp.plan_request/1, see cli/plan_request_file.h) instead of "
                  "--hand/--object and the request flags");
  sub->add_option("--hand", options->hand,
                  "Built-in hand name or URDF file (required without --request)");
  sub->add_option("--object", options->object,
                  "Built-in object name or mesh file (required without --request)");
  sub->add_option("--fingers", options->fingers, "Finger form: auto, 2, 3 or 5")
      ->check(CLI::IsMember({"auto", "2", "3", "5"}));
  sub->add_option("--approach", options->approach, "Approach: auto, top or side")
      ->check(CLI::IsMember({"auto", "top", "side"}));
  sub->add_option("--friction", *friction, "Friction coefficient (default: the object's)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--mass-kg", *mass,
                  "The object's mass [kg] (default: a built-in's own; a mesh file of a known "
                  "object set its published mass, else --density x the mesh's volume); "
                  "recorded in the plan")
      ->check(CLI::PositiveNumber);
  sub->add_option("--density", options->density_kg_per_m3,
                  "Mesh files without a mass: density [kg/m³] (default 500)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--damping-ratio", *zeta,
                  "Thumb-spring damping ratio (default: the paper's fixed 100 N s/m)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--timeout-s", options->timeout_s,
                  "Wall-clock planning budget [s] (default 10); then the status is timeout");
  sub->add_option("--preshape-clearance-mm", options->preshape_clearance_mm,
                  "How far each fingertip starts from its contact along the contact normal [mm] "
                  "(default 35, the paper's opening; less where joint limits stop it, stated)");
  sub->add_flag("--open-joint-space", options->open_joint_space,
                "Where the straight back-off along the contact normal stops short, open the "
                "finger in joint space to the requested clearance; it closes along that "
                "opening reversed (default off)");
  sub->add_flag("--margin-rest-lengths", options->margin_rest_lengths,
                "Design the thumb springs' rest lengths for the chords the tolerated object "
                "shifts give (the cage in 8 directions x 2 rings, up to 60 mm), not only the "
                "planned chords: a grip with margin off the plan (default off)");
  sub->add_option("--arm-start-m", options->arm_start_m,
                  "Arm transit start: position X,Y,Z of the palm frame in W [m] (default: 0.2 m "
                  "above the approach start)");
  sub->add_option("--arm-start-rpy-deg", options->arm_start_rpy_deg,
                  "Arm transit start: orientation ROLL,PITCH,YAW of the palm frame in W [deg] "
                  "(default: the grasp orientation)");
  sub->add_flag("--no-arm-transit", options->no_arm_transit,
                "Plan no arm transit (the plan then starts at the approach start)");
  sub->add_option("-o,--output", options->output, "Write the GraspPlan JSON here");
  sub->add_flag("--json", options->json, "Machine-readable JSON summary on stdout");
  sub->add_flag("--optimize-tolerance", options->optimize_tolerance,
                "Design the plan for tolerance with the simulator in the loop (NLopt over the "
                "preshape clearance, squeeze, contact threshold, closing time and engagement "
                "speed; objective: the adaptive area of a refined coverage grid); needs -o");
  sub->add_option("--budget-min", options->budget_min,
                  "With --optimize-tolerance: wall-clock budget of the search [min] (default 9)");
  sub->add_option("--search-record", options->search_record,
                  "With --optimize-tolerance: the search record JSON (default: beside -o, "
                  ".search.json; the trials go to .search.sqlite beside it)");
  sub->add_option("--max-evaluations", options->max_evaluations,
                  "With --optimize-tolerance: at most this many evaluations (default 40)");
  sub->add_option("--search-range-mm", options->search_range_mm,
                  "With --optimize-tolerance: the evaluation grid's largest error [mm] "
                  "(default 40)");
  sub->add_option("--search-step-mm", options->search_step_mm,
                  "With --optimize-tolerance: the evaluation grid's cell size [mm] (default 10; "
                  "the coarse pass uses twice it)");
  sub->add_option("--jobs", options->jobs,
                  "With --optimize-tolerance: threads for the trials (default: all cores)");
  sub->callback([options, friction, zeta, mass, sub, &run] {
    if (sub->count("--request") > 0) {
      for (const char* flag :
           {"--hand", "--object", "--fingers", "--approach", "--friction", "--mass-kg",
            "--density", "--damping-ratio", "--timeout-s", "--preshape-clearance-mm",
            "--arm-start-m", "--arm-start-rpy-deg", "--no-arm-transit"}) {
        if (sub->count(flag) > 0) {
          throw CLI::ValidationError(flag, "not with --request (the request file gives the "
                                           "request; edit it or drop --request)");
        }
      }
    } else {
      for (const char* flag : {"--hand", "--object"}) {
        if (sub->count(flag) == 0) throw CLI::RequiredError(std::string(flag) + " (or --request)");
      }
    }
    if (!options->optimize_tolerance) {
      for (const char* flag : {"--budget-min", "--search-record", "--max-evaluations",
                               "--search-range-mm", "--search-step-mm", "--jobs"}) {
        if (sub->count(flag) > 0) {
          throw CLI::ValidationError(flag, "only with --optimize-tolerance");
        }
      }
    }
    if (sub->count("--friction") > 0) options->friction = *friction;
    if (sub->count("--mass-kg") > 0) options->mass_kg = *mass;
    if (sub->count("--damping-ratio") > 0) options->damping_ratio = *zeta;
    run = [options] { return RunPlanCommand(*options, std::cout); };
  });
}

}  // namespace vsg::cli
