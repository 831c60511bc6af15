#include "executor/hand_interface.h"

namespace vsg::executor {

HandState MakeHandState(int num_coordinates, TorqueSensing kind) {
  HandState s;
  s.q.setZero(num_coordinates);
  s.qd.setZero(num_coordinates);
  s.tau_measured.setZero(num_coordinates);
  s.tau_kind = kind;
  s.valid = false;
  return s;
}

std::string_view ToString(HandIoStatus status) {
  switch (status) {
    case HandIoStatus::kOk:
      return "ok";
    case HandIoStatus::kNoNewSample:
      return "no_new_sample";
    case HandIoStatus::kInactive:
      return "inactive";
    case HandIoStatus::kRejected:
      return "rejected";
    case HandIoStatus::kFault:
      return "fault";
  }
  return "unknown";
}

std::string_view ToString(HandFault fault) {
  switch (fault) {
    case HandFault::kNone:
      return "none";
    case HandFault::kCommunication:
      return "communication";
    case HandFault::kJointLimit:
      return "joint_limit";
    case HandFault::kTorqueLimit:
      return "torque_limit";
    case HandFault::kOverTemperature:
      return "over_temperature";
    case HandFault::kEmergencyStop:
      return "emergency_stop";
    case HandFault::kInternal:
      return "internal";
  }
  return "unknown";
}

}  // namespace vsg::executor
