find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(FATAL_ERROR "cello's benchmarks need Google Benchmark: install the "
                      "Debian package 'libbenchmark-dev' (or configure with "
                      "-DCELLO_BUILD_BENCHMARKS=OFF)")
endif()
add_executable(bench_mechanics bench_mechanics.cc)
target_link_libraries(bench_mechanics PRIVATE cello_core benchmark::benchmark)
add_executable(bench_cell_step bench_cell_step.cc)
target_link_libraries(bench_cell_step PRIVATE cello_lib benchmark::benchmark)
add_executable(bench_field bench_field.cc)
target_link_libraries(bench_field PRIVATE cello_lib benchmark::benchmark)
target_compile_definitions(bench_field PRIVATE
  CELLO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_population_step bench_population_step.cc)
target_link_libraries(bench_population_step PRIVATE cello_lib benchmark::benchmark)
target_compile_definitions(bench_population_step PRIVATE
  CELLO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_sorting bench_sorting.cc)
target_link_libraries(bench_sorting PRIVATE cello_core benchmark::benchmark)
add_executable(bench_output bench_output.cc)
target_link_libraries(bench_output PRIVATE cello_lib benchmark::benchmark)
add_executable(bench_threads_under_load bench_threads_under_load.cc)
target_link_libraries(bench_threads_under_load PRIVATE cello_lib benchmark::benchmark)
target_compile_definitions(bench_threads_under_load PRIVATE
  CELLO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
