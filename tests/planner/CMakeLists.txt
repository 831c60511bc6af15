vsg_add_test(planner_quality_test SOURCES quality_test.cc LIBS vsgrasp::planner)
# The `vsgrasp quality` command body, compiled into its test (the cli target is an executable).
vsg_add_test(planner_quality_command_test
  SOURCES quality_command_test.cc ${PROJECT_SOURCE_DIR}/cli/quality_command.cc
  LIBS vsgrasp::planner nlohmann_json::nlohmann_json)
vsg_add_test(planner_geometry_test SOURCES geometry_test.cc LIBS vsgrasp::planner vsgrasp::datasets)
vsg_add_test(planner_collision_test SOURCES collision_test.cc LIBS vsgrasp::planner vsgrasp::datasets)
vsg_add_test(planner_ik_test SOURCES ik_test.cc LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
