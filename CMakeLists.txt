cmake_minimum_required(VERSION 3.25)
project(vsgrasp VERSION 0.1.0 LANGUAGES CXX)

# Build types. Debian's libsimbody3.7 is built without NDEBUG and changes class layout under it,
# so the sim module strips NDEBUG for its own translation units (see sim/CMakeLists.txt). Every
# other module uses the ordinary build types; Release is the default.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)

include(GNUInstallDirs)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BUILD_SHARED_LIBS "Build the vsgrasp libraries as shared libraries" ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
option(VSG_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(VSG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VSG_BUILD_TESTS "Build the unit and integration tests" ON)
option(VSG_BUILD_BENCH "Build vsgrasp_bench (Google Benchmark)" ON)
set(VSG_YCB_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets/ycb" CACHE PATH
    "Folder of the YCB meshes used by tests (tests skip when it is absent)")

# ccache serves every checkout of the project, wherever it lies: paths under the source tree are
# rewritten relative to the build folder (base_dir) and the working folder is left out of the
# hash (hash_dir), so a fresh clone in another folder hits what the working tree compiled.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}"
      CCACHE_NOHASHDIR=1 "${CCACHE_PROGRAM}")
endif()

add_library(vsg_warnings INTERFACE)
target_compile_options(vsg_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(VSG_WERROR)
  target_compile_options(vsg_warnings INTERFACE -Werror)
endif()
# UndefinedBehaviorSanitizer without its `alignment` and `null` checks. They instrument every
# member access and reference binding, and that keeps Eigen's fixed-size products from being
# inlined. Measured with GCC 12 at -O2 on a loop of 5 million Isometry3d products (idle machine):
# 7.7 s with every check, 3.2 s without these two, 2.6 s with AddressSanitizer alone and 0.21 s
# unsanitized. On the executor's tests it halved the sanitized time (MomentumObserverTest's free
# motion 6.7 -> 3.7 s, ExecutorTest's baseline path of both hands 12.9 -> 6.7 s). What they
# would catch still stops a test: a load through a null pointer faults and AddressSanitizer
# reports it with its stack; an Eigen vectorised type at a misaligned address fails Eigen's own
# assertion (this build keeps assertions) and, without it, its aligned load faults (both tried).
# AddressSanitizer keeps its stack-use-after-scope check (its default), which finds the
# dangling references to Eigen temporaries that `auto` invites, although it costs a further
# 3 x on that loop.
if(VSG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment,null
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/VsgModule.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

add_subdirectory(model)
add_subdirectory(datasets)
foreach(module executor planner sim hardware analysis reports)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(cli)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/tools/CMakeLists.txt")
  add_subdirectory(tools)
endif()

if(VSG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VSG_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

# Package config: find_package(vsgrasp) from an install.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vsgraspConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/vsgraspConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vsgrasp")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/vsgraspConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(EXPORT vsgraspTargets NAMESPACE vsgrasp:: DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vsgrasp")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/vsgraspConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/vsgraspConfigVersion.cmake"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/vsgrasp")
