#include "hardware/can_bus.h"

namespace vsg::hardware {

const char* ToString(BusStatus status) noexcept { return kBusStatusNames.Name(status).data(); }

}  // namespace vsg::hardware
