cmake_minimum_required(VERSION 3.20)
project(walkbench VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs)

option(WALKBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WALKBENCH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(WALKBENCH_TESTS "Build the test suite" ON)
# The engine families besides the reference core (always built): each one
# its target (engines/CMakeLists.txt), its library needed only when it is on.
option(WALKBENCH_WITH_ODE "Build the ODE engines (ode-forced, ode-native, ode-native-fixed)" ON)
option(WALKBENCH_WITH_BULLET "Build the Bullet engines (bullet-forced, bullet-native, bullet-native-fixed, bullet-mb-*)" ON)
option(WALKBENCH_WITH_MUJOCO "Build the MuJoCo engines (mujoco-forced, mujoco-native, mujoco-native-fixed, mujoco-default)" ON)
option(WALKBENCH_WITH_SIMBODY "Build the Simbody engines (simbody-forced, simbody-native; libsimbody-dev 3.7)" ON)
option(WALKBENCH_WITH_DART "Build the DART engines (dart-forced, dart-rigid; libdart-dev 6.12)" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# C++ only inside the engine adapters (engines/bullet, simbody, dart),
# behind a C interface (the project is declared C and CXX either way: a C++
# engine may be on).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
if(WALKBENCH_WITH_ODE)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
endif()
if(WALKBENCH_WITH_BULLET)
  # Bullet in double precision: its Cflags carry -DBT_USE_DOUBLE_PRECISION,
  # which must reach every file that includes a Bullet header.
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
endif()
# Simbody through its CMake package (its targets' include directory is a
# system one, so its headers' warnings stay out of ours; its pkg-config file
# would force -std=c++11).  Its libSimTKmath carries its own SUNDIALS 2.x,
# whose symbols clash with SUNDIALS 6's (engines/CMakeLists.txt): that is
# solved only with a static CVODE, which tools/setup.sh builds.
if(WALKBENCH_WITH_SIMBODY)
  if(NOT TARGET SUNDIALS::cvode_static OR NOT TARGET SUNDIALS::generic_static)
    message(WARNING "WALKBENCH_WITH_SIMBODY needs a static CVODE (tools/setup.sh builds one): "
      "Simbody's libSimTKmath exports SUNDIALS 2.x symbols that clash with a shared SUNDIALS 6. "
      "The Simbody engines are left out.")
    set(WALKBENCH_WITH_SIMBODY OFF)
  else()
    find_package(Simbody 3.7 CONFIG REQUIRED)
  endif()
endif()
# DART through its CMake package too: its target asks for C++17, while its
# pkg-config file pulls in fcl's, which forces -std=c++11.
if(WALKBENCH_WITH_DART)
  find_package(DART 6.12 CONFIG REQUIRED COMPONENTS dart)
endif()
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# The reports' HTML, rendered from their Markdown (GitHub's flavour, tables).
pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark-gfm)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
if(WALKBENCH_WITH_MUJOCO)
  # Debian 12's libmujoco-dev 2.2.2 installs a CMake package: mujoco::mujoco.
  find_package(mujoco 2.2 REQUIRED)
endif()
# Derivative-free optimizers for `walkbench calibrate` (Debian's libnlopt-dev).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(MPI REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)

# Warnings are the project's own business: PRIVATE to each target.
set(WALKBENCH_WARNINGS -Wall -Wextra -Wshadow
  $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes -Wmissing-prototypes>)
if(WALKBENCH_FUZZ)
  # Coverage for libFuzzer in every library the target links.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WALKBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- core: engine-independent C11 library -----------------------------------
add_library(walkbench_core
  core/src/error.c core/src/desc.c core/src/scenario.c core/src/law.c
  core/src/walker.c core/src/roles.c core/src/gait.c core/src/run.c
  core/src/report.c core/src/geometry.c core/src/params.c core/src/fields.c core/src/adapter.c core/src/engine.c)
add_library(walkbench::core ALIAS walkbench_core)
target_include_directories(walkbench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# POSIX calls (mkstemp, fsync, clock_gettime) and M_PI under -std=c11, for
# the project's own code: the installed headers need neither.
target_compile_definitions(walkbench_core PUBLIC $<BUILD_INTERFACE:_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L>)
target_compile_options(walkbench_core PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(walkbench_core PRIVATE PkgConfig::INIH PkgConfig::CJSON PkgConfig::CCD PUBLIC m)

# ---- engines: one folder and one target each, and the registry of those built --
add_subdirectory(engines)

# ---- the support layer, then the studies and the harness (walkbench bench) -------
add_subdirectory(support)
add_subdirectory(studies)
add_subdirectory(bench)

# ---- the command-line tool ------------------------------------------------------
add_executable(walkbench cli/main.c cli/options.c cli/scenarios.c cli/cli_common.c cli/cmd_run.c cli/cmd_bench.c
  cli/cmd_sweep.c cli/cmd_fixedpoint.c cli/cmd_paper.c cli/cmd_engines.c cli/cmd_calibrate.c cli/cmd_scenarios.c)
target_compile_options(walkbench PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(walkbench PRIVATE walkbench_studies walkbench_bench walkbench_support walkbench_engines PkgConfig::CJSON)
# Where the scenarios are (cli/scenarios.c): the installed data directory
# relative to the executable (bin/../share/walkbench), else this source
# tree's, for a binary run from its build tree.
cmake_path(RELATIVE_PATH CMAKE_INSTALL_FULL_DATADIR BASE_DIRECTORY "${CMAKE_INSTALL_FULL_BINDIR}"
  OUTPUT_VARIABLE wb_bin_to_data)
target_compile_definitions(walkbench PRIVATE WB_DATA_FROM_BIN="${wb_bin_to_data}/walkbench"
  WB_SOURCE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

include(cmake/install.cmake)

if(WALKBENCH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
