// Executor rules on the measured trials that called for them (each test says which).
// ExecutorConfig::hold_planned_squeeze on the trial that showed the need for it: the planner's
// 3-finger glue-stick plan (the built-in one, DLR/HIT II), the stick 25 mm towards the fingers,
// seed 1. The index and middle touch first and push the stick back; before the squeeze hold
// the springs drew the thumb in only until the thumb–index spring was at 35.8 mm against its
// 34.6 mm rest length (0.26–0.30 N, within the thumb's drive friction), the thumb stopped
// about 1 mm short of the stick, and the stick was lifted between the index and the middle
// with the thumb at 0 N: dropped_on_lift, "not held between the thumb and a finger". With the
// hold, the thumb keeps closing until it presses on the stick with the planned squeeze.
#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"
#include "tests/sim/trial_log.h"

namespace vsg::sim {
namespace {

// The built-in 3-finger glue-stick plan (the planner's, DLR/HIT II) with its hand and object.
struct GlueStickPlan {
  datasets::LoadedPlan plan = datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top");
  model::Hand hand = datasets::LoadHand(plan.plan.hand.name).hand;
  model::Object object = datasets::LoadObject(plan.plan.object.name).object;
  int finger(const char* name) const { return *hand.FindFinger(name); }
};

// One adaptive trial of the plan, the stick displaced by (x, y) [m], with the given seed.
TrialResult RunAdaptive(const GlueStickPlan& g, double x_m, double y_m, std::uint64_t seed,
                        std::ostream* log = nullptr) {
  TrialSpec spec;
  spec.error_x_m = x_m;
  spec.error_y_m = y_m;
  spec.seed = seed;
  return RunTrial(g.hand, g.object, g.plan.plan, executor::Strategy::kAdaptive, spec, TrialConfig{},
                  log);
}

// The out-of-reach trials: lifted by the thumb and the middle, the index never touching.
void ExpectLiftedWithoutTheIndex(const GlueStickPlan& g, const TrialResult& r) {
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_EQ(r.peak_finger_force_N[g.finger("index")], 0.0)
      << "not the trial measured: the index touched";
  EXPECT_GT(r.final_finger_force_N[g.finger("thumb")], 1.0);
  EXPECT_GT(r.final_finger_force_N[g.finger("middle")], 1.0);
}

TEST(SqueezeHoldTrialTest, TheThumbReachesAStickPushedTowardsTheFingers) {
  const GlueStickPlan g;
  const TrialResult r = RunAdaptive(g, -0.025, 0.0, 1);
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  const int thumb = g.finger("thumb");
  const int index = g.finger("index");
  ASSERT_EQ(r.first_contact_finger, index) << "not the trial measured";
  // The planned squeeze is K (d_p − l_0) = 2.2 N per thumb spring for this plan; the thumb
  // opposes two of them. 1 N is well above the 0.05 N a touch counts at and well below what
  // the two springs pull with.
  EXPECT_GT(r.final_finger_force_N[thumb], 1.0);
  EXPECT_GT(r.final_finger_force_N[index], 0.5);
}

// ContactDetectionConfig::stop_band_rad on the trial that showed the need for it: the same plan,
// the stick 30 mm towards the fingers, seed 1. The springs draw the thumb in until its distal
// joint strikes its lower stop, 1.2 mm short of the stick; the stop's torque is external to the
// joint-torque observer, and before the band the thumb was declared in contact there at 0 N,
// so the grasp caged and lifted the stick between the index and the middle ("not held between
// the thumb and a finger"). Oracle from the trial's own log: no row has the thumb detected
// before a row where it touches (force above the trial's contact force).
TEST(SqueezeHoldTrialTest, AThumbAtItsJointStopIsNotTakenForAContact) {
  const GlueStickPlan g;
  const TrialConfig config;
  std::ostringstream log;
  const TrialResult r = RunAdaptive(g, -0.030, 0.0, 1, &log);
  const auto columns = testing::ReadCsv(log.str());
  const std::vector<std::string>& t = columns.at("t_s");
  const std::vector<std::string>& contact = columns.at("thumb_contact");
  const std::vector<std::string>& force = columns.at("thumb_force_N");
  const std::vector<std::string>& q = columns.at("thumb_j2_q_rad");
  const std::size_t rows = t.size();
  ASSERT_EQ(contact.size(), rows);
  ASSERT_EQ(force.size(), rows);
  ASSERT_EQ(q.size(), rows);
  bool touched = false, at_stop = false;
  for (std::size_t k = 0; k < rows; ++k) {
    touched = touched || std::stod(force[k]) > config.contact_force_N;
    at_stop = at_stop || std::stod(q[k]) < 0.01;
    if (!touched) {
      ASSERT_EQ(contact[k], "0") << "the thumb detected before it touched, t " << t[k];
    }
  }
  EXPECT_GT(rows, 100u);
  EXPECT_TRUE(at_stop) << "not the trial measured: the thumb's distal joint never neared its stop";
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
}

// A finger out of reach (executor.h) on the first trial that showed the need for it: the plan,
// the stick 20 mm towards the thumb and 10 mm towards the middle, the seed of one of the
// coverage map's trials there. The index, drawn by its spring, stops at its abduction stop
// without reaching the stick, which the thumb and the middle hold. Before the rule the grasp
// never completed, the arm lifted at the grasp timeout with the fingers still in the adaptive
// phase and the stick dropped out (dropped_on_lift); now the grasp completes without the index.
TEST(SqueezeHoldTrialTest, AFingerStoppedShortAtItsJointLimitDoesNotHoldUpTheGrasp) {
  const GlueStickPlan g;
  ExpectLiftedWithoutTheIndex(g, RunAdaptive(g, 0.020, 0.010, 14025891385868559547ULL));
}

// The second: the stick 10 mm towards the thumb and 15 mm towards the middle. The index comes to
// rest off its stops, relaxed at its spring's rest length from the thumb, beside the stick the
// thumb and the middle hold; before the rule the arm lifted at the grasp timeout and the stick
// dropped.
TEST(SqueezeHoldTrialTest, AFingerAtRestBesideTheObjectDoesNotHoldUpTheGrasp) {
  const GlueStickPlan g;
  ExpectLiftedWithoutTheIndex(g, RunAdaptive(g, 0.010, 0.015, 9475316150499092511ULL));
}

}  // namespace
}  // namespace vsg::sim
