#include "planner/lift_hold.h"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/QP_options.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace vsg::planner {
namespace {

bool Unit(const Eigen::Vector3d& v) { return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-6; }

void Validate(const LiftHoldQuery& q) {
  const std::size_t n = q.points_m.size();
  if (n < 1 || q.normals_in.size() != n || q.squeeze_normal_N.size() != n ||
      q.joint_jacobians.size() != n || q.effort_limits_N_m.size() != n) {
    throw std::invalid_argument(
        "CalcLiftHoldFactor: at least one contact, with one normal, squeeze, joint Jacobian and "
        "effort limit vector each");
  }
  if (!Unit(q.up)) throw std::invalid_argument("CalcLiftHoldFactor: up must be a unit vector");
  if (!q.center_of_mass_m.allFinite()) {
    throw std::invalid_argument("CalcLiftHoldFactor: the centre of mass must be finite");
  }
  if (!std::isfinite(q.weight_N) || q.weight_N <= 0.0) {
    throw std::invalid_argument("CalcLiftHoldFactor: weight_N must be finite and positive");
  }
  if (!std::isfinite(q.friction) || q.friction <= 0.0) {
    throw std::invalid_argument("CalcLiftHoldFactor: friction must be finite and positive");
  }
  if (q.cone_edges < 3) {
    throw std::invalid_argument("CalcLiftHoldFactor: cone_edges must be >= 3");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::MatrixXd& J = q.joint_jacobians[i];
    const Eigen::VectorXd& tau = q.effort_limits_N_m[i];
    if (!q.points_m[i].allFinite() || !Unit(q.normals_in[i]) ||
        !std::isfinite(q.squeeze_normal_N[i]) || q.squeeze_normal_N[i] < 0.0) {
      throw std::invalid_argument("CalcLiftHoldFactor: contact " + std::to_string(i) +
                                  ": non-finite point, non-unit normal or bad squeeze");
    }
    if (J.rows() != 3 || J.cols() == 0 || J.cols() != tau.size() || !J.allFinite() ||
        !tau.allFinite() || (tau.array() <= 0.0).any()) {
      throw std::invalid_argument("CalcLiftHoldFactor: contact " + std::to_string(i) +
                                  ": the joint Jacobian must be 3 x k (k > 0, finite) with k "
                                  "finite positive effort limits");
    }
  }
}

}  // namespace

LiftHoldResult CalcLiftHoldFactor(const LiftHoldQuery& q) {
  Validate(q);
  const int n = static_cast<int>(q.points_m.size());
  const int m = q.cone_edges;
  const int s_var = n * m;  // λ_ik (contact i, edge k), then s
  using Program = CGAL::Quadratic_program<double>;
  // Every variable ≥ 0 (λ in the pyramid, s ≥ 0), no upper bounds; rows set one by one.
  Program lp(CGAL::EQUAL, true, 0.0, false, 0.0);
  // The moment rows: about x, y, z, or for two contacts the two axes across their line (two
  // point contacts leave the object free to turn about it, as hold.h takes it).
  std::vector<Eigen::Vector3d> moment_axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                              Eigen::Vector3d::UnitZ()};
  if (n == 2 && (q.points_m[1] - q.points_m[0]).norm() > 1e-9) {
    const Eigen::Vector3d u = (q.points_m[1] - q.points_m[0]).normalized();
    const Eigen::Vector3d b1 = u.unitOrthogonal();
    moment_axes = {b1, u.cross(b1)};
  }
  const int balance_rows = 3 + static_cast<int>(moment_axes.size());
  // The balance rows: Σ λ_ik w_ik − s (W up, 0) = 0, w = (f, (p − c) × f).
  for (int row = 0; row < balance_rows; ++row) {
    lp.set_r(row, CGAL::EQUAL);
    lp.set_b(row, 0.0);
  }
  for (int row = 0; row < 3; ++row) {
    const double need = q.weight_N * q.up[row];
    if (need != 0.0) lp.set_a(s_var, row, -need);
  }
  int row = balance_rows;
  for (int i = 0; i < n; ++i) {
    const std::size_t ii = static_cast<std::size_t>(i);
    const Eigen::Vector3d& nrm = q.normals_in[ii];
    const Eigen::Vector3d t1 = nrm.unitOrthogonal(), t2 = nrm.cross(t1);
    const Eigen::Vector3d r = q.points_m[ii] - q.center_of_mass_m;
    const Eigen::MatrixXd& J = q.joint_jacobians[ii];
    const Eigen::VectorXd& tau = q.effort_limits_N_m[ii];
    const int normal_row = row++;
    const int joint_row = row;
    row += 2 * static_cast<int>(tau.size());
    // Σ_k λ_ik ≥ the squeeze.
    lp.set_r(normal_row, CGAL::LARGER);
    lp.set_b(normal_row, q.squeeze_normal_N[ii]);
    for (int j = 0; j < tau.size(); ++j) {
      lp.set_r(joint_row + 2 * j, CGAL::SMALLER);
      lp.set_b(joint_row + 2 * j, tau[j]);
      lp.set_r(joint_row + 2 * j + 1, CGAL::SMALLER);
      lp.set_b(joint_row + 2 * j + 1, tau[j]);
    }
    for (int k = 0; k < m; ++k) {
      const double th = 2.0 * std::numbers::pi * k / m;
      const Eigen::Vector3d f = nrm + q.friction * (std::cos(th) * t1 + std::sin(th) * t2);
      const Eigen::Vector3d mo = r.cross(f);
      const int var = i * m + k;
      for (int c = 0; c < 3; ++c) {
        if (f[c] != 0.0) lp.set_a(var, c, f[c]);
      }
      for (std::size_t a = 0; a < moment_axes.size(); ++a) {
        const double mo_a = moment_axes[a].dot(mo);
        if (mo_a != 0.0) lp.set_a(var, 3 + static_cast<int>(a), mo_a);
      }
      lp.set_a(var, normal_row, 1.0);
      const Eigen::VectorXd tau_per_unit = J.transpose() * f;
      for (int j = 0; j < tau_per_unit.size(); ++j) {
        if (tau_per_unit[j] == 0.0) continue;
        lp.set_a(var, joint_row + 2 * j, tau_per_unit[j]);
        lp.set_a(var, joint_row + 2 * j + 1, -tau_per_unit[j]);
      }
    }
  }
  lp.set_c(s_var, -1.0);
  // Bland's pricing, as hold.cc's reference solver (the default cycles on these degenerate
  // programs).
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_BLAND);
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> sol =
      CGAL::solve_linear_program(lp, CGAL::Gmpzf(), options);
  LiftHoldResult result;
  if (sol.is_infeasible()) return result;
  result.squeeze_feasible = true;
  if (sol.is_unbounded()) {
    result.factor = std::numeric_limits<double>::infinity();
    return result;
  }
  if (!sol.is_optimal()) {
    throw std::runtime_error("CalcLiftHoldFactor: the linear program has no optimum");
  }
  result.factor = std::max(0.0, -CGAL::to_double(sol.objective_value()));
  return result;
}

LiftHoldResult CalcPlanLiftHold(const model::HandKinematics& kinematics,
                                const std::vector<int>& fingers, const Eigen::Matrix3d& R_WH,
                                const std::vector<Eigen::Vector3d>& touch_W,
                                const std::vector<Eigen::Vector3d>& contact_W,
                                const std::vector<Eigen::Vector3d>& normals_in_W,
                                const std::vector<double>& spring_force_N,
                                const Eigen::Vector3d& center_of_mass_W, double weight_N,
                                double friction, std::vector<double>* squeeze_N) {
  const std::size_t n = fingers.size();
  if (n < 2 || touch_W.size() != n || contact_W.size() != n || normals_in_W.size() != n ||
      spring_force_N.size() != n - 1) {
    throw std::invalid_argument(
        "CalcPlanLiftHold: at least 2 fingers, one touch point, contact and normal per finger "
        "and one spring force per non-thumb finger");
  }
  const model::Hand& hand = kinematics.hand();
  LiftHoldQuery q;
  q.points_m = contact_W;
  q.normals_in = normals_in_W;
  q.squeeze_normal_N.assign(n, 0.0);
  Eigen::Vector3d thumb_pull = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector3d d = touch_W[0] - touch_W[i];
    if (!(d.norm() > 1e-9)) continue;
    const Eigen::Vector3d u = d.normalized();
    q.squeeze_normal_N[i] = spring_force_N[i - 1] * std::max(0.0, u.dot(normals_in_W[i]));
    thumb_pull -= spring_force_N[i - 1] * u;
  }
  q.squeeze_normal_N[0] = std::max(0.0, thumb_pull.dot(normals_in_W[0]));
  for (int f : fingers) {
    if (f < 0 || f >= hand.num_fingers()) {
      throw std::invalid_argument("CalcPlanLiftHold: finger index out of range");
    }
    const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
    q.joint_jacobians.emplace_back(R_WH * kinematics.J_S(f));
    q.effort_limits_N_m.emplace_back(
        hand.effort_limits().segment(finger.first_coordinate, finger.num_coordinates));
  }
  q.center_of_mass_m = center_of_mass_W;
  q.weight_N = weight_N;
  q.friction = friction;
  if (squeeze_N != nullptr) *squeeze_N = q.squeeze_normal_N;
  return CalcLiftHoldFactor(q);
}

}  // namespace vsg::planner
