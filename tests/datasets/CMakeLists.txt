vsg_add_test(datasets_mesh_io_test SOURCES mesh_io_test.cc LIBS vsgrasp::datasets vsgrasp::model)
vsg_add_test(datasets_catalogue_test SOURCES catalogue_test.cc LIBS vsgrasp::datasets vsgrasp::model)
vsg_add_test(datasets_plans_test SOURCES plans_test.cc LIBS vsgrasp::datasets vsgrasp::planner vsgrasp::model)
vsg_add_test(datasets_mesh_clean_test SOURCES mesh_clean_test.cc LIBS vsgrasp::datasets vsgrasp::model)
