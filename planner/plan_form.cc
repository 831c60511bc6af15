// The planner's finger-form stage (planner/plan_stages.h): how many fingers for the object.
#include "model/format.h"
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

std::vector<GraspLine> FindPinchLines(const ObjectGeometry& geometry, const PlanRequest& request,
                                      double opening_m, double mu) {
  GraspLineQuery q;
  q.max_width_m = std::max(0.0, opening_m - 2 * request.min_back_off_m);
  q.min_width_m = std::min(0.002, q.max_width_m);
  q.max_cone_angle_rad = 0.75 * std::atan(mu);
  return geometry.FindGraspLines(q);
}

FingerFormChoice ChooseFingerFormWith(const model::Hand& hand, const model::Object& object,
                                      const ObjectGeometry& geometry, const PlanRequest& request,
                                      const std::vector<Workspace>& workspace,
                                      std::vector<GraspLine>* lines_out) {
  FingerFormChoice choice;
  const int available = hand.num_fingers();
  std::vector<int> forms;
  for (int n : {2, 3, 5}) {
    if (n <= available) forms.push_back(n);
  }
  if (available == 4) forms.push_back(4);  // a four-finger hand's widest form
  if (request.fingers != FingerForm::kAuto) {
    const int n = request.fingers == FingerForm::kTwo     ? 2
                  : request.fingers == FingerForm::kThree ? 3
                                                          : 5;
    if (n > available) {
      throw std::invalid_argument("finger form " + std::to_string(n) + ": hand '" + hand.name() +
                                  "' has " + std::to_string(available) + " fingers");
    }
  }
  // Width: line widths through the vertical centroid axis, horizontal directions every 15°, at
  // the heights a grasp uses (upper part and middle).
  const double z0 = geometry.min_corner_m().z(), z1 = geometry.max_corner_m().z();
  const Vector3d c = geometry.principal_axes().p_OCm_m;
  double width = std::numeric_limits<double>::infinity();
  for (double u : {0.5, 0.65, 0.8}) {
    for (int k = 0; k < 12; ++k) {
      const double a = k * 15 * kDeg;
      const CrossSection cs =
          geometry.CalcCrossSection(Vector3d(c.x(), c.y(), z0 + u * (z1 - z0)),
                                    Vector3d(std::cos(a), std::sin(a), 0), Vector3d::UnitZ());
      // A line whose surface points all lie on one side of the axis closes on a part beside
      // it, not across the object (the lying power drill at 0.8 of its height: the axis passes
      // above the handle and the line meets only a 13 mm ridge of the body beside it).
      if (cs.line_hit && cs.line_min_m < 0.0 && cs.line_max_m > 0.0) {
        width = std::min(width, cs.line_width_m);
      }
    }
  }
  if (!std::isfinite(width)) width = geometry.oriented_box().size_m.z();
  choice.object_width_m = width;
  // Hand opening: the widest thumb–index gap whose line lies within 30° of the opposition axis.
  model::HandKinematics kin(hand);
  IkConfig ikc;
  const InverseKinematics ik(hand, ikc);
  const HandVector q_mid = 0.5 * (ik.lower_limits() + ik.upper_limits());
  const double r_t = hand.fingers()[0].sphere_radius_m;
  const double r_i = hand.fingers()[1].sphere_radius_m;
  if (request.max_opening_m > 0.0) {
    choice.hand_opening_m = request.max_opening_m;
  } else {
    const Workspace& wt = workspace[0];
    const Workspace& wi = workspace[1];
    const Matrix3d R_HG = GraspFrameInHand(hand, ik, {0, 1});
    double best = 0.0;
    const double cos30 = std::cos(30 * kDeg);
    for (std::size_t a = 0; a < wt.p_H.size(); a += 2) {
      for (std::size_t b = 0; b < wi.p_H.size(); b += 2) {
        const Vector3d v = wt.p_H[a] - wi.p_H[b];
        const double bound = best + r_t + r_i;
        if (v.squaredNorm() <= bound * bound) continue;
        const double len = v.norm();
        if (v.dot(R_HG.col(0)) >= cos30 * len) best = len - r_t - r_i;
      }
    }
    choice.hand_opening_m = best;
  }
  // Weight against friction.
  const double mu = request.friction.value_or(object.friction);
  choice.weight_N = object.mass.mass_kg * model::kStandardGravity_m_per_s2;
  double f_tip = std::numeric_limits<double>::infinity();
  for (int f = 0; f < available; ++f)
    f_tip = std::min(f_tip, FingertipForceLimit(hand, kin, q_mid, f));
  choice.max_fingertip_force_N = f_tip;
  const double need = request.springs.grip_safety_factor * choice.weight_N;
  auto capacity = [&](int n) { return mu * 2.0 * (n - 1) * f_tip; };
  std::ostringstream why;
  why << "object width " << Mm(width) << " mm vs hand opening " << Mm(choice.hand_opening_m)
      << " mm; weight " << model::FormatG(choice.weight_N, 3) << " N x safety "
      << request.springs.grip_safety_factor << " vs friction mu " << model::FormatG(mu, 3)
      << " x fingertip force <= " << model::FormatG(f_tip, 3) << " N";
  const std::vector<GraspLine> lines =
      mu > 0.0 ? FindPinchLines(geometry, request, choice.hand_opening_m, mu)
               : std::vector<GraspLine>{};
  choice.pinch_lines = static_cast<int>(lines.size());
  if (!lines.empty()) {
    choice.narrowest_pinch_m =
        std::min_element(lines.begin(), lines.end(), [](const auto& a, const auto& b) {
          return a.width_m < b.width_m;
        })->width_m;
  }
  if (lines_out != nullptr) *lines_out = lines;
  if (width > choice.hand_opening_m) {
    if (lines.empty()) {
      choice.too_large = true;
      why << ": too large for the hand (no part of it either: no pinch line up to "
          << Mm(std::max(0.0, choice.hand_opening_m - 2 * request.min_back_off_m))
          << " mm, the opening less two " << Mm(request.min_back_off_m)
          << " mm back-offs, within the friction cone)";
      choice.reason = why.str();
      return choice;
    }
    choice.part_grasp = true;
    why << ": wider than the opening across its centre, grasped at a part that fits ("
        << choice.pinch_lines << " pinch lines from " << Mm(choice.narrowest_pinch_m)
        << " mm wide)";
  }
  // The count above orders the forms, it does not refuse one: one scalar force per finger (the
  // worst direction's at mid-range joints) is neither what a fingertip presses with along its
  // contact normal at its contact configuration nor bounded by the thumb, which reacts every
  // finger's push, and it knows no contact whose normal carries weight. Each reachable grasp is
  // held to the joint torque limits at its own contacts instead (JointHoldRule). The count
  // still prunes: forms short of the margin are tried only when no form meets it.
  std::vector<int> strong;
  for (int n : forms) {
    if (capacity(n) >= need) strong.push_back(n);
  }
  if (strong.empty()) {
    why << ": the estimate holds only " << model::FormatG(capacity(forms.back()), 3) << " N with "
        << forms.back() << " fingers, the joint torque limits at each grasp's contacts decide";
    for (auto it = forms.rbegin(); it != forms.rend(); ++it) strong.push_back(*it);
  }
  int preferred = 3;
  const double l_safe = 2 * r_i + request.springs.collision_margin_m;
  if (request.fingers != FingerForm::kAuto) {
    preferred = request.fingers == FingerForm::kTwo     ? 2
                : request.fingers == FingerForm::kThree ? 3
                                                        : 5;
    why << "; " << preferred << " fingers as requested";
  } else if (choice.part_grasp) {
    preferred = 2;
    why << "; 2 fingers pinch the part";
  } else if (width > 0.4 * choice.hand_opening_m) {
    preferred = forms.back();
    why << "; wider than 40 % of the opening: " << preferred << " fingers spread the load";
  } else if (2 * (width / 2 + r_i) * std::sin(50 * kDeg) < l_safe) {
    preferred = 2;
    why << "; too narrow for two fingertips side by side " << Mm(l_safe)
        << " mm apart (the collision springs' safe distance): 2 fingers";
  } else {
    why << "; 3 fingers: the thumb opposes two fingers for force closure";
  }
  if (std::find(strong.begin(), strong.end(), preferred) == strong.end()) {
    // A requested form is that form or nothing: never silently more fingers (and the count
    // does not refuse it: the joint torque limits at its grasps' contacts decide).
    if (request.fingers != FingerForm::kAuto) {
      why << ": the estimate holds only " << model::FormatG(capacity(preferred), 3)
          << " N with the " << preferred << " fingers requested (" << model::FormatG(need, 3)
          << " N for the margin), the joint torque limits at each grasp's contacts decide";
      choice.order.push_back(preferred);
      choice.reason = why.str();
      return choice;
    }
    for (int n : strong) {
      if (n > preferred) {
        why << "; " << n << " fingers for the weight";
        preferred = n;
        break;
      }
    }
  }
  if (std::find(forms.begin(), forms.end(), preferred) == forms.end()) preferred = forms.back();
  choice.order.push_back(preferred);
  if (request.fingers == FingerForm::kAuto) {
    std::vector<int> rest;
    for (int n : strong) {
      if (n != preferred) rest.push_back(n);
    }
    std::stable_sort(rest.begin(), rest.end(), [&](int a, int b) {
      return std::abs(a - preferred) < std::abs(b - preferred) ||
             (std::abs(a - preferred) == std::abs(b - preferred) && a > b);
    });
    // Forms the count finds short of the margin come after those that meet it, the most fingers
    // first: tried only when those give no plan (the count is an estimate, the joint torque
    // limits at each grasp's contacts decide). Measured: the DLR/HIT II on the YCB bleach
    // bottle, the count 22.1 N for 3 fingers against 22.2 N, the 5-finger form reaching no
    // grasp and no other form tried, where 3-finger grasps hold 1.09 x the weight with its
    // moment within the joint torques. With none meeting it every form is in `strong` already.
    for (int n : rest) choice.order.push_back(n);
    for (auto it = forms.rbegin(); it != forms.rend(); ++it) {
      if (std::find(choice.order.begin(), choice.order.end(), *it) == choice.order.end())
        choice.order.push_back(*it);
    }
  }
  choice.reason = why.str();
  return choice;
}

}  // namespace vsg::planner::internal

namespace vsg::planner {

FingerFormChoice ChooseFingerForm(const model::Hand& hand, const model::Object& object,
                                  const ObjectGeometry& geometry, const PlanRequest& request) {
  request.Validate();
  return internal::ChooseFingerFormWith(hand, object, geometry, request,
                                        internal::SampleWorkspaces(hand));
}

// The account of a form's pass through the centre of mass (Planner::GenerateCentreOfMass):
// its chords, then why no touch point made a candidate, or how its candidates were rejected (the

}  // namespace vsg::planner
