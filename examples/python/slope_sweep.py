#!/usr/bin/python3
"""Step length against slope, in three engines: walkbench from Python.

Sweeps the ramp slope of Table I's walker (model.gamma) in each engine with
walkbench.sweep -- the `walkbench sweep` study, run in this process -- and
plots each point's step length (the settled gait's, after the transient)
against the slope, one line per engine, into a PNG; prints the plotted
numbers as a table.  A point where the walker fell is left out of its line.

    PYTHONPATH=<build>/python /usr/bin/python3 slope_sweep.py [OUT.png]
        [--engines reference,ode-implicit,mujoco-forced] [--slopes 0.002:0.02:0.002]
        [--steps 60] [--discard 40] [--jobs J] [--scenario table1]

(after `cmake --install`, PYTHONPATH=P/lib/python3.X/dist-packages, or none
when P is /usr/local).  Without --engines it takes the first three of
reference, ode-implicit, mujoco-forced, bullet-implicit, dart-forced,
simbody-forced that this build has (`walkbench engines` lists them), else
what it has.  Matplotlib draws off-screen (its Figure with the Agg
renderer, no window, no display needed).
"""

import argparse
import sys

import numpy as np
from matplotlib.figure import Figure

import walkbench as wb

PREFERRED = ("reference", "ode-implicit", "mujoco-forced", "bullet-implicit", "dart-forced", "simbody-forced")


def default_engines(n=3):
    """The first n of PREFERRED that this build has, then any others."""
    built = [e["name"] for e in wb.engines()]
    order = [e for e in PREFERRED if e in built] + [e for e in built if e not in PREFERRED]
    return order[:n]


def step_lengths(rows):
    """A sweep's rows (one per point and recorded step) as one value per
    point: (slope [rad], step length [m], NaN where the walker fell or the
    point has no result)."""
    _, first = np.unique(rows["point"], return_index=True)
    gamma = rows["model.gamma"][first]
    length = rows["step_length_m"][first].astype(np.float64)
    lost = (rows["fell"][first] != 0) | (rows["no_result"][first] != 0)
    return gamma, np.where(lost, np.nan, length)


def sweep(desc, engines, slopes, steps, discard, jobs):
    """{engine: (slope, step length)} for each engine."""
    return {e: step_lengths(wb.sweep(desc, f"model.gamma={slopes}", engine=e, steps=steps, discard=discard,
                                     jobs=jobs)) for e in engines}


def plot(series, title):
    """The figure: one line with markers per engine (each its own marker
    and dashes: engines that agree draw over one another)."""
    fig = Figure(figsize=(7, 4.5), dpi=100, layout="constrained")
    ax = fig.add_subplot()
    markers, dashes = "os^Dvx+", ("-", "--", ":", "-.")
    for k, (engine, (gamma, length)) in enumerate(series.items()):
        ax.plot(gamma, length, marker=markers[k % len(markers)], markersize=6 - k % 3, fillstyle="none",
                linestyle=dashes[k % len(dashes)], label=engine)
    ax.set_xlabel("ramp slope $\\gamma$ [rad]")
    ax.set_ylabel("step length [m]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


def main(argv=None):
    p = argparse.ArgumentParser(description="Step length against slope in several engines (walkbench.sweep).")
    p.add_argument("out", nargs="?", default="slope_sweep.png", help="the PNG written (default: %(default)s)")
    p.add_argument("--engines", help="comma-separated engines (default: three of those built)")
    p.add_argument("--slopes", default="0.002:0.02:0.002", help="model.gamma FROM:TO:STEP [rad] (default: %(default)s)")
    p.add_argument("--steps", type=int, default=60, help="heel strikes per point (default: %(default)s)")
    p.add_argument("--discard", type=int, default=40, help="heel strikes discarded as transient (default: %(default)s)")
    p.add_argument("--jobs", type=int, help="worker processes (default: the number of cores)")
    p.add_argument("--scenario", default="table1", help="scenario name or file (default: %(default)s)")
    a = p.parse_args(argv)

    built = [e["name"] for e in wb.engines()]
    engines = a.engines.split(",") if a.engines else default_engines()
    unknown = [e for e in engines if e not in built]
    if unknown:
        p.error(f"not in this build: {', '.join(unknown)} (it has {', '.join(built)})")
    try:
        series = sweep(wb.scenario(a.scenario), engines, a.slopes, a.steps, a.discard, a.jobs)
    except (ValueError, wb.EngineError) as e:
        print(f"slope_sweep: {e}", file=sys.stderr)
        return 2
    fig = plot(series, f"{a.scenario}: step length against slope ({a.steps} heel strikes, the last "
                       f"{a.steps - a.discard})")
    fig.savefig(a.out)

    print(f"{'engine':<18} {'slope_rad':>22} {'step_length_m':>22}")
    for engine, (gamma, length) in series.items():
        for g, length_m in zip(gamma, length):
            print(f"{engine:<18} {float(g)!r:>22} {float(length_m)!r:>22}")
    print(f"slope_sweep: wrote {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
