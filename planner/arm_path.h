#pragma once
/// @file
/// The arm's transit: a collision-free motion of the palm, the hand held in its preshape, from
/// the arm's start pose above the table to the start of the approach (model::ArmMotion::transit).
///
/// Both ends must be free of collision. Every sample of the motion keeps the required
/// clearance: `clearance_m`, or less when an end is closer than that to the object or the
/// table (a side grasp's approach starts next to the table): then the smaller end distance.
///
/// First the straight motion is tried (position linear, orientation by slerp, what an arm's
/// Cartesian controller does between two poses). When some sample of it comes closer than the
/// required clearance to the object or the table, the pose path is planned with OMPL's RRT-Connect
/// (Kuffner and LaValle, ICRA 2000) in SE(3): positions in a box around the start and the goal
/// (above the table), orientations free, every state valid when the FCL minimum distance of
/// the hand shapes to the object and the table is at least the required clearance; then shortcut-
/// simplified (OMPL PathSimplifier). Either result is checked again at PathResolution samples.
///
/// Timing: each segment takes the longer of its length over max_speed_m_per_s and its turn
/// angle over max_turn_rad_per_s; the total is at least min_duration_s (stretched uniformly).
#include <cstdint>
#include <string>
#include <vector>

#include "model/grasp_plan.h"
#include "model/types.h"
#include "planner/collision.h"

namespace vsg::planner {

/// Parameters of PlanArmTransit.
struct ArmTransitConfig {
  double clearance_m{0.01};          ///< > 0: hand shapes to the object and the table
  double ompl_time_s{1.0};           ///< > 0: RRT-Connect time limit
  std::uint32_t ompl_seed{20161215u};  ///< OMPL's global seed (set once per process)
  double workspace_margin_m{0.3};    ///< > 0: the position box grows by this around both ends
  PathResolution resolution{0.005, 0.05};  ///< samples of every check along the motion
  double max_speed_m_per_s{0.15};    ///< > 0: palm speed that sets the timing
  double max_turn_rad_per_s{1.0};    ///< > 0: palm turn rate that sets the timing
  double min_duration_s{0.5};        ///< > 0
  /// @throws std::invalid_argument "ArmTransitConfig: FIELD = VALUE must be …".
  void Validate() const;
};

/// The planned transit.
struct ArmTransit {
  bool solved{false};
  bool straight{false};  ///< the straight motion was used (else OMPL's)
  std::vector<model::ArmWaypoint> waypoints;  ///< start first, the goal last
  double duration_s{0.0};
  double min_clearance_m{0.0};  ///< smallest distance to the object / table over the samples
  double required_clearance_m{0.0};  ///< clearance_m, or the smaller end distance
  int samples_checked{0};
  std::string message;  ///< why it failed, or which method succeeded
};

/// Plans the palm's motion from X_WH_start to X_WH_goal with the hand at q_preshape and the
/// object at X_WO (the checker's table, if any, included). Fails (solved = false, with the
/// reason) when either end is in collision, or OMPL finds no path within its time.
/// @throws std::invalid_argument for an invalid config, a q of the wrong size or a pose that
///         is not a finite rigid transform.
ArmTransit PlanArmTransit(HandCollisionChecker& checker, const model::HandVector& q_preshape,
                          const Eigen::Isometry3d& X_WH_start, const Eigen::Isometry3d& X_WH_goal,
                          const Eigen::Isometry3d& X_WO, const ArmTransitConfig& config = {});

}  // namespace vsg::planner
