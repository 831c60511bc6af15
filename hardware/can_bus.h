#pragma once
/// @file
/// The CAN bus interface every transport implements: the SocketCAN raw socket
/// (socketcan_bus.h) and the in-process bus for tests (in_process_bus.h).

#include <cstdint>
#include <vector>

#include "hardware/can_frame.h"

namespace vsg::hardware {

/// Outcome of a bus operation.
enum class BusStatus : uint8_t {
  kOk,
  kTimeout,       ///< Receive: no frame within the timeout.
  kTxQueueFull,   ///< Send: the transmit queue is full (ENOBUFS/EAGAIN); nothing was sent.
  kBusOff,        ///< The controller is bus-off; nothing can be sent until it restarts.
  kNetworkDown,   ///< The interface is down (ENETDOWN).
  kInvalidFrame,  ///< Send: the frame is not well formed (see IsWellFormed).
  kClosed,        ///< The bus or socket is closed.
  kIoError,       ///< Any other system error.
  kNotPermitted,  ///< The operation needs privileges the process lacks (restart, state).
  kUnsupported,   ///< The interface does not offer the operation (e.g. vcan has no state).
  kNoDevice,      ///< The interface vanished (ENODEV, ENXIO): the socket must be reopened.
};
/// The names of BusStatus in logs and messages (model/enum_names.h).
inline constexpr auto kBusStatusNames = model::MakeEnumTable<BusStatus>({
    {BusStatus::kOk, "ok"},
    {BusStatus::kTimeout, "timeout"},
    {BusStatus::kTxQueueFull, "transmit queue full"},
    {BusStatus::kBusOff, "bus-off"},
    {BusStatus::kNetworkDown, "network interface down"},
    {BusStatus::kInvalidFrame, "invalid frame"},
    {BusStatus::kClosed, "closed"},
    {BusStatus::kIoError, "I/O error"},
    {BusStatus::kNotPermitted, "operation not permitted"},
    {BusStatus::kUnsupported, "not supported by the interface"},
    {BusStatus::kNoDevice, "the interface vanished (no such device)"},
});

/// Name of a status ("ok", "timeout", "bus-off", …) (a name of the table: a literal, so
/// null-terminated; "unknown" outside the enumeration).
/// @note real-time safe
[[nodiscard]] const char* ToString(BusStatus status) noexcept;

/// Options of one node (socket) on a bus.
struct CanNodeOptions {
  /// Receive filters; a frame passes when any filter matches. Empty: receive every frame.
  std::vector<CanFilter> filters;
  /// Deliver error frames (bus-off, error-passive, …) to Receive.
  bool error_frames = true;
  /// Also receive the frames this node sends (CAN_RAW_RECV_OWN_MSGS).
  bool receive_own = false;
};

/// What a node knows about the health of its bus.
struct BusHealth {
  CanErrorState state = CanErrorState::kActive;  ///< Latest known fault-confinement state.
  uint64_t error_frames = 0;   ///< Error frames received.
  uint64_t rx_dropped = 0;     ///< Frames lost before Receive (queue or kernel overflow).
  uint64_t tx_failed = 0;      ///< Sends that did not put the frame on the bus.
  uint8_t tx_error_count = 0;  ///< Latest controller TX error counter (when reported).
  uint8_t rx_error_count = 0;  ///< Latest controller RX error counter (when reported).
};

/// One node on a CAN bus. Send and Receive may be called from different threads; each of
/// them from one thread at a time.
class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Queues one frame for transmission without blocking. @note real-time safe
  [[nodiscard]] virtual BusStatus Send(const CanFrame& frame) noexcept = 0;

  /// Receives one frame that passed the node's filters (or an error frame), waiting at most
  /// timeout_ns (0: do not wait). The frame carries its receive timestamp. An error frame
  /// also updates health(). @note real-time safe (poll-based, no allocation)
  [[nodiscard]] virtual BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept = 0;

  /// The node's view of the bus health. @note real-time safe
  [[nodiscard]] virtual BusHealth health() const noexcept = 0;

  /// Interface name, e.g. "can0" (used in candump logs). @note real-time safe
  [[nodiscard]] virtual const char* interface_name() const noexcept = 0;

  /// Restarts a bus-off controller where permitted and resets the known state to
  /// error-active on success. @note not real-time safe
  [[nodiscard]] virtual BusStatus Restart() noexcept = 0;
};

}  // namespace vsg::hardware
