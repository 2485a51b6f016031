"""The package equals the command line, to the bit: the same run through
wb.run and through `walkbench run` (a program of its own, WALKBENCH) gives
the same JSON number for number (the wall-clock figures left out), and
the same trajectory.csv and steps.csv column by column; wb.sweep gives
sweep.csv, wb.fixedpoint `walkbench fixedpoint --json`; keys(), engines()
and Description.dump() are `walkbench keys`, `engines --json` and `dump`.

The engines: the reference and one mode per family this build has
(wbcheck.PICK); a family not built generates no test (a reference-only
build runs the reference's).  Short runs: the expected value is always the
other path's, never a number pasted here.
"""

import json
import os
import re

import numpy as np
import pytest

import walkbench as wb
from wbcheck import (BY_NAME, ENGINES, SOURCE, assert_column, assert_same, bits, cli, family,
                     fixed_step, modes, read_csv, same_bits, without_timing)

MODES = modes()
FIXED = [m for m in MODES if fixed_step(m)]
TIME = {"reference": 2.0}  # [s] simulated: 4 heel strikes of Table I; the other modes, slower, 1 s (2)
T_OTHER = 1.0
DT = 2.5e-4  # [s] half the implicit modes' default, within every fixed-step mode's 1e-7..0.05
# one parameter per mode that has one worth changing (in its range; a
# value not the default, so the run differs)
PARAM = {"reference": ("rtol", 1e-8), "ode-implicit": ("passes", 2), "bullet-implicit": ("iterations", 30),
         "mujoco-forced": ("integrator", "rk4"), "simbody-forced": ("tolerance", 1e-6)}
CALIBRATED = sorted(f for f in os.listdir(os.path.join(SOURCE, "scenarios", "calibrated")) if f.endswith(".json"))
BUILT_CALIBRATED = [f for f in CALIBRATED if f[:-5] in BY_NAME]


def t_of(mode):
    return TIME.get(mode, T_OTHER)


def cli_json(*args):
    return json.loads(cli("run", *args, "--json").stdout)


def test_the_modes_run_here_are_the_builds():
    # the parametrization is what engines() lists: the reference, and for
    # each family built exactly one of its modes
    names = [e["name"] for e in ENGINES]
    assert MODES[0] == "reference" and "reference" in names
    assert set(MODES) <= set(names)
    assert sorted(family(m) for m in MODES[1:]) == sorted({family(n) for n in names} - {"reference"})


@pytest.mark.parametrize("mode", MODES)
def test_run_json_equals_cli(mode):
    d = wb.scenario("table1")
    r = wb.run(d, engine=mode, time=t_of(mode))
    want = cli_json("table1", "--engine", mode, "--time", t_of(mode))
    assert_same(without_timing(r.json), without_timing(want))
    # the run is one (not a default of neither): what was asked for ran
    assert r.json["engine"] == mode and r.json["description"]["run"]["time_s"] == t_of(mode)
    assert t_of(mode) <= r.json["sim_s"] < t_of(mode) + 0.01 and r.json["steps"] > 0  # to the step past T
    # the attributes are the JSON's
    assert bits(r.step_length_m) == bits(want["step_length_m"]) and r.fell is want["fell"] is False
    assert r.gait_period == want["gait_period"] and r.fall_reason is None


if FIXED:  # a build without a fixed-step mode has no such test (not a skipped one)
    @pytest.mark.parametrize("mode", FIXED)
    def test_run_with_dt_equals_cli(mode):
        r = wb.run("table1", engine=mode, time=t_of(mode), dt=DT)
        want = cli_json("table1", "--engine", mode, "--time", t_of(mode), "--dt", repr(DT))
        assert_same(without_timing(r.json), without_timing(want))
        # the step asked for is the one taken, and it changed the run
        assert float(r.json["engine_params"]["dt"]) == DT
        default = wb.run("table1", engine=mode, time=t_of(mode), trajectory=False)
        assert float(default.json["engine_params"]["dt"]) != DT and default.engine_steps != r.engine_steps


@pytest.mark.parametrize("mode", [m for m in MODES if m in PARAM])
def test_run_with_params_equals_cli(mode):
    key, value = PARAM[mode]
    r = wb.run(wb.scenario("table1"), engine=mode, time=t_of(mode), params={f"{mode}.{key}": value})
    want = cli_json("table1", "--engine", mode, "--time", t_of(mode), "--param", f"{mode}.{key}={value!s}")
    assert_same(without_timing(r.json), without_timing(want))
    assert r.json["engine_params"][key] != next(p["default"] for p in BY_NAME[mode]["params"] if p["name"] == key)
    # the same parameter given in the description instead of the call
    r2 = wb.run(wb.scenario("table1", params={f"{mode}.{key}": value}), engine=mode, time=t_of(mode))
    assert_same(without_timing(r2.json), without_timing(r.json))


if BUILT_CALIBRATED:  # the calibrations of the modes built (none in a reference-only build)
    @pytest.mark.parametrize("name", BUILT_CALIBRATED)
    def test_run_with_calibrated_settings_equals_cli(name):
        path = os.path.join(SOURCE, "scenarios", "calibrated", name)
        mode = name[:-5]
        r = wb.run("table1", engine=mode, time=T_OTHER, settings=path)
        want = cli_json("table1", "--engine", mode, "--time", T_OTHER, "--settings", path)
        assert_same(without_timing(r.json), without_timing(want))
        # the file's settings are the run's
        with open(path) as f:
            settings = json.load(f)["settings"][mode]
        for k, v in settings.items():
            assert float(r.json["engine_params"][k]) == v, (k, r.json["engine_params"][k], v)


def test_run_with_a_settings_file_equals_cli(tmp_path):
    # the reference in every build: a settings file of its own
    path = tmp_path / "settings.json"
    path.write_text(json.dumps({"settings": {"reference": {"rtol": 1e-8, "max_step": 0.005}}}))
    r = wb.run("table1", time=2, settings=path)
    want = cli_json("table1", "--time", 2, "--settings", path)
    assert_same(without_timing(r.json), without_timing(want))
    assert float(r.json["engine_params"]["rtol"]) == 1e-8 and float(r.json["engine_params"]["max_step"]) == 0.005


@pytest.mark.parametrize("mode", MODES)
def test_run_with_set_overrides_equals_cli(mode):
    sets = {"model.gamma": 0.015, "leg2.m": 1.25, "contact.mus": 0.6}
    d = wb.scenario("table1", set=sets)
    r = wb.run(d, engine=mode, time=t_of(mode))
    argv = [a for k, v in sets.items() for a in ("--set", f"{k}={v!r}")]
    want = cli_json("table1", "--engine", mode, "--time", t_of(mode), *argv)
    assert_same(without_timing(r.json), without_timing(want))
    assert all(d[k] == v for k, v in sets.items())
    # the keyword form is the same description
    d2 = wb.scenario("table1", gamma=0.015, leg2_m=1.25, mus=0.6)
    assert d2.dump() == d.dump()


def test_run_until_steps_equals_cli():
    r = wb.run("table1", steps=5)
    want = cli_json("table1", "--steps", 5)
    assert_same(without_timing(r.json), without_timing(want))
    assert r.json["steps"] == 5 and len(r.steps["step"]) == 4  # 5 heel strikes bound 4 whole steps


def test_description_json_is_the_runs():
    d = wb.scenario("table1", gamma=0.017, set={"run.time": 0.25})  # its own time: run's time= would change it
    assert_same(d.json(), wb.run(d, trajectory=False).json["description"])


@pytest.mark.parametrize("mode", MODES)
def test_trajectory_and_steps_equal_the_csv(mode, tmp_path):
    t = t_of(mode)
    r = wb.run(wb.scenario("table1"), engine=mode, time=t)
    out = tmp_path / "out"
    cli("run", "table1", "--engine", mode, "--time", t, "--out", out)
    header, cells = read_csv(out / "trajectory.csv")
    assert list(r.trajectory) == header
    assert len(cells["t_s"]) > 200  # the run's samples (every 1 ms or an adaptive step, the events): many
    for name in header:
        assert_column(name, r.trajectory[name], cells[name])
    # the roles and events by name, as the CSV writes them (not codes)
    assert set(r.trajectory["role1"]) == {"stance", "swing"} and "heel_strike" in set(r.trajectory["event"])
    header, cells = read_csv(out / "steps.csv")
    assert list(r.steps) == header and len(cells["step"]) == r.json["steps"] - 1 > 0
    for name in header:
        assert_column(name, r.steps[name], cells[name])
    # and the JSON written beside them is the run's
    with open(out / "summary.json") as f:
        assert_same(without_timing(r.json), without_timing(json.load(f)))


def test_trajectory_is_a_view_without_a_copy():
    r = wb.run("table1", time=0.5)
    t, x = r.trajectory["t_s"], r.trajectory["x0_m"]
    # the numeric columns are views of one (samples, columns) array the run
    # filled, read-only: column k of row-major rows, a stride of a whole row
    whole = t.base
    assert isinstance(whole, np.ndarray) and x.base is whole and whole.shape == (len(t), len(r.trajectory))
    assert t.strides == (whole.strides[0],) == (8 * len(r.trajectory),) and not t.flags.writeable
    assert np.shares_memory(t, whole) and same_bits(whole[:, 0], t)


def test_columns_are_found_without_their_units():
    # the issue's own line reads r.trajectory['t']: each CSV column is also
    # found by its name without its unit suffix, the same array; the keys
    # stay the CSV's, and a name that is not a column less its unit (the
    # start of "energy_residual", which has none) is no column
    r = wb.run("table1", time=0.5)
    for short, name in (("t", "t_s"), ("theta1", "theta1_rad"), ("N1", "N1_N"), ("omega2", "omega2_radps")):
        assert r.trajectory[short] is r.trajectory[name]
        assert short not in r.trajectory
    assert r.steps["length"] is r.steps["length_m"] and r.steps["energy_change"] is r.steps["energy_change_J"]
    for missing in ("energy", "x", "role"):
        with pytest.raises(KeyError):
            r.steps[missing] if missing == "energy" else r.trajectory[missing]


def test_sweep_equals_cli(tmp_path):
    vary = "model.gamma=0.005:0.024:0.001"  # 20 slopes, all walking on Table I's walker
    opts = dict(steps=6, discard=3, jobs=2)
    rows = wb.sweep(wb.scenario("table1"), vary, **opts)
    out = tmp_path / "sweep"
    cli("sweep", "table1", "--vary", vary, "--steps", 6, "--discard", 3, "--jobs", 2, "--out", out)
    header, cells = read_csv(out / "sweep.csv")
    assert list(rows) == header
    for name in header:
        assert_column(name, rows[name], cells[name])
    assert len(set(rows["model.gamma"].tolist())) == 20 and len(set(rows["point"].tolist())) == 20
    with open(out / "sweep.json") as f:
        assert_same(rows.json, json.load(f))
    assert rows.out is None  # no out=: the reports were written into a temporary, gone


def test_sweep_writes_the_same_reports_into_out(tmp_path):
    vary = "model.gamma=0.01:0.02:0.005"
    rows = wb.sweep("table1", vary, steps=5, discard=2, jobs=1, out=tmp_path / "py")
    cli("sweep", "table1", "--vary", vary, "--steps", 5, "--discard", 2, "--jobs", 1, "--out", tmp_path / "cli")
    assert rows.out == str(tmp_path / "py")
    for name in ("sweep.csv", "sweep.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert (tmp_path / "py" / "sweep.png").stat().st_size > 0


def test_fixedpoint_equals_cli():
    got = wb.fixedpoint(wb.scenario("table1"))
    want = json.loads(cli("fixedpoint", "table1", "--json").stdout)
    m = got.pop("multipliers")
    pairs = want.pop("multipliers")
    assert_same(got, want)
    assert isinstance(m, np.ndarray) and m.dtype == np.complex128 and len(m) == len(pairs) > 0
    assert same_bits(m.real, [p[0] for p in pairs]) and same_bits(m.imag, [p[1] for p in pairs])
    assert got["converged"] is True


def test_stability_equals_cli(tmp_path):
    rows = wb.stability(engines="reference", jobs=1, out=tmp_path / "py")
    cli("stability", "--engines", "reference", "--jobs", 1, "--out", tmp_path / "cli")
    want = json.loads((tmp_path / "cli" / "stability.json").read_text())
    got = rows.json
    for j in (got, want):  # the study's own wall time differs
        for e in j["engines"]:
            e.pop("wall_s")
    assert_same(got, want)
    assert list(rows["engine"]) == ["reference"]
    assert rows["table1"][0]["modulus"] == want["engines"][0]["table1"]["modulus"]


def test_fixedpoint_continuation_equals_cli():
    vary = "model.gamma=0.015:0.02:0.0025"
    got = wb.fixedpoint("table1", vary=vary)
    want = json.loads(cli("fixedpoint", "table1", "--vary", vary, "--json").stdout)
    assert_same(got.json, want)
    points = want["points"]
    assert len(points) == 3
    for name, column in got.items():
        assert len(column) == len(points)
        for k, p in enumerate(points):
            if isinstance(p[name], list):  # the multipliers, the section's state: numbers
                assert same_bits(np.asarray(column[k], dtype=float), np.asarray(p[name], dtype=float)), (name, k)
            elif p[name] is None:  # a null is NaN in a column of numbers (_columns)
                assert np.isnan(column[k]), (name, k)
            else:
                v = column[k].item() if isinstance(column[k], np.generic) else column[k]
                assert_same(v, p[name], f"{name}[{k}]")


def keys_text():
    """`walkbench keys` as {"section.key": its line's text}, the [engine.NAME]
    placeholder left out."""
    out, section = {}, None
    for line in cli("keys").stdout.splitlines():
        m = re.fullmatch(r"  \[(\S+)\]", line)
        if m:
            section = m.group(1)
            continue
        m = re.fullmatch(r"    (\S+)\s+(.*)", line)
        if m and section != "engine.NAME":
            out[f"{section}.{m.group(1)}"] = m.group(2)
    return out


def test_keys_equal_cli():
    text = keys_text()
    keys = wb.keys()
    assert [k["name"] for k in keys] == list(text)
    for k in keys:
        line = text[k["name"]]
        # HELP [UNIT]; RANGE  (DEFAULT), the unit before the help's remark
        what, tail = re.fullmatch(r"(.*?)  \((.*)\)", line).groups()
        if k["range"]:
            assert what.endswith("; " + k["range"]), (k["name"], line)
            what = what[:-len(k["range"]) - 2]
        if k["unit"] != "-":
            assert f" [{k['unit']}]" in what, (k["name"], line)
            what = what.replace(f" [{k['unit']}]", "", 1)
        assert what == k["help"], (k["name"], line)
        if k["required"]:
            assert tail == "required" and k["default"] is None
        elif k["inherit"]:
            assert tail == f"default: {k['inherit']}.{k['key']}", (k["name"], tail)
        else:
            text_default = tail.removeprefix("default ")
            if k["type"] == "real":
                assert float(text_default) == k["default"]
            elif k["type"] == "int":
                assert int(text_default) == k["default"]
            elif k["type"] == "bool":
                assert text_default == ("true" if k["default"] else "false")
            else:
                assert text_default == k["default"] and text_default in k["choices"]
    # a description has every key, with its unit
    d = wb.scenario("table1")
    assert d.keys() == [k["name"] for k in keys] and all(d.unit(k["name"]) == k["unit"] for k in keys)


def test_engines_equal_cli():
    want = json.loads(cli("engines", "--json").stdout)
    assert_same(wb.engines(), want)
    # and the text listing names the same modes and parameters
    text = cli("engines").stdout
    listed = [m.group(1) for m in re.finditer(r"^(\S+) \u2014 ", text, re.M)]
    assert listed == [e["name"] for e in want]
    params = [line.split()[0] for line in text.splitlines() if line.startswith("    ")]
    assert params == [f"{e['name']}.{p['name']}" for e in want for p in e["params"]]


@pytest.mark.parametrize("mode", [e["name"] for e in ENGINES])
def test_every_engine_listed_runs(mode):
    # engines() is what wb.run takes: each listed mode runs under its name
    r = wb.run("table1", engine=mode, time=0.01, trajectory=False)
    assert r.json["engine"] == mode and not r.diverged


@pytest.mark.parametrize("name", ["table1", "table2", "garcia"])
def test_dump_equals_cli(name):
    assert wb.scenario(name).dump() == cli("dump", name).stdout


def test_dump_with_changes_equals_cli(tmp_path):
    settings = tmp_path / "s.json"
    settings.write_text(json.dumps({"settings": {"reference": {"atol": 1e-10}}}))
    d = wb.scenario("table1", set={"model.gamma": 0.012, "leg2.l": 0.41}, settings=[settings],
                    params={"reference.rtol": 1e-7})
    want = cli("dump", "table1", "--set", "model.gamma=0.012", "--set", "leg2.l=0.41", "--settings", settings,
               "--param", "reference.rtol=1e-07").stdout
    assert d.dump() == want
    assert "gamma = 0.012" in want and "rtol = 1e-07" in want and "atol = 1e-10" in want
    # replace() makes the same description from the plain one
    e = wb.scenario("table1").replace(set={"model.gamma": 0.012, "leg2.l": 0.41}, settings=[settings],
                                      params={"reference.rtol": 1e-7})
    assert e.dump() == want


def test_dump_loads_back_to_the_same(tmp_path):
    d = wb.scenario("table2", gamma=0.1, params={"reference.rtol": 1e-7})
    path = tmp_path / "d.ini"
    path.write_text(d.dump())
    e = wb.load(path)
    # the same text but the first line, which names the file it came from
    assert e.dump().split("\n", 1)[1] == d.dump().split("\n", 1)[1]
    assert [e[k] for k in e] == [d[k] for k in d]
    assert e.dump() == cli("dump", path).stdout
