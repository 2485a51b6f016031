# The engines: one static library target per engine family, each behind the
# core's engine interface (core/include/walkbench/engine.h), and the
# registry (walkbench_engines) built from the ones compiled in.
#
# An engine family is added with walkbench_engine(): its target, its
# sources, the wb_engine_ops tables it defines (in the order `walkbench
# engines` lists them) and the libraries it alone links.  The reference
# core is always built; every other family has an option
# WALKBENCH_WITH_<FAMILY> (top-level CMakeLists.txt).  The registry's list is
# generated from the calls below (registry.inc.in).

set_property(GLOBAL PROPERTY WALKBENCH_ENGINE_OPS "")

# walkbench_engine(<family> SOURCES <files...> OPS <tables...>
#                  [LIBS <libraries...>] [DEFINITIONS <definitions...>])
# makes the target walkbench_engine_<family>.
function(walkbench_engine family)
  cmake_parse_arguments(E "" "" "SOURCES;OPS;LIBS;DEFINITIONS" ${ARGN})
  set(target walkbench_engine_${family})
  add_library(${target} STATIC ${E_SOURCES})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  target_compile_definitions(${target} PRIVATE ${E_DEFINITIONS})
  target_link_libraries(${target} PUBLIC walkbench_core PRIVATE $<BUILD_INTERFACE:walkbench_warnings> ${E_LIBS})
  set_property(GLOBAL APPEND PROPERTY WALKBENCH_ENGINE_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY WALKBENCH_ENGINE_OPS ${E_OPS})
endfunction()

set(wb_reference_sources reference/reference.c)
set(wb_reference_libs SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)
if(WB_BIND_CVODE)
  # The reference core and the CVODE archive members it uses are linked
  # into one relocatable object whose globals, except the reference's API
  # (reference.h), are made local: CVODE is then invisible to every other
  # object and library, whatever the link order.  Whenever CVODE is static
  # (WB_BIND_CVODE, cmake/dependencies.cmake), for two reasons:
  # - the installed libwalkbench_reference.a is whole: it needs no SUNDIALS,
  #   so nothing installed names the directory CVODE was built in
  #   (cmake/install.cmake), and a program built against it may link its
  #   own SUNDIALS of any version;
  # - Simbody's libSimTKmath carries its own copy of SUNDIALS 2.x (for
  #   CPodes) and exports its generic vector and dense-matrix functions
  #   (N_VSpace, N_VNew_Serial, DenseGETRF, ... 115 names) under the same
  #   names as SUNDIALS 6, calling them through its PLT.  Linked side by
  #   side, the two copies met: the executable's CVODE symbols, exported
  #   because a shared library references them, interposed Simbody's
  #   (CPodes's first N_VSpace landed in SUNDIALS 6's and aborted on an
  #   assertion), and on a link line that named libSimTKmath before CVODE's
  #   archives the reference core's own calls bound to SimTKmath's
  #   (N_VNew_Serial: a crash).
  # A function added to reference.h must be added to reference_api.txt (the
  # link fails until it is).
  add_library(walkbench_reference_objects OBJECT reference/reference.c)
  target_include_directories(walkbench_reference_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/reference/include)
  target_link_libraries(walkbench_reference_objects PRIVATE walkbench_warnings walkbench_core ${wb_reference_libs})
  # position-independent as the library it goes into (cmake/install.cmake)
  set_target_properties(walkbench_reference_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(archives "")
  foreach(c cvodes nvecserial sunlinsoldense sunmatrixdense sunnonlinsolnewton sunnonlinsolfixedpoint generic)
    list(APPEND archives $<TARGET_FILE:SUNDIALS::${c}_static>)
  endforeach()
  set(bound ${CMAKE_CURRENT_BINARY_DIR}/reference_bound.o)
  set(api ${CMAKE_CURRENT_BINARY_DIR}/reference_api.txt)
  file(WRITE ${api} "wb_engine_reference\nwb_reference_rhs\nwb_reference_jacobian\n")
  add_custom_command(OUTPUT ${bound}
    COMMAND ${CMAKE_LINKER} -r -o ${bound}.all $<TARGET_OBJECTS:walkbench_reference_objects>
            --start-group ${archives} --end-group
    COMMAND ${CMAKE_OBJCOPY} --keep-global-symbols=${api} ${bound}.all ${bound}
    DEPENDS walkbench_reference_objects $<TARGET_OBJECTS:walkbench_reference_objects> ${archives} ${api}
    COMMENT "Binding CVODE into the reference core (its symbols local)"
    COMMAND_EXPAND_LISTS VERBATIM)
  set_source_files_properties(${bound} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
  set(wb_reference_sources ${bound})
  set(wb_reference_libs "")
endif()
walkbench_engine(reference SOURCES ${wb_reference_sources}
  OPS wb_engine_reference
  LIBS ${wb_reference_libs})
set_target_properties(walkbench_engine_reference PROPERTIES LINKER_LANGUAGE C) # (its source may be an object)
# Its header, <walkbench/reference.h>, by one path in the tree and installed.
target_include_directories(walkbench_engine_reference PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/reference/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

if(WALKBENCH_WITH_ODE)
  walkbench_engine(ode SOURCES ode/ode_engine.c ode/ode_implicit.c ode/ode_snippets.c
    OPS wb_engine_ode_forced wb_engine_ode_native wb_engine_ode_native_fixed wb_engine_ode_implicit
    LIBS PkgConfig::ODE Threads::Threads
    DEFINITIONS WB_ODE_VERSION="${ODE_VERSION}")
endif()

if(WALKBENCH_WITH_BULLET)
  # Bullet's Cflags carry -DBT_USE_DOUBLE_PRECISION for its headers; they
  # stay inside this target.
  walkbench_engine(bullet SOURCES bullet/bullet_engine.cpp bullet/bullet_rigid.cpp bullet/bullet_multibody.cpp
    bullet/bullet_implicit.cpp bullet/bullet_snippets.cpp
    OPS wb_engine_bullet_forced wb_engine_bullet_native wb_engine_bullet_mb_forced
        wb_engine_bullet_mb_native wb_engine_bullet_implicit wb_engine_bullet_mb_implicit
        wb_engine_bullet_native_fixed wb_engine_bullet_mb_native_fixed
    LIBS PkgConfig::BULLET
    DEFINITIONS WB_BULLET_VERSION="${BULLET_VERSION}")
endif()

if(WALKBENCH_WITH_MUJOCO)
  # C, against Debian 12's libmujoco-dev 2.2.2 (its CMake package).
  walkbench_engine(mujoco SOURCES mujoco/mujoco_engine.c mujoco/mujoco_model.c mujoco/mujoco_snippets.c
    OPS wb_engine_mujoco_forced wb_engine_mujoco_native wb_engine_mujoco_native_fixed
        wb_engine_mujoco_default wb_engine_mujoco_mjcf_forced wb_engine_mujoco_mjcf_native_fixed
        wb_engine_mujoco_mjcf_default wb_engine_mujoco_urdf_forced wb_engine_mujoco_urdf_native_fixed
        wb_engine_mujoco_urdf_default
    LIBS mujoco::mujoco Threads::Threads
    DEFINITIONS WB_MUJOCO_VERSION="${mujoco_VERSION}")
endif()

if(WALKBENCH_WITH_SIMBODY)
  walkbench_engine(simbody SOURCES simbody/simbody_engine.cpp
    OPS wb_engine_simbody_forced wb_engine_simbody_native
    LIBS SimTKsimbody SimTKmath SimTKcommon
    DEFINITIONS WB_SIMBODY_VERSION="${Simbody_VERSION}")
  # (CVODE's symbols are bound into the reference core, above: Simbody's
  # copy of SUNDIALS 2.x cannot meet them.)
endif()

if(WALKBENCH_WITH_DART)
  # Debian 12's dart/dart.hpp does not compile (a missing IkFast header):
  # the adapter includes DART's headers one by one.
  walkbench_engine(dart SOURCES dart/dart_engine.cpp
    OPS wb_engine_dart_forced wb_engine_dart_rigid wb_engine_dart_urdf_forced wb_engine_dart_sdf_forced
        wb_engine_dart_urdf_rigid wb_engine_dart_sdf_rigid
    LIBS dart dart-utils dart-utils-urdf
    DEFINITIONS WB_DART_VERSION="${DART_VERSION}")
  if(WALKBENCH_SANITIZE)
    # Eigen assumes glibc's malloc aligned unless __SANITIZE_ADDRESS__
    # (Eigen/src/Core/util/Memory.h), so under ASan this adapter would free
    # with Eigen's hand-made aligned free the vectors libdart (built without
    # ASan) allocated with plain malloc -- a heap-buffer-overflow in every
    # getPositions().  Keep libdart's choice; ASan's malloc is 16-aligned.
    target_compile_definitions(walkbench_engine_dart PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

if(WALKBENCH_WITH_BOX2D)
  walkbench_engine(box2d SOURCES box2d/box2d_engine.cpp
    OPS wb_engine_box2d_forced wb_engine_box2d_implicit wb_engine_box2d_rigid
    LIBS box2d::box2d
    DEFINITIONS WB_BOX2D_VERSION="${box2d_VERSION}")
endif()

# ---- the registry ------------------------------------------------------------
get_property(ops GLOBAL PROPERTY WALKBENCH_ENGINE_OPS)
get_property(targets GLOBAL PROPERTY WALKBENCH_ENGINE_TARGETS)
set(WB_REGISTRY_DECLS "")
set(WB_REGISTRY_LIST "")
foreach(op IN LISTS ops)
  string(APPEND WB_REGISTRY_DECLS "extern const wb_engine_ops ${op};\n")
  string(APPEND WB_REGISTRY_LIST "    &${op}, \\\n")
endforeach()
configure_file(registry.inc.in ${CMAKE_CURRENT_BINARY_DIR}/registry.inc @ONLY)

add_library(walkbench_engines STATIC engines.c)
target_include_directories(walkbench_engines PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(walkbench_engines PUBLIC walkbench_core ${targets} PRIVATE walkbench_warnings)
list(JOIN ops ", " ops_text)
message(STATUS "walkbench engines compiled in: ${ops_text}")
