# The example against an installed walkbench, by pkg-config:
#   PKG_CONFIG_PATH=<prefix>/lib/pkgconfig make -f examples/Makefile
# builds walkbench_example in the current directory.
SRC := $(dir $(lastword $(MAKEFILE_LIST)))
PKG_CONFIG ?= pkg-config
CFLAGS ?= -O2 -Wall -Wextra
SCENARIO_DIR := $(shell $(PKG_CONFIG) --variable=scenariodir walkbench)

walkbench_example: $(SRC)walkbench_example.c
	$(CC) -std=c11 $(CFLAGS) $(shell $(PKG_CONFIG) --cflags walkbench-reference) \
	  -DWALKBENCH_SCENARIO_DIR='"$(SCENARIO_DIR)"' -o $@ $< $(shell $(PKG_CONFIG) --libs walkbench-reference)

# The exported MJCF walked by MuJoCo (mujoco_walk.c): MuJoCo 2.2 ships no
# pkg-config file; Debian's puts its headers and library on the default
# paths (MUJOCO_LIBS to point elsewhere).
MUJOCO_LIBS ?= -lmujoco
mujoco_walk: $(SRC)mujoco_walk.c
	$(CC) -std=c11 $(CFLAGS) $(shell $(PKG_CONFIG) --cflags walkbench) -o $@ $< \
	  $(shell $(PKG_CONFIG) --libs walkbench) $(MUJOCO_LIBS)

# The exported URDF walked by DART (dart_walk.cpp): DART's pkg-config file
# says -std=c++11 (from fcl's), which DART 6.12's own headers outgrow: C++17
# comes after it; its URDF loader is a library of its own.
CXX ?= g++
CXXFLAGS ?= -O2 -Wall -Wextra
dart_walk: $(SRC)dart_walk.cpp
	$(CXX) $(CXXFLAGS) $(shell $(PKG_CONFIG) --cflags dart) -std=c++17 $(shell $(PKG_CONFIG) --cflags walkbench) \
	  -o $@ $< $(shell $(PKG_CONFIG) --libs walkbench) -ldart-utils-urdf -ldart-utils $(shell $(PKG_CONFIG) --libs dart)
