#include "hardware/allegro_replay.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <type_traits>

namespace vsg::hardware {

static_assert(static_cast<int>(CodecStatus::kUnexpectedRtr) + 1 == kCodecStatusCount);

namespace internal {
namespace {

const char* FingerName(int f) {
  static constexpr const char* kNames[] = {"index", "middle", "ring", "thumb"};
  return (f >= 0 && f < kAllegroFingers) ? kNames[f] : "?";
}

const char* RequestName(AllegroRequestKind k) {
  switch (k) {
    case AllegroRequestKind::kInformation: return "information";
    case AllegroRequestKind::kSerial: return "serial";
    case AllegroRequestKind::kPosition: return "position";
    case AllegroRequestKind::kImu: return "imu";
    case AllegroRequestKind::kTemperature: return "temperature";
    case AllegroRequestKind::kStatus: return "status";
  }
  return "?";
}

std::string StatusBits(uint8_t bits) {
  std::string s;
  auto add = [&s](const char* t) {
    if (!s.empty()) s += ',';
    s += t;
  };
  if ((bits & kAllegroStatusServoOn) != 0) add("servo-on");
  if ((bits & kAllegroStatusJointOverTemperature) != 0) add("JOINT-OVER-TEMPERATURE");
  if ((bits & kAllegroStatusJointThrottling) != 0) add("throttling");
  if ((bits & kAllegroStatusJointCommTimeout) != 0) add("JOINT-COMM-TIMEOUT");
  if ((bits & kAllegroStatusPalmOverTemperature) != 0) add("PALM-OVER-TEMPERATURE");
  if ((bits & 0xE0) != 0) add("unknown-bits");
  return s.empty() ? "servo-off" : s;
}

}  // namespace
}  // namespace internal

std::string DescribeAllegroMessage(const AllegroMessage& message) {
  std::ostringstream o;
  std::visit(
      [&o](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        char b[32];
        if constexpr (std::is_same_v<T, AllegroServoOn>) {
          o << "servo on";
        } else if constexpr (std::is_same_v<T, AllegroServoOff>) {
          o << "servo off";
        } else if constexpr (std::is_same_v<T, AllegroSetTorque>) {
          o << "set torque " << internal::FingerName(m.finger) << " [PWM]";
          for (int16_t v : m.pwm) o << ' ' << v;
        } else if constexpr (std::is_same_v<T, AllegroSetPosition>) {
          o << "set position " << internal::FingerName(m.finger) << " [rad]";
          for (int16_t v : m.counts) {
            std::snprintf(b, sizeof b, " %.4f", AllegroCountsToRadians(v));
            o << b;
          }
        } else if constexpr (std::is_same_v<T, AllegroPeriodicRead>) {
          o << "set periodic read [ms] position " << m.position_ms << " imu " << m.imu_ms
            << " temperature " << m.temperature_ms;
          if (m.include_status) o << " status " << m.status_ms;
        } else if constexpr (std::is_same_v<T, AllegroConfigWrite>) {
          o << "CONFIG WRITE (non-volatile memory)";
        } else if constexpr (std::is_same_v<T, AllegroRequest>) {
          o << "request " << internal::RequestName(m.what);
          if (m.what == AllegroRequestKind::kPosition ||
              m.what == AllegroRequestKind::kTemperature) {
            o << ' ' << internal::FingerName(m.finger);
          }
        } else if constexpr (std::is_same_v<T, AllegroInformation>) {
          o << "information hw " << m.hardware_version << " fw " << m.firmware_version << ' '
            << (m.is_left() ? "left" : "right") << " palm " << int{m.palm_temperature_C}
            << " C status " << internal::StatusBits(m.status);
        } else if constexpr (std::is_same_v<T, AllegroSerial>) {
          o << "serial '";
          for (char c : m.text) {
            if (c == '\0') break;
            o << (c >= 32 && c < 127 ? c : '?');
          }
          o << '\'';
        } else if constexpr (std::is_same_v<T, AllegroPosition>) {
          o << "position " << internal::FingerName(m.finger) << " [rad]";
          for (int16_t v : m.counts) {
            std::snprintf(b, sizeof b, " %.4f", AllegroCountsToRadians(v));
            o << b;
          }
        } else if constexpr (std::is_same_v<T, AllegroImu>) {
          o << "imu wxyz";
          for (int16_t v : m.wxyz) o << ' ' << v;
        } else if constexpr (std::is_same_v<T, AllegroTemperature>) {
          o << "temperature " << internal::FingerName(m.finger) << " [C]";
          for (int8_t v : m.joint_C) o << ' ' << int{v};
        } else if constexpr (std::is_same_v<T, AllegroStatus>) {
          o << "status " << internal::StatusBits(m.bits);
        }
      },
      message);
  return o.str();
}

AllegroLogReport ReplayAllegroLog(const std::vector<CanLogRecord>& records,
                                  const AllegroCodec& codec, const AllegroPwmCaps& caps,
                                  std::ostream* listing) {
  AllegroLogReport r;
  std::array<int64_t, kAllegroFingers> last_pos{};
  std::array<double, kAllegroFingers> sum_interval{};
  std::array<uint64_t, kAllegroFingers> n_interval{};
  for (const CanLogRecord& rec : records) {
    ++r.frames;
    const CanFrame& f = rec.frame;
    AllegroMessage m;
    const CodecStatus s = codec.Decode(f, &m);
    ++r.by_status[static_cast<size_t>(s)];
    if (s == CodecStatus::kErrorFrame) ++r.error_frames;
    std::string text;
    if (s == CodecStatus::kOk) {
      ++r.decoded;
      text = DescribeAllegroMessage(m);
      if (const auto* p = std::get_if<AllegroPosition>(&m)) {
        ++r.position_frames;
        const int64_t t = f.timestamp_ns;
        if (last_pos[p->finger] != 0) {
          const double dt = (t - last_pos[p->finger]) * 1e-9;
          sum_interval[p->finger] += dt;
          ++n_interval[p->finger];
          r.position_gap_max_s[p->finger] = std::fmax(r.position_gap_max_s[p->finger], dt);
        }
        last_pos[p->finger] = t;
      } else if (const auto* q = std::get_if<AllegroSetTorque>(&m)) {
        ++r.torque_frames;
        r.last_command_servo_off = false;
        for (int j = 0; j < kAllegroJointsPerFinger; ++j) {
          const int k = q->finger * kAllegroJointsPerFinger + j;
          const int a = std::abs(int{q->pwm[j]});
          if (a > r.max_abs_pwm[k]) r.max_abs_pwm[k] = a;
          if (a > caps.counts[k]) ++r.torque_over_cap;
        }
      } else if (std::holds_alternative<AllegroServoOn>(m)) {
        ++r.servo_on;
        r.last_command_servo_off = false;
      } else if (std::holds_alternative<AllegroServoOff>(m)) {
        ++r.servo_off;
        r.last_command_servo_off = true;
      } else if (const auto* st = std::get_if<AllegroStatus>(&m)) {
        if (st->fault()) ++r.status_faults;
      } else if (const auto* in = std::get_if<AllegroInformation>(&m)) {
        if ((in->status & kAllegroStatusFaultMask) != 0) ++r.status_faults;
      }
    } else if (s == CodecStatus::kErrorFrame) {
      const CanErrorInfo e = DecodeErrorFrame(f);
      text = std::string("error frame") + (e.has_state ? std::string(" ") + ToString(e.state)
                                                       : std::string());
    } else {
      text = std::string("not decoded: ") + ToString(s);
    }
    if (listing != nullptr) {
      char line[kCandumpLineMax];
      const size_t n = FormatCandumpLine(f, rec.interface_name.c_str(), line);
      *listing << (n > 0 ? line : "(malformed)") << "  -> " << text << '\n';
    }
  }
  if (!records.empty()) {
    r.duration_s = (records.back().frame.timestamp_ns - records.front().frame.timestamp_ns) * 1e-9;
  }
  for (int i = 0; i < kAllegroFingers; ++i) {
    r.position_period_mean_s[i] = n_interval[i] > 0 ? sum_interval[i] / n_interval[i] : 0.0;
  }
  return r;
}

std::string FormatAllegroLogReport(const AllegroLogReport& r) {
  std::ostringstream o;
  char b[160];
  std::snprintf(b, sizeof b, "frames %llu over %.3f s: %llu Allegro messages, %llu error frames\n",
                static_cast<unsigned long long>(r.frames), r.duration_s,
                static_cast<unsigned long long>(r.decoded),
                static_cast<unsigned long long>(r.error_frames));
  o << b;
  for (int s = 1; s < kCodecStatusCount; ++s) {
    if (r.by_status[s] == 0 || s == static_cast<int>(CodecStatus::kErrorFrame)) continue;
    o << "  " << r.by_status[s] << " not decoded: " << ToString(static_cast<CodecStatus>(s))
      << '\n';
  }
  o << "position frames " << r.position_frames << ", torque frames " << r.torque_frames
    << ", servo on " << r.servo_on << ", servo off " << r.servo_off << '\n';
  for (int f = 0; f < kAllegroFingers; ++f) {
    std::snprintf(b, sizeof b, "  %-6s position period mean %.3f ms, largest gap %.3f ms\n",
                  internal::FingerName(f), r.position_period_mean_s[f] * 1e3,
                  r.position_gap_max_s[f] * 1e3);
    o << b;
  }
  o << "status faults " << r.status_faults << ", torque counts beyond cap " << r.torque_over_cap
    << '\n';
  o << (r.last_command_servo_off ? "session ends with servo off\n"
                                 : "WARNING: session does not end with servo off\n");
  return o.str();
}

}  // namespace vsg::hardware
