// `vsgrasp view` end to end: a page for a built-in plan; a missing or invalid plan is bad input
// (exit 3) with the plan loader's message; a missing three.js is named with its package.
// `vsgrasp simulate --view`: the page's tracks against the trial's own results.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "tests/cli/run_cli.h"

namespace vsg::cli {
namespace {

using testing::RunCli;

TEST(ViewCliTest, WritesOneSelfContainedPageForABuiltinPlan) {
  testing::TempDir dir("view_cli");
  const auto page = dir.path() / "plan.html";
  const auto r =
      RunCli("view builtin:dlr-hit-ii/glue-stick/2-finger-top -o '" + page.string() + "'");
  if (r.rc == 4 && r.err.find("libjs-three") != std::string::npos) {
    GTEST_SKIP() << "libjs-three is not installed: " << r.err;
  }
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + page.string()), std::string::npos) << r.out;
  const std::string html = testing::ReadWholeFile(page);
  EXPECT_NE(html.find("<script id=\"viewer-data\" type=\"application/json\">"), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  // No element loads anything: no src= and no <link> (the scripts are inlined).
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(page.string() + ".tmp"));
}

// A scan finer than contact needs (a UV sphere of 57,120 triangles, written here, above the
// 50,000 of datasets::kContactTriangleBudget) reaches the page as the simulator's contact mesh
// (datasets::LoadObject simplifies it to about 20,000), and the legend says so with both counts.
// (It had 119,400 triangles until session 19; the sanitized run of its simplification took 30 s.)
TEST(ViewCliTest, AFineMeshIsDrawnAsTheSimulatorsContactMeshAndTheLegendSaysSo) {
  testing::TempDir dir("view_cli_fine");
  const auto mesh = dir.path() / "fine_sphere.off";
  {
    std::ofstream off(mesh);
    const int nu = 240, nv = 120;  // 2 nu (nv - 1) triangles
    const double r = 0.015;
    off << "OFF\n" << 2 + (nv - 1) * nu << " " << 2 * nu * (nv - 1) << " 0\n";
    off << "0 0 " << r << "\n";
    for (int i = 1; i < nv; ++i) {
      for (int j = 0; j < nu; ++j) {
        const double th = M_PI * i / nv, ph = 2 * M_PI * j / nu;
        off << r * std::sin(th) * std::cos(ph) << " " << r * std::sin(th) * std::sin(ph) << " "
            << r * std::cos(th) << "\n";
      }
    }
    off << "0 0 " << -r << "\n";
    const int last = 1 + (nv - 1) * nu;
    for (int j = 0; j < nu; ++j) off << "3 0 " << 1 + j << " " << 1 + (j + 1) % nu << "\n";
    for (int i = 0; i < nv - 2; ++i) {
      const int a = 1 + i * nu, b = 1 + (i + 1) * nu;
      for (int j = 0; j < nu; ++j) {
        const int k = (j + 1) % nu;
        off << "3 " << a + j << " " << b + j << " " << b + k << "\n";
        off << "3 " << a + j << " " << b + k << " " << a + k << "\n";
      }
    }
    const int base = 1 + (nv - 2) * nu;
    for (int j = 0; j < nu; ++j)
      off << "3 " << base + j << " " << last << " " << base + (j + 1) % nu << "\n";
  }
  const auto page = dir.path() / "plan.html";
  const auto r = RunCli("view builtin:dlr-hit-ii/glue-stick/3-finger-top --object '" +
                        mesh.string() + "' -o '" + page.string() + "'");
  if (r.rc == 4 && r.err.find("libjs-three") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string html = testing::ReadWholeFile(page);
  const std::string open = "<script id=\"viewer-data\" type=\"application/json\">";
  const std::size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  const nlohmann::json data =
      nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  const std::size_t triangles = data["object"]["f"].size() / 3;
  EXPECT_LE(triangles, 25000u);  // about the target of 20,000, far below the file's 57,120
  EXPECT_GT(triangles, 10000u);
  EXPECT_NE(html.find(std::to_string(triangles) +
                      " triangles, the simulator&#39;s contact mesh (simplified for contact speed: "
                      "57120 -&gt; " +
                      std::to_string(triangles)),
            std::string::npos);
}

TEST(ViewCliTest, MissingPlanIsBadInputNamingTheFile) {
  testing::TempDir dir("view_cli_missing");
  const auto page = dir.path() / "out.html";
  const auto r =
      RunCli("view '" + (dir.path() / "nope.json").string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("nope.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

TEST(ViewCliTest, InvalidPlanIsBadInputWithTheLoadersMessage) {
  testing::TempDir dir("view_cli_invalid");
  const auto plan = dir.path() / "bad.json";
  std::ofstream(plan) << "{\"schema\": \"vsgrasp.grasp_plan/2\", \"fingers\": [";
  const auto page = dir.path() / "out.html";
  auto r = RunCli("view '" + plan.string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed JSON"), std::string::npos) << r.err;
  std::ofstream(plan, std::ios::trunc) << "{\"schema\": \"vsgrasp.grasp_plan/2\", \"colour\": 1}";
  r = RunCli("view '" + plan.string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("plan '"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

TEST(ViewCliTest, MissingThreeJsIsNamedWithItsPackage) {
  testing::TempDir dir("view_cli_three");
  const auto page = dir.path() / "out.html";
  ::setenv("VSG_THREE_JS_DIR", "/nonexistent/three", 1);  // inherited by the command
  const auto r =
      RunCli("view builtin:dlr-hit-ii/glue-stick/2-finger-top -o '" + page.string() + "'");
  ::unsetenv("VSG_THREE_JS_DIR");
  EXPECT_EQ(r.rc, 4) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/three/build/three.min.js"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("install libjs-three"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

}  // namespace
}  // namespace vsg::cli

namespace vsg::cli {
namespace {

// The JSON of `<script id="viewer-data">` in a page.
nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script id=\"viewer-data\" type=\"application/json\">";
  const std::size_t a = page.find(open);
  EXPECT_NE(a, std::string::npos);
  const std::size_t b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

// Angle between the object's initial up axis and W's z: the tilt of pose [x y z qw qx qy qz] k
// of a flat pose array from pose 0 (the same rule as the trial's tilt_rad).
double Tilt(const nlohmann::json& poses, std::size_t k) {
  auto rot = [&](std::size_t i) {
    return Eigen::Quaterniond(poses[7 * i + 3].get<double>(), poses[7 * i + 4].get<double>(),
                              poses[7 * i + 5].get<double>(), poses[7 * i + 6].get<double>())
        .normalized()
        .toRotationMatrix();
  };
  const Eigen::Vector3d up_O = rot(0).transpose() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp((rot(k) * up_O).z(), -1.0, 1.0));
}

// A real trial at 25 mm error: the page's last object sample against the final pose the trial
// reports, its tilt against the trial's tilt, for both controllers; and the view changes no
// number of the trial.
TEST(SimulateViewCliTest, TrackReproducesTheFinalObjectPoseAndLeavesTheTrialAlone) {
  testing::TempDir dir("simulate_view");
  const std::string trial =
      "simulate --plan builtin:dlr-hit-ii/glue-stick/3-finger-top --error-mm 25,0 --json";
  const auto page = dir.path() / "trial.html";
  const auto with_view = RunCli(trial + " --view '" + page.string() + "'");
  if (with_view.rc == 4 && with_view.err.find("libjs-three") != std::string::npos) {
    GTEST_SKIP() << "libjs-three is not installed: " << with_view.err;
  }
  ASSERT_EQ(with_view.rc, 0) << with_view.err;
  const auto plain = RunCli(trial);
  ASSERT_EQ(plain.rc, 0) << plain.err;
  const auto non_adaptive = RunCli(trial + " --controller non-adaptive");
  const nlohmann::json a = nlohmann::json::parse(with_view.out);
  const nlohmann::json p = nlohmann::json::parse(plain.out);
  const nlohmann::json n = nlohmann::json::parse(non_adaptive.out);
  for (const char* key : {"outcome", "detail", "first_touch_time_s", "first_contact_time_s",
                          "displacement_before_lift_m", "object_rise_m", "tilt_rad", "peak_force_N",
                          "sim_time_s", "final_object_pose_W"}) {
    EXPECT_EQ(a[key], p[key]) << key;
  }
  EXPECT_EQ(a["view"], page.string());

  const std::string html = testing::ReadWholeFile(page);
  EXPECT_EQ(a["view_bytes"].get<std::size_t>(), html.size());
  std::cout << "trial page: " << html.size() << " bytes\n";
  const nlohmann::json data = PageData(html);
  ASSERT_EQ(data["tracks"].size(), 2u);
  const nlohmann::json* results[] = {&a, &n};
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& track = data["tracks"][i];
    const nlohmann::json& r = *results[i];
    EXPECT_EQ(track["controller"], i == 0 ? "adaptive" : "non-adaptive");
    const std::size_t last = track["t"].size() - 1;
    ASSERT_GT(last, 100u);  // a few seconds at 100 Hz
    EXPECT_EQ(track["obj"].size(), 7 * (last + 1));
    EXPECT_NEAR(track["t"][last].get<double>(), r["sim_time_s"].get<double>(), 1e-3);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(track["obj"][7 * last + k].get<double>(),
                  r["final_object_pose_W"][k].get<double>(), 1e-3)
          << track["controller"] << " axis " << k;
    }
    EXPECT_NEAR(Tilt(track["obj"], last), r["tilt_rad"].get<double>(), 2e-3) << track["controller"];
    // The lift shows: the last object sample is the lift height above the first (success).
    if (r["outcome"] == "success") {
      EXPECT_NEAR(track["obj"][7 * last + 2].get<double>() - track["obj"][2].get<double>(),
                  r["object_rise_m"].get<double>(), 3e-3);
    }
  }
}

TEST(SimulateViewCliTest, UnwritableViewIsBadInputNamingTheFlag) {
  const auto r = RunCli(
      "simulate --plan builtin:dlr-hit-ii/glue-stick/2-finger-top --view /nonexistent/dir/t.html");
  if (r.rc == 4 && r.err.find("libjs-three") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("--view: cannot write '/nonexistent/dir/t.html'"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace vsg::cli
