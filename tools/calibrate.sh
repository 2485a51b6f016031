#!/usr/bin/env bash
# Regenerates the calibrations `walkbench bench` runs by default
# (scenarios/calibrated/ENGINE.json): `walkbench calibrate` on Tables I and
# II at each native-fixed mode's default dt, for every native-fixed mode the
# build has (or the ones named).  The default objective, except for
# ode-native-fixed: there the step length and the peak normal force alone,
# each relative to its error at the static-penetration settings on Table I
# (-3.20 % and -43.73 %: weights 1/e0^2, 187 to 1) -- the measure of the bar a calibrated ODE contact must meet
# (both errors at most half the static-penetration ones).
# From the same start the default objective's local search stops at a worse
# point of its own objective (Table I S 0.0200 against this fit's 0.0142;
# docs/studies.md), so this is also the better fit by the default measure.
#
#   tools/calibrate.sh [ENGINE...]      (after tools/setup.sh build)
#
# Environment: BUILD_DIR (default build), JOBS (default: the cores).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
wb="$here/${BUILD_DIR:-build}/walkbench"
[ -x "$wb" ] || { echo "calibrate.sh: no $wb; run tools/setup.sh build first" >&2; exit 2; }
engines=("$@")
if [ ${#engines[@]} -eq 0 ]; then
  # every native-fixed mode with a calibrated parameter ('walkbench engines')
  mapfile -t engines < <("$wb" engines | awk '/^[^ ]/ { name = ($3 == "native-fixed") ? $1 : "" }
    name != "" && /calibrated within/ { print name; name = "" }')
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$here/scenarios/calibrated"
for e in "${engines[@]}"; do
  echo "calibrate.sh: $e" >&2
  extra=()
  [ "$e" = ode-native-fixed ] && extra=(--weights length=187,normal=1,period=0,friction=0)
  "$wb" calibrate --engine "$e" "${extra[@]}" --jobs "${JOBS:-$(nproc)}" --out "$work/$e"
  cp "$work/$e/calibrate.json" "$here/scenarios/calibrated/$e.json"
done
