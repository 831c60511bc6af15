// `vsgrasp quality`: grasp quality of contacts read from a JSON file.

#include "cli/quality_command.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "planner/quality.h"

namespace vsg::cli {
namespace {

using nlohmann::json;

/// Bad input: the message names the field and the rule; the caller adds the file.
struct InputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

void RequireOnly(const json& object, const std::string& where,
                 const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const std::string& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(where + "unknown field '" + key + "' (allowed: " + list + ")");
    }
  }
}

const json& Field(const json& object, const std::string& where, const std::string& name) {
  const auto it = object.find(name);
  if (it == object.end()) throw InputError(where + "missing field '" + name + "'");
  return *it;
}

double Number(const json& value, const std::string& field) {
  if (!value.is_number()) throw InputError(field + " must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(field + " must be finite");
  return x;
}

Eigen::Vector3d Vector3(const json& value, const std::string& field) {
  if (!value.is_array() || value.size() != 3) {
    throw InputError(field + " must be an array of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = Number(value[i], field + "[" + std::to_string(i) + "]");
  return v;
}

/// Parses strictly: duplicate keys are an error (nlohmann would keep the last one).
json ParseStrict(std::istream& in) {
  std::vector<std::set<std::string>> keys;
  const json::parser_callback_t check = [&keys](int /*depth*/, json::parse_event_t event,
                                                json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.empty()) {
      const std::string key = parsed.get<std::string>();
      if (!keys.back().insert(key).second) {
        throw InputError("field '" + key + "' appears twice");
      }
    }
    return true;
  };
  return json::parse(in, check);
}

struct QualityInput {
  planner::QualityConfig config;
  std::vector<planner::ContactPoint> contacts;
};

QualityInput ParseInput(const json& root) {
  if (!root.is_object()) throw InputError("the top level must be a JSON object");
  RequireOnly(
      root, "",
      {"friction", "cone_edges", "torque_scale_m", "center_of_mass_m", "wrench_dims", "contacts"});
  QualityInput input;
  planner::QualityConfig& c = input.config;
  c.friction = Number(Field(root, "", "friction"), "friction");
  const json& edges = Field(root, "", "cone_edges");
  if (!edges.is_number_integer()) throw InputError("cone_edges must be an integer");
  const auto m = edges.get<long long>();
  if (m < 3 || m > 1024) {
    throw InputError("cone_edges = " + std::to_string(m) + ": it must be 3 to 1024");
  }
  c.cone_edges = static_cast<int>(m);
  c.torque_scale_m = Number(Field(root, "", "torque_scale_m"), "torque_scale_m");
  c.center_of_mass_m = Vector3(Field(root, "", "center_of_mass_m"), "center_of_mass_m");
  if (root.contains("wrench_dims")) {
    const json& dims = root["wrench_dims"];
    if (!dims.is_array() || dims.empty()) {
      throw InputError(
          "wrench_dims must be a non-empty array of \"fx\" \"fy\" \"fz\" \"tx\" "
          "\"ty\" \"tz\"");
    }
    c.wrench_dims.fill(false);
    for (size_t i = 0; i < dims.size(); ++i) {
      const std::string field = "wrench_dims[" + std::to_string(i) + "]";
      if (!dims[i].is_string()) throw InputError(field + " must be a string");
      const std::string name = dims[i].get<std::string>();
      int index = -1;
      for (int k = 0; k < 6; ++k) {
        if (name == planner::kWrenchDimNames[k]) index = k;
      }
      if (index < 0) {
        throw InputError(field + " = '" + name + "': not one of fx fy fz tx ty tz");
      }
      if (c.wrench_dims[index]) throw InputError(field + " = '" + name + "' repeats");
      c.wrench_dims[index] = true;
    }
  }
  const json& contacts = Field(root, "", "contacts");
  if (!contacts.is_array() || contacts.empty()) {
    throw InputError("contacts must be a non-empty array of contact objects");
  }
  for (size_t i = 0; i < contacts.size(); ++i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    const json& item = contacts[i];
    if (!item.is_object()) throw InputError(where + " must be an object");
    RequireOnly(item, where + ": ", {"position_m", "normal", "tangent"});
    planner::ContactPoint p;
    p.p_m = Vector3(Field(item, where + ": ", "position_m"), where + ".position_m");
    p.normal = Vector3(Field(item, where + ": ", "normal"), where + ".normal");
    p.tangent = Vector3(Field(item, where + ": ", "tangent"), where + ".tangent");
    input.contacts.push_back(p);
  }
  return input;
}

}  // namespace

int RunQualityCommand(const std::string& contacts_json_path, bool json_output, std::ostream& out,
                      std::ostream& err) {
  const std::string file = "'" + contacts_json_path + "'";
  std::ifstream in(contacts_json_path);
  if (!in) {
    err << "vsgrasp quality: cannot open " << file << ": " << std::strerror(errno) << "\n";
    return kExitBadInput;
  }
  planner::GraspQuality q;
  try {
    const QualityInput input = ParseInput(ParseStrict(in));
    q = planner::CalcGraspQuality(input.contacts, input.config);
  } catch (const InputError& e) {
    err << "vsgrasp quality: " << file << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const json::exception& e) {
    err << "vsgrasp quality: " << file << ": not valid JSON: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // the planner's checks (unit normals, μ > 0, …)
    err << "vsgrasp quality: " << file << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "vsgrasp quality: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  if (json_output) {
    const json j = {{"epsilon", q.epsilon},
                    {"volume", q.volume},
                    {"force_closure", q.force_closure},
                    {"convention", q.convention}};
    out << j.dump(2) << "\n";
  } else {
    std::ostringstream text;
    text << std::setprecision(9);
    text << "epsilon        " << q.epsilon << "\n"
         << "volume         " << q.volume << "\n"
         << "force closure  " << (q.force_closure ? "yes" : "no") << "\n"
         << "convention     " << q.convention << "\n";
    out << text.str();
  }
  return kExitOk;
}

}  // namespace vsg::cli
