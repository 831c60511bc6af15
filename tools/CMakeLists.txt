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

# The Allegro Hand V4 pinch of the glue stick (no built-in Allegro plan exists): the plan for
# `vsgrasp execute --hand allegro-v4` and `vsgrasp emulate` demos, written into the build tree
# as B/allegro-v4-glue-stick-pinch.json (target vsgrasp_allegro_plan, part of the default build).
add_executable(vsgrasp_make_allegro_plan make_allegro_plan.cc
  "${PROJECT_SOURCE_DIR}/cli/sim_emulator.cc")
target_link_libraries(vsgrasp_make_allegro_plan PRIVATE vsgrasp::planner vsgrasp::sim
  vsgrasp::hardware vsgrasp::datasets vsgrasp::model vsg_warnings)
add_custom_command(OUTPUT "${CMAKE_BINARY_DIR}/allegro-v4-glue-stick-pinch.json"
  COMMAND vsgrasp_make_allegro_plan "${CMAKE_BINARY_DIR}/allegro-v4-glue-stick-pinch.json"
  DEPENDS vsgrasp_make_allegro_plan
  COMMENT "Writing allegro-v4-glue-stick-pinch.json" VERBATIM)
add_custom_target(vsgrasp_allegro_plan ALL
  DEPENDS "${CMAKE_BINARY_DIR}/allegro-v4-glue-stick-pinch.json")
