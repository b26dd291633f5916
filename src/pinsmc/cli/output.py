"""Console output of the CLI: results on stdout, progress and notes on stderr (as git and ruff do).

``say`` prints a result (a table, a list, where files were written) on stdout: ``pinsmc list | grep x`` and
``pinsmc run s > table.txt`` see exactly that. ``note`` prints a diagnostic on stderr, silenced by
``--quiet`` like the progress bars. Tables are drawn by rich: aligned at any column count, with a ruled
header on a terminal and plain, space-separated columns (no colour, no box, never wrapped) in a pipe or a
file.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from pinsmc.cli import interrupts

_QUIET = {"on": False}


def set_quiet(quiet: bool) -> None:
    """``--quiet``: drop the notes and progress bars (results still go to stdout)."""
    _QUIET["on"] = bool(quiet)


def say(text: str = "") -> None:
    """Print a line of results on stdout."""
    print(text, file=sys.stdout, flush=True)


def note(text: str) -> None:
    """Print a diagnostic (progress, a hint) on stderr, unless ``--quiet``."""
    if not _QUIET["on"]:
        print(text, file=sys.stderr, flush=True)


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]], right: Sequence[bool] | None = None,
          title: str | None = None) -> None:
    """Print ``rows`` under ``headers`` on stdout, aligned; ``right[i]`` right-aligns column ``i`` (numbers)."""
    from rich import box
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    terminal = sys.stdout.isatty()
    buffer = io.StringIO()
    console = Console(file=sys.stdout if terminal else buffer, force_terminal=terminal, no_color=not terminal,
                      highlight=False, width=None if terminal else 100_000)
    grid = Table(box=box.SIMPLE_HEAD if terminal else None, title=title, title_justify="left",
                 header_style="bold" if terminal else "", show_edge=False, pad_edge=False,
                 padding=(0, 1) if terminal else (0, 2, 0, 0))
    for i, header in enumerate(headers):
        grid.add_column(Text(header), justify="right" if right and right[i] else "left", no_wrap=not terminal)
    for row in rows:
        grid.add_row(*(Text(str(cell)) for cell in row))  # Text: "[rad]" is not markup
    console.print(grid)
    if not terminal:
        for line in buffer.getvalue().splitlines():
            say(line.rstrip())


METRIC_COLUMNS = (("rms_error", "RMS e [rad]", ".3e"), ("max_error", "max |e| [rad]", ".3e"),
                  ("torque_total_variation", "TV(tau) [N m]", ".4g"),
                  ("torque_high_frequency_share", "HF share", ".2f"),
                  ("torque_high_frequency_rms", "HF RMS [N m]", ".3g"),
                  ("time_in_saturation", "saturated [s]", ".3g"))


def status_text(row: Mapping[str, Any]) -> str:
    """``completed``, or ``diverged at 1.23 s``."""
    at = row.get("diverged_at")
    return f"diverged at {at:.4g} s" if row.get("status") == "diverged" and at is not None else str(row["status"])


def metrics_table(rows: Mapping[str, Mapping[str, Any]], joint_names: Mapping[str, Sequence[str]] | None = None
                  ) -> None:
    """Print one line per run and joint: status (with the divergence time) and the window metrics.

    ``rows[label]`` holds ``status``, ``diverged_at`` and ``metrics`` (per-joint lists, see
    :func:`pinsmc.artifacts.run_metrics`); ``joint_names[label]`` names the joints (default 1, 2, ...).
    A run that diverged before the metrics window has no metrics: one line with its status.
    """
    headers = ["run", "joint", *(title for _, title, _ in METRIC_COLUMNS), "status"]
    lines = []
    for label, row in rows.items():
        values = row.get("metrics") or {}
        count = max((len(v) for v in values.values() if isinstance(v, list)), default=0)
        names = list((joint_names or {}).get(label) or [])
        names += [str(i + 1) for i in range(len(names), count)]
        if not count:
            lines.append([label, "-", *("-" for _ in METRIC_COLUMNS), status_text(row)])
        for j in range(count):
            cells = []
            for key, _, fmt in METRIC_COLUMNS:
                value = values.get(key)
                cells.append("-" if not isinstance(value, list) or value[j] is None else format(value[j], fmt))
            lines.append([label, names[j], *cells, status_text(row)])
    table(headers, lines, right=[False, False, *(True for _ in METRIC_COLUMNS), False])


def progress_bar(description: str) -> Callable[[float], None]:
    """A tqdm bar (stderr) over simulated time: the callback for :func:`pinsmc.simulate`; it closes at 1.0."""
    from tqdm import tqdm

    layout = "{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}"
    bar = tqdm(total=100, desc=description, unit="%", leave=False, disable=None, mininterval=0.5,
               bar_format=layout, file=sys.stderr)

    def update(fraction: float) -> None:
        interrupts.raise_if_interrupted()  # a safe point: a Ctrl-C swallowed by a library is raised again here
        bar.n = round(100 * fraction)
        bar.refresh()
        if fraction >= 1.0:
            bar.close()

    return update


def progress_bars(prefix: str) -> Callable[[str], Callable[[float], None]]:
    """For :meth:`pinsmc.scenarios.Scenario.run`: a new bar named ``prefix/label`` per controller."""
    return lambda label: progress_bar(f"{prefix}/{label}")
