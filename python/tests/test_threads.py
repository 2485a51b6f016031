"""Threads: runs in 8 threads equal the same 8 runs one after another (each
thread its own walker, so that a result handed to the wrong thread, or
state shared between runs, shows); the GIL is released while a run
goes on (Python code of another thread runs during it); the commands,
serialised by the binding, give in threads what they give alone; and a
process pool works too.

No timing is asserted: that the runs went in parallel is shown by when
each call began and ended and by what other threads did meanwhile, not
by how long they took (timings belong in bench/).
"""

import concurrent.futures as cf
import threading
import time

import numpy as np
import pytest

import walkbench as wb
from wbcheck import BY_NAME, assert_same, modes, same_bits, without_timing

N = 8
SLOPES = [round(0.012 + 0.001 * k, 3) for k in range(N)]  # 8 walkers, all walking (Table I's slope is 0.02)
TIME = {"reference": 2.0}  # [s]; the other modes 1 s
# the reference and one mode per built family, and a mode of a library
# with process-wide state (serialised by the binding) if one is built and
# none of those is
THREADED = modes()
if not any(BY_NAME[m]["process_global"] for m in THREADED):
    THREADED += [n for n, e in BY_NAME.items() if e["process_global"]][:1]


def one(mode, gamma):
    return wb.run(wb.scenario("table1", gamma=gamma), engine=mode, time=TIME.get(mode, 1.0))


def assert_same_run(a, b):
    assert_same(without_timing(a.json), without_timing(b.json))
    assert list(a.trajectory) == list(b.trajectory)
    for name in a.trajectory:
        x, y = a.trajectory[name], b.trajectory[name]
        assert np.array_equal(x, y) and (x.dtype.kind != "f" or same_bits(x, y)), name
    for name in a.steps:
        assert np.array_equal(a.steps[name], b.steps[name]), name


@pytest.mark.parametrize("mode", THREADED)
def test_eight_threads_equal_eight_serial_runs(mode):
    serial = [one(mode, g) for g in SLOPES]
    # the 8 differ: a thread given another's result would be seen
    assert len({r.step_length_m for r in serial}) == N
    start = threading.Barrier(N)
    results = [None] * N
    errors = []

    def work(k):
        try:
            start.wait()
            results[k] = one(mode, SLOPES[k])
        except BaseException as e:  # noqa: BLE001 -- reported below, in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(N)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for k in range(N):
        assert results[k].json["description"]["gamma_rad"] == SLOPES[k]
        assert_same_run(results[k], serial[k])


def test_the_gil_is_released_during_runs():
    # two long runs in two threads; meanwhile this thread counts.  With the
    # GIL held through a run, no Python code of another thread runs from
    # its first few milliseconds (a switch interval: 5 ms) to its end: here
    # the middle half of the time both runs were going must see this
    # thread's ticks.
    d = wb.scenario("table1")
    spans = [None, None]
    ready = threading.Barrier(3)

    def work(k):
        ready.wait()
        t0 = time.monotonic()
        wb.run(d, time=300, trajectory=False)  # ~1 s of CPU in Release, more under the sanitizers
        spans[k] = (t0, time.monotonic())

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    ready.wait()
    ticks = []
    while any(t.is_alive() for t in threads):
        ticks.append(time.monotonic())
        time.sleep(0.001)
    for t in threads:
        t.join()
    assert None not in spans
    # the runs overlapped: each began before the other ended, by most of
    # the shorter's length
    begin, end = max(s for s, _ in spans), min(e for _, e in spans)
    shorter = min(e - s for s, e in spans)
    assert end - begin > 0.5 * shorter > 0.1, spans
    lo, hi = begin + 0.25 * (end - begin), end - 0.25 * (end - begin)
    inside = [t for t in ticks if lo < t < hi]
    assert len(inside) >= 10, (len(inside), len(ticks), spans)


def test_commands_in_threads_equal_the_commands_alone():
    # the commands are serialised (each swaps the process's stdout); runs go
    # on beside them.  Each result is the one it gives alone.
    vary = "model.gamma=0.01:0.02:0.005"
    calls = {"sweep": lambda: wb.sweep("table1", vary, steps=4, discard=1, jobs=1).json,
             "fixedpoint": lambda: {k: v for k, v in wb.fixedpoint("table1").items() if k != "multipliers"},
             "engines": wb.engines,
             "run": lambda: without_timing(wb.run("table1", time=1).json)}
    alone = {name: f() for name, f in calls.items()}
    with cf.ThreadPoolExecutor(max_workers=8) as pool:
        futures = [(name, pool.submit(f)) for _ in range(2) for name, f in calls.items()]
        for name, fut in futures:
            assert_same(fut.result(timeout=300), alone[name], name)


def _in_a_process(gamma):
    return without_timing(wb.run(wb.scenario("table1", gamma=gamma), time=1).json)


def test_a_process_pool_gives_the_same_runs():
    serial = [_in_a_process(g) for g in SLOPES[:4]]
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        got = list(pool.map(_in_a_process, SLOPES[:4], timeout=300))
    for a, b in zip(got, serial):
        assert_same(a, b)


def test_the_modes_serialised_are_the_process_global_ones():
    # the binding serialises what engines() says keeps process-wide state
    # (docs/python.md): the flag is there for every mode, and the modes run
    # in 8 threads above include one such when the build has one
    flags = {n: e["process_global"] for n, e in BY_NAME.items()}
    assert all(isinstance(v, bool) for v in flags.values()) and flags["reference"] is False
    assert any(flags[m] for m in THREADED) == any(flags.values())
