#pragma once
/// @file
/// The pose track of one trial as the results store keeps it (schema version 6, table
/// `tracks`): what the 3D viewer (reports/viewer.h) needs to replay the trial, in the world
/// frame W, sampled where the trial's CSV log is written plus the final instant (model::PoseTrack,
/// as sim::RunTrialWithTrack records it), and its compact binary encoding.
///
/// The encoding quantizes every number to the viewer's rounding (reports/viewer.h): positions
/// and spring lengths to 0.1 mm, quaternion components and joint coordinates to 1e-4, forces to
/// 1 mN, times to 0.1 ms; per channel the integers of successive samples are stored as
/// zig-zag varint differences (a sample differs little from the one before, so most take one
/// byte). No general-purpose compressor: the arrays are compact by themselves.

#include <string>
#include <string_view>

#include "model/pose_track.h"

namespace vsg::analysis {

/// Quantization steps of the encoding (the viewer's, reports/viewer.h).
inline constexpr double kTrackPositionStep_m = 1e-4;
inline constexpr double kTrackAngleStep = 1e-4;
inline constexpr double kTrackForceStep_N = 1e-3;
inline constexpr double kTrackTimeStep_s = 1e-4;

/// The compact binary form of `track` (a BLOB of the store).
/// @throws std::invalid_argument naming the sample and the field when a sample's sizes differ
/// from the first sample's, a phase index is outside phase_names, times do not increase, or a
/// number is not finite or too large for the quantization (|value| / step ≥ 2⁶²).
[[nodiscard]] std::string EncodePoseTrack(const model::PoseTrack& track);

/// Reads EncodePoseTrack's bytes back: every value as quantized (within half a step of the
/// original), the rotations re-normalized. `what` names the source in messages.
/// @throws std::invalid_argument naming `what` when the bytes are not a pose track (wrong
/// magic or version, truncated, trailing bytes, counts out of range).
[[nodiscard]] model::PoseTrack DecodePoseTrack(std::string_view bytes, const std::string& what);

}  // namespace vsg::analysis
