#pragma once
/// @file
/// The SocketCAN transport: a raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one
/// interface, with receive filters, error frames, kernel receive timestamps and non-blocking
/// I/O; interface state and restart through libsocketcan (netlink) where permitted.
///
/// The bitrate is set outside the program (`ip link set can0 type can bitrate 1000000`).

#include <atomic>
#include <cstdint>
#include <string>

#include "hardware/can_bus.h"

namespace vsg::hardware {

/// Options of a raw CAN socket.
struct SocketCanOptions {
  std::string interface_name = "can0";  ///< Network interface to bind, e.g. "can0", "vcan0".
  CanNodeOptions node;                  ///< Filters, error frames, own frames.
  bool loopback = true;       ///< CAN_RAW_LOOPBACK: other sockets on this host (candump) see
                              ///< the frames we send.
  bool timestamps = true;     ///< SO_TIMESTAMPNS kernel receive timestamps (else read the clock
                              ///< when the frame is taken from the socket).
  /// Throws std::invalid_argument for an empty name or one longer than 15 characters, or one
  /// containing '/' or white space; or more than 512 filters.
  void Validate() const;
};

/// True when this kernel offers raw CAN sockets; otherwise false and `*why` (if given) says
/// what failed (e.g. "socket(PF_CAN, SOCK_RAW, CAN_RAW): Address family not supported by
/// protocol"). @note not real-time safe
[[nodiscard]] bool SocketCanAvailable(std::string* why = nullptr);

/// A raw CAN socket bound to one interface.
class SocketCanBus final : public CanBus {
 public:
  /// Opens and binds the socket. Throws std::invalid_argument for invalid options and
  /// std::system_error when the kernel has no CAN, the interface does not exist or the socket
  /// cannot be configured; the message names the interface and the failing call.
  explicit SocketCanBus(const SocketCanOptions& options);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Writes one frame without blocking: kTxQueueFull when the queue is full (ENOBUFS, EAGAIN),
  /// kBusOff / kNetworkDown when the interface is bus-off or down. @note real-time safe
  [[nodiscard]] BusStatus Send(const CanFrame& frame) noexcept override;
  /// Reads one frame, waiting up to timeout_ns with ppoll; decodes error frames into health()
  /// (bus-off, error-passive, …) and returns them too. A signal ends the wait early with
  /// kTimeout, so a loop sees its shutdown flag. @note real-time safe
  [[nodiscard]] BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept override;
  /// Call from the receiving thread (the receive-side fields are not synchronised).
  [[nodiscard]] BusHealth health() const noexcept override;
  [[nodiscard]] const char* interface_name() const noexcept override {
    return options_.interface_name.c_str();
  }
  /// Restarts the controller through libsocketcan (needs CAP_NET_ADMIN): kNotPermitted
  /// without it, kUnsupported on an interface without CAN netlink state (vcan).
  /// @note not real-time safe
  [[nodiscard]] BusStatus Restart() noexcept override;

  /// The socket's file descriptor (for an outer poll loop).
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  SocketCanOptions options_;
  int fd_ = -1;
  BusHealth health_;                       // receive side: owned by the receiving thread
  std::atomic<uint64_t> tx_failed_{0};     // send side
  std::atomic<CanErrorState> state_{CanErrorState::kActive};  // written by Receive, read by Send
};

/// State of a CAN network interface as netlink reports it.
struct CanInterfaceState {
  BusStatus status = BusStatus::kUnsupported;  ///< kOk when the fields below are valid.
  CanErrorState state = CanErrorState::kActive;
  bool stopped = false;         ///< The controller is stopped (interface down) or sleeping.
  uint32_t bitrate = 0;         ///< [bit/s], 0 when the interface does not report it.
  bool has_counters = false;    ///< tx/rx error counters valid.
  uint16_t tx_error_count = 0;
  uint16_t rx_error_count = 0;
};

/// Reads the state, bitrate and error counters of a CAN interface through libsocketcan.
/// kUnsupported for interfaces without CAN netlink data (vcan), kIoError if it does not exist.
/// @note not real-time safe
[[nodiscard]] CanInterfaceState QueryCanInterface(const std::string& interface_name) noexcept;

/// Restarts a bus-off CAN controller through libsocketcan. @note not real-time safe
[[nodiscard]] BusStatus RestartCanInterface(const std::string& interface_name) noexcept;

}  // namespace vsg::hardware
