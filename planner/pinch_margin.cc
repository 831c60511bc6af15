#include "planner/pinch_margin.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "planner/contact_support.h"

namespace vsg::planner {

PinchMargin CheckPinchMargin(const ObjectGeometry& geometry, const Eigen::Isometry3d& X_OW,
                             const PinchMarginQuery& q) {
  const auto bad = [](const char* what) {
    return std::invalid_argument(std::string("CheckPinchMargin: ") + what);
  };
  for (int i = 0; i < 2; ++i) {
    if (!q.centre_W[i].allFinite() || !q.contact_W[i].allFinite() ||
        !q.normal_out_W[i].allFinite()) {
      throw bad("a non-finite centre, contact or normal");
    }
    if (std::abs(q.normal_out_W[i].norm() - 1.0) > 1e-6) throw bad("a normal that is not unit");
    if (!((q.centre_W[i] - q.contact_W[i]).norm() > 0.0)) throw bad("a contact at its centre");
  }
  if (!std::isfinite(q.sag_m) || q.sag_m < 0.0) throw bad("sag_m must be finite and >= 0");
  if (!(q.max_angle_rad > 0.0 && q.max_angle_rad < std::numbers::pi / 2)) {
    throw bad("max_angle_rad must lie in (0, pi/2)");
  }
  const Eigen::Vector3d line = q.centre_W[1] - q.centre_W[0];
  if (!(line.norm() > 0.0)) throw bad("coincident centres");
  const Eigen::Vector3d u = line.normalized();  // the thumb pushes along +u, the finger along -u
  PinchMargin out;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d push = i == 0 ? u : Eigen::Vector3d(-u);
    const double r = (q.centre_W[i] - q.contact_W[i]).norm();
    const auto angle = [&](const Eigen::Vector3d& n_out) {
      return std::acos(std::clamp(-push.dot(n_out), -1.0, 1.0));
    };
    // Only the normal after the sag is wanted: no tilt limit here.
    const FaceSupport fs = CheckFaceSupport(geometry, X_OW, q.contact_W[i], q.normal_out_W[i], r,
                                            q.sag_m, std::numbers::pi);
    out.contact_angle_rad[i] = angle(q.normal_out_W[i]);
    out.sagged_angle_rad[i] = angle(fs.normal_W);
    out.angle_rad[i] = std::max(out.contact_angle_rad[i], out.sagged_angle_rad[i]);
    if (out.angle_rad[i] > q.max_angle_rad) out.holds = false;
  }
  return out;
}

}  // namespace vsg::planner
