// Robustness of the CAN driver and the supervised session (rt_supervisor.h) with the
// in-process bus's fault injection: an interface that goes down or vanishes, bus-off, a flood
// of unknown frames — each stops the hand (zero torque, servo off) with a message that names
// the interface, the frame and the rule; with a reconnect policy the session then opens the
// bus anew and re-runs the whole lifecycle (configure with the information request and its
// firmware version, activate, servo on). Faults that are not the bus's end the session.

#include "hardware/rt_supervisor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <system_error>
#include <variant>
#include <vector>

#include "hardware/allegro_driver.h"
#include "tests/hardware/hand_rig.h"

namespace vsg::hardware {
namespace {

using testing::AllegroHand;
using testing::DefaultRigOptions;
using testing::RigOptions;
using testing::SteppingBus;

// The emulated hand sits on its own interface name ("hand"), so taking the host's "can0"
// down leaves the hand streaming, as a real hand does when the host's adapter fails.
class ReconnectRig {
 public:
  explicit ReconnectRig(RigOptions o = DefaultRigOptions())
      : options_(std::move(o)),
        clock_(1'000'000'000),
        bus_(InProcessBusOptions{4096, options_.seed, &clock_}),
        hand_node_(bus_.Open("hand")),
        plant_(AllegroHand(), options_.plant),
        emulator_(hand_node_.get(), &plant_, options_.emulator, &clock_) {
    bus_.SetTap([this](const CanFrame& f) { wire_.push_back(f); });
  }

  // A ConnectFn: opens a host node on can0 (throws while the link is gone) and a driver.
  std::unique_ptr<HandLink> Connect(std::string* why) {
    ++attempts_;
    if (on_attempt_) on_attempt_(attempts_);
    auto link = std::make_unique<HandLink>();
    std::shared_ptr<CanBus> node = bus_.Open("can0");
    auto stepping = std::make_shared<SteppingBus>(node.get(), &clock_);
    stepping->set_emulator(&emulator_);
    link->buses = {node, stepping};
    link->driver = std::make_unique<AllegroDriver>(
        stepping.get(), AllegroHand(), options_.driver, &clock_,
        [this](const std::string& line) { log_.push_back(line); });
    (void)why;
    return link;
  }

  SupervisedReport Run(const ReconnectConfig& rc, int cycles_last_run, int total_runs) {
    stop_.store(false);
    controllers_.clear();
    RtLoopConfig lc;
    lc.realtime = false;
    lc.max_samples = 1 << 12;
    return RunSupervised(
        [this](std::string* why) { return Connect(why); },
        [this, cycles_last_run, total_runs](int run) -> CycleController* {
          controllers_.push_back(std::make_unique<Ctl>(this, run, run + 1 == total_runs
                                                                     ? cycles_last_run
                                                                     : 1 << 30));
          return controllers_.back().get();
        },
        lc, rc, &stop_, [this](const std::string& line) { log_.push_back(line); });
  }

  // Called at every cycle of every run (before the hold controller).
  std::function<void(int run, int cycle)> on_cycle_;
  std::function<void(int attempt)> on_attempt_;

  InProcessBus& bus() { return bus_; }
  AllegroEmulator& emulator() { return emulator_; }
  const std::vector<std::string>& log() const { return log_; }
  int attempts() const { return attempts_; }
  int Count(AllegroMessageId id) const {
    const AllegroCodec codec(0);
    int n = 0;
    for (const CanFrame& f : wire_) {
      if (!f.error && !f.rtr && f.id == codec.WireId(id)) ++n;
    }
    return n;
  }
  bool Logged(const std::string& text, int times = 1) const {
    int n = 0;
    for (const std::string& l : log_) n += l.find(text) != std::string::npos ? 1 : 0;
    return n >= times;
  }
  std::string LogText() const {
    std::string s;
    for (const std::string& l : log_) s += l + "\n";
    return s;
  }

 private:
  // Holds the pose; stops the session after `stop_after` cycles.
  class Ctl final : public CycleController {
   public:
    Ctl(ReconnectRig* rig, int run, int stop_after)
        : rig_(rig), run_(run), stop_after_(stop_after), hold_(AllegroHand()) {}
    bool Update(const executor::HandState& s, model::HandVector* tau) noexcept override {
      if (rig_->on_cycle_) rig_->on_cycle_(run_, cycle_);
      if (++cycle_ >= stop_after_) rig_->stop_.store(true);
      return hold_.Update(s, tau);
    }

   private:
    ReconnectRig* rig_;
    int run_;
    int stop_after_;
    int cycle_ = 0;
    HoldController hold_;
  };

  RigOptions options_;
  ManualClock clock_;
  InProcessBus bus_;
  std::unique_ptr<CanBus> hand_node_;
  ModelAllegroPlant plant_;
  AllegroEmulator emulator_;
  std::vector<CanFrame> wire_;
  std::vector<std::string> log_;
  std::vector<std::unique_ptr<Ctl>> controllers_;
  std::atomic<bool> stop_{false};
  int attempts_ = 0;
};

// The in-process bus's link states behave as SocketCAN does for a downed and a vanished
// interface, per interface name.
TEST(InProcessBusLinkTest, DownAndGoneAsTheKernelReportsThem) {
  InProcessBus bus;
  std::unique_ptr<CanBus> host = bus.Open("can0");
  std::unique_ptr<CanBus> hand = bus.Open("hand");
  CanFrame f;
  f.id = 0x080;
  f.dlc = 1;
  CanFrame got;
  bus.SetLink("can0", LinkState::kDown);
  EXPECT_EQ(host->Send(f), BusStatus::kNetworkDown);
  EXPECT_EQ(host->Receive(&got, 0), BusStatus::kNetworkDown);
  EXPECT_EQ(hand->Send(f), BusStatus::kOk);  // the hand's side is not affected...
  bus.SetLink("can0", LinkState::kUp);
  EXPECT_EQ(host->Receive(&got, 0), BusStatus::kTimeout);  // ...and its frame was lost
  ASSERT_EQ(hand->Send(f), BusStatus::kOk);
  EXPECT_EQ(host->Receive(&got, 0), BusStatus::kOk);
  bus.SetLink("can0", LinkState::kGone);
  EXPECT_EQ(host->Send(f), BusStatus::kNoDevice);
  EXPECT_THROW((void)bus.Open("can0"), std::system_error);
  bus.SetLink("can0", LinkState::kUp);
  EXPECT_EQ(host->Receive(&got, 0), BusStatus::kNoDevice);  // the old socket stays dead
  std::unique_ptr<CanBus> reopened = bus.Open("can0");
  ASSERT_EQ(hand->Send(f), BusStatus::kOk);
  EXPECT_EQ(reopened->Receive(&got, 0), BusStatus::kOk);
  EXPECT_EQ(bus.link("can0"), LinkState::kUp);
}

ReconnectConfig Policy(int max) {
  ReconnectConfig rc;
  rc.max_reconnects = max;
  rc.retry_period_s = 0.01;
  rc.reconnect_timeout_s = 5.0;
  return rc;
}

// ip link set can0 down mid-run, up again two attempts later: the first run stops naming the
// interface and the refusal; the session reconnects and the second run goes through the whole
// lifecycle again (servo off, information request, periodic read, servo on) and holds.
TEST(ReconnectTest, InterfaceDownStopsTheHandThenReconnectReRunsTheLifecycle) {
  ReconnectRig rig;
  rig.on_cycle_ = [&](int run, int cycle) {
    if (run == 0 && cycle == 100) rig.bus().SetLink("can0", LinkState::kDown);
  };
  rig.on_attempt_ = [&](int attempt) {
    if (attempt == 4) rig.bus().SetLink("can0", LinkState::kUp);
  };
  const SupervisedReport r = rig.Run(Policy(3), 50, 2);
  ASSERT_EQ(r.runs.size(), 2u) << rig.LogText();
  EXPECT_EQ(r.reconnects, 1);
  EXPECT_EQ(r.failed_attempts, 2);  // attempts 2 and 3 found can0 down
  EXPECT_EQ(r.runs[0].fault, executor::HandFault::kCommunication);
  EXPECT_NE(r.runs[0].stop_reason.find("can0: "), std::string::npos) << r.runs[0].stop_reason;
  EXPECT_NE(r.runs[0].stop_reason.find("network interface down"), std::string::npos)
      << r.runs[0].stop_reason;
  EXPECT_GE(r.runs[0].cycles, 100u);
  EXPECT_EQ(r.runs[1].cycles, 50u);
  EXPECT_EQ(r.stop_reason, "stop requested (signal)");
  // The failed attempts said why: servo off could not be sent on can0, which was down.
  EXPECT_TRUE(rig.Logged("can0: cannot send servo off: network interface down")) << rig.LogText();
  EXPECT_TRUE(rig.Logged("reconnect 1 of 3 after: ")) << rig.LogText();
  // Two complete lifecycles on the wire, each with its information reply (firmware logged).
  EXPECT_EQ(rig.Count(AllegroMessageId::kServoOn), 2);
  EXPECT_TRUE(rig.Logged("firmware 256", 2)) << rig.LogText();
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
  EXPECT_EQ(rig.emulator().stats().torque_while_servo_off, 0u);
}

// The adapter vanishes (ENODEV): the open socket is dead for good, opening fails until it is
// back; the session reconnects on a new socket.
TEST(ReconnectTest, VanishedInterfaceIsReopened) {
  ReconnectRig rig;
  rig.on_cycle_ = [&](int run, int cycle) {
    if (run == 0 && cycle == 60) rig.bus().SetLink("can0", LinkState::kGone);
  };
  rig.on_attempt_ = [&](int attempt) {
    if (attempt == 3) rig.bus().SetLink("can0", LinkState::kUp);
  };
  const SupervisedReport r = rig.Run(Policy(2), 30, 2);
  ASSERT_EQ(r.runs.size(), 2u) << rig.LogText();
  // The torque frames of the cycle in which it vanished are the first to be refused.
  EXPECT_NE(r.runs[0].stop_reason.find("can0: torque frame not sent: the interface vanished"),
            std::string::npos)
      << r.runs[0].stop_reason;
  EXPECT_EQ(r.failed_attempts, 1);  // attempt 2: Open threw (no such device)
  EXPECT_TRUE(rig.Logged("No such device")) << rig.LogText();
  EXPECT_EQ(rig.Count(AllegroMessageId::kServoOn), 2);
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
}

// Bus-off: the driver stops the hand, Close restarts the controller to send servo off, and the
// session reconnects.
TEST(ReconnectTest, BusOffStopsThenReconnects) {
  ReconnectRig rig;
  FaultRule r;
  r.kind = FaultKind::kBusOff;
  r.match = CanFilter{0x080, 0x7F3, false};
  r.skip = 300;
  r.count = 1;
  rig.bus().AddFault(r);
  const SupervisedReport s = rig.Run(Policy(1), 20, 2);
  ASSERT_EQ(s.runs.size(), 2u) << rig.LogText();
  EXPECT_NE(s.runs[0].stop_reason.find("can0: CAN controller bus-off"), std::string::npos)
      << s.runs[0].stop_reason;
  EXPECT_TRUE(rig.Logged("close: restarted the bus-off controller")) << rig.LogText();
  EXPECT_EQ(rig.Count(AllegroMessageId::kServoOn), 2);
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
}

// Unknown frames past the limit stop the hand naming the frame, why it is unknown and the
// rule; without a reconnect policy the session ends there.
TEST(ReconnectTest, UnknownFrameFloodStopsTheHandNamingFrameAndRule) {
  RigOptions o = DefaultRigOptions();
  o.driver.max_unknown_frames_per_s = 10;
  ReconnectRig rig(o);
  rig.on_cycle_ = [&](int run, int cycle) {
    if (run == 0 && cycle == 50) {
      FaultRule u;
      u.kind = FaultKind::kUnknownFrame;
      u.match = CanFilter{0x080, 0x7F3, false};
      rig.bus().AddFault(u);
    }
  };
  const SupervisedReport s = rig.Run(Policy(0), 1 << 30, 1);
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.fault, executor::HandFault::kCommunication);
  const std::string& why = s.stop_reason;
  EXPECT_NE(why.find("can0: unknown frame 7F0#"), std::string::npos) << why;
  EXPECT_NE(why.find("identifier of no Allegro V4 message"), std::string::npos) << why;
  EXPECT_NE(why.find("11 unknown frames within 1 s exceed max_unknown_frames_per_s = 10"),
            std::string::npos)
      << why;
  EXPECT_EQ(rig.Count(AllegroMessageId::kServoOn), 1);
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
}

// Ten unknown frames a second are tolerated (the limit is "more than").
TEST(ReconnectTest, UnknownFramesUpToTheLimitAreOnlyCounted) {
  RigOptions o = DefaultRigOptions();
  o.driver.max_unknown_frames_per_s = 4;
  ReconnectRig rig(o);
  rig.on_cycle_ = [&](int run, int cycle) {
    // 4 unknown frames at the start of each 400-cycle (1.2 s) stretch.
    if (run == 0 && cycle % 400 < 4) {
      CanFrame f;
      f.id = 0x7F0;
      f.dlc = 1;
      rig.bus().Inject(f);
    }
  };
  const SupervisedReport s = rig.Run(Policy(0), 1000, 1);
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.fault, executor::HandFault::kNone) << s.stop_reason;
  EXPECT_EQ(s.runs[0].cycles, 1000u);
}

// An over-temperature is the hand's own fault: no reconnect, whatever the policy.
TEST(ReconnectTest, OverTemperatureIsNotReconnected) {
  ReconnectRig rig;
  rig.on_cycle_ = [&](int run, int cycle) {
    if (run == 0 && cycle == 20) rig.emulator().SetJointTemperature(1, 2, 85);
  };
  const SupervisedReport s = rig.Run(Policy(3), 1 << 30, 1);
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.reconnects, 0);
  EXPECT_EQ(s.fault, executor::HandFault::kOverTemperature);
  EXPECT_NE(s.stop_reason.find("middle joint 2 at 85 C (limit 70 C)"), std::string::npos)
      << s.stop_reason;
  rig.emulator().Step();
  EXPECT_FALSE(rig.emulator().servo_on());
}

// The reconnect limit ends a session that keeps failing.
TEST(ReconnectTest, ReconnectLimitEndsTheSession) {
  ReconnectRig rig;
  rig.on_cycle_ = [&](int, int cycle) {
    if (cycle == 10) {
      rig.bus().SetLink("can0", LinkState::kDown);
    } else if (cycle == 0) {
      rig.bus().SetLink("can0", LinkState::kUp);
    }
  };
  rig.on_attempt_ = [&](int) { rig.bus().SetLink("can0", LinkState::kUp); };
  const SupervisedReport s = rig.Run(Policy(2), 1 << 30, 99);
  EXPECT_EQ(s.runs.size(), 3u);
  EXPECT_EQ(s.reconnects, 2);
  EXPECT_NE(s.stop_reason.find("(reconnect limit 2 reached)"), std::string::npos) << s.stop_reason;
  EXPECT_EQ(rig.Count(AllegroMessageId::kServoOn), 3);
}

}  // namespace
}  // namespace vsg::hardware
