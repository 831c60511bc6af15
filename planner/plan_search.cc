// The planner's search (planner/plan_stages.h): candidates of each finger form from each
// approach side checked within budgets, the feasible ones ranked, the best chosen.
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

ArmTransit PlanTransitToApproach(Planner& planner, const model::Hand& hand,
                                 const PlanRequest& request, const Isometry3d& X_WH_grasp,
                                 const Vector3d& approach_W, const HandVector& q_pre) {
  Isometry3d X_goal = X_WH_grasp;
  X_goal.translation() -= request.arm_approach_distance_m * approach_W;
  Isometry3d X_start = X_goal;
  X_start.translation().z() += request.transit_rise_m;
  if (request.arm_start_position_W_m) X_start.translation() = *request.arm_start_position_W_m;
  if (request.arm_start_orientation_W) {
    X_start.linear() = request.arm_start_orientation_W->normalized().toRotationMatrix();
  }
  const HandVector q = q_pre.cwiseMax(hand.lower_limits()).cwiseMin(hand.upper_limits());
  return PlanArmTransit(planner.checker(), q, X_start, X_goal, planner.X_WO(), request.arm_transit);
}

namespace {

// One finger form's search from one approach side: the candidates about the vertical axis
// through the centroid (none for a part grasp) and from the object's pinch lines, alternating,
// each list best first, then (the last 3+-finger form only, when nothing else is feasible) the
// chords through the centre of mass; each candidate through the cheap screens (workspace
// placement, the hold with its moment, a pinch's margin) before the full check (IK,
// collisions, paths: Planner::Check), the joint-torque and spring rules and the arm's transit.
class ApproachSearch {
 public:
  ApproachSearch(Planner& planner, const model::Hand& hand, const model::Object& object,
                 const PlanRequest& request, const FingerFormChoice& form, SearchOutcome* out)
      : planner_(planner),
        hand_(hand),
        object_(object),
        request_(request),
        form_(form),
        out_(*out) {}

  ApproachTally Run(int n, const std::vector<int>& fingers, const Matrix3d& R_HG,
                    model::Approach approach, int budget, bool last_form);
  // Whether HoldRule asks the spring-load rule (spring_load.h).
  void set_spring_load_rule(bool on) { spring_load_rule_ = on; }

 private:
  // Counts a refusal by its rule, with its numbers when there are any.
  void Refuse(const std::string& why, const std::string& detail) {
    out_.last_why = detail.empty() ? why : why + " (" + detail + ")";
    ++planner_.rejections()[why];
    ++tally_.why[why];
    if (!detail.empty()) tally_.detail[why] = detail;
  }
  // The joint-torque hold (JointHoldRule) and the thumb springs' fit (SpringsFitRule) at a
  // reachable grasp; `count` refusals in SearchOutcome's tallies.
  bool Holds(Feasible* f, const std::vector<int>& fingers, bool count);
  // The arm's transit to a grasp (a grasp the arm cannot get to is no grasp), counting the
  // failures; after as many as feasible grasps are compared, the budgets are spent.
  bool ArmReaches(const Feasible& g);

  Planner& planner_;
  const model::Hand& hand_;
  const model::Object& object_;
  const PlanRequest& request_;
  const FingerFormChoice& form_;
  SearchOutcome& out_;
  ApproachTally tally_;
  int budget_{0};
  int checked_axis_{0}, checked_local_{0};
  int transit_failures_{0};
  bool spring_load_rule_{true};
};

bool ApproachSearch::Holds(Feasible* f, const std::vector<int>& fingers, bool count) {
  std::string why, detail;
  const double mass_kg = object_.mass.mass_kg, mu = planner_.friction();
  if (!JointHoldRule(hand_, fingers, mass_kg, mu, planner_.com_W(), f, &why, &detail)) {
    if (count) {
      Refuse(why, detail);
      ++out_.joint_refused;
      out_.best_joint_hold = std::max(out_.best_joint_hold, f->joint_hold_factor);
    }
    return false;
  }
  if (!SpringsFitRule(hand_, fingers, request_.springs, mass_kg, mu, *f, &why, &detail)) {
    if (count) {
      Refuse(why, detail);
      if (out_.springs_refused++ == 0) out_.springs_refusal = detail;
    }
    return false;
  }
  return true;
}

bool ApproachSearch::ArmReaches(const Feasible& g) {
  if (!request_.plan_arm_transit) return true;
  const ArmTransit transit =
      PlanTransitToApproach(planner_, hand_, request_, g.X_WH, g.c.R_WG.col(2), g.q_pre);
  if (transit.solved) return true;
  // Each failed transit costs OMPL its time limit: after as many failures as feasible grasps
  // are compared, this form and approach stop here.
  if (++transit_failures_ >= request_.feasible_candidates_compared) {
    checked_axis_ = checked_local_ = budget_;
  }
  if (transit.message.find("the start pose is in collision") != std::string::npos) {
    out_.start_pose_blocked = transit.message;
  }
  Refuse("no collision-free arm transit to the approach start", transit.message);
  return false;
}

ApproachTally ApproachSearch::Run(int n, const std::vector<int>& fingers, const Matrix3d& R_HG,
                                  model::Approach approach, int budget, bool last_form) {
  tally_ = ApproachTally{};
  tally_.fingers = n;
  tally_.approach = approach;
  budget_ = budget;
  checked_axis_ = checked_local_ = transit_failures_ = 0;
  const std::vector<Candidate> axis =
      form_.part_grasp ? std::vector<Candidate>{} : planner_.Generate(fingers, approach, R_HG);
  const std::vector<Candidate> local = planner_.GenerateLocal(fingers, approach, R_HG);
  tally_.axis = axis.size();
  tally_.local = local.size();
  std::vector<const Candidate*> candidates;
  for (std::size_t i = 0; i < std::max(axis.size(), local.size()); ++i) {
    if (i < axis.size()) candidates.push_back(&axis[i]);
    if (i < local.size()) candidates.push_back(&local[i]);
  }
  std::vector<Feasible>& feasible = tally_.feasible;
  double pinch_best_rad = std::numeric_limits<double>::infinity();
  int unplaced = 0, unheld = 0, primary_feasible = 0;
  std::vector<Candidate> centre;
  for (std::size_t ci = 0;; ++ci) {
    if (ci == candidates.size()) {
      // The chords through the centre of mass last (GenerateCentreOfMass: the grasp whose
      // moment about the centre of mass is least), when nothing above is feasible with 3+
      // fingers in the last such form tried (the plan is about to be refused). Only there: a
      // pass in an earlier form cost the objects a later form plans 0.06 s of median planning
      // time (BM_PlanYcbMedian, dlr-hit-ii 0.77 -> 0.83 s) for no plan gained.
      if (n < 3 || !last_form || tally_.centre_account || !feasible.empty() ||
          planner_.TimedOut()) {
        break;
      }
      tally_.centre_account.emplace();
      centre = planner_.GenerateCentreOfMass(fingers, approach, R_HG,
                                             form_.hand_opening_m - 2 * request_.min_back_off_m,
                                             &*tally_.centre_account);
      tally_.why_before_centre = tally_.why;
      for (const Candidate& k : centre) candidates.push_back(&k);
      if (ci == candidates.size()) break;
    }
    const Candidate* c = candidates[ci];
    // The axis candidates and the pinch-line ones each have the budget of full checks.
    if (checked_axis_ >= budget && checked_local_ >= budget) break;
    if ((c->local ? checked_local_ : checked_axis_) >= budget) continue;
    if (planner_.TimedOut()) break;
    // The workspace placement first (cheap, about 0.1 ms): a candidate beyond the fingers'
    // reach does not use up the budget of full checks (IK, collisions, paths), up to 20
    // times that budget.
    const std::vector<Placement> placements = planner_.Placements(*c, fingers, R_HG);
    if (placements.empty()) {
      Refuse(
          "no hand placement puts every touch point and its back-off in the finger "
          "workspaces (beyond the fingers' reach: a kinematic limit) with the palm out of "
          "the table and the object",
          "");
      if (++unplaced >= 20 * budget) break;
      continue;
    }
    // The hold with the moment (CheckHold; cheap, a small linear program): contacts whose
    // friction cannot carry the weight and its moment about the centre of mass at the
    // springs' grip are no grasp, and a 2-finger pinch must hang the object below its line.
    std::string why, detail;
    const std::string hold_why =
        HoldRule(*c, request_.springs, planner_.friction(), object_.mass.mass_kg, planner_.com_W(),
                 &detail, spring_load_rule_);
    if (!hold_why.empty()) {
      Refuse(hold_why, detail);
      if (hold_why == kSpringLoadRule) ++tally_.spring_load_refused;
      if (++unheld >= 20 * budget) break;
      continue;
    }
    // A 2-finger pinch's squeeze must keep its margin in the friction cones while the lift
    // turns the object about the line (planner/pinch_margin.h).
    double pinch_rad = 0.0;
    if (!planner_.PinchKeepsMargin(*c, &detail, &pinch_rad)) {
      Refuse(kPinchMarginRule, detail);
      ++tally_.pinch_refused;
      if (pinch_rad < pinch_best_rad) {
        pinch_best_rad = pinch_rad;
        tally_.pinch_best_detail = detail;
      }
      if (++unheld >= 20 * budget) break;
      continue;
    }
    ++tally_.checked;
    ++(c->local ? checked_local_ : checked_axis_);
    std::optional<Feasible> f = planner_.Check(*c, fingers, R_HG, &why, &detail, &placements);
    if (!f) {
      Refuse(why, detail);
      continue;
    }
    if (!Holds(&*f, fingers, true)) continue;
    if (!ArmReaches(*f)) {
      // Fingers opened in joint space can make another placement of the hand the best
      // (Check) and the arm may not get there: the candidate again with the back-offs along
      // the normals only, one failure per candidate counting towards the limit.
      if (std::none_of(f->tilt_deg.begin(), f->tilt_deg.end(), [](double t) { return t < 0.0; }))
        continue;
      planner_.set_open_in_joint_space(false);
      --transit_failures_;
      f = planner_.Check(*c, fingers, R_HG, &why, &detail, &placements);
      planner_.set_open_in_joint_space(request_.open_in_joint_space);
      if (!f || !ArmReaches(*f)) continue;
      // The same contacts: the joint hold as above, on the re-checked placement.
      if (!Holds(&*f, fingers, false)) continue;
    }
    feasible.push_back(std::move(*f));
    ++primary_feasible;
    // The same contacts with the hand pitched otherwise (the contacts do not depend on it):
    // the pitch whose workspace placements predict the longest fingertip travel, when that
    // beats this grasp's predicted tolerance by a voxel, is checked too and compared with the
    // others (the preshape opens widest there).
    if (!request_.placement.pitch_rad) {
      const Feasible& base = feasible.back();
      double best_travel = PredictedTolerance(base) + kVoxel_m;
      std::optional<Candidate> sibling;
      for (int k = -12; k <= 12; ++k) {
        Candidate t = base.c;
        t.pitch_rad = 5.0 * k * kDeg;
        if (std::abs(t.pitch_rad - base.c.pitch_rad) < 1e-9) continue;
        const double travel = planner_.MaxTravel(t, fingers, R_HG);
        if (travel > best_travel + 1e-9) {
          best_travel = travel;
          sibling = t;
        }
      }
      if (sibling) {
        const std::vector<Placement> sp = planner_.Placements(*sibling, fingers, R_HG);
        std::string swhy, sdetail;
        std::optional<Feasible> g = planner_.Check(*sibling, fingers, R_HG, &swhy, &sdetail, &sp);
        if (g && Holds(&*g, fingers, false) && ArmReaches(*g)) feasible.push_back(std::move(*g));
      }
    }
    if (primary_feasible >= request_.feasible_candidates_compared) break;
  }
  tally_.candidates = candidates.size();
  tally_.centre = centre.size();
  return std::move(tally_);
}

}  // namespace

SearchOutcome SearchGrasps(Planner& planner, const model::Hand& hand, const model::Object& object,
                           const PlanRequest& request, const FingerFormChoice& form) {
  SearchOutcome out;
  std::vector<model::Approach> approaches;
  if (request.approach != model::Approach::kSide) approaches.push_back(model::Approach::kTop);
  if (request.approach != model::Approach::kTop) approaches.push_back(model::Approach::kSide);
  // "Last" among the 3+-finger forms (the pass through the centre of mass): a 2-finger form
  // tried after them (a form short of the fingertip-force count goes last) does not take the
  // pass away from them.
  int last_multi = 0;
  for (int m : form.order) {
    if (m >= 3) last_multi = m;
  }
  ApproachSearch search(planner, hand, object, request, form, &out);
  for (int n : form.order) {
    const std::vector<int> fingers = planner.FingerSet(n);
    const Matrix3d R_HG = planner.GraspFrame(fingers);
    const std::map<std::string, int> rejections_before = planner.rejections();
    const int budget =
        request.fingers == FingerForm::kAuto
            ? request.max_checked_candidates
            : std::max(request.max_checked_candidates, request.requested_form_checked_candidates);
    std::string form_tried;
    for (model::Approach approach : approaches) {
      ApproachTally tally = search.Run(n, fingers, R_HG, approach, budget, n == last_multi);
      // The spring-load rule refused every grasp of this form and approach that got that far:
      // searched again without it, the best of them is planned (a preference, not a refusal).
      // Its force model leaves out how a contact's slip changes its spring line: a finger whose
      // line is off its normal along the vertical (a side grasp's fingers stacked downwards)
      // slides towards the thumb's height and its line's tangential part shrinks (measured: the
      // Allegro's 4-finger side grasp of a 66 mm can, the lowest finger at 119 % by the model,
      // lifts, settling 4.0 mm); across the vertical (the top grasp of the YCB cracker box,
      // 127 %) the weight's share stays and the contact went on sliding.
      if (tally.feasible.empty() && tally.spring_load_refused > 0 && !planner.TimedOut()) {
        search.set_spring_load_rule(false);
        ApproachTally again = search.Run(n, fingers, R_HG, approach, budget, n == last_multi);
        search.set_spring_load_rule(true);
        if (!again.feasible.empty()) {
          again.spring_load_refused = tally.spring_load_refused;
          again.spring_load_waived = true;
          tally = std::move(again);
        }
      }
      const std::string line =
          std::to_string(n) + "-finger " + std::string(ToString(approach)) + ": " +
          std::to_string(tally.candidates) + " candidates, " +
          std::to_string(std::min<int>(tally.checked, static_cast<int>(tally.candidates))) +
          " checked, " + std::to_string(tally.feasible.size()) + " feasible" +
          (tally.spring_load_waived
               ? " (searched without the spring-load rule, which refused all " +
                     std::to_string(tally.spring_load_refused) + " that got that far)"
               : std::string());
      if (tally.feasible.empty()) {
        out.form_rejections.push_back(DescribeApproachRefusal(tally, planner, form.part_grasp));
        if (tally.centre_account) {
          out.centre_notes += (out.centre_notes.empty() ? "" : "; ") + std::to_string(n) +
                              "-finger " + std::string(ToString(approach)) + " " +
                              CentreAccountText(*tally.centre_account, tally.centre,
                                                tally.why_before_centre, tally.why);
        }
      }
      out.tried += (out.tried.empty() ? "" : "; ") + line;
      form_tried += (form_tried.empty() ? "" : "; ") + line;
      if (!tally.feasible.empty()) {
        RankFeasible(&tally.feasible);
        out.chosen = std::move(tally.feasible.front());
        out.chosen_fingers = fingers;
        break;
      }
      if (planner.TimedOut()) break;
    }
    if (out.chosen || planner.TimedOut()) break;
    // This form gave no plan: say so, with its most frequent rejection.
    std::string top_why;
    int top_count = 0;
    for (const auto& [why, count] : planner.rejections()) {
      const auto it = rejections_before.find(why);
      const int here = count - (it == rejections_before.end() ? 0 : it->second);
      if (here > top_count) {
        top_count = here;
        top_why = why;
      }
    }
    out.failed_forms.emplace_back(n,
                                  form_tried.empty() ? std::string("no candidates") : form_tried);
    if (top_count > 0) {
      out.failed_forms.back().second +=
          "; most often: " + top_why + " (" + std::to_string(top_count) + " x)";
    }
  }
  return out;
}

}  // namespace vsg::planner::internal
