# What `cmake --install build --prefix P` puts where (included by the
# top-level CMakeLists.txt once every target exists):
#
#   P/bin/walkbench                          the command
#   P/lib/python3.X/dist-packages/walkbench  the Python package (python/CMakeLists.txt)
#   P/share/walkbench/scenarios/*.ini        the scenarios (found by name: `walkbench run table1`)
#   P/share/walkbench/scenarios/calibrated/*.json  the calibrations the bench runs by default
#   P/share/doc/walkbench/                   README.md, docs/, examples/
#   P/share/doc/walkbench/sundials/          SUNDIALS's licence, when CVODE is inside (below)
#   P/include/walkbench/*.h                  the core's public headers, and reference.h
#   P/lib/libwalkbench_core.a                walkbench::core: the law, the walker description,
#                                            scenario loading, the run loop, gait analysis
#   P/lib/libwalkbench_reference.a           walkbench::reference: the reference core (CVODE)
#   P/lib/cmake/walkbench/                   find_package(walkbench [COMPONENTS reference])
#   P/lib/pkgconfig/walkbench.pc             pkg-config walkbench (the core)
#   P/lib/pkgconfig/walkbench-reference.pc   pkg-config walkbench-reference (the core too)
#
# The reference core is its own library so that code wanting only the law
# and the description does not need CVODE.  Both libraries are static
# (position-independent, so that they link into a shared plugin too): their
# dependencies -- inih, cJSON, libccd -- are found again by the package and
# listed by the .pc files.  CVODE, when static (tools/setup.sh builds it
# into the checkout's .deps), is inside libwalkbench_reference.a
# (WB_BIND_CVODE, cmake/dependencies.cmake), so that the installed package
# needs nothing of the checkout; a shared CVODE (Debian's) is named by the
# package like the other dependencies.  Every path is relative to the
# prefix, which is known only at install time: nothing installed names the
# source tree, the build tree or CVODE's build (tests/test_install.sh;
# tests/test_library_alone.sh moves them away and uses the package).

include(CMakePackageConfigHelpers)

set(WB_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/walkbench")
set(WB_SCENARIO_INSTALL_DIR "${WB_DATA_INSTALL_DIR}/scenarios")
set(WB_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/walkbench")

if(WALKBENCH_TOOLS) # the command; the library and the scenarios are installed either way
  install(TARGETS walkbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY scenarios/ DESTINATION ${WB_SCENARIO_INSTALL_DIR} FILES_MATCHING PATTERN "*.ini"
        PATTERN "*.json")
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# ---- the libraries and their headers --------------------------------------------
set_target_properties(walkbench_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
set_target_properties(walkbench_engine_reference PROPERTIES EXPORT_NAME reference
  OUTPUT_NAME walkbench_reference POSITION_INDEPENDENT_CODE ON)
# A sanitized build's libraries need the sanitizers' runtime in whatever
# links them (WALKBENCH_SANITIZE, WALKBENCH_FUZZ: top-level CMakeLists.txt).
set(WB_PC_SANITIZE "")
if(WALKBENCH_SANITIZE OR WALKBENCH_FUZZ)
  set(WB_PC_SANITIZE "-fsanitize=address,undefined")
  target_link_options(walkbench_core INTERFACE $<INSTALL_INTERFACE:${WB_PC_SANITIZE}>)
endif()
install(TARGETS walkbench_core EXPORT walkbench-core ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS walkbench_engine_reference EXPORT walkbench-reference ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core/include/walkbench DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES engines/reference/include/walkbench/reference.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/walkbench)

# ---- the CMake package -----------------------------------------------------------
install(EXPORT walkbench-core NAMESPACE walkbench:: FILE walkbench-core-targets.cmake
  DESTINATION ${WB_CMAKE_INSTALL_DIR})
install(EXPORT walkbench-reference NAMESPACE walkbench:: FILE walkbench-reference-targets.cmake
  DESTINATION ${WB_CMAKE_INSTALL_DIR})
# The SUNDIALS it looks for first, for a shared CVODE: none when CVODE is
# inside the reference core.
set(WB_SUNDIALS_HINT "")
if(NOT WB_BIND_CVODE)
  set(WB_SUNDIALS_HINT "${SUNDIALS_DIR}")
endif()
configure_package_config_file(cmake/walkbenchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/walkbenchConfig.cmake
  INSTALL_DESTINATION ${WB_CMAKE_INSTALL_DIR} PATH_VARS WB_SCENARIO_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/walkbenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/walkbenchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/walkbenchConfigVersion.cmake
  DESTINATION ${WB_CMAKE_INSTALL_DIR})

# ---- CVODE ---------------------------------------------------------------------------
# Inside the reference core, CVODE is redistributed in binary form: SUNDIALS's
# licence (BSD-3-Clause) asks that its notice go with it, so its LICENSE and
# NOTICE are installed beside walkbench's docs, taken from SUNDIALS's own
# install, which puts them beside its headers (Debian's keeps NOTICE there
# and the licence in its copyright file).  A shared CVODE is not
# redistributed: the package names it (WB_PC_SUNDIALS_LIBS, the CMake
# package's find_package(SUNDIALS)).
set(WB_PC_SUNDIALS_LIBS "")
if(WB_BIND_CVODE)
  get_target_property(wb_sundials_include SUNDIALS::cvodes_static INTERFACE_INCLUDE_DIRECTORIES)
  set(wb_sundials_license "")
  foreach(dir IN LISTS wb_sundials_include)
    foreach(f ${dir}/sundials/LICENSE ${dir}/../share/doc/libsundials-dev/copyright)
      if(NOT wb_sundials_license AND EXISTS ${f})
        set(wb_sundials_license ${f})
        install(FILES ${f} DESTINATION ${CMAKE_INSTALL_DOCDIR}/sundials RENAME LICENSE)
        if(EXISTS ${dir}/sundials/NOTICE)
          install(FILES ${dir}/sundials/NOTICE DESTINATION ${CMAKE_INSTALL_DOCDIR}/sundials)
        endif()
      endif()
    endforeach()
  endforeach()
  if(NOT wb_sundials_license)
    message(WARNING "SUNDIALS's LICENSE is not beside its headers (${wb_sundials_include}/sundials): "
      "`cmake --install` will install CVODE, inside libwalkbench_reference.a, without it")
  endif()
else()
  # CVODE's libraries by their directory (unless the linker searches it
  # anyway) and names, each after a space: SUNDIALS has no .pc file.
  foreach(lib cvodes nvecserial sunlinsoldense sunmatrixdense)
    wb_sundials_library(${lib} t)
    get_target_property(configs ${t} IMPORTED_CONFIGURATIONS)
    set(loc "")
    foreach(c IN LISTS configs)
      get_target_property(loc ${t} IMPORTED_LOCATION_${c})
      if(loc)
        break()
      endif()
    endforeach()
    if(NOT loc)
      get_target_property(loc ${t} IMPORTED_LOCATION)
    endif()
    get_filename_component(dir "${loc}" DIRECTORY)
    if(NOT WB_PC_SUNDIALS_LIBS AND NOT dir IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
      set(WB_PC_SUNDIALS_LIBS " -L${dir}")
    endif()
    string(APPEND WB_PC_SUNDIALS_LIBS " -lsundials_${lib}")
  endforeach()
endif()

# ---- pkg-config --------------------------------------------------------------------
# The prefix relative to the .pc file (${pcfiledir}), the library's own
# dependencies public since the library is static, and a shared CVODE
# (above).
file(RELATIVE_PATH WB_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" WB_PC_TO_PREFIX "${WB_PC_TO_PREFIX}")
get_target_property(wb_core_type walkbench_core TYPE)
if(wb_core_type STREQUAL "STATIC_LIBRARY")
  set(WB_PC_REQUIRES "Requires")
else()
  set(WB_PC_REQUIRES "Requires.private")
endif()
foreach(pc walkbench walkbench-reference)
  configure_file(cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
