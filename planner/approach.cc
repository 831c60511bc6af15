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
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace vsg::planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream s;
    s << "ApproachConfig: " << field << " = " << value << " must be finite and positive";
    throw std::invalid_argument(s.str());
  }
}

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

// Straight fingertip lines by IK continued step by step; empty on failure.
std::vector<model::HandVector> StraightPath(InverseKinematics& ik, const std::vector<int>& fingers,
                                            const model::HandVector& q_pre,
                                            const model::HandVector& q_contact,
                                            const ApproachConfig& config, std::string* why) {
  const model::Hand& hand = ik.hand();
  std::vector<Eigen::Vector3d> a, b;
  double longest = 0.0;
  for (int f : fingers) {
    a.push_back(ik.CalcSphereCentre(f, q_pre));
    b.push_back(ik.CalcSphereCentre(f, q_contact));
    longest = std::max(longest, (b.back() - a.back()).norm());
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(longest / config.cartesian_step_m)));
  std::vector<model::HandVector> path{q_pre};
  model::HandVector q = q_pre;
  for (int s = 1; s <= steps; ++s) {
    const double u = static_cast<double>(s) / steps;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      const int f = fingers[i];
      const IkResult r = ik.SolveFinger(f, a[i] + u * (b[i] - a[i]), q);
      if (r.status != IkStatus::kConverged) {
        *why = "the straight line of finger '" + hand.fingers()[static_cast<std::size_t>(f)].name +
               "' leaves its workspace";
        return {};
      }
      const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
      const double jump =
          (r.q - q).segment(finger.first_coordinate, finger.num_coordinates).cwiseAbs().maxCoeff();
      if (jump > config.max_joint_jump_rad) {
        *why = "the straight line of finger '" + finger.name + "' jumps IK branch";
        return {};
      }
      q.segment(finger.first_coordinate, finger.num_coordinates) =
          r.q.segment(finger.first_coordinate, finger.num_coordinates);
    }
    path.push_back(q);
  }
  // End exactly at the contact configuration (the IK there is the planner's).
  path.back() = q_contact;
  return path;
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
  return out;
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
  RequirePositive("cartesian_step_m", cartesian_step_m);
  RequirePositive("max_joint_jump_rad", max_joint_jump_rad);
  RequirePositive("ompl_time_s", ompl_time_s);
  RequirePositive("resolution.max_step_m", resolution.max_step_m);
  RequirePositive("resolution.max_step_rad", resolution.max_step_rad);
  RequirePositive("max_speed_m_per_s", max_speed_m_per_s);
  RequirePositive("min_duration_s", min_duration_s);
  if (num_points < 2) {
    throw std::invalid_argument("ApproachConfig: num_points = " + std::to_string(num_points) +
                                " must be at least 2");
  }
}

FingertipApproach PlanFingertipApproach(
    HandCollisionChecker& checker, InverseKinematics& ik, const std::vector<int>& fingers,
    const model::HandVector& q_preshape, const model::HandVector& q_contact,
    const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO, const ApproachConfig& config) {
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
  FingertipApproach result;
  const CollisionQuery query = ContactQuery(fingers, true);
  std::string why;
  std::vector<model::HandVector> path =
      StraightPath(ik, fingers, q_preshape, q_contact, config, &why);
  if (!path.empty()) {
    std::vector<HandWaypoint> w;
    for (const model::HandVector& q : path) w.push_back({q, X_WH});
    const PathCheckResult check = checker.CheckPath(w, X_WO, query, config.resolution);
    result.samples_checked += check.samples_checked;
    if (check.collision_free) {
      result.straight = true;
    } else {
      why = "the straight fingertip lines collide: " + Describe(hand, check.report.pairs.front());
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
  for (int p = 0; p < config.num_points; ++p) {
    const double u = static_cast<double>(p) / (config.num_points - 1);
    const double s = u * u * (3.0 - 2.0 * u);
    const model::HandVector q =
        p == config.num_points - 1 ? path.back() : Interpolate(path, fractions, s);
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      result.paths[i].push_back({u * result.duration_s, ik.CalcSphereCentre(fingers[i], q)});
    }
  }
  result.q_path = std::move(path);
  result.solved = true;
  result.message = result.straight ? "straight fingertip lines"
                                   : "OMPL RRT-Connect joint-space path (" + why + ")";
  return result;
}

}  // namespace vsg::planner
