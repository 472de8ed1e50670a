# Ctrl-C (SIGINT) during a tune stops the search cleanly: the call returns the best point so
# far with "interrupted": True and "signal": "SIGINT (Ctrl-C)" (as the CLI's summary.json), and
# with out= writes the CLI's files. During simulate, KeyboardInterrupt is raised after the
# rollouts.
import json
import os
import signal
import threading
import time

import pytest

import dobtc
from conftest import CHANNEL, VEHICLE


def interrupt_after(seconds):
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_sigint_stops_a_tune_with_its_best_point(tmp_path):
    p = dobtc.load(VEHICLE)
    timer = interrupt_after(1.0)
    start = time.monotonic()
    s = p.tune(budget=1_000_000, seed=1, out=str(tmp_path / "run"))
    elapsed = time.monotonic() - start
    timer.join()
    assert elapsed < 30
    assert s["interrupted"] is True
    assert s["signal"] == "SIGINT (Ctrl-C)"
    assert s["termination"] == "interrupted by SIGINT (Ctrl-C): best point so far"
    assert s["evaluations"] < 1_000_000
    assert set(s["tuned"]["gains"]) == {"roll", "pitch", "yaw", "altitude"}
    assert json.loads((tmp_path / "run" / "summary.json").read_text()) == s


def test_after_an_interrupted_tune_the_next_one_runs_whole():
    p = dobtc.load(CHANNEL)
    timer = interrupt_after(0.5)
    p.tune(budget=1_000_000, seed=1)
    timer.join()
    s = p.tune(budget=30, seed=1)
    assert s["interrupted"] is False and "signal" not in s


def test_sigint_during_simulate_raises_keyboard_interrupt():
    p = dobtc.load(VEHICLE)
    timer = interrupt_after(0.2)
    try:
        for _ in range(10_000):
            p.simulate()
    except KeyboardInterrupt:
        pass
    else:
        raise AssertionError("no KeyboardInterrupt")
    finally:
        timer.join()


@pytest.mark.parametrize("progress", [None, lambda report: None], ids=["quiet", "progress"])
def test_the_gil_is_released_while_a_tune_runs(progress):
    # Another Python thread keeps running during the call: the longest pause between its steps
    # is far shorter than the call (with the GIL held it would be the whole call).
    p = dobtc.load(CHANNEL)
    worker = threading.Thread(target=p.tune, kwargs={"budget": 1_000_000, "time_limit": 2.0,
                                                     "progress": progress})
    start = time.monotonic()
    worker.start()
    last, longest = time.monotonic(), 0.0
    while worker.is_alive():
        now = time.monotonic()
        longest, last = max(longest, now - last), now
        time.sleep(0.001)
    call = time.monotonic() - start
    assert call > 1.5
    assert longest < call / 2


# ---- An exception in progress= stops the search as Ctrl-C does and is raised after it.

class Stop(Exception):
    pass


def raising_after(n):
    calls = []

    def progress(report):
        calls.append(report)
        if len(calls) == n:
            raise Stop(f"after {n}")

    return progress, calls


def test_a_raising_progress_callback_stops_the_tune_and_propagates(tmp_path):
    p = dobtc.load(VEHICLE)
    progress, calls = raising_after(2)
    start = time.monotonic()
    with pytest.raises(Stop, match="^after 2$"):
        p.tune(budget=1_000_000, seed=1, progress=progress, out=str(tmp_path / "run"))
    assert time.monotonic() - start < 30
    assert len(calls) == 2  # never called again once it raised
    # The stopped run's files are written as for Ctrl-C, naming the exception.
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert s["interrupted"] is True and s["evaluations"] < 1_000_000
    assert s["signal"] == "an exception in the progress callback (Stop)"
    # The next call runs whole.
    t = p.tune(budget=12, seed=1)
    assert t["interrupted"] is False and "signal" not in t


def test_a_raising_progress_callback_stops_the_pareto_ladder_and_propagates():
    p = dobtc.load(CHANNEL)
    progress, calls = raising_after(1)
    start = time.monotonic()
    with pytest.raises(Stop):
        p.pareto(points=8, budget=1_000_000, progress=progress)
    assert time.monotonic() - start < 30
    assert len(calls) == 1


def test_a_raising_progress_callback_on_a_short_run_propagates():
    # A run shorter than a poll period gets its report when it has ended: raised all the same.
    p = dobtc.load(CHANNEL)

    def progress(report):
        raise Stop("short")

    with pytest.raises(Stop):
        p.tune(budget=30, seed=1, progress=progress)


def test_keyboard_interrupt_from_the_progress_callback_is_ctrl_c():
    # Ctrl-C while the callback runs raises KeyboardInterrupt inside it: that is Ctrl-C, the call
    # returns the best point so far.
    p = dobtc.load(CHANNEL)

    def progress(report):
        raise KeyboardInterrupt

    s = p.tune(budget=1_000_000, seed=1, progress=progress)
    assert s["interrupted"] is True and s["signal"] == "SIGINT (Ctrl-C)"
    assert s["evaluations"] < 1_000_000


def test_sigint_stops_a_tune_with_progress():
    p = dobtc.load(CHANNEL)
    calls = []
    timer = interrupt_after(1.0)
    s = p.tune(budget=1_000_000, seed=1, progress=calls.append)
    timer.join()
    assert s["interrupted"] is True and s["signal"] == "SIGINT (Ctrl-C)"
    assert calls and calls[-1]["evaluations"] <= s["evaluations"]
