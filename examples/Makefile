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
