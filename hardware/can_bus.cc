#include "hardware/can_bus.h"

namespace vsg::hardware {

const char* ToString(BusStatus status) noexcept {
  switch (status) {
    case BusStatus::kOk: return "ok";
    case BusStatus::kTimeout: return "timeout";
    case BusStatus::kTxQueueFull: return "transmit queue full";
    case BusStatus::kBusOff: return "bus-off";
    case BusStatus::kNetworkDown: return "network interface down";
    case BusStatus::kInvalidFrame: return "invalid frame";
    case BusStatus::kClosed: return "closed";
    case BusStatus::kIoError: return "I/O error";
    case BusStatus::kNotPermitted: return "operation not permitted";
    case BusStatus::kUnsupported: return "not supported by the interface";
    case BusStatus::kNoDevice: return "the interface vanished (no such device)";
  }
  return "unknown bus status";
}

}  // namespace vsg::hardware
