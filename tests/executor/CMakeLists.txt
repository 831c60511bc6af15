set(executor_test_libs vsgrasp::executor vsgrasp::model vsgrasp::datasets)
vsg_add_test(executor_chain_dynamics_test SOURCES chain_dynamics_test.cc LIBS ${executor_test_libs})
vsg_add_test(executor_virtual_springs_test SOURCES virtual_springs_test.cc LIBS ${executor_test_libs})
vsg_add_test(executor_contact_detector_test SOURCES contact_detector_test.cc LIBS ${executor_test_libs})
vsg_add_test(executor_config_test SOURCES config_test.cc LIBS ${executor_test_libs})
vsg_add_test(executor_test SOURCES executor_test.cc LIBS ${executor_test_libs})
vsg_add_test(executor_enum_names_test SOURCES enum_names_test.cc LIBS ${executor_test_libs})
# Replaces the global operator new/delete with counting versions: its own binary.
vsg_add_test(executor_alloc_test SOURCES executor_alloc_test.cc LIBS ${executor_test_libs})
# The planner's threshold against the executor's filtered noise (links the planner, a test only).
vsg_add_test(executor_threshold_test SOURCES threshold_test.cc LIBS ${executor_test_libs} vsgrasp::planner)
