find_package(CGAL REQUIRED)

# The built-in hand URDFs are compiled into the library, so an installed `vsgrasp` needs no data
# files. Each datasets/hands/<name>.urdf becomes a string constant.
set(VSG_HAND_URDFS dlr-hit-ii allegro-v4)
set(embed_cc "${CMAKE_CURRENT_BINARY_DIR}/builtin_hand_urdfs.cc")
set(embed_inputs)
foreach(hand ${VSG_HAND_URDFS})
  list(APPEND embed_inputs "${CMAKE_CURRENT_SOURCE_DIR}/hands/${hand}.urdf")
endforeach()
add_custom_command(OUTPUT "${embed_cc}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${embed_cc} "-DHANDS=${VSG_HAND_URDFS}"
          -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/hands -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_urdfs.cmake
  DEPENDS ${embed_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/embed_urdfs.cmake
  COMMENT "Embedding built-in hand URDFs" VERBATIM)

# The built-in example grasp plans (written by tools/make_example_plans.cc), likewise: each
# datasets/plans/<hand>/<object>/<set-up>.json becomes "builtin:<hand>/<object>/<set-up>".
set(VSG_BUILTIN_PLANS dlr-hit-ii/glue-stick/2-finger-top dlr-hit-ii/glue-stick/3-finger-top)
set(plans_cc "${CMAKE_CURRENT_BINARY_DIR}/builtin_plans.cc")
set(plan_inputs)
foreach(plan ${VSG_BUILTIN_PLANS})
  list(APPEND plan_inputs "${CMAKE_CURRENT_SOURCE_DIR}/plans/${plan}.json")
endforeach()
add_custom_command(OUTPUT "${plans_cc}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${plans_cc} "-DPLANS=${VSG_BUILTIN_PLANS}"
          -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/plans -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_plans.cmake
  DEPENDS ${plan_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/embed_plans.cmake
  COMMENT "Embedding built-in grasp plans" VERBATIM)

vsg_add_module(datasets
  SOURCES catalogue.cc mesh_io.cc primitives.cc "${embed_cc}" plans.cc "${plans_cc}"
  HEADERS catalogue.h mesh_io.h primitives.h plans.h
  PUBLIC_DEPS vsgrasp::model
  PRIVATE_DEPS CGAL::CGAL)
