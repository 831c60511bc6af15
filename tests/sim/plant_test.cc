#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/kinematics.h"
#include "sim/plant_reference.h"
#include "sim/trial.h"
#include "tests/sim/plan_scene.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::datasets::internal {
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinHandUrdfs();
}

namespace vsg::sim {
namespace {

using testing::LoadHandFile;
using testing::MakeTestBox;
using testing::MakeTestCylinder;

const std::string kData = VSG_TEST_DATA_DIR;

model::Hand DlrLike() { return LoadHandFile(kData + "/dlr_like_hand.urdf"); }
model::Hand Mixed() { return LoadHandFile(kData + "/mixed_joints_hand.urdf"); }

// A palm far above the table so the hand cannot touch the object.
PlantInitialState FarAway(double object_z) {
  PlantInitialState init;
  init.X_WH.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
  init.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, object_z);
  return init;
}

double Tilt(const Eigen::Isometry3d& X) {
  return std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0));
}

void ExpectKinematicsMatch(const model::Hand& hand, const std::string& label) {
  const model::Object obj = MakeTestCylinder(0.02, 0.1, 0.2, 0.5);
  PlantInitialState init = FarAway(0.05);
  // A tilted palm so the H/W conversion is exercised.
  init.X_WH.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  using internal::CouplingModel;
  for (CouplingModel coupling : {CouplingModel::kProjected, CouplingModel::kElasticWire,
                                 CouplingModel::kLinearConstraint}) {
    const PlantConfig cfg =
        internal::WithReference(PlantConfig{}, internal::ReferenceOptions{.coupling = coupling});
    Plant plant(hand, obj, cfg, init);
    model::HandKinematics kin(hand);
    std::mt19937 rng(42);
    for (int trial = 0; trial < 20; ++trial) {
      model::HandVector q(hand.num_coordinates());
      for (int k = 0; k < q.size(); ++k) {
        double lo = hand.lower_limits()[k], hi = hand.upper_limits()[k];
        if (!std::isfinite(lo)) lo = -M_PI;
        if (!std::isfinite(hi)) hi = M_PI;
        q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      kin.Update(q);
      for (int f = 0; f < hand.num_fingers(); ++f) {
        Eigen::Vector3d p;
        model::FingerJacobian J;
        plant.CalcFingertipKinematics(q, f, &p, &J);
        EXPECT_LT((p - kin.p_HS(f)).norm(), 1e-9) << label << " finger " << f;
        ASSERT_EQ(J.cols(), kin.J_S(f).cols());
        EXPECT_LT((J - kin.J_S(f)).cwiseAbs().maxCoeff(), 1e-9) << label << " finger " << f;
      }
    }
  }
}

TEST(PlantKinematicsTest, FingertipsAndJacobiansMatchModelForTestHands) {
  ExpectKinematicsMatch(Mixed(), "mixed_joints_hand");
  ExpectKinematicsMatch(DlrLike(), "dlr_like_hand");
}

TEST(PlantKinematicsTest, FingertipsAndJacobiansMatchModelForBuiltinHands) {
  int checked = 0;
  for (const auto& [name, urdf] : datasets::internal::BuiltinHandUrdfs()) {
    if (urdf.find("<robot") == std::string_view::npos) continue;  // not written yet
    ExpectKinematicsMatch(model::Hand::FromUrdf(urdf, "builtin:" + std::string(name)),
                          std::string(name));
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "no built-in hand URDF has content yet";
}

TEST(PlantTest, RejectsBadInitialStateWithMessage) {
  const model::Hand hand = Mixed();
  PlantInitialState init = FarAway(0.05);
  init.q = model::HandVector::Zero(hand.num_coordinates() + 1);
  try {
    Plant plant(hand, MakeTestCylinder(0.02, 0.1, 0.2, 0.5), PlantConfig{}, init);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q has 5 entries, the hand has 4 coordinates"),
              std::string::npos)
        << e.what();
  }
  init.q = model::HandVector::Zero(hand.num_coordinates());
  init.q[1] = 10.0;  // continuous joint: any finite value is fine
  init.q[0] = 5.0;   // thumb_j1 limit is 1.2
  try {
    Plant plant(hand, MakeTestCylinder(0.02, 0.1, 0.2, 0.5), PlantConfig{}, init);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'thumb_j1'"), std::string::npos) << e.what();
  }
  PlantConfig bad;
  bad.contact.cylinder_rim_points = 2;
  EXPECT_THROW(
      {
        try {
          bad.Validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "contact.cylinder_rim_points must be >= 3 (got 2)");
          throw;
        }
      },
      std::invalid_argument);
}

TEST(PlantTest, ObjectsAtRestOnTheTableDoNotDrift) {
  const model::Hand hand = Mixed();
  for (const model::Object& obj :
       {MakeTestCylinder(0.025, 0.2, 0.35, 0.6), MakeTestBox({0.05, 0.07, 0.12}, 0.3, 0.5)}) {
    const double half = obj.primitive->kind == model::Primitive::Kind::kBox
                            ? 0.5 * obj.primitive->box_size_m.z()
                            : 0.5 * obj.primitive->height_m;
    Plant plant(hand, obj, PlantConfig{}, FarAway(half));
    const Eigen::Vector3d p0 = plant.X_WO().translation();
    // Placed touching, it first sinks into the compliant contact by some micrometres.
    ASSERT_EQ(plant.AdvanceBy(0.1), StepStatus::kOk);
    const Eigen::Vector3d p_settled = plant.X_WO().translation();
    EXPECT_LT((p_settled - p0).norm(), 1e-4) << obj.name;
    ASSERT_EQ(plant.AdvanceBy(2.0), StepStatus::kOk);
    const Eigen::Vector3d d = plant.X_WO().translation() - p_settled;
    EXPECT_LT(d.norm(), 1e-4) << obj.name << " moved " << d.transpose();
    EXPECT_LT((plant.X_WO().translation() - p0).norm(), 1e-4) << obj.name;
    EXPECT_LT(Tilt(plant.X_WO()), 1e-3) << obj.name;
    // It is supported: the table carries its weight.
    EXPECT_NEAR(plant.contacts().object_table_force_N, obj.mass.mass_kg * 9.80665,
                0.02 * obj.mass.mass_kg * 9.80665)
        << obj.name;
  }
}

TEST(PlantTest, MeshObjectStandsOnTheTable) {
  const model::Hand hand = Mixed();
  internal::ReferenceOptions mesh;
  mesh.object_model = internal::ObjectContactModel::kMesh;
  mesh.mesh_cell_m = 0.005;
  const PlantConfig cfg = internal::WithReference(PlantConfig{}, mesh);
  const model::Object obj = MakeTestCylinder(0.025, 0.1, 0.3, 0.5);
  Plant plant(hand, obj, cfg, FarAway(0.05));
  ASSERT_EQ(plant.AdvanceBy(0.3), StepStatus::kOk) << plant.last_error();
  EXPECT_NEAR(plant.X_WO().translation().z(), 0.05, 1e-3);
  EXPECT_LT(Tilt(plant.X_WO()), 0.02);
  EXPECT_NEAR(plant.contacts().object_table_force_N, 0.3 * 9.80665, 0.3);
}

TEST(PlantTest, FreeFallMatchesGravity) {
  const model::Hand hand = Mixed();
  Plant plant(hand, MakeTestCylinder(0.025, 0.1, 0.3, 0.5), PlantConfig{}, FarAway(1.0));
  ASSERT_EQ(plant.AdvanceBy(0.3), StepStatus::kOk) << plant.last_error();
  const double t = plant.time_s();
  const double g = model::kStandardGravity_m_per_s2;
  EXPECT_NEAR(t, 0.3, 1e-12);
  EXPECT_NEAR(plant.X_WO().translation().z(), 1.0 - 0.5 * g * t * t, 1e-6);
  EXPECT_NEAR(plant.v_WO().z(), -g * t, 1e-6);
  EXPECT_NEAR(plant.X_WO().translation().x(), 0.0, 1e-12);
}

TEST(PlantTest, DriveSaturatesAndSensorReadsTransmittedTorque) {
  const model::Hand hand = Mixed();
  PlantConfig cfg;
  cfg.gravity_m_per_s2 = 0.0;
  cfg.actuator.torque_noise_N_m = 0.0;
  Plant plant(hand, MakeTestCylinder(0.025, 0.1, 0.3, 0.5), cfg, FarAway(0.05));
  model::HandVector tau = model::HandVector::Zero(hand.num_coordinates());
  tau[0] = 0.05;   // thumb_j1 drives into its upper limit and rests there
  tau[3] = 50.0;   // index_j1: far above its 1 N·m effort limit
  ASSERT_TRUE(plant.SetTorqueCommand(tau));
  ASSERT_EQ(plant.AdvanceBy(1.5), StepStatus::kOk);
  const PlantSample& s = plant.sample();
  EXPECT_DOUBLE_EQ(s.tau_applied[3], 1.0);
  EXPECT_DOUBLE_EQ(s.tau_applied[0], 0.05);
  // At rest against the stop, the motor side is static: τ_s = τ_m (no friction at θ̇ = 0).
  EXPECT_NEAR(s.tau_sensor[0], 0.05, 2e-3);
  EXPECT_NEAR(s.q[0], 1.2 + 0.05 / cfg.joint_limit_stiffness_N_m_per_rad, 2e-3);
  tau[0] = std::nan("");
  EXPECT_FALSE(plant.SetTorqueCommand(tau));
}

TEST(PlantTest, ExternalForceOnAFingertipShowsInTheTorqueEstimate) {
  const model::Hand hand = Mixed();
  PlantConfig cfg;
  cfg.gravity_m_per_s2 = 0.0;
  cfg.actuator.torque_noise_N_m = 0.0;
  PlantInitialState init = FarAway(0.05);
  init.q = model::HandVector::Zero(hand.num_coordinates());
  init.q[0] = 0.3;
  init.q[3] = 0.4;
  Plant plant(hand, MakeTestCylinder(0.025, 0.1, 0.3, 0.5), cfg, init);
  const model::Finger& thumb = hand.fingers()[0];
  const Eigen::Vector3d f_W(0.0, 0.3, -0.2);
  plant.SetExternalForce(thumb.tip_link, thumb.p_TS, f_W);
  ASSERT_EQ(plant.AdvanceBy(0.005), StepStatus::kOk);
  // Right after the push (before the finger has moved much) the ideal observer approaches
  // J_Sᵀ f with its first-order lag; compare with the kinematics at the current q.
  model::HandKinematics kin(hand);
  kin.Update(plant.sample().q);
  const Eigen::Vector3d f_H = plant.X_WH().linear().transpose() * f_W;
  const Eigen::VectorXd expected = kin.J_S(0).transpose() * f_H;
  const double lag = 1.0 - std::exp(-cfg.actuator.observer_bandwidth_rad_per_s * 0.005);
  for (int c = 0; c < thumb.num_coordinates; ++c) {
    EXPECT_NEAR(plant.sample().tau_ext_estimate[thumb.first_coordinate + c], lag * expected[c],
                0.03 * std::abs(expected[c]) + 1e-5);
  }
  plant.ClearExternalForces();
  ASSERT_EQ(plant.AdvanceBy(0.1), StepStatus::kOk);
  EXPECT_LT(plant.sample().tau_ext_estimate.cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PlantTest, SameSeedSameRunOtherSeedOtherNoise) {
  const model::Hand hand = Mixed();
  auto run = [&](std::uint64_t seed) {
    PlantConfig cfg;
    cfg.noise_seed = seed;
    Plant plant(hand, MakeTestCylinder(0.025, 0.1, 0.3, 0.5), cfg, FarAway(0.05));
    std::vector<double> trace;
    for (int i = 0; i < 50; ++i) {
      (void)plant.SetTorqueCommand(-0.1 * plant.sample().tau_sensor);
      EXPECT_EQ(plant.Step(), StepStatus::kOk);
      for (int k = 0; k < plant.sample().q.size(); ++k) {
        trace.push_back(plant.sample().q[k]);
        trace.push_back(plant.sample().tau_sensor[k]);
      }
    }
    return trace;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Not restarting CPodes at every tick (torques are a discrete input of the derivative
// function) must give the same trajectory as restarting it.
TEST(PlantTest, HeldTorquesWithoutRestartMatchRestartingEveryTick) {
  const model::Hand hand = DlrLike();
  const int n = hand.num_coordinates();
  auto run = [&](bool restart, double* wall, std::vector<double>* trace) {
    PlantConfig cfg = internal::WithReference(
        PlantConfig{}, internal::ReferenceOptions{.restart_integrator_each_tick = restart});
    cfg.actuator.torque_noise_N_m = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    // Squeeze for 0.3 s (no lift): torques change every tick and the fingers make contact.
    testing::HoldResult r =
        testing::RunFiveFingerHold(hand, cfg, 0.3, 0.0, 0.0, 0.25, false, trace);
    *wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.ok);
    return r;
  };
  double wall_a = 0, wall_b = 0;
  std::vector<double> trace_a, trace_b;
  const testing::HoldResult a = run(false, &wall_a, &trace_a);
  const testing::HoldResult b = run(true, &wall_b, &trace_b);
  ASSERT_EQ(trace_a.size(), trace_b.size());
  ASSERT_EQ(trace_a.size() % (3 + n), 0u);
  // The whole trajectory (every 10 ms). The two runs are different numerical solutions at the
  // same accuracy: they part during the impacts of the closing fingers (measured: up to
  // 0.4 mm, 6 mrad at t = 0.12 s) and meet again once the grasp settles (60 µm, 0.7 mrad).
  double max_obj = 0.0, max_q = 0.0, q_travel = 0.0;
  for (std::size_t i = 0; i < trace_a.size(); ++i) {
    const bool obj = i % (3 + n) < 3;
    const double d = std::abs(trace_a[i] - trace_b[i]);
    (obj ? max_obj : max_q) = std::max(obj ? max_obj : max_q, d);
    if (!obj) q_travel = std::max(q_travel, std::abs(trace_a[i] - trace_a[i % (3 + n)]));
  }
  if (std::getenv("VSG_SIM_VERBOSE")) {
    for (std::size_t r = 0; r < trace_a.size() / (3 + n); ++r) {
      double mo = 0, mq = 0;
      for (int c = 0; c < 3 + n; ++c) {
        const double d = std::abs(trace_a[r * (3 + n) + c] - trace_b[r * (3 + n) + c]);
        (c < 3 ? mo : mq) = std::max(c < 3 ? mo : mq, d);
      }
      std::printf("t %.2f obj %.2g q %.2g\n", 0.001 * (10 * r + 1), mo, mq);
    }
  }
  EXPECT_LT(max_obj, 1e-3);
  EXPECT_LT(max_q, 1e-2);
  const std::size_t last = trace_a.size() - (3 + n);
  for (int c = 0; c < 3 + n; ++c) {
    EXPECT_NEAR(trace_a[last + c], trace_b[last + c], c < 3 ? 2e-4 : 2e-3) << "entry " << c;
  }
  EXPECT_GT(q_travel, 0.05);  // the comparison covers real motion
  ASSERT_EQ(a.finger_force_N.size(), b.finger_force_N.size());
  for (std::size_t f = 0; f < a.finger_force_N.size(); ++f) {
    EXPECT_GT(a.finger_force_N[f], 0.2) << "finger " << f << " not in contact";
    EXPECT_NEAR(a.finger_force_N[f], b.finger_force_N[f], 0.02 * b.finger_force_N[f] + 0.01)
        << "finger " << f;
  }
  EXPECT_GT(b.stats.restarts, 200);
  EXPECT_EQ(a.stats.restarts, 0);
  std::printf("no restart: %.2f s wall, %ld realizations; restart every tick: %.2f s, %ld; "
              "max difference object %.2g m, joints %.2g rad\n",
              wall_a, a.stats.realizations, wall_b, b.stats.realizations, max_obj, max_q);
}

// Torques that change every tick (a joint PD on a moving target, fingers in the air): against a
// reference at accuracy 1e-5, not restarting errs no more than restarting does at 1e-3.
TEST(PlantTest, HeldTorquesWithoutRestartMatchRestartingInFreeMotion) {
  const model::Hand hand = DlrLike();
  const int n = hand.num_coordinates();
  auto run = [&](bool restart, double accuracy) {
    PlantConfig cfg = internal::WithReference(
        PlantConfig{}, internal::ReferenceOptions{.restart_integrator_each_tick = restart});
    cfg.integrator_accuracy = accuracy;
    cfg.actuator.torque_noise_N_m = 0.0;
    Plant plant(hand, MakeTestCylinder(0.025, 0.2, 0.35, 0.6), cfg, FarAway(0.1));
    model::HandVector mid(n);
    for (int k = 0; k < n; ++k) {
      mid[k] = 0.5 * (hand.lower_limits()[k] + hand.upper_limits()[k]);
    }
    std::vector<double> trace;
    for (int i = 0; i < 150; ++i) {
      const double t = plant.time_s();
      const model::HandVector target = mid + model::HandVector::Constant(n, 0.2 * std::sin(20 * t));
      EXPECT_TRUE(plant.SetTorqueCommand(2.0 * (target - plant.sample().q) -
                                         0.05 * plant.sample().qd));
      EXPECT_EQ(plant.Step(), StepStatus::kOk);
      for (int k = 0; k < n; ++k) trace.push_back(plant.sample().q[k]);
    }
    return trace;
  };
  const std::vector<double> a = run(false, 1e-3), b = run(true, 1e-3), ref = run(false, 1e-5);
  double err_a = 0.0, err_b = 0.0, travel = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    err_a = std::max(err_a, std::abs(a[i] - ref[i]));
    err_b = std::max(err_b, std::abs(b[i] - ref[i]));
    travel = std::max(travel, std::abs(ref[i] - ref[i % n]));
  }
  EXPECT_GT(travel, 0.1);
  EXPECT_LT(err_a, 2.0 * err_b + 1e-5);
  EXPECT_LT(err_a, 5e-3);
  std::printf("free motion, max joint error vs accuracy 1e-5: no restart %.2g rad, restart %.2g "
              "rad, over a travel of %.2f rad\n",
              err_a, err_b, travel);
}

// The projected coupling has no constraint and no spring: the mimic joints must follow their
// lead exactly (Runge–Kutta preserves the linear invariant) while the fingers move.
TEST(PlantTest, ProjectedCouplingKeepsMimicJointsExact) {
  const model::Hand hand = DlrLike();
  const int n = hand.num_coordinates();
  PlantConfig cfg;
  ASSERT_EQ(internal::Reference(cfg).coupling, internal::CouplingModel::kProjected);
  Plant plant(hand, MakeTestCylinder(0.025, 0.2, 0.35, 0.6), cfg, FarAway(0.1));
  model::HandVector mid(n);
  for (int k = 0; k < n; ++k) mid[k] = 0.5 * (hand.lower_limits()[k] + hand.upper_limits()[k]);
  double worst = 0.0, travel = 0.0;
  int mimics = 0;
  const std::vector<double> j0 = plant.joint_positions();
  for (int i = 0; i < 200; ++i) {
    const model::HandVector target =
        mid + model::HandVector::Constant(n, 0.3 * std::sin(15.0 * plant.time_s()));
    ASSERT_TRUE(plant.SetTorqueCommand(2.0 * (target - plant.sample().q) - 0.05 * plant.sample().qd));
    ASSERT_EQ(plant.Step(), StepStatus::kOk) << plant.last_error();
    const std::vector<double> jq = plant.joint_positions();
    mimics = 0;
    for (std::size_t j = 0; j < jq.size(); ++j) {
      const model::Joint& joint = hand.joints()[j];
      if (!joint.is_mimic) continue;
      ++mimics;
      const double lead = plant.sample().q[joint.coordinate];
      worst = std::max(worst, std::abs(jq[j] - (joint.mimic_multiplier * lead + joint.mimic_offset)));
      travel = std::max(travel, std::abs(jq[j] - j0[j]));
    }
  }
  EXPECT_GT(mimics, 0);
  EXPECT_GT(travel, 0.1);
  EXPECT_LT(worst, 1e-9);
}

// Rotor inertia is part of the dynamics: with no gravity, friction or contact, a constant drive
// torque τ on one coordinate does work τ·Δq, which must equal the gain of the kinetic energy of
// links and rotors (CalcEnergy counts ½ B q̇²). Without B in the dynamics the balance would miss
// the rotor energy (here most of it). The torque sensor reads τ − B q̈.
TEST(PlantTest, RotorInertiaEnergyBalanceAndSensor) {
  const model::Hand hand = DlrLike();
  const int n = hand.num_coordinates();
  for (double B : {4e-4, 1e-5}) {
    PlantConfig cfg;
    cfg.gravity_m_per_s2 = 0.0;
    cfg.actuator.rotor_inertia_kg_m2 = B;
    cfg.actuator.viscous_friction_N_m_s_per_rad = 0.0;
    cfg.actuator.coulomb_friction_N_m = 0.0;
    cfg.actuator.torque_noise_N_m = 0.0;
    cfg.integrator_accuracy = 1e-6;
    // Fingertips only (at mid-range the thumb tip presses into the index finger's links).
    cfg.contact.link_contacts = false;
    Plant plant(hand, MakeTestCylinder(0.025, 0.2, 0.35, 0.6), cfg, FarAway(0.1));
    const int k = hand.fingers()[1].first_coordinate + 1;  // index flexion (drives the coupling)
    model::HandVector tau = model::HandVector::Zero(n);
    tau[k] = 0.01;
    const double E0 = plant.CalcEnergy();
    const double q0 = plant.sample().q[k];
    ASSERT_TRUE(plant.SetTorqueCommand(tau));
    ASSERT_EQ(plant.AdvanceBy(0.02), StepStatus::kOk);
    const double work = tau[k] * (plant.sample().q[k] - q0);
    const double rotor = 0.5 * B * plant.sample().qd[k] * plant.sample().qd[k];
    EXPECT_GT(plant.sample().q[k] - q0, 1e-3) << "B " << B;
    EXPECT_NEAR(plant.CalcEnergy() - E0, work, 1e-3 * work) << "B " << B;
    if (B > 1e-4) {
      EXPECT_GT(rotor, 0.5 * work);  // the rotor takes most of the work
    }
    // Sensor: τ − B q̈ with the mean q̈ over the tick.
    const double qd1 = plant.sample().qd[k];
    ASSERT_EQ(plant.Step(), StepStatus::kOk);
    const double sensed = plant.sample().tau_sensor[k];
    const double qdd = (plant.sample().qd[k] - qd1) / cfg.control_period_s;
    EXPECT_NEAR(sensed, tau[k] - B * qdd, 0.02 * B * std::abs(qdd) + 1e-6) << "B " << B;
    EXPECT_LT(sensed, tau[k]);
  }
}

// A palm-mounted sphere pushes a standing cylinder (μ = 0.5, R = 25 mm): above
// R/μ = 50 mm it tips over, below it slides.
TEST(PlantTest, CylinderPushedHighTipsOverPushedLowSlides) {
  const model::Hand hand = Mixed();
  const model::Object obj = MakeTestCylinder(0.025, 0.2, 0.3, 0.5);
  for (double z_push : {0.15, 0.03}) {
    PlantInitialState init;
    // Fingers point to −x, behind the pusher sphere at the palm origin.
    init.X_WH.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    init.X_WH.translation() = Eigen::Vector3d(-0.025 - 0.01 - 0.003, 0.0, z_push);
    init.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);
    PlantConfig cfg;
    cfg.contact.friction = 0.5;
    Plant plant(hand, obj, cfg, init);
    plant.MoveArm(init.X_WH.translation() + Eigen::Vector3d(0.08, 0, 0), 1.0);
    ASSERT_EQ(plant.AdvanceBy(1.5), StepStatus::kOk);
    const double tilt = Tilt(plant.X_WO());
    const double dx = plant.X_WO().translation().x();
    if (z_push > 0.1) {
      EXPECT_GT(tilt, 1.0) << "pushed at " << z_push << " m: tilt " << tilt;
    } else {
      EXPECT_LT(tilt, 0.05) << "pushed at " << z_push << " m";
      EXPECT_GT(dx, 0.03) << "pushed at " << z_push << " m";
    }
  }
}

TEST(PlantTest, FiveFingerHoldLiftsTheCylinder) {
  const model::Hand hand = DlrLike();
  PlantConfig cfg;
  const testing::HoldResult r =
      testing::RunFiveFingerHold(hand, cfg, 0.4, 0.5, 1.0, 0.25, std::getenv("VSG_SIM_VERBOSE"));
  ASSERT_TRUE(r.ok);
  // Lifted with the hand (it pivots a little in this hand-made grasp: the thumb presses higher
  // than the fingers).
  EXPECT_GT(r.rise_m, 0.04);
  EXPECT_LT(r.slip_m, 0.01);
  EXPECT_LT(r.tilt_rad, 0.5);
  int holding = 0;
  for (double f : r.finger_force_N) holding += f > 0.5 ? 1 : 0;
  EXPECT_GE(holding, 4);
  std::printf("5-finger hold: %.2f s simulated in %.2f s wall (%.2fx real time), rise %.1f mm, "
              "slip %.2f mm, tilt %.3f rad, %ld steps, %ld realizations\n",
              r.sim_s, r.wall_s, r.sim_s / r.wall_s, 1e3 * r.rise_m, 1e3 * r.slip_m, r.tilt_rad,
              r.stats.steps, r.stats.realizations);
  for (double f : r.finger_force_N) std::printf("  finger force %.2f N\n", f);
}

// The default integrator settings (Runge–Kutta 3, accuracy 3e-3, chosen for speed) against a
// tight-tolerance reference of the same model (accuracy 1e-5, about 4× the evaluations): the
// 3-finger glue-stick trial at zero error, both controllers, must end the same way at the same
// tick with the object trajectory (every 10 ms) within 0.5 mm. Measured: 5 µm.
TEST(PlantIntegrationTest, DefaultAccuracyMatchesTightReferenceInGlueStickTrials) {
  const datasets::LoadedPlan loaded =
      // (the hand-assembled plan of session 8, frozen: tests/sim/data/handmade_plans/)
      datasets::LoadPlan(vsg::sim::testing::HandmadePlan("glue-stick-3-finger-top"));
  const model::Hand hand = datasets::LoadHand(loaded.plan.hand.name).hand;
  const model::Object object = datasets::LoadObject(loaded.plan.object.name).object;
  struct Run {
    TrialResult result;
    std::vector<Eigen::Vector3d> p_WO;
  };
  auto run = [&](executor::Strategy strategy, double accuracy) {
    TrialConfig config;
    if (accuracy > 0.0) config.plant.integrator_accuracy = accuracy;
    std::ostringstream csv;
    Run out;
    out.result = RunTrial(hand, object, loaded.plan, strategy, TrialSpec{}, config, &csv);
    out.p_WO = testing::ObjectPositionsFromTrialCsv(csv.str());
    EXPECT_FALSE(out.p_WO.empty()) << "no obj_x column in the trial log";
    return out;
  };
  const double kDefault = 0.0;  // PlantConfig's own
  ASSERT_DOUBLE_EQ(PlantConfig{}.integrator_accuracy, 3e-3);
  for (executor::Strategy strategy :
       {executor::Strategy::kAdaptive, executor::Strategy::kNonAdaptive}) {
    const Run fast = run(strategy, kDefault);
    const Run ref = run(strategy, 1e-5);
    const char* name = strategy == executor::Strategy::kAdaptive ? "adaptive" : "non-adaptive";
    EXPECT_EQ(ToString(fast.result.outcome), ToString(ref.result.outcome)) << name;
    EXPECT_EQ(fast.result.outcome, TrialOutcome::kSuccess) << name << ": " << fast.result.detail;
    EXPECT_NEAR(fast.result.sim_time_s, ref.result.sim_time_s, 1.5e-3) << name;
    EXPECT_NEAR(fast.result.lift_start_time_s, ref.result.lift_start_time_s, 1.5e-3) << name;
    ASSERT_GT(ref.p_WO.size(), 100u) << name;
    ASSERT_EQ(fast.p_WO.size(), ref.p_WO.size()) << name;
    double worst = 0.0, travel = 0.0;
    for (std::size_t i = 0; i < ref.p_WO.size(); ++i) {
      worst = std::max(worst, (fast.p_WO[i] - ref.p_WO[i]).norm());
      travel = std::max(travel, (ref.p_WO[i] - ref.p_WO[0]).norm());
    }
    EXPECT_GT(travel, 0.04) << name << ": the comparison covers the lift";
    EXPECT_LT(worst, 5e-4) << name;
    EXPECT_NEAR(fast.result.object_rise_m, ref.result.object_rise_m, 5e-4) << name;
    EXPECT_NEAR(fast.result.tilt_rad, ref.result.tilt_rad, 0.01) << name;
    // The point of the default: fewer derivative evaluations.
    EXPECT_LT(fast.result.stats.realizations, ref.result.stats.realizations / 2) << name;
    std::printf("%s: object within %.3g mm of the 1e-5 reference over %.2f s; %.2f vs %.2f "
                "evaluations per tick\n",
                name, 1e3 * worst, ref.result.sim_time_s,
                fast.result.stats.realizations / (1e3 * fast.result.sim_time_s),
                ref.result.stats.realizations / (1e3 * ref.result.sim_time_s));
  }
}

}  // namespace
}  // namespace vsg::sim
