#pragma once
// Helpers of the viewer tests: the data JSON of a viewer page, the page rendered in headless
// Chromium (software WebGL, network disabled) as a screenshot and as the state the page reports,
// the camera projection of a world point to a pixel, and colour counts in a pixel window.

#include <Eigen/Core>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <numbers>
#include <stdexcept>
#include <string>

#include "reports/viewer.h"
#include "tests/reports/chromium.h"
#include "tests/reports/report_test_util.h"

namespace vsg::reports::test {

/// The JSON of `<script id="viewer-data">` in a viewer page.
inline nlohmann::json ViewerData(const std::string& page) {
  const std::string open = "<script id=\"viewer-data\" type=\"application/json\">";
  const std::size_t a = page.find(open);
  if (a == std::string::npos) throw std::runtime_error("no viewer-data element");
  const std::size_t b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

inline constexpr int kShotWidth = 1200;
inline constexpr int kShotHeight = 800;

/// What one rendering gave.
struct Rendered {
  Image image;
  nlohmann::json state;  ///< the page's <pre id="viewer-state">
  std::string netlog;    ///< chromium's net log (JSON) of the DOM run
  std::string dom;       ///< the DOM dump
  std::string errors;
};

/// URLs the page itself asked for (the net log's requests with a page initiator; Chromium's own
/// background requests carry the initiator "not an origin"), other than file:, data: and blob:.
inline std::vector<std::string> PageRequests(const std::string& netlog) {
  std::vector<std::string> out;
  const nlohmann::json log = nlohmann::json::parse(netlog);
  for (const auto& e : log.at("events")) {
    if (!e.contains("params")) continue;
    const auto& p = e["params"];
    if (!p.contains("url") || !p.contains("initiator")) continue;
    const std::string url = p["url"].get<std::string>();
    const std::string initiator =
        p["initiator"].is_string() ? p["initiator"].get<std::string>() : "";
    if (initiator == "not an origin") continue;
    if (url.rfind("file:", 0) == 0 || url.rfind("data:", 0) == 0 || url.rfind("blob:", 0) == 0) {
      continue;
    }
    out.push_back(url);
  }
  return out;
}

/// Renders `page` (a file) at `fragment` ("" or "#t=end" …): a screenshot and a DOM dump with
/// the network pointed at a closed loopback port. Throws with chromium's stderr on failure.
inline Rendered Render(const std::string& chromium, const std::filesystem::path& page,
                       const std::string& fragment, const std::filesystem::path& work,
                       int width = kShotWidth, int height = kShotHeight) {
  std::filesystem::create_directories(work);
  const std::string net = "--proxy-server=127.0.0.1:9 --disable-background-networking";
  const std::string flags = std::string(kChromiumSoftwareGl) + " " + net;
  const std::string url = "file://" + page.string() + fragment;
  const std::string window = std::to_string(width) + "," + std::to_string(height);
  Rendered r;
  const auto png = work / "shot.png";
  int rc = RunChromium(chromium, flags, work / "profile-shot", "--screenshot=" + png.string(), url,
                       work / "shot.out", work / "shot.err", window);
  if (rc != 0 || !std::filesystem::exists(png)) {
    throw std::runtime_error("chromium --screenshot failed:\n" + ReadText(work / "shot.err"));
  }
  r.image = DecodePng(ReadText(png));
  const auto netlog = work / "net.json";
  rc = RunChromium(chromium, flags + " --log-net-log='" + netlog.string() + "'",
                   work / "profile-dom", "--dump-dom", url, work / "dom.html", work / "dom.err",
                   window);
  if (rc != 0)
    throw std::runtime_error("chromium --dump-dom failed:\n" + ReadText(work / "dom.err"));
  const std::string dom = ReadText(work / "dom.html");
  r.dom = dom;
  const std::string open = "<pre id=\"viewer-state\" hidden=\"hidden\">";
  const std::size_t a = dom.find(open);
  if (a == std::string::npos) throw std::runtime_error("no viewer-state in the DOM");
  const std::size_t b = dom.find("</pre>", a);
  std::string text = dom.substr(a + open.size(), b - a - open.size());
  // The DOM dump escapes text: &quot; does not occur in element text, &amp; &lt; &gt; do.
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, from.size(), to);
    }
  }
  r.state = text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
  r.netlog = ReadText(netlog);
  return r;
}

/// The pixel where the page's camera (its data's "camera": eye, target, vertical fov; z up)
/// shows the world point p_W on a canvas of width × height (x right, y down).
inline Eigen::Vector2d Project(const nlohmann::json& camera, const Eigen::Vector3d& p_W,
                               double width, double height) {
  const Eigen::Vector3d eye(camera["eye"][0], camera["eye"][1], camera["eye"][2]);
  const Eigen::Vector3d target(camera["target"][0], camera["target"][1], camera["target"][2]);
  const double fov = camera["fov"].get<double>() * std::numbers::pi / 180.0;
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d r = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = r.cross(f);
  const Eigen::Vector3d d = p_W - eye;
  const double t = std::tan(0.5 * fov);
  const double x = d.dot(r) / (d.dot(f) * t * width / height);
  const double y = d.dot(u) / (d.dot(f) * t);
  return {(x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height};
}

/// Project into the view rectangle `view` ([left, top, width, height] in CSS pixels, the
/// page's state "views"): the pixel of the page's screenshot.
inline Eigen::Vector2d ProjectInView(const nlohmann::json& camera, const Eigen::Vector3d& p_W,
                                     const nlohmann::json& view) {
  const double left = view[0].get<double>(), top = view[1].get<double>();
  return Eigen::Vector2d(left, top) +
         Project(camera, p_W, view[2].get<double>(), view[3].get<double>());
}

inline bool IsObjectColour(const std::array<std::uint8_t, 3>& p) {
  return p[0] > p[1] + 30 && p[1] > p[2] + 30;  // #f0a030 under any light
}
inline bool IsHandColour(const std::array<std::uint8_t, 3>& p) {
  return p[2] > p[0] + 40 && p[2] > p[1] + 20;  // #3b6fb6 under any light
}

/// Share of pixels in the square window of half size `half` around `at` that satisfy `pred`.
template <class Pred>
double Share(const Image& img, const Eigen::Vector2d& at, int half, Pred pred) {
  int n = 0, hit = 0;
  for (int y = static_cast<int>(at.y()) - half; y <= static_cast<int>(at.y()) + half; ++y) {
    for (int x = static_cast<int>(at.x()) - half; x <= static_cast<int>(at.x()) + half; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      ++n;
      hit += pred(img.rgb[static_cast<std::size_t>(y) * img.width + x]) ? 1 : 0;
    }
  }
  return n ? static_cast<double>(hit) / n : 0.0;
}

}  // namespace vsg::reports::test
