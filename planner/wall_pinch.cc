#include "planner/wall_pinch.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planner/hold.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

void Require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("WallPinchQuery: ") + field + " = " +
                                std::to_string(value) + " must be " + rule);
  }
}

void Validate(const WallPinchQuery& q) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(q.max_thickness_m), "max_thickness_m", q.max_thickness_m, "finite and > 0");
  Require(positive(q.max_normal_force_N), "max_normal_force_N", q.max_normal_force_N,
          "finite and > 0");
  Require(positive(q.friction), "friction", q.friction, "finite and > 0");
  Require(positive(q.weight_N), "weight_N", q.weight_N, "finite and > 0");
  Require(q.azimuth_steps >= 1, "azimuth_steps", q.azimuth_steps, ">= 1");
  Require(positive(q.height_step_m), "height_step_m", q.height_step_m, "finite and > 0");
}

}  // namespace

WallPinchBound BoundWallPinchHold(const ObjectGeometry& geometry, const WallPinchQuery& query) {
  Validate(query);
  WallPinchBound out;
  const Vector3d c = geometry.principal_axes().p_OCm_m;
  const double z0 = geometry.min_corner_m().z(), z1 = geometry.max_corner_m().z();
  const double reach = (geometry.max_corner_m() - geometry.min_corner_m()).norm() + 0.01;
  // A step off a hit point along the ray, so the next cast starts past its triangle [m].
  constexpr double kPast_m = 1e-7;
  int heights = 0;
  for (int k = 0;; ++k) {
    const double h = (k + 1) * query.height_step_m;
    if (z0 + h >= z1) break;
    const Vector3d o(c.x(), c.y(), z0 + h);
    ++heights;
    // The axis point must lie in the open (a vessel's inside), not in the material.
    if (geometry.FindClosestPoint(o).signed_distance_m <= 0.0) continue;
    for (int a = 0; a < query.azimuth_steps; ++a) {
      const double phi = 2 * std::numbers::pi * a / query.azimuth_steps;
      const Vector3d u(std::cos(phi), std::sin(phi), 0.0);
      const std::optional<RayHit> in = geometry.CastRay(o, u, reach);
      if (!in || !in->entering) continue;
      const std::optional<RayHit> leave =
          geometry.CastRay(in->p_O_m + kPast_m * u, u, query.max_thickness_m);
      if (!leave || leave->entering) continue;
      // Out for good: a wall, not the near side of a thicker part.
      if (geometry.CastRay(leave->p_O_m + kPast_m * u, u, reach)) continue;
      // The pinch across the wall there: along the inward normal of the face the ray entered
      // (the line the thumb–finger spring runs along when it lies in both friction cones; a
      // slanted wall's horizontal crossing is longer than the wall is thick).
      const Vector3d v = -in->normal_O;
      const std::optional<RayHit> back =
          geometry.CastRay(in->p_O_m + kPast_m * v, v, query.max_thickness_m);
      if (!back || back->entering) continue;
      const double w = (back->p_O_m - in->p_O_m).norm();
      if (!(w > 0.0)) continue;
      HoldQuery hq;
      hq.points_m = {in->p_O_m, back->p_O_m};
      hq.normals_in = {-in->normal_O, -back->normal_O};
      hq.max_normal_N = {query.max_normal_force_N, query.max_normal_force_N};
      hq.center_of_mass_m = c;
      hq.weight_N = query.weight_N;
      hq.friction = query.friction;
      const double s = CalcHoldFactor(hq).factor;
      const Vector3d mid = 0.5 * (in->p_O_m + back->p_O_m);
      const double d = std::hypot(mid.x() - c.x(), mid.y() - c.y());
      ++out.crossings;
      out.min_thickness_m = std::min(out.min_thickness_m, w);
      out.max_thickness_m = std::max(out.max_thickness_m, w);
      out.min_com_distance_m = std::min(out.min_com_distance_m, d);
      out.max_com_distance_m = std::max(out.max_com_distance_m, d);
      if (out.crossings == 1 || s > out.hold_factor) {
        out.hold_factor = s;
        out.thickness_m = w;
        out.com_distance_m = d;
        out.height_m = h;
      }
    }
  }
  if (heights > 0) {
    out.coverage = out.crossings / (static_cast<double>(heights) * query.azimuth_steps);
  }
  return out;
}

bool IsVessel(const WallPinchBound& bound) { return bound.crossings > 0 && bound.coverage >= 0.5; }

std::string DescribeWallPinchRefusal(const WallPinchBound& bound, const WallPinchQuery& query) {
  if (!IsVessel(bound) || bound.hold_factor >= 1.0) return "";
  auto mm = [](double m) {
    std::ostringstream o;
    o.precision(m < 0.01 ? 2 : 3);
    o << m * 1e3;
    return o.str();
  };
  std::ostringstream o;
  o.precision(3);
  o << "no precision grasp of its wall holds it: the thumb-finger springs press only the finger "
       "opposite the thumb across a wall "
    << mm(bound.min_thickness_m) << "-" << mm(bound.max_thickness_m)
    << " mm thick (a finger beside it is pulled along the wall, out of its friction cone), and "
       "two point contacts there, "
    << mm(bound.min_com_distance_m) << "-" << mm(bound.max_com_distance_m)
    << " mm from the centre of mass, hold at most " << bound.hold_factor
    << " x the weight with its moment (" << bound.crossings << " crossings; the best "
    << mm(bound.thickness_m) << " mm thick, " << mm(bound.com_distance_m) << " mm out, "
    << mm(bound.height_m) << " mm up) at " << query.max_normal_force_N << " N per fingertip, mu "
    << query.friction;
  if (bound.hold_factor > 0.0) {
    o << ": " << query.max_normal_force_N / bound.hold_factor
      << " N per fingertip would hold the weight";
  } else {
    o << ": no fingertip force holds it there";
  }
  return o.str();
}

}  // namespace vsg::planner
