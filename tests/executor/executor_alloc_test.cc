// Proves that GraspExecutor::Update allocates nothing after one warm-up call: the heap of the
// whole process is counted (tests/malloc_counter.h: malloc, calloc and realloc, which operator
// new, Eigen and the C++ library all use), then both built-in hands and both strategies are
// driven through every phase (approach, contact, adaptive, completion, lift), a latched fault
// and a Reset. Under AddressSanitizer, which owns malloc, the counting tests skip.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_support.h"
#include "tests/malloc_counter.h"

namespace {

// Counts the heap allocations of the process made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() : start_(vsg::testing::MallocCalls()) {}
  long count() const { return vsg::testing::MallocCalls() - start_; }

 private:
  long start_;
};

}  // namespace

namespace vsg::executor {
namespace {

TEST(AllocationCounterTest, CountsAllocations) {
  if (!VSG_COUNT_MALLOC) GTEST_SKIP() << "heap counting is off under AddressSanitizer";
  // The counter is not vacuous: a vector growing inside the window and a dynamic-size Eigen
  // vector (Eigen allocates with malloc, not operator new) are both seen.
  long seen = 0;
  {
    AllocationCounter counter;
    std::vector<int>* v = new std::vector<int>(100, 1);
    v->push_back(2);
    delete v;
    seen = counter.count();
  }
  EXPECT_GE(seen, 2);
  {
    AllocationCounter counter;
    Eigen::VectorXd x = Eigen::VectorXd::Ones(16);
    EXPECT_GE(counter.count(), 1);
    EXPECT_EQ(x.sum(), 16.0);
  }
}

struct Case {
  const char* hand;
  Strategy strategy;
};

class NoAllocationTest : public ::testing::TestWithParam<Case> {};

INSTANTIATE_TEST_SUITE_P(HandsAndStrategies, NoAllocationTest,
                         ::testing::Values(Case{testing::kDlr, Strategy::kAdaptive},
                                           Case{testing::kDlr, Strategy::kNonAdaptive},
                                           Case{testing::kAllegro, Strategy::kAdaptive},
                                           Case{testing::kAllegro, Strategy::kNonAdaptive}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = std::string(info.param.hand) + "_" +
                                              std::string(ToString(info.param.strategy));
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

TEST_P(NoAllocationTest, UpdateAllocatesNothingAfterWarmUp) {
  if (!VSG_COUNT_MALLOC) GTEST_SKIP() << "heap counting is off under AddressSanitizer";
  const Case c = GetParam();
  const model::Hand& h = testing::BuiltinHand(c.hand);
  const TorqueSensing kind = testing::KindOf(c.hand);
  ExecutorConfig config = testing::MakeConfig(c.hand, c.strategy);
  config.thumb_springs[0].damping_ratio = 0.8;
  for (SpringConfig& s : config.collision_springs) s.length_m = 0.2;  // all collision springs on
  config.completion.hold_time_s = 0.05;
  if (kind == TorqueSensing::kJointTorqueSensor) config.k_tau.setConstant(2.0);
  GraspExecutor ex(h, config);

  // Every state is prepared before counting starts.
  const int cycles = 1500;
  std::vector<HandState> states;
  std::mt19937 rng(5);
  const HandVector q0 = testing::MidRange(h);
  HandVector tau_ext = HandVector::Zero(h.num_coordinates());
  for (int i = 0; i < cycles; ++i) {
    HandState s = MakeHandState(h.num_coordinates(), kind);
    s.t_s = i * 1e-3;
    s.q = q0 + (i < 600 ? testing::RandomVector(h.num_coordinates(), rng, 0.01)
                        : HandVector::Zero(h.num_coordinates()));
    s.qd = i < 600 ? testing::RandomVector(h.num_coordinates(), rng, 0.05)
                   : HandVector::Zero(h.num_coordinates());
    if (i >= 300 && (i - 300) % 40 == 0 && (i - 300) / 40 < h.num_fingers()) {
      tau_ext[h.fingers()[(i - 300) / 40].first_coordinate + 1] = 0.06;
    }
    s.g_H = Eigen::Vector3d(0.0, 0.0, -9.81);
    s.tau_measured = kind == TorqueSensing::kJointTorqueSensor
                         ? testing::StaticSensorTorque(h, s.q, s.g_H, tau_ext)
                         : tau_ext;
    s.valid = true;
    states.push_back(s);
  }
  HandState bad = states.back();
  bad.t_s += 1.0;
  bad.q[0] = std::numeric_limits<double>::quiet_NaN();
  HandState after = states.back();
  after.t_s += 2.0;

  HandVector cmd;
  (void)ex.Update(states[0], &cmd);  // warm-up
  bool lifted = false;
  bool saw_adaptive = false, saw_complete = false, saw_shape_hold = false;
  int null_space_held = 0;  // fingers holding their null-space posture (both strategies)
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int i = 1; i < cycles; ++i) {
      const ExecutorStatus st = ex.Update(states[i], &cmd);
      if (IsFault(st)) break;
      saw_adaptive = saw_adaptive || ex.hand_phase() == HandPhase::kAdaptive;
      saw_shape_hold = saw_shape_hold || ex.shape_free_dims() > 0;  // captured at caging
      int held = 0;
      for (int f = 0; f < h.num_fingers(); ++f) held += ex.null_space_held(f) ? 1 : 0;
      null_space_held = std::max(null_space_held, held);
      if (ex.hand_phase() == HandPhase::kGraspComplete) {
        saw_complete = true;
        lifted = ex.RequestLift();
      }
    }
    (void)ex.Update(bad, &cmd);
    (void)ex.Update(after, &cmd);
    ex.Reset();
    (void)ex.Update(states[0], &cmd);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(saw_adaptive, c.strategy == Strategy::kAdaptive);
  EXPECT_EQ(saw_shape_hold, c.strategy == Strategy::kAdaptive);
  // Every finger touched inside the counted cycles, so each took its null-space projector there
  // (HoldNullSpacePosture) and, on the Allegro's 4-joint fingers, applied it.
  EXPECT_EQ(null_space_held, h.num_fingers());
  EXPECT_TRUE(saw_complete);
  EXPECT_TRUE(lifted);
}

}  // namespace
}  // namespace vsg::executor
