#include "analysis/isolate.h"

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <stdexcept>

namespace vsg::analysis {
namespace {

// Writes all of `data` to `fd`, retrying on EINTR and short writes; false on an error.
bool WriteAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

constexpr int kExitThrew = 70;  // EX_SOFTWARE: the work threw

}  // namespace

std::string ChildOutcome::Describe() const {
  if (exited) {
    std::string s = "exit " + std::to_string(exit_code);
    const std::string marker = "exception: ";
    const std::size_t at = messages.rfind(marker);
    if (exit_code == kExitThrew && at != std::string::npos) {
      std::string what = messages.substr(at + marker.size());
      if (!what.empty() && what.back() == '\n') what.pop_back();
      s += ": " + what;
    }
    return s;
  }
  const char* name = ::strsignal(signal);
  return "signal " + std::to_string(signal) + " (" + (name != nullptr ? name : "unknown") + ")";
}

ChildOutcome RunInChildProcess(const std::function<void(const ChildSend& send)>& work) {
  int fds[2];
  if (::pipe(fds) != 0) {
    throw std::runtime_error(std::string("child process: pipe failed: ") + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("child process: fork failed: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    const int out = fds[1];
    const ChildSend send = [out](std::string_view message) {
      std::string line(message);
      for (char& c : line) c = c == '\n' ? ' ' : c;  // one message, one line
      line += '\n';
      (void)WriteAll(out, line);
    };
    int code = 0;
    try {
      work(send);
    } catch (const std::exception& e) {
      send(std::string("exception: ") + e.what());
      code = kExitThrew;
    } catch (...) {
      send("exception: (not a std::exception)");
      code = kExitThrew;
    }
    ::close(out);
    ::_exit(code);
  }
  ::close(fds[1]);
  ChildOutcome outcome;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    outcome.messages.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  pid_t waited = -1;
  do {
    waited = ::waitpid(pid, &status, 0);
  } while (waited < 0 && errno == EINTR);
  if (waited < 0) {
    throw std::runtime_error(std::string("child process: waitpid failed: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) {
    outcome.exited = true;
    outcome.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    outcome.signal = WTERMSIG(status);
  }
  return outcome;
}

}  // namespace vsg::analysis
