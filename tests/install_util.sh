# shellcheck shell=bash
# What test_install.sh and test_library_alone.sh check of an installed
# walkbench, sourced by both (each defines fail()).

# wb_has_engine WALKBENCH MODE: the command WALKBENCH has the engine mode
# MODE.  Its list is read whole first: `walkbench engines | grep -q` under
# pipefail is false most times when it is true, grep leaving at its first
# match and walkbench then writing the rest of its 22 kB into a closed pipe
# (SIGPIPE, status 141).
wb_has_engine() {
  local list
  list=$("$1" engines) || fail "$1 engines failed"
  grep -q "^$2 " <<< "$list"
}

# wb_static_cvode SUNDIALS_DIR: prints the prefix of the SUNDIALS whose CMake
# package is SUNDIALS_DIR (PREFIX/lib/cmake/sundials) when its CVODE is
# static only, as tools/setup.sh builds it -- walkbench then binds CVODE
# into its reference core (cmake/dependencies.cmake) -- and nothing for a
# shared one (Debian's, which the installed package names, as it should).
wb_static_cvode() {
  local lib
  lib=$(cd "$1/../.." && pwd) || return 0
  if [ -e "$lib/libsundials_cvodes.a" ] && ! compgen -G "$lib/libsundials_cvodes.so*" >/dev/null; then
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

# wb_walk_example PREFIX LIBDIR SOURCE_DIR OUT PROG FORMAT MODE SETTINGS DT:
# when the example's CMake build (OUT/cmake, wb_example) made PROG (its
# library was found) and the installed command has MODE, the installed
# command exports Table I's walker as FORMAT for MODE (with SETTINGS, a
# path under the installed scenarios, or ""); PROG -- the file, the rule
# from the installed core, the library's own stepper -- built by CMake and
# by pkg-config, walks it 20 s with the same step length and period, to the
# bit, as the installed `walkbench run` of that mode and settings, and, as
# the bench classifies an engine's gait, as the bench's row of the mode at
# its dt DT (the calibrated row with SETTINGS) -- the same model read back
# from the same numbers, stepped by the same calls, measured by the same
# run loop.
wb_walk_example() {
  local prefix=$1 libdir=$2 src=$3 out=$4 prog=$5 format=$6 mode=$7 settings=$8
  local wb=$prefix/bin/walkbench sc=$prefix/share/walkbench/scenarios/table1.ini
  if [ ! -x "$out/cmake/$prog" ] || ! wb_has_engine "$wb" "$mode"; then
    echo "wb_walk_example: no $mode in this build: $prog not run"
    return 1
  fi
  local set=()
  [ -z "$settings" ] || set=(--settings "$prefix/share/walkbench/scenarios/$settings")
  "$wb" export table1 --format "$format" --engine "$mode" "${set[@]}" --out "$out/$prog.$format" \
    2> "$out/$prog-export.err" || fail "export: $(cat "$out/$prog-export.err")"
  PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" make -s -C "$out/pc" -f "$src/examples/Makefile" "$prog" \
    > "$out/pc-$prog.log" 2>&1 || { cat "$out/pc-$prog.log" >&2; fail "$prog does not build by pkg-config"; }
  "$out/cmake/$prog" "$out/$prog.$format" "$sc" 20 > "$out/$prog-cmake.txt" || fail "$prog: $(cat "$out/$prog-cmake.txt")"
  "$out/pc/$prog" "$out/$prog.$format" "$sc" 20 > "$out/$prog-pc.txt" || fail "$prog (pc): $(cat "$out/$prog-pc.txt")"
  cmp -s "$out/$prog-cmake.txt" "$out/$prog-pc.txt" || fail "$prog differs by pkg-config"
  "$wb" run table1 --engine "$mode" "${set[@]}" --time 20 --json > "$out/$prog-run.json"
  local k a b
  for k in step_length_m step_period_s; do
    a=$(awk -v k="$k" '$1 == k { print $2 }' "$out/$prog-cmake.txt")
    b=$(sed -n "s/^[[:space:]]*\"$k\":[[:space:]]*\([^,]*\),*$/\1/p" "$out/$prog-run.json" | head -1)
    [ -n "$a" ] && [ "$a" = "$b" ] || fail "$prog's $k $a is not walkbench run --engine $mode's $b"
  done
  # the bench's row of the mode at dt (its calibrated row when SETTINGS is
  # a calibration: the installed ones run by default): the same gait
  # classified as the bench classifies an engine's
  local dt=$9 calibrated=0
  [ -z "$settings" ] || calibrated=1
  "$wb" bench table1 --engines "$mode" --dt "$dt" --time 20 --retime 0 --jobs 2 --out "$out/$prog-bench" \
    2> "$out/$prog-bench.err" || fail "bench: $(cat "$out/$prog-bench.err")"
  local row
  row=$(awk -F, -v m="$mode" -v dt="$dt" -v c="$calibrated" '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    $col["engine"] == m && $col["dt_s"] + 0 == dt + 0 && $col["calibrated"] == c {
      print $col["step_length_m"], $col["step_period_s"] }' "$out/$prog-bench/results.csv")
  for k in 1 2; do
    local name=(bench_step_length_m bench_step_period_s)
    a=$(awk -v k="${name[$((k - 1))]}" '$1 == k { print $2 }' "$out/$prog-cmake.txt")
    b=$(echo "$row" | awk -v k="$k" '{ print $k }')
    [ -n "$a" ] && awk -v a="$a" -v b="$b" 'BEGIN { exit !(a == b) }' ||
      fail "$prog's ${name[$((k - 1))]} $a is not the bench row's $b ($mode at $dt, calibrated $calibrated)"
  done
  echo "wb_walk_example: $prog equals walkbench run --engine $mode, and its bench row, to the bit: $(tr '\n' ' ' < "$out/$prog-cmake.txt")"
}

# wb_file_examples PREFIX LIBDIR SOURCE_DIR OUT: the exported MJCF walked by
# mujoco_walk (the calibrated mujoco-native-fixed of Table I) and the
# exported URDF by dart_walk (dart-forced), each where its library is built;
# and MuJoCo's own mujoco-testspeed (Debian's libmujoco-samples: a plain
# mj_loadXML + mj_step loop written by others) loads and steps the MJCF and
# counts its 4 degrees of freedom.
wb_file_examples() {
  local prefix=$1 libdir=$2 src=$3 out=$4
  if wb_walk_example "$prefix" "$libdir" "$src" "$out" mujoco_walk mjcf mujoco-native-fixed \
       calibrated/mujoco-native-fixed.json 1e-4; then
    command -v mujoco-testspeed > /dev/null ||
      fail "mujoco-testspeed (libmujoco-samples) is not installed: tools/setup.sh installs it"
    (cd "$out" && mujoco-testspeed mujoco_walk.mjcf 2000 1 0.01 > testspeed.txt 2>&1) ||
      fail "mujoco-testspeed cannot run the exported file: $(cat "$out/testspeed.txt")"
    grep -Eq 'Degrees of freedom *: *4$' "$out/testspeed.txt" || fail "mujoco-testspeed: $(cat "$out/testspeed.txt")"
  fi
  wb_walk_example "$prefix" "$libdir" "$src" "$out" dart_walk urdf dart-forced "" 1e-4 || true
}

# wb_python_package PREFIX SOURCE_DIR BUILD_DIR OBJECTS PYTHON OUT: the
# installed Python package (PREFIX/lib/python3.X/dist-packages/walkbench)
# as a new user runs it: its pure-Python files are the source's, byte for
# byte (and no other), its files name neither tree (wb_names_none, object
# code as OBJECTS says), and in the empty directory OUT/cwd, with only its
# site-packages on PYTHONPATH and nothing else of the environment (the
# sanitizers' runtime preloaded when the module links it, as ctest's
# python tests do), the issue's line
#   import walkbench as wb; r = wb.run(wb.scenario('table1'), engine=E, time=5)
#   print(r.step_length_m, r.trajectory['t_s'].shape)
# (the trajectory's columns are trajectory.csv's: 't_s', not the issue's
# 't') prints the step length of the installed `walkbench run table1
# --engine E --time 5 --json`, to the bit, and as many samples as its
# trajectory.csv has rows; E is ode-implicit when built, else the
# reference.  The package imported is PREFIX's, the scenario it ran
# PREFIX's.
wb_python_package() {
  local prefix=$1 src=$2 build=$3 objects=$4 python=$5 out=$6 wb=$1/bin/walkbench
  local pkgs=("$prefix"/lib/python3*/dist-packages/walkbench)
  if [ ! -d "${pkgs[0]}" ] || [ ${#pkgs[@]} -ne 1 ]; then
    fail "the build has the Python package but it is not installed once in $prefix/lib/python3*/dist-packages: ${pkgs[*]}"
  fi
  local pkg=${pkgs[0]} site f so
  site=$(dirname "$pkg")
  for f in "$src"/python/walkbench/*.py; do
    cmp -s "$f" "$pkg/${f##*/}" || fail "the installed ${f##*/} is not the source's python/walkbench/${f##*/}"
  done
  for f in "$pkg"/*.py; do
    [ "${f##*/}" = _layout.py ] || [ -e "$src/python/walkbench/${f##*/}" ] ||
      fail "the installed package has ${f##*/}, which the source has not"
  done
  so=$(compgen -G "$pkg/_walkbench.*.so") || fail "no _walkbench module installed in $pkg"
  [ -s "$pkg/_layout.py" ] || fail "no _layout.py installed in $pkg"
  mkdir -p "$out"
  wb_names_none "$pkg" "$out/names" "$objects" "$src" "$build"

  mkdir -p "$out/cwd" "$out/home"
  local asan env
  asan=$(ldd "$so" | awk '$1 ~ /^libasan\.so/ { print $3 }')
  env=(env -i "PATH=/usr/bin:/bin" "HOME=$out/home" "PYTHONPATH=$site")
  [ -z "$asan" ] || env+=("LD_PRELOAD=$asan" "ASAN_OPTIONS=detect_leaks=0")
  local engine=reference
  if wb_has_engine "$wb" ode-implicit; then engine=ode-implicit; fi
  (cd "$out/cwd" && "${env[@]}" "$python" -c "import walkbench as wb; r = wb.run(wb.scenario('table1'), engine='$engine', time=5); print(r.step_length_m, r.trajectory['t_s'].shape)") \
    > "$out/line.txt" 2> "$out/line.err" || fail "the issue's line failed: $(cat "$out/line.err")"
  [ ! -s "$out/line.err" ] || fail "the issue's line wrote to stderr: $(cat "$out/line.err")"
  [ -z "$(ls -A "$out/cwd")" ] || fail "the issue's line left files in its directory: $(ls -A "$out/cwd")"
  (cd "$out/cwd" && "${env[@]}" "$python" -c "import walkbench as wb; d = wb.scenario('table1')
print(wb.__file__); print(wb._walkbench.__file__); print(d.name)") > "$out/where.txt" 2>&1 ||
    fail "the package: $(cat "$out/where.txt")"
  (cd "$out" && "$wb" run table1 --engine "$engine" --time 5 --json --out run-out > run.json 2> run.err) ||
    fail "walkbench run --engine $engine: $(cat "$out/run.err")"
  # compared as floats parsed from both, and the places everything came from
  "$python" - "$out/line.txt" "$out/run.json" "$out/run-out/trajectory.csv" "$out/where.txt" "$prefix" "$pkg" "$engine" <<'PY' ||
import json, os, sys
line, run, traj, where, prefix, pkg, engine = sys.argv[1:]
words = open(line).read().split(None, 1)
got, shape = float(words[0]), words[1].strip()
j = json.load(open(run))
if got != j["step_length_m"]:
    sys.exit(f"the package's step length {got!r} is not walkbench run --engine {engine} --json's {j['step_length_m']!r}")
if not (j["steps"] > 2 and not j["fell"] and j["step_length_m"] > 0.1):
    sys.exit(f"walkbench run --engine {engine} did not walk: {j['steps']} steps, fell {j['fell']}")
with open(traj) as f:
    rows = sum(1 for _ in f) - 1
if shape != f"({rows},)":
    sys.exit(f"the package's trajectory['t_s'].shape {shape} is not trajectory.csv's ({rows},)")
init, module, scenario = open(where).read().split("\n")[:3]
scenarios = os.path.join(prefix, "share", "walkbench", "scenarios")
for what, path, under in (("walkbench", init, pkg), ("walkbench._walkbench", module, pkg),
                          ("wb.scenario('table1')", scenario, scenarios)):
    if os.path.commonpath([os.path.realpath(path), os.path.realpath(under)]) != os.path.realpath(under):
        sys.exit(f"{what} is {path}, not under {under}")
if os.path.realpath(scenario) != os.path.realpath(j["scenario"]):
    sys.exit(f"wb.scenario('table1') is {scenario}, walkbench run's {j['scenario']}")
PY
    fail "the installed package (see above)"
  echo "wb_python_package: the installed package's $engine run, from an empty directory, is walkbench run's: $(cat "$out/line.txt")"
}
