// A hand the code has never heard of, end to end through the real `vsgrasp`: the three-finger
// test gripper tests/hands/vsg-gripper3.urdf with its traits sidecar (thumb "anchor", an
// external-torque estimate of σ 0.002 N·m, no bus) plans the glue stick, the plan simulates,
// and a tiny coverage map runs — with no code change beyond those two files. The assertions
// are what a wrong reading of the traits would break: the thumb (first finger, thumb springs)
// is the finger the traits name, and the torque sensing in the plan (the threshold's σ, no
// eq. 11 feedback) is the traits', not the defaults' joint torque sensors.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli/run_cli.h"

namespace {

using vsg::testing::CliResult;
using vsg::testing::RunCli;
namespace fs = std::filesystem;

// A fresh folder holding a copy of the test hand (with its sidecar when `with_traits`).
fs::path HandFolder(const std::string& name, bool with_traits) {
  const fs::path dir =
      fs::temp_directory_path() / ("vsgrasp_third_hand_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path src = vsg::test_paths::SourcePath("tests/hands");
  fs::copy_file(src / "vsg-gripper3.urdf", dir / "vsg-gripper3.urdf");
  if (with_traits) {
    fs::copy_file(src / "vsg-gripper3.traits.json", dir / "vsg-gripper3.traits.json");
  }
  return dir;
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(ThirdHandCliTest, PlansSimulatesAndMapsWithTheTraitsItsFilesGive) {
  const fs::path dir = HandFolder("ok", true);

  // Plan. The hand is named by the file name relative to the folder, so the plan finds it
  // there again (simulate and coverage load the plan's hand).
  const CliResult plan =
      RunCli("plan --hand vsg-gripper3.urdf --object glue-stick -o plan.json", dir);
  ASSERT_EQ(plan.rc, 0) << plan.out << plan.err;
  EXPECT_EQ(plan.err.find("no traits file"), std::string::npos) << plan.err;
  const nlohmann::json p = ReadJson(dir / "plan.json");
  EXPECT_EQ(p["hand"]["name"], "vsg-gripper3.urdf");
  // The thumb is the traits' "anchor": listed first, and every thumb spring joins it to
  // another finger (the planner would have picked no thumb at all by the default "thumb").
  ASSERT_GE(p["fingers"].size(), 2u);
  EXPECT_EQ(p["fingers"][0]["name"], "anchor");
  for (const auto& s : p["thumb_springs"]) EXPECT_NE(s["finger"], "anchor");
  EXPECT_EQ(p["thumb_springs"].size(), p["fingers"].size() - 1);
  // Torque sensing from the traits: an external-torque estimate, so k_τ = 1 (no eq. 11
  // feedback; joint torque sensors would give 1.5) and the threshold is 5 σ of the traits'
  // 0.002 N·m as it is (joint torque sensors would give 5 σ_f of 0.005 N·m filtered, 0.0092).
  EXPECT_EQ(p["torque_feedback"]["k_tau"].get<double>(), 1.0);
  EXPECT_NEAR(p["contact_detection"]["threshold_N_m"].get<double>(), 5 * 0.002, 1e-15);
  EXPECT_NE(p["rationale"].get<std::string>().find("Torque sensing: external_estimate"),
            std::string::npos)
      << p["rationale"];

  // Simulate the plan at zero error: it runs to an outcome (reported, whichever it is).
  const CliResult sim = RunCli("simulate --plan plan.json --json", dir);
  ASSERT_EQ(sim.rc, 0) << sim.out << sim.err;
  const nlohmann::json trial = nlohmann::json::parse(sim.out);
  EXPECT_TRUE(trial.contains("outcome")) << sim.out;

  // A tiny coverage map: 3 × 3 cells, one trial each, both controllers, run from the folder
  // above: --hand says where the plan's hand is (the plan names it by its file name).
  const CliResult map = RunCli(
      "coverage --plan ok/plan.json --hand ok/vsg-gripper3.urdf --range-mm 10 --step-mm 10 "
      "--trials 1 --jobs 1 --db ok/map.sqlite --json",
      dir.parent_path());
  ASSERT_EQ(map.rc, 0) << map.out << map.err;
  EXPECT_TRUE(fs::exists(dir / "map.sqlite"));
  EXPECT_EQ(map.err.find("warning"), std::string::npos) << map.err;
  // Another hand is not the plan's: bad input before any trial, naming the flag and the hash.
  const CliResult other = RunCli(
      "coverage --plan plan.json --hand allegro-v4 --range-mm 10 --step-mm 10 --trials 1 "
      "--db other.sqlite",
      dir);
  EXPECT_EQ(other.rc, 3) << other.out << other.err;
  EXPECT_NE(other.err.find("--hand 'allegro-v4': plan 'plan.json' was made for hand "
                           "'vsg-gripper3.urdf' with URDF SHA-256 "),
            std::string::npos)
      << other.err;
  EXPECT_FALSE(fs::exists(dir / "other.sqlite"));
  EXPECT_EQ(sim.err.find("warning"), std::string::npos) << sim.err;

  // The sidecar edited after planning (another noise figure): the plan records the traits'
  // hash, so simulating it says the traits changed.
  std::string traits = vsg::testing::ReadWholeFile(dir / "vsg-gripper3.traits.json");
  const std::size_t at = traits.find("\"noise_N_m\": 0.002");
  ASSERT_NE(at, std::string::npos) << traits;
  traits.replace(at, 18, "\"noise_N_m\": 0.003");
  std::ofstream(dir / "vsg-gripper3.traits.json", std::ios::trunc) << traits;
  const CliResult changed = RunCli("simulate --plan plan.json --json", dir);
  EXPECT_EQ(changed.rc, 0) << changed.out << changed.err;
  EXPECT_NE(changed.err.find("vsgrasp simulate: warning: plan 'plan.json' was made with the "
                             "traits of hand 'vsg-gripper3.urdf' hashing to "),
            std::string::npos)
      << changed.err;
}

// Without its sidecar the same URDF is read by the documented defaults, which name no finger
// of this hand as the thumb: bad input naming the file and the rule, exit 3. So the plan above
// is the sidecar's doing.
TEST(ThirdHandCliTest, WithoutItsTraitsTheHandHasNoThumb) {
  const fs::path dir = HandFolder("bare", false);
  const CliResult r = RunCli("plan --hand vsg-gripper3.urdf --object glue-stick", dir);
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("URDF 'vsg-gripper3.urdf': the thumb 'thumb' (hand traits: defaults) "
                       "needs exactly one fingertip link 'thumb_tip' (found 0)"),
            std::string::npos)
      << r.err;
}

// A sidecar that breaks a rule is bad input naming the sidecar, the element and the rule.
TEST(ThirdHandCliTest, BadSidecarIsBadInput) {
  const fs::path dir = HandFolder("bad", false);
  std::ofstream(dir / "vsg-gripper3.traits.json")
      << R"({"schema": 1, "thumb": {"finger": "anchor", "source": "s"},
             "torque_sensing": {"kind": "strain_gauge", "noise_N_m": 0.002, "source": "s"},
             "bus": {"protocol": null, "source": "s"}})";
  const CliResult r = RunCli("plan --hand vsg-gripper3.urdf --object glue-stick", dir);
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("hand traits 'vsg-gripper3.traits.json': torque_sensing.kind: torque "
                       "sensing 'strain_gauge': expected one of joint_torque_sensor, "
                       "external_estimate, none"),
            std::string::npos)
      << r.err;
}

}  // namespace
