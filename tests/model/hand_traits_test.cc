#include "model/hand_traits.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "model/hand.h"
#include "tests/expect_throws.h"

namespace vsg::model {
namespace {

using vsg::testing::ExpectThrowsWith;

std::string ReadSource(const char* relative) {
  std::ifstream in(vsg::test_paths::SourcePath(relative), std::ios::binary);
  if (!in) throw std::runtime_error(std::string("cannot open ") + relative);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

constexpr const char* kValid = R"({
  "schema": 1,
  "thumb": {"finger": "anchor", "source": "s1"},
  "torque_sensing": {"kind": "external_estimate", "noise_N_m": 0.003, "source": "s2"},
  "bus": {"protocol": "some-bus", "source": "s3"}
})";

// Replaces the first occurrence of `from` in kValid.
std::string Edited(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in kValid");
  return s.replace(at, from.size(), to);
}

TEST(TorqueSensingTest, RoundTripsEveryValueThroughItsName) {
  std::set<std::string_view> names;
  for (const auto& [value, name] : kTorqueSensingNames.entries()) {
    EXPECT_EQ(ToString(value), name);
    EXPECT_EQ(TorqueSensingFromString(ToString(value)), value);
    names.insert(name);
  }
  // Every enumerator is in the table once, under a distinct name.
  EXPECT_EQ(names.size(), 3u);
  EXPECT_EQ(ToString(TorqueSensing::kJointTorqueSensor), "joint_torque_sensor");
  EXPECT_EQ(ToString(TorqueSensing::kExternalEstimate), "external_estimate");
  EXPECT_EQ(ToString(TorqueSensing::kNone), "none");
}

TEST(TorqueSensingTest, RejectsUnknownNamesListingTheAcceptedOnes) {
  ExpectThrowsWith([] { TorqueSensingFromString("auto"); },
                   "torque sensing 'auto': expected one of joint_torque_sensor, "
                   "external_estimate, none");
  ExpectThrowsWith([] { TorqueSensingFromString("Joint_Torque_Sensor"); }, "expected one of");
}

TEST(HandTraitsTest, ReadsEveryField) {
  const HandTraits t = HandTraitsFromJson(kValid, "x.traits.json");
  EXPECT_EQ(t.thumb_finger, "anchor");
  EXPECT_EQ(t.torque_sensing, TorqueSensing::kExternalEstimate);
  EXPECT_EQ(t.torque_noise_N_m, 0.003);
  EXPECT_EQ(t.bus_protocol, "some-bus");
  EXPECT_TRUE(t.from_file);
  EXPECT_EQ(t.source, "x.traits.json");
  EXPECT_EQ(t.DefaultsNote("x.urdf"), "");
}

TEST(HandTraitsTest, NullProtocolIsNoBusAndNoneNeedsZeroNoise) {
  const HandTraits t = HandTraitsFromJson(Edited("\"some-bus\"", "null"), "x.traits.json");
  EXPECT_TRUE(t.bus_protocol.empty());
  const HandTraits none =
      HandTraitsFromJson(Edited(R"("kind": "external_estimate", "noise_N_m": 0.003)",
                                R"("kind": "none", "noise_N_m": 0)"),
                         "n.traits.json");
  EXPECT_EQ(none.torque_sensing, TorqueSensing::kNone);
  EXPECT_EQ(none.torque_noise_N_m, 0.0);
}

TEST(HandTraitsTest, DefaultsAreStatedNotSilent) {
  const HandTraits d;
  EXPECT_FALSE(d.from_file);
  EXPECT_EQ(d.thumb_finger, "thumb");
  EXPECT_EQ(d.torque_sensing, TorqueSensing::kJointTorqueSensor);
  EXPECT_EQ(d.torque_noise_N_m, 0.005);
  EXPECT_EQ(d.DefaultsNote("my.urdf"),
            "note: hand 'my.urdf' has no traits file (<stem>.traits.json): assuming thumb "
            "'thumb', torque sensing joint_torque_sensor (sigma 0.005 N m), no bus protocol");
}

TEST(HandTraitsTest, RejectsBadDocumentsNamingFileElementAndRule) {
  const std::string f = "hand traits 'x.traits.json': ";
  auto rejects = [&](const std::string& json, const std::string& text) {
    ExpectThrowsWith([&] { HandTraitsFromJson(json, "x.traits.json"); }, f + text);
  };
  rejects("{", "document: not valid JSON");
  rejects("[]", "document: must be an object");
  rejects(Edited("\"schema\": 1", "\"schema\": 2"),
          "schema: must be the integer 1 (the only version this vsgrasp reads)");
  rejects(Edited("\"schema\": 1,", "\"schema\": 1, \"extra\": true,"),
          "document.extra: unknown member (expected schema, thumb, torque_sensing, bus, "
          "joint_position (optional))");
  rejects(Edited(R"("bus": {"protocol": "some-bus", "source": "s3"})", R"("x": 1)"),
          "document.x: unknown member");
  rejects(Edited(R"(,
  "bus": {"protocol": "some-bus", "source": "s3"})",
                 ""),
          "document.bus: required member is missing");
  rejects(Edited(R"("finger": "anchor", )", ""), "thumb.finger: required member is missing");
  rejects(Edited(R"("anchor")", R"("")"), "thumb.finger: must not be empty");
  rejects(Edited(R"("anchor")", "3"), "thumb.finger: must be a string");
  rejects(Edited(R"("source": "s1")", R"("source": "")"), "thumb.source: must not be empty");
  rejects(Edited("external_estimate", "torque_sensor"),
          "torque_sensing.kind: torque sensing 'torque_sensor': expected one of "
          "joint_torque_sensor, external_estimate, none");
  rejects(Edited("0.003", "0"), "torque_sensing.noise_N_m: must be finite and > 0 [N m]");
  rejects(Edited("0.003", "-0.001"), "torque_sensing.noise_N_m: must be finite and > 0 [N m]");
  rejects(Edited("0.003", "\"0.003\""), "torque_sensing.noise_N_m: must be a number [N m]");
  rejects(Edited(R"("kind": "external_estimate")", R"("kind": "none")"),
          "torque_sensing.noise_N_m: must be 0 for kind \"none\" (no torque signal)");
  rejects(Edited(R"("source": "s2")", R"("source": "s2", "sigma": 1)"),
          "torque_sensing.sigma: unknown member (expected kind, noise_N_m, source)");
  rejects(Edited(R"("bus": {"protocol": "some-bus", "source": "s3"})", R"("bus": null)"),
          "bus: must be an object");
  rejects(Edited(R"("some-bus")", R"("")"), "bus.protocol: must not be empty");
  rejects(Edited("\"schema\": 1,", "\"schema\": 1, \"schema\": 1,"),
          "document.schema: duplicate member");
  rejects(Edited(R"("source": "s2")", R"("source": "s2", "kind": "none")"),
          "torque_sensing.kind: duplicate member");
}

// The optional joint position resolution: absent means exact readings; present, it needs a
// positive finite number of radians and a source like every other fact.
TEST(HandTraitsTest, JointPositionResolutionIsOptionalAndValidated) {
  EXPECT_EQ(HandTraitsFromJson(kValid, "x.traits.json").joint_position_resolution_rad, 0.0);
  const std::string bus = R"("bus": {"protocol": "some-bus", "source": "s3"})";
  auto with = [&](const std::string& block) {
    return Edited(bus, bus + ",\n  \"joint_position\": " + block);
  };
  const HandTraits t =
      HandTraitsFromJson(with(R"({"resolution_rad": 8.876e-5, "source": "s4"})"), "x.traits.json");
  EXPECT_EQ(t.joint_position_resolution_rad, 8.876e-5);
  const std::string f = "hand traits 'x.traits.json': ";
  auto rejects = [&](const std::string& json, const std::string& text) {
    ExpectThrowsWith([&] { HandTraitsFromJson(json, "x.traits.json"); }, f + text);
  };
  rejects(with(R"({"resolution_rad": 0, "source": "s4"})"),
          "joint_position.resolution_rad: must be finite and > 0 [rad]");
  rejects(with(R"({"resolution_rad": -1e-4, "source": "s4"})"),
          "joint_position.resolution_rad: must be finite and > 0 [rad]");
  rejects(with(R"({"resolution_rad": "1e-4", "source": "s4"})"),
          "joint_position.resolution_rad: must be a number [rad]");
  rejects(with(R"({"resolution_rad": 1e-4})"), "joint_position.source: required member is missing");
  rejects(with(R"({"resolution_rad": 1e-4, "source": "s4", "bits": 16})"),
          "joint_position.bits: unknown member (expected resolution_rad, source)");
  rejects(with("null"), "joint_position: must be an object");
}

// The Allegro's sidecar gives the resolution of its CAN position frames (333.3/65536 degrees a
// count, hardware/allegro_codec.h), the DLR/HIT II's none (its readings are taken as exact).
TEST(HandTraitsTest, BuiltinSidecarsGiveThePositionResolutionTheyKnow) {
  const double count_rad = 333.3 / 65536.0 * 3.14159265358979323846 / 180.0;
  const HandTraits allegro =
      HandTraitsFromJson(ReadSource("datasets/hands/allegro-v4.traits.json"), "allegro");
  EXPECT_NEAR(allegro.joint_position_resolution_rad, count_rad, 1e-8);
  const HandTraits dlr =
      HandTraitsFromJson(ReadSource("datasets/hands/dlr-hit-ii.traits.json"), "dlr");
  EXPECT_EQ(dlr.joint_position_resolution_rad, 0.0);
}

// The thumb is the finger the traits name: the gripper test hand's "anchor" becomes the first
// finger and the thumb; without its traits the URDF has no thumb by the default convention.
TEST(HandTraitsTest, TheTraitsNameTheThumb) {
  const std::string urdf = ReadSource("tests/hands/vsg-gripper3.urdf");
  HandTraits traits;
  traits.thumb_finger = "anchor";
  traits.source = "test";
  const Hand hand = Hand::FromUrdf(urdf, "vsg-gripper3.urdf", traits);
  ASSERT_EQ(hand.num_fingers(), 3);
  EXPECT_EQ(hand.fingers()[0].name, "anchor");
  EXPECT_TRUE(hand.fingers()[0].is_thumb);
  EXPECT_FALSE(hand.fingers()[1].is_thumb);
  EXPECT_FALSE(hand.fingers()[2].is_thumb);
  EXPECT_EQ(hand.traits().thumb_finger, "anchor");
  // Another choice of thumb reorders the fingers: the traits, not the file, decide.
  traits.thumb_finger = "right";
  const Hand other = Hand::FromUrdf(urdf, "vsg-gripper3.urdf", traits);
  EXPECT_EQ(other.fingers()[0].name, "right");
  EXPECT_TRUE(other.fingers()[0].is_thumb);
  ExpectThrowsWith([&] { Hand::FromUrdf(urdf, "vsg-gripper3.urdf"); },
                   "URDF 'vsg-gripper3.urdf': the thumb 'thumb' (hand traits: defaults) needs "
                   "exactly one fingertip link 'thumb_tip' (found 0)");
}

// The committed sidecar of the test hand parses, with the facts the tests rely on.
TEST(HandTraitsTest, GripperSidecarParses) {
  const HandTraits t =
      HandTraitsFromJson(ReadSource("tests/hands/vsg-gripper3.traits.json"), "gripper");
  EXPECT_EQ(t.thumb_finger, "anchor");
  EXPECT_EQ(t.torque_sensing, TorqueSensing::kExternalEstimate);
  EXPECT_EQ(t.torque_noise_N_m, 0.002);
  EXPECT_TRUE(t.bus_protocol.empty());
}

// A plan keeps HandTraitsSha256 of the traits it was made with, so the hash must not drift
// between versions of vsgrasp: the digests below are Python's hashlib.sha256 of the canonical
// text (json.dumps with sorted keys and no spaces), an implementation independent of ours.
TEST(HandTraitsTest, Sha256IsOfTheCanonicalValuesAndStable) {
  const HandTraits defaults;
  EXPECT_EQ(HandTraitsSha256(defaults),
            "5b6ef18c0f242ca2827c61de2435fa31c987fa62a8b0f1ba156228114e295662");
  HandTraits allegro;
  allegro.torque_sensing = TorqueSensing::kExternalEstimate;
  allegro.torque_noise_N_m = 0.002;
  allegro.bus_protocol = "allegro-v4";
  allegro.joint_position_resolution_rad = 8.876e-5;
  EXPECT_EQ(HandTraitsSha256(allegro),
            "eeb4b2a390f192f52b6b37ab546dc4f98ca0cf63215da6b65d8e227d59691193");
  // Provenance is not content: a file's values equal to the defaults hash as the defaults.
  HandTraits from_file = defaults;
  from_file.from_file = true;
  from_file.source = "lab/hand.traits.json";
  EXPECT_EQ(HandTraitsSha256(from_file), HandTraitsSha256(defaults));
  // Every value is in it.
  std::set<std::string> hashes{HandTraitsSha256(defaults)};
  HandTraits t = defaults;
  t.thumb_finger = "finger_0";
  hashes.insert(HandTraitsSha256(t));
  t = defaults;
  t.torque_sensing = TorqueSensing::kExternalEstimate;
  hashes.insert(HandTraitsSha256(t));
  t = defaults;
  t.torque_noise_N_m = 0.0050000001;
  hashes.insert(HandTraitsSha256(t));
  t = defaults;
  t.bus_protocol = "allegro-v4";
  hashes.insert(HandTraitsSha256(t));
  t = defaults;
  t.joint_position_resolution_rad = 1e-4;
  hashes.insert(HandTraitsSha256(t));
  EXPECT_EQ(hashes.size(), 6u);
}

}  // namespace
}  // namespace vsg::model
