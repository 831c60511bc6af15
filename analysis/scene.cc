#include "analysis/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/polygon2d.h"

namespace vsg::analysis {
namespace internal {
namespace {

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " + JsonNumber(v.z()) + "]";
}

}  // namespace
}  // namespace internal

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
  const auto hull = model::ConvexHull2d(std::move(projected));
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
