find_package(GTest REQUIRED)
include(GoogleTest)

# vsg_add_test(NAME SOURCES ... LIBS ... [LABELS ...])
# Test data beside the tests is reached through VSG_TEST_DATA_DIR; the YCB meshes through the
# VSG_YCB_DIR environment variable that CTest sets (tests skip, saying so, when it is absent).
# Absolute paths live in vsg_test_paths alone (tests/test_paths.h): the test objects are the same
# in any clone of the project, so ccache serves a fresh clone from the working tree's cache.
add_library(vsg_test_paths STATIC test_paths.cc)
target_include_directories(vsg_test_paths PRIVATE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(vsg_test_paths PRIVATE VSG_SOURCE_DIR_ABS="${PROJECT_SOURCE_DIR}")
if(TARGET vsgrasp)
  target_compile_definitions(vsg_test_paths PRIVATE VSG_CLI_PATH_ABS="$<TARGET_FILE:vsgrasp>")
endif()
target_link_libraries(vsg_test_paths PRIVATE vsg_warnings)

function(vsg_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main vsg_warnings
                        vsg_test_paths)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")  # "tests/<module>/x.h"
  file(RELATIVE_PATH data_rel "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_compile_options(${name} PRIVATE -include "${PROJECT_SOURCE_DIR}/tests/test_paths.h")
  target_compile_definitions(${name} PRIVATE VSG_TEST_DATA_REL="${data_rel}")
  # The slow tests (10-100 s each) first: a fresh clone has no measured costs, and CTest
  # otherwise starts them in declaration order, so one that starts last leaves the other core
  # idle for its whole run. Only they carry a COST: a test with the property set keeps it over
  # the measured costs (Testing/Temporary/CTestCostData.txt), which schedule all the others
  # (scripts/test-all.sh gives the sanitized run the Release run's).
  set(cost_property)
  if("slow" IN_LIST ARG_LABELS)
    set(cost_property COST 100)
  endif()
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "VSG_YCB_DIR=${VSG_YCB_DIR}" ${cost_property} LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

foreach(module model datasets executor planner sim hardware analysis reports cli fuzz)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

# find_package(vsgrasp) from an install: install this build, build a tiny consumer against it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install)
