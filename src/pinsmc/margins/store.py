"""The output folder of a margin search; nothing finished is lost, an interrupted search resumes.

Layout::

    DIR/setup.json              the last setup run here (its description, hash and base scenario)
    DIR/runs/<key>.json         one record per finished run, named by what it simulates, written atomically
    DIR/margins.json            the margins (the setup's description and one entry per law and axis)
    DIR/margins.parquet         the same, one row per law and axis
    DIR/figures/margins.png     one group per axis, one bar per law, the bracket drawn

A run's file is named by the SHA-256 of its scenario data and controller label, so it holds the answer to that
run whatever search asked for it: a folder may serve several setups (another specification reuses every run).
A run file that is not a complete record (empty, not JSON, another key, a row missing) counts as missing, and the
run runs again.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinsmc.io import atomic_write, remove_stale_temporaries_in
from pinsmc.margins.results import MARGINS_JSON, MARGINS_PARQUET, margins_table
from pinsmc.sweep.columns import METRICS
from pinsmc.sweep.rows import STATUSES

if TYPE_CHECKING:
    from pinsmc.margins.search import Margin
    from pinsmc.margins.setup import MarginSetup

MANIFEST = "setup.json"
RUNS = "runs"
FIGURE = Path("figures") / "margins.png"
MAX_FILE_BYTES = 16 << 20
"""Largest run file read [bytes] (they are about a kilobyte)."""


class MarginStore:
    """Files of margin searches under ``out``."""

    def __init__(self, out: str | os.PathLike[str]) -> None:
        self.out = Path(out)
        self.runs_dir = self.out / RUNS

    def open(self, setup: MarginSetup) -> None:
        """Create the folder and record ``setup`` as the one running here."""
        self.runs_dir.mkdir(parents=True, exist_ok=True)
        payload = {"hash": setup.hash, "setup": setup.describe(),
                   "scenario": {"name": setup.scenario.name, "data": setup.scenario.data,
                                "path": None if setup.scenario.path is None else str(setup.scenario.path)}}
        text = json.dumps(payload, indent=2, default=str).encode()
        atomic_write(self.out / MANIFEST, lambda stream: stream.write(text))
        remove_stale_temporaries_in(self.runs_dir)  # of killed writers only

    def run_path(self, key: str) -> Path:
        return self.runs_dir / f"{key}.json"

    def write_run(self, record: Mapping[str, Any]) -> Path:
        """Write one run's record atomically."""
        text = json.dumps(record, separators=(",", ":"), default=str).encode()
        return atomic_write(self.run_path(str(record["key"])), lambda stream: stream.write(text), clean=False)

    def read_run(self, key: str) -> dict[str, Any] | None:
        """The record of run ``key``; None when it is missing or not a complete record (then it runs again)."""
        path = self.run_path(key)
        try:
            size = path.stat().st_size
            if not 0 < size <= MAX_FILE_BYTES:
                return None
            record = json.loads(path.read_bytes())
        except (OSError, UnicodeDecodeError, ValueError):
            return None
        return record if record_problem(record, key) is None else None

    def run_count(self) -> int:
        """Run files in the folder."""
        return sum(1 for _ in self.runs_dir.glob("*.json")) if self.runs_dir.is_dir() else 0

    def write_results(self, setup: MarginSetup, margins: Sequence[Margin], figures: bool = True) -> list[Path]:
        """``margins.json``, ``margins.parquet`` and (with ``figures``) the figure, each written atomically."""
        payload = {"setup": setup.describe(), "hash": setup.hash, "margins": [m.as_dict() for m in margins]}
        text = json.dumps(payload, indent=2, allow_nan=False).encode()
        written = [atomic_write(self.out / MARGINS_JSON, lambda stream: stream.write(text))]
        import pyarrow.parquet as pq

        table = margins_table(margins)
        written.append(atomic_write(self.out / MARGINS_PARQUET, lambda stream: pq.write_table(table, stream)))
        if figures:
            from pinsmc.plotting import save_figure
            from pinsmc.plotting.margins import plot_margins

            figure = plot_margins([m.as_dict() for m in margins], title=f"margins on {setup.scenario.name}")
            save_figure(figure, self.out / FIGURE)
            written.append(self.out / FIGURE)
        return written


def record_problem(record: Any, key: str) -> str | None:
    """Why ``record`` is not the complete record of run ``key``; None when it is one."""
    if not isinstance(record, dict) or record.get("key") != key:
        return "not a record of this run"
    row = record.get("row")
    if not isinstance(row, dict) or row.get("status") not in STATUSES or not isinstance(row.get("message"), str):
        return "no valid row"
    values = row.get("metrics", ...)
    if values is ...:
        return "no metrics"
    if values is not None and not (isinstance(values, dict) and all(isinstance(values.get(m), list) for m in METRICS)):
        return "incomplete metrics"
    window = record.get("window")
    if row["status"] == "completed" and not (isinstance(window, list) and len(window) == 2):
        return "no window"
    return None
