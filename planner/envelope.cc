#include "planner/envelope.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/polygon2d.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// Twice the signed area of o, a, b: > 0 when o -> a -> b turns left.
double Cross(const Vector2d& o, const Vector2d& a, const Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Convex hull of points in the plane, counter-clockwise.
std::vector<Vector2d> Hull(const std::vector<Vector2d>& points) {
  std::vector<std::array<double, 2>> p;
  p.reserve(points.size());
  for (const Vector2d& v : points) p.push_back({v.x(), v.y()});
  std::vector<Vector2d> hull;
  for (const auto& q : model::ConvexHull2d(std::move(p))) hull.emplace_back(q[0], q[1]);
  return hull;
}

double SegmentDistance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Distance of p to a convex polygon (counter-clockwise; 0 inside), or to a point or segment.
double PolygonDistance(const Vector2d& p, const std::vector<Vector2d>& hull) {
  if (hull.size() == 1) return (p - hull[0]).norm();
  if (hull.size() == 2) return SegmentDistance(p, hull[0], hull[1]);
  bool inside = true;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2d& a = hull[i];
    const Vector2d& b = hull[(i + 1) % hull.size()];
    inside = inside && Cross(a, b, p) >= 0.0;
    d = std::min(d, SegmentDistance(p, a, b));
  }
  return inside ? 0.0 : d;
}

}  // namespace

std::vector<EnvelopeCell> CalcGeometricEnvelope(const model::GraspPlan& plan,
                                                const model::Hand& hand,
                                                const ObjectGeometry& geometry,
                                                const Vector3d& centre_of_mass_O_m,
                                                const std::vector<Vector2d>& shifts_W_m) {
  const Isometry3d X_WH = plan.arm.X_WH_grasp;
  const Isometry3d X_WO = X_WH * plan.X_HO;
  // Each fingertip sphere's centre at the preshape (W, palm at the grasp pose) and its radius.
  std::vector<Vector3d> start_W;
  std::vector<double> radius;
  double r_max = 0.0;
  for (const model::PlannedFinger& f : plan.fingers) {
    const std::optional<int> k = hand.FindFinger(f.name);
    if (!k) {
      throw std::invalid_argument("CalcGeometricEnvelope: plan finger '" + f.name +
                                  "' is not a finger of hand '" + hand.name() + "'");
    }
    if (f.approach_path.empty()) {
      throw std::invalid_argument("CalcGeometricEnvelope: finger '" + f.name + "' has no path");
    }
    start_W.push_back(X_WH * f.approach_path.front().p_H_m);
    radius.push_back(hand.fingers()[static_cast<std::size_t>(*k)].sphere_radius_m);
    r_max = std::max(r_max, radius.back());
  }
  std::vector<Vector2d> tips_xy;
  for (const Vector3d& s : start_W) tips_xy.emplace_back(s.x(), s.y());
  const std::vector<Vector2d> hull = Hull(tips_xy);
  const Vector3d com_W = X_WO * centre_of_mass_O_m;
  // The arm approach: the palm back along the approach direction, 1 mm samples.
  const double travel = std::max(0.0, plan.arm.approach_distance_m);
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / 0.001)));
  const Vector3d back = -plan.arm.approach_direction_W.normalized() * travel;

  std::vector<EnvelopeCell> out;
  out.reserve(shifts_W_m.size());
  for (const Vector2d& e : shifts_W_m) {
    if (!e.allFinite()) throw std::invalid_argument("CalcGeometricEnvelope: non-finite shift");
    const Vector3d e3(e.x(), e.y(), 0.0);
    // W -> the shifted object's frame.
    Isometry3d X_OW = X_WO.inverse();
    X_OW.translation() -= X_OW.linear() * e3;
    EnvelopeCell cell;
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < start_W.size(); ++i) {
      for (int j = 0; j <= steps; ++j) {
        const Vector3d p_W = start_W[i] + (static_cast<double>(j) / steps) * back;
        gap = std::min(gap, geometry.FindClosestPoint(X_OW * p_W).signed_distance_m - radius[i]);
      }
    }
    cell.approach_gap_m = gap;
    cell.approach_clear = gap > 0.0;
    const Vector2d com_xy(com_W.x() + e.x(), com_W.y() + e.y());
    cell.enclosed = PolygonDistance(com_xy, hull) <= r_max;
    out.push_back(cell);
  }
  return out;
}

}  // namespace vsg::planner
