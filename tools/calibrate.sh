#!/usr/bin/env bash
# Regenerates the calibrations `walkbench bench` runs by default
# (scenarios/calibrated/ENGINE.json): `walkbench calibrate` on Tables I and
# II at each native-fixed mode's default dt, default objective, for every
# native-fixed mode the build has (or the ones named).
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
  "$wb" calibrate --engine "$e" --jobs "${JOBS:-$(nproc)}" --out "$work/$e"
  cp "$work/$e/calibrate.json" "$here/scenarios/calibrated/$e.json"
done
