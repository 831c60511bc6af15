// Plans travel (issue 15, item 2): `vsgrasp plan -o` records the mesh by its path relative to
// the plan file and its SHA-256, so `simulate` and `coverage` find it from any working folder;
// a mesh changed by one byte or removed is bad input (exit 3) naming the plan and the mesh.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "tests/cli/run_cli.h"

namespace {

using vsg::testing::CliResult;
using vsg::testing::RunCli;
namespace fs = std::filesystem;

// A closed, outward-oriented cylinder of radius r and height h [m], base on z = 0, as OBJ text
// (the glue stick's size: a mesh the planner grasps like the built-in one).
std::string CylinderObj(double r, double h, int segments) {
  std::ostringstream s;
  s.precision(17);
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    s << "v " << r * std::cos(a) << ' ' << r * std::sin(a) << " 0\n";
    s << "v " << r * std::cos(a) << ' ' << r * std::sin(a) << ' ' << h << "\n";
  }
  s << "v 0 0 0\nv 0 0 " << h << "\n";
  const int bottom = 2 * segments + 1, top = 2 * segments + 2;  // OBJ indices are 1-based
  for (int k = 0; k < segments; ++k) {
    const int b0 = 2 * k + 1, t0 = 2 * k + 2;
    const int b1 = 2 * ((k + 1) % segments) + 1, t1 = 2 * ((k + 1) % segments) + 2;
    s << "f " << b0 << ' ' << b1 << ' ' << t1 << "\n";
    s << "f " << b0 << ' ' << t1 << ' ' << t0 << "\n";
    s << "f " << bottom << ' ' << b1 << ' ' << b0 << "\n";
    s << "f " << top << ' ' << t0 << ' ' << t1 << "\n";
  }
  return s.str();
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  ASSERT_TRUE(f.good()) << p;
}

// `simulate` with an unwritable --log: every input (plan, hand, object) is loaded and checked
// first, then the log is opened and refused; so exit 3 naming --log (not the mesh) proves the
// mesh was found and matched without running a trial.
CliResult SimulateLoadOnly(const fs::path& plan, const fs::path& cwd) {
  return RunCli("simulate --plan '" + plan.string() + "' --log /nonexistent/dir/t.csv", cwd);
}

class PlanTravelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    a_ = root_.path() / "A";
    b_ = root_.path() / "B";
    fs::create_directories(a_ / "meshes");
    fs::create_directories(b_);
    mesh_ = a_ / "meshes" / "stick.obj";
    Write(mesh_, CylinderObj(0.015, 0.100, 48));
    plan_ = a_ / "stick_plan.json";
    // Planned from folder A with relative paths, as a user would.
    const CliResult r =
        RunCli("plan --hand dlr-hit-ii --object meshes/stick.obj -o stick_plan.json", a_);
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    ASSERT_TRUE(fs::exists(plan_));
  }

  vsg::testing::TempDir root_{"plan_travel"};
  fs::path a_, b_, mesh_, plan_;
};

TEST_F(PlanTravelTest, PlanRecordsTheMeshRelativeToThePlanFile) {
  const auto j = nlohmann::json::parse(vsg::testing::ReadWholeFile(plan_));
  EXPECT_EQ(j.at("schema"), "vsgrasp.grasp_plan/2");
  EXPECT_EQ(j.at("object").at("name"), "stick.obj");
  EXPECT_EQ(j.at("object").at("path"), "meshes/stick.obj");
  // The hash is the SHA-256 of the mesh bytes, the same one `inspect` reports for the file.
  const CliResult inspect = RunCli("inspect --json '" + mesh_.string() + "'");
  ASSERT_EQ(inspect.rc, 0) << inspect.err;
  EXPECT_EQ(j.at("object").at("sha256"), nlohmann::json::parse(inspect.out).at("sha256"));
}

TEST_F(PlanTravelTest, SimulateAndCoverageFindTheMeshFromAnotherFolder) {
  const CliResult r = SimulateLoadOnly(plan_, b_);
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("--log: cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("mesh"), std::string::npos) << "the mesh must have loaded: " << r.err;
  // The plan given relative to B, by a path through the parent folder.
  const CliResult rel = SimulateLoadOnly("../A/stick_plan.json", b_);
  EXPECT_NE(rel.err.find("--log: cannot write"), std::string::npos) << rel.err;
  // Coverage loads the object before it checks its store: an unwritable --db is refused after.
  const CliResult cov = RunCli("coverage --plan '" + plan_.string() +
                                   "' --range-mm 0 --step-mm 10 --trials 1 --db "
                                   "/nonexistent/dir/c.sqlite",
                               b_);
  EXPECT_EQ(cov.rc, 3) << cov.out << cov.err;
  EXPECT_EQ(cov.err.find("mesh '"), std::string::npos) << cov.err;
}

// The plan carries the object as planned: a mass given to `plan` is what `simulate` uses from
// another folder (the trial's mass is that one scaled by the seeded spread of ±10 %), not the
// loader's density guess for the mesh (π r² h × 500 kg/m³ = 35 g here).
TEST_F(PlanTravelTest, TheObjectsMassTravelsWithThePlan) {
  const auto j = nlohmann::json::parse(vsg::testing::ReadWholeFile(plan_));
  const double density_mass = std::numbers::pi * 0.015 * 0.015 * 0.100 * 500.0;
  EXPECT_NEAR(j.at("object").at("mass_kg").get<double>(), density_mass, 0.02 * density_mass);
  EXPECT_EQ(j.at("object").at("friction").get<double>(), 0.5);
  const CliResult planned = RunCli(
      "plan --hand dlr-hit-ii --object meshes/stick.obj --mass-kg 0.06 -o heavy.json", a_);
  ASSERT_EQ(planned.rc, 0) << planned.out << planned.err;
  EXPECT_NE(planned.out.find("mass 0.06 kg (--mass-kg)"), std::string::npos) << planned.out;
  const auto heavy = nlohmann::json::parse(vsg::testing::ReadWholeFile(a_ / "heavy.json"));
  EXPECT_EQ(heavy.at("object").at("mass_kg").get<double>(), 0.06);
  const CliResult sim = RunCli("simulate --plan ../A/heavy.json --error-mm 0,0 --json", b_);
  ASSERT_TRUE(sim.rc == 0 || sim.rc == 4) << sim.out << sim.err;
  const double trial_mass = nlohmann::json::parse(sim.out).at("object_mass_kg").get<double>();
  EXPECT_GE(trial_mass, 0.9 * 0.06);
  EXPECT_LE(trial_mass, 1.1 * 0.06);
  // Bad masses are refused at the boundary.
  const CliResult bad = RunCli("plan --hand dlr-hit-ii --object meshes/stick.obj --mass-kg -1", a_);
  EXPECT_NE(bad.rc, 0);
  EXPECT_NE(bad.err.find("--mass-kg"), std::string::npos) << bad.err;
}

TEST_F(PlanTravelTest, MeshChangedByOneByteIsExit3NamingPlanAndMesh) {
  std::string bytes = vsg::testing::ReadWholeFile(mesh_);
  // One byte: a digit of the first vertex changes (still a valid mesh of the same shape class).
  const std::size_t digit = bytes.find_first_of("123456789", 2);
  ASSERT_NE(digit, std::string::npos);
  bytes[digit] = bytes[digit] == '9' ? '8' : static_cast<char>(bytes[digit] + 1);
  Write(mesh_, bytes);
  const CliResult r = SimulateLoadOnly(plan_, b_);
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find(plan_.string()), std::string::npos) << "names the plan: " << r.err;
  EXPECT_NE(r.err.find(fs::weakly_canonical(mesh_).string()), std::string::npos)
      << "names the mesh: " << r.err;
  EXPECT_NE(r.err.find("SHA-256"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(PlanTravelTest, MeshRemovedIsExit3NamingPlanAndMesh) {
  fs::remove(mesh_);
  const CliResult r = SimulateLoadOnly(plan_, b_);
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_NE(r.err.find(plan_.string()), std::string::npos) << "names the plan: " << r.err;
  EXPECT_NE(r.err.find(fs::weakly_canonical(a_).string() + "/meshes/stick.obj"), std::string::npos)
      << "names the mesh: " << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  const CliResult cov = RunCli("coverage --plan '" + plan_.string() + "' --trials 1", b_);
  EXPECT_EQ(cov.rc, 3) << cov.err;
  EXPECT_NE(cov.err.find("meshes/stick.obj"), std::string::npos) << cov.err;
}

// A version-1 plan (the mesh by file name only, no path) still loads: its mesh is found beside
// the plan file from any folder, and its hash is checked too.
TEST_F(PlanTravelTest, VersionOnePlanFindsItsMeshBesideThePlan) {
  auto j = nlohmann::json::parse(vsg::testing::ReadWholeFile(plan_));
  j["schema"] = "vsgrasp.grasp_plan/1";
  j["object"].erase("path");
  j["object"].erase("mass_kg");  // version 2 fields too
  j["object"].erase("friction");
  j["hand"].erase("traits_sha256");
  fs::copy_file(mesh_, a_ / "stick.obj");
  const fs::path v1 = a_ / "v1_plan.json";
  Write(v1, j.dump(2));
  CliResult r = SimulateLoadOnly(v1, b_);
  EXPECT_NE(r.err.find("--log: cannot write"), std::string::npos) << r.err;
  fs::remove(a_ / "stick.obj");
  r = SimulateLoadOnly(v1, b_);
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find(v1.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stick.obj"), std::string::npos) << r.err;
}

}  // namespace
