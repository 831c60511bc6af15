find_package(Qhull REQUIRED)
find_package(CGAL REQUIRED)
# CGAL is found in datasets/ first, so its module path is not set here: include by path.
include(${CGAL_DIR}/CGAL_Eigen3_support.cmake)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)

vsg_add_module(planner
  SOURCES quality.cc quality_hull.cc quality_qhull.cc geometry.cc collision.cc ik.cc springs.cc
          approach.cc arm_path.cc hold.cc contact_support.cc envelope.cc plan.cc plan_candidates.cc plan_feasibility.cc plan_form.cc plan_rationale.cc
          plan_workspace.cc plan_search.cc plan_ranking.cc plan_design.cc plan_request.cc
          thin_parts.cc wall_pinch.cc grip_fit.cc fingertip_touch.cc placement_centre.cc
          stands.cc lift_hold.cc pinch_margin.cc rest_pose.cc spring_load.cc
  HEADERS quality.h geometry.h collision.h ik.h springs.h approach.h arm_path.h hold.h
          contact_support.h envelope.h plan.h thin_parts.h wall_pinch.h grip_fit.h
          fingertip_touch.h placement_centre.h stands.h lift_hold.h pinch_margin.h rest_pose.h
          spring_load.h
  PUBLIC_DEPS vsgrasp::model
  PRIVATE_DEPS Qhull::qhull_r CGAL::CGAL CGAL::Eigen3_support fcl ${OMPL_LIBRARIES})
# OMPL 1.5's headers are not -Wpedantic clean: include them as system headers.
target_include_directories(vsg_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# The expanding polytope is the grasp planner's hot loop (DESIGN.md budget: >= 20,000 ε/s); its
# small fixed-size loops gain ~10 % from -O3 over the project's -O2.
set_source_files_properties(quality_hull.cc PROPERTIES
  COMPILE_OPTIONS "$<$<OR:$<CONFIG:Release>,$<CONFIG:RelWithDebInfo>>:-O3>")
