// The planner's feasibility stage (planner/plan_stages.h): hand placements in the workspaces,
// the full check of a candidate (IK, collisions, back-offs, paths, the cage) and the hold rules.
#include "model/format.h"
#include "planner/plan_stages.h"
#include "planner/spring_load.h"

namespace vsg::planner::internal {

std::vector<Placement> Planner::Placements(const std::vector<int>& fingers,
                                           const std::vector<Vector3d>& d,
                                           const std::vector<Vector3d>& e,
                                           const std::vector<Vector3d>& out) const {
  const int n = static_cast<int>(fingers.size());
  // Hand base placement on the voxelised workspaces.
  const Workspace& thumb = workspace_[static_cast<std::size_t>(fingers[0])];
  std::vector<Placement> best;
  for (std::int64_t key : thumb.keys) {
    const Vector3d g = Workspace::Centre(key) - d[0];
    bool ok = true;
    for (int i = 1; i < n && ok; ++i) {
      ok = workspace_[static_cast<std::size_t>(fingers[static_cast<std::size_t>(i)])].Count27(
               g + d[static_cast<std::size_t>(i)]) > 0;
    }
    if (!ok) continue;
    int touch_min = 27, back_min = 27;
    for (int i = 0; i < n; ++i) {
      const Workspace& w =
          workspace_[static_cast<std::size_t>(fingers[static_cast<std::size_t>(i)])];
      touch_min = std::min(touch_min, w.Count27(g + d[static_cast<std::size_t>(i)]));
      back_min = std::min(back_min, w.Count27(g + e[static_cast<std::size_t>(i)]));
    }
    double travel = request_.preshape_clearance_m;
    for (int i = 0; i < n && travel > 0.0; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const Workspace& w = workspace_[static_cast<std::size_t>(fingers[ii])];
      double t = 0.0;
      while (t < travel - 1e-9) {
        const double next = std::min(travel, t + kVoxel_m);
        if (w.Count27(g + d[ii] + next * out[ii]) == 0) break;
        t = next;
      }
      travel = std::min(travel, t);
    }
    best.push_back({static_cast<double>(touch_min + back_min), travel, g});
  }
  return best;
}

// The workspace placements of c before Prioritised: each touch point d_i in H about the grasp
// centre, its back-off e_i 12 mm out along the normal and towards the palm, the outward normal.
std::vector<Placement> Planner::WorkspacePlacements(const Candidate& c,
                                                    const std::vector<int>& fingers,
                                                    const Matrix3d& R_HG) const {
  const int n = static_cast<int>(fingers.size());
  const Matrix3d R_HW = HandInWorld(c, R_HG).transpose();
  const Vector3d palm_H = -R_HG.col(2);
  std::vector<Vector3d> d(static_cast<std::size_t>(n)), e(static_cast<std::size_t>(n)),
      o(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    d[ii] = R_HW * (c.touch_W[ii] - c.c_W);
    o[ii] = R_HW * c.normal_out_W[ii];
    e[ii] = d[ii] + 0.012 * (o[ii] + 0.7 * palm_H).normalized();
  }
  return Placements(fingers, d, e, o);
}

std::vector<Placement> Planner::Placements(const Candidate& c, const std::vector<int>& fingers,
                                           const Matrix3d& R_HG) const {
  return Prioritised(c, HandInWorld(c, R_HG), WorkspacePlacements(c, fingers, R_HG));
}

double Planner::MaxTravel(const Candidate& c, const std::vector<int>& fingers,
                          const Matrix3d& R_HG) const {
  double best = 0.0;
  for (const Placement& p : WorkspacePlacements(c, fingers, R_HG)) {
    best = std::max(best, p.travel_m);
  }
  return best;
}

std::vector<Placement> Planner::Prioritised(const Candidate& c, const Matrix3d& R_WH,
                                            std::vector<Placement> all) const {
  // Only placements whose palm is above the table and out of the object (as in Check), at the
  // requested standoff if any: first the kTravelTries with the longest predicted fingertip
  // travel (the preshape opens widest there), then the best 4 x kPlacementsTried by depth
  // (well inside the workspaces), giving up after as many blocked ones.
  const Isometry3d X_OW = X_WO_.inverse();
  const PlacementRequest& pl = request_.placement;
  auto usable = [&](const Placement& p) {
    if (pl.standoff_m &&
        std::abs(Standoff(c, R_WH, p.g) - *pl.standoff_m) > pl.standoff_tolerance_m) {
      return false;
    }
    const Vector3d origin_W = c.c_W - R_WH * p.g;
    for (const Vector3d& b_H : palm_points_H_) {
      const Vector3d b_W = origin_W + R_WH * b_H;
      if (b_W.z() <= 0.0 || geometry_.Contains(X_OW * b_W)) return false;
    }
    return true;
  };
  std::stable_sort(all.begin(), all.end(),
                   [](const Placement& a, const Placement& b) { return a.depth > b.depth; });
  std::vector<Placement> by_travel = all;
  std::stable_sort(by_travel.begin(), by_travel.end(), [](const Placement& a, const Placement& b) {
    return a.travel_m > b.travel_m + 1e-9;
  });
  std::vector<Placement> kept;
  int blocked = 0;
  for (const Placement& p : by_travel) {
    if (static_cast<int>(kept.size()) >= kTravelTries || blocked >= 4 * kPlacementsTried) break;
    if (usable(p)) {
      kept.push_back(p);
      kept.back().by_travel = true;
    } else {
      ++blocked;
    }
  }
  const std::size_t travel_kept = kept.size();
  blocked = 0;
  for (const Placement& p : all) {
    bool listed = false;
    for (std::size_t k = 0; k < travel_kept; ++k) listed = listed || kept[k].g == p.g;
    if (listed) continue;
    if (usable(p)) {
      kept.push_back(p);
      if (static_cast<int>(kept.size() - travel_kept) >= 4 * kPlacementsTried) break;
    } else if (++blocked >= 4 * kPlacementsTried) {
      break;
    }
  }
  return kept;
}

std::optional<Feasible> Planner::Check(const Candidate& c, const std::vector<int>& fingers,
                                       const Matrix3d& R_HG, std::string* why, std::string* detail,
                                       const std::vector<Placement>* placements) {
  ++checked_;
  std::vector<Placement> own;
  const int n = static_cast<int>(fingers.size());
  const Matrix3d R_WH = HandInWorld(c, R_HG);
  const Matrix3d R_HW = R_WH.transpose();
  const Vector3d palm_H = -R_HG.col(2);
  std::vector<Vector3d> d(static_cast<std::size_t>(n)), e(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    d[ii] = R_HW * (c.touch_W[ii] - c.c_W);
    const Vector3d out_H = R_HW * c.normal_out_W[ii];
    e[ii] = d[ii] + 0.012 * (out_H + 0.7 * palm_H).normalized();
  }
  if (placements == nullptr) {
    std::vector<Vector3d> o(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      o[static_cast<std::size_t>(i)] = R_HW * c.normal_out_W[static_cast<std::size_t>(i)];
    }
    const std::vector<Placement> all = Placements(fingers, d, e, o);
    if (all.empty()) {
      *why =
          "no hand placement puts every touch point and its back-off in the finger workspaces "
          "(beyond the fingers' reach: a kinematic limit)";
      return std::nullopt;
    }
    own = Prioritised(c, R_WH, all);
    placements = &own;
  }
  // The placements in Prioritised's order (the widest-opening first), at least 3 mm apart:
  // kTravelTries + kPlacementsTried of them.
  std::vector<Vector3d> tries;
  std::size_t travel_tries = 0;  // the first ones, placed for their predicted travel
  for (const Placement& p : *placements) {
    bool far = true;
    for (const Vector3d& t : tries) far = far && (t - p.g).norm() >= 0.003;
    if (!far) continue;
    tries.push_back(p.g);
    if (p.by_travel) ++travel_tries;
    if (static_cast<int>(tries.size()) >= kPlacementsTried + kTravelTries) break;
  }
  const PlacementRequest& pl = request_.placement;
  if (tries.empty()) {
    *why =
        "every hand placement that reaches the touch points puts the palm in the table or "
        "the object";
    return std::nullopt;
  }
  CollisionQuery touching;
  for (int fi : fingers) touching.contact_fingers[static_cast<std::size_t>(fi)] = true;
  touching.contact_tolerance_m = kTouchGapTolerance_m;
  CollisionQuery none;
  none.stop_at_first = true;
  // A placement whose IK misses one fingertip by a few millimetres is tried again moved by that
  // miss (the other fingers usually have the slack): the workspace voxels are coarser than the
  // reach. At most 3 x kPlacementsTried placements in all.
  std::optional<Feasible> first_feasible;
  for (std::size_t ti = 0; ti < tries.size(); ++ti) {
    Vector3d g = tries[ti];
    // A requested standoff exactly: the placement moved along the approach onto it.
    if (pl.standoff_m) g += (*pl.standoff_m - Standoff(c, R_WH, g)) * (R_HW * c.R_WG.col(2));
    Feasible f;
    f.c = c;
    f.q_touch = q_mid_;
    f.X_WH.linear() = R_WH;
    f.X_WH.translation() = c.c_W - R_WH * g;
    const Isometry3d X_HW = f.X_WH.inverse();
    double residual = 0.0;
    bool reached = true;
    double miss_m = std::numeric_limits<double>::infinity();
    int miss_finger = -1;
    Vector3d miss_H = Vector3d::Zero();
    for (int i = 0; i < n && reached; ++i) {
      const int fi = fingers[static_cast<std::size_t>(i)];
      const Workspace& w = workspace_[static_cast<std::size_t>(fi)];
      const Vector3d target = g + d[static_cast<std::size_t>(i)];
      const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(fi)];
      // A finger with more coordinates than its 3-D target has a family of solutions: IK from
      // the nearest workspace samples in turn, the first whose links stay out of the object and
      // the table wins (else the first that converged).
      std::vector<int> seeds = w.NearestK(target, fg.num_coordinates > 3 ? 12 : 1);
      if (seeds.empty()) seeds.push_back(-1);
      std::optional<IkResult> first;
      bool free = false;
      for (int s : seeds) {
        HandVector seed = f.q_touch;
        if (s >= 0) {
          seed.segment(fg.first_coordinate, fg.num_coordinates) =
              w.q[static_cast<std::size_t>(s)].segment(fg.first_coordinate, fg.num_coordinates);
        }
        IkResult r = ik_.SolveFinger(fi, target, seed);
        // The solver aims 10x tighter than the request; a residual within the request's
        // ik_tolerance_m is a reached touch point.
        if (r.status != IkStatus::kConverged && r.residual_m > request_.ik_tolerance_m) {
          if (r.residual_m < miss_m) {
            miss_m = r.residual_m;
            miss_finger = fi;
            miss_H = ik_.CalcSphereCentre(fi, r.q) - target;
          }
          continue;
        }
        if (seeds.size() == 1) {
          first = std::move(r);
          break;
        }
        CollisionQuery mine = touching;
        const CollisionReport report = checker_.CheckCollision(r.q, f.X_WH, X_WO_, mine);
        free = std::none_of(report.pairs.begin(), report.pairs.end(),
                            [&](const CollisionPair& p) { return p.finger == fi; });
        if (!first || free) first = std::move(r);
        if (free) break;
      }
      reached = first.has_value();
      if (!reached) break;
      residual = std::max(residual, first->residual_m);
      f.q_touch.segment(fg.first_coordinate, fg.num_coordinates) =
          first->q.segment(fg.first_coordinate, fg.num_coordinates);
    }
    if (!reached) {
      if (miss_finger >= 0 && miss_m < 0.006 && tries.size() < 3 * kPlacementsTried) {
        // g is the grasp centre in H: moving it by the miss moves every target by it.
        tries.push_back(g + miss_H);
      }
      *why = "the IK does not reach every touch point";
      if (detail != nullptr && miss_finger >= 0) {
        *detail = "IK miss " + Mm(miss_m) + " mm for the " +
                  hand_.fingers()[static_cast<std::size_t>(miss_finger)].name + " at yaw " +
                  model::FormatFixed(c.yaw_rad / kDeg, 0) + " deg, pitch " +
                  model::FormatFixed(c.pitch_rad / kDeg, 0) + " deg, " + Mm(c.height_m) +
                  " mm high";
      }
      continue;
    }
    f.ik_residual_m = residual;
    // Park the other fingers: the first option that leaves the touch configuration free.
    std::vector<int> others;
    for (int k = 0; k < hand_.num_fingers(); ++k) {
      if (std::find(fingers.begin(), fingers.end(), k) == fingers.end()) others.push_back(k);
    }
    bool parked = others.empty();
    for (int option = 0; option < 4 && !parked; ++option) {
      HandVector q = f.q_touch;
      for (int k : others) {
        const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(k)];
        const int k0 = fg.first_coordinate;
        for (int j = k0; j < k0 + fg.num_coordinates; ++j) {
          q[j] = option == 1 ? ik_.upper_limits()[j] : ik_.lower_limits()[j];
        }
        if (option == 1 || fg.num_coordinates < 2) continue;
        if (option == 2) {
          q[k0] = q_mid_[k0];
          continue;
        }
        // Option 0: the abduction (first coordinate) at the limit that puts the sphere farther
        // from the object's axis; option 3: at the other limit.
        std::array<double, 2> dist{};
        for (int side = 0; side < 2; ++side) {
          HandVector qq = q;
          qq[k0] = side == 0 ? ik_.lower_limits()[k0] : ik_.upper_limits()[k0];
          const Vector3d p = f.X_WH * ik_.CalcSphereCentre(k, qq);
          dist[static_cast<std::size_t>(side)] = std::hypot(p.x() - com_W_.x(), p.y() - com_W_.y());
        }
        const bool upper = (dist[1] > dist[0]) == (option == 0);
        q[k0] = upper ? ik_.upper_limits()[k0] : ik_.lower_limits()[k0];
      }
      if (!checker_.CheckCollision(q, f.X_WH, X_WO_, touching).in_collision()) {
        f.q_touch = q;
        parked = true;
        for (int k : others) f.parked.push_back(hand_.fingers()[static_cast<std::size_t>(k)].name);
      }
    }
    if (!parked) {
      // Finger by finger from the workspace samples: the fingertip high above the table and far
      // from the object's vertical axis first (a long straight finger would reach the table,
      // a curled one the object), the first whose links stay free.
      HandVector q = f.q_touch;
      bool all = true;
      for (int k : others) {
        const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(k)];
        const Workspace& w = workspace_[static_cast<std::size_t>(k)];
        std::vector<std::pair<double, int>> order;
        for (std::size_t i = 0; i < w.p_H.size(); ++i) {
          const Vector3d p = f.X_WH * w.p_H[i];
          order.emplace_back(-(p.z() + std::hypot(p.x() - com_W_.x(), p.y() - com_W_.y())),
                             static_cast<int>(i));
        }
        const std::size_t keep = std::min<std::size_t>(order.size(), 12);
        std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep),
                          order.end());
        bool ok = false;
        for (std::size_t i = 0; i < keep && !ok; ++i) {
          HandVector qq = q;
          qq.segment(fg.first_coordinate, fg.num_coordinates) =
              w.q[static_cast<std::size_t>(order[i].second)].segment(fg.first_coordinate,
                                                                     fg.num_coordinates);
          const CollisionReport report = checker_.CheckCollision(qq, f.X_WH, X_WO_, touching);
          ok = std::none_of(report.pairs.begin(), report.pairs.end(),
                            [&](const CollisionPair& p) { return p.finger == k; });
          if (ok) q = qq;
        }
        all = all && ok;
      }
      if (all && !checker_.CheckCollision(q, f.X_WH, X_WO_, touching).in_collision()) {
        f.q_touch = q;
        parked = true;
        for (int k : others) f.parked.push_back(hand_.fingers()[static_cast<std::size_t>(k)].name);
      }
    }
    if (!parked) {
      const CollisionReport report = checker_.CheckCollision(f.q_touch, f.X_WH, X_WO_, touching);
      *why = "at the contacts " + (report.pairs.empty() ? std::string("a parked finger collides")
                                                        : Describe(hand_, report.pairs.front()));
      continue;
    }
    {
      CollisionQuery gaps = touching;
      const CollisionReport report = checker_.CheckCollision(f.q_touch, f.X_WH, X_WO_, gaps);
      bool gaps_ok = true;
      for (int fi : fingers) {
        gaps_ok = gaps_ok && std::abs(report.fingertip_gap_m[static_cast<std::size_t>(fi)]) <=
                                 kTouchGapTolerance_m;
      }
      if (!gaps_ok) {
        *why = "a fingertip sphere does not touch the mesh at its contact";
        continue;
      }
    }
    {
      const FingerClearanceReport fc = checker_.CalcFingerClearance(f.q_touch);
      if (fc.distance_m < request_.min_finger_clearance_m) {
        *why = "at the contacts two fingers are closer than " +
               Mm(request_.min_finger_clearance_m) + " mm (" + Describe(hand_, fc) + ")";
        continue;
      }
      f.finger_clearance_m = fc.distance_m;
    }
    // Preshape: every participating fingertip sphere backs off from its touch point along the
    // contact normal (tilted towards the palm only when the normal line is blocked) up to
    // preshape_clearance_m, as far as the IK, the joint limits and the links allow.
    f.q_pre = f.q_touch;
    bool backed = true;
    for (int i = 0; i < n && backed; ++i) {
      const int fi = fingers[static_cast<std::size_t>(i)];
      const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(fi)];
      const Vector3d touch_H = X_HW * c.touch_W[static_cast<std::size_t>(i)];
      const Vector3d out_H = X_HW.linear() * c.normal_out_W[static_cast<std::size_t>(i)];
      double best_b = 0.0, best_t = 0.0;
      std::string best_stop;
      HandVector best_q = f.q_touch;
      FingerJointPath best_path;
      const double target = request_.preshape_clearance_m;
      for (double tilt : {0.0, 15.0, 30.0, 50.0}) {
        const Vector3d dir =
            (std::cos(tilt * kDeg) * out_H + std::sin(tilt * kDeg) * palm_H).normalized();
        HandVector q = f.q_pre;
        double reached_b = 0.0;
        HandVector reached_q = q;
        std::string stop = "reached";
        int step = 0;
        const int steps = static_cast<int>(std::ceil(target / kBackOffStep_m - 1e-9));
        for (int k = 1; k <= steps; ++k) {
          const double b = std::min(target, k * kBackOffStep_m);
          const IkResult r = march_.SolveFinger(fi, touch_H + b * dir, q);
          if (r.status != IkStatus::kConverged) {
            stop = "joint limits";
            break;
          }
          const double jump =
              (r.q - q).segment(fg.first_coordinate, fg.num_coordinates).cwiseAbs().maxCoeff();
          if (jump > request_.fingertip_paths.max_joint_jump_rad) {
            stop = "an IK branch change";
            break;
          }
          q = r.q;
          if ((++step % 4 == 0 || k == steps) &&
              checker_.CheckCollision(q, f.X_WH, X_WO_, touching).in_collision()) {
            stop = "a link meeting the object or the table";
            break;
          }
          reached_b = b;
          reached_q = q;
        }
        if (reached_b > 0.0 &&
            checker_.CheckCollision(reached_q, f.X_WH, X_WO_, touching).in_collision()) {
          reached_b = 0.0;  // the last unchecked steps collided: give up this tilt
          stop = "a link meeting the object or the table";
        }
        if (reached_b > best_b + 1e-9) {
          best_b = reached_b;
          best_t = tilt;
          best_q = reached_q;
          best_stop = stop;
        }
        if (best_b >= target - 1e-9) break;
      }
      if (open_in_joint_space_ && best_b < target - 1e-9) {
        // The straight normal line leaves the finger's workspace within a few millimetres
        // when the finger works near the edge of its abduction range: the fingertip can only
        // move along its flexion arcs there. Open the finger in joint space instead: steps
        // along J_Sᵀ u (u the outward direction from the contact, blended with the direction
        // the fingertip has already moved), joints at a limit held, as a hand opens before a
        // grasp. The back-off is the fingertip's distance from its touch point; the opening
        // stops when the fingertip no longer moves mostly outwards (its displacement more than
        // 60 deg from the contact normal), so the object still lies ahead of the fingertip.
        const JointOpening open = OpenFingerInJointSpace(
            fi, f.q_pre, touch_H, out_H, f.X_WH.linear().transpose() * Vector3d::UnitZ(), target);
        if (open.back_off_m > best_b + 1e-9 &&
            !checker_.CheckCollision(open.q, f.X_WH, X_WO_, touching).in_collision()) {
          best_b = open.back_off_m;
          best_t = -1.0;  // joint-space opening, no straight line
          best_q = open.q;
          best_stop = open.stop;
          best_path.assign(open.path.rbegin(), open.path.rend());
        }
      }
      if (best_b < request_.min_back_off_m) {
        *why = "finger '" + fg.name + "' cannot back off " + Mm(request_.min_back_off_m) +
               " mm from its contact";
        backed = false;
        break;
      }
      f.q_pre.segment(fg.first_coordinate, fg.num_coordinates) =
          best_q.segment(fg.first_coordinate, fg.num_coordinates);
      f.back_off_m.push_back(best_b);
      f.tilt_deg.push_back(best_t);
      f.back_off_limit.push_back(best_b >= target - 1e-9 ? "" : best_stop);
      f.opening_paths.push_back(std::move(best_path));
    }
    if (backed) {
      const FingerClearanceReport fc = checker_.CalcFingerClearance(f.q_pre);
      if (fc.distance_m < request_.min_finger_clearance_m) {
        *why = "at the preshape two fingers are closer than " +
               Mm(request_.min_finger_clearance_m) + " mm (" + Describe(hand_, fc) + ")";
        continue;
      }
      f.finger_clearance_m = std::min(f.finger_clearance_m, fc.distance_m);
    }
    if (!backed) continue;
    // The preshaped hand at the grasp pose and along the arm's straight approach.
    const Vector3d arm_dir_W = c.R_WG.col(2);
    Isometry3d X_WH_start = f.X_WH;
    X_WH_start.translation() -= request_.arm_approach_distance_m * arm_dir_W;
    const std::array<HandWaypoint, 2> arm{HandWaypoint{f.q_pre, X_WH_start},
                                          HandWaypoint{f.q_pre, f.X_WH}};
    const PathCheckResult arm_check =
        checker_.CheckPath(arm, X_WO_, none, request_.fingertip_paths.resolution);
    samples_ += arm_check.samples_checked;
    if (!arm_check.collision_free) {
      *why = "the preshaped hand collides during the arm approach: " +
             Describe(hand_, arm_check.report.pairs.front());
      continue;
    }
    f.clearance_m = checker_.CalcMinimumDistance(f.q_pre, f.X_WH, X_WO_).distance_m;
    ApproachConfig paths_config = request_.fingertip_paths;
    if (open_in_joint_space_ && paths_config.joint_path_spacing_m <= 0.0)
      paths_config.joint_path_spacing_m = kJointPathSpacing_m;
    // A finger opened in joint space closes along its opening reversed: continuous by
    // construction, in the contact configuration's IK branch, ending exactly in it.
    f.paths = PlanFingertipApproach(checker_, march_, fingers, f.q_pre, f.q_touch, f.X_WH, X_WO_,
                                    f.opening_paths, paths_config);
    samples_ += f.paths.samples_checked;
    if (!f.paths.solved) {
      *why = f.paths.message;
      continue;
    }
    f.opening_m = std::numeric_limits<double>::infinity();
    for (int i = 1; i < n; ++i) {
      f.opening_m = std::min(f.opening_m, (f.paths.paths[0].front().p_H_m -
                                           f.paths.paths[static_cast<std::size_t>(i)].front().p_H_m)
                                              .norm());
    }
    CageTolerance(&f, fingers);
    // A placement chosen for its predicted travel is compared with the first of the
    // depth-ordered ones that works too (the prediction is on voxels; the preshape's IK, joint
    // limits and links decide): the larger predicted tolerance wins.
    if (!first_feasible && ti < travel_tries && travel_tries < tries.size()) {
      first_feasible = std::move(f);
      ti = travel_tries - 1;
      continue;
    }
    if (first_feasible && PredictedTolerance(*first_feasible) >= PredictedTolerance(f)) {
      return first_feasible;
    }
    return f;
  }
  return first_feasible;
}

void Planner::CageTolerance(Feasible* f, const std::vector<int>& fingers) const {
  const Isometry3d X_OW = X_WO_.inverse();
  const Vector3d a = f->c.R_WG.col(2);  // arm travel direction
  // The object's position errors are horizontal (it stands on the table): from above the
  // directions perpendicular to the approach, from the side the grasp frame's horizontal x_G and
  // the approach itself (y_G is vertical there).
  const Vector3d x = f->c.R_WG.col(0);
  const Vector3d y = f->c.approach == model::Approach::kSide ? a : Vector3d(f->c.R_WG.col(1));
  double min_tol = kMaxCage_m, sum = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double phi = 2 * std::numbers::pi * k / 8;
    const Vector3d e = std::cos(phi) * x + std::sin(phi) * y;       // object shift direction
    const Vector3d side = Vector3d::UnitZ().cross(e).normalized();  // horizontal, across e
    double tol = kMaxCage_m;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      const double r = hand_.fingers()[static_cast<std::size_t>(fingers[i])].sphere_radius_m;
      const Vector3d s_W = f->X_WH * f->paths.paths[i].front().p_H_m;
      for (int j = 0; j <= 4; ++j) {
        const Vector3d p = s_W - (request_.arm_approach_distance_m * j / 4.0) * a;
        const std::array<std::pair<Vector3d, double>, 3> rays{
            std::pair{p, r}, std::pair{Vector3d(p + r * side), 0.0},
            std::pair{Vector3d(p - r * side), 0.0}};
        for (const auto& [o, shrink] : rays) {
          const std::optional<RayHit> hit =
              geometry_.CastRay(X_OW * o, X_OW.linear() * (-e), kMaxCage_m + r);
          if (hit) tol = std::min(tol, std::max(0.0, hit->distance_m - shrink));
        }
      }
    }
    min_tol = std::min(min_tol, tol);
    sum += tol;
  }
  f->cage_min_m = min_tol;
  f->cage_mean_m = sum / 8;
}

// The grip a candidate's springs give (the plan's: the larger of CalcGripForce and the
// friction-cone hold rule CalcHoldGripForce, springs.h) and whether it holds the weight with
// its moment about the centre of mass (hold.h): the normal force at each contact is the
// springs' pull along its normal (per newton of spring force the thumb gets −Σ u_i, finger i
// u_i, a finger whose spring line leaves its friction cone slides off and gets none, as in
// CalcHoldCapacity), times that grip. Two contacts leave the object free to turn about their
// line. Returns the hold factor (≥ 1: held), 0 when the springs push no contact up.
struct HoldCheck {
  double factor{0.0};
  double grip_N{0.0};
  int sliding{0};  // fingers whose spring line leaves their friction cone (they hold nothing)
};
HoldCheck CheckHold(const std::vector<Vector3d>& touch_W, const std::vector<Vector3d>& contact_W,
                    const std::vector<Vector3d>& normal_out_W, const SpringRequest& sr, double mu,
                    double mass_kg, const Vector3d& com_W) {
  const std::size_t n = touch_W.size();
  std::vector<Vector3d> normals_in(n);
  for (std::size_t k = 0; k < n; ++k) normals_in[k] = -normal_out_W[k];
  HoldCheck out;
  for (std::size_t i = 1; i < n; ++i) {
    const Vector3d u = (touch_W[0] - touch_W[i]).normalized();
    const double a = u.dot(normals_in[i]);
    if (a <= 0.0 || (u - a * normals_in[i]).norm() > mu * a) ++out.sliding;
  }
  try {
    out.grip_N =
        std::max(CalcGripForce(sr, static_cast<int>(n), mu, mass_kg),
                 CalcHoldGripForce(sr, touch_W, normals_in, Vector3d::UnitZ(), mu, mass_kg));
  } catch (const std::invalid_argument&) {
    return out;  // no contact can push the object up
  }
  std::vector<Vector3d> f(n, Vector3d::Zero());
  for (std::size_t i = 1; i < n; ++i) {
    const Vector3d u = (touch_W[0] - touch_W[i]).normalized();
    const double a = u.dot(normals_in[i]);
    if (a <= 0.0 || (u - a * normals_in[i]).norm() > mu * a) continue;
    f[i] = u;
    f[0] -= u;
  }
  HoldQuery q;
  q.points_m = contact_W;
  q.normals_in = normals_in;
  for (std::size_t k = 0; k < n; ++k) {
    q.max_normal_N.push_back(std::max(0.0, f[k].dot(normals_in[k])) * out.grip_N);
  }
  q.center_of_mass_m = com_W;
  q.weight_N = mass_kg * model::kStandardGravity_m_per_s2;
  q.friction = mu;
  out.factor = CalcHoldFactor(q).factor;
  return out;
}

// A 2-finger pinch's largest turn about its line [deg]: two point contacts (no torsional
// friction) let the object turn about the line through them until its centre of mass hangs
// below it; the turn is the angle of the centre of mass, seen from the line, from straight
// down (180 deg with the centre of mass straight above the line).
constexpr double kMaxPinchTurn_deg = 20.0;  // a chosen limit (see HoldRule), not a physical one

// The planner's hold rules for a candidate: "" when it passes, else the rule (a fixed text) and
// in *detail its numbers.
std::string HoldRule(const Candidate& c, const SpringRequest& sr, double mu, double mass_kg,
                     const Vector3d& com_W, std::string* detail, bool spring_load) {
  const std::size_t n = c.contact_W.size();
  if (n == 2) {
    // The turn of the object about the pinch line until its centre of mass hangs below it. A
    // lying object pinched across at its centre's height turns up to 90 deg (the lying marker,
    // measured: it swung 60 deg into the table in the lift, the DLR/HIT II's arm stalled), an
    // object whose centre of mass lies above the line turns over. The limit is the planner's
    // choice of what a lift may shake the object by.
    const Vector3d u = (c.contact_W[1] - c.contact_W[0]).normalized();
    Vector3d r = com_W - c.contact_W[0];
    r -= r.dot(u) * u;  // from the line to the centre of mass, across the line
    Vector3d down(0, 0, -1);
    down -= down.dot(u) * u;
    if (down.norm() > 1e-6 && r.norm() > 1e-4) {
      const double turn =
          std::acos(std::clamp(r.normalized().dot(down.normalized()), -1.0, 1.0)) / kDeg;
      if (turn > kMaxPinchTurn_deg) {
        *detail = "the centre of mass lies " + Mm(r.norm()) + " mm from the line, " +
                  model::FormatFixed(turn, 0) + " deg from straight below it, more than " +
                  model::FormatFixed(kMaxPinchTurn_deg, 0) + " deg";
        return "a 2-finger pinch whose line is not above the centre of mass: the object turns "
               "about the line (point contacts)";
      }
    }
  }
  // The moment with 3+ fingers only for the pinch-line candidates, which lie anywhere on the
  // object (a mug's handle: measured, the 3-finger handle grasp met the force rule, held 0.65 x
  // the weight with its moment and dropped); the candidates about the vertical centroid axis
  // surround it, and their hold stays the force rule's (the paper's 5-finger spray-bottle grasp,
  // fingers 8 mm apart in height, lifts in simulation though this model of the springs' normal
  // forces gives it 0.09-0.3).
  if (n >= 3 && !c.local) return "";
  const HoldCheck h = CheckHold(c.touch_W, c.contact_W, c.normal_out_W, sr, mu, mass_kg, com_W);
  if (h.factor < 1.0) {
    const std::string sliding = std::to_string(h.sliding) + " of " + std::to_string(n - 1) +
                                " fingers' spring lines to the thumb outside their friction cones";
    if (!(h.grip_N > 0.0)) {
      // CalcHoldGripForce found no grip that holds: not a grip of 0 N.
      *detail = "no grip holds: the springs push no contact up by friction (" + sliding +
                ": those tips slide off and push nothing)";
    } else {
      *detail = "friction holds " + model::FormatFixed(h.factor, 2) + " x the weight at the grip " +
                model::FormatG(h.grip_N, 3) + " N per thumb spring" +
                (h.sliding > 0 ? " (" + sliding + ")" : std::string());
    }
    return "the grip does not hold the weight with its moment about the centre of mass at "
           "these contacts (friction cones)";
  }
  // The contact forces the executor gives (spring_load.h): each spring's pull along its line
  // plus each contact's share of the weight through the fingertips' equal height impedances,
  // not the best ones the program above may choose. A contact whose force leaves its cone
  // slides in the lift (measured: the Allegro's 4-finger grasp of the YCB cracker box, the
  // index at 127 % by this model; in simulation it slid at its cone from the lift's start,
  // 16.7 mm up the box, and the box settled 10.8 mm in the fingers, past the 10 mm slip
  // tolerance). Asked of the same candidates as the moment above (2 fingers and the
  // pinch-line candidates).
  if (!spring_load) return "";
  SpringLoadQuery lq;
  lq.touch_m = c.touch_W;
  lq.points_m = c.contact_W;
  for (const Vector3d& no : c.normal_out_W) lq.normals_in.push_back(-no);
  lq.spring_force_N.assign(n - 1, h.grip_N);
  lq.center_of_mass_m = com_W;
  lq.weight_N = mass_kg * model::kStandardGravity_m_per_s2;
  lq.friction = mu;
  const SpringLoadResult load = CalcSpringLoadFriction(lq);
  if (load.max_use > 1.0) {
    const auto w = static_cast<std::size_t>(load.worst);
    const std::string need =
        std::isfinite(load.friction_use[w])
            ? "needs " + model::FormatFixed(100.0 * load.friction_use[w], 0) + " %"
            : "is not pressed by its force (normal part " + model::FormatG(load.normal_N[w], 3) +
                  " N), more than 100 %";
    *detail = "contact " + std::to_string(load.worst + 1) + " of " + std::to_string(n) +
              " (thumb first) " + need + " of its friction cone (mu " + model::FormatG(mu, 3) +
              "): its spring's pull " +
              model::FormatFixed(100.0 * load.squeeze_friction_use[w], 0) +
              " % before the lift, with its share " + model::FormatG(load.vertical_N[w], 3) +
              " N of the weight " + model::FormatG(lq.weight_N, 3) + " N at the grip " +
              model::FormatG(h.grip_N, 3) + " N per thumb spring";
    return kSpringLoadRule;
  }
  return "";
}

// The joint-torque hold rule at a reachable grasp (hold.h CalcJointLimitedHoldFactor at the
// touch configuration): the fingertips must be able to hold the weight with its moment at
// these contacts within their joint effort limits, pushing along any direction their joints
// allow and with friction. Below 1 × the weight no grip of these fingers holds the object here
// (a physical bound, not a margin); the margin the plan keeps above 1 is the springs' business
// (the grip safety factor, lowered to this factor when it is less: Plan's springs). Sets
// f->joint_hold_factor; false with the rule and its numbers when it fails.
bool JointHoldRule(const model::Hand& hand, const std::vector<int>& fingers, double mass_kg,
                   double mu, const Vector3d& com_W, Feasible* f, std::string* why,
                   std::string* detail) {
  model::HandKinematics kin(hand);
  kin.Update(f->q_touch);
  std::vector<Vector3d> normals_in;
  for (const Vector3d& n : f->c.normal_out_W) normals_in.push_back(-n);
  const double weight_N = mass_kg * model::kStandardGravity_m_per_s2;
  // The moment as HoldRule takes it: with 3+ fingers only for the pinch-line candidates (the
  // axis candidates surround the centre of mass; HoldRule says why).
  const bool moment = fingers.size() == 2 || f->c.local;
  f->joint_hold_factor = CalcJointLimitedHoldFactor(kin, fingers, f->X_WH.linear(), f->c.contact_W,
                                                    normals_in, com_W, weight_N, mu, moment)
                             .factor;
  if (f->joint_hold_factor >= 1.0) return true;
  *why =
      "the fingertips' joint torque limits cannot hold the weight at these contacts (friction "
      "cones, J^T at the touch configuration)";
  *detail = "at most " + model::FormatFixed(f->joint_hold_factor, 2) + " x the weight " +
            model::FormatG(weight_N, 3) + " N, mu " + model::FormatG(mu, 3);
  return false;
}

// The thumb springs' rule at a reachable grasp (grip_fit.h FitThumbSprings): the grip the plan
// would give these contacts must fit the fingertips' force limits along the springs at the
// contact configuration (ChooseThumbStiffness's rule, the one the plan's spring design applies),
// asked of every reachable grasp instead of the chosen one alone. false with the rule and its
// numbers when it fails.
bool SpringsFitRule(const model::Hand& hand, const std::vector<int>& fingers,
                    const SpringRequest& sr, double mass_kg, double mu, const Feasible& f,
                    std::string* why, std::string* detail) {
  // Every field given (designated): g++ 12 at -O1 with the sanitizers reports the default
  // X_WH's Identity() as maybe-uninitialized when it is built and then overwritten.
  const GripFitQuery q{.fingers = fingers,
                       .q_touch = f.q_touch,
                       .X_WH = f.X_WH,
                       .touch_W = f.c.touch_W,
                       .normals_out_W = f.c.normal_out_W,
                       .friction = mu,
                       .mass_kg = mass_kg};
  const GripFit fit = FitThumbSprings(hand, sr, q);
  if (fit.stiffness.ok) return true;
  *why = "the thumb springs' grip does not fit the fingertip force limits at these contacts";
  *detail = fit.stiffness.why;
  return false;
}

JointOpening Planner::OpenFingerInJointSpace(int fi, const HandVector& q0, const Vector3d& touch_H,
                                             const Vector3d& out_H, const Vector3d& up_H,
                                             double target_m) {
  // 0.01 rad: the largest coordinate change per step, well inside the paths' 0.15 rad
  // max_joint_jump_rad, so the opening is one continuous joint motion; 400 steps span 4 rad.
  constexpr double kStep_rad = 0.01;
  constexpr int kMaxSteps = 400;
  // cos 60 deg: the fingertip's displacement must stay within 60 deg of the outward normal.
  constexpr double kMinOutward = 0.5;
  // How far below its contact height a fingertip may start: half its sphere radius, so the
  // closing path sweeps at about the contact height, rising less than r/2 over the back-off
  // (4.7 mm over 35 mm, 8 deg, on the DLR/HIT II) instead of touching low and lifting the
  // object's edge (PlanTest.PreshapeOpensWideAlongTheClosingDirection).
  const double kMaxBelow_m = 0.5 * hand_.fingers()[static_cast<std::size_t>(fi)].sphere_radius_m;
  const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(fi)];
  const int c0 = fg.first_coordinate, nc = fg.num_coordinates;
  // The opening keeps 0.03 rad inside the joint limits (or where the contact configuration
  // already is, if nearer): a path along a limit lies on the workspace boundary, where the
  // executor's Cartesian tracking and the IK that checks the written path are ill-conditioned
  // (the chords of the written points leave the workspace).
  constexpr double kLimitMargin_rad = 0.03;
  HandVector lo = ik_.lower_limits(), hi = ik_.upper_limits();
  for (int j = 0; j < nc; ++j) {
    const int cj = c0 + j;
    lo[cj] = std::min(lo[cj] + kLimitMargin_rad, q0[cj]);
    hi[cj] = std::max(hi[cj] - kLimitMargin_rad, q0[cj]);
  }
  JointOpening r{q0, 0.0, "joint limits", {q0}};
  HandVector q = q0;
  for (int k = 0; k < kMaxSteps; ++k) {
    kin_.Update(q);
    const Vector3d d = kin_.p_HS(fi) - touch_H;
    const double b = d.norm();
    Vector3d u = b > 1e-6 ? (out_H + d / b).normalized() : out_H;
    // Never from below the contact: the closing path is to sweep at the contact height (a
    // fingertip rising to its contact touches low and lifts the object's edge). Below it,
    // the downward part of u is dropped and an upward one added.
    if (d.dot(up_H) < 0.0) u = (u - std::min(0.0, u.dot(up_H)) * up_H + 0.5 * up_H).normalized();
    Eigen::VectorXd g = kin_.J_S(fi).transpose() * u;
    for (int j = 0; j < nc; ++j) {
      const int cj = c0 + j;
      if ((q[cj] <= lo[cj] + 1e-9 && g[j] < 0.0) || (q[cj] >= hi[cj] - 1e-9 && g[j] > 0.0))
        g[j] = 0.0;
    }
    const double g_max = g.cwiseAbs().maxCoeff();
    if (g_max < 1e-9) break;  // every useful joint at a limit
    HandVector qn = q;
    for (int j = 0; j < nc; ++j) {
      const int cj = c0 + j;
      qn[cj] = std::clamp(q[cj] + kStep_rad * g[j] / g_max, lo[cj], hi[cj]);
    }
    kin_.Update(qn);
    const Vector3d dn = kin_.p_HS(fi) - touch_H;
    const double bn = dn.norm();
    if (bn <= b + 1e-7) break;  // no further outwards within the limits
    if (dn.dot(up_H) < -kMaxBelow_m) {
      r.stop = "the fingertip going below the contact height";
      break;
    }
    if (out_H.dot(dn) < kMinOutward * bn) {
      r.stop = "the fingertip turning more than 60 deg from the contact normal";
      break;
    }
    if (bn >= target_m) {
      // Land on the target: bisect the step (the distance grows along it) and keep the end
      // at or just beyond target_m (40 halvings of a ~1 mm fingertip step: < 1e-12 m).
      double lo_s = 0.0, hi_s = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo_s + hi_s);
        HandVector qm = q;
        qm.segment(c0, nc) += mid * (qn - q).segment(c0, nc);
        kin_.Update(qm);
        ((kin_.p_HS(fi) - touch_H).norm() >= target_m ? hi_s : lo_s) = mid;
      }
      r.q = q;
      r.q.segment(c0, nc) += hi_s * (qn - q).segment(c0, nc);
      r.back_off_m = target_m;
      r.stop.clear();
      r.path.push_back(r.q);
      break;
    }
    q = qn;
    r.q = q;
    r.back_off_m = bn;
    r.path.push_back(q);
  }
  return r;
}

}  // namespace vsg::planner::internal
