// MakePlanScene (reports/viewer.h): a plan, its hand and its object mesh → the viewer's scene.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/kinematics.h"
#include "reports/viewer.h"

namespace vsg::reports {

ViewerScene MakePlanScene(const model::Hand& hand, const model::TriangleMesh& object_mesh,
                          const model::GraspPlan& plan, double lift_m) {
  ViewerScene scene;
  scene.object_mesh = object_mesh;
  scene.X_WH = plan.arm.X_WH_grasp;
  scene.X_WO = plan.arm.X_WH_grasp * plan.X_HO;
  const int n = hand.num_coordinates();
  scene.q = model::HandVector::Zero(n);
  for (int k = 0; k < n; ++k) {
    scene.q[k] = std::clamp(0.0, hand.lower_limits()[k], hand.upper_limits()[k]);
  }
  for (const auto& [name, value] : plan.preshape) {
    const std::optional<int> k = hand.FindCoordinate(name);
    if (!k) {
      throw std::invalid_argument("plan: preshape: '" + name +
                                  "' is not an actuated joint of hand '" + hand.name() + "'");
    }
    scene.q[*k] = value;
  }
  auto finger_index = [&](const std::string& name) {
    const std::optional<int> f = hand.FindFinger(name);
    if (!f) {
      throw std::invalid_argument("plan: finger '" + name + "' is not a finger of hand '" +
                                  hand.name() + "'");
    }
    return *f;
  };
  const Eigen::Isometry3d& X_WH = scene.X_WH;
  for (const model::PlannedFinger& f : plan.fingers) {
    (void)finger_index(f.name);
    ViewerContact c;
    c.finger = f.name;
    c.p_W_m = X_WH * f.contact_point_H_m;
    c.n_W = X_WH.linear() * f.contact_normal_H;
    for (const model::PathPoint& p : f.approach_path) c.path_W_m.push_back(X_WH * p.p_H_m);
    scene.contacts.push_back(std::move(c));
  }
  const int thumb = plan.fingers.empty() ? -1 : finger_index(plan.fingers.front().name);
  for (const model::ThumbSpring& s : plan.thumb_springs) {
    scene.springs.push_back(ViewerSpring{thumb, finger_index(s.finger), false, s.rest_length_m,
                                         s.stiffness_N_per_m, s.damping_N_s_per_m});
  }
  for (const model::CollisionSpring& s : plan.collision_springs) {
    scene.springs.push_back(ViewerSpring{finger_index(s.finger_a), finger_index(s.finger_b), true,
                                         s.safe_distance_m, s.stiffness_N_per_m,
                                         s.damping_N_s_per_m});
  }

  // The camera: aimed at the object's bounding-box centre (raised by half the lift), from the
  // front right and above, far enough that a sphere around the object and the preshaped hand
  // (and the lift) fits the vertical field of view.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3d& v : object_mesh.vertices) {
    const Eigen::Vector3d p = scene.X_WO * v;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (object_mesh.vertices.empty()) lo = hi = scene.X_WO.translation();
  const Eigen::Vector3d target = 0.5 * (lo + hi) + Eigen::Vector3d(0, 0, 0.5 * lift_m);
  double radius_m = 0.5 * (hi - lo).norm() + 0.5 * lift_m;
  model::HandKinematics kin(hand);
  kin.Update(scene.q);
  for (std::size_t l = 0; l < hand.links().size(); ++l) {
    const Eigen::Vector3d p = X_WH * kin.X_HL(static_cast<int>(l)).translation();
    radius_m = std::max(radius_m, (p - target).norm() + 0.5 * lift_m);
  }
  radius_m += 0.02;  // the link shapes around their frames
  ViewerCamera& cam = scene.camera;
  cam.fov_deg = 40.0;
  cam.target_W_m = target;
  const double distance_m = radius_m / std::sin(0.5 * cam.fov_deg * std::numbers::pi / 180.0);
  cam.eye_W_m = target + distance_m * Eigen::Vector3d(0.55, -0.75, 0.45).normalized();
  return scene;
}

}  // namespace vsg::reports
