# The built-in plans (datasets/plans/<hand>/<object>/<set-up>.json, compiled into
# vsgrasp::datasets) are the planner's output for the requests in
# datasets/plan_requests/<hand>/<object>/<set-up>.json: `vsgrasp plan --request R -o P` for each.
# `cmake --build B --target vsgrasp_update_builtin_plans` regenerates the committed plans in the
# source tree (commit the changed files); after a planner change that moves a plan, that one
# command is the whole update.
set(VSG_PLAN_REQUESTS "${PROJECT_SOURCE_DIR}/datasets/plan_requests")
add_custom_target(vsgrasp_update_builtin_plans
  COMMAND ${CMAKE_COMMAND} "-DVSGRASP=$<TARGET_FILE:vsgrasp>" "-DREQUESTS=${VSG_PLAN_REQUESTS}"
          "-DOUT=${PROJECT_SOURCE_DIR}/datasets/plans" -DMODE=write
          -P "${CMAKE_CURRENT_SOURCE_DIR}/builtin_plans.cmake"
  DEPENDS vsgrasp
  COMMENT "Regenerating datasets/plans/ from datasets/plan_requests/ (commit the changed files)"
  VERBATIM)

if(VSG_BUILD_TESTS)
  # Each committed plan is the planner's output for its request, byte for byte, and the planner
  # gives the same bytes twice; every request has its plan and every plan its request.
  enable_testing()
  add_test(NAME builtin_plans_reproducible
    COMMAND ${CMAKE_COMMAND} "-DVSGRASP=$<TARGET_FILE:vsgrasp>" "-DREQUESTS=${VSG_PLAN_REQUESTS}"
            "-DCOMMITTED=${PROJECT_SOURCE_DIR}/datasets/plans"
            "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/builtin_plans_check" -DMODE=check
            -P "${CMAKE_CURRENT_SOURCE_DIR}/builtin_plans.cmake")
  set_tests_properties(builtin_plans_reproducible PROPERTIES LABELS tools TIMEOUT 600)
endif()
