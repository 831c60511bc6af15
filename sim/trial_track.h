#pragma once
/// @file
/// A trial's pose track: what a 3D view of the trial needs, sampled where the CSV log is
/// written (every TrialConfig::log_period_s of simulated time) plus the trial's final instant.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "model/types.h"

namespace vsg::sim {

/// One sample, in the world frame W.
struct TrialTrackSample {
  double t_s{0.0};                                        ///< plant time [s]
  int phase{0};                                           ///< index into TrialTrack::phase_names
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};  ///< the palm
  model::HandVector q;                                    ///< measured actuated coordinates
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< the object
  /// Per finger of the hand (ContactSummary): the force the object exerts on the finger [N]
  /// and its contact point [m]; the executor's contact detection.
  std::vector<Eigen::Vector3d> finger_force_W_N;
  std::vector<Eigen::Vector3d> finger_contact_point_W_m;
  std::vector<bool> detected;
  /// Per thumb spring of the executor: length [m] and spring force [N].
  std::vector<double> spring_length_m;
  std::vector<double> spring_force_N;
};

/// The samples of one trial, in time order; the last is the trial's final state.
struct TrialTrack {
  /// "arm_approach", then the executor's hand phases (executor::ToString) as they occur.
  std::vector<std::string> phase_names;
  std::vector<TrialTrackSample> samples;
};

}  // namespace vsg::sim
