// `vsgrasp execute`: a grasp plan on an Allegro Hand V4 over SocketCAN (execute_command.h).

#include "cli/execute_command.h"

#include <CLI/CLI.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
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

}  // namespace

void ExecuteOptions::Validate() const {
  if (plan.empty()) throw std::invalid_argument("--plan: must name a built-in plan or a JSON file");
  if (hand != "allegro-v4") {
    throw std::invalid_argument("--hand '" + hand +
                                "': only the Allegro Hand V4 (allegro-v4) is driven over CAN");
  }
  if (can.empty()) throw std::invalid_argument("--can: must name a CAN interface (e.g. can0)");
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw std::invalid_argument("--duration-s: must be finite and >= 0 (got " +
                                std::to_string(duration_s) + ")");
  }
  if (device_id < 0 || device_id > 3) {
    throw std::invalid_argument("--device: must be 0..3 (got " + std::to_string(device_id) + ")");
  }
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

int RunExecute(const ExecuteOptions& options, std::ostream& out, std::ostream& err) {
  options.Validate();
  // Signals first: a SIGINT while configuring ends in the same clean shutdown.
  hardware::ShutdownSignals signals;
  const datasets::LoadedPlan loaded = datasets::LoadPlan(options.plan);
  const datasets::LoadedHand hand = datasets::LoadHand(options.hand);
  if (loaded.plan.hand.name != hand.name) {
    throw std::invalid_argument("plan '" + loaded.name + "' was made for hand '" +
                                loaded.plan.hand.name + "', not '" + hand.name +
                                "': plan a grasp for this hand (vsgrasp plan --hand " +
                                hand.name + ")");
  }
  if (loaded.plan.hand.sha256 != hand.sha256) {
    throw std::invalid_argument("plan '" + loaded.name + "': hand.sha256 " +
                                loaded.plan.hand.sha256.substr(0, 12) +
                                "… is not the hash of the '" + hand.name + "' model in use (" +
                                hand.sha256.substr(0, 12) +
                                "…): the plan was made for another version of the hand model");
  }
  datasets::CheckPlanAgainstHand(loaded.plan, hand.hand, loaded.name);
  const executor::Strategy strategy = executor::StrategyFromString(options.strategy);
  executor::GraspExecutor ex(
      hand.hand, executor::BuildExecutorConfig(loaded.plan, hand.hand, strategy,
                                               executor::TorqueKind::kExternalEstimate, loaded.name));

  hardware::SocketCanOptions so;
  so.interface_name = options.can;
  hardware::AllegroV4ProtocolConfig pc;
  pc.device_id = options.device_id;
  const hardware::AllegroV4Protocol protocol(pc);
  so.node.filters = protocol.HandToHostFilters();
  so.Validate();
  std::unique_ptr<hardware::SocketCanBus> socket;
  try {
    socket = std::make_unique<hardware::SocketCanBus>(so);
  } catch (const std::system_error& e) {
    throw std::invalid_argument(std::string("--can '") + options.can + "': " + e.what());
  }
  std::unique_ptr<hardware::CanRecorder> recorder;
  std::unique_ptr<hardware::RecordingBus> recording;
  hardware::CanBus* bus = socket.get();
  if (!options.record.empty()) {
    try {
      recorder = std::make_unique<hardware::CanRecorder>(options.record, options.can);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("--record: ") + e.what());
    }
    recording = std::make_unique<hardware::RecordingBus>(bus, recorder.get());
    bus = recording.get();
  }
  std::unique_ptr<DryRunBus> dry;
  if (options.dry_run) {
    dry = std::make_unique<DryRunBus>(bus, &protocol);
    bus = dry.get();
  }

  hardware::AllegroDriverConfig dc;
  dc.device_id = options.device_id;
  dc.g_H = loaded.plan.arm.X_WH_grasp.linear().transpose() *
           Eigen::Vector3d(0, 0, -model::kStandardGravity_m_per_s2);
  hardware::AllegroDriver driver(bus, hand.hand, dc, &hardware::DefaultMonotonicClock(),
                                 [&out](const std::string& line) { out << "driver: " << line << "\n"; });
  out << "plan " << loaded.name << " (sha256 " << loaded.sha256.substr(0, 12) << "…) on "
      << hand.name << " at " << options.can << ", strategy " << executor::ToString(strategy)
      << (options.dry_run ? ", DRY RUN (servos stay off, zero torque on the bus)" : "") << "\n";
  int rc = kExitOk;
  const hardware::LifecycleResult configured = driver.Configure();
  out << "configure: " << configured.message << "\n";
  hardware::RtLoopReport report;
  RecordingExecutorController controller(&ex);
  if (!configured.ok) {
    rc = kExitFailed;
  } else if (signals.requested().load()) {
    rc = kExitInterrupted;
  } else {
    const hardware::LifecycleResult activated = driver.Activate();
    out << "activate: " << activated.message << "\n";
    if (!activated.ok) {
      rc = kExitFailed;
    } else {
      hardware::RtLoopConfig lc;
      lc.duration_s = options.duration_s;
      report = hardware::RunRtLoop(&driver, &controller, lc, &signals.requested());
      out << hardware::FormatRtLoopReport(report) << "\n";
      if (signals.requested().load()) {
        rc = kExitInterrupted;
      } else if (report.stop_reason != "duration reached") {
        rc = kExitFailed;
      }
    }
  }
  driver.Close();  // idempotent: servo off whatever happened above
  out << "executor: phase " << executor::ToString(controller.phase_) << ", status "
      << executor::ToString(controller.status_);
  for (int i = 0; i < controller.changes_; ++i) {
    out << (i == 0 ? "; " : ", ") << executor::ToString(controller.phases_[i]) << " at "
        << controller.times_[i] << " s";
  }
  if (ex.first_contact_finger() >= 0) {
    out << "; first contact: " << hand.hand.fingers()[ex.first_contact_finger()].name;
  }
  out << "\n";
  if (dry) {
    out << "dry run: " << dry->servo_on_swallowed() << " servo-on frame(s) withheld, "
        << dry->torque_zeroed() << " torque frames sent as zero torque\n";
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
  if (rc == kExitFailed) err << "vsgrasp: execute: " << report.stop_reason << "\n";
  if (rc == kExitInterrupted) out << "stopped by signal " << signals.signal_number() << ", servo off\n";
  return rc;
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
  sub->callback([options, &run] {
    run = [options] { return RunExecute(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
