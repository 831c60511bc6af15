#include "planner/approach.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "model/validate.h"

namespace vsg::planner {
namespace {

namespace ob = ompl::base;

// A march continued from the preshape that ends this close to the contact configuration
// (every coordinate) arrived in its posture [rad]; 3-coordinate fingers end within the IK
// tolerance of it.
constexpr double kSameBranch_rad = 0.01;
// A written chord of a joint-space fingertip path may leave the fingertip's curve by this much
// [m]: the executor follows the chords; 0.05 mm is the sagitta of a 2 mm chord
// (kJointPathSpacing_m) of a 10 mm-radius arc, under a hundredth of the fingertip spheres'
// radii (9.3 mm on the DLR/HIT II, 14 mm on the Allegro).
constexpr double kChordTolerance_m = 5e-5;
namespace og = ompl::geometric;

// The joint box without OMPL's default projection: RRT-Connect and the path simplifier use
// none, and the default one (a random linear projection) holds an Eigen matrix allocated inside
// libompl whose destruction AddressSanitizer reports as a bad free (libompl and this library
// disagree on Eigen's aligned allocation).
class JointBox : public ob::RealVectorStateSpace {
 public:
  using ob::RealVectorStateSpace::RealVectorStateSpace;
  void registerProjections() override {}
};

// The coordinates of the participating fingers, in order.
std::vector<int> Coordinates(const model::Hand& hand, const std::vector<int>& fingers) {
  std::vector<int> k;
  for (int f : fingers) {
    const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
    for (int i = 0; i < finger.num_coordinates; ++i) k.push_back(finger.first_coordinate + i);
  }
  return k;
}

CollisionQuery ContactQuery(const std::vector<int>& fingers, bool stop_at_first) {
  CollisionQuery q;
  for (int f : fingers) q.contact_fingers[static_cast<std::size_t>(f)] = true;
  q.stop_at_first = stop_at_first;
  return q;
}

// Largest change of a coordinate of `fingers` between a and b [rad or m].
double JointStep(const model::Hand& hand, const std::vector<int>& fingers,
                 const model::HandVector& a, const model::HandVector& b) {
  double step = 0.0;
  for (int f : fingers) {
    const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
    step = std::max(
        step,
        (b - a).segment(finger.first_coordinate, finger.num_coordinates).cwiseAbs().maxCoeff());
  }
  return step;
}

// A finger's given joint path (FingerJointPath) with its fingertip arc length: At(u) is the
// configuration at the fraction u of that length, joint-linear between the given ones.
struct GivenPath {
  std::vector<model::HandVector> q;   // empty: the finger marches its straight line
  std::vector<double> fraction;       // cumulative fingertip arc length, normalised to [0, 1]
  double fingertip_length_m{0.0};
  model::HandVector At(double u) const {
    if (u <= 0.0) return q.front();
    if (u >= 1.0) return q.back();
    const auto it = std::lower_bound(fraction.begin(), fraction.end(), u);
    const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - fraction.begin()));
    const double span = fraction[k] - fraction[k - 1];
    const double w = span > 0.0 ? (u - fraction[k - 1]) / span : 1.0;
    return q[k - 1] + w * (q[k] - q[k - 1]);
  }
};

// One march along the straight fingertip lines a → b in `steps` steps, each finger's IK
// continued from its previous point (and, with `blend`, first seeded from the joint-space blend
// (1 − u) q_pre + u q_contact, which ends in the contact configuration's IK branch); empty on
// failure, with the reason. The last point is the contact configuration, accepted only when
// the step to it from the one before is within max_joint_jump_rad (else `other_branch`).
std::vector<model::HandVector> March(InverseKinematics& ik, const std::vector<int>& fingers,
                                     const std::vector<Eigen::Vector3d>& a,
                                     const std::vector<Eigen::Vector3d>& b,
                                     const std::vector<GivenPath>& given, int steps, bool blend,
                                     double snap_rad, const model::HandVector& q_pre,
                                     const model::HandVector& q_contact,
                                     const ApproachConfig& config, std::string* why,
                                     bool* other_branch) {
  const model::Hand& hand = ik.hand();
  *other_branch = false;
  std::vector<model::HandVector> path{q_pre};
  model::HandVector q = q_pre;
  for (int s = 1; s <= steps; ++s) {
    const double u = static_cast<double>(s) / steps;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      const int f = fingers[i];
      const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
      const int k0 = finger.first_coordinate, nk = finger.num_coordinates;
      if (!given[i].q.empty()) {
        // A given joint path: the finger's coordinates there, no IK.
        q.segment(k0, nk) = given[i].At(u).segment(k0, nk);
        continue;
      }
      const Eigen::Vector3d target = a[i] + u * (b[i] - a[i]);
      auto jump = [&](const IkResult& r) {
        return (r.q - q).segment(k0, nk).cwiseAbs().maxCoeff();
      };
      std::optional<IkResult> r;
      if (blend) {
        model::HandVector seed = q;
        seed.segment(k0, nk) = (1.0 - u) * q_pre.segment(k0, nk) + u * q_contact.segment(k0, nk);
        r = ik.SolveFinger(f, target, seed);
        if (r->status != IkStatus::kConverged || jump(*r) > config.max_joint_jump_rad) r.reset();
      }
      if (!r) r = ik.SolveFinger(f, target, q);
      if (r->status != IkStatus::kConverged) {
        *why = "the straight line of finger '" + finger.name + "' leaves its workspace";
        return {};
      }
      if (jump(*r) > config.max_joint_jump_rad) {
        *why = "the straight line of finger '" + finger.name + "' jumps IK branch";
        return {};
      }
      q.segment(k0, nk) = r->q.segment(k0, nk);
    }
    path.push_back(q);
  }
  // End exactly at the contact configuration (the IK there is the planner's) if the march
  // arrived in its posture: within `snap_rad` of it, and the last step to it within
  // max_joint_jump_rad. Fingers on given joint paths are there already.
  std::vector<int> marched;
  for (std::size_t i = 0; i < fingers.size(); ++i)
    if (given[i].q.empty()) marched.push_back(fingers[i]);
  const double snap = JointStep(hand, marched, path.back(), q_contact);
  const double last = JointStep(hand, marched, path[path.size() - 2], q_contact);
  if (snap > snap_rad || last > config.max_joint_jump_rad) {
    char b[96];
    std::snprintf(b, sizeof b,
                  "%.3f rad from it at the end, a %.3f rad joint step in the last %.1f mm", snap,
                  last, 1000.0 * config.cartesian_step_m);
    *why = std::string(
               "the straight fingertip lines arrive in another IK branch than the contact "
               "configuration (") +
           b + ")";
    *other_branch = true;
    return {};
  }
  path.back() = q_contact;
  return path;
}

// Straight fingertip lines by IK continued step by step; empty on failure. A finger with more
// coordinates than its 3-D line fixes (the Allegro's 4) can arrive, continued from the preshape,
// in another posture of the same fingertip position than the contact configuration: the march
// is then repeated seeded from the joint-space blend of the two, which ends in the contact
// configuration's branch.
std::vector<model::HandVector> StraightPath(InverseKinematics& ik, const std::vector<int>& fingers,
                                            const std::vector<GivenPath>& given,
                                            const model::HandVector& q_pre,
                                            const model::HandVector& q_contact,
                                            const ApproachConfig& config, std::string* why) {
  std::vector<Eigen::Vector3d> a, b;
  double longest = 0.0;
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    a.push_back(ik.CalcSphereCentre(fingers[i], q_pre));
    b.push_back(ik.CalcSphereCentre(fingers[i], q_contact));
    longest = std::max(longest, given[i].q.empty() ? (b.back() - a.back()).norm()
                                                   : given[i].fingertip_length_m);
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(longest / config.cartesian_step_m)));
  bool other_branch = false;
  std::vector<model::HandVector> path = March(ik, fingers, a, b, given, steps, false,
                                              kSameBranch_rad, q_pre, q_contact, config, why,
                                              &other_branch);
  if (!other_branch) return path;
  std::string blended_why;
  path = March(ik, fingers, a, b, given, steps, true, config.max_joint_jump_rad, q_pre, q_contact,
               config, &blended_why, &other_branch);
  if (path.empty()) {
    *why += "; seeded from the joint-space blend to the contact configuration, " + blended_why;
  }
  return path;
}

// The path with straight joint-space segments subdivided so that no coordinate changes by more
// than max_step between consecutive configurations.
std::vector<model::HandVector> Densify(const std::vector<model::HandVector>& path,
                                       double max_step) {
  std::vector<model::HandVector> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double step = (path[i] - path[i - 1]).cwiseAbs().maxCoeff();
    const int pieces = std::max(1, static_cast<int>(std::ceil(step / max_step - 1e-9)));
    for (int k = 1; k < pieces; ++k) {
      out.push_back(path[i - 1] + (static_cast<double>(k) / pieces) * (path[i] - path[i - 1]));
    }
    out.push_back(path[i]);
  }
  return out;
}

std::vector<model::HandVector> OmplPath(HandCollisionChecker& checker, InverseKinematics& ik,
                                        const std::vector<int>& fingers,
                                        const model::HandVector& q_pre,
                                        const model::HandVector& q_contact,
                                        const Eigen::Isometry3d& X_WH,
                                        const Eigen::Isometry3d& X_WO, const ApproachConfig& config,
                                        std::string* why) {
  static std::once_flag once;
  std::call_once(once, [&config] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(config.ompl_seed);
  });
  const std::vector<int> k = Coordinates(ik.hand(), fingers);
  const unsigned dim = static_cast<unsigned>(k.size());
  auto space = std::make_shared<JointBox>(dim);
  ob::RealVectorBounds bounds(dim);
  for (unsigned i = 0; i < dim; ++i) {
    bounds.setLow(i, ik.lower_limits()[k[i]]);
    bounds.setHigh(i, ik.upper_limits()[k[i]]);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const CollisionQuery query = ContactQuery(fingers, true);
  auto to_q = [&](const ob::State* s) {
    model::HandVector q = q_pre;
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    for (unsigned i = 0; i < dim; ++i) q[k[i]] = v->values[i];
    return q;
  };
  setup.setStateValidityChecker([&](const ob::State* s) {
    return !checker.CheckCollision(to_q(s), X_WH, X_WO, query).in_collision();
  });
  double range = 0.0;
  for (unsigned i = 0; i < dim; ++i) range = std::max(range, bounds.high[i] - bounds.low[i]);
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      std::min(0.5, config.resolution.max_step_rad / std::max(range, 1e-9) / std::sqrt(dim)));
  ob::ScopedState<> start(space), goal(space);
  for (unsigned i = 0; i < dim; ++i) {
    start[i] = q_pre[k[i]];
    goal[i] = q_contact[k[i]];
  }
  // An invalid start or goal cannot be connected: say so at once (RRT-Connect would wait for
  // a valid goal sample until its time limit, idle).
  if (!setup.getSpaceInformation()->isValid(start.get())) {
    *why += "; no joint-space path: the preshape configuration collides";
    return {};
  }
  if (!setup.getSpaceInformation()->isValid(goal.get())) {
    *why += "; no joint-space path: the contact configuration collides";
    return {};
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerStatus status = setup.solve(config.ompl_time_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    *why += "; OMPL RRT-Connect found no joint-space path in " +
            std::to_string(config.ompl_time_s) + " s (" + status.asString() + ")";
    return {};
  }
  setup.simplifySolution();
  const og::PathGeometric& path = setup.getSolutionPath();
  std::vector<model::HandVector> out;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(to_q(path.getState(i)));
  out.front() = q_pre;
  out.back() = q_contact;
  // RRT-Connect's states are far apart; the path between them is straight in joint space.
  return Densify(out, config.max_joint_jump_rad);
}

// Cumulative joint-space lengths (max-norm) along the path, normalised to [0, 1].
std::vector<double> Fractions(const std::vector<model::HandVector>& path) {
  std::vector<double> f{0.0};
  for (std::size_t i = 1; i < path.size(); ++i) {
    f.push_back(f.back() + (path[i] - path[i - 1]).cwiseAbs().maxCoeff());
  }
  const double total = f.back();
  for (double& x : f) x = total > 0.0 ? x / total : 1.0;
  f.back() = 1.0;
  return f;
}

model::HandVector Interpolate(const std::vector<model::HandVector>& path,
                              const std::vector<double>& fractions, double s) {
  if (s <= 0.0) return path.front();
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (s <= fractions[i]) {
      const double span = fractions[i] - fractions[i - 1];
      const double w = span > 0.0 ? (s - fractions[i - 1]) / span : 1.0;
      return path[i - 1] + w * (path[i] - path[i - 1]);
    }
  }
  return path.back();
}

}  // namespace

void ApproachConfig::Validate() const {
  model::RequirePositive("ApproachConfig", "cartesian_step_m", cartesian_step_m);
  model::RequirePositive("ApproachConfig", "max_joint_jump_rad", max_joint_jump_rad);
  model::RequirePositive("ApproachConfig", "ompl_time_s", ompl_time_s);
  model::RequirePositive("ApproachConfig", "resolution.max_step_m", resolution.max_step_m);
  model::RequirePositive("ApproachConfig", "resolution.max_step_rad", resolution.max_step_rad);
  model::RequirePositive("ApproachConfig", "max_speed_m_per_s", max_speed_m_per_s);
  model::RequirePositive("ApproachConfig", "min_duration_s", min_duration_s);
  if (num_points < 2) {
    throw std::invalid_argument("ApproachConfig: num_points = " + std::to_string(num_points) +
                                " must be at least 2");
  }
  if (!(joint_path_spacing_m >= 0.0) || !std::isfinite(joint_path_spacing_m)) {
    throw std::invalid_argument("ApproachConfig: joint_path_spacing_m = " +
                                std::to_string(joint_path_spacing_m) +
                                " must be finite and >= 0");
  }
}

FingertipApproach PlanFingertipApproach(
    HandCollisionChecker& checker, InverseKinematics& ik, const std::vector<int>& fingers,
    const model::HandVector& q_preshape, const model::HandVector& q_contact,
    const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO, const ApproachConfig& config) {
  return PlanFingertipApproach(checker, ik, fingers, q_preshape, q_contact, X_WH, X_WO, {},
                               config);
}

FingertipApproach PlanFingertipApproach(
    HandCollisionChecker& checker, InverseKinematics& ik, const std::vector<int>& fingers,
    const model::HandVector& q_preshape, const model::HandVector& q_contact,
    const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO,
    const std::vector<FingerJointPath>& joint_paths, const ApproachConfig& config) {
  config.Validate();
  const model::Hand& hand = ik.hand();
  if (q_preshape.size() != hand.num_coordinates() || q_contact.size() != hand.num_coordinates()) {
    throw std::invalid_argument("PlanFingertipApproach: configurations must have " +
                                std::to_string(hand.num_coordinates()) + " coordinates");
  }
  if (fingers.empty()) throw std::invalid_argument("PlanFingertipApproach: no fingers");
  for (int f : fingers) {
    if (f < 0 || f >= hand.num_fingers()) {
      throw std::invalid_argument("PlanFingertipApproach: finger index " + std::to_string(f) +
                                  " out of range");
    }
  }
  if (!joint_paths.empty() && joint_paths.size() != fingers.size()) {
    throw std::invalid_argument("PlanFingertipApproach: " + std::to_string(joint_paths.size()) +
                                " joint paths for " + std::to_string(fingers.size()) + " fingers");
  }
  std::vector<GivenPath> given(fingers.size());
  std::string given_names;
  for (std::size_t i = 0; i < joint_paths.size(); ++i) {
    const FingerJointPath& jp = joint_paths[i];
    if (jp.empty()) continue;
    const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(fingers[i])];
    const std::string name = "PlanFingertipApproach: the joint path of finger '" + finger.name + "'";
    for (const model::HandVector& q : jp) {
      if (q.size() != hand.num_coordinates() || !q.allFinite())
        throw std::invalid_argument(name + " has a configuration of the wrong size or not finite");
    }
    if (JointStep(hand, {fingers[i]}, jp.front(), q_preshape) > 1e-12 ||
        JointStep(hand, {fingers[i]}, jp.back(), q_contact) > 1e-12) {
      throw std::invalid_argument(name + " must start at the preshape and end at the contact");
    }
    GivenPath& g = given[i];
    g.q = jp;
    g.fraction.push_back(0.0);
    for (std::size_t k = 1; k < jp.size(); ++k) {
      if (JointStep(hand, {fingers[i]}, jp[k - 1], jp[k]) > config.max_joint_jump_rad) {
        throw std::invalid_argument(name + " has a step larger than max_joint_jump_rad at " +
                                    std::to_string(k));
      }
      g.fraction.push_back(g.fraction.back() + (ik.CalcSphereCentre(fingers[i], jp[k]) -
                                                ik.CalcSphereCentre(fingers[i], jp[k - 1]))
                                                   .norm());
    }
    g.fingertip_length_m = g.fraction.back();
    for (double& x : g.fraction) x = g.fingertip_length_m > 0.0 ? x / g.fingertip_length_m : 1.0;
    g.fraction.back() = 1.0;
    given_names += (given_names.empty() ? "" : ", ") + finger.name;
  }
  FingertipApproach result;
  const CollisionQuery query = ContactQuery(fingers, true);
  std::string why;
  std::vector<model::HandVector> path =
      StraightPath(ik, fingers, given, q_preshape, q_contact, config, &why);
  const std::string direct_name =
      given_names.empty() ? "the straight fingertip lines"
                          : "the straight fingertip lines with the given joint paths";
  if (!path.empty()) {
    std::vector<HandWaypoint> w;
    for (const model::HandVector& q : path) w.push_back({q, X_WH});
    const PathCheckResult check = checker.CheckPath(w, X_WO, query, config.resolution);
    result.samples_checked += check.samples_checked;
    if (check.collision_free) {
      result.direct = true;
      result.straight = given_names.empty();
    } else {
      why = direct_name + " collide: " + Describe(hand, check.report.pairs.front());
      path.clear();
    }
  }
  if (path.empty()) {
    path = OmplPath(checker, ik, fingers, q_preshape, q_contact, X_WH, X_WO, config, &why);
    if (path.empty()) {
      result.message = why;
      return result;
    }
    std::vector<HandWaypoint> w;
    for (const model::HandVector& q : path) w.push_back({q, X_WH});
    const PathCheckResult check = checker.CheckPath(w, X_WO, query, config.resolution);
    result.samples_checked += check.samples_checked;
    if (!check.collision_free) {
      result.message = why + "; the OMPL path collides at dense samples: " +
                       Describe(hand, check.report.pairs.front());
      return result;
    }
  }
  // The path is one continuous joint motion (the march and the subdivision make it so; a
  // violation is a rejection, never a written jump).
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double step = JointStep(hand, fingers, path[i - 1], path[i]);
    if (step > config.max_joint_jump_rad) {
      char b[160];
      std::snprintf(b, sizeof b,
                    "the fingertip path has a %.3f rad joint step between points %zu and %zu, "
                    "more than %.3f rad",
                    step, i - 1, i, config.max_joint_jump_rad);
      result.message = b;
      return result;
    }
  }
  // Timing: longest Cartesian fingertip path length over the speed.
  const std::vector<double> fractions = Fractions(path);
  double longest = 0.0;
  for (int f : fingers) {
    double len = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      len += (ik.CalcSphereCentre(f, path[i]) - ik.CalcSphereCentre(f, path[i - 1])).norm();
    }
    longest = std::max(longest, len);
  }
  result.duration_s = std::max(config.min_duration_s, longest / config.max_speed_m_per_s);
  result.paths.assign(fingers.size(), {});
  // The configuration at the fraction s of the path, joint-linear between its configurations
  // (what the collision check sampled).
  auto along = [&](double s) { return Interpolate(path, fractions, s); };
  // A joint-space path moves the fingertips on arcs, and the executor follows the written
  // points by straight segments: with joint_path_spacing_m, one point per that much of the
  // longest fingertip path (at least num_points).
  int num_points =
      result.straight || config.joint_path_spacing_m <= 0.0
          ? config.num_points
          : std::max(config.num_points,
                     1 + static_cast<int>(std::ceil(longest / config.joint_path_spacing_m)));
  // More points where that spacing is not enough: the written chords must stay within
  // kChordTolerance_m of the fingertip curves (checked at every chord's middle instant, where a
  // circular arc leaves its chord farthest), so the executor follows the joint path.
  if (!result.straight && config.joint_path_spacing_m > 0.0) {
    auto profile = [](double u) { return u * u * (3.0 - 2.0 * u); };
    for (int round = 0; round < 8; ++round) {
      double worst = 0.0;
      model::HandVector q_a = path.front();
      for (int p = 1; p < num_points && worst <= kChordTolerance_m; ++p) {
        const double u0 = static_cast<double>(p - 1) / (num_points - 1);
        const double u1 = static_cast<double>(p) / (num_points - 1);
        const model::HandVector q_b =
            p == num_points - 1 ? path.back() : along(profile(u1));
        const model::HandVector q_m = along(profile(0.5 * (u0 + u1)));
        for (int f : fingers) {
          const Eigen::Vector3d a = ik.CalcSphereCentre(f, q_a), b = ik.CalcSphereCentre(f, q_b);
          const Eigen::Vector3d m = ik.CalcSphereCentre(f, q_m) - a;
          const Eigen::Vector3d ab = b - a;
          const double t = ab.squaredNorm() > 0.0 ? std::clamp(m.dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
          worst = std::max(worst, (m - t * ab).norm());
        }
        q_a = q_b;
      }
      if (worst <= kChordTolerance_m) break;
      num_points = 2 * num_points - 1;  // halves every chord
    }
  }
  for (int p = 0; p < num_points; ++p) {
    const double u = static_cast<double>(p) / (num_points - 1);
    const double s = u * u * (3.0 - 2.0 * u);
    const model::HandVector q =
        p == num_points - 1 ? path.back() : along(s);
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      result.paths[i].push_back({u * result.duration_s, ik.CalcSphereCentre(fingers[i], q)});
    }
  }
  result.q_path = std::move(path);
  result.solved = true;
  if (result.straight) {
    result.message = "straight fingertip lines";
  } else if (result.direct) {
    std::string lines;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      if (given[i].q.empty())
        lines += (lines.empty() ? "" : ", ") + hand.fingers()[static_cast<std::size_t>(fingers[i])].name;
    }
    result.message = "the given joint paths for " + given_names +
                     (lines.empty() ? "" : ", straight fingertip lines for " + lines);
  } else {
    result.message = "OMPL RRT-Connect joint-space path (" + why + ")";
  }
  return result;
}

}  // namespace vsg::planner
