#include "analysis/pose_track.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace vsg::analysis {
namespace internal {
namespace {

constexpr std::string_view kMagic = "VSGT";
constexpr unsigned char kFormatVersion = 1;

// Largest counts a decoder accepts (far above any hand or trial; guards allocations).
constexpr std::uint64_t kMaxSamples = 10'000'000;
constexpr std::uint64_t kMaxPerSample = 4096;
constexpr std::uint64_t kMaxPhases = 256;
constexpr std::uint64_t kMaxNameBytes = 256;

void PutVarint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

std::uint64_t ZigZag(std::int64_t v) {
  return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}
std::int64_t UnZigZag(std::uint64_t v) {
  return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1);
}

// The per-sample channel layout: the step of each scalar channel, in storage order.
std::vector<double> ChannelSteps(std::size_t nq, std::size_t nf, std::size_t ns) {
  std::vector<double> steps;
  steps.push_back(kTrackTimeStep_s);
  steps.push_back(1.0);  // phase index
  auto pose = [&] {
    for (int k = 0; k < 3; ++k) steps.push_back(kTrackPositionStep_m);
    for (int k = 0; k < 4; ++k) steps.push_back(kTrackAngleStep);
  };
  pose();  // palm
  for (std::size_t k = 0; k < nq; ++k) steps.push_back(kTrackAngleStep);
  pose();  // object
  for (std::size_t k = 0; k < 3 * nf; ++k) steps.push_back(kTrackForceStep_N);
  for (std::size_t k = 0; k < 3 * nf; ++k) steps.push_back(kTrackPositionStep_m);
  for (std::size_t k = 0; k < nf; ++k) steps.push_back(1.0);  // detected
  for (std::size_t k = 0; k < ns; ++k) steps.push_back(kTrackPositionStep_m);
  for (std::size_t k = 0; k < ns; ++k) steps.push_back(kTrackForceStep_N);
  return steps;
}

// The sample's values in ChannelSteps order.
std::vector<double> Flatten(const model::PoseSample& s) {
  std::vector<double> v;
  v.push_back(s.t_s);
  v.push_back(s.phase);
  auto pose = [&](const Eigen::Isometry3d& X) {
    for (int k = 0; k < 3; ++k) v.push_back(X.translation()[k]);
    Eigen::Quaterniond q(X.linear());
    q.normalize();
    if (q.w() < 0.0) q.coeffs() *= -1.0;
    for (double c : {q.w(), q.x(), q.y(), q.z()}) v.push_back(c);
  };
  pose(s.X_WH);
  v.insert(v.end(), s.q.begin(), s.q.end());
  pose(s.X_WO);
  for (const Eigen::Vector3d& F : s.F_on_object_W_N) v.insert(v.end(), F.data(), F.data() + 3);
  for (const Eigen::Vector3d& p : s.p_contact_W_m) v.insert(v.end(), p.data(), p.data() + 3);
  for (bool d : s.detected) v.push_back(d ? 1.0 : 0.0);
  v.insert(v.end(), s.spring_length_m.begin(), s.spring_length_m.end());
  v.insert(v.end(), s.spring_force_N.begin(), s.spring_force_N.end());
  return v;
}

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& what) : b_(bytes), what_(what) {}
  [[noreturn]] void Fail(const std::string& why) const {
    throw std::invalid_argument(what_ + ": not a vsgrasp pose track: " + why);
  }
  std::uint64_t Varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at_ >= b_.size()) Fail("truncated at byte " + std::to_string(at_));
      const auto c = static_cast<unsigned char>(b_[at_++]);
      v |= static_cast<std::uint64_t>(c & 0x7f) << shift;
      if ((c & 0x80) == 0) return v;
    }
    Fail("a number longer than 10 bytes at byte " + std::to_string(at_));
  }
  std::string_view Bytes(std::size_t n) {
    if (b_.size() - at_ < n) Fail("truncated at byte " + std::to_string(at_));
    const std::string_view out = b_.substr(at_, n);
    at_ += n;
    return out;
  }
  std::size_t left() const { return b_.size() - at_; }

 private:
  std::string_view b_;
  const std::string& what_;
  std::size_t at_ = 0;
};

}  // namespace
}  // namespace internal

std::string EncodePoseTrack(const model::PoseTrack& track) {
  const std::size_t n = track.samples.size();
  const std::size_t nq = n ? static_cast<std::size_t>(track.samples[0].q.size()) : 0;
  const std::size_t nf = n ? track.samples[0].detected.size() : 0;
  const std::size_t ns = n ? track.samples[0].spring_length_m.size() : 0;
  const std::vector<double> steps = internal::ChannelSteps(nq, nf, ns);
  const std::size_t m = steps.size();
  // Quantize sample by sample (checking), then store channel by channel.
  std::vector<std::int64_t> ints(n * m);
  double last_t = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const model::PoseSample& s = track.samples[i];
    const std::string who = "pose track sample " + std::to_string(i);
    if (static_cast<std::size_t>(s.q.size()) != nq || s.detected.size() != nf ||
        s.F_on_object_W_N.size() != nf || s.p_contact_W_m.size() != nf ||
        s.spring_length_m.size() != ns || s.spring_force_N.size() != ns) {
      throw std::invalid_argument(who + ": sizes differ from sample 0's (" + std::to_string(nq) +
                                  " coordinates, " + std::to_string(nf) + " fingers, " +
                                  std::to_string(ns) + " springs)");
    }
    if (s.phase < 0 || s.phase >= static_cast<int>(track.phase_names.size())) {
      throw std::invalid_argument(who + ": phase " + std::to_string(s.phase) + " is not an index " +
                                  "into the " + std::to_string(track.phase_names.size()) +
                                  " phase names");
    }
    if (!(s.t_s > last_t)) throw std::invalid_argument(who + ": t_s must increase");
    last_t = s.t_s;
    const std::vector<double> v = internal::Flatten(s);
    for (std::size_t c = 0; c < m; ++c) {
      const double x = std::round(v[c] / steps[c]);
      if (!std::isfinite(x) || std::abs(x) >= 4.6e18) {
        throw std::invalid_argument(who + ": value " + std::to_string(v[c]) + " of channel " +
                                    std::to_string(c) + " is not finite or too large");
      }
      ints[i * m + c] = static_cast<std::int64_t>(x);
    }
  }
  std::string out(internal::kMagic);
  out.push_back(static_cast<char>(internal::kFormatVersion));
  internal::PutVarint(out, track.phase_names.size());
  for (const std::string& name : track.phase_names) {
    internal::PutVarint(out, name.size());
    out += name;
  }
  internal::PutVarint(out, n);
  internal::PutVarint(out, nq);
  internal::PutVarint(out, nf);
  internal::PutVarint(out, ns);
  for (std::size_t c = 0; c < m; ++c) {
    std::int64_t prev = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t x = ints[i * m + c];
      internal::PutVarint(out, internal::ZigZag(x - prev));
      prev = x;
    }
  }
  return out;
}

model::PoseTrack DecodePoseTrack(std::string_view bytes, const std::string& what) {
  internal::Reader r(bytes, what);
  if (r.Bytes(internal::kMagic.size()) != internal::kMagic) r.Fail("wrong magic");
  const auto version = static_cast<unsigned char>(r.Bytes(1)[0]);
  if (version != internal::kFormatVersion) {
    r.Fail("format version " + std::to_string(version) + ", this vsgrasp reads " +
           std::to_string(internal::kFormatVersion));
  }
  model::PoseTrack track;
  const std::uint64_t phases = r.Varint();
  if (phases > internal::kMaxPhases) r.Fail(std::to_string(phases) + " phase names");
  for (std::uint64_t k = 0; k < phases; ++k) {
    const std::uint64_t len = r.Varint();
    if (len > internal::kMaxNameBytes) r.Fail("a phase name of " + std::to_string(len) + " bytes");
    track.phase_names.emplace_back(r.Bytes(len));
  }
  const std::uint64_t n = r.Varint(), nq = r.Varint(), nf = r.Varint(), ns = r.Varint();
  if (n > internal::kMaxSamples || nq > static_cast<std::uint64_t>(model::kMaxHandDofs) ||
      nf > internal::kMaxPerSample || ns > internal::kMaxPerSample) {
    r.Fail("counts out of range");
  }
  const std::vector<double> steps = internal::ChannelSteps(nq, nf, ns);
  const std::size_t m = steps.size();
  if (n * m > r.left()) r.Fail("truncated: fewer bytes than values");  // ≥ 1 byte per value
  std::vector<std::int64_t> ints(n * m);
  for (std::size_t c = 0; c < m; ++c) {
    std::int64_t prev = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // Wrapping (unsigned) addition: hostile bytes must not overflow a signed integer.
      prev = static_cast<std::int64_t>(static_cast<std::uint64_t>(prev) +
                                       static_cast<std::uint64_t>(internal::UnZigZag(r.Varint())));
      ints[i * m + c] = prev;
    }
  }
  if (r.left() != 0) r.Fail(std::to_string(r.left()) + " trailing bytes");
  track.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t* x = &ints[i * m];
    std::size_t c = 0;
    auto next = [&] {
      const double v = static_cast<double>(x[c]) * steps[c];
      ++c;
      return v;
    };
    model::PoseSample& s = track.samples[i];
    s.t_s = next();
    s.phase = static_cast<int>(x[c++]);
    if (s.phase < 0 || s.phase >= static_cast<int>(phases)) {
      r.Fail("sample " + std::to_string(i) + " has phase " + std::to_string(s.phase));
    }
    auto pose = [&] {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      const double px = next(), py = next(), pz = next();
      const double qw = next(), qx = next(), qy = next(), qz = next();
      Eigen::Quaterniond q(qw, qx, qy, qz);
      if (q.norm() < 0.5) r.Fail("sample " + std::to_string(i) + " has a degenerate rotation");
      q.normalize();
      X.linear() = q.toRotationMatrix();
      X.translation() = Eigen::Vector3d(px, py, pz);
      return X;
    };
    s.X_WH = pose();
    s.q.resize(static_cast<Eigen::Index>(nq));
    for (double& v : s.q) v = next();
    s.X_WO = pose();
    s.F_on_object_W_N.resize(nf);
    for (Eigen::Vector3d& F : s.F_on_object_W_N) {
      for (int k = 0; k < 3; ++k) F[k] = next();
    }
    s.p_contact_W_m.resize(nf);
    for (Eigen::Vector3d& p : s.p_contact_W_m) {
      for (int k = 0; k < 3; ++k) p[k] = next();
    }
    s.detected.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) s.detected[f] = x[c++] != 0;
    s.spring_length_m.resize(ns);
    for (double& v : s.spring_length_m) v = next();
    s.spring_force_N.resize(ns);
    for (double& v : s.spring_force_N) v = next();
  }
  return track;
}

}  // namespace vsg::analysis
