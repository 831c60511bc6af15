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

vsg_add_module(datasets
  SOURCES catalogue.cc mesh_io.cc primitives.cc "${embed_cc}"
  HEADERS catalogue.h mesh_io.h primitives.h
  PUBLIC_DEPS vsgrasp::model
  PRIVATE_DEPS CGAL::CGAL)
