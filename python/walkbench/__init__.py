"""walkbench from Python: runs, benches and studies as NumPy arrays.

The passive walker of Qi, Wang & Li (Robotica 2010) in every physics engine
walkbench builds, driven in this process through the C library (the module
``walkbench._walkbench``): no process per run, no file written unless asked.

    >>> import walkbench as wb
    >>> d = wb.scenario("table1", gamma=0.015)
    >>> r = wb.run(d, engine="ode-implicit", dt=5e-4, time=20)
    >>> r.step_length_m, r.trajectory["t_s"].shape

Descriptions (:func:`scenario`, :func:`load`) are read-only; ``replace``
makes a changed one.  :func:`run` is one run; :func:`bench`, :func:`sweep`,
:func:`fixedpoint` and :func:`calibrate` are the ``walkbench`` commands,
their options as keyword arguments (``--max-evals 40`` is ``max_evals=40``,
``--continue`` is ``continue_=True``), their rows returned as arrays.

Bad input raises ValueError with the C library's message (the file, the
line, the key); a failing engine library or tool raises
:class:`EngineError`.  A fall or a divergence is a result, as on the
command line.  SIGINT during a call of the main thread stops it and raises
KeyboardInterrupt.  docs/python.md is the manual.
"""

import csv
import functools
import json
import math
import os
import tempfile
import threading

import numpy as np

from . import _layout
from . import _walkbench as _c

__all__ = ["Columns", "Description", "EngineError", "Result", "Rows", "bench", "calibrate", "engines", "fixedpoint", "keys",
           "load", "run", "scenario", "sweep"]

EngineError = _c.EngineError

_here = os.path.dirname(os.path.abspath(__file__))
for _dir in (os.path.join(_here, _layout.SCENARIOS), os.path.join(_here, "scenarios")):
    if os.path.isdir(_dir):  # installed, else the build tree's link to the source's
        _c.use_scenarios(_dir)
        break

_TRAJ_COLS, _STEP_COLS = _c.columns()
_EVENTS = np.array(_c.event_names())
_ROLES = np.array(["swing", "stance"])


def _main_thread():
    return threading.current_thread() is threading.main_thread()


def _text(value):
    """A value as a scenario or a command line writes it (numbers exactly)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


# ---- the keys ---------------------------------------------------------------------

_FIELDS = _c.fields()
_BY_NAME = {f["section"] + "." + f["key"]: f for f in _FIELDS}


def keys():
    """Every scenario key, as ``walkbench keys`` lists them: a list of dicts
    with name ("section.key"), section, key, unit, type, required, default,
    range, help, choices."""
    return [dict(name=f["section"] + "." + f["key"], **f) for f in _FIELDS]


def _key_name(name):
    """A keyword argument's key: "model_gamma" or "gamma" (when one section
    has it) to "model.gamma"."""
    if name in _BY_NAME:
        return name
    section, _, key = name.partition("_")
    if section + "." + key in _BY_NAME:
        return section + "." + key
    matches = [n for n, f in _BY_NAME.items() if f["key"] == name]
    if len(matches) == 1:
        return matches[0]
    if matches:
        raise ValueError(f"{name}: a key of {len(matches)} sections: say which, as "
                         + " or ".join(m.replace(".", "_") for m in matches))
    raise ValueError(f"{name}: no such scenario key; walkbench.keys() lists them")


def _assignments(set_, overrides):
    out = [f"{k}={_text(v)}" for k, v in (set_ or {}).items()]
    out += [f"{_key_name(k)}={_text(v)}" for k, v in overrides.items()]
    return out


def _list(x):
    if x is None:
        return []
    if isinstance(x, (str, os.PathLike)):
        return [os.fspath(x)]
    return [os.fspath(v) for v in x]


def _params(params):
    if params is None:
        return []
    if isinstance(params, dict):
        return [f"{k}={_text(v)}" for k, v in params.items()]
    return list(params)


# ---- descriptions -----------------------------------------------------------------

class Description:
    """A walker description: every key of the scenario, read-only.

    ``d["model.gamma"]`` is a key's value (float, int, bool, or a choice's
    name), ``d.unit("model.gamma")`` its unit; ``d.keys()``, ``d.items()``
    and iteration go over every key; ``d.dump()`` is the full scenario
    file's text; ``d.replace(gamma=0.02)`` a new description with changes.
    It is made as the command line makes it (``SCENARIO --set ...
    --settings ... --param ...``), and keeps that recipe: the commands run
    on exactly it.
    """

    __slots__ = ("_c", "_path", "_sets", "_settings", "_params")

    def __init__(self, path, sets=(), settings=(), params=(), _what="load"):
        self._path = os.fspath(path)
        self._sets = list(sets)
        self._settings = [os.path.abspath(s) for s in settings]
        self._params = list(params)
        self._c = _c.load(_what, self._path, self._sets, self._settings, self._params)

    def __getitem__(self, name):
        section, _, key = name.partition(".")
        return self._c.get(section, key)

    def __iter__(self):
        return iter(_BY_NAME)

    def __len__(self):
        return len(_BY_NAME)

    def __contains__(self, name):
        return name in _BY_NAME

    def keys(self):
        return list(_BY_NAME)

    def items(self):
        return [(n, self[n]) for n in _BY_NAME]

    def unit(self, name):
        """The key's SI unit ("-" for none)."""
        if name not in _BY_NAME:
            raise KeyError(f"{name}: no such key; walkbench.keys() lists them")
        return _BY_NAME[name]["unit"]

    @property
    def name(self):
        """The scenario file it came from."""
        return self._c.name

    def dump(self):
        """Every key, as a scenario file's text (``walkbench dump``)."""
        return self._c.dump()

    def json(self):
        """The description as the JSON outputs carry it (a dict)."""
        return json.loads(self._c.json())

    def replace(self, set=None, settings=None, params=None, **overrides):
        """A new description: this one with more assignments (``set=`` a dict
        of "section.key": value, or keyword arguments), settings files and
        engine parameters ("engine.key": value); a later one wins."""
        return Description(self._path, self._sets + _assignments(set, overrides),
                           self._settings + _list(settings), self._params + _params(params), "replace")

    def _argv(self):
        argv = [self._path]
        for s in self._sets:
            argv += ["--set", s]
        for s in self._settings:
            argv += ["--settings", s]
        for p in self._params:
            argv += ["--param", p]
        return argv

    def __repr__(self):
        changes = "".join(f", {s}" for s in self._sets + self._params)
        return f"<walkbench.Description {self._path}{changes}>"


def scenario(name, set=None, settings=None, params=None, **overrides):
    """An installed scenario by name ("table1", "table2", "garcia"; ``walkbench
    scenarios`` lists them), or a file, with changes: ``set=`` a dict of
    "section.key": value, keyword arguments ``gamma=0.015`` or
    ``model_gamma=0.015``, ``settings=`` JSON settings files, ``params=``
    engine parameters {"ode-implicit.dt": 1e-4}."""
    return Description(name, _assignments(set, overrides), _list(settings), _params(params), "scenario")


def load(path, set=None, settings=None, params=None, **overrides):
    """A scenario file, with changes as for :func:`scenario`."""
    return Description(path, _assignments(set, overrides), _list(settings), _params(params), "load")


def _desc(d):
    if isinstance(d, Description):
        return d
    if isinstance(d, (str, os.PathLike)):
        return scenario(d)
    raise TypeError(f"expected a walkbench.Description or a scenario's name, not {type(d).__name__}")


# ---- one run ----------------------------------------------------------------------

_UNITS = ("s", "m", "rad", "mps", "radps", "N", "J")  # the units the CSVs' names end in


class Columns(dict):
    """Columns by their CSV names ("t_s", "theta1_rad", "N1_N"), each also
    found by its name without the unit ("t", "theta1", "N1"); the keys are
    the CSV's."""

    def __missing__(self, name):
        matches = [n for n in self if n.rpartition("_")[::2] in ((name, u) for u in _UNITS)]
        if len(matches) == 1:
            return self[matches[0]]
        raise KeyError(name)


class Result:
    """One run: its figures as attributes (``walkbench run --json``'s keys:
    step_length_m, step_period_s, speed_mps, peak_normal_N, fell,
    fall_reason, gait_period, ...; ``r.json`` is that dict whole), the
    trajectory and the steps as dicts of 1-D arrays named as trajectory.csv's
    and steps.csv's columns (the roles "stance"/"swing", the event by name;
    the others views of one array, without a copy; each dict made when
    first read: a loop reading only the figures does not pay for them)."""

    def __init__(self, j, traj, steps):
        self.json = j  # the binding's dict: json.loads of the --json text
        self._traj, self._steps = traj, steps

    @functools.cached_property
    def trajectory(self):
        """trajectory.csv's columns (None for a run with trajectory=False)."""
        if self._traj is None:
            return None
        cols = Columns((n, self._traj[:, k]) for k, n in enumerate(_TRAJ_COLS))
        for n in ("role1", "role2"):
            cols[n] = _ROLES[cols[n].astype(np.intp)]
        cols["event"] = _EVENTS[cols["event"].astype(np.intp)]
        for n in ("armed1", "armed2", "event_leg"):
            cols[n] = cols[n].astype(np.int64)
        return cols

    @property
    def heel_strikes(self):
        """The heel strikes (``walkbench run --json``'s "steps", which the
        attribute steps, the steps' arrays, hides)."""
        return self.json["steps"]

    @functools.cached_property
    def steps(self):
        """steps.csv's columns (``r.json["steps"]`` is the count of heel strikes)."""
        cols = Columns((n, self._steps[:, k]) for k, n in enumerate(_STEP_COLS))
        for n in ("step", "leg", "slipped"):
            cols[n] = cols[n].astype(np.int64)
        return cols

    def __getattr__(self, name):
        try:
            return self.__dict__["json"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self):
        return ["json", "trajectory", "steps", "heel_strikes"] + list(self.json)

    def __repr__(self):
        j = self.json
        verdict = "diverged" if j["diverged"] else "fell" if j["fell"] else "walks"
        return (f"<walkbench.Result {j['engine']}: {verdict}, {j['steps']} heel strikes, "
                f"L {j['step_length_m']} m, T {j['step_period_s']} s>")


@functools.lru_cache(maxsize=64)  # a value once accepted is not parsed again (a failure is not kept)
def _check_run(dt, time, steps):
    """dt, time and steps in the command line's ranges (steps=0 would be no
    limit, a run of 1e9 s; dt=NaN the default step), and not both time and
    steps, as `walkbench run` checks them."""
    _c.check_run(_options(dict(dt=dt, time=time, steps=steps)))


def run(desc, engine="reference", dt=None, time=None, steps=None, params=None, settings=None, trajectory=True):
    """``walkbench run``, without its files: desc (a Description or a
    scenario's name) on engine, with the fixed step dt [s], for time [s] or
    until steps heel strikes, with more engine parameters ({"engine.key":
    value}) and settings files.  Returns a :class:`Result`
    (trajectory=False: without the trajectory, the cheaper)."""
    d = _desc(desc)
    _check_run(dt, time, steps)
    if params or settings:
        d = d.replace(settings=settings, params=params)
    return Result(*_c.run(d._c, engine, math.nan if dt is None else float(dt), math.nan if time is None else
                          float(time), -1 if steps is None else int(steps), bool(trajectory), _main_thread()))


# ---- the commands -----------------------------------------------------------------

def _command(argv):
    """Runs ``walkbench ARGV...`` in this process: (status, stdout, stderr)."""
    status, out, err, stopped = _c.command(["walkbench"] + argv, _main_thread())
    if stopped or status >= 128:
        raise KeyboardInterrupt
    return status, out, err


def _fail(status, err):
    message = err.strip() or f"walkbench failed with status {status}"
    raise (ValueError if status == 2 else EngineError)(message)


def _options(options):
    """Keyword arguments as the command line's options: max_evals=40 as
    --max-evals 40; True as a flag, False and None left out; a list repeated
    (--vary, --set, ...) or comma-separated (--engines, --dt)."""
    argv = []
    for name, value in options.items():
        opt = name.rstrip("_").replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            argv.append("--" + opt)
        elif isinstance(value, (list, tuple)):
            if _c.option_repeats(opt) == 1:
                for v in value:
                    argv += ["--" + opt, _text(v)]
            else:
                argv += ["--" + opt, ",".join(_text(v) for v in value)]
        else:
            argv += ["--" + opt, _text(os.fspath(value) if isinstance(value, os.PathLike) else value)]
    return argv


def _cells(values):
    """A CSV column as an array: whole numbers as int64, numbers as float64
    (an empty cell NaN), else text."""
    try:
        x = np.array([float(v) if v != "" else math.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values)
    if x.size and not np.isnan(x).any() and (x == np.round(x)).all() and all("." not in v and "e" not in v.lower()
                                                                               for v in values):
        return x.astype(np.int64)
    return x


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: _cells([r[k] for r in body]) for k, name in enumerate(header)}


def _columns(records):
    """A JSON list of objects as arrays, one per key (a missing or null
    value NaN where the others are numbers)."""
    names = list(dict.fromkeys(k for r in records for k in r))
    cols = {}
    for n in names:
        v = [r.get(n) for r in records]
        if all(isinstance(x, bool) for x in v):
            cols[n] = np.array(v, dtype=bool)
        elif all(x is None or isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            cols[n] = np.array([math.nan if x is None else x for x in v])
        elif all(isinstance(x, list) for x in v) and len({np.shape(x) for x in v}) == 1:
            try:  # lists of numbers alike (multipliers, section states): one more axis
                cols[n] = np.array(v, dtype=np.float64)
            except (TypeError, ValueError):
                cols[n] = np.array(v, dtype=object)
        else:
            cols[n] = np.array(v, dtype=object)
    return cols


class Rows(dict):
    """A command's rows: its CSV's columns as arrays, by name; ``.json`` its
    JSON output (a dict); ``.out`` the folder of its reports, or None."""

    def __init__(self, columns, meta, out):
        super().__init__(columns)
        self.json = meta
        self.out = out

    def __repr__(self):
        n = len(next(iter(self.values()))) if self else 0
        return f"<walkbench.Rows {n} rows: {', '.join(self)}>"


def _study(command, positional, csv_name, json_name, out, options):
    """A command that writes its reports to a folder: run into out (or a
    temporary folder, removed after), its CSV and JSON read back."""
    with tempfile.TemporaryDirectory(prefix="walkbench-") as tmp:
        where = os.fspath(out) if out is not None else os.path.join(tmp, "out")
        status, _, err = _command([command] + positional + _options(options) + ["--out", where])
        # 1 with the outputs written: units the tool lost, which they list
        if status not in (0, 1) or status == 1 and not os.path.exists(os.path.join(where, json_name)):
            _fail(status, err)
        with open(os.path.join(where, json_name)) as f:
            meta = json.load(f)
        columns = _read_csv(os.path.join(where, csv_name)) if csv_name else {}
        if status == 1:
            meta.setdefault("lost", err.strip())
        return Rows(columns, meta, os.path.abspath(where) if out is not None else None)


def _scenario_args(command, scenarios):
    """The SCENARIO arguments of a command that takes several: None (its
    default), one or a list of names, paths or unchanged Descriptions."""
    if scenarios is None:
        return []
    if isinstance(scenarios, (str, os.PathLike, Description)):
        scenarios = [scenarios]
    argv = []
    for s in scenarios:
        if isinstance(s, Description):
            if s._sets or s._settings or s._params:
                raise ValueError(f"{command}: a scenario with changes: write it to a file (d.dump()) and pass "
                                 "its path")
            argv.append(s._path)
        else:
            argv.append(os.fspath(s))
    return argv


def bench(scenarios=None, out=None, **options):
    """``walkbench bench [SCENARIO...]``: every engine against the reference
    (engines=, dt=, time=, jobs=, population=, seed=, ladder=,
    calibrated=, ...).  Returns results.csv's rows as arrays; ``.json`` is
    results.json.  The reports (report.html...) are written only into
    out."""
    return _study("bench", _scenario_args("bench", scenarios), "results.csv", "results.json", out, options)


def sweep(desc, vary, out=None, **options):
    """``walkbench sweep SCENARIO --vary S.K=FROM:TO:STEP ...``: vary one or
    more keys ("model.gamma=0.01:0.02:0.001", or a list of them), with
    engine=, dt=, steps=, discard=, continue_=, jobs=.  Returns sweep.csv's
    rows (one per point and recorded step) as arrays; ``.json`` is
    sweep.json."""
    options["vary"] = [vary] if isinstance(vary, str) else list(vary)
    return _study("sweep", _desc(desc)._argv(), "sweep.csv", "sweep.json", out, options)


def calibrate(scenarios=None, out=None, **options):
    """``walkbench calibrate [SCENARIO...] --engine E``: a native-fixed mode's
    contact settings fitted to the reference (engine=, max_evals=,
    optimizer=, bounds=, weights=, heldout=, ...).  Returns its history,
    one row per evaluation (eval, J and each fitted value), as arrays;
    ``.json`` is calibrate.json (its "settings" for settings= of run, through
    the file in out).  The reports only into out."""
    rows = _study("calibrate", _scenario_args("calibrate", scenarios), None, "calibrate.json", out, options)
    return Rows(_columns(rows.json["history"]), rows.json, rows.out)


def stability(out=None, **options):
    """``walkbench stability``: each engine's gait stability (engines=, dt=,
    jobs=, ...): Tables I and II's dominant Floquet multipliers with their
    uncertainties, the walk back from four pushes and Table I's doubling
    slope.  Returns one row per engine (engine, dt_s, wall_s and the
    records' nested dicts as arrays of objects); ``.json`` is
    stability.json (for stability= of bench and paper, through the file in
    out).  The reports only into out."""
    rows = _study("stability", [], None, "stability.json", out, options)
    return Rows(_columns(rows.json["engines"]), rows.json, rows.out)


def fixedpoint(desc, **options):
    """``walkbench fixedpoint SCENARIO --json``: the periodic gait as a fixed
    point of the step-to-step map (engine=, dt=, period=), its Floquet
    multipliers as a complex array; with vary="S.K=FROM:TO:STEP" its
    continuation, the points' figures as arrays.  A gait not found is a
    result (converged False, with why)."""
    status, out, err = _command(["fixedpoint"] + _desc(desc)._argv() + _options(options) + ["--json"])
    if status not in (0, 1) or not out.strip():
        _fail(status, err)
    j = json.loads(out)
    if "points" in j:
        return Rows(_columns(j["points"]), j, None)
    if j.get("multipliers"):
        j["multipliers"] = np.array([complex(re, im) for re, im in j["multipliers"]])
    return j


def engines():
    """The engines and modes compiled in, with their parameters (``walkbench
    engines --json``): a list of dicts."""
    status, out, err = _command(["engines", "--json"])
    if status != 0:
        _fail(status, err)
    return json.loads(out)
