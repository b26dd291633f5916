"""Atomic writes: no process-wide umask change, normal permissions, stale temporaries of killed writers removed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from pinsmc import io

SRC = Path(__file__).resolve().parents[1] / "src"


def test_a_write_never_touches_the_process_umask(tmp_path, monkeypatch):
    def forbidden(mask):
        raise AssertionError("os.umask called during a write")

    monkeypatch.setattr(os, "umask", forbidden)
    path = io.atomic_write(tmp_path / "a.bin", lambda stream: stream.write(b"data"))
    assert path.read_bytes() == b"data"
    assert path.stat().st_mode & 0o777 == 0o666 & ~io.UMASK


@pytest.mark.slow
def test_the_umask_read_at_import_is_the_process_one():
    code = "import os; os.umask(0o027); import pinsmc.io as io; print(oct(io.UMASK), oct(os.umask(0)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": str(SRC)}).stdout.split()
    assert out == ["0o27", "0o27"]


def test_a_failed_write_leaves_neither_target_nor_temporary(tmp_path):
    def broken(stream):
        stream.write(b"half")
        raise RuntimeError("disk on fire")

    with pytest.raises(RuntimeError):
        io.atomic_write(tmp_path / "r.npz", broken)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_a_write_killed_midway_leaves_a_temporary_that_the_next_write_removes(tmp_path):
    target = tmp_path / "result.npz"
    code = ("import sys, time; from pinsmc.io import atomic_open\n"
            f"with atomic_open({str(target)!r}) as f:\n"
            "    f.write(b'partial'); f.flush(); print('writing', flush=True); time.sleep(120)\n")
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                             env={**os.environ, "PYTHONPATH": str(SRC)})
    try:
        assert child.stdout.readline().strip() == "writing"
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    leftovers = list(tmp_path.glob(".result.npz.*.tmp"))
    assert len(leftovers) == 1 and not target.exists()
    mine = tmp_path / f".result.npz.{os.getpid()}.inflight.tmp"  # a live writer's temporary is kept
    mine.write_bytes(b"in progress")
    io.atomic_write(target, lambda stream: stream.write(b"whole"))
    assert target.read_bytes() == b"whole"
    assert sorted(tmp_path.iterdir()) == [mine, target]


def test_a_resumed_sweep_removes_the_temporaries_of_a_killed_run(tmp_path):
    from pinsmc.sweep import SweepStore, load_sweep

    base = Path(__file__).parent / "hostile" / "scenarios" / "base.toml"
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(f'scenario = "{base}"\nsamples = 2\nseed = 1\ntolerance = 0.5\n')
    sweep = load_sweep(sweep_file)
    samples = tmp_path / "out" / "samples"
    samples.mkdir(parents=True)
    leftover = samples / ".000001.json.4194305.k2j1.tmp"
    leftover.write_text('{"sample": 1, "ha')
    store = SweepStore(tmp_path / "out")
    assert store.open(sweep, sweep.base.robot().joint_names) == set()
    assert not leftover.exists() and (tmp_path / "out" / "sweep.json").is_file()


@pytest.mark.parametrize("name", ["../x", "/tmp/abs", "a/b", "a\\b", "..", ".", "", "a\x00b", "tab\there", "x" * 256,
                                  "\u00e9" * 128, 5, None])
def test_a_name_that_would_leave_its_folder_is_refused(name, tmp_path):
    from pinsmc.errors import InvalidParameterError

    with pytest.raises(InvalidParameterError, match="controller label .* cannot name a file or folder of the output"):
        io.confined(tmp_path, name, "controller label")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["antsmc", "ntsmc 1", "smc (miswired)", "a..b", ".hidden", "\u00e9paule", "x" * 255])
def test_a_plain_name_stays_inside_its_folder(name, tmp_path):
    path = io.confined(tmp_path, name, "scenario name")
    assert path.parent == tmp_path and path.name == name
