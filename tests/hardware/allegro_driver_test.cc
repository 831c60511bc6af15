#include "hardware/allegro_driver.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "hardware/allegro_replay.h"
#include "tests/hardware/hand_rig.h"

// Allocation counting for the "no allocation in the cycle" test: the replaced global
// operator new/delete pair uses malloc/free, which GCC cannot see matches. Not under
// AddressSanitizer, which owns operator new itself.
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace
#if !defined(__SANITIZE_ADDRESS__)
#define VSG_COUNT_ALLOCATIONS 1
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace vsg::hardware {
namespace {

using testing::AllegroHand;
using testing::DefaultRigOptions;
using testing::HandRig;
using testing::RigOptions;
using testing::WireFrame;

const AllegroCodec kCodec(0);

// Every torque frame on the wire must decode, be within its joint's cap and carry no NaN.
void ExpectWireSafe(const std::vector<WireFrame>& wire, const AllegroPwmCaps& caps) {
  int torque = 0;
  for (const WireFrame& w : wire) {
    AllegroMessage m;
    if (kCodec.Decode(w.frame, &m) != CodecStatus::kOk) continue;
    if (const auto* t = std::get_if<AllegroSetTorque>(&m)) {
      ++torque;
      for (int j = 0; j < 4; ++j) {
        ASSERT_LE(std::abs(int{t->pwm[j]}), caps.counts[4 * t->finger + j])
            << "finger " << t->finger << " joint " << j << " at t = " << w.t_ns;
      }
    }
  }
  EXPECT_GT(torque, 0);
}

// Host → hand frames of the wire in order, as decoded messages.
std::vector<std::pair<int64_t, AllegroMessage>> HostFrames(const std::vector<WireFrame>& wire) {
  std::vector<std::pair<int64_t, AllegroMessage>> out;
  for (const WireFrame& w : wire) {
    AllegroMessage m;
    if (kCodec.Decode(w.frame, &m) != CodecStatus::kOk) continue;
    if (std::holds_alternative<AllegroServoOn>(m) || std::holds_alternative<AllegroServoOff>(m) ||
        std::holds_alternative<AllegroSetTorque>(m) ||
        std::holds_alternative<AllegroPeriodicRead>(m) ||
        (std::holds_alternative<AllegroRequest>(m))) {
      out.emplace_back(w.t_ns, m);
    }
  }
  return out;
}

bool IsZeroTorque(const AllegroMessage& m) {
  const auto* t = std::get_if<AllegroSetTorque>(&m);
  return t != nullptr && t->pwm == std::array<int16_t, 4>{0, 0, 0, 0};
}

TEST(AllegroDriverTest, RejectsBadConfigAndWrongHand) {
  InProcessBus bus;
  auto node = bus.Open("can0");
  AllegroDriverConfig c;
  c.joint_names[5] = "middle_jX";
  try {
    AllegroDriver d(node.get(), AllegroHand(), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint_names[5] = 'middle_jX': hand"), std::string::npos)
        << e.what();
  }
  AllegroDriverConfig w;
  w.watchdog_timeout_s = 0.001;
  EXPECT_THROW(AllegroDriver(node.get(), AllegroHand(), w), std::invalid_argument);
  const auto dlr = datasets::LoadHand("dlr-hit-ii");
  try {
    AllegroDriver d(node.get(), dlr.hand, AllegroDriverConfig{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("an Allegro has 16"), std::string::npos) << e.what();
  }
}

TEST(AllegroDriverTest, ConservativeLimitsIndependentOfInformationReply) {
  RigOptions o = DefaultRigOptions();
  HandRig rig(o);
  const executor::HandLimits before = rig.driver().limits();
  // Index roll: cap 375 × 0.7/1200 = 0.21875 N·m; thumb roll: 525 → 0.30625 N·m.
  EXPECT_NEAR(before.effort_N_m[rig.driver().coordinate_of(0)], 0.21875, 1e-12);
  EXPECT_NEAR(before.effort_N_m[rig.driver().coordinate_of(12)], 0.30625, 1e-12);
  EXPECT_NEAR(before.effort_N_m[rig.driver().coordinate_of(15)], 0.1575, 1e-12);
  // Lose every information and serial reply: Configure still succeeds, limits unchanged.
  FaultRule drop;
  drop.kind = FaultKind::kDrop;
  drop.match = CanFilter{0x200, 0x7DF, false};  // 0x200 and 0x220
  rig.bus().AddFault(drop);
  const LifecycleResult c = rig.driver().Configure();
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_NE(c.message.find("no information reply"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("no serial reply"), std::string::npos) << c.message;
  EXPECT_FALSE(rig.driver().has_information());
  EXPECT_EQ(rig.driver().limits().effort_N_m, before.effort_N_m);
}

TEST(AllegroDriverTest, LifecycleOnTheWire) {
  HandRig rig;
  ASSERT_TRUE(rig.driver().Configure().ok);
  EXPECT_TRUE(rig.driver().has_information());
  EXPECT_EQ(rig.driver().information().hardware_version, 0x0400);
  EXPECT_EQ(std::string(rig.driver().serial().text.data(), 8), "VSGEMU01");
  EXPECT_EQ(rig.driver().state(), DriverState::kInactive);
  {
    const auto host = HostFrames(rig.wire());
    ASSERT_GE(host.size(), 3u);
    EXPECT_TRUE(std::holds_alternative<AllegroServoOff>(host[0].second));
    EXPECT_EQ(std::get<AllegroRequest>(host[1].second).what, AllegroRequestKind::kInformation);
    EXPECT_EQ(std::get<AllegroRequest>(host[2].second).what, AllegroRequestKind::kSerial);
  }
  rig.wire().clear();
  const LifecycleResult a = rig.driver().Activate();
  ASSERT_TRUE(a.ok) << a.message;
  rig.emulator().Step();  // the hand takes the frames
  EXPECT_TRUE(rig.emulator().servo_on());
  EXPECT_EQ(rig.emulator().position_period_ms(), 3);
  {
    const auto host = HostFrames(rig.wire());
    ASSERT_EQ(host.size(), 6u);
    const auto& p = std::get<AllegroPeriodicRead>(host[0].second);
    EXPECT_EQ(p.position_ms, 3);
    EXPECT_EQ(p.temperature_ms, 100);
    for (int i = 1; i <= 4; ++i) EXPECT_TRUE(IsZeroTorque(host[i].second)) << i;
    EXPECT_TRUE(std::holds_alternative<AllegroServoOn>(host[5].second));
  }
  // Cycling: 333 cycles = 1 s of emulated time, every one complete, four torque frames each.
  rig.wire().clear();
  const int64_t t0 = rig.clock().now_ns();
  for (int i = 0; i < 333; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk) << i;
  EXPECT_NEAR((rig.clock().now_ns() - t0) * 1e-9, 0.999, 0.004);
  EXPECT_EQ(rig.driver().stats().deadline_cycles, 0u);
  EXPECT_GE(rig.driver().stats().complete_cycles, 333u);
  rig.emulator().Step();
  EXPECT_EQ(rig.emulator().stats().torque_frames, 4u * 333u + 4u);  // + activation's zeros
  ExpectWireSafe(rig.wire(), AllegroPwmCaps{});
  // Deactivate: zero torque, then servo off.
  rig.wire().clear();
  ASSERT_TRUE(rig.driver().Deactivate().ok);
  {
    const auto host = HostFrames(rig.wire());
    ASSERT_EQ(host.size(), 5u);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(IsZeroTorque(host[i].second));
    EXPECT_TRUE(std::holds_alternative<AllegroServoOff>(host[4].second));
  }
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
  EXPECT_EQ(rig.driver().Write(model::HandVector::Zero(16)), executor::HandIoStatus::kInactive);
  // Close always ends with servo off, and turns the stream off.
  rig.wire().clear();
  rig.driver().Close();
  const auto host = HostFrames(rig.wire());
  ASSERT_FALSE(host.empty());
  EXPECT_TRUE(std::holds_alternative<AllegroServoOff>(host.back().second));
  rig.emulator().Step();
  EXPECT_EQ(rig.emulator().position_period_ms(), 0);
  EXPECT_EQ(rig.emulator().stats().config_writes, 0u);
  EXPECT_EQ(rig.emulator().stats().torque_while_servo_off, 0u);
}

TEST(AllegroDriverTest, ActivateFailsWithoutPositionFramesNamingTheFinger) {
  HandRig rig;
  ASSERT_TRUE(rig.driver().Configure().ok);
  rig.emulator().SilenceFinger(2, true);
  const LifecycleResult a = rig.driver().Activate();
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.message.find("no position frames from ring within 0.5"), std::string::npos)
      << a.message;
  EXPECT_FALSE(rig.emulator().servo_on());
  EXPECT_EQ(rig.driver().state(), DriverState::kInactive);
}

TEST(AllegroDriverTest, HoldsTheActivationPoseAgainstGravity) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  const model::HandVector q0 = rig.driver().activation_q();
  for (int i = 0; i < 667; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  for (int b = 0; b < 16; ++b) {
    const int k = rig.driver().coordinate_of(b);
    EXPECT_NEAR(rig.plant().q(b), q0[k], 0.01) << "bus joint " << b;
  }
  // The estimate of the external torque stays small while nothing touches the hand.
  EXPECT_LT(rig.state().tau_measured.cwiseAbs().maxCoeff(), 0.01);
}

TEST(AllegroDriverTest, StateIsWhatThePlantDoes) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  // Drive index_j1 by a scripted external torque; positions and velocities must follow the
  // plant (quantised to one count, velocity within the filter's lag).
  rig.plant().set_external_torque(1, 0.03);
  double max_q_err = 0.0;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
    for (int b = 0; b < 16; ++b) {
      max_q_err = std::max(max_q_err, std::abs(rig.state().q[rig.driver().coordinate_of(b)] -
                                               rig.plant().q(b)));
    }
  }
  // Positions lag by at most the frames' age (< one period) at the finger's speed.
  EXPECT_LT(max_q_err, 0.01);
  EXPECT_EQ(rig.state().tau_kind, model::TorqueSensing::kExternalEstimate);
}

TEST(AllegroDriverTest, WatchdogStaleFingerZeroTorqueThenServoOffWithinOneCycle) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  for (int i = 0; i < 50; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  rig.wire().clear();
  rig.emulator().SilenceFinger(2, true);
  int64_t last_ring_ns = 0;
  executor::HandIoStatus s = executor::HandIoStatus::kOk;
  int cycles = 0;
  while (s != executor::HandIoStatus::kFault && cycles < 100) {
    s = rig.Cycle();
    ++cycles;
  }
  ASSERT_EQ(s, executor::HandIoStatus::kFault);
  EXPECT_EQ(rig.driver().fault(), executor::HandFault::kCommunication);
  EXPECT_NE(std::string(rig.driver().fault_reason()).find("finger 2 (ring): no position frame"),
            std::string::npos)
      << rig.driver().fault_reason();
  // The last ring frame before the silence: the cycle before we cleared the wire.
  last_ring_ns = rig.wire().front().t_ns - 3'000'000;
  int64_t zero_ns = -1, off_ns = -1;
  bool torque_after_off = false;
  for (const WireFrame& w : rig.wire()) {
    AllegroMessage m;
    if (kCodec.Decode(w.frame, &m) != CodecStatus::kOk) continue;
    if (std::holds_alternative<AllegroServoOff>(m) && off_ns < 0) off_ns = w.t_ns;
    if (IsZeroTorque(m) && zero_ns < 0 && w.t_ns > last_ring_ns + 10'000'000) zero_ns = w.t_ns;
    if (off_ns >= 0 && std::holds_alternative<AllegroSetTorque>(m) && !IsZeroTorque(m)) {
      torque_after_off = true;
    }
  }
  ASSERT_GE(zero_ns, 0);
  ASSERT_GE(off_ns, zero_ns);  // zero torque first, then servo off
  // Detected after the 10 ms watchdog and within one cycle (deadline 4.5 ms) after it.
  const double detect_ms = (off_ns - last_ring_ns) * 1e-6;
  EXPECT_GT(detect_ms, 10.0);
  EXPECT_LE(detect_ms, 10.0 + 3.0 + 4.5);
  EXPECT_FALSE(torque_after_off);
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
  EXPECT_EQ(rig.driver().Write(model::HandVector::Constant(16, 0.1)),
            executor::HandIoStatus::kFault);
  executor::HandState after = executor::MakeHandState(16, model::TorqueSensing::kExternalEstimate);
  EXPECT_EQ(rig.driver().Read(&after), executor::HandIoStatus::kFault);
  EXPECT_FALSE(after.valid);
}

TEST(AllegroDriverTest, NonFiniteAndOverLimitCommandsNeverReachTheBus) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  rig.wire().clear();
  model::HandVector tau = model::HandVector::Constant(16, 0.05);
  tau[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rig.driver().Write(tau), executor::HandIoStatus::kRejected);
  model::HandVector short_tau = model::HandVector::Zero(15);
  EXPECT_EQ(rig.driver().Write(short_tau), executor::HandIoStatus::kRejected);
  int zero_frames = 0;
  for (const WireFrame& w : rig.wire()) {
    AllegroMessage m;
    ASSERT_EQ(kCodec.Decode(w.frame, &m), CodecStatus::kOk);
    ASSERT_TRUE(IsZeroTorque(m));
    ++zero_frames;
  }
  EXPECT_EQ(zero_frames, 8);
  EXPECT_EQ(rig.driver().stats().commands_rejected, 2u);
  // Far over the limits, both signs: exactly the caps on the wire.
  rig.wire().clear();
  model::HandVector huge = model::HandVector::Constant(16, 1e9);
  for (int k = 0; k < 16; k += 2) huge[k] = -1e9;
  EXPECT_EQ(rig.driver().Write(huge), executor::HandIoStatus::kOk);
  const AllegroPwmCaps caps;
  ASSERT_EQ(rig.wire().size(), 4u);
  for (const WireFrame& w : rig.wire()) {
    AllegroMessage m;
    ASSERT_EQ(kCodec.Decode(w.frame, &m), CodecStatus::kOk);
    const auto& t = std::get<AllegroSetTorque>(m);
    for (int j = 0; j < 4; ++j) {
      const int b = 4 * t.finger + j;
      const int k = rig.driver().coordinate_of(b);
      EXPECT_EQ(std::abs(int{t.pwm[j]}), caps.counts[b]) << b;
      EXPECT_EQ(t.pwm[j] < 0, k % 2 == 0) << b;
    }
  }
  EXPECT_EQ(rig.driver().stats().commands_clamped, 1u);
}

TEST(AllegroDriverTest, StatusFaultStopsTheHand) {
  RigOptions o = DefaultRigOptions();
  o.driver.status_poll_period_s = 0.05;
  HandRig rig(o);
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  for (int i = 0; i < 20; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  rig.emulator().SetStatusBits(kAllegroStatusJointOverTemperature);
  executor::HandIoStatus s = executor::HandIoStatus::kOk;
  for (int i = 0; i < 40 && s == executor::HandIoStatus::kOk; ++i) s = rig.Cycle();
  EXPECT_EQ(s, executor::HandIoStatus::kFault);
  EXPECT_EQ(rig.driver().fault(), executor::HandFault::kOverTemperature);
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
}

TEST(AllegroDriverTest, OverTemperatureStopsTheHand) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  for (int i = 0; i < 10; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  rig.emulator().SetJointTemperature(1, 2, 85);
  executor::HandIoStatus s = executor::HandIoStatus::kOk;
  for (int i = 0; i < 60 && s == executor::HandIoStatus::kOk; ++i) s = rig.Cycle();
  EXPECT_EQ(s, executor::HandIoStatus::kFault);
  EXPECT_EQ(std::string(rig.driver().fault_reason()), "middle joint 2 at 85 C (limit 70 C)");
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
}

struct FaultCase {
  const char* name;
  FaultRule rule;
  bool expect_fault;
};

class AllegroDriverFaultTest : public ::testing::TestWithParam<FaultCase> {};

// Every injected fault is handled as specified, over 2 s of cycling: the hand keeps running
// (benign faults) or the driver stops it with zero torque and servo off; never a NaN in the
// state nor an over-cap value on the wire.
TEST_P(AllegroDriverFaultTest, HandledAsSpecified) {
  const FaultCase& fc = GetParam();
  RigOptions o = DefaultRigOptions();
  o.seed = 12345;
  HandRig rig(o);
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  rig.bus().AddFault(fc.rule);
  executor::HandIoStatus s = executor::HandIoStatus::kOk;
  int cycles = 0;
  for (; cycles < 667; ++cycles) {
    s = rig.Cycle();
    if (s == executor::HandIoStatus::kFault) break;
    if (s == executor::HandIoStatus::kOk) {
      ASSERT_TRUE(rig.state().q.allFinite());
      ASSERT_TRUE(rig.state().qd.allFinite());
      ASSERT_TRUE(rig.state().tau_measured.allFinite());
    }
  }
  ExpectWireSafe(rig.wire(), AllegroPwmCaps{});
  const AllegroDriverStats& st = rig.driver().stats();
  if (fc.expect_fault) {
    EXPECT_EQ(s, executor::HandIoStatus::kFault) << fc.name;
    EXPECT_EQ(rig.driver().fault(), executor::HandFault::kCommunication);
    rig.driver().Close();  // a bus-off controller is restarted to send servo off
    rig.emulator().Step();
    EXPECT_FALSE(rig.emulator().servo_on()) << fc.name;
  } else {
    EXPECT_EQ(cycles, 667) << fc.name << ": " << rig.driver().fault_reason();
    // The hand kept its pose.
    for (int b = 0; b < 16; ++b) {
      EXPECT_NEAR(rig.plant().q(b), rig.driver().activation_q()[rig.driver().coordinate_of(b)],
                  0.02)
          << fc.name << " bus joint " << b;
    }
  }
  switch (fc.rule.kind) {
    case FaultKind::kDrop: EXPECT_GT(st.deadline_cycles, 0u); break;
    case FaultKind::kCorrupt: EXPECT_GT(st.implausible_frames + st.bad_frames, 0u); break;
    case FaultKind::kWrongDlc: EXPECT_GT(st.bad_frames, 0u); break;
    case FaultKind::kUnknownFrame: EXPECT_GT(st.unknown_frames, 0u); break;
    case FaultKind::kErrorFrame: EXPECT_GT(st.error_frames, 0u); break;
    default: break;
  }
}

FaultRule Rule(FaultKind kind, double p, CanFilter match = CanFilter{0x080, 0x7F3, false}) {
  FaultRule r;
  r.kind = kind;
  r.probability = p;
  r.match = match;
  return r;
}

FaultRule WithDelay(FaultRule r, int64_t ns) {
  r.delay_ns = ns;
  return r;
}
FaultRule WithSkipCount(FaultRule r, int64_t skip, int64_t count) {
  r.skip = skip;
  r.count = count;
  return r;
}
FaultRule WithDlc(FaultRule r, uint8_t dlc) {
  r.dlc = dlc;
  return r;
}
FaultRule WithState(FaultRule r, CanErrorState s) {
  r.state = s;
  return r;
}

INSTANTIATE_TEST_SUITE_P(
    Faults, AllegroDriverFaultTest,
    ::testing::Values(
        FaultCase{"drop_2pct", Rule(FaultKind::kDrop, 0.02), false},
        FaultCase{"drop_ring_for_good", WithSkipCount(Rule(FaultKind::kDrop, 1.0,
                                                           CanFilter{0x088, 0x7FF, false}),
                                                      100, -1),
                  true},
        FaultCase{"delay_1ms_10pct", WithDelay(Rule(FaultKind::kDelay, 0.1), 1'000'000), false},
        FaultCase{"delay_20ms",
                  WithDelay(WithSkipCount(Rule(FaultKind::kDelay, 1.0,
                                               CanFilter{0x084, 0x7FF, false}),
                                          200, -1),
                            20'000'000),
                  true},
        FaultCase{"duplicate_all", Rule(FaultKind::kDuplicate, 1.0), false},
        FaultCase{"corrupt_5pct", Rule(FaultKind::kCorrupt, 0.05), false},
        FaultCase{"wrong_dlc_5pct", WithDlc(Rule(FaultKind::kWrongDlc, 0.05), 6), false},
        FaultCase{"reorder_10pct", Rule(FaultKind::kReorder, 0.1), false},
        FaultCase{"unknown_ids", Rule(FaultKind::kUnknownFrame, 0.2), false},
        FaultCase{"error_passive", WithSkipCount(WithState(Rule(FaultKind::kErrorFrame, 1.0),
                                                           CanErrorState::kPassive),
                                                 300, 1),
                  true},
        FaultCase{"error_warning_only", WithSkipCount(WithState(Rule(FaultKind::kErrorFrame, 1.0),
                                                                CanErrorState::kWarning),
                                                      300, 1),
                  false},
        FaultCase{"bus_off", WithSkipCount(Rule(FaultKind::kBusOff, 1.0), 300, 1), true}),
    [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(info.param.name); });

TEST(AllegroDriverTest, UnknownFramesAreCountedAndReportedAtABoundedRate) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  rig.bus().AddFault(Rule(FaultKind::kUnknownFrame, 1.0));  // after every position frame
  const size_t log_before = rig.log().size();
  for (int i = 0; i < 333; ++i) {
    ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
    if (i % 111 == 110) rig.driver().ReportDiagnostics();  // the loop's rate, three times
  }
  EXPECT_GE(rig.driver().stats().unknown_frames, 4u * 333u - 4u);
  const size_t lines = rig.log().size() - log_before;
  EXPECT_EQ(lines, 3u);
  EXPECT_NE(rig.log().back().find("unknown"), std::string::npos) << rig.log().back();
  EXPECT_NE(rig.log().back().find("(last 7F0#"), std::string::npos) << rig.log().back();
}

TEST(AllegroDriverTest, CycleAllocatesNothingAfterWarmUp) {
#ifndef VSG_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting is off under AddressSanitizer (it replaces operator new)";
#endif
  RigOptions o = DefaultRigOptions();
  o.record_wire = false;
  HandRig rig(o);
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  for (int i = 0; i < 10; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
  g_allocations = 0;
  g_count_allocations = true;
  for (int i = 0; i < 100; ++i) (void)rig.Cycle();
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(AllegroDriverTest, SigintEndsTheLoopWithServoOff) {
  HandRig rig;
  ASSERT_TRUE(rig.Start()) << rig.last_error();
  HoldController hold(AllegroHand());
  ShutdownSignals signals;
  std::thread raiser([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    kill(getpid(), SIGINT);
  });
  RtLoopConfig cfg;
  cfg.realtime = false;
  cfg.duration_s = 30.0;
  const RtLoopReport r = RunRtLoop(&rig.driver(), &hold, cfg, &signals.requested());
  raiser.join();
  EXPECT_EQ(signals.signal_number(), SIGINT);
  EXPECT_EQ(r.stop_reason, "stop requested (signal)");
  EXPECT_GE(r.cycles, 1u);  // how many depends on the machine (sanitizers are slow)
  EXPECT_EQ(r.missed_cycles, 0u);
  EXPECT_NEAR(r.period_mean_ms, 3.0, 0.01);
  EXPECT_EQ(rig.driver().state(), DriverState::kClosed);
  // The last frame the host sent is servo off.
  const auto host = HostFrames(rig.wire());
  ASSERT_FALSE(host.empty());
  EXPECT_TRUE(std::holds_alternative<AllegroServoOff>(host.back().second));
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
  EXPECT_NE(FormatRtLoopReport(r).find("stopped: stop requested"), std::string::npos);
}

TEST(AllegroDriverTest, RecordedSessionReplaysThroughTheCodec) {
  const std::string path = ::testing::TempDir() + "vsg_session_" + std::to_string(getpid()) + ".log";
  {
    HandRig rig;
    ASSERT_TRUE(rig.Start()) << rig.last_error();
    CanRecorder recorder(path, "can0");
    // Record from the wire tap (the driver's RecordingBus is used with real transports).
    rig.bus().SetTap([&](const CanFrame& f) {
      CanFrame c = f;
      c.timestamp_ns = rig.clock().now_ns() + 1'700'000'000'000'000'000;
      (void)recorder.Record(c);
    });
    for (int i = 0; i < 100; ++i) ASSERT_EQ(rig.Cycle(), executor::HandIoStatus::kOk);
    rig.driver().Close();
    recorder.Flush();
    rig.bus().SetTap(nullptr);
  }
  const auto records = ReadCandumpLog(path);
  const AllegroLogReport r = ReplayAllegroLog(records, kCodec, AllegroPwmCaps{}, nullptr);
  EXPECT_EQ(r.torque_over_cap, 0u);
  EXPECT_GE(r.position_frames, 400u);
  EXPECT_TRUE(r.last_command_servo_off);
  EXPECT_NEAR(r.position_period_mean_s[3], 0.003, 1e-5);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vsg::hardware
