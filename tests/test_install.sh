#!/usr/bin/env bash
# test_install: `cmake --install` into a temporary prefix P, then, from an
# empty temporary directory, the installed P/bin/walkbench finds its
# scenarios by name (run table1, scenarios), runs a reduced bench and a
# reduced paper (WALKBENCH_PAPER_QUICK) whose HTML reports render
# (check_html), and the examples (examples/) build against the installed
# package with find_package and with pkg-config, and run (the exported
# MJCF walked by MuJoCo, the URDF by DART: wb_file_examples).  No installed
# file names the source tree, the build tree or a static CVODE's directory
# (the installed package with those moved away: test_library_alone.sh,
# which has a build and a CVODE of its own to move); OBJECTS says how object
# code is checked (install_util.sh: "sanitized" for a sanitized build).
# PYTHON is the python3 the package is built for, or "none" when the build
# has no Python package (WALKBENCH_PYTHON off): with one, the installed
# package is used as a new user would (wb_python_package below).
#
# usage: test_install.sh BUILD_DIR SOURCE_DIR LIBDIR CMAKE CHECK_HTML SUNDIALS_DIR OBJECTS PYTHON
set -euo pipefail
build=$1 src=$2 libdir=$3 cmake=$4 check_html=$5 sundials=$6 objects=$7 python=$8
tmp=$(mktemp -d /tmp/wb_test_install_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
P=$tmp/prefix
fail() { echo "test_install: $*" >&2; exit 1; }
# shellcheck source=tests/install_util.sh
. "$(dirname "${BASH_SOURCE[0]}")/install_util.sh"

"$cmake" --install "$build" --prefix "$P" >/dev/null
for f in bin/walkbench share/walkbench/scenarios/table1.ini share/walkbench/scenarios/table2.ini \
         share/walkbench/scenarios/garcia.ini share/doc/walkbench/README.md share/doc/walkbench/docs/model.md \
         include/walkbench/law.h include/walkbench/desc.h include/walkbench/reference.h \
         "$libdir/libwalkbench_core.a" "$libdir/libwalkbench_reference.a" \
         "$libdir/cmake/walkbench/walkbenchConfig.cmake" "$libdir/pkgconfig/walkbench.pc" \
         "$libdir/pkgconfig/walkbench-reference.pc"; do
  [ -e "$P/$f" ] || fail "$f not installed"
done
cvode=$(wb_static_cvode "$sundials")
wb_names_none "$P" "$tmp/names" "$objects" "$src" "$build" ${cvode:+"$cvode"}

# ---- the installed command, from an empty directory ----------------------------
mkdir "$tmp/cwd"
cd "$tmp/cwd"
wb=$P/bin/walkbench
"$wb" scenarios > scenarios.txt
grep -q "^table1 .*$P/share/walkbench/scenarios/table1.ini" scenarios.txt || fail "scenarios: $(cat scenarios.txt)"
grep -q "Table I of Qi, Wang & Li" scenarios.txt || fail "scenarios: no description"
"$wb" run table1 --time 1 --json > run.json
grep -q '"steps":	2' run.json || fail "run table1: $(head -c 300 run.json)"
"$wb" run table1.ini --time 0.2 > /dev/null
if "$wb" run table9 2> err.txt; then fail "run table9 succeeded"; fi
grep -q "no scenario 'table9'" err.txt || fail "run table9: $(cat err.txt)"
# a reduced bench: 2 s, one engine besides the reference
engines=reference
if wb_has_engine "$wb" ode-forced; then engines=ode-forced; fi
"$wb" bench --time 2 --engines "$engines" --jobs 2 2> bench.err || fail "bench: $(cat bench.err)"
[ -s bench-out/report.html ] && [ -s bench-out/report.md ] || fail "bench wrote no report"
grep -q '^## table2' bench-out/report.md || fail "bench: no table2 in its report"
# the installed calibrations, run by default when their engine is in the bench
if wb_has_engine "$wb" ode-native-fixed; then
  [ -s "$P/share/walkbench/scenarios/calibrated/ode-native-fixed.json" ] || fail "no installed calibration"
  "$wb" bench table1 --time 2 --engines ode-native-fixed --dt 5e-4 --jobs 2 --out cal-out 2> cal.err ||
    fail "bench with calibrations: $(cat cal.err)"
  grep -q '^| table1 | ode-native-fixed | kp = .*(ode-native-fixed.json) |' cal-out/report.md ||
    fail "bench: the installed calibration is not in its report"
fi
# a reduced paper
WALKBENCH_PAPER_QUICK=1 "$wb" paper --jobs 2 2> paper.err || fail "paper: $(cat paper.err)"
[ -s paper-out/paper.html ] && [ -s paper-out/paper.json ] || fail "paper wrote no report"
"$check_html" bench-out/report.html paper-out/paper.html

# ---- the Python package, as a new user runs it ----------------------------------
# The issue's line (with trajectory.csv's column name, t_s) in an empty
# directory, P's site-packages the only path given, nothing else of the
# environment: the step length the installed command prints, exactly; the
# package is P's, finds P's scenarios, and names neither tree.
if [ "$python" != none ]; then
  wb_python_package "$P" "$src" "$build" "$objects" "$python" "$tmp/py"
elif compgen -G "$P/lib/python3*/dist-packages/walkbench" > /dev/null; then
  fail "a Python package is installed, but the test was given no python3 (PYTHON none)"
fi

# ---- the example against the installed package ---------------------------------
wb_example "$P" "$libdir" "$src" "$cmake" "$tmp/ex"
wb_file_examples "$P" "$libdir" "$src" "$tmp/ex"
echo "test_install: installed into $P, ran from $tmp/cwd, built the example both ways: passed"
