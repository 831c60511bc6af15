// The HandInterface conformance suite (STYLE.md): one typed test suite, the contract of
// executor/hand_interface.h checked on every back end the executor drives —
//   - SimHand over a Simbody plant of the Allegro model (sim/sim_hand.h),
//   - the CAN driver (CanHandDriver over the Allegro V4 protocol) against the emulated hand
//     on the in-process bus (tests/hardware/hand_rig.h),
//   - the CAN driver against the Simbody-backed emulator (cli/sim_emulator.h: the Allegro V4
//     protocol on the in-process bus, the hand a sim::Plant holding the glue stick's scene),
//   - the scripted test double of the executor tests (tests/executor/test_support.h).
// Each back end is reached through a small adapter that says how a cycle advances and where
// the torque that reached the actuators can be seen; the assertions are the same for all.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "cli/sim_emulator.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/hand_interface.h"
#include "hardware/in_process_bus.h"
#include "sim/plant.h"
#include "sim/sim_hand.h"
#include "tests/executor/test_support.h"
#include "tests/hardware/hand_rig.h"
#include "tests/malloc_counter.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::hardware {
namespace {

using executor::HandInterface;
using executor::HandIoStatus;
using executor::HandState;
using model::HandVector;

// SimHand: the plant advances one control period per cycle; the applied torque is the one the
// plant integrated with.
class SimHandAdapter {
 public:
  SimHandAdapter()
      : plant_(testing::AllegroHand(), sim::testing::MakeTestCylinder(0.025, 0.1, 0.3, 0.5),
               sim::PlantConfig{},
               [] {
                 sim::PlantInitialState init;
                 init.X_WH.translation() = Eigen::Vector3d(0, 0, 2);  // far above the object
                 init.X_WO.translation() = Eigen::Vector3d(0, 0, 0.05);
                 return init;
               }()),
        hand_(plant_, model::TorqueSensing::kExternalEstimate) {}
  static constexpr const char* kName = "SimHand";
  bool Start(std::string*) { return true; }
  HandInterface& hand() { return hand_; }
  bool EndCycle() { return hand_.Advance() == sim::StepStatus::kOk; }
  // The torque of the last accepted Write as the plant applied it (after EndCycle).
  HandVector Applied() const { return plant_.sample().tau_applied; }
  bool AppliedAfterEndCycle() const { return true; }
  double quantum_N_m() const { return 1e-12; }
  long not_counted_allocations() const { return 0; }

 private:
  sim::Plant plant_;
  sim::SimHand hand_;
};

// The CAN driver against the emulated Allegro: the driver's Read waits for the emulator's
// position frames (the rig's manual clock advances while it waits).
class DriverAdapter {
 public:
  DriverAdapter() : rig_([] {
      testing::RigOptions o = testing::DefaultRigOptions();
      o.record_wire = false;  // the wire recorder allocates; the driver must not
      return o;
    }()) {}
  static constexpr const char* kName = "CanHandDriver+emulator";
  bool Start(std::string* why) {
    const bool ok = rig_.Start();
    *why = rig_.last_error();
    return ok;
  }
  HandInterface& hand() { return rig_.driver(); }
  bool EndCycle() { return true; }
  HandVector Applied() const { return rig_driver().tau_applied_N_m(); }
  bool AppliedAfterEndCycle() const { return false; }
  // One PWM count: 0.70 N·m / 1200 (allegro_codec.h); rounding is at most half of it.
  double quantum_N_m() const { return kAllegroFullScaleTorque_Nm / kAllegroPwmFullScale; }
  long not_counted_allocations() const { return 0; }

 private:
  const AllegroDriver& rig_driver() const { return const_cast<testing::HandRig&>(rig_).driver(); }
  testing::HandRig rig_;
};

// The driver's node for the Simbody-backed emulator: waiting for a frame steps the emulator and
// advances the manual clock. The heap allocations of the simulation inside a step are counted
// apart: they belong to the emulated hand on the far side of the bus, not to the back end under
// test (the driver), whose Read drives the stepping only because the rig is single-threaded.
class SimSteppingBus final : public CanBus {
 public:
  SimSteppingBus(CanBus* inner, ManualClock* clock, cli::SimEmulator* sim)
      : inner_(inner), clock_(clock), sim_(sim) {}
  BusStatus Send(const CanFrame& frame) noexcept override { return inner_->Send(frame); }
  BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept override {
    const int64_t end = clock_->now_ns() + timeout_ns;
    for (;;) {
      const long before = vsg::testing::MallocCalls();
      sim_->Step();
      emulator_allocations_ += vsg::testing::MallocCalls() - before;
      const BusStatus s = inner_->Receive(frame, 0);
      if (s != BusStatus::kTimeout) return s;
      const int64_t now = clock_->now_ns();
      if (now >= end) return BusStatus::kTimeout;
      clock_->Advance(std::min<int64_t>(250'000, end - now));
    }
  }
  BusHealth health() const noexcept override { return inner_->health(); }
  const char* interface_name() const noexcept override { return inner_->interface_name(); }
  BusStatus Restart() noexcept override { return inner_->Restart(); }
  long emulator_allocations() const { return emulator_allocations_; }

 private:
  CanBus* inner_;
  ManualClock* clock_;
  cli::SimEmulator* sim_;
  long emulator_allocations_ = 0;
};

// The CAN driver against the Simbody-backed emulator: the scene of the built-in Allegro plan
// (glue stick in front of the preshaped fingers), the driver's momentum observer modelling the
// plant's drives as cli/execute does.
class SimEmulatorAdapter {
 public:
  SimEmulatorAdapter()
      : hand_(datasets::LoadHand("allegro-v4")),
        object_(datasets::LoadObject("glue-stick")),
        plan_(datasets::LoadPlan("builtin:allegro-v4/glue-stick/2-finger-top").plan),
        host_(bus_.Open("can0")),
        hand_node_(bus_.Open("can0")) {
    sim_ = std::make_unique<cli::SimEmulator>(hand_node_.get(), hand_.hand, object_.object,
                                              cli::SimEmulatorConfigFromPlan(plan_, hand_.hand),
                                              &clock_);
    stepping_ = std::make_unique<SimSteppingBus>(host_.get(), &clock_, sim_.get());
    AllegroDriverConfig dc;
    dc.observer.rotor_inertia_kg_m2 = sim_->plant().config().actuator.rotor_inertia_kg_m2;
    dc.observer.viscous_friction_N_m_s_per_rad =
        sim_->plant().config().actuator.viscous_friction_N_m_s_per_rad;
    dc.g_H = plan_.arm.X_WH_grasp.linear().transpose() *
             Eigen::Vector3d(0, 0, -sim_->plant().config().gravity_m_per_s2);
    driver_ = std::make_unique<AllegroDriver>(stepping_.get(), hand_.hand, dc, &clock_);
  }
  static constexpr const char* kName = "CanHandDriver+SimEmulator";
  bool Start(std::string* why) {
    const LifecycleResult c = driver_->Configure();
    if (!c.ok) {
      *why = c.message;
      return false;
    }
    const LifecycleResult a = driver_->Activate();
    *why = a.message;
    return a.ok;
  }
  HandInterface& hand() { return *driver_; }
  bool EndCycle() { return !sim_->allegro_plant().diverged(); }
  HandVector Applied() const { return driver_->tau_applied_N_m(); }
  bool AppliedAfterEndCycle() const { return false; }
  double quantum_N_m() const { return kAllegroFullScaleTorque_Nm / kAllegroPwmFullScale; }
  long not_counted_allocations() const { return stepping_->emulator_allocations(); }

 private:
  const datasets::LoadedHand hand_;
  const datasets::LoadedObject object_;
  const model::GraspPlan plan_;
  ManualClock clock_{1'000'000'000};
  InProcessBus bus_{InProcessBusOptions{4096, 1, &clock_}};
  std::unique_ptr<CanBus> host_;
  std::unique_ptr<CanBus> hand_node_;
  std::unique_ptr<cli::SimEmulator> sim_;
  std::unique_ptr<SimSteppingBus> stepping_;
  std::unique_ptr<AllegroDriver> driver_;
};

// The scripted double: time advances 1 ms per sample, the pose is still.
class ScriptedAdapter {
 public:
  ScriptedAdapter()
      : hand_(testing::AllegroHand(), model::TorqueSensing::kExternalEstimate,
              [](int cycle, HandState* s) { s->t_s = 1e-3 * (cycle + 1); }) {}
  static constexpr const char* kName = "ScriptedHand";
  bool Start(std::string*) { return true; }
  HandInterface& hand() { return hand_; }
  bool EndCycle() { return true; }
  HandVector Applied() const { return hand_.last_command(); }
  bool AppliedAfterEndCycle() const { return false; }
  double quantum_N_m() const { return 1e-12; }
  long not_counted_allocations() const { return 0; }

 private:
  executor::testing::ScriptedHand hand_;
};

template <typename Adapter>
class HandConformanceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ASSERT_TRUE(adapter_.Start(&why)) << Adapter::kName << ": " << why;
    state_ = executor::MakeHandState(hand().num_coordinates(), hand().torque_kind());
  }
  HandInterface& hand() { return adapter_.hand(); }
  // Read → Write(tau) → end of cycle; returns Write's status.
  HandIoStatus Cycle(const HandVector& tau) {
    EXPECT_EQ(hand().Read(&state_), HandIoStatus::kOk) << Adapter::kName;
    const HandIoStatus w = hand().Write(tau);
    EXPECT_TRUE(adapter_.EndCycle()) << Adapter::kName;
    return w;
  }
  HandVector Zero() { return HandVector::Zero(hand().num_coordinates()); }

  Adapter adapter_;
  HandState state_;
};

using Backends =
    ::testing::Types<SimHandAdapter, DriverAdapter, SimEmulatorAdapter, ScriptedAdapter>;
class BackendNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    std::string s = T::kName;
    for (char& c : s) {
      if (c == '+') c = '_';
    }
    return s;
  }
};
TYPED_TEST_SUITE(HandConformanceTest, Backends, BackendNames);

// Every limit vector has num_coordinates entries; efforts are positive and finite; the
// position range is not empty.
TYPED_TEST(HandConformanceTest, LimitsHaveOneFiniteEntryPerCoordinate) {
  const int n = this->hand().num_coordinates();
  ASSERT_GT(n, 0);
  const executor::HandLimits& l = this->hand().limits();
  ASSERT_EQ(l.lower_rad.size(), n);
  ASSERT_EQ(l.upper_rad.size(), n);
  ASSERT_EQ(l.effort_N_m.size(), n);
  ASSERT_EQ(l.velocity_rad_per_s.size(), n);
  for (int k = 0; k < n; ++k) {
    EXPECT_TRUE(std::isfinite(l.effort_N_m[k]) && l.effort_N_m[k] > 0.0) << k;
    EXPECT_LT(l.lower_rad[k], l.upper_rad[k]) << k;
    EXPECT_GE(l.velocity_rad_per_s[k], 0.0) << k;
  }
  EXPECT_EQ(this->hand().fault(), executor::HandFault::kNone);
}

// kOk reads fill a valid, finite state of the right size and kind, with strictly increasing
// sample times.
TYPED_TEST(HandConformanceTest, ReadsAreValidFiniteAndStrictlyIncreasingInTime) {
  const int n = this->hand().num_coordinates();
  double last_t = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(this->hand().Read(&this->state_), HandIoStatus::kOk) << i;
    const HandState& s = this->state_;
    ASSERT_TRUE(s.valid);
    ASSERT_EQ(s.q.size(), n);
    ASSERT_EQ(s.qd.size(), n);
    ASSERT_EQ(s.tau_measured.size(), n);
    EXPECT_TRUE(s.q.allFinite() && s.qd.allFinite() && s.tau_measured.allFinite()) << i;
    EXPECT_TRUE(s.g_H.allFinite());
    EXPECT_EQ(s.tau_kind, this->hand().torque_kind());
    EXPECT_GT(s.t_s, last_t) << i;
    last_t = s.t_s;
    ASSERT_EQ(this->hand().Write(this->Zero()), HandIoStatus::kOk);
    ASSERT_TRUE(this->adapter_.EndCycle());
  }
  EXPECT_EQ(this->hand().fault(), executor::HandFault::kNone);
}

// A command of the wrong size or with a non-finite entry is refused and never reaches the
// actuators: what they apply afterwards is finite and within the limits.
TYPED_TEST(HandConformanceTest, BadCommandsAreRejected) {
  const int n = this->hand().num_coordinates();
  ASSERT_EQ(this->hand().Read(&this->state_), HandIoStatus::kOk);
  EXPECT_EQ(this->hand().Write(HandVector::Zero(n - 1)), HandIoStatus::kRejected);
  HandVector nan = this->Zero();
  nan[n / 2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(this->hand().Write(nan), HandIoStatus::kRejected);
  HandVector inf = this->Zero();
  inf[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(this->hand().Write(inf), HandIoStatus::kRejected);
  ASSERT_TRUE(this->adapter_.EndCycle());
  const HandVector applied = this->adapter_.Applied();
  if (applied.size() == n) {  // a back end that never applied anything may report nothing
    EXPECT_TRUE(applied.allFinite());
    EXPECT_TRUE((applied.array().abs() <= this->hand().limits().effort_N_m.array()).all());
  }
  EXPECT_NE(this->hand().fault(), executor::HandFault::kInternal);
}

// Every entry is clamped to limits().effort_N_m before it reaches the actuators; a command
// inside the limits arrives as commanded (up to the back end's encoding resolution).
TYPED_TEST(HandConformanceTest, CommandsAreClampedToTheEffortLimits) {
  const int n = this->hand().num_coordinates();
  const HandVector& effort = this->hand().limits().effort_N_m;
  const double q = this->adapter_.quantum_N_m();
  // Alternating signs, ten times every limit.
  HandVector big = this->Zero();
  for (int k = 0; k < n; ++k) big[k] = (k % 2 == 0 ? 10.0 : -10.0) * effort[k];
  ASSERT_EQ(this->Cycle(big), HandIoStatus::kOk);
  HandVector applied = this->adapter_.Applied();
  ASSERT_EQ(applied.size(), n);
  for (int k = 0; k < n; ++k) {
    EXPECT_LE(std::abs(applied[k]), effort[k] + 0.5 * q) << k;
    EXPECT_NEAR(applied[k], (k % 2 == 0 ? 1.0 : -1.0) * effort[k], 0.5 * q + 1e-12) << k;
  }
  // Inside the limits: 30 % of each, alternating.
  HandVector small = this->Zero();
  for (int k = 0; k < n; ++k) small[k] = (k % 2 == 0 ? -0.3 : 0.3) * effort[k];
  ASSERT_EQ(this->Cycle(small), HandIoStatus::kOk);
  applied = this->adapter_.Applied();
  for (int k = 0; k < n; ++k) EXPECT_NEAR(applied[k], small[k], 0.5 * q + 1e-12) << k;
  EXPECT_EQ(this->hand().fault(), executor::HandFault::kNone);
}

// Read and Write allocate nothing once warm (the real-time contract of HandInterface).
TYPED_TEST(HandConformanceTest, ReadAndWriteAllocateNothing) {
#if !VSG_COUNT_MALLOC
  GTEST_SKIP() << "heap counting is off under AddressSanitizer (it owns malloc)";
#endif
  const HandVector tau = this->Zero();
  for (int i = 0; i < 5; ++i) ASSERT_EQ(this->Cycle(tau), HandIoStatus::kOk);
  long in_cycle = 0;
  for (int i = 0; i < 50; ++i) {
    const long before = vsg::testing::MallocCalls();
    const long apart = this->adapter_.not_counted_allocations();
    const HandIoStatus r = this->hand().Read(&this->state_);
    const HandIoStatus w = this->hand().Write(tau);
    in_cycle +=
        vsg::testing::MallocCalls() - before - (this->adapter_.not_counted_allocations() - apart);
    ASSERT_EQ(r, HandIoStatus::kOk);
    ASSERT_EQ(w, HandIoStatus::kOk);
    ASSERT_TRUE(this->adapter_.EndCycle());  // the simulation step may allocate: not counted
  }
  EXPECT_EQ(in_cycle, 0) << TypeParam::kName;
}

}  // namespace
}  // namespace vsg::hardware
