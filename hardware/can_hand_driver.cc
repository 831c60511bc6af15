#include "hardware/can_hand_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hardware/can_log.h"
#include "model/validate.h"

namespace vsg::hardware {
namespace internal {
namespace {

int64_t Ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

std::string FrameText(const CanFrame& f) {
  char buf[kCandumpLineMax];
  CanFrame g = f;
  g.timestamp_ns = 0;
  const size_t n = FormatCandumpLine(g, "x", buf);
  // Drop the "(0000000000.000000) x " prefix: keep "id#data".
  return n > 22 ? std::string(buf + 22, n - 22) : std::string("?");
}

}  // namespace
}  // namespace internal

const char* ToString(DriverState state) noexcept { return kDriverStateNames.Name(state).data(); }

void CanHandDriverConfig::Validate(const char* prefix) const {
  const std::string p = prefix;
  observer.Validate();
  model::RequirePositive(prefix, "cycle_deadline_s", cycle_deadline_s);
  model::RequirePositive(prefix, "watchdog_timeout_s", watchdog_timeout_s);
  model::RequirePositive(prefix, "info_timeout_s", info_timeout_s);
  model::RequirePositive(prefix, "startup_timeout_s", startup_timeout_s);
  model::RequirePositive(prefix, "velocity_cutoff_Hz", velocity_cutoff_Hz);
  model::RequirePositive(prefix, "max_plausible_speed_rad_per_s", max_plausible_speed_rad_per_s);
  model::RequirePositive(prefix, "max_temperature_C", max_temperature_C);
  if (watchdog_timeout_s < cycle_deadline_s) {
    throw std::invalid_argument(p + ".watchdog_timeout_s (" + std::to_string(watchdog_timeout_s) +
                                ") must not be shorter than cycle_deadline_s (" +
                                std::to_string(cycle_deadline_s) + ")");
  }
  if (!std::isfinite(status_poll_period_s) || status_poll_period_s < 0.0) {
    throw std::invalid_argument(p + ".status_poll_period_s must be finite, ≥ 0");
  }
  if (max_consecutive_tx_failures < 1) {
    throw std::invalid_argument(p + ".max_consecutive_tx_failures must be ≥ 1");
  }
  if (max_unknown_frames_per_s < 0) {
    throw std::invalid_argument(p + ".max_unknown_frames_per_s = " +
                                std::to_string(max_unknown_frames_per_s) +
                                ": must be ≥ 0 (0: count only)");
  }
  if (!g_H.allFinite()) throw std::invalid_argument(p + ".g_H must be finite");
}

CanHandDriver::CanHandDriver(CanBus* bus, const model::Hand& hand,
                             std::unique_ptr<HandProtocol> protocol, CanHandDriverConfig config,
                             const Clock* clock, std::function<void(const std::string&)> log,
                             const char* config_name)
    : bus_(bus),
      hand_(&hand),
      protocol_(std::move(protocol)),
      config_((config.Validate(config_name), std::move(config))),
      clock_(clock),
      log_(std::move(log)),
      velocity_(hand.num_coordinates(), config_.velocity_cutoff_Hz),
      observer_(hand, config_.observer) {
  const std::string cfg = config_name;
  if (bus_ == nullptr || clock_ == nullptr || protocol_ == nullptr) {
    throw std::invalid_argument("CanHandDriver: bus, protocol and clock must not be null");
  }
  groups_ = protocol_->groups();
  per_group_ = protocol_->joints_per_group();
  joints_ = groups_ * per_group_;
  if (groups_ < 1 || groups_ > kMaxProtocolGroups || per_group_ < 1 ||
      per_group_ > kMaxJointsPerGroup || joints_ > model::kMaxHandDofs) {
    throw std::invalid_argument(std::string("CanHandDriver: protocol '") + protocol_->name() +
                                "' declares " + std::to_string(groups_) + " groups of " +
                                std::to_string(per_group_) + " joints, beyond what it supports");
  }
  if (hand.num_coordinates() != joints_) {
    throw std::invalid_argument("CanHandDriver: hand '" + hand.name() + "' has " +
                                std::to_string(hand.num_coordinates()) + " coordinates, the " +
                                protocol_->name() + " protocol has " + std::to_string(joints_));
  }
  if (config_.joint_names.empty()) {
    for (int b = 0; b < joints_; ++b) config_.joint_names.push_back(protocol_->default_joint_name(b));
  }
  if (static_cast<int>(config_.joint_names.size()) != joints_) {
    throw std::invalid_argument(cfg + ".joint_names: " +
                                std::to_string(config_.joint_names.size()) + " names, the " +
                                protocol_->name() + " protocol has " + std::to_string(joints_) +
                                " joints");
  }
  std::array<bool, model::kMaxHandDofs> used{};
  for (int b = 0; b < joints_; ++b) {
    const auto k = hand.FindCoordinate(config_.joint_names[b]);
    if (!k) {
      throw std::invalid_argument(cfg + ".joint_names[" + std::to_string(b) + "] = '" +
                                  config_.joint_names[b] + "': hand '" + hand.name() +
                                  "' has no actuated joint of that name");
    }
    if (used[*k]) {
      throw std::invalid_argument(cfg + ".joint_names[" + std::to_string(b) + "] = '" +
                                  config_.joint_names[b] + "' is used twice");
    }
    used[*k] = true;
    coordinate_[b] = *k;
  }
  // Conservative limits from the model and the protocol's caps; never from a reply.
  const int n = joints_;
  limits_.lower_rad = hand.lower_limits();
  limits_.upper_rad = hand.upper_limits();
  limits_.effort_N_m.setZero(n);
  limits_.velocity_rad_per_s.setZero(n);
  for (int b = 0; b < n; ++b) {
    const int k = coordinate_[b];
    const double cap_Nm = protocol_->max_torque_N_m(b);
    const double model_Nm = hand.effort_limits()[k];
    limits_.effort_N_m[k] = model_Nm > 0.0 ? std::min(cap_Nm, model_Nm) : cap_Nm;
  }
  q_.setZero(n);
  tau_applied_.setZero(n);
  activation_q_.setZero(n);
}

CanHandDriver::~CanHandDriver() { Close(); }

std::string CanHandDriver::serial_text() const {
  if (!has_serial_) return "";
  return std::string(serial_.data(), std::find(serial_.begin(), serial_.end(), '\0'));
}

void CanHandDriver::Log(const std::string& line) const noexcept {
  if (!log_) return;
  try {
    log_(std::string(bus_->interface_name()) + ": " + line);
  } catch (...) {
    // Logging must never take the driver down (it runs in Close() and shutdown paths).
  }
}

void CanHandDriver::PumpFor(double seconds, const std::function<bool()>& done) {
  const int64_t end = clock_->now_ns() + internal::Ns(seconds);
  // Also bounded in real time, whatever the driver's clock does.
  const auto real_end = std::chrono::steady_clock::now() +
                        std::chrono::nanoseconds(internal::Ns(seconds) + 1'000'000'000);
  while (!done()) {
    const int64_t left = end - clock_->now_ns();
    if (left <= 0 || std::chrono::steady_clock::now() > real_end) return;
    CanFrame f;
    const BusStatus s = bus_->Receive(&f, std::min<int64_t>(left, 10'000'000));
    if (s == BusStatus::kOk) {
      Process(f);
    } else if (s != BusStatus::kTimeout) {
      return;
    }
  }
}

LifecycleResult CanHandDriver::Configure() {
  if (state_ != DriverState::kUnconfigured && state_ != DriverState::kInactive) {
    return {false, std::string("configure: not allowed in state ") + ToString(state_)};
  }
  CanFrame f;
  int flushed = 0;
  while (bus_->Receive(&f, 0) == BusStatus::kOk) ++flushed;
  const BusHealth h = bus_->health();
  if (h.state >= CanErrorState::kPassive) {
    return {false, std::string("configure: the bus is ") + ToString(h.state)};
  }
  if (const BusStatus s = bus_->Send(protocol_->EncodeServo(false)); s != BusStatus::kOk) {
    ++stats_.tx_failures;
    return {false, std::string("configure: ") + bus_->interface_name() +
                       ": cannot send servo off: " + ToString(s) + " (is the interface up?)"};
  }
  servo_on_ = false;
  CanFrame req;
  const bool asks_identity = protocol_->EncodeIdentityRequest(&req);
  if (asks_identity) (void)SendFrame(req);
  const bool asks_serial = protocol_->EncodeSerialRequest(&req);
  if (asks_serial) (void)SendFrame(req);
  PumpFor(config_.info_timeout_s, [&] {
    return (has_identity_ || !asks_identity) && (has_serial_ || !asks_serial);
  });
  if (state_ == DriverState::kFault) return {false, std::string("configure: ") + fault_reason_};
  state_ = DriverState::kInactive;
  std::string msg = "configured (flushed " + std::to_string(flushed) + " frames); ";
  if (has_identity_) {
    msg += "hardware " + std::to_string(identity_.hardware_version) + ", firmware " +
           std::to_string(identity_.firmware_version) + ", " +
           (identity_.left_hand ? "left" : "right") + " hand, " + protocol_->board_name() + " " +
           std::to_string(static_cast<int>(identity_.board_temperature_C)) + " C";
  } else if (asks_identity) {
    msg += std::string("no ") + protocol_->identity_name();
  } else {
    msg += std::string("the ") + protocol_->name() + " protocol has no identity request";
  }
  if (asks_serial) msg += has_serial_ ? ", serial '" + serial_text() + "'" : ", no serial reply";
  msg += "; torque caps are the configured ones either way";
  Log(msg);
  return {true, msg};
}

LifecycleResult CanHandDriver::Activate() {
  if (state_ != DriverState::kInactive) {
    return {false, std::string("activate: not allowed in state ") + ToString(state_)};
  }
  fresh_.fill(false);
  seen_.fill(false);
  velocity_.Reset();
  observer_.Reset();
  if (!SendFrame(protocol_->EncodeStreams(true, config_.temperature_period_ms))) {
    return {false, "activate: cannot send the periodic-read request"};
  }
  PumpFor(config_.startup_timeout_s, [this] {
    return state_ == DriverState::kFault ||
           std::all_of(seen_.begin(), seen_.begin() + groups_, [](bool b) { return b; });
  });
  if (state_ == DriverState::kFault) return {false, std::string("activate: ") + fault_reason_};
  std::string missing;
  for (int g = 0; g < groups_; ++g) {
    if (!seen_[g]) missing += std::string(missing.empty() ? "" : ", ") + protocol_->group_name(g);
  }
  if (!missing.empty()) {
    (void)SendFrame(protocol_->EncodeStreams(false, 0));
    const std::string msg = "activate: no position frames from " + missing + " within " +
                            std::to_string(config_.startup_timeout_s) + " s";
    Log(msg);
    return {false, msg};
  }
  if (!SendZeroTorque() || !SendFrame(protocol_->EncodeServo(true))) {
    return {false, "activate: cannot send zero torque and servo on"};
  }
  servo_on_ = true;
  tau_applied_.setZero();
  activation_q_ = q_;
  const int64_t now = clock_->now_ns();
  cycle_start_ns_ = now;
  last_sample_ns_ = 0;
  last_status_request_ns_ = now;
  last_frame_ns_.fill(now);
  fresh_.fill(false);
  consecutive_tx_failures_ = 0;
  state_ = DriverState::kActive;
  char period[32];
  std::snprintf(period, sizeof period, "%g", protocol_->position_period_s() * 1e3);
  Log(std::string("active: position frames every ") + period +
      " ms, servo on, holding the current pose");
  return {true, "active"};
}

LifecycleResult CanHandDriver::Deactivate() {
  if (state_ != DriverState::kActive && state_ != DriverState::kFault) {
    return {false, std::string("deactivate: not allowed in state ") + ToString(state_)};
  }
  const bool sent = SendZeroTorque() & SendFrame(protocol_->EncodeServo(false));
  servo_on_ = false;
  tau_applied_.setZero();
  if (state_ == DriverState::kActive) state_ = DriverState::kInactive;
  Log(sent ? "deactivated: zero torque, servo off" : "deactivate: the bus refused a frame");
  return {sent, sent ? "inactive" : "deactivate: zero torque or servo off not sent"};
}

void CanHandDriver::Close() noexcept {
  if (state_ == DriverState::kClosed) return;
  // Servo off is sent whatever the state: the hand may have been left on by another program.
  (void)SendZeroTorque();
  if (!SendFrame(protocol_->EncodeServo(false)) &&
      bus_->health().state == CanErrorState::kBusOff) {
    // A bus-off controller cannot reach the hand, which keeps its last torque: restart the
    // controller where permitted and try again.
    if (bus_->Restart() == BusStatus::kOk) {
      (void)SendZeroTorque();
      (void)SendFrame(protocol_->EncodeServo(false));
      Log("close: restarted the bus-off controller to send servo off");
    } else {
      Log("close: bus-off and the controller cannot be restarted: servo off NOT sent");
    }
  }
  if (state_ != DriverState::kUnconfigured) {
    (void)SendFrame(protocol_->EncodeStreams(false, 0));
  }
  (void)SendFrame(protocol_->EncodeServo(false));  // the last frame of every session
  servo_on_ = false;
  state_ = DriverState::kClosed;
}

bool CanHandDriver::SendFrame(const CanFrame& frame) noexcept {
  const BusStatus s = bus_->Send(frame);
  if (s == BusStatus::kOk) return true;
  ++stats_.tx_failures;
  return false;
}

bool CanHandDriver::SendZeroTorque() noexcept {
  bool ok = true;
  for (int g = 0; g < groups_; ++g) {
    CanFrame frame;
    protocol_->EncodeZeroTorque(g, &frame);
    ok = SendFrame(frame) && ok;
  }
  tau_applied_.setZero();
  return ok;
}

void CanHandDriver::EmergencyStop() noexcept {
  (void)SendZeroTorque();
  (void)SendFrame(protocol_->EncodeServo(false));
  servo_on_ = false;
}

void CanHandDriver::Fault(executor::HandFault kind, const char* reason) noexcept {
  if (state_ == DriverState::kFault) return;
  fault_ = kind;
  std::snprintf(fault_text_, sizeof fault_text_, "%s", reason);
  fault_reason_ = fault_text_;
  state_ = DriverState::kFault;
  EmergencyStop();
}

void CanHandDriver::BusFault(const char* what, BusStatus status) noexcept {
  char text[sizeof fault_text_];
  if (status == BusStatus::kOk) {
    std::snprintf(text, sizeof text, "%s: %s", bus_->interface_name(), what);
  } else {
    std::snprintf(text, sizeof text, "%s: %s: %s", bus_->interface_name(), what,
                  ToString(status));
  }
  Fault(executor::HandFault::kCommunication, text);
}

void CanHandDriver::CountUnknown(const CanFrame& frame, const char* reason) noexcept {
  ++stats_.unknown_frames;
  stats_.last_unknown = frame;
  if (config_.max_unknown_frames_per_s <= 0 || state_ == DriverState::kFault) return;
  const int64_t now = clock_->now_ns();
  if (unknown_in_window_ == 0 || now - unknown_window_start_ns_ >= 1'000'000'000) {
    unknown_window_start_ns_ = now;
    unknown_in_window_ = 0;
  }
  if (++unknown_in_window_ <= config_.max_unknown_frames_per_s) return;
  char line[kCandumpLineMax];
  CanFrame g = frame;
  g.timestamp_ns = 0;
  const size_t n = FormatCandumpLine(g, "x", line);
  char text[sizeof fault_text_];
  std::snprintf(text, sizeof text,
                "%s: unknown frame %s (%s): %d unknown frames within 1 s exceed "
                "max_unknown_frames_per_s = %d",
                bus_->interface_name(), n > 22 ? line + 22 : "?", reason, unknown_in_window_,
                config_.max_unknown_frames_per_s);
  Fault(executor::HandFault::kCommunication, text);
}

bool CanHandDriver::AllFresh() const noexcept {
  return std::all_of(fresh_.begin(), fresh_.begin() + groups_, [](bool b) { return b; });
}

bool CanHandDriver::AnyFresh() const noexcept {
  return std::any_of(fresh_.begin(), fresh_.begin() + groups_, [](bool b) { return b; });
}

void CanHandDriver::ProcessPosition(const HandMessage& m, const CanFrame& frame) noexcept {
  ++stats_.position_frames;
  const int g = m.group;
  if (g < 0 || g >= groups_) return;
  const int64_t now = clock_->now_ns();
  const int64_t ts = frame.timestamp_ns != 0 ? frame.timestamp_ns : now;
  const double dt = seen_[g] ? (ts - last_frame_ts_ns_[g]) * 1e-9 : 0.0;
  if (seen_[g]) {
    // A corrupt payload (a bit flip the CRC missed) shows as a jump no finger can make.
    const double allowed =
        config_.max_plausible_speed_rad_per_s * std::max(dt, 1e-3) + 0.05;
    for (int j = 0; j < per_group_; ++j) {
      const int k = coordinate_[g * per_group_ + j];
      if (std::abs(m.values[j] - q_[k]) > allowed) {
        ++stats_.implausible_frames;
        stats_.last_unknown = frame;
        return;
      }
    }
    if (dt <= 0.0) return;  // a duplicate or a reordered older frame: nothing new
  }
  for (int j = 0; j < per_group_; ++j) {
    const int k = coordinate_[g * per_group_ + j];
    q_[k] = m.values[j];
    velocity_.Update(k, q_[k], dt);
  }
  seen_[g] = true;
  fresh_[g] = true;
  last_frame_ns_[g] = now;
  last_frame_ts_ns_[g] = ts;
  latest_rx_wall_ns_ = frame.timestamp_ns;
}

void CanHandDriver::Process(const CanFrame& frame) noexcept {
  if (frame.error) {
    ++stats_.error_frames;
    const CanErrorInfo e = DecodeErrorFrame(frame);
    if (e.has_state && e.state == CanErrorState::kBusOff) {
      BusFault("CAN controller bus-off (error frame)", BusStatus::kOk);
    } else if (e.has_state && e.state == CanErrorState::kPassive) {
      BusFault("CAN controller error-passive (error frame)", BusStatus::kOk);
    }
    return;
  }
  HandMessage m;
  protocol_->Decode(frame, &m);
  switch (m.kind) {
    case HandMessageKind::kJointPositions:
      ProcessPosition(m, frame);
      return;
    case HandMessageKind::kStatus:
      ++stats_.status_frames;
      if (m.fault == ReportedFault::kOverTemperature) {
        Fault(executor::HandFault::kOverTemperature, m.fault_text);
      } else if (m.fault == ReportedFault::kCommunication) {
        Fault(executor::HandFault::kCommunication, m.fault_text);
      }
      return;
    case HandMessageKind::kTemperatures:
      ++stats_.temperature_frames;
      for (int j = 0; j < m.count; ++j) {
        if (m.values[j] > config_.max_temperature_C) {
          char text[96];
          std::snprintf(text, sizeof text, "%s joint %d at %d C (limit %.0f C)",
                        protocol_->group_name(m.group), j, static_cast<int>(m.values[j]),
                        config_.max_temperature_C);
          Fault(executor::HandFault::kOverTemperature, text);
          return;
        }
      }
      return;
    case HandMessageKind::kIdentity:
      identity_.hardware_version = m.hardware_version;
      identity_.firmware_version = m.firmware_version;
      identity_.left_hand = m.left_hand;
      identity_.board_temperature_C = m.board_temperature_C;
      has_identity_ = true;
      if (m.fault != ReportedFault::kNone) {
        Fault(executor::HandFault::kOverTemperature, m.fault_text);
      } else if (m.board_temperature_C > config_.max_temperature_C) {
        char text[96];
        std::snprintf(text, sizeof text, "%s: %s over temperature", protocol_->identity_name(),
                      protocol_->board_name());
        Fault(executor::HandFault::kOverTemperature, text);
      }
      return;
    case HandMessageKind::kSerial:
      serial_ = m.serial;
      has_serial_ = true;
      return;
    case HandMessageKind::kIgnored:
      return;  // not used by the controller
    case HandMessageKind::kHostCommand:
      ++stats_.foreign_commands;  // another host is commanding this hand
      stats_.last_unknown = frame;
      return;
    case HandMessageKind::kOtherDevice:
      ++stats_.other_device_frames;
      return;
    case HandMessageKind::kUnknown:
      CountUnknown(frame, m.reason);
      return;
    case HandMessageKind::kMalformed:
      ++stats_.bad_frames;
      stats_.last_unknown = frame;
      return;
  }
}

executor::HandIoStatus CanHandDriver::Read(executor::HandState* state) noexcept {
  state->valid = false;
  if (state_ == DriverState::kFault) return executor::HandIoStatus::kFault;
  if (state_ != DriverState::kActive) return executor::HandIoStatus::kInactive;
  const int64_t deadline = cycle_start_ns_ + static_cast<int64_t>(config_.cycle_deadline_s * 1e9);
  while (!AllFresh() && state_ == DriverState::kActive) {
    const int64_t wait = std::max<int64_t>(deadline - clock_->now_ns(), 0);
    CanFrame f;
    const BusStatus s = bus_->Receive(&f, wait);
    if (s == BusStatus::kOk) {
      Process(f);
    } else if (s == BusStatus::kTimeout) {
      break;
    } else {
      BusFault("receive failed", s);
    }
  }
  // Take whatever else is already queued (bounded), newest values win: a backlog never
  // makes the loop lag behind the hand.
  for (int extra = 0; extra < 64 && state_ == DriverState::kActive; ++extra) {
    CanFrame f;
    const BusStatus s = bus_->Receive(&f, 0);
    if (s == BusStatus::kOk) {
      Process(f);
    } else {
      if (s != BusStatus::kTimeout) BusFault("receive failed", s);
      break;
    }
  }
  const int64_t now = clock_->now_ns();
  if (state_ == DriverState::kActive) {
    const int64_t limit = static_cast<int64_t>(config_.watchdog_timeout_s * 1e9);
    for (int g = 0; g < groups_; ++g) {
      if (now - last_frame_ns_[g] > limit) {
        char text[96];
        std::snprintf(text, sizeof text,
                      "finger %d (%s): no position frame for %.1f ms (watchdog %.1f ms)", g,
                      protocol_->group_name(g), (now - last_frame_ns_[g]) * 1e-6,
                      config_.watchdog_timeout_s * 1e3);
        BusFault(text, BusStatus::kOk);
        break;
      }
    }
    const BusHealth h = bus_->health();
    if (h.state == CanErrorState::kBusOff) {
      BusFault("CAN controller bus-off", BusStatus::kOk);
    } else if (h.state == CanErrorState::kPassive) {
      BusFault("CAN controller error-passive", BusStatus::kOk);
    }
  }
  if (state_ == DriverState::kFault) return executor::HandIoStatus::kFault;
  const bool complete = AllFresh();
  const bool any = AnyFresh();
  cycle_start_ns_ = now;
  if (!any) return executor::HandIoStatus::kNoNewSample;
  ++stats_.cycles;
  ++(complete ? stats_.complete_cycles : stats_.deadline_cycles);
  cycle_rx_wall_ns_ = latest_rx_wall_ns_;
  fresh_.fill(false);

  const double dt = last_sample_ns_ != 0 ? (now - last_sample_ns_) * 1e-9 : 0.0;
  last_sample_ns_ = now;
  (void)observer_.Update(dt, q_, velocity_.velocities(), tau_applied_, config_.g_H);
  state->t_s = now * 1e-9;
  state->q = q_;
  state->qd = velocity_.velocities();
  state->tau_measured = observer_.tau_ext_N_m();
  state->tau_kind = kTorqueKind;
  state->g_H = config_.g_H;
  state->valid = true;

  if (config_.status_poll_period_s > 0.0 &&
      now - last_status_request_ns_ >= static_cast<int64_t>(config_.status_poll_period_s * 1e9)) {
    CanFrame req;
    if (protocol_->EncodeStatusRequest(&req)) (void)SendFrame(req);
    last_status_request_ns_ = now;
  }
  return executor::HandIoStatus::kOk;
}

executor::HandIoStatus CanHandDriver::Write(
    const Eigen::Ref<const model::HandVector>& tau_cmd_N_m) noexcept {
  if (state_ == DriverState::kFault) return executor::HandIoStatus::kFault;
  if (state_ != DriverState::kActive) return executor::HandIoStatus::kInactive;
  if (tau_cmd_N_m.size() != joints_ || !tau_cmd_N_m.allFinite()) {
    ++stats_.commands_rejected;
    (void)SendZeroTorque();  // a hand that keeps its last torque must never be left running
    return executor::HandIoStatus::kRejected;
  }
  bool clamped = false;
  bool sent_all = true;
  for (int g = 0; g < groups_; ++g) {
    std::array<double, kMaxJointsPerGroup> tau{};
    std::array<double, kMaxJointsPerGroup> applied{};
    for (int j = 0; j < per_group_; ++j) {
      const int k = coordinate_[g * per_group_ + j];
      const double lim = limits_.effort_N_m[k];
      tau[j] = std::clamp(tau_cmd_N_m[k], -lim, lim);
      clamped = clamped || tau[j] != tau_cmd_N_m[k];
    }
    CanFrame frame;
    if (protocol_->EncodeTorque(g, tau.data(), &frame, applied.data())) clamped = true;
    const BusStatus s = bus_->Send(frame);
    if (s == BusStatus::kOk) {
      ++stats_.torque_frames;
      for (int j = 0; j < per_group_; ++j) {
        tau_applied_[coordinate_[g * per_group_ + j]] = applied[j];
      }
    } else {
      ++stats_.tx_failures;
      sent_all = false;
      if (s == BusStatus::kBusOff) {
        BusFault("CAN controller bus-off (send refused)", BusStatus::kOk);
        return executor::HandIoStatus::kFault;
      }
      if (s == BusStatus::kNetworkDown || s == BusStatus::kNoDevice ||
          s == BusStatus::kClosed || s == BusStatus::kIoError) {
        BusFault("torque frame not sent", s);
        return executor::HandIoStatus::kFault;
      }
    }
  }
  cycle_tx_wall_ns_ = DefaultWallClock().now_ns();
  if (clamped) ++stats_.commands_clamped;
  consecutive_tx_failures_ = sent_all ? 0 : consecutive_tx_failures_ + 1;
  if (consecutive_tx_failures_ >= config_.max_consecutive_tx_failures) {
    BusFault("torque frames could not be sent (tx queue full)", BusStatus::kOk);
    return executor::HandIoStatus::kFault;
  }
  return executor::HandIoStatus::kOk;
}

void CanHandDriver::ReportDiagnostics() {
  const CanHandDriverStats& s = stats_;
  const CanHandDriverStats& r = reported_;
  const int64_t now = clock_->now_ns();
  const double span_s = last_report_ns_ != 0 ? (now - last_report_ns_) * 1e-9 : 0.0;
  char span[48];
  std::snprintf(span, sizeof span, " in the last %.1f s", span_s);
  const std::string in_span = last_report_ns_ != 0 ? span : "";
  auto delta = [](uint64_t a, uint64_t b) { return std::to_string(a - b); };
  if (s.unknown_frames != r.unknown_frames || s.bad_frames != r.bad_frames ||
      s.foreign_commands != r.foreign_commands || s.implausible_frames != r.implausible_frames) {
    Log(delta(s.unknown_frames, r.unknown_frames) + " unknown, " +
        delta(s.bad_frames, r.bad_frames) + " malformed, " +
        delta(s.implausible_frames, r.implausible_frames) + " implausible frames and " +
        delta(s.foreign_commands, r.foreign_commands) + " commands from another node" + in_span +
        " (last " + internal::FrameText(s.last_unknown) + ")");
  }
  if (s.deadline_cycles != r.deadline_cycles) {
    Log(delta(s.deadline_cycles, r.deadline_cycles) +
        " cycles started on the deadline (a finger's frame late)" + in_span);
  }
  if (s.tx_failures != r.tx_failures) {
    Log(delta(s.tx_failures, r.tx_failures) + " frames could not be sent" + in_span);
  }
  if (s.error_frames != r.error_frames) {
    Log(delta(s.error_frames, r.error_frames) + " CAN error frames" + in_span);
  }
  reported_ = stats_;
  last_report_ns_ = now;
}

}  // namespace vsg::hardware
