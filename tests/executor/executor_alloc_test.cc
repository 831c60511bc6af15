// Proves that GraspExecutor::Update allocates nothing after one warm-up call: this binary
// replaces the global operator new/delete with versions that count calls while counting is
// switched on, then drives both built-in hands, both strategies, through every phase
// (approach, contact, adaptive, completion, lift), a latched fault and a Reset.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "test_support.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* CountedAlloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* CountedAlignedAlloc(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  const std::size_t a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded == 0 ? a : rounded)) return p;
  throw std::bad_alloc();
}

// Counts the allocations made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

}  // namespace

void* operator new(std::size_t size) { return CountedAlloc(size); }
void* operator new[](std::size_t size) { return CountedAlloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return CountedAlloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return CountedAlloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) { return CountedAlignedAlloc(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return CountedAlignedAlloc(size, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace vsg::executor {
namespace {

TEST(AllocationCounterTest, CountsAllocations) {
  // The counter is not vacuous: a vector growing inside the window is seen.
  long seen = 0;
  {
    AllocationCounter counter;
    std::vector<int>* v = new std::vector<int>(100, 1);
    v->push_back(2);
    delete v;
    seen = counter.count();
  }
  EXPECT_GE(seen, 2);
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
  const Case c = GetParam();
  const model::Hand& h = testing::BuiltinHand(c.hand);
  const TorqueKind kind = testing::KindOf(c.hand);
  ExecutorConfig config = testing::MakeConfig(c.hand, c.strategy);
  config.thumb_springs[0].damping_ratio = 0.8;
  for (SpringConfig& s : config.collision_springs) s.length_m = 0.2;  // all collision springs on
  config.completion.hold_time_s = 0.05;
  if (kind == TorqueKind::kJointTorqueSensor) config.k_tau.setConstant(2.0);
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
    s.tau_measured = kind == TorqueKind::kJointTorqueSensor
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
  bool saw_adaptive = false, saw_complete = false;
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int i = 1; i < cycles; ++i) {
      const ExecutorStatus st = ex.Update(states[i], &cmd);
      if (IsFault(st)) break;
      saw_adaptive = saw_adaptive || ex.hand_phase() == HandPhase::kAdaptive;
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
  EXPECT_TRUE(saw_complete);
  EXPECT_TRUE(lifted);
}

}  // namespace
}  // namespace vsg::executor
