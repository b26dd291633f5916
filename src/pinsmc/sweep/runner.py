"""run_sweep: run the missing samples of a sweep, then consolidate rows, summary and figures.

Resuming is the default: samples already in ``out/samples/`` (from an interrupted run of the same sweep)
are not run again. Rows are built from the sample files in every case, so a resumed sweep, a fresh one,
and any executor or worker count give the same Parquet table.
"""

from __future__ import annotations

import logging
import os
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pinsmc.sweep.description import Sweep
from pinsmc.sweep.executors import Executor, make_executor
from pinsmc.sweep.rows import rows_table
from pinsmc.sweep.store import FIGURES, SweepStore
from pinsmc.sweep.summary import summarize

log = logging.getLogger("pinsmc.sweep")


@dataclass
class SweepOutcome:
    """What a finished sweep wrote.

    Attributes:
        out: the output folder.
        rows: the rows (a :class:`pyarrow.Table`, also ``out/rows.parquet``).
        summary: the summary (also ``out/summary.json``).
        ran: samples simulated by this call (the others were on disk already).
        figures: the PNG files written.
    """

    out: Path
    rows: Any
    summary: dict[str, Any]
    ran: int
    figures: list[Path]


def run_sweep(sweep: Sweep, out: str | os.PathLike[str], *, executor: str | Executor | None = None,
              workers: int | None = None, scheduler: str | None = None, progress: bool = True,
              figures: bool = True, on_sample: Callable[[int, Mapping[str, Any]], None] | None = None) -> SweepOutcome:
    """Run ``sweep`` into ``out`` (resuming what is there) and consolidate its results.

    Args:
        sweep: from :func:`pinsmc.sweep.load_sweep`.
        out: output folder (see :mod:`pinsmc.sweep.store`).
        executor: ``"local"`` (default: worker processes), ``"dask-local"`` (a loopback Dask LocalCluster),
            ``"serial"`` (this process), or an executor object (left open, e.g. a warmed-up pool).
        workers: worker processes (default: every core).
        scheduler: address of an existing Dask scheduler (``tcp://HOST:PORT``): run there.
        progress: show the progress over samples: a tqdm bar when stderr is a terminal, else a log line
            (``pinsmc.sweep``, INFO) at each tenth of the sweep.
        figures: write the PNG figures.
        on_sample: called with ``(index, record)`` after each sample is saved.

    Raises:
        SweepError: ``out`` holds another sweep's results. KeyboardInterrupt propagates after the
            workers are stopped; the samples finished so far are on disk and a new call resumes.
    """
    runner = executor if executor is not None and not isinstance(executor, str) else \
        make_executor(executor, workers, scheduler)  # bad executor arguments fail before anything is written
    store = SweepStore(out)
    joint_names = sweep.base.robot().dof_names  # one per metric column (a planar joint gives three)
    done = store.open(sweep, joint_names)
    missing = [i for i in range(sweep.total) if i not in done]
    ran = 0
    if missing:
        log.info("sweep %s: %d samples x %d controllers; %d on disk, running %d on %s", sweep.name, sweep.total,
                 len(sweep.controllers), sweep.total - len(missing), len(missing), runner.name)
        seen: set[int] = set()
        bar = _progress_bar(sweep.total, sweep.total - len(missing), progress)

        def on_done(index: int, record: Mapping[str, Any]) -> None:
            if index in seen:
                return
            seen.add(index)
            store.write_sample(record)
            if bar is not None:
                bar.update(1)
            if on_sample is not None:
                on_sample(index, record)

        try:
            if runner is executor:
                runner.run(sweep, missing, on_done)
            else:
                with runner:
                    runner.run(sweep, missing, on_done)
        finally:
            if bar is not None:
                bar.close()
        ran = len(seen)
    return consolidate(sweep, store, joint_names, figures=figures, ran=ran)


def consolidate(sweep: Sweep, store: SweepStore, joint_names: list[str], *, figures: bool = True,
                ran: int = 0) -> SweepOutcome:
    """Build ``rows.parquet``, ``summary.json`` and the figures from the sample files."""
    table = rows_table(sweep, store.records(sweep, joint_names), joint_names)
    store.write_rows(table)
    columns = table.to_pydict()
    summary = summarize(columns, sweep, joint_names)
    store.write_summary(summary)
    written: list[Path] = []
    if figures:
        from pinsmc.sweep.plots import write_figures

        written = write_figures(columns, summary, sweep, joint_names, store.out / FIGURES)
    return SweepOutcome(store.out, table, summary, ran, written)


def _progress_bar(total: int, initial: int, enabled: bool) -> Any:
    """A tqdm bar on a terminal; elsewhere (stderr to a file or a pipe) plain lines now and then, never a bar."""
    if not enabled:
        return None
    if not sys.stderr.isatty():
        return ProgressLines(total, initial)
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc="samples", unit="sample", dynamic_ncols=True)


class ProgressLines:
    """Progress as log lines (``samples: 8 of 64 done (12 %), 41 s``).

    A line at each tenth of the sweep, and at least every :data:`LINE_INTERVAL` seconds while samples finish.
    """

    LINE_INTERVAL = 60.0
    """[s]: the longest silence between two lines while samples keep finishing."""

    def __init__(self, total: int, initial: int) -> None:
        self.total, self.done, self.start = total, initial, time.monotonic()
        self.shown, self.last = initial, self.start

    def update(self, count: int = 1) -> None:
        """``count`` more samples are done."""
        self.done += count
        now = time.monotonic()
        step = max(1, -(-self.total // 10))  # a tenth, rounded up
        if self.done // step > self.shown // step or now - self.last >= self.LINE_INTERVAL or self.done == self.total:
            self.shown, self.last = self.done, now
            log.info("samples: %d of %d done (%.0f %%), %.0f s", self.done, self.total, 100 * self.done / self.total,
                     now - self.start)

    def close(self) -> None:
        """Nothing to erase: every line stays."""
