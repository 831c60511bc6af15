// `vsgrasp execute`: a grasp plan on an Allegro Hand V4 over SocketCAN (execute_command.h).

#include "cli/execute_command.h"

#include <CLI/CLI.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>
#include <stdexcept>
#include <system_error>

#include "cli/commands.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/config.h"
#include "executor/executor.h"
#include "hardware/allegro_driver.h"
#include "hardware/allegro_protocol.h"
#include "hardware/can_log.h"
#include "hardware/rt_loop.h"
#include "hardware/rt_supervisor.h"
#include "hardware/socketcan_bus.h"

namespace vsg::cli {
namespace {

// The executor as the loop's controller, remembering when the hand phase changed (a fixed
// array: the cycle allocates nothing).
class RecordingExecutorController final : public hardware::CycleController {
 public:
  explicit RecordingExecutorController(executor::GraspExecutor* ex) : ex_(ex) {}
  bool Update(const executor::HandState& state, model::HandVector* tau) noexcept override {
    if (t0_ < 0.0) t0_ = state.t_s;
    status_ = ex_->Update(state, tau);
    const executor::HandPhase phase = ex_->hand_phase();
    if (phase != phase_ && changes_ < kMaxChanges) {
      times_[changes_] = state.t_s - t0_;
      phases_[changes_] = phase;
      ++changes_;
    }
    phase_ = phase;
    return !executor::IsFault(status_);
  }
  static constexpr int kMaxChanges = 16;
  executor::ExecutorStatus status_ = executor::ExecutorStatus::kOk;
  executor::HandPhase phase_ = executor::HandPhase::kApproach;
  std::array<double, kMaxChanges> times_{};
  std::array<executor::HandPhase, kMaxChanges> phases_{};
  int changes_ = 0;
  double t0_ = -1.0;

 private:
  executor::GraspExecutor* ex_;
};

// The joint-space gains given on the command line replace the defaults (the plan has no place
// for them; its springs carry the task-space gains).
void ApplyGainFlags(const ExecuteOptions& o, executor::ExecutorConfig* c) {
  if (o.joint_damping) c->joint_gains.damping_N_m_s_per_rad = *o.joint_damping;
  if (o.idle_stiffness) c->joint_gains.idle_stiffness_N_m_per_rad = *o.idle_stiffness;
  if (o.idle_damping) c->joint_gains.idle_damping_N_m_s_per_rad = *o.idle_damping;
  if (o.reactive_damping) c->joint_gains.reactive_damping_N_m_s_per_rad = *o.reactive_damping;
  if (o.null_space_stiffness) {
    c->joint_gains.null_space_stiffness_N_m_per_rad = *o.null_space_stiffness;
  }
}

void RequireGain(const std::optional<double>& v, const char* flag, bool positive) {
  if (v && (!std::isfinite(*v) || *v < 0.0 || (positive && *v == 0.0))) {
    throw std::invalid_argument(std::string(flag) + ": must be finite and " +
                                (positive ? "> 0" : ">= 0") + " (got " + std::to_string(*v) +
                                ")");
  }
}

}  // namespace

void ExecuteOptions::Validate() const {
  if (plan.empty()) throw std::invalid_argument("--plan: must name a built-in plan or a JSON file");
  if (hand.empty()) throw std::invalid_argument("--hand: must name a hand (e.g. allegro-v4)");
  if (can.empty()) throw std::invalid_argument("--can: must name a CAN interface (e.g. can0)");
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw std::invalid_argument("--duration-s: must be finite and >= 0 (got " +
                                std::to_string(duration_s) + ")");
  }
  if (device_id < 0 || device_id > 3) {
    throw std::invalid_argument("--device: must be 0..3 (got " + std::to_string(device_id) + ")");
  }
  if (max_reconnects < 1) {
    throw std::invalid_argument("--max-reconnects: must be >= 1 (got " +
                                std::to_string(max_reconnects) + ")");
  }
  if (!std::isfinite(reconnect_timeout_s) || reconnect_timeout_s <= 0.0) {
    throw std::invalid_argument("--reconnect-timeout-s: must be finite and > 0 (got " +
                                std::to_string(reconnect_timeout_s) + ")");
  }
  if (max_unknown_frames_per_s < 0) {
    throw std::invalid_argument("--max-unknown-frames-per-s: must be >= 0 (got " +
                                std::to_string(max_unknown_frames_per_s) + "; 0: count only)");
  }
  RequireGain(joint_damping, "--joint-damping", false);
  RequireGain(idle_stiffness, "--idle-stiffness", true);
  RequireGain(idle_damping, "--idle-damping", false);
  RequireGain(reactive_damping, "--reactive-damping", false);
  RequireGain(null_space_stiffness, "--null-space-stiffness", false);
}

DryRunBus::DryRunBus(hardware::CanBus* inner, const hardware::HandProtocol* protocol)
    : inner_(inner), protocol_(protocol) {
  if (inner_ == nullptr || protocol_ == nullptr) {
    throw std::invalid_argument("DryRunBus: inner bus and protocol must not be null");
  }
}

hardware::BusStatus DryRunBus::Send(const hardware::CanFrame& frame) noexcept {
  hardware::CanFrame replacement;
  switch (protocol_->DryRun(frame, &replacement)) {
    case hardware::DryRunAction::kWithhold:
      ++servo_on_swallowed_;
      return hardware::BusStatus::kOk;
    case hardware::DryRunAction::kReplace:
      ++torque_zeroed_;
      return inner_->Send(replacement);
    case hardware::DryRunAction::kPass:
      break;
  }
  return inner_->Send(frame);
}

void RequireCanProtocol(const datasets::LoadedHand& hand, std::string_view flag,
                        std::string_view what) {
  const model::HandTraits& traits = hand.hand.traits();
  if (traits.bus_protocol == hardware::AllegroV4Protocol::kTraitsName) return;
  throw std::invalid_argument(
      std::string(flag) + " '" + hand.name + "': its traits (" + traits.source + ") give " +
      (traits.bus_protocol.empty() ? std::string("no bus protocol")
                                   : "bus protocol '" + traits.bus_protocol + "'") +
      "; only the Allegro Hand V4 protocol (" +
      std::string(hardware::AllegroV4Protocol::kTraitsName) + ") is " + std::string(what));
}

int RunExecute(const ExecuteOptions& options, std::ostream& out, std::ostream& err) {
  options.Validate();
  // Signals first: a SIGINT while configuring ends in the same clean shutdown.
  hardware::ShutdownSignals signals;
  const datasets::LoadedHand hand = datasets::LoadHand(options.hand);
  RequireCanProtocol(hand, "--hand", "driven over CAN");
  const datasets::LoadedPlan loaded = datasets::LoadPlan(options.plan);
  if (loaded.plan.hand.name != hand.name) {
    throw std::invalid_argument("plan '" + loaded.name + "' was made for hand '" +
                                loaded.plan.hand.name + "', not '" + hand.name +
                                "': plan a grasp for this hand (vsgrasp plan --hand " +
                                hand.name + ")");
  }
  // The real hand runs only the plan made for its model and traits (the threshold and the grip
  // follow from them).
  if (const std::vector<std::string> changes =
          datasets::HandChanges(loaded.plan, hand, loaded.name);
      !changes.empty()) {
    throw std::invalid_argument(changes.front() +
                                ": the plan was made for another version of the hand model; "
                                "re-plan for this hand");
  }
  datasets::CheckPlanAgainstHand(loaded.plan, hand.hand, loaded.name);
  const executor::Strategy strategy = executor::StrategyFromString(options.strategy);
  executor::ExecutorConfig exec_config = executor::BuildExecutorConfig(
      loaded.plan, hand.hand, strategy, hardware::CanHandDriver::kTorqueKind, loaded.name);
  ApplyGainFlags(options, &exec_config);
  try {
    executor::ValidateExecutorConfig(exec_config, hand.hand);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--joint-damping/--idle-stiffness/--idle-damping/"
                                            "--reactive-damping/--null-space-stiffness: ") +
                                e.what());
  }
  // One executor per run: after a reconnect the grasp starts over from the hand's pose.
  std::vector<std::unique_ptr<executor::GraspExecutor>> executors;
  std::vector<std::unique_ptr<RecordingExecutorController>> controllers;
  executors.push_back(std::make_unique<executor::GraspExecutor>(hand.hand, exec_config));

  hardware::AllegroV4ProtocolConfig pc;
  pc.device_id = options.device_id;
  const hardware::AllegroV4Protocol protocol(pc);
  hardware::SocketCanOptions so;
  so.interface_name = options.can;
  // The kernel filters pass only the hand's messages; a limit on unknown frames needs to see
  // every frame, so it opens the socket unfiltered.
  if (options.max_unknown_frames_per_s == 0) so.node.filters = protocol.HandToHostFilters();
  so.Validate();
  // The interface must exist at start (a typo is bad input); later (re)connections may fail.
  std::shared_ptr<hardware::SocketCanBus> first_socket;
  try {
    first_socket = std::make_shared<hardware::SocketCanBus>(so);
  } catch (const std::system_error& e) {
    throw std::invalid_argument(std::string("--can '") + options.can + "': " + e.what());
  }
  std::unique_ptr<hardware::CanRecorder> recorder;
  if (!options.record.empty()) {
    try {
      recorder = std::make_unique<hardware::CanRecorder>(options.record, options.can);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("--record: ") + e.what());
    }
  }

  hardware::AllegroDriverConfig dc;
  dc.device_id = options.device_id;
  dc.max_unknown_frames_per_s = options.max_unknown_frames_per_s;
  dc.g_H = loaded.plan.arm.X_WH_grasp.linear().transpose() *
           Eigen::Vector3d(0, 0, -model::kStandardGravity_m_per_s2);
  dc.Validate();
  std::vector<std::shared_ptr<DryRunBus>> dry_buses;
  auto driver_log = [&out](const std::string& line) { out << "driver: " << line << "\n"; };
  const hardware::ConnectFn connect =
      [&](std::string*) -> std::unique_ptr<hardware::HandLink> {
    auto link = std::make_unique<hardware::HandLink>();
    std::shared_ptr<hardware::CanBus> bus =
        first_socket ? std::shared_ptr<hardware::CanBus>(std::move(first_socket))
                     : std::make_shared<hardware::SocketCanBus>(so);  // throws while it is gone
    link->buses.push_back(bus);
    if (recorder) {
      bus = std::make_shared<hardware::RecordingBus>(bus.get(), recorder.get());
      link->buses.push_back(bus);
    }
    if (options.dry_run) {
      auto dry = std::make_shared<DryRunBus>(bus.get(), &protocol);
      dry_buses.push_back(dry);
      bus = dry;
      link->buses.push_back(bus);
    }
    link->driver = std::make_unique<hardware::AllegroDriver>(
        bus.get(), hand.hand, dc, &hardware::DefaultMonotonicClock(), driver_log);
    return link;
  };
  const hardware::ControllerFn controller = [&](int run) -> hardware::CycleController* {
    if (run > 0) {
      executors.push_back(std::make_unique<executor::GraspExecutor>(hand.hand, exec_config));
    }
    controllers.push_back(std::make_unique<RecordingExecutorController>(executors.back().get()));
    return controllers.back().get();
  };

  out << "plan " << loaded.name << " (sha256 " << loaded.sha256.substr(0, 12) << "…) on "
      << hand.name << " at " << options.can << ", strategy " << executor::ToString(strategy)
      << (options.dry_run ? ", DRY RUN (servos stay off, zero torque on the bus)" : "");
  if (options.reconnect) {
    out << ", reconnect up to " << options.max_reconnects << " times within "
        << options.reconnect_timeout_s << " s each";
  }
  out << "\n";
  hardware::RtLoopConfig lc;
  lc.duration_s = options.duration_s;
  hardware::ReconnectConfig rc;
  rc.max_reconnects = options.reconnect ? options.max_reconnects : 0;
  rc.reconnect_timeout_s = options.reconnect_timeout_s;
  const hardware::SupervisedReport report = hardware::RunSupervised(
      connect, controller, lc, rc, &signals.requested(),
      [&out](const std::string& line) { out << line << "\n"; });
  int rc_exit = kExitOk;
  if (signals.requested().load()) {
    rc_exit = kExitInterrupted;
  } else if (report.stop_reason != "duration reached") {
    rc_exit = kExitFailed;
  }
  if (report.reconnects > 0 || report.failed_attempts > 0) {
    out << "session: " << report.runs.size() << " run(s), " << report.reconnects
        << " reconnect(s), " << report.failed_attempts << " failed connection attempt(s)\n";
  }
  if (!controllers.empty()) {
    const RecordingExecutorController& c = *controllers.back();
    out << "executor: phase " << executor::ToString(c.phase_) << ", status "
        << executor::ToString(c.status_);
    for (int i = 0; i < c.changes_; ++i) {
      out << (i == 0 ? "; " : ", ") << executor::ToString(c.phases_[i]) << " at " << c.times_[i]
          << " s";
    }
    if (executors.back()->first_contact_finger() >= 0) {
      out << "; first contact: " << hand.hand.fingers()[executors.back()->first_contact_finger()].name;
    }
    out << "\n";
  }
  if (options.dry_run) {
    uint64_t withheld = 0;
    uint64_t zeroed = 0;
    for (const auto& d : dry_buses) {
      withheld += d->servo_on_swallowed();
      zeroed += d->torque_zeroed();
    }
    out << "dry run: " << withheld << " servo-on frame(s) withheld, " << zeroed
        << " torque frames sent as zero torque\n";
  }
  if (recorder) {
    recorder->Flush();
    out << "recorded " << recorder->written() << " frames to " << options.record;
    if (recorder->dropped() > 0 || recorder->write_errors() > 0) {
      out << " (" << recorder->dropped() << " dropped, " << recorder->write_errors()
          << " write errors)";
    }
    out << "\n";
  }
  if (rc_exit == kExitFailed) err << "vsgrasp: execute: " << report.stop_reason << "\n";
  if (rc_exit == kExitInterrupted) {
    out << "stopped by signal " << signals.signal_number() << ", servo off\n";
  }
  return rc_exit;
}

void AddExecuteCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<ExecuteOptions>();
  CLI::App* sub = app.add_subcommand(
      "execute", "Run a grasp plan on an Allegro Hand V4 over SocketCAN (driver lifecycle, "
                 "333 Hz real-time loop, clean shutdown on SIGINT/SIGTERM ending servo off)");
  sub->add_option("--plan", options->plan, "Built-in plan name or plan JSON file")->required();
  sub->add_option("--hand", options->hand, "Hand on the bus (allegro-v4)");
  sub->add_option("--can", options->can, "CAN interface, e.g. can0 or vcan0")->required();
  sub->add_option("--record", options->record, "Write the session as a candump -l log");
  sub->add_flag("--dry-run", options->dry_run,
                "Everything but enabling the servos (zero torque on the bus)");
  sub->add_option("--duration-s", options->duration_s, "Stop after this long [s]; 0: until stopped");
  sub->add_option("--device", options->device_id, "Allegro device id 0..3");
  sub->add_option("--strategy", options->strategy, "adaptive or non_adaptive");
  sub->add_flag("--reconnect", options->reconnect,
                "After a communication fault (bus-off, interface down or gone, stale or "
                "unknown frames) stop the hand, then reconnect and re-run the lifecycle");
  sub->add_option("--max-reconnects", options->max_reconnects,
                  "With --reconnect: reconnect at most this many times (default 3)");
  sub->add_option("--reconnect-timeout-s", options->reconnect_timeout_s,
                  "With --reconnect: give up when the hand is not back within this long [s]");
  sub->add_option("--max-unknown-frames-per-s", options->max_unknown_frames_per_s,
                  "Stop the hand when more unknown frames than this arrive within 1 s (0: only "
                  "count and report them)");
  sub->add_option("--joint-damping", options->joint_damping,
                  "Executor joint damping on every coordinate [N m s/rad] (default 0.002)");
  sub->add_option("--idle-stiffness", options->idle_stiffness,
                  "Stiffness holding the fingers not in the grasp [N m/rad] (default 0.5)");
  sub->add_option("--idle-damping", options->idle_damping,
                  "Damping of the fingers not in the grasp [N m s/rad] (default 0.01)");
  sub->add_option("--reactive-damping", options->reactive_damping,
                  "Joint damping of the first finger in contact [N m s/rad] (default 0.01)");
  sub->add_option("--null-space-stiffness", options->null_space_stiffness,
                  "Stiffness holding a redundant finger's posture, from its contact on, in the "
                  "motions that leave its fingertip in place [N m/rad] (default 0.5; 0: none)");
  sub->callback([options, &run] {
    run = [options] { return RunExecute(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
