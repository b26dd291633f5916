"""Console output of the CLI: tables of metrics and progress bars (tqdm)."""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from typing import Any

log = logging.getLogger("pinsmc.cli")


def say(text: str) -> None:
    """Print a line of results (silenced by ``--quiet``)."""
    log.info(text)


def metrics_table(rows: Mapping[str, Mapping[str, Any]]) -> str:
    """A fixed-width table: one row per run, per-joint values joined by '/'."""
    columns = [("status", "status", ""), ("rms_error", "RMS e [rad]", ".2e"), ("max_error", "max |e| [rad]", ".2e"),
               ("torque_total_variation", "TV(tau) [N m]", ".3g"), ("torque_high_frequency_share", "HF share", ".2f"),
               ("time_in_saturation", "sat. [s]", ".3g")]
    header = f"{'run':<28}" + "".join(f"{title:>26}" for _, title, _ in columns)
    lines = [header, "-" * len(header)]
    for label, row in rows.items():
        cells = []
        for key, _, fmt in columns:
            value = row.get(key, "")
            text = "/".join("-" if v is None else format(v, fmt) for v in value) if isinstance(value, list) \
                else str(value)
            cells.append(f"{text:>26}")
        lines.append(f"{label:<28}" + "".join(cells))
    return "\n".join(lines)


def progress_bar(description: str) -> Callable[[float], None]:
    """A tqdm bar over simulated time: the callback for :func:`pinsmc.simulate`; it closes at 1.0."""
    from tqdm import tqdm

    layout = "{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}"
    bar = tqdm(total=100, desc=description, unit="%", leave=False, disable=None, mininterval=0.5,
               bar_format=layout)

    def update(fraction: float) -> None:
        bar.n = round(100 * fraction)
        bar.refresh()
        if fraction >= 1.0:
            bar.close()

    return update


def progress_bars(prefix: str) -> Callable[[str], Callable[[float], None]]:
    """For :meth:`pinsmc.scenarios.Scenario.run`: a new bar named ``prefix/label`` per controller."""
    return lambda label: progress_bar(f"{prefix}/{label}")
