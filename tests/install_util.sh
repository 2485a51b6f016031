# shellcheck shell=bash
# What test_install.sh and test_library_alone.sh check of an installed
# walkbench, sourced by both (each defines fail()).

# wb_static_cvode SUNDIALS_DIR: prints the prefix of the SUNDIALS whose CMake
# package is SUNDIALS_DIR (PREFIX/lib/cmake/sundials) when its CVODE is
# static only, as tools/setup.sh builds it -- walkbench then binds CVODE
# into its reference core (cmake/dependencies.cmake) -- and nothing for a
# shared one (Debian's, which the installed package names, as it should).
wb_static_cvode() {
  local lib
  lib=$(cd "$1/../.." && pwd) || return 0
  if [ -e "$lib/libsundials_cvode.a" ] && ! compgen -G "$lib/libsundials_cvode.so*" >/dev/null; then
    (cd "$lib/.." && pwd)
  fi
}

# wb_names_none PREFIX WORK OBJECTS PATH...: no file installed under PREFIX
# names any PATH (the source tree, the build tree, CVODE's build): deleting
# or moving them must break nothing built against the prefix.  Object code
# (ELF files, archives) is checked without its debug information when
# OBJECTS is "stripped" (a copy in WORK is stripped of it: it names the
# sources on purpose, for a debugger), and left aside when it is
# "sanitized": the sanitizers' reports name the sources from the code
# itself (GCC's -f*-prefix-map do not reach them), which is no link to the
# tree either.
wb_names_none() {
  local prefix=$1 work=$2 objects=$3 f p
  shift 3
  rm -rf "$work"
  cp -a "$prefix" "$work"
  while IFS= read -r -d '' f; do
    case $(head -c 4 "$f" | od -An -c | tr -d ' ') in
      177ELF|'!<ar')
        case $objects in
          stripped) strip --strip-debug "$f" ;;
          sanitized) rm "$f" ;;
          *) fail "wb_names_none: OBJECTS is stripped or sanitized, not '$objects'" ;;
        esac ;;
    esac
  done < <(find "$work" -type f -print0)
  for p in "$@"; do
    grep -r -l -F -- "$p" "$work" | sed "s|^$work/|  |; s|\$| names $p|" || true
  done > "$work.names"
  rm -rf "$work"
  [ ! -s "$work.names" ] || fail "installed files name the trees they were built from:"$'\n'"$(cat "$work.names")"
}

# wb_example PREFIX LIBDIR SOURCE_DIR CMAKE OUT: the example (examples/)
# built against the prefix by its CMake package (OUT/cmake) and by
# pkg-config (OUT/pc), each run: both print the reference's walk of Table I
# (2 heel strikes in 1 s, as `walkbench run table1 --time 1` counts them),
# and the same.
wb_example() {
  local prefix=$1 libdir=$2 src=$3 cmake=$4 out=$5
  mkdir -p "$out/pc"
  "$cmake" -S "$src/examples" -B "$out/cmake" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
    > "$out/cmake.log" 2>&1 || { cat "$out/cmake.log" >&2; fail "the example: find_package(walkbench) failed"; }
  "$cmake" --build "$out/cmake" > "$out/cmake-build.log" 2>&1 ||
    { cat "$out/cmake-build.log" >&2; fail "the example does not build by the CMake package"; }
  PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" make -s -C "$out/pc" -f "$src/examples/Makefile" \
    > "$out/pc-build.log" 2>&1 || { cat "$out/pc-build.log" >&2; fail "the example does not build by pkg-config"; }
  "$out/cmake/walkbench_example" > "$out/cmake.txt" || fail "the example (CMake) failed: $(cat "$out/cmake.txt")"
  "$out/pc/walkbench_example" > "$out/pc.txt" || fail "the example (pkg-config) failed: $(cat "$out/pc.txt")"
  grep -q '^reference: 1.000 s simulated, 2 heel strikes, walking' "$out/cmake.txt" ||
    fail "example: $(cat "$out/cmake.txt")"
  cmp -s "$out/cmake.txt" "$out/pc.txt" || fail "the example differs by pkg-config: $(cat "$out/pc.txt")"
}

# wb_mujoco_example PREFIX LIBDIR SOURCE_DIR OUT: when the example's CMake
# build (OUT/cmake, wb_example) found MuJoCo, the installed command exports
# Table I's calibrated mujoco-native-fixed walker as MJCF; mujoco_walk --
# the file, the rule from the installed core, mj_step -- built by CMake and
# by pkg-config, walks it 20 s with the same step length and period, to
# the bit, as the installed `walkbench run` of that mode and settings (the
# same model compiled from the same numbers, stepped by the same mj_step,
# measured by the same run loop); MuJoCo's own mujoco-testspeed (Debian's
# libmujoco-samples: a plain mj_loadXML + mj_step loop written by others)
# loads and steps it, and counts its 4 degrees of freedom.
wb_mujoco_example() {
  local prefix=$1 libdir=$2 src=$3 out=$4
  local wb=$prefix/bin/walkbench
  if [ ! -x "$out/cmake/mujoco_walk" ] || ! "$wb" engines | grep -q '^mujoco-native-fixed '; then
    echo "wb_mujoco_example: no MuJoCo in this build: not run"
    return 0
  fi cal=$prefix/share/walkbench/scenarios/calibrated/mujoco-native-fixed.json
  local sc=$prefix/share/walkbench/scenarios/table1.ini
  "$wb" export table1 --format mjcf --engine mujoco-native-fixed --settings "$cal" --out "$out/w.xml" \
    2> "$out/export.err" || fail "export: $(cat "$out/export.err")"
  PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" make -s -C "$out/pc" -f "$src/examples/Makefile" mujoco_walk \
    > "$out/pc-mj.log" 2>&1 || { cat "$out/pc-mj.log" >&2; fail "mujoco_walk does not build by pkg-config"; }
  "$out/cmake/mujoco_walk" "$out/w.xml" "$sc" 20 > "$out/mj-cmake.txt" || fail "mujoco_walk: $(cat "$out/mj-cmake.txt")"
  "$out/pc/mujoco_walk" "$out/w.xml" "$sc" 20 > "$out/mj-pc.txt" || fail "mujoco_walk (pc): $(cat "$out/mj-pc.txt")"
  cmp -s "$out/mj-cmake.txt" "$out/mj-pc.txt" || fail "mujoco_walk differs by pkg-config"
  "$wb" run table1 --engine mujoco-native-fixed --settings "$cal" --time 20 --json > "$out/run.json"
  local k
  for k in step_length_m step_period_s; do
    local a b
    a=$(awk -v k="$k" '$1 == k { print $2 }' "$out/mj-cmake.txt")
    b=$(sed -n "s/^[[:space:]]*\"$k\":[[:space:]]*\([^,]*\),*$/\1/p" "$out/run.json" | head -1)
    [ -n "$a" ] && [ "$a" = "$b" ] || fail "mujoco_walk's $k $a is not walkbench run's $b"
  done
  if command -v mujoco-testspeed > /dev/null; then
    (cd "$out" && mujoco-testspeed w.xml 2000 1 0.01 > testspeed.txt 2>&1) ||
      fail "mujoco-testspeed cannot run the exported file: $(cat "$out/testspeed.txt")"
    grep -Eq 'Degrees of freedom *: *4$' "$out/testspeed.txt" || fail "mujoco-testspeed: $(cat "$out/testspeed.txt")"
  else
    fail "mujoco-testspeed (libmujoco-samples) is not installed: tools/setup.sh installs it"
  fi
  echo "wb_mujoco_example: mujoco_walk equals walkbench run to the bit: $(tr '\n' ' ' < "$out/mj-cmake.txt")"
}
