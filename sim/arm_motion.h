#pragma once
/// @file
/// The prescribed motion of the "arm" that carries the palm: a queue of straight-line,
/// minimum-jerk moves of the palm origin in the world frame W (the palm orientation is fixed for a
/// run). Each move starts and ends at rest with zero acceleration, so the palm trajectory is C²
/// and joining moves never jolts the plant.

#include <vector>

#include <Eigen/Core>

namespace vsg::sim {

/// Position, velocity and acceleration of the palm origin in W at one time.
struct ArmSample {
  Eigen::Vector3d p_WH_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_WH_m_per_s{Eigen::Vector3d::Zero()};
  Eigen::Vector3d a_WH_m_per_s2{Eigen::Vector3d::Zero()};
};

/// A piecewise minimum-jerk trajectory p(t) = p0 + (p1 − p0)·s(τ), s = 10τ³ − 15τ⁴ + 6τ⁵,
/// τ = (t − t0)/T, held at the last target after the last move.
class ArmTrajectory {
 public:
  /// Starts at rest at p_WH (finite).
  /// @throws std::invalid_argument for a non-finite position.
  explicit ArmTrajectory(const Eigen::Vector3d& p_WH_m);

  /// Appends a move to p_target that starts at max(t_now, end of the last move) and lasts
  /// duration_s (> 0, finite). Returns the time the move ends.
  /// @throws std::invalid_argument for a non-finite target or a non-positive duration.
  double AppendMove(double t_now_s, const Eigen::Vector3d& p_target_WH_m, double duration_s);

  /// The trajectory at time t (any finite t; before the first move it is the start point).
  /// @note real-time safe
  ArmSample Evaluate(double t_s) const;

  /// Time the last move ends (0 when there is none).
  double end_time_s() const { return moves_.empty() ? 0.0 : moves_.back().t0 + moves_.back().T; }
  /// The final target.
  const Eigen::Vector3d& final_target_m() const {
    return moves_.empty() ? start_ : moves_.back().p1;
  }

 private:
  struct Move {
    double t0{0.0};
    double T{1.0};
    Eigen::Vector3d p0{Eigen::Vector3d::Zero()};
    Eigen::Vector3d p1{Eigen::Vector3d::Zero()};
  };
  Eigen::Vector3d start_;
  std::vector<Move> moves_;
};

}  // namespace vsg::sim
