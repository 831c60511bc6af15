find_package(Simbody REQUIRED)

# Translation units that include Simbody headers. They are compiled as C++17 (Simbody 3.7's
# index types make operator== ambiguous under C++20's rewritten comparisons with g++ 12) and
# without NDEBUG (Debian's libsimbody3.7 is built without it and changes class layout under it).
# They live in an object library so the C++17 standard applies to them alone; the rest of the
# module, and everything that includes sim/*.h, is ordinary C++20.
add_library(vsg_sim_simbody OBJECT plant.cc plant_builder.cc plant_drives.cc contact_model.cc
                                   contact_trackers.cc plant_stepper.cc bristle_pool.cc)
set_target_properties(vsg_sim_simbody PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                 CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
# g++ 12 reports false -Warray-bounds inside Simbody's Mat/Vec templates (row views of a Mat33).
target_compile_options(vsg_sim_simbody PRIVATE -UNDEBUG -Wno-array-bounds)
target_include_directories(vsg_sim_simbody PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(vsg_sim_simbody SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(vsg_sim_simbody PRIVATE Eigen3::Eigen vsg_warnings)

set(vsg_sim_public_deps vsgrasp::model)
set(vsg_sim_sources arm_motion.cc mesh_proximity.cc mesh_refine.cc)
set(vsg_sim_headers arm_motion.h plant.h)
if(TARGET vsg_executor)
  list(APPEND vsg_sim_public_deps vsgrasp::executor)
  list(APPEND vsg_sim_sources sim_hand.cc trial.cc)
  list(APPEND vsg_sim_headers sim_hand.h trial.h)
endif()
vsg_add_module(sim
  SOURCES ${vsg_sim_sources} $<TARGET_OBJECTS:vsg_sim_simbody>
  HEADERS ${vsg_sim_headers}
  PUBLIC_DEPS ${vsg_sim_public_deps}
  PRIVATE_DEPS ${Simbody_LIBRARIES})
