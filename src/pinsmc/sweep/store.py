"""The output folder of a sweep: nothing finished is lost, an interrupted sweep resumes.

Layout::

    DIR/sweep.json            the sweep's identity (hash), description, base scenario, joint names
    DIR/samples/000017.json   one record per finished sample, written atomically as it completes
    DIR/rows.parquet          every row, consolidated from the sample files (see pinsmc.sweep.rows)
    DIR/summary.json          success rates and quantiles per controller
    DIR/figures/*.png         distributions per controller, metric vs each varied parameter

A folder written by a sweep with another hash is refused (the description or its base scenario changed).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinsmc.io import atomic_write
from pinsmc.sweep.schema import SweepError

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

MANIFEST = "sweep.json"
SAMPLES = "samples"
ROWS = "rows.parquet"
SUMMARY = "summary.json"
FIGURES = "figures"


class SweepStore:
    """Files of one sweep under ``out``."""

    def __init__(self, out: str | os.PathLike[str]) -> None:
        self.out = Path(out)
        self.samples_dir = self.out / SAMPLES

    # ------------------------------------------------------------------------------------ identity
    def open(self, sweep: Sweep, joint_names: Sequence[str]) -> set[int]:
        """Claim the folder for ``sweep`` (refusing another sweep's folder); return the finished samples."""
        manifest = self.out / MANIFEST
        if manifest.is_file():
            stored = json.loads(manifest.read_text())
            if stored.get("hash") != sweep.hash:
                raise SweepError(f"{self.out} holds the results of another sweep description (hash "
                                 f"{str(stored.get('hash'))[:12]}..., this one {sweep.hash[:12]}...; changed: "
                                 f"{_changes(stored, sweep)}). Choose another --out, or delete the folder to start "
                                 "again", file=sweep.path)
        self.samples_dir.mkdir(parents=True, exist_ok=True)
        payload = {"hash": sweep.hash, "name": sweep.name, "samples": sweep.samples, "total": sweep.total,
                   "controllers": list(sweep.controllers), "joint_names": list(joint_names),
                   "sweep_file": str(sweep.path) if sweep.path else None, "sweep": sweep.data,
                   "scenario": {"name": sweep.base.name, "path": str(sweep.base.path) if sweep.base.path else None,
                                "data": sweep.base.data}}
        text = json.dumps(payload, indent=2, default=str).encode()
        atomic_write(manifest, lambda stream: stream.write(text))
        self._remove_leftovers()
        return {i for i, _ in self._files() if self._valid(i, sweep.hash)}

    # ------------------------------------------------------------------------------------ samples
    def sample_path(self, index: int) -> Path:
        return self.samples_dir / f"{index:06d}.json"

    def write_sample(self, record: Mapping[str, Any]) -> Path:
        """Write one sample's record atomically (a reader sees the whole file or none)."""
        text = json.dumps(record, separators=(",", ":"), default=str).encode()
        return atomic_write(self.sample_path(int(record["sample"])), lambda stream: stream.write(text),
                            clean=False)  # the folder's leftovers were removed by open()

    def read_sample(self, index: int) -> dict[str, Any]:
        return json.loads(self.sample_path(index).read_text())

    def records(self, total: int) -> list[dict[str, Any]]:
        """The records of samples ``0 .. total-1`` (raises naming the missing ones)."""
        missing = [i for i in range(total) if not self.sample_path(i).is_file()]
        if missing:
            raise SweepError(f"{self.samples_dir}: {len(missing)} of {total} samples missing (first: "
                             f"{missing[:5]}); rerun the sweep to complete it")
        return [self.read_sample(i) for i in range(total)]

    def _files(self) -> Iterator[tuple[int, Path]]:
        for path in self.samples_dir.glob("[0-9]*.json"):
            if path.stem.isdigit():
                yield int(path.stem), path

    def _valid(self, index: int, digest: str) -> bool:
        try:
            record = self.read_sample(index)
        except (OSError, ValueError):
            return False  # unreadable: run the sample again
        return record.get("hash") == digest and record.get("sample") == index

    def _remove_leftovers(self) -> None:
        """Temporary files of writes interrupted by a kill (atomic_write's ``.name.XXXX.tmp``)."""
        for path in self.samples_dir.glob(".*.tmp"):
            path.unlink(missing_ok=True)

    # ------------------------------------------------------------------------------------ results
    def write_rows(self, table: Any) -> Path:
        """Write the rows as Parquet, atomically."""
        import pyarrow.parquet as pq

        return atomic_write(self.out / ROWS, lambda stream: pq.write_table(table, stream))

    def write_summary(self, summary: Mapping[str, Any]) -> Path:
        text = json.dumps(summary, indent=2, allow_nan=False, default=str).encode()
        return atomic_write(self.out / SUMMARY, lambda stream: stream.write(text))


def _changes(stored: Mapping[str, Any], sweep: Sweep) -> str:
    """What differs from the stored description: top-level keys of the sweep file, the base scenario."""
    before = _plain(stored.get("sweep") or {})
    after = _plain(sweep.data)
    keys = sorted(k for k in set(before) | set(after) if k != "samples" and before.get(k) != after.get(k))
    changes = [f"'{k}'" for k in keys]
    if _plain((stored.get("scenario") or {}).get("data")) != _plain(sweep.base.data):
        changes.append(f"the base scenario {sweep.base.name!r}")
    return ", ".join(changes) or "the description format"


def _plain(value: Any) -> Any:
    return json.loads(json.dumps(value, default=str))


def read_rows(out: str | os.PathLike[str]) -> Any:
    """The rows of a finished sweep (``DIR/rows.parquet``) as a :class:`pyarrow.Table`."""
    from pinsmc.errors import require

    require("pyarrow", "sweep")
    import pyarrow.parquet as pq

    return pq.read_table(Path(out) / ROWS)
