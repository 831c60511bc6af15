#pragma once
/// @file
/// The `vsgrasp` subcommands as functions, so tests can run them without a process.
/// Flags are parsed in main.cc (the only place that parses flags); each Run* function gets
/// typed options, writes to `out`/`err` and returns an exit code.

#include <ostream>
#include <optional>
#include <string>

namespace vsg::cli {

/// Exit codes of the `vsgrasp` command (README "Exit codes").
enum ExitCode : int {
  kExitOk = 0,          ///< success
  kExitInternal = 1,    ///< a bug: an unexpected exception
  kExitUsage = 2,       ///< bad command line (unknown flag, missing argument, bad flag value)
  kExitBadInput = 3,    ///< a bad input file or value (message names file, element and rule)
  kExitFailed = 4,      ///< the job ran but did not succeed (e.g. a grasp failed, a fault)
  kExitInterrupted = 130,  ///< stopped by SIGINT/SIGTERM after a clean shutdown
};

/// Where a command writes.
struct Io {
  std::ostream& out;
  std::ostream& err;
};

int RunHands(bool json, Io io);
int RunObjects(bool json, Io io);

/// Options of `vsgrasp inspect`.
struct InspectOptions {
  std::string target;   ///< a built-in hand or object name, a .urdf file or a mesh file
  std::string joints;   ///< "NAME=RAD,NAME=RAD" (hands only); others at 0 clamped to limits
  bool repair{false};   ///< meshes: merge coincident vertices and re-orient before validating
  std::optional<double> mass_kg;      ///< objects: scale mass properties to this mass ...
  double density_kg_per_m3{500.0};    ///< ... else use this density (mesh files)
  bool json{false};
};
int RunInspect(const InspectOptions& options, Io io);

/// `vsgrasp demo`: the main job on the built-in default hand and object.
int RunDemo(bool json, Io io);

/// Options of `vsgrasp can-replay`.
struct CanReplayOptions {
  std::string log_path;  ///< a candump -l log (candump -l, or a session the driver recorded)
  int device_id{0};      ///< Allegro device id 0..3
  bool list{false};      ///< print every frame as a decoded message
};
/// Replays a CAN log through the Allegro V4 codec and prints a summary; kExitFailed when the
/// session has over-cap torque, a status fault, or does not end with servo off.
int RunCanReplay(const CanReplayOptions& options, Io io);

}  // namespace vsg::cli
