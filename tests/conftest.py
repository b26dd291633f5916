"""Shared fixtures: the robots every property test runs on, and the one run of the main job (``make run``)."""

from __future__ import annotations

import contextlib
import io
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import pinsmc

sys.path.insert(0, str(Path(__file__).parent))

import profiles  # noqa: E402  (a helper module of this folder)

profiles.load()  # PINSMC_HYPOTHESIS: "ci" (default) or "dev" (make check)

PANDA_FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]
ROBOT_NAMES = ["two_link", "three_link", "ur5", "panda", "double_pendulum_continuous"]
_CACHE: dict[str, pinsmc.RobotModel] = {}


def load(name: str) -> pinsmc.RobotModel:
    """Load (once per test process) one of the test robots; the Panda with its fingers locked."""
    if name not in _CACHE:
        _CACHE[name] = pinsmc.load_robot(name, lock_joints=PANDA_FINGERS if name == "panda" else ())
    return _CACHE[name]


@pytest.fixture(params=ROBOT_NAMES)
def any_robot(request: pytest.FixtureRequest) -> pinsmc.RobotModel:
    return load(request.param)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


MAKEFILE = Path(__file__).resolve().parent.parent / "Makefile"
SHARED_RUN = "make_run"
"""The xdist group of every test that uses the :func:`make_run` fixture: one worker runs the job once for all."""


def make_run_arguments(out: Path) -> list[str]:
    """The arguments ``make run`` gives the ``pinsmc`` command, with ``$(OUT)`` set to ``out``."""
    recipe = MAKEFILE.read_text().split("\nrun:", 1)[1].split("\n\n", 1)[0]
    line = next(part for part in recipe.splitlines() if "/bin/pinsmc " in part)
    return [str(out) if word == "$(OUT)" else word for word in shlex.split(line.split("/bin/pinsmc ", 1)[1])]


@dataclass(frozen=True)
class MakeRun:
    """What the job of ``make run`` did: its folder, exit code, stdout, and what it measured."""

    out: Path
    code: int
    stdout: str
    outcome: object
    """The :class:`pinsmc.studies.report.ReportOutcome` (every run's result and every section's values)."""


@pytest.fixture(scope="session")
def make_run(tmp_path_factory: pytest.TempPathFactory) -> MakeRun:
    """Run exactly the job of ``make run`` once per pytest run (into a temporary folder), through the CLI.

    The tests of the report read its files; tests of the claims, the wiring table and the variable-step run
    reuse the results it measured (the same computations they would repeat). With xdist these tests share one
    worker (:data:`SHARED_RUN`, set in :func:`pytest_collection_modifyitems`), so the job runs once.
    """
    from pinsmc.cli import main
    from pinsmc.studies import report

    out = tmp_path_factory.mktemp("report")
    outcomes: list[object] = []
    write_report = report.write_report

    def kept(*args: object, **kwargs: object) -> object:
        outcomes.append(write_report(*args, **kwargs))  # type: ignore[arg-type]
        return outcomes[-1]

    stdout = io.StringIO()
    with pytest.MonkeyPatch.context() as patch, contextlib.redirect_stdout(stdout):
        patch.setattr(report, "write_report", kept)
        code = main(["-q", *make_run_arguments(out)])
    assert len(outcomes) == 1, "the job of make run is the report"
    return MakeRun(out, code, stdout.getvalue(), outcomes[0])


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Tests that use :func:`make_run` share the xdist group :data:`SHARED_RUN` (``--dist loadgroup``)."""
    for item in items:
        if SHARED_RUN in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group(SHARED_RUN))
