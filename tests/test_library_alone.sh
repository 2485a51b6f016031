#!/usr/bin/env bash
# test_library_alone: the library -- core/ and the reference core -- is
# configured and built from this source tree with every engine family, the
# tools and the tests off, while CMake can find none of the tools' libraries:
# a pkg-config that knows no PLplot, cmark-gfm, LAPACKE, NLopt or MPI, and
# MPI's package disabled (a REQUIRED find of any of them would then fail
# the configuration).  Both libraries must come out, and the configuration
# must not have asked for any of those.
#
# usage: test_library_alone.sh SOURCE_DIR CMAKE SUNDIALS_DIR C_COMPILER CXX_COMPILER
set -euo pipefail
src=$1 cmake=$2 sundials=$3 cc=$4 cxx=$5
tmp=$(mktemp -d /tmp/wb_test_library_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_library_alone: $*" >&2; exit 1; }

real=$(command -v pkg-config)
cat > "$tmp/pkg-config" <<PC
#!/bin/sh
# pkg-config without the tools' libraries
for a in "\$@"; do
  case "\$a" in plplot*|libcmark*|lapacke*|nlopt*|ompi*|mpi*) echo "\$a: hidden by test_library_alone" >&2; exit 1;; esac
done
exec "$real" "\$@"
PC
chmod +x "$tmp/pkg-config"

off=()
for f in ODE BULLET MUJOCO SIMBODY DART; do off+=("-DWALKBENCH_WITH_$f=OFF"); done
"$cmake" -S "$src" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DWALKBENCH_TOOLS=OFF -DWALKBENCH_WITH_MPI=OFF -DWALKBENCH_TESTS=OFF "${off[@]}" \
  -DPKG_CONFIG_EXECUTABLE="$tmp/pkg-config" -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON -DSUNDIALS_DIR="$sundials" \
  > "$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log" >&2; fail "the library alone does not configure"; }
if grep -i 'hidden by test_library_alone' "$tmp/configure.log"; then fail "the configuration asked for a tool's library"; fi
"$cmake" --build "$tmp/build" -j2 > "$tmp/build.log" 2>&1 || { tail -30 "$tmp/build.log" >&2; fail "the library alone does not build"; }
for lib in core/libwalkbench_core.a engines/libwalkbench_reference.a; do
  [ -s "$tmp/build/$lib" ] || fail "$lib not built"
done
[ ! -e "$tmp/build/walkbench" ] || fail "the command was built with WALKBENCH_TOOLS=OFF"
echo "test_library_alone: core and reference built with none of PLplot, cmark-gfm, LAPACKE, NLopt, MPI"
