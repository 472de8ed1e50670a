# The module gives the CLI's numbers to the last bit: simulate --json, check --json, tune's
# summary.json and files, pareto's front.json, on a channel and a vehicle problem. JSON numbers
# round-trip doubles exactly, so == on the parsed trees compares bits. Wall times differ.
import json
import os

import pytest

import dobtc
from conftest import CHANNEL, SENSORS, VEHICLE, cli_json, masked



@pytest.mark.parametrize("problem", [CHANNEL, SENSORS, VEHICLE])
def test_simulate_equals_the_cli(cli, problem):
    assert dobtc.load(problem).simulate() == cli_json(cli, "simulate", problem)


@pytest.mark.parametrize("problem", [CHANNEL, VEHICLE])
def test_simulate_with_a_gains_file_equals_the_cli(cli, tmp_path, problem):
    p = dobtc.load(problem)
    g = json.loads(json.dumps(p.baseline))
    if p.kind == "channel":
        g["K"] *= 1.5
    else:
        g["roll"]["K"] *= 1.5
    path = tmp_path / "gains.json"
    path.write_text(json.dumps(g))
    assert p.simulate(gains=g) == cli_json(cli, "simulate", problem, "--gains", str(path))


@pytest.mark.parametrize("problem", [CHANNEL, VEHICLE])
def test_check_equals_the_cli(cli, problem):
    assert dobtc.load(problem).check() == cli_json(cli, "check", problem)


@pytest.mark.parametrize("problem,budget", [(CHANNEL, 60), (VEHICLE, 24)])
def test_tune_equals_the_cli(cli, tmp_path, problem, budget):
    cli("tune", problem, "--budget", str(budget), "--seed", "3", "--threads", "2", "--quiet",
        "--out", str(tmp_path / "cli"))
    s = dobtc.load(problem).tune(budget=budget, seed=3, threads=2, out=str(tmp_path / "py"))
    with open(tmp_path / "cli" / "summary.json") as f:
        assert masked(s) == masked(json.load(f))
    for name in ("gains.json", "summary.json"):
        a = json.loads((tmp_path / "cli" / name).read_text())
        b = json.loads((tmp_path / "py" / name).read_text())
        assert masked(a) == masked(b), name

    def rows(path):  # history.csv without its elapsed_s column
        lines = path.read_text().splitlines()
        return [l.split(",")[:1] + l.split(",")[2:] for l in lines]

    assert rows(tmp_path / "cli" / "history.csv") == rows(tmp_path / "py" / "history.csv")


@pytest.mark.parametrize("problem,metric", [(CHANNEL, "tv_per_s"), (VEHICLE, "rotor_sat_frac")])
def test_pareto_equals_the_cli(cli, tmp_path, problem, metric):
    cli("pareto", problem, "--metric", metric, "--points", "2", "--budget", "120", "--seed", "4",
        "--quiet", "--out", str(tmp_path / "cli"))
    f = dobtc.load(problem).pareto(metric=metric, points=2, budget=120, seed=4,
                                   out=str(tmp_path / "py"))
    with open(tmp_path / "cli" / "front.json") as fh:
        assert masked(f) == masked(json.load(fh))
    # The same files (front.gp names its own directory; front.json's wall times differ).
    cli_files = sorted(os.listdir(tmp_path / "cli"))
    assert cli_files == sorted(os.listdir(tmp_path / "py"))
    assert "front.csv" in cli_files and "point-01.json" in cli_files
    for name in cli_files:
        if name.endswith((".csv", ".dat")) or name.startswith("point-"):
            assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "py" / name).read_bytes()
