#!/usr/bin/python3
"""bench_python -- the Python binding's cost per wb.run call, against C.

The issue's bar: 1,000 calls of wb.run(d, time=0.1) on the reference take
no more than 1.5x the same runs' CLI-free cost in C.  Times batches of
CALLS calls of wb.run(d, time=T).step_length_m (the trajectory collected,
the default) and of wb.run(d, time=T, trajectory=False).step_length_m,
after a warm-up batch of each, in REPS rounds; each round also runs the C
baseline, bench_run_calls (bench/timing/bench_run_calls.c: the same runs
by wb_run alone, "plain", and with what the binding does in C,
"as-binding"; a warm-up batch and a timed one of each) on the same
scenario.  Prints per kind the per-call median and best (wall clock) and
the median process CPU time in microseconds, and the ratios: the median
of the rounds', and that of the best rounds (the least disturbed on a
shared machine).  A benchmark, run by hand: timings live here, never in
tests.

    cmake --build build --target walkbench_python bench_run_calls
    PYTHONPATH=build/python /usr/bin/python3 bench/timing/bench_python.py \\
        [--c build/bench/timing/bench_run_calls] [--calls 1000] [--reps 15] [--time 0.1] \\
        [--engine reference] [--scenario scenarios/table1.ini] [--profile | --instructions]

(from the source tree's top; --profile: cProfile of one batch of calls of
each kind, the top entries by own time, after the timings;
--instructions: instead of times, the instructions per call counted by
valgrind's callgrind, of each kind and each C mode -- on a shared machine,
whose neighbours make times vary by half, the steady measure; some two
minutes).
"""

import argparse
import cProfile
import os
import pstats
import re
import statistics
import subprocess
import sys
import time

import walkbench as wb

HERE = os.path.dirname(os.path.abspath(__file__))


def batch(fn, calls):
    """fn() CALLS times: the per-call wall and process CPU time [us]."""
    w0, c0 = time.perf_counter(), time.process_time()
    for _ in range(calls):
        fn()
    return (time.perf_counter() - w0) / calls * 1e6, (time.process_time() - c0) / calls * 1e6


def c_round(program, scenario, engine, t, calls):
    """One round of bench_run_calls (a warm-up batch and a timed one per
    mode): {mode: (wall, cpu) per call [us]}."""
    out = subprocess.run([program, scenario, "--engine", engine, "--time", repr(t), "--calls", str(calls), "--reps",
                          "1"], check=True, capture_output=True, text=True).stdout
    modes = {}
    for line in out.splitlines():
        if not line.startswith("#"):
            mode, *kv = line.split()
            v = {k: float(x) for k, x in zip(kv[::2], kv[1::2])}
            modes[mode] = (v["median_us"], v["cpu_median_us"])
    return modes


def instructions(cmd):
    """The instructions cmd executes, counted by valgrind (callgrind)."""
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd], capture_output=True,
                       text=True, check=True)
    return int(re.search(r"Collected : (\d+)", r.stderr).group(1))


def per_call(make, n1=100, n2=300):
    """Instructions per call: of make(n2)'s command less make(n1)'s (what
    is done once, starting up, cancels), over the calls between.  make(n)
    -> (command, the calls it makes)."""
    (c1, k1), (c2, k2) = make(n1), make(n2)
    return (instructions(c2) - instructions(c1)) / (k2 - k1)


def line(kind, calls, walls, cpus):
    print(f"{kind:<10} calls {calls} median_us {statistics.median(walls):.3f} best_us {min(walls):.3f} "
          f"cpu_median_us {statistics.median(cpus):.3f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--c", default=os.path.join("build", "bench", "timing", "bench_run_calls"),
                   help="the C baseline program (default: %(default)s)")
    p.add_argument("--scenario", default=os.path.join(HERE, "..", "..", "scenarios", "table1.ini"))
    p.add_argument("--engine", default="reference")
    p.add_argument("--time", type=float, default=0.1, help="simulated seconds a call (default: %(default)s)")
    p.add_argument("--calls", type=int, default=1000)
    p.add_argument("--reps", type=int, default=15)
    p.add_argument("--profile", action="store_true", help="cProfile one batch of each kind after the timings")
    p.add_argument("--instructions", action="store_true",
                   help="count the instructions per call instead (valgrind): the steady measure on a shared machine")
    p.add_argument("--loop", nargs=2, metavar=("KIND", "N"), help=argparse.SUPPRESS)  # --instructions' runs
    a = p.parse_args()

    scenario = os.path.abspath(a.scenario)
    d = wb.load(scenario)
    # what a loop does: a run, and a figure of it read
    kinds = {"py-traj": lambda: wb.run(d, engine=a.engine, time=a.time).step_length_m,
             "py-notraj": lambda: wb.run(d, engine=a.engine, time=a.time, trajectory=False).step_length_m}
    if a.loop:
        for _ in range(int(a.loop[1])):
            kinds[a.loop[0]]()
        return 0
    if a.instructions:
        if not os.access(a.c, os.X_OK):
            p.error(f"no C baseline at {a.c} (--c): build bench_run_calls")
        same = ["--scenario", scenario, "--engine", a.engine, "--time", repr(a.time)]
        ir = {k: per_call(lambda n, k=k: ([sys.executable, os.path.abspath(__file__), "--loop", k, str(n)] + same, n))
              for k in kinds}
        for mode in ("plain", "as-binding"):  # its warm-up batch and one timed batch: 2n calls
            ir[mode] = per_call(lambda n, m=mode: ([a.c, scenario, "--engine", a.engine, "--time", repr(a.time),
                                                    "--calls", str(n), "--reps", "1", "--mode", m], 2 * n))
        print(f"# instructions per call (valgrind), {a.engine}, {a.time:g} simulated s a call")
        for k, v in ir.items():
            print(f"{k:<10} {v:12.0f}")
        for k in kinds:
            print(f"  {k:<10} / C plain {ir[k] / ir['plain']:6.3f}   / C as-binding {ir[k] / ir['as-binding']:6.3f}")
        return 0
    r = wb.run(d, engine=a.engine, time=a.time)
    print(f"# {scenario} on {a.engine}, {a.time:g} simulated s a call ({r.json['steps']} heel strikes, "
          f"{len(r.trajectory['t_s'])} samples), {a.calls} calls x {a.reps} repetitions after a warm-up, per call")
    have_c = os.access(a.c, os.X_OK)
    if not have_c:
        print(f"bench_python: no C baseline at {a.c} (--c): build bench_run_calls; Python only", file=sys.stderr)
    for fn in kinds.values():  # the warm-up
        batch(fn, a.calls)
    # rounds: each kind's batch in turn, then the C program's (a load that
    # comes and goes on a shared machine falls on all alike); the ratios
    # are the medians of each round's
    t = {k: [] for k in kinds}
    for _ in range(a.reps):
        for kind, fn in kinds.items():
            t[kind].append(batch(fn, a.calls))
        if have_c:
            for mode, v in c_round(a.c, scenario, a.engine, a.time, a.calls).items():
                t.setdefault(mode, []).append(v)
    for kind, v in t.items():
        line(kind, a.calls, [w for w, _ in v], [c for _, c in v])
    if have_c:
        # the median of each round's ratio, and the ratio of the best
        # rounds' (the least disturbed: a shared machine's neighbours only
        # ever add time)
        print("ratios, wall: the median of the rounds' (the bests'); CPU: the median of the rounds'")
        for kind in kinds:
            for mode in ("plain", "as-binding"):
                wall = statistics.median(p[0] / q[0] for p, q in zip(t[kind], t[mode]))
                best = min(w for w, _ in t[kind]) / min(w for w, _ in t[mode])
                cpu = statistics.median(p[1] / q[1] for p, q in zip(t[kind], t[mode]))
                print(f"  {kind:<10} / C {mode:<10} {wall:6.3f} ({best:6.3f})  CPU {cpu:6.3f}")
        bar = statistics.median(p[0] / q[0] for p, q in zip(t["py-traj"], t["plain"]))
        best = min(w for w, _ in t["py-traj"]) / min(w for w, _ in t["plain"])
        print(f"the bar, wb.run (trajectory on) / C plain wb_run: {bar:.3f} (bests {best:.3f}): "
              f"{'within' if max(bar, best) <= 1.5 else 'above'} 1.5")

    if a.profile:
        for kind, fn in kinds.items():
            prof = cProfile.Profile()
            prof.enable()
            for _ in range(a.calls):
                fn()
            prof.disable()
            print(f"\n# cProfile, {a.calls} calls of {kind}, by own time")
            pstats.Stats(prof, stream=sys.stdout).sort_stats("tottime").print_stats(12)
    return 0


if __name__ == "__main__":
    sys.exit(main())
