#include "planner/arm_path.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "model/format.h"
#include "model/validate.h"

namespace vsg::planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Eigen::Isometry3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

void RequireRigid(const Isometry3d& X, const char* what) {
  const Eigen::Matrix3d R = X.linear();
  const bool finite = X.translation().allFinite() && R.allFinite();
  if (!finite || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      R.determinant() <= 0.0) {
    throw std::invalid_argument(std::string("PlanArmTransit: ") + what +
                                " must be a finite rigid transform");
  }
}

// SE(3) without OMPL's default projection (RRT-Connect and the simplifier use none; see
// approach.cc for why the default one is avoided).
class PoseSpace : public ob::SE3StateSpace {
 public:
  void registerProjections() override {}
};

// A quaternion with w ≥ 0 (the same rotation).
Quaterniond Canonical(Quaterniond q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

model::ArmWaypoint Waypoint(double t_s, const Vector3d& p, const Quaterniond& q) {
  const Quaterniond c = Canonical(q);
  return {t_s, p, {c.w(), c.x(), c.y(), c.z()}};
}

// The samples from a to b: the fewest equal steps moving at most max_step_m and turning at
// most max_step_rad each, both ends included.
int StepsBetween(const Vector3d& pa, const Quaterniond& qa, const Vector3d& pb,
                 const Quaterniond& qb, const PathResolution& r) {
  const double length = (pb - pa).norm();
  const double angle = qa.angularDistance(qb);
  return std::max({1, static_cast<int>(std::ceil(length / r.max_step_m)),
                   static_cast<int>(std::ceil(angle / r.max_step_rad))});
}

class TransitChecker {
 public:
  TransitChecker(HandCollisionChecker& checker, const model::HandVector& q,
                 const Isometry3d& X_WO)
      : checker_(checker), q_(q), X_WO_(X_WO) {}

  double Distance(const Vector3d& p, const Quaterniond& q) {
    Isometry3d X = Isometry3d::Identity();
    X.translation() = p;
    X.linear() = q.normalized().toRotationMatrix();
    ++samples_;
    const DistanceReport d = checker_.CalcMinimumDistance(q_, X, X_WO_);
    if (d.distance_m < min_m_) {
      min_m_ = d.distance_m;
      min_what_ = Describe(checker_.hand(), d.closest);
    }
    return d.distance_m;
  }

  // Smallest distance over the samples of the piecewise motion through the waypoints.
  double Along(const std::vector<std::pair<Vector3d, Quaterniond>>& poses,
               const PathResolution& r) {
    double least = Distance(poses.front().first, poses.front().second);
    for (std::size_t i = 1; i < poses.size(); ++i) {
      const auto& [pa, qa] = poses[i - 1];
      const auto& [pb, qb] = poses[i];
      const int n = StepsBetween(pa, qa, pb, qb, r);
      for (int k = 1; k <= n; ++k) {
        const double u = static_cast<double>(k) / n;
        least = std::min(least, Distance(pa + u * (pb - pa), qa.slerp(u, qb)));
      }
    }
    return least;
  }

  int samples() const { return samples_; }
  double min_m() const { return min_m_; }
  const std::string& min_what() const { return min_what_; }
  void ResetMinimum() {
    min_m_ = std::numeric_limits<double>::infinity();
    min_what_.clear();
  }

 private:
  HandCollisionChecker& checker_;
  const model::HandVector& q_;
  const Isometry3d& X_WO_;
  int samples_{0};
  double min_m_{std::numeric_limits<double>::infinity()};
  std::string min_what_;
};

std::string Mm(double m) { return model::FormatG(m * 1000.0, 3); }

}  // namespace

void ArmTransitConfig::Validate() const {
  model::RequirePositive("ArmTransitConfig", "clearance_m", clearance_m);
  model::RequirePositive("ArmTransitConfig", "ompl_time_s", ompl_time_s);
  model::RequirePositive("ArmTransitConfig", "workspace_margin_m", workspace_margin_m);
  model::RequirePositive("ArmTransitConfig", "resolution.max_step_m", resolution.max_step_m);
  model::RequirePositive("ArmTransitConfig", "resolution.max_step_rad", resolution.max_step_rad);
  model::RequirePositive("ArmTransitConfig", "max_speed_m_per_s", max_speed_m_per_s);
  model::RequirePositive("ArmTransitConfig", "max_turn_rad_per_s", max_turn_rad_per_s);
  model::RequirePositive("ArmTransitConfig", "min_duration_s", min_duration_s);
}

ArmTransit PlanArmTransit(HandCollisionChecker& checker, const model::HandVector& q_preshape,
                          const Isometry3d& X_WH_start, const Isometry3d& X_WH_goal,
                          const Isometry3d& X_WO, const ArmTransitConfig& config) {
  config.Validate();
  RequireRigid(X_WH_start, "X_WH_start");
  RequireRigid(X_WH_goal, "X_WH_goal");
  RequireRigid(X_WO, "X_WO");
  if (q_preshape.size() != checker.hand().num_coordinates() || !q_preshape.allFinite()) {
    throw std::invalid_argument("PlanArmTransit: q_preshape must have " +
                                std::to_string(checker.hand().num_coordinates()) +
                                " finite coordinates");
  }
  ArmTransit out;
  TransitChecker check(checker, q_preshape, X_WO);
  const Vector3d p0 = X_WH_start.translation(), p1 = X_WH_goal.translation();
  const Quaterniond q0 = Canonical(Quaterniond(X_WH_start.linear()));
  Quaterniond q1 = Canonical(Quaterniond(X_WH_goal.linear()));
  if (q0.dot(q1) < 0.0) q1.coeffs() = -q1.coeffs();  // the short way round
  // Both ends must be free; the motion keeps clearance_m, or as much as its ends have (a goal
  // near the table, as in a side grasp, cannot be approached with more).
  double clearance = config.clearance_m;
  for (const auto& [p, q, name] : {std::tuple{p0, q0, "start"}, std::tuple{p1, q1, "goal"}}) {
    check.ResetMinimum();
    const double d = check.Distance(p, q);
    if (!(d > 0.0)) {
      out.message = std::string("the ") + name + " pose is in collision (" + check.min_what() +
                    ")";
      out.samples_checked = check.samples();
      return out;
    }
    clearance = std::min(clearance, d);
  }
  out.required_clearance_m = clearance;

  std::vector<std::pair<Vector3d, Quaterniond>> poses{{p0, q0}, {p1, q1}};
  check.ResetMinimum();
  const double straight = check.Along(poses, config.resolution);
  std::string straight_why;
  if (straight >= clearance) {
    out.straight = true;
    out.message = "straight motion (" + std::to_string(check.samples()) + " samples checked)";
  } else {
    straight_why = "the straight motion comes " + Mm(straight) + " mm close (" + check.min_what() +
                   ")";
    static std::once_flag once;
    std::call_once(once, [&config] {
      ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
      ompl::RNG::setSeed(config.ompl_seed);
    });
    auto space = std::make_shared<PoseSpace>();
    ob::RealVectorBounds bounds(3);
    const double table_z = checker.config().table ? checker.config().table_z_m : -1e9;
    for (int i = 0; i < 3; ++i) {
      bounds.setLow(static_cast<unsigned>(i), std::min(p0[i], p1[i]) - config.workspace_margin_m);
      bounds.setHigh(static_cast<unsigned>(i), std::max(p0[i], p1[i]) + config.workspace_margin_m);
    }
    bounds.setLow(2, std::max(bounds.low[2], table_z));
    space->setBounds(bounds);
    og::SimpleSetup setup(space);
    auto to_pose = [](const ob::State* s) {
      const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
      const ob::SO3StateSpace::StateType& r = se3->rotation();
      return std::pair{Vector3d(se3->getX(), se3->getY(), se3->getZ()),
                       Quaterniond(r.w, r.x, r.y, r.z).normalized()};
    };
    setup.setStateValidityChecker([&](const ob::State* s) {
      const auto [p, q] = to_pose(s);
      return check.Distance(p, q) >= clearance;
    });
    setup.getSpaceInformation()->setStateValidityCheckingResolution(
        std::min(0.01, config.resolution.max_step_m / space->getMaximumExtent()));
    ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
    start->setXYZ(p0.x(), p0.y(), p0.z());
    start->rotation().w = q0.w();
    start->rotation().x = q0.x();
    start->rotation().y = q0.y();
    start->rotation().z = q0.z();
    goal->setXYZ(p1.x(), p1.y(), p1.z());
    goal->rotation().w = q1.w();
    goal->rotation().x = q1.x();
    goal->rotation().y = q1.y();
    goal->rotation().z = q1.z();
    setup.setStartAndGoalStates(start, goal);
    setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
    const ob::PlannerStatus status = setup.solve(config.ompl_time_s);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      out.message = straight_why + "; OMPL RRT-Connect found no SE(3) path in " +
                    std::to_string(config.ompl_time_s) + " s (" + status.asString() + ")";
      out.samples_checked = check.samples();
      return out;
    }
    setup.simplifySolution();
    const og::PathGeometric& path = setup.getSolutionPath();
    poses.clear();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      poses.push_back(to_pose(path.getState(i)));
    }
    poses.front() = {p0, q0};
    poses.back() = {p1, q1};
    for (std::size_t i = 1; i < poses.size(); ++i) {  // each segment the short way round
      if (poses[i - 1].second.dot(poses[i].second) < 0.0) {
        poses[i].second.coeffs() = -poses[i].second.coeffs();
      }
    }
    // The check of the result, independent of OMPL's motion validation.
    check.ResetMinimum();
    const double least = check.Along(poses, config.resolution);
    if (least < clearance) {
      out.message = straight_why + "; the OMPL path comes " + Mm(least) + " mm close (" +
                    check.min_what() + ") between its states";
      out.samples_checked = check.samples();
      return out;
    }
    out.message = straight_why + "; OMPL RRT-Connect SE(3) path of " +
                  std::to_string(poses.size()) + " poses";
  }
  out.min_clearance_m = check.min_m();
  out.samples_checked = check.samples();

  // Timing.
  std::vector<double> t{0.0};
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double length = (poses[i].first - poses[i - 1].first).norm();
    const double angle = poses[i - 1].second.angularDistance(poses[i].second);
    t.push_back(t.back() + std::max(length / config.max_speed_m_per_s,
                                    angle / config.max_turn_rad_per_s));
  }
  const double scale = t.back() < config.min_duration_s
                           ? config.min_duration_s / std::max(t.back(), 1e-12)
                           : 1.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    out.waypoints.push_back(Waypoint(t[i] * scale, poses[i].first, poses[i].second));
  }
  out.waypoints.back().q_WH_wxyz = [&] {
    const Quaterniond g = Canonical(Quaterniond(X_WH_goal.linear()));
    return std::array<double, 4>{g.w(), g.x(), g.y(), g.z()};
  }();
  out.duration_s = out.waypoints.back().t_s;
  out.solved = true;
  return out;
}

}  // namespace vsg::planner
