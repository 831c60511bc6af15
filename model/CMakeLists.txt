find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

vsg_add_module(model
  SOURCES closest_point.cc hand.cc hand_traits.cc kinematics.cc chain_dynamics.cc mesh.cc object.cc
          grasp_plan.cc
          polygon2d.cc
          sha256.cc format.cc validate.cc
  HEADERS types.h closest_point.h hand.h hand_traits.h kinematics.h chain_dynamics.h mesh.h object.h
          grasp_plan.h
          polygon2d.h pose_track.h sha256.h mesh_topology.h enum_names.h disjoint_sets.h format.h validate.h
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS ${urdfdom_LIBRARIES} PkgConfig::TINYXML nlohmann_json::nlohmann_json)
target_include_directories(vsg_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
