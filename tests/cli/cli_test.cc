// End-to-end tests of the `vsgrasp` command: exit codes, messages and JSON output, by running
// the real executable.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace {

struct Result {
  int rc{-1};
  std::string out;
  std::string err;
};

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `vsgrasp ARGS` with stdout and stderr captured in temporary files.
Result RunCli(const std::string& args) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vsgrasp_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto out = dir / "out.txt", err = dir / "err.txt";
  const std::string cmd = std::string(VSG_CLI_PATH) + " " + args + " >" + out.string() + " 2>" +
                          err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

TEST(CliTest, VersionAndHelp) {
  const Result v = RunCli("--version");
  EXPECT_EQ(v.rc, 0);
  EXPECT_NE(v.out.find("vsgrasp 0."), std::string::npos) << v.out;
  const Result h = RunCli("inspect --help");
  EXPECT_EQ(h.rc, 0);
  EXPECT_NE(h.out.find("--joints"), std::string::npos);
}

TEST(CliTest, BadUsageExitsTwo) {
  EXPECT_EQ(RunCli("").rc, 2);
  EXPECT_EQ(RunCli("no-such-subcommand").rc, 2);
  EXPECT_EQ(RunCli("inspect").rc, 2);  // missing target
  EXPECT_EQ(RunCli("hands --no-such-flag").rc, 2);
  EXPECT_EQ(RunCli("inspect glue-stick --mass-kg -1").rc, 2);
}

TEST(CliTest, CataloguesListBuiltins) {
  const Result hands = RunCli("hands --json");
  ASSERT_EQ(hands.rc, 0) << hands.err;
  const auto jh = nlohmann::json::parse(hands.out);
  ASSERT_EQ(jh.size(), 2u);
  EXPECT_EQ(jh[0]["name"], "dlr-hit-ii");
  EXPECT_EQ(jh[0]["dof"], 15);
  EXPECT_EQ(jh[1]["name"], "allegro-v4");
  EXPECT_EQ(jh[1]["dof"], 16);
  const Result objects = RunCli("objects --json");
  ASSERT_EQ(objects.rc, 0) << objects.err;
  const auto jo = nlohmann::json::parse(objects.out);
  std::vector<std::string> names;
  for (const auto& o : jo) names.push_back(o["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"glue-stick", "spray-bottle", "box", "sphere"}));
}

TEST(CliTest, UnknownTargetExitsThreeNamingIt) {
  const Result r = RunCli("inspect no-such-thing");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("unknown object 'no-such-thing'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("glue-stick"), std::string::npos) << r.err;
  const Result f = RunCli("inspect /nonexistent/hand.urdf");
  EXPECT_EQ(f.rc, 3);
  EXPECT_NE(f.err.find("'/nonexistent/hand.urdf': no such file"), std::string::npos) << f.err;
}

// The index finger of the DLR/HIT II is planar in its flexion plane: the tip frame lies
// 55 mm · e(θ1) + 25 mm · e(θ1+θ2) + 25 mm · e(θ1+2θ2) from the flexion axis (coupled
// distal joint), so its distance from the finger base is known in closed form.
TEST(CliTest, InspectHandKinematicsMatchesClosedFormReach) {
  const double t1 = 0.6, t2 = 0.4;
  const Result r = RunCli("inspect dlr-hit-ii --json --joints index_j0=0,index_j1=" +
                       std::to_string(t1) + ",index_j2=" + std::to_string(t2));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["num_fingers"], 5);
  EXPECT_EQ(j["num_movable_joints"], 20);
  EXPECT_EQ(j["num_dof"], 15);
  EXPECT_EQ(j["fingers"][0]["name"], "thumb");
  const auto& k = j["kinematics"][1];
  ASSERT_EQ(k["finger"], "index");
  const Eigen::Vector3d tip(k["tip_frame_origin_m"][0], k["tip_frame_origin_m"][1],
                            k["tip_frame_origin_m"][2]);
  const Eigen::Vector3d base(-0.002529881, 0.036800135, 0.108743545);  // hands.md, [DH] p.3
  const double x = 0.055 * std::cos(t1) + 0.025 * std::cos(t1 + t2) + 0.025 * std::cos(t1 + 2 * t2);
  const double y = 0.055 * std::sin(t1) + 0.025 * std::sin(t1 + t2) + 0.025 * std::sin(t1 + 2 * t2);
  EXPECT_NEAR((tip - base).norm(), std::hypot(x, y), 1e-9);
  // Jacobian: 3 × 3 in the finger's actuated coordinates.
  EXPECT_EQ(k["sphere_center_jacobian_m_per_rad"].size(), 3u);
  EXPECT_EQ(k["sphere_center_jacobian_m_per_rad"][0].size(), 3u);
  EXPECT_NEAR(k["sphere_radius_m"].get<double>(), 0.0093, 1e-12);
}

// `inspect` shows the traits a hand was loaded with (datasets/hands/*.traits.json).
TEST(CliTest, InspectHandShowsItsTraits) {
  Result r = RunCli("inspect allegro-v4 --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  auto t = nlohmann::json::parse(r.out)["traits"];
  EXPECT_EQ(t["source"], "builtin:allegro-v4.traits.json");
  EXPECT_EQ(t["from_file"], true);
  EXPECT_EQ(t["thumb"], "thumb");
  EXPECT_EQ(t["torque_sensing"], "external_estimate");
  EXPECT_EQ(t["torque_noise_N_m"], 0.002);
  EXPECT_EQ(t["bus_protocol"], "allegro-v4");
  r = RunCli("inspect dlr-hit-ii");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("traits      thumb thumb, torque sensing joint_torque_sensor (sigma 0.005 "
                       "N m), bus none (builtin:dlr-hit-ii.traits.json)"),
            std::string::npos)
      << r.out;
}

TEST(CliTest, JointsFlagIsValidated) {
  Result r = RunCli("inspect dlr-hit-ii --joints index_j3=0.2");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("coupled to 'index_j2'"), std::string::npos) << r.err;
  r = RunCli("inspect dlr-hit-ii --joints index_j1=3.0");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("outside its limits"), std::string::npos) << r.err;
  r = RunCli("inspect dlr-hit-ii --joints index_j1=abc");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("finite number"), std::string::npos) << r.err;
  r = RunCli("inspect dlr-hit-ii --joints wrist=0");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("no actuated joint 'wrist'"), std::string::npos) << r.err;
}

TEST(CliTest, InspectBuiltinObjectMassProperties) {
  const Result r = RunCli("inspect glue-stick --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_NEAR(j["mass_kg"].get<double>(), 0.040, 1e-12);
  // A φ30 × 100 mm cylinder: the mesh volume is within 1 % of π r² h.
  EXPECT_NEAR(j["volume_m3"].get<double>(), M_PI * 0.015 * 0.015 * 0.1, 0.01 * 7.07e-5);
  EXPECT_NEAR(j["dimensions_m"][2].get<double>(), 0.100, 1e-9);
}

TEST(CliTest, InvalidMeshFileIsReportedAndExitsThree) {
  const auto dir = std::filesystem::temp_directory_path() / "vsgrasp_cli_test_mesh";
  std::filesystem::create_directories(dir);
  const auto path = dir / "open_tetra.obj";
  std::ofstream(path) << "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 2 3 4\n";
  const Result r = RunCli("inspect " + path.string() + " --json");
  EXPECT_EQ(r.rc, 3);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_EQ(j["issues"][0]["defect"], "open");
  EXPECT_NE(r.err.find("not a valid closed object mesh"), std::string::npos);
}

TEST(CliTest, YcbMeshInspects) {
  const char* ycb = std::getenv("VSG_YCB_DIR");
  if (ycb == nullptr || !std::filesystem::is_directory(ycb)) {
    GTEST_SKIP() << "VSG_YCB_DIR is not set to the YCB mesh folder (shared/datasets/ycb); skipped";
  }
  const Result r = RunCli("inspect " + (std::filesystem::path(ycb) / "025_mug.ply").string() +
                       " --mass-kg 0.3 --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_NEAR(j["mass_kg"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(j["mesh"]["shells"], 1);
}

}  // namespace
