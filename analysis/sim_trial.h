#pragma once
/// @file
/// The adapter analysis → sim: runs an analysis::TrialSpec as a simulated grasp trial
/// (sim::RunTrial), or both controllers of one trial key (sim::RunTrialPair), and turns each
/// sim::TrialResult into the TrialRecord the results store keeps.

#include <string>
#include <string_view>

#include "analysis/pose_track.h"
#include "analysis/runner.h"
#include "analysis/sweep.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"
#include "model/pose_track.h"
#include "sim/trial.h"

namespace vsg::analysis {

/// The vsgrasp version this library was built as (CMake PROJECT_VERSION).
[[nodiscard]] std::string_view SoftwareVersion();

/// The record of `spec` from the simulator's result. outcome is sim::ToString(result.outcome)
/// (the one vocabulary of sim::kTrialOutcomeNames); first_contact_finger is the finger the executor
/// detected first (index into the hand's fingers); peak_force_N per finger of the hand;
/// friction and mass_kg as perturbed; sensor_noise_N_m = sim::TrialResult::torque_noise_N_m (the
/// drawn σ of the torque sensors' white noise; 0 for a hand sensing through the driver's
/// observer); pose_noise_m = |(dx, dy)| of the drawn pose noise.
/// @throws std::invalid_argument if the record fails ValidateRecord (e.g. a non-finite value).
[[nodiscard]] TrialRecord MakeRecord(const TrialSpec& spec, const sim::TrialResult& result,
                                     std::string_view software_version);

/// Runs trials of one plan. Holds the hand, object, plan and config by value; Run and RunPair
/// are const and thread safe: every call builds its own plant (sim::RunTrial and
/// sim::RunTrialPair do), so any number of threads may share one runner.
class SimTrialRunner {
 public:
  /// @throws std::invalid_argument if config.Validate() throws or plan_sha256 is not 64 hex
  /// digits.
  SimTrialRunner(model::Hand hand, model::Object object, model::GraspPlan plan,
                 std::string plan_sha256, sim::TrialConfig config = {});

  /// Runs `spec` (its plan_sha256 must be the runner's). `csv_log`, when given, receives the
  /// trial's time series exactly as sim::RunTrial writes it. With `record_track` the record
  /// carries the trial's pose track (TrialRecord::pose_track, sim::RunTrialWithTrack: the same
  /// trial bit for bit).
  /// @throws std::invalid_argument for a spec of another plan, and whatever sim::RunTrial
  /// throws (a plan the executor rejects for the hand, …).
  /// @note not real-time safe
  [[nodiscard]] TrialRecord Run(const TrialSpec& spec, std::string* csv_log = nullptr,
                                bool record_track = false) const;

  /// Runs both controllers of the trial key of `spec` (its controller is not an input) with
  /// one sim::RunTrialPair call, which shares the simulation the two trials have in common.
  /// The records are those of Run for `spec` with Controller::kAdaptive and with kNonAdaptive,
  /// field for field, except wall_time_s: the pair's wall time (measured around the one
  /// RunTrialPair call) is split between the two records in proportion to the wall times the
  /// simulator reports for them (halves if it reports none), so the two add up to what the pair
  /// really cost and summed wall times, rates and ETAs stay honest. `csv_adaptive` and
  /// `csv_non_adaptive`, when given, receive each trial's time series as Run writes it. With
  /// `record_tracks` both records carry their pose tracks (sim::RunTrialPairWithTracks).
  /// @throws as Run.
  /// @note not real-time safe
  [[nodiscard]] RecordPair RunPair(const TrialSpec& spec, std::string* csv_adaptive = nullptr,
                                   std::string* csv_non_adaptive = nullptr,
                                   bool record_tracks = false) const;

  [[nodiscard]] const model::Hand& hand() const { return hand_; }
  [[nodiscard]] const model::Object& object() const { return object_; }
  [[nodiscard]] const model::GraspPlan& plan() const { return plan_; }
  [[nodiscard]] const std::string& plan_sha256() const { return plan_sha256_; }
  [[nodiscard]] const sim::TrialConfig& config() const { return config_; }

 private:
  // @throws std::invalid_argument if spec's plan is not the runner's.
  void CheckPlan(const TrialSpec& spec) const;

  model::Hand hand_;
  model::Object object_;
  model::GraspPlan plan_;
  std::string plan_sha256_;
  sim::TrialConfig config_;
};

}  // namespace vsg::analysis
