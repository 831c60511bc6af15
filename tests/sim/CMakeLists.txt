vsg_add_test(sim_plant_test SOURCES plant_test.cc LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
# The same, short, for the sanitizer build (which skips the slow tests).
vsg_add_test(sim_plant_stepper_quick_test SOURCES plant_stepper_quick_test.cc
  LIBS vsgrasp::sim vsgrasp::datasets)
vsg_add_test(sim_arm_motion_test SOURCES arm_motion_test.cc LIBS vsgrasp::sim)
vsg_add_test(sim_mesh_refine_test SOURCES mesh_refine_test.cc LIBS vsgrasp::sim)
vsg_add_test(sim_mesh_proximity_test SOURCES mesh_proximity_test.cc
  LIBS vsgrasp::sim vsgrasp::datasets)
# Tests whose units include the internal Simbody headers (sim/contact_model.h,
# sim/bristle_pool.h) are compiled like sim's Simbody units (an object library in C++17, without
# NDEBUG; see sim/CMakeLists.txt), away from the modules' C++20 usage requirements.
find_package(Simbody REQUIRED)
function(vsg_add_simbody_unit_test name source)
  add_library(${name}_obj OBJECT ${source})
  set_target_properties(${name}_obj PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                               CXX_EXTENSIONS OFF)
  target_compile_options(${name}_obj PRIVATE -UNDEBUG -Wno-array-bounds)
  target_include_directories(${name}_obj PRIVATE ${PROJECT_SOURCE_DIR})
  target_include_directories(${name}_obj SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
  target_link_libraries(${name}_obj PRIVATE GTest::gtest Eigen3::Eigen vsg_warnings)
  vsg_add_test(${name} SOURCES $<TARGET_OBJECTS:${name}_obj> LIBS vsgrasp::sim ${Simbody_LIBRARIES})
endfunction()
# The contact element's patch torsion against contact mechanics.
vsg_add_simbody_unit_test(sim_patch_torsion_test patch_torsion_test.cc)
# The lazy bristle pool's slot rules.
vsg_add_simbody_unit_test(sim_bristle_pool_test bristle_pool_test.cc)
vsg_add_test(sim_mesh_contact_test SOURCES mesh_contact_test.cc
  LIBS vsgrasp::sim vsgrasp::datasets)
if(TARGET vsg_executor)
  vsg_add_test(sim_hand_test SOURCES sim_hand_test.cc LIBS vsgrasp::sim)
  # The pose track of one trial against its CSV log and its result (one trial, ~1 s in Release).
  vsg_add_test(sim_trial_track_test SOURCES trial_track_test.cc LIBS vsgrasp::sim vsgrasp::datasets)
  vsg_add_test(sim_trial_test SOURCES trial_test.cc LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  vsg_add_test(sim_spring_test SOURCES spring_test.cc LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  # The planner's side grasp simulated (2 trials, ~3 s in Release).
  vsg_add_test(sim_side_trial_test SOURCES side_trial_test.cc
    LIBS vsgrasp::sim vsgrasp::planner vsgrasp::datasets LABELS slow)
  # Objects that do not stand upright at the planner's rest pose: alone on the table, and the
  # lying capsule's plan lifted (about 10 s in Release).
  vsg_add_test(sim_rest_pose_sim_test SOURCES rest_pose_sim_test.cc
    LIBS vsgrasp::sim vsgrasp::planner vsgrasp::datasets LABELS slow)
  # A YCB mesh planned and lifted at zero error (skipped without VSG_YCB_DIR): the Allegro's
  # cracker box of issue 15 (about 5 s in Release).
  vsg_add_test(sim_ycb_plan_lift_test SOURCES ycb_plan_lift_test.cc
    LIBS vsgrasp::sim vsgrasp::planner vsgrasp::datasets LABELS slow)
  # Both controllers in one shared simulation, the plant fork, the early no-grasp settle.
  vsg_add_test(sim_trial_pair_test SOURCES trial_pair_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  # A grasp on a mesh object against the same on its analytic primitive.
  vsg_add_test(sim_mesh_trial_test SOURCES mesh_trial_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  vsg_add_test(sim_five_finger_trial_test SOURCES five_finger_trial_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  # Planner plans of a ball and a can (frozen with their meshes) lifted by both controllers.
  vsg_add_test(sim_household_hold_test SOURCES household_hold_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  # Every built-in plan's closing with the object far away, 50 seeds: no false contact.
  vsg_add_test(sim_false_contact_test SOURCES false_contact_test.cc
    LIBS vsgrasp::sim vsgrasp::planner vsgrasp::datasets LABELS slow)
  # The squeeze hold on the measured trial that called for it (one trial, 0.4 s).
  vsg_add_test(sim_squeeze_hold_trial_test SOURCES squeeze_hold_trial_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets)
endif()
if(TARGET vsg_executor)
  # The plant's own integrator against Simbody's forward dynamics and RungeKutta3Integrator.
  vsg_add_test(sim_plant_stepper_test SOURCES plant_stepper_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
  vsg_add_test(sim_speed_guard_test SOURCES speed_guard_test.cc LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
endif()
if(TARGET vsg_executor)
  # The disturbance protocol's forces and config rules (fast) and the test simulated (slow).
  vsg_add_test(sim_disturb_forces_test SOURCES disturb_forces_test.cc LIBS vsgrasp::sim)
  vsg_add_test(sim_disturb_trial_test SOURCES disturb_trial_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets LABELS slow)
endif()
if(TARGET vsg_executor)
  # A trial starting with the object inside the preshaped hand (start_overlap) and the stall
  # guard (sim_stalled); the YCB mug case of issue 15 runs when VSG_YCB_DIR is set.
  vsg_add_test(sim_start_overlap_test SOURCES start_overlap_test.cc
    LIBS vsgrasp::sim vsgrasp::datasets)
endif()
# The joint-limit stops hold a joint within the executor's fault margin of its limit.
vsg_add_test(sim_joint_stop_test SOURCES joint_stop_test.cc LIBS vsgrasp::sim vsgrasp::datasets
  vsgrasp::executor)
# The friction of each contact pair measured from motion (both contact engines).
vsg_add_test(sim_plant_friction_pair_test SOURCES friction_pair_test.cc LIBS vsgrasp::sim)
