# The engine-independent core, a C11 library: the walker description and
# its scenario files, the contact law, the stance/swing role machine, the
# gait analysis, the run loop, the contact geometry, the engine object
# (engine.h) with its parameters, and the glue the engine adapters share.
add_library(walkbench_core
  src/error.c src/desc.c src/scenario.c src/fields.c src/params.c src/law.c src/walker.c src/roles.c
  src/gait.c src/run.c src/report.c src/geometry.c src/engine.c src/adapter.c src/text.c src/model_file.c)
add_library(walkbench::core ALIAS walkbench_core)
target_include_directories(walkbench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# POSIX calls (mkstemp, fsync, clock_gettime) and M_PI under -std=c11, for
# the project's own code: the installed headers need neither.
target_compile_definitions(walkbench_core PUBLIC $<BUILD_INTERFACE:_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L>)
target_link_libraries(walkbench_core PRIVATE $<BUILD_INTERFACE:walkbench_warnings> PkgConfig::INIH PkgConfig::CJSON
  PkgConfig::CCD PUBLIC m)
