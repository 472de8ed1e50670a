# The module's API on a channel and a vehicle problem: attributes, simulate (metrics and
# trajectories), check, tune (with and without out=), pareto.
import json
import os
import threading
import time

import numpy as np
import pytest

import dobtc
from conftest import CHANNEL, SENSORS, VEHICLE, masked


def test_the_module_says_its_version():
    assert dobtc.__version__.count(".") == 2


def test_load_channel_problem_has_its_kind_baseline_and_scenarios():
    p = dobtc.load(CHANNEL)
    assert p.kind == "channel"
    assert p.path == CHANNEL
    assert set(p.baseline) == {"delta1", "delta2", "K", "L", "Gamma"}
    assert isinstance(p.baseline["Gamma"], list)
    assert len(p.scenarios) >= 1 and "family" in p.scenarios[0]


def test_load_vehicle_problem_has_gains_per_channel():
    p = dobtc.load(VEHICLE)
    assert p.kind == "vehicle"
    assert list(p.baseline) == ["roll", "pitch", "yaw", "altitude"]
    assert len(p.scenarios) >= 1


def test_simulate_with_the_baseline_given_equals_the_default():
    p = dobtc.load(CHANNEL)
    assert p.simulate(gains=p.baseline) == p.simulate()


def test_simulate_with_other_gains_changes_the_metrics():
    p = dobtc.load(CHANNEL)
    g = dict(p.baseline, K=p.baseline["K"] * 2)
    a, b = p.simulate(), p.simulate(gains=g)
    assert b["gains"]["K"] == g["K"]
    assert a["scenarios"][0]["metrics"] != b["scenarios"][0]["metrics"]


def test_simulate_does_not_depend_on_threads():
    p = dobtc.load(VEHICLE)
    assert p.simulate(threads=1) == p.simulate(threads=2)


def test_channel_trajectory_is_numpy_columns_of_one_length():
    p = dobtc.load(CHANNEL)
    r = p.simulate(trajectory=True, stride=10)
    t = r["trajectory"]
    for name in ("t", "r", "xa", "xb", "U", "d", "dhat", "zeta"):
        assert isinstance(t[name], np.ndarray) and t[name].shape == t["t"].shape
    assert t["t"][0] == 0.0 and np.all(np.diff(t["t"]) > 0)
    assert "ya" not in t  # no sensors


def test_sensor_trajectory_has_the_measured_pair():
    t = dobtc.load(SENSORS).simulate(trajectory=True, stride=50)["trajectory"]
    assert t["ya"].shape == t["xa"].shape


def test_vehicle_trajectory_has_channel_and_rotor_columns():
    p = dobtc.load(VEHICLE)
    t = p.simulate(trajectory=True, stride=20)["trajectory"]
    n = t["t"].shape[0]
    for name in ("r", "xa", "xb", "U", "d", "dhat", "zeta", "omega", "omega_cmd"):
        assert t[name].shape == (n, 4)
    assert t["saturated"].shape == (n,)
    assert np.all(t["omega"][1:] > 0)


def test_check_returns_the_criteria():
    c = dobtc.load(CHANNEL).check()
    assert isinstance(c["all_hold"], bool) and len(c["criteria"]) >= 6
    v = dobtc.load(VEHICLE).check()
    assert set(v["channels"]) == {"roll", "pitch", "yaw", "altitude"}


def test_tune_returns_the_summary_and_is_reproducible():
    p = dobtc.load(CHANNEL)
    a = p.tune(budget=40, seed=5, threads=2)
    b = p.tune(budget=40, seed=5, threads=1)
    assert a["budget"] == 40 and a["seed"] == 5 and a["evaluations"] > 0
    assert a["tuned"]["gains"] == b["tuned"]["gains"]
    assert a["tuned"]["cost"] <= a["baseline"]["cost"]


def test_tune_with_out_writes_the_cli_files(tmp_path):
    out = tmp_path / "run"
    s = dobtc.load(CHANNEL).tune(budget=40, seed=5, out=str(out))
    names = sorted(os.listdir(out))
    assert names == ["gains.json", "history.csv", "journal.txt", "summary.json"]
    with open(out / "summary.json") as f:
        assert json.load(f) == s
    with open(out / "gains.json") as f:
        assert json.load(f) == s["tuned"]["gains"]


def test_tune_on_the_tuned_gains_simulates_them():
    p = dobtc.load(VEHICLE)
    s = p.tune(budget=20, seed=2)
    r = p.simulate(gains=s["tuned"]["gains"])
    assert r["gains"] == s["tuned"]["gains"]


@pytest.mark.parametrize("path", [CHANNEL, VEHICLE])
def test_evaluate_scores_points_as_the_search_does(path):
    p = dobtc.load(path)
    s = p.tune(budget=30, seed=3)
    e = p.evaluate([None, s["tuned"]["gains"], s["baseline"]["gains"]])
    assert [x["gains"] for x in e] == [p.baseline, s["tuned"]["gains"], s["baseline"]["gains"]]
    # The search's numbers for the same points, to the bit: the baseline's and the tuned point's.
    assert e[0]["cost"] == s["baseline"]["cost"] and e[0]["feasible"] == s["baseline"]["feasible"]
    assert e[1]["cost"] == s["tuned"]["cost"] and e[1]["feasible"] == s["tuned"]["feasible"]
    assert e[1]["max_violation"] == s["tuned"]["max_violation"]
    assert e[2] == e[0]
    # The search keeps the better point (IsBetter: feasible first, then the cost if feasible, the
    # violation if not): the tuned one.
    a, b = e[1], e[0]
    better = (a["feasible"] and not b["feasible"]) or (a["feasible"] == b["feasible"] and (
        a["cost"] <= b["cost"] if a["feasible"] else a["max_violation"] <= b["max_violation"]))
    assert better and set(e[0]["constraints"]) == set(e[1]["constraints"]) != set()
    # One point alone, on one thread: the same as within the batch.
    assert p.evaluate([s["tuned"]["gains"]], threads=1) == [e[1]]


def test_pareto_returns_the_front():
    f = dobtc.load(CHANNEL).pareto(metric="tv_per_s", points=2, budget=200, seed=1)
    assert f["metric"] == "tv_per_s" and f["points_requested"] == 2
    assert len(f["points"]) <= 2 and "baseline" in f


# ---- progress=: the library's reports as dicts, on the calling thread, a few times a second.



class Recorder:
    def __init__(self):
        self.calls, self.times, self.threads = [], [], set()

    def __call__(self, report):
        self.calls.append(report)
        self.times.append(time.monotonic())
        self.threads.add(threading.get_ident())


def test_tune_progress_reports_increasing_evaluations_a_few_times_a_second():
    p = dobtc.load(CHANNEL)
    r = Recorder()
    s = p.tune(budget=1_000_000, seed=1, time_limit=1.5, progress=r)
    assert len(r.calls) >= 3, r.calls
    evaluations = [c["evaluations"] for c in r.calls]
    assert evaluations == sorted(set(evaluations)), evaluations  # strictly increasing
    assert 0 < evaluations[-1] <= s["evaluations"]
    for c in r.calls:
        assert list(c) == ["evaluations", "budget", "elapsed", "best_cost", "stage"]
        assert c["budget"] == 1_000_000 and isinstance(c["stage"], str) and c["stage"]
        assert c["best_cost"] is None or isinstance(c["best_cost"], float)
    elapsed = [c["elapsed"] for c in r.calls]
    assert elapsed == sorted(elapsed)
    gaps = [b - a for a, b in zip(r.times, r.times[1:])]
    assert min(gaps[:-1], default=1.0) >= 0.2, gaps  # throttled (the last report may be sooner)
    assert len(r.calls) <= 1.5 / 0.25 + 3
    assert r.threads == {threading.get_ident()}  # the calling thread's, with the GIL


def test_tune_progress_changes_nothing():
    p = dobtc.load(VEHICLE)
    r = Recorder()
    a = p.tune(budget=24, seed=3, progress=r)
    b = p.tune(budget=24, seed=3)
    assert masked(a) == masked(b)
    # The last call has the library's last report (it reports now and then, not every
    # evaluation, so that may be before the run's last).
    assert r.calls and 0 < r.calls[-1]["evaluations"] <= a["evaluations"]


def test_pareto_progress_reports_the_ladder():
    p = dobtc.load(CHANNEL)
    r = Recorder()
    a = p.pareto(metric="tv_per_s", points=2, budget=200, seed=1, progress=r)
    assert masked(a) == masked(p.pareto(metric="tv_per_s", points=2, budget=200, seed=1))
    assert r.calls
    evaluations = [c["evaluations"] for c in r.calls]
    assert evaluations == sorted(evaluations) and evaluations[-1] > 0
    for c in r.calls:
        assert list(c) == ["rung", "rungs", "rung_name", "evaluations", "budget", "elapsed",
                           "tune"]
        assert 1 <= c["rung"] <= c["rungs"] and c["budget"] == 200
        assert set(c["tune"]) == {"evaluations", "budget", "elapsed", "best_cost", "stage"}
        assert c["tune"]["evaluations"] <= c["evaluations"]
