#include "sim/trial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "model/grasp_plan.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

// A hand-assembled glue-stick plan of session 8 frozen as a scene
// (tests/sim/data/handmade_plans/: the built-in plans now move with the planner, and the
// findings below are measured on these); empty when the file is missing.
std::string BuiltinPlanText(const std::string& name) {
  const std::string path = std::string(VSG_TEST_DATA_DIR) + "/handmade_plans/glue-stick-" + name;
  std::ifstream in(path);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// DLR/HIT II and the φ30 × 100 mm glue stick standing on the table, grasped from above with
// the hand-assembled 3-finger plan, or, before the example plans are generated, with the 3-finger
// fixture of the model tests.
struct GlueStick {
  model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  model::Object object = datasets::LoadObject("glue-stick").object;
  model::GraspPlan plan = [] {
    const std::string json = BuiltinPlanText("3-finger-top.json");
    if (!json.empty()) return model::GraspPlanFromJson(json, "3-finger-top.json");
    return model::GraspPlanFromJson(
        testing::ReadFile(std::string(VSG_TEST_DATA_DIR) +
                          "/../../model/data/plan_three_finger_glue_stick.json"),
        "plan_three_finger_glue_stick.json");
  }();
};

TEST(TrialTest, OutcomeNamesRoundTrip) {
  const TrialOutcome all[] = {TrialOutcome::kSuccess,         TrialOutcome::kDroppedOnLift,
                              TrialOutcome::kTippedOver,      TrialOutcome::kPushedAway,
                              TrialOutcome::kNoGrasp,         TrialOutcome::kSimulationDiverged,
                              TrialOutcome::kControllerFault, TrialOutcome::kStartOverlap,
                              TrialOutcome::kSimStalled};
  std::set<std::string> names;
  for (TrialOutcome o : all) {
    const std::string name(ToString(o));
    names.insert(name);
    EXPECT_EQ(TrialOutcomeFromString(name), o) << name;
  }
  EXPECT_EQ(names.size(), 9u);
  EXPECT_EQ(ToString(TrialOutcome::kStartOverlap), "start_overlap");
  EXPECT_EQ(ToString(TrialOutcome::kSimStalled), "sim_stalled");
  EXPECT_EQ(ToString(TrialOutcome::kDroppedOnLift), "dropped_on_lift");
  try {
    (void)TrialOutcomeFromString("dropped");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trial outcome 'dropped': unknown"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("controller_fault"), std::string::npos) << e.what();
  }
}

TEST(TrialTest, ConfigAndSpecValidationNameTheField) {
  TrialConfig c;
  EXPECT_NO_THROW(c.Validate());
  c.mass_spread = 1.0;
  try {
    c.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "trial config: mass_spread: must be in [0, 1) (got 1)");
  }
  c = TrialConfig{};
  c.drop_lag_m = 0.005;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  TrialSpec s;
  s.error_yaw_rad = std::nan("");
  try {
    s.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trial spec: error_yaw_rad: must be finite"),
              std::string::npos)
        << e.what();
  }
}

TEST(TrialTest, SeedsGiveDistinctPerturbationsWithinTheirRanges) {
  TrialConfig c;
  std::set<double> friction, mass, dx;
  std::set<std::uint64_t> noise_seeds;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const TrialPerturbation p = DrawPerturbation(c, seed);
    const TrialPerturbation again = DrawPerturbation(c, seed);
    EXPECT_EQ(p.friction_scale, again.friction_scale);
    EXPECT_EQ(p.dyaw_rad, again.dyaw_rad);
    EXPECT_EQ(p.noise_seed, again.noise_seed);
    EXPECT_GE(p.friction_scale, 1.0 - c.friction_spread);
    EXPECT_LE(p.friction_scale, 1.0 + c.friction_spread);
    EXPECT_GE(p.mass_scale, 1.0 - c.mass_spread);
    EXPECT_LE(p.mass_scale, 1.0 + c.mass_spread);
    EXPECT_GE(p.sensor_noise_scale, 1.0 - c.sensor_noise_spread);
    EXPECT_LE(p.sensor_noise_scale, 1.0 + c.sensor_noise_spread);
    EXPECT_LE(std::abs(p.dx_m), 3.0 * c.pose_noise_m);
    EXPECT_LE(std::abs(p.dy_m), 3.0 * c.pose_noise_m);
    EXPECT_LE(std::abs(p.dyaw_rad), 3.0 * c.yaw_noise_rad);
    friction.insert(p.friction_scale);
    mass.insert(p.mass_scale);
    dx.insert(p.dx_m);
    noise_seeds.insert(p.noise_seed);
  }
  EXPECT_EQ(friction.size(), 50u);
  EXPECT_EQ(mass.size(), 50u);
  EXPECT_EQ(dx.size(), 50u);
  EXPECT_EQ(noise_seeds.size(), 50u);
  // Zero spreads: no perturbation at all.
  c.friction_spread = c.mass_spread = c.sensor_noise_spread = 0.0;
  c.pose_noise_m = c.yaw_noise_rad = 0.0;
  const TrialPerturbation p = DrawPerturbation(c, 7);
  EXPECT_EQ(p.friction_scale, 1.0);
  EXPECT_EQ(p.mass_scale, 1.0);
  EXPECT_EQ(p.dx_m, 0.0);
}

TEST(TrialTest, ObjectFarAwayIsNoGrasp) {
  GlueStick g;
  TrialSpec spec;
  spec.error_x_m = 0.1;
  TrialConfig c;
  c.grasp_timeout_s = 1.5;
  const TrialResult r = RunTrial(g.hand, g.object, g.plan, executor::Strategy::kAdaptive, spec, c);
  EXPECT_EQ(r.outcome, TrialOutcome::kNoGrasp) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_EQ(r.first_touch_finger, -1);
  EXPECT_FALSE(r.lifted);
  for (double f : r.peak_finger_force_N) EXPECT_LE(f, c.contact_force_N);
  // Settled at the timeout: approach + timeout, not the whole budget.
  EXPECT_NEAR(r.sim_time_s, g.plan.arm.approach_duration_s + c.grasp_timeout_s, 0.01);
  EXPECT_LT(r.displacement_before_lift_m, 0.002);
}

TEST(TrialTest, SameSeedSameResultDifferentSeedDifferentTrial) {
  GlueStick g;
  TrialConfig c;
  c.grasp_timeout_s = 0.3;  // short: determinism, not the outcome, is under test
  g.plan.arm.approach_duration_s = 0.3;
  TrialSpec spec;
  spec.seed = 11;
  std::ostringstream log_a, log_b, log_c;
  const TrialResult a =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kAdaptive, spec, c, &log_a);
  const TrialResult b =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kAdaptive, spec, c, &log_b);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.peak_finger_force_N, b.peak_finger_force_N);
  EXPECT_EQ(a.displacement_before_lift_m, b.displacement_before_lift_m);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(log_a.str(), log_b.str());
  EXPECT_DOUBLE_EQ(a.object_mass_kg, g.object.mass.mass_kg * a.perturbation.mass_scale);
  EXPECT_DOUBLE_EQ(a.friction, g.object.friction * a.perturbation.friction_scale);

  spec.seed = 12;
  const TrialResult d =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kAdaptive, spec, c, &log_c);
  EXPECT_NE(d.object_mass_kg, a.object_mass_kg);
  EXPECT_NE(log_c.str(), log_a.str());

  // The log: a header and one row per 10 ms, each with as many fields as the header.
  std::istringstream in(log_a.str());
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,phase,thumb_tip_x,", 0), 0u) << header;
  const auto fields = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  int rows = 0;
  while (std::getline(in, row)) {
    ++rows;
    EXPECT_EQ(fields(row), fields(header)) << row;
  }
  EXPECT_NEAR(rows, a.sim_time_s / c.log_period_s, 2.0);
}

// The detection record (issue 16: per trial the detection latency and the object's displacement
// at detection) against the trial's own 10 ms log, an independent path: the first logged row
// with a detected contact is within one log period of first_contact_time_s, the first row with
// a finger force above the contact threshold within one period of first_touch_time_s, touch
// before detection, and the object's logged horizontal displacement at detection matches
// displacement_at_detection_m (the object moves far less than a millimetre in 10 ms here).
TEST(TrialTest, DetectionLatencyAndDisplacementAtDetectionAgreeWithTheLog) {
  GlueStick g;
  TrialSpec spec;
  spec.error_x_m = 0.02;
  const TrialConfig c;
  std::ostringstream log;
  const TrialResult r =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kAdaptive, spec, c, &log);
  ASSERT_GE(r.first_touch_finger, 0);
  ASSERT_GE(r.first_contact_finger, 0);
  EXPECT_LE(r.first_touch_time_s, r.first_contact_time_s);
  std::istringstream in(log.str());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t t_col = column("t_s"), x_col = column("obj_x"), y_col = column("obj_y");
  std::vector<std::size_t> contact_cols, force_cols;
  for (const model::Finger& f : g.hand.fingers()) {
    contact_cols.push_back(column(f.name + "_contact"));
    force_cols.push_back(column(f.name + "_force_N"));
  }
  double x0 = 0, y0 = 0, t_touch = -1, t_detect = -1, d_detect = -1;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::atof(cell.c_str()));
    if (first) {
      x0 = v[x_col];
      y0 = v[y_col];
      first = false;
    }
    for (std::size_t k = 0; k < contact_cols.size(); ++k) {
      if (t_touch < 0 && v[force_cols[k]] > c.contact_force_N) t_touch = v[t_col];
      if (t_detect < 0 && v[contact_cols[k]] > 0.5) {
        t_detect = v[t_col];
        d_detect = std::hypot(v[x_col] - x0, v[y_col] - y0);
      }
    }
  }
  ASSERT_GE(t_detect, 0.0);
  ASSERT_GE(t_touch, 0.0);
  EXPECT_NEAR(t_detect, r.first_contact_time_s, c.log_period_s + 1e-9);
  EXPECT_NEAR(t_touch, r.first_touch_time_s, c.log_period_s + 1e-9);
  EXPECT_NEAR(d_detect, r.displacement_at_detection_m, 5e-4);
  std::printf("touch %.3f s, detection %.3f s (latency %.0f ms), displacement at detection %.2f mm\n",
              r.first_touch_time_s, r.first_contact_time_s,
              1e3 * (r.first_contact_time_s - r.first_touch_time_s),
              1e3 * r.displacement_at_detection_m);
}

// A hand-assembled glue-stick plan at zero pose error: the controller lifts the glue stick and holds
// it. Returns the result for further checks.
TrialResult ExpectLiftsTheGlueStickAtZeroError(executor::Strategy strategy,
                                               const std::string& setup) {
  const std::string json = BuiltinPlanText(setup + ".json");
  if (json.empty()) {
    ADD_FAILURE() << "tests/sim/data/handmade_plans/glue-stick-" << setup << ".json missing";
    return {};
  }
  GlueStick g;
  g.plan = model::GraspPlanFromJson(json, "builtin:dlr-hit-ii/glue-stick/" + setup);
  const TrialResult r = RunTrial(g.hand, g.object, g.plan, strategy, TrialSpec{}, TrialConfig{});
  EXPECT_EQ(r.outcome, TrialOutcome::kSuccess) << ToString(r.outcome) << ": " << r.detail;
  EXPECT_TRUE(r.grasp_completed);
  EXPECT_TRUE(r.lifted);
  EXPECT_GE(r.first_contact_finger, 0);
  EXPECT_GE(r.first_touch_finger, 0);
  // The torque-based detection cannot precede the physical touch, and with the 5 σ threshold
  // it follows it within 0.4 s (the first touch is a light brush at well under 1 N).
  EXPECT_LE(r.first_touch_time_s, r.first_contact_time_s);
  EXPECT_LT(r.first_contact_time_s, r.first_touch_time_s + 0.4);
  EXPECT_GT(r.lift_start_time_s, r.grasp_complete_time_s - 1e-9);
  EXPECT_NEAR(r.object_rise_m, g.plan.arm.lift_height_m, TrialConfig{}.slip_tolerance_m);
  EXPECT_LT(r.tilt_rad, 0.2);
  EXPECT_LT(r.displacement_before_lift_m, 0.01);
  std::printf(
      "%s %s: %s; touch finger %d at %.3f s, detected finger %d at %.3f s, complete at "
      "%.3f s, displacement %.4f m, rise %.4f m, tilt %.3f rad, peak forces",
      setup.c_str(), std::string(executor::ToString(strategy)).c_str(), r.detail.c_str(),
      r.first_touch_finger, r.first_touch_time_s, r.first_contact_finger, r.first_contact_time_s,
      r.grasp_complete_time_s, r.displacement_before_lift_m, r.object_rise_m, r.tilt_rad);
  for (double f : r.peak_finger_force_N) std::printf(" %.2f", f);
  std::printf(" N, sim %.2f s, wall %.1f s\n", r.sim_time_s, r.wall_time_s);
  return r;
}

TEST(TrialTest, NonAdaptiveLiftsTheGlueStickAtZeroError) {
  (void)ExpectLiftsTheGlueStickAtZeroError(executor::Strategy::kNonAdaptive, "3-finger-top");
}

// The adaptive grasp used to tip the glue stick here: with the paper's 100 N·s/m the spring
// damping alternated by ±140–270 N every 10 ms once the frame switched on (a damping ratio of
// about 17 through the flexible drives, sampled at 1 kHz) and the fingers struck the object at
// up to 66 N. With the plan's 5 N·s/m (its rationale says why) the squeeze stays near the springs'
// preload.
TEST(TrialTest, AdaptiveLiftsTheGlueStickAtZeroError) {
  const TrialResult r =
      ExpectLiftsTheGlueStickAtZeroError(executor::Strategy::kAdaptive, "3-finger-top");
  for (double f : r.peak_finger_force_N) EXPECT_LT(f, 15.0);
}

TEST(TrialTest, NonAdaptiveLiftsTheGlueStickAtZeroErrorWithTwoFingers) {
  (void)ExpectLiftsTheGlueStickAtZeroError(executor::Strategy::kNonAdaptive, "2-finger-top");
}

TEST(TrialTest, AdaptiveLiftsTheGlueStickAtZeroErrorWithTwoFingers) {
  const TrialResult r =
      ExpectLiftsTheGlueStickAtZeroError(executor::Strategy::kAdaptive, "2-finger-top");
  for (double f : r.peak_finger_force_N) EXPECT_LT(f, 15.0);
}

// The paper's finding at one point (Chen, Ott and Lii, Fig. 1 and Fig. 5): the glue stick
// 25 mm from where the plan expects it, towards the thumb (+x), 3-finger plan, seed 1. The thumb
// touches the stick first, about 0.85 s into the trial, at its planned height (75 mm up the
// 100 mm stick).
//  - Non-adaptive: the thumb keeps following its planned path to a contact 25 mm inside the
//    displaced stick and pushes it back by about the error, at a height where its table
//    friction makes it tilt rather than slide (push height 75 mm > r / μ = 15 mm / 0.5).
//  - Adaptive: the thumb stays compliant in contact (phase 3), the thumb springs draw the index
//    and the middle across (phase 4) to the stick where it is; it moves a few mm and is lifted.
// What the test no longer asserts, and why (issue 16):
//  - that the baseline tips the stick over. It did while the drives' friction went
//    uncompensated (the index and middle lagged their paths and came too late to catch the
//    stick tilting, 0.38 rad at 1.9 s and over). With the friction feed-forward the fingers
//    follow their planned paths, the middle meets the tilting stick at 1.8 s (0.32 rad) and the
//    baseline squeezes it back upright like a parallel gripper and lifts it: an outcome of the
//    closing's timing, not of adaptivity. What tells the two apart here is how far each pushes
//    the stick before the lift.
//  - that the adaptive grasp completes. It "completed" on latched contact flags while the
//    index, whose spring line lies outside its friction cone at this error, had slid round the
//    stick to beside the thumb and carried no load (0.0–0.2 N); on the current contact state
//    it does not, and the arm lifts at the grasp timeout with the thumb and the middle holding.
TEST(TrialTest, At25mmTowardsTheThumbOnlyTheAdaptiveGraspLeavesTheGlueStickWhereItIs) {
  GlueStick g;
  TrialSpec spec;
  spec.error_x_m = 0.025;
  const TrialResult adaptive =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kAdaptive, spec, TrialConfig{});
  const TrialResult baseline =
      RunTrial(g.hand, g.object, g.plan, executor::Strategy::kNonAdaptive, spec, TrialConfig{});
  for (const TrialResult* r : {&adaptive, &baseline}) {
    // Identical until the first detection: the same finger touches first, at the same time.
    EXPECT_EQ(r->first_touch_finger, 0);  // the thumb
    EXPECT_EQ(r->first_contact_finger, 0);
    EXPECT_NEAR(r->first_touch_time_s, adaptive.first_touch_time_s, 1e-12);
    EXPECT_GT(r->first_touch_time_s, g.plan.arm.approach_duration_s);  // not in the descent
    // Detected within 30 ms of the touch (5 σ of the filtered noise; 0.025 N·m took 36 ms here
    // and 0.3–0.8 s elsewhere).
    EXPECT_LT(r->first_contact_time_s - r->first_touch_time_s, 0.030);
  }
  EXPECT_EQ(adaptive.outcome, TrialOutcome::kSuccess)
      << ToString(adaptive.outcome) << ": " << adaptive.detail;
  EXPECT_LT(adaptive.displacement_before_lift_m, 0.012);
  EXPECT_NEAR(adaptive.object_rise_m, g.plan.arm.lift_height_m, TrialConfig{}.slip_tolerance_m);
  // The baseline pushes the stick back towards the planned place by most of the error.
  EXPECT_GT(baseline.displacement_before_lift_m, 0.015);
  EXPECT_GT(baseline.displacement_before_lift_m, adaptive.displacement_before_lift_m + 0.010);
  std::printf("x = +25 mm: adaptive %s (displacement %.1f mm), non-adaptive %s (%.1f mm, tilt "
              "%.2f rad)\n",
              std::string(ToString(adaptive.outcome)).c_str(),
              1000 * adaptive.displacement_before_lift_m,
              std::string(ToString(baseline.outcome)).c_str(),
              1000 * baseline.displacement_before_lift_m, baseline.tilt_rad);
}

}  // namespace
}  // namespace vsg::sim
