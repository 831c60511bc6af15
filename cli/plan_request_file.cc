// Plan request files (see plan_request_file.h).

#include "cli/plan_request_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "datasets/catalogue.h"
#include "planner/plan.h"

namespace vsg::cli {
namespace {

using nlohmann::json;

constexpr std::string_view kSchema = "vsgrasp.plan_request/1";

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& element, const std::string& rule) const {
    throw std::invalid_argument("request '" + source_ + "': " + element + ": " + rule);
  }

  // Fails at the first key of `object` not in `known`.
  void CheckKeys(const json& object, const std::string& prefix,
                 const std::vector<std::string_view>& known) const {
    for (const auto& [key, value] : object.items()) {
      bool found = false;
      for (std::string_view k : known) found = found || key == k;
      if (!found) {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        Fail(prefix + key, "unknown field (known: " + list + ")");
      }
    }
  }

  std::string String(const json& value, const std::string& element) const {
    if (!value.is_string()) Fail(element, "must be a string, got " + value.dump());
    return value.get<std::string>();
  }

  bool Bool(const json& value, const std::string& element) const {
    if (!value.is_boolean()) Fail(element, "must be true or false, got " + value.dump());
    return value.get<bool>();
  }

  // A finite number in the range (lo, hi] (lo_open) or [lo, hi].
  double Number(const json& value, const std::string& element, double lo, double hi,
                bool lo_open, const char* unit) const {
    if (!value.is_number()) Fail(element, "must be a number, got " + value.dump());
    const double x = value.get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
    if (!ok) {
      char b[160];
      std::snprintf(b, sizeof b, "%g must be in %s%g, %g] %s", x, lo_open ? "(" : "[", lo, hi,
                    unit);
      Fail(element, b);
    }
    return x;
  }

 private:
  std::string source_;
};

bool IsBuiltin(const std::vector<datasets::CatalogueEntry>& entries, const std::string& name) {
  for (const datasets::CatalogueEntry& e : entries) {
    if (e.name == name) return true;
  }
  return false;
}

// A built-in name as it is; a path relative to the request's folder.
std::string Resolve(const std::string& name, const std::vector<datasets::CatalogueEntry>& builtins,
                    const std::filesystem::path& base_dir) {
  if (IsBuiltin(builtins, name)) return name;
  const std::filesystem::path p(name);
  if (p.is_absolute() || base_dir.empty()) return name;
  return (base_dir / p).lexically_normal().string();
}

}  // namespace

void ParsePlanRequest(const std::string& text, const std::string& source,
                      const std::filesystem::path& base_dir, PlanOptions* options) {
  const Reader r(source);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    r.Fail("JSON", std::string("malformed: ") + e.what());
  }
  if (!j.is_object()) r.Fail("top level", "must be a JSON object, got " + j.dump());
  r.CheckKeys(
      j, "",
      {"schema", "hand", "object", "fingers", "approach", "friction", "mass_kg",
       "density_kg_per_m3", "damping_ratio", "preshape_clearance_m", "timeout_s",
       "plan_arm_transit", "open_in_joint_space", "margin_rest_lengths", "placement", "note"});
  if (!j.contains("schema")) r.Fail("schema", "missing (must be \"" + std::string(kSchema) + "\")");
  if (r.String(j["schema"], "schema") != kSchema) {
    r.Fail("schema", "must be \"" + std::string(kSchema) + "\", got " + j["schema"].dump());
  }
  for (const char* key : {"hand", "object"}) {
    if (!j.contains(key)) r.Fail(key, "missing (a built-in name or a file path)");
    if (r.String(j[key], key).empty()) r.Fail(key, "must not be empty");
  }
  options->hand = Resolve(j["hand"].get<std::string>(), datasets::BuiltinHands(), base_dir);
  options->object = Resolve(j["object"].get<std::string>(), datasets::BuiltinObjects(), base_dir);
  if (j.contains("fingers")) {
    const json& v = j["fingers"];
    std::string form;
    if (v.is_number_integer()) {
      form = std::to_string(v.get<long long>());
    } else if (v.is_string()) {
      form = v.get<std::string>();
    } else {
      r.Fail("fingers", "must be \"auto\", 2, 3 or 5, got " + v.dump());
    }
    if (form != "auto" && form != "2" && form != "3" && form != "5") {
      r.Fail("fingers", "must be \"auto\", 2, 3 or 5, got " + v.dump());
    }
    options->fingers = form;
  }
  if (j.contains("approach")) {
    const std::string a = r.String(j["approach"], "approach");
    if (a != "auto" && a != "top" && a != "side") {
      r.Fail("approach", "must be \"auto\", \"top\" or \"side\", got " + j["approach"].dump());
    }
    options->approach = a;
  }
  const double inf = std::numeric_limits<double>::infinity();
  if (j.contains("friction")) {
    options->friction = r.Number(j["friction"], "friction", 0.0, 10.0, true, "");
  }
  if (j.contains("mass_kg")) {
    options->mass_kg = r.Number(j["mass_kg"], "mass_kg", 0.0, inf, true, "kg");
  }
  if (j.contains("density_kg_per_m3")) {
    options->density_kg_per_m3 =
        r.Number(j["density_kg_per_m3"], "density_kg_per_m3", 0.0, inf, true, "kg/m^3");
  }
  if (j.contains("damping_ratio")) {
    options->damping_ratio = r.Number(j["damping_ratio"], "damping_ratio", 0.0, 100.0, true, "");
  }
  if (j.contains("preshape_clearance_m")) {
    options->preshape_clearance_m =
        r.Number(j["preshape_clearance_m"], "preshape_clearance_m", 0.0, 0.1, true, "m");
  }
  if (j.contains("timeout_s")) {
    options->timeout_s = r.Number(j["timeout_s"], "timeout_s", 0.0, 86400.0, true, "s");
  }
  if (j.contains("plan_arm_transit")) {
    options->no_arm_transit = !r.Bool(j["plan_arm_transit"], "plan_arm_transit");
  }
  if (j.contains("open_in_joint_space")) {
    options->open_joint_space = r.Bool(j["open_in_joint_space"], "open_in_joint_space");
  }
  if (j.contains("margin_rest_lengths")) {
    options->margin_rest_lengths = r.Bool(j["margin_rest_lengths"], "margin_rest_lengths");
  }
  if (j.contains("note")) (void)r.String(j["note"], "note");
  if (j.contains("placement")) {
    const json& p = j["placement"];
    if (!p.is_object()) r.Fail("placement", "must be a JSON object, got " + p.dump());
    r.CheckKeys(p, "placement.",
                {"contact_height_m", "pitch_rad", "standoff_m", "yaw_rad", "height_tolerance_m",
                 "angle_tolerance_rad", "standoff_tolerance_m"});
    planner::PlacementRequest& pr = options->placement;
    const double pi = std::acos(-1.0);
    if (p.contains("contact_height_m")) {
      pr.contact_height_m =
          r.Number(p["contact_height_m"], "placement.contact_height_m", 0.0, 10.0, true, "m");
    }
    if (p.contains("pitch_rad")) {
      pr.pitch_rad = r.Number(p["pitch_rad"], "placement.pitch_rad", -pi / 2, pi / 2, false, "rad");
    }
    if (p.contains("standoff_m")) {
      pr.standoff_m = r.Number(p["standoff_m"], "placement.standoff_m", -0.5, 0.5, false, "m");
    }
    if (p.contains("yaw_rad")) {
      pr.yaw_rad = r.Number(p["yaw_rad"], "placement.yaw_rad", -2 * pi, 2 * pi, false, "rad");
    }
    if (p.contains("height_tolerance_m")) {
      pr.height_tolerance_m =
          r.Number(p["height_tolerance_m"], "placement.height_tolerance_m", 0.0, 0.05, true, "m");
    }
    if (p.contains("angle_tolerance_rad")) {
      pr.angle_tolerance_rad = r.Number(p["angle_tolerance_rad"], "placement.angle_tolerance_rad",
                                        0.0, pi, true, "rad");
    }
    if (p.contains("standoff_tolerance_m")) {
      pr.standoff_tolerance_m = r.Number(p["standoff_tolerance_m"],
                                         "placement.standoff_tolerance_m", 0.0, 0.05, true, "m");
    }
  }
}

void ReadPlanRequestFile(const std::filesystem::path& path, PlanOptions* options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument("request '" + path.string() + "': cannot read (" +
                                (std::filesystem::exists(path) ? "not readable" : "no such file") +
                                ")");
  }
  std::ostringstream s;
  s << in.rdbuf();
  ParsePlanRequest(s.str(), path.string(), path.parent_path(), options);
}

}  // namespace vsg::cli
