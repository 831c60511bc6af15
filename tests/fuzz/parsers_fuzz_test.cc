// Mutation fuzzing of every parser a user's input reaches: grasp plan JSON, URDF, mesh files
// (OBJ, OFF, PLY, STL), candump log lines and Allegro CAN frames. Valid inputs (the built-in
// plans and hands, meshes the project writes, frames the codec encodes) are mutated by a fixed-
// seed engine — byte flips, insertions, deletions, duplicated ranges, truncation, numbers
// replaced by non-finite or extreme values — and each parser must either accept the result or
// reject it with std::invalid_argument (bad input); any other exception, a crash, or (under
// ASan/UBSan) a memory or undefined-behaviour error is a failure. Accepted results are checked
// further: a plan serialises and reads back to the same JSON, a hand's kinematics evaluate to
// finite values, a mesh validates without throwing, a parsed log line has a valid length.
// A stored pose track (the results store's BLOB, analysis/pose_track.h) is fuzzed the same way:
// an accepted one has consistent sizes in every sample.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "analysis/pose_track.h"
#include "datasets/catalogue.h"
#include "datasets/mesh_io.h"
#include "datasets/plans.h"
#include "datasets/primitives.h"
#include "hardware/allegro_codec.h"
#include "hardware/can_log.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/hand_traits.h"
#include "model/kinematics.h"
#include "model/mesh.h"
#include "tests/test_files.h"

namespace vsg {
namespace {

// The two slowest mutation loops (plan JSON: 8.6 s Release, 96 s under AddressSanitizer and
// UBSan; mesh files: 6.1 s Release) run a quarter of their mutants in a sanitized build (GCC
// defines __SANITIZE_ADDRESS__), the same engine and seeds, so the first quarter of the
// Release run's inputs: the Release run checks every mutant for crashes and wrong exception
// types, the sanitized one adds the memory and undefined-behaviour errors that do not crash on
// that share. It was the sanitized suite's longest test (scripts/test-all.sh, README "CI").
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSanitizedDivisor = 4;
#else
constexpr int kSanitizedDivisor = 1;
#endif
constexpr int Mutants(int release_count) { return release_count / kSanitizedDivisor; }

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  // One to three random edits of `text`.
  std::string Mutate(std::string text) {
    const int edits = 1 + static_cast<int>(Uniform(3));
    for (int e = 0; e < edits; ++e) {
      if (text.empty()) text = "x";
      const std::size_t n = text.size();
      switch (Uniform(7)) {
        case 0:  // flip a bit
          text[Uniform(n)] ^= static_cast<char>(1u << Uniform(8));
          break;
        case 1:  // delete a range
          text.erase(Uniform(n), 1 + Uniform(16));
          break;
        case 2:  // insert random bytes
          text.insert(Uniform(n + 1), RandomBytes(1 + Uniform(8)));
          break;
        case 3: {  // duplicate a range elsewhere
          const std::size_t at = Uniform(n);
          const std::string piece = text.substr(at, 1 + Uniform(64));
          text.insert(Uniform(n + 1), piece);
          break;
        }
        case 4:  // truncate
          text.resize(Uniform(n));
          break;
        case 5:  // replace a number by a hostile one
          ReplaceNumber(&text);
          break;
        default:  // replace a byte by a structural character
          text[Uniform(n)] = "{}[]<>\",:/=\n \t0-."[Uniform(18)];
          break;
      }
    }
    return text;
  }

  std::size_t Uniform(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

 private:
  std::string RandomBytes(std::size_t n) {
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(Uniform(256));
    return s;
  }

  void ReplaceNumber(std::string* text) {
    static constexpr std::array<std::string_view, 10> kHostile = {
        "nan", "NaN", "inf", "-inf", "1e999", "-1e999", "1e-320", "-0", "99999999999999999999",
        "0x1p3"};
    std::size_t start = Uniform(text->size());
    while (start < text->size() && !std::isdigit(static_cast<unsigned char>((*text)[start]))) {
      ++start;
    }
    std::size_t end = start;
    while (end < text->size() && (std::isdigit(static_cast<unsigned char>((*text)[end])) ||
                                  (*text)[end] == '.' || (*text)[end] == 'e' ||
                                  (*text)[end] == '-')) {
      ++end;
    }
    text->replace(start, end - start, kHostile[Uniform(kHostile.size())]);
  }

  std::mt19937_64 rng_;
};

// Runs `body`; it may return or throw std::invalid_argument; anything else fails the test with
// the input that caused it.
template <typename Body>
void ExpectAcceptOrInvalidArgument(const Body& body, const std::string& what, int* accepted) {
  try {
    body();
    ++*accepted;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string_view(e.what()), "") << what << ": empty message";
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": " << typeid(e).name() << " instead of std::invalid_argument: "
                  << e.what();
  }
}

TEST(ParserFuzzTest, StoredPoseTrack) {
  model::PoseTrack track;
  track.phase_names = {"arm_approach", "close", "lift"};
  for (int i = 0; i < 30; ++i) {
    model::PoseSample s;
    s.t_s = 0.01 * (i + 1);
    s.phase = i / 10;
    s.X_WH = Eigen::Translation3d(0.001 * i, -0.2, 0.1) *
             Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ());
    s.q = model::HandVector::Zero(3);
    s.q << 0.1 * i, -0.2, 0.3;
    s.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.05 + 0.0001 * i);
    s.F_on_object_W_N = {Eigen::Vector3d(i > 15 ? 1.5 : 0.0, 0.0, 0.2), Eigen::Vector3d::Zero()};
    s.p_contact_W_m = {Eigen::Vector3d(0.01, 0.0, 0.05), Eigen::Vector3d::Zero()};
    s.detected = {i > 17, false};
    s.spring_length_m = {0.04};
    s.spring_force_N = {0.3 * i};
    track.samples.push_back(std::move(s));
  }
  const std::string seed = analysis::EncodePoseTrack(track);
  Mutator mutator(0x5eed7acc);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::string input = mutator.Mutate(seed);
    ExpectAcceptOrInvalidArgument(
        [&] {
          const model::PoseTrack t = analysis::DecodePoseTrack(input, "fuzz track");
          for (const model::PoseSample& s : t.samples) {
            ASSERT_EQ(s.detected.size(), t.samples[0].detected.size());
            ASSERT_EQ(s.F_on_object_W_N.size(), s.detected.size());
            ASSERT_EQ(s.spring_force_N.size(), s.spring_length_m.size());
            ASSERT_LT(s.phase, static_cast<int>(t.phase_names.size()));
            ASSERT_TRUE(std::isfinite(s.t_s));
          }
        },
        "pose track mutation " + std::to_string(i), &accepted);
  }
  EXPECT_GT(accepted, 0);  // some edits (a changed value) still decode
}

TEST(ParserFuzzTest, GraspPlanJson) {
  Mutator mutator(0x9e3779b97f4a7c15ULL);
  int accepted = 0, runs = 0;
  for (const std::string& name : datasets::BuiltinPlanNames()) {
    const std::string seed(datasets::BuiltinPlanJson(name));
    for (int i = 0; i < Mutants(4000); ++i, ++runs) {
      const std::string input = mutator.Mutate(seed);
      ExpectAcceptOrInvalidArgument(
          [&] {
            const model::GraspPlan plan = model::GraspPlanFromJson(input, "fuzz.json");
            const std::string json = model::ToJson(plan);
            EXPECT_EQ(model::ToJson(model::GraspPlanFromJson(json, "fuzz-roundtrip.json")), json);
          },
          name + " mutation " + std::to_string(i), &accepted);
      if (HasFailure()) return;
    }
  }
  ASSERT_GT(runs, 0) << "no built-in plans to fuzz";
  RecordProperty("accepted", accepted);
  std::printf("plans: %d of %d mutants accepted\n", accepted, runs);
  // Whitespace-only edits keep a plan valid, so some mutations must be accepted; most must not.
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, runs / 2);
}

TEST(ParserFuzzTest, Urdf) {
  Mutator mutator(0x243f6a8885a308d3ULL);
  int accepted = 0;
  for (const auto& entry : datasets::BuiltinHands()) {
    const std::string seed(datasets::BuiltinHandUrdf(entry.name));
    for (int i = 0; i < 1000; ++i) {
      const std::string input = mutator.Mutate(seed);
      ExpectAcceptOrInvalidArgument(
          [&] {
            const model::Hand hand = model::Hand::FromUrdf(input, "fuzz.urdf");
            model::HandKinematics kin(hand);
            model::HandVector q = model::HandVector::Zero(hand.num_coordinates());
            kin.Update(q);
            for (int f = 0; f < static_cast<int>(hand.fingers().size()); ++f) {
              EXPECT_TRUE(kin.p_HS(f).allFinite()) << entry.name << " mutation " << i;
            }
          },
          entry.name + " mutation " + std::to_string(i), &accepted);
      if (HasFailure()) return;
    }
  }
  EXPECT_GT(accepted, 0);
}

// The hand traits sidecars: every mutant parses or is rejected with std::invalid_argument; an
// accepted one holds a known kind and a finite noise that is > 0 (0 for "none").
TEST(ParserFuzzTest, HandTraitsJson) {
  Mutator mutator(0x13198a2e03707344ULL);
  int accepted = 0;
  int runs = 0;
  for (const auto& entry : datasets::BuiltinHands()) {
    const std::string seed(datasets::BuiltinHandTraitsText(entry.name));
    for (int i = 0; i < 1000; ++i, ++runs) {
      const std::string input = mutator.Mutate(seed);
      ExpectAcceptOrInvalidArgument(
          [&] {
            const model::HandTraits t = model::HandTraitsFromJson(input, "fuzz.traits.json");
            EXPECT_FALSE(t.thumb_finger.empty());
            EXPECT_TRUE(std::isfinite(t.torque_noise_N_m));
            EXPECT_TRUE(t.torque_sensing == model::TorqueSensing::kNone ? t.torque_noise_N_m == 0.0
                                                                        : t.torque_noise_N_m > 0.0);
            EXPECT_EQ(model::TorqueSensingFromString(model::ToString(t.torque_sensing)),
                      t.torque_sensing);
          },
          entry.name + " traits mutation " + std::to_string(i), &accepted);
      if (HasFailure()) return;
    }
  }
  std::printf("hand traits: %d of %d mutants accepted\n", accepted, runs);
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, runs / 2);
}

TEST(ParserFuzzTest, MeshFiles) {
  const auto dir = testing::TestDir("fuzz_mesh");
  const model::TriangleMesh box = datasets::MakeBoxMesh(Eigen::Vector3d(0.05, 0.04, 0.09));
  Mutator mutator(0x13198a2e03707344ULL);
  int accepted = 0;
  struct Seed {
    const char* file;
    bool binary;
  };
  for (const Seed& s : {Seed{"box.obj", false}, Seed{"box.off", false}, Seed{"box.ply", false},
                        Seed{"box_b.ply", true}, Seed{"box.stl", false}, Seed{"box_b.stl", true}}) {
    const auto seed_path = dir / s.file;
    datasets::WriteMesh(seed_path, box, datasets::MeshFormatFromPath(seed_path), s.binary);
    const std::string seed = testing::ReadWholeFile(seed_path);
    const auto path = dir / (std::string("mutant") + seed_path.extension().string());
    for (int i = 0; i < Mutants(100); ++i) {
      {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        const std::string input = mutator.Mutate(seed);
        out.write(input.data(), static_cast<std::streamsize>(input.size()));
      }
      ExpectAcceptOrInvalidArgument(
          [&] {
            const model::TriangleMesh mesh = datasets::ReadMesh(path);
            (void)model::ValidateMesh(mesh);
          },
          std::string(s.file) + " mutation " + std::to_string(i), &accepted);
      if (HasFailure()) return;
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(ParserFuzzTest, CandumpLines) {
  hardware::AllegroCodec codec(0);
  std::array<char, hardware::kCandumpLineMax> buf{};
  const hardware::CanFrame frame = codec.EncodeServoOn();
  (void)hardware::FormatCandumpLine(frame, "can0", buf.data());
  const std::string seed = buf.data();
  Mutator mutator(0xa4093822299f31d0ULL);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::string line = mutator.Mutate(seed);
    hardware::CanLogRecord record;
    std::string error;
    if (hardware::ParseCandumpLine(line, &record, &error)) {
      ++accepted;
      ASSERT_LE(record.frame.dlc, 8) << line;
    } else {
      ASSERT_FALSE(error.empty()) << "a rejected line needs a reason: " << line;
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(ParserFuzzTest, AllegroFramesDecodeOrReject) {
  hardware::AllegroCodec codec(0);
  std::mt19937_64 rng(0x082efa98ec4e6c89ULL);
  int decoded = 0;
  for (int i = 0; i < 200000; ++i) {
    hardware::CanFrame f;
    f.id = static_cast<std::uint32_t>(rng() & 0x7ff);
    const std::uint64_t bits = rng();
    f.rtr = (bits & 1u) != 0 && (bits & 6u) == 0;
    f.error = (bits & 0x18u) == 0x18u;
    f.dlc = static_cast<std::uint8_t>((bits >> 8) % 9);
    const std::uint64_t payload = rng();
    for (int b = 0; b < f.dlc; ++b) f.data[static_cast<std::size_t>(b)] = (payload >> (8 * b)) & 0xff;
    hardware::AllegroMessage message;
    if (codec.Decode(f, &message) == hardware::CodecStatus::kOk) ++decoded;
  }
  // Some random frames carry one of the device's message ids with a fitting length.
  EXPECT_GT(decoded, 0);
}

}  // namespace
}  // namespace vsg
