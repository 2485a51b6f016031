# The paper's studies and beyond: sweeps, fixed points and their continuation, the paper.
add_library(walkbench_studies sweep.c fixedpoint.c continuation.c paper.c rigid.c)
target_include_directories(walkbench_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(walkbench_studies PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(walkbench_studies PUBLIC walkbench_bench walkbench_engines
  PRIVATE PkgConfig::CJSON PkgConfig::PLPLOT PkgConfig::LAPACKE PUBLIC MPI::MPI_C)
