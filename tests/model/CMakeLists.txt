vsg_add_test(model_hand_test SOURCES hand_test.cc LIBS vsgrasp::model vsgrasp::datasets)
vsg_add_test(model_hand_traits_test SOURCES hand_traits_test.cc LIBS vsgrasp::model)
vsg_add_test(model_kinematics_test SOURCES kinematics_test.cc LIBS vsgrasp::model vsgrasp::datasets)
vsg_add_test(model_mesh_test SOURCES mesh_test.cc LIBS vsgrasp::model vsgrasp::datasets)
vsg_add_test(model_grasp_plan_test SOURCES grasp_plan_test.cc LIBS vsgrasp::model nlohmann_json::nlohmann_json)
vsg_add_test(model_sha256_test SOURCES sha256_test.cc LIBS vsgrasp::model)
vsg_add_test(model_dlr_reach_test SOURCES dlr_reach_test.cc
  LIBS vsgrasp::model vsgrasp::datasets vsgrasp::planner)
vsg_add_test(model_grasp_plan_transit_test SOURCES grasp_plan_transit_test.cc LIBS vsgrasp::model)
vsg_add_test(model_polygon2d_test SOURCES polygon2d_test.cc LIBS vsgrasp::model)
vsg_add_test(model_enum_names_test SOURCES enum_names_test.cc
  LIBS vsgrasp::model vsgrasp::planner vsgrasp::sim vsgrasp::datasets)
vsg_add_test(model_format_test SOURCES format_test.cc LIBS vsgrasp::model)
vsg_add_test(model_validate_test SOURCES validate_test.cc LIBS vsgrasp::model)
