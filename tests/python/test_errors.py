# Bad input raises ValueError with the CLI's one-line message (the CLI prints it after
# "dobtc: "), naming the file, line and key.
import json

import pytest

import dobtc
from conftest import CHANNEL, VEHICLE


def cli_message(cli, *args):
    r = cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("dobtc: ")
    return line[len("dobtc: "):]


def test_missing_file_is_the_cli_message(cli, tmp_path):
    path = str(tmp_path / "nope.toml")
    with pytest.raises(ValueError) as e:
        dobtc.load(path)
    assert str(e.value) == cli_message(cli, "simulate", path)
    assert path in str(e.value)


def test_bad_key_names_file_line_and_key(cli, tmp_path):
    text = open(CHANNEL).read().replace("K = 25.0", "K = 25.0\nKK = 1.0", 1)
    assert "KK" in text
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError) as e:
        dobtc.load(str(path))
    message = str(e.value)
    assert message == cli_message(cli, "check", str(path))
    assert message.startswith(f"{path}:") and "KK" in message and "\n" not in message


def test_bad_gains_are_a_value_error():
    p = dobtc.load(CHANNEL)
    with pytest.raises(ValueError, match="gains: .*Gamma"):
        p.simulate(gains={"delta1": 1.0, "delta2": 0.1, "K": 2.0, "L": 3.0})
    with pytest.raises(ValueError, match="rol"):
        dobtc.load(VEHICLE).simulate(gains={"rol": {}})


def test_bad_options_name_their_option():
    p = dobtc.load(CHANNEL)
    with pytest.raises(ValueError, match="^budget: "):
        p.tune(budget=0)
    with pytest.raises(ValueError, match="^algorithm: unknown algorithm 'nope'"):
        p.tune(algorithm="nope")
    with pytest.raises(ValueError, match="^points: "):
        p.pareto(points=0)
    with pytest.raises(ValueError, match="^scenario: must be in 0..0"):
        p.simulate(trajectory=True, scenario=5)
    with pytest.raises(ValueError, match="^metric: "):
        p.pareto(metric="rotor_sat_frac")
    with pytest.raises(ValueError, match="^gains_from: is for vehicle problems"):
        p.tune(gains_from=["x"])


# ---- Every argument converts and checks itself: a wrong type or value is one ValueError line
# naming the keyword and what was given, never pybind11's TypeError listing the signature.

import math
import pathlib
import re

import numpy as np

BIG = 10**30
# (function, keyword) -> wrongly typed or valued arguments, each checked by the module itself.
BAD = {
    ("load", "path"): [3, None, b"problems/paper/roll-ramp-sat.toml", ["x"]],
    ("Problem", "path"): [3.0, None],
    ("simulate", "gains"): [5, "K", [1.0], {1: 2.0}, {"K": object()}, {"K": b"x"}],
    ("simulate", "trajectory"): [1, "yes", None, 1.0],
    ("simulate", "scenario"): ["0", 0.0, None, -1, True, BIG],
    ("simulate", "plant"): ["0", 1.5, None, -1],
    ("simulate", "noise"): ["0", 0.0, None, -1, np.float64(0)],
    ("simulate", "stride"): ["1", 1.0, None, 0, BIG],
    ("simulate", "threads"): [None, 2.0, "2", True, 0, 257, BIG],
    ("check", "gains"): [5, [1.0], "x"],
    ("check", "threads"): [None, 2.0, np.float64(2), False],
    ("evaluate", "gains"): [None, 5, {}, "x", [], [5], [[1.0]], [None, "K"], [{"K": object()}]],
    ("evaluate", "threads"): [None, 2.0, 0, 257],
    ("tune", "budget"): [1e308, 3000.0, "x", None, True, 0, 10**9 + 1, BIG, np.float64(30)],
    ("tune", "seed"): [-1, 2**64, 1.0, "1", None, True],
    ("tune", "threads"): [None, 2.0, "2", True, 0, 300],
    ("tune", "algorithm"): [3, None, b"pipeline", ["pipeline"]],
    ("tune", "time_limit"): [-1, -0.5, math.nan, math.inf, "1", None, True, 10**400],
    ("tune", "holdout"): [1.5, -2, 10001, "1", True],
    ("tune", "out"): [3, b"dir", ["dir"], ""],
    ("tune", "gains_from"): ["x.json", 3, [3], [""], [None]],
    ("tune", "progress"): [3, "print", [print]],
    ("pareto", "metric"): [3, None, b"tv_per_s"],
    ("pareto", "points"): [2.0, "2", None, True, 0, 65],
    ("pareto", "budget"): [1e308, 120.0, "x", None, 0, BIG],
    ("pareto", "seed"): [-1, 2**64, 1.5],
    ("pareto", "threads"): [None, 2.0, 0],
    ("pareto", "holdout"): [1.5, -2],
    ("pareto", "out"): [3, b"dir", ""],
    ("pareto", "progress"): [3, "print"],
}
CASES = [(f, k, v) for (f, k), values in BAD.items() for v in values]


def call(function, **kwargs):
    if function == "load":
        return dobtc.load(**kwargs)
    if function == "Problem":
        return dobtc.Problem(**kwargs)
    return getattr(dobtc.load(CHANNEL), function)(**kwargs)


def keywords(function):
    """The keywords of `function` as its signature (pybind11's first docstring line) names them."""
    f = dobtc.load if function == "load" else (
        dobtc.Problem.__init__ if function == "Problem" else getattr(dobtc.Problem, function))
    signature = f.__doc__.splitlines()[0]
    return [k for k in re.findall(r"(\w+):", signature) if k != "self"]


def test_every_keyword_of_every_function_has_bad_cases():
    functions = ["load", "Problem", "simulate", "check", "evaluate", "tune", "pareto"]
    public = {n for n in dir(dobtc.Problem) if not n.startswith("_")}
    methods = {n for n in public if callable(getattr(dobtc.Problem, n))}
    assert methods == {"simulate", "check", "evaluate", "tune", "pareto"}  # a new method needs cases here
    assert {n for n in dir(dobtc) if callable(getattr(dobtc, n)) and not n.startswith("_")} == {
        "load", "Problem"}
    for f in functions:
        assert keywords(f), f
        for k in keywords(f):
            assert (f, k) in BAD, f"{f}({k}=...) has no bad cases"


@pytest.mark.parametrize("function,key,value", CASES,
                         ids=[f"{f}-{k}-{v!r:.20}" for f, k, v in CASES])
def test_a_bad_argument_is_one_line_naming_its_key(function, key, value):
    with pytest.raises(ValueError) as e:
        call(function, **{key: value})
    message = str(e.value)
    assert "\n" not in message
    assert re.match(rf"{key}(\[\d+\])?(\.\w+)?: ", message), message
    assert ", got " in message and message.endswith(")"), message  # what was given, its type


@pytest.mark.parametrize("function,kwargs,message", [
    ("tune", {"budget": 1e308},
     "budget: must be an integer in 1..1000000000, got 1e+308 (float)"),
    ("tune", {"budget": 3000.0},
     "budget: must be an integer in 1..1000000000, got 3000.0 (float)"),
    ("tune", {"budget": "x"}, "budget: must be an integer in 1..1000000000, got 'x' (str)"),
    ("tune", {"budget": True}, "budget: must be an integer in 1..1000000000, got True (bool)"),
    ("tune", {"budget": np.float64(30)},
     "budget: must be an integer in 1..1000000000, got 30.0 (numpy.float64)"),
    ("tune", {"budget": 10**30}, "budget: must be an integer in 1..1000000000, got "
                                 "1000000000000000000000000000000 (int)"),
    ("tune", {"seed": -1}, "seed: must be an integer in 0..2^64-1, got -1 (int)"),
    ("tune", {"threads": None}, "threads: must be an integer in 1..256, got None (NoneType)"),
    ("tune", {"time_limit": math.nan},
     "time_limit: must be a finite number of seconds >= 0, got nan (float)"),
    ("tune", {"holdout": -2}, "holdout: must be None or an integer in 0..10000, got -2 (int)"),
    ("tune", {"out": ""}, "out: must not be empty, got '' (str)"),
    ("tune", {"out": b"d"}, "out: must be None or a directory (str or os.PathLike), got b'd' "
                            "(bytes)"),
    ("tune", {"gains_from": "g.json"}, "gains_from: must be a list of paths (str or "
                                       "os.PathLike, not empty), got 'g.json' (str)"),
    ("tune", {"progress": 3}, "progress: must be None or a callable (given a dict of the "
                              "progress), got 3 (int)"),
    ("simulate", {"gains": 5}, "gains: must be None or a dict of gains (the --gains JSON form), "
                               "got 5 (int)"),
    ("simulate", {"gains": {"K": None, 7: 1}}, "gains: keys must be strings, got 7 (int)"),
    ("simulate", {"trajectory": 1}, "trajectory: must be True or False, got 1 (int)"),
    ("simulate", {"stride": 0}, "stride: must be an integer >= 1, got 0 (int)"),
    ("evaluate", {"gains": None}, "gains: must be a list of gain sets (each None or a dict), "
                                  "1..10000 of them, got None (NoneType)"),
    ("evaluate", {"gains": [None, 5]}, "gains[1]: must be None or a dict of gains (the --gains "
                                       "JSON form), got 5 (int)"),
    ("pareto", {"points": 2.0}, "points: must be an integer in 1..64, got 2.0 (float)"),
    ("pareto", {"metric": 3}, "metric: must be a string (a metric's name), got 3 (int)"),
    ("load", {"path": 3}, "path: must be a problem file's path (str or os.PathLike), got 3 (int)"),
])
def test_a_bad_argument_says_what_it_must_be_and_what_it_got(function, kwargs, message):
    with pytest.raises(ValueError) as e:
        call(function, **kwargs)
    assert str(e.value) == message


def test_a_nested_bad_gain_names_its_path():
    with pytest.raises(ValueError) as e:
        dobtc.load(VEHICLE).simulate(gains={"roll": {"K": object()}})
    assert str(e.value).startswith("gains.roll.K: must be a number, list or dict (the --gains "
                                   "JSON form), got <object object at ")


def test_a_long_or_unprintable_argument_is_cut_to_one_short_line():
    class Hostile:
        def __repr__(self):
            return "line one\nline two " + "x" * 500

    class Raising:
        def __repr__(self):
            raise RuntimeError("no repr")

    p = dobtc.load(CHANNEL)
    for value in (Hostile(), Raising(), "é" * 200, 10**5000):
        with pytest.raises(ValueError) as e:
            p.tune(seed=value)
        message = str(e.value)
        assert message.startswith("seed: must be an integer in 0..2^64-1, got ")
        assert "\n" not in message and len(message) < 160, message


def test_the_budget_range_is_the_clis(cli):
    # The module's words for a bad budget are the CLI's for --budget (its own check in front of
    # the api layer's, which would say the same without what was given).
    cli_line = cli_message(cli, "tune", CHANNEL, "--budget", "0")
    assert "must be an integer in 1..1000000000" in cli_line
    with pytest.raises(ValueError) as e:
        dobtc.load(CHANNEL).tune(budget=0)
    assert str(e.value) == "budget: must be an integer in 1..1000000000, got 0 (int)"


def test_numpy_integers_and_paths_are_accepted():
    p = dobtc.load(pathlib.Path(CHANNEL))
    assert p.path == CHANNEL
    a = p.tune(budget=np.int64(30), seed=np.uint64(5), threads=np.int32(1), holdout=np.int16(0),
               time_limit=np.float32(0))
    b = p.tune(budget=30, seed=5, threads=1, holdout=0, time_limit=0)
    assert a["tuned"] == b["tuned"] and a["evaluations"] == b["evaluations"]
    assert a["budget"] == 30 and a["seed"] == 5
    r = p.simulate(trajectory=np.bool_(True), stride=np.int64(50), threads=np.int8(1))
    q = p.simulate(trajectory=True, stride=50, threads=1)
    assert list(r["trajectory"]) == list(q["trajectory"])
    for name, column in q["trajectory"].items():
        assert np.array_equal(r["trajectory"][name], column), name
    assert r.keys() == q.keys()
    assert all(r[k] == q[k] for k in q if k != "trajectory")
    assert p.check(threads=np.int64(1)) == p.check()


def test_the_largest_seed_and_gains_from_none_are_accepted():
    p = dobtc.load(CHANNEL)
    s = p.tune(budget=12, seed=2**64 - 1, gains_from=None)
    assert s["seed"] == 2**64 - 1
    assert p.tune(budget=12, seed=3, gains_from=())["tuned"] == p.tune(budget=12, seed=3)["tuned"]


def test_out_may_be_a_path_object(tmp_path):
    s = dobtc.load(CHANNEL).tune(budget=20, seed=1, out=tmp_path / "run")
    assert json.loads((tmp_path / "run" / "summary.json").read_text()) == s


def test_an_unused_argument_is_checked_too():
    # scenario is read only with trajectory=True, yet a wrong type is an error without it too.
    with pytest.raises(ValueError, match=r"^scenario: must be an integer >= 0, got '1' \(str\)$"):
        dobtc.load(CHANNEL).simulate(scenario="1")
