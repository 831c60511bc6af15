// A benchmark object whose process crashes is reported as "crashed" with the signal and the
// stage it was in, keeping the plan source and sweep it had reported (the parent side of
// `vsgrasp benchmark`'s per-object isolation, with a real child process that really crashes).

#include <gtest/gtest.h>

#include <csignal>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "analysis/isolate.h"
#include "cli/benchmark_command.h"

namespace vsg::cli {
namespace {

TEST(BenchmarkCrashTest, ACrashWhileSimulatingIsReportedWithSignalStagePlanAndSweep) {
  const analysis::ChildOutcome child =
      analysis::RunInChildProcess([](const analysis::ChildSend& send) {
        send("stage loading");
        send("stage planning");
        send("plan planner");
        send("stage simulating 7");
        std::signal(SIGSEGV, SIG_DFL);
        std::raise(SIGSEGV);
      });
  const internal::ObjectResult r = internal::ResultFromChild("/ycb/011_banana.ply", child);
  EXPECT_EQ(r.object, "011_banana.ply");
  EXPECT_EQ(r.status, "crashed");
  EXPECT_EQ(r.plan_source, "planner");
  EXPECT_EQ(r.sweep_id, 7);
  EXPECT_EQ(r.message, "the object's process ended while simulating: signal " +
                           std::to_string(SIGSEGV) + " (Segmentation fault)");
}

TEST(BenchmarkCrashTest, AnExceptionOutsideTheStagesAndAMissingResultAreCrashesToo) {
  const analysis::ChildOutcome threw =
      analysis::RunInChildProcess([](const analysis::ChildSend& send) {
        send("stage loading");
        throw std::runtime_error("results store 'b.sqlite': database is locked");
      });
  internal::ObjectResult r = internal::ResultFromChild("box", threw);
  EXPECT_EQ(r.status, "crashed");
  EXPECT_EQ(r.message,
            "the object's process ended while loading: exit 70: results store 'b.sqlite': "
            "database is locked");
  EXPECT_EQ(r.sweep_id, -1);
  // Ended normally without a result: still not counted as fine.
  const analysis::ChildOutcome silent =
      analysis::RunInChildProcess([](const analysis::ChildSend& send) { send("stage planning"); });
  r = internal::ResultFromChild("box", silent);
  EXPECT_EQ(r.status, "crashed");
  EXPECT_EQ(r.message, "the object's process ended while planning: exit 0");
}

TEST(BenchmarkCrashTest, AResultSentIsTakenAsSent) {
  const analysis::ChildOutcome child =
      analysis::RunInChildProcess([](const analysis::ChildSend& send) {
        send("stage simulating 3");
        send("result " + nlohmann::json{{"object", "mug.ply"},
                                        {"status", "simulation_failed"},
                                        {"message", "SimTK Exception\nFace 3 is degenerate"},
                                        {"plan_source", "planner"},
                                        {"sweep_id", 3}}
                             .dump());
      });
  const internal::ObjectResult r = internal::ResultFromChild("x/mug.ply", child);
  EXPECT_EQ(r.status, "simulation_failed");
  EXPECT_EQ(r.message, "SimTK Exception\nFace 3 is degenerate");
  EXPECT_EQ(r.sweep_id, 3);
}

}  // namespace
}  // namespace vsg::cli
