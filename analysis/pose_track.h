#pragma once
/// @file
/// The pose track of one trial as the results store keeps it (schema version 6, table
/// `tracks`): what the 3D viewer (reports/viewer.h) needs to replay the trial, in the world
/// frame W, sampled where the trial's CSV log is written plus the final instant (the samples of
/// sim::TrialTrack, analysis::FromSimTrack), and its compact binary encoding.
///
/// The encoding quantizes every number to the viewer's rounding (reports/viewer.h): positions
/// and spring lengths to 0.1 mm, quaternion components and joint coordinates to 1e-4, forces to
/// 1 mN, times to 0.1 ms; per channel the integers of successive samples are stored as
/// zig-zag varint differences (a sample differs little from the one before, so most take one
/// byte). No general-purpose compressor: the arrays are compact by themselves.

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace vsg::analysis {

/// One sample of a pose track, in W.
struct PoseSample {
  double t_s = 0.0;                                       ///< plant time [s]
  int phase = 0;                                          ///< index into PoseTrack::phase_names
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};  ///< the palm
  std::vector<double> q;                                  ///< actuated coordinates [rad]/[m]
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< the object
  /// Per finger of the hand: the force the finger puts on the object [N] (zero when it does
  /// not touch), its force-weighted contact point [m], the executor's contact detection.
  std::vector<Eigen::Vector3d> F_on_object_W_N;
  std::vector<Eigen::Vector3d> p_contact_W_m;
  std::vector<bool> detected;
  /// Per thumb spring of the executor: its length [m] (0: not engaged) and force [N].
  std::vector<double> spring_length_m;
  std::vector<double> spring_force_N;
};

/// The samples of one trial in time order; the last is the trial's final state.
struct PoseTrack {
  std::vector<std::string> phase_names;  ///< "arm_approach", then the executor's phases
  std::vector<PoseSample> samples;
};

/// Quantization steps of the encoding (the viewer's, reports/viewer.h).
inline constexpr double kTrackPositionStep_m = 1e-4;
inline constexpr double kTrackAngleStep = 1e-4;
inline constexpr double kTrackForceStep_N = 1e-3;
inline constexpr double kTrackTimeStep_s = 1e-4;

/// The compact binary form of `track` (a BLOB of the store).
/// @throws std::invalid_argument naming the sample and the field when a sample's sizes differ
/// from the first sample's, a phase index is outside phase_names, times do not increase, or a
/// number is not finite or too large for the quantization (|value| / step ≥ 2⁶²).
[[nodiscard]] std::string EncodePoseTrack(const PoseTrack& track);

/// Reads EncodePoseTrack's bytes back: every value as quantized (within half a step of the
/// original), the rotations re-normalized. `what` names the source in messages.
/// @throws std::invalid_argument naming `what` when the bytes are not a pose track (wrong
/// magic or version, truncated, trailing bytes, counts out of range).
[[nodiscard]] PoseTrack DecodePoseTrack(std::string_view bytes, const std::string& what);

}  // namespace vsg::analysis
