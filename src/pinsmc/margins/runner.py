"""run_margins: every search of a setup, in rounds, on the sweep's executors; resumable; the results' files.

Each round asks every unfinished search (:func:`pinsmc.margins.search.plan`) for the values it needs, and runs
them together as one :class:`RoundBatch` on a sweep executor (local processes by default, Dask when asked). A run
is named by what it simulates (the SHA-256 of its scenario data and its controller label), and its record is
written atomically as it finishes (:class:`pinsmc.margins.store.MarginStore`): an interrupted search resumes
without running a finished run again, and two axes (or two setups) that need the same run share it. The
searches see only the records, so any executor and any worker count take the same steps and give the same
margins.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import time
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pinsmc.errors import GainWarning
from pinsmc.margins.search import Margin, plan
from pinsmc.margins.setup import MarginSetup
from pinsmc.margins.specification import Judgement
from pinsmc.margins.store import MarginStore
from pinsmc.sweep.executors import Executor, make_executor
from pinsmc.sweep.sample import failed_row, result_row

log = logging.getLogger("pinsmc.margins")


def run_key(data: Mapping[str, Any], label: str) -> str:
    """A run's name: SHA-256 of its scenario data and controller label."""
    text = json.dumps({"data": data, "controller": label}, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Run:
    """One simulation of a search: a controller on a scenario's data (picklable, self-contained)."""

    key: str
    label: str
    data: Mapping[str, Any]
    name: str
    path: Path | None


@dataclass(frozen=True)
class RoundBatch:
    """The runs of one round, for an executor (a :class:`pinsmc.sweep.sample.Batch`)."""

    runs: tuple[Run, ...]
    hash: str
    path: Path | None = None

    def run_item(self, index: int) -> dict[str, Any]:
        """Simulate run ``index``: its record (a row of :func:`pinsmc.sweep.sample.result_row`, and its key)."""
        from pinsmc.scenarios import validate_scenario_data
        from pinsmc.simulation import simulate

        run = self.runs[index]
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GainWarning)  # an axis drives a law past its design on purpose
            try:
                scenario = validate_scenario_data(dict(run.data), run.name, run.path)
                robot = scenario.robot()
                reference = scenario.reference()
                kwargs = scenario.simulate_kwargs(reference, robot)
                result = simulate(scenario.plant(robot), scenario.controller(run.label, robot), reference, **kwargs)
                row = result_row(run.label, result, scenario.metrics_window)
                window: list[float] | None = list(scenario.metrics_window)
            except Exception as exc:  # a value the plant or the law refuses: the run fails, with the message
                row, window = failed_row(run.label, exc), None
        return {"key": run.key, "row": row, "window": window, "elapsed_s": time.perf_counter() - start}


@dataclass
class MarginsOutcome:
    """What a finished search found and wrote.

    Attributes:
        margins: one :class:`Margin` per (law, axis), laws outer, axes inner, in the setup's order.
        out: the output folder.
        ran: runs simulated by this call (the others were on disk).
        runs: distinct runs the setup needed.
        files: the files written (JSON, Parquet, figure).
    """

    margins: list[Margin]
    out: Path
    ran: int
    runs: int
    files: list[Path]

    def to_pandas(self) -> Any:
        """The margins as a :class:`pandas.DataFrame` (a row per law and axis)."""
        from pinsmc.margins.results import to_pandas

        return to_pandas(self.margins)


def run_margins(setup: MarginSetup, out: str | os.PathLike[str], *, executor: str | Executor | None = None,
                workers: int | None = None, scheduler: str | None = None, progress: bool = True,
                figures: bool = True, on_run: Callable[[str, Mapping[str, Any]], None] | None = None) -> MarginsOutcome:
    """Search every law of ``setup`` on every axis, into ``out`` (resuming what is there).

    Args:
        setup: from :func:`pinsmc.margins.make_setup`.
        out: output folder (:mod:`pinsmc.margins.store`).
        executor, workers, scheduler: as :func:`pinsmc.sweep.run_sweep` (``"local"`` processes by default).
        progress: a log line (``pinsmc.margins``, INFO) per round on stderr.
        figures: draw ``figures/margins.png``.
        on_run: called with ``(key, record)`` after each run is saved.

    Raises:
        KeyboardInterrupt: after the workers are stopped; the finished runs are saved and a new call resumes.
    """
    runner = executor if executor is not None and not isinstance(executor, str) else \
        make_executor(executor, workers, scheduler)
    store = MarginStore(out)
    store.open(setup)
    joints, limits = setup.joints
    bounds = setup.specification.high_frequency_bounds(limits)
    cache: dict[str, Judgement] = {}
    ran = 0
    rounds = 0
    started = time.monotonic()

    def judge(key: str) -> Judgement | None:
        if key not in cache:
            record = store.read_run(key)
            if record is None:
                return None
            cache[key] = setup.specification.judge(record["row"], record["window"] or (0.0, 1.0), bounds, joints)
        return cache[key]

    def walk() -> tuple[list[Margin], dict[str, Run]]:
        done: list[Margin] = []
        needed: dict[str, Run] = {}
        for label in setup.laws:
            for axis in setup.axes:
                keys: dict[float, str] = {}

                def lookup(value: float, axis: Any = axis, label: str = label, keys: dict = keys) -> Judgement | None:
                    keys[value] = run_key(setup.run_data(axis, value), label)
                    return judge(keys[value])

                step = plan(label, axis, setup.resolution(axis), lookup, setup.checks)
                if isinstance(step, Margin):
                    done.append(step)
                    continue
                for value in step:
                    key = keys.get(value) or run_key(setup.run_data(axis, value), label)
                    needed.setdefault(key, Run(key, label, setup.run_data(axis, value), setup.name,
                                               setup.scenario.path))
        return done, needed

    entered = runner is executor
    try:
        if not entered:
            runner.__enter__()
        while True:
            done, needed = walk()
            if not needed:
                break
            rounds += 1
            runs = tuple(needed[k] for k in sorted(needed))  # the order of the keys: the same on every executor
            batch = RoundBatch(runs, hashlib.sha256("".join(r.key for r in runs).encode()).hexdigest(),
                               setup.scenario.path)
            if progress:
                log.info("margins round %d: %d runs; %d of %d searches done, %d runs so far, %.0f s", rounds,
                         len(runs), len(done), len(setup.laws) * len(setup.axes), ran, time.monotonic() - started)

            def on_done(index: int, record: dict[str, Any]) -> None:
                nonlocal ran
                store.write_run(record)
                ran += 1
                if on_run is not None:
                    on_run(record["key"], record)

            runner.run(batch, range(len(runs)), on_done)
    except BaseException as exc:
        if not entered:
            runner.__exit__(type(exc), exc, None)
        raise
    if not entered:
        runner.__exit__(None, None, None)
    if progress:
        log.info("margins: %d searches done in %d rounds, %d runs (%d run now), %.0f s", len(done), rounds,
                 len(cache), ran, time.monotonic() - started)
    files = store.write_results(setup, done, figures=figures)
    return MarginsOutcome(done, store.out, ran, len(cache), files)
