vsg_add_test(planner_quality_test SOURCES quality_test.cc LIBS vsgrasp::planner)
vsg_add_test(planner_stands_test SOURCES stands_test.cc LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The rest pose of an object that does not stand upright, and the planner planning it there.
vsg_add_test(planner_rest_pose_test SOURCES rest_pose_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The `vsgrasp quality` command body, compiled into its test (the cli target is an executable).
vsg_add_test(planner_quality_command_test
  SOURCES quality_command_test.cc ${PROJECT_SOURCE_DIR}/cli/quality_command.cc
  LIBS vsgrasp::planner nlohmann_json::nlohmann_json)
vsg_add_test(planner_geometry_test SOURCES geometry_test.cc LIBS vsgrasp::planner vsgrasp::datasets)
# The placement scan's dense neighbour count against a direct count (planner/plan_stages.h).
vsg_add_test(planner_workspace_depth_test SOURCES workspace_depth_test.cc LIBS vsgrasp::planner)
vsg_add_test(planner_collision_test SOURCES collision_test.cc LIBS vsgrasp::planner vsgrasp::datasets)
vsg_add_test(planner_ik_test SOURCES ik_test.cc LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
vsg_add_test(planner_plan_test SOURCES plan_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::executor vsgrasp::model)
vsg_add_test(planner_placement_centre_test SOURCES placement_centre_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
vsg_add_test(planner_plan_ycb_test SOURCES plan_ycb_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets LABELS slow)
# The `vsgrasp plan` command body, compiled into its test (the cli target is an executable);
# its --optimize-tolerance path calls analysis.
find_package(CLI11 REQUIRED)
vsg_add_test(planner_plan_command_test
  SOURCES plan_command_test.cc ${PROJECT_SOURCE_DIR}/cli/plan_command.cc
          ${PROJECT_SOURCE_DIR}/cli/terminal_progress.cc
          ${PROJECT_SOURCE_DIR}/cli/plan_request_file.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::executor vsgrasp::analysis
       nlohmann_json::nlohmann_json CLI11::CLI11)
if(TARGET planner_plan_command_test)
  target_compile_definitions(planner_plan_command_test PRIVATE VSG_VERSION="${PROJECT_VERSION}")
endif()
# `vsgrasp plan --request FILE`: the request file against the flags and the planner itself.
vsg_add_test(planner_plan_request_file_test
  SOURCES plan_request_file_test.cc ${PROJECT_SOURCE_DIR}/cli/plan_command.cc
          ${PROJECT_SOURCE_DIR}/cli/terminal_progress.cc
          ${PROJECT_SOURCE_DIR}/cli/plan_request_file.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::executor vsgrasp::analysis
       nlohmann_json::nlohmann_json CLI11::CLI11)
if(TARGET planner_plan_request_file_test)
  target_compile_definitions(planner_plan_request_file_test PRIVATE VSG_VERSION="${PROJECT_VERSION}")
endif()
vsg_add_test(planner_plan_form_test SOURCES plan_form_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::executor vsgrasp::model)
vsg_add_test(planner_approach_test SOURCES approach_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
vsg_add_test(planner_arm_path_test SOURCES arm_path_test.cc LIBS vsgrasp::planner vsgrasp::datasets)
# Every built-in object and hand from the side (14-43 s in Release): not under the sanitizers.
vsg_add_test(planner_plan_side_test SOURCES plan_side_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::executor vsgrasp::model LABELS slow)
vsg_add_test(planner_springs_test SOURCES springs_test.cc LIBS vsgrasp::planner vsgrasp::model)
vsg_add_test(planner_hold_test SOURCES hold_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The squeeze-and-lift program against hand-worked statics, and the DLR/HIT II's refusal of the
# YCB bleach bottle (skipped without VSG_YCB_DIR).
vsg_add_test(planner_lift_hold_test SOURCES lift_hold_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The contact forces a thumb-spring grasp gets in the lift against hand-worked statics.
vsg_add_test(planner_spring_load_test SOURCES spring_load_test.cc LIBS vsgrasp::planner)
vsg_add_test(planner_envelope_test SOURCES envelope_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets)
vsg_add_test(planner_contact_support_test SOURCES contact_support_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets)
vsg_add_test(planner_thin_parts_test SOURCES thin_parts_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The 2-finger pinch's margin in the friction cones through the lift: the analytic angles across
# a lying rod, and the Allegro's refusal of a lying 19 mm rod by that rule (issue 15).
vsg_add_test(planner_pinch_margin_test SOURCES pinch_margin_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The most a pinch across a vessel's thin wall holds (a straight wall worked out by hand, the
# moment bound of two contacts) and the planner's refusal of a flared thin bowl, both hands.
vsg_add_test(planner_wall_pinch_test SOURCES wall_pinch_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# Both hands x every built-in object x 2 / 3 requested fingers x top / side: the requested form
# or a stated status, and joint-continuous fingertip approaches (slow: 32 plans).
vsg_add_test(planner_plan_matrix_test SOURCES plan_matrix_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model LABELS slow)
# Everyday shapes the test writes as mesh files (a can, a lying box, a cup wider than the
# opening), both hands, with the physical checks of plan_checks.h.
vsg_add_test(planner_plan_everyday_test SOURCES plan_everyday_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The 12 YCB meshes x both hands: >= 11 of 12 planned per hand, every plan physically checked
# (tests/planner/plan_checks.h); about 30 s in Release.
vsg_add_test(planner_plan_ycb_matrix_test SOURCES plan_ycb_matrix_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model LABELS slow)
# The heavy narrow bottle (issue 15's YCB bleach cleanser): finger forms short of the count tried
# after the others, the joint hold with the moment, the thumb springs fitted per grasp.
vsg_add_test(planner_heavy_narrow_test SOURCES heavy_narrow_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model)
# The automatic form choice's deeper search: a ball planned as its requested form plans it
# (two plans of a 74 mm sphere, about 5 s Release; slow: 10-30 x that under the sanitizers).
vsg_add_test(planner_deeper_search_test SOURCES deeper_search_test.cc
  LIBS vsgrasp::planner vsgrasp::datasets vsgrasp::model LABELS slow)
