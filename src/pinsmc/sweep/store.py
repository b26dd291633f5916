"""The output folder of a sweep: nothing finished is lost, an interrupted sweep resumes.

Layout::

    DIR/sweep.json            the sweep's identity (hash), description, base scenario, joint names
    DIR/samples/000017.json   one record per finished sample, written atomically as it completes
    DIR/rows.parquet          every row, consolidated from the sample files (see pinsmc.sweep.rows)
    DIR/summary.json          success rates and quantiles per controller
    DIR/figures/*.png         distributions per controller, metric vs each varied parameter

A folder written by a sweep with another hash is refused (the description or its base scenario changed).
Everything read back is checked first: a ``sweep.json`` that is not a sweep's manifest (empty, not JSON, not an
object with a hash) is refused, naming the file; a sample file that is not a complete record of this sweep
(empty, ``null``, another sweep's, a row or a metric missing) counts as missing, and the sample runs again.
Several sweeps may write one folder at once: each only ever removes the temporary files of writers that
have died (:func:`pinsmc.io.remove_stale_temporaries_in`), never those of a live process.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pinsmc.io import atomic_write, remove_stale_temporaries_in
from pinsmc.sweep.rows import record_problem
from pinsmc.sweep.schema import SweepError

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

MANIFEST = "sweep.json"
SAMPLES = "samples"
ROWS = "rows.parquet"
SUMMARY = "summary.json"
FIGURES = "figures"
MAX_FILE_BYTES = 64 << 20
"""Largest manifest or sample file read [bytes] (they are a few KiB)."""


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
            stored = self._manifest(manifest, sweep)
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
        remove_stale_temporaries_in(self.samples_dir)  # of killed writers only: another sweep may be writing
        return {i for i, _ in self._files() if i < sweep.total and self._checked(sweep, i, len(joint_names))[1] is None}

    def _manifest(self, manifest: Path, sweep: Sweep) -> dict[str, Any]:
        """The stored manifest, or SweepError when the file is not one (a damaged or foreign folder)."""
        try:
            stored = _read_json(manifest)
        except (OSError, ValueError) as exc:
            reason: str | None = str(exc)
        else:
            reason = None if isinstance(stored, dict) and isinstance(stored.get("hash"), str) else \
                f"it holds a JSON {type(stored).__name__ if stored is not None else 'null'}, not a manifest's object"
        if reason is not None:
            raise SweepError(f"{manifest} is not the manifest a sweep writes ({reason}): the folder is damaged or not "
                             "a sweep's. Choose another --out, or delete the folder to start again", file=sweep.path)
        return stored

    # ------------------------------------------------------------------------------------ samples
    def sample_path(self, index: int) -> Path:
        return self.samples_dir / f"{index:06d}.json"

    def write_sample(self, record: Mapping[str, Any]) -> Path:
        """Write one sample's record atomically (a reader sees the whole file or none)."""
        text = json.dumps(record, separators=(",", ":"), default=str).encode()
        return atomic_write(self.sample_path(int(record["sample"])), lambda stream: stream.write(text),
                            clean=False)  # the folder's leftovers were removed by open()

    def read_sample(self, index: int) -> Any:
        """The JSON content of sample ``index``'s file (not checked: see :meth:`records`)."""
        return _read_json(self.sample_path(index))

    def records(self, sweep: Sweep, joint_names: Sequence[str]) -> list[dict[str, Any]]:
        """The records of samples ``0 .. total-1``, each checked (raises naming the missing or damaged ones)."""
        records, problems = [], {}
        for index in range(sweep.total):
            record, problem = self._checked(sweep, index, len(joint_names))
            if problem is None:
                records.append(record)
            else:
                problems[index] = problem
        if problems:
            first = next(iter(problems))
            raise SweepError(f"{self.samples_dir}: {len(problems)} of {sweep.total} samples missing or damaged (first: "
                             f"{list(problems)[:5]}; {self.sample_path(first).name}: {problems[first]}); rerun the "
                             "sweep to complete it", file=sweep.path)
        return records

    def _files(self) -> Iterator[tuple[int, Path]]:
        for path in self.samples_dir.glob("[0-9]*.json"):
            if path.stem.isdigit():
                yield int(path.stem), path

    def _checked(self, sweep: Sweep, index: int, joints: int) -> tuple[Any, str | None]:
        """Sample ``index``'s record, and why it is not a complete record of ``sweep`` (None when it is one)."""
        try:
            record = self.read_sample(index)
        except FileNotFoundError:
            return None, "no file"
        except (OSError, ValueError) as exc:  # unreadable, empty, not JSON: the sample runs again
            return None, str(exc)
        return record, record_problem(sweep, record, index, joints)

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

    path = Path(out) / ROWS
    try:
        with open(path, "rb") as stream:  # pyarrow would re-encode the name as UTF-8: a folder's may not be
            return pq.read_table(stream)
    except FileNotFoundError as exc:
        raise SweepError(f"{path} does not exist: the sweep in {str(out)!r} has not finished (run it to complete "
                         "it)") from exc


def _read_json(path: Path) -> Any:
    """The JSON content of ``path``; ValueError when it is empty, too large or not JSON."""
    size = path.stat().st_size
    if size == 0:
        raise ValueError("it is empty (0 bytes)")
    if size > MAX_FILE_BYTES:
        raise ValueError(f"it is {size} bytes, over the {MAX_FILE_BYTES} bytes such a file can be")
    try:
        return json.loads(path.read_bytes())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"it is not JSON ({exc})") from exc
