find_package(benchmark REQUIRED)
# vsgrasp_bench: one executable, one source file per module's benchmarks.
add_executable(vsgrasp_bench
  executor_bench.cc quality_bench.cc sim_bench.cc planner_bench.cc hardware_bench.cc
  coverage_bench.cc ycb_bench.cc)
target_link_libraries(vsgrasp_bench PRIVATE benchmark::benchmark_main vsg_warnings
  vsgrasp::model vsgrasp::datasets vsgrasp::executor vsgrasp::planner vsgrasp::sim
  vsgrasp::hardware)
