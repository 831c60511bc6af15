// `vsgrasp report`: in process through CLI11 (files written, errors naming the file) and, when
// the binary is built, its exit codes.

#include "cli/report_command.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "tests/analysis/version1_store.h"
#include "tests/reports/report_test_util.h"

namespace vsg::cli {
namespace {

// Parses `args` as `vsgrasp report ...` and returns the run function's result.
int RunArgs(std::vector<std::string> args) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  std::function<int()> run;
  AddReportCommand(app, run);
  std::vector<const char*> argv{"vsgrasp"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  return run();
}

std::string ErrorOf(std::vector<std::string> args) {
  try {
    RunArgs(std::move(args));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument>";
}

TEST(ReportCommandTest, WritesHtmlCsvAndJson) {
  reports::test::TempDir dir("cmd");
  const auto db = dir.path() / "results.sqlite";
  const std::int64_t id = reports::test::WriteSyntheticStore(db);
  const auto html = dir.path() / "report.html";
  const auto csv = dir.path() / "cells.csv";
  const auto json = dir.path() / "summary.json";
  EXPECT_EQ(RunArgs({"report", db.string(), "-o", html.string(), "--sweep", std::to_string(id),
                     "--csv", csv.string(), "--json", json.string(), "--trial", "0"}),
            kExitOk);
  const std::string text = reports::test::ReadText(html);
  EXPECT_NE(text.find("id=\"coverage-map-0\""), std::string::npos);
  EXPECT_NE(text.find("vsgrasp " VSG_VERSION), std::string::npos);
  EXPECT_EQ(reports::test::CheckTagBalance(text), "");
  EXPECT_EQ(reports::test::ReadText(csv).substr(0, 10), "yaw_index,");
  EXPECT_NE(reports::test::ReadText(json).find("\"area_ratio\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "report.html.tmp"));
}

TEST(ReportCommandTest, MissingFileAndMissingSweepAreNamed) {
  reports::test::TempDir dir("cmderr");
  const auto missing = dir.path() / "nope.sqlite";
  const std::string e1 =
      ErrorOf({"report", missing.string(), "-o", (dir.path() / "r.html").string()});
  EXPECT_NE(e1.find("results file '" + missing.string() + "' does not exist"), std::string::npos)
      << e1;
  EXPECT_FALSE(std::filesystem::exists(missing)) << "the report must not create the store";

  const auto db = dir.path() / "results.sqlite";
  reports::test::WriteSyntheticStore(db);
  const std::string e2 =
      ErrorOf({"report", db.string(), "-o", (dir.path() / "r.html").string(), "--sweep", "99"});
  EXPECT_NE(e2.find("results.sqlite"), std::string::npos) << e2;
  EXPECT_NE(e2.find("99"), std::string::npos) << e2;

  const auto empty = dir.path() / "empty.sqlite";
  { analysis::ResultsStore store(empty); }
  const std::string e3 =
      ErrorOf({"report", empty.string(), "-o", (dir.path() / "r.html").string()});
  EXPECT_NE(e3.find("empty.sqlite"), std::string::npos) << e3;
  EXPECT_NE(e3.find("no sweep"), std::string::npos) << e3;

  const std::string e4 =
      ErrorOf({"report", db.string(), "-o", (dir.path() / "no_dir" / "r.html").string()});
  EXPECT_NE(e4.find("r.html': cannot be written"), std::string::npos) << e4;

  const auto junk = dir.path() / "junk.sqlite";
  std::ofstream(junk) << "not a database, just text that is long enough to be read as a header";
  const std::string e5 = ErrorOf({"report", junk.string(), "-o", (dir.path() / "r.html").string()});
  EXPECT_NE(e5.find("junk.sqlite"), std::string::npos) << e5;
}

// A results file of schema version 1 (before plan/scene JSON and time series): the report is
// written from it as it is, the file stays byte-identical (no migration, no write), and its
// per-cell summary is the one of the same sweep stored as version 2.
TEST(ReportCommandTest, ReportsAVersion1StoreLeavingItByteIdentical) {
  reports::test::TempDir dir("cmdv1");
  const auto v2 = dir.path() / "v2.sqlite";
  const auto v1 = dir.path() / "v1.sqlite";
  const std::int64_t id = reports::test::WriteSyntheticStore(v2, /*with_extras=*/false);
  ASSERT_NO_FATAL_FAILURE(vsg::testing::WriteVersion1Copy(v2, v1));
  const std::string before = reports::test::ReadText(v1);
  ASSERT_FALSE(before.empty());
  auto report = [&](const std::filesystem::path& db, const std::string& tag) {
    const auto html = dir.path() / (tag + ".html");
    const auto csv = dir.path() / (tag + ".csv");
    EXPECT_EQ(RunArgs({"report", db.string(), "-o", html.string(), "--csv", csv.string()}),
              kExitOk);
    const std::string text = reports::test::ReadText(html);
    EXPECT_NE(text.find("id=\"coverage-map-0\""), std::string::npos) << tag;
    EXPECT_EQ(reports::test::CheckTagBalance(text), "") << tag;
    return reports::test::ReadText(csv);
  };
  const std::string csv_v1 = report(v1, "v1");
  EXPECT_EQ(reports::test::ReadText(v1), before) << "the report changed the version-1 file";
  const std::filesystem::path wal = v1.string() + "-wal";
  if (std::filesystem::exists(wal)) {
    EXPECT_EQ(std::filesystem::file_size(wal), 0u);
  }
  EXPECT_EQ(analysis::ResultsStore(v1, analysis::StoreAccess::kReadOnly).schema_version(), 1);
  const std::string csv_v2 = report(v2, "v2");
  EXPECT_EQ(csv_v1.substr(0, 10), "yaw_index,");
  EXPECT_EQ(csv_v1, csv_v2);
  EXPECT_EQ(analysis::ResultsStore(v1, analysis::StoreAccess::kReadOnly).CountTrials(id),
            analysis::ResultsStore(v2, analysis::StoreAccess::kReadOnly).CountTrials(id));
}

#ifdef VSG_CLI_PATH
// The installed-style binary on a version-1 file: exit 0, the report written, the file as it was.
TEST(ReportCommandTest, BinaryReportsAVersion1StoreWithoutMigratingIt) {
  if (!std::filesystem::exists(VSG_CLI_PATH)) {
    GTEST_SKIP() << "the vsgrasp binary is not built (" << VSG_CLI_PATH << ")";
  }
  reports::test::TempDir dir("binv1");
  const auto v2 = dir.path() / "v2.sqlite";
  const auto v1 = dir.path() / "v1.sqlite";
  reports::test::WriteSyntheticStore(v2, /*with_extras=*/false);
  ASSERT_NO_FATAL_FAILURE(vsg::testing::WriteVersion1Copy(v2, v1));
  const std::string before = reports::test::ReadText(v1);
  const auto html = dir.path() / "r.html";
  const std::string log = (dir.path() / "err.txt").string();
  const std::string cmd = std::string("'") + VSG_CLI_PATH + "' report '" + v1.string() + "' -o '" +
                          html.string() + "' > /dev/null 2> '" + log + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitOk) << reports::test::ReadText(log);
  EXPECT_NE(reports::test::ReadText(html).find("id=\"coverage-map-0\""), std::string::npos);
  EXPECT_EQ(reports::test::ReadText(v1), before) << "vsgrasp report changed the version-1 file";
}

TEST(ReportCommandTest, BinaryExitsThreeNamingTheFile) {
  if (!std::filesystem::exists(VSG_CLI_PATH)) {
    GTEST_SKIP() << "the vsgrasp binary is not built (" << VSG_CLI_PATH
                 << "): exit codes checked in process only";
  }
  reports::test::TempDir dir("bin");
  const std::string log = (dir.path() / "err.txt").string();
  const std::string missing = (dir.path() / "gone.sqlite").string();
  const std::string cmd = std::string("'") + VSG_CLI_PATH + "' report '" + missing + "' -o '" +
                          (dir.path() / "r.html").string() + "' 2> '" + log + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == kExitUsage &&
      reports::test::ReadText(log).find("report") != std::string::npos &&
      reports::test::ReadText(log).find("not expected") != std::string::npos) {
    GTEST_SKIP() << "this vsgrasp binary has no report subcommand yet (cli/main.cc)";
  }
  EXPECT_EQ(WEXITSTATUS(status), kExitBadInput) << reports::test::ReadText(log);
  EXPECT_NE(reports::test::ReadText(log).find("gone.sqlite"), std::string::npos)
      << reports::test::ReadText(log);
}
#endif

}  // namespace
}  // namespace vsg::cli
