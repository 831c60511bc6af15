#include "hardware/hand_protocol.h"

namespace vsg::hardware {

const char* ToString(HandMessageKind kind) noexcept {
  return kHandMessageKindNames.Name(kind).data();
}

}  // namespace vsg::hardware
