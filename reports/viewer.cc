#include "reports/viewer.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/pose_track.h"
#include "model/format.h"
#include "model/kinematics.h"
#include "reports/html_report.h"
#include "reports/viewer_script.h"

namespace vsg::reports {
namespace {

using Json = nlohmann::json;

// `value` rounded to a multiple of `step` (1/step an integer: the division keeps the digits
// short, 0.1234 rather than 0.12340000000000001).
double Round(double value, double step, std::string_view what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("viewer: " + std::string(what) + " is not finite");
  }
  const double inverse = std::round(1.0 / step);
  const double r = std::round(value * inverse) / inverse;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

void AppendPoint(Json& out, const Eigen::Vector3d& p, std::string_view what) {
  for (int i = 0; i < 3; ++i) out.push_back(Round(p[i], kViewerPositionStep_m, what));
}

// [x, y, z, qw, qx, qy, qz], the quaternion with w ≥ 0.
void AppendPose(Json& out, const Eigen::Isometry3d& X, std::string_view what) {
  AppendPoint(out, X.translation(), what);
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  for (double c : {q.w(), q.x(), q.y(), q.z()}) out.push_back(Round(c, kViewerAngleStep, what));
}

Json Pose(const Eigen::Isometry3d& X, std::string_view what) {
  Json out = Json::array();
  AppendPose(out, X, what);
  return out;
}

Json Point(const Eigen::Vector3d& p, std::string_view what) {
  Json out = Json::array();
  AppendPoint(out, p, what);
  return out;
}

Json Unit(const Eigen::Vector3d& v, std::string_view what) {
  Json out = Json::array();
  for (int i = 0; i < 3; ++i) out.push_back(Round(v[i], kViewerAngleStep, what));
  return out;
}

// The hand's kinematic tree and collision shapes, joints parent before child.
Json HandJson(const model::Hand& hand) {
  Json links = Json::array();
  Json roots = Json::array();
  for (std::size_t l = 0; l < hand.links().size(); ++l) {
    const model::Link& link = hand.links()[l];
    if (link.parent_joint < 0) roots.push_back(l);
    Json shapes = Json::array();
    for (const model::CollisionShape& s : link.collisions) {
      Json j;
      switch (s.kind) {
        case model::CollisionShape::Kind::kSphere:
          j["k"] = "s";
          j["r"] = Round(s.radius_m, kViewerPositionStep_m / 10, "sphere radius");
          break;
        case model::CollisionShape::Kind::kBox:
          j["k"] = "b";
          j["s"] = Point(s.box_size_m, "box size");
          break;
        case model::CollisionShape::Kind::kCylinder:
          j["k"] = "c";
          j["r"] = Round(s.radius_m, kViewerPositionStep_m / 10, "cylinder radius");
          j["l"] = Round(s.length_m, kViewerPositionStep_m / 10, "cylinder length");
          break;
      }
      j["X"] = Pose(s.X_LG, "shape pose");
      shapes.push_back(std::move(j));
    }
    links.push_back({{"name", link.name}, {"shapes", std::move(shapes)}});
  }
  // Parent before child: repeated passes over the joints (a few dozen at most).
  std::vector<bool> placed(hand.links().size(), false);
  for (const auto& r : roots) placed[r.get<std::size_t>()] = true;
  std::vector<bool> done(hand.joints().size(), false);
  Json joints = Json::array();
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t j = 0; j < hand.joints().size(); ++j) {
      const model::Joint& joint = hand.joints()[j];
      if (done[j] || !placed[static_cast<std::size_t>(joint.parent_link)]) continue;
      Json o;
      o["p"] = joint.parent_link;
      o["c"] = joint.child_link;
      // Full precision for the kinematics (rounding a joint offset moves the fingertip).
      const Eigen::Quaterniond q(joint.X_PJ.linear());
      const Eigen::Vector3d& t = joint.X_PJ.translation();
      o["X"] = {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
      o["a"] = {joint.axis.x(), joint.axis.y(), joint.axis.z()};
      o["t"] = joint.type == model::JointType::kFixed       ? "f"
               : joint.type == model::JointType::kPrismatic ? "p"
                                                            : "r";
      o["k"] = joint.coordinate;
      o["m"] = joint.mimic_multiplier;
      o["o"] = joint.mimic_offset;
      joints.push_back(std::move(o));
      done[j] = true;
      placed[static_cast<std::size_t>(joint.child_link)] = true;
      progress = true;
    }
  }
  Json fingers = Json::array();
  for (const model::Finger& f : hand.fingers()) {
    fingers.push_back({{"name", f.name},
                       {"tip", f.tip_link},
                       {"s", {f.p_TS.x(), f.p_TS.y(), f.p_TS.z()}},
                       {"r", f.sphere_radius_m}});
  }
  return {{"links", std::move(links)},
          {"roots", std::move(roots)},
          {"joints", std::move(joints)},
          {"fingers", std::move(fingers)}};
}

Json TrackJson(const model::Hand& hand, const ViewerTrack& track, int num_thumb_springs) {
  const std::size_t nf = hand.fingers().size();
  const int nq = hand.num_coordinates();
  Json t = Json::array(), ph = Json::array(), palm = Json::array(), q = Json::array(),
       obj = Json::array(), cp = Json::array(), F = Json::array(), det = Json::array(),
       sl = Json::array(), sf = Json::array();
  double last_t = -1.0;
  for (std::size_t i = 0; i < track.poses.samples.size(); ++i) {
    const model::PoseSample& s = track.poses.samples[i];
    const std::string where = "track '" + track.controller + "' sample " + std::to_string(i);
    if (s.q.size() != nq || s.p_contact_W_m.size() != nf || s.F_on_object_W_N.size() != nf ||
        s.detected.size() != nf ||
        s.spring_length_m.size() != static_cast<std::size_t>(num_thumb_springs) ||
        s.spring_force_N.size() != static_cast<std::size_t>(num_thumb_springs) || s.phase < 0 ||
        s.phase >= static_cast<int>(track.poses.phase_names.size())) {
      throw std::invalid_argument("viewer: " + where + ": sizes do not match the hand (" +
                                  std::to_string(nq) + " coordinates, " + std::to_string(nf) +
                                  " fingers, " + std::to_string(num_thumb_springs) +
                                  " thumb springs) or the phase index is out of range");
    }
    if (!(s.t_s > last_t)) {
      throw std::invalid_argument("viewer: " + where + ": times must increase");
    }
    last_t = s.t_s;
    t.push_back(Round(s.t_s, kViewerTimeStep_s, where));
    ph.push_back(s.phase);
    AppendPose(palm, s.X_WH, where);
    AppendPose(obj, s.X_WO, where);
    for (int k = 0; k < nq; ++k) q.push_back(Round(s.q[k], kViewerAngleStep, where));
    for (std::size_t f = 0; f < nf; ++f) {
      AppendPoint(cp, s.p_contact_W_m[f], where);
      for (int k = 0; k < 3; ++k)
        F.push_back(Round(s.F_on_object_W_N[f][k], kViewerForceStep_N, where));
      det.push_back(s.detected[f] ? 1 : 0);
    }
    for (int k = 0; k < num_thumb_springs; ++k) {
      sl.push_back(
          Round(s.spring_length_m[static_cast<std::size_t>(k)], kViewerPositionStep_m, where));
      sf.push_back(Round(s.spring_force_N[static_cast<std::size_t>(k)], kViewerForceStep_N, where));
    }
  }
  return {{"controller", track.controller},
          {"outcome", track.outcome},
          {"phases", track.poses.phase_names},
          {"t", std::move(t)},
          {"ph", std::move(ph)},
          {"palm", std::move(palm)},
          {"q", std::move(q)},
          {"obj", std::move(obj)},
          {"cp", std::move(cp)},
          {"F", std::move(F)},
          {"det", std::move(det)},
          {"sl", std::move(sl)},
          {"sf", std::move(sf)}};
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(kAlphabet[(v >> (6 * k)) & 63]);
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// The sets as page data, every track checked against the hand and the scene's springs.
Json SetsJson(const model::Hand& hand, const ViewerSets& sets, int num_thumb_springs) {
  Json out = Json::array();
  bool initial_found = false;
  for (const ViewerTrackSet& set : sets.sets) {
    initial_found = initial_found || set.id == sets.initial;
    Json tracks = Json::array();
    for (const ViewerEncodedTrack& t : set.tracks) {
      const std::string what = "viewer: set '" + set.id + "', track '" + t.controller + "'";
      const model::PoseTrack track = analysis::DecodePoseTrack(t.encoded, what);
      if (!track.samples.empty()) {
        const model::PoseSample& s = track.samples.front();
        if (static_cast<int>(s.q.size()) != hand.num_coordinates() ||
            static_cast<int>(s.detected.size()) != hand.num_fingers() ||
            static_cast<int>(s.spring_length_m.size()) != num_thumb_springs) {
          throw std::invalid_argument(what + ": " + std::to_string(s.q.size()) + " coordinates, " +
                                      std::to_string(s.detected.size()) + " fingers, " +
                                      std::to_string(s.spring_length_m.size()) +
                                      " springs do not match the hand and the plan");
        }
      }
      tracks.push_back(
          {{"controller", t.controller}, {"outcome", t.outcome}, {"b64", Base64(t.encoded)}});
    }
    out.push_back({{"id", set.id}, {"label", set.label}, {"tracks", std::move(tracks)}});
  }
  if (!sets.sets.empty() && !initial_found) {
    throw std::invalid_argument("viewer: the initial set '" + sets.initial + "' is not a set");
  }
  return out;
}

std::string ReadScript(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw std::runtime_error("viewer: three.js script '" + file.string() +
                             "' is missing: install libjs-three (apt-get install libjs-three; "
                             "scripts/install-deps.sh installs it)");
  }
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.find("</script") != std::string::npos) {
    throw std::runtime_error("viewer: '" + file.string() +
                             "' contains '</script', it cannot be inlined in the page");
  }
  return text;
}

// The legend: the key of colours and the springs of the plan.
std::string Legend(const model::Hand& hand, const ViewerScene& scene, bool has_tracks,
                   bool has_sets) {
  using internal::EscapeXml;
  std::string out = "<div id=\"legend\"><b>" + EscapeXml(scene.title) + "</b>";
  if (has_sets) out += "<br/><b id=\"set-label\"></b>";
  for (const std::string& line : scene.legend_lines) out += "<br/>" + EscapeXml(line);
  auto key = [&](std::string_view colour, std::string_view text) {
    out += "<br/><span class=\"key\" style=\"background:" + std::string(colour) + "\"></span>" +
           EscapeXml(text);
  };
  key(kViewerObjectColor, "object (mesh)");
  key(kViewerHandColor, "hand: link collision shapes");
  key("#c0208a", "planned contacts, inward normals");
  key("#2ca02c", "planned fingertip approach paths");
  key("#a0307a", "virtual springs thumb \u2192 finger");
  key("#888888", "collision springs (adjacent fingers)");
  if (has_tracks) key("#b00020", "force on the object at each contact (5 mm per N)");
  out +=
      "<table id=\"springs\"><tr><th>spring</th><th>rest [mm]</th><th>K [N/m]</th>"
      "<th>D [N\u00b7s/m]</th></tr>";
  for (const ViewerSpring& s : scene.springs) {
    const std::string name = hand.fingers().at(static_cast<std::size_t>(s.finger_a)).name +
                             "\u2013" +
                             hand.fingers().at(static_cast<std::size_t>(s.finger_b)).name;
    out += "<tr><td>" + EscapeXml(name) + (s.collision ? " (safe distance)" : "") + "</td><td>" +
           model::FormatFixed(s.rest_length_m * 1e3, 1) + "</td><td>" +
           model::FormatFixed(s.stiffness_N_per_m, 0) + "</td><td>" +
           model::FormatFixed(s.damping_N_s_per_m, 0) + "</td></tr>";
  }
  out += "</table><div id=\"hud\"></div></div>";
  return out;
}

}  // namespace

std::string MakeViewerData(const model::Hand& hand, const ViewerScene& scene,
                           const std::vector<ViewerTrack>& tracks, const ViewerSets& sets) {
  if (!sets.sets.empty() && !tracks.empty()) {
    throw std::invalid_argument("viewer: a page with track sets takes its tracks from them");
  }
  if (scene.q.size() != hand.num_coordinates()) {
    throw std::invalid_argument("viewer: the preshape has " + std::to_string(scene.q.size()) +
                                " coordinates, the hand " + std::to_string(hand.num_coordinates()));
  }
  Json d;
  d["title"] = scene.title;
  d["colors"] = {{"object", kViewerObjectColor}, {"hand", kViewerHandColor}};
  d["camera"] = {{"eye", Point(scene.camera.eye_W_m, "camera")},
                 {"target", Point(scene.camera.target_W_m, "camera")},
                 {"fov", scene.camera.fov_deg}};
  Json v = Json::array(), f = Json::array();
  for (const Eigen::Vector3d& p : scene.object_mesh.vertices) AppendPoint(v, p, "mesh vertex");
  const int nv = static_cast<int>(scene.object_mesh.vertices.size());
  for (const auto& tri : scene.object_mesh.triangles) {
    for (int k : tri) {
      if (k < 0 || k >= nv) throw std::invalid_argument("viewer: mesh index out of range");
      f.push_back(k);
    }
  }
  d["object"] = {{"v", std::move(v)}, {"f", std::move(f)}, {"X", Pose(scene.X_WO, "object pose")}};
  d["palm"] = Pose(scene.X_WH, "palm pose");
  Json q = Json::array();
  for (int k = 0; k < scene.q.size(); ++k) q.push_back(Round(scene.q[k], kViewerAngleStep, "q"));
  d["q"] = std::move(q);
  d["hand"] = HandJson(hand);
  Json contacts = Json::array();
  for (const ViewerContact& c : scene.contacts) {
    Json path = Json::array();
    for (const Eigen::Vector3d& p : c.path_W_m) AppendPoint(path, p, "approach path");
    contacts.push_back({{"finger", c.finger},
                        {"p", Point(c.p_W_m, "contact")},
                        {"n", Unit(c.n_W, "contact normal")},
                        {"path", std::move(path)}});
  }
  d["contacts"] = std::move(contacts);
  Json springs = Json::array();
  int num_thumb_springs = 0;
  for (const ViewerSpring& s : scene.springs) {
    if (s.finger_a < 0 || s.finger_a >= hand.num_fingers() || s.finger_b < 0 ||
        s.finger_b >= hand.num_fingers()) {
      throw std::invalid_argument("viewer: a spring names a finger the hand does not have");
    }
    if (!s.collision) ++num_thumb_springs;
    springs.push_back({{"a", s.finger_a},
                       {"b", s.finger_b},
                       {"col", s.collision},
                       {"l0", s.rest_length_m},
                       {"k", s.stiffness_N_per_m},
                       {"d", s.damping_N_s_per_m}});
  }
  d["springs"] = std::move(springs);
  Json tr = Json::array();
  for (const ViewerTrack& track : tracks) tr.push_back(TrackJson(hand, track, num_thumb_springs));
  d["tracks"] = std::move(tr);
  if (!sets.sets.empty()) {
    d["sets"] = SetsJson(hand, sets, num_thumb_springs);
    d["initialSet"] = sets.initial;
    d["trackSteps"] = {{"t", analysis::kTrackTimeStep_s},
                       {"p", analysis::kTrackPositionStep_m},
                       {"a", analysis::kTrackAngleStep},
                       {"f", analysis::kTrackForceStep_N}};
  }
  std::string text = d.dump();
  // Inside <script>: "</" would end the element; "<\/" is the same JSON string.
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

std::string MakeViewerPage(const model::Hand& hand, const ViewerScene& scene,
                           const std::vector<ViewerTrack>& tracks,
                           const std::filesystem::path& three_dir, const ViewerSets& sets) {
  const std::string three = ReadScript(three_dir / "build" / "three.min.js");
  const std::string orbit =
      ReadScript(three_dir / "examples" / "js" / "controls" / "OrbitControls.js");
  const std::string data = MakeViewerData(hand, scene, tracks, sets);
  const bool has_tracks = !tracks.empty() || !sets.sets.empty();
  std::string page;
  page.reserve(three.size() + orbit.size() + data.size() + 20000);
  page += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>\n<title>";
  page += internal::EscapeXml(scene.title);
  page += "</title>\n<style>\n";
  page += internal::kViewerCss;
  page += "</style></head><body>\n";
  page += Legend(hand, scene, has_tracks, !sets.sets.empty());
  if (has_tracks) {
    page +=
        "<div id=\"controls\"><button id=\"play\">play</button> "
        "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"1000\" value=\"0\"/> "
        "<span id=\"time\"></span> speed <select id=\"speed\">"
        "<option value=\"0.1\">0.1\u00d7</option><option value=\"0.25\">0.25\u00d7</option>"
        "<option value=\"0.5\">0.5\u00d7</option><option value=\"1\" selected=\"selected\">"
        "1\u00d7</option><option value=\"2\">2\u00d7</option></select> view <select "
        "id=\"which\"></select></div>\n<div id=\"labels\"></div>\n";
  }
  page += "<pre id=\"viewer-state\" hidden=\"hidden\"></pre>\n";
  page += "<script>\n" + three + "\n</script>\n<script>\n" + orbit + "\n</script>\n";
  page += "<script id=\"viewer-data\" type=\"application/json\">" + data + "</script>\n";
  page += "<script>\n";
  page += internal::kViewerScript;
  page += "</script>\n</body></html>\n";
  return page;
}

}  // namespace vsg::reports
