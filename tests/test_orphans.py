"""Processes die with their parent: SIGKILL a running sweep or a live playback, no child remains 15 s later.

Each test starts the parent in a subprocess, waits until its children are at work (a finished sample on
disk; the meshcat server's URLs printed), records every descendant, SIGKILLs the parent and waits up to
15 s for every descendant to be gone (a zombie is gone: only its exit status is left).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

pytestmark = pytest.mark.slow  # each waits for a sweep's or a server's processes, then up to 15 s for them to go
HOSTILE = Path(__file__).parent / "hostile"
SRC = Path(__file__).resolve().parents[1] / "src"
GRACE = 15.0  # [s]
SWEEP = """\
name = "orphans"
scenario = "{base}"
samples = 60
seed = 3
tolerance = 0.5

[fixed]
"simulation.duration" = 2.0

[[parameters]]
target = "robot.true.mass_scale"
distribution = "uniform"
low = 0.9
high = 1.1
"""
PLAYER = """\
import sys
from pinsmc.scenarios import load_scenario
from pinsmc import viz

scenario = load_scenario(sys.argv[1]).replace(simulation={"duration": 120.0, "dt": 1e-2})
result = scenario.run()["computed_torque"]
server = viz.LiveServer()
print(server.pid, flush=True)
viz.play(result, server=server, fps=5)
"""


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(SRC)}


def _gone(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


def _kill_and_check(parent: subprocess.Popen, children: list[psutil.Process]) -> None:
    pids = [c.pid for c in children]
    parent.send_signal(signal.SIGKILL)
    parent.wait(timeout=30)
    deadline = time.monotonic() + GRACE
    while time.monotonic() < deadline and not all(_gone(p) for p in pids):
        time.sleep(0.2)
    alive = [p for p in pids if not _gone(p)]
    for pid in alive:  # our own leftovers, ended by id so that the suite leaves nothing behind
        psutil.Process(pid).kill()
    assert not alive, f"{len(alive)} of {len(pids)} child processes outlived their SIGKILLed parent: {alive}"


def _wait_for(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.2)


@pytest.mark.parametrize("executor", ["local", "dask-local"])
def test_a_sigkilled_sweep_leaves_no_worker_nor_resource_tracker(executor, tmp_path):
    sweep = tmp_path / "orphans.toml"
    sweep.write_text(SWEEP.format(base=HOSTILE / "scenarios" / "base.toml"))
    out = tmp_path / "out"
    parent = subprocess.Popen([sys.executable, "-m", "pinsmc.cli", "-q", "sweep", str(sweep), "--out", str(out),
                               "--executor", executor, "--workers", "2", "--no-figures"], env=_env(),
                              stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        _wait_for(lambda: any((out / "samples").glob("0*.json")) or parent.poll() is not None, 300,
                  "a first finished sample")
        assert parent.poll() is None, parent.stderr.read().decode()
        children = psutil.Process(parent.pid).children(recursive=True)
        workers = [c for c in children if "python" in c.name().lower()]
        assert len(workers) >= 2, [c.cmdline() for c in children]
        _kill_and_check(parent, children)
    finally:
        if parent.poll() is None:
            parent.kill()
            parent.wait()


def test_a_sigkilled_live_playback_leaves_no_meshcat_server(tmp_path):
    pytest.importorskip("meshcat")
    script = tmp_path / "player.py"
    script.write_text(PLAYER)
    parent = subprocess.Popen([sys.executable, str(script), str(HOSTILE / "scenarios" / "base.toml")], env=_env(),
                              stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = parent.stdout.readline()
        assert line.strip().isdigit(), parent.stderr.read()
        server = psutil.Process(int(line))
        assert server.is_running() and server.ppid() == parent.pid
        assert any(c.status == psutil.CONN_LISTEN for c in server.net_connections(kind="tcp"))
        _kill_and_check(parent, psutil.Process(parent.pid).children(recursive=True))
    finally:
        if parent.poll() is None:
            parent.kill()
            parent.wait()
