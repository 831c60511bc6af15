// The absolute paths of this build tree (see tests/test_paths.h).
#include "tests/test_paths.h"

#include <map>
#include <mutex>
#include <string>

#ifndef VSG_SOURCE_DIR_ABS
#error "VSG_SOURCE_DIR_ABS must be defined"
#endif
#ifndef VSG_CLI_PATH_ABS
#define VSG_CLI_PATH_ABS ""
#endif

namespace vsg::test_paths {

const char* SourceDir() { return VSG_SOURCE_DIR_ABS; }

const char* SourcePath(const char* relative) {
  static std::mutex mutex;
  static std::map<std::string, std::string> paths;
  std::lock_guard<std::mutex> lock(mutex);
  auto [it, fresh] = paths.try_emplace(relative);
  if (fresh) it->second = std::string(VSG_SOURCE_DIR_ABS) + "/" + relative;
  return it->second.c_str();
}

const char* CliPath() { return VSG_CLI_PATH_ABS; }

}  // namespace vsg::test_paths
