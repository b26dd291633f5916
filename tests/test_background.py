"""The report's background jobs: the same values wherever they run, in order, errors raised where asked."""

from __future__ import annotations

import functools
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from pinsmc.errors import InvalidParameterError, UnknownNameError
from pinsmc.studies.background import Background
from pinsmc.studies.claims import Run
from pinsmc.studies.report import _simulate_detached


def _pid_after(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


def _fail() -> None:
    raise UnknownNameError("controller", "smcc", ["smc", "asmc"])


@pytest.mark.slow
def test_workers_take_jobs_from_the_front_and_this_process_from_the_back():
    jobs = {i: functools.partial(_pid_after, 0.5) for i in range(10)}  # 5 s of work
    done = []
    with Background(jobs, workers=1) as background:
        time.sleep(1.0)  # the foreground work; the first job went to the worker when the pool was made
        values = background.values(on_done=done.append)
    assert list(values) == list(range(10)) and sorted(done) == list(range(10))
    here = [key for key, pid in values.items() if pid == os.getpid()]
    assert here == sorted(background.ran_here) and 0 < len(here) < 10  # the worker cannot do all 10 in 1 s
    assert here == list(range(10 - len(here), 10))  # taken from the back, no job queued behind another
    assert background.values() is values  # asked again: the same values, nothing run twice


def test_without_workers_every_job_runs_here_in_order():
    done = []
    background = Background({"a": os.getpid, "b": os.getpid}, workers=0)
    assert background.values(on_done=done.append) == {"a": os.getpid(), "b": os.getpid()}
    assert done == ["a", "b"] == background.ran_here


@pytest.mark.slow
def test_a_job_error_comes_back_whole_and_stops_the_rest():
    with pytest.raises(UnknownNameError, match="unknown controller 'smcc'; known controllers: asmc, smc"), \
            Background({"x": _fail}, workers=1) as background:
        background.values()
    # 30 one-second jobs: values() runs them here only until the worker's failure is known (a worker spawned on a
    # busy machine, the suite's other workers at work, may take several seconds to start); all 30 without the stop
    jobs = {"x": _fail, **{i: functools.partial(_pid_after, 1.0) for i in range(30)}}
    with pytest.raises(UnknownNameError), Background(jobs, workers=1) as background:
        background.values()
    assert len(background.ran_here) < 30
    with pytest.raises(InvalidParameterError, match="workers: expected a whole number >= 0, received -1"):
        Background({}, workers=-1)


@pytest.mark.slow
def test_a_run_simulated_in_a_worker_is_the_run_simulated_here():
    run = Run("paper001", "asmc", duration=0.3)
    here = run.simulate()
    with Background({run: functools.partial(_simulate_detached, run)}, workers=1) as background:
        there = background.values()[run]
    assert background.ran_here == []  # it ran in the worker
    for name in ("t", "q", "v", "tau_cmd", "tau_applied", "tau_joint"):
        np.testing.assert_array_equal(getattr(there, name), getattr(here, name))
    assert there.signals.keys() == here.signals.keys() and there.status == here.status
    assert there.robot is None and there.load_robot().nv == here.robot.nv  # rebuilt from its metadata


@pytest.mark.slow
def test_workers_that_die_leave_their_jobs_to_this_process(tmp_path):
    """A script without the main guard: its spawned worker re-runs it and dies; the values still come, warned."""
    script = tmp_path / "unguarded.py"
    script.write_text("import os\n"
                      "from pinsmc.studies.background import Background\n"
                      "values = Background({i: os.getpid for i in range(3)}, workers=1).values()\n"
                      "print(sorted(values), set(values.values()) == {os.getpid()})\n")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[0, 1, 2] True"
    assert "finished its bootstrapping phase" in done.stderr  # the worker's own error: it imported the script
    assert "WorkerWarning: the worker processes could not run their jobs (BrokenProcessPool" in done.stderr
