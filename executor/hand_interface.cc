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

std::string_view ToString(HandIoStatus status) { return kHandIoStatusNames.Name(status); }

std::string_view ToString(HandFault fault) { return kHandFaultNames.Name(fault); }

}  // namespace vsg::executor
