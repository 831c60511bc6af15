find_package(ZLIB REQUIRED)
vsg_add_test(cli_test SOURCES cli_test.cc LIBS nlohmann_json::nlohmann_json Eigen3::Eigen)
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_test vsgrasp)
endif()
vsg_add_test(cli_simulate_test SOURCES simulate_cli_test.cc
  LIBS nlohmann_json::nlohmann_json vsgrasp::datasets)
if(TARGET cli_simulate_test)
  target_compile_definitions(cli_simulate_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_simulate_test vsgrasp)
endif()
# The progress printers of the command line.
vsg_add_test(cli_terminal_progress_test SOURCES terminal_progress_test.cc
  "${PROJECT_SOURCE_DIR}/cli/terminal_progress.cc" LIBS vsgrasp::analysis)
# Hardware in the loop: executor → Allegro driver → in-process bus → Simbody-backed emulator.
vsg_add_test(cli_hil_test SOURCES hil_test.cc "${PROJECT_SOURCE_DIR}/cli/sim_emulator.cc"
  "${PROJECT_SOURCE_DIR}/cli/execute_command.cc"
  LIBS vsgrasp::hardware vsgrasp::sim vsgrasp::executor vsgrasp::planner vsgrasp::datasets
)
if(TARGET cli_hil_test)
  target_compile_definitions(cli_hil_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_hil_test vsgrasp)
endif()
# `vsgrasp coverage` end to end, one source in three executables (VSG_COVERAGE_PART): bad input
# and SIGKILL + --resume; the 2-rank MPI sweep against threads (label mpi); the area direction on
# the 3-finger plan (label slow).
foreach(part 1 2 3)
  if(part EQUAL 1)
    set(name cli_coverage_test)
    set(labels "")
  elseif(part EQUAL 2)
    set(name cli_coverage_mpi_test)
    set(labels mpi)
  else()
    set(name cli_coverage_slow_test)
    set(labels slow)
  endif()
  vsg_add_test(${name} SOURCES coverage_cli_test.cc
               LIBS vsgrasp::analysis nlohmann_json::nlohmann_json LABELS ${labels})
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE VSG_WANT_CLI_PATH=1
                                               VSG_COVERAGE_PART=${part})
    add_dependencies(${name} vsgrasp)
  endif()
endforeach()
vsg_add_test(cli_demo_test SOURCES demo_cli_test.cc LIBS nlohmann_json::nlohmann_json LABELS slow)
target_compile_definitions(cli_demo_test PRIVATE VSG_WANT_CLI_PATH=1)
add_dependencies(cli_demo_test vsgrasp)
# Plan a mesh file, simulate the plan from another folder, expect it lifted: shapes the test
# writes (fast: a can, a box and four lying shapes), every YCB mesh with both hands (slow), more
# cans and boxes, a heavy bottle and 16 household shapes with both hands (slow).
foreach(part 1 2 3)
  if(part EQUAL 1)
    set(name cli_mesh_pipeline_test)
    set(labels "")
  elseif(part EQUAL 3)
    set(name cli_household_pipeline_test)
    set(labels slow)
  else()
    set(name cli_ycb_pipeline_test)
    set(labels slow)
  endif()
  vsg_add_test(${name} SOURCES mesh_pipeline_cli_test.cc
               LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS ${labels})
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE VSG_WANT_CLI_PATH=1 VSG_MESH_PIPELINE_PART=${part})
    add_dependencies(${name} vsgrasp)
  endif()
endforeach()
vsg_add_test(cli_plan_travel_test SOURCES plan_travel_cli_test.cc LIBS nlohmann_json::nlohmann_json)
if(TARGET cli_plan_travel_test)
  target_compile_definitions(cli_plan_travel_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_plan_travel_test vsgrasp)
endif()
# The benchmark over user meshes: bad files only (fast); with a good mesh's real trials (slow).
foreach(speed fast slow)
  if(speed STREQUAL "fast")
    set(name cli_benchmark_test)
    set(labels "")
  else()
    set(name cli_benchmark_slow_test)
    set(labels slow)
  endif()
  vsg_add_test(${name} SOURCES benchmark_cli_test.cc
               LIBS vsgrasp::analysis nlohmann_json::nlohmann_json LABELS ${labels})
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE VSG_WANT_CLI_PATH=1)
    if(speed STREQUAL "slow")
      target_compile_definitions(${name} PRIVATE VSG_BENCHMARK_SLOW=1)
    endif()
    add_dependencies(${name} vsgrasp)
  endif()
endforeach()
# The parent side of the benchmark's per-object isolation, with the command's source compiled in.
find_package(CLI11 REQUIRED)
vsg_add_test(cli_benchmark_crash_test SOURCES benchmark_crash_test.cc
             "${PROJECT_SOURCE_DIR}/cli/benchmark_command.cc" "${PROJECT_SOURCE_DIR}/cli/physics_flags.cc"
             "${PROJECT_SOURCE_DIR}/cli/terminal_progress.cc"
             LIBS vsgrasp::analysis vsgrasp::planner vsgrasp::datasets vsgrasp::reports
                  vsgrasp::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET cli_benchmark_crash_test)
  target_compile_definitions(cli_benchmark_crash_test PRIVATE VSG_VERSION="${PROJECT_VERSION}")
endif()
# `benchmark --disturb` on the glue stick with 2 poses (4 trials and their disturbance tests).
vsg_add_test(cli_benchmark_disturb_test SOURCES benchmark_disturb_cli_test.cc
             LIBS vsgrasp::analysis nlohmann_json::nlohmann_json LABELS slow)
if(TARGET cli_benchmark_disturb_test)
  target_compile_definitions(cli_benchmark_disturb_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_benchmark_disturb_test vsgrasp)
endif()
# `vsgrasp plan --optimize-tolerance`: flag validation and a three-evaluation search on one cell
# whose best plan the coverage command reproduces (fast); the same on a refined ±20 mm grid
# (label slow).
foreach(part 1 2)
  if(part EQUAL 1)
    set(name cli_optimize_test)
    set(labels "")
  else()
    set(name cli_optimize_slow_test)
    set(labels slow)
  endif()
  vsg_add_test(${name} SOURCES optimize_cli_test.cc LIBS nlohmann_json::nlohmann_json
               LABELS ${labels})
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE VSG_WANT_CLI_PATH=1 VSG_OPTIMIZE_PART=${part})
    add_dependencies(${name} vsgrasp)
  endif()
endforeach()
# tools/reproduction-study.sh (the sensitivity driver) end to end on a one-cell grid.
vsg_add_test(cli_reproduction_study_test SOURCES reproduction_study_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS slow)
if(TARGET cli_reproduction_study_test)
  target_compile_definitions(cli_reproduction_study_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_reproduction_study_test vsgrasp)
endif()
# `vsgrasp view` and `simulate --view`: the pages, bad input, the track against the trial.
vsg_add_test(cli_view_test SOURCES view_cli_test.cc LIBS nlohmann_json::nlohmann_json Eigen3::Eigen)
if(TARGET cli_view_test)
  target_compile_definitions(cli_view_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_view_test vsgrasp)
endif()
vsg_add_test(cli_report_view_browser_test SOURCES report_view_browser_test.cc
  LIBS vsgrasp::reports vsgrasp::analysis nlohmann_json::nlohmann_json ZLIB::ZLIB LABELS browser)
if(TARGET cli_report_view_browser_test)
  target_compile_definitions(cli_report_view_browser_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_report_view_browser_test vsgrasp)
endif()
vsg_add_test(cli_view_browser_test SOURCES view_browser_test.cc
  LIBS vsgrasp::reports nlohmann_json::nlohmann_json ZLIB::ZLIB LABELS browser)
if(TARGET cli_view_browser_test)
  target_compile_definitions(cli_view_browser_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_view_browser_test vsgrasp)
endif()
# A third hand (tests/hands/vsg-gripper3.*) plans, simulates and maps through the CLI.
vsg_add_test(cli_third_hand_test SOURCES third_hand_cli_test.cc LIBS nlohmann_json::nlohmann_json)
if(TARGET cli_third_hand_test)
  target_compile_definitions(cli_third_hand_test PRIVATE VSG_WANT_CLI_PATH=1)
  add_dependencies(cli_third_hand_test vsgrasp)
endif()
