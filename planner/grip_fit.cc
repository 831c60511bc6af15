#include "planner/grip_fit.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/kinematics.h"

namespace vsg::planner {

using Eigen::Vector3d;

GripFit FitThumbSprings(const model::Hand& hand, const SpringRequest& request,
                        const GripFitQuery& query) {
  const std::size_t n = query.fingers.size();
  if (n < 2) throw std::invalid_argument("FitThumbSprings: fingers: fewer than 2");
  if (query.touch_W.size() != n || query.normals_out_W.size() != n) {
    throw std::invalid_argument("FitThumbSprings: touch_W/normals_out_W: one per finger");
  }
  for (int f : query.fingers) {
    if (f < 0 || f >= hand.num_fingers()) {
      throw std::invalid_argument("FitThumbSprings: fingers: index " + std::to_string(f) +
                                  " out of range");
    }
  }
  if (!(query.mass_kg > 0.0) || !(query.friction > 0.0)) {
    throw std::invalid_argument("FitThumbSprings: mass_kg and friction must be positive");
  }
  GripFit out;
  // The grip force as the plan sets it (plan.cc's springs): the count, raised by the hold rule.
  out.grip_force_N =
      CalcGripForce(request, static_cast<int>(n), query.friction, query.mass_kg);
  {
    std::vector<Vector3d> normals_in;
    for (const Vector3d& v : query.normals_out_W) normals_in.push_back(-v);
    try {
      out.grip_force_N =
          std::max(out.grip_force_N, CalcHoldGripForce(request, query.touch_W, normals_in,
                                                       Vector3d::UnitZ(), query.friction,
                                                       query.mass_kg));
    } catch (const std::invalid_argument&) {
      // No hold by the springs' friction at these contacts: the count's force stands (the plan
      // says so in its hold note; the hold rules refuse such contacts before this).
    }
  }
  model::HandKinematics kin(hand);
  kin.Update(query.q_touch);
  const Eigen::Isometry3d X_HW = query.X_WH.inverse();
  MarginChords chords;
  chords.planned_force_N = out.grip_force_N;
  const Vector3d x1 = X_HW * query.touch_W[0];
  const double r1 = hand.fingers()[static_cast<std::size_t>(query.fingers[0])].sphere_radius_m;
  std::vector<int> others;
  std::vector<Vector3d> units;
  for (std::size_t i = 1; i < n; ++i) {
    const int fi = query.fingers[i];
    const Vector3d xi = X_HW * query.touch_W[i];
    const double dist = (x1 - xi).norm();
    if (!(dist > 1e-9)) {
      throw std::invalid_argument("FitThumbSprings: touch_W: thumb and finger " +
                                  std::to_string(fi) + " coincide");
    }
    chords.planned_chord_m.push_back(dist);
    chords.contact_radius_sum_m.push_back(
        r1 + hand.fingers()[static_cast<std::size_t>(fi)].sphere_radius_m);
    others.push_back(fi);
    units.push_back((x1 - xi) / dist);
  }
  const SpringBodies bodies = CalcSpringBodies(kin, query.fingers[0], others, units);
  out.stiffness = ChooseThumbStiffness(request, chords, bodies);
  return out;
}

}  // namespace vsg::planner
