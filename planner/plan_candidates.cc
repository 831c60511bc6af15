// The planner's candidate stage (planner/plan_stages.h): contacts about the centroid axis, on
// the object's pinch lines and through its centre of mass.
#include "model/format.h"
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

bool Planner::Supported(const Vector3d& p_W, const Vector3d& n_W, double r) {
  // The normal may tilt within the friction cone reduced by the grip's safety factor s: the
  // fingertip force along it still carries s x its share of the weight by friction.
  const double max_tilt = std::atan(friction_ / request_.springs.grip_safety_factor);
  const double sag = CalcLiftSagAllowance(object_.mass.mass_kg * model::kStandardGravity_m_per_s2,
                                          request_.springs.impedance_stiffness_N_per_m,
                                          request_.springs.grip_safety_factor);
  const FaceSupport fs = CheckFaceSupport(geometry_, X_WO_.inverse(), p_W, n_W, r, sag, max_tilt);
  last_sag_m_ = sag;
  if (!fs.supported) {
    ++unsupported_;
    unsupported_tilt_rad_ = std::max(unsupported_tilt_rad_, fs.tilt_rad);
  }
  return fs.supported;
}

bool Planner::PinchKeepsMargin(const Candidate& c, std::string* detail, double* worst_rad) const {
  *worst_rad = 0.0;
  if (c.contact_W.size() != 2) return true;
  PinchMarginQuery q;
  for (std::size_t i = 0; i < 2; ++i) {
    q.centre_W[i] = c.touch_W[i];
    q.contact_W[i] = c.contact_W[i];
    q.normal_out_W[i] = c.normal_out_W[i].normalized();
  }
  q.sag_m = CalcLiftSagAllowance(object_.mass.mass_kg * model::kStandardGravity_m_per_s2,
                                 request_.springs.impedance_stiffness_N_per_m,
                                 request_.springs.grip_safety_factor);
  q.max_angle_rad = std::atan(friction_ / request_.springs.grip_safety_factor);
  const PinchMargin m = CheckPinchMargin(geometry_, X_WO_.inverse(), q);
  *worst_rad = std::max(m.angle_rad[0], m.angle_rad[1]);
  if (m.holds) return true;
  const auto deg = [](double a) { return model::FormatFixed(a / kDeg, 1); };
  *detail = "the line " + deg(m.contact_angle_rad[0]) + " and " + deg(m.contact_angle_rad[1]) +
            " deg off the inward normals at the contacts (thumb, finger), " +
            deg(m.sagged_angle_rad[0]) + " and " + deg(m.sagged_angle_rad[1]) + " after a " +
            Mm(q.sag_m) + " mm rise along the faces, more than atan(mu / " +
            model::FormatG(request_.springs.grip_safety_factor, 3) + ") = " + deg(q.max_angle_rad) +
            " deg";
  return false;
}

bool Planner::Ray(const Vector3d& origin_W, const Vector3d& dir_W, Vector3d* p_W,
                  Vector3d* n_W) const {
  const Isometry3d X_OW = X_WO_.inverse();
  const std::optional<RayHit> hit = geometry_.CastRay(X_OW * origin_W, X_OW.linear() * dir_W);
  if (!hit || !hit->entering) return false;
  *p_W = X_WO_ * hit->p_O_m;
  *n_W = X_WO_.linear() * hit->normal_O;
  return true;
}

std::vector<int> Planner::FingerSlots(const std::vector<int>& fingers, const Matrix3d& R_HG) {
  const int n = static_cast<int>(fingers.size()), m = n - 1;
  kin_.Update(q_mid_);
  std::vector<int> order(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) order[static_cast<std::size_t>(i)] = i + 1;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return R_HG.col(1).dot(kin_.p_HS(fingers[static_cast<std::size_t>(a)])) >
           R_HG.col(1).dot(kin_.p_HS(fingers[static_cast<std::size_t>(b)]));
  });
  std::vector<int> slot_of(static_cast<std::size_t>(n), 0);
  for (int s = 0; s < m; ++s)
    slot_of[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])] = s + 1;
  return slot_of;
}

std::vector<Candidate> Planner::Generate(const std::vector<int>& fingers, model::Approach approach,
                                         const Matrix3d& R_HG) {
  const int n = static_cast<int>(fingers.size());
  const double reach = (geometry_.max_corner_m() - geometry_.min_corner_m()).norm() + 0.05;
  const double r_max = [&] {
    double r = 0.0;
    for (int f : fingers)
      r = std::max(r, hand_.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
    return r;
  }();
  std::vector<double> heights;
  std::vector<double> spreads;
  if (approach == model::Approach::kTop) {
    for (double d : {0.015, 0.022, 0.030, 0.040}) {
      if (d < 0.8 * height_m_) heights.push_back(height_m_ - d);
    }
    if (heights.empty()) heights.push_back(0.5 * height_m_);
    if (request_.placement.contact_height_m) heights = {*request_.placement.contact_height_m};
    // Neighbouring fingertips l_safe apart on a circle of radius width/2 + r: angular step Δ,
    // the outermost fingers (m − 1) Δ / 2 from the opposite of the thumb.
    const double l_safe = 2 * r_max + request_.springs.collision_margin_m;
    const double r_eff = 0.5 * width_m_ + r_max;
    const double step = 2 * std::asin(std::min(1.0, l_safe / (2 * r_eff)));
    if (n == 2) spreads = {0.0};
    for (double scale : {1.05, 1.2, 0.9}) {
      if (n >= 3) spreads.push_back(std::min(80 * kDeg, scale * 0.5 * (n - 2) * step));
    }
    // Four fingers side by side (the DLR/HIT II's) cannot all be l_safe apart on a small
    // circle: neighbours as close as the spheres and the finger clearance allow (the collision
    // springs then hold them apart), the arc of the tests/model/dlr_reach_test.cc grasp.
    if (n >= 4) {
      const double gap = 2 * r_max + 0.004;
      const double tight = 2 * std::asin(std::min(1.0, gap / (2 * r_eff)));
      for (double scale : {1.0, 1.15, 0.9}) spreads.push_back(scale * 0.5 * (n - 2) * tight);
    }
  } else {
    const double spacing0 = 2 * r_max + request_.springs.collision_margin_m + 0.002;
    if (n == 2) spreads = {0.0};
    if (n >= 3) spreads = {spacing0, spacing0 + 0.005};
    for (double u : {0.5, 0.65, 0.35, 0.8}) {
      const double z = u * height_m_;
      const double half_stack = 0.5 * (n - 2) * (n >= 3 ? spreads.back() : 0.0);
      if (z - half_stack > r_max + 0.01 && z + half_stack < height_m_ - 0.003) heights.push_back(z);
    }
    if (request_.placement.contact_height_m) heights = {*request_.placement.contact_height_m};
  }
  // A thumb that cannot oppose four fingers directly touches on the index side (the paper: the
  // thumb "located in closest proximity to the index finger"; dlr_reach_test.cc: 49 deg off
  // the opposition). Pairs (thumb offset from the opposition of the arc centre, arc centre
  // shift from π) [deg]; the second is dlr_reach_test.cc's set-up in the grasp frame of the
  // DLR/HIT II (thumb at 19 deg, fingers centred at 151 deg).
  std::vector<std::pair<double, double>> arcs{{0.0, 0.0}};
  if (approach == model::Approach::kTop && n >= 4) arcs = {{0.0, 0.0}, {48.0, -29.0}};
  // Four side-by-side fingers whose tips cannot all be at one height without a link of one
  // touching the next fingertip: each next finger (index → little) this much higher [m].
  std::vector<double> ramps{0.0};
  if (approach == model::Approach::kTop && n >= 4) ramps = {0.0, 0.008, 0.004};
  const int per_height = approach == model::Approach::kTop ? 12 : 24;
  std::vector<Candidate> out;
  std::vector<double> pitches{0.0, 20 * kDeg, -20 * kDeg, 45 * kDeg, -45 * kDeg};
  if (request_.placement.pitch_rad) pitches = {*request_.placement.pitch_rad};
  const std::optional<double> fixed_yaw = request_.placement.yaw_rad;
  const int m = n - 1;
  const std::vector<int> slot_of = FingerSlots(fingers, R_HG);
  // The contacts, their ε and antipodality do not depend on the hand's pitch: found once per
  // (arc, ramp, spread, height, yaw) and reused by every pitch (the same candidates in the same
  // order as finding them again).
  struct Contacts {
    bool ok{false};
    std::vector<Vector3d> contact_W, normal_out_W, touch_W;
    std::optional<double> epsilon;
  };
  const std::size_t memo_size =
      arcs.size() * ramps.size() * spreads.size() * heights.size() * per_height;
  std::vector<std::optional<Contacts>> memo(memo_size);
  for (double pitch : pitches)
    for (std::size_t ai = 0; ai < arcs.size(); ++ai)
      for (std::size_t ri = 0; ri < ramps.size(); ++ri) {
        const auto& [offset_deg, shift_deg] = arcs[ai];
        const double ramp = ramps[ri];
        const double thumb_offset = offset_deg * kDeg, arc_shift = shift_deg * kDeg;
        // Ramps only with the offset thumb and the near-level pitches (where they were needed).
        if (ramp != 0.0 && (offset_deg == 0.0 || std::abs(pitch) > 30 * kDeg)) continue;
        for (std::size_t si = 0; si < spreads.size(); ++si) {
          const double spread = spreads[si];
          for (std::size_t hi = 0; hi < heights.size(); ++hi) {
            const double h = heights[hi];
            for (int k = 0; k < per_height; ++k) {
              if (fixed_yaw && k % 12 != 0) continue;  // one yaw (and its rolled copy)
              std::optional<Contacts>& memo_entry =
                  memo[(((ai * ramps.size() + ri) * spreads.size() + si) * heights.size() + hi) *
                           static_cast<std::size_t>(per_height) +
                       static_cast<std::size_t>(k)];
              Candidate c;
              // k: yaw (12 steps of 30 deg), then side only the same in the rolled frame.
              c.rolled = k >= 12;
              c.thumb_offset_rad = thumb_offset;
              c.arc_shift_rad = arc_shift;
              c.ramp_m = ramp;
              c.pitch_rad = pitch;
              c.approach = approach;
              c.yaw_rad = fixed_yaw ? WrapAngle(*fixed_yaw) : (k % 12) * 30 * kDeg;
              c.height_m = h;
              c.spread = spread;
              const Vector3d dir(std::cos(c.yaw_rad), std::sin(c.yaw_rad), 0.0);
              if (approach == model::Approach::kTop) {
                c.R_WG.col(2) = Vector3d(0, 0, -1);
                c.R_WG.col(0) = dir;
              } else {
                c.R_WG.col(2) = dir;
                c.R_WG.col(0) = (c.rolled ? -1.0 : 1.0) * Vector3d(-dir.y(), dir.x(), 0.0);
              }
              c.R_WG.col(1) = c.R_WG.col(2).cross(c.R_WG.col(0));
              c.c_W = Vector3d(com_W_.x(), com_W_.y(), h);
              if (!memo_entry) {
                memo_entry.emplace();
                const Vector3d x = c.R_WG.col(0), y = c.R_WG.col(1);
                // Slots: thumb, then the other fingers by decreasing y_G; each plan finger takes
                // the slot of its rank in y_G at the mid configuration.
                std::vector<std::pair<Vector3d, Vector3d>> slots;  // ray origin, direction
                {
                  const double a = arc_shift + thumb_offset;
                  const Vector3d radial = std::cos(a) * x + std::sin(a) * y;
                  slots.emplace_back(c.c_W + reach * radial, -radial);
                }
                for (int s = 0; s < m; ++s) {
                  const double w = m == 1 ? 0.0 : 0.5 * (m - 1) - s;  // +… −, decreasing
                  if (approach == model::Approach::kTop) {
                    const double a = std::numbers::pi + arc_shift -
                                     (m == 1 ? 0.0 : w / (0.5 * (m - 1))) * spread;
                    const Vector3d radial = std::cos(a) * x + std::sin(a) * y;
                    slots.emplace_back(c.c_W + ramp * s * Vector3d::UnitZ() + reach * radial,
                                       -radial);
                  } else {
                    slots.emplace_back(c.c_W + w * spread * y - reach * x, x);
                  }
                }
                c.contact_W.resize(static_cast<std::size_t>(n));
                c.normal_out_W.resize(static_cast<std::size_t>(n));
                c.touch_W.resize(static_cast<std::size_t>(n));
                bool ok = true;
                for (int i = 0; i < n && ok; ++i) {
                  const auto& [o, d] =
                      slots[static_cast<std::size_t>(slot_of[static_cast<std::size_t>(i)])];
                  Vector3d p, nrm;
                  ok = Ray(o, d, &p, &nrm) && -d.dot(nrm) >= kMinFacing;
                  if (!ok) break;
                  const double r =
                      hand_
                          .fingers()[static_cast<std::size_t>(fingers[static_cast<std::size_t>(i)])]
                          .sphere_radius_m;
                  const Vector3d touch = p + r * nrm;
                  // The sphere must not cut into the surface elsewhere (concave parts).
                  const ClosestPoint cp = geometry_.FindClosestPoint(X_WO_.inverse() * touch);
                  ok = cp.signed_distance_m >= r - 2e-4 && touch.z() > r;
                  if (ok) ok = Supported(p, nrm, r);
                  c.contact_W[static_cast<std::size_t>(i)] = p;
                  c.normal_out_W[static_cast<std::size_t>(i)] = nrm;
                  c.touch_W[static_cast<std::size_t>(i)] = touch;
                }
                memo_entry->ok = ok;
                memo_entry->contact_W = c.contact_W;
                memo_entry->normal_out_W = c.normal_out_W;
                memo_entry->touch_W = c.touch_W;
              }
              const bool ok = memo_entry->ok;
              c.contact_W = memo_entry->contact_W;
              c.normal_out_W = memo_entry->normal_out_W;
              c.touch_W = memo_entry->touch_W;
              ++generated_;
              if (!ok) continue;
              // A rotated copy of a grasp already listed (a symmetric object) adds nothing.
              bool duplicate = false;
              for (const Candidate& o : out) {
                if (o.pitch_rad != c.pitch_rad || o.height_m != c.height_m || o.rolled != c.rolled)
                  continue;
                double d = 0.0;
                for (int i = 0; i < n; ++i) {
                  const auto ii = static_cast<std::size_t>(i);
                  d = std::max(d, (c.R_WG.transpose() * (c.touch_W[ii] - c.c_W) -
                                   o.R_WG.transpose() * (o.touch_W[ii] - o.c_W))
                                      .norm());
                  d = std::max(d, (c.R_WG.transpose() * c.normal_out_W[ii] -
                                   o.R_WG.transpose() * o.normal_out_W[ii])
                                          .norm() *
                                      0.01);
                }
                if (d < 0.001) {
                  duplicate = true;
                  break;
                }
              }
              if (duplicate) continue;
              std::vector<ContactPoint> contacts;
              for (int i = 0; i < n; ++i) {
                const Vector3d nin = -c.normal_out_W[static_cast<std::size_t>(i)];
                contacts.push_back(
                    {c.contact_W[static_cast<std::size_t>(i)], nin, nin.unitOrthogonal()});
              }
              QualityConfig qc;
              qc.friction = friction_;
              qc.torque_scale_m = geometry_.torque_scale_m();
              qc.center_of_mass_m = com_W_;
              qc.compute_volume = false;
              if (!memo_entry->epsilon) memo_entry->epsilon = CalcEpsilon(contacts, qc).epsilon;
              c.epsilon = *memo_entry->epsilon;
              // Three or more contacts that are not force closure (ε = 0: e.g. side rays at 30 deg
              // to a box face, outside the friction cone) are no precision grasp.
              if (n >= 3 && c.epsilon <= 0.0) continue;
              c.antipodality = Antipodality(c);
              const double anti = c.antipodality;
              c.rank = n == 2 ? anti : c.epsilon + 1e-3 * anti;
              out.push_back(std::move(c));
            }
          }
        }
      }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.rank > b.rank + 1e-12; });
  // Which hand tilt suits a hand is not known in advance (the DLR/HIT II grasps nearly level,
  // the Allegro's short thumb meets its fingers only with the hand pitched 45 deg): the
  // checked candidates alternate, two of the 0 / ±20 deg pitches then one of ±45 deg, each
  // group by rank.
  std::vector<Candidate> level, steep, turns;
  for (Candidate& c : out) {
    (std::abs(c.pitch_rad) > 30 * kDeg ? steep : level).push_back(std::move(c));
  }
  std::size_t a = 0, b = 0;
  while (a < level.size() || b < steep.size()) {
    for (int k = 0; k < 2 && a < level.size(); ++k) turns.push_back(std::move(level[a++]));
    if (b < steep.size()) turns.push_back(std::move(steep[b++]));
  }
  return turns;
}

void Planner::SetLines(const std::vector<GraspLine>& lines_O,
                       const std::vector<GraspLine>& first_O) {
  // Only lines whose fingertip spheres (the hand's largest) stay 1 mm above the table at both
  // ends. Best first: the line's grip margin (the cone angle it leaves unused) and its distance
  // from the centre of mass in units of the torque scale ρ (gravity's torque about the grip
  // line); then at most one line per 8 mm of midpoint and 20 deg of direction.
  double r_max = 0.0;
  for (const model::Finger& f : hand_.fingers()) r_max = std::max(r_max, f.sphere_radius_m);
  const double rho = geometry_.torque_scale_m();
  std::vector<std::pair<double, GraspLine>> scored;
  auto to_world = [&](const GraspLine& l, GraspLine* w) {
    *w = l;
    w->entry_O_m = X_WO_ * l.entry_O_m;
    w->exit_O_m = X_WO_ * l.exit_O_m;
    return (w->entry_O_m + r_max * w->entry_normal_O).z() >= r_max + 0.001 &&
           (w->exit_O_m + r_max * w->exit_normal_O).z() >= r_max + 0.001;
  };
  for (const GraspLine& l : lines_O) {
    GraspLine w;
    if (!to_world(l, &w)) continue;
    const Vector3d mid = 0.5 * (w.entry_O_m + w.exit_O_m);
    scored.emplace_back(std::cos(l.cone_angle_rad) - 0.5 * (mid - com_W_).norm() / rho, w);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  lines_W_.clear();
  for (const GraspLine& l : first_O) {
    GraspLine w;
    if (to_world(l, &w) && lines_W_.size() < 96) lines_W_.push_back(w);
  }
  centre_lines_ = lines_W_.size();
  const double cos20 = std::cos(20 * kDeg);
  for (const auto& [score, l] : scored) {
    const Vector3d mid = 0.5 * (l.entry_O_m + l.exit_O_m);
    bool near = false;
    for (std::size_t ki = centre_lines_; ki < lines_W_.size(); ++ki) {
      const GraspLine& k = lines_W_[ki];
      near = (0.5 * (k.entry_O_m + k.exit_O_m) - mid).norm() < 0.008 &&
             std::abs(k.direction_O.dot(l.direction_O)) > cos20;
      if (near) break;
    }
    if (!near) lines_W_.push_back(l);
    if (lines_W_.size() - centre_lines_ >= 96) break;
  }
}

std::vector<Candidate> Planner::GenerateLocal(const std::vector<int>& fingers,
                                              model::Approach approach, const Matrix3d& R_HG) {
  const int n = static_cast<int>(fingers.size());
  const int m = n - 1;
  reach_rejected_ = 0;
  reach_miss_m_ = std::numeric_limits<double>::infinity();
  std::vector<Candidate> out;
  double r_max = 0.0;
  for (int f : fingers)
    r_max = std::max(r_max, hand_.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
  // Side by side fingers on the finger end, l_safe + 2 mm apart (the collision springs'
  // safe distance: PlanRequest::springs.collision_margin_m beyond touching spheres).
  const double spacing = 2 * r_max + request_.springs.collision_margin_m + 0.002;
  // The approach turned about the pinch line from straight down: from above or tilted by 30
  // deg (top), or level (side: the arm moves horizontally, as the side approach's contract).
  const std::vector<double> tilts = approach == model::Approach::kTop
                                        ? std::vector<double>{0.0, 30.0, -30.0}
                                        : std::vector<double>{90.0, -90.0};
  const std::vector<int> slot_of = FingerSlots(fingers, R_HG);
  const Isometry3d X_OW = X_WO_.inverse();
  // The centre lines (FindCentrePinchLines) are for the 2-finger pinch, which they keep from
  // turning the object about its line; three or more contacts off one line resist that turn.
  for (std::size_t li = n == 2 ? 0 : centre_lines_; li < lines_W_.size(); ++li) {
    const GraspLine& line = lines_W_[li];
    for (int thumb_at_exit = 0; thumb_at_exit < 2; ++thumb_at_exit) {
      const Vector3d p_t = thumb_at_exit ? line.exit_O_m : line.entry_O_m;
      const Vector3d n_t = thumb_at_exit ? line.exit_normal_O : line.entry_normal_O;
      const Vector3d p_f = thumb_at_exit ? line.entry_O_m : line.exit_O_m;
      const Vector3d n_f = thumb_at_exit ? line.entry_normal_O : line.exit_normal_O;
      const Vector3d x = (p_t - p_f).normalized();  // fingers → thumb
      const Vector3d mid = 0.5 * (p_t + p_f);
      const Vector3d down(0, 0, -1);
      Vector3d z0 = down - down.dot(x) * x;
      if (z0.norm() < 0.3) continue;  // a near-vertical line: one end faces the table
      z0.normalize();
      const Vector3d w0 = x.cross(z0);
      for (const double& tilt : tilts) {
        const Vector3d z = std::cos(tilt * kDeg) * z0 + std::sin(tilt * kDeg) * w0;
        if (z.z() > 0.05) continue;  // never from below the table
        const bool from_above = -z.z() >= std::cos(45 * kDeg);
        if (from_above != (approach == model::Approach::kTop)) continue;
        Matrix3d R;
        R.col(0) = x;
        R.col(2) = z;
        R.col(1) = z.cross(x);
        Candidate base;
        {
          Candidate c;
          c.local = true;
          c.line = static_cast<int>(li);
          c.approach = approach;
          c.line_width_m = line.width_m;
          c.tilt_deg = std::acos(std::clamp(-z.z(), -1.0, 1.0)) / kDeg;
          c.yaw_rad = std::atan2(x.y(), x.x());
          c.height_m = mid.z();
          c.spread = spacing;
          c.R_WG = R;
          c.c_W = mid;
          // From the side, y_G down: the unused fingers and the palm beyond them are above.
          c.rolled = approach == model::Approach::kSide && R.col(1).z() < 0.0;
          c.contact_W.resize(static_cast<std::size_t>(n));
          c.normal_out_W.resize(static_cast<std::size_t>(n));
          c.touch_W.resize(static_cast<std::size_t>(n));
          bool ok = true;
          for (int i = 0; i < n && ok; ++i) {
            const auto ii = static_cast<std::size_t>(i);
            const int slot = slot_of[ii];
            const double r = hand_.fingers()[static_cast<std::size_t>(fingers[ii])].sphere_radius_m;
            Vector3d p, nrm, touch;
            if (touch_contacts_) {
              // Each fingertip sphere closes along the line (the thumb along -x, the fingers
              // along +x, side by side fingers on parallel lines) and rests where it first
              // touches the surface, with the normal it meets there (fingertip_touch.h). The
              // line's ends start 5 mm beyond the sphere's radius; the side by side fingers as
              // the rays below.
              Vector3d from, dir;
              double travel;
              if (slot == 0 || m == 1) {
                const Vector3d& end = slot == 0 ? p_t : p_f;
                dir = slot == 0 ? Vector3d(-x) : x;
                from = end - (r + 0.005) * dir;
                travel = r + 0.005 + 0.25 * line.width_m;
              } else {
                const double w = 0.5 * (m - 1) - (slot - 1);  // +… −, decreasing y_G
                const double out = 0.5 * line.width_m + r + request_.preshape_clearance_m;
                from = mid + w * spacing * R.col(1) - out * x;
                dir = x;
                travel = out + 0.25 * line.width_m;
              }
              const std::optional<FingertipTouch> rest =
                  TouchFingertip(geometry_, X_OW * from, X_OW.linear() * dir, r, travel);
              ok = rest.has_value();
              if (!ok) {
                ++touch_account_.unrested;
                break;
              }
              p = X_WO_ * rest->contact_O_m;
              nrm = X_WO_.linear() * rest->normal_out_O;
              touch = X_WO_ * rest->centre_O_m;
              // Facing the closing finger, the sphere clear of the table (1 mm).
              ok = nrm.dot(-dir) >= kMinFacing && touch.z() > r + 0.001;
              if (!ok) ++touch_account_.off_line;
              if (ok) {
                ok = Supported(p, nrm, r);
                if (!ok) ++touch_account_.unsupported;
              }
            } else {
              if (slot == 0) {
                p = p_t;
                nrm = n_t;
              } else if (m == 1) {
                p = p_f;
                nrm = n_f;
              } else {
                const double w = 0.5 * (m - 1) - (slot - 1);  // +… −, decreasing y_G
                const Vector3d o = mid + w * spacing * R.col(1) - (0.5 * line.width_m + 0.02) * x;
                ok = Ray(o, x, &p, &nrm) && nrm.dot(-x) >= kMinFacing &&
                     (p - o).dot(x) < 0.5 * line.width_m + 0.02 + 0.25 * line.width_m;
                if (!ok) break;
              }
              touch = p + r * nrm;
              const ClosestPoint cp = geometry_.FindClosestPoint(X_OW * touch);
              // The sphere clear of the surface elsewhere and of the table (1 mm).
              ok = cp.signed_distance_m >= r - 2e-4 && touch.z() > r + 0.001;
              if (ok) ok = Supported(p, nrm, r);
            }
            c.contact_W[ii] = p;
            c.normal_out_W[ii] = nrm;
            c.touch_W[ii] = touch;
          }
          ++generated_;
          if (!ok) continue;
          const PlacementRequest& pl = request_.placement;
          if (pl.contact_height_m &&
              std::abs(c.c_W.z() - *pl.contact_height_m) > pl.height_tolerance_m) {
            continue;
          }
          if (pl.yaw_rad &&
              std::abs(WrapAngle(PlacementYaw(c) - *pl.yaw_rad)) > pl.angle_tolerance_rad) {
            continue;
          }
          base = std::move(c);
        }
        // The hand's pitch about y_G from its workspaces: every 5 deg within +-60 deg, the
        // fingers' displacement from the thumb looked up in the sampled thumb-to-finger
        // displacements; the two best-supported pitches (at least 15 deg apart) are kept.
        // The hand is also turned about the approach axis by 0, +-15 or +-30 deg.
        std::vector<std::pair<int, std::pair<double, double>>> support;
        for (int yk = -2; yk <= 2; ++yk) {
          for (int k = -12; k <= 12; ++k) {
            const std::optional<double> fixed_pitch = request_.placement.pitch_rad;
            if (fixed_pitch && k != 0) continue;  // the requested pitch only
            Candidate t = base;
            t.pitch_rad = fixed_pitch ? *fixed_pitch : 5.0 * k * kDeg;
            t.hand_yaw_rad = 15.0 * yk * kDeg;
            const Matrix3d R_HW = HandInWorld(t, R_HG).transpose();
            int reach = std::numeric_limits<int>::max();
            double slack = std::numeric_limits<double>::infinity();
            for (int i = 1; i < n && reach > 0; ++i) {
              const auto ii = static_cast<std::size_t>(i);
              const Vector3d v = R_HW * (base.touch_W[ii] - base.touch_W[0]);
              reach = std::min(reach, ReachCount(fingers[ii], v, nullptr));
              slack = std::min(slack, OpeningSlack(fingers[ii], v));
            }
            // Ranked by the opening left along the thumb-finger lines (the preshape backs off
            // along them), in 0.1 mm, among the orientations the reach map supports.
            if (reach > 0 && slack > 0.0) {
              support.push_back({static_cast<int>(slack * 1e4), {t.pitch_rad, t.hand_yaw_rad}});
            }
          }
        }
        std::stable_sort(support.begin(), support.end(),
                         [](const auto& u, const auto& v) { return u.first > v.first; });
        std::vector<std::pair<double, double>> pitches;  // (pitch, hand yaw)
        for (const auto& [count, py] : support) {
          bool apart = true;
          for (const auto& q : pitches) {
            apart =
                apart && std::hypot(q.first - py.first, q.second - py.second) >= 15 * kDeg - 1e-9;
          }
          if (apart) pitches.push_back(py);
          if (pitches.size() >= 2) break;
        }
        for (std::size_t pi = 0; pi < pitches.size(); ++pi) {
          const double pitch = pitches[pi].first;
          Candidate c = base;
          c.pitch_rad = pitch;
          c.hand_yaw_rad = pitches[pi].second;
          c.variant = static_cast<int>(100 * thumb_at_exit + 10 * (&tilt - tilts.data()) + pi);
          // The fingers' reach: each touch point as seen from the thumb's, in the hand frame.
          const Matrix3d R_HW = HandInWorld(c, R_HG).transpose();
          int reach = std::numeric_limits<int>::max();
          double miss = 0.0;
          for (int i = 1; i < n; ++i) {
            const auto ii = static_cast<std::size_t>(i);
            double mi = 0.0;
            reach = std::min(reach,
                             ReachCount(fingers[ii], R_HW * (c.touch_W[ii] - c.touch_W[0]), &mi));
            if (reach == 0) {
              miss = mi;
              break;
            }
          }
          if (reach == 0) {
            ++reach_rejected_;
            reach_miss_m_ = std::min(reach_miss_m_, miss);
            continue;
          }
          std::vector<ContactPoint> contacts;
          for (int i = 0; i < n; ++i) {
            const Vector3d nin = -c.normal_out_W[static_cast<std::size_t>(i)];
            contacts.push_back(
                {c.contact_W[static_cast<std::size_t>(i)], nin, nin.unitOrthogonal()});
          }
          c.antipodality = Antipodality(c);
          const double anti = c.antipodality;
          const double rho = geometry_.torque_scale_m();
          const double off_com = (mid - com_W_).norm() / rho;
          if (n >= 3) {
            QualityConfig qc;
            qc.friction = friction_;
            qc.torque_scale_m = rho;
            qc.center_of_mass_m = com_W_;
            qc.compute_volume = false;
            c.epsilon = CalcEpsilon(contacts, qc).epsilon;
            if (c.epsilon <= 0.0) {
              if (touch_contacts_) ++touch_account_.unclosed;
              continue;
            }
            c.rank = c.epsilon + 1e-3 * anti - 0.05 * off_com;
          } else {
            c.rank = anti - 0.5 * off_com;
          }
          // From above, a contact deep below the object's top puts the finger links along its
          // side: the depth below the top, in units of ρ, counts against it.
          if (approach == model::Approach::kTop) c.rank -= 0.3 * (height_m_ - mid.z()) / rho;
          // More ways to reach the pair (workspace sample pairs) rank a little higher: a
          // placement well inside the workspaces rather than at their edge.
          c.rank += 0.02 * std::min(1.0, reach / 200.0);
          out.push_back(std::move(c));
        }
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.rank > b.rank + 1e-12; });
  // Coarse to fine: which hand orientation about a line suits a hand (the thumb's end, the
  // approach's tilt, the hand's pitch) is not known in advance, and on a symmetric object every
  // line is alike. So the checks take the best line of every orientation class first, then the
  // second best of each, and so on.
  std::map<int, int> seen;
  std::vector<std::pair<int, std::size_t>> keyed;
  for (std::size_t i = 0; i < out.size(); ++i) {
    keyed.emplace_back(seen[out[i].variant]++, i);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Candidate> turns;
  turns.reserve(out.size());
  for (const auto& [round, i] : keyed) turns.push_back(std::move(out[i]));
  return turns;
}

std::vector<Candidate> Planner::GenerateCentreOfMass(const std::vector<int>& fingers,
                                                     model::Approach approach, const Matrix3d& R_HG,
                                                     double max_width_m, CentreAccount* account) {
  double r_max = 0.0;
  for (int f : fingers)
    r_max = std::max(r_max, hand_.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
  CentreOfMassChordQuery q;
  q.sphere_radius_m = r_max;
  q.max_width_m = std::max(1e-3, max_width_m);
  q.min_width_m = std::min(0.002, q.max_width_m);
  q.max_cone_angle_rad = 0.75 * std::atan(friction_);  // as FindPinchLines
  // The chords depend on the sphere and the widths only: found once per radius and width for
  // every form and approach that comes here.
  const Isometry3d X_OW = X_WO_.inverse();
  if (!centre_chords_O_ || centre_chords_radius_m_ != r_max ||
      centre_chords_width_m_ != q.max_width_m) {
    centre_chords_O_ = FindCentreOfMassChords(geometry_, X_OW * com_W_, q);
    centre_chords_radius_m_ = r_max;
    centre_chords_width_m_ = q.max_width_m;
  }
  std::vector<GraspLine> lines_W;
  for (const GraspLine& l : *centre_chords_O_) {
    GraspLine w = l;
    w.entry_O_m = X_WO_ * l.entry_O_m;
    w.exit_O_m = X_WO_ * l.exit_O_m;
    w.entry_normal_O = X_WO_.linear() * l.entry_normal_O;
    w.exit_normal_O = X_WO_.linear() * l.exit_normal_O;
    w.direction_O = X_WO_.linear() * l.direction_O;
    // The fingertip spheres 1 mm above the table at both ends (as SetLines).
    if ((w.entry_O_m + r_max * w.entry_normal_O).z() >= r_max + 0.001 &&
        (w.exit_O_m + r_max * w.exit_normal_O).z() >= r_max + 0.001) {
      lines_W.push_back(w);
    }
  }
  // GenerateLocal on these lines alone, with the contacts at rest.
  lines_W_.swap(lines_W);
  const std::size_t centre_lines = centre_lines_;
  centre_lines_ = 0;
  touch_contacts_ = true;
  touch_account_ = CentreAccount{};
  touch_account_.chords = static_cast<int>(lines_W_.size());
  for (const GraspLine& l : lines_W_) {
    const bool first = touch_account_.min_width_m == 0.0;
    touch_account_.min_width_m =
        first ? l.width_m : std::min(touch_account_.min_width_m, l.width_m);
    touch_account_.max_width_m = std::max(touch_account_.max_width_m, l.width_m);
  }
  // The form's own counts (its "no candidates" account) stay those of its pinch lines: this
  // pass has its own account.
  const int reach_rejected = reach_rejected_, unsupported = unsupported_;
  const double reach_miss_m = reach_miss_m_, unsupported_tilt_rad = unsupported_tilt_rad_;
  unsupported_tilt_rad_ = 0.0;
  std::vector<Candidate> out = GenerateLocal(fingers, approach, R_HG);
  touch_account_.beyond_reach = reach_rejected_;
  touch_account_.unsupported_tilt_rad = unsupported_tilt_rad_;
  touch_account_.sag_m = last_sag_m_;
  *account = touch_account_;
  reach_rejected_ = reach_rejected;
  reach_miss_m_ = reach_miss_m;
  unsupported_ = unsupported;
  unsupported_tilt_rad_ = unsupported_tilt_rad;
  touch_contacts_ = false;
  centre_lines_ = centre_lines;
  lines_W_.swap(lines_W);
  return out;
}

}  // namespace vsg::planner::internal
