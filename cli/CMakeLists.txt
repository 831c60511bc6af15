find_package(CLI11 REQUIRED)
add_executable(vsgrasp main.cc inspect.cc can_replay.cc quality_command.cc simulate_command.cc
  execute_command.cc emulate_command.cc sim_emulator.cc coverage_command.cc benchmark_command.cc
  report_command.cc plan_command.cc plan_request_file.cc physics_flags.cc view_command.cc trial_view.cc
  report_viewer.cc terminal_progress.cc)
target_link_libraries(vsgrasp PRIVATE vsgrasp::executor vsgrasp::model vsgrasp::datasets vsgrasp::hardware vsgrasp::planner vsgrasp::sim vsgrasp::analysis vsgrasp::analysis_mpi vsgrasp::reports CLI11::CLI11
                      nlohmann_json::nlohmann_json vsg_warnings)
target_compile_definitions(vsgrasp PRIVATE VSG_VERSION="${PROJECT_VERSION}")
set_target_properties(vsgrasp PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS vsgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
