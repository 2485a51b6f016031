# The example against an installed walkbench, by its CMake package:
#   cmake -S examples -B ex -DCMAKE_PREFIX_PATH=<prefix> && cmake --build ex
cmake_minimum_required(VERSION 3.20)
project(walkbench_example LANGUAGES C)

find_package(walkbench 0.1 REQUIRED COMPONENTS reference)

add_executable(walkbench_example walkbench_example.c)
set_target_properties(walkbench_example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(walkbench_example PRIVATE -Wall -Wextra)
# walkbench::reference brings walkbench::core (the law, the description, the run loop)
target_link_libraries(walkbench_example PRIVATE walkbench::reference)
target_compile_definitions(walkbench_example PRIVATE WALKBENCH_SCENARIO_DIR="${walkbench_SCENARIO_DIR}")

# The exported MJCF walked by MuJoCo with the rule from the installed core
# (mujoco_walk.c), when MuJoCo's CMake package is there (Debian's
# libmujoco-dev).
find_package(mujoco 2.2 QUIET)
if(mujoco_FOUND)
  add_executable(mujoco_walk mujoco_walk.c)
  set_target_properties(mujoco_walk PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(mujoco_walk PRIVATE -Wall -Wextra)
  target_link_libraries(mujoco_walk PRIVATE walkbench::core mujoco::mujoco)
endif()

# The exported URDF walked by DART with the law and the rule from the
# installed core (dart_walk.cpp, C++: DART is), when DART's CMake package
# is there (Debian's libdart-dev and libdart-utils-urdf-dev).
# (C++ on before DART's package: its Boost looks for the C++ compiler.)
include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
  enable_language(CXX)
  find_package(DART 6.12 QUIET CONFIG COMPONENTS dart utils-urdf)
endif()
if(DART_FOUND)
  add_executable(dart_walk dart_walk.cpp)
  set_target_properties(dart_walk PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(dart_walk PRIVATE -Wall -Wextra)
  target_link_libraries(dart_walk PRIVATE walkbench::core dart dart-utils-urdf)
endif()
