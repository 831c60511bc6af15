find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
# TBB 2021 (libtbb-dev, TBB::tbb): the thread pool of the sweeps (runner.cc), PRIVATE to analysis.
find_package(TBB REQUIRED)
# NLopt 2.7 (Debian's libnlopt-dev: the C API nlopt.h, CMake config NLoptConfig.cmake with the
# imported target NLopt::nlopt; pkg-config nlopt): the derivative-free optimizer of the
# tolerance design search (tolerance_design.cc), PRIVATE to analysis.
find_package(NLopt 2.7 REQUIRED CONFIG)

set(vsg_analysis_sources sweep.cc results_store.cc metrics.cc runner.cc refine.cc coverage.cc
                         scene.cc isolate.cc pose_track.cc)
set(vsg_analysis_headers sweep.h results_store.h metrics.h runner.h refine.h coverage.h scene.h
                         isolate.h pose_track.h)
# sweep.h's TrialSpec holds a sim::TrialSpec and names the controller by executor::Strategy, so
# every part of analysis uses sim and executor.
set(vsg_analysis_public_deps vsgrasp::model vsgrasp::sim vsgrasp::executor)
if(TARGET vsg_sim AND TARGET vsg_executor)
  list(APPEND vsg_analysis_sources sim_trial.cc physics_params.cc)
  list(APPEND vsg_analysis_headers sim_trial.h physics_params.h)
  if(TARGET vsg_planner)
    list(APPEND vsg_analysis_sources tolerance_design.cc envelope.cc)
    list(APPEND vsg_analysis_headers tolerance_design.h envelope.h)
    list(APPEND vsg_analysis_public_deps vsgrasp::planner)
  endif()
endif()

vsg_add_module(analysis
  SOURCES ${vsg_analysis_sources}
  HEADERS ${vsg_analysis_headers}
  PUBLIC_DEPS ${vsg_analysis_public_deps}
  PRIVATE_DEPS SQLite::SQLite3 Threads::Threads TBB::tbb NLopt::nlopt nlohmann_json::nlohmann_json)
target_compile_definitions(vsg_analysis PRIVATE VSG_VERSION="${PROJECT_VERSION}")

# MPI lives in its own small library so that only the programs that distribute sweeps link it.
# Without MPI it still builds: MakeCluster() then gives a local cluster and refuses mpirun.
# Only the C API is used (through the CXX component: the project enables no C compiler).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
vsg_add_module(analysis_mpi
  SOURCES mpi_cluster.cc
  HEADERS mpi_cluster.h
  PUBLIC_DEPS vsgrasp::analysis)
if(MPI_CXX_FOUND)
  target_link_libraries(vsg_analysis_mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vsg_analysis_mpi PRIVATE VSG_ANALYSIS_WITH_MPI=1)
endif()
