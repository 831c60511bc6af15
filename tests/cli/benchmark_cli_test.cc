// `vsgrasp benchmark` over a folder of user meshes never stops early: a mesh of zero-area
// triangles and a file that is not a mesh are reported with their reasons (and stored), a
// valid mesh is planned, simulated and counted, the run exits 0, and the HTML report lists
// every object with its plan and outcomes.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "analysis/results_store.h"
#include "tests/cli/run_cli.h"

namespace {

using vsg::testing::CliResult;
using vsg::testing::RunCli;
namespace fs = std::filesystem;

// A closed cylinder of radius r, height h [m] on z = 0, as OBJ text (the glue stick's size).
[[maybe_unused]] std::string CylinderObj(double r, double h, int segments) {
  std::ostringstream s;
  s.precision(17);
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    s << "v " << r * std::cos(a) << ' ' << r * std::sin(a) << " 0\n";
    s << "v " << r * std::cos(a) << ' ' << r * std::sin(a) << ' ' << h << "\n";
  }
  s << "v 0 0 0\nv 0 0 " << h << "\n";
  const int bottom = 2 * segments + 1, top = 2 * segments + 2;
  for (int k = 0; k < segments; ++k) {
    const int b0 = 2 * k + 1, t0 = 2 * k + 2;
    const int b1 = 2 * ((k + 1) % segments) + 1, t1 = 2 * ((k + 1) % segments) + 2;
    s << "f " << b0 << ' ' << b1 << ' ' << t1 << "\nf " << b0 << ' ' << t1 << ' ' << t0 << "\n";
    s << "f " << bottom << ' ' << b1 << ' ' << b0 << "\nf " << top << ' ' << t0 << ' ' << t1
      << "\n";
  }
  return s.str();
}

// Only zero-area triangles: four collinear vertices (nothing is left once degenerate faces
// are removed, so no cleaning can make it an object).
constexpr const char* kFlatObj =
    "v 0 0 0\nv 0.01 0 0\nv 0.02 0 0\nv 0.03 0 0\nf 1 2 3\nf 2 3 4\nf 1 2 4\nf 1 3 4\n";

void Write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  ASSERT_TRUE(f.good()) << p;
}

[[maybe_unused]] const nlohmann::json& ObjectNamed(const nlohmann::json& objects,
                                                   const std::string& name) {
  for (const nlohmann::json& o : objects) {
    if (o.at("object") == name) return o;
  }
  static const nlohmann::json none;
  ADD_FAILURE() << "no object " << name << " in " << objects.dump(2);
  return none;
}

#ifndef VSG_BENCHMARK_SLOW
// The fast part: only bad files. Both are reported, the second after the first (the run goes
// on), nothing is counted, exit 0, and the report and the store list both.
TEST(BenchmarkCliTest, BadMeshesAreReportedWithTheirReasonsAndTheRunEndsWithExit0) {
  vsg::testing::TempDir dir("benchmark_cli_bad");
  const fs::path meshes = dir.path() / "meshes";
  fs::create_directories(meshes);
  Write(meshes / "a_flat.obj", kFlatObj);
  Write(meshes / "b_broken.ply", "this is a text file, not a PLY mesh\n");
  Write(meshes / "notes.txt", "not a mesh file at all\n");
  const fs::path db = dir.path() / "b.sqlite";
  const fs::path html = dir.path() / "b.html";
  const CliResult r =
      RunCli("benchmark --hand dlr-hit-ii --objects '" + meshes.string() +
             "' --poses 1 --no-progress --db '" + db.string() + "' --html '" + html.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("skipped " + (meshes / "notes.txt").string() + ": not a mesh file"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("a_flat.obj                  not_loaded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b_broken.ply                not_loaded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total: adaptive 0/0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("231/240"), std::string::npos) << "beside the paper's counts: " << r.out;
  EXPECT_NE(r.out.find("0 of 2 objects planned; not_loaded 2;"), std::string::npos) << r.out;
  const vsg::analysis::ResultsStore store(db, vsg::analysis::StoreAccess::kReadOnly);
  const auto rows = store.ListBenchmarkObjects();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].object, "a_flat.obj");
  EXPECT_EQ(rows[0].status, "not_loaded");
  EXPECT_NE(rows[0].message.find("a_flat.obj"), std::string::npos) << rows[0].message;
  EXPECT_EQ(rows[1].object, "b_broken.ply");
  EXPECT_NE(rows[1].message.find("b_broken.ply"), std::string::npos) << rows[1].message;
  EXPECT_EQ(rows[1].sweep_id, -1);
  const std::string page = vsg::testing::ReadWholeFile(html);
  EXPECT_NE(page.find("<tr class=\"object not_loaded\" data-object=\"a_flat.obj\">"),
            std::string::npos);
  EXPECT_NE(page.find("<tr class=\"object not_loaded\" data-object=\"b_broken.ply\">"),
            std::string::npos);
}

TEST(BenchmarkCliTest, AFolderWithoutMeshesIsBadInput) {
  vsg::testing::TempDir dir("benchmark_cli_empty");
  Write(dir.path() / "notes.txt", "x\n");
  const CliResult r = RunCli("benchmark --objects '" + dir.path().string() + "' --db '" +
                             (dir.path() / "b.sqlite").string() + "'");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("has no mesh file"), std::string::npos) << r.err;
}

#else
// The slow part (a real mesh trial pair): the good mesh among the bad ones is planned,
// simulated and counted.
TEST(BenchmarkSlowTest, BadMeshesAreReportedAndTheRunGoesOnToCountTheGoodOne) {
  vsg::testing::TempDir dir("benchmark_cli");
  const fs::path meshes = dir.path() / "meshes";
  fs::create_directories(meshes);
  Write(meshes / "a_flat.obj", kFlatObj);
  Write(meshes / "b_broken.ply", "this is a text file, not a PLY mesh\n");
  Write(meshes / "c_stick.obj", CylinderObj(0.015, 0.100, 48));
  Write(meshes / "notes.txt", "not a mesh file at all\n");
  const fs::path db = dir.path() / "b.sqlite";
  const fs::path html = dir.path() / "b.html";
  const CliResult r = RunCli("benchmark --hand dlr-hit-ii --objects '" + meshes.string() +
                             "' --poses 1 --jobs 1 --no-progress --json --db '" + db.string() +
                             "' --html '" + html.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& objects = j.at("objects");
  ASSERT_EQ(objects.size(), 3u) << objects.dump(2);
  ASSERT_EQ(j.at("skipped").size(), 1u);
  EXPECT_NE(j.at("skipped")[0].get<std::string>().find("notes.txt"), std::string::npos);

  const nlohmann::json& flat = ObjectNamed(objects, "a_flat.obj");
  EXPECT_EQ(flat.at("status"), "not_loaded") << flat.dump();
  EXPECT_NE(flat.at("message").get<std::string>().find("a_flat.obj"), std::string::npos)
      << "the reason names the file: " << flat.dump();
  EXPECT_EQ(flat.at("adaptive").at("trials"), 0);

  const nlohmann::json& broken = ObjectNamed(objects, "b_broken.ply");
  EXPECT_EQ(broken.at("status"), "not_loaded") << broken.dump();
  EXPECT_NE(broken.at("message").get<std::string>().find("b_broken.ply"), std::string::npos)
      << broken.dump();

  // The good mesh: planned, both controllers' trial run and counted.
  const nlohmann::json& stick = ObjectNamed(objects, "c_stick.obj");
  EXPECT_EQ(stick.at("status"), "ok") << stick.dump();
  EXPECT_EQ(stick.at("plan_source"), "planner") << stick.dump();
  EXPECT_EQ(stick.at("adaptive").at("trials"), 1) << stick.dump();
  EXPECT_EQ(stick.at("non_adaptive").at("trials"), 1) << stick.dump();
  EXPECT_EQ(j.at("total").at("adaptive").at("trials"), 1);
  EXPECT_EQ(j.at("objects_planned"), 1);
  EXPECT_EQ(j.at("paper").at("adaptive").at("successes"), 231);
  EXPECT_EQ(j.at("paper").at("non_adaptive").at("successes"), 188);

  // Stored: one row per object with its status; the good one names its sweep.
  const vsg::analysis::ResultsStore store(db, vsg::analysis::StoreAccess::kReadOnly);
  const auto rows = store.ListBenchmarkObjects();
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].status, "not_loaded");
  EXPECT_EQ(rows[1].status, "not_loaded");
  EXPECT_EQ(rows[2].status, "ok");
  EXPECT_GE(rows[2].sweep_id, 0);
  EXPECT_EQ(store.CountTrials(rows[2].sweep_id), 2);

  // The report lists every object with its status, the good one with its plan summary.
  const std::string page = vsg::testing::ReadWholeFile(html);
  EXPECT_NE(page.find("<tr class=\"object not_loaded\" data-object=\"a_flat.obj\">"),
            std::string::npos);
  EXPECT_NE(page.find("<tr class=\"object not_loaded\" data-object=\"b_broken.ply\">"),
            std::string::npos);
  const std::size_t row = page.find("<tr class=\"object ok\" data-object=\"c_stick.obj\">");
  ASSERT_NE(row, std::string::npos) << page;
  const std::string stick_row = page.substr(row, page.find("</tr>", row) - row);
  EXPECT_NE(stick_row.find("thumb"), std::string::npos) << "fingers shown: " << stick_row;
  EXPECT_NE(stick_row.find("data-trials=\"1\""), std::string::npos) << stick_row;
  EXPECT_NE(page.find("id=\"paper-object-set\""), std::string::npos);

  // `vsgrasp report` on the store writes the same benchmark report.
  const fs::path again = dir.path() / "again.html";
  const CliResult rep = RunCli("report '" + db.string() + "' -o '" + again.string() + "'");
  ASSERT_EQ(rep.rc, 0) << rep.err;
  EXPECT_NE(rep.out.find("benchmark"), std::string::npos) << rep.out;
  EXPECT_NE(vsg::testing::ReadWholeFile(again).find("data-object=\"c_stick.obj\""),
            std::string::npos);
}

#endif  // VSG_BENCHMARK_SLOW

}  // namespace
