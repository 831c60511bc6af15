#include "planner/thin_parts.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

std::string Field(const char* name, double value, const char* rule) {
  return std::string("CentrePinchQuery: ") + name + " = " + std::to_string(value) + " must be " +
         rule;
}

void Validate(const CentrePinchQuery& q) {
  if (!(q.sphere_radius_m > 0.0) || !std::isfinite(q.sphere_radius_m)) {
    throw std::invalid_argument(Field("sphere_radius_m", q.sphere_radius_m, "finite and > 0"));
  }
  if (!(q.max_width_m > 0.0) || !std::isfinite(q.max_width_m)) {
    throw std::invalid_argument(Field("max_width_m", q.max_width_m, "finite and > 0"));
  }
  if (!(q.max_cone_angle_rad > 0.0) || !(q.max_cone_angle_rad < std::numbers::pi / 2)) {
    throw std::invalid_argument(Field("max_cone_angle_rad", q.max_cone_angle_rad, "in (0, pi/2)"));
  }
  if (!(q.table_clearance_m >= 0.0) || !std::isfinite(q.table_clearance_m)) {
    throw std::invalid_argument(Field("table_clearance_m", q.table_clearance_m, "finite, >= 0"));
  }
  if (q.yaw_steps < 1) throw std::invalid_argument(Field("yaw_steps", q.yaw_steps, ">= 1"));
  if (!(q.height_step_m > 0.0) || !std::isfinite(q.height_step_m)) {
    throw std::invalid_argument(Field("height_step_m", q.height_step_m, "finite and > 0"));
  }
  if (q.lines_per_yaw < 1) {
    throw std::invalid_argument(Field("lines_per_yaw", q.lines_per_yaw, ">= 1"));
  }
  if (!(q.min_height_gap_m >= 0.0) || !std::isfinite(q.min_height_gap_m)) {
    throw std::invalid_argument(Field("min_height_gap_m", q.min_height_gap_m, "finite, >= 0"));
  }
}

// A sphere resting on the surface.
struct Rest {
  Vector3d centre;
  Vector3d contact;
  Vector3d normal_out;  // unit, contact → centre
};

// The sphere of radius r whose centre moves from `from` along the unit direction d, stopped
// where it first touches the surface (sphere tracing: the unsigned distance is 1-Lipschitz, so
// a step of (distance − r) never passes through the surface). nullopt when it travels
// max_travel_m without touching, or when 64 steps do not reach the surface (a sphere that
// grazes it, whose contact normal would be far outside any friction cone along the line).
std::optional<Rest> CastSphere(const ObjectGeometry& g, const Vector3d& from, const Vector3d& d,
                               double r, double max_travel_m) {
  constexpr double kTouch_m = 1e-6;
  double t = 0.0;
  for (int i = 0; i < 64 && t <= max_travel_m; ++i) {
    const Vector3d c = from + t * d;
    const ClosestPoint cp = g.FindClosestPoint(c);
    if (cp.signed_distance_m < 0.0) return std::nullopt;  // started inside
    const double gap = cp.distance_m - r;
    if (gap <= kTouch_m) {
      if (cp.distance_m <= 0.0) return std::nullopt;
      return Rest{c, cp.p_O_m, (c - cp.p_O_m) / cp.distance_m};
    }
    t += gap;
  }
  return std::nullopt;
}

}  // namespace

bool IsLyingElongated(const ObjectGeometry& geometry) {
  const Vector3d axis = geometry.principal_axes().R_OA.col(0);
  const Vector3d size = geometry.oriented_box().size_m;
  return std::abs(axis.z()) <= std::sin(30.0 * std::numbers::pi / 180.0) &&
         size.x() >= 2.5 * size.y();
}

std::vector<GraspLine> FindCentrePinchLines(const ObjectGeometry& geometry,
                                            const CentrePinchQuery& query) {
  Validate(query);
  const Vector3d c = geometry.principal_axes().p_OCm_m;
  const double table_z = geometry.min_corner_m().z();
  const double top_z = geometry.max_corner_m().z();
  const double r = query.sphere_radius_m;
  const double reach = (geometry.max_corner_m() - geometry.min_corner_m()).norm() + 2 * r + 0.01;
  const double cos_max = std::cos(query.max_cone_angle_rad);
  std::vector<GraspLine> out;
  // The directions across: perpendicular to the long axis (its horizontal part) and the steps
  // either side of it up to one step past the cone angle. The side normals of an elongated
  // object are about perpendicular to its axis, so a line farther off the perpendicular than the
  // cone angle leaves the cone at both ends (and only grows wider).
  const Vector3d axis = geometry.principal_axes().R_OA.col(0);
  const double yaw0 = std::atan2(axis.y(), axis.x()) + 0.5 * std::numbers::pi;
  const double step = std::numbers::pi / query.yaw_steps;
  const int side = std::min(query.yaw_steps / 2,
                            static_cast<int>(std::ceil(query.max_cone_angle_rad / step)) + 1);
  for (int k = -side; k <= side; ++k) {
    if (2 * k == query.yaw_steps) continue;  // the same direction as −side
    const double yaw = yaw0 + step * k;
    const Vector3d u(std::cos(yaw), std::sin(yaw), 0.0);
    int kept = 0;
    double last_h = -1.0;
    // From the first step above the centre of mass at which the sphere clears the table.
    const double h_min = table_z + r + query.table_clearance_m;
    const double k0 = std::max(1.0, std::ceil((h_min - c.z()) / query.height_step_m - 1e-9));
    for (double h = c.z() + k0 * query.height_step_m; h < top_z && kept < query.lines_per_yaw;
         h += query.height_step_m) {
      if (kept > 0 && h < last_h + query.min_height_gap_m) continue;
      const Vector3d p(c.x(), c.y(), h);
      // A cheap bound first: each sphere touches no later than its centre would (the centre
      // line's first hit), so the contacts are at least the line's chord less 2 r apart.
      const std::optional<RayHit> ray_a = geometry.CastRay(p - reach * u, u, 2 * reach);
      const std::optional<RayHit> ray_b = geometry.CastRay(p + reach * u, -u, 2 * reach);
      if (ray_a && ray_b && (ray_b->p_O_m - ray_a->p_O_m).norm() - 2 * r > query.max_width_m) {
        continue;
      }
      // Both spheres closing along the line, one from each side.
      const std::optional<Rest> a = CastSphere(geometry, p - reach * u, u, r, 2 * reach);
      if (!a) continue;
      const std::optional<Rest> b = CastSphere(geometry, p + reach * u, -u, r, 2 * reach);
      if (!b) continue;
      if (a->centre.z() < table_z + r + query.table_clearance_m ||
          b->centre.z() < table_z + r + query.table_clearance_m) {
        continue;
      }
      // The spheres must close on the object from outside, not meet beyond each other.
      if ((b->centre - a->centre).dot(u) <= 0.0) continue;
      const std::optional<GraspLine> line =
          MakeGraspLine(a->contact, a->normal_out, b->contact, b->normal_out, cos_max);
      if (!line || line->width_m > query.max_width_m) continue;
      // The centre of mass must hang below the contacts' line (the turn HoldRule measures).
      const Vector3d mid = 0.5 * (a->contact + b->contact);
      if (mid.z() <= c.z()) continue;
      out.push_back(*line);
      ++kept;
      last_h = h;
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const GraspLine& x, const GraspLine& y) {
    return x.cone_angle_rad < y.cone_angle_rad;
  });
  return out;
}

}  // namespace vsg::planner
