#pragma once
// Runs the real `vsgrasp` executable (VSG_CLI_PATH) for end-to-end CLI tests.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/test_files.h"

namespace vsg::testing {

struct CliResult {
  int rc{-1};        ///< exit status, −1 when the process did not exit normally
  std::string out;   ///< stdout
  std::string err;   ///< stderr
};

/// Runs `vsgrasp ARGS` (ARGS as a shell would split them) with stdout and stderr captured, in
/// the folder `cwd` when it is given.
inline CliResult RunCli(const std::string& args, const std::filesystem::path& cwd = {}) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vsgrasp_cli_run_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto out = dir / "out.txt", err = dir / "err.txt";
  const std::string cd = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  const std::string cmd = cd + std::string(VSG_CLI_PATH) + " " + args + " >" + out.string() +
                          " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadWholeFile(out);
  r.err = ReadWholeFile(err);
  return r;
}

}  // namespace vsg::testing
