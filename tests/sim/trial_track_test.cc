// The pose track of a trial (RunTrialWithTrack): taken at the CSV log's instants and at the end,
// it leaves the trial unchanged, its samples agree with the log's rows, its last object pose is
// the trial's final pose, and each touching finger's recorded contact point lies on that
// finger's sphere surface with the force on the object pointing into the object.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/kinematics.h"
#include "sim/trial.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

TEST(TrialTrackTest, TrackFollowsTheLogEndsAtTheFinalPoseAndPlacesContactsOnTheFingertips) {
  const datasets::LoadedPlan loaded =
      datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/2-finger-top");
  const model::Hand hand = datasets::LoadHand(loaded.plan.hand.name).hand;
  const model::Object object = datasets::LoadPlanObject(loaded).object;
  TrialSpec spec;
  spec.error_x_m = 0.01;
  const TrialConfig config;
  const TrialResult plain =
      RunTrial(hand, object, loaded.plan, executor::Strategy::kAdaptive, spec, config);
  std::ostringstream csv;
  model::PoseTrack track;
  const TrialResult r = RunTrialWithTrack(hand, object, loaded.plan, executor::Strategy::kAdaptive,
                                          spec, config, &track, &csv);
  // The same trial.
  EXPECT_EQ(r.outcome, plain.outcome);
  EXPECT_EQ(r.detail, plain.detail);
  EXPECT_EQ(r.sim_time_s, plain.sim_time_s);
  EXPECT_EQ(r.object_rise_m, plain.object_rise_m);
  EXPECT_TRUE(r.X_WO_final.isApprox(plain.X_WO_final, 0.0));
  ASSERT_EQ(r.outcome, TrialOutcome::kSuccess) << r.detail;

  // One sample per log row, the same object positions, then the final instant (unless the
  // trial settled at a row's instant: then that row's sample is the final one).
  const std::vector<Eigen::Vector3d> rows = testing::ObjectPositionsFromTrialCsv(csv.str());
  ASSERT_GT(rows.size(), 100u);
  ASSERT_TRUE(track.samples.size() == rows.size() || track.samples.size() == rows.size() + 1)
      << track.samples.size() << " samples, " << rows.size() << " rows";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_LT((track.samples[i].X_WO.translation() - rows[i]).norm(), 1e-6) << "row " << i;
    if (i > 1) {  // (the first row is the first tick, 1 ms)
      EXPECT_NEAR(track.samples[i].t_s - track.samples[i - 1].t_s, config.log_period_s, 1e-9);
    }
  }
  const model::PoseSample& last = track.samples.back();
  EXPECT_DOUBLE_EQ(last.t_s, r.sim_time_s);
  EXPECT_TRUE(last.X_WO.isApprox(r.X_WO_final, 0.0));
  ASSERT_FALSE(track.phase_names.empty());
  EXPECT_EQ(track.phase_names.front(), "arm_approach");
  EXPECT_EQ(track.phase_names[static_cast<std::size_t>(last.phase)], "lift");

  // Contacts: at the fingertip sphere's surface (within a millimetre of penetration), the force
  // on the object pointing towards the stick's axis.
  model::HandKinematics kin(hand);
  int touching = 0;
  for (const model::PoseSample& s : track.samples) {
    kin.Update(s.q);
    for (int f = 0; f < hand.num_fingers(); ++f) {
      const Eigen::Vector3d& F_on_object = s.F_on_object_W_N[static_cast<std::size_t>(f)];
      if (F_on_object.norm() < 0.5) continue;
      ++touching;
      const Eigen::Vector3d& p = s.p_contact_W_m[static_cast<std::size_t>(f)];
      const Eigen::Vector3d centre = s.X_WH * kin.p_HS(f);
      EXPECT_NEAR((p - centre).norm(), hand.fingers()[f].sphere_radius_m, 1e-3)
          << hand.fingers()[f].name << " at t " << s.t_s;
      const Eigen::Vector3d to_axis = s.X_WO.translation() - p;
      const Eigen::Vector2d inward = to_axis.head<2>().normalized();
      const Eigen::Vector2d on_object = F_on_object.head<2>();
      EXPECT_GT(on_object.dot(inward), 0.5 * on_object.norm())
          << hand.fingers()[f].name << " at t " << s.t_s;
    }
  }
  EXPECT_GT(touching, 100);
}

}  // namespace
}  // namespace vsg::sim
