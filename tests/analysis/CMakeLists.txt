find_package(SQLite3 REQUIRED)

vsg_add_test(analysis_sweep_test SOURCES sweep_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_metrics_test SOURCES metrics_test.cc LIBS vsgrasp::analysis)
vsg_add_test(analysis_results_store_test SOURCES results_store_test.cc
             LIBS vsgrasp::analysis SQLite::SQLite3)
vsg_add_test(analysis_runner_test SOURCES runner_test.cc LIBS vsgrasp::analysis)
