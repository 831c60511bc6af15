#pragma once
/// @file
/// Where the tests find the source tree and the built `vsgrasp` command. Every test target
/// includes this (CMake's `-include`); the absolute paths are compiled into one small library
/// (tests/test_paths.cc), not into each test, so a clone of the project in another folder
/// compiles the same test sources to the same objects and ccache serves them (issue 15, item 7).
///
/// VSG_TEST_DATA_DIR (a `const char*`) is the test folder's data/ folder (CMake defines its path
/// relative to the source folder as VSG_TEST_DATA_REL); VSG_CLI_PATH (where a test target defines
/// VSG_WANT_CLI_PATH) the `vsgrasp` executable of this build.

namespace vsg::test_paths {

/// The project's source folder (absolute).
const char* SourceDir();
/// SourceDir() + "/" + relative (kept for the life of the program).
const char* SourcePath(const char* relative);
/// The `vsgrasp` executable of this build (absolute); "" when the build has none.
const char* CliPath();

}  // namespace vsg::test_paths

#ifdef VSG_TEST_DATA_REL
#define VSG_TEST_DATA_DIR (::vsg::test_paths::SourcePath(VSG_TEST_DATA_REL))
#endif
#ifdef VSG_WANT_CLI_PATH
#define VSG_CLI_PATH (::vsg::test_paths::CliPath())
#endif
