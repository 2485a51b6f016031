# Benchmarks: timings live here, never in the tests.
add_executable(bench_engines bench_engines.c)
target_compile_options(bench_engines PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(bench_engines PRIVATE walkbench_engines)

add_executable(convergence_study convergence_study.c)
target_compile_options(convergence_study PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(convergence_study PRIVATE walkbench_engines)
