#include "planner/rest_pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/polygon2d.h"

namespace vsg::planner {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string Text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Signed distance of p from the convex polygon `hull` (counter-clockwise): > 0 inside, the
// distance to the nearest edge; for fewer than 3 corners minus the distance to them.
double SignedMargin(const std::vector<std::array<double, 2>>& hull, const Eigen::Vector2d& p) {
  auto pt = [&](std::size_t i) { return Eigen::Vector2d(hull[i][0], hull[i][1]); };
  if (hull.empty()) return -std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return -(p - pt(0)).norm();
  if (hull.size() == 2) {
    const Eigen::Vector2d a = pt(0), d = pt(1) - pt(0);
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return -(p - (a + t * d)).norm();
  }
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = pt(i), b = pt((i + 1) % hull.size());
    const Eigen::Vector2d e = b - a, w = p - a;
    margin = std::min(margin, (e.x() * w.y() - e.y() * w.x()) / e.norm());
  }
  return margin;
}

}  // namespace

void RestPoseConfig::Validate() const {
  auto bad = [](const char* field, double v, const char* rule) {
    throw std::invalid_argument(std::string("RestPoseConfig: ") + field + " = " + Text(v) +
                                " must be " + rule);
  };
  if (!(max_drop_m > 0.0) || !std::isfinite(max_drop_m)) bad("max_drop_m", max_drop_m, "> 0");
  if (!(support_band_m > 0.0) || !(support_band_m <= 0.01)) {
    bad("support_band_m", support_band_m, "in (0, 0.01] m");
  }
  if (!(min_support_margin_m >= 0.0) || !std::isfinite(min_support_margin_m)) {
    bad("min_support_margin_m", min_support_margin_m, ">= 0 and finite");
  }
  if (!(nudge_rad > 0.0) || !(nudge_rad <= std::numbers::pi / 4)) {
    bad("nudge_rad", nudge_rad, "in (0, pi/4]");
  }
}

RestPose FindRestPose(const std::vector<Vector3d>& vertices, const Vector3d& com_O,
                      const RestPoseConfig& config) {
  config.Validate();
  RestPose out;
  out.upright = CheckStandsUpright(vertices, com_O, config.max_drop_m);
  out.com_height_m = out.upright.upright_com_height_m;
  if (out.upright.stands) return out;
  out.stands_upright = false;
  Vector3d n = out.upright.rest_down_O.normalized();
  double u = CalcComHeight(vertices, com_O, n);
  for (int round = 0; round < 10; ++round) {
    const Vector3d axis = std::abs(n.x()) < 0.7 ? Vector3d::UnitX() : Vector3d::UnitY();
    const Vector3d t1 = n.cross(axis).normalized();
    const Vector3d t2 = n.cross(t1);
    Vector3d best_n = n;
    double best_u = u;
    for (int k = 0; k < 8; ++k) {
      const double az = k * std::numbers::pi / 4;
      const Vector3d start = std::cos(config.nudge_rad) * n +
                             std::sin(config.nudge_rad) * (std::cos(az) * t1 + std::sin(az) * t2);
      const Vector3d m = DescendToRest(vertices, com_O, start);
      const double um = CalcComHeight(vertices, com_O, m);
      if (um < best_u - 1e-4) {
        best_u = um;
        best_n = m;
      }
    }
    if (best_u == u) break;
    n = best_n;
    u = best_u;
    ++out.deepened;
  }
  out.down_O = n;
  out.R_RO = Eigen::Quaterniond::FromTwoVectors(out.down_O, Vector3d(0.0, 0.0, -1.0))
                 .normalized()
                 .toRotationMatrix();
  out.tilt_rad = Eigen::AngleAxisd(out.R_RO).angle();
  out.com_height_m = u;
  out.com_drop_m = std::max(0.0, out.upright.upright_com_height_m - u);

  std::vector<Vector3d> rotated;
  rotated.reserve(vertices.size());
  double z_min = std::numeric_limits<double>::infinity();
  for (const Vector3d& v : vertices) {
    rotated.push_back(out.R_RO * v);
    z_min = std::min(z_min, rotated.back().z());
  }
  const Vector3d com_R = out.R_RO * com_O;
  out.at_rest = CheckStandsUpright(rotated, com_R, config.max_drop_m);
  std::vector<std::array<double, 2>> support;
  for (const Vector3d& v : rotated) {
    if (v.z() <= z_min + config.support_band_m) support.push_back({v.x(), v.y()});
  }
  out.support_vertices = static_cast<int>(support.size());
  const std::vector<std::array<double, 2>> hull = model::ConvexHull2d(std::move(support));
  out.support_corners = static_cast<int>(hull.size());
  out.support_margin_m = SignedMargin(hull, com_R.head<2>());

  if (!out.at_rest.stands) {
    out.verified = false;
    out.why_not = "turned onto its rest it still tips: its centre of mass falls a further " +
                  Text(1e3 * out.at_rest.com_drop_m) + " mm (more than " +
                  Text(1e3 * config.max_drop_m) + " mm)";
  } else if (out.support_margin_m < config.min_support_margin_m) {
    out.verified = false;
    out.why_not = "at its rest the centre of mass projects " + Text(1e3 * out.support_margin_m) +
                  " mm inside the support polygon (" + std::to_string(out.support_corners) +
                  " corners of the " + std::to_string(out.support_vertices) + " vertices within " +
                  Text(1e3 * config.support_band_m) + " mm of the table), less than the " +
                  Text(1e3 * config.min_support_margin_m) + " mm required";
  }
  return out;
}

model::Object RotateObject(const model::Object& object, const Matrix3d& R_RO) {
  if (!R_RO.allFinite() || !(R_RO.transpose() * R_RO).isIdentity(1e-9) ||
      std::abs(R_RO.determinant() - 1.0) > 1e-9) {
    throw std::invalid_argument("RotateObject: R_RO is not a rotation");
  }
  model::Object out = object;
  if (R_RO.isIdentity(0.0)) return out;
  for (Vector3d& v : out.mesh.vertices) v = R_RO * v;
  out.mass.p_OCm_m = R_RO * object.mass.p_OCm_m;
  out.mass.I_Cm_kg_m2 = R_RO * object.mass.I_Cm_kg_m2 * R_RO.transpose();
  out.primitive.reset();
  return out;
}

std::string DescribeRestPose(const RestPose& rest) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "does not stand upright; planned in its rest pose, tilted %.0f deg, centre of "
                "mass %.1f mm lower (%d vertices on the table, the centre of mass %.1f mm inside "
                "their hull)",
                rest.tilt_rad * 180.0 / std::numbers::pi, 1e3 * rest.com_drop_m,
                rest.support_vertices, 1e3 * rest.support_margin_m);
  return buf;
}

void ComposeRestPose(const RestPose& rest, PlanResult* result) {
  Eigen::Isometry3d X_RO = Eigen::Isometry3d::Identity();
  X_RO.linear() = rest.R_RO;
  result->X_WO = result->X_WO * X_RO;
  const std::string what = DescribeRestPose(rest);
  result->message = what + ": " + result->message;
  if (result->plan) {
    result->plan->X_HO = result->plan->X_HO * X_RO;
    result->plan->rationale = "The object " + what + ". " + result->plan->rationale;
    model::ValidateGraspPlan(*result->plan, "planner");
  }
}

}  // namespace vsg::planner
