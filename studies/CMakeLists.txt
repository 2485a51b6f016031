# The paper's studies and beyond: sweeps, fixed points and their continuation, the paper.
add_library(walkbench_studies sweep.c fixedpoint.c continuation.c rigid.c
  paper.c paper_jobs.c paper_claims.c paper_plots.c paper_report.c
  calibrate.c calibrate_space.c calibrate_search.c calibrate_snippets.c calibrate_report.c population.c
  export.c stability.c)
target_include_directories(walkbench_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(walkbench_studies PUBLIC walkbench_engines
  PRIVATE walkbench_warnings walkbench_support PkgConfig::CJSON PkgConfig::PLPLOT PkgConfig::LAPACKE PkgConfig::NLOPT PkgConfig::GSL)
