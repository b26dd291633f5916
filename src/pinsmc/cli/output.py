"""Console output of the CLI: tables of metrics and progress bars (tqdm)."""

from __future__ import annotations

import logging
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

log = logging.getLogger("pinsmc.cli")


def say(text: str) -> None:
    """Print a line of results (silenced by ``--quiet``)."""
    log.info(text)


def metrics_table(rows: Mapping[str, Mapping[str, Any]]) -> str:
    """A fixed-width table: one row per run, per-joint values joined by '/'."""
    columns = [("status", "status", ""), ("rms_error", "RMS e [rad]", ".2e"), ("max_error", "max |e| [rad]", ".2e"),
               ("torque_total_variation", "TV(tau) [N m]", ".3g"), ("time_in_saturation", "sat. [s]", ".3g")]
    header = f"{'run':<28}" + "".join(f"{title:>26}" for _, title, _ in columns)
    lines = [header, "-" * len(header)]
    for label, row in rows.items():
        cells = []
        for key, _, fmt in columns:
            value = row.get(key, "")
            text = "/".join(format(v, fmt) for v in value) if isinstance(value, list) else str(value)
            cells.append(f"{text:>26}")
        lines.append(f"{label:<28}" + "".join(cells))
    return "\n".join(lines)


@contextmanager
def progress_bar(description: str, enabled: bool = True) -> Iterator[Any]:
    """A tqdm bar over simulated time (0 to 1); yields the callback for :func:`pinsmc.simulate`."""
    if not enabled:
        yield None
        return
    from tqdm import tqdm

    layout = "{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}"
    with tqdm(total=100, desc=description, unit="%", leave=False, disable=None, mininterval=0.5,
              bar_format=layout) as bar:
        def update(fraction: float) -> None:
            bar.n = round(100 * fraction)
            bar.refresh()

        yield update
