// The executor's phase machine and control law with scripted inputs: the approach impedance
// and the spring law against finite differences of their energies, the reactive finger
// (q_d = q(t_c), k_p = 0), eq. 11, torque limits, latched faults, completion and lift, the
// non-adaptive baseline on identical inputs, and the passivity of the adaptive controller.
#include "executor/executor.h"

#include <gtest/gtest.h>

#include <random>

#include "test_support.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::executor {
namespace {

using testing::BuiltinHand;
using testing::FdDirectional;
using testing::FdGradient;

constexpr double kDt_s = 1e-3;

// Builds states for one hand: q, qd, external torque, gravity; the measured torque is derived
// from the external torque for the hand's torque kind as for a hand held still.
struct Script {
  explicit Script(const model::Hand& h, TorqueSensing k) : hand(&h), kind(k) {
    q = testing::MidRange(h);
    qd = HandVector::Zero(h.num_coordinates());
    tau_ext = HandVector::Zero(h.num_coordinates());
  }
  HandState At(double t) const {
    HandState s = MakeHandState(hand->num_coordinates(), kind);
    s.t_s = t;
    s.q = q;
    s.qd = qd;
    s.g_H = g_H;
    s.tau_measured = kind == TorqueSensing::kJointTorqueSensor
                         ? testing::StaticSensorTorque(*hand, q, g_H, tau_ext)
                         : tau_ext;
    s.valid = true;
    return s;
  }
  // Puts a 0.05 N·m external torque on the flexion joint of `finger`.
  void Push(std::string_view finger, double tau = 0.05) {
    tau_ext[hand->fingers()[*hand->FindFinger(finger)].first_coordinate + 1] = tau;
  }
  const model::Hand* hand;
  TorqueSensing kind;
  HandVector q, qd, tau_ext;
  Eigen::Vector3d g_H{Eigen::Vector3d::Zero()};
};

// Runs cycles at 1 kHz from *t until pred() or max_cycles; a fault fails the test.
template <typename Pred>
void RunUntil(GraspExecutor* ex, const Script& s, double* t, int max_cycles, Pred pred,
              HandVector* cmd) {
  for (int i = 0; i < max_cycles && !pred(); ++i) {
    const ExecutorStatus st = ex->Update(s.At(*t), cmd);
    if (IsFault(st)) ADD_FAILURE() << "fault " << ToString(st) << " at t = " << *t;
    *t += kDt_s;
  }
}

void RunCycles(GraspExecutor* ex, const Script& s, double* t, int cycles, HandVector* cmd) {
  RunUntil(
      ex, s, t, cycles, [] { return false; }, cmd);
}

std::vector<SpringConfig> ThumbSprings(const GraspExecutor& ex) {
  std::vector<SpringConfig> v;
  for (int i = 0; i < ex.springs().num_thumb_springs(); ++i)
    v.push_back(ex.springs().thumb_spring(i));
  return v;
}
std::vector<SpringConfig> CollisionSprings(const GraspExecutor& ex) {
  std::vector<SpringConfig> v;
  for (int i = 0; i < ex.springs().num_collision_springs(); ++i) {
    v.push_back(ex.springs().collision_spring(i));
  }
  return v;
}

// Linear interpolation of a path at t (held at the end), the oracle for DesiredTip.
Eigen::Vector3d PathAt(const std::vector<model::PathPoint>& path, double t) {
  if (t <= path.front().t_s) return path.front().p_H_m;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (t < path[k + 1].t_s) {
      const double s = (t - path[k].t_s) / (path[k + 1].t_s - path[k].t_s);
      return (1.0 - s) * path[k].p_H_m + s * path[k + 1].p_H_m;
    }
  }
  return path.back().p_H_m;
}

class ExecutorTest : public ::testing::TestWithParam<const char*> {
 protected:
  const model::Hand& hand() const { return BuiltinHand(GetParam()); }
  TorqueSensing kind() const { return testing::KindOf(GetParam()); }
  ExecutorConfig Config(Strategy s = Strategy::kAdaptive) const {
    return testing::MakeConfig(GetParam(), s);
  }
};

INSTANTIATE_TEST_SUITE_P(BuiltinHands, ExecutorTest,
                         ::testing::Values(testing::kDlr, testing::kAllegro));

TEST_P(ExecutorTest, ApproachIsCartesianImpedanceAlongThePlannedPath) {
  // With q̇ = 0 and no gravity the approach torque is −∂/∂q ½ K_c ‖x_d(t) − x(q)‖², x_d the
  // path interpolated linearly in time and extended by the overshoot along the normal.
  const model::Hand& h = hand();
  const ExecutorConfig config = Config();
  GraspExecutor ex(h, config);
  Script s(h, kind());
  std::mt19937 rng(17);
  const double K_c = config.impedance.stiffness_N_per_m;
  HandVector cmd;
  for (double t : {0.0, 0.1, 0.3, 0.499, 0.55, 0.7, 2.0}) {
    s.q = testing::RandomQ(h, rng, 0.2);
    ASSERT_FALSE(IsFault(ex.Update(s.At(t), &cmd))) << "t = " << t;
    double energy_check = 0.0;
    for (std::size_t i = 0; i < config.fingers.size(); ++i) {
      const FingerConfig& fc = config.fingers[i];
      std::vector<model::PathPoint> path = fc.approach_path;
      path.push_back({path.back().t_s + config.overshoot_duration_s,
                      path.back().p_H_m + config.overshoot_m * fc.contact_normal_H});
      const Eigen::Vector3d x_d = PathAt(path, t);
      EXPECT_NEAR((ex.x_desired_H(fc.finger) - x_d).norm(), 0.0, 1e-12) << "t = " << t;
      auto V = [&](const HandVector& qq) {
        return 0.5 * K_c * (x_d - testing::Tips(h, qq)[fc.finger]).squaredNorm();
      };
      const HandVector grad = FdGradient(V, s.q);
      const model::Finger& f = h.fingers()[fc.finger];
      for (int j = 0; j < f.num_coordinates; ++j) {
        const int k = f.first_coordinate + j;
        EXPECT_NEAR(ex.tau_before_feedback()[k], -grad[k], 1e-6) << "t = " << t << " k = " << k;
      }
      energy_check += V(s.q);
    }
    EXPECT_GT(energy_check, 0.0);
    EXPECT_EQ(ex.hand_phase(), HandPhase::kApproach);
  }
}

TEST_P(ExecutorTest, FirstFingerInContactIsReactiveOthersFollowTheSprings) {
  const model::Hand& h = hand();
  GraspExecutor ex(h, Config());
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  RunCycles(&ex, s, &t, 100, &cmd);
  ASSERT_EQ(ex.first_contact_finger(), -1);
  for (int f = 0; f < h.num_fingers(); ++f) {
    EXPECT_EQ(ex.finger_phase(f), FingerPhase::kApproach);
    EXPECT_FALSE(ex.has_joint_impedance(f));
  }
  EXPECT_FALSE(ex.springs_active());

  s.Push("middle");
  const int middle = *h.FindFinger("middle");
  const model::Finger& fm = h.fingers()[middle];
  RunUntil(
      &ex, s, &t, 20, [&] { return ex.first_contact_finger() >= 0; }, &cmd);
  ASSERT_EQ(ex.first_contact_finger(), middle);
  EXPECT_EQ(ex.hand_phase(), HandPhase::kAdaptive);
  EXPECT_TRUE(ex.springs_active());
  EXPECT_EQ(ex.finger_phase(middle), FingerPhase::kReactive);
  EXPECT_TRUE(ex.has_joint_impedance(middle));
  EXPECT_EQ(ex.joint_stiffness_N_m_per_rad(middle), 0.0);
  const model::FingerVector q_tc = s.q.segment(fm.first_coordinate, fm.num_coordinates);
  EXPECT_EQ(ex.q_desired(middle), q_tc);
  for (int f = 0; f < h.num_fingers(); ++f) {
    if (f != middle) {
      EXPECT_EQ(ex.finger_phase(f), FingerPhase::kAdaptive) << h.fingers()[f].name;
    }
  }

  // The middle finger holds its null-space posture from its contact on, at q(t_c).
  EXPECT_TRUE(ex.null_space_held(middle));
  EXPECT_EQ(ex.null_space_q(middle), q_tc);

  // Move the hand anywhere: q_d stays frozen, and every finger's torque is −∂V/∂θ of the spring
  // frame and the null-space postures held — the reactive finger has no pull back to q_d
  // (k_p = 0), no finger follows its path.
  std::mt19937 rng(23);
  const std::vector<SpringConfig> thumb = ThumbSprings(ex), coll = CollisionSprings(ex);
  const double k_ns = Config().joint_gains.null_space_stiffness_N_m_per_rad;
  double largest_posture = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    s.q = testing::RandomQ(h, rng, 0.1);
    RunCycles(&ex, s, &t, 3, &cmd);
    EXPECT_EQ(ex.q_desired(middle), q_tc);
    EXPECT_EQ(ex.joint_stiffness_N_m_per_rad(middle), 0.0);
    const HandVector grad = FdGradient(
        [&](const HandVector& qq) {
          return testing::SpringEnergy(h, thumb, coll, qq) +
                 testing::PostureEnergy(h, ex, k_ns, qq);
        },
        s.q);
    largest_posture = std::max(
        largest_posture,
        FdGradient([&](const HandVector& qq) { return testing::PostureEnergy(h, ex, k_ns, qq); },
                   s.q)
            .cwiseAbs()
            .maxCoeff());
    for (int k = 0; k < h.num_coordinates(); ++k) {
      EXPECT_NEAR(ex.tau_before_feedback()[k], -grad[k], 1e-6 * (1.0 + grad.cwiseAbs().maxCoeff()))
          << "trial " << trial << " coordinate " << k;
    }
  }
  // The posture acts on the 4-joint fingers (Allegro) and on nothing with 3 (DLR/HIT II).
  if (h.fingers()[middle].num_coordinates > 3) {
    EXPECT_GT(largest_posture, 1e-3) << "the configurations did not move the null space";
  } else {
    EXPECT_EQ(largest_posture, 0.0);
  }
  // Later contacts of other fingers keep the spring law.
  s.Push("index");
  const int index = *h.FindFinger("index");
  RunUntil(
      &ex, s, &t, 20, [&] { return ex.contact_detector().in_contact(index); }, &cmd);
  EXPECT_EQ(ex.finger_phase(index), FingerPhase::kContact);
  EXPECT_FALSE(ex.has_joint_impedance(index));
  EXPECT_EQ(ex.first_contact_finger(), middle);
}

TEST_P(ExecutorTest, SpringDampingAndJointDampingOnlyRemoveEnergy) {
  // Adaptive phase (thumb first in contact), g = 0, scripted motion of every joint:
  // the power the controller puts in, τᵀq̇, never exceeds the decrease of the spring energy.
  const model::Hand& h = hand();
  ExecutorConfig config = Config();
  for (SpringConfig& sp : config.thumb_springs) {
    sp.stiffness_N_per_m = 20.0;
    sp.damping_N_s_per_m = 1.0;
  }
  for (SpringConfig& sp : config.collision_springs) {
    sp.stiffness_N_per_m = 20.0;
    sp.damping_N_s_per_m = 1.0;
    sp.length_m = 0.045;
  }
  GraspExecutor ex(h, config);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  s.Push("thumb");
  RunUntil(
      &ex, s, &t, 50, [&] { return ex.first_contact_finger() >= 0; }, &cmd);
  ASSERT_EQ(ex.first_contact_finger(), 0);
  const std::vector<SpringConfig> thumb = ThumbSprings(ex), coll = CollisionSprings(ex);
  std::mt19937 rng(31);
  const HandVector q0 = s.q;
  const HandVector amp = 0.25 * (h.upper_limits() - h.lower_limits());
  const HandVector omega = testing::RandomVector(h.num_coordinates(), rng, 5.0);
  const double t0 = t;
  double worst = -1e300, injected = 0.0;
  int active_collision_samples = 0;
  for (int i = 0; i < 2000; ++i, t += kDt_s) {
    const double tau_t = t - t0;
    for (int k = 0; k < h.num_coordinates(); ++k) {
      s.q[k] = q0[k] + amp[k] * std::sin(omega[k] * tau_t);
      s.qd[k] = amp[k] * omega[k] * std::cos(omega[k] * tau_t);
    }
    const ExecutorStatus st = ex.Update(s.At(t), &cmd);
    ASSERT_EQ(st, ExecutorStatus::kOk)
        << ToString(st) << " at sample " << i << ": " << ex.tau_unclamped().transpose();
    // Once every finger has been in contact (the scripted motion triggers the detectors) the
    // centroid hold ½ K_c ‖x̄ − x̄_c‖² is part of the stored energy too.
    const bool caged = ex.caged();
    const Eigen::Vector3d c_hold = ex.centroid_hold_H();
    const GraspExecutor::ShapeVector shape_hold = ex.shape_hold_H();
    const GraspExecutor::ShapeMatrix shape_P = ex.shape_projector();
    const double K_c = config.impedance.stiffness_N_per_m;
    const double Vdot = FdDirectional(
        [&](const HandVector& qq) {
          double V = testing::SpringEnergy(h, thumb, coll, qq);
          if (caged) {
            const std::vector<Eigen::Vector3d> x = testing::Tips(h, qq);
            Eigen::Vector3d c = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d& xi : x) c += xi;
            c /= static_cast<double>(x.size());
            V += 0.5 * K_c * (c - c_hold).squaredNorm();
            // The shape hold ½ K_c ‖P (X − X_c)‖² (P fixed at caging).
            GraspExecutor::ShapeVector dX = GraspExecutor::ShapeVector::Zero();
            for (std::size_t k = 0; k < config.fingers.size(); ++k) {
              dX.segment<3>(3 * k) = x[config.fingers[k].finger] - shape_hold.segment<3>(3 * k);
            }
            V += 0.5 * K_c * (shape_P * dX).squaredNorm();
          }
          // The null-space postures held (from each finger's contact on).
          return V + testing::PostureEnergy(
                         h, ex, config.joint_gains.null_space_stiffness_N_m_per_rad, qq);
        },
        s.q, s.qd);
    const double net = cmd.dot(s.qd) + Vdot;
    worst = std::max(worst, net);
    injected += net * kDt_s;
    for (int c = 0; c < ex.springs().num_collision_springs(); ++c) {
      active_collision_samples += ex.springs().collision_reading(c).active ? 1 : 0;
    }
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_LT(injected, 0.0);
  if (h.num_fingers() > 2) {
    EXPECT_GT(active_collision_samples, 0);
  }
}

TEST_P(ExecutorTest, TorqueFeedbackFollowsEquation11) {
  if (kind() != TorqueSensing::kJointTorqueSensor) {
    // eq. 11 needs τ_s: a hand reporting an external estimate must keep k_τ = 1.
    ExecutorConfig config = Config();
    config.k_tau[2] = 2.0;
    try {
      GraspExecutor ex(hand(), config);
      FAIL() << "k_tau != 1 accepted with an external-torque estimate";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("k_tau[2]"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be 1 when the hand reports an external-torque "
                                           "estimate"),
                std::string::npos)
          << e.what();
    }
    return;
  }
  const model::Hand& h = hand();
  std::mt19937 rng(41);
  ExecutorConfig with = Config();
  std::uniform_real_distribution<double> gain(1.0, 4.0);
  for (int k = 0; k < h.num_coordinates(); ++k) with.k_tau[k] = gain(rng);
  GraspExecutor plain(h, Config()), fed(h, with);
  Script s(h, kind());
  s.g_H = Eigen::Vector3d(0.0, 0.0, -9.81);
  HandVector cmd1, cmdK;
  for (int i = 0; i < 200; ++i) {
    const double t = i * kDt_s;
    HandState st = s.At(t);
    st.q = testing::MidRange(h) + testing::RandomVector(h.num_coordinates(), rng, 0.05);
    st.qd = testing::RandomVector(h.num_coordinates(), rng, 0.2);
    st.tau_measured += testing::RandomVector(h.num_coordinates(), rng, 0.02);
    if (i == 100) s.Push("ring");
    (void)plain.Update(st, &cmd1);
    (void)fed.Update(st, &cmdK);
    ASSERT_FALSE(IsFault(fed.fault()));
    for (int k = 0; k < h.num_coordinates(); ++k) {
      EXPECT_EQ(plain.tau_before_feedback()[k], fed.tau_before_feedback()[k]);
      EXPECT_NEAR(plain.tau_unclamped()[k], plain.tau_before_feedback()[k], 1e-15);
      const double expected = with.k_tau[k] * plain.tau_before_feedback()[k] +
                              (1.0 - with.k_tau[k]) * st.tau_measured[k];
      EXPECT_NEAR(fed.tau_unclamped()[k], expected, 1e-12);
      EXPECT_EQ(cmdK[k], std::clamp(expected, -h.effort_limits()[k], h.effort_limits()[k]));
    }
  }
}

TEST_P(ExecutorTest, CommandsAreClampedToTheModelsEffortLimits) {
  const model::Hand& h = hand();
  for (double fraction : {1.0, 0.5}) {
    ExecutorConfig config = Config();
    config.impedance.stiffness_N_per_m = 2e4;  // far from the path: huge demands
    config.safety.effort_limit_fraction = fraction;
    GraspExecutor ex(h, config);
    Script s(h, kind());
    std::mt19937 rng(51);
    s.q = testing::RandomQ(h, rng, 0.1);
    HandVector cmd;
    const ExecutorStatus st = ex.Update(s.At(0.3), &cmd);
    EXPECT_EQ(st, ExecutorStatus::kTorqueLimited);
    int clamped = 0;
    for (int k = 0; k < h.num_coordinates(); ++k) {
      const double lim = fraction * h.effort_limits()[k];
      const double raw = ex.tau_unclamped()[k];
      EXPECT_LE(std::abs(cmd[k]), lim);
      if (std::abs(raw) > lim) {
        EXPECT_EQ(cmd[k], raw > 0 ? lim : -lim);
        ++clamped;
      } else {
        EXPECT_EQ(cmd[k], raw);
      }
    }
    EXPECT_GT(clamped, 0);
  }
  // Ordinary gains at the preshape stay inside the limits.
  GraspExecutor ex(h, Config());
  Script s(h, kind());
  HandVector cmd;
  EXPECT_EQ(ex.Update(s.At(0.0), &cmd), ExecutorStatus::kOk);
}

struct FaultCase {
  const char* name;
  ExecutorStatus expected;
  int coordinate;  // expected fault_coordinate(), -1 for none
  std::function<void(HandState*, const model::Hand&, double t_prev)> corrupt;
};

TEST_P(ExecutorTest, FaultsLatchAndCommandZeroTorque) {
  const model::Hand& h = hand();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double margin = Config().safety.joint_limit_margin_rad;
  const TorqueSensing other = kind() == TorqueSensing::kJointTorqueSensor
                                  ? TorqueSensing::kExternalEstimate
                                  : TorqueSensing::kJointTorqueSensor;
  const std::vector<FaultCase> cases = {
      {"nan q", ExecutorStatus::kFaultNonFiniteInput, 3,
       [&](HandState* s, auto&, double) { s->q[3] = nan; }},
      {"inf qd", ExecutorStatus::kFaultNonFiniteInput, 5,
       [&](HandState* s, auto&, double) { s->qd[5] = -inf; }},
      {"inf tau", ExecutorStatus::kFaultNonFiniteInput, 7,
       [&](HandState* s, auto&, double) { s->tau_measured[7] = inf; }},
      {"nan time", ExecutorStatus::kFaultNonFiniteInput, -1,
       [&](HandState* s, auto&, double) { s->t_s = nan; }},
      {"nan gravity", ExecutorStatus::kFaultNonFiniteInput, -1,
       [&](HandState* s, auto&, double) { s->g_H.y() = nan; }},
      {"invalid", ExecutorStatus::kFaultInvalidState, -1,
       [&](HandState* s, auto&, double) { s->valid = false; }},
      {"short q", ExecutorStatus::kFaultBadInputSize, -1,
       [&](HandState* s, auto&, double) { s->q.conservativeResize(4); }},
      {"kind", ExecutorStatus::kFaultTorqueKindMismatch, -1,
       [&](HandState* s, auto&, double) { s->tau_kind = other; }},
      {"time repeats", ExecutorStatus::kFaultTimeNotIncreasing, -1,
       [&](HandState* s, auto&, double tp) { s->t_s = tp; }},
      {"above limit", ExecutorStatus::kFaultJointLimit, 2,
       [&](HandState* s, const model::Hand& hh, double) {
         s->q[2] = hh.upper_limits()[2] + margin + 1e-3;
       }},
      {"below limit", ExecutorStatus::kFaultJointLimit, 6,
       [&](HandState* s, const model::Hand& hh, double) {
         s->q[6] = hh.lower_limits()[6] - margin - 1e-3;
       }},
  };
  for (const FaultCase& c : cases) {
    GraspExecutor ex(h, Config());
    Script s(h, kind());
    HandVector cmd;
    double t = 0.0;
    RunCycles(&ex, s, &t, 5, &cmd);
    ASSERT_GT(cmd.norm(), 0.0) << c.name;
    HandState bad = s.At(t);
    c.corrupt(&bad, h, t - kDt_s);
    EXPECT_EQ(ex.Update(bad, &cmd), c.expected) << c.name;
    EXPECT_EQ(ex.fault(), c.expected) << c.name;
    EXPECT_EQ(ex.fault_coordinate(), c.coordinate) << c.name;
    EXPECT_EQ(ex.hand_phase(), HandPhase::kFault) << c.name;
    ASSERT_EQ(cmd.size(), h.num_coordinates());
    EXPECT_EQ(cmd.norm(), 0.0) << c.name;
    // Latched: good input later still gets zero torque and the same status.
    for (int i = 0; i < 3; ++i) {
      t += kDt_s;
      cmd.setOnes(h.num_coordinates());
      EXPECT_EQ(ex.Update(s.At(t), &cmd), c.expected) << c.name;
      EXPECT_EQ(cmd.norm(), 0.0) << c.name;
    }
    EXPECT_FALSE(ex.springs_active());
    ex.Reset();
    EXPECT_EQ(ex.fault(), ExecutorStatus::kOk);
    EXPECT_EQ(ex.hand_phase(), HandPhase::kApproach);
    EXPECT_FALSE(IsFault(ex.Update(s.At(t + 1.0), &cmd))) << c.name;
  }

  // Inside the margin is not a fault.
  GraspExecutor ex(h, Config());
  Script s(h, kind());
  HandVector cmd;
  s.q[2] = h.upper_limits()[2] + 0.5 * margin;
  EXPECT_FALSE(IsFault(ex.Update(s.At(0.0), &cmd)));
}

TEST(ExecutorFaultTest, NonFiniteOutputLatches) {
  // Finite but huge measured torque through eq. 11 with k_τ = 3 overflows the command.
  const model::Hand& h = BuiltinHand(testing::kDlr);
  ExecutorConfig config = testing::MakeConfig(testing::kDlr);
  config.k_tau.setConstant(3.0);
  GraspExecutor ex(h, config);
  Script s(h, TorqueSensing::kJointTorqueSensor);
  HandVector cmd;
  ASSERT_FALSE(IsFault(ex.Update(s.At(0.0), &cmd)));
  HandState st = s.At(0.001);
  st.tau_measured[4] = 1.5e308;
  EXPECT_EQ(ex.Update(st, &cmd), ExecutorStatus::kFaultNonFiniteOutput);
  EXPECT_EQ(ex.fault_coordinate(), 4);
  EXPECT_EQ(cmd.norm(), 0.0);
  EXPECT_EQ(ex.Update(s.At(0.002), &cmd), ExecutorStatus::kFaultNonFiniteOutput);
  EXPECT_EQ(cmd.norm(), 0.0);
}

TEST_P(ExecutorTest, GraspCompletesWhenAllFingersRestInContactThenLifts) {
  const model::Hand& h = hand();
  const ExecutorConfig config = Config();
  GraspExecutor ex(h, config);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  EXPECT_FALSE(ex.RequestLift());
  RunCycles(&ex, s, &t, 50, &cmd);
  // Contacts one after the other, the last finger's tip still moving.
  double last_contact = 0.0;
  const int last = h.num_fingers() - 1;
  for (int f = 0; f < h.num_fingers(); ++f) {
    s.Push(h.fingers()[f].name);
    if (f == last) {
      const model::Finger& fl = h.fingers()[last];
      s.qd.segment(fl.first_coordinate, fl.num_coordinates).setConstant(1.0);
    }
    RunUntil(
        &ex, s, &t, 20, [&] { return ex.contact_detector().in_contact(f); }, &cmd);
    ASSERT_TRUE(ex.contact_detector().in_contact(f)) << h.fingers()[f].name;
    last_contact = ex.contact_detector().contact_time_s(f);
  }
  EXPECT_GT(ex.tip_speed_m_per_s(last), config.completion.rest_speed_m_per_s);
  RunCycles(&ex, s, &t, 1000, &cmd);
  EXPECT_EQ(ex.hand_phase(), HandPhase::kAdaptive) << "completed with a fingertip moving";
  EXPECT_EQ(ex.rest_time_s(), 0.0);
  // The moving finger stops: complete after the hold time.
  s.qd.setZero();
  const double stop = t;
  RunUntil(
      &ex, s, &t, 1000, [&] { return ex.hand_phase() == HandPhase::kGraspComplete; }, &cmd);
  ASSERT_EQ(ex.hand_phase(), HandPhase::kGraspComplete);
  EXPECT_NEAR(ex.grasp_complete_time_s() - stop, config.completion.hold_time_s, 1.5 * kDt_s);
  EXPECT_GT(ex.grasp_complete_time_s(), last_contact);
  const HandVector before_lift = ex.tau_before_feedback();
  ASSERT_TRUE(ex.RequestLift());
  EXPECT_EQ(ex.hand_phase(), HandPhase::kLift);
  EXPECT_FALSE(ex.RequestLift());
  (void)ex.Update(s.At(t), &cmd);
  EXPECT_TRUE(ex.springs_active());
  EXPECT_NEAR((ex.tau_before_feedback() - before_lift).norm(), 0.0, 1e-12)
      << "the law changed at the lift";
}

TEST_P(ExecutorTest, BaselineKeepsFollowingThePathAfterContact) {
  const model::Hand& h = hand();
  GraspExecutor touched(h, Config(Strategy::kNonAdaptive));
  GraspExecutor untouched(h, Config(Strategy::kNonAdaptive));
  GraspExecutor adaptive(h, Config(Strategy::kAdaptive));
  Script with(h, kind()), without(h, kind());
  std::mt19937 rng(61);
  HandVector c1, c2, c3;
  const int index = *h.FindFinger("index");
  bool differed = false;
  for (int i = 0; i < 700; ++i) {
    const double t = i * kDt_s;
    if (i % 50 == 0) {
      with.q = without.q = testing::RandomQ(h, rng, 0.2);
      with.qd = without.qd = testing::RandomVector(h.num_coordinates(), rng, 0.1);
    }
    if (i == 200) with.Push("index");
    ASSERT_FALSE(IsFault(touched.Update(with.At(t), &c1)));
    ASSERT_FALSE(IsFault(untouched.Update(without.At(t), &c2)));
    ASSERT_FALSE(IsFault(adaptive.Update(with.At(t), &c3)));
    // The contact changes nothing in the baseline's law but the touched finger's null-space
    // posture (both controllers hold it; none for a 3-joint finger).
    const HandVector posture = -FdGradient(
        [&](const HandVector& qq) {
          return testing::PostureEnergy(
              h, touched, touched.config().joint_gains.null_space_stiffness_N_m_per_rad, qq);
        },
        with.q);
    for (int k = 0; k < h.num_coordinates(); ++k) {
      EXPECT_NEAR(touched.tau_before_feedback()[k] - untouched.tau_before_feedback()[k], posture[k],
                  1e-7)
          << "i " << i;
    }
    EXPECT_EQ(untouched.null_space_held(index), false);
    // Identical inputs: adaptive and baseline agree until the first contact.
    if (adaptive.first_contact_finger() < 0) {
      EXPECT_EQ((adaptive.tau_before_feedback() - touched.tau_before_feedback()).norm(), 0.0);
    } else if ((adaptive.tau_before_feedback() - touched.tau_before_feedback()).norm() > 1e-6) {
      differed = true;
    }
  }
  EXPECT_TRUE(differed);
  EXPECT_EQ(touched.first_contact_finger(), index);
  EXPECT_EQ(touched.finger_phase(index), FingerPhase::kContact);
  EXPECT_EQ(touched.hand_phase(), HandPhase::kApproach);
  EXPECT_FALSE(touched.springs_active());
  EXPECT_FALSE(touched.has_joint_impedance(index));
  // Past the end of the path the target is the planned contact pushed in by the overshoot.
  const ExecutorConfig& config = touched.config();
  for (const FingerConfig& fc : config.fingers) {
    const Eigen::Vector3d expected =
        fc.approach_path.back().p_H_m + config.overshoot_m * fc.contact_normal_H;
    EXPECT_NEAR((touched.x_desired_H(fc.finger) - expected).norm(), 0.0, 1e-12);
  }
}

// A finger out of reach (executor.h): every finger but the last touches and rests; the last,
// not touching, rests too. After the completion hold time it counts as done and the grasp
// completes, in both controllers. While it moves it does not, nor once the thumb lets go.
TEST_P(ExecutorTest, AFingerAtRestShortOfTheObjectIsOutOfReach) {
  const model::Hand& h = hand();
  const int last = h.num_fingers() - 1;
  const model::Finger& fl = h.fingers()[last];
  for (Strategy strategy : {Strategy::kAdaptive, Strategy::kNonAdaptive}) {
    SCOPED_TRACE(ToString(strategy));
    const ExecutorConfig config = Config(strategy);
    const int hold_cycles = static_cast<int>(config.completion.hold_time_s / kDt_s);
    // Every finger but the last touching, the last moving (1 rad/s on each joint) or not.
    auto start = [&](Script* s, bool last_moving) {
      for (int f = 0; f < last; ++f) s->Push(h.fingers()[f].name);
      if (last_moving) s->qd.segment(fl.first_coordinate, fl.num_coordinates).setConstant(1.0);
    };
    HandVector cmd;
    {
      GraspExecutor ex(h, config);
      Script s(h, kind());
      double t = 0.0;
      start(&s, false);
      RunCycles(&ex, s, &t, hold_cycles / 2, &cmd);
      EXPECT_FALSE(ex.out_of_reach(last)) << "before the hold time";
      RunUntil(
          &ex, s, &t, 2000, [&] { return ex.hand_phase() == HandPhase::kGraspComplete; }, &cmd);
      EXPECT_EQ(ex.hand_phase(), HandPhase::kGraspComplete);
      EXPECT_TRUE(ex.out_of_reach(last));
      EXPECT_FALSE(ex.contact_detector().touching(last));
      for (int f = 0; f < last; ++f) EXPECT_FALSE(ex.out_of_reach(f)) << h.fingers()[f].name;
    }
    {
      GraspExecutor ex(h, config);
      Script s(h, kind());
      double t = 0.0;
      start(&s, true);
      RunCycles(&ex, s, &t, 2000, &cmd);
      EXPECT_GT(ex.tip_speed_m_per_s(last), config.completion.rest_speed_m_per_s);
      EXPECT_FALSE(ex.out_of_reach(last)) << "moving";
      EXPECT_NE(ex.hand_phase(), HandPhase::kGraspComplete);
    }
    {
      GraspExecutor ex(h, config);
      Script s(h, kind());
      double t = 0.0;
      start(&s, false);
      s.Push("thumb", 0.0);
      RunCycles(&ex, s, &t, 2000, &cmd);
      EXPECT_NE(ex.hand_phase(), HandPhase::kGraspComplete) << "completed without the thumb";
    }
  }
}

TEST_P(ExecutorTest, BaselineDeclaresCompletion) {
  const model::Hand& h = hand();
  const ExecutorConfig config = Config(Strategy::kNonAdaptive);
  GraspExecutor ex(h, config);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  for (const model::Finger& f : h.fingers()) s.Push(f.name);
  RunUntil(
      &ex, s, &t, 1000, [&] { return ex.hand_phase() == HandPhase::kGraspComplete; }, &cmd);
  ASSERT_EQ(ex.hand_phase(), HandPhase::kGraspComplete);
  for (int f = 0; f < h.num_fingers(); ++f) EXPECT_EQ(ex.finger_phase(f), FingerPhase::kContact);
  EXPECT_FALSE(ex.springs_active());
  EXPECT_TRUE(ex.RequestLift());
}

TEST(ExecutorConfigTest, IdleFingersHoldThePreshape) {
  // A 3-finger grasp on the DLR/HIT II: ring and little hold the preshape with the idle joint
  // impedance; with g = 0 and q̇ = 0 their torque is k_idle (q_pre − q).
  const model::Hand& h = BuiltinHand(testing::kDlr);
  model::GraspPlan plan = testing::MakePlan(h, {"thumb", "index", "middle"});
  const ExecutorConfig config =
      BuildExecutorConfig(plan, h, Strategy::kAdaptive, TorqueSensing::kJointTorqueSensor);
  GraspExecutor ex(h, config);
  Script s(h, TorqueSensing::kJointTorqueSensor);
  std::mt19937 rng(71);
  s.q = testing::RandomQ(h, rng, 0.1);
  HandVector cmd;
  ASSERT_FALSE(IsFault(ex.Update(s.At(0.0), &cmd)));
  for (const char* name : {"ring", "little"}) {
    const int f = *h.FindFinger(name);
    const model::Finger& fi = h.fingers()[f];
    EXPECT_EQ(ex.finger_phase(f), FingerPhase::kIdle);
    EXPECT_TRUE(ex.has_joint_impedance(f));
    for (int j = 0; j < fi.num_coordinates; ++j) {
      const int k = fi.first_coordinate + j;
      EXPECT_NEAR(cmd[k],
                  config.joint_gains.idle_stiffness_N_m_per_rad * (config.q_preshape[k] - s.q[k]),
                  1e-15);
    }
  }
}

TEST(ExecutorConfigTest, DampingRatioBecomesDampingAlongTheSpring) {
  // D = 2 ζ √(K m_eff) with m_eff = 1 / (∇l M⁻¹ ∇lᵀ) at the preshape, ∇l by finite differences.
  const model::Hand& h = BuiltinHand(testing::kDlr);
  ExecutorConfig config = testing::MakeConfig(testing::kDlr);
  config.thumb_springs[1].damping_ratio = 0.7;
  config.collision_springs[0].damping_ratio = 1.0;
  GraspExecutor ex(h, config);
  model::HandKinematics kin(h);
  kin.Update(config.q_preshape);
  model::HandMatrix M;
  M = model::testing::ReferenceMassMatrix(kin);
  const Eigen::MatrixXd Mx = M;
  auto expected_D = [&](const SpringConfig& sp, double zeta) {
    const Eigen::VectorXd g = FdGradient(
        [&](const HandVector& q) { return testing::TipDistance(h, sp.finger_a, sp.finger_b, q); },
        config.q_preshape, 1e-7);
    const double m_eff = 1.0 / g.dot(Mx.ldlt().solve(g));
    return 2.0 * zeta * std::sqrt(sp.stiffness_N_per_m * m_eff);
  };
  const double D1 = expected_D(config.thumb_springs[1], 0.7);
  EXPECT_NEAR(ex.springs().thumb_spring(1).damping_N_s_per_m, D1, 1e-6 * D1);
  const double Dc = expected_D(config.collision_springs[0], 1.0);
  EXPECT_NEAR(ex.springs().collision_spring(0).damping_N_s_per_m, Dc, 1e-6 * Dc);
  // Springs without a ratio keep their value.
  EXPECT_EQ(ex.springs().thumb_spring(0).damping_N_s_per_m,
            config.thumb_springs[0].damping_N_s_per_m);
}

TEST(ExecutorConfigTest, DampingRatioNeedsAnInertia) {
  const model::Hand& h = testing::DataHand("massless_two_finger.urdf");
  model::GraspPlan plan = testing::MakePlan(h, {"thumb", "index"});
  ExecutorConfig config = BuildExecutorConfig(plan, h);
  config.thumb_springs[0].damping_ratio = 0.5;
  try {
    GraspExecutor ex(h, config);
    FAIL() << "accepted a damping ratio without inertia";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "executor config: thumb_springs[0].damping_ratio: the effective mass along the "
                 "spring between 'thumb' and 'index' is undefined at the preshape (coincident "
                 "fingertips, massless links or a singular configuration); give "
                 "damping_N_s_per_m instead");
  }
}

TEST(HandInterfaceTest, ScriptedHandRunsTheCycle) {
  const model::Hand& h = BuiltinHand(testing::kAllegro);
  GraspExecutor ex(h, testing::MakeConfig(testing::kAllegro));
  testing::ScriptedHand hand(h, TorqueSensing::kExternalEstimate, [&](int cycle, HandState* s) {
    s->t_s = cycle * kDt_s;
    s->q = testing::MidRange(h);
    s->tau_measured.setZero();
    if (cycle >= 100) s->tau_measured[h.fingers()[1].first_coordinate + 2] = 0.06;
  });
  HandInterface& iface = hand;
  HandState state = MakeHandState(iface.num_coordinates(), iface.torque_kind());
  HandVector cmd;
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(iface.Read(&state), HandIoStatus::kOk);
    ASSERT_FALSE(IsFault(ex.Update(state, &cmd)));
    ASSERT_EQ(iface.Write(cmd), HandIoStatus::kOk);
  }
  EXPECT_EQ(hand.writes(), 200);
  EXPECT_EQ(hand.last_command(), cmd);
  EXPECT_EQ(ex.first_contact_finger(), 1);
  HandVector bad = cmd;
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(iface.Write(bad), HandIoStatus::kRejected);
}

TEST(EnumNamesTest, EveryValueHasAName) {
  EXPECT_EQ(ToString(ExecutorStatus::kFaultJointLimit), "fault_joint_limit");
  EXPECT_EQ(ToString(ExecutorStatus::kTorqueLimited), "torque_limited");
  EXPECT_EQ(ToString(HandPhase::kGraspComplete), "grasp_complete");
  EXPECT_EQ(ToString(FingerPhase::kReactive), "reactive");
  EXPECT_EQ(ToString(TorqueSensing::kExternalEstimate), "external_estimate");
  EXPECT_EQ(ToString(HandIoStatus::kNoNewSample), "no_new_sample");
  EXPECT_EQ(ToString(HandFault::kOverTemperature), "over_temperature");
  for (Strategy s : {Strategy::kAdaptive, Strategy::kNonAdaptive}) {
    EXPECT_EQ(StrategyFromString(ToString(s)), s);
  }
  EXPECT_FALSE(IsFault(ExecutorStatus::kTorqueLimited));
  EXPECT_TRUE(IsFault(ExecutorStatus::kFaultNonFiniteOutput));
}

}  // namespace
}  // namespace vsg::executor

namespace vsg::executor {
namespace {

// Thumb springs that engage at 0.05 m/s (SpringConfig::engage_speed_m_per_s): at the first
// contact the rest length jumps to the current thumb–finger distance (so the spring force is
// only K v dt at that cycle instead of K (l − l_0)), then shrinks by v dt per cycle and stops
// at l_0; the torque stays −∂V/∂θ of the frame with the rest lengths in force.
TEST_P(ExecutorTest, EngagingSpringsStartAtTheContactDistanceAndReachTheRestLength) {
  const model::Hand& h = hand();
  constexpr double kSpeed = 0.05;
  ExecutorConfig config = Config();
  for (SpringConfig& sp : config.thumb_springs) {
    sp.engage_speed_m_per_s = kSpeed;
    sp.length_m = 0.02;
  }
  GraspExecutor ex(h, config);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  s.Push("thumb");
  RunUntil(
      &ex, s, &t, 50, [&] { return ex.first_contact_finger() >= 0; }, &cmd);
  ASSERT_EQ(ex.first_contact_finger(), 0);
  const int n = ex.springs().num_thumb_springs();
  ASSERT_GT(n, 0);
  std::vector<double> l(n);
  for (int i = 0; i < n; ++i) {
    const SpringConfig& sp = ex.springs().thumb_spring(i);
    l[i] = testing::TipDistance(h, sp.finger_a, sp.finger_b, s.q);
    ASSERT_GT(l[i], sp.length_m + 0.01) << "the test needs stretched springs";
    EXPECT_NEAR(ex.springs().thumb_rest_length_m(i), l[i] - kSpeed * kDt_s, 1e-12);
    EXPECT_NEAR(ex.springs().thumb_reading(i).spring_force_N, sp.stiffness_N_per_m * kSpeed * kDt_s,
                1e-9);
  }
  // 100 more cycles at rest: each rest length is 101 v dt below the contact distance (or l_0).
  RunCycles(&ex, s, &t, 100, &cmd);
  std::vector<SpringConfig> thumb = ThumbSprings(ex);
  for (int i = 0; i < n; ++i) {
    const double expected = std::max(thumb[i].length_m, l[i] - 101 * kSpeed * kDt_s);
    EXPECT_NEAR(ex.springs().thumb_rest_length_m(i), expected, 1e-9) << "spring " << i;
    thumb[i].length_m = ex.springs().thumb_rest_length_m(i);
  }
  const HandVector grad = FdGradient(
      [&](const HandVector& qq) {
        return testing::SpringEnergy(h, thumb, CollisionSprings(ex), qq);
      },
      s.q);
  // At rest with g = 0 the reactive finger's joint impedance (k_p = 0) and the joint damping
  // give nothing; not every finger is in contact, so there is no centroid hold.
  ASSERT_FALSE(ex.caged());
  for (int k = 0; k < h.num_coordinates(); ++k) {
    EXPECT_NEAR(ex.tau_before_feedback()[k], -grad[k], 1e-6 * (1.0 + grad.cwiseAbs().maxCoeff()))
        << "coordinate " << k;
  }
  // Long enough: every spring at l_0, exactly.
  RunCycles(&ex, s, &t, 3000, &cmd);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(ex.springs().thumb_rest_length_m(i), ex.springs().thumb_spring(i).length_m);
  }
}

// The squeeze hold (ExecutorConfig::hold_planned_squeeze). Each thumb spring's planned chord
// d_p (the distance of the two approach paths' last points) is placed against the chord l the
// fingertips hold in the test (q fixed), with the stretch s = d_p − l_0 chosen per spring.
enum class HoldCase { kShorter, kLonger, kFloor };

struct HoldSetup {
  ExecutorConfig config;
  std::vector<double> l;          // the chord the test holds [m]
  std::vector<double> floor_m;    // the two fingertip radii
  std::vector<double> stretch_m;  // s
};

HoldSetup MakeHoldSetup(const model::Hand& h, ExecutorConfig config, const HandVector& q,
                        const std::vector<HoldCase>& cases, double speed) {
  HoldSetup out;
  auto slot_of = [&](int finger) {
    for (std::size_t k = 0; k < config.fingers.size(); ++k) {
      if (config.fingers[k].finger == finger) return k;
    }
    ADD_FAILURE() << "finger " << finger << " not in the plan";
    return std::size_t{0};
  };
  for (std::size_t i = 0; i < config.thumb_springs.size(); ++i) {
    SpringConfig& sp = config.thumb_springs[i];
    sp.engage_speed_m_per_s = speed;
    const double li = testing::TipDistance(h, sp.finger_a, sp.finger_b, q);
    const double floor_m =
        h.fingers()[sp.finger_a].sphere_radius_m + h.fingers()[sp.finger_b].sphere_radius_m;
    EXPECT_GT(li, floor_m + 0.02) << "the test needs room above the tips touching";
    double d_p = 0.0;
    switch (cases[i % cases.size()]) {
      case HoldCase::kShorter:  // planned 5 mm longer than held, s = 10 mm
        d_p = li + 0.005;
        sp.length_m = d_p - 0.010;
        break;
      case HoldCase::kLonger:  // planned 5 mm shorter than held, s = 12 mm
        d_p = li - 0.005;
        sp.length_m = d_p - 0.012;
        break;
      case HoldCase::kFloor:  // l − s below the tips touching
        sp.length_m = floor_m + 0.001;
        d_p = li + 0.005;
        break;
    }
    // Move the finger's planned contact along the thumb–finger line to the chord d_p.
    const Eigen::Vector3d a = config.fingers[slot_of(sp.finger_a)].approach_path.back().p_H_m;
    Eigen::Vector3d& b = config.fingers[slot_of(sp.finger_b)].approach_path.back().p_H_m;
    b = a + d_p * (b - a).normalized();
    out.l.push_back(li);
    out.floor_m.push_back(floor_m);
    out.stretch_m.push_back(d_p - sp.length_m);
  }
  out.config = std::move(config);
  return out;
}

// Runs `cycles` cycles at 1 kHz on both executors and checks the rate limit v dt of every
// rest length once the springs are on.
void RunHold(GraspExecutor* on, GraspExecutor* off, const Script& s, double* t, int cycles,
             double speed) {
  HandVector cmd;
  const int n = on->springs().num_thumb_springs();
  std::vector<double> prev(n, -1.0);
  for (int cycle = 0; cycle < cycles; ++cycle) {
    ASSERT_FALSE(IsFault(on->Update(s.At(*t), &cmd)));
    ASSERT_FALSE(IsFault(off->Update(s.At(*t), &cmd)));
    *t += kDt_s;
    if (on->first_contact_finger() < 0) continue;
    for (int i = 0; i < n; ++i) {
      const double rest = on->springs().thumb_rest_length_m(i);
      if (prev[i] >= 0.0) {
        ASSERT_LE(std::abs(rest - prev[i]), speed * kDt_s * (1.0 + 1e-9)) << "spring " << i;
      }
      prev[i] = rest;
    }
  }
}

// An executor with the hold and one without it on the same inputs; the thumb pushed and 3 s run,
// so the thumb is the first finger in contact and the springs are on.
struct HoldPair {
  HoldPair(const model::Hand& h, const ExecutorConfig& config, Script* s, double speed)
      : on(h, config), off(h, WithoutHold(config)) {
    s->Push("thumb");
    RunHold(&on, &off, *s, &t, 3000, speed);
  }
  static ExecutorConfig WithoutHold(ExecutorConfig c) {
    c.hold_planned_squeeze = false;
    return c;
  }
  GraspExecutor on, off;
  double t{0.0};
};

// The first spring's chord is shorter than planned, the others' longer:
//  - the first spring's rest length goes to l − s, so it pulls with K s, the planned squeeze,
//    where l_0 would give half of it; the others stay at l_0;
//  - the first spring pulling with K s latches the holds: when its chord then shortens (a
//    finger sliding round the object), its rest length stays, and the spring relaxes as it
//    would without the hold instead of pulling the finger on.
// With the hold off every rest length is l_0.
TEST_P(ExecutorTest, SqueezeHoldKeepsThePlannedStretchAtAShorterChord) {
  const model::Hand& h = hand();
  constexpr double kSpeed = 0.05;
  Script s(h, kind());
  const HoldSetup setup = MakeHoldSetup(h, Config(), s.q, {HoldCase::kShorter}, kSpeed);
  ExecutorConfig config = setup.config;
  for (std::size_t i = 1; i < config.thumb_springs.size(); ++i) {
    // the others: longer chords (their setup differs only in the case)
    const HoldSetup longer = MakeHoldSetup(h, Config(), s.q, {HoldCase::kLonger}, kSpeed);
    config.thumb_springs[i] = longer.config.thumb_springs[i];
    const int b = config.thumb_springs[i].finger_b;
    for (std::size_t k = 0; k < config.fingers.size(); ++k) {
      if (config.fingers[k].finger == b) config.fingers[k] = longer.config.fingers[k];
    }
  }
  HoldPair run(h, config, &s, kSpeed);
  GraspExecutor &ex_on = run.on, &ex_off = run.off;
  ASSERT_EQ(ex_on.first_contact_finger(), 0);
  const int n = ex_on.springs().num_thumb_springs();
  ASSERT_GE(n, 2);
  for (int i = 0; i < n; ++i) {
    const SpringConfig& sp = ex_on.springs().thumb_spring(i);
    const double K = sp.stiffness_N_per_m;
    EXPECT_NEAR(ex_on.springs().squeeze_hold_stretch_m(i), i == 0 ? 0.010 : 0.012, 1e-12);
    const double rest = i == 0 ? setup.l[0] - 0.010 : sp.length_m;
    EXPECT_NEAR(ex_on.springs().thumb_rest_length_m(i), rest, 1e-12) << "spring " << i;
    EXPECT_EQ(ex_off.springs().thumb_rest_length_m(i), sp.length_m) << "spring " << i;
    if (i == 0) {
      EXPECT_NEAR(ex_on.springs().thumb_reading(0).spring_force_N, K * 0.010, 1e-9);
      EXPECT_NEAR(ex_off.springs().thumb_reading(0).spring_force_N, K * 0.005, 1e-9);
    }
  }
  // The first finger's chord shortens (its flexion joint turned towards the thumb).
  const int finger = ex_on.springs().thumb_spring(0).finger_b;
  const int thumb = ex_on.springs().thumb_spring(0).finger_a;
  HandVector q = s.q;
  double best = testing::TipDistance(h, thumb, finger, q);
  for (double dq : {-0.05, 0.05}) {
    HandVector qq = s.q;
    qq[h.fingers()[finger].first_coordinate + 1] += dq;
    const double d = testing::TipDistance(h, thumb, finger, qq);
    if (d < best) best = d, q = qq;
  }
  ASSERT_LT(best, setup.l[0] - 0.001) << "the test needs a shorter chord";
  const double rest_latched = ex_on.springs().thumb_rest_length_m(0);
  s.q = q;
  RunHold(&ex_on, &ex_off, s, &run.t, 500, kSpeed);
  EXPECT_EQ(ex_on.springs().thumb_rest_length_m(0), rest_latched);
  EXPECT_NEAR(ex_on.springs().thumb_reading(0).spring_force_N,
              ex_on.springs().thumb_spring(0).stiffness_N_per_m * (best - rest_latched), 1e-9);
}

// No held spring reaches its planned squeeze (each l − s lies below the fingertips touching),
// so nothing latches and each rest length goes down to the two fingertip radii and stops.
TEST_P(ExecutorTest, SqueezeHoldStopsWhereTheFingertipsWouldTouch) {
  const model::Hand& h = hand();
  constexpr double kSpeed = 0.05;
  Script s(h, kind());
  const HoldSetup setup = MakeHoldSetup(h, Config(), s.q, {HoldCase::kFloor}, kSpeed);
  HoldPair run(h, setup.config, &s, kSpeed);
  GraspExecutor &ex_on = run.on, &ex_off = run.off;
  ASSERT_EQ(ex_on.first_contact_finger(), 0);
  for (int i = 0; i < ex_on.springs().num_thumb_springs(); ++i) {
    const SpringConfig& sp = ex_on.springs().thumb_spring(i);
    EXPECT_NEAR(ex_on.springs().squeeze_hold_stretch_m(i), setup.stretch_m[i], 1e-12);
    EXPECT_NEAR(ex_on.springs().thumb_rest_length_m(i), setup.floor_m[i], 1e-12) << i;
    EXPECT_EQ(ex_off.springs().thumb_rest_length_m(i), sp.length_m) << "spring " << i;
  }
}

// keep_planned_height: from the first contact on, every participating fingertip but the first
// in contact (until the grasp is caged) also tracks the vertical (−g) component of its planned
// path. Oracle: two executors on identical inputs, with and without it; the difference is
// Σ J_iᵀ û ûᵀ K_c (x_d − x_i) at rest, from the model's own kinematics (and nothing at all
// before the first contact or with g = 0).
TEST_P(ExecutorTest, KeepsThePlannedHeightsAfterTheFirstContact) {
  const model::Hand& h = hand();
  ExecutorConfig on = Config();
  on.hold_grasp_shape = false;  // its projector depends on the heights being kept: own test
  ExecutorConfig off = on;
  off.keep_planned_height = false;
  GraspExecutor ex_on(h, on), ex_off(h, off);
  Script s(h, kind());
  s.g_H = Eigen::Vector3d(1.0, -2.0, -9.5);  // any direction: the hand is tilted
  const Eigen::Vector3d up = -s.g_H.normalized();
  double t = 0.0;
  HandVector cmd_on, cmd_off;
  auto step = [&] {
    (void)ex_on.Update(s.At(t), &cmd_on);
    (void)ex_off.Update(s.At(t), &cmd_off);
    t += kDt_s;
  };
  for (int i = 0; i < 50; ++i) step();
  EXPECT_EQ(ex_on.tau_before_feedback(), ex_off.tau_before_feedback()) << "approach differs";
  s.Push("index");
  for (int i = 0; i < 30 && ex_on.first_contact_finger() < 0; ++i) step();
  ASSERT_GE(ex_on.first_contact_finger(), 0);
  ASSERT_EQ(ex_off.first_contact_finger(), ex_on.first_contact_finger());
  std::mt19937 rng(43);
  model::HandKinematics kin(h);
  for (int trial = 0; trial < 5; ++trial) {
    s.q = testing::RandomQ(h, rng, 0.1);
    step();
    kin.Update(s.q);
    HandVector expected = HandVector::Zero(h.num_coordinates());
    ASSERT_FALSE(ex_on.caged());
    for (const FingerConfig& fc : on.fingers) {
      if (fc.finger == ex_on.first_contact_finger()) continue;  // phase 3: fully compliant
      const model::Finger& f = h.fingers()[fc.finger];
      const Eigen::Vector3d F = up * up.dot(on.impedance.stiffness_N_per_m *
                                            (ex_on.x_desired_H(fc.finger) - kin.p_HS(fc.finger)));
      expected.segment(f.first_coordinate, f.num_coordinates) = kin.J_S(fc.finger).transpose() * F;
    }
    const HandVector diff = ex_on.tau_before_feedback() - ex_off.tau_before_feedback();
    EXPECT_GT(expected.norm(), 1e-3);
    EXPECT_LT((diff - expected).norm(), 1e-9 * (1.0 + expected.norm())) << "trial " << trial;
  }
  // Caged: every finger in contact, the first one holds the height it has then.
  const int first_finger = ex_on.first_contact_finger();
  const Eigen::Vector3d first_at_cage = testing::Tips(h, s.q)[first_finger];
  for (const model::Finger& f : h.fingers()) s.Push(f.name);
  for (int i = 0; i < 30 && !ex_on.caged(); ++i) step();
  ASSERT_TRUE(ex_on.caged());
  ASSERT_TRUE(ex_off.caged());
  s.q = testing::RandomQ(h, rng, 0.1);
  step();
  kin.Update(s.q);
  // With it on the centroid hold loses its vertical part, so the difference per finger is
  // J_iᵀ û ûᵀ K_c ((x_d,i − x_i) − (x̄_c − x̄) / n), the first finger's target its tip at caging.
  const double n = static_cast<double>(on.fingers.size());
  Eigen::Vector3d x_bar = Eigen::Vector3d::Zero();
  for (const FingerConfig& fc : on.fingers) x_bar += kin.p_HS(fc.finger) / n;
  const double K_c = on.impedance.stiffness_N_per_m;
  HandVector expected = HandVector::Zero(h.num_coordinates());
  for (const FingerConfig& fc : on.fingers) {
    const model::Finger& f = h.fingers()[fc.finger];
    // The first finger's target starts at its tip at caging and moves towards the planned
    // height by at most v Δt per cycle (one cycle here).
    const double max_step = on.first_finger_height_speed_m_per_s * kDt_s;
    const Eigen::Vector3d target =
        fc.finger == first_finger
            ? Eigen::Vector3d(first_at_cage +
                              std::clamp(up.dot(ex_on.x_desired_H(fc.finger) - first_at_cage),
                                         -max_step, max_step) *
                                  up)
            : ex_on.x_desired_H(fc.finger);
    const Eigen::Vector3d F = up * up.dot(K_c * (target - kin.p_HS(fc.finger)) -
                                          K_c * (ex_on.centroid_hold_H() - x_bar) / n);
    expected.segment(f.first_coordinate, f.num_coordinates) = kin.J_S(fc.finger).transpose() * F;
  }
  const HandVector diff = ex_on.tau_before_feedback() - ex_off.tau_before_feedback();
  const model::Finger& first = h.fingers()[ex_on.first_contact_finger()];
  EXPECT_GT(expected.segment(first.first_coordinate, first.num_coordinates).norm(), 1e-4);
  EXPECT_LT((diff - expected).norm(), 1e-9 * (1.0 + expected.norm()));
}

// The heights the adaptive law keeps are the planned path's, without the overshoot: the
// overshoot extends the path past the planned contact along its normal so that the baseline
// squeezes (ExecutorConfig::overshoot_m), while the adaptive grip is the springs'. Kept in the
// height targets, its vertical part pushed every finger along the vertical of its contact
// normal with K_c × overshoot × n_z on top of the planned grip (the DLR/HIT II banana: the
// thumb, on the top of the banana, pressed 1.2 N down, tipping it out of the grasp in the
// lift). Oracle: two adaptive executors that differ only in overshoot_m, on identical inputs
// through the path's end, the overshoot and caging: identical commands once the springs are
// on, while the approach law (before the first contact, past the path's end) and the baseline
// do see the overshoot.
TEST_P(ExecutorTest, AdaptiveHeightsIgnoreTheBaselinesOvershoot) {
  const model::Hand& h = hand();
  ExecutorConfig small = Config();
  small.overshoot_m = 0.0;
  ExecutorConfig large = small;
  large.overshoot_m = 0.02;
  GraspExecutor ex_small(h, small), ex_large(h, large);
  Script s(h, kind());
  s.g_H = Eigen::Vector3d(0.5, 1.0, -9.7);  // a tilted hand: every axis has a vertical part
  double t = 0.0;
  HandVector cmd_small, cmd_large;
  auto step = [&] {
    (void)ex_small.Update(s.At(t), &cmd_small);
    (void)ex_large.Update(s.At(t), &cmd_large);
    t += kDt_s;
  };
  // Approach past the path's end (0.5 s) into the overshoot: the approach law differs.
  while (t < 0.55) step();
  EXPECT_GT((ex_small.tau_before_feedback() - ex_large.tau_before_feedback()).norm(), 1e-3)
      << "the overshoot does not reach the approach law";
  s.Push("index");
  for (int i = 0; i < 30 && ex_small.first_contact_finger() < 0; ++i) step();
  ASSERT_GE(ex_small.first_contact_finger(), 0);
  ASSERT_EQ(ex_large.first_contact_finger(), ex_small.first_contact_finger());
  std::mt19937 rng(47);
  double largest = 0.0;
  for (int i = 0; i < 400; ++i) {
    if (i == 100) {
      for (const model::Finger& f : h.fingers()) s.Push(f.name);  // all touch: caged
    }
    if (i % 50 == 0) s.q = testing::RandomQ(h, rng, 0.1);
    step();
    ASSERT_TRUE(ex_small.springs_active());
    largest = std::max(largest, ex_small.tau_before_feedback().norm());
    EXPECT_EQ(ex_small.tau_before_feedback(), ex_large.tau_before_feedback()) << "t " << t;
    for (const FingerConfig& fc : small.fingers) {
      EXPECT_EQ(ex_small.x_planned_H(fc.finger), fc.approach_path.back().p_H_m);
    }
  }
  EXPECT_TRUE(ex_small.caged());
  EXPECT_GT(largest, 1e-3);
  // The baseline keeps the overshoot: it is its grip.
  GraspExecutor base_small(h, testing::MakeConfig(GetParam(), Strategy::kNonAdaptive));
  ExecutorConfig base_large_config = testing::MakeConfig(GetParam(), Strategy::kNonAdaptive);
  base_large_config.overshoot_m += 0.02;
  GraspExecutor base_large(h, base_large_config);
  HandVector b1, b2;
  for (double tb = 0.0; tb < 0.7; tb += kDt_s) {
    (void)base_small.Update(s.At(tb), &b1);
    (void)base_large.Update(s.At(tb), &b2);
  }
  EXPECT_GT((base_small.tau_before_feedback() - base_large.tau_before_feedback()).norm(), 1e-3);
}

// Speed 0 is the paper's law as written: l_0 from the first contact on.
TEST_P(ExecutorTest, SpringsWithoutEngagementUseTheRestLengthAtOnce) {
  const model::Hand& h = hand();
  GraspExecutor ex(h, Config());
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  s.Push("thumb");
  RunUntil(
      &ex, s, &t, 50, [&] { return ex.first_contact_finger() >= 0; }, &cmd);
  ASSERT_EQ(ex.first_contact_finger(), 0);
  for (int i = 0; i < ex.springs().num_thumb_springs(); ++i) {
    EXPECT_EQ(ex.springs().thumb_rest_length_m(i), ex.springs().thumb_spring(i).length_m);
  }
}

// Once every participating finger is in contact the adaptive controller holds the fingertip
// centroid x̄ where it was: the torque is −∂/∂θ of V_springs + ½ K_c ‖x̄(θ) − x̄_c‖² (finite
// differences of an independent energy), so moving all tips together is resisted with K_c and
// the squeeze between them is left to the springs.
TEST_P(ExecutorTest, CagedGraspHoldsTheFingertipCentroid) {
  const model::Hand& h = hand();
  ExecutorConfig config = Config();
  config.hold_grasp_shape = false;  // CagedGraspHoldsItsShapeWhereNothingElseDoes
  GraspExecutor ex(h, config);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  for (int f = 0; f < h.num_fingers(); ++f) {
    s.Push(h.fingers()[f].name);
    RunUntil(
        &ex, s, &t, 20, [&] { return ex.contact_detector().in_contact(f); }, &cmd);
    ASSERT_TRUE(ex.contact_detector().in_contact(f)) << h.fingers()[f].name;
    if (f + 1 < h.num_fingers()) {
      EXPECT_FALSE(ex.caged()) << "caged before every finger touched";
    }
  }
  RunCycles(&ex, s, &t, 1, &cmd);
  ASSERT_TRUE(ex.caged());
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : testing::Tips(h, s.q)) c0 += x;
  c0 /= static_cast<double>(h.num_fingers());
  EXPECT_NEAR((ex.centroid_hold_H() - c0).norm(), 0.0, 1e-12);

  const std::vector<SpringConfig> thumb = ThumbSprings(ex), coll = CollisionSprings(ex);
  const double K_c = config.impedance.stiffness_N_per_m;
  auto energy = [&](const HandVector& qq) {
    const std::vector<Eigen::Vector3d> x = testing::Tips(h, qq);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& xi : x) c += xi;
    c /= static_cast<double>(x.size());
    return testing::SpringEnergy(h, thumb, coll, qq) + 0.5 * K_c * (c - c0).squaredNorm() +
           testing::PostureEnergy(h, ex, config.joint_gains.null_space_stiffness_N_m_per_rad, qq);
  };
  std::mt19937 rng(41);
  double largest_hold = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    s.q = testing::RandomQ(h, rng, 0.1);
    RunCycles(&ex, s, &t, 1, &cmd);
    const HandVector grad = FdGradient(energy, s.q);
    const HandVector spring_only = -FdGradient(
        [&](const HandVector& qq) {
          return testing::SpringEnergy(h, thumb, coll, qq) +
                 testing::PostureEnergy(h, ex, config.joint_gains.null_space_stiffness_N_m_per_rad,
                                        qq);
        },
        s.q);
    largest_hold = std::max(largest_hold, (-grad - spring_only).cwiseAbs().maxCoeff());
    for (int k = 0; k < h.num_coordinates(); ++k) {
      EXPECT_NEAR(ex.tau_before_feedback()[k], -grad[k], 1e-6 * (1.0 + grad.cwiseAbs().maxCoeff()))
          << "trial " << trial << " coordinate " << k;
    }
  }
  EXPECT_GT(largest_hold, 1e-3) << "the configurations did not move the centroid";
  // The baseline has no centroid hold (it keeps its approach law).
  GraspExecutor base(h, testing::MakeConfig(GetParam(), Strategy::kNonAdaptive));
  EXPECT_FALSE(base.caged());
}

// The shape hold of a caged grasp (ExecutorConfig::hold_grasp_shape). The springs set the
// thumb–finger distances, the planned heights each fingertip's vertical position and the
// centroid hold the translation; the hold acts on what is left and on nothing else.
// Oracles: the projector's algebra (symmetric, idempotent, its rank the count of the free
// coordinates, zero on every direction the rest of the law defines, computed here from the
// model's kinematics), the analytic rigid turn of the fingertips about the vertical through
// their centroid (it changes no distance, height or centroid, so it is held in full, with
// the energy ½ K_c φ² Σ ‖û × r_i‖²), and the torque difference to an executor without the hold
// on identical inputs. Before the hold that turn had no stiffness at all: the triangle of a
// grasped ball turned in the lift until a finger lost it (tests/sim/household_hold_test.cc).
TEST_P(ExecutorTest, CagedGraspHoldsItsShapeWhereNothingElseDoes) {
  const model::Hand& h = hand();
  ExecutorConfig on = Config();
  ExecutorConfig off = on;
  off.hold_grasp_shape = false;
  GraspExecutor ex_on(h, on), ex_off(h, off);
  Script s(h, kind());
  s.g_H = Eigen::Vector3d(0.5, -1.0, -9.7);  // the hand tilted: û is no axis of H
  const Eigen::Vector3d up = -s.g_H.normalized();
  double t = 0.0;
  HandVector cmd_on, cmd_off;
  auto step = [&] {
    (void)ex_on.Update(s.At(t), &cmd_on);
    (void)ex_off.Update(s.At(t), &cmd_off);
    t += kDt_s;
  };
  for (const model::Finger& f : h.fingers()) s.Push(f.name);
  for (int i = 0; i < 40 && !ex_on.caged(); ++i) step();
  ASSERT_TRUE(ex_on.caged());
  ASSERT_TRUE(ex_off.caged());
  EXPECT_EQ(ex_off.shape_free_dims(), 0);

  const int n = static_cast<int>(on.fingers.size());
  const std::vector<Eigen::Vector3d> x_c = testing::Tips(h, s.q);
  const GraspExecutor::ShapeVector& X_c = ex_on.shape_hold_H();
  const GraspExecutor::ShapeMatrix& P = ex_on.shape_projector();
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR((X_c.segment<3>(3 * k) - x_c[on.fingers[k].finger]).norm(), 0.0, 1e-12);
  }
  EXPECT_LT((P - P.transpose()).norm(), 1e-12);
  EXPECT_LT((P * P - P).norm(), 1e-9);
  EXPECT_LT(P.bottomRows(15 - 3 * n).norm() + P.rightCols(15 - 3 * n).norm(), 1e-15);
  // Directions defined elsewhere: n − 1 thumb springs, the active collision springs, the
  // translations across û (the vertical one is the sum of the heights) and n heights.
  std::vector<GraspExecutor::ShapeVector> defined;
  int collision_active = 0;
  const auto pair = [&](int a, int b) {
    GraspExecutor::ShapeVector v = GraspExecutor::ShapeVector::Zero();
    const Eigen::Vector3d u = (x_c[on.fingers[a].finger] - x_c[on.fingers[b].finger]).normalized();
    v.segment<3>(3 * a) = u;
    v.segment<3>(3 * b) = -u;
    defined.push_back(v);
  };
  for (int k = 1; k < n; ++k) pair(0, k);
  for (const SpringConfig& c : on.collision_springs) {
    const double l = (x_c[c.finger_a] - x_c[c.finger_b]).norm();
    if (l > c.length_m) continue;
    ++collision_active;
    int a = 0, b = 0;
    for (int k = 0; k < n; ++k) {
      if (on.fingers[k].finger == c.finger_a) a = k;
      if (on.fingers[k].finger == c.finger_b) b = k;
    }
    pair(a, b);
  }
  for (int axis = 0; axis < 3; ++axis) {
    GraspExecutor::ShapeVector v = GraspExecutor::ShapeVector::Zero();
    for (int k = 0; k < n; ++k) v[3 * k + axis] = 1.0;
    defined.push_back(v);
  }
  for (int k = 0; k < n; ++k) {
    GraspExecutor::ShapeVector v = GraspExecutor::ShapeVector::Zero();
    v.segment<3>(3 * k) = up;
    defined.push_back(v);
  }
  for (const GraspExecutor::ShapeVector& v : defined) EXPECT_LT((P * v).norm(), 1e-9);
  const int expected_free = 3 * n - (n - 1) - collision_active - 2 - n;
  EXPECT_EQ(ex_on.shape_free_dims(), expected_free);
  EXPECT_NEAR(P.trace(), expected_free, 1e-9);
  EXPECT_GE(expected_free, 1);

  // The rigid turn about û through the centroid: w_i = û × (x_i − x̄), held in full.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) c += x_c[on.fingers[k].finger] / n;
  GraspExecutor::ShapeVector w = GraspExecutor::ShapeVector::Zero();
  double sum_r2 = 0.0;
  for (int k = 0; k < n; ++k) {
    w.segment<3>(3 * k) = up.cross(x_c[on.fingers[k].finger] - c);
    sum_r2 += up.cross(x_c[on.fingers[k].finger] - c).squaredNorm();
  }
  EXPECT_GT(sum_r2, 1e-4);
  EXPECT_LT((P * w - w).norm(), 1e-9 * w.norm());
  EXPECT_NEAR(w.dot(P * w), sum_r2, 1e-12);

  // The torque: on minus off = Σ J_iᵀ [P K_c (X_c − X)]_i at rest (q̇ = 0), at configurations
  // away from the caging one.
  const double K_c = on.impedance.stiffness_N_per_m;
  std::mt19937 rng(47);
  model::HandKinematics kin(h);
  double largest = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    s.q = testing::RandomQ(h, rng, 0.1);
    step();
    kin.Update(s.q);
    GraspExecutor::ShapeVector e = GraspExecutor::ShapeVector::Zero();
    for (int k = 0; k < n; ++k) {
      e.segment<3>(3 * k) = K_c * (X_c.segment<3>(3 * k) - kin.p_HS(on.fingers[k].finger));
    }
    const GraspExecutor::ShapeVector F = P * e;
    HandVector expected = HandVector::Zero(h.num_coordinates());
    for (int k = 0; k < n; ++k) {
      const model::Finger& f = h.fingers()[on.fingers[k].finger];
      expected.segment(f.first_coordinate, f.num_coordinates) =
          kin.J_S(on.fingers[k].finger).transpose() * F.segment<3>(3 * k);
    }
    const HandVector diff = ex_on.tau_before_feedback() - ex_off.tau_before_feedback();
    largest = std::max(largest, expected.norm());
    EXPECT_LT((diff - expected).norm(), 1e-9 * (1.0 + expected.norm())) << "trial " << trial;
  }
  EXPECT_GT(largest, 1e-3) << "the configurations did not move the held coordinates";
  // The baseline has no shape hold.
  GraspExecutor base(h, testing::MakeConfig(GetParam(), Strategy::kNonAdaptive));
  EXPECT_EQ(base.shape_free_dims(), 0);
}

// Issue 16, item 3: at caging the first finger in contact gets a height target. Set to its
// planned height at once, it was a step of K_c Δz (≈ 8–9 N in the glue-stick trials); the
// target starts at its own height, so the command is continuous across the caging cycle when
// nothing moves (the centroid hold starts at zero error too), changes by at most K_c v Δt per
// cycle, and reaches the planned-height term after Δz / v.
TEST_P(ExecutorTest, CagingAppliesNoForceStepToTheFirstFinger) {
  const model::Hand& h = hand();
  ExecutorConfig config = Config();
  for (SpringConfig& sc : config.thumb_springs) sc.engage_speed_m_per_s = 0.0;  // no drift
  GraspExecutor ex(h, config);
  Script s(h, kind());
  s.g_H = Eigen::Vector3d(0.0, 0.0, -9.81);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double t = 0.0;
  HandVector cmd;
  RunCycles(&ex, s, &t, 50, &cmd);
  s.Push("index");
  RunUntil(
      &ex, s, &t, 30, [&] { return ex.first_contact_finger() >= 0; }, &cmd);
  const int first = *h.FindFinger("index");
  ASSERT_EQ(ex.first_contact_finger(), first);
  // A configuration far from the plan's heights, held still.
  std::mt19937 rng(5);
  model::HandKinematics kin(h);
  double dz = 0.0;
  for (int tries = 0; tries < 100 && std::abs(dz) < 0.01; ++tries) {
    s.q = testing::RandomQ(h, rng, 0.1);
    kin.Update(s.q);
    dz = up.dot(ex.x_planned_H(first) - kin.p_HS(first));
  }
  ASSERT_GE(std::abs(dz), 0.01);
  RunCycles(&ex, s, &t, 5, &cmd);
  // Every other finger touches; the cycle before caging and the caging cycle.
  for (const model::Finger& f : h.fingers()) {
    if (h.FindFinger(f.name) != first) s.Push(f.name);
  }
  HandVector before = ex.tau_before_feedback();
  for (int i = 0; i < 30 && !ex.caged(); ++i) {
    before = ex.tau_before_feedback();
    RunCycles(&ex, s, &t, 1, &cmd);
  }
  ASSERT_TRUE(ex.caged());
  const model::Finger& ff = h.fingers()[first];
  const double step =
      (ex.tau_before_feedback() - before).segment(ff.first_coordinate, ff.num_coordinates).norm();
  // What a planned-height target would have added in that cycle.
  const Eigen::Vector3d F_planned =
      config.impedance.stiffness_N_per_m * up.dot(ex.x_planned_H(first) - kin.p_HS(first)) * up;
  double planned_step_sq = 0.0;
  for (int c = 0; c < ff.num_coordinates; ++c) {
    const double tau_c = kin.J_S(first).col(c).dot(F_planned);
    planned_step_sq += tau_c * tau_c;
  }
  const double planned_step = std::sqrt(planned_step_sq);
  EXPECT_GT(planned_step, 0.05) << "the test configuration is too close to the plan";
  EXPECT_LT(step, 1e-9) << "force step on the first finger at caging (a planned-height target "
                        << "would give " << planned_step << " N m)";
  // The ramp: per cycle at most K_c v Δt at the tip; after Δz / v (and the path's end) the
  // planned-height term in full (the planned path's end: no overshoot in the adaptive law).
  const HandVector at_cage = ex.tau_before_feedback();
  double J_norm = 0.0;
  for (int c = 0; c < ff.num_coordinates; ++c) J_norm += kin.J_S(first).col(c).squaredNorm();
  J_norm = std::sqrt(J_norm);
  const double per_cycle =
      config.impedance.stiffness_N_per_m * config.first_finger_height_speed_m_per_s * kDt_s;
  HandVector last = at_cage;
  const int cycles =
      static_cast<int>((0.7 + std::abs(dz) / config.first_finger_height_speed_m_per_s) / kDt_s);
  for (int i = 0; i < cycles; ++i) {
    RunCycles(&ex, s, &t, 1, &cmd);
    const double change =
        (ex.tau_before_feedback() - last).segment(ff.first_coordinate, ff.num_coordinates).norm();
    ASSERT_LE(change, per_cycle * J_norm * (1.0 + 1e-9) + 1e-12) << "cycle " << i;
    last = ex.tau_before_feedback();
  }
  const Eigen::Vector3d F_end =
      config.impedance.stiffness_N_per_m * up.dot(ex.x_planned_H(first) - kin.p_HS(first)) * up;
  for (int c = 0; c < ff.num_coordinates; ++c) {
    const int k = ff.first_coordinate + c;
    EXPECT_NEAR(ex.tau_before_feedback()[k] - at_cage[k], kin.J_S(first).col(c).dot(F_end), 1e-9)
        << "coordinate " << k;
  }
}

// Issue 16, item 4: a finger that touched and slid off no longer counts: no caging and no
// completion on the latched flags; it counts again when it touches again.
TEST_P(ExecutorTest, AFingerThatSlidOffDoesNotCageOrCompleteTheGrasp) {
  const model::Hand& h = hand();
  const ExecutorConfig config = Config();
  GraspExecutor ex(h, config);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd;
  RunCycles(&ex, s, &t, 20, &cmd);
  // The thumb touches, then loses the object.
  s.Push("thumb");
  const int thumb = *h.FindFinger("thumb");
  RunUntil(
      &ex, s, &t, 30, [&] { return ex.contact_detector().touching(thumb); }, &cmd);
  ASSERT_TRUE(ex.contact_detector().touching(thumb));
  s.tau_ext.setZero();
  RunUntil(
      &ex, s, &t, 200, [&] { return !ex.contact_detector().touching(thumb); }, &cmd);
  ASSERT_FALSE(ex.contact_detector().touching(thumb));
  ASSERT_TRUE(ex.contact_detector().in_contact(thumb));
  // Every other finger touches and rests: neither caged nor complete.
  for (const model::Finger& f : h.fingers()) {
    if (f.name != "thumb") s.Push(f.name);
  }
  RunCycles(&ex, s, &t, 1000, &cmd);
  EXPECT_FALSE(ex.caged());
  EXPECT_EQ(ex.hand_phase(), HandPhase::kAdaptive);
  // The thumb touches again: caged, then complete after the hold time.
  s.Push("thumb");
  RunUntil(
      &ex, s, &t, 1000, [&] { return ex.hand_phase() == HandPhase::kGraspComplete; }, &cmd);
  EXPECT_TRUE(ex.caged());
  EXPECT_EQ(ex.hand_phase(), HandPhase::kGraspComplete);
  // The baseline too completes only on the current contacts.
  GraspExecutor base(h, Config(Strategy::kNonAdaptive));
  Script b(h, kind());
  double tb = 0.0;
  b.Push("thumb");
  RunUntil(
      &base, b, &tb, 30, [&] { return base.contact_detector().touching(thumb); }, &cmd);
  b.tau_ext.setZero();
  RunCycles(&base, b, &tb, 100, &cmd);
  for (const model::Finger& f : h.fingers()) {
    if (f.name != "thumb") b.Push(f.name);
  }
  RunCycles(&base, b, &tb, 1000, &cmd);
  EXPECT_EQ(base.hand_phase(), HandPhase::kApproach);
}

// Issue 16, item 5: the drive-friction feed-forward adds exactly b q̇ + τ_c tanh(q̇/ω_c) per
// coordinate to the motor command, after eq. 11 (not scaled by k_τ), in every phase.
TEST_P(ExecutorTest, DriveFrictionFeedForwardIsAddedToTheMotorCommand) {
  const model::Hand& h = hand();
  const int n = h.num_coordinates();
  ExecutorConfig plain = Config();
  ExecutorConfig comp = plain;
  std::mt19937 rng(9);
  comp.drive_friction.viscous_N_m_s_per_rad = testing::RandomVector(n, rng, 0.01).cwiseAbs();
  comp.drive_friction.coulomb_N_m = testing::RandomVector(n, rng, 0.03).cwiseAbs();
  comp.drive_friction.coulomb_velocity_rad_per_s = 0.2;
  GraspExecutor a(h, plain), b(h, comp);
  Script s(h, kind());
  double t = 0.0;
  HandVector cmd_a, cmd_b;
  for (int i = 0; i < 200; ++i) {
    if (i == 100) s.Push("middle");  // into the adaptive phase
    s.qd = testing::RandomVector(n, rng, 0.5);
    (void)a.Update(s.At(t), &cmd_a);
    (void)b.Update(s.At(t), &cmd_b);
    t += kDt_s;
    for (int k = 0; k < n; ++k) {
      const double f = comp.drive_friction.viscous_N_m_s_per_rad[k] * s.qd[k] +
                       comp.drive_friction.coulomb_N_m[k] * std::tanh(s.qd[k] / 0.2);
      ASSERT_NEAR(b.tau_unclamped()[k] - a.tau_unclamped()[k], f, 1e-12)
          << "cycle " << i << " coordinate " << k;
    }
  }
  EXPECT_EQ(b.hand_phase(), HandPhase::kAdaptive);
  // From the plan: the hand's joints' <dynamics> (none in the built-in URDFs: zero).
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(plain.drive_friction.coulomb_N_m[k], h.coordinate_joint(k).friction);
    EXPECT_EQ(plain.drive_friction.viscous_N_m_s_per_rad[k], h.coordinate_joint(k).damping);
  }
  ExecutorConfig bad = comp;
  bad.drive_friction.coulomb_N_m[0] = -0.01;
  EXPECT_THROW(GraspExecutor(h, bad), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::executor
