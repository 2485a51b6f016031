# The test suite: cmocka test programs, run by ctest.
#
# Each test is registered only where what it needs is built (NEEDS: the
# options it needs on, e.g. WALKBENCH_TOOLS for what runs the walkbench
# command or the studies, WALKBENCH_WITH_ODE for what runs an ODE mode), so
# that a build with any family or the tools switched off runs a suite that
# passes; configuring lists the tests left out and why.  Labels say what a
# test exercises, for `ctest -L LABEL` (or -LE):
#   unit    the core, the scenario loader, the CLI's grammar, the support layer
#   engine  an engine family, or the conformance suite over every engine built
#   study   the harness and the studies (bench, sweep, fixed points, paper,
#           calibrate, resume) and the installed command
#   build   the build itself (the library alone, with nothing of the tools)
#   slow    more than a minute on 2 cores (the paper's studies, the whole
#           conformance suite, Simbody's variable-step runs)

add_library(walkbench_test_util STATIC test_util.c)
target_compile_definitions(walkbench_test_util PUBLIC WB_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
if(WALKBENCH_TOOLS)
  target_compile_definitions(walkbench_test_util PUBLIC WB_CLI_PATH="$<TARGET_FILE:walkbench>")
endif()
target_link_libraries(walkbench_test_util PUBLIC walkbench_engines PkgConfig::CMOCKA PkgConfig::CJSON
  PRIVATE walkbench_warnings)

set(wb_tests_left_out "")

# walkbench_test(<name> [NEEDS <options...>] [LIBS <libraries...>] [SOURCES <files...>]
#                [LABELS <labels...>] [CLI])
# builds tests/<name>.c into a test of that name; CLI: it runs the walkbench
# command, which is then built first.
function(walkbench_test name)
  cmake_parse_arguments(T "CLI" "" "NEEDS;LIBS;SOURCES;LABELS" ${ARGN})
  foreach(need IN LISTS T_NEEDS)
    if(NOT ${need})
      set(wb_tests_left_out "${wb_tests_left_out} ${name}(${need}=OFF)" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  add_executable(${name} ${name}.c ${T_SOURCES})
  target_link_libraries(${name} PRIVATE walkbench_warnings walkbench_test_util ${T_LIBS})
  if(T_CLI)
    add_dependencies(${name} walkbench)
  endif()
  # what this build has, for a test to register a case only where it can
  # run (never a skip that reads as a pass)
  target_compile_definitions(${name} PRIVATE WB_TEST_WITH_MPI=$<BOOL:${WALKBENCH_WITH_MPI}>
    WB_TEST_WITH_ODE=$<BOOL:${WALKBENCH_WITH_ODE}> WB_TEST_WITH_SIMBODY=$<BOOL:${WALKBENCH_WITH_SIMBODY}>
    WB_TEST_WITH_BULLET=$<BOOL:${WALKBENCH_WITH_BULLET}>)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 1800 LABELS "${T_LABELS}"
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

# ---- the core, and the layers below the tools -------------------------------------
walkbench_test(test_law LABELS unit)
walkbench_test(test_adapter LABELS unit)
walkbench_test(test_equations LABELS unit)
walkbench_test(test_walking LABELS unit)
walkbench_test(test_geometry LABELS unit)
# The run loop's crossing logic, on a scripted fake engine (test-only).
walkbench_test(test_runloop SOURCES fake_engine.c LABELS unit)
walkbench_test(test_scenario NEEDS WALKBENCH_TOOLS CLI LABELS unit)
walkbench_test(test_cli NEEDS WALKBENCH_TOOLS CLI LABELS unit)
walkbench_test(test_pool NEEDS WALKBENCH_TOOLS LIBS walkbench_support
  # the journaled pool as a build without MPI has it: the stub in place of
  # support/jpool_mpi.c (whose archive member is then not linked)
  SOURCES ${PROJECT_SOURCE_DIR}/support/jpool_nompi.c LABELS unit)
walkbench_test(test_anim NEEDS WALKBENCH_TOOLS LIBS walkbench_support CLI LABELS unit)
# The reports' HTML: rendered tables, one id namespace per inline SVG.
walkbench_test(test_doc NEEDS WALKBENCH_TOOLS LIBS walkbench_support PkgConfig::PLPLOT LABELS unit)
# The plots' decimation: a pixel column's extremes kept, the bound, the ends.
walkbench_test(test_plot NEEDS WALKBENCH_TOOLS LIBS walkbench_support PkgConfig::PLPLOT LABELS unit)
# The observed order of convergence on synthetic dt ladders of known order.
walkbench_test(test_order NEEDS WALKBENCH_TOOLS LIBS walkbench_bench LABELS unit)
# The pick's tie rule and finalists on made-up costs (no timing).
walkbench_test(test_pick NEEDS WALKBENCH_TOOLS LIBS walkbench_bench LABELS unit)
walkbench_test(test_population NEEDS WALKBENCH_TOOLS WALKBENCH_WITH_ODE LIBS walkbench_studies PkgConfig::GSL CLI LABELS study)

# ---- the engines ------------------------------------------------------------------
# Every property an engine promises, over every engine built.
walkbench_test(test_conformance LABELS engine slow)
# The energy books: the reference's residual within the issue's bar on
# Tables I and II, the books' balance, and a forced mode's residual with a
# conservative contact falling at its integrator's order (each forced mode
# of the families built).
walkbench_test(test_energy LABELS engine)
# A family's white-box probe (engines/F/F_probe.*: what its tests read of
# the library itself) is compiled into its test only, with the library it
# reads, never into the engine library.
set(wb_engines ${PROJECT_SOURCE_DIR}/engines)
walkbench_test(test_ode NEEDS WALKBENCH_WITH_ODE SOURCES ${wb_engines}/ode/ode_probe.c
  LIBS walkbench_engine_ode PkgConfig::ODE LABELS engine)
walkbench_test(test_bullet NEEDS WALKBENCH_WITH_BULLET SOURCES ${wb_engines}/bullet/bullet_probe.cpp
  LIBS walkbench_engine_bullet PkgConfig::BULLET LABELS engine)
walkbench_test(test_mujoco NEEDS WALKBENCH_WITH_MUJOCO SOURCES ${wb_engines}/mujoco/mujoco_probe.c
  LIBS walkbench_engine_mujoco mujoco::mujoco LABELS engine)
walkbench_test(test_simbody NEEDS WALKBENCH_WITH_SIMBODY LIBS walkbench_engine_simbody LABELS engine slow)
walkbench_test(test_dart NEEDS WALKBENCH_WITH_DART SOURCES ${wb_engines}/dart/dart_probe.cpp
  LIBS walkbench_engine_dart dart LABELS engine)
walkbench_test(test_box2d NEEDS WALKBENCH_WITH_BOX2D LIBS walkbench_engine_box2d LABELS engine)
# the walker's URDF and SDF read by libsdformat, urdfdom and DART's loaders,
# and the DART modes built from them
walkbench_test(test_model_files NEEDS WALKBENCH_WITH_DART SOURCES model_files_probe.cpp
  LIBS walkbench_engine_dart dart dart-utils dart-utils-urdf sdformat12::sdformat12 urdfdom LABELS engine)

# ---- the harness and the studies ---------------------------------------------------
# the harness's test runs ode-native and ode-forced
walkbench_test(test_bench NEEDS WALKBENCH_TOOLS WALKBENCH_WITH_ODE LIBS walkbench_studies CLI LABELS study)
walkbench_test(test_sweep NEEDS WALKBENCH_TOOLS LIBS walkbench_studies CLI LABELS study)
walkbench_test(test_fixedpoint NEEDS WALKBENCH_TOOLS LIBS walkbench_studies LABELS study)
walkbench_test(test_fixedpoint_sens NEEDS WALKBENCH_TOOLS LIBS walkbench_studies LABELS study)
walkbench_test(test_stability NEEDS WALKBENCH_TOOLS LIBS walkbench_studies CLI LABELS study)
walkbench_test(test_garcia NEEDS WALKBENCH_TOOLS LIBS walkbench_studies CLI LABELS study)
walkbench_test(test_paper NEEDS WALKBENCH_TOOLS LIBS walkbench_studies CLI LABELS study slow)
# calibrate fits ode-native-fixed (and every other native-fixed mode built)
walkbench_test(test_calibrate NEEDS WALKBENCH_TOOLS WALKBENCH_WITH_ODE LIBS walkbench_studies CLI LABELS study)
walkbench_test(test_resume NEEDS WALKBENCH_TOOLS LIBS walkbench_studies CLI LABELS study)
# export and bench --export, the files read back by MuJoCo's own loader
walkbench_test(test_export NEEDS WALKBENCH_TOOLS WALKBENCH_WITH_MUJOCO LIBS mujoco::mujoco CLI LABELS study)

# Install into a temporary prefix, run the installed command from an empty
# directory, build the example against the installed package.
if(WALKBENCH_TOOLS)
  add_executable(check_html check_html.c)
  target_link_libraries(check_html PRIVATE walkbench_warnings walkbench_test_util)
  set(wb_objects stripped)  # how the installed object code is checked (tests/install_util.sh)
  if(WALKBENCH_SANITIZE OR WALKBENCH_FUZZ)
    set(wb_objects sanitized)
  endif()
  add_test(NAME test_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_COMMAND} $<TARGET_FILE:check_html> ${SUNDIALS_DIR}
    ${wb_objects} $<IF:$<BOOL:${WALKBENCH_PYTHON}>,${Python3_EXECUTABLE},none>)
  set_tests_properties(test_install PROPERTIES TIMEOUT 900 LABELS study
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
else()
  set(wb_tests_left_out "${wb_tests_left_out} test_install(WALKBENCH_TOOLS=OFF)")
endif()

# Every output written to the end or not at all: each kind aimed at by a
# small tmpfs (in a user and mount namespace of the test's own), stdout on
# /dev/full, a stop by a signal.  Its bench and calibration run ODE's modes.
if(WALKBENCH_TOOLS AND WALKBENCH_WITH_ODE)
  add_test(NAME test_writes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_writes.sh $<TARGET_FILE:walkbench>)
  set_tests_properties(test_writes PROPERTIES TIMEOUT 900 LABELS study
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
elseif(NOT WALKBENCH_TOOLS)
  set(wb_tests_left_out "${wb_tests_left_out} test_writes(WALKBENCH_TOOLS=OFF)")
else()
  set(wb_tests_left_out "${wb_tests_left_out} test_writes(WALKBENCH_WITH_ODE=OFF)")
endif()

# The library alone -- core and reference, no family, no tools -- builds
# with none of the tools' libraries to be found; installed, it needs
# nothing of its build, its CVODE's or the source tree.
add_test(NAME test_library_alone COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_library_alone.sh ${PROJECT_SOURCE_DIR}
  ${CMAKE_COMMAND} ${SUNDIALS_DIR} ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${CMAKE_C_COMPILER_LAUNCHER})
set_tests_properties(test_library_alone PROPERTIES TIMEOUT 900 LABELS build)

# The fuzz target (libFuzzer) for the scenario loader: built with clang and
# -DWALKBENCH_FUZZ=ON; run by hand (see docs/testing.md).  Its corpus seeds
# are the scenarios.
if(WALKBENCH_FUZZ)
  add_executable(fuzz_scenario fuzz/fuzz_scenario.c)
  target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_scenario PRIVATE walkbench_core)
endif()

if(wb_tests_left_out)
  message(STATUS "walkbench tests left out (what they need is off):${wb_tests_left_out}")
endif()

# The Python package (python/tests, pytest; docs/python.md): each file a
# test, run by Debian's python3 against the build tree's package, with the
# walkbench command beside it to compare with.  Under the sanitizers the
# package's module needs their runtime loaded first (python3 has not got
# it), and Python's own allocations, which LeakSanitizer would report, are
# not the module's: the module's leaks are measured by test_leaks.py.
if(WALKBENCH_PYTHON)
  set(wb_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "WALKBENCH=$<TARGET_FILE:walkbench>" "MPLBACKEND=Agg"
    "WALKBENCH_SOURCE=${PROJECT_SOURCE_DIR}")
  if(WALKBENCH_SANITIZE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE wb_asan
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND wb_py_env "LD_PRELOAD=${wb_asan}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  file(GLOB wb_py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
  foreach(t ${wb_py_tests})
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME python_${n} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python_${n} PROPERTIES TIMEOUT 1200 LABELS python ENVIRONMENT "${wb_py_env}")
  endforeach()
else()
  set(wb_tests_left_out "${wb_tests_left_out} python_*(WALKBENCH_PYTHON=OFF)")
endif()
