# The built-in plans from their requests (tools/CMakeLists.txt).
#   MODE=write: runs `VSGRASP plan --request R -o OUT/<rel>` for every REQUESTS/<rel> (*.json).
#   MODE=check: the same into OUT/run1 and OUT/run2, then checks that both runs wrote the same
#               bytes and that COMMITTED holds exactly those files with those bytes.
file(GLOB_RECURSE requests RELATIVE "${REQUESTS}" "${REQUESTS}/*.json")
list(SORT requests)
if(requests STREQUAL "")
  message(FATAL_ERROR "no plan request in ${REQUESTS}")
endif()

function(plan_all out_dir)
  foreach(rel ${requests})
    get_filename_component(dir "${out_dir}/${rel}" DIRECTORY)
    file(MAKE_DIRECTORY "${dir}")
    execute_process(COMMAND "${VSGRASP}" plan --request "${REQUESTS}/${rel}" -o "${out_dir}/${rel}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "vsgrasp plan --request ${REQUESTS}/${rel} failed (exit ${rc}): the "
                          "planner gives no built-in plan for this request:\n${out}${err}")
    endif()
    string(REGEX MATCH "^status: [^\n]*\n[^\n]*" summary "${out}")
    message(STATUS "${rel}: ${summary}")
  endforeach()
endfunction()

if(MODE STREQUAL "write")
  plan_all("${OUT}")
  file(GLOB_RECURSE present RELATIVE "${OUT}" "${OUT}/*.json")
  foreach(f ${present})
    list(FIND requests "${f}" i)
    if(i EQUAL -1)
      message(WARNING "${OUT}/${f} has no request in ${REQUESTS}: remove it (and its name in "
                      "datasets/CMakeLists.txt) or add its request")
    endif()
  endforeach()
  list(LENGTH requests count)
  message(STATUS "${count} built-in plans written to ${OUT}")
elseif(MODE STREQUAL "check")
  file(REMOVE_RECURSE "${OUT}")
  plan_all("${OUT}/run1")
  plan_all("${OUT}/run2")
  file(GLOB_RECURSE committed RELATIVE "${COMMITTED}" "${COMMITTED}/*.json")
  list(SORT committed)
  if(NOT requests STREQUAL committed)
    message(FATAL_ERROR "the requests in ${REQUESTS} are [${requests}] but ${COMMITTED} holds "
                        "[${committed}]: every built-in plan needs its request and vice versa")
  endif()
  foreach(f ${requests})
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}/run1/${f}" "${OUT}/run2/${f}"
                    RESULT_VARIABLE same_runs)
    if(NOT same_runs EQUAL 0)
      message(FATAL_ERROR "${f}: two runs of the planner wrote different bytes")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}/run1/${f}" "${COMMITTED}/${f}"
                    RESULT_VARIABLE same_committed)
    if(NOT same_committed EQUAL 0)
      message(FATAL_ERROR "${f}: the committed plan is not the planner's output for its request; "
                          "run `cmake --build <build> --target vsgrasp_update_builtin_plans` and "
                          "commit (diff ${OUT}/run1/${f} ${COMMITTED}/${f})")
    endif()
  endforeach()
  list(LENGTH requests count)
  message(STATUS "${count} built-in plans reproduced byte for byte from their requests")
else()
  message(FATAL_ERROR "MODE must be write or check, got '${MODE}'")
endif()
