// Hardware in the loop on the in-process bus: the grasp executor runs through the Allegro V4
// driver (CAN frames, watchdog, momentum observer, clamping) against the emulated hand backed
// by the Simbody plant (cli/sim_emulator.h), and must grasp and lift the glue stick. Success is
// judged from the plant's object pose, not from anything the controller believes: the object
// rises with the palm and is still between the fingers after the hold.
//
// Deterministic: a manual clock advances only while the driver waits for frames, so every
// cycle is one emulated 3 ms period, however slow the simulation is.

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <variant>
#include <string>
#include <vector>

#include "cli/execute_command.h"
#include "cli/sim_emulator.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/config.h"
#include "executor/executor.h"
#include "hardware/allegro_driver.h"
#include "hardware/allegro_replay.h"
#include "hardware/can_log.h"
#include "hardware/in_process_bus.h"
#include "hardware/rt_loop.h"
#include "tests/cli/run_cli.h"

namespace vsg::cli {
namespace {

using hardware::BusStatus;
using hardware::CanBus;
using hardware::CanFrame;

// The driver's node: waiting for a frame steps the emulator and advances the manual clock.
class SteppingBus final : public CanBus {
 public:
  SteppingBus(CanBus* inner, hardware::ManualClock* clock, SimEmulator* sim)
      : inner_(inner), clock_(clock), sim_(sim) {}
  BusStatus Send(const CanFrame& frame) noexcept override { return inner_->Send(frame); }
  BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept override {
    const int64_t end = clock_->now_ns() + timeout_ns;
    for (;;) {
      sim_->Step();
      const BusStatus s = inner_->Receive(frame, 0);
      if (s != BusStatus::kTimeout) return s;
      const int64_t now = clock_->now_ns();
      if (now >= end) return BusStatus::kTimeout;
      clock_->Advance(std::min<int64_t>(250'000, end - now));
    }
  }
  hardware::BusHealth health() const noexcept override { return inner_->health(); }
  const char* interface_name() const noexcept override { return inner_->interface_name(); }
  BusStatus Restart() noexcept override { return inner_->Restart(); }

 private:
  CanBus* inner_;
  hardware::ManualClock* clock_;
  SimEmulator* sim_;
};

// The executor, plus the arm: when the grasp completes the palm lifts, then holds; the loop
// stops at the end of the hold (or at a timeout), recording the object pose there.
class GraspAndLift final : public hardware::CycleController {
 public:
  GraspAndLift(executor::GraspExecutor* ex, SimEmulator* sim, const model::GraspPlan& plan,
               std::atomic<bool>* stop)
      : ex_(ex), sim_(sim), plan_(plan), stop_(stop) {}

  bool Update(const executor::HandState& state, model::HandVector* tau) noexcept override {
    if (t0_ < 0.0) t0_ = state.t_s;
    const double t = state.t_s - t0_;
    const executor::ExecutorStatus s = ex_->Update(state, tau);
    if (executor::IsFault(s)) {
      fault_ = std::string(executor::ToString(s));
      return false;
    }
    const executor::HandPhase phase = ex_->hand_phase();
    if (phase != last_phase_) {
      phases_ << "  t " << t << " s: " << executor::ToString(phase) << "\n";
      last_phase_ = phase;
    }
    max_tau_ = std::max(max_tau_, tau->cwiseAbs().maxCoeff());
    if (phase == executor::HandPhase::kGraspComplete && lift_t_ < 0.0) {
      (void)ex_->RequestLift();
      sim_->StartLift();
      lift_t_ = t;
      displacement_before_lift_m_ = sim_->object_displacement_m();
      forces_ << "  at the lift: " << Forces();
    }
    const double end = lift_t_ >= 0.0
                           ? lift_t_ + plan_.arm.lift_duration_s + plan_.arm.hold_duration_s
                           : kTimeout_s;
    if (t >= end) {
      end_object_rise_m_ = sim_->object_rise_m();
      end_palm_rise_m_ = sim_->palm_rise_m();
      end_t_ = t;
      forces_ << "  at the end: " << Forces();
      stop_->store(true);
    }
    return true;
  }

  // Normal force of the object on each finger [N], model finger order.
  std::string Forces() const {
    std::ostringstream o;
    const sim::ContactSummary& c = sim_->plant().contacts();
    for (std::size_t f = 0; f < c.finger_normal_force_N.size(); ++f) {
      o << sim_->plant().hand().fingers()[f].name << " " << c.finger_normal_force_N[f] << " N ";
    }
    o << "palm " << c.palm_force_N << " N, table " << c.object_table_force_N << " N\n";
    return o.str();
  }

  static constexpr double kTimeout_s = 4.0;
  double lift_t_ = -1.0;
  double end_t_ = -1.0;
  double end_object_rise_m_ = 0.0;
  double end_palm_rise_m_ = 0.0;
  double displacement_before_lift_m_ = 0.0;
  double max_tau_ = 0.0;
  std::string fault_;
  std::ostringstream phases_;
  std::ostringstream forces_;

 private:
  executor::GraspExecutor* ex_;
  SimEmulator* sim_;
  const model::GraspPlan& plan_;
  std::atomic<bool>* stop_;
  double t0_ = -1.0;
  executor::HandPhase last_phase_ = executor::HandPhase::kApproach;
};

// The built-in Allegro plan (the planner's thumb-index grasp of the glue stick from above,
// datasets/plan_requests/allegro-v4/glue-stick/2-finger-top.json).
constexpr char kAllegroPlan[] = "builtin:allegro-v4/glue-stick/2-finger-top";

// What every grasp-in-the-loop test sets up: the built-in Allegro plan of the glue stick, a manual
// clock, the bus with the driver's and the hand's node, every frame on the wire (stamped with
// the clock when it was sent), the emulated hand on the Simbody plant, the driver's stepping
// node, and the driver configuration whose momentum observer models the plant's drives.
struct HilRig {
  HilRig()
      : hand(datasets::LoadHand("allegro-v4")),
        object(datasets::LoadObject("glue-stick")),
        plan(datasets::LoadPlan(kAllegroPlan).plan),
        host(bus.Open("can0")),
        hand_node(bus.Open("can0")) {
    bus.SetTap([this](const CanFrame& f) {
      CanFrame g = f;
      g.timestamp_ns = clock.now_ns();
      wire.push_back(g);
    });
    sim = std::make_unique<SimEmulator>(hand_node.get(), hand.hand, object.object,
                                        SimEmulatorConfigFromPlan(plan, hand.hand), &clock);
    stepping = std::make_unique<SteppingBus>(host.get(), &clock, sim.get());
    // The observer's model of the drives is the plant's (AllegroSimPlantConfig).
    driver_config.observer.rotor_inertia_kg_m2 = sim->plant().config().actuator.rotor_inertia_kg_m2;
    driver_config.observer.viscous_friction_N_m_s_per_rad =
        sim->plant().config().actuator.viscous_friction_N_m_s_per_rad;
    driver_config.g_H = plan.arm.X_WH_grasp.linear().transpose() *
                        Eigen::Vector3d(0, 0, -sim->plant().config().gravity_m_per_s2);
  }
  HilRig(const HilRig&) = delete;
  HilRig& operator=(const HilRig&) = delete;

  const datasets::LoadedHand hand;
  const datasets::LoadedObject object;
  const model::GraspPlan plan;
  hardware::ManualClock clock{1'000'000'000};
  hardware::InProcessBus bus{hardware::InProcessBusOptions{4096, 1, &clock}};
  std::unique_ptr<CanBus> host;
  std::unique_ptr<CanBus> hand_node;
  std::vector<CanFrame> wire;  ///< every frame sent, timestamp_ns = the clock at sending
  std::unique_ptr<SimEmulator> sim;
  std::unique_ptr<SteppingBus> stepping;
  hardware::AllegroDriverConfig driver_config;
};

TEST(HardwareInTheLoop, ExecutorThroughAllegroDriverGraspsAndLiftsTheGlueStick) {
  HilRig rig;
  const datasets::LoadedHand& hand = rig.hand;
  const model::GraspPlan& plan = rig.plan;
  hardware::ManualClock& clock = rig.clock;
  SimEmulator& sim = *rig.sim;
  const std::vector<CanFrame>& wire = rig.wire;

  std::vector<std::string> driver_log;
  hardware::AllegroDriver driver(rig.stepping.get(), hand.hand, rig.driver_config, &clock,
                                 [&](const std::string& l) { driver_log.push_back(l); });
  ASSERT_TRUE(driver.Configure().ok);
  const hardware::LifecycleResult activated = driver.Activate();
  ASSERT_TRUE(activated.ok) << activated.message;

  executor::ExecutorConfig ec =
      executor::BuildExecutorConfig(plan, hand.hand, executor::Strategy::kAdaptive,
                                    model::TorqueSensing::kExternalEstimate, "allegro pinch");
  executor::GraspExecutor ex(hand.hand, ec);
  std::atomic<bool> stop{false};
  GraspAndLift controller(&ex, &sim, plan, &stop);
  hardware::RtLoopConfig lc;
  lc.realtime = false;
  const auto wall0 = std::chrono::steady_clock::now();
  const hardware::RtLoopReport report = hardware::RunRtLoop(&driver, &controller, lc, &stop);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sim.Step();  // the hand takes the last frames (servo off)
  std::cout << "simulated " << sim.plant().time_s() << " s of the grasp in " << wall_s
            << " s wall time (" << sim.plant().time_s() / wall_s << "x real time)\n";
  std::cout << "phases:\n" << controller.phases_.str() << controller.forces_.str() << hardware::FormatRtLoopReport(report)
            << "\n";
  for (const std::string& l : driver_log) std::cout << "driver: " << l << "\n";
  std::cout << "first contact finger " << ex.first_contact_finger() << " at "
            << ex.first_contact_time_s() << " s; lift at " << controller.lift_t_
            << " s; object displacement before lift " << 1000 * controller.displacement_before_lift_m_
            << " mm; at the end (" << controller.end_t_ << " s) palm rise "
            << 1000 * controller.end_palm_rise_m_ << " mm, object rise "
            << 1000 * controller.end_object_rise_m_ << " mm; largest |tau| "
            << controller.max_tau_ << " N m\n";

  EXPECT_EQ(controller.fault_, "");
  EXPECT_EQ(report.fault, executor::HandFault::kNone) << report.stop_reason;
  EXPECT_FALSE(sim.allegro_plant().diverged()) << sim.plant().last_error();
  // Contact came from the driver's momentum-observer estimate, thumb or index first.
  EXPECT_GE(ex.first_contact_finger(), 0);
  ASSERT_GE(controller.lift_t_, 0.0) << "the grasp never completed";
  // Before the lift the object stayed where it was (adaptive: the first finger does not push).
  EXPECT_LT(controller.displacement_before_lift_m_, 0.01);
  // The plant's object pose: risen with the palm and still held after the hold.
  EXPECT_NEAR(controller.end_palm_rise_m_, plan.arm.lift_height_m, 1e-3);
  EXPECT_GT(controller.end_object_rise_m_, plan.arm.lift_height_m - 0.01);
  EXPECT_LT(std::abs(controller.end_object_rise_m_ - controller.end_palm_rise_m_), 0.01);

  // The protocol side: nobody wrote the hand's memory, no torque with servo off, every torque
  // frame within the PWM caps, and the session ends with servo off.
  const hardware::AllegroEmulatorStats& es = sim.emulator().stats();
  EXPECT_EQ(es.config_writes, 0u);
  EXPECT_EQ(es.torque_while_servo_off, 0u);
  const hardware::AllegroPwmCaps caps;
  for (int b = 0; b < hardware::kAllegroJoints; ++b) EXPECT_LE(es.max_abs_pwm[b], caps.counts[b]);
  EXPECT_FALSE(sim.emulator().servo_on());
  std::vector<hardware::CanLogRecord> records;
  for (const CanFrame& f : wire) records.push_back({f, "can0"});
  const hardware::AllegroLogReport replay = hardware::ReplayAllegroLog(
      records, hardware::AllegroCodec(0), caps, nullptr);
  EXPECT_TRUE(replay.last_command_servo_off);
  EXPECT_EQ(replay.torque_over_cap, 0u);
  EXPECT_GT(replay.torque_frames, 4u * 300u);
}

// The index finger's position frames stop in the middle of the grasp (a broken cable): the
// driver's watchdog sends zero torque within one cycle of the 10 ms timeout, then servo off,
// and the loop stops on the fault; the hand never gets a torque frame after that.
class SilenceIndexAfterContact final : public hardware::CycleController {
 public:
  SilenceIndexAfterContact(executor::GraspExecutor* ex, SimEmulator* sim,
                           hardware::ManualClock* clock)
      : ex_(ex), sim_(sim), clock_(clock) {}
  bool Update(const executor::HandState& state, model::HandVector* tau) noexcept override {
    const executor::ExecutorStatus s = ex_->Update(state, tau);
    if (ex_->hand_phase() == executor::HandPhase::kAdaptive && silenced_ns_ < 0) {
      sim_->emulator().SilenceFinger(0, true);  // bus finger 0 = index
      silenced_ns_ = clock_->now_ns();
    }
    return !executor::IsFault(s);
  }
  int64_t silenced_ns_ = -1;

 private:
  executor::GraspExecutor* ex_;
  SimEmulator* sim_;
  hardware::ManualClock* clock_;
};

TEST(HardwareInTheLoop, SilentFingerMidGraspEndsInZeroTorqueThenServoOff) {
  HilRig rig;
  const datasets::LoadedHand& hand = rig.hand;
  const model::GraspPlan& plan = rig.plan;
  hardware::ManualClock& clock = rig.clock;
  SimEmulator& sim = *rig.sim;
  const hardware::AllegroDriverConfig& dc = rig.driver_config;
  hardware::AllegroDriver driver(rig.stepping.get(), hand.hand, dc, &clock);
  ASSERT_TRUE(driver.Configure().ok);
  ASSERT_TRUE(driver.Activate().ok);
  executor::GraspExecutor ex(
      hand.hand, executor::BuildExecutorConfig(plan, hand.hand, executor::Strategy::kAdaptive,
                                               model::TorqueSensing::kExternalEstimate));
  SilenceIndexAfterContact controller(&ex, &sim, &clock);
  hardware::RtLoopConfig lc;
  lc.realtime = false;
  const hardware::RtLoopReport report = hardware::RunRtLoop(&driver, &controller, lc, nullptr);
  sim.Step();
  ASSERT_GE(controller.silenced_ns_, 0) << "no contact was detected";
  EXPECT_EQ(report.fault, executor::HandFault::kCommunication) << report.stop_reason;
  EXPECT_NE(report.stop_reason.find("finger 0 (index): no position frame"), std::string::npos)
      << report.stop_reason;
  // On the wire, after the silence: the last non-zero torque frame no later than the
  // watchdog timeout plus one cycle deadline, then zero torque for all fingers, then servo off.
  const hardware::AllegroCodec codec(0);
  const int64_t budget_ns =
      static_cast<int64_t>((dc.watchdog_timeout_s + dc.cycle_deadline_s) * 1e9);
  int64_t last_nonzero_ns = -1;
  int64_t servo_off_ns = -1;
  for (const CanFrame& w : rig.wire) {
    hardware::AllegroMessage m;
    if (codec.Decode(w, &m) != hardware::CodecStatus::kOk) continue;
    if (const auto* t = std::get_if<hardware::AllegroSetTorque>(&m)) {
      bool nonzero = false;
      for (int16_t c : t->pwm) nonzero = nonzero || c != 0;
      if (nonzero) {
        EXPECT_LT(servo_off_ns, 0) << "a torque frame after servo off";
        last_nonzero_ns = w.timestamp_ns;
      }
    } else if (std::holds_alternative<hardware::AllegroServoOff>(m) &&
               w.timestamp_ns > controller.silenced_ns_ && servo_off_ns < 0) {
      servo_off_ns = w.timestamp_ns;
    }
  }
  ASSERT_GT(servo_off_ns, 0);
  EXPECT_LE(last_nonzero_ns - controller.silenced_ns_, budget_ns);
  EXPECT_GE(servo_off_ns, last_nonzero_ns);
  EXPECT_LE(servo_off_ns - controller.silenced_ns_, budget_ns + 3'000'000);
  EXPECT_FALSE(sim.emulator().servo_on());
  EXPECT_EQ(sim.emulator().stats().torque_while_servo_off, 0u);
  std::cout << "silenced at " << controller.silenced_ns_ * 1e-9 << " s; last non-zero torque "
            << (last_nonzero_ns - controller.silenced_ns_) * 1e-6 << " ms later, servo off "
            << (servo_off_ns - controller.silenced_ns_) * 1e-6 << " ms later\n";
}

// --dry-run: the servo-on frame never reaches the bus and torque frames go out as zero torque;
// everything else passes unchanged.
TEST(DryRunBus, WithholdsServoOnAndZeroesTorque) {
  hardware::InProcessBus bus;
  std::unique_ptr<CanBus> host = bus.Open("can0");
  std::unique_ptr<CanBus> hand = bus.Open("can0");
  const hardware::AllegroV4Protocol protocol;
  DryRunBus dry(host.get(), &protocol);
  const hardware::AllegroCodec codec(0);
  ASSERT_EQ(dry.Send(codec.EncodeServoOn()), BusStatus::kOk);
  CanFrame torque;
  ASSERT_EQ(codec.EncodeSetTorque(2, {100, -200, 50, 7}, hardware::AllegroPwmCaps{}, &torque),
            hardware::CodecStatus::kOk);
  ASSERT_EQ(dry.Send(torque), BusStatus::kOk);
  ASSERT_EQ(dry.Send(codec.EncodeServoOff()), BusStatus::kOk);
  std::vector<CanFrame> got;
  CanFrame f;
  while (hand->Receive(&f, 0) == BusStatus::kOk) got.push_back(f);
  ASSERT_EQ(got.size(), 2u);
  CanFrame zero;
  ASSERT_EQ(codec.EncodeZeroTorque(2, &zero), hardware::CodecStatus::kOk);
  EXPECT_TRUE(hardware::SameContent(got[0], zero));
  EXPECT_EQ(got[0].id, codec.WireId(hardware::AllegroMessageId::kSetTorque, 2));
  for (int b = 0; b < 8; ++b) EXPECT_EQ(got[0].data[b], 0) << b;
  EXPECT_TRUE(hardware::SameContent(got[1], codec.EncodeServoOff()));
  EXPECT_EQ(dry.servo_on_swallowed(), 1u);
  EXPECT_EQ(dry.torque_zeroed(), 1u);
}

using vsg::testing::CliResult;
using vsg::testing::RunCli;

std::filesystem::path ScratchDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vsgrasp_hil_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// The built-in Allegro plan as a JSON file.
std::filesystem::path AllegroPlanFile() {
  const auto path = ScratchDir() / "allegro-pinch.json";
  std::ofstream(path) << datasets::BuiltinPlanJson(kAllegroPlan);
  return path;
}

TEST(ExecuteCommand, RefusesAPlanMadeForAnotherHand) {
  const CliResult r =
      RunCli("execute --plan builtin:dlr-hit-ii/glue-stick/2-finger-top --hand allegro-v4 "
             "--can vcan0 --dry-run");
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("plan 'builtin:dlr-hit-ii/glue-stick/2-finger-top' was made for hand "
                       "'dlr-hit-ii', not 'allegro-v4'"),
            std::string::npos)
      << r.err;
}

TEST(ExecuteCommand, RefusesAPlanForAChangedHandModel) {
  const auto path = AllegroPlanFile();
  std::string json = vsg::testing::ReadWholeFile(path);
  const datasets::LoadedHand hand = datasets::LoadHand("allegro-v4");
  const std::size_t at = json.find(hand.sha256);
  ASSERT_NE(at, std::string::npos);
  json.replace(at, 64, std::string(64, '0'));
  const auto changed = ScratchDir() / "changed.json";
  std::ofstream(changed) << json;
  const CliResult r = RunCli("execute --plan " + changed.string() + " --can vcan0");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("was made for hand 'allegro-v4' with URDF SHA-256 000000000000…, the "
                       "hand loaded now ('allegro-v4') has " +
                       hand.sha256.substr(0, 12) + "…"),
            std::string::npos)
      << r.err;
}

// The traits decide the contact threshold and the bus: a plan made for other traits (here its
// recorded hash replaced) is not run on the hand.
TEST(ExecuteCommand, RefusesAPlanMadeForOtherHandTraits) {
  const auto path = AllegroPlanFile();
  std::string json = vsg::testing::ReadWholeFile(path);
  const std::string traits = model::HandTraitsSha256(datasets::BuiltinHandTraits("allegro-v4"));
  const std::size_t at = json.find("\"traits_sha256\": \"" + traits + "\"");
  ASSERT_NE(at, std::string::npos) << "the built-in plan records its hand's traits";
  json.replace(json.find(traits, at), 64, std::string(64, 'f'));
  const auto changed = ScratchDir() / "other-traits.json";
  std::ofstream(changed) << json;
  const CliResult r = RunCli("execute --plan " + changed.string() + " --can vcan0 --dry-run");
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("was made with the traits of hand 'allegro-v4' hashing to ffffffffffff…, "
                       "the traits loaded now (builtin:allegro-v4.traits.json) hash to " +
                       traits.substr(0, 12) + "…"),
            std::string::npos)
      << r.err;
}

TEST(ExecuteCommand, BadFlagsAndInterfacesAreBadInput) {
  const auto plan = AllegroPlanFile().string();
  CliResult r = RunCli("execute --plan " + plan + " --hand dlr-hit-ii --can vcan0");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("--hand 'dlr-hit-ii': its traits (builtin:dlr-hit-ii.traits.json) give no "
                       "bus protocol; only the Allegro Hand V4 protocol (allegro-v4) is driven "
                       "over CAN"),
            std::string::npos)
      << r.err;
  r = RunCli("execute --plan " + plan + " --can vcan0 --duration-s -1");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("--duration-s: must be finite and >= 0"), std::string::npos) << r.err;
  // An interface that does not exist (or a kernel without CAN): named, exit 3, nothing sent.
  r = RunCli("execute --plan " + plan + " --can vsgnosuch0 --dry-run");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("--can 'vsgnosuch0': SocketCAN interface 'vsgnosuch0'"), std::string::npos)
      << r.err;
  r = RunCli("emulate --can vcan0 --scripted --lift-after-s 1");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("--scripted: has no object or arm"), std::string::npos) << r.err;
  EXPECT_EQ(RunCli("execute --can vcan0").rc, 2);  // --plan missing: usage
}

// The reconnect, unknown-frame and gain flags are validated before anything is opened.
TEST(ExecuteCommand, RobustnessAndGainFlagsAreValidated) {
  const auto plan = AllegroPlanFile().string();
  const std::string base = "execute --plan " + plan + " --can vcan0 --dry-run ";
  const std::pair<const char*, const char*> cases[] = {
      {"--reconnect --max-reconnects 0", "--max-reconnects: must be >= 1"},
      {"--reconnect --reconnect-timeout-s 0", "--reconnect-timeout-s: must be finite and > 0"},
      {"--max-unknown-frames-per-s -1", "--max-unknown-frames-per-s: must be >= 0"},
      {"--joint-damping -0.1", "--joint-damping: must be finite and >= 0"},
      {"--idle-stiffness 0", "--idle-stiffness: must be finite and > 0"},
      {"--idle-damping nan", "--idle-damping: must be finite and >= 0"},
      {"--reactive-damping -1", "--reactive-damping: must be finite and >= 0"},
      {"--null-space-stiffness -0.5", "--null-space-stiffness: must be finite and >= 0"},
  };
  for (const auto& [flags, message] : cases) {
    const CliResult r = RunCli(base + flags);
    EXPECT_EQ(r.rc, 3) << flags << ": " << r.out << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << flags << ": " << r.err;
  }
}

// `canlog` (and its old name `can-replay`) decode a recorded session: a clean one (servo off
// after the last torque frame) exits 0, one that ends with the servo on exits 4.
TEST(CanlogCommand, DecodesARecordedSessionUnderBothNames) {
  const hardware::AllegroCodec codec(0);
  auto write = [&](const std::filesystem::path& path, bool end_with_servo_off) {
    hardware::CandumpWriter w(path.string());
    CanFrame f = codec.EncodeServoOn();
    f.timestamp_ns = 1'700'000'000'000'000'000;
    w.Write(f, "can0");
    for (int finger = 0; finger < 4; ++finger) {
      CanFrame t;
      (void)codec.EncodeSetTorque(finger, {10, 20, 30, 40}, hardware::AllegroPwmCaps{}, &t);
      t.timestamp_ns = f.timestamp_ns + 1'000'000 * (finger + 1);
      w.Write(t, "can0");
    }
    if (end_with_servo_off) {
      CanFrame off = codec.EncodeServoOff();
      off.timestamp_ns = f.timestamp_ns + 10'000'000;
      w.Write(off, "can0");
    }
    w.Flush();
  };
  const auto clean = ScratchDir() / "clean.log";
  const auto unclean = ScratchDir() / "unclean.log";
  write(clean, true);
  write(unclean, false);
  const CliResult a = RunCli("canlog " + clean.string() + " --list");
  EXPECT_EQ(a.rc, 0) << a.out << a.err;
  const CliResult b = RunCli("can-replay " + clean.string() + " --list");
  EXPECT_EQ(b.rc, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out.find("servo"), std::string::npos) << a.out;
  EXPECT_EQ(RunCli("canlog " + unclean.string()).rc, 4);
}

}  // namespace
}  // namespace vsg::cli
