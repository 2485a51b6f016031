# Benchmarks: timings live here, never in the tests.
add_executable(bench_reference bench_reference.c)
target_compile_options(bench_reference PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(bench_reference PRIVATE walkbench_engines)

add_executable(convergence_study convergence_study.c)
target_compile_options(convergence_study PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(convergence_study PRIVATE walkbench_engines)
