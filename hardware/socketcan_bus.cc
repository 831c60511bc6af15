#include "hardware/socketcan_bus.h"

#include <fcntl.h>
#include <libsocketcan.h>
#include <linux/can.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace vsg::hardware {
namespace internal {
namespace {

[[noreturn]] void ThrowErrno(const std::string& interface_name, const char* call) {
  const int err = errno;
  throw std::system_error(err, std::generic_category(),
                          "SocketCAN interface '" + interface_name + "': " + call);
}

int64_t WallNow() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

can_frame ToKernel(const CanFrame& f) noexcept {
  can_frame k{};
  if (f.error) {
    k.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (f.extended) {
    k.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    k.can_id = f.id & CAN_SFF_MASK;
  }
  if (f.rtr) k.can_id |= CAN_RTR_FLAG;
  k.len = f.dlc;
  if (!f.rtr) std::memcpy(k.data, f.data.data(), f.dlc);
  return k;
}

CanFrame FromKernel(const can_frame& k) noexcept {
  CanFrame f;
  f.error = (k.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (k.can_id & CAN_EFF_FLAG) != 0;
  f.rtr = !f.error && (k.can_id & CAN_RTR_FLAG) != 0;
  if (f.error) {
    f.id = k.can_id & CAN_ERR_MASK;
  } else {
    f.id = k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  }
  f.dlc = k.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : k.len;
  if (!f.rtr) std::memcpy(f.data.data(), k.data, f.dlc);
  return f;
}

CanErrorState FromNetlinkState(int s, bool* stopped) noexcept {
  *stopped = false;
  switch (s) {
    case CAN_STATE_ERROR_ACTIVE: return CanErrorState::kActive;
    case CAN_STATE_ERROR_WARNING: return CanErrorState::kWarning;
    case CAN_STATE_ERROR_PASSIVE: return CanErrorState::kPassive;
    case CAN_STATE_BUS_OFF: return CanErrorState::kBusOff;
    default: *stopped = true; return CanErrorState::kActive;  // stopped / sleeping
  }
}

}  // namespace
}  // namespace internal

void SocketCanOptions::Validate() const {
  if (interface_name.empty() || interface_name.size() >= IFNAMSIZ) {
    throw std::invalid_argument("SocketCanOptions.interface_name '" + interface_name +
                                "': must have 1.." + std::to_string(IFNAMSIZ - 1) +
                                " characters");
  }
  for (char c : interface_name) {
    if (c == '/' || std::isspace(static_cast<unsigned char>(c)) != 0) {
      throw std::invalid_argument("SocketCanOptions.interface_name '" + interface_name +
                                  "': must not contain '/' or white space");
    }
  }
  if (node.filters.size() > 512) {
    throw std::invalid_argument("SocketCanOptions.node.filters: " +
                                std::to_string(node.filters.size()) +
                                " filters, at most 512 are supported");
  }
}

bool SocketCanAvailable(std::string* why) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (why != nullptr) {
      *why = std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW): ") + std::strerror(errno);
    }
    return false;
  }
  close(fd);
  return true;
}

SocketCanBus::SocketCanBus(const SocketCanOptions& options) : options_(options) {
  options_.Validate();
  const std::string& name = options_.interface_name;
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) internal::ThrowErrno(name, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  try {
    const unsigned index = if_nametoindex(name.c_str());
    if (index == 0) internal::ThrowErrno(name, "no such network interface (if_nametoindex)");

    if (!options_.node.filters.empty()) {
      std::vector<can_filter> k(options_.node.filters.size());
      for (size_t i = 0; i < k.size(); ++i) {
        const CanFilter& f = options_.node.filters[i];
        // The frame format always takes part in the match; RTR frames pass like data frames.
        k[i].can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
        k[i].can_mask = (f.mask & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG;
      }
      if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(),
                     static_cast<socklen_t>(k.size() * sizeof(can_filter))) != 0) {
        internal::ThrowErrno(name, "setsockopt(CAN_RAW_FILTER)");
      }
    }
    const can_err_mask_t err_mask = options_.node.error_frames ? CAN_ERR_MASK : 0;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
      internal::ThrowErrno(name, "setsockopt(CAN_RAW_ERR_FILTER)");
    }
    const int loopback = options_.loopback ? 1 : 0;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof loopback) != 0) {
      internal::ThrowErrno(name, "setsockopt(CAN_RAW_LOOPBACK)");
    }
    const int own = options_.node.receive_own ? 1 : 0;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) != 0) {
      internal::ThrowErrno(name, "setsockopt(CAN_RAW_RECV_OWN_MSGS)");
    }
    if (options_.timestamps) {
      const int on = 1;
      if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
        internal::ThrowErrno(name, "setsockopt(SO_TIMESTAMPNS)");
      }
    }
    const int ovfl = 1;  // report the kernel's drop count with every frame
    if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &ovfl, sizeof ovfl) != 0) {
      internal::ThrowErrno(name, "setsockopt(SO_RXQ_OVFL)");
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      internal::ThrowErrno(name, "bind");
    }
  } catch (...) {
    close(fd_);
    fd_ = -1;
    throw;
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) close(fd_);
}

BusHealth SocketCanBus::health() const noexcept {
  BusHealth h = health_;
  h.tx_failed = tx_failed_.load(std::memory_order_relaxed);
  h.state = state_.load(std::memory_order_relaxed);
  return h;
}

BusStatus SocketCanBus::Send(const CanFrame& frame) noexcept {
  if (fd_ < 0) return BusStatus::kClosed;
  if (!IsWellFormed(frame) || frame.error) {
    tx_failed_.fetch_add(1, std::memory_order_relaxed);
    return BusStatus::kInvalidFrame;
  }
  const can_frame k = internal::ToKernel(frame);
  const ssize_t n = write(fd_, &k, sizeof k);
  if (n == static_cast<ssize_t>(sizeof k)) return BusStatus::kOk;
  tx_failed_.fetch_add(1, std::memory_order_relaxed);
  if (n >= 0) return BusStatus::kIoError;
  switch (errno) {
    case EAGAIN:
    case ENOBUFS: return BusStatus::kTxQueueFull;
    case ENETDOWN:
      return state_.load(std::memory_order_relaxed) == CanErrorState::kBusOff
                 ? BusStatus::kBusOff
                 : BusStatus::kNetworkDown;
    case ENODEV:
    case ENXIO: return BusStatus::kNoDevice;
    default: return BusStatus::kIoError;
  }
}

namespace internal {
namespace {
BusStatus ReceiveErrno(int err) noexcept {
  if (err == ENETDOWN) return BusStatus::kNetworkDown;
  if (err == ENODEV || err == ENXIO) return BusStatus::kNoDevice;
  return BusStatus::kIoError;
}
}  // namespace
}  // namespace internal

BusStatus SocketCanBus::Receive(CanFrame* frame, int64_t timeout_ns) noexcept {
  if (fd_ < 0) return BusStatus::kClosed;
  can_frame k{};
  iovec iov{&k, sizeof k};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  auto read_once = [&]() {
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    ssize_t r = 0;
    do {
      r = recvmsg(fd_, &msg, MSG_DONTWAIT);
    } while (r < 0 && errno == EINTR);
    return r;
  };
  ssize_t n = read_once();
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      return internal::ReceiveErrno(errno);
    }
    if (timeout_ns <= 0) return BusStatus::kTimeout;
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
                      static_cast<long>(timeout_ns % 1'000'000'000)};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r == 0 || (r < 0 && errno == EINTR)) return BusStatus::kTimeout;
    if (r < 0) return BusStatus::kIoError;
    n = read_once();
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return BusStatus::kTimeout;
      return internal::ReceiveErrno(errno);
    }
  }
  if (n != static_cast<ssize_t>(sizeof k)) return BusStatus::kIoError;
  *frame = internal::FromKernel(k);
  frame->timestamp_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      frame->timestamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      uint32_t dropped = 0;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
      health_.rx_dropped = dropped;
    }
  }
  if (frame->timestamp_ns == 0) frame->timestamp_ns = internal::WallNow();
  if (frame->error) {
    ++health_.error_frames;
    const CanErrorInfo info = DecodeErrorFrame(*frame);
    if (info.has_state) state_.store(info.state, std::memory_order_relaxed);
    if (info.has_counters) {
      health_.tx_error_count = info.tx_error_count;
      health_.rx_error_count = info.rx_error_count;
    }
  }
  return BusStatus::kOk;
}

BusStatus SocketCanBus::Restart() noexcept {
  const BusStatus s = RestartCanInterface(options_.interface_name);
  if (s == BusStatus::kOk) state_.store(CanErrorState::kActive, std::memory_order_relaxed);
  return s;
}

CanInterfaceState QueryCanInterface(const std::string& interface_name) noexcept {
  CanInterfaceState out;
  if (if_nametoindex(interface_name.c_str()) == 0) {
    out.status = BusStatus::kIoError;
    return out;
  }
  int state = 0;
  if (can_get_state(interface_name.c_str(), &state) != 0) {
    out.status = BusStatus::kUnsupported;  // no CAN netlink data: vcan, or not a CAN device
    return out;
  }
  out.status = BusStatus::kOk;
  out.state = internal::FromNetlinkState(state, &out.stopped);
  can_bittiming bt{};
  if (can_get_bittiming(interface_name.c_str(), &bt) == 0) out.bitrate = bt.bitrate;
  can_berr_counter bc{};
  if (can_get_berr_counter(interface_name.c_str(), &bc) == 0) {
    out.has_counters = true;
    out.tx_error_count = bc.txerr;
    out.rx_error_count = bc.rxerr;
  }
  return out;
}

BusStatus RestartCanInterface(const std::string& interface_name) noexcept {
  const CanInterfaceState s = QueryCanInterface(interface_name);
  if (s.status != BusStatus::kOk) return s.status;
  if (s.state != CanErrorState::kBusOff) return BusStatus::kOk;  // nothing to restart
  errno = 0;
  if (can_do_restart(interface_name.c_str()) == 0) return BusStatus::kOk;
  if (errno == EPERM || errno == EACCES || geteuid() != 0) return BusStatus::kNotPermitted;
  return BusStatus::kIoError;
}

}  // namespace vsg::hardware
