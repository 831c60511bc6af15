// The planner's search (planner/plan_stages.h): candidates of each finger form from each
// approach side checked within budgets, the feasible ones ranked, the best chosen.
#include <set>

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
//
// The spring-load rule (kSpringLoadRule) is a preference, not a refusal: a candidate it alone
// refuses is kept aside with its placements, and when the pass ends with nothing feasible the
// kept-aside ones get the remaining checks (Waive), so the best of them is planned. The budgets
// then read as in one search without the rule: the pass records what each candidate did to
// them (its Step), and the kept-aside ones are checked in their places among the others, whose
// outcomes are taken from the pass instead of being computed again.
//
// The accounting (planner.rejections(), ApproachTally::why): every candidate that gets past
// the budget and time checks is counted once, by the rule that finally refused it, or not at
// all when it is feasible. A kept-aside candidate that the waiver checks is counted by what
// refuses it there (the pinch margin, Check, the joint-torque and spring rules, the arm's
// transit); one the waiver does not get to (no waiver: a grasp passed the rule, or the time
// ran out; or the budgets were spent first) by the spring-load rule. (The arm's transit is
// counted per attempt, as before: a candidate re-checked with the back-offs along the normals
// can be counted twice by it.)
constexpr const char* kDeeperHoldRule =
    "in the deeper search, the fingertips' joint torque limits hold less than the grip's safety "
    "factor x the weight at these contacts";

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
  // Whether the last Run left candidates unchecked because a budget ran out (the full checks
  // per list, or the 20 x budget of unplaced or unheld ones), not the time, the transits or
  // the feasible grasps found: a larger budget would check more.
  bool budget_limited() const { return budget_limited_; }
  // The deeper pass (SearchGrasps) for the following Runs: no spring-load waiver (Waive) and no
  // grasp below the grip's safety factor at the joints (Holds): it looks for grasps that meet
  // every rule in full.
  void set_deeper(bool on) { deeper_ = on; }

 private:
  // The counters the budget rules read: full checks per candidate list, failed transits, and
  // the candidates the hold rules and the pinch margin refused.
  struct Counters {
    int axis{0}, local{0}, transit{0}, unheld{0};
    Counters operator+(const Counters& o) const {
      return {axis + o.axis, local + o.local, transit + o.transit, unheld + o.unheld};
    }
    Counters operator-(const Counters& o) const {
      return {axis - o.axis, local - o.local, transit - o.transit, unheld - o.unheld};
    }
  };
  // What a candidate of the pass (past the budget and time checks) did.
  struct Step {
    std::size_t ci{0};
    Counters before;
    int aside{-1};               // its index in aside_ when the spring-load rule refused it
    bool unheld{false};          // refused by a hold rule or the pinch margin
    bool transit_failed{false};  // an arm transit failed
  };
  // A candidate the spring-load rule alone refused, with what the rest of its checks need.
  struct Aside {
    std::size_t ci{0};
    std::vector<Placement> placements;
    std::string detail;   // the rule's numbers
    bool settled{false};  // checked by the waiver (counted there, or feasible)
  };
  enum class End { kList, kUnheld, kOther };

  Counters Now() const { return {checked_axis_, checked_local_, transit_failures_, unheld_}; }
  void Set(const Counters& c) {
    checked_axis_ = c.axis;
    checked_local_ = c.local;
    transit_failures_ = c.transit;
    unheld_ = c.unheld;
  }
  // Counts a refusal by its rule, with its numbers when there are any.
  void Refuse(const std::string& why, const std::string& detail) {
    Note(why, detail);
    Count(why);
  }
  // A refusal's words (the last rejection, the rule's last numbers) and its count, apart for
  // the kept-aside candidates (counted when settled).
  void Note(const std::string& why, const std::string& detail) {
    out_.last_why = detail.empty() ? why : why + " (" + detail + ")";
    if (!detail.empty()) tally_.detail[why] = detail;
  }
  void Count(const std::string& why) {
    ++planner_.rejections()[why];
    ++tally_.why[why];
    // A candidate from before the chords through the centre of mass, counted after them.
    if (before_centre_ && tally_.centre_account) ++tally_.why_before_centre[why];
  }
  // The candidates from ci on, until the lists end or a budget stops them; *end why.
  void Scan(std::size_t ci, End* end);
  // A candidate past the placements and the hold rules: the pinch margin, the full check, the
  // joint-torque and spring rules, the arm's transit; false when the search stops here.
  bool Finish(const Candidate& c, const std::vector<Placement>& placements);
  // The kept-aside candidates checked in their places (see the class comment).
  void Waive(End end);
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
  // This form and approach's search.
  int n_{0};
  const std::vector<int>* fingers_{nullptr};
  Matrix3d R_HG_{Matrix3d::Identity()};
  model::Approach approach_{model::Approach::kTop};
  bool last_form_{false};
  int budget_{0};
  std::vector<Candidate> axis_, local_, centre_;
  std::vector<const Candidate*> candidates_;
  std::size_t primaries_{0};  // axis_ and local_, before the chords through the centre of mass
  int checked_axis_{0}, checked_local_{0};
  int transit_failures_{0};
  int unplaced_{0}, unheld_{0}, primary_feasible_{0};
  double pinch_best_rad_{0.0};
  bool transit_failed_{false}, transit_spent_{false};
  int checked_at_centre_{0};
  bool before_centre_{false};
  bool centre_generated_in_pass_{false};
  bool spring_load_rule_{true};
  bool budget_limited_{false};
  bool deeper_{false};
  std::vector<Step> steps_;
  std::vector<Aside> aside_;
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
  // The deeper search (SearchGrasps) takes no grasp below the grip's safety factor at the
  // joints: the first pass plans the best it finds above 1 x the weight, the deeper one digs
  // through hundreds of lower-ranked candidates for grasps that meet every rule in full (an
  // Allegro V4 grasp of a 1.131 kg box found there at 1.07 x dropped in the lift, measured).
  if (deeper_ && f->joint_hold_factor < request_.springs.grip_safety_factor) {
    if (count) {
      Refuse(kDeeperHoldRule, "the joints hold " + model::FormatFixed(f->joint_hold_factor, 2) +
                                  " x the weight, the grip's safety factor is " +
                                  model::FormatG(request_.springs.grip_safety_factor, 3));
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
  transit_failed_ = true;
  // Each failed transit costs OMPL its time limit: after as many failures as feasible grasps
  // are compared, this form and approach stop here.
  if (++transit_failures_ >= request_.feasible_candidates_compared) {
    checked_axis_ = checked_local_ = budget_;
    transit_spent_ = true;
  }
  if (transit.message.find("the start pose is in collision") != std::string::npos) {
    out_.start_pose_blocked = transit.message;
  }
  Refuse("no collision-free arm transit to the approach start", transit.message);
  return false;
}

bool ApproachSearch::Finish(const Candidate& c, const std::vector<Placement>& placements) {
  const std::vector<int>& fingers = *fingers_;
  std::string why, detail;
  // A 2-finger pinch's squeeze must keep its margin in the friction cones while the lift
  // turns the object about the line (planner/pinch_margin.h).
  double pinch_rad = 0.0;
  if (!planner_.PinchKeepsMargin(c, &detail, &pinch_rad)) {
    Refuse(kPinchMarginRule, detail);
    ++tally_.pinch_refused;
    if (pinch_rad < pinch_best_rad_) {
      pinch_best_rad_ = pinch_rad;
      tally_.pinch_best_detail = detail;
    }
    return ++unheld_ < 20 * budget_;
  }
  ++tally_.checked;
  ++(c.local ? checked_local_ : checked_axis_);
  std::optional<Feasible> f = planner_.Check(c, fingers, R_HG_, &why, &detail, &placements);
  if (!f) {
    Refuse(why, detail);
    return true;
  }
  if (!Holds(&*f, fingers, true)) return true;
  if (!ArmReaches(*f)) {
    // Fingers opened in joint space can make another placement of the hand the best
    // (Check) and the arm may not get there: the candidate again with the back-offs along
    // the normals only, one failure per candidate counting towards the limit.
    if (std::none_of(f->tilt_deg.begin(), f->tilt_deg.end(), [](double t) { return t < 0.0; }))
      return true;
    planner_.set_open_in_joint_space(false);
    --transit_failures_;
    f = planner_.Check(c, fingers, R_HG_, &why, &detail, &placements);
    planner_.set_open_in_joint_space(request_.open_in_joint_space);
    if (!f || !ArmReaches(*f)) return true;
    // The same contacts: the joint hold as above, on the re-checked placement.
    if (!Holds(&*f, fingers, false)) return true;
  }
  std::vector<Feasible>& feasible = tally_.feasible;
  feasible.push_back(std::move(*f));
  ++primary_feasible_;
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
      const double travel = planner_.MaxTravel(t, fingers, R_HG_);
      if (travel > best_travel + 1e-9) {
        best_travel = travel;
        sibling = t;
      }
    }
    if (sibling) {
      const std::vector<Placement> sp = planner_.Placements(*sibling, fingers, R_HG_);
      std::string swhy, sdetail;
      std::optional<Feasible> g = planner_.Check(*sibling, fingers, R_HG_, &swhy, &sdetail, &sp);
      if (g && Holds(&*g, fingers, false) && ArmReaches(*g)) feasible.push_back(std::move(*g));
    }
  }
  return primary_feasible_ < request_.feasible_candidates_compared;
}

void ApproachSearch::Scan(std::size_t ci, End* end) {
  *end = End::kOther;
  for (;; ++ci) {
    if (ci == candidates_.size()) {
      // The chords through the centre of mass last (GenerateCentreOfMass: the grasp whose
      // moment about the centre of mass is least), when nothing above is feasible with 3+
      // fingers in the last such form tried (the plan is about to be refused). Only there: a
      // pass in an earlier form cost the objects a later form plans 0.06 s of median planning
      // time (BM_PlanYcbMedian, dlr-hit-ii 0.77 -> 0.83 s) for no plan gained.
      if (n_ < 3 || !last_form_ || tally_.centre_account || !tally_.feasible.empty() ||
          planner_.TimedOut()) {
        *end = End::kList;
        return;
      }
      tally_.centre_account.emplace();
      centre_ = planner_.GenerateCentreOfMass(*fingers_, approach_, R_HG_,
                                              form_.hand_opening_m - 2 * request_.min_back_off_m,
                                              &*tally_.centre_account);
      tally_.why_before_centre = tally_.why;
      checked_at_centre_ = tally_.checked;
      for (const Candidate& k : centre_) candidates_.push_back(&k);
      if (ci == candidates_.size()) {
        *end = End::kList;
        return;
      }
    }
    const Candidate* c = candidates_[ci];
    // The axis candidates and the pinch-line ones each have the budget of full checks.
    if (checked_axis_ >= budget_ && checked_local_ >= budget_) {
      budget_limited_ = budget_limited_ || !transit_spent_;
      return;
    }
    if ((c->local ? checked_local_ : checked_axis_) >= budget_) {
      budget_limited_ = budget_limited_ || !transit_spent_;
      continue;
    }
    if (planner_.TimedOut()) return;
    Step step{ci, Now()};
    transit_failed_ = false;
    // The workspace placement first (cheap, about 0.1 ms): a candidate beyond the fingers'
    // reach does not use up the budget of full checks (IK, collisions, paths), up to 20
    // times that budget.
    std::vector<Placement> placements = planner_.Placements(*c, *fingers_, R_HG_);
    if (placements.empty()) {
      Refuse(
          "no hand placement puts every touch point and its back-off in the finger "
          "workspaces (beyond the fingers' reach: a kinematic limit) with the palm out of "
          "the table and the object",
          "");
      steps_.push_back(step);
      if (++unplaced_ >= 20 * budget_) {
        budget_limited_ = true;
        return;
      }
      continue;
    }
    // The hold with the moment (CheckHold; cheap, a small linear program): contacts whose
    // friction cannot carry the weight and its moment about the centre of mass at the
    // springs' grip are no grasp, and a 2-finger pinch must hang the object below its line.
    std::string detail;
    const std::string hold_why =
        HoldRule(*c, request_.springs, planner_.friction(), object_.mass.mass_kg, planner_.com_W(),
                 &detail, spring_load_rule_);
    if (!hold_why.empty()) {
      step.unheld = true;
      if (hold_why == kSpringLoadRule) {
        // Kept aside, counted when settled (the class comment).
        Note(hold_why, detail);
        step.aside = static_cast<int>(aside_.size());
        aside_.push_back(Aside{ci, std::move(placements), detail});
        ++tally_.spring_load_refused;
      } else {
        Refuse(hold_why, detail);
      }
      steps_.push_back(step);
      if (++unheld_ >= 20 * budget_) {
        *end = End::kUnheld;
        budget_limited_ = true;
        return;
      }
      continue;
    }
    const bool go = Finish(*c, placements);
    step.unheld = unheld_ > step.before.unheld;
    step.transit_failed = transit_failed_;
    steps_.push_back(step);
    if (!go) return;
  }
}

void ApproachSearch::Waive(End end) {
  spring_load_rule_ = false;
  const Counters end_of_pass = Now();
  const int checked_in_pass = tally_.checked;
  // The search without the rule differs from the pass by `delta` in the counters from a
  // candidate on: by what the kept-aside ones before it did in the waiver instead of being
  // refused, and by the candidates the budgets skip without the rule that the pass checked.
  Counters delta;
  bool stopped = false, reached_centre = false;
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    const Counters after = i + 1 < steps_.size() ? steps_[i + 1].before : end_of_pass;
    if (s.ci >= primaries_ && !reached_centre) {
      // The chords through the centre of mass only with nothing feasible before them.
      if (!tally_.feasible.empty() || planner_.TimedOut()) {
        stopped = true;
        break;
      }
      reached_centre = true;
    }
    const Counters before = s.before + delta;
    if (before.axis >= budget_ && before.local >= budget_) {
      stopped = true;
      break;
    }
    if ((candidates_[s.ci]->local ? before.local : before.axis) >= budget_) {
      delta = before - after;  // skipped: it changes no counter
      continue;
    }
    if (s.aside < 0) {
      // Its outcome is the pass's; the stops it triggers are those of the counters here.
      if ((s.transit_failed && before.transit + 1 >= request_.feasible_candidates_compared) ||
          (s.unheld && after.unheld + delta.unheld >= 20 * budget_)) {
        stopped = true;
        break;
      }
      continue;
    }
    if (planner_.TimedOut()) {
      stopped = true;
      break;
    }
    Aside& a = aside_[static_cast<std::size_t>(s.aside)];
    Set(before);
    a.settled = true;
    before_centre_ = a.ci < primaries_;
    const bool go = Finish(*candidates_[a.ci], a.placements);
    before_centre_ = false;
    delta = Now() - after;
    if (!go) {
      stopped = true;
      break;
    }
  }
  // The pass stopped at the 20 x budget of candidates the hold rules refused, counting the
  // kept-aside ones: without the rule the search goes on from there.
  if (!stopped && end == End::kUnheld && !steps_.empty()) {
    Set(end_of_pass + delta);
    Scan(steps_.back().ci + 1, &end);
  }
  if (tally_.feasible.empty()) return;
  tally_.spring_load_waived = true;
  if (tally_.centre_account && !reached_centre && centre_generated_in_pass_) {
    // Feasible before the chords through the centre of mass: without the rule the search had
    // not come to them; its tally is that of the other candidates.
    tally_.centre_account.reset();
    tally_.why_before_centre.clear();
    tally_.checked = checked_at_centre_ + (tally_.checked - checked_in_pass);
    centre_.clear();
    candidates_.resize(primaries_);
  }
}

ApproachTally ApproachSearch::Run(int n, const std::vector<int>& fingers, const Matrix3d& R_HG,
                                  model::Approach approach, int budget, bool last_form) {
  tally_ = ApproachTally{};
  tally_.fingers = n;
  tally_.approach = approach;
  n_ = n;
  fingers_ = &fingers;
  R_HG_ = R_HG;
  approach_ = approach;
  last_form_ = last_form;
  budget_ = budget;
  checked_axis_ = checked_local_ = transit_failures_ = 0;
  unplaced_ = unheld_ = primary_feasible_ = 0;
  pinch_best_rad_ = std::numeric_limits<double>::infinity();
  checked_at_centre_ = 0;
  before_centre_ = false;
  spring_load_rule_ = true;
  budget_limited_ = false;
  transit_spent_ = false;
  steps_.clear();
  aside_.clear();
  centre_.clear();
  candidates_.clear();
  axis_ = form_.part_grasp ? std::vector<Candidate>{} : planner_.Generate(fingers, approach, R_HG);
  local_ = planner_.GenerateLocal(fingers, approach, R_HG);
  tally_.axis = axis_.size();
  tally_.local = local_.size();
  for (std::size_t i = 0; i < std::max(axis_.size(), local_.size()); ++i) {
    if (i < axis_.size()) candidates_.push_back(&axis_[i]);
    if (i < local_.size()) candidates_.push_back(&local_[i]);
  }
  primaries_ = candidates_.size();
  End end = End::kOther;
  Scan(0, &end);
  centre_generated_in_pass_ = tally_.centre_account.has_value();
  // The spring-load rule refused every grasp that got that far: the best of them is planned
  // (a preference, not a refusal). Its force model leaves out how a contact's slip changes its
  // spring line: a finger whose line is off its normal along the vertical (a side grasp's
  // fingers stacked downwards) slides towards the thumb's height and its line's tangential
  // part shrinks (measured: the Allegro's 4-finger side grasp of a 66 mm can, the lowest finger
  // at 119 % by the model, lifts, settling 4.0 mm); across the vertical (the top grasp of the
  // YCB cracker box, 127 %) the weight's share stays and the contact went on sliding.
  if (!deeper_ && tally_.feasible.empty() && !aside_.empty() && !planner_.TimedOut()) Waive(end);
  // The kept-aside candidates the waiver did not check: refused by the spring-load rule.
  for (const Aside& a : aside_) {
    if (a.settled) continue;
    before_centre_ = a.ci < primaries_;
    Count(kSpringLoadRule);
  }
  before_centre_ = false;
  tally_.candidates = candidates_.size();
  tally_.centre = centre_.size();
  return std::move(tally_);
}

}  // namespace

namespace {

// A (finger count, approach) pair of the search.
using FormApproach = std::pair<int, model::Approach>;

std::string Name(const FormApproach& p) {
  return std::to_string(p.first) + "-finger " + std::string(ToString(p.second));
}

// The rejections counted since `before` (planner.rejections() then), by rule; none that are 0.
std::map<std::string, int> RejectionsSince(const std::map<std::string, int>& now,
                                           const std::map<std::string, int>& before) {
  std::map<std::string, int> delta;
  for (const auto& [why, count] : now) {
    const auto it = before.find(why);
    const int here = count - (it == before.end() ? 0 : it->second);
    if (here != 0) delta[why] = here;
  }
  return delta;
}

// The rule counted most often in `delta` (the first by name among equals), and its count (0:
// none).
std::pair<std::string, int> MostOften(const std::map<std::string, int>& delta) {
  std::pair<std::string, int> top{"", 0};
  for (const auto& [why, count] : delta) {
    if (count > top.second) top = {why, count};
  }
  return top;
}

// One pass over the forms in form.order and the requested approach sides with `budget` full
// checks per candidate list; `only` (when given) restricts it to those pairs. `limited` (when
// given) collects the pairs whose budget left candidates unchecked, and `limited_why` the
// rejections their Runs counted.
SearchOutcome SearchPass(Planner& planner, const model::Hand& hand, const model::Object& object,
                         const PlanRequest& request, const FingerFormChoice& form, int budget,
                         bool deeper, const std::set<FormApproach>* only,
                         std::set<FormApproach>* limited, std::map<std::string, int>* limited_why) {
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
  search.set_deeper(deeper);
  for (int n : form.order) {
    if (only != nullptr && std::none_of(only->begin(), only->end(),
                                        [n](const FormApproach& p) { return p.first == n; })) {
      continue;
    }
    const std::vector<int> fingers = planner.FingerSet(n);
    const Matrix3d R_HG = planner.GraspFrame(fingers);
    const std::map<std::string, int> rejections_before = planner.rejections();
    std::string form_tried;
    for (model::Approach approach : approaches) {
      if (only != nullptr && only->count({n, approach}) == 0) continue;
      ApproachTally tally = search.Run(n, fingers, R_HG, approach, budget, n == last_multi);
      if (limited != nullptr && tally.feasible.empty() && search.budget_limited()) {
        limited->insert({n, approach});
        for (const auto& [why, count] : tally.why) (*limited_why)[why] += count;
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
    const auto [top_why, top_count] =
        MostOften(RejectionsSince(planner.rejections(), rejections_before));
    out.failed_forms.emplace_back(n,
                                  form_tried.empty() ? std::string("no candidates") : form_tried);
    if (top_count > 0) {
      out.failed_forms.back().second +=
          "; most often: " + top_why + " (" + std::to_string(top_count) + " x)";
    }
  }
  out.timed_out = planner.TimedOut();
  return out;
}

}  // namespace

// The automatic form choice checks max_checked_candidates per candidate list (most objects
// are planned within them, and the refusals of the rest stay fast: their candidates fail the
// hold rules before the full check). When no form gives a grasp and some (form, approach) pair
// left candidates unchecked for that budget, those pairs are searched again with the budget of
// a requested form (requested_form_checked_candidates), for grasps that pass every rule (no
// spring-load waiver): a ball of 74 mm is planned by the DLR/HIT II's 3-finger form from above
// only at about the 570th full check, its first few hundred candidates missing the IK by
// 0.4-4 mm (the chords through a sphere's centre all rank alike by epsilon). Without a grasp
// there either, the first pass's outcome is the answer, with the deeper search named; the
// deeper search stops at the wall budget, and that is not a timeout of the plan.
SearchOutcome SearchGrasps(Planner& planner, const model::Hand& hand, const model::Object& object,
                           const PlanRequest& request, const FingerFormChoice& form) {
  const bool automatic = request.fingers == FingerForm::kAuto;
  const int budget = automatic ? request.max_checked_candidates
                               : std::max(request.max_checked_candidates,
                                          request.requested_form_checked_candidates);
  const std::map<std::string, int> rejections_at_start = planner.rejections();
  std::set<FormApproach> limited;
  std::map<std::string, int> limited_why;
  SearchOutcome out = SearchPass(planner, hand, object, request, form, budget, false, nullptr,
                                 &limited, &limited_why);
  const int deep_budget = request.requested_form_checked_candidates;
  // Not for an object the first pass found too heavy for the joints at reachable grasps: the
  // deeper search takes only grasps the joints hold with the full safety factor, and where the
  // first candidates held less than the weight the lower-ranked ones did not reach it (the
  // Allegro V4's YCB bleach: none of 1000 per pair, 24 s CPU; a 1.131 kg box: 1.07 x at best).
  if (out.chosen || out.timed_out || !automatic || deep_budget <= budget || limited.empty() ||
      !out.start_pose_blocked.empty() || out.joint_refused > 0) {
    return out;
  }
  std::string pairs;
  for (int n : form.order) {
    for (const model::Approach a : {model::Approach::kTop, model::Approach::kSide}) {
      if (limited.count({n, a}) > 0) pairs += (pairs.empty() ? "" : ", ") + Name({n, a});
    }
  }
  const std::string deeper = "a deeper search of " + pairs + " (up to " +
                             std::to_string(deep_budget) +
                             " full checks per candidate list, where the first " +
                             std::to_string(budget) + " gave no grasp";
  const std::map<std::string, int> rejections_after = planner.rejections();
  planner.rejections() = rejections_at_start;
  SearchOutcome deep = SearchPass(planner, hand, object, request, form, deep_budget, true, &limited,
                                  nullptr, nullptr);
  // The deeper search's own counts, and what it refused most often.
  const std::map<std::string, int> deep_why =
      RejectionsSince(planner.rejections(), rejections_at_start);
  const auto [deep_top, deep_top_count] = MostOften(deep_why);
  if (deep.chosen) {
    // The account: the first pass's rejections but those of the pairs searched again, then
    // the deeper search's (each candidate counted once, by the pass that decided it).
    std::map<std::string, int> account = rejections_after;
    for (const auto& [why, count] : limited_why) {
      if ((account[why] -= count) == 0) account.erase(why);
    }
    for (const auto& [why, count] : deep_why) account[why] += count;
    planner.rejections() = account;
    // The forms before the chosen one gave no grasp in either pass.
    std::vector<std::pair<int, std::string>> failed;
    for (const auto& f : out.failed_forms) {
      if (f.first == static_cast<int>(deep.chosen_fingers.size())) break;
      failed.push_back(f);
    }
    deep.failed_forms = std::move(failed);
    deep.deeper_search = deeper + ")";
    deep.timed_out = false;
    return deep;
  }
  // No grasp: the refusal is the first pass's, its account too (its candidates and counts
  // match); the deeper search is named with what it refused most often.
  planner.rejections() = rejections_after;
  out.deeper_search =
      deeper +
      (deep.timed_out
           ? "): none within the " + model::FormatG(request.timeout_s, 3) + " s wall budget"
           : "): none either") +
      (deep_top_count > 0
           ? ", most often: " + deep_top + " (" + std::to_string(deep_top_count) + " x)"
           : std::string());
  out.tried += "; " + out.deeper_search;
  out.timed_out = false;
  return out;
}

}  // namespace vsg::planner::internal
