#include "model/grasp_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "model/format.h"

namespace vsg::model {
namespace {

// Insertion-ordered, so the preshape keeps its joint order and ToJson keeps the field order.
using Json = nlohmann::ordered_json;

constexpr std::string_view kInMemorySource = "<in memory>";
constexpr std::size_t kMaxLineColumns = 100;  // ToJson writes a container on one line if it fits
constexpr std::size_t kMaxNestingDepth = 32;  // the schema needs 5; deeper input is rejected
constexpr double kRotationTolerance = 1e-9;   // max |RᵀR − I| of an in-memory rotation

// ---------------------------------------------------------------------------------------------
// Messages

// A string as a JSON string literal (quoted, escaped); invalid UTF-8 is shown replaced.
std::string Quote(std::string_view text) {
  return Json(std::string(text)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool IsPlainKey(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// JSON path of member `key` of the value at `parent`: `a.b`, or `a["odd key"]`.
std::string Member(std::string_view parent, std::string_view key) {
  std::string path(parent);
  if (IsPlainKey(key)) {
    if (!path.empty()) path += '.';
    path += key;
  } else {
    path += '[' + Quote(key) + ']';
  }
  return path;
}

std::string Element(std::string_view parent, std::size_t index) {
  return std::string(parent) + '[' + std::to_string(index) + ']';
}

[[noreturn]] void ThrowPlanError(std::string_view source, std::string_view path,
                                 std::string_view rule) {
  std::string message = "plan '";
  message += source;
  message += "': ";
  message += path.empty() ? std::string_view("(document)") : path;
  message += ": ";
  message += rule;
  throw std::invalid_argument(message);
}

// True if `text` is well-formed UTF-8 (no overlong forms, surrogates or code points > U+10FFFF).
bool IsValidUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    int continuation = 0;
    std::uint32_t code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xc2 && c <= 0xdf) {
      continuation = 1;
      code = c & 0x1fu;
    } else if (c >= 0xe0 && c <= 0xef) {
      continuation = 2;
      code = c & 0x0fu;
    } else if (c >= 0xf0 && c <= 0xf4) {
      continuation = 3;
      code = c & 0x07u;
    } else {
      return false;
    }
    if (i + static_cast<std::size_t>(continuation) >= text.size()) return false;
    for (int k = 1; k <= continuation; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((next & 0xc0u) != 0x80u) return false;
      code = (code << 6) | (next & 0x3fu);
    }
    if ((continuation == 2 && code < 0x800) || (continuation == 3 && code < 0x10000) ||
        (code >= 0xd800 && code <= 0xdfff) || code > 0x10ffff) {
      return false;
    }
    i += static_cast<std::size_t>(continuation) + 1;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Rotations as quaternions

Eigen::Matrix3d RotationFromQuaternion(const Eigen::Quaterniond& q) {
  return q.normalized().toRotationMatrix();
}

// q or −q, whichever has w > 0 (for w = 0 the first non-zero of x, y, z positive), without
// negative zeros.
Eigen::Quaterniond CanonicalSign(Eigen::Quaterniond q) {
  for (const double c : {q.w(), q.x(), q.y(), q.z()}) {
    if (c > 0.0) break;
    if (c < 0.0) {
      q.coeffs() = -q.coeffs();
      break;
    }
  }
  q.coeffs() = (q.coeffs().array() + 0.0).matrix();  // −0 + 0 = +0
  return q;
}

using Wxyz = std::array<double, 4>;

// The quaternion ToJson writes for rotation R: the digits it was read from while they still
// produce R exactly, else R's own quaternion with the canonical sign.
Wxyz QuaternionToWrite(const Eigen::Matrix3d& R, const Wxyz& as_read) {
  const Eigen::Quaterniond read(as_read[0], as_read[1], as_read[2], as_read[3]);
  const bool finite =
      std::all_of(as_read.begin(), as_read.end(), [](double c) { return std::isfinite(c); });
  if (finite && std::abs(read.norm() - 1.0) <= kGraspPlanUnitTolerance &&
      RotationFromQuaternion(read) == R) {
    return as_read;
  }
  const Eigen::Quaterniond q = CanonicalSign(Eigen::Quaterniond(R));
  return {q.w(), q.x(), q.y(), q.z()};
}

// ---------------------------------------------------------------------------------------------
// ValidateGraspPlan

class Checker {
 public:
  explicit Checker(std::string_view source) : source_(source) {}

  [[noreturn]] void Fail(std::string_view path, std::string_view rule) const {
    ThrowPlanError(source_, path, rule);
  }

  void Finite(double value, std::string_view path) const {
    if (!std::isfinite(value)) Fail(path, "must be a finite number, got " + FormatShortest(value));
  }
  void Positive(double value, std::string_view path) const {
    Finite(value, path);
    if (!(value > 0.0)) Fail(path, "must be > 0, got " + FormatShortest(value));
  }
  void NonNegative(double value, std::string_view path) const {
    Finite(value, path);
    if (!(value >= 0.0)) Fail(path, "must be >= 0, got " + FormatShortest(value));
  }
  void Finite(const Eigen::Vector3d& v, std::string_view path) const {
    for (int i = 0; i < 3; ++i) Finite(v[i], Element(path, static_cast<std::size_t>(i)));
  }
  void Unit(const Eigen::Vector3d& v, std::string_view path) const {
    Finite(v, path);
    const double norm = v.norm();
    if (!(std::abs(norm - 1.0) <= kGraspPlanUnitTolerance)) {
      Fail(path, "must be a unit vector (norm within 1e-6 of 1), norm is " + FormatShortest(norm));
    }
  }
  void Pose(const Eigen::Isometry3d& X, std::string_view path) const {
    Finite(Eigen::Vector3d(X.translation()), Member(path, "position_m"));
    const Eigen::Matrix3d R = X.linear();
    for (int i = 0; i < 9; ++i) {
      if (!std::isfinite(R.data()[i])) Fail(path, "rotation must be finite");
    }
    const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = R.determinant();
    if (!(error <= kRotationTolerance) || !(det > 0.0)) {
      Fail(path, "rotation must be orthonormal with determinant +1 (max |R^T R - I| = " +
                     FormatShortest(error) + ", det = " + FormatShortest(det) + ")");
    }
  }
  void Text(const std::string& text, std::string_view path) const {
    if (!IsValidUtf8(text)) Fail(path, "must be valid UTF-8");
  }
  void Name(const std::string& text, std::string_view path) const {
    if (text.empty()) Fail(path, "must not be empty");
    Text(text, path);
  }
  void Hash(const std::string& text, std::string_view path) const {
    const bool ok = text.size() == 64 && std::all_of(text.begin(), text.end(), [](char c) {
                      return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
                    });
    if (!ok) {
      Fail(path, "must be a SHA-256 digest: 64 lowercase hexadecimal characters, got " +
                     Quote(text.substr(0, 80)));
    }
  }

 private:
  std::string_view source_;
};

std::string FingerCountPhrase(std::size_t n) { return std::to_string(n) + "-finger grasp"; }

// "1 collision spring", "2 collision springs".
std::string Count(std::size_t n, std::string_view noun) {
  return std::to_string(n) + " " + std::string(noun) + (n == 1 ? "" : "s");
}

void ValidateTransit(const ArmMotion& arm, const Checker& c) {
  if (arm.transit.empty()) return;
  if (arm.transit.size() < 2) c.Fail("arm.transit", "needs at least 2 waypoints, got 1");
  for (std::size_t i = 0; i < arm.transit.size(); ++i) {
    const ArmWaypoint& w = arm.transit[i];
    const std::string path = Element("arm.transit", i);
    c.Finite(w.t_s, Member(path, "t_s"));
    if (i == 0 && w.t_s != 0.0)
      c.Fail(Member(path, "t_s"), "must be 0, got " + FormatShortest(w.t_s));
    if (i > 0 && !(w.t_s > arm.transit[i - 1].t_s)) {
      c.Fail(Member(path, "t_s"), "must be greater than the previous waypoint's " +
                                      FormatShortest(arm.transit[i - 1].t_s) + ", got " +
                                      FormatShortest(w.t_s));
    }
    c.Finite(w.p_WH_m, Member(path, "position_m"));
    const Eigen::Quaterniond q(w.q_WH_wxyz[0], w.q_WH_wxyz[1], w.q_WH_wxyz[2], w.q_WH_wxyz[3]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kGraspPlanUnitTolerance)) {
      c.Fail(Member(path, "quaternion_wxyz"),
             "must be a unit quaternion [w, x, y, z] (norm within 1e-6 of 1), norm is " +
                 FormatShortest(norm));
    }
  }
  const ArmWaypoint& last = arm.transit.back();
  const Eigen::Vector3d p_start =
      arm.X_WH_grasp.translation() - arm.approach_distance_m * arm.approach_direction_W;
  const double dp = (last.p_WH_m - p_start).norm();
  const Eigen::Matrix3d R = last.X_WH().linear();
  const double angle = Eigen::AngleAxisd(R.transpose() * arm.X_WH_grasp.linear()).angle();
  if (!(dp <= 1e-6) || !(angle <= 1e-6)) {
    c.Fail(Element("arm.transit", arm.transit.size() - 1),
           "the last waypoint must be the approach start (X_WH_grasp moved approach_distance_m "
           "back along approach_direction_W): " +
               FormatShortest(dp * 1000) + " mm and " + FormatShortest(angle) + " rad away");
  }
}

void ValidateFingers(const GraspPlan& plan, const Checker& c) {
  const std::size_t n = plan.fingers.size();
  if (n < 2) {
    c.Fail("fingers",
           "a grasp needs at least 2 fingers (the thumb first), got " + std::to_string(n));
  }
  if (n > static_cast<std::size_t>(kMaxFingers)) {
    c.Fail("fingers",
           "at most " + std::to_string(kMaxFingers) + " fingers, got " + std::to_string(n));
  }
  std::unordered_map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < n; ++i) {
    const PlannedFinger& finger = plan.fingers[i];
    const std::string path = Element("fingers", i);
    c.Name(finger.name, Member(path, "name"));
    const auto [it, inserted] = index_of.emplace(finger.name, i);
    if (!inserted) {
      c.Fail(Member(path, "name"), "duplicate finger " + Quote(finger.name) + " (also " +
                                       Element("fingers", it->second) + ")");
    }
    c.Finite(finger.contact_point_H_m, Member(path, "contact_point_H_m"));
    c.Unit(finger.contact_normal_H, Member(path, "contact_normal_H"));
    const std::string path_path = Member(path, "approach_path");
    if (finger.approach_path.size() < 2) {
      c.Fail(path_path, "needs at least 2 points (the preshape at t_s = 0 and the contact), got " +
                            std::to_string(finger.approach_path.size()));
    }
    for (std::size_t k = 0; k < finger.approach_path.size(); ++k) {
      const PathPoint& point = finger.approach_path[k];
      const std::string point_path = Element(path_path, k);
      c.Finite(point.t_s, Member(point_path, "t_s"));
      if (k == 0 && point.t_s != 0.0) {
        c.Fail(Member(point_path, "t_s"),
               "the path must start at t_s = 0, got " + FormatShortest(point.t_s));
      }
      if (k > 0 && !(point.t_s > finger.approach_path[k - 1].t_s)) {
        c.Fail(Member(point_path, "t_s"), "times must strictly increase, got " +
                                              FormatShortest(point.t_s) + " after " +
                                              FormatShortest(finger.approach_path[k - 1].t_s));
      }
      c.Finite(point.p_H_m, Member(point_path, "position_m"));
    }
  }
}

void ValidateSprings(const GraspPlan& plan, const Checker& c) {
  const std::size_t n = plan.fingers.size();
  std::string finger_list;
  for (const PlannedFinger& finger : plan.fingers) {
    finger_list += (finger_list.empty() ? "" : ", ") + finger.name;
  }
  if (plan.thumb_springs.size() != n - 1) {
    c.Fail("thumb_springs", "a " + FingerCountPhrase(n) + " needs " + Count(n - 1, "thumb spring") +
                                " (one per non-thumb finger), got " +
                                std::to_string(plan.thumb_springs.size()));
  }
  std::unordered_map<std::string, std::size_t> spring_of;
  for (std::size_t j = 0; j < plan.thumb_springs.size(); ++j) {
    const ThumbSpring& spring = plan.thumb_springs[j];
    const std::string path = Element("thumb_springs", j);
    const std::string finger_path = Member(path, "finger");
    c.Name(spring.finger, finger_path);
    if (spring.finger == plan.fingers[0].name) {
      c.Fail(finger_path, "a thumb spring joins the thumb (fingers[0], " +
                              Quote(plan.fingers[0].name) + ") to another finger, got " +
                              Quote(spring.finger));
    }
    const bool participates = std::any_of(plan.fingers.begin(), plan.fingers.end(),
                                          [&](const auto& f) { return f.name == spring.finger; });
    if (!participates) {
      c.Fail(finger_path, Quote(spring.finger) +
                              " is not a participating finger (fingers: " + finger_list + ")");
    }
    const auto [it, inserted] = spring_of.emplace(spring.finger, j);
    if (!inserted) {
      c.Fail(finger_path, Quote(spring.finger) + " already has a thumb spring (" +
                              Element("thumb_springs", it->second) + ")");
    }
    c.Positive(spring.rest_length_m, Member(path, "rest_length_m"));
    c.Positive(spring.stiffness_N_per_m, Member(path, "stiffness_N_per_m"));
    c.NonNegative(spring.damping_N_s_per_m, Member(path, "damping_N_s_per_m"));
    c.NonNegative(spring.engage_speed_m_per_s, Member(path, "engage_speed_m_per_s"));
  }

  const std::size_t expected = n - 2;
  if (plan.collision_springs.size() != expected) {
    c.Fail("collision_springs", "a " + FingerCountPhrase(n) + " needs " +
                                    Count(expected, "collision spring") +
                                    " (one per pair of consecutive non-thumb fingers), got " +
                                    std::to_string(plan.collision_springs.size()));
  }
  for (std::size_t j = 0; j < expected; ++j) {
    const CollisionSpring& spring = plan.collision_springs[j];
    const std::string path = Element("collision_springs", j);
    const std::string& a = plan.fingers[j + 1].name;
    const std::string& b = plan.fingers[j + 2].name;
    const std::string rule_tail =
        " (collision_springs[j] joins fingers[j+1] and fingers[j+2], "
        "consecutive non-thumb fingers in plan order), got ";
    if (spring.finger_a != a) {
      c.Fail(Member(path, "finger_a"), "must be " + Quote(a) + ", " + Element("fingers", j + 1) +
                                           rule_tail + Quote(spring.finger_a));
    }
    if (spring.finger_b != b) {
      c.Fail(Member(path, "finger_b"), "must be " + Quote(b) + ", " + Element("fingers", j + 2) +
                                           rule_tail + Quote(spring.finger_b));
    }
    c.Positive(spring.safe_distance_m, Member(path, "safe_distance_m"));
    c.Positive(spring.stiffness_N_per_m, Member(path, "stiffness_N_per_m"));
    c.NonNegative(spring.damping_N_s_per_m, Member(path, "damping_N_s_per_m"));
  }
}

}  // namespace

Approach ApproachFromString(std::string_view text) {
  if (const std::optional<Approach> a = kApproachNames.Find(text)) return *a;
  throw std::invalid_argument("approach '" + std::string(text) + "': expected one of " +
                              kApproachNames.List());
}

void ValidateGraspPlan(const GraspPlan& plan, std::string_view source) {
  const Checker c(source);
  c.Name(plan.planner_version, "planner_version");
  c.Name(plan.hand.name, "hand.name");
  c.Hash(plan.hand.sha256, "hand.sha256");
  c.Name(plan.object.name, "object.name");
  c.Hash(plan.object.sha256, "object.sha256");
  c.Text(plan.object.path, "object.path");
  if (!plan.hand.path.empty()) c.Fail("hand.path", "a hand is named by `name` only");
  if (!plan.hand.traits_sha256.empty()) c.Hash(plan.hand.traits_sha256, "hand.traits_sha256");
  if (!plan.object.traits_sha256.empty()) {
    c.Fail("object.traits_sha256", "only a hand has traits");
  }
  c.Pose(plan.X_HO, "X_HO");
  if (!kApproachNames.Contains(plan.approach)) {
    c.Fail("approach", "must be " + kApproachNames.List(true));
  }

  const ArmMotion& arm = plan.arm;
  c.Pose(arm.X_WH_grasp, "arm.X_WH_grasp");
  c.Unit(arm.approach_direction_W, "arm.approach_direction_W");
  c.NonNegative(arm.approach_distance_m, "arm.approach_distance_m");
  c.Positive(arm.approach_duration_s, "arm.approach_duration_s");
  c.Positive(arm.lift_height_m, "arm.lift_height_m");
  c.Positive(arm.lift_duration_s, "arm.lift_duration_s");
  c.Positive(arm.hold_duration_s, "arm.hold_duration_s");
  ValidateTransit(arm, c);

  ValidateFingers(plan, c);

  if (plan.preshape.empty()) c.Fail("preshape", "must give the hand's actuated joints, got none");
  std::unordered_set<std::string> joints;
  for (const auto& [joint, value] : plan.preshape) {
    const std::string path = Member("preshape", joint);
    c.Name(joint, path);
    if (!joints.insert(joint).second) c.Fail(path, "duplicate joint");
    c.Finite(value, path);
  }

  ValidateSprings(plan, c);

  const ContactDetection& detection = plan.contact_detection;
  c.Positive(detection.threshold_N_m, "contact_detection.threshold_N_m");
  c.Positive(detection.filter_cutoff_Hz, "contact_detection.filter_cutoff_Hz");
  c.Positive(detection.min_duration_s, "contact_detection.min_duration_s");
  c.Positive(plan.impedance.stiffness_N_per_m, "impedance.stiffness_N_per_m");
  c.NonNegative(plan.impedance.damping_N_s_per_m, "impedance.damping_N_s_per_m");
  c.Finite(plan.torque_feedback.k_tau, "torque_feedback.k_tau");
  if (!(plan.torque_feedback.k_tau >= 1.0)) {
    c.Fail("torque_feedback.k_tau", "must be >= 1 (1 disables the feedback), got " +
                                        FormatShortest(plan.torque_feedback.k_tau));
  }
  c.Positive(plan.completion.rest_speed_m_per_s, "completion.rest_speed_m_per_s");
  c.Positive(plan.completion.hold_time_s, "completion.hold_time_s");
  c.NonNegative(plan.quality.epsilon, "quality.epsilon");
  c.NonNegative(plan.quality.volume, "quality.volume");
  c.Name(plan.quality.convention, "quality.convention");
  c.Text(plan.rationale, "rationale");
}

// ---------------------------------------------------------------------------------------------
// ToJson

namespace {

Json VectorJson(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json PoseJson(const Eigen::Isometry3d& X, const Wxyz& as_read) {
  const Wxyz q = QuaternionToWrite(X.linear(), as_read);
  Json j = Json::object();
  j["position_m"] = VectorJson(X.translation());
  j["quaternion_wxyz"] = Json::array({q[0], q[1], q[2], q[3]});
  return j;
}

Json AssetJson(const PlannedAsset& asset) {
  Json j = Json::object();
  j["name"] = asset.name;
  j["sha256"] = asset.sha256;
  if (!asset.path.empty()) j["path"] = asset.path;
  if (asset.mass_kg) j["mass_kg"] = *asset.mass_kg;
  if (asset.friction) j["friction"] = *asset.friction;
  if (!asset.traits_sha256.empty()) j["traits_sha256"] = asset.traits_sha256;
  return j;
}

Json PlanJson(const GraspPlan& plan) {
  Json j = Json::object();
  // The lowest version that holds the plan: version 1 has no object path, mass or friction and
  // no hand traits hash.
  const bool v1 = plan.object.path.empty() && !plan.object.mass_kg && !plan.object.friction &&
                  plan.hand.traits_sha256.empty();
  j["schema"] = std::string(v1 ? kGraspPlanSchemaV1 : kGraspPlanSchema);
  j["planner_version"] = plan.planner_version;
  j["hand"] = AssetJson(plan.hand);
  j["object"] = AssetJson(plan.object);
  j["X_HO"] = PoseJson(plan.X_HO, plan.quaternions_as_read.X_HO_wxyz);
  j["approach"] = std::string(ToString(plan.approach));

  Json& arm = j["arm"] = Json::object();
  arm["X_WH_grasp"] = PoseJson(plan.arm.X_WH_grasp, plan.quaternions_as_read.X_WH_grasp_wxyz);
  arm["approach_direction_W"] = VectorJson(plan.arm.approach_direction_W);
  arm["approach_distance_m"] = plan.arm.approach_distance_m;
  arm["approach_duration_s"] = plan.arm.approach_duration_s;
  arm["lift_height_m"] = plan.arm.lift_height_m;
  arm["lift_duration_s"] = plan.arm.lift_duration_s;
  arm["hold_duration_s"] = plan.arm.hold_duration_s;
  if (!plan.arm.transit.empty()) {
    Json& transit = arm["transit"] = Json::array();
    for (const ArmWaypoint& w : plan.arm.transit) {
      Json p = Json::object();
      p["t_s"] = w.t_s;
      p["position_m"] = VectorJson(w.p_WH_m);
      p["quaternion_wxyz"] =
          Json::array({w.q_WH_wxyz[0], w.q_WH_wxyz[1], w.q_WH_wxyz[2], w.q_WH_wxyz[3]});
      transit.push_back(std::move(p));
    }
  }

  Json& fingers = j["fingers"] = Json::array();
  for (const PlannedFinger& finger : plan.fingers) {
    Json f = Json::object();
    f["name"] = finger.name;
    f["contact_point_H_m"] = VectorJson(finger.contact_point_H_m);
    f["contact_normal_H"] = VectorJson(finger.contact_normal_H);
    Json& path = f["approach_path"] = Json::array();
    for (const PathPoint& point : finger.approach_path) {
      Json p = Json::object();
      p["t_s"] = point.t_s;
      p["position_m"] = VectorJson(point.p_H_m);
      path.push_back(std::move(p));
    }
    fingers.push_back(std::move(f));
  }

  Json& preshape = j["preshape"] = Json::object();
  for (const auto& [joint, value] : plan.preshape) preshape[joint] = value;

  Json& thumb_springs = j["thumb_springs"] = Json::array();
  for (const ThumbSpring& spring : plan.thumb_springs) {
    Json s = Json::object();
    s["finger"] = spring.finger;
    s["rest_length_m"] = spring.rest_length_m;
    s["stiffness_N_per_m"] = spring.stiffness_N_per_m;
    s["damping_N_s_per_m"] = spring.damping_N_s_per_m;
    if (spring.engage_speed_m_per_s > 0.0) s["engage_speed_m_per_s"] = spring.engage_speed_m_per_s;
    thumb_springs.push_back(std::move(s));
  }
  Json& collision_springs = j["collision_springs"] = Json::array();
  for (const CollisionSpring& spring : plan.collision_springs) {
    Json s = Json::object();
    s["finger_a"] = spring.finger_a;
    s["finger_b"] = spring.finger_b;
    s["safe_distance_m"] = spring.safe_distance_m;
    s["stiffness_N_per_m"] = spring.stiffness_N_per_m;
    s["damping_N_s_per_m"] = spring.damping_N_s_per_m;
    collision_springs.push_back(std::move(s));
  }

  Json& detection = j["contact_detection"] = Json::object();
  detection["threshold_N_m"] = plan.contact_detection.threshold_N_m;
  detection["filter_cutoff_Hz"] = plan.contact_detection.filter_cutoff_Hz;
  detection["min_duration_s"] = plan.contact_detection.min_duration_s;
  Json& impedance = j["impedance"] = Json::object();
  impedance["stiffness_N_per_m"] = plan.impedance.stiffness_N_per_m;
  impedance["damping_N_s_per_m"] = plan.impedance.damping_N_s_per_m;
  Json& feedback = j["torque_feedback"] = Json::object();
  feedback["k_tau"] = plan.torque_feedback.k_tau;
  Json& completion = j["completion"] = Json::object();
  completion["rest_speed_m_per_s"] = plan.completion.rest_speed_m_per_s;
  completion["hold_time_s"] = plan.completion.hold_time_s;
  Json& quality = j["quality"] = Json::object();
  quality["epsilon"] = plan.quality.epsilon;
  quality["volume"] = plan.quality.volume;
  quality["force_closure"] = plan.quality.force_closure;
  quality["convention"] = plan.quality.convention;
  j["rationale"] = plan.rationale;
  return j;
}

bool IsNumberArray(const Json& j) {
  return j.is_array() &&
         std::all_of(j.begin(), j.end(), [](const Json& e) { return e.is_number(); });
}

// A container whose members are scalars or number arrays may be written on one line.
bool IsFlat(const Json& j) {
  return j.is_structured() && std::all_of(j.begin(), j.end(), [](const Json& e) {
           return e.is_primitive() || IsNumberArray(e);
         });
}

std::string OneLine(const Json& j) {
  if (j.is_primitive()) return j.dump();
  std::string out(1, j.is_array() ? '[' : '{');
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) out += ", ";
    first = false;
    if (j.is_object()) out += Quote(it.key()) + ": ";
    out += OneLine(*it);
  }
  out += j.is_array() ? ']' : '}';
  return out;
}

// Writes `j` starting at `column` of a line indented by `indent`.
void Write(const Json& j, std::size_t indent, std::size_t column, std::string& out) {
  if (j.is_primitive() || j.empty() || IsNumberArray(j)) {
    out += OneLine(j);
    return;
  }
  if (IsFlat(j)) {
    const std::string line = OneLine(j);
    if (column + line.size() + 1 <= kMaxLineColumns) {  // + 1 for a trailing comma
      out += line;
      return;
    }
  }
  out += j.is_array() ? "[\n" : "{\n";
  const std::size_t inner = indent + 2;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it != j.begin()) out += ",\n";
    out.append(inner, ' ');
    std::size_t member_column = inner;
    if (j.is_object()) {
      const std::string key = Quote(it.key()) + ": ";
      out += key;
      member_column += key.size();
    }
    Write(*it, inner, member_column, out);
  }
  out += '\n';
  out.append(indent, ' ');
  out += j.is_array() ? ']' : '}';
}

}  // namespace

std::string ToJson(const GraspPlan& plan) {
  ValidateGraspPlan(plan, kInMemorySource);
  std::string out;
  Write(PlanJson(plan), 0, 0, out);
  out += '\n';
  return out;
}

// ---------------------------------------------------------------------------------------------
// GraspPlanFromJson

namespace {

// Builds the document through nlohmann's SAX interface, which lets it reject duplicate keys
// (the DOM parser keeps the last one silently), limit the nesting depth and name the JSON path
// of an out-of-range number.
class StrictDomBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  explicit StrictDomBuilder(std::string_view text) : text_(text) {}

  bool null() { return Add(Json(nullptr)) != nullptr; }
  bool boolean(bool value) { return Add(Json(value)) != nullptr; }
  bool number_integer(number_integer_t value) { return Add(Json(value)) != nullptr; }
  bool number_unsigned(number_unsigned_t value) { return Add(Json(value)) != nullptr; }
  bool number_float(number_float_t value, const string_t& text) {
    if (!std::isfinite(value)) return Error(NextPath(), "number " + text + " is not finite");
    return Add(Json(value)) != nullptr;
  }
  bool string(string_t& value) { return Add(Json(std::move(value))) != nullptr; }
  bool binary(binary_t& /*value*/) { return Error(NextPath(), "binary values are not JSON"); }
  bool start_object(std::size_t /*elements*/) { return Open(Json::object()); }
  bool key(string_t& key) {
    Frame& top = stack_.back();
    if (!top.keys.insert(key).second) return Error(Member(top.path, key), "duplicate field");
    top.key = std::move(key);
    return true;
  }
  bool end_object() { return Close(); }
  bool start_array(std::size_t /*elements*/) { return Open(Json::array()); }
  bool end_array() { return Close(); }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& error) {
    if (error.id == 406) {  // out_of_range.406: a number that overflows a double
      return Error(NextPath(),
                   "number " + last_token + " is out of range (numbers must be finite)");
    }
    // position counts the characters read, the offending one included.
    const std::size_t end = std::min(position, text_.size());
    const std::size_t line =
        1 + static_cast<std::size_t>(
                std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
    const std::size_t last_newline = text_.substr(0, end).rfind('\n');
    const std::size_t line_start = last_newline == std::string_view::npos ? 0 : last_newline + 1;
    const std::size_t column = position - line_start;
    std::string detail = error.what();
    if (const std::size_t at = detail.find("parse error"); at != std::string::npos) {
      const std::size_t colon = detail.find(": ", at);
      detail = colon == std::string::npos ? detail.substr(at) : detail.substr(colon + 2);
    }
    error_path_ = "line " + std::to_string(line) + ", column " + std::to_string(column);
    error_rule_ = "malformed JSON: " + detail;
    failed_ = true;
    return false;
  }

  bool failed() const { return failed_; }
  const std::string& error_path() const { return error_path_; }
  const std::string& error_rule() const { return error_rule_; }
  const Json& root() const { return root_; }

 private:
  struct Frame {
    Json* value{nullptr};
    std::string path;
    std::unordered_set<std::string> keys;  // of an object
    std::string key;                       // the last key of an object
  };

  bool Error(std::string path, std::string rule) {
    error_path_ = std::move(path);
    error_rule_ = std::move(rule);
    failed_ = true;
    return false;
  }

  std::string NextPath() const {
    if (stack_.empty()) return {};
    const Frame& top = stack_.back();
    return top.value->is_array() ? Element(top.path, top.value->size()) : Member(top.path, top.key);
  }

  Json* Add(Json&& value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& top = stack_.back();
    if (top.value->is_array()) {
      top.value->push_back(std::move(value));
      return &top.value->back();
    }
    Json& slot = (*top.value)[top.key];
    slot = std::move(value);
    return &slot;
  }

  bool Open(Json&& container) {
    std::string path = NextPath();
    if (stack_.size() >= kMaxNestingDepth) {
      return Error(std::move(path),
                   "nested deeper than " + std::to_string(kMaxNestingDepth) + " levels");
    }
    Json* value = Add(std::move(container));
    stack_.push_back(Frame{value, std::move(path), {}, {}});
    return true;
  }

  bool Close() {
    stack_.pop_back();
    return true;
  }

  std::string_view text_;
  Json root_;
  std::vector<Frame> stack_;
  bool failed_{false};
  std::string error_path_;
  std::string error_rule_;
};

std::string Describe(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return j.get<bool>() ? "true" : "false";
    case Json::value_t::string: {
      const std::string& text = j.get_ref<const std::string&>();
      return "the string " + Quote(text.size() > 40 ? text.substr(0, 40) + "..." : text);
    }
    case Json::value_t::array:
      return "an array of " + std::to_string(j.size()) + " elements";
    case Json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

// Typed, path-aware reads from the document; every failure names the JSON path.
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void Fail(std::string_view path, std::string_view rule) const {
    ThrowPlanError(source_, path, rule);
  }

  // `j` must be an object with exactly the members `fields` (all required).
  // Every field of `fields` is required; those of `optional_fields` may be absent. Any other
  // field is an error.
  void ExpectFields(const Json& j, std::string_view path,
                    std::initializer_list<std::string_view> fields,
                    std::initializer_list<std::string_view> optional_fields = {}) const {
    if (!j.is_object()) Fail(path, "expected an object, got " + Describe(j));
    auto known = [&](const std::string& key) {
      return std::find(fields.begin(), fields.end(), key) != fields.end() ||
             std::find(optional_fields.begin(), optional_fields.end(), key) !=
                 optional_fields.end();
    };
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!known(it.key())) {
        std::string allowed;
        for (const std::string_view field : fields) {
          allowed += (allowed.empty() ? "" : ", ") + std::string(field);
        }
        for (const std::string_view field : optional_fields) {
          allowed += ", " + std::string(field) + " (optional)";
        }
        Fail(Member(path, it.key()), "unknown field (expected: " + allowed + ")");
      }
    }
    for (const std::string_view field : fields) {
      if (!j.contains(std::string(field))) Fail(Member(path, field), "missing required field");
    }
  }

  double Number(const Json& j, std::string_view path) const {
    if (!j.is_number()) Fail(path, "expected a number, got " + Describe(j));
    const double value = j.get<double>();
    if (!std::isfinite(value)) Fail(path, "must be a finite number");
    return value;
  }
  std::string String(const Json& j, std::string_view path) const {
    if (!j.is_string()) Fail(path, "expected a string, got " + Describe(j));
    return j.get<std::string>();
  }
  bool Boolean(const Json& j, std::string_view path) const {
    if (!j.is_boolean()) Fail(path, "expected true or false, got " + Describe(j));
    return j.get<bool>();
  }
  const Json& Array(const Json& j, std::string_view path) const {
    if (!j.is_array()) Fail(path, "expected an array, got " + Describe(j));
    return j;
  }
  Eigen::Vector3d Vector(const Json& j, std::string_view path) const {
    const std::array<double, 3> v = Numbers<3>(j, path);
    return {v[0], v[1], v[2]};
  }
  std::array<double, 4> Quaternion(const Json& j, std::string_view path) const {
    return Numbers<4>(j, path);
  }
  // A pose; `wxyz` receives the quaternion as written.
  Eigen::Isometry3d Pose(const Json& j, std::string_view path, Wxyz* wxyz) const {
    ExpectFields(j, path, {"position_m", "quaternion_wxyz"});
    const std::string q_path = Member(path, "quaternion_wxyz");
    const Wxyz q = Numbers<4>(j.at("quaternion_wxyz"), q_path);
    const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
    const double norm = quaternion.norm();
    if (!(std::abs(norm - 1.0) <= kGraspPlanUnitTolerance)) {
      Fail(q_path, "must be a unit quaternion [w, x, y, z] (norm within 1e-6 of 1), norm is " +
                       FormatShortest(norm));
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Vector(j.at("position_m"), Member(path, "position_m"));
    X.linear() = RotationFromQuaternion(quaternion);
    *wxyz = q;
    return X;
  }

 private:
  template <std::size_t N>
  std::array<double, N> Numbers(const Json& j, std::string_view path) const {
    if (!j.is_array() || j.size() != N) {
      Fail(path, "expected an array of " + std::to_string(N) + " numbers, got " + Describe(j));
    }
    std::array<double, N> values{};
    for (std::size_t i = 0; i < N; ++i) values[i] = Number(j[i], Element(path, i));
    return values;
  }

  std::string_view source_;
};

// `path` is "hand" or "object". Version 2 adds optional fields: an object's `path`, `mass_kg`
// and `friction`, a hand's `traits_sha256`; in a version-1 plan each is refused by name.
PlannedAsset ReadAsset(const Reader& r, const Json& j, std::string_view path, bool v2) {
  using Field = std::pair<const char*, const char*>;  // name, what it holds
  static constexpr Field kObjectV2[] = {{"path", "an object path"},
                                        {"mass_kg", "an object mass"},
                                        {"friction", "an object friction"}};
  static constexpr Field kHandV2[] = {{"traits_sha256", "the hand traits' hash"}};
  const bool object = path == "object";
  const std::span<const Field> v2_fields =
      object ? std::span<const Field>(kObjectV2) : std::span<const Field>(kHandV2);
  if (!v2 && j.is_object()) {
    for (const auto& [field, what] : v2_fields) {
      if (!j.contains(field)) continue;
      r.Fail(std::string(path) + "." + field, "unknown field in schema " +
                                                  Quote(kGraspPlanSchemaV1) + " (" + what +
                                                  " needs schema " + Quote(kGraspPlanSchema) + ")");
    }
  }
  if (!v2) {
    r.ExpectFields(j, path, {"name", "sha256"});
  } else if (object) {
    r.ExpectFields(j, path, {"name", "sha256"}, {"path", "mass_kg", "friction"});
  } else {
    r.ExpectFields(j, path, {"name", "sha256"}, {"traits_sha256"});
  }
  PlannedAsset asset{r.String(j.at("name"), Member(path, "name")),
                     r.String(j.at("sha256"), Member(path, "sha256")),
                     {}};
  if (!v2) return asset;
  if (!object) {
    if (j.contains("traits_sha256")) {
      asset.traits_sha256 = r.String(j.at("traits_sha256"), Member(path, "traits_sha256"));
    }
    return asset;
  }
  if (j.contains("path")) {
    asset.path = r.String(j.at("path"), Member(path, "path"));
    if (asset.path.empty()) {
      r.Fail(Member(path, "path"), "must not be empty (leave the field out for no path)");
    }
  }
  const auto positive = [&](const char* field) -> std::optional<double> {
    if (!j.contains(field)) return std::nullopt;
    const double v = r.Number(j.at(field), Member(path, field));
    if (!(v > 0.0)) r.Fail(Member(path, field), "must be > 0, got " + Describe(j.at(field)));
    return v;
  };
  asset.mass_kg = positive("mass_kg");
  asset.friction = positive("friction");
  return asset;
}

ArmMotion ReadArm(const Reader& r, const Json& j, Wxyz* X_WH_grasp_wxyz) {
  r.ExpectFields(j, "arm",
                 {"X_WH_grasp", "approach_direction_W", "approach_distance_m",
                  "approach_duration_s", "lift_height_m", "lift_duration_s", "hold_duration_s"},
                 {"transit"});
  ArmMotion arm;
  arm.X_WH_grasp = r.Pose(j.at("X_WH_grasp"), "arm.X_WH_grasp", X_WH_grasp_wxyz);
  arm.approach_direction_W = r.Vector(j.at("approach_direction_W"), "arm.approach_direction_W");
  arm.approach_distance_m = r.Number(j.at("approach_distance_m"), "arm.approach_distance_m");
  arm.approach_duration_s = r.Number(j.at("approach_duration_s"), "arm.approach_duration_s");
  arm.lift_height_m = r.Number(j.at("lift_height_m"), "arm.lift_height_m");
  arm.lift_duration_s = r.Number(j.at("lift_duration_s"), "arm.lift_duration_s");
  arm.hold_duration_s = r.Number(j.at("hold_duration_s"), "arm.hold_duration_s");
  if (j.contains("transit")) {
    const Json& transit = j.at("transit");
    if (!transit.is_array()) {
      r.Fail("arm.transit", "expected an array of waypoints, got " + Describe(transit));
    }
    for (std::size_t i = 0; i < transit.size(); ++i) {
      const std::string path = Element("arm.transit", i);
      const Json& p = transit[i];
      r.ExpectFields(p, path, {"t_s", "position_m", "quaternion_wxyz"});
      ArmWaypoint w;
      w.t_s = r.Number(p.at("t_s"), Member(path, "t_s"));
      w.p_WH_m = r.Vector(p.at("position_m"), Member(path, "position_m"));
      w.q_WH_wxyz = r.Quaternion(p.at("quaternion_wxyz"), Member(path, "quaternion_wxyz"));
      arm.transit.push_back(w);
    }
  }
  return arm;
}

PlannedFinger ReadFinger(const Reader& r, const Json& j, std::string_view path) {
  r.ExpectFields(j, path, {"name", "contact_point_H_m", "contact_normal_H", "approach_path"});
  PlannedFinger finger;
  finger.name = r.String(j.at("name"), Member(path, "name"));
  finger.contact_point_H_m = r.Vector(j.at("contact_point_H_m"), Member(path, "contact_point_H_m"));
  finger.contact_normal_H = r.Vector(j.at("contact_normal_H"), Member(path, "contact_normal_H"));
  const std::string path_path = Member(path, "approach_path");
  const Json& points = r.Array(j.at("approach_path"), path_path);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string point_path = Element(path_path, k);
    const Json& p = points[k];
    r.ExpectFields(p, point_path, {"t_s", "position_m"});
    finger.approach_path.push_back(
        {r.Number(p.at("t_s"), Member(point_path, "t_s")),
         r.Vector(p.at("position_m"), Member(point_path, "position_m"))});
  }
  return finger;
}

ThumbSpring ReadThumbSpring(const Reader& r, const Json& j, std::string_view path) {
  r.ExpectFields(j, path, {"finger", "rest_length_m", "stiffness_N_per_m", "damping_N_s_per_m"},
                 {"engage_speed_m_per_s"});
  ThumbSpring s;
  s.finger = r.String(j.at("finger"), Member(path, "finger"));
  s.rest_length_m = r.Number(j.at("rest_length_m"), Member(path, "rest_length_m"));
  s.stiffness_N_per_m = r.Number(j.at("stiffness_N_per_m"), Member(path, "stiffness_N_per_m"));
  s.damping_N_s_per_m = r.Number(j.at("damping_N_s_per_m"), Member(path, "damping_N_s_per_m"));
  if (j.contains("engage_speed_m_per_s")) {
    s.engage_speed_m_per_s =
        r.Number(j.at("engage_speed_m_per_s"), Member(path, "engage_speed_m_per_s"));
  }
  return s;
}

CollisionSpring ReadCollisionSpring(const Reader& r, const Json& j, std::string_view path) {
  r.ExpectFields(
      j, path,
      {"finger_a", "finger_b", "safe_distance_m", "stiffness_N_per_m", "damping_N_s_per_m"});
  CollisionSpring s;
  s.finger_a = r.String(j.at("finger_a"), Member(path, "finger_a"));
  s.finger_b = r.String(j.at("finger_b"), Member(path, "finger_b"));
  s.safe_distance_m = r.Number(j.at("safe_distance_m"), Member(path, "safe_distance_m"));
  s.stiffness_N_per_m = r.Number(j.at("stiffness_N_per_m"), Member(path, "stiffness_N_per_m"));
  s.damping_N_s_per_m = r.Number(j.at("damping_N_s_per_m"), Member(path, "damping_N_s_per_m"));
  return s;
}

GraspPlan ReadPlan(const Reader& r, const Json& root) {
  if (!root.is_object()) r.Fail("", "expected a JSON object, got " + Describe(root));
  const std::string supported =
      "supported: " + Quote(kGraspPlanSchemaV1) + ", " + Quote(kGraspPlanSchema);
  const auto schema = root.find("schema");
  if (schema == root.end()) r.Fail("schema", "missing required field; " + supported);
  if (!schema->is_string()) r.Fail("schema", "expected a string, got " + Describe(*schema));
  const std::string& version = schema->get_ref<const std::string&>();
  if (version != kGraspPlanSchema && version != kGraspPlanSchemaV1) {
    r.Fail("schema", "unsupported schema " + Quote(version) + "; " + supported);
  }
  const bool v2 = version == kGraspPlanSchema;
  r.ExpectFields(root, "",
                 {"schema", "planner_version", "hand", "object", "X_HO", "approach", "arm",
                  "fingers", "preshape", "thumb_springs", "collision_springs", "contact_detection",
                  "impedance", "torque_feedback", "completion", "quality", "rationale"});
  GraspPlan plan;
  plan.planner_version = r.String(root.at("planner_version"), "planner_version");
  plan.hand = ReadAsset(r, root.at("hand"), "hand", v2);
  plan.object = ReadAsset(r, root.at("object"), "object", v2);
  plan.X_HO = r.Pose(root.at("X_HO"), "X_HO", &plan.quaternions_as_read.X_HO_wxyz);
  {
    const std::string approach = r.String(root.at("approach"), "approach");
    const std::optional<Approach> a = kApproachNames.Find(approach);
    if (!a) r.Fail("approach", "must be \"top\" or \"side\", got " + Quote(approach));
    plan.approach = *a;
  }
  plan.arm = ReadArm(r, root.at("arm"), &plan.quaternions_as_read.X_WH_grasp_wxyz);

  const Json& fingers = r.Array(root.at("fingers"), "fingers");
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    plan.fingers.push_back(ReadFinger(r, fingers[i], Element("fingers", i)));
  }

  const Json& preshape = root.at("preshape");
  if (!preshape.is_object()) {
    r.Fail("preshape", "expected an object {joint name: value}, got " + Describe(preshape));
  }
  for (auto it = preshape.begin(); it != preshape.end(); ++it) {
    plan.preshape.emplace_back(it.key(), r.Number(*it, Member("preshape", it.key())));
  }

  const Json& thumb_springs = r.Array(root.at("thumb_springs"), "thumb_springs");
  for (std::size_t j = 0; j < thumb_springs.size(); ++j) {
    plan.thumb_springs.push_back(ReadThumbSpring(r, thumb_springs[j], Element("thumb_springs", j)));
  }
  const Json& collision_springs = r.Array(root.at("collision_springs"), "collision_springs");
  for (std::size_t j = 0; j < collision_springs.size(); ++j) {
    plan.collision_springs.push_back(
        ReadCollisionSpring(r, collision_springs[j], Element("collision_springs", j)));
  }

  const Json& detection = root.at("contact_detection");
  r.ExpectFields(detection, "contact_detection",
                 {"threshold_N_m", "filter_cutoff_Hz", "min_duration_s"});
  plan.contact_detection.threshold_N_m =
      r.Number(detection.at("threshold_N_m"), "contact_detection.threshold_N_m");
  plan.contact_detection.filter_cutoff_Hz =
      r.Number(detection.at("filter_cutoff_Hz"), "contact_detection.filter_cutoff_Hz");
  plan.contact_detection.min_duration_s =
      r.Number(detection.at("min_duration_s"), "contact_detection.min_duration_s");

  const Json& impedance = root.at("impedance");
  r.ExpectFields(impedance, "impedance", {"stiffness_N_per_m", "damping_N_s_per_m"});
  plan.impedance.stiffness_N_per_m =
      r.Number(impedance.at("stiffness_N_per_m"), "impedance.stiffness_N_per_m");
  plan.impedance.damping_N_s_per_m =
      r.Number(impedance.at("damping_N_s_per_m"), "impedance.damping_N_s_per_m");

  const Json& feedback = root.at("torque_feedback");
  r.ExpectFields(feedback, "torque_feedback", {"k_tau"});
  plan.torque_feedback.k_tau = r.Number(feedback.at("k_tau"), "torque_feedback.k_tau");

  const Json& completion = root.at("completion");
  r.ExpectFields(completion, "completion", {"rest_speed_m_per_s", "hold_time_s"});
  plan.completion.rest_speed_m_per_s =
      r.Number(completion.at("rest_speed_m_per_s"), "completion.rest_speed_m_per_s");
  plan.completion.hold_time_s = r.Number(completion.at("hold_time_s"), "completion.hold_time_s");

  const Json& quality = root.at("quality");
  r.ExpectFields(quality, "quality", {"epsilon", "volume", "force_closure", "convention"});
  plan.quality.epsilon = r.Number(quality.at("epsilon"), "quality.epsilon");
  plan.quality.volume = r.Number(quality.at("volume"), "quality.volume");
  plan.quality.force_closure = r.Boolean(quality.at("force_closure"), "quality.force_closure");
  plan.quality.convention = r.String(quality.at("convention"), "quality.convention");

  plan.rationale = r.String(root.at("rationale"), "rationale");
  return plan;
}

}  // namespace

GraspPlan GraspPlanFromJson(std::string_view json, std::string_view source) {
  StrictDomBuilder builder(json);
  const bool parsed = Json::sax_parse(json, &builder, Json::input_format_t::json, /*strict=*/true,
                                      /*ignore_comments=*/false);
  if (!parsed || builder.failed()) {
    ThrowPlanError(source, builder.error_path(),
                   builder.failed() ? builder.error_rule() : std::string("malformed JSON"));
  }
  const Reader reader(source);
  GraspPlan plan = ReadPlan(reader, builder.root());
  ValidateGraspPlan(plan, source);
  return plan;
}

Eigen::Isometry3d ArmWaypoint::X_WH() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p_WH_m;
  X.linear() =
      Eigen::Quaterniond(q_WH_wxyz[0], q_WH_wxyz[1], q_WH_wxyz[2], q_WH_wxyz[3])
          .normalized()
          .toRotationMatrix();
  return X;
}

}  // namespace vsg::model
