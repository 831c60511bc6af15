#include "analysis/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vsg::analysis {
namespace internal {
namespace {

using Point2 = std::array<double, 2>;

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " + JsonNumber(v.z()) + "]";
}

}  // namespace
}  // namespace internal

std::vector<std::array<double, 2>> ConvexHull2d(std::vector<std::array<double, 2>> points) {
  using internal::Cross;
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<std::array<double, 2>> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {  // upper hull
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("JSON: the number " + std::to_string(value) +
                                " is not finite and has no JSON form");
  }
  if (value == 0.0) return "0";  // also for -0
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"') {
      out += "\\\"";
    } else if (ch == '\\') {
      out += "\\\\";
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string GridJson(const GridSpec& grid) {
  grid.Validate();
  std::string yaw;
  for (std::size_t i = 0; i < grid.yaw_rad.size(); ++i) {
    if (i > 0) yaw += ", ";
    yaw += JsonNumber(grid.yaw_rad[i]);
  }
  return "{\"range_x_m\": " + JsonNumber(grid.range_x_m) +
         ", \"range_y_m\": " + JsonNumber(grid.range_y_m) +
         ", \"step_m\": " + JsonNumber(grid.step_m) + ", \"yaw_rad\": [" + yaw +
         "], \"trials_per_cell\": " + std::to_string(grid.trials_per_cell) +
         ", \"base_seed\": " + std::to_string(grid.base_seed) +
         ", \"refine_levels\": " + std::to_string(grid.refine_levels) + "}";
}

std::string MakeSceneJson(const model::GraspPlan& plan, const model::Object& object,
                          const GridSpec& grid) {
  const std::string grid_json = GridJson(grid);
  if (object.mesh.vertices.empty()) {
    throw std::invalid_argument("scene: object '" + object.name + "' has no mesh vertices");
  }
  const Eigen::Isometry3d X_WO = plan.arm.X_WH_grasp * plan.X_HO;
  const Eigen::Vector3d p_WO = X_WO.translation();
  std::vector<std::array<double, 2>> projected;
  projected.reserve(object.mesh.vertices.size());
  for (const Eigen::Vector3d& v_O : object.mesh.vertices) {
    const Eigen::Vector3d d = X_WO * v_O - p_WO;
    projected.push_back({d.x(), d.y()});
  }
  const auto hull = ConvexHull2d(std::move(projected));
  std::string out = "{\"hand\": " + JsonString(plan.hand.name) +
                    ", \"object\": " + JsonString(plan.object.name) +
                    ", \"controllers\": [\"adaptive\", \"non_adaptive\"], "
                    "\"object_footprint_m\": [";
  for (std::size_t i = 0; i < hull.size(); ++i) {
    if (i > 0) out += ", ";
    out += "[" + JsonNumber(hull[i][0]) + ", " + JsonNumber(hull[i][1]) + "]";
  }
  out += "], \"fingertips\": [";
  const Eigen::Isometry3d& X_WH = plan.arm.X_WH_grasp;
  for (std::size_t i = 0; i < plan.fingers.size(); ++i) {
    const model::PlannedFinger& f = plan.fingers[i];
    const Eigen::Vector3d contact = X_WH * f.contact_point_H_m - p_WO;
    Eigen::Vector3d approach = Eigen::Vector3d::Zero();
    if (f.approach_path.size() >= 2) {
      approach = X_WH.linear() * (f.approach_path.back().p_H_m - f.approach_path.front().p_H_m);
    }
    if (approach.norm() < 1e-9) approach = X_WH.linear() * f.contact_normal_H;
    approach.normalize();
    if (i > 0) out += ", ";
    out += "{\"finger\": " + JsonString(f.name) + ", \"contact_m\": " + internal::Vec(contact) +
           ", \"approach_m\": " + internal::Vec(approach) + "}";
  }
  out += "], \"grid\": " + grid_json + "}";
  return out;
}

}  // namespace vsg::analysis
