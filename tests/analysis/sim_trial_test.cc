#include "analysis/sim_trial.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "analysis/pose_track.h"
#include "analysis/results_store.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"
#include "tests/test_files.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

SimTrialRunner GlueStickRunner() {
  // The hand-assembled 3-finger plan of session 8, frozen (tests/sim/data/handmade_plans/): the
  // cells below are chosen for its cage.
  datasets::LoadedPlan plan = datasets::LoadPlan(std::string(vsg::test_paths::SourceDir()) +
                                                 "/tests/sim/data/handmade_plans/"
                                                 "glue-stick-3-finger-top.json");
  return SimTrialRunner(datasets::LoadHand("dlr-hit-ii").hand,
                        datasets::LoadObject("glue-stick").object, std::move(plan.plan),
                        plan.sha256);
}

TrialSpec Spec(const SimTrialRunner& runner, Controller controller, double ex, double ey,
               std::uint64_t seed) {
  TrialSpec s;
  s.plan_sha256 = runner.plan_sha256();
  s.controller = controller;
  s.trial.error_x_m = ex;
  s.trial.error_y_m = ey;
  s.trial.seed = seed;
  return s;
}

TEST(SimTrialTest, RecordCarriesTheSimulatorsResultAndCsv) {
  const SimTrialRunner runner = GlueStickRunner();
  const TrialSpec spec = Spec(runner, Controller::kNonAdaptive, 0.005, -0.01, 42);
  std::string csv;
  const TrialRecord rec = runner.Run(spec, &csv);
  // The same trial straight through sim::RunTrial.
  std::ostringstream log;
  const sim::TrialResult direct =
      sim::RunTrial(runner.hand(), runner.object(), runner.plan(), executor::Strategy::kNonAdaptive,
                    spec.trial, runner.config(), &log);
  EXPECT_EQ(rec.spec, spec);
  EXPECT_EQ(rec.outcome, sim::ToString(direct.outcome));
  EXPECT_EQ(rec.success, direct.outcome == sim::TrialOutcome::kSuccess);
  EXPECT_EQ(rec.first_contact_finger, direct.first_contact_finger);
  EXPECT_EQ(rec.displacement_before_lift_m, direct.displacement_before_lift_m);
  EXPECT_EQ(rec.peak_force_N, direct.peak_finger_force_N);
  EXPECT_EQ(rec.sim_time_s, direct.sim_time_s);
  EXPECT_EQ(rec.friction, direct.friction);
  EXPECT_EQ(rec.mass_kg, direct.object_mass_kg);
  EXPECT_DOUBLE_EQ(rec.sensor_noise_N_m,
                   0.005 * direct.perturbation.sensor_noise_scale);  // default σ 0.005 N·m
  EXPECT_EQ(rec.software_version, SoftwareVersion());
  EXPECT_EQ(csv, log.str());
  EXPECT_EQ(csv.substr(0, 4), "t_s,");
}

TEST(SimTrialTest, ThreadsSharingOneRunnerGiveTheSequentialRecords) {
  const SimTrialRunner runner = GlueStickRunner();
  const TrialSpec a = Spec(runner, Controller::kAdaptive, 0.0, 0.0, 3);
  const TrialSpec b = Spec(runner, Controller::kNonAdaptive, -0.01, 0.0, 4);
  TrialRecord ra;
  TrialRecord rb;
  std::thread ta([&] { ra = runner.Run(a); });
  std::thread tb([&] { rb = runner.Run(b); });
  ta.join();
  tb.join();
  TrialRecord sa = runner.Run(a);
  TrialRecord sb = runner.Run(b);
  ra.wall_time_s = sa.wall_time_s = rb.wall_time_s = sb.wall_time_s = 0.0;
  EXPECT_EQ(ra, sa);
  EXPECT_EQ(rb, sb);
}

// RunPair (one sim::RunTrialPair call) gives the records and time series of two Run calls,
// field for field but the wall time, on a cell where no finger touches the stick (100 mm off;
// the index and middle meet each other in the overshoot there, a detected contact since issue
// 16's 5 σ_f threshold, so "no contact" is the no_grasp outcome, not an undetected closing),
// the zero-error cell (contact, both succeed) and 10 mm along +y, where the adaptive grasp
// tips the stick over (its middle stops low on its rising path and the thumb pushes above it).
// Once RunTrialPair shares the common part of the two trials, this cross-checks the shared
// simulation.
TEST(SimTrialTest, RunPairGivesTheRecordsOfTwoRuns) {
  const SimTrialRunner runner = GlueStickRunner();
  struct Case {
    const char* name;
    double ex, ey;
  };
  const Case cases[] = {{"no contact", 0.1, 0.0}, {"contact", 0.0, 0.0}, {"failing", 0.0, 0.01}};
  bool saw_no_contact = false;
  bool saw_contact = false;
  bool saw_failure = false;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    // The controller of the key spec is not an input of RunPair.
    TrialSpec key = Spec(runner, Controller::kNonAdaptive, c.ex, c.ey, 1);
    key.cell_index = 7;
    key.trial_index = 3;
    std::string csv_a;
    std::string csv_n;
    const auto start = std::chrono::steady_clock::now();
    RecordPair pair = runner.RunPair(key, &csv_a, &csv_n);
    const double pair_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    TrialSpec a = key;
    a.controller = Controller::kAdaptive;
    TrialSpec n = key;
    n.controller = Controller::kNonAdaptive;
    std::string run_csv_a;
    std::string run_csv_n;
    TrialRecord ra = runner.Run(a, &run_csv_a);
    TrialRecord rn = runner.Run(n, &run_csv_n);
    // The pair's wall time is split between its records: together at most the call's time.
    EXPECT_GT(pair.adaptive.wall_time_s, 0.0);
    EXPECT_GT(pair.non_adaptive.wall_time_s, 0.0);
    EXPECT_LE(pair.adaptive.wall_time_s + pair.non_adaptive.wall_time_s, pair_wall_s);
    pair.adaptive.wall_time_s = pair.non_adaptive.wall_time_s = 0.0;
    ra.wall_time_s = rn.wall_time_s = 0.0;
    EXPECT_EQ(pair.adaptive, ra);
    EXPECT_EQ(pair.non_adaptive, rn);
    EXPECT_EQ(pair.adaptive.spec, a);
    EXPECT_EQ(pair.non_adaptive.spec, n);
    EXPECT_EQ(csv_a, run_csv_a);
    EXPECT_EQ(csv_n, run_csv_n);
    EXPECT_EQ(csv_a.substr(0, 4), "t_s,");
    for (const TrialRecord* r : {&ra, &rn}) {
      saw_no_contact = saw_no_contact || r->outcome == "no_grasp";
      saw_contact = saw_contact || (r->first_contact_finger >= 0 && r->success);
      saw_failure = saw_failure || (r->outcome != "no_grasp" && !r->success);
    }
  }
  // The three kinds of cell really were covered.
  EXPECT_TRUE(saw_no_contact);
  EXPECT_TRUE(saw_contact);
  EXPECT_TRUE(saw_failure);
  // Without logs it gives the same records.
  TrialSpec key = Spec(runner, Controller::kAdaptive, 0.1, 0.0, 1);
  RecordPair quiet = runner.RunPair(key);
  TrialRecord ra = runner.Run(key);
  quiet.adaptive.wall_time_s = ra.wall_time_s = 0.0;
  EXPECT_EQ(quiet.adaptive, ra);
  TrialSpec foreign = key;
  foreign.plan_sha256 = std::string(64, 'e');
  EXPECT_THROW((void)runner.RunPair(foreign), std::invalid_argument);
}

// Recording the pose tracks changes no number of the records; the stored track, read back from
// a results store and decoded, ends at the trial's final object pose (sim's X_WO_final of a
// plain sim::RunTrial) within 1 mm, and starts at the plan's arm approach.
TEST(SimTrialTest, RecordedTracksLeaveTheRecordsAndEndAtTheFinalObjectPose) {
  const SimTrialRunner runner = GlueStickRunner();
  TrialSpec key = Spec(runner, Controller::kAdaptive, 0.01, 0.0, 3);
  RecordPair plain = runner.RunPair(key);
  RecordPair tracked = runner.RunPair(key, nullptr, nullptr, true);
  ASSERT_FALSE(tracked.adaptive.pose_track.empty());
  ASSERT_FALSE(tracked.non_adaptive.pose_track.empty());
  TrialRecord single = runner.Run(key, nullptr, true);
  ASSERT_FALSE(single.pose_track.empty());

  vsg::testing::TempDir dir("sim_trial_tracks");
  ResultsStore store(dir.path() / "s.sqlite");
  SweepInfo info;
  info.plan_sha256 = runner.plan_sha256();
  info.grid.range_x_m = info.grid.range_y_m = 0.01;
  info.grid.step_m = 0.01;
  info.grid.trials_per_cell = 1;
  const std::int64_t id = store.CreateSweep(info);
  ASSERT_EQ(store.InsertBatch(id, {tracked.adaptive, tracked.non_adaptive}), 2);
  const auto stored = store.GetTracks(id);
  ASSERT_EQ(stored.size(), 2u);

  for (Controller c : kBothControllers) {
    SCOPED_TRACE(std::string(ToString(c)));
    TrialSpec spec = key;
    spec.controller = c;
    const sim::TrialResult direct = sim::RunTrial(runner.hand(), runner.object(), runner.plan(), c,
                                                  spec.trial, runner.config());
    const auto& [stored_spec, bytes] = stored[c == Controller::kAdaptive ? 0 : 1];
    EXPECT_EQ(stored_spec, spec);
    const model::PoseTrack track = DecodePoseTrack(bytes, "stored track");
    ASSERT_GT(track.samples.size(), 100u);
    EXPECT_EQ(track.phase_names.front(), "arm_approach");
    const model::PoseSample& last = track.samples.back();
    EXPECT_LT((last.X_WO.translation() - direct.X_WO_final.translation()).norm(), 1e-3);
    EXPECT_LT(
        Eigen::AngleAxisd(last.X_WO.linear().transpose() * direct.X_WO_final.linear()).angle(),
        1e-3);
    EXPECT_NEAR(last.t_s, direct.sim_time_s, 1e-4);
    EXPECT_EQ(static_cast<int>(last.q.size()), runner.hand().num_coordinates());
  }
  // The same records, field for field (the wall time aside, and the track itself).
  for (TrialRecord* r :
       {&plain.adaptive, &plain.non_adaptive, &tracked.adaptive, &tracked.non_adaptive, &single}) {
    r->wall_time_s = 0.0;
    r->pose_track.clear();
  }
  EXPECT_EQ(tracked.adaptive, plain.adaptive);
  EXPECT_EQ(tracked.non_adaptive, plain.non_adaptive);
  EXPECT_EQ(single, plain.adaptive);
}

TEST(SimTrialTest, RejectsAnotherPlansTrial) {
  const SimTrialRunner runner = GlueStickRunner();
  TrialSpec s = Spec(runner, Controller::kAdaptive, 0.0, 0.0, 1);
  s.plan_sha256 = std::string(64, 'f');
  try {
    (void)runner.Run(s);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("is not the runner's plan"));
  }
}

}  // namespace
}  // namespace vsg::analysis
