find_package(CGAL REQUIRED)

# Text files compiled into the library, so an installed `vsgrasp` needs no data files:
# vsg_embed_texts(OUT_VAR FUNCTION DIR EXT NAMES...) generates a C++ file whose
# vsg::datasets::internal::FUNCTION() returns (name, text of DIR/<name>EXT) pairs.
function(vsg_embed_texts out_var function dir ext)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${function}.cc")
  set(inputs)
  foreach(name ${ARGN})
    list(APPEND inputs "${dir}/${name}${ext}")
  endforeach()
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DFUNCTION=${function} "-DNAMES=${ARGN}" -DDIR=${dir}
            -DEXT=${ext} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_texts.cmake
    DEPENDS ${inputs} ${CMAKE_CURRENT_SOURCE_DIR}/embed_texts.cmake
    COMMENT "Embedding ${function}" VERBATIM)
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# The built-in hands: datasets/hands/<name>.urdf.
set(VSG_HAND_URDFS dlr-hit-ii allegro-v4)
vsg_embed_texts(embed_cc BuiltinHandUrdfs "${CMAKE_CURRENT_SOURCE_DIR}/hands" .urdf ${VSG_HAND_URDFS})
# Their traits (thumb, torque sensing, bus protocol): datasets/hands/<name>.traits.json.
vsg_embed_texts(traits_cc BuiltinHandTraitsJsons "${CMAKE_CURRENT_SOURCE_DIR}/hands" .traits.json
                ${VSG_HAND_URDFS})
# The built-in grasp plans, the planner's output for the requests in plan_requests/ (written by
# the target vsgrasp_update_builtin_plans, tools/CMakeLists.txt): each
# datasets/plans/<hand>/<object>/<set-up>.json becomes "builtin:<hand>/<object>/<set-up>".
set(VSG_BUILTIN_PLANS allegro-v4/glue-stick/2-finger-top dlr-hit-ii/glue-stick/2-finger-top
    dlr-hit-ii/glue-stick/3-finger-top dlr-hit-ii/spray-bottle/5-finger-top)
vsg_embed_texts(plans_cc BuiltinPlanJsons "${CMAKE_CURRENT_SOURCE_DIR}/plans" .json ${VSG_BUILTIN_PLANS})

vsg_add_module(datasets
  SOURCES catalogue.cc mesh_clean.cc mesh_io.cc primitives.cc "${embed_cc}" "${traits_cc}" plans.cc "${plans_cc}"
  HEADERS catalogue.h mesh_clean.h mesh_io.h primitives.h plans.h
  PUBLIC_DEPS vsgrasp::model
  PRIVATE_DEPS CGAL::CGAL)
