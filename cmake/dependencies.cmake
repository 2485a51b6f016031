# Every library walkbench builds against, found here and nowhere else, each
# only when what needs it is built (the options in the top-level
# CMakeLists.txt).  All come from Debian 12's packages (tools/setup.sh
# installs them); CVODE may be the optimised static build tools/setup.sh
# makes from Debian's own source (SUNDIALS_DIR).
#
#   the library (core/, engines/reference):  inih, cJSON, libccd; CVODE
#   an engine family (WALKBENCH_WITH_<F>):   its physics library
#   the tools (WALKBENCH_TOOLS):             PLplot (plots), cmark-gfm (the
#                                            reports' HTML), LAPACKE (Floquet
#                                            multipliers), NLopt (calibrate)
#   WALKBENCH_WITH_MPI:                      MPI (sweeps across ranks)
#   WALKBENCH_PYTHON:                        python3's headers, NumPy's
#   WALKBENCH_TESTS:                         cmocka

find_package(PkgConfig REQUIRED)

# ---- the library: the core and the reference ------------------------------------
# CVODES, CVODE with forward sensitivities (the reference's Floquet
# multipliers, studies/fixedpoint.c): the same integrator under the same
# function names, so the reference links CVODES alone, never both.
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvodes nvecserial sunlinsoldense sunmatrixdense)
# wb_sundials_library(<name> <var>): the library SUNDIALS::<name> stands
# for -- an interface target naming SUNDIALS::<name>_static or _shared, the
# shared one when SUNDIALS was built both ways (Debian's).
function(wb_sundials_library name var)
  set(t SUNDIALS::${name})
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(t ${t} INTERFACE_LINK_LIBRARIES)
  endif()
  set(${var} ${t} PARENT_SCOPE)
endfunction()
# WB_BIND_CVODE: with a static CVODE (tools/setup.sh's, or any when Simbody
# is on: below), the reference core carries the CVODE archive members it
# uses, bound into one object whose symbols are local but for the
# reference's own (engines/CMakeLists.txt).  The installed library then
# needs no SUNDIALS at all -- nothing in the prefix names the directory
# CVODE was built in -- and its CVODE meets no other copy, Simbody's
# SUNDIALS 2.x or a user's own SUNDIALS.  With a shared CVODE (Debian's, the
# fallback) the reference links it by name, and so does whatever is built
# against the installed package (cmake/install.cmake).
wb_sundials_library(cvodes wb_cvode)
get_target_property(wb_cvode_type ${wb_cvode} TYPE)
if(wb_cvode_type STREQUAL "STATIC_LIBRARY" OR WALKBENCH_WITH_SIMBODY)
  set(WB_BIND_CVODE ON)
else()
  set(WB_BIND_CVODE OFF)
endif()
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)

# ---- the engine families ---------------------------------------------------------
if(WALKBENCH_WITH_ODE OR WALKBENCH_WITH_MUJOCO)
  find_package(Threads REQUIRED)
endif()
if(WALKBENCH_WITH_ODE)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
endif()
if(WALKBENCH_WITH_BULLET)
  # Bullet in double precision: its Cflags carry -DBT_USE_DOUBLE_PRECISION,
  # which must reach every file that includes a Bullet header.
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
endif()
if(WALKBENCH_WITH_MUJOCO)
  # Debian 12's libmujoco-dev 2.2.2 installs a CMake package: mujoco::mujoco.
  find_package(mujoco 2.2 REQUIRED)
endif()
# Simbody through its CMake package (its targets' include directory is a
# system one, so its headers' warnings stay out of ours; its pkg-config file
# would force -std=c++11).  Its libSimTKmath carries its own SUNDIALS 2.x,
# whose symbols clash with SUNDIALS 6's (engines/CMakeLists.txt): that is
# solved only with a static CVODE, which tools/setup.sh builds.  Without one
# the configuration stops and says so: a family asked for is never left out
# in silence.
if(WALKBENCH_WITH_SIMBODY)
  if(NOT TARGET SUNDIALS::cvodes_static OR NOT TARGET SUNDIALS::generic_static)
    message(FATAL_ERROR "WALKBENCH_WITH_SIMBODY needs a static CVODE (tools/setup.sh builds one into .deps/sundials: "
      "pass -DSUNDIALS_DIR=.deps/sundials/lib/cmake/sundials): Simbody's libSimTKmath exports SUNDIALS 2.x symbols "
      "that clash with a shared SUNDIALS 6.  Or configure with -DWALKBENCH_WITH_SIMBODY=OFF.")
  endif()
  find_package(Simbody 3.7 CONFIG REQUIRED)
endif()
# DART through its CMake package too: its target asks for C++17, while its
# pkg-config file pulls in fcl's, which forces -std=c++11.
# Its loaders too (dart-urdf-*, dart-sdf-*: the walker built from its own
# URDF and SDF): utils (SdfParser) and utils-urdf (DartLoader, on urdfdom).
# The DART tests check the files with the formats' own parsers as well:
# libsdformat (sdf::Root) and urdfdom (urdf::parseURDF).
if(WALKBENCH_WITH_DART)
  find_package(DART 6.12 CONFIG REQUIRED COMPONENTS dart utils utils-urdf)
  if(WALKBENCH_TESTS)
    find_package(sdformat12 REQUIRED)
    find_package(urdfdom REQUIRED)
  endif()
endif()

# Box2D, the 2-D engine, through its CMake package (box2d::box2d).
if(WALKBENCH_WITH_BOX2D)
  find_package(box2d 2.4 CONFIG REQUIRED)
endif()

# ---- the tools: the command, the harness, the studies ------------------------------
if(WALKBENCH_TOOLS)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
  # The reports' HTML, rendered from their Markdown (GitHub's flavour, tables).
  pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark-gfm)
  pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
  # Derivative-free optimizers for `walkbench calibrate`.
  pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
  # The population's seeded random draw (mt19937) and its statistics
  # (quantiles, rank correlations).
  pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
endif()
if(WALKBENCH_TOOLS AND WALKBENCH_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()
# The Python package (python/): Debian's python3 with its headers and
# NumPy's (python3-dev, python3-numpy); the tests also run python3-pytest
# and python3-matplotlib.  Debian's /usr/bin/python3 is the one whose
# packages those are: it is taken unless Python3_EXECUTABLE names another
# (a python3 earlier on PATH -- pyenv's, a virtualenv's -- has not got them).
if(WALKBENCH_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
endif()

# ---- the tests ----------------------------------------------------------------------
if(WALKBENCH_TESTS)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
endif()
