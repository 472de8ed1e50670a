# Shared fixtures of the Python module's tests (ctest runs them from the repository root with
# PYTHONPATH=build/python and DOBTC_CLI=build/dobtc).
import json
import os
import subprocess

import pytest

CHANNEL = "problems/paper/roll-ramp-sat.toml"
VEHICLE = "problems/vehicle/hover-turn.toml"
SENSORS = "problems/flight/roll.toml"  # a channel problem with [sensors] noise draws


@pytest.fixture(scope="session")
def cli():
    """Runs build/dobtc: cli(*args) -> CompletedProcess (text)."""
    exe = os.environ.get("DOBTC_CLI", "build/dobtc")

    def run(*args, check=True):
        r = subprocess.run([exe, *args], capture_output=True, text=True)
        if check and r.returncode not in (0, 1):
            raise AssertionError(f"dobtc {' '.join(args)}: exit {r.returncode}: {r.stderr}")
        return r

    return run


def cli_json(cli, *args):
    """The JSON dobtc writes with --json - (parsed: JSON numbers are Python floats, bit for bit)."""
    return json.loads(cli(*args, "--json", "-").stdout)


TIMES = {"wall_time_s", "elapsed_s"}


def masked(tree):
    """The tree without wall-clock times."""
    if isinstance(tree, dict):
        return {k: masked(v) for k, v in tree.items() if k not in TIMES}
    if isinstance(tree, list):
        return [masked(v) for v in tree]
    return tree
