"""examples/python/slope_sweep.py runs as a user runs it, headless: the
engines it picks are built ones (three, or what a smaller build has), the
PNG it writes is a real picture of its lines, and the numbers it plotted
are wb.sweep's, to the bit -- a walking point's step length, a fallen
point left out.  Few slopes and steps: a few seconds."""

import importlib.util
import math
import os
import struct
import subprocess
import sys
import zlib

import numpy as np
import pytest

import walkbench as wb

SOURCE = os.environ.get("WALKBENCH_SOURCE") or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(SOURCE, "examples", "python", "slope_sweep.py")
SLOPES, STEPS, DISCARD = "0.005:0.045:0.02", 6, 2  # 0.005 and 0.025 walk 6 steps, 0.045 falls
ARGS = ["--slopes", SLOPES, "--steps", str(STEPS), "--discard", str(DISCARD), "--jobs", "2"]
BUILT = [e["name"] for e in wb.engines()]


def run_script(tmp_path, *args):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MPLBACKEND")}
    env["MPLCONFIGDIR"] = str(tmp_path / "mpl")  # no user's matplotlibrc, no cache outside the test
    return subprocess.run([sys.executable, SCRIPT, *args], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=600)


def png_pixels(path):
    """A PNG's (width, height) and its RGB pixels [0, 1]: its signature, its
    chunks whole with their CRCs, IHDR first and IEND last, checked by the
    format's rules, then the picture decoded by Matplotlib's reader."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG signature"
    pos, kinds = 8, []
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert zlib.crc32(data[pos + 4:pos + 8 + n]) == crc, f"bad CRC in {kind}"
        kinds.append(kind)
        pos += 12 + n
    assert pos == len(data) and kinds[0] == b"IHDR" and kinds[-1] == b"IEND" and b"IDAT" in kinds, kinds
    w, h = struct.unpack(">II", data[16:24])
    from matplotlib.image import imread
    rgb = imread(path)[:, :, :3]
    assert rgb.shape[:2] == (h, w)
    return w, h, rgb


def expected(engine):
    """wb.sweep's (slope, step length) per point, from its rows: each
    point's rows carry its figures; NaN where it fell or has none."""
    rows = wb.sweep(wb.scenario("table1"), f"model.gamma={SLOPES}", engine=engine, steps=STEPS, discard=DISCARD,
                    jobs=2)
    out = []
    for k in sorted(set(rows["point"].tolist())):
        at = rows["point"] == k
        gamma, length = rows["model.gamma"][at], rows["step_length_m"][at]
        assert (gamma == gamma[0]).all() and (np.isnan(length).all() or (length == length[0]).all())
        lost = rows["fell"][at][0] or rows["no_result"][at][0]
        out.append((float(gamma[0]), math.nan if lost else float(length[0])))
    return out


def table(stdout):
    """The script's printed table: {engine: [(slope, step length)]}."""
    lines = stdout.splitlines()
    assert lines[0].split() == ["engine", "slope_rad", "step_length_m"], lines[:1]
    out = {}
    for line in lines[1:]:
        engine, gamma, length = line.split()
        out.setdefault(engine, []).append((float(gamma), float(length)))
    return out


def same(a, b):
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y)) for p, q in zip(a, b)
                                    for x, y in zip(p, q))


def test_slope_sweep_runs_headless_and_plots_wb_sweep(tmp_path):
    out = tmp_path / "sweep.png"
    r = run_script(tmp_path, str(out), *ARGS)
    assert r.returncode == 0, r.stderr
    # the engines it chose: built ones, the reference first, three (or all
    # of a smaller build's)
    got = table(r.stdout)
    engines = list(got)
    assert engines[0] == "reference" and len(set(engines)) == len(engines) == min(3, len(BUILT))
    assert set(engines) <= set(BUILT)
    # its numbers are wb.sweep's, to the bit; the steep slope fell in each
    for e in engines:
        want = expected(e)
        assert same(got[e], want), (e, got[e], want)
        assert [g for g, _ in want] == pytest.approx([0.005, 0.025, 0.045])
        assert not math.isnan(want[0][1]) and math.isnan(want[-1][1]), (e, want)
    # a real PNG, its figure's size, with each engine's line in its colour
    # (more of it than its legend's handle alone draws, some 20-70 pixels)
    assert out.stat().st_size > 10_000
    w, h, rgb = png_pixels(out)
    assert (w, h) == (700, 450)
    from matplotlib import rcParams
    from matplotlib.colors import to_rgb
    cycle = rcParams["axes.prop_cycle"].by_key()["color"]
    for k, e in enumerate(engines):
        near = (np.abs(rgb - np.array(to_rgb(cycle[k]))).sum(axis=2) <= 0.1).sum()
        assert near >= 120, f"{e}'s colour {cycle[k]}: {near} pixels"
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 50  # not a blank page


def test_slope_sweep_plot_draws_the_series():
    spec = importlib.util.spec_from_file_location("slope_sweep", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    series = {"reference": (np.array([0.01, 0.02]), np.array([0.15, math.nan])),
              "x": (np.array([0.01, 0.02]), np.array([0.14, 0.19]))}
    fig = mod.plot(series, "a title")
    ax = fig.axes[0]
    assert [line.get_label() for line in ax.get_lines()] == list(series)
    for line, (gamma, length) in zip(ax.get_lines(), series.values()):
        np.testing.assert_array_equal(line.get_xdata(), gamma)
        np.testing.assert_array_equal(line.get_ydata(), length)
    assert "[rad]" in ax.get_xlabel() and "[m]" in ax.get_ylabel() and ax.get_title() == "a title"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == list(series)
    assert mod.default_engines()[0] == "reference" and set(mod.default_engines()) <= set(BUILT)


def test_slope_sweep_refuses_an_engine_not_built(tmp_path):
    out = tmp_path / "no.png"
    r = run_script(tmp_path, str(out), "--engines", "reference,no-such-engine", *ARGS)
    assert r.returncode == 2 and "no-such-engine" in r.stderr and "not in this build" in r.stderr, r.stderr
    assert not out.exists()
