#pragma once
/// @file
/// The pose track of one trial: what a 3D view needs to replay it, in the world frame W. One
/// type for the whole pipeline: the simulator records it (sim::RunTrialWithTrack), the results
/// store encodes it (analysis/pose_track.h) and the viewer draws it (reports/viewer.h).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "model/types.h"

namespace vsg::model {

/// One sample of a pose track, in W.
struct PoseSample {
  double t_s{0.0};                                        ///< plant time [s]
  int phase{0};                                           ///< index into PoseTrack::phase_names
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};  ///< the palm
  HandVector q;                                           ///< actuated coordinates [rad]/[m]
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< the object
  /// Per finger of the hand: the force the finger puts on the object [N] (zero when it does
  /// not touch), its force-weighted contact point on the object [m], the executor's contact
  /// detection.
  std::vector<Eigen::Vector3d> F_on_object_W_N;
  std::vector<Eigen::Vector3d> p_contact_W_m;
  std::vector<bool> detected;
  /// Per thumb spring of the executor: its length [m] (0: not engaged) and force [N].
  std::vector<double> spring_length_m;
  std::vector<double> spring_force_N;
};

/// The samples of one trial in time order; the last is the trial's final state.
struct PoseTrack {
  /// "arm_approach", then the executor's hand phases (executor::ToString) as they occur.
  std::vector<std::string> phase_names;
  std::vector<PoseSample> samples;
};

}  // namespace vsg::model
