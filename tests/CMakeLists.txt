# The test suite: cmocka test programs, run by ctest.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

add_library(walkbench_test_util STATIC test_util.c)
target_compile_options(walkbench_test_util PRIVATE ${WALKBENCH_WARNINGS})
target_compile_definitions(walkbench_test_util PUBLIC
  WB_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  WB_CLI_PATH="$<TARGET_FILE:walkbench>")
target_link_libraries(walkbench_test_util PUBLIC walkbench_engines PkgConfig::CMOCKA PkgConfig::CJSON)

function(walkbench_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${WALKBENCH_WARNINGS})
  target_link_libraries(${name} PRIVATE walkbench_test_util walkbench_studies PkgConfig::CJSON)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 1800
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

walkbench_test(test_law)
walkbench_test(test_adapter)
walkbench_test(test_equations)
walkbench_test(test_walking)
walkbench_test(test_scenario)
walkbench_test(test_cli)
add_dependencies(test_scenario walkbench)
add_dependencies(test_cli walkbench)

# The fuzz target (libFuzzer) for the scenario loader: built with clang and
# -DWALKBENCH_FUZZ=ON; run by hand (see docs/testing.md).  Its corpus seeds
# are the scenarios.
if(WALKBENCH_FUZZ)
  add_executable(fuzz_scenario fuzz/fuzz_scenario.c)
  target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_scenario PRIVATE walkbench_core)
endif()
walkbench_test(test_geometry)
# Tests of one engine family exist only where it is compiled in.
if(WALKBENCH_WITH_ODE)
  walkbench_test(test_ode)
  target_link_libraries(test_ode PRIVATE walkbench_engine_ode)
  # the harness's test runs ode-native and ode-forced
  walkbench_test(test_bench)
  add_dependencies(test_bench walkbench)
endif()
if(WALKBENCH_WITH_BULLET)
  walkbench_test(test_bullet)
  target_link_libraries(test_bullet PRIVATE walkbench_engine_bullet)
endif()
if(WALKBENCH_WITH_MUJOCO)
  walkbench_test(test_mujoco)
  target_link_libraries(test_mujoco PRIVATE walkbench_engine_mujoco)
endif()
walkbench_test(test_sweep)
add_dependencies(test_sweep walkbench)
walkbench_test(test_fixedpoint)
walkbench_test(test_garcia)
walkbench_test(test_paper)
add_dependencies(test_paper walkbench)
# The run loop's crossing logic, on a scripted fake engine (test-only).
walkbench_test(test_runloop)
target_sources(test_runloop PRIVATE fake_engine.c)
# Issue 9 bug 3: the forced engines' forces at t = 0 are the reference's.
walkbench_test(test_forces_t0)
walkbench_test(test_conformance)
walkbench_test(test_calibrate)
add_dependencies(test_calibrate walkbench)
walkbench_test(test_pool)
# The journaled pool as a build without MPI has it: the stub in place of
# support/jpool_mpi.c (whose archive member is then not linked).
target_sources(test_pool PRIVATE ${PROJECT_SOURCE_DIR}/support/jpool_nompi.c)
target_link_libraries(test_pool PRIVATE walkbench_support)
walkbench_test(test_resume)
add_dependencies(test_resume walkbench)
walkbench_test(test_anim)
target_link_libraries(test_anim PRIVATE walkbench_support)
add_dependencies(test_anim walkbench)
# The reports' HTML: rendered tables, one id namespace per inline SVG.
walkbench_test(test_doc)
target_link_libraries(test_doc PRIVATE walkbench_support PkgConfig::PLPLOT)
# Issue 11: install into a temporary prefix, run the installed command from
# an empty directory, build the example against the installed package.
add_executable(check_html check_html.c)
target_compile_options(check_html PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(check_html PRIVATE walkbench_test_util)
add_test(NAME test_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_COMMAND} $<TARGET_FILE:check_html>)
set_tests_properties(test_install PROPERTIES TIMEOUT 900
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The Simbody engines (WALKBENCH_WITH_SIMBODY).
if(WALKBENCH_WITH_SIMBODY)
  walkbench_test(test_simbody)
  target_link_libraries(test_simbody PRIVATE walkbench_engine_simbody)
endif()
# The DART engines (WALKBENCH_WITH_DART).
if(WALKBENCH_WITH_DART)
  walkbench_test(test_dart)
  target_link_libraries(test_dart PRIVATE walkbench_engine_dart)
endif()
