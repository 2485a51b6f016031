# Two rooms.  harness/: the benchmark harness behind `walkbench bench` (the
# runs on the journaled pool, the comparison, the report and its plots), a
# library of the product.  timing/: the timing programs and the
# convergence study, run by hand, built into build/bench/timing/: timings
# live here, never in the tests.
add_library(walkbench_bench harness/harness.c harness/bench_report.c harness/bench_plots.c
  harness/population.c harness/population_report.c harness/pick.c harness/bench_export.c)
target_include_directories(walkbench_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/harness)
target_link_libraries(walkbench_bench PUBLIC walkbench_engines walkbench_studies
  PRIVATE walkbench_warnings walkbench_support PkgConfig::CJSON PkgConfig::PLPLOT PkgConfig::GSL)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/timing)

add_executable(bench_engines timing/bench_engines.c)
target_link_libraries(bench_engines PRIVATE walkbench_warnings walkbench_engines)

add_executable(convergence_study timing/convergence_study.c)
target_link_libraries(convergence_study PRIVATE walkbench_warnings walkbench_engines)

add_executable(bench_sweep timing/bench_sweep.c)
target_link_libraries(bench_sweep PRIVATE walkbench_warnings walkbench_studies walkbench_engines)

add_executable(bench_calibrate timing/bench_calibrate.c)
target_link_libraries(bench_calibrate PRIVATE walkbench_warnings walkbench_studies walkbench_engines)

add_executable(bench_population timing/bench_population.c)
target_link_libraries(bench_population PRIVATE walkbench_warnings walkbench_bench walkbench_support PkgConfig::CJSON)

# the C baseline of bench_python.py (the binding's cost per wb.run call)
add_executable(bench_run_calls timing/bench_run_calls.c)
target_link_libraries(bench_run_calls PRIVATE walkbench_warnings walkbench_engines PkgConfig::CJSON)
