#include "hardware/can_log.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "hardware/clock.h"

namespace vsg::hardware {
namespace internal {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr uint32_t kErrFlag = 0x20000000;  // CAN_ERR_FLAG as candump prints it

char* PutHex(uint32_t v, int digits, char* p) noexcept {
  for (int i = digits - 1; i >= 0; --i) *p++ = kHex[(v >> (4 * i)) & 0xF];
  return p;
}

char* PutDecimal(uint64_t v, int min_digits, char* p) noexcept {
  char tmp[24];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n < min_digits) tmp[n++] = '0';
  while (n > 0) *p++ = tmp[--n];
  return p;
}

int HexValue(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool Fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

}  // namespace
}  // namespace internal

size_t FormatCandumpLine(const CanFrame& frame, const char* interface_name, char* buf) noexcept {
  const size_t name_len = interface_name == nullptr ? 0 : std::strlen(interface_name);
  if (!IsWellFormed(frame) || name_len == 0 || name_len > 15) return 0;
  const int64_t ts = frame.timestamp_ns < 0 ? 0 : frame.timestamp_ns;
  char* p = buf;
  *p++ = '(';
  p = internal::PutDecimal(static_cast<uint64_t>(ts / 1'000'000'000), 10, p);
  *p++ = '.';
  p = internal::PutDecimal(static_cast<uint64_t>((ts % 1'000'000'000) / 1000), 6, p);
  *p++ = ')';
  *p++ = ' ';
  std::memcpy(p, interface_name, name_len);
  p += name_len;
  *p++ = ' ';
  if (frame.error) {
    p = internal::PutHex((frame.id & kCanErrClassMask) | internal::kErrFlag, 8, p);
  } else if (frame.extended) {
    p = internal::PutHex(frame.id, 8, p);
  } else {
    p = internal::PutHex(frame.id, 3, p);
  }
  *p++ = '#';
  if (frame.rtr && !frame.error) {
    *p++ = 'R';
    if (frame.dlc != 0) *p++ = internal::kHex[frame.dlc];
  } else {
    for (int i = 0; i < frame.dlc; ++i) p = internal::PutHex(frame.data[i], 2, p);
  }
  *p = '\0';
  return static_cast<size_t>(p - buf);
}

bool ParseCandumpLine(std::string_view line, CanLogRecord* out, std::string* error) {
  using internal::Fail;
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ')) {
    line.remove_suffix(1);
  }
  // (seconds.fraction)
  if (line.empty() || line.front() != '(') {
    return Fail(error, "a candump -l line starts with '(seconds.microseconds)'");
  }
  const size_t close = line.find(')');
  if (close == std::string_view::npos) return Fail(error, "timestamp without ')'");
  const std::string_view stamp = line.substr(1, close - 1);
  const size_t dot = stamp.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == stamp.size() ||
      stamp.size() - dot - 1 > 9) {
    return Fail(error, "timestamp '" + std::string(stamp) +
                           "' must be seconds.fraction with 1..9 fraction digits");
  }
  uint64_t sec = 0;
  for (size_t i = 0; i < dot; ++i) {
    if (stamp[i] < '0' || stamp[i] > '9' || dot > 12) {
      return Fail(error, "timestamp '" + std::string(stamp) + "' has bad seconds");
    }
    sec = sec * 10 + static_cast<uint64_t>(stamp[i] - '0');
  }
  uint64_t frac_ns = 0;
  int digits = 0;
  for (size_t i = dot + 1; i < stamp.size(); ++i, ++digits) {
    if (stamp[i] < '0' || stamp[i] > '9') {
      return Fail(error, "timestamp '" + std::string(stamp) + "' has a bad fraction");
    }
    frac_ns = frac_ns * 10 + static_cast<uint64_t>(stamp[i] - '0');
  }
  for (; digits < 9; ++digits) frac_ns *= 10;

  // interface and frame, separated by single spaces; anything after the frame is ignored
  // (candump -l -x style annotations).
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return Fail(error, "missing interface name");
  rest.remove_prefix(1);
  const size_t sp = rest.find(' ');
  if (sp == 0 || sp == std::string_view::npos) {
    return Fail(error, "a line needs an interface name and a frame after the timestamp");
  }
  const std::string_view iface = rest.substr(0, sp);
  if (iface.size() > 15) {
    return Fail(error, "interface name '" + std::string(iface) + "' longer than 15 characters");
  }
  std::string_view tok = rest.substr(sp + 1);
  const size_t tok_end = tok.find(' ');
  if (tok_end != std::string_view::npos) tok = tok.substr(0, tok_end);

  const size_t hash = tok.find('#');
  if (hash == std::string_view::npos) {
    return Fail(error, "frame '" + std::string(tok) + "' needs '<id>#<data>'");
  }
  const std::string_view id_text = tok.substr(0, hash);
  std::string_view data_text = tok.substr(hash + 1);
  if (!data_text.empty() && data_text.front() == '#') {
    return Fail(error, "frame '" + std::string(tok) + "' is CAN FD ('##'), not supported");
  }
  if (id_text.size() != 3 && id_text.size() != 8) {
    return Fail(error, "identifier '" + std::string(id_text) +
                           "' must have 3 (standard) or 8 (extended) hex digits");
  }
  uint32_t id = 0;
  for (char c : id_text) {
    const int v = internal::HexValue(c);
    if (v < 0) return Fail(error, "identifier '" + std::string(id_text) + "' is not hex");
    id = (id << 4) | static_cast<uint32_t>(v);
  }
  CanFrame f;
  if (id_text.size() == 3) {
    if (id > kCanStandardIdMask) {
      return Fail(error, "identifier '" + std::string(id_text) + "' exceeds 0x7FF");
    }
    f.id = id;
  } else if ((id & internal::kErrFlag) != 0) {
    f.error = true;
    f.id = id & kCanErrClassMask;
  } else {
    if (id > kCanExtendedIdMask) {
      return Fail(error, "identifier '" + std::string(id_text) + "' exceeds 0x1FFFFFFF");
    }
    f.extended = true;
    f.id = id;
  }
  if (!data_text.empty() && (data_text.front() == 'R' || data_text.front() == 'r')) {
    if (f.error) return Fail(error, "an error frame cannot be a remote frame");
    f.rtr = true;
    if (data_text.size() == 2 && data_text[1] >= '0' && data_text[1] <= '8') {
      f.dlc = static_cast<uint8_t>(data_text[1] - '0');
    } else if (data_text.size() != 1) {
      return Fail(error, "remote frame '" + std::string(tok) + "' must be '#R' or '#R<0..8>'");
    }
  } else {
    int n = 0;
    for (size_t i = 0; i < data_text.size();) {
      if (data_text[i] == '.') {
        ++i;
        continue;
      }
      if (i + 1 >= data_text.size()) {
        return Fail(error, "payload '" + std::string(data_text) + "' has an odd number of digits");
      }
      const int hi = internal::HexValue(data_text[i]);
      const int lo = internal::HexValue(data_text[i + 1]);
      if (hi < 0 || lo < 0) {
        return Fail(error, "payload '" + std::string(data_text) + "' is not hex");
      }
      if (n == kCanMaxDlc) {
        return Fail(error, "payload '" + std::string(data_text) + "' exceeds 8 bytes");
      }
      f.data[n++] = static_cast<uint8_t>(hi * 16 + lo);
      i += 2;
    }
    f.dlc = static_cast<uint8_t>(n);
  }
  f.timestamp_ns = static_cast<int64_t>(sec * 1'000'000'000 + frac_ns);
  out->frame = f;
  out->interface_name = std::string(iface);
  return true;
}

std::vector<CanLogRecord> ReadCandumpLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("candump log '" + path + "': cannot open (" +
                             std::strerror(errno) + ")");
  }
  std::vector<CanLogRecord> records;
  std::string line;
  std::string error;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    CanLogRecord r;
    if (!ParseCandumpLine(line, &r, &error)) {
      throw std::invalid_argument(path + ":" + std::to_string(number) + ": " + error);
    }
    records.push_back(std::move(r));
  }
  return records;
}

CandumpWriter::CandumpWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("candump log '" + path + "': cannot create (" +
                             std::strerror(errno) + ")");
  }
}

CandumpWriter::~CandumpWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CandumpWriter::Write(const CanFrame& frame, const char* interface_name) {
  char buf[kCandumpLineMax];
  const size_t n = FormatCandumpLine(frame, interface_name, buf);
  if (n == 0) {
    throw std::invalid_argument("candump log '" + path_ +
                                "': frame not well formed or interface name not 1..15 "
                                "characters");
  }
  buf[n] = '\n';
  if (std::fwrite(buf, 1, n + 1, file_) != n + 1) {
    throw std::runtime_error("candump log '" + path_ + "': write failed (" +
                             std::strerror(errno) + ")");
  }
}

void CandumpWriter::Flush() {
  if (std::fflush(file_) != 0) {
    throw std::runtime_error("candump log '" + path_ + "': flush failed (" +
                             std::strerror(errno) + ")");
  }
}

CanRecorder::CanRecorder(const std::string& path, std::string interface_name, size_t capacity)
    : writer_(path), interface_name_(std::move(interface_name)) {
  if (interface_name_.empty() || interface_name_.size() > 15) {
    throw std::invalid_argument("CanRecorder: interface name '" + interface_name_ +
                                "' must have 1..15 characters");
  }
  if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
    throw std::invalid_argument("CanRecorder: capacity " + std::to_string(capacity) +
                                " must be a power of two ≥ 2");
  }
  ring_.resize(capacity);
  mask_ = capacity - 1;
  thread_ = std::thread([this] { Run(); });
}

CanRecorder::~CanRecorder() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

bool CanRecorder::Record(const CanFrame& frame) noexcept {
  const uint64_t h = head_.load(std::memory_order_relaxed);
  const uint64_t t = tail_.load(std::memory_order_acquire);
  if (h - t >= ring_.size()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  ring_[h & mask_] = frame;
  head_.store(h + 1, std::memory_order_release);
  return true;
}

void CanRecorder::Flush() {
  const uint64_t target = head_.load(std::memory_order_acquire);
  while (flushed_.load(std::memory_order_acquire) < target && thread_.joinable()) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void CanRecorder::Run() {
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    uint64_t t = tail_.load(std::memory_order_relaxed);
    const uint64_t h = head_.load(std::memory_order_acquire);
    for (; t < h; ++t) {
      CanFrame f = ring_[t & mask_];
      if (f.timestamp_ns == 0) f.timestamp_ns = DefaultWallClock().now_ns();
      try {
        writer_.Write(f, interface_name_.c_str());
        written_.fetch_add(1, std::memory_order_relaxed);
      } catch (const std::exception&) {
        write_errors_.fetch_add(1, std::memory_order_relaxed);  // malformed frame, full disk
      }
      tail_.store(t + 1, std::memory_order_release);
    }
    try {
      writer_.Flush();
    } catch (const std::exception&) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);  // keep draining: never block
    }
    flushed_.store(t, std::memory_order_release);
    if (stopping && t == head_.load(std::memory_order_acquire)) return;
    if (t == h) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace vsg::hardware
