"""Reference counting and memory: 10,000 short runs (wb.run(d, time=0.1)
on the reference, the issue's number) leave no growth, and neither do the
other ways through the binding (a description made, a command run, each
error path).

What is measured, after a warm-up (caches filled, the allocator's pools
made), over the loop:
  - Python's allocations (tracemalloc): every object, array and string
    the binding or the package makes;
  - the C heap in use (glibc's mallinfo2, or under AddressSanitizer its
    own count of the bytes allocated, which leaves its quarantine out):
    what the library and the binding malloc;
  - the resident set (/proc/self/statm), the whole process, but under
    AddressSanitizer, whose quarantine keeps freed memory resident;
  - the description's reference count, and the number of objects the
    garbage collector tracks.

The bounds.  Growth below 8 bytes per call in Python's and the C heap's
counts: the smallest Python object is 16 bytes and the smallest glibc
chunk 32, so one object or one block lost per call is over it, while a
cache's one-time growth (kilobytes) is under it.  The C heap's count has
16 kB more, once: glibc keeps up to 7 freed chunks of each small size in
a per-thread cache that mallinfo2 counts as in use, a few kB that come and
go with the pattern of the last calls (seen: 0 to 6.5 kB); with 1,000
calls or more, one 32-byte block lost per call (32 kB) is still over.
The resident set below 1 MB over the 10,000 runs (100 bytes a run): it
moves by pages, and a run's trajectory alone is some 17 kB (100 samples of
21 doubles).  The reference count exactly unchanged; the tracked objects
within 50 of where they were (one per call would be a thousand or more).
Each loop is measured every tenth of its way too and ends there once over
its bounds: a leak fails the test before it has taken the memory.
"""

import ctypes
import gc
import os
import sys
import tracemalloc

import pytest

import walkbench as wb

N = 10_000
WARM = 500
PER_CALL = 8  # bytes; see above
C_NOISE = 16_384  # bytes: glibc's per-thread cache (see above)


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks",
                                               "fsmblks", "uordblks", "fordblks", "keepcost")]


_libc = ctypes.CDLL(None)
ASAN = hasattr(_libc, "__sanitizer_get_current_allocated_bytes")
if ASAN:
    _libc.__sanitizer_get_current_allocated_bytes.restype = ctypes.c_size_t
else:
    _libc.mallinfo2.restype = _Mallinfo2


def c_heap():
    """Bytes the C heap has handed out and not had back, but tracemalloc's
    own (its tables of traces, in the C heap, grow with what it traces)."""
    if ASAN:
        used = _libc.__sanitizer_get_current_allocated_bytes()
    else:
        m = _libc.mallinfo2()
        used = m.uordblks + m.hblkhd  # chunks in use in the arenas, and those mmap'd whole
    return used - tracemalloc.get_tracemalloc_memory()


def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


class Meter:
    """The counts above, from when it is made (after a collection)."""

    def __init__(self):
        gc.collect()
        self.py, self.c, self.rss, self.objects = tracemalloc.get_traced_memory()[0], c_heap(), rss(), \
            len(gc.get_objects())

    def growth(self):
        gc.collect()
        return dict(py=tracemalloc.get_traced_memory()[0] - self.py, c=c_heap() - self.c, rss=rss() - self.rss,
                    objects=len(gc.get_objects()) - self.objects)


@pytest.fixture(autouse=True)
def traced():
    tracemalloc.start()
    yield
    tracemalloc.stop()


def bounds(g, calls, what):
    """What in g is over the bounds of `calls` calls, said."""
    out, made = [], g.get("calls", calls)
    if g["py"] >= PER_CALL * calls:
        out.append(f"{what}: Python's allocations grew {g['py']} B over {made} calls (bound {PER_CALL * calls})")
    if g["c"] >= PER_CALL * calls + C_NOISE:
        out.append(f"{what}: the C heap grew {g['c']} B over {made} calls (bound {PER_CALL * calls + C_NOISE})")
    if abs(g["objects"]) > 50:
        out.append(f"{what}: {g['objects']} more objects tracked")
    return out


def assert_no_growth(g, calls, what):
    assert not bounds(g, calls, what), bounds(g, calls, what)


def loop(f, warm, n, stop_early=True):
    """f called warm times, then n times measured: the growth.  Measured
    each tenth of the way too, and ended there once over the bounds of the
    n calls: a loop that leaks fails before it has taken the memory (one
    trajectory lost a run is 1.7 GB in 10,000)."""
    for _ in range(warm):
        f()
    m = Meter()
    chunk, made = max(1, n // 10), 0
    while made < n:
        for _ in range(min(chunk, n - made)):
            f()
        made += min(chunk, n - made)
        if stop_early and bounds(m.growth(), n, ""):
            break
    return dict(m.growth(), calls=made)


def test_the_meters_see_a_leak():
    # the meters are not blind: objects kept (a list of 1,000 results) and
    # C blocks never freed (1,000 of 32 bytes, the smallest chunk) are over
    # the bounds
    kept = []
    d = wb.scenario("table1")
    g = loop(lambda: kept.append(wb.run(d, time=0.1)), 10, 1000, stop_early=False)
    assert g["py"] > PER_CALL * 1000 and g["c"] > PER_CALL * 1000 and g["objects"] > 50, g
    _libc.malloc.restype = ctypes.c_void_p
    g = loop(lambda: _libc.malloc(32), 0, 1000, stop_early=False)
    assert g["c"] >= 32 * 1000 > PER_CALL * 1000 + C_NOISE, g


def test_ten_thousand_short_runs_leave_no_growth():
    d = wb.scenario("table1")
    r = wb.run(d, time=0.1)
    assert r.trajectory["t_s"].size > 50 and not r.fell  # a run with a trajectory to lose
    del r
    refs, crefs = sys.getrefcount(d), sys.getrefcount(d._c)

    def one():
        r = wb.run(d, time=0.1)
        r.trajectory, r.steps  # the arrays made too (they are made when first read)

    rss0 = rss()
    g = loop(one, WARM, N)
    assert_no_growth(g, N, "wb.run")
    if not ASAN:
        assert g["rss"] < 1_000_000, f"resident set grew {g['rss']} B over {N} runs"
        assert rss() - rss0 < 10_000_000  # the warm-up's too: it did not leak its way to the pools
    # counted outside the assert (pytest's rewriting holds its operands)
    after = sys.getrefcount(d), sys.getrefcount(d._c)
    assert after == (refs, crefs)


def test_runs_with_steps_and_without_a_trajectory_leave_no_growth():
    d = wb.scenario("table1")
    g = loop(lambda: wb.run(d, time=1.0), 100, 1000)  # 2 heel strikes: a step recorded
    assert_no_growth(g, 1000, "wb.run, a step")
    assert len(wb.run(d, time=1.0).steps["step"]) == 1
    g = loop(lambda: wb.run(d, time=0.1, trajectory=False), 100, 2000)
    assert_no_growth(g, 2000, "wb.run(trajectory=False)")


def test_descriptions_made_and_dropped_leave_no_growth():
    base = wb.scenario("table1")
    g = loop(lambda: base.replace(gamma=0.015, params={"reference.rtol": 1e-7}).dump(), 100, 2000)
    assert_no_growth(g, 2000, "Description.replace")


def test_commands_leave_no_growth():
    # a command in this process: its argv, its stdout and stderr captured
    # (the cheap `dump`, many times), and a study's JSON read back
    g = loop(lambda: wb._command(["dump", "table1"]), 100, 5000)
    assert_no_growth(g, 5000, "a command")
    g = loop(wb.engines, 20, 300)
    assert_no_growth(dict(g, c=0), 300, "wb.engines")  # its C side: the command above


def _raises(exc, f):
    def call():
        try:
            f()
        except exc:
            return
        raise AssertionError(f"{f} did not raise {exc.__name__}")
    return call


ERRORS = {
    "a bad override": (ValueError, lambda: wb.scenario("table1", gamma=2.0)),
    "an unknown key": (ValueError, lambda: wb.scenario("table1", set={"model.gama": 1})),
    "an unknown engine": (ValueError, lambda: wb.run("table1", engine="no-such-engine", time=0.1)),
    "dt on an adaptive engine": (ValueError, lambda: wb.run("table1", dt=1e-3, time=0.1)),
    "a time out of range": (ValueError, lambda: wb.run("table1", time=-1.0)),
    "a bad option": (ValueError, lambda: wb.sweep("table1", "model.gamma=0.01:0.02:0.01", stepz=3)),
    "an output not written": (wb.EngineError, lambda: wb.sweep("table1", "model.gamma=0.01:0.02:0.01", steps=3,
                                                                  discard=1, jobs=1, out="/proc/x")),
    "a wrong type": (TypeError, lambda: wb.run(42)),
}


@pytest.mark.parametrize("what", ERRORS)
def test_error_paths_leave_no_growth(what):
    exc, f = ERRORS[what]
    g = loop(_raises(exc, f), 50, 1000)
    assert_no_growth(g, 1000, what)
