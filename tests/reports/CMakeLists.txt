find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)

vsg_add_test(reports_data_test SOURCES report_data_test.cc
             LIBS vsgrasp::reports nlohmann_json::nlohmann_json ZLIB::ZLIB)
vsg_add_test(reports_html_test SOURCES html_report_test.cc LIBS vsgrasp::reports ZLIB::ZLIB)
vsg_add_test(reports_enum_names_test SOURCES enum_names_test.cc LIBS vsgrasp::reports)
vsg_add_test(reports_benchmark_test SOURCES benchmark_report_test.cc
             LIBS vsgrasp::reports nlohmann_json::nlohmann_json ZLIB::ZLIB)
if(TARGET reports_benchmark_test)
  target_compile_definitions(reports_benchmark_test PRIVATE
    VSG_PLAN_FIXTURE="${PROJECT_SOURCE_DIR}/tests/model/data/plan_three_finger_glue_stick.json")
endif()
if(VSG_SANITIZE)
  # g++ 12 reports false -Wmaybe-uninitialized inside libstdc++'s std::regex when compiling with
  # -fsanitize=address,undefined at -O1 (the same code is clean without sanitizers).
  target_compile_options(reports_html_test PRIVATE -Wno-maybe-uninitialized)
endif()
vsg_add_test(reports_browser_test SOURCES browser_test.cc LIBS vsgrasp::reports ZLIB::ZLIB
             LABELS browser)
# The `report` subcommand in process (its source compiled in), and the installed-style binary
# for the exit codes when it is built.
vsg_add_test(reports_command_test SOURCES report_command_test.cc
             "${PROJECT_SOURCE_DIR}/cli/report_command.cc"
             "${PROJECT_SOURCE_DIR}/cli/report_viewer.cc" "${PROJECT_SOURCE_DIR}/cli/view_command.cc"
             LIBS vsgrasp::reports vsgrasp::datasets CLI11::CLI11 ZLIB::ZLIB SQLite::SQLite3)
if(TARGET reports_command_test)
  target_compile_definitions(reports_command_test PRIVATE VSG_VERSION="${PROJECT_VERSION}")
  if(TARGET vsgrasp)
    target_compile_definitions(reports_command_test PRIVATE VSG_WANT_CLI_PATH=1)
  endif()
endif()
# The 3D viewer: the page's data and errors; the page rendered in headless Chromium (WebGL).
vsg_add_test(reports_viewer_test SOURCES viewer_test.cc
             LIBS vsgrasp::reports vsgrasp::datasets nlohmann_json::nlohmann_json ZLIB::ZLIB)
vsg_add_test(reports_viewer_browser_test SOURCES viewer_browser_test.cc
             LIBS vsgrasp::reports vsgrasp::datasets nlohmann_json::nlohmann_json ZLIB::ZLIB
             LABELS browser)
