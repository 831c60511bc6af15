#include "analysis/sim_trial.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <thread>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

SimTrialRunner GlueStickRunner() {
  datasets::LoadedPlan plan = datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top");
  return SimTrialRunner(datasets::LoadHand("dlr-hit-ii").hand,
                        datasets::LoadObject("glue-stick").object, std::move(plan.plan),
                        plan.sha256);
}

TrialSpec Spec(const SimTrialRunner& runner, Controller controller, double ex, double ey,
               std::uint64_t seed) {
  TrialSpec s;
  s.plan_sha256 = runner.plan_sha256();
  s.controller = controller;
  s.error_x_m = ex;
  s.error_y_m = ey;
  s.seed = seed;
  return s;
}

TEST(SimTrialTest, OutcomeVocabularyIsSims) {
  const sim::TrialOutcome all[] = {
      sim::TrialOutcome::kSuccess,   sim::TrialOutcome::kDroppedOnLift,
      sim::TrialOutcome::kTippedOver, sim::TrialOutcome::kPushedAway,
      sim::TrialOutcome::kNoGrasp,   sim::TrialOutcome::kSimulationDiverged,
      sim::TrialOutcome::kControllerFault};
  ASSERT_EQ(std::size(all), std::size(kTrialOutcomes));
  for (std::size_t k = 0; k < std::size(all); ++k) {
    EXPECT_EQ(sim::ToString(all[k]), kTrialOutcomes[k]);
  }
  EXPECT_EQ(ToStrategy(Controller::kAdaptive), executor::Strategy::kAdaptive);
  EXPECT_EQ(ToStrategy(Controller::kNonAdaptive), executor::Strategy::kNonAdaptive);
}

TEST(SimTrialTest, RecordCarriesTheSimulatorsResultAndCsv) {
  const SimTrialRunner runner = GlueStickRunner();
  const TrialSpec spec = Spec(runner, Controller::kNonAdaptive, 0.005, -0.01, 42);
  std::string csv;
  const TrialRecord rec = runner.Run(spec, &csv);
  // The same trial straight through sim::RunTrial.
  std::ostringstream log;
  const sim::TrialResult direct =
      sim::RunTrial(runner.hand(), runner.object(), runner.plan(),
                    executor::Strategy::kNonAdaptive, ToSimSpec(spec), runner.config(), &log);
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
