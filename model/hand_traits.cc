#include "model/hand_traits.h"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "model/sha256.h"

namespace vsg::model {
namespace {

using Json = nlohmann::json;

[[noreturn]] void Fail(std::string_view source, const std::string& element,
                       const std::string& rule) {
  throw std::invalid_argument("hand traits '" + std::string(source) + "': " + element + ": " +
                              rule);
}

// Rejects members other than `allowed` and `optional` and requires every one of `allowed`.
void RequireMembers(const Json& object, std::string_view source, const std::string& element,
                    std::initializer_list<std::string_view> allowed,
                    std::initializer_list<std::string_view> optional = {}) {
  if (!object.is_object()) Fail(source, element, "must be an object");
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || key == a;
    for (std::string_view a : optional) known = known || key == a;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      for (std::string_view a : optional) {
        list += (list.empty() ? "" : ", ") + std::string(a) + " (optional)";
      }
      Fail(source, element + "." + key, "unknown member (expected " + list + ")");
    }
  }
  for (std::string_view a : allowed) {
    if (!object.contains(std::string(a))) {
      Fail(source, element + "." + std::string(a), "required member is missing");
    }
  }
}

std::string RequireName(const Json& object, std::string_view source, const std::string& element,
                        const char* key) {
  const Json& v = object.at(key);
  const std::string where = element + "." + key;
  if (!v.is_string()) Fail(source, where, "must be a string");
  std::string s = v.get<std::string>();
  if (s.empty()) Fail(source, where, "must not be empty");
  return s;
}

}  // namespace

std::string_view ToString(TorqueSensing sensing) { return kTorqueSensingNames.Name(sensing); }

TorqueSensing TorqueSensingFromString(std::string_view text) {
  if (const std::optional<TorqueSensing> s = kTorqueSensingNames.Find(text)) return *s;
  throw std::invalid_argument("torque sensing '" + std::string(text) + "': expected one of " +
                              kTorqueSensingNames.List());
}

std::string HandTraits::DefaultsNote(std::string_view hand_source) const {
  if (from_file) return {};
  std::ostringstream s;
  s << "note: hand '" << hand_source
    << "' has no traits file (<stem>.traits.json): assuming thumb '" << thumb_finger
    << "', torque sensing " << ToString(torque_sensing) << " (sigma " << torque_noise_N_m
    << " N m), no bus protocol";
  return s.str();
}

std::string HandTraitsSha256(const HandTraits& traits) {
  // nlohmann writes an object's keys sorted and a double in its shortest round-trip form, so
  // equal values give equal bytes.
  Json j = Json::object();
  j["thumb_finger"] = traits.thumb_finger;
  j["torque_sensing"] = std::string(ToString(traits.torque_sensing));
  j["torque_noise_N_m"] = traits.torque_noise_N_m;
  j["bus_protocol"] = traits.bus_protocol;
  j["joint_position_resolution_rad"] = traits.joint_position_resolution_rad;
  return Sha256Hex(j.dump());
}

HandTraits HandTraitsFromJson(std::string_view json, std::string_view source) {
  Json doc;
  // Duplicate keys are rejected (nlohmann would keep the last silently): one key set per open
  // object, the path of keys for the message.
  std::vector<std::set<std::string>> keys;
  std::vector<std::string> path;
  std::string last_key;
  const Json::parser_callback_t reject_duplicates = [&](int, Json::parse_event_t event,
                                                        Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        keys.emplace_back();
        path.push_back(last_key);
        break;
      case Json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        if (!path.empty()) path.pop_back();
        break;
      case Json::parse_event_t::key: {
        last_key = parsed.get<std::string>();
        if (!keys.empty() && !keys.back().insert(last_key).second) {
          std::string where;
          for (std::size_t i = 1; i < path.size(); ++i) where += path[i] + ".";
          Fail(source, (where.empty() ? "document." : where) + last_key, "duplicate member");
        }
        break;
      }
      default:
        break;
    }
    return true;
  };
  try {
    doc = Json::parse(json.begin(), json.end(), reject_duplicates);
  } catch (const Json::exception& e) {
    Fail(source, "document", std::string("not valid JSON: ") + e.what());
  }
  RequireMembers(doc, source, "document", {"schema", "thumb", "torque_sensing", "bus"},
                 {"joint_position"});
  const Json& schema = doc.at("schema");
  if (!schema.is_number_integer() || schema.get<long long>() != 1) {
    Fail(source, "schema", "must be the integer 1 (the only version this vsgrasp reads)");
  }

  HandTraits traits;
  traits.from_file = true;
  traits.source = std::string(source);

  const Json& thumb = doc.at("thumb");
  RequireMembers(thumb, source, "thumb", {"finger", "source"});
  traits.thumb_finger = RequireName(thumb, source, "thumb", "finger");
  RequireName(thumb, source, "thumb", "source");

  const Json& sensing = doc.at("torque_sensing");
  RequireMembers(sensing, source, "torque_sensing", {"kind", "noise_N_m", "source"});
  const std::string kind = RequireName(sensing, source, "torque_sensing", "kind");
  try {
    traits.torque_sensing = TorqueSensingFromString(kind);
  } catch (const std::invalid_argument& e) {
    Fail(source, "torque_sensing.kind", e.what());
  }
  const Json& noise = sensing.at("noise_N_m");
  if (!noise.is_number()) Fail(source, "torque_sensing.noise_N_m", "must be a number [N m]");
  traits.torque_noise_N_m = noise.get<double>();
  if (traits.torque_sensing == TorqueSensing::kNone) {
    if (traits.torque_noise_N_m != 0.0) {
      Fail(source, "torque_sensing.noise_N_m", "must be 0 for kind \"none\" (no torque signal)");
    }
  } else if (!std::isfinite(traits.torque_noise_N_m) || !(traits.torque_noise_N_m > 0.0)) {
    Fail(source, "torque_sensing.noise_N_m", "must be finite and > 0 [N m]");
  }
  RequireName(sensing, source, "torque_sensing", "source");

  const Json& bus = doc.at("bus");
  RequireMembers(bus, source, "bus", {"protocol", "source"});
  if (!bus.at("protocol").is_null()) {
    traits.bus_protocol = RequireName(bus, source, "bus", "protocol");
  }
  RequireName(bus, source, "bus", "source");

  if (doc.contains("joint_position")) {
    const Json& position = doc.at("joint_position");
    RequireMembers(position, source, "joint_position", {"resolution_rad", "source"});
    const Json& resolution = position.at("resolution_rad");
    if (!resolution.is_number()) {
      Fail(source, "joint_position.resolution_rad", "must be a number [rad]");
    }
    traits.joint_position_resolution_rad = resolution.get<double>();
    if (!std::isfinite(traits.joint_position_resolution_rad) ||
        !(traits.joint_position_resolution_rad > 0.0)) {
      Fail(source, "joint_position.resolution_rad", "must be finite and > 0 [rad]");
    }
    RequireName(position, source, "joint_position", "source");
  }
  return traits;
}

}  // namespace vsg::model
