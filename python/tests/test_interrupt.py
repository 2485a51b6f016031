"""KeyboardInterrupt: SIGINT during a long call of the main thread stops it
and raises KeyboardInterrupt within a few seconds, and leaves the process
as it was: Python's own SIGINT handler back, the next run and the next
command as if nothing had happened (the next run equals the command
line's), no worker process of a sweep left, no temporary folder left, and
what an interrupted sweep had finished kept, so that resume=True goes on to
the uninterrupted result.  A program that ignores SIGINT still ignores it
during a call; a call of another thread is not interrupted.

The signal is sent to the process (os.kill: the kernel hands it to a
thread that does not block it, Python's handler or the binding's runs)
by a timer thread, once the call is surely under way.  The bound on how
soon the call ends is generous (10 s; a run stops at its next engine
step, a sweep's workers after their point, some 0.03 s), a bound on a
stop that hangs, not a timing.
"""

import contextlib
import glob
import json
import os
import signal
import tempfile
import threading
import time

import pytest

import walkbench as wb
from wbcheck import assert_same, cli, without_timing

LATE = 10.0  # [s] the longest a stop may take (see above)
# [s] simulated: a minute of CPU (Release), so that a call SIGINT does not
# stop ends, and fails the test, rather than running on for an hour
LONG = 2e4
SLOW_SWEEP = dict(vary="model.gamma=0.005:0.025:0.0001", steps=60, discard=40)  # 201 points: 10 s of work
RESUMED = dict(vary="model.gamma=0.005:0.021:0.0002", steps=40, discard=30)  # 81 points: 2.5 s of work


class Sigint:
    """SIGINT sent to this process after `after` seconds; .sent: when."""

    def __init__(self, after):
        self.sent = None
        self.timer = threading.Timer(after, self._send)

    def _send(self):
        self.sent = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    def __enter__(self):
        self.timer.start()
        return self

    def __exit__(self, *exc):
        self.timer.cancel()
        self.timer.join()


@pytest.fixture(autouse=True)
def python_handler():
    # every test starts and ends with Python's own handler
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    yield
    signal.signal(signal.SIGINT, signal.default_int_handler)


@contextlib.contextmanager
def not_interrupted(what):
    """A KeyboardInterrupt where none is due is this test's failure (not
    the end of the whole session, which pytest makes of one)."""
    try:
        yield
    except KeyboardInterrupt:
        pytest.fail(f"KeyboardInterrupt {what}")


def children():
    """This process's children (every thread's), from /proc."""
    pids = []
    for path in glob.glob(f"/proc/{os.getpid()}/task/*/children"):
        with open(path) as f:
            pids += f.read().split()
    return pids


def assert_no_child_left():
    assert children() == []
    with pytest.raises(ChildProcessError):  # none to wait for, not even a zombie
        os.waitpid(-1, os.WNOHANG)


def assert_back_to_normal():
    """Python's handler back; a run and commands as in a fresh process."""
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with not_interrupted("in the run after"):
        r = wb.run("table1", time=2)
    want = json.loads(cli("run", "table1", "--time", 2, "--json").stdout)
    assert_same(without_timing(r.json), without_timing(want))
    with not_interrupted("in the command after"):
        names = [e["name"] for e in wb.engines()]
    assert names == [e["name"] for e in json.loads(cli("engines", "--json").stdout)]
    with not_interrupted("in the sweep after"):
        rows = wb.sweep("table1", "model.gamma=0.01:0.02:0.005", steps=4, discard=1, jobs=2)
    assert sorted(set(rows["point"].tolist())) == [0, 1, 2] and not rows["fell"].any()
    assert_no_child_left()


@pytest.mark.parametrize("trajectory", [False, True])
def test_a_long_run_stops_on_sigint(trajectory):
    d = wb.scenario("table1", set={"run.output_dt": 1.0})  # a sample a second: 3 MB for all of LONG
    with Sigint(0.5) as s:
        with pytest.raises(KeyboardInterrupt):
            wb.run(d, time=LONG, trajectory=trajectory)
        stopped = time.monotonic()
    assert s.sent is not None and 0 <= stopped - s.sent < LATE
    assert_back_to_normal()


def test_a_long_sweep_stops_and_leaves_no_worker(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where the package makes its temporary folder
    with Sigint(1.0) as s:
        with pytest.raises(KeyboardInterrupt):
            wb.sweep("table1", jobs=2, **SLOW_SWEEP)
        stopped = time.monotonic()
    assert s.sent is not None and 0 <= stopped - s.sent < LATE
    assert_no_child_left()
    assert os.listdir(tmp_path) == []  # its temporary output folder removed with the call
    monkeypatch.undo()
    assert_back_to_normal()


def test_an_interrupted_sweep_resumes_to_the_uninterrupted_result(tmp_path):
    out = tmp_path / "py"
    with Sigint(0.5):
        with pytest.raises(KeyboardInterrupt):
            wb.sweep("table1", jobs=2, out=out, **RESUMED)
    assert_no_child_left()
    assert (out / "progress").is_dir() and not (out / "sweep.csv").exists()  # kept: the points done
    rows = wb.sweep("table1", jobs=2, out=out, resume=True, **RESUMED)
    cli("sweep", "table1", "--vary", RESUMED["vary"], "--steps", RESUMED["steps"], "--discard",
        RESUMED["discard"], "--jobs", 2, "--out", tmp_path / "cli")
    assert (out / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    assert len(set(rows["point"].tolist())) == 81


def test_a_long_fixedpoint_continuation_stops():
    # a command run in this process without workers: its runs stop
    with Sigint(0.5) as s:
        with pytest.raises(KeyboardInterrupt):
            wb.fixedpoint("table1", vary="model.gamma=0.005:0.05:0.0001")  # 451 Newton solves
        stopped = time.monotonic()
    assert s.sent is not None and 0 <= stopped - s.sent < LATE
    assert_back_to_normal()


def test_sigint_ignored_stays_ignored():
    # a program that ignores SIGINT (nohup, signal.SIG_IGN) is not stopped
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with Sigint(0.1) as s, not_interrupted("with SIGINT ignored"):
        r = wb.run("table1", time=200, trajectory=False)  # some 0.5 s: the signal comes during it
    assert s.sent is not None and r.json["sim_s"] >= 200 and not r.fell
    assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    with Sigint(0.3) as s, not_interrupted("of a sweep with SIGINT ignored"):
        rows = wb.sweep("table1", "model.gamma=0.005:0.015:0.0005", steps=60, discard=40, jobs=2)
    assert s.sent is not None and len(set(rows["point"].tolist())) == 21
    assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    assert_no_child_left()


def test_a_handler_of_the_programs_own_is_put_back():
    seen = []

    def mine(sig, frame):
        seen.append(sig)
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, mine)
    with Sigint(0.5):
        with pytest.raises(KeyboardInterrupt):
            wb.run("table1", time=LONG, trajectory=False)
    assert signal.getsignal(signal.SIGINT) is mine
    # the signal came during the call: the binding's handler took it
    assert seen == []
    with pytest.raises(KeyboardInterrupt):  # and outside a call, the program's own does
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(LATE)
    assert seen == [signal.SIGINT]


def test_a_run_of_another_thread_is_not_interrupted():
    # Python takes SIGINT in the main thread: here, while it waits; the
    # other thread's run goes on to its end, the result it gives alone
    done = []
    worker = threading.Thread(target=lambda: done.append(wb.run("table1", time=300)))  # some 0.9 s
    worker.start()
    with Sigint(0.1):
        with pytest.raises(KeyboardInterrupt):
            while worker.is_alive():
                time.sleep(0.01)
    worker.join()
    assert len(done) == 1
    with not_interrupted("in the run after"):
        alone = wb.run("table1", time=300)
    assert_same(without_timing(done[0].json), without_timing(alone.json))
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
