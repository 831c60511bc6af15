// RunInChildProcess: the work's messages come back in order; an exception, an abort and a
// segmentation fault in the child end only the child, and the parent learns which.

#include "analysis/isolate.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace vsg::analysis {
namespace {

TEST(RunInChildProcessTest, MessagesComeBackInOrderAndExitIsZero) {
  int parent_counter = 0;
  const ChildOutcome c = RunInChildProcess([&](const ChildSend& send) {
    ++parent_counter;  // the child's copy: the parent's stays 0
    send("stage one");
    send("two\nlines");  // one message is one line
  });
  EXPECT_EQ(parent_counter, 0) << "the work must run in another process";
  EXPECT_TRUE(c.exited);
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_EQ(c.signal, 0);
  EXPECT_EQ(c.messages, "stage one\ntwo lines\n");
  EXPECT_EQ(c.Describe(), "exit 0");
}

TEST(RunInChildProcessTest, AnExceptionIsExit70WithItsMessage) {
  const ChildOutcome c = RunInChildProcess([](const ChildSend& send) {
    send("stage planning");
    throw std::runtime_error("the planner threw");
  });
  EXPECT_TRUE(c.exited);
  EXPECT_EQ(c.exit_code, 70);
  EXPECT_EQ(c.messages, "stage planning\nexception: the planner threw\n");
  EXPECT_EQ(c.Describe(), "exit 70: the planner threw");
}

TEST(RunInChildProcessTest, ASegmentationFaultEndsOnlyTheChildAndKeepsWhatItSent) {
  const ChildOutcome c = RunInChildProcess([](const ChildSend& send) {
    send("stage simulating 3");
    std::signal(SIGSEGV, SIG_DFL);  // the default action, also where a sanitizer installed one
    std::raise(SIGSEGV);
    send("never");
  });
  EXPECT_FALSE(c.exited);
  EXPECT_EQ(c.signal, SIGSEGV);
  EXPECT_EQ(c.messages, "stage simulating 3\n");
  EXPECT_EQ(c.Describe(), "signal " + std::to_string(SIGSEGV) + " (Segmentation fault)");
}

TEST(RunInChildProcessTest, AnAbortIsReportedAsSIGABRT) {
  const ChildOutcome c = RunInChildProcess([](const ChildSend&) { std::abort(); });
  EXPECT_FALSE(c.exited);
  EXPECT_EQ(c.signal, SIGABRT);
  EXPECT_EQ(c.Describe(), "signal " + std::to_string(SIGABRT) + " (Aborted)");
}

TEST(RunInChildProcessTest, AnExitStatusOtherThanZeroIsReported) {
  const ChildOutcome c = RunInChildProcess([](const ChildSend&) { std::_Exit(5); });
  EXPECT_TRUE(c.exited);
  EXPECT_EQ(c.exit_code, 5);
  EXPECT_EQ(c.Describe(), "exit 5");
}

}  // namespace
}  // namespace vsg::analysis
