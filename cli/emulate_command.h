#pragma once
/// @file
/// `vsgrasp emulate --hand allegro-v4 --can IFACE [--object NAME] [--plan PLAN] [--scripted]
/// [--duration-s T] [--lift-after-s T] [--device N]`: an emulated Allegro Hand V4 on a CAN
/// interface (a vcan for tests and demos), answering a driver like the real hand: information,
/// serial and status replies, position frames at the requested period (333 Hz), servo on/off,
/// torque frames applied to a plant.
///
/// The plant is by default the Simbody simulation (cli/sim_emulator.h): the built-in Allegro on
/// the simulated arm, at the grasp pose of --plan (default: the built-in plan
/// builtin:allegro-v4/OBJECT/2-finger-top, else the planner's 2-finger grasp from above of the
/// object), the fingers at its preshape, the object standing
/// on the table where the plan expects it. --lift-after-s lifts the arm by the plan's lift
/// height that long after the servo first came on. The simulation must keep up with real time
/// for a driver to accept it; the summary says how far behind it fell. --scripted uses the
/// scripted plant instead (sixteen independent joints, no object: cheap enough for qemu).
///
/// Runs until --duration-s passed (0: until SIGINT/SIGTERM). Exit 0 when nobody wrote the
/// hand's memory, no torque arrived with the servo off and the servo is off at the end; 4
/// otherwise; 130 when stopped by a signal (with the same checks printed).

#include <functional>
#include <ostream>
#include <string>

namespace CLI {
class App;
}

namespace vsg::cli {

/// Options of `vsgrasp emulate`.
struct EmulateOptions {
  std::string hand = "allegro-v4";
  std::string can;
  std::string object = "glue-stick";  ///< the simulated object (built-in name or mesh file)
  std::string plan;                   ///< the scene's plan; empty: built-in or planned
  bool scripted = false;
  double duration_s = 0.0;      ///< ≥ 0, 0 = until stopped
  double lift_after_s = 0.0;    ///< ≥ 0, 0 = never lift
  int device_id = 0;
  /// Throws std::invalid_argument naming the flag.
  void Validate() const;
};

/// Runs the command (see the file comment). Throws std::invalid_argument for bad input.
int RunEmulate(const EmulateOptions& options, std::ostream& out, std::ostream& err);

/// Registers `emulate` on `app`; its callback sets `run`.
void AddEmulateCommand(CLI::App& app, std::function<int()>& run);

}  // namespace vsg::cli
