#!/usr/bin/env bash
# walkbench set-up for a fresh Debian 12 machine (run as root, or with sudo
# available).  Idempotent: every step checks before it acts.
#
#   tools/setup.sh main      install what is missing, build, run the main job:
#                            walkbench bench (every engine against the
#                            reference, the report in bench-out/)
#   tools/setup.sh test      install what is missing, build, run every test
#   tools/setup.sh build     install what is missing and build (no run)
#
# Environment: BUILD_DIR (default build), WALKBENCH_CMAKE_ARGS (extra
# arguments to cmake's configure step, e.g. -DWALKBENCH_SANITIZE=ON or
# -DWALKBENCH_WITH_DART=OFF).
set -euo pipefail

mode=${1:-main}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
build=${BUILD_DIR:-build}
deps="$here/.deps"   # shared by every build directory of this checkout

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi

# ---- 1. Debian packages ------------------------------------------------------
packages=(build-essential cmake pkg-config dpkg-dev xz-utils
          libsundials-dev libinih-dev libcjson-dev libcmocka-dev clang
          libode-dev libccd-dev libbullet-dev g++ libmujoco-dev libsimbody-dev libdart-dev
          libdart-utils-dev libdart-utils-urdf-dev libsdformat-dev liburdfdom-dev libbox2d-dev
          libplplot-dev plplot-driver-cairo fonts-dejavu-core liblapacke-dev
          libcmark-gfm-dev libcmark-gfm-extensions-dev
          libopenmpi-dev openmpi-bin libnlopt-dev libgsl-dev
          libmujoco-samples
          python3-dev python3-numpy python3-pytest python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# ---- 2. CVODES, optimised, from Debian's own source package ---------------------
# Debian 12's libsundials binaries are compiled without optimisation
# (debian/rules passes -DCMAKE_C_FLAGS=-fcommon, which replaces the -O2 of
# the default flags; the disassembly shows -O0 code), which makes the
# reference core three times slower.  So CVODES (CVODE with forward
# sensitivities, under the same names: the reference's Floquet multipliers)
# is rebuilt here, with -O2, from the same Debian source package (sundials
# 6.4.1+dfsg1), and only its serial, dense parts; CVODE beside it (the
# reference links CVODES alone) for a build of an older checkout against
# the same prefix.  A .deps/sundials of an older checkout, built with CVODE
# alone, is rebuilt.  If Debian's sources
# cannot be had, the installed libsundials-dev (which ships CVODES) is used
# instead: everything works, only slower.
sundials_prefix="$deps/sundials"
sundials_built() {
  [ -f "$sundials_prefix/lib/cmake/sundials/SUNDIALSConfig.cmake" ] &&
    [ -f "$sundials_prefix/lib/libsundials_cvodes.a" ]
}
if ! sundials_built; then
  (
    set -e
    rm -rf "$sundials_prefix" "$deps/src/sundials-build" # a CVODE-only build's, if any
    mkdir -p "$deps/src"
    cd "$deps/src"
    if ! ls sundials-*/CMakeLists.txt >/dev/null 2>&1; then
      if ! apt-get source --download-only sundials >/dev/null 2>&1; then
        # Debian's source index is not enabled by default: enable it.
        if [ ! -f /etc/apt/sources.list.d/walkbench-deb-src.sources ]; then
          printf '%s\n' "Types: deb-src" "URIs: http://deb.debian.org/debian" \
            "Suites: bookworm" "Components: main" \
            "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" |
            $SUDO tee /etc/apt/sources.list.d/walkbench-deb-src.sources >/dev/null
        fi
        $SUDO apt-get update -qq
        apt-get source --download-only sundials >/dev/null 2>&1
      fi
      dpkg-source --no-check -x sundials_*.dsc >/dev/null
    fi
    src=$(ls -d sundials-*/ | head -n 1)
    cmake -S "$src" -B sundials-build -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_INSTALL_PREFIX="$sundials_prefix" -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
      -DBUILD_ARKODE=OFF -DBUILD_CVODE=ON -DBUILD_CVODES=ON -DBUILD_IDA=OFF -DBUILD_IDAS=OFF \
      -DBUILD_KINSOL=OFF -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
      -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_INSTALL=OFF \
      -DBUILD_FORTRAN_MODULE_INTERFACE=OFF >/dev/null
    cmake --build sundials-build -j"$(nproc)" >sundials-build.log 2>&1
    cmake --install sundials-build >>sundials-build.log 2>&1
  ) || echo "setup: could not build CVODES from Debian's sources; using the installed libsundials-dev (slower)" >&2
fi
sundials_args=()
if sundials_built; then
  sundials_args=(-DSUNDIALS_DIR="$sundials_prefix/lib/cmake/sundials")
else
  # Simbody needs the static CVODES (CMakeLists.txt refuses it otherwise)
  echo "setup: without the static CVODES the Simbody engines are left out" >&2
  sundials_args=(-DWALKBENCH_WITH_SIMBODY=OFF)
fi

# ---- 3. build -------------------------------------------------------------------
# shellcheck disable=SC2086
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${sundials_args[@]}" ${WALKBENCH_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)"

# ---- 4. run ---------------------------------------------------------------------
case "$mode" in
  main)  "$build/walkbench" bench --out bench-out ;;
  test)  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" ;;
  build) ;;
  *) echo "usage: tools/setup.sh main|test|build" >&2; exit 2 ;;
esac
