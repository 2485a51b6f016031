# The command-line tool, walkbench: one grammar (options.c), the commands'
# shared helpers (cli_common.c), where the scenarios are (scenarios.c), a
# file per command and the dispatcher (dispatch.c), as one library that the
# program (main.c) and the Python package (python/) both run.
add_library(walkbench_cli STATIC dispatch.c options.c scenarios.c cli_common.c cmd_run.c cmd_bench.c cmd_sweep.c
  cmd_fixedpoint.c cmd_paper.c cmd_engines.c cmd_calibrate.c cmd_scenarios.c cmd_export.c cmd_stability.c)
target_include_directories(walkbench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(walkbench_cli PRIVATE walkbench_warnings PUBLIC walkbench_studies walkbench_bench walkbench_support
  walkbench_engines PkgConfig::CJSON)
add_executable(walkbench main.c)
set_target_properties(walkbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(walkbench PRIVATE walkbench_warnings walkbench_cli)
# Where the scenarios are (scenarios.c), relative to the executable: the
# installed data directory (bin/../share/walkbench), else, for the binary in
# its build tree, walkbench-scenarios beside it, a link this makes to the
# source tree's scenarios/ (so that the installed binary names nothing of
# the source tree).  The Python package names its own (cli_scenario_dir_use).
cmake_path(RELATIVE_PATH CMAKE_INSTALL_FULL_DATADIR BASE_DIRECTORY "${CMAKE_INSTALL_FULL_BINDIR}"
  OUTPUT_VARIABLE wb_bin_to_data)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_BINARY_DIR}/walkbench-scenarios SYMBOLIC)
target_compile_definitions(walkbench_cli PRIVATE WB_DATA_FROM_BIN="${wb_bin_to_data}/walkbench"
  WB_BUILD_SCENARIO_LINK="walkbench-scenarios")
