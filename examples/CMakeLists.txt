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
