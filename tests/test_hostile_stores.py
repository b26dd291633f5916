"""Damaged sweep folders (tests/hostile/stores/manifest.toml): a manifest that is not one is refused, a sample file
that is not a complete record runs again, and another live writer's temporary file is never removed."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

from pinsmc.sweep import SweepError, load_sweep, run_sweep
from pinsmc.sweep.rows import record_problem

HERE = Path(__file__).parent / "hostile" / "stores"
CASES = tomllib.loads((HERE / "manifest.toml").read_text())["case"]


def test_every_case_has_its_folder():
    assert len(CASES) >= 10
    assert sorted(c["name"] for c in CASES) == sorted(p.name for p in HERE.iterdir() if p.is_dir())


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """The sweep, run to the end once: (its folder, its rows)."""
    out = tmp_path_factory.mktemp("finished")
    outcome = run_sweep(load_sweep(HERE / "sweep.toml"), out, executor="serial", progress=False, figures=False)
    return out, outcome.rows


@pytest.fixture(scope="module")
def dead_pid() -> int:
    process = subprocess.Popen(["true"])
    process.wait()  # reaped: the pid names no process now
    return process.pid


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_a_damaged_sweep_folder(case, finished, dead_pid, tmp_path):
    sweep = load_sweep(HERE / "sweep.toml")
    fill = {"{hash}": sweep.hash, "{live_pid}": str(os.getpid()), "{dead_pid}": str(dead_pid)}

    def render(text: str) -> str:
        for key, value in fill.items():
            text = text.replace(key, value)
        return text

    out = tmp_path / "out"
    shutil.copytree(finished[0], out)
    for source in sorted((HERE / case["name"]).rglob("*")):
        if source.is_file():
            target = out / render(str(source.relative_to(HERE / case["name"])))
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(render(source.read_text()).encode())
    before = _files(out)
    if case["outcome"] == "refused":
        with pytest.raises(SweepError) as caught:
            run_sweep(sweep, out, executor="serial", progress=False, figures=False)
        assert case["fragment"] in str(caught.value) and "\n" not in str(caught.value)
        assert _files(out) == before  # nothing overwritten
        return
    outcome = run_sweep(sweep, out, executor="serial", progress=False, figures=False)
    assert outcome.ran == case.get("ran", 0)
    assert outcome.rows.equals(finished[1])
    for index in range(sweep.total):  # every stored sample is a complete record again
        record = json.loads((out / "samples" / f"{index:06d}.json").read_bytes())
        assert record_problem(sweep, record, index, 2) is None
    for name in case.get("kept", []):
        assert (out / render(name)).read_bytes() == before[render(name)]
    for name in case.get("removed", []):
        assert not (out / render(name)).exists()


def test_the_rows_of_an_unfinished_sweep_are_named_missing(tmp_path):
    from pinsmc.sweep import read_rows

    with pytest.raises(SweepError, match=r"rows.parquet does not exist: the sweep in .* has not finished"):
        read_rows(tmp_path)
