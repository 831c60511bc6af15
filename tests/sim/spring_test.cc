// The virtual-spring frame in the simulated DLR/HIT II (paper §4.1, Fig. 3): the operator's
// push on the thumb is an external force on the thumb tip; it is detected as the first contact,
// the spring frame takes over, the thumb–finger distances shrink below the rest length under
// the push while the springs' forces rise, and once the push stops the springs bring the
// distances back to the rest length.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/executor.h"
#include "model/kinematics.h"
#include "sim/plant.h"
#include "sim/sim_hand.h"

namespace vsg::sim {
namespace {

constexpr double kRestLength_m = 0.05;  // the paper's spring test
constexpr double kPush_N = 1.5;
constexpr double kPushStart_s = 0.05;  // the fingers are still near the preshape
constexpr double kPushEnd_s = 1.05;
constexpr double kEnd_s = 2.55;

// max_k |(Jᵀ e)_k|: the longest lever of a finger's joints along the unit direction e [m].
double MaxLever(const model::FingerJacobian& J, const Eigen::Vector3d& e) {
  double lever = 0.0;
  for (int k = 0; k < J.cols(); ++k) lever = std::max(lever, std::abs(J.col(k).dot(e)));
  return lever;
}

struct Sample {
  double t_s;
  executor::HandPhase phase;
  std::vector<double> length_m, spring_N, damping_N;
};

TEST(SpringTest, PushOnTheThumbSwitchesTheSpringsOnAndTheyReturnToTheirRestLength) {
  const model::Hand hand = datasets::LoadHand("dlr-hit-ii").hand;
  const model::Object object = datasets::LoadObject("glue-stick").object;
  model::GraspPlan plan = datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top").plan;
  // The paper's spring test: its 50 mm rest length and its law as written (no engagement ramp;
  // the built-in plan's 0.05 m/s ramp from the 120 mm opening would outlast the push). The
  // springs then switch on with a 15-18 N step at the detection, which the free hand absorbs.
  for (model::ThumbSpring& s : plan.thumb_springs) {
    s.rest_length_m = kRestLength_m;
    s.engage_speed_m_per_s = 0.0;
  }
  const executor::ExecutorConfig ecfg =
      executor::BuildExecutorConfig(plan, hand, executor::Strategy::kAdaptive);

  // The hand in the air, 0.1 m above its grasp pose; the object far away on the table.
  PlantConfig pcfg;
  pcfg.noise_seed = 5;
  PlantInitialState init;
  init.X_WH = plan.arm.X_WH_grasp;
  init.X_WH.translation().z() += 0.1;
  init.X_WO = plan.arm.X_WH_grasp * plan.X_HO;
  init.X_WO.translation().x() += 0.3;
  init.q = ecfg.q_preshape;
  Plant plant(hand, object, pcfg, init);
  SimHand sim(plant);
  executor::GraspExecutor exec(hand, ecfg);
  const int thumb = ecfg.fingers[0].finger;
  const model::Finger& thumb_finger = hand.fingers()[thumb];
  const int num_springs = exec.springs().num_thumb_springs();
  ASSERT_EQ(num_springs, 2);

  executor::HandState state = executor::MakeHandState(hand.num_coordinates(), sim.torque_kind());
  model::HandVector tau(hand.num_coordinates());
  model::HandKinematics kin(hand);
  std::vector<Sample> log;
  Eigen::Vector3d push_H = Eigen::Vector3d::Zero();
  bool pushing = false;
  bool released = false;
  double max_abs_damping_N = 0.0;
  std::vector<double> release_lever_m;
  while (plant.time_s() < kEnd_s - 1e-9) {
    const double t = plant.time_s();
    if (!pushing && !released && t >= kPushStart_s - 1e-9) {
      // Squeeze: push the thumb tip towards the middle of the other fingertips and each of
      // those towards the thumb tip with half the force, so the pushes add up to zero and do
      // not carry the whole (otherwise unanchored) frame away.
      kin.Update(plant.sample().q);
      const Eigen::Vector3d mid = 0.5 * (kin.p_HS(ecfg.fingers[1].finger) +
                                         kin.p_HS(ecfg.fingers[2].finger));
      push_H = kPush_N * (mid - kin.p_HS(thumb)).normalized();
      plant.SetExternalForce(thumb_finger.tip_link, thumb_finger.p_TS,
                             plant.X_WH().linear() * push_H);
      for (int i = 1; i <= 2; ++i) {
        const model::Finger& f = hand.fingers()[ecfg.fingers[i].finger];
        plant.SetExternalForce(f.tip_link, f.p_TS, plant.X_WH().linear() * (-0.5 * push_H));
      }
      pushing = true;
    }
    if (pushing && t >= kPushEnd_s - 1e-9) {
      plant.ClearExternalForces();
      pushing = false;
      released = true;
    }
    ASSERT_EQ(sim.Read(&state), executor::HandIoStatus::kOk);
    const executor::ExecutorStatus st = exec.Update(state, &tau);
    ASSERT_FALSE(executor::IsFault(st)) << executor::ToString(st) << " at t " << t;
    ASSERT_EQ(sim.Write(tau), executor::HandIoStatus::kOk);
    ASSERT_EQ(sim.Advance(), StepStatus::kOk) << plant.last_error();
    Sample s{state.t_s, exec.hand_phase(), {}, {}, {}};
    for (int i = 0; i < num_springs; ++i) {
      const executor::SpringReading& r = exec.springs().thumb_reading(i);
      s.length_m.push_back(r.length_m);
      s.spring_N.push_back(r.spring_force_N);
      s.damping_N.push_back(r.damping_force_N);
      // Quasi-static windows: the end of the push and the end of the run.
      if ((t > kPushEnd_s - 0.3 && t < kPushEnd_s) || t > kEnd_s - 0.5) {
        max_abs_damping_N = std::max(max_abs_damping_N, std::abs(r.damping_force_N));
      }
    }
    log.push_back(std::move(s));
  }
  // The finger's longest lever along each spring at the end.
  kin.Update(plant.sample().q);
  for (int i = 0; i < num_springs; ++i) {
    const executor::SpringReading& r = exec.springs().thumb_reading(i);
    const int b = exec.springs().thumb_spring(i).finger_b;
    release_lever_m.push_back(MaxLever(kin.J_S(b), r.u_ab));
  }
  auto at = [&](double t_s) -> const Sample& {
    const auto it = std::lower_bound(log.begin(), log.end(), t_s,
                                     [](const Sample& s, double t) { return s.t_s < t; });
    return it == log.end() ? log.back() : *it;
  };

  // Before the push: the approach, no contact on sensor noise, the springs idle.
  EXPECT_EQ(at(kPushStart_s - 0.002).phase, executor::HandPhase::kApproach);
  // The push is the first contact, on the thumb, and switches the frame on.
  ASSERT_EQ(exec.first_contact_finger(), thumb);
  EXPECT_GT(exec.first_contact_time_s(), kPushStart_s);
  EXPECT_LT(exec.first_contact_time_s(), kPushStart_s + 0.05);
  EXPECT_TRUE(exec.springs_active());
  EXPECT_EQ(exec.finger_phase(thumb), executor::FingerPhase::kReactive);

  const Sample& detected = at(exec.first_contact_time_s());
  const Sample& pushed = at(kPushEnd_s - 0.001);
  const Sample& end = log.back();
  const double K = plan.thumb_springs[0].stiffness_N_per_m;
  for (int i = 0; i < num_springs; ++i) {
    SCOPED_TRACE("thumb spring " + std::to_string(i));
    // Distances shrink from the preshape opening to below the rest length under the squeeze,
    // as in Fig. 3 (measured: 45.4 and 47.5 mm at the end of the push, the spring forces
    // then pushing the fingertips apart).
    EXPECT_GT(detected.length_m[i], kRestLength_m + 0.01);
    EXPECT_LT(pushed.length_m[i], detected.length_m[i] - 0.015);
    EXPECT_LT(pushed.length_m[i], kRestLength_m);
    EXPECT_LT(pushed.spring_N[i], 0.0);
    // Release: back at the rest length within the Coulomb-friction band (computed below).
    std::printf("spring %d: at detection %.2f mm %.2f N, end of push %.2f mm %.2f N, end %.2f mm "
                "%.3f N\n",
                i, 1e3 * detected.length_m[i], detected.spring_N[i], 1e3 * pushed.length_m[i],
                pushed.spring_N[i], 1e3 * end.length_m[i], end.spring_N[i]);
  }

  // Friction band for the return to l_0: a joint k of a finger at rest holds a force up to
  // τ_c / (k_τ |(Jᵀ u)_k|) along u without moving (eq. 11 divides the drive friction τ_c by k_τ).
  const double tau_c_N_m = pcfg.actuator.coulomb_friction_N_m / ecfg.k_tau.maxCoeff();
  // After the release every spring is back at l_0 within the same kind of band: finger i at rest
  // means J_iᵀ u F = τ_friction, so |F| ≤ τ_c / (k_τ max_k |(J_iᵀ u)_k|) and
  // |l − l_0| = |F| / K; doubled as a margin for the smooth (tanh) Coulomb model, which creeps
  // rather than sticks, and for the not-quite-static end. (The thumb, one end of both springs,
  // is at rest too, so the bound holds from either end.)
  for (int i = 0; i < num_springs; ++i) {
    const double band_m = 2.0 * tau_c_N_m / (release_lever_m[i] * K);
    std::printf("spring %d: |l - l_0| %.3f mm, band %.3f mm\n", i,
                1e3 * std::abs(end.length_m[i] - kRestLength_m), 1e3 * band_m);
    EXPECT_LT(std::abs(end.length_m[i] - kRestLength_m), band_m) << "thumb spring " << i;
  }
  // And the fingertips are at rest.
  kin.Update(plant.sample().q);
  for (const executor::FingerConfig& f : ecfg.fingers) {
    const Eigen::Vector3d v = kin.J_S(f.finger) *
        plant.sample().qd.segment(hand.fingers()[f.finger].first_coordinate,
                                  hand.fingers()[f.finger].num_coordinates);
    EXPECT_LT(v.norm(), 0.005) << hand.fingers()[f.finger].name;
  }

  // No discrete-time damping instability: in the quasi-static windows the damping force stays
  // small (with the paper's 100 N·s/m it alternated by ±140–270 N every 10 ms in the grasp).
  std::printf("max |damping| in the quasi-static windows %.3f N\n", max_abs_damping_N);
  EXPECT_LT(max_abs_damping_N, 0.2);
}

}  // namespace
}  // namespace vsg::sim
