# Developer programs. vsgrasp_make_example_plans writes the built-in example grasp plans that
# datasets/ embeds (datasets/plans/); `cmake --build B --target vsgrasp_update_example_plans`
# regenerates the committed copies in the source tree.
add_executable(vsgrasp_make_example_plans make_example_plans.cc)
target_link_libraries(vsgrasp_make_example_plans
  PRIVATE vsgrasp::planner vsgrasp::datasets vsgrasp::model vsg_warnings)

add_custom_target(vsgrasp_update_example_plans
  COMMAND vsgrasp_make_example_plans "${PROJECT_SOURCE_DIR}/datasets/plans"
  COMMENT "Regenerating datasets/plans/ (commit the changed files)" VERBATIM)

if(VSG_BUILD_TESTS)
  # The generator is deterministic and the committed plans are its output: run it twice into
  # a scratch folder and compare both runs with each other and with datasets/plans/.
  enable_testing()
  add_test(NAME example_plans_reproducible
    COMMAND ${CMAKE_COMMAND} "-DGENERATOR=$<TARGET_FILE:vsgrasp_make_example_plans>"
            "-DCOMMITTED=${PROJECT_SOURCE_DIR}/datasets/plans"
            "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_plans_check"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/check_example_plans.cmake")
  set_tests_properties(example_plans_reproducible PROPERTIES LABELS tools TIMEOUT 600)
endif()
