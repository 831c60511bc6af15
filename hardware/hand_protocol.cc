#include "hardware/hand_protocol.h"

namespace vsg::hardware {

const char* ToString(HandMessageKind kind) noexcept {
  switch (kind) {
    case HandMessageKind::kJointPositions: return "joint positions";
    case HandMessageKind::kStatus: return "status";
    case HandMessageKind::kTemperatures: return "temperatures";
    case HandMessageKind::kIdentity: return "identity";
    case HandMessageKind::kSerial: return "serial";
    case HandMessageKind::kIgnored: return "ignored";
    case HandMessageKind::kHostCommand: return "host command";
    case HandMessageKind::kOtherDevice: return "other device";
    case HandMessageKind::kUnknown: return "unknown";
    case HandMessageKind::kMalformed: return "malformed";
  }
  return "?";
}

}  // namespace vsg::hardware
