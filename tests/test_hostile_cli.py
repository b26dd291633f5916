"""Misuses of the command line (tests/hostile/cli/manifest.toml), Ctrl-C, and an unreachable scheduler."""

from __future__ import annotations

import fcntl
import os
import pty
import select
import signal
import struct
import subprocess
import sys
import termios
import time
import tomllib
from pathlib import Path

import pytest

from pinsmc.cli import main

HOSTILE = Path(__file__).parent / "hostile"
CASES = tomllib.loads((HOSTILE / "cli" / "manifest.toml").read_text())["case"]
SRC = Path(__file__).resolve().parents[1] / "src"


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 20 and len({c["name"] for c in CASES}) == len(CASES)


DEEP_KEY = ".".join(["a"] * 5000)


def _state(path: Path) -> tuple[bool, int]:
    return path.exists(), path.stat().st_mtime_ns if path.exists() else 0


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_a_misuse_exits_with_one_line_and_writes_nothing(case, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a default output folder (out/...) would land here
    before = sorted(p.name for p in (HOSTILE / "cli").iterdir())
    absent = {Path(p): _state(Path(p)) for p in case.get("absent", [])}  # outside the test's folder too
    args = [a.format(tmp=tmp_path, hostile=HOSTILE, deep_key=DEEP_KEY) for a in case["args"]]
    assert main(args) == case["exit"]
    assert {path: _state(path) for path in absent} == absent, "written outside the output folder"
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert lines and case["fragment"] in lines[-1], captured.err
    assert "Traceback" not in captured.err + captured.out
    if not lines[0].startswith("usage:"):  # our own messages: one line, naming the command
        assert len(lines) == 1 and lines[0].startswith("pinsmc")
    assert list(tmp_path.iterdir()) == []  # nothing written
    assert sorted(p.name for p in (HOSTILE / "cli").iterdir()) == before


def test_keyboard_interrupt_anywhere_exits_130_without_traceback(monkeypatch, capsys):
    from pinsmc.cli import inspecting

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(inspecting, "list_command", interrupted)
    assert main(["list"]) == 130
    assert capsys.readouterr().err.strip() == "pinsmc list: interrupted"


def test_a_swallowed_ctrl_c_is_raised_again_at_the_next_safe_point(monkeypatch, capsys):
    """Library code that clears errors can eat a KeyboardInterrupt; the recorded SIGINT still ends with 130."""
    from pinsmc.cli import inspecting

    def swallowing(args):
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            pass  # what a careless library does
        return 0

    monkeypatch.setattr(inspecting, "list_command", swallowing)
    before = signal.getsignal(signal.SIGINT)  # Python's default, or SIG_IGN in a job started in the background
    assert main(["list"]) == 130
    assert capsys.readouterr().err.strip() == "pinsmc list: interrupted"
    assert signal.getsignal(signal.SIGINT) is before  # restored after the command


def _read_until(fd: int, marker: bytes, timeout: float) -> bytes:
    """Read a pseudo-terminal until ``marker`` appears, it closes, or ``timeout`` [s] passes."""
    seen = b""
    deadline = time.monotonic() + timeout
    while marker not in seen and time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 1.0)
        if ready:
            try:
                chunk = os.read(fd, 4096)
            except OSError:  # EIO: the other side closed
                break
            if not chunk:
                break
            seen += chunk
    return seen


@pytest.mark.slow
def test_ctrl_c_during_a_run_exits_130_without_traceback(tmp_path):
    """SIGINT once the progress bar shows the simulation running (stderr is a terminal, so tqdm draws)."""
    scenario = tmp_path / "long.toml"
    base = (HOSTILE / "scenarios" / "base.toml").read_text()
    scenario.write_text(base.replace("duration = 0.5\ndt = 1e-3", "duration = 5000.0\ndt = 1e-2\nlog_every = 10"))
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 120, 0, 0))  # a width, or tqdm draws nothing
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    process = subprocess.Popen([sys.executable, "-m", "pinsmc.cli", "run", str(scenario), "--out",
                                str(tmp_path / "out"), "--no-figures"], stdin=subprocess.DEVNULL,
                               stdout=subprocess.DEVNULL, stderr=slave, env=env)
    os.close(slave)
    try:
        started = _read_until(master, b"%|", timeout=180)
        assert b"%|" in started, started
        process.send_signal(signal.SIGINT)
        rest = _read_until(master, b"\x00never", timeout=60)
        process.wait(timeout=60)
    finally:
        os.close(master)
        if process.poll() is None:
            process.kill()
            process.wait()
    err = (started + rest).decode(errors="replace")
    assert process.returncode == 130, err
    assert "Traceback" not in err and err.rstrip().endswith("\r\x1b[Kpinsmc run: interrupted")
    assert not (tmp_path / "out").exists()


def test_a_scheduler_that_does_not_answer_fails_within_the_connect_timeout(tmp_path):
    """A port that accepts TCP but never speaks Dask: the client gives up after its timeout, saying so."""
    import socket

    from pinsmc.sweep.dask_executor import CONNECT_TIMEOUT, DaskExecutor, check_reachable
    from pinsmc.sweep.schema import SweepError

    assert CONNECT_TIMEOUT <= 10
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(8)
        address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
        check_reachable(address)  # the TCP port answers
        start = time.monotonic()
        with pytest.raises(SweepError, match=r"could not connect to the Dask scheduler at .* within 1 s \(connect "
                           r"timeout\)"):
            with DaskExecutor(address, connect_timeout=1.0):
                pass
        assert time.monotonic() - start < 60  # bounded; the exact time depends on the machine's load


def test_an_unreachable_scheduler_is_refused_before_the_output_folder_exists(tmp_path, capsys):
    import socket

    with socket.socket() as probe:  # a free port nobody listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    assert main(["sweep", "sweep_paper000", "--scheduler", f"tcp://127.0.0.1:{port}", "--out",
                 str(tmp_path / "out")]) == 2
    assert "cannot reach" in capsys.readouterr().err and not (tmp_path / "out").exists()
