#pragma once
// Shared helpers of the analysis tests: a deterministic fake trial (and pair) and temporary
// folders.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "analysis/runner.h"
#include "analysis/sweep.h"
#include "tests/test_files.h"

namespace vsg::analysis::test {

inline const std::string kPlanHash(64, 'a');

// Uniform in [0, 1) from a seed and a stream number.
inline double Uniform(std::uint64_t seed, std::uint64_t stream) {
  return static_cast<double>(SplitMix64(seed ^ (stream * 0x9e3779b97f4a7c15ULL)) >> 11) * 0x1.0p-53;
}

// A trial whose outcome depends on the error radius, the controller and the seed only:
// success inside a radius of 20 mm (non-adaptive) or 40 mm (adaptive) ± 4 mm seeded jitter.
inline TrialRecord FakeTrial(const TrialSpec& spec) {
  TrialRecord r;
  r.spec = spec;
  const double radius = spec.controller == Controller::kAdaptive ? 0.04 : 0.02;
  const double jitter = 0.008 * (Uniform(spec.trial.seed, 1) - 0.5);
  r.success = std::hypot(spec.trial.error_x_m, spec.trial.error_y_m) < radius + jitter;
  r.outcome =
      r.success ? "success" : (Uniform(spec.trial.seed, 2) < 0.5 ? "pushed_away" : "no_grasp");
  r.first_contact_finger = static_cast<int>(Uniform(spec.trial.seed, 3) * 3.0);
  r.first_contact_time_s = 0.5 + Uniform(spec.trial.seed, 4);
  r.displacement_before_lift_m = 0.01 * Uniform(spec.trial.seed, 5);
  r.peak_force_N = {10.0 * Uniform(spec.trial.seed, 6), 10.0 * Uniform(spec.trial.seed, 7),
                    1.0 / 3.0 + Uniform(spec.trial.seed, 8)};
  r.sim_time_s = 4.0;
  r.wall_time_s = 0.1 + Uniform(spec.trial.seed, 9);
  r.friction = 0.4 + 0.2 * Uniform(spec.trial.seed, 10);
  r.mass_kg = 0.1 + 0.05 * Uniform(spec.trial.seed, 11);
  r.sensor_noise_N_m = 0.005;
  r.pose_noise_m = 0.001 * Uniform(spec.trial.seed, 12);
  r.software_version = "0.1.0-test";
  return r;
}

// Both controllers of the trial key of `spec`, as two FakeTrial calls would give them.
inline RecordPair FakePair(const TrialSpec& spec) {
  TrialSpec a = spec;
  a.controller = Controller::kAdaptive;
  TrialSpec n = spec;
  n.controller = Controller::kNonAdaptive;
  return RecordPair{FakeTrial(a), FakeTrial(n)};
}

using TempDir = vsg::testing::TempDir;

}  // namespace vsg::analysis::test
