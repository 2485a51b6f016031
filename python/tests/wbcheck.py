"""What the package's tests share: the walkbench command beside the package
(WALKBENCH), the source tree (WALKBENCH_SOURCE), the engines this build has,
and comparisons to the bit.

Not a test file (ctest registers python/tests/test_*.py only); the test
files import it from their own folder, which pytest puts on sys.path.
"""

import csv
import math
import os
import struct
import subprocess

import numpy as np

import walkbench as wb

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("WALKBENCH_SOURCE") or os.path.normpath(os.path.join(HERE, "..", ".."))
# the command these tests compare with: ctest sets it to the build's; by
# hand give it (a test that cannot find it fails, it is never skipped)
WALKBENCH = os.environ.get("WALKBENCH", "")

# wall-clock figures: the only keys of a run's JSON that differ from one
# run of the same thing to the next (core/src/report.c writes no other
# timing into wb_result_json; bench's rows add cpu_s, not compared here)
TIMING = ("wall_s", "real_time_factor")

# one mode per engine family, the one these tests run when the family is
# built: the law solved with the dynamics where the family has it, else
# the law as forces
PICK = {"ode": "ode-implicit", "bullet": "bullet-implicit", "mujoco": "mujoco-forced",
        "simbody": "simbody-forced", "dart": "dart-forced"}

ENGINES = wb.engines()
BY_NAME = {e["name"]: e for e in ENGINES}


def family(name):
    return name.split("-")[0]


def built_families():
    """{family: the mode run for it} over the families this build has but
    the reference: the mode of PICK, or the family's first when a build
    has the family without it."""
    out = {}
    for e in ENGINES:
        f = family(e["name"])
        if f == "reference":
            continue
        if f not in out or e["name"] == PICK.get(f):
            out[f] = e["name"]
    return out


def modes():
    """The reference and one mode per built family (what is absent is not
    generated)."""
    return ["reference"] + list(built_families().values())


def fixed_step(name):
    return not BY_NAME[name]["adaptive"]


def cli(*args, status=0, timeout=600):
    """`walkbench ARGS...` run as a program: the completed process, its exit
    status checked to be status."""
    assert WALKBENCH and os.access(WALKBENCH, os.X_OK), f"WALKBENCH={WALKBENCH!r}: set it to the walkbench command"
    p = subprocess.run([WALKBENCH, *map(str, args)], capture_output=True, text=True, timeout=timeout)
    assert p.returncode == status, f"walkbench {' '.join(map(str, args))}: status {p.returncode}\n{p.stderr}"
    return p


def bits(x):
    return struct.pack("<d", x)


def assert_same(a, b, where="$"):
    """a and b equal as JSON values, to the bit: the same keys in the same
    order, the same types (a bool is not an int, an int not a float), every
    float the same 64 bits (so -0.0 is not 0.0 and a NaN equals a NaN)."""
    assert type(a) is type(b), f"{where}: {type(a).__name__} {a!r} != {type(b).__name__} {b!r}"
    if isinstance(a, dict):
        assert list(a) == list(b), f"{where}: keys {list(a)} != {list(b)}"
        for k in a:
            assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: {len(a)} items != {len(b)}"
        for k, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{k}]")
    elif isinstance(a, float):
        assert bits(a) == bits(b), f"{where}: {a!r} != {b!r}"
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def without_timing(j):
    """A run's JSON without its wall-clock figures, which must be there (and
    be numbers): left out, not missing."""
    for k in TIMING:
        assert k in j and isinstance(j[k], (int, float)) and not isinstance(j[k], bool), (k, j.get(k))
    return {k: v for k, v in j.items() if k not in TIMING}


def same_bits(a, b):
    """Two float arrays equal bit for bit (NaN payloads and zeros' signs
    included)."""
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def read_csv(path):
    """A CSV as its header and its cells, column by column (text)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert all(len(r) == len(header) for r in body), path
    return header, {name: [r[k] for r in body] for k, name in enumerate(header)}


def assert_column(name, got, cells):
    """An array the package returned equal to a CSV column's cells as the
    CSV says them: numbers to the bit (a whole-number column as integers,
    an empty cell NaN), text as text."""
    assert isinstance(got, np.ndarray) and got.shape == (len(cells),), (name, type(got), np.shape(got))
    if got.dtype.kind == "f":
        empty = np.array([c == "" for c in cells], dtype=bool)
        assert np.isnan(got[empty]).all(), f"{name}: an empty cell is not NaN"
        want = np.array([float(c) for c, e in zip(cells, empty) if not e], dtype=np.float64)
        assert same_bits(got[~empty], want), f"{name}: {first_difference(got[~empty], want)}"
    elif got.dtype.kind in "iu":
        assert got.tolist() == [int(c) for c in cells], f"{name}: {first_difference(got, [int(c) for c in cells])}"
    else:
        assert got.dtype.kind in "UO", (name, got.dtype)
        # a text column of the package is text in the CSV too: not numbers
        # it failed to read as such
        assert not all(is_number(c) for c in cells if c != ""), f"{name}: numbers returned as text"
        assert [str(v) for v in got] == cells, f"{name}: {first_difference([str(v) for v in got], cells)}"


def is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def first_difference(a, b):
    for k, (x, y) in enumerate(zip(a, b)):
        if not (x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y))) or (
                isinstance(x, float) and bits(float(x)) != bits(float(y))):
            return f"row {k}: {x!r} != {y!r}"
    return f"lengths {len(a)} != {len(b)}"
