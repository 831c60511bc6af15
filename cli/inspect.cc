// `vsgrasp hands`, `vsgrasp objects`, `vsgrasp inspect`.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/coverage_command.h"
#include "cli/json_util.h"
#include "datasets/catalogue.h"
#include "datasets/mesh_io.h"
#include "model/kinematics.h"

namespace vsg::cli {
namespace {

using nlohmann::json;

bool IsBuiltin(const std::vector<datasets::CatalogueEntry>& entries, std::string_view name) {
  return std::any_of(entries.begin(), entries.end(),
                     [&](const auto& e) { return e.name == name; });
}

bool LooksLikeMesh(const std::string& target) {
  std::string ext = std::filesystem::path(target).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off";
}

// Parses "NAME=RAD,NAME=RAD" into a configuration; unnamed coordinates are 0 clamped into
// their limits. Throws std::invalid_argument naming the entry and the rule.
model::HandVector ParseConfiguration(const model::Hand& hand, const std::string& spec) {
  model::HandVector q(hand.num_coordinates());
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    q[k] = std::clamp(0.0, hand.lower_limits()[k], hand.upper_limits()[k]);
  }
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("--joints: '" + item + "' is not NAME=RAD");
    }
    const std::string name = item.substr(0, eq);
    const std::string value_text = item.substr(eq + 1);
    const auto k = hand.FindCoordinate(name);
    if (!k) {
      const auto j = hand.FindJoint(name);
      if (j && hand.joints()[*j].is_mimic) {
        throw std::invalid_argument("--joints: joint '" + name + "' is coupled to '" +
                                    hand.coordinate_joint(hand.joints()[*j].coordinate).name +
                                    "' and cannot be set on its own");
      }
      throw std::invalid_argument("--joints: hand '" + hand.name() + "' has no actuated joint '" +
                                  name + "'");
    }
    double value = 0.0;
    std::size_t used = 0;
    try {
      value = std::stod(value_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value_text.size() || value_text.empty() || !std::isfinite(value)) {
      throw std::invalid_argument("--joints: '" + name + "=" + value_text +
                                  "': the value must be a finite number in radians (metres for prismatic joints)");
    }
    const double lo = hand.lower_limits()[*k], hi = hand.upper_limits()[*k];
    if (value < lo || value > hi) {
      std::ostringstream msg;
      msg << "--joints: '" << name << "' = " << value << " is outside its limits [" << lo << ", "
          << hi << "]";
      throw std::invalid_argument(msg.str());
    }
    q[*k] = value;
  }
  return q;
}

json HandJson(const datasets::LoadedHand& loaded, const model::HandVector& q) {
  const model::Hand& hand = loaded.hand;
  json j;
  j["kind"] = "hand";
  j["name"] = loaded.name;
  j["robot_name"] = hand.name();
  j["source"] = hand.source();
  j["sha256"] = loaded.sha256;
  j["num_fingers"] = hand.num_fingers();
  j["num_joints"] = hand.joints().size();
  j["num_movable_joints"] = hand.num_movable_joints();
  j["num_dof"] = hand.num_coordinates();
  j["total_mass_kg"] = hand.total_mass_kg();
  const model::HandTraits& traits = hand.traits();
  j["traits"] = {
      {"source", traits.source},
      {"from_file", traits.from_file},
      {"thumb", traits.thumb_finger},
      {"torque_sensing", std::string(model::ToString(traits.torque_sensing))},
      {"torque_noise_N_m", traits.torque_noise_N_m},
      {"bus_protocol", traits.bus_protocol.empty() ? json(nullptr) : json(traits.bus_protocol)}};
  json fingers = json::array();
  for (const model::Finger& f : hand.fingers()) {
    json jf;
    jf["name"] = f.name;
    jf["is_thumb"] = f.is_thumb;
    jf["tip_link"] = hand.links()[f.tip_link].name;
    jf["dof"] = f.num_coordinates;
    jf["sphere_center_in_tip_frame_m"] = ToJson(f.p_TS);
    jf["sphere_radius_m"] = f.sphere_radius_m;
    json joints = json::array();
    for (int ji : f.chain) {
      const model::Joint& joint = hand.joints()[ji];
      json jj;
      jj["name"] = joint.name;
      jj["type"] = std::string(model::ToString(joint.type));
      if (joint.type != model::JointType::kFixed) {
        jj["coordinate"] = joint.coordinate;
        if (joint.is_mimic) {
          jj["coupled_to"] = hand.coordinate_joint(joint.coordinate).name;
          jj["multiplier"] = joint.mimic_multiplier;
          jj["offset"] = joint.mimic_offset;
        }
        if (std::isfinite(joint.lower)) jj["lower"] = joint.lower;
        if (std::isfinite(joint.upper)) jj["upper"] = joint.upper;
        jj["effort_limit"] = joint.effort_limit;
      }
      joints.push_back(jj);
    }
    jf["joints"] = joints;
    fingers.push_back(jf);
  }
  j["fingers"] = fingers;

  model::HandKinematics kin(hand);
  kin.Update(q);
  // In coordinate order (thumb first), as [name, value] pairs.
  json config = json::array();
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    config.push_back({hand.coordinate_joint(k).name, q[k]});
  }
  j["configuration_rad"] = config;
  json kinematics = json::array();
  for (int fi = 0; fi < hand.num_fingers(); ++fi) {
    const model::Finger& f = hand.fingers()[fi];
    json jk;
    jk["finger"] = f.name;
    jk["tip_frame_origin_m"] = ToJson(Eigen::Vector3d(kin.X_HT(fi).translation()));
    jk["tip_frame_rotation"] = ToJson(Eigen::Matrix3d(kin.X_HT(fi).linear()));
    jk["sphere_center_m"] = ToJson(kin.p_HS(fi));
    jk["sphere_radius_m"] = f.sphere_radius_m;
    json cols = json::array();
    for (int c = 0; c < f.num_coordinates; ++c) {
      cols.push_back(hand.coordinate_joint(f.first_coordinate + c).name);
    }
    jk["jacobian_coordinates"] = cols;
    jk["sphere_center_jacobian_m_per_rad"] = ToJson(Eigen::MatrixXd(kin.J_S(fi)));
    kinematics.push_back(jk);
  }
  j["kinematics"] = kinematics;
  return j;
}

void PrintHand(const json& j, std::ostream& out) {
  out << "hand " << j["name"].get<std::string>() << " (" << j["source"].get<std::string>()
      << ")\n";
  out << "  sha256      " << j["sha256"].get<std::string>() << "\n";
  out << "  fingers     " << j["num_fingers"] << " (thumb first)\n";
  out << "  joints      " << j["num_joints"] << " (" << j["num_movable_joints"]
      << " movable), " << j["num_dof"] << " DOF\n";
  out << "  mass        " << std::fixed << std::setprecision(3) << j["total_mass_kg"].get<double>()
      << " kg\n";
  const json& t = j["traits"];
  out << "  traits      thumb " << t["thumb"].get<std::string>() << ", torque sensing "
      << t["torque_sensing"].get<std::string>() << " (sigma " << std::setprecision(3)
      << t["torque_noise_N_m"].get<double>() << " N m), bus "
      << (t["bus_protocol"].is_null() ? std::string("none") : t["bus_protocol"].get<std::string>())
      << " (" << t["source"].get<std::string>() << ")\n";
  for (const auto& f : j["fingers"]) {
    out << "  finger " << f["name"].get<std::string>() << (f["is_thumb"].get<bool>() ? " (thumb)" : "")
        << ": " << f["dof"] << " DOF, tip sphere r = " << std::setprecision(1)
        << 1000.0 * f["sphere_radius_m"].get<double>() << " mm\n";
    for (const auto& jj : f["joints"]) {
      out << "    " << std::left << std::setw(18) << jj["name"].get<std::string>() << std::setw(11)
          << jj["type"].get<std::string>() << std::right;
      if (jj.contains("lower")) {
        out << std::setprecision(1) << std::setw(7) << jj["lower"].get<double>() * 180.0 / M_PI
            << " … " << std::setw(6) << jj["upper"].get<double>() * 180.0 / M_PI << " deg";
      }
      if (jj.contains("effort_limit")) {
        out << std::setprecision(2) << "  ≤ " << jj["effort_limit"].get<double>() << " N·m";
      }
      if (jj.contains("coupled_to")) {
        out << "  = " << jj["multiplier"].get<double>() << " × "
            << jj["coupled_to"].get<std::string>();
      }
      out << "\n";
    }
  }
  out << "  at the configuration (rad):";
  for (const auto& entry : j["configuration_rad"]) {
    out << " " << entry[0].get<std::string>() << "=" << std::setprecision(3)
        << entry[1].get<double>();
  }
  out << "\n";
  for (const auto& k : j["kinematics"]) {
    const auto& p = k["tip_frame_origin_m"];
    const auto& s = k["sphere_center_m"];
    out << "    " << std::left << std::setw(8) << k["finger"].get<std::string>() << std::right
        << std::setprecision(1) << " tip frame (" << 1000 * p[0].get<double>() << ", "
        << 1000 * p[1].get<double>() << ", " << 1000 * p[2].get<double>()
        << ") mm, sphere centre (" << 1000 * s[0].get<double>() << ", "
        << 1000 * s[1].get<double>() << ", " << 1000 * s[2].get<double>() << ") mm\n";
  }
  out << std::defaultfloat;
}

json ObjectJson(const std::string& name, const std::string& format, const std::string& sha256,
                const model::MeshReport& report, const std::vector<std::string>& repairs,
                const model::Object* object) {
  json j;
  j["kind"] = "object";
  j["name"] = name;
  j["format"] = format;
  j["sha256"] = sha256;
  j["valid"] = report.ok();
  json issues = json::array();
  for (const auto& issue : report.issues) {
    issues.push_back({{"defect", std::string(model::ToString(issue.defect))},
                      {"message", issue.message}});
  }
  j["issues"] = issues;
  json warnings = json::array();
  for (const auto& w : report.warnings) {
    warnings.push_back({{"defect", std::string(model::ToString(w.defect))},
                        {"message", w.message}});
  }
  j["warnings"] = warnings;
  j["repairs"] = repairs;
  j["mesh"] = {{"vertices", report.num_vertices},
               {"triangles", report.num_triangles},
               {"edges", report.num_edges},
               {"boundary_edges", report.boundary_edges},
               {"non_manifold_edges", report.non_manifold_edges},
               {"inconsistent_edges", report.inconsistent_edges},
               {"degenerate_triangles", report.degenerate_triangles},
               {"shells", report.shells}};
  j["bounds_min_m"] = ToJson(report.min_corner_m);
  j["bounds_max_m"] = ToJson(report.max_corner_m);
  j["dimensions_m"] = ToJson(Eigen::Vector3d(report.max_corner_m - report.min_corner_m));
  j["surface_area_m2"] = report.surface_area_m2;
  j["signed_volume_m3"] = report.signed_volume_m3;
  if (object != nullptr) {
    j["volume_m3"] = object->mass.volume_m3;
    j["mass_kg"] = object->mass.mass_kg;
    j["density_kg_per_m3"] = object->mass.mass_kg / object->mass.volume_m3;
    j["center_of_mass_m"] = ToJson(object->mass.p_OCm_m);
    j["inertia_about_com_kg_m2"] = ToJson(object->mass.I_Cm_kg_m2);
    j["friction"] = object->friction;
    if (object->primitive) {
      const model::Primitive& p = *object->primitive;
      json jp;
      jp["kind"] = std::string(model::ToString(p.kind));
      if (p.kind == model::Primitive::Kind::kBox) {
        jp["size_m"] = ToJson(p.box_size_m);
      } else {
        jp["radius_m"] = p.radius_m;
        if (p.kind != model::Primitive::Kind::kSphere) jp["height_m"] = p.height_m;
      }
      j["primitive"] = jp;
    }
  }
  return j;
}

void PrintObject(const json& j, std::ostream& out) {
  out << "object " << j["name"].get<std::string>() << " (" << j["format"].get<std::string>()
      << ")\n";
  out << "  sha256      " << j["sha256"].get<std::string>() << "\n";
  const auto& m = j["mesh"];
  out << "  mesh        " << m["vertices"] << " vertices, " << m["triangles"] << " triangles, "
      << m["edges"] << " edges, " << m["shells"] << " shell(s)\n";
  const auto& d = j["dimensions_m"];
  out << std::fixed << std::setprecision(1) << "  dimensions  " << 1000 * d[0].get<double>()
      << " × " << 1000 * d[1].get<double>() << " × " << 1000 * d[2].get<double>() << " mm\n";
  out << "  verdict     " << (j["valid"].get<bool>() ? "valid closed mesh" : "INVALID") << "\n";
  for (const auto& issue : j["issues"]) {
    out << "    - " << issue["message"].get<std::string>() << "\n";
  }
  for (const auto& w : j["warnings"]) {
    out << "    warning: " << w["message"].get<std::string>() << "\n";
  }
  for (const auto& r : j["repairs"]) out << "    repaired: " << r.get<std::string>() << "\n";
  if (j.contains("volume_m3")) {
    out << std::setprecision(2) << "  volume      " << 1e6 * j["volume_m3"].get<double>()
        << " cm³\n";
    out << std::setprecision(4) << "  mass        " << j["mass_kg"].get<double>() << " kg ("
        << std::setprecision(1) << j["density_kg_per_m3"].get<double>() << " kg/m³"
        << (j.contains("mass_source") ? "; " + j["mass_source"].get<std::string>() : "")
        << ")\n";
    const auto& c = j["center_of_mass_m"];
    out << std::setprecision(2) << "  com         (" << 1000 * c[0].get<double>() << ", "
        << 1000 * c[1].get<double>() << ", " << 1000 * c[2].get<double>() << ") mm\n";
    out << std::scientific << std::setprecision(3) << "  inertia     ";
    for (const auto& row : j["inertia_about_com_kg_m2"]) {
      out << "[" << row[0].get<double>() << " " << row[1].get<double>() << " "
          << row[2].get<double>() << "] ";
    }
    out << "kg·m² about the com\n" << std::fixed;
    out << std::setprecision(2) << "  friction    " << j["friction"].get<double>() << "\n";
    if (j.contains("primitive")) out << "  primitive   " << j["primitive"].dump() << "\n";
  }
  out << std::defaultfloat;
}

}  // namespace

int RunHands(bool json_output, Io io) {
  const auto hands = datasets::BuiltinHands();
  if (json_output) {
    json j = json::array();
    for (const auto& h : hands) {
      const auto loaded = datasets::LoadHand(h.name);
      j.push_back({{"name", h.name},
                   {"description", h.description},
                   {"fingers", loaded.hand.num_fingers()},
                   {"dof", loaded.hand.num_coordinates()},
                   {"sha256", loaded.sha256}});
    }
    io.out << j.dump(2) << "\n";
  } else {
    for (const auto& h : hands) io.out << std::left << std::setw(14) << h.name << h.description << "\n";
  }
  return kExitOk;
}

int RunObjects(bool json_output, Io io) {
  const auto objects = datasets::BuiltinObjects();
  if (json_output) {
    json j = json::array();
    for (const auto& o : objects) j.push_back({{"name", o.name}, {"description", o.description}});
    io.out << j.dump(2) << "\n";
  } else {
    for (const auto& o : objects) io.out << std::left << std::setw(14) << o.name << o.description << "\n";
  }
  return kExitOk;
}

int RunInspect(const InspectOptions& options, Io io) {
  const std::string& target = options.target;
  const bool hand = IsBuiltin(datasets::BuiltinHands(), target) ||
                    std::filesystem::path(target).extension() == ".urdf";
  if (hand) {
    const datasets::LoadedHand loaded = datasets::LoadHand(target);
    const model::HandVector q = ParseConfiguration(loaded.hand, options.joints);
    const json j = HandJson(loaded, q);
    if (options.json) {
      io.out << j.dump(2) << "\n";
    } else {
      PrintHand(j, io.out);
    }
    return kExitOk;
  }
  if (!options.joints.empty()) {
    throw std::invalid_argument("--joints applies to hands only, '" + target + "' is not a hand");
  }
  json j;
  bool valid = true;
  if (IsBuiltin(datasets::BuiltinObjects(), target) || !LooksLikeMesh(target)) {
    datasets::ObjectOptions object_options;
    object_options.mass_kg = options.mass_kg;
    object_options.mass_source = "--mass-kg";
    const datasets::LoadedObject loaded = datasets::LoadObject(target, object_options);
    j = ObjectJson(loaded.name, "builtin", loaded.sha256, loaded.report, loaded.repairs,
                   &loaded.object);
    j["mass_source"] = loaded.mass_source;
  } else {
    const datasets::MeshInspection inspection = datasets::InspectMeshFile(target, options.repair);
    valid = inspection.report.ok();
    if (valid) {
      // As the planner and the simulation load it: zero-area triangles removed and a scan too
      // fine for contact simplified (both listed under repairs, with the geometric error).
      datasets::ObjectOptions object_options;
      object_options.mass_kg = options.mass_kg;
      object_options.mass_source = "--mass-kg";
    object_options.mass_source = "--mass-kg";
      object_options.density_kg_per_m3 = options.density_kg_per_m3;
      object_options.friction = 0.5;
      object_options.repair = options.repair;
      const datasets::LoadedObject loaded = datasets::LoadObject(target, object_options);
      j = ObjectJson(inspection.name, inspection.format, inspection.sha256, inspection.report,
                     loaded.repairs, &loaded.object);
      j["mass_source"] = loaded.mass_source;
    } else {
      j = ObjectJson(inspection.name, inspection.format, inspection.sha256, inspection.report,
                     inspection.repairs, nullptr);
    }
  }
  if (options.json) {
    io.out << j.dump(2) << "\n";
  } else {
    PrintObject(j, io.out);
  }
  if (!valid) {
    io.err << "vsgrasp: mesh '" << target << "' is not a valid closed object mesh\n";
    return kExitBadInput;
  }
  return kExitOk;
}

int RunDemo(bool json_output, Io io) {
  // The main job on the built-in default: plan (the built-in plan) → coarse coverage sweep of
  // both controllers → metrics and the HTML report (cli/coverage_command.h).
  return RunCoverageDemo(json_output, io.out, io.err);
}

}  // namespace vsg::cli
