find_package(SQLite3 REQUIRED)

vsg_add_test(analysis_sweep_test SOURCES sweep_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_metrics_test SOURCES metrics_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_results_store_test SOURCES results_store_test.cc
             LIBS vsgrasp::analysis SQLite::SQLite3)
vsg_add_test(analysis_pose_track_test SOURCES pose_track_test.cc
             LIBS vsgrasp::analysis SQLite::SQLite3)
vsg_add_test(analysis_runner_test SOURCES runner_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_isolate_test SOURCES isolate_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_refine_test SOURCES refine_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_coverage_test SOURCES coverage_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_enum_names_test SOURCES enum_names_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_scene_test SOURCES scene_test.cc
             LIBS vsgrasp::analysis vsgrasp::datasets nlohmann_json::nlohmann_json)
if(TARGET vsg_analysis AND TARGET vsg_sim)
  # 21 real simulated trials (~1 min of CPU): label slow, not run under ASan.
  vsg_add_test(analysis_sim_trial_test SOURCES sim_trial_test.cc
               LIBS vsgrasp::analysis vsgrasp::datasets vsgrasp::sim LABELS slow)
endif()
vsg_add_test(analysis_results_store_disturb_test SOURCES results_store_disturb_test.cc
             LIBS vsgrasp::analysis SQLite::SQLite3)
if(TARGET vsg_analysis AND TARGET vsg_sim)
  vsg_add_test(analysis_physics_params_test SOURCES physics_params_test.cc
               LIBS vsgrasp::analysis vsgrasp::sim SQLite::SQLite3 nlohmann_json::nlohmann_json)
endif()
if(TARGET vsg_analysis AND TARGET vsg_sim AND TARGET vsg_planner)
  # The geometric envelope in a sweep's scene against the planner's, cell by cell.
  vsg_add_test(analysis_envelope_test SOURCES envelope_test.cc
               LIBS vsgrasp::analysis vsgrasp::datasets vsgrasp::planner nlohmann_json::nlohmann_json)
  # The NLopt driver on analytic objectives, the filtered-noise bound against the executor's
  # detector, the design table on the built-in glue-stick plan (no simulation).
  vsg_add_test(analysis_tolerance_design_test SOURCES tolerance_design_test.cc
               LIBS vsgrasp::analysis vsgrasp::datasets vsgrasp::executor)
endif()
