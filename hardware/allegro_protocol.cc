#include "hardware/allegro_protocol.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <variant>

namespace vsg::hardware {
namespace internal {
namespace {

constexpr const char* kAllegroFingerNames[] = {"index", "middle", "ring", "thumb"};

}  // namespace
}  // namespace internal

void AllegroV4ProtocolConfig::Validate() const {
  if (device_id < 0 || device_id > 3) {
    throw std::invalid_argument("AllegroDriverConfig.device_id = " + std::to_string(device_id) +
                                ": must be 0..3");
  }
  pwm_caps.Validate();
  torque_scaling.Validate();
}

AllegroV4Protocol::AllegroV4Protocol(AllegroV4ProtocolConfig config)
    : config_((config.Validate(), config)),
      codec_(config_.device_id),
      per_count_N_m_(config_.torque_scaling.full_scale_torque_Nm / kAllegroPwmFullScale) {}

const char* AllegroV4Protocol::group_name(int group) const noexcept {
  return group >= 0 && group < kAllegroFingers ? internal::kAllegroFingerNames[group] : "?";
}

std::string AllegroV4Protocol::default_joint_name(int bus_joint) const {
  return std::string(group_name(bus_joint / kAllegroJointsPerFinger)) + "_j" +
         std::to_string(bus_joint % kAllegroJointsPerFinger);
}

double AllegroV4Protocol::max_torque_N_m(int bus_joint) const noexcept {
  if (bus_joint < 0 || bus_joint >= kAllegroJoints) return 0.0;
  return config_.pwm_caps.counts[bus_joint] * per_count_N_m_;
}

CanFrame AllegroV4Protocol::EncodeServo(bool on) const noexcept {
  return on ? codec_.EncodeServoOn() : codec_.EncodeServoOff();
}

bool AllegroV4Protocol::EncodeTorque(int group, const double* tau_N_m, CanFrame* out,
                                     double* applied_N_m) const noexcept {
  std::array<double, kAllegroJointsPerFinger> tau{};
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) tau[j] = tau_N_m[j];
  std::array<int16_t, kAllegroJointsPerFinger> pwm{};
  const bool clamped = AllegroTorqueToPwm(group, tau, config_.pwm_caps, config_.torque_scaling,
                                          &pwm) != CodecStatus::kOk;
  (void)codec_.EncodeSetTorque(group, pwm, config_.pwm_caps, out);
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) applied_N_m[j] = pwm[j] * per_count_N_m_;
  return clamped;
}

void AllegroV4Protocol::EncodeZeroTorque(int group, CanFrame* out) const noexcept {
  (void)codec_.EncodeZeroTorque(group, out);
}

CanFrame AllegroV4Protocol::EncodeStreams(bool positions_on,
                                          uint16_t temperature_period_ms) const noexcept {
  AllegroPeriodicRead periods;
  if (positions_on) {
    periods.position_ms = kAllegroPositionPeriod_ms;
    periods.temperature_ms = temperature_period_ms;
  }
  return codec_.EncodePeriodicRead(periods);
}

bool AllegroV4Protocol::EncodeIdentityRequest(CanFrame* out) const noexcept {
  return codec_.EncodeRequest(AllegroRequestKind::kInformation, 0, out) == CodecStatus::kOk;
}

bool AllegroV4Protocol::EncodeSerialRequest(CanFrame* out) const noexcept {
  return codec_.EncodeRequest(AllegroRequestKind::kSerial, 0, out) == CodecStatus::kOk;
}

bool AllegroV4Protocol::EncodeStatusRequest(CanFrame* out) const noexcept {
  return codec_.EncodeRequest(AllegroRequestKind::kStatus, 0, out) == CodecStatus::kOk;
}

void AllegroV4Protocol::Decode(const CanFrame& frame, HandMessage* out) const noexcept {
  AllegroMessage m;
  const CodecStatus s = codec_.Decode(frame, &m);
  out->fault = ReportedFault::kNone;
  out->fault_text = "";
  out->reason = "";
  switch (s) {
    case CodecStatus::kOk: break;
    case CodecStatus::kOtherDevice:
      out->kind = HandMessageKind::kOtherDevice;
      out->reason = ToString(s);
      return;
    case CodecStatus::kUnknownId:
    case CodecStatus::kExtendedId:
      out->kind = HandMessageKind::kUnknown;
      out->reason = ToString(s);
      return;
    default:
      out->kind = HandMessageKind::kMalformed;
      out->reason = ToString(s);
      return;
  }
  if (const auto* p = std::get_if<AllegroPosition>(&m)) {
    out->kind = HandMessageKind::kJointPositions;
    out->group = p->finger;
    out->count = kAllegroJointsPerFinger;
    for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
      out->values[j] = AllegroCountsToRadians(p->counts[j]);
    }
  } else if (const auto* st = std::get_if<AllegroStatus>(&m)) {
    out->kind = HandMessageKind::kStatus;
    if ((st->bits & (kAllegroStatusJointOverTemperature | kAllegroStatusPalmOverTemperature)) !=
        0) {
      out->fault = ReportedFault::kOverTemperature;
      out->fault_text = "hand status: over-temperature fault";
    } else if ((st->bits & kAllegroStatusJointCommTimeout) != 0) {
      out->fault = ReportedFault::kCommunication;
      out->fault_text = "hand status: joint communication timeout";
    }
  } else if (const auto* t = std::get_if<AllegroTemperature>(&m)) {
    out->kind = HandMessageKind::kTemperatures;
    out->group = t->finger;
    out->count = kAllegroJointsPerFinger;
    for (int j = 0; j < kAllegroJointsPerFinger; ++j) out->values[j] = t->joint_C[j];
  } else if (const auto* in = std::get_if<AllegroInformation>(&m)) {
    out->kind = HandMessageKind::kIdentity;
    out->hardware_version = in->hardware_version;
    out->firmware_version = in->firmware_version;
    out->left_hand = in->is_left();
    out->board_temperature_C = in->palm_temperature_C;
    if ((in->status & kAllegroStatusFaultMask) != 0) {
      out->fault = ReportedFault::kOverTemperature;
      out->fault_text = "information reply: hand status fault";
    }
  } else if (const auto* se = std::get_if<AllegroSerial>(&m)) {
    out->kind = HandMessageKind::kSerial;
    out->serial.fill('\0');
    std::copy(se->text.begin(), se->text.end(), out->serial.begin());
  } else if (std::holds_alternative<AllegroImu>(m)) {
    out->kind = HandMessageKind::kIgnored;  // not used by the controller
  } else {
    out->kind = HandMessageKind::kHostCommand;  // another host is commanding this hand
  }
}

DryRunAction AllegroV4Protocol::DryRun(const CanFrame& frame,
                                       CanFrame* replacement) const noexcept {
  if (frame.extended || frame.rtr || frame.error) return DryRunAction::kPass;
  if (frame.id == codec_.WireId(AllegroMessageId::kServoOn)) return DryRunAction::kWithhold;
  for (int f = 0; f < kAllegroFingers; ++f) {
    if (frame.id == codec_.WireId(AllegroMessageId::kSetTorque, f)) {
      (void)codec_.EncodeZeroTorque(f, replacement);
      return DryRunAction::kReplace;
    }
  }
  return DryRunAction::kPass;
}

std::vector<CanFilter> AllegroV4Protocol::HandToHostFilters() const {
  const auto f = codec_.HandToHostFilters();
  return {f.begin(), f.end()};
}

}  // namespace vsg::hardware
