#!/usr/bin/env bash
# test_library_alone: the library -- core/ and the reference core -- as a
# user builds and installs it.
#
# 1. It is configured and built from this source tree with every engine
#    family, the tools and the tests off, while CMake can find none of the
#    tools' libraries: a pkg-config that knows no PLplot, cmark-gfm,
#    LAPACKE, NLopt or MPI, and MPI's package disabled (a REQUIRED find of
#    any of them would then fail the configuration).  Both libraries must
#    come out, and the configuration must not have asked for any of those.
# 2. It is installed, and the installed package needs nothing of what it
#    was built from: its build tree and the CVODE it was built with (the
#    static one tools/setup.sh builds into the checkout's .deps) are moved
#    away, and so is the prefix itself; no installed file names them or the
#    source tree; each installed header compiles alone; the static
#    libraries link into a shared object (they are position-independent);
#    the example (examples/) builds against the moved prefix by its CMake
#    package and by pkg-config and runs, needing no SUNDIALS library (CVODE
#    is inside libwalkbench_reference.a).  With a shared CVODE (Debian's,
#    tools/setup.sh's fallback) the package names it, as it should: it is
#    not moved, and the example links it.
#
# This build is the test's own, against its own copy of CVODE (2.7 MB), so
# that moving them disturbs nothing: the CI runs the suite under ctest -j
# in build/, build-asan/ and build-reference/, all against the clone's one
# .deps/sundials, and moving that (or a build tree) away would break the
# tests running beside this one.  It costs no build besides the one part 1
# makes anyway.
#
# usage: test_library_alone.sh SOURCE_DIR CMAKE SUNDIALS_DIR C_COMPILER CXX_COMPILER [C_COMPILER_LAUNCHER]
set -euo pipefail
src=$1 cmake=$2 sundials=$3 cc=$4 cxx=$5 launcher=${6:-}
tmp=$(mktemp -d /tmp/wb_test_library_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_library_alone: $*" >&2; exit 1; }
# shellcheck source=tests/install_util.sh
. "$(dirname "${BASH_SOURCE[0]}")/install_util.sh"

# CVODE: a copy of a static one (its CMake package is relocatable)
cvode=$(wb_static_cvode "$sundials")
if [ -n "$cvode" ]; then
  cp -a "$cvode" "$tmp/cvode"
  sundials=$tmp/cvode/${sundials#"$cvode"/}
  [ -f "$sundials/SUNDIALSConfig.cmake" ] || fail "no SUNDIALSConfig.cmake in the copy of $cvode ($sundials)"
fi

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
  -DCMAKE_INSTALL_LIBDIR=lib ${launcher:+-DCMAKE_C_COMPILER_LAUNCHER="$launcher"} \
  > "$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log" >&2; fail "the library alone does not configure"; }
if grep -i 'hidden by test_library_alone' "$tmp/configure.log"; then fail "the configuration asked for a tool's library"; fi
"$cmake" --build "$tmp/build" -j2 > "$tmp/build.log" 2>&1 || { tail -30 "$tmp/build.log" >&2; fail "the library alone does not build"; }
for lib in core/libwalkbench_core.a engines/libwalkbench_reference.a; do
  [ -s "$tmp/build/$lib" ] || fail "$lib not built"
done
[ ! -e "$tmp/build/walkbench" ] || fail "the command was built with WALKBENCH_TOOLS=OFF"

# ---- 2. installed, and what it was built from moved away -------------------------
"$cmake" --install "$tmp/build" --prefix "$tmp/prefix" > "$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }
mv "$tmp/build" "$tmp/build.gone"
gone=("$src" "$tmp/build")
if [ -n "$cvode" ]; then
  mv "$tmp/cvode" "$tmp/cvode.gone"
  gone+=("$tmp/cvode")
  [ -s "$tmp/prefix/share/doc/walkbench/sundials/LICENSE" ] || fail "CVODE is installed without SUNDIALS's LICENSE"
fi
mv "$tmp/prefix" "$tmp/P"
P=$tmp/P
wb_names_none "$P" "$tmp/names" stripped "${gone[@]}" "$tmp/prefix"
read -r -a cflags <<< "$(PKG_CONFIG_PATH="$P/lib/pkgconfig" pkg-config --cflags walkbench-reference)"
for h in "$P"/include/walkbench/*.h; do
  echo "#include <walkbench/${h##*/}>" | "$cc" -std=c11 -Wall -Wextra -Werror -fsyntax-only "${cflags[@]}" -x c - ||
    fail "the installed ${h##*/} does not compile alone"
done
"$cc" -shared -o "$tmp/plugin.so" -Wl,--whole-archive "$P/lib/libwalkbench_reference.a" "$P/lib/libwalkbench_core.a" \
  -Wl,--no-whole-archive 2> "$tmp/plugin.log" ||
  { cat "$tmp/plugin.log" >&2; fail "the installed libraries do not link into a shared object"; }
wb_example "$P" lib "$src" "$cmake" "$tmp/ex"
for ex in "$tmp/ex/cmake/walkbench_example" "$tmp/ex/pc/walkbench_example"; do
  needs=$(readelf -d "$ex" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')
  case $needs in
    *libsundials*) [ -z "$cvode" ] || fail "${ex#"$tmp"/} needs a SUNDIALS library ($needs): not the CVODE it was built with" ;;
    *) [ -n "$cvode" ] || fail "${ex#"$tmp"/} needs no SUNDIALS library ($needs), yet CVODE is $sundials's shared one" ;;
  esac
done
echo "test_library_alone: core and reference built with none of PLplot, cmark-gfm, LAPACKE, NLopt, MPI;" \
  "installed, used with its build${cvode:+ and CVODE} moved away"
