// `vsgrasp emulate`: an emulated Allegro Hand V4 on a CAN interface (emulate_command.h).

#include "cli/emulate_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "cli/commands.h"
#include "cli/execute_command.h"
#include "cli/sim_emulator.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "hardware/allegro_emulator.h"
#include "hardware/rt_loop.h"
#include "hardware/socketcan_bus.h"
#include "planner/plan.h"

namespace vsg::cli {
namespace {

// Prints the emulator's counters and returns whether the session was clean.
bool Summarise(const hardware::AllegroEmulator& emulator, std::ostream& out) {
  const hardware::AllegroEmulatorStats& s = emulator.stats();
  const hardware::AllegroPwmCaps caps;
  bool over = false;
  for (int b = 0; b < hardware::kAllegroJoints; ++b) over = over || s.max_abs_pwm[b] > caps.counts[b];
  out << "emulator: " << s.position_sets << " position sets, " << s.torque_frames
      << " torque frames, servo on " << s.servo_on << " / off " << s.servo_off << ", requests "
      << s.requests << ", bad frames " << s.bad_frames << ", config writes " << s.config_writes
      << ", torque with servo off " << s.torque_while_servo_off
      << (over ? ", a torque beyond a PWM cap" : "") << "; servo "
      << (emulator.servo_on() ? "ON" : "off") << " at the end\n";
  return s.config_writes == 0 && s.torque_while_servo_off == 0 && !over && !emulator.servo_on();
}

}  // namespace

void EmulateOptions::Validate() const {
  if (hand.empty()) throw std::invalid_argument("--hand: must name a hand (e.g. allegro-v4)");
  if (can.empty()) throw std::invalid_argument("--can: must name a CAN interface (e.g. vcan0)");
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw std::invalid_argument("--duration-s: must be finite and >= 0 (got " +
                                std::to_string(duration_s) + ")");
  }
  if (!std::isfinite(lift_after_s) || lift_after_s < 0.0) {
    throw std::invalid_argument("--lift-after-s: must be finite and >= 0 (got " +
                                std::to_string(lift_after_s) + ")");
  }
  if (device_id < 0 || device_id > 3) {
    throw std::invalid_argument("--device: must be 0..3 (got " + std::to_string(device_id) + ")");
  }
  if (scripted && (!plan.empty() || lift_after_s > 0.0)) {
    throw std::invalid_argument("--scripted: has no object or arm; --plan and --lift-after-s "
                                "need the simulated plant");
  }
}

int RunEmulate(const EmulateOptions& options, std::ostream& out, std::ostream& err) {
  options.Validate();
  hardware::ShutdownSignals signals;
  const datasets::LoadedHand hand = datasets::LoadHand(options.hand);
  RequireCanProtocol(hand, "--hand", "emulated");
  hardware::SocketCanOptions so;
  so.interface_name = options.can;
  so.Validate();
  std::unique_ptr<hardware::SocketCanBus> bus;
  try {
    bus = std::make_unique<hardware::SocketCanBus>(so);
  } catch (const std::system_error& e) {
    throw std::invalid_argument(std::string("--can '") + options.can + "': " + e.what());
  }
  hardware::AllegroEmulatorConfig ec;
  ec.device_id = options.device_id;
  const auto start = std::chrono::steady_clock::now();
  bool clean = false;

  if (options.scripted) {
    // A relaxed pose inside every joint's limits.
    hardware::AllegroJointArray q0{};
    const double pose[4] = {0.0, 0.4, 0.4, 0.4};
    for (int b = 0; b < 12; ++b) q0[b] = pose[b % 4];
    q0[12] = 0.8;
    q0[13] = q0[14] = q0[15] = 0.3;
    hardware::ScriptedAllegroPlant plant(q0);
    ec.substep_s = 0.001;
    hardware::AllegroEmulator emulator(bus.get(), &plant, ec);
    out << "emulating a scripted allegro-v4 (device " << options.device_id << ") on "
        << options.can << (options.duration_s > 0 ? " for " + std::to_string(options.duration_s) + " s" : "")
        << "\n" << std::flush;
    emulator.Run(options.duration_s, &signals.requested());
    clean = Summarise(emulator, out);
  } else {
    const datasets::LoadedObject object = datasets::LoadObject(options.object);
    model::GraspPlan plan;
    std::string plan_name;
    // Default: the built-in plan of this hand and object, else the planner's thumb–index
    // pinch from above (the request of the built-in glue-stick plan, datasets/plan_requests/).
    std::string plan_source = options.plan;
    if (plan_source.empty()) {
      const std::string builtin = std::string(datasets::kBuiltinPlanPrefix) + hand.name + "/" +
                                  object.name + "/2-finger-top";
      const std::vector<std::string> names = datasets::BuiltinPlanNames();
      if (std::find(names.begin(), names.end(), builtin) != names.end()) plan_source = builtin;
    }
    if (plan_source.empty()) {
      planner::PlanRequest request;
      request.fingers = planner::FingerForm::kTwo;
      request.approach = model::Approach::kTop;
      request.hand_asset = {hand.name, hand.sha256};
      request.object_asset = {object.name, object.sha256};
      request.planner_version = std::string("vsgrasp ") + VSG_VERSION;
      planner::PlanResult planned = planner::PlanGrasp(hand.hand, object.object, request);
      if (!planned.plan) {
        throw std::invalid_argument("--object '" + options.object + "': no built-in " + hand.name +
                                    " plan for it and the planner found none (" +
                                    std::string(planner::ToString(planned.status)) + ": " +
                                    planned.message + "); give --plan");
      }
      plan = std::move(*planned.plan);
      plan_name = "the planner's 2-finger grasp from above";
      out << "planned: " << planned.message << "\n";
    } else {
      datasets::LoadedPlan loaded = datasets::LoadPlan(plan_source);
      if (loaded.plan.hand.name != hand.name) {
        throw std::invalid_argument("plan '" + loaded.name + "' was made for hand '" +
                                    loaded.plan.hand.name + "', not '" + hand.name + "'");
      }
      datasets::CheckPlanAgainstHand(loaded.plan, hand.hand, loaded.name);
      if (loaded.plan.object.name != object.name) {
        err << "vsgrasp: emulate: warning: plan '" << loaded.name << "' was made for object '"
            << loaded.plan.object.name << "', the scene has '" << object.name << "'\n";
      }
      plan = std::move(loaded.plan);
      plan_name = loaded.name;
    }
    SimEmulatorConfig sc = SimEmulatorConfigFromPlan(plan, hand.hand);
    sc.emulator = ec;
    SimEmulator sim(bus.get(), hand.hand, object.object, sc);
    out << "emulating allegro-v4 (device " << options.device_id << ") on " << options.can
        << " backed by the Simbody plant: " << object.name << " on the table, the hand at the "
        << "grasp pose of " << plan_name << "\n" << std::flush;
    const auto end = options.duration_s > 0.0
                         ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(options.duration_s))
                         : std::chrono::steady_clock::time_point::max();
    bool lifted = false;
    double servo_on_wall_s = -1.0;
    while (!signals.requested().load() && std::chrono::steady_clock::now() < end) {
      sim.Run(0.05, &signals.requested());
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (servo_on_wall_s < 0.0 && sim.allegro_plant().started()) servo_on_wall_s = wall_s;
      if (!lifted && options.lift_after_s > 0.0 && sim.allegro_plant().started() &&
          sim.plant().time_s() >= options.lift_after_s) {
        sim.StartLift();
        lifted = true;
        out << "lift: " << 1000 * plan.arm.lift_height_m << " mm in " << plan.arm.lift_duration_s
            << " s\n" << std::flush;
      }
      if (sim.allegro_plant().diverged()) {
        err << "vsgrasp: emulate: the simulation diverged: " << sim.plant().last_error() << "\n";
        break;
      }
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    clean = Summarise(sim.emulator(), out) && !sim.allegro_plant().diverged();
    if (servo_on_wall_s >= 0.0) {
      const double real = wall_s - servo_on_wall_s;
      out << "simulation: " << sim.plant().time_s() << " s simulated in " << real
          << " s since servo on (" << (real > 0 ? sim.plant().time_s() / real : 0.0)
          << "x real time); object rise " << 1000 * sim.object_rise_m() << " mm, palm rise "
          << 1000 * sim.palm_rise_m() << " mm\n";
    }
  }
  if (signals.requested().load()) {
    out << "stopped by signal " << signals.signal_number() << "\n";
    return kExitInterrupted;
  }
  return clean ? kExitOk : kExitFailed;
}

void AddEmulateCommand(CLI::App& app, std::function<int()>& run) {
  auto options = std::make_shared<EmulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "emulate", "An emulated Allegro Hand V4 on a CAN interface, backed by the Simbody plant "
                 "(hand, arm, object on the table) or --scripted");
  sub->add_option("--hand", options->hand, "Hand to emulate (allegro-v4)");
  sub->add_option("--can", options->can, "CAN interface, e.g. vcan0")->required();
  sub->add_option("--object", options->object, "Simulated object: built-in name or mesh file");
  sub->add_option("--plan", options->plan,
                  "Plan whose grasp pose, preshape and object pose set the scene "
                  "(default: the Allegro pinch of the object)");
  sub->add_flag("--scripted", options->scripted, "Scripted plant (no simulation, no object)");
  sub->add_option("--duration-s", options->duration_s, "Stop after this long [s]; 0: until stopped");
  sub->add_option("--lift-after-s", options->lift_after_s,
                  "Lift the arm this long after the servo came on [s]; 0: never");
  sub->add_option("--device", options->device_id, "Allegro device id 0..3");
  sub->callback([options, &run] {
    run = [options] { return RunEmulate(*options, std::cout, std::cerr); };
  });
}

}  // namespace vsg::cli
