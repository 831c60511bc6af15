#include "hardware/allegro_codec.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vsg::hardware {
namespace internal {
namespace {

void PutI16(int16_t v, uint8_t* p) noexcept {
  const auto u = static_cast<uint16_t>(v);
  p[0] = static_cast<uint8_t>(u & 0xFF);
  p[1] = static_cast<uint8_t>(u >> 8);
}
void PutU16(uint16_t u, uint8_t* p) noexcept {
  p[0] = static_cast<uint8_t>(u & 0xFF);
  p[1] = static_cast<uint8_t>(u >> 8);
}
uint16_t GetU16(const uint8_t* p) noexcept {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
int16_t GetI16(const uint8_t* p) noexcept { return static_cast<int16_t>(GetU16(p)); }

bool ValidFinger(int finger) noexcept { return finger >= 0 && finger < kAllegroFingers; }

// Messages with a finger offset span four consecutive ids.
struct IdRange {
  AllegroMessageId base;
  int count;
};
constexpr IdRange kKnownIds[] = {
    {AllegroMessageId::kStatus, 1},       {AllegroMessageId::kPosition, 4},
    {AllegroMessageId::kImu, 1},          {AllegroMessageId::kTemperature, 4},
    {AllegroMessageId::kServoOn, 1},      {AllegroMessageId::kServoOff, 1},
    {AllegroMessageId::kSetTorque, 4},    {AllegroMessageId::kConfig, 1},
    {AllegroMessageId::kInformation, 1},  {AllegroMessageId::kSetPeriodicRead, 1},
    {AllegroMessageId::kSerial, 1},       {AllegroMessageId::kSetPosition, 4},
};

// Splits a message id into (base, finger); false when it is not an Allegro V4 id.
bool Classify(uint32_t msg, AllegroMessageId* base, int* finger) noexcept {
  for (const IdRange& r : kKnownIds) {
    const auto b = static_cast<uint32_t>(r.base);
    if (msg >= b && msg < b + static_cast<uint32_t>(r.count)) {
      *base = r.base;
      *finger = static_cast<int>(msg - b);
      return true;
    }
  }
  return false;
}

int16_t ClampCount(long v, int cap, bool* clamped) noexcept {
  if (v > cap) {
    *clamped = true;
    return static_cast<int16_t>(cap);
  }
  if (v < -cap) {
    *clamped = true;
    return static_cast<int16_t>(-cap);
  }
  return static_cast<int16_t>(v);
}

int EffectiveCap(int16_t cap) noexcept {
  if (cap < 0) return 0;
  return cap > kAllegroPwmFullScale ? kAllegroPwmFullScale : cap;
}

}  // namespace
}  // namespace internal

using internal::GetI16;
using internal::GetU16;
using internal::PutI16;
using internal::PutU16;
using internal::ValidFinger;

const char* ToString(CodecStatus status) noexcept { return kCodecStatusNames.Name(status).data(); }

void AllegroPwmCaps::Validate() const {
  static constexpr const char* kFinger[] = {"index", "middle", "ring", "thumb"};
  for (int j = 0; j < kAllegroJoints; ++j) {
    if (counts[j] < 0 || counts[j] > kAllegroPwmFullScale) {
      throw std::invalid_argument(
          "AllegroPwmCaps.counts[" + std::to_string(j) + "] (" + kFinger[j / 4] + " joint " +
          std::to_string(j % 4) + ") = " + std::to_string(counts[j]) +
          ": a PWM cap must lie in 0..1200");
    }
  }
}

void AllegroTorqueScaling::Validate() const {
  if (!std::isfinite(full_scale_torque_Nm) || full_scale_torque_Nm <= 0.0) {
    throw std::invalid_argument("AllegroTorqueScaling.full_scale_torque_Nm = " +
                                std::to_string(full_scale_torque_Nm) +
                                ": must be finite and positive");
  }
}

int16_t AllegroRadiansToCounts(double angle_rad, bool* clamped) noexcept {
  bool c = false;
  int16_t out = 0;
  if (!std::isfinite(angle_rad)) {
    c = true;
  } else {
    const double v = std::round(angle_rad / kAllegroRadPerCount);
    if (v > 32767.0) {
      out = 32767;
      c = true;
    } else if (v < -32768.0) {
      out = -32768;
      c = true;
    } else {
      out = static_cast<int16_t>(v);
    }
  }
  if (clamped != nullptr) *clamped = c;
  return out;
}

CodecStatus AllegroTorqueToPwm(int finger,
                               const std::array<double, kAllegroJointsPerFinger>& torque_Nm,
                               const AllegroPwmCaps& caps, const AllegroTorqueScaling& scaling,
                               std::array<int16_t, kAllegroJointsPerFinger>* pwm) noexcept {
  pwm->fill(0);
  if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
  if (!(scaling.full_scale_torque_Nm > 0.0) || !std::isfinite(scaling.full_scale_torque_Nm)) {
    return CodecStatus::kClamped;
  }
  const double per_Nm = kAllegroPwmFullScale / scaling.full_scale_torque_Nm;
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
    // A non-finite value means the controller is broken: the whole finger gets zero.
    if (!std::isfinite(torque_Nm[j] * per_Nm)) return CodecStatus::kClamped;
  }
  bool clamped = false;
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
    const int cap = internal::EffectiveCap(caps.counts[finger * kAllegroJointsPerFinger + j]);
    const double counts = torque_Nm[j] * per_Nm;
    // Clamp in double first so that huge values do not overflow the integer conversion.
    const double limited = std::fmax(-cap - 1.0, std::fmin(cap + 1.0, std::round(counts)));
    (*pwm)[j] = internal::ClampCount(static_cast<long>(limited), cap, &clamped);
  }
  return clamped ? CodecStatus::kClamped : CodecStatus::kOk;
}

AllegroCodec::AllegroCodec(int device_id) : device_id_(device_id) {
  if (device_id < 0 || device_id > 3) {
    throw std::invalid_argument("AllegroCodec: device id " + std::to_string(device_id) +
                                " outside 0..3 (it is 2 bits of the CAN identifier)");
  }
}

uint32_t AllegroCodec::WireId(AllegroMessageId id, int finger) const noexcept {
  return ((static_cast<uint32_t>(id) + static_cast<uint32_t>(finger)) << 2) |
         static_cast<uint32_t>(device_id_);
}

CanFrame AllegroCodec::EncodeServoOn() const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kServoOn);
  return f;
}

CanFrame AllegroCodec::EncodeServoOff() const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kServoOff);
  return f;
}

CodecStatus AllegroCodec::EncodeSetTorque(
    int finger, const std::array<int16_t, kAllegroJointsPerFinger>& pwm,
    const AllegroPwmCaps& caps, CanFrame* out) const noexcept {
  if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
  CanFrame f;
  f.id = WireId(AllegroMessageId::kSetTorque, finger);
  f.dlc = 8;
  bool clamped = false;
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
    const int cap = internal::EffectiveCap(caps.counts[finger * kAllegroJointsPerFinger + j]);
    PutI16(internal::ClampCount(pwm[j], cap, &clamped), &f.data[2 * j]);
  }
  *out = f;
  return clamped ? CodecStatus::kClamped : CodecStatus::kOk;
}

CodecStatus AllegroCodec::EncodeZeroTorque(int finger, CanFrame* out) const noexcept {
  if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
  CanFrame f;
  f.id = WireId(AllegroMessageId::kSetTorque, finger);
  f.dlc = 8;
  *out = f;
  return CodecStatus::kOk;
}

CodecStatus AllegroCodec::EncodeSetPosition(
    int finger, const std::array<int16_t, kAllegroJointsPerFinger>& counts,
    CanFrame* out) const noexcept {
  if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
  CanFrame f;
  f.id = WireId(AllegroMessageId::kSetPosition, finger);
  f.dlc = 8;
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) PutI16(counts[j], &f.data[2 * j]);
  *out = f;
  return CodecStatus::kOk;
}

CanFrame AllegroCodec::EncodePeriodicRead(const AllegroPeriodicRead& periods) const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kSetPeriodicRead);
  f.dlc = periods.include_status ? 8 : 6;
  PutU16(periods.position_ms, &f.data[0]);
  PutU16(periods.imu_ms, &f.data[2]);
  PutU16(periods.temperature_ms, &f.data[4]);
  if (periods.include_status) PutU16(periods.status_ms, &f.data[6]);
  return f;
}

CodecStatus AllegroCodec::EncodeRequest(AllegroRequestKind what, int finger,
                                        CanFrame* out) const noexcept {
  CanFrame f;
  f.rtr = true;
  switch (what) {
    case AllegroRequestKind::kInformation: f.id = WireId(AllegroMessageId::kInformation); break;
    case AllegroRequestKind::kSerial: f.id = WireId(AllegroMessageId::kSerial); break;
    case AllegroRequestKind::kImu: f.id = WireId(AllegroMessageId::kImu); break;
    case AllegroRequestKind::kStatus: f.id = WireId(AllegroMessageId::kStatus); break;
    case AllegroRequestKind::kPosition:
      if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
      f.id = WireId(AllegroMessageId::kPosition, finger);
      break;
    case AllegroRequestKind::kTemperature:
      if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
      f.id = WireId(AllegroMessageId::kTemperature, finger);
      break;
  }
  *out = f;
  return CodecStatus::kOk;
}

CanFrame AllegroCodec::EncodeInformation(const AllegroInformation& info) const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kInformation);
  f.dlc = 7;
  PutU16(info.hardware_version, &f.data[0]);
  PutU16(info.firmware_version, &f.data[2]);
  f.data[4] = info.hand_side;
  f.data[5] = static_cast<uint8_t>(info.palm_temperature_C);
  f.data[6] = info.status;
  return f;
}

CanFrame AllegroCodec::EncodeSerial(const AllegroSerial& serial) const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kSerial);
  f.dlc = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<uint8_t>(serial.text[i]);
  return f;
}

CodecStatus AllegroCodec::EncodePosition(
    int finger, const std::array<int16_t, kAllegroJointsPerFinger>& counts,
    CanFrame* out) const noexcept {
  if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
  CanFrame f;
  f.id = WireId(AllegroMessageId::kPosition, finger);
  f.dlc = 8;
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) PutI16(counts[j], &f.data[2 * j]);
  *out = f;
  return CodecStatus::kOk;
}

CanFrame AllegroCodec::EncodeImu(const AllegroImu& imu) const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kImu);
  f.dlc = 8;
  for (int i = 0; i < 4; ++i) PutI16(imu.wxyz[i], &f.data[2 * i]);
  return f;
}

CodecStatus AllegroCodec::EncodeTemperature(
    int finger, const std::array<int8_t, kAllegroJointsPerFinger>& joint_C,
    CanFrame* out) const noexcept {
  if (!ValidFinger(finger)) return CodecStatus::kBadFinger;
  CanFrame f;
  f.id = WireId(AllegroMessageId::kTemperature, finger);
  f.dlc = 4;
  for (int j = 0; j < kAllegroJointsPerFinger; ++j) f.data[j] = static_cast<uint8_t>(joint_C[j]);
  *out = f;
  return CodecStatus::kOk;
}

CanFrame AllegroCodec::EncodeStatus(uint8_t bits) const noexcept {
  CanFrame f;
  f.id = WireId(AllegroMessageId::kStatus);
  f.dlc = 1;
  f.data[0] = bits;
  return f;
}

CodecStatus AllegroCodec::Decode(const CanFrame& frame, AllegroMessage* out) const noexcept {
  if (frame.error) return CodecStatus::kErrorFrame;
  if (frame.extended) return CodecStatus::kExtendedId;
  if ((frame.id & ~kCanStandardIdMask) != 0) return CodecStatus::kUnknownId;
  if (frame.dlc > kCanMaxDlc) return CodecStatus::kWrongDlc;
  AllegroMessageId base{};
  int finger = 0;
  if (!internal::Classify(frame.id >> 2, &base, &finger)) return CodecStatus::kUnknownId;
  if (static_cast<int>(frame.id & 0x3) != device_id_) return CodecStatus::kOtherDevice;
  const uint8_t* d = frame.data.data();

  if (frame.rtr) {
    AllegroRequest req;
    req.finger = finger;
    switch (base) {
      case AllegroMessageId::kInformation: req.what = AllegroRequestKind::kInformation; break;
      case AllegroMessageId::kSerial: req.what = AllegroRequestKind::kSerial; break;
      case AllegroMessageId::kPosition: req.what = AllegroRequestKind::kPosition; break;
      case AllegroMessageId::kImu: req.what = AllegroRequestKind::kImu; break;
      case AllegroMessageId::kTemperature: req.what = AllegroRequestKind::kTemperature; break;
      case AllegroMessageId::kStatus: req.what = AllegroRequestKind::kStatus; break;
      default: return CodecStatus::kUnexpectedRtr;
    }
    if (frame.dlc != 0) return CodecStatus::kWrongDlc;
    *out = req;
    return CodecStatus::kOk;
  }

  auto four_i16 = [d]() {
    std::array<int16_t, 4> v{};
    for (int j = 0; j < 4; ++j) v[j] = GetI16(d + 2 * j);
    return v;
  };
  switch (base) {
    case AllegroMessageId::kServoOn:
      if (frame.dlc != 0) return CodecStatus::kWrongDlc;
      *out = AllegroServoOn{};
      return CodecStatus::kOk;
    case AllegroMessageId::kServoOff:
      if (frame.dlc != 0) return CodecStatus::kWrongDlc;
      *out = AllegroServoOff{};
      return CodecStatus::kOk;
    case AllegroMessageId::kSetTorque:
      if (frame.dlc != 8) return CodecStatus::kWrongDlc;
      *out = AllegroSetTorque{finger, four_i16()};
      return CodecStatus::kOk;
    case AllegroMessageId::kSetPosition:
      if (frame.dlc != 8) return CodecStatus::kWrongDlc;
      *out = AllegroSetPosition{finger, four_i16()};
      return CodecStatus::kOk;
    case AllegroMessageId::kSetPeriodicRead: {
      if (frame.dlc != 6 && frame.dlc != 8) return CodecStatus::kWrongDlc;
      AllegroPeriodicRead p;
      p.position_ms = GetU16(d);
      p.imu_ms = GetU16(d + 2);
      p.temperature_ms = GetU16(d + 4);
      p.include_status = frame.dlc == 8;
      if (p.include_status) p.status_ms = GetU16(d + 6);
      *out = p;
      return CodecStatus::kOk;
    }
    case AllegroMessageId::kConfig: {
      if (frame.dlc != 6) return CodecStatus::kWrongDlc;
      AllegroConfigWrite c;
      for (int i = 0; i < 6; ++i) c.bytes[i] = d[i];
      *out = c;
      return CodecStatus::kOk;
    }
    case AllegroMessageId::kInformation: {
      if (frame.dlc != 7) return CodecStatus::kWrongDlc;
      AllegroInformation info;
      info.hardware_version = GetU16(d);
      info.firmware_version = GetU16(d + 2);
      info.hand_side = d[4];
      info.palm_temperature_C = static_cast<int8_t>(d[5]);
      info.status = d[6];
      *out = info;
      return CodecStatus::kOk;
    }
    case AllegroMessageId::kSerial: {
      if (frame.dlc != 8) return CodecStatus::kWrongDlc;
      AllegroSerial s;
      for (int i = 0; i < 8; ++i) s.text[i] = static_cast<char>(d[i]);
      *out = s;
      return CodecStatus::kOk;
    }
    case AllegroMessageId::kPosition:
      if (frame.dlc != 8) return CodecStatus::kWrongDlc;
      *out = AllegroPosition{finger, four_i16()};
      return CodecStatus::kOk;
    case AllegroMessageId::kImu:
      if (frame.dlc != 8) return CodecStatus::kWrongDlc;
      *out = AllegroImu{four_i16()};
      return CodecStatus::kOk;
    case AllegroMessageId::kTemperature: {
      if (frame.dlc != 4) return CodecStatus::kWrongDlc;
      AllegroTemperature t;
      t.finger = finger;
      for (int j = 0; j < 4; ++j) t.joint_C[j] = static_cast<int8_t>(d[j]);
      *out = t;
      return CodecStatus::kOk;
    }
    case AllegroMessageId::kStatus:
      if (frame.dlc != 1) return CodecStatus::kWrongDlc;
      *out = AllegroStatus{d[0]};
      return CodecStatus::kOk;
  }
  return CodecStatus::kUnknownId;
}

std::array<CanFilter, 6> AllegroCodec::HandToHostFilters() const noexcept {
  const uint32_t exact = kCanStandardIdMask;
  const uint32_t four = kCanStandardIdMask & ~uint32_t{0x0C};  // ignore the finger bits
  return {{
      {WireId(AllegroMessageId::kStatus), exact, false},
      {WireId(AllegroMessageId::kPosition), four, false},
      {WireId(AllegroMessageId::kImu), exact, false},
      {WireId(AllegroMessageId::kTemperature), four, false},
      {WireId(AllegroMessageId::kInformation), exact, false},
      {WireId(AllegroMessageId::kSerial), exact, false},
  }};
}

}  // namespace vsg::hardware
