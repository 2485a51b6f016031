"""Every way a call fails, and how: bad input is a ValueError with the C
library's message naming the key (the file and line, the option); a
failure of the tool is a walkbench.EngineError naming what failed; a
wrong type a TypeError; a fall is a result, not an exception.

Where the command line refuses the same input, its message is the one
expected (the package says what `walkbench` says); elsewhere the
expectation is written beside it.
"""

import json
import math

import pytest

import walkbench as wb
from wbcheck import cli, fixed_step, modes

FIXED = [m for m in modes() if fixed_step(m)]


def cli_error(*args, status=2):
    """The command line's message for the same input (its last line)."""
    return cli(*args, status=status).stderr.strip().splitlines()[-1]


# ---- a bad override -------------------------------------------------------------------

@pytest.mark.parametrize("key, value", [("model.gamma", 2.0),      # |gamma| < pi/2
                                        ("model.m", -1.0),         # a mass > 0
                                        ("contact.mud", 0.9),      # mud <= mus = 0.5
                                        ("run.steps", -3),         # 0 to 2147483647
                                        ("foot.shape", "cube"),    # sphere, capsule or box
                                        ("contact.enabled", "maybe")])
def test_a_value_out_of_range_names_the_key(key, value):
    with pytest.raises(ValueError) as e:
        wb.scenario("table1", set={key: value})
    assert key in str(e.value)
    assert str(e.value) in cli_error("dump", "table1", "--set", f"{key}={value}")


def test_a_keyword_override_out_of_range_names_the_key():
    with pytest.raises(ValueError, match=r"model\.gamma"):
        wb.scenario("table1", gamma=2.0)
    with pytest.raises(ValueError, match=r"leg2\.m"):
        wb.scenario("table1", leg2_m=0.0)
    with pytest.raises(ValueError, match=r"model\.gamma"):
        wb.scenario("table1").replace(gamma=-1.6)


def test_an_unknown_key_is_named():
    with pytest.raises(ValueError, match=r"model\.gama") as e:
        wb.scenario("table1", set={"model.gama": 0.01})
    assert str(e.value) in cli_error("dump", "table1", "--set", "model.gama=0.01")
    with pytest.raises(ValueError, match=r"^gama: no such scenario key"):
        wb.scenario("table1", gama=0.01)
    with pytest.raises(ValueError, match=r"nosection\.gamma"):
        wb.scenario("table1", set={"nosection.gamma": 0.01})
    with pytest.raises(KeyError, match="model.gama"):
        wb.scenario("table1").unit("model.gama")


def test_an_ambiguous_bare_key_names_its_sections():
    # m is model.m and leg2.m: the message says which to write
    with pytest.raises(ValueError) as e:
        wb.scenario("table1", m=2.0)
    assert str(e.value).startswith("m:") and "model_m" in str(e.value) and "leg2_m" in str(e.value)
    # the section's form works, and changes that key only
    d = wb.scenario("table1", leg2_m=2.0)
    assert d["leg2.m"] == 2.0 and d["model.m"] == wb.scenario("table1")["model.m"]


def test_a_value_of_the_wrong_kind_is_named():
    with pytest.raises(ValueError, match=r"model\.gamma") as e:
        wb.scenario("table1", set={"model.gamma": "steep"})
    assert str(e.value) in cli_error("dump", "table1", "--set", "model.gamma=steep")


# ---- a bad scenario file --------------------------------------------------------------

BROKEN = {  # a scenario file, the line of its error
    "syntax": ("[model]\nm = 1\nl = 0.4\nthis is not a key\n", 4),
    "number": ("[model]\nm = 1\nl = 0.4\nc = abc\n", 4),
    "section": ("[model]\nm = 1\n[nosuch]\nx = 1\n", 3),  # the section's own line
    "twice": ("[model]\nm = 1\nl = 0.4\nm = 2\n", 4),
}


@pytest.mark.parametrize("kind", BROKEN)
def test_a_broken_scenario_file_names_file_and_line(kind, tmp_path):
    text, line = BROKEN[kind]
    path = tmp_path / f"{kind}.ini"
    path.write_text(text)
    with pytest.raises(ValueError) as e:
        wb.load(path)
    assert str(e.value).startswith(f"{path}:{line}:"), str(e.value)
    assert str(e.value) == cli_error("dump", path)
    # a name that is a file is loaded as the file, by scenario() too
    with pytest.raises(ValueError, match=f"^{path}:{line}:"):
        wb.scenario(str(path))


def test_a_scenario_missing_a_required_key_names_it(tmp_path):
    path = tmp_path / "short.ini"
    text = wb.scenario("table1").dump().replace("\ngamma = ", "\n; gamma = ")
    path.write_text(text)
    with pytest.raises(ValueError, match=r"gamma") as e:
        wb.load(path)
    assert str(path) in str(e.value) and str(e.value) == cli_error("dump", path)


def test_a_missing_file_or_scenario_name(tmp_path):
    with pytest.raises(ValueError, match="No such file or directory") as e:
        wb.load(tmp_path / "none.ini")
    assert str(tmp_path / "none.ini") in str(e.value)
    for name in ("nosuch", ""):
        with pytest.raises(ValueError, match=f"no scenario '{name}'") as e:
            wb.scenario(name)
        assert "'walkbench scenarios' lists them" in str(e.value)
    # a study on a scenario name that is none
    with pytest.raises(ValueError, match="no scenario 'nosuch'"):
        wb.bench("nosuch", engines="reference", time=0.1)
    with pytest.raises(ValueError, match="no scenario 'nosuch'"):
        wb.sweep("nosuch", "model.gamma=0.01:0.02:0.01")


def test_a_broken_settings_file(tmp_path):
    with pytest.raises(ValueError, match="cannot open") as e:
        wb.run("table1", time=0.1, settings=tmp_path / "none.json")
    assert str(tmp_path / "none.json") in str(e.value)
    bad = tmp_path / "bad.json"
    bad.write_text('{"settings": {"reference": {"rtol": "lots"}}}')
    with pytest.raises(ValueError, match=r"reference\.rtol") as e:
        wb.run("table1", time=0.1, settings=bad)
    assert str(bad) in str(e.value)
    bad.write_text("{ not json")
    with pytest.raises(ValueError) as e:
        wb.scenario("table1", settings=bad)
    assert str(bad) in str(e.value)


# ---- engines, steps, parameters -------------------------------------------------------

def test_an_unknown_engine():
    with pytest.raises(ValueError, match="engine no-such-engine: unknown engine"):
        wb.run("table1", engine="no-such-engine", time=0.1)
    assert "no-such-engine" in cli_error("run", "table1", "--engine", "no-such-engine")
    with pytest.raises(ValueError, match="no-such-engine"):
        wb.sweep("table1", "model.gamma=0.01:0.02:0.01", engine="no-such-engine")


@pytest.mark.parametrize("mode", ["reference"] + [m for m in modes() if not fixed_step(m) and m != "reference"])
def test_dt_on_an_adaptive_engine(mode):
    with pytest.raises(ValueError, match=f"engine {mode} is adaptive") as e:
        wb.run("table1", engine=mode, dt=1e-3, time=0.1)
    assert str(e.value).startswith("dt:")


def test_dt_out_of_range():
    # --dt's range, 1e-7..0.05 s, checked before the engine is (so on the
    # reference too, as the command line does); NaN is no step, not the
    # default one
    for mode in ["reference"] + FIXED:
        for dt in (1.0, 0.0, -1e-3, math.inf, math.nan):
            with pytest.raises(ValueError, match="--dt") as e:
                wb.run("table1", engine=mode, dt=dt, time=0.1)
            assert str(e.value) == cli_error("run", "table1", "--engine", mode, "--dt", repr(dt), "--time", 0.1)


@pytest.mark.parametrize("params, what", [({"reference.rtol": 5}, r"reference\.rtol = 5"),              # 1e-14..0.1
                                          ({"reference.nosuch": 1}, r"has no parameter nosuch"),
                                          ({"nosuch.rtol": 1}, r"unknown engine nosuch"),
                                          (["garbage"], r"--param garbage: expected ENGINE\.KEY=VALUE")])
def test_bad_params(params, what):
    with pytest.raises(ValueError, match=what):
        wb.run("table1", time=0.1, params=params)
    with pytest.raises(ValueError, match=what):
        wb.scenario("table1", params=params)


def test_time_and_steps_out_of_range_as_the_command_line():
    # `walkbench run`'s ranges and messages: time 1e-6..1e7, steps 1..1e9, not both
    for kw, args in ((dict(time=-1), ("--time", "-1")), (dict(time=0), ("--time", "0")),
                     (dict(time=math.inf), ("--time", "inf")), (dict(steps=-2), ("--steps", "-2")),
                     (dict(time=1, steps=3), ("--time", "1", "--steps", "3"))):
        with pytest.raises(ValueError) as e:
            wb.run("table1", **kw)
        assert str(e.value) == cli_error("run", "table1", *args), kw


def test_steps_zero_is_refused_not_a_run_without_end():
    # steps=0 is the scenario's "no limit": refused as --steps 0 is.  On a
    # walker that falls a run without end returns (not hangs) if it is not.
    with pytest.raises(ValueError, match="--steps 0: expected a whole number from 1"):
        wb.run(wb.scenario("table1", gamma=0.3), steps=0)


# ---- the commands' options ------------------------------------------------------------

def test_an_unknown_option_says_did_you_mean():
    with pytest.raises(ValueError, match=r"unknown option --stepz \(did you mean --steps\?\)"):
        wb.sweep("table1", "model.gamma=0.01:0.02:0.01", stepz=3)
    with pytest.raises(ValueError, match=r"unknown option --discrad \(did you mean --discard\?\)"):
        wb.sweep("table1", "model.gamma=0.01:0.02:0.01", discrad=3)
    with pytest.raises(ValueError, match=r"--time is not an option of sweep"):
        wb.sweep("table1", "model.gamma=0.01:0.02:0.01", time=3)
    with pytest.raises(ValueError, match=r"unknown option --perod \(did you mean --period\?\)"):
        wb.fixedpoint("table1", perod=2)


def test_bad_option_values():
    with pytest.raises(ValueError, match=r"--jobs 0"):
        wb.sweep("table1", "model.gamma=0.01:0.02:0.01", jobs=0)
    with pytest.raises(ValueError, match=r"model\.gama"):
        wb.sweep("table1", "model.gama=0.01:0.02:0.01")
    with pytest.raises(ValueError, match=r"model\.gama"):
        wb.fixedpoint("table1", vary="model.gama=0.01:0.02:0.01")
    with pytest.raises(ValueError, match=r"--engine is required"):
        wb.calibrate(max_evals=2)


# ---- the tool failing: EngineError ----------------------------------------------------

@pytest.mark.parametrize("command", ["sweep", "bench"])
def test_an_output_that_cannot_be_written_is_an_engine_error(command):
    # /proc/x cannot be made (no file is created in /proc): the command's
    # exit status 1, "the tool itself failed", with the folder named
    where = "/proc/x"
    if command == "sweep":
        call = lambda: wb.sweep("table1", "model.gamma=0.01:0.02:0.01", steps=3, discard=1, jobs=1, out=where)
        argv = ("sweep", "table1", "--vary", "model.gamma=0.01:0.02:0.01", "--steps", 3, "--discard", 1,
                "--out", where)
    else:
        call = lambda: wb.bench(engines="reference", time=0.1, jobs=1, out=where)
        argv = ("bench", "--engines", "reference", "--time", 0.1, "--jobs", 1, "--out", where)
    with pytest.raises(wb.EngineError) as e:
        call()
    assert where in str(e.value) and "cannot create directory" in str(e.value)
    assert str(e.value) == cli_error(*argv, status=1)
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)


def test_a_file_in_the_way_of_out_is_an_engine_error(tmp_path):
    # out= a regular file: the folder cannot be made there either
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(wb.EngineError, match=str(blocker)):
        wb.sweep("table1", "model.gamma=0.01:0.02:0.01", steps=3, discard=1, jobs=1, out=blocker)
    assert blocker.read_text() == ""


# ---- a fall is a result ---------------------------------------------------------------

def test_a_fall_is_a_result_not_an_exception():
    # at gamma = 0.3 rad the walker gains far more per step than the law's
    # dissipation takes: it falls within seconds (Table I walks at 0.02)
    r = wb.run(wb.scenario("table1", gamma=0.3), time=5)
    assert r.fell is True and isinstance(r.fall_reason, str) and r.fall_reason
    assert 0 < r.fall_time_s <= 5 and not r.diverged
    want = json.loads(cli("run", "table1", "--set", "model.gamma=0.3", "--time", 5, "--json").stdout)
    assert want["fell"] is True and want["fall_reason"] == r.fall_reason
    assert "fell" in repr(r)
    # in a sweep, a point that falls is a row saying so
    rows = wb.sweep("table1", "model.gamma=0.02:0.3:0.28", steps=4, discard=1, jobs=1)
    fell = dict(zip(rows["point"].tolist(), rows["fell"].tolist()))
    assert fell == {0: 0, 1: 1}  # Table I's slope walks, the steep one falls
    assert rows["model.gamma"][rows["point"] == 1][0] == pytest.approx(0.3)


# ---- wrong types ----------------------------------------------------------------------

@pytest.mark.parametrize("bad", [42, 3.5, None, [1], {"model.gamma": 0.1}, b"table1"])
def test_a_description_of_the_wrong_type(bad):
    for call in (lambda: wb.run(bad, time=0.1), lambda: wb.sweep(bad, "model.gamma=0.01:0.02:0.01"),
                 lambda: wb.fixedpoint(bad)):
        with pytest.raises(TypeError, match="expected a walkbench.Description or a scenario's name"):
            call()


def test_the_binding_refuses_wrong_types():
    from walkbench import _walkbench as c
    with pytest.raises(TypeError):
        c.run("table1", "reference", math.nan, 0.1, -1, True, False)  # a str where a Desc goes
    with pytest.raises(TypeError):
        c.command(["walkbench", 3], False)
    with pytest.raises(TypeError):
        c.load("load", "table1", ["model.gamma=0.1", None], [], [])
    with pytest.raises(TypeError):
        c.check_run("--time 1")
