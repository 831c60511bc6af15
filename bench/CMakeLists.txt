find_package(benchmark REQUIRED)
# vsgrasp_bench: one executable, one source file per module's benchmarks.
set(bench_sources)
foreach(src executor_bench.cc quality_bench.cc sim_bench.cc planner_bench.cc hardware_bench.cc)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${src}")  # TEMPORARY while modules land
    list(APPEND bench_sources ${src})
  endif()
endforeach()
if(bench_sources)
  add_executable(vsgrasp_bench ${bench_sources})
  target_link_libraries(vsgrasp_bench PRIVATE benchmark::benchmark_main vsg_warnings
    vsgrasp::model vsgrasp::datasets
    $<$<TARGET_EXISTS:vsg_executor>:vsgrasp::executor>
    $<$<TARGET_EXISTS:vsg_planner>:vsgrasp::planner>
    $<$<TARGET_EXISTS:vsg_sim>:vsgrasp::sim>
    $<$<TARGET_EXISTS:vsg_hardware>:vsgrasp::hardware>)
endif()
