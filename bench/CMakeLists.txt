# The benchmark harness (walkbench bench) and the timing programs: timings
# live here, never in the tests.
add_library(walkbench_bench harness.c report.c plot.c)
target_include_directories(walkbench_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(walkbench_bench PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(walkbench_bench PUBLIC walkbench_engines PRIVATE walkbench_support PkgConfig::CJSON PkgConfig::PLPLOT)

add_executable(bench_engines bench_engines.c)
target_compile_options(bench_engines PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(bench_engines PRIVATE walkbench_engines)

add_executable(convergence_study convergence_study.c)
target_compile_options(convergence_study PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(convergence_study PRIVATE walkbench_engines)

add_executable(bench_sweep bench_sweep.c)
target_compile_options(bench_sweep PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(bench_sweep PRIVATE walkbench_studies walkbench_engines)

add_executable(bench_calibrate bench_calibrate.c)
target_compile_options(bench_calibrate PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(bench_calibrate PRIVATE walkbench_studies walkbench_engines)
