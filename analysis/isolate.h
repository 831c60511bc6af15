#pragma once
/// @file
/// Runs a piece of work in a child process, so that a crash (a signal such as SIGSEGV, an
/// abort) ends only the child: the object benchmark runs each object this way and reports an
/// object whose simulation crashed as such instead of ending the whole run.

#include <functional>
#include <string>
#include <string_view>

namespace vsg::analysis {

/// How the child ended, and what it sent.
struct ChildOutcome {
  bool exited = false;  ///< the child returned normally (exit status in exit_code)
  int exit_code = -1;   ///< its exit status when `exited`
  int signal = 0;       ///< the signal that ended it, else 0
  /// The messages the child sent, in order, each ended by '\n' (a message must not hold one).
  std::string messages;
  /// One line saying how the child ended: "exit 0", "exit 70: <what the work threw>",
  /// "signal 11 (Segmentation fault)".
  std::string Describe() const;
};

/// Sends one message from the child to the parent (no-op result in the parent).
using ChildSend = std::function<void(std::string_view message)>;

/// Forks; the child runs `work(send)` and exits with status 0, or with 70 when `work` throws
/// (its message is then sent as "exception: <what>"). The parent waits for the child and
/// returns how it ended with everything it sent, also when it was killed by a signal. The
/// child leaves through _exit: no destructors or atexit handlers of the parent's objects run
/// in it, so objects it inherited (an open SQLite connection, files) must not be used by
/// `work`; open what it needs itself. Call it with no other thread of this process running
/// (fork copies only the calling thread).
/// @throws std::runtime_error when the pipe or the fork fails.
/// @note not real-time safe
ChildOutcome RunInChildProcess(const std::function<void(const ChildSend& send)>& work);

}  // namespace vsg::analysis
