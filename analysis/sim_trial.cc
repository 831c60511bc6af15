#include "analysis/sim_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#ifndef VSG_VERSION
#error "VSG_VERSION must be defined by the build"
#endif

namespace vsg::analysis {

std::string_view SoftwareVersion() { return VSG_VERSION; }

TrialRecord MakeRecord(const TrialSpec& spec, const sim::TrialResult& result,
                       std::string_view software_version) {
  TrialRecord r;
  r.spec = spec;
  r.outcome = std::string(sim::ToString(result.outcome));
  r.success = result.outcome == sim::TrialOutcome::kSuccess;
  r.first_contact_finger = result.first_contact_finger;
  r.first_contact_time_s = result.first_contact_finger >= 0 ? result.first_contact_time_s : 0.0;
  r.first_touch_finger = result.first_touch_finger;
  r.first_touch_time_s = result.first_touch_finger >= 0 ? result.first_touch_time_s : 0.0;
  r.displacement_at_detection_m =
      result.first_contact_finger >= 0 ? result.displacement_at_detection_m : 0.0;
  r.displacement_before_lift_m = result.displacement_before_lift_m;
  r.peak_force_N = result.peak_finger_force_N;
  r.sim_time_s = result.sim_time_s;
  r.wall_time_s = result.wall_time_s;
  r.friction = result.friction;
  r.mass_kg = result.object_mass_kg;
  r.sensor_noise_N_m = result.torque_noise_N_m;
  r.pose_noise_m = std::hypot(result.perturbation.dx_m, result.perturbation.dy_m);
  r.software_version = std::string(software_version);
  const sim::TrialDisturbance& d = result.disturbance;
  if (d.tested) {
    r.disturb_tested = true;
    r.disturb_passed = d.passed;
    for (int k = 0; k < sim::kNumDisturbances; ++k) {
      if (d.held[static_cast<std::size_t>(k)]) r.disturb_held_mask |= 1 << k;
    }
    r.disturb_displacement_m.assign(d.displacement_m.begin(), d.displacement_m.end());
    r.disturb_detail = d.detail;
  }
  ValidateRecord(r);
  return r;
}

SimTrialRunner::SimTrialRunner(model::Hand hand, model::Object object, model::GraspPlan plan,
                               std::string plan_sha256, sim::TrialConfig config)
    : hand_(std::move(hand)),
      object_(std::move(object)),
      plan_(std::move(plan)),
      plan_sha256_(std::move(plan_sha256)),
      config_(std::move(config)) {
  config_.Validate();
  // EnumerateTrials checks the digest format; an empty grid of one cell is enough for that.
  GridSpec one;
  one.range_x_m = 0.0;
  one.range_y_m = 0.0;
  one.trials_per_cell = 1;
  (void)EnumerateTrials(plan_sha256_, one);
}

void SimTrialRunner::CheckPlan(const TrialSpec& spec) const {
  if (spec.plan_sha256 != plan_sha256_) {
    throw std::invalid_argument("sim trial: the trial's plan " + spec.plan_sha256 +
                                " is not the runner's plan " + plan_sha256_);
  }
}

TrialRecord SimTrialRunner::Run(const TrialSpec& spec, std::string* csv_log,
                                bool record_track) const {
  CheckPlan(spec);
  std::ostringstream log;
  model::PoseTrack track;
  const sim::TrialResult result =
      record_track ? sim::RunTrialWithTrack(hand_, object_, plan_, spec.controller, spec.trial,
                                            config_, &track, csv_log != nullptr ? &log : nullptr)
                   : sim::RunTrial(hand_, object_, plan_, spec.controller, spec.trial, config_,
                                   csv_log != nullptr ? &log : nullptr);
  if (csv_log != nullptr) *csv_log = log.str();
  TrialRecord record = MakeRecord(spec, result, SoftwareVersion());
  if (record_track) record.pose_track = EncodePoseTrack(track);
  return record;
}

RecordPair SimTrialRunner::RunPair(const TrialSpec& spec, std::string* csv_adaptive,
                                   std::string* csv_non_adaptive, bool record_tracks) const {
  CheckPlan(spec);
  TrialSpec adaptive = spec;
  adaptive.controller = Controller::kAdaptive;
  TrialSpec non_adaptive = spec;
  non_adaptive.controller = Controller::kNonAdaptive;
  std::ostringstream log_adaptive;
  std::ostringstream log_non_adaptive;
  const auto start = std::chrono::steady_clock::now();
  model::PoseTrack track_adaptive;
  model::PoseTrack track_non_adaptive;
  const sim::TrialPair results =
      record_tracks ? sim::RunTrialPairWithTracks(
                          hand_, object_, plan_, spec.trial, config_, &track_adaptive,
                          &track_non_adaptive, csv_adaptive != nullptr ? &log_adaptive : nullptr,
                          csv_non_adaptive != nullptr ? &log_non_adaptive : nullptr)
                    : sim::RunTrialPair(hand_, object_, plan_, spec.trial, config_,
                                        csv_adaptive != nullptr ? &log_adaptive : nullptr,
                                        csv_non_adaptive != nullptr ? &log_non_adaptive : nullptr);
  const double pair_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (csv_adaptive != nullptr) *csv_adaptive = log_adaptive.str();
  if (csv_non_adaptive != nullptr) *csv_non_adaptive = log_non_adaptive.str();

  RecordPair out{MakeRecord(adaptive, results.adaptive, SoftwareVersion()),
                 MakeRecord(non_adaptive, results.non_adaptive, SoftwareVersion())};
  // The pair's wall time, split in proportion to the simulator's own figures (halves when it
  // gives none), so the two records add up to the pair's cost.
  const double wa = results.adaptive.wall_time_s;
  const double wn = results.non_adaptive.wall_time_s;
  const double share = std::isfinite(wa) && std::isfinite(wn) && wa >= 0.0 && wn >= 0.0 &&
                               wa + wn > 0.0
                           ? wa / (wa + wn)
                           : 0.5;
  out.adaptive.wall_time_s = pair_wall_s * share;
  out.non_adaptive.wall_time_s = pair_wall_s - out.adaptive.wall_time_s;
  if (record_tracks) {
    out.adaptive.pose_track = EncodePoseTrack(track_adaptive);
    out.non_adaptive.pose_track = EncodePoseTrack(track_non_adaptive);
  }
  return out;
}

}  // namespace vsg::analysis
