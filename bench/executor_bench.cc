// BM_ExecutorUpdate/<hand>: one GraspExecutor::Update() of the adaptive controller in its most
// expensive state — after the first contact, every thumb spring and every collision spring
// active, eq. 11 torque feedback on (DLR/HIT II) — with the joint state changing every cycle.
// Budget (DESIGN.md): ≤ 2 µs median on one core for the 5-finger DLR/HIT II.
// BM_ExecutorUpdateCaged/<hand>: the same with a contact torque on every finger, so the grasp
// is caged (the centroid hold and the shape hold of ExecutorConfig::hold_grasp_shape act);
// BM_ExecutorUpdateCagedNoShapeHold/<hand> the same without the shape hold (the law before it).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "datasets/catalogue.h"
#include "executor/config.h"
#include "executor/executor.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/kinematics.h"

namespace {

using vsg::model::HandVector;
namespace ex = vsg::executor;

// A plan over every finger: preshape at mid range, paths a third of the way to the centroid.
vsg::model::GraspPlan AllFingerPlan(const vsg::model::Hand& hand) {
  vsg::model::GraspPlan plan;
  const HandVector q0 = 0.5 * (hand.lower_limits() + hand.upper_limits());
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    plan.preshape.emplace_back(hand.coordinate_joint(k).name, q0[k]);
  }
  vsg::model::HandKinematics kin(hand);
  kin.Update(q0);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int f = 0; f < hand.num_fingers(); ++f) c += kin.p_HS(f);
  c /= hand.num_fingers();
  for (int f = 0; f < hand.num_fingers(); ++f) {
    vsg::model::PlannedFinger pf;
    pf.name = hand.fingers()[f].name;
    const Eigen::Vector3d x0 = kin.p_HS(f);
    pf.contact_normal_H = (c - x0).normalized();
    pf.approach_path = {{0.0, x0}, {0.5, x0 + (c - x0) / 3.0}};
    plan.fingers.push_back(pf);
    if (f > 0) {
      vsg::model::ThumbSpring s;
      s.finger = pf.name;
      plan.thumb_springs.push_back(s);
    }
    if (f > 0 && f + 1 < hand.num_fingers()) {
      vsg::model::CollisionSpring s;
      s.finger_a = pf.name;
      s.finger_b = hand.fingers()[f + 1].name;
      s.safe_distance_m = 0.5;  // longer than any finger spacing: every collision spring acts
      plan.collision_springs.push_back(s);
    }
  }
  plan.contact_detection.threshold_N_m = 0.0092;  // the built-in plans' 5 σ of the filtered noise
  return plan;
}

enum class Variant { kAdaptive, kCaged, kCagedNoShapeHold };

void BM_ExecutorUpdate(benchmark::State& state, std::string hand_name, Variant variant) {
  // The built-in hand with its traits: the torque kind is the hand's (joint torque sensors on
  // the DLR/HIT II, the momentum observer's estimate on the Allegro).
  const vsg::model::Hand hand = vsg::datasets::LoadHand(hand_name).hand;
  const vsg::model::TorqueSensing kind = hand.traits().torque_sensing;
  ex::ExecutorConfig config =
      ex::BuildExecutorConfig(AllFingerPlan(hand), hand, ex::Strategy::kAdaptive, kind);
  if (kind == vsg::model::TorqueSensing::kJointTorqueSensor) config.k_tau.setConstant(2.0);
  // The whole law: the drive-friction feed-forward on every coordinate too (the simulated
  // drives' viscous and Coulomb friction, sim/plant.h ActuatorConfig).
  config.drive_friction.viscous_N_m_s_per_rad.setConstant(hand.num_coordinates(), 0.01);
  config.drive_friction.coulomb_N_m.setConstant(hand.num_coordinates(), 0.03);
  config.completion.hold_time_s = 1e9;  // stay in the adaptive phase
  config.hold_grasp_shape = variant != Variant::kCagedNoShapeHold;
  ex::GraspExecutor executor(hand, config);

  // Precomputed states near the preshape, velocities non-zero, a contact torque on the index.
  const int n = hand.num_coordinates();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ex::HandState> states;
  const HandVector q0 = config.q_preshape;
  for (int i = 0; i < 256; ++i) {
    ex::HandState s = ex::MakeHandState(n, kind);
    for (int k = 0; k < n; ++k) {
      s.q[k] = q0[k] + 0.01 * u(rng);
      s.qd[k] = 0.05 * u(rng);
      s.tau_measured[k] = 0.005 * u(rng);
    }
    s.tau_measured[hand.fingers()[1].first_coordinate + 1] += 0.1;
    if (variant != Variant::kAdaptive) {
      for (int f = 0; f < hand.num_fingers(); ++f) {
        if (f != 1) s.tau_measured[hand.fingers()[f].first_coordinate + 1] += 0.1;
      }
    }
    s.g_H = Eigen::Vector3d(0.0, 0.0, -9.81);
    s.valid = true;
    states.push_back(s);
  }
  HandVector tau;
  double t = 0.0;
  const auto ready = [&] {
    return variant == Variant::kAdaptive ? executor.springs_active() : executor.caged();
  };
  for (int i = 0; i < 50 && !ready(); ++i) {
    states[i % states.size()].t_s = t += 1e-3;
    (void)executor.Update(states[i % states.size()], &tau);
  }
  bool all_active = ready();
  for (int i = 0; i < executor.springs().num_collision_springs(); ++i) {
    all_active = all_active && executor.springs().collision_reading(i).active;
  }
  if (!all_active) {
    state.SkipWithError(variant == Variant::kAdaptive ? "could not reach the state with every spring active" : "could not reach the caged state with every spring active");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    ex::HandState& s = states[i++ & 255];
    s.t_s = t += 1e-3;
    benchmark::DoNotOptimize(executor.Update(s, &tau));
    benchmark::DoNotOptimize(tau.data());
  }
  if (vsg::executor::IsFault(executor.fault())) state.SkipWithError("the executor faulted");
  state.counters["fingers"] = hand.num_fingers();
  state.counters["coordinates"] = n;
}

const bool kRegistered = [] {
  for (const char* hand : {"dlr-hit-ii", "allegro-v4"}) {
    benchmark::RegisterBenchmark((std::string("BM_ExecutorUpdate/") + hand).c_str(),
                                 BM_ExecutorUpdate, std::string(hand), Variant::kAdaptive);
    benchmark::RegisterBenchmark((std::string("BM_ExecutorUpdateCaged/") + hand).c_str(),
                                 BM_ExecutorUpdate, std::string(hand), Variant::kCaged);
    benchmark::RegisterBenchmark(
        (std::string("BM_ExecutorUpdateCagedNoShapeHold/") + hand).c_str(), BM_ExecutorUpdate,
        std::string(hand), Variant::kCagedNoShapeHold);
  }
  return true;
}();

}  // namespace
