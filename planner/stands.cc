#include "planner/stands.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

// U(n): the centre of mass's height above a plane with outward normal n (file comment).
double ComHeight(const std::vector<Vector3d>& vertices, const Vector3d& com, const Vector3d& n) {
  double h = -std::numeric_limits<double>::infinity();
  for (const Vector3d& v : vertices) h = std::max(h, n.dot(v));
  return h - n.dot(com);
}

}  // namespace

Vector3d DescendToRest(const std::vector<Vector3d>& vertices, const Vector3d& com_O,
                       const Vector3d& down_O, Vector3d* first_step_O) {
  if (vertices.empty()) throw std::invalid_argument("DescendToRest: no vertices");
  if (!com_O.allFinite() || !down_O.allFinite() || !(down_O.norm() > 0.0)) {
    throw std::invalid_argument("DescendToRest: com or down not finite, or down zero");
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  Vector3d n = down_O.normalized();
  double u = ComHeight(vertices, com_O, n);
  double step = 2.0 * kDeg;
  bool first_move = true;
  if (first_step_O) *first_step_O = Vector3d::Zero();
  // At most 90 deg / 0.05 deg moves at the smallest step: the descent from upright cannot need
  // more to reach any pose; the bound only keeps a degenerate input finite.
  for (int iteration = 0; iteration < 4000 && step >= 0.05 * kDeg; ++iteration) {
    // Tangent axes at n, from the coordinate axis least aligned with it.
    const Vector3d axis = std::abs(n.x()) < 0.7 ? Vector3d::UnitX() : Vector3d::UnitY();
    const Vector3d t1 = n.cross(axis).normalized();
    const Vector3d t2 = n.cross(t1);
    double best_u = u;
    Vector3d best_n = n;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        if (i == 0 && j == 0) continue;
        const Vector3d m = (n + step * (i * t1 + j * t2)).normalized();
        const double um = ComHeight(vertices, com_O, m);
        if (um < best_u - 1e-12) {
          best_u = um;
          best_n = m;
        }
      }
    }
    if (best_n == n) {
      step *= 0.5;
      continue;
    }
    if (first_move && first_step_O) *first_step_O = best_n - n;
    first_move = false;
    n = best_n;
    u = best_u;
  }
  return n;
}

double CalcComHeight(const std::vector<Vector3d>& vertices, const Vector3d& com_O,
                     const Vector3d& down_O) {
  return ComHeight(vertices, com_O, down_O.normalized());
}

StandCheck CheckStandsUpright(const std::vector<Vector3d>& vertices, const Vector3d& com_O,
                              double max_drop_m) {
  if (vertices.empty()) throw std::invalid_argument("CheckStandsUpright: no vertices");
  if (!com_O.allFinite()) throw std::invalid_argument("CheckStandsUpright: com not finite");
  for (const Vector3d& v : vertices) {
    if (!v.allFinite()) throw std::invalid_argument("CheckStandsUpright: a vertex is not finite");
  }
  if (!(max_drop_m > 0.0)) {
    throw std::invalid_argument("CheckStandsUpright: max_drop_m must be > 0");
  }
  const Vector3d down(0.0, 0.0, -1.0);
  StandCheck out;
  out.upright_com_height_m = ComHeight(vertices, com_O, down);
  Vector3d first_step = Vector3d::Zero();
  const Vector3d n = DescendToRest(vertices, com_O, down, &first_step);
  if (first_step != Vector3d::Zero()) {
    out.fall_direction_O = Vector3d(first_step.x(), first_step.y(), 0.0).normalized();
  }
  const double u = ComHeight(vertices, com_O, n);
  out.rest_com_height_m = u;
  out.rest_down_O = n;
  out.com_drop_m = std::max(0.0, out.upright_com_height_m - u);
  out.rest_tilt_rad = std::acos(std::clamp(n.dot(down), -1.0, 1.0));
  out.stands = out.com_drop_m <= max_drop_m;
  return out;
}

}  // namespace vsg::planner
