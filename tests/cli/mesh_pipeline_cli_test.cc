// The user's path on objects the project has not seen, through the real executable: plan a
// grasp of a mesh file, then simulate that plan from another folder at zero position error with
// the adaptive controller, and expect the object lifted. VSG_MESH_PIPELINE_PART 1 (fast): a
// φ66 × 110 mm can and a 50 mm square box the test writes as OFF files (the household
// shapes that fit the hand's opening), and shapes lying on the table (a cylinder, a rod, a
// pistol, a capsule that falls over upright and is planned in its rest pose); part 2 (slow):
// every YCB mesh in $VSG_YCB_DIR with both built-in hands; part 3 (slow): more cans and boxes,
// a heavy narrow bottle, and 16 household shapes with both hands.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "tests/cli/run_cli.h"
#include "tests/planner/capsule_mesh.h"
#include "tests/planner/mesh_off.h"

namespace {

namespace fs = std::filesystem;
using vsg::testing::CliResult;
using vsg::testing::RunCli;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vsgrasp_mesh_pipeline_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

#if VSG_MESH_PIPELINE_PART == 1 || VSG_MESH_PIPELINE_PART == 3
// A closed polygonal prism (n sides, corners at radius R from half a side's angle on, height h,
// base on z = 0) as an OFF file; n = 4 is an axis-aligned square box of side R √2.
void WritePrismOff(const fs::path& path, double R, double h, int n) {
  std::ofstream o(path);
  o << "OFF\n" << 2 * n + 2 << " " << 4 * n << " 0\n";
  for (double z : {0.0, h}) {
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * (i + 0.5) / n;
      o << R * std::cos(a) << " " << R * std::sin(a) << " " << z << "\n";
    }
  }
  o << "0 0 0\n0 0 " << h << "\n";
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    o << "3 " << i << " " << j << " " << n + j << "\n";
    o << "3 " << i << " " << n + j << " " << n + i << "\n";
    o << "3 " << 2 * n << " " << j << " " << i << "\n";
    o << "3 " << 2 * n + 1 << " " << n + i << " " << n + j << "\n";
  }
}

#endif

#if VSG_MESH_PIPELINE_PART == 1
// The same prism lying along y: its axis at height R cos(π/n), a side face on z = 0.
void WriteLyingPrismOff(const fs::path& path, double R, double length, int n) {
  std::ofstream o(path);
  o.precision(17);
  o << "OFF\n" << 2 * n + 2 << " " << 4 * n << " 0\n";
  const double zc = R * std::cos(std::numbers::pi / n);
  // Corner i at angle a_i in the x–z plane; corners 0 and n − 1 straddle the bottom.
  for (double y : {-0.5 * length, 0.5 * length}) {
    for (int i = 0; i < n; ++i) {
      const double a = -0.5 * std::numbers::pi + 2.0 * std::numbers::pi * (i + 0.5) / n;
      o << R * std::cos(a) << " " << y << " " << zc + R * std::sin(a) << "\n";
    }
  }
  o << "0 " << -0.5 * length << " " << zc << "\n0 " << 0.5 * length << " " << zc << "\n";
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    o << "3 " << i << " " << n + i << " " << n + j << "\n";
    o << "3 " << i << " " << n + j << " " << j << "\n";
    o << "3 " << 2 * n << " " << i << " " << j << "\n";
    o << "3 " << 2 * n + 1 << " " << n + j << " " << n + i << "\n";
  }
}

// A pistol lying on its side (issue 15's power drill, simplified): a barrel 120 x 40 mm (x, y)
// and below it a handle 30 x 70 mm whose top joins the barrel's underside at x 0..30 mm, both
// 30 mm thick (z, from the table up). Its centroid, (4.6, 33.3) mm, lies in the barrel 3 mm
// above the junction, at neither part's middle.
void WritePistolOff(const fs::path& path) {
  const std::vector<std::pair<double, double>> p{{-0.06, 0.03}, {0.0, 0.03},  {0.0, -0.04},
                                                 {0.03, -0.04}, {0.03, 0.03}, {0.06, 0.03},
                                                 {0.06, 0.07},  {-0.06, 0.07}};
  // The outline counter-clockwise seen from +z; the barrel fanned from its top-left corner (the
  // junction's corners are vertices of both parts), the handle in two triangles.
  const std::vector<std::array<int, 3>> caps{{7, 0, 1}, {7, 1, 4}, {7, 4, 5},
                                             {7, 5, 6}, {1, 2, 3}, {1, 3, 4}};
  const int n = static_cast<int>(p.size());
  std::ofstream o(path);
  o.precision(17);
  o << "OFF\n" << 2 * n << " " << 2 * caps.size() + 2 * n << " 0\n";
  for (double z : {0.0, 0.03}) {
    for (const auto& [x, y] : p) o << x << " " << y << " " << z << "\n";
  }
  for (const auto& t : caps) {
    o << "3 " << t[0] << " " << t[2] << " " << t[1] << "\n";              // bottom, facing -z
    o << "3 " << n + t[0] << " " << n + t[1] << " " << n + t[2] << "\n";  // top, facing +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    o << "3 " << i << " " << j << " " << n + j << "\n3 " << i << " " << n + j << " " << n + i
      << "\n";
  }
}

#endif

#if VSG_MESH_PIPELINE_PART == 3
// A box of sides a x b x c, base on z = 0, as an OFF file.
void WriteBoxOff(const fs::path& path, double a, double b, double c) {
  std::ofstream o(path);
  o << "OFF\n8 12 0\n";
  for (double z : {0.0, c}) {
    for (double y : {-0.5 * b, 0.5 * b}) {
      for (double x : {-0.5 * a, 0.5 * a}) o << x << " " << y << " " << z << "\n";
    }
  }
  for (const char* f : {"0 2 1", "1 2 3", "4 5 6", "5 7 6", "0 1 4", "1 5 4", "2 6 3", "3 6 7",
                        "0 4 2", "2 4 6", "1 3 5", "3 7 5"}) {
    o << "3 " << f << "\n";
  }
}
#endif

#if VSG_MESH_PIPELINE_PART == 3
// A UV sphere of radius r (16 rings x 32 segments) resting on z = 0, as an OFF file.
void WriteSphereOff(const fs::path& path, double r) {
  constexpr int kRings = 16, kSegments = 32;
  std::ofstream o(path);
  o << "OFF\n" << 2 + (kRings - 1) * kSegments << " " << 2 * kSegments * (kRings - 1) << " 0\n";
  o << "0 0 0\n";
  for (int i = 1; i < kRings; ++i) {
    const double th = std::numbers::pi * i / kRings;
    for (int j = 0; j < kSegments; ++j) {
      const double ph = 2 * std::numbers::pi * j / kSegments;
      o << r * std::sin(th) * std::cos(ph) << " " << r * std::sin(th) * std::sin(ph) << " "
        << r - r * std::cos(th) << "\n";
    }
  }
  o << "0 0 " << 2 * r << "\n";
  const auto v = [](int i, int j) { return 1 + (i - 1) * kSegments + (j % kSegments); };
  const int top = 1 + (kRings - 1) * kSegments;
  for (int j = 0; j < kSegments; ++j) o << "3 0 " << v(1, j + 1) << " " << v(1, j) << "\n";
  for (int i = 1; i < kRings - 1; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      o << "3 " << v(i, j) << " " << v(i, j + 1) << " " << v(i + 1, j + 1) << "\n";
      o << "3 " << v(i, j) << " " << v(i + 1, j + 1) << " " << v(i + 1, j) << "\n";
    }
  }
  for (int j = 0; j < kSegments; ++j) o << "3 " << top << " " << v(kRings - 1, j) << " " << v(kRings - 1, j + 1) << "\n";
}
#endif

// Plans `mesh` with `hand` into plans/ (beside the meshes), simulates the plan from another
// folder; returns "" when planned and lifted, else why not. `planned` says whether it planned.
// `plan_args` are added to the plan command (e.g. a mass).
std::string PlanAndLift(const std::string& hand, const fs::path& mesh, const fs::path& work,
                        bool* planned, const std::string& plan_args = "") {
  const fs::path plan = work / "plans" / (hand + "-" + mesh.stem().string() + ".json");
  fs::create_directories(plan.parent_path());
  // The planning budget is measured by BM_PlanYcb, not here: under the sanitizers the planner
  // runs about ten times slower than its 10 s default wall budget allows.
  const CliResult p = RunCli("plan --hand " + hand + " --object '" + mesh.string() +
                             "' --timeout-s 600 " + plan_args + " -o '" + plan.string() + "'");
  *planned = p.rc == 0;
  if (p.rc != 0) return "not planned (exit " + std::to_string(p.rc) + "): " + p.out + p.err;
  const fs::path elsewhere = work / "elsewhere";
  fs::create_directories(elsewhere);
  const CliResult s =
      RunCli("simulate --plan '" + plan.string() + "' --error-mm 0,0 --controller adaptive --json",
             elsewhere);
  if (s.rc != 0 && s.rc != 4) return "simulate exit " + std::to_string(s.rc) + ": " + s.err;
  const nlohmann::json j = nlohmann::json::parse(s.out, nullptr, false);
  if (j.is_discarded()) return "simulate printed no JSON: " + s.out;
  if (j.value("outcome", "") != "success") {
    return "not lifted: " + j.value("outcome", "?") + " (" + j.value("detail", "") + ")";
  }
  return "";
}

#if VSG_MESH_PIPELINE_PART == 2 || VSG_MESH_PIPELINE_PART == 3
// Plans and simulates every mesh with `hand` (PlanAndLift), prints each outcome and the counts,
// and expects at least the given numbers planned and lifted. A planned object that is not
// lifted must have a physical outcome, not a failure of the instrument.
void ExpectPlannedAndLifted(const std::string& hand, const std::vector<fs::path>& meshes,
                            const fs::path& work, int min_planned, int min_lifted) {
  int planned_count = 0, lifted = 0;
  for (const fs::path& mesh : meshes) {
    SCOPED_TRACE(hand + " " + mesh.filename().string());
    bool planned = false;
    const std::string why = PlanAndLift(hand, mesh, work, &planned);
    planned_count += planned;
    lifted += planned && why.empty();
    std::cout << "[ outcome ] " << hand << " " << mesh.filename().string() << ": "
              << (why.empty() ? "lifted" : why.substr(0, 160)) << "\n";
    if (planned && !why.empty()) {
      EXPECT_EQ(why.find("simulation_diverged"), std::string::npos) << why;
      EXPECT_EQ(why.find("controller_fault"), std::string::npos) << why;
      EXPECT_EQ(why.find("simulate exit"), std::string::npos) << why;
      EXPECT_EQ(why.find("no JSON"), std::string::npos) << why;
    }
  }
  std::cout << "[ summary ] " << hand << ": " << planned_count << "/" << meshes.size()
            << " planned, " << lifted << " lifted at zero error\n";
  EXPECT_GE(planned_count, min_planned) << hand;
  EXPECT_GE(lifted, min_lifted) << hand;
}
#endif

#if VSG_MESH_PIPELINE_PART == 1

// The fast suite's planner plans of meshes the test writes, simulated end to end: a φ66 mm can
// (DLR/HIT II) and a 50 mm square box (Allegro). The other cans and boxes of both hands run once,
// in the slow household part (HouseholdPipelineCliTest.CansAndBoxes...): under the sanitizers a
// trial is 10-15 times slower, and they take the same code paths as these two.
TEST(MeshPipelineCliTest, ACanAndABoxThePlannerHasNotSeenArePlannedAndLifted) {
  const fs::path work = FreshDir("shapes");
  const fs::path meshes = work / "meshes";
  fs::create_directories(meshes);
  WritePrismOff(meshes / "can66.off", 0.033, 0.110, 48);
  WritePrismOff(meshes / "box50.off", 0.025 * std::numbers::sqrt2, 0.080, 4);
  for (const auto& [hand, name] :
       {std::pair{"dlr-hit-ii", "can66.off"}, std::pair{"allegro-v4", "box50.off"}}) {
    SCOPED_TRACE(std::string(hand) + " " + name);
    bool planned = false;
    EXPECT_EQ(PlanAndLift(hand, meshes / name, work, &planned), "");
  }
  fs::remove_all(work);
}

// A lying φ18 × 120 mm cylinder (the YCB large marker's body): the DLR/HIT II pinches it with
// 2 fingers across its middle, the line straight above the centre of mass
// (planner/thin_parts.h), and lifts it.
TEST(MeshPipelineCliTest, ALyingCylinderIsPinchedAcrossItsMiddleAndLifted) {
  const fs::path work = FreshDir("lying");
  const fs::path mesh = work / "meshes" / "lying18.off";
  fs::create_directories(mesh.parent_path());
  WriteLyingPrismOff(mesh, 0.009, 0.120, 48);
  bool planned = false;
  EXPECT_EQ(PlanAndLift("dlr-hit-ii", mesh, work, &planned), "");
  {
    // The Allegro's 14 mm spheres must rest 15 deg above the cylinder's equator to clear the
    // table; planned there, the pinch swung about its line in the lift (55 deg) while sliding
    // along the axis, and both controllers dropped it. Now refused: the line leaves the friction
    // cone over the grip's safety factor (planner/pinch_margin.h).
    const std::string why = PlanAndLift("allegro-v4", mesh, work, &planned);
    EXPECT_FALSE(planned) << why;
    EXPECT_NE(why.find("a 2-finger pinch whose line leaves the friction cone"), std::string::npos)
        << why;
  }
  fs::remove_all(work);
}

// The lowest point above the table (z = 0) of the prism of WriteLyingPrismOff (its corners, in
// the mesh frame) at each logged instant of the hold (`vsgrasp simulate --log` rows in phase
// "lift" from lift_duration_s after the first on) [m]; NaN when the log has no such row.
double LowestPointDuringHold(const fs::path& csv, double R, double length, int n,
                             double lift_duration_s) {
  std::vector<std::array<double, 3>> corners;
  const double zc = R * std::cos(std::numbers::pi / n);
  for (double y : {-0.5 * length, 0.5 * length}) {
    for (int i = 0; i < n; ++i) {
      const double a = -0.5 * std::numbers::pi + 2.0 * std::numbers::pi * (i + 0.5) / n;
      corners.push_back({R * std::cos(a), y, zc + R * std::sin(a)});
    }
  }
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(l);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    return cells;
  };
  header = split(line);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int ct = col("t_s"), cp = col("phase"), cz = col("obj_z"), cw = col("obj_qw"),
            cx = col("obj_qx"), cy = col("obj_qy"), cq = col("obj_qz");
  if (std::min({ct, cp, cz, cw, cx, cy, cq}) < 0) return std::nan("");
  double lift_t0 = std::nan(""), lowest = std::nan("");
  while (std::getline(in, line)) {
    const std::vector<std::string> c = split(line);
    if (static_cast<int>(c.size()) != static_cast<int>(header.size()) || c[cp] != "lift") continue;
    const double t = std::stod(c[ct]);
    if (std::isnan(lift_t0)) lift_t0 = t;
    if (t - lift_t0 < lift_duration_s - 1e-9) continue;
    const double w = std::stod(c[cw]), x = std::stod(c[cx]), y = std::stod(c[cy]),
                 z = std::stod(c[cq]);
    // The third row of the rotation matrix of the unit quaternion (w, x, y, z).
    const std::array<double, 3> r3{2 * (x * z - w * y), 2 * (y * z + w * x),
                                   1 - 2 * (x * x + y * y)};
    for (const auto& v : corners) {
      const double h = std::stod(c[cz]) + r3[0] * v[0] + r3[1] * v[1] + r3[2] * v[2];
      lowest = std::isnan(lowest) ? h : std::min(lowest, h);
    }
  }
  return lowest;
}

// A lifted object has left the table: the trial must not count a rod that turned in the
// fingers onto its end and stands on the table, its centre of mass risen the lift height.
// The DLR/HIT II pinches the 18 mm rod of the test above across its middle, the pinch line
// about 1 mm from the centre of mass. With point contacts (contact.patch_torsion_scale=0) the
// pinch is a hinge about that line: 4 mm along the axis off the plan (no perception noise) the
// rod turns until an end rests on the table (measured: 0.4 mm into it during the whole hold,
// the table pushing 0.08 N of its 0.15 N weight). The fingertip patches' torsion (the default)
// holds the same rod clear. The oracle is the geometry: the prism's lowest corner over the
// logged hold, posed from the log, against the trial's classification from the contact forces.
TEST(MeshPipelineCliTest, ARodTurnedOntoTheTableInTheFingersIsNotLifted) {
  const fs::path work = FreshDir("rod_on_table");
  const fs::path mesh = work / "meshes" / "lying18.off";
  fs::create_directories(mesh.parent_path());
  constexpr double kR = 0.009, kLength = 0.120;
  constexpr int kSides = 48;
  WriteLyingPrismOff(mesh, kR, kLength, kSides);
  const fs::path plan = work / "rod.json";
  const CliResult p = RunCli("plan --hand dlr-hit-ii --object '" + mesh.string() +
                             "' --timeout-s 600 -o '" + plan.string() + "'");
  ASSERT_EQ(p.rc, 0) << p.out << p.err;
  const double lift_duration_s =
      nlohmann::json::parse(vsg::testing::ReadWholeFile(plan))["arm"]["lift_duration_s"].get<double>();
  struct Case {
    std::string error_mm, torsion_scale;
    bool rests;
  };
  for (const Case& c : {Case{"0,0", "1", false}, Case{"0,4", "0", true}, Case{"0,4", "1", false}}) {
    const std::string& error = c.error_mm;
    const bool rests = c.rests;
    SCOPED_TRACE("error " + error + " mm, patch torsion scale " + c.torsion_scale);
    const fs::path csv = work / ("rod_" + error.substr(2) + "_" + c.torsion_scale + ".csv");
    const CliResult s = RunCli("simulate --plan '" + plan.string() + "' --error-mm " + error +
                               " --set trial.pose_noise_m=0 --set trial.yaw_noise_rad=0" +
                               " --set contact.patch_torsion_scale=" + c.torsion_scale +
                               " --log '" + csv.string() + "' --json");
    ASSERT_TRUE(s.rc == 0 || s.rc == 4) << s.err;
    const nlohmann::json j = nlohmann::json::parse(s.out);
    const double lowest_m = LowestPointDuringHold(csv, kR, kLength, kSides, lift_duration_s);
    ASSERT_FALSE(std::isnan(lowest_m)) << "no hold rows in " << csv;
    if (rests) {
      EXPECT_LT(lowest_m, 0.0) << "the case meant to rest on the table does not";
      EXPECT_EQ(j.value("outcome", ""), "dropped_on_lift") << j.value("detail", "");
      EXPECT_NE(j.value("detail", "").find("rests on the table during the hold"),
                std::string::npos)
          << j.value("detail", "");
    } else {
      EXPECT_GT(lowest_m, 0.001) << "the case meant to be lifted clear touches the table";
      EXPECT_EQ(j.value("outcome", ""), "success") << j.value("detail", "");
    }
  }
  fs::remove_all(work);
}

// The pistol of WritePistolOff at the default density (500 kg/m3: 0.10 kg), planned and lifted
// at zero error by the DLR/HIT II. Measured (main 88fd01f and with the centre-of-mass chords,
// which this grasp does not need): the 3-finger top grasp lifts; the Allegro's 3-finger grasp of
// the barrel 31 mm from the centroid slides in the fingers and drops in the lift (the object
// settles 20 mm in the fingers, more than the 10 mm slip tolerance), a physical outcome, stated.
TEST(MeshPipelineCliTest, ALyingPistolShapeIsPlannedAndLifted) {
  const fs::path work = FreshDir("pistol");
  const fs::path mesh = work / "meshes" / "pistol.off";
  fs::create_directories(mesh.parent_path());
  WritePistolOff(mesh);
  bool planned = false;
  EXPECT_EQ(PlanAndLift("dlr-hit-ii", mesh, work, &planned), "");
  const std::string why = PlanAndLift("allegro-v4", mesh, work, &planned);
  EXPECT_TRUE(planned) << why;
  EXPECT_TRUE(why.empty() || why.find("dropped_on_lift") != std::string::npos) << why;
  fs::remove_all(work);
}

// The lift is measured at the object's centre of mass, not at its frame origin, which a mesh
// file puts anywhere: a 50 x 50 x 80 mm box written with its origin 120 mm to the side of and
// 300 mm below its geometry (so a tilt of 0.01 rad in the hold moves the origin 1.2 mm more than
// the centre of mass). Oracle: the centre of mass's rise from the lift's first logged row to the
// last, posed from the CSV log with the box's analytic centre (uniform density), against the
// trial's object_rise_m.
TEST(MeshPipelineCliTest, TheLiftIsMeasuredAtTheCentreOfMassWhereverTheFileOriginLies) {
  const fs::path work = FreshDir("com_rise");
  const fs::path mesh = work / "meshes" / "box_far_origin.off";
  fs::create_directories(mesh.parent_path());
  const Eigen::Vector3d offset(0.12, 0.0, 0.30), half(0.025, 0.025, 0.040);
  {
    std::ofstream o(mesh);
    o.precision(17);
    o << "OFF\n8 12 0\n";
    for (double z : {-1.0, 1.0}) {
      for (double y : {-1.0, 1.0}) {
        for (double x : {-1.0, 1.0}) {
          const Eigen::Vector3d v = offset + Eigen::Vector3d(x, y, z).cwiseProduct(half);
          o << v.x() << " " << v.y() << " " << v.z() << "\n";
        }
      }
    }
    for (const char* f : {"0 2 1", "1 2 3", "4 5 6", "5 7 6", "0 1 4", "1 5 4", "2 6 3",
                          "3 6 7", "0 4 2", "2 4 6", "1 3 5", "3 7 5"}) {
      o << "3 " << f << "\n";
    }
  }
  const fs::path plan = work / "box.json";
  const CliResult p = RunCli("plan --hand dlr-hit-ii --object '" + mesh.string() +
                             "' --timeout-s 600 -o '" + plan.string() + "'");
  ASSERT_EQ(p.rc, 0) << p.out << p.err;
  const fs::path csv = work / "box.csv";
  const CliResult s = RunCli("simulate --plan '" + plan.string() +
                             "' --error-mm 0,0 --controller adaptive --log '" + csv.string() +
                             "' --json");
  ASSERT_TRUE(s.rc == 0 || s.rc == 4) << s.err;
  const nlohmann::json j = nlohmann::json::parse(s.out);
  ASSERT_EQ(j.value("outcome", ""), "success") << j.value("detail", "");
  // The centre of mass's and the origin's heights over the log, at the lift's first row and at
  // the last row.
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(l);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> header = split(line);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int cp = col("phase"), cx = col("obj_x"), cy = col("obj_y"), cz = col("obj_z"),
            cw = col("obj_qw"), cqx = col("obj_qx"), cqy = col("obj_qy"), cqz = col("obj_qz");
  ASSERT_GE(std::min({cp, cx, cy, cz, cw, cqx, cqy, cqz}), 0) << line;
  double com0 = std::nan(""), com1 = std::nan(""), origin0 = 0.0, origin1 = 0.0;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = split(line);
    if (c[cp] != "lift") continue;
    const Eigen::Quaterniond q(std::stod(c[cw]), std::stod(c[cqx]), std::stod(c[cqy]),
                               std::stod(c[cqz]));
    const Eigen::Vector3d p_W(std::stod(c[cx]), std::stod(c[cy]), std::stod(c[cz]));
    const double com_z = (p_W + q.normalized() * offset).z();
    if (std::isnan(com0)) {
      com0 = com_z;
      origin0 = p_W.z();
    }
    com1 = com_z;
    origin1 = p_W.z();
  }
  ASSERT_FALSE(std::isnan(com0)) << "no lift rows in " << csv;
  const double rise = j["object_rise_m"].get<double>();
  std::cout << "[ measured ] centre-of-mass rise " << com1 - com0 << " m, origin rise "
            << origin1 - origin0 << " m, trial " << rise << " m\n";
  EXPECT_NEAR(rise, com1 - com0, 3e-4);
  fs::remove_all(work);
}

// A capsule (radius 20 mm, 150 mm, 16 sides, 12 rings per cap) standing on its round end as an
// OFF file: upright it falls over (planner/stands.h), so the planner plans it lying on a side
// face (planner/rest_pose.h). The plan file's X_HO carries that turn: `simulate`, which loads
// the mesh in its own upright frame from another folder, places it lying; the DLR/HIT II lifts
// it at zero error (adaptive). The Allegro's 3-finger grasp of it drops in the lift (with both
// controllers; measured, stated).
TEST(MeshPipelineCliTest, ACapsuleThatDoesNotStandIsPlannedLyingAndLifted) {
  const fs::path work = FreshDir("capsule");
  const fs::path mesh = work / "meshes" / "capsule.off";
  fs::create_directories(mesh.parent_path());
  vsg::planner::test::WriteMeshOff(mesh, vsg::planner::test::CapsuleMesh(0.02, 0.15, 12, 16));
  bool planned = false;
  EXPECT_EQ(PlanAndLift("dlr-hit-ii", mesh, work, &planned, "--mass-kg 0.085"), "");
  ASSERT_TRUE(planned);
  // The plan as written: the object's mesh z axis horizontal (lying), its rest in the message.
  std::ifstream in(work / "plans" / "dlr-hit-ii-capsule.json");
  const nlohmann::json plan = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(plan.is_discarded());
  EXPECT_EQ(plan.value("rationale", "").rfind("The object does not stand upright; planned in its "
                                              "rest pose, tilted 90 deg",
                                              0),
            0u);
  const std::string why = PlanAndLift("allegro-v4", mesh, work, &planned, "--mass-kg 0.085");
  EXPECT_TRUE(planned) << why;
  EXPECT_TRUE(why.empty() || why.find("dropped_on_lift") != std::string::npos) << why;
  fs::remove_all(work);
}

#elif VSG_MESH_PIPELINE_PART == 3

TEST(HouseholdPipelineCliTest, CansAndBoxesOfBothHandsArePlannedAndLiftedOrRefusedWithTheRule) {
  const fs::path work = FreshDir("shapes");
  const fs::path meshes = work / "meshes";
  fs::create_directories(meshes);
  WritePrismOff(meshes / "can66.off", 0.033, 0.110, 48);
  WritePrismOff(meshes / "box70.off", 0.035 * std::numbers::sqrt2, 0.090, 4);
  WritePrismOff(meshes / "box50.off", 0.025 * std::numbers::sqrt2, 0.080, 4);
  // Planned with contacts 0.4-0.5 mm under the top edge before planner/contact_support.h, these
  // two dropped in the lift with both controllers (the fingertips rode onto the edge).
  WritePrismOff(meshes / "box40.off", 0.020 * std::numbers::sqrt2, 0.090, 4);
  WritePrismOff(meshes / "can60.off", 0.030, 0.100, 48);
  for (const auto& [hand, name] :
       {std::pair{"dlr-hit-ii", "box50.off"}, std::pair{"dlr-hit-ii", "box40.off"},
        std::pair{"dlr-hit-ii", "can60.off"}, std::pair{"allegro-v4", "can66.off"}}) {
    SCOPED_TRACE(std::string(hand) + " " + name);
    bool planned = false;
    EXPECT_EQ(PlanAndLift(hand, meshes / name, work, &planned), "");
  }
  {
    // Measured, not reached: the Allegro plans the 70 mm box (3 fingers pitched -55 deg, the
    // placement chosen for fingertip travel) but both controllers drop it in the lift (tilted
    // 0.41 rad): the planner's thumb springs give 2.3 N at the planned 100 mm chords (grip force
    // = the hold rule at e = 0; the planner's rest lengths with margin,
    // SpringRequest::margin_rest_lengths, are off by default). A physical outcome, planned.
    bool planned = false;
    const std::string why = PlanAndLift("allegro-v4", meshes / "box70.off", work, &planned);
    EXPECT_TRUE(planned) << why;
    EXPECT_TRUE(why.empty() || why.find("dropped_on_lift") != std::string::npos) << why;
  }
  // Not reached yet: the DLR/HIT II model finds no pinch of the 70 mm box (a distal link meets
  // the face, or the thumb cannot back off from it). The refusal names the rule per grasp form.
  bool planned = true;
  const std::string why = PlanAndLift("dlr-hit-ii", meshes / "box70.off", work, &planned);
  EXPECT_FALSE(planned);
  EXPECT_NE(why.find("no reachable grasp"), std::string::npos) << why;
  for (const char* form : {"5-finger form:", "3-finger form:", "2-finger form:"}) {
    EXPECT_NE(why.find(form), std::string::npos) << form << " in " << why;
  }
  fs::remove_all(work);
}

// A heavy narrow bottle-like box: 48 x 70 x 200 mm with the YCB bleach cleanser's published
// mass 1.131 kg (Calli et al. 2015; the bleach bottle is 48 mm thick, 250 mm tall). The
// DLR/HIT II's 5-finger form reaches no grasp of it (no placement puts the four stacked or
// side-by-side fingertips and the thumb in the workspaces); the fingertip-force count puts the
// 3-finger form at 22.1 N against the 22.2 N margin, and before the forms short of the count
// were tried after the others the planner stopped at "no reachable grasp". 3 fingers from the
// side hold 1.08 x the weight with its moment within the joint torque limits (hold.h), and the
// object is lifted (measured: it rose 41.0 mm of the 50 mm lift, sliding about 9 mm in the
// fingers). The Allegro V4 reaches grasps of it but its fingertips' joint torque limits hold at
// most 0.99 x the weight at any of them: refused as too heavy, with that number.
TEST(HouseholdPipelineCliTest, AHeavyNarrowBottleIsPlannedWithFewerFingersAndLifted) {
  const fs::path work = FreshDir("heavy");
  const fs::path mesh = work / "meshes" / "bottle48x70x200.off";
  fs::create_directories(mesh.parent_path());
  WriteBoxOff(mesh, 0.048, 0.070, 0.200);
  bool planned = false;
  EXPECT_EQ(PlanAndLift("dlr-hit-ii", mesh, work, &planned, "--mass-kg 1.131"), "");
  const std::string why = PlanAndLift("allegro-v4", mesh, work, &planned, "--mass-kg 1.131");
  EXPECT_FALSE(planned);
  EXPECT_NE(why.find("object too heavy"), std::string::npos) << why;
  EXPECT_NE(why.find("joint torque limits hold at most"), std::string::npos) << why;
  fs::remove_all(work);
}


// Household shapes the project has not been tuned on (issue 15: "the same on household shapes
// the project has not seen"): cans, square boxes, a flat box, a lying box, a short can, a rod and
// balls at the default density (500 kg/m3). Each plan is simulated at zero error; physical
// outcomes are counted, instrument failures fail. Measured (2026-12-24, after
// planner/contact_support.h): dlr-hit-ii 10/16 planned, 8 lifted; allegro-v4 15/16, 7 lifted
// (before it, on the same shapes written by a script: 4 and 7 lifted). The Allegro's drops are
// of boxes 55-85 mm and balls 70-90 mm; some are the adaptive grasp losing the object in the lift
// where the baseline holds it (README, status). Since the shape hold of a caged grasp
// (executor/config.h hold_grasp_shape): dlr-hit-ii 10 lifted (the 50 mm ball and the 120 x 40 x
// 80 mm box added), allegro-v4 9 (the 70 mm ball and the 85 mm box added; the 60 mm can and the
// 55 mm box drop with the baseline too, their contacts 2 mm under the top edge). The floor holds
// what is reached; the outcomes are printed. Session 12: a lifted object must have left the
// table during the hold (sim/trial.h kSuccess); the dlr-hit-ii 120 x 40 x 80 mm box, counted
// lifted before, turns 0.79 rad in the fingers with a corner on the table (the table pushing
// 1.13 N of its 0.96 N weight at seed 1, 7.6 N at seed 2): dlr-hit-ii 10 planned, 9 lifted.
TEST(HouseholdPipelineCliTest, EveryPlannedShapeSimulatesAndTheLiftedOnesAreCounted) {
  const fs::path work = FreshDir("household");
  const fs::path dir = work / "meshes";
  fs::create_directories(dir);
  for (int d : {30, 45, 60, 75, 90}) {
    WritePrismOff(dir / ("can" + std::to_string(d) + "_h100.off"), 0.0005 * d, 0.100, 48);
  }
  for (int a : {40, 55, 70, 85}) {
    WritePrismOff(dir / ("box" + std::to_string(a) + "_h90.off"), 0.0005 * a * std::numbers::sqrt2,
                  0.090, 4);
  }
  WriteBoxOff(dir / "box120x40x80.off", 0.120, 0.040, 0.080);
  WriteBoxOff(dir / "box150x60x30_lying.off", 0.150, 0.060, 0.030);
  WritePrismOff(dir / "can70_h40.off", 0.035, 0.040, 48);
  WritePrismOff(dir / "rod20_h150.off", 0.010, 0.150, 24);
  for (int d : {50, 70, 90}) WriteSphereOff(dir / ("ball" + std::to_string(d) + ".off"), 0.0005 * d);
  std::vector<fs::path> meshes;
  for (const auto& e : fs::directory_iterator(dir)) meshes.push_back(e.path());
  std::sort(meshes.begin(), meshes.end());
  ASSERT_EQ(meshes.size(), 16u);
  for (const auto& [hand, min_planned, min_lifted] :
       {std::tuple{"dlr-hit-ii", 10, 9}, std::tuple{"allegro-v4", 15, 9}}) {
    ExpectPlannedAndLifted(hand, meshes, work, min_planned, min_lifted);
  }
  fs::remove_all(work);
}

#else

// Every planned YCB object simulates to a physical outcome (no crash, no divergence, no
// controller fault) and the lifted ones are counted. Issue 15's target is every planned object
// lifted at zero error; measured on this planner with the YCB published masses and the hold
// rules of planner/hold.h: dlr-hit-ii 8 of its 8 plans lifted, allegro-v4 6 of 6. Before the
// hold rules: 6 of 9 and 5 of 8 (the bowl's rim pinch and the mug's handle grasp slid, the
// lying marker turned about its 2-finger pinch line; those are now refused, the mug planned
// elsewhere). Since the planner's grip design (threshold 5 sigma of the filtered noise, 0.0092
// N m) and the bumpless spring engagement at 0.05 m/s, dlr-hit-ii lifts 6 of its 8: the pitcher
// base rises 39.8 mm of the 40 mm counted (lifted with the old 0.025 N m threshold) and the
// windex bottle (1.02 kg, beyond the thumb's fingertip force bound at safety 2, reported by the
// planner but not refused) drops with the engagement ramp and lifts without it. Since the
// pinch lines straight above the centre of mass of a lying object (planner/thin_parts.h), the
// large marker is planned by both hands (2 fingers across its middle): dlr-hit-ii lifts it
// (9 planned, 7 lifted), allegro-v4 drops it (7 planned, 6 lifted: its 14 mm fingertips rest
// 15-17 deg above the marker's equator to clear the table, and the marker swings about the
// pinch line in the lift).
// Session 10: the windex bottle's drop is
// measured to start while the engagement ramp leaves the springs near 0.4 N for 0.85 s (the
// fingers slide round the sprayer head, the middle 43 mm from its contact; the grip at the
// lift 8.2 and 3.7 N of the planned 10 N); its contacts hold 1.39 x its weight within the
// joint torque limits. allegro-v4 plans the windex (lifted) and the bleach (dropped, pushed
// 49 mm before the lift), refused before by a scalar count of fingertip forces; 8 planned,
// 7 lifted (the mug's planning takes 4-5 s CPU and times out at the 10 s wall budget under a
// load of 9 on 2 cores, with main's binary too).
// Since the shape hold of a caged grasp (executor/config.h hold_grasp_shape) the adaptive grasp
// keeps what it caged in the lift (the pitcher base and the windex bottle on dlr-hit-ii, with
// the ramp). Session 11: dlr-hit-ii plans the bleach (3 fingers at its cap, 235 mm high, the
// joints holding 1.09 x the weight with its moment) and both controllers drop it: 10 planned,
// 8 lifted. The floor below holds what is reached (measured after the session-10 merges); the
// outcomes are printed.
// Session 11 (h-lift): the adaptive heights without the baseline's overshoot
// (executor/executor.h) lift the dlr-hit-ii banana (dropped before: the thumb pressed 1.2 N
// down on its top) and drop the allegro-v4 banana, which the baseline drops too and which the
// adaptive grasp "lifted" before tilted 0.86 rad with the middle finger off it (seeds 1-5: held
// at 0.35-0.86 rad before, dropped after). The allegro-v4 marker simulates again (sim_stalled
// before: the contact normal of sim/mesh_proximity.cc flipped between two minima) and drops,
// as the baseline does (it swings about its 2-finger pinch line, as measured before the stall).
// The windex bottle, which alone on the table tips 0.5 rad within 0.44 s (its scanned base is
// rounded), both hands grasped while it fell (dlr-hit-ii lifted it at some seeds, allegro-v4
// dropped it); the planner now refuses it (planner/stands.h). Measured on this branch before
// the merge with h-bleach: dlr-hit-ii 8 planned, 8 lifted (all); allegro-v4 7 planned, 5
// lifted; after it (the bleach planned and dropped by both controllers): dlr-hit-ii 9, 8.
// Session 12 (h-engage): the bleach is dropped by both controllers also with the springs fully
// engaged before the lift (their squeeze takes 88 % of the thumb's joint torque, which saturates
// under its share of the weight 0.1 s into the lift); the planner refuses it as too heavy
// (planner/lift_hold.h): dlr-hit-ii 8 planned, 8 lifted, every planned object lifted.
// Session 12 (lead): a lifted object must have left the table during the hold
// (sim/trial.h kSuccess). The dlr-hit-ii marker, pinched about 1 mm above its centre of mass,
// turns about the pinch line in the lift (61 deg at zero error without perception noise) and
// at seed 1 rests an end on the table (the table pushing 0.11 N of its 0.15 N weight): counted
// lifted before, dropped now: dlr-hit-ii 8 planned, 7 lifted.
// Session 12 (h-grip): the allegro-v4 marker is refused (planner/pinch_margin.h: its pinch line
// lies 12-13 deg off the normals, 16-17 deg after the lift's sag, past atan(mu / 2) = 14 deg;
// in the lift the marker turned 15 deg about the line at zero pose error and the thumb slid
// over its top): allegro-v4 6 planned, 5 lifted; dlr-hit-ii unchanged by it.
// Session 13: the fingertip patches' torsion (sim/contact_model.h) holds the dlr-hit-ii marker
// (tilt 0.05-0.11 rad, seeds 1-3), and the rise is measured at the centre of mass instead of
// the file's origin (sim/trial.h slip_tolerance_m). At the centre of mass the dlr-hit-ii
// pitcher base settles 11.0 mm (seed 1; its origin, 123 mm below, ended 10.2 mm low) and the
// allegro-v4 cracker box, held tilted 0.17-0.22 rad, 10.4 / 10.2 / 9.4 mm at seeds 1-3 (the
// baseline drops it, 24 mm): both at the 10 mm tolerance's margin. dlr-hit-ii 8 planned, 7
// lifted; allegro-v4 6 planned, 4 lifted.
TEST(YcbPipelineCliTest, EveryPlannedObjectSimulatesAndTheLiftedOnesAreCounted) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  if (dir == nullptr || !fs::is_directory(dir)) {
    GTEST_SKIP() << "VSG_YCB_DIR not set or not a folder: the YCB meshes are not here";
  }
  std::vector<fs::path> meshes;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".ply") meshes.push_back(e.path());
  }
  std::sort(meshes.begin(), meshes.end());
  ASSERT_EQ(meshes.size(), 12u);
  const fs::path work = FreshDir("ycb");
  for (const auto& [hand, min_planned, min_lifted] :
       {std::tuple{"dlr-hit-ii", 8, 7}, std::tuple{"allegro-v4", 6, 4}}) {
    ExpectPlannedAndLifted(hand, meshes, work, min_planned, min_lifted);
  }
  fs::remove_all(work);
}

#endif

}  // namespace
