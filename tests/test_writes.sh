#!/usr/bin/env bash
# test_writes: every output is written to the end or not at all (issue 20).
#
# Each kind of output -- the trajectory, a report, a plot, the animation,
# the journal and its plan, calibration output, stdout -- is aimed at by a
# tmpfs that has room for every file the command writes before it and for
# half of it (the sizes from an unconstrained run of the same command,
# rounded to tmpfs's 4 KiB pages; a target of three pages or more, so that
# a few bytes more or less in the files before it, which hold wall times,
# cannot move the failure onto another file).  The command must exit 1 with
# "FILE: cannot write: No space left on device" (the journal: "cannot
# append"), leave no temporary (*.tmp*) and no pool folder (.work.*), and
# leave exactly the files written before the target, each complete (it ends
# as its kind ends: PNG's IEND chunk, </svg>, </html>, a JSON object's
# brace, a newline; a CSV or Markdown file has the reference run's number
# of lines).  Before the fix a full disk renamed truncated plots into place
# and exited 0.  Besides: stdout on /dev/full exits 1 naming stdout and the
# reason; a directory where an output goes ("Is a directory") exits 1 with
# no temporary left; `run --out` ended by SIGTERM or SIGINT leaves no
# trajectory.csv.tmp.* (before the fix, tens of MB of one).
#
# The tmpfs mounts need a mount namespace: the script re-runs itself under
# `unshare --user --map-root-user --mount` (a user and mount namespace of
# its own, which an unprivileged user may make on Debian 12 and most
# Linux systems; its mounts vanish with it, whatever happens), or, where
# user namespaces are disabled, under `unshare --mount` when it is root.
# If neither can be made the test FAILS saying so: a check not run is
# never a pass.
#
# usage: test_writes.sh WALKBENCH
set -uo pipefail
wb=$1

if [ -z "${WB_TEST_WRITES_NS:-}" ]; then
  export WB_TEST_WRITES_NS=1
  if unshare --user --map-root-user --mount true 2>/dev/null; then
    exec unshare --user --map-root-user --mount bash "$0" "$@"
  elif [ "$(id -u)" = 0 ] && unshare --mount true 2>/dev/null; then
    exec unshare --mount bash "$0" "$@"
  fi
  echo "test_writes: FAIL: cannot make a mount namespace (unshare --user --map-root-user --mount," \
       "or unshare --mount as root) to mount the small tmpfs the checks need" >&2
  exit 1
fi

tmp=$(mktemp -d /tmp/wb_test_writes_XXXXXX)
cleanup() {
  grep -o " $tmp/[^ ]*" /proc/self/mounts | sort -r | while read -r m; do umount "$m"; done
  rm -rf "$tmp"
}
trap cleanup EXIT
failures=0 passes=0 nmounts=0 f0=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# begin: a case starts; pass WHAT: it passed if it failed nothing
begin() { f0=$failures; }
pass() { [ "$failures" != "$f0" ] || { echo "ok: $*"; passes=$((passes + 1)); }; }
pages() { echo $(( ($1 + 4095) / 4096 )); }
# clean NAME: the last command's stderr has no sanitizer's report (under
# -DWALKBENCH_SANITIZE=ON; AddressSanitizer's exit status is 1 too)
clean() { ! grep -qE "Sanitizer|runtime error:" "$tmp/stderr" || fail "$1: $(grep -m3 -E "Sanitizer|runtime error:" "$tmp/stderr")"; }
size() { stat -c %s "$1"; }

# mount_tmpfs PAGES: a new tmpfs of PAGES 4 KiB pages, at $mnt
mount_tmpfs() {
  mnt=$tmp/m$((nmounts += 1))
  mkdir -p "$mnt"
  mount -t tmpfs -o size=$(( $1 * 4 ))k tmpfs "$mnt" || { echo "FAIL: cannot mount a tmpfs at $mnt"; exit 1; }
}

# complete FILE REF: FILE ends as its kind ends; a CSV or Markdown file
# has as many lines as REF, the same file of the unconstrained run
complete() {
  case "$1" in
    *.png) [ "$(tail -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] ;;
    *.svg) [ "$(tail -c 7 "$1")" = "</svg>" ] ;;
    *.html) [ "$(tail -c 8 "$1")" = "</html>" ] ;;
    *.json) [ "$(tail -c 2 "$1" | tr -d '\n' | tail -c 1)" = "}" ] ;;
    *.csv | *.md) [ "$(tail -c 1 "$1" | od -An -tx1 | tr -d ' \n')" = 0a ] &&
      [ "$(wc -l < "$1")" = "$(wc -l < "$2")" ] ;;
    *) [ "$(tail -c 1 "$1" | od -An -tx1 | tr -d ' \n')" = 0a ] ;;
  esac
}

# no_leftovers NAME DIR: no temporary of an output, no pool folder in DIR
no_leftovers() {
  local left
  left=$(find "$2" \( -name '*.tmp*' -o -name '.work.*' \) | head -5)
  [ -z "$left" ] || fail "$1: left behind: $left"
}

# reference NAME FILES... -- CMD...: runs CMD (@OUT@ its output folder)
# unconstrained into $tmp/NAME, which must then hold exactly FILES, in the
# order the command writes them (the list is checked, so that a new output
# is not missed)
declare -A order
reference() {
  local name=$1; shift
  local files=()
  while [ "$1" != -- ]; do files+=("$1"); shift; done
  shift
  local out=$tmp/$name
  if ! "${@//@OUT@/$out}" > /dev/null 2> "$tmp/stderr"; then
    fail "$name: the unconstrained run failed: $(tail -3 "$tmp/stderr")"
    return 1
  fi
  clean "$name, unconstrained"
  local got want
  got=$(cd "$out" && find . -type f -printf '%P\n' | sort)
  want=$(printf '%s\n' "${files[@]}" | sort)
  if [ "$got" != "$want" ]; then
    fail "$name: the unconstrained run wrote $(echo $got), not $(echo $want)"
    return 1
  fi
  order[$name]="${files[*]}"
}

# aim NAME TARGET CMD...: CMD (@OUT@ its output folder) on a tmpfs with
# room for the files written before TARGET in the reference run NAME and
# for half of TARGET: exit 1, the message, nothing left but those files
aim() {
  local name=$1 want=$2; shift 2
  local ref=$tmp/$name before=0 prior=() f
  begin
  [ -n "${order[$name]:-}" ] || { fail "$name $want: no reference run"; return; }
  for f in ${order[$name]}; do
    [ "$f" = "$want" ] && break
    before=$(( before + $(pages "$(size "$ref/$f")") ))
    prior+=("$f")
  done
  local p
  p=$(pages "$(size "$ref/$want")")
  [ "$p" -ge 3 ] || { fail "$name $want: $p pages in the reference run, too few to aim at"; return; }
  mount_tmpfs $(( before + p / 2 ))
  local m=$mnt out=$mnt/out
  "${@//@OUT@/$out}" > "$tmp/stdout" 2> "$tmp/stderr"
  local rc=$?
  local what="$name on a full disk at $want"
  clean "$what"
  [ "$rc" = 1 ] || fail "$what: exit status $rc, not 1 ($(tail -2 "$tmp/stderr"))"
  local verb="cannot write"
  [ "${want##*/}" = journal.jsonl ] && verb="cannot append"
  grep -qF "$out/$want: $verb: No space left on device" "$tmp/stderr" ||
    fail "$what: no \"$out/$want: $verb: No space left on device\" in: $(tail -3 "$tmp/stderr")"
  # the target and nothing before it met the full disk (a worker's result file, say)
  [ "$(grep -c "No space left" "$tmp/stderr")" = 1 ] || fail "$what: other writes failed: $(cat "$tmp/stderr")"
  no_leftovers "$what" "$m"
  local got expect
  got=$(cd "$out" 2>/dev/null && find . -type f -printf '%P\n' | sort)
  expect=$(printf '%s\n' "${prior[@]}" | sed '/^$/d' | sort)
  [ "$got" = "$expect" ] || fail "$what: left $(echo $got), not the files before it ($(echo $expect))"
  for f in $got; do
    complete "$out/$f" "$ref/$f" || fail "$what: $f is not complete ($(size "$out/$f") bytes)"
  done
  pass "$what: exit 1 naming it, nothing half-written"
  umount "$m"
}

# ---- run --out: the trajectory, the step records, the animation ----------------
run=("$wb" run table1 --time 3 --out @OUT@)
reference run trajectory.csv steps.csv summary.json walker.html -- "${run[@]}" &&
for t in trajectory.csv walker.html; do aim run "$t" "${run[@]}"; done

# ---- sweep: the plan and journal, its tables, its diagram (PNG, SVG) -----------
sweep=("$wb" sweep table1 --vary model.gamma=0.010:0.030:0.005 --steps 20 --discard 10 --jobs 2 --out @OUT@)
reference sweep progress/plan.json progress/journal.jsonl sweep.csv sweep.json sweep.png sweep.svg -- "${sweep[@]}" &&
for t in sweep.png sweep.svg; do aim sweep "$t" "${sweep[@]}"; done

# ---- bench: its plots and its report --------------------------------------------
bench=("$wb" bench table1 --engines ode-forced --time 2 --calibrated none --jobs 2 --out @OUT@)
plots=()
for p in angles phase forces error_dt error_wall; do plots+=("table1_$p.png" "table1_$p.svg"); done
reference bench progress/plan.json progress/journal.jsonl results.csv results.json "${plots[@]}" report.md \
  report.html -- "${bench[@]}" &&
for t in table1_forces.svg report.html; do aim bench "$t" "${bench[@]}"; done

# ---- calibrate: its plot and report (calibrate.json, the first, is too small:
# the workers' result files, in the same folder, would meet the full disk first)
calib=("$wb" calibrate table1 --engine ode-native-fixed --time 2 --max-evals 4 --heldout none --jobs 2 --out @OUT@)
reference calibrate calibrate.json calibrate_history.png calibrate_history.svg model-ode-native-fixed.urdf \
  model-ode-native-fixed.sdf calibrate.md calibrate.html -- "${calib[@]}" &&
for t in calibrate_history.svg calibrate.html; do aim calibrate "$t" "${calib[@]}"; done

# ---- paper (the quick one): a figure, whose failure it once ignored ---------------
paper=(env WALKBENCH_PAPER_QUICK=1 "$wb" paper --jobs 2 --out @OUT@)
figs=()
for f in fig08_09_stiffness fig10_11_damping fig12_slip fig13_stiffness fig14_damping fig15_friction; do
  figs+=("$f.png" "$f.svg")
done
reference paper progress/plan.json progress/journal.jsonl "${figs[@]}" paper.md paper.html paper.json \
  -- "${paper[@]}" &&
aim paper fig13_stiffness.svg "${paper[@]}"

# ---- the journal and its plan, on a tmpfs of their own (progress/ a link to it) ----
# The outputs beside them are on /tmp: the workers' result files, which
# come and go in the output folder while the journal grows, take none of
# the small disk's room, so the journal is what meets its end.
journal_case() { # WHAT PAGES BALLAST
  local what=$1 m out
  begin
  mount_tmpfs "$2"
  m=$mnt
  [ "$3" = 0 ] || head -c "$3" /dev/zero > "$m/ballast"
  out=$tmp/$what.out
  mkdir -p "$out"
  ln -s "$m" "$out/progress"
  "$wb" bench table1 --engines ode-forced --time 2 --calibrated none --jobs 2 --out "$out" > /dev/null \
    2> "$tmp/stderr"
  local rc=$? file=$out/progress/journal.jsonl verb="cannot append"
  [ "$what" = plan ] && file=$out/progress/plan.json verb="cannot write"
  [ "$rc" = 1 ] || fail "$what on a full disk: exit status $rc, not 1"
  clean "$what on a full disk"
  grep -qF "$file: $verb: No space left on device" "$tmp/stderr" ||
    fail "$what on a full disk: no \"$file: $verb: No space left on device\" in: $(tail -3 "$tmp/stderr")"
  [ "$(grep -c "No space left" "$tmp/stderr")" = 1 ] ||
    fail "$what on a full disk: other writes failed: $(cat "$tmp/stderr")"
  no_leftovers "$what on a full disk" "$out/"
  no_leftovers "$what on a full disk" "$m"
  [ -z "$(find "$out/" -maxdepth 1 -type f)" ] || fail "$what on a full disk: wrote $(ls "$out")"
  if [ "$what" = journal ]; then
    # whole lines only: the line that did not fit is cut off again
    [ -s "$m/journal.jsonl" ] && complete "$m/journal.jsonl" - ||
      fail "journal on a full disk: its last line is cut ($(size "$m/journal.jsonl") bytes)"
    [ "$(wc -l < "$m/journal.jsonl")" -lt "$(wc -l < "$tmp/bench/progress/journal.jsonl")" ] ||
      fail "journal on a full disk: it holds every line"
  else
    [ ! -e "$m/plan.json" ] || fail "plan on a full disk: plan.json left ($(size "$m/plan.json") bytes)"
  fi
  pass "$what on a full disk: exit 1 naming it, nothing half-written"
  umount "$m"
}
if [ -n "${order[bench]:-}" ]; then
  plan_pages=$(pages "$(size "$tmp/bench/progress/plan.json")")
  journal_pages=$(pages "$(size "$tmp/bench/progress/journal.jsonl")")
  [ "$journal_pages" -ge 3 ] || fail "journal: $journal_pages pages in the reference run, too few to aim at"
  journal_case journal $(( plan_pages + journal_pages / 2 )) 0
  journal_case plan 1 4096 # a page, taken by a ballast file: the plan has no room
fi

# ---- stdout on a full device -------------------------------------------------------
begin
for cmd in "dump table1" "run table1 --time 0.5 --json" "keys" "engines --json"; do
  # shellcheck disable=SC2086
  "$wb" $cmd > /dev/full 2> "$tmp/stderr"
  rc=$?
  [ "$rc" = 1 ] || fail "$cmd > /dev/full: exit status $rc, not 1"
  clean "$cmd > /dev/full"
  grep -qF "stdout: cannot write: No space left on device" "$tmp/stderr" ||
    fail "$cmd > /dev/full: no \"stdout: cannot write: No space left on device\" in: $(cat "$tmp/stderr")"
done
pass "stdout on /dev/full: exit 1 naming stdout and the reason"

# ---- a directory where an output goes -----------------------------------------------
begin
out=$tmp/isdir
mkdir -p "$out/sweep.svg"
"${sweep[@]//@OUT@/$out}" > /dev/null 2> "$tmp/stderr"
rc=$?
[ "$rc" = 1 ] || fail "sweep.svg a directory: exit status $rc, not 1"
clean "sweep.svg a directory"
grep -qF "$out/sweep.svg: cannot rename into place: Is a directory" "$tmp/stderr" ||
  fail "sweep.svg a directory: no \"$out/sweep.svg: cannot rename into place: Is a directory\" in: $(cat "$tmp/stderr")"
no_leftovers "sweep.svg a directory" "$out"
pass "an output that is a directory: exit 1, EISDIR, no temporary"

# ---- run --out stopped by a signal ------------------------------------------------
# A background job of a non-interactive shell ignores SIGINT, and walkbench
# keeps an ignored SIGINT ignored: `env --default-signal=INT` gives it back.
begin
for sig in TERM INT; do
  out=$tmp/stop$sig
  env --default-signal=INT "$wb" run table1 --time 100000 --out "$out" > /dev/null 2> "$tmp/stderr" &
  pid=$!
  for _ in $(seq 300); do # until its trajectory is being written (within 30 s)
    [ -n "$(find "$out" -name 'trajectory.csv.tmp.*' -size +100k 2>/dev/null)" ] && break
    sleep 0.1
  done
  [ -n "$(find "$out" -name 'trajectory.csv.tmp.*' 2>/dev/null)" ] || fail "SIG$sig: no trajectory being written"
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  want=$(( 128 + $(kill -l "$sig") ))
  [ "$rc" = "$want" ] || fail "run --out stopped by SIG$sig: exit status $rc, not $want"
  clean "run --out stopped by SIG$sig"
  no_leftovers "run --out stopped by SIG$sig" "$out"
  [ -z "$(ls "$out")" ] || fail "run --out stopped by SIG$sig: left $(ls "$out")"
  grep -q "stopped by a signal" "$tmp/stderr" || fail "run --out stopped by SIG$sig: said $(cat "$tmp/stderr")"
done
pass "run --out stopped by SIGTERM or SIGINT: no temporary left"

echo "$passes passed, $failures failed"
[ "$failures" = 0 ]
