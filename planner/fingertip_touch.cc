#include "planner/fingertip_touch.h"

#include <cmath>
#include <stdexcept>

namespace vsg::planner {

using Eigen::Vector3d;

std::optional<FingertipTouch> TouchFingertip(const ObjectGeometry& geometry,
                                             const Vector3d& from_O_m,
                                             const Vector3d& direction_O, double radius_m,
                                             double max_travel_m) {
  if (!from_O_m.allFinite()) {
    throw std::invalid_argument("TouchFingertip: the start is not finite");
  }
  if (!direction_O.allFinite() || std::abs(direction_O.norm() - 1.0) > 1e-9) {
    throw std::invalid_argument("TouchFingertip: the direction must be a unit vector");
  }
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("TouchFingertip: radius_m must be finite and > 0");
  }
  if (!(max_travel_m >= 0.0) || !std::isfinite(max_travel_m)) {
    throw std::invalid_argument("TouchFingertip: max_travel_m must be finite and >= 0");
  }
  constexpr double kTouch_m = 1e-6;
  double t = 0.0;
  for (int i = 0; i < 96; ++i) {
    const Vector3d c = from_O_m + t * direction_O;
    const ClosestPoint cp = geometry.FindClosestPoint(c);
    if (cp.signed_distance_m < 0.0) return std::nullopt;  // inside the object
    const double gap = cp.distance_m - radius_m;
    if (i == 0 && gap <= kTouch_m) return std::nullopt;  // starts in contact: blocked
    if (gap <= kTouch_m) {
      FingertipTouch out;
      out.centre_O_m = c;
      out.contact_O_m = cp.p_O_m;
      out.normal_out_O = (c - cp.p_O_m) / cp.distance_m;
      out.travel_m = t;
      return out;
    }
    if (t + gap > max_travel_m) return std::nullopt;
    t += gap;
  }
  return std::nullopt;
}

}  // namespace vsg::planner
