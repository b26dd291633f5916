"""One sample of a sweep, run on a worker: draw, build, simulate every controller, measure.

:func:`run_sample` never raises on a bad sample: an exception while building the sample's scenario makes
every controller's row ``"failed"`` with the message, an exception in one simulation that controller's
row; a blow-up is the simulator's ``"diverged"``. The record is JSON-friendly (plain floats, lists).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from pinsmc import metrics
from pinsmc.simulation import SimulationResult, simulate

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

OnDone = Callable[[int, dict[str, Any]], None]
"""``on_done(index, record)``: what an executor calls with each sample's record (:func:`run_sample`)."""


class Batch(Protocol):
    """Work other than a sweep that an executor runs item by item (the runs of one round of a margin search).

    Picklable and self-contained, like a :class:`~pinsmc.sweep.description.Sweep`: ``hash`` names its tasks on
    a Dask cluster (it must differ between batches of different items), ``path`` is the file named in errors.
    """

    @property
    def hash(self) -> str: ...

    @property
    def path(self) -> Path | None: ...

    def run_item(self, index: int) -> dict[str, Any]:
        """The JSON-friendly record of item ``index`` (never raises on a bad item: the record says it failed)."""
        ...


def run_item(batch: Batch, index: int) -> dict[str, Any]:
    """Item ``index`` of ``batch`` (a module-level function, so that it pickles by reference to workers)."""
    return batch.run_item(index)


def task_of(work: Sweep | Batch) -> Callable[[Any, int], dict[str, Any]]:
    """What an executor calls as ``task(work, index)``: :func:`run_sample` for a sweep, else :func:`run_item`."""
    return run_item if hasattr(work, "run_item") else run_sample

def run_sample(sweep: Sweep, index: int) -> dict[str, Any]:
    """The record of sample ``index``: its parameter values and one row per chosen controller."""
    start = time.perf_counter()
    values = sweep.draw(index)
    record: dict[str, Any] = {"sample": index, "hash": sweep.hash, "parameters": values, "rows": []}
    try:
        scenario = sweep.scenario(values)
        robot = scenario.robot()
        reference = scenario.reference()
        kwargs = scenario.simulate_kwargs(reference, robot)
        window = scenario.metrics_window
    except Exception as exc:  # a bad sampled value: every controller fails with the message
        record["rows"] = [failed_row(label, exc) for label in sweep.controllers]
    else:
        for label in sweep.controllers:
            try:
                result = simulate(scenario.plant(robot), scenario.controller(label, robot), reference, **kwargs)
                record["rows"].append(result_row(label, result, window))
            except Exception as exc:
                record["rows"].append(failed_row(label, exc))
    record["elapsed_s"] = time.perf_counter() - start
    return record


def result_row(label: str, result: SimulationResult, window: tuple[float, float]) -> dict[str, Any]:
    """Status and window metrics of one simulation (metrics ``None`` when no sample lies in the window)."""
    start, end = window
    values = metrics.summary(result, start, end, allow_diverged=True) if metrics.has_samples(result, start, end) \
        else None
    diverged_at = None if result.diverged_at is None else float(result.diverged_at)
    return {"controller": label, "status": result.status, "message": result.message, "diverged_at": diverged_at,
            "metrics": values}


def failed_row(label: str, error: BaseException | str) -> dict[str, Any]:
    """The row of a controller whose sample raised ``error``."""
    message = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return {"controller": label, "status": "failed", "message": message, "diverged_at": None, "metrics": None}
