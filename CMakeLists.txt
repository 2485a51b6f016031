cmake_minimum_required(VERSION 3.20)
project(walkbench VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs)

# ---- what to build ------------------------------------------------------------
# The library -- core/ (the walker, the law, the run loop) and the reference
# core (engines/reference) -- is always built and needs only inih, cJSON,
# libccd and CVODE.  Everything else is behind an option, and each option's
# libraries are found only when it is on (cmake/dependencies.cmake).
option(WALKBENCH_TOOLS "Build the walkbench command: the bench harness, the studies and their reports (PLplot, cmark-gfm, LAPACKE, NLopt)" ON)
option(WALKBENCH_WITH_MPI "Sweeps across MPI ranks (Open MPI); with WALKBENCH_TOOLS" ON)
# The engine families besides the reference core: each its own target
# (engines/CMakeLists.txt), its library needed only when it is on.
option(WALKBENCH_WITH_ODE "Build the ODE engines (ode-forced, ode-native, ode-native-fixed, ode-implicit)" ON)
option(WALKBENCH_WITH_BULLET "Build the Bullet engines (bullet-forced, bullet-native, bullet-native-fixed, bullet-implicit, bullet-mb-*)" ON)
option(WALKBENCH_WITH_MUJOCO "Build the MuJoCo engines (mujoco-forced, mujoco-native, mujoco-native-fixed, mujoco-default)" ON)
option(WALKBENCH_WITH_SIMBODY "Build the Simbody engines (simbody-forced, simbody-native; libsimbody-dev 3.7, a static CVODE)" ON)
option(WALKBENCH_WITH_DART "Build the DART engines (dart-forced, dart-rigid, dart-urdf-forced, dart-sdf-forced, dart-urdf-rigid, dart-sdf-rigid; libdart-dev, libdart-utils-dev, libdart-utils-urdf-dev 6.12; the tests: libsdformat-dev 12, liburdfdom-dev)" ON)
option(WALKBENCH_WITH_BOX2D "Build the Box2D engines (box2d-forced, box2d-implicit, box2d-rigid; libbox2d-dev 2.4.1)" ON)
option(WALKBENCH_PYTHON "Build the Python package walkbench (python/; python3-dev, python3-numpy); with WALKBENCH_TOOLS" ON)
option(WALKBENCH_TESTS "Build the test suite (cmocka, run by ctest)" ON)
option(WALKBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WALKBENCH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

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

if(NOT WALKBENCH_TOOLS)
  set(WALKBENCH_PYTHON OFF) # the package runs the tools' commands
endif()
include(cmake/dependencies.cmake)
# The Python package is a shared module: every library it links is built
# position-independent.
if(WALKBENCH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# The project's own warnings: one INTERFACE target each of its targets links
# PRIVATE (so they stay out of what others build against an installed
# walkbench, and out of the libraries' headers that are not ours).
add_library(walkbench_warnings INTERFACE)
target_compile_options(walkbench_warnings INTERFACE -Wall -Wextra -Wshadow
  $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes -Wmissing-prototypes>)
# __FILE__ (WB_ASSERT's messages) relative to the source tree, so that the
# installed libraries name nothing of the checkout.
add_compile_options(-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
if(WALKBENCH_FUZZ)
  # Coverage for libFuzzer in every library the target links.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WALKBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the layers: core -> engines -> support -> studies, bench -> cli -------------
add_subdirectory(core)
add_subdirectory(engines)
if(WALKBENCH_TOOLS)
  add_subdirectory(support)
  add_subdirectory(studies)
  add_subdirectory(bench)
  add_subdirectory(cli)
endif()
if(WALKBENCH_PYTHON)
  add_subdirectory(python)
endif()

include(cmake/install.cmake)

if(WALKBENCH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
