"""Console output of the CLI: results on stdout, progress and notes on stderr (as git and ruff do).

``say`` prints a result (a table, a list, where files were written) on stdout: ``pinsmc list | grep x`` and
``pinsmc run s > table.txt`` see exactly that. ``note`` prints a diagnostic on stderr, silenced by
``--quiet`` like the progress bars. Tables are drawn by rich: aligned at any column count, with a ruled
header on a terminal (no cell ever cut: a table wider than the terminal comes in parts of whole columns) and
plain, space-separated columns (no colour, no box, never wrapped) in a pipe or a file.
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
          title: str | None = None, *, keys: int = 1, wrap: Sequence[bool] | None = None,
          console: Any = None) -> None:
    """Print ``rows`` under ``headers`` on stdout, aligned; ``right[i]`` right-aligns column ``i`` (numbers).

    ``title`` is a line of its own above the table. On a terminal no cell is ever cut: a column is as wide as
    its widest cell (``wrap[i]``: a column of prose, which wraps at its blanks instead), a header too wide for
    its column wraps between words (a unit such as ``[N m]`` stays whole), and a table wider than the terminal
    is printed in parts of whole columns, each repeating the first ``keys`` columns (what names the row).
    ``console`` (a :class:`rich.console.Console`)
    draws it instead of stdout's.
    """
    from rich.console import Console
    from rich.text import Text

    cells = [[str(cell) for cell in row] for row in rows]
    if console is None and not sys.stdout.isatty():
        buffer = io.StringIO()
        plain = Console(file=buffer, no_color=True, highlight=False, width=100_000)
        plain.print(_grid(list(headers), cells, right, None, range(len(headers))))
        for line in ([title] if title else []) + buffer.getvalue().splitlines():
            say(line.rstrip())
        return
    console = console or Console(file=sys.stdout, force_terminal=True, highlight=False)
    if title:
        console.print(Text(title), soft_wrap=True)
    for part, (columns, widths) in enumerate(_parts(console.width, list(headers), cells, wrap, keys)):
        if part:
            console.print()
        console.print(_grid(list(headers), cells, right, widths, columns))


_GAP = 3
"""Characters between two columns of a terminal table (padding, rule, padding)."""


def _grid(headers: list[str], cells: list[list[str]], right: Sequence[bool] | None,
          widths: Mapping[int, int] | None, columns: Sequence[int]) -> Any:
    """The rich table of ``columns``: ruled, bold, of the given ``widths`` on a terminal; else plain columns."""
    from rich import box
    from rich.table import Table
    from rich.text import Text

    terminal = widths is not None
    grid = Table(box=box.SIMPLE_HEAD if terminal else None,
                 header_style="bold" if terminal else "", show_edge=False, pad_edge=False,
                 padding=(0, 1) if terminal else (0, 2, 0, 0))
    for i in columns:
        header = "\n".join(_wrapped(headers[i], widths[i])) if widths is not None else headers[i]
        grid.add_column(Text(header), justify="right" if right and right[i] else "left", no_wrap=not terminal,
                        overflow="fold", width=widths[i] if widths is not None else None)
    for row in cells:
        grid.add_row(*(Text(row[i]) for i in columns))  # Text: "[rad]" is not markup
    return grid


def _tokens(text: str) -> list[str]:
    """Words of a header, a bracketed unit (``[N m]``) kept as one, the first with the header's indentation."""
    import re

    return re.findall(r"^\s*(?:\[[^\]]*\]|\S+)|\[[^\]]*\]|\S+", text)


def _wrapped(text: str, width: int) -> list[str]:
    """``text`` in lines of at most ``width`` cells, broken between its tokens only."""
    from rich.cells import cell_len

    lines: list[str] = []
    for token in _tokens(text):
        if lines and cell_len(lines[-1]) + 1 + cell_len(token) <= width:
            lines[-1] += " " + token
        else:
            lines.append(token)
    return lines or [""]


def _parts(space: int, headers: list[str], cells: list[list[str]], wrap: Sequence[bool] | None, keys: int
           ) -> list[tuple[list[int], dict[int, int]]]:
    """Groups of columns (each with the first ``keys``) that fit ``space`` cells, and their widths.

    A column's least width holds its widest cell (a prose column: its longest word) and its header's longest
    token; it gets its whole header's width when the group has room for every header on one line.
    """
    from rich.cells import cell_len

    def longest(texts: list[str]) -> int:
        return max((cell_len(t) for t in texts), default=0)

    least, natural = {}, {}
    for i, header in enumerate(headers):
        column = [row[i] for row in cells]
        body = longest([w for c in column for w in c.split()]) if wrap and wrap[i] else longest(column)
        least[i] = max(body, longest(_tokens(header)), 1)
        natural[i] = max(longest(column), cell_len(header), 1)

    def total(columns: list[int], widths: Mapping[int, int]) -> int:
        return sum(widths[i] for i in columns) + _GAP * (len(columns) - 1)

    keys = min(keys, len(headers))
    lead = list(range(keys))
    groups: list[list[int]] = []
    for i in range(keys, len(headers)):
        if groups and total([*groups[-1], i], least) <= space:
            groups[-1].append(i)
        else:
            groups.append([*lead, i])
    groups = groups or [lead]
    parts = []
    for columns in groups:
        roomy = total(columns, natural) <= space
        widths = {i: natural[i] if roomy else least[i] for i in columns}
        for i in columns:  # prose takes what room is left
            if wrap and wrap[i] and not roomy:
                widths[i] = max(least[i], min(natural[i], space - total(columns, widths) + widths[i]))
        parts.append((columns, widths))
    return parts


METRIC_COLUMNS = (("rms_error", "RMS e [rad]", ".3e"), ("max_error", "max |e| [rad]", ".3e"),
                  ("torque_total_variation", "TV(tau) [N m]", ".4g"),
                  ("torque_high_frequency_share", "HF share", ".2f"),
                  ("torque_high_frequency_rms", "HF RMS [N m]", ".3g"),
                  ("time_in_saturation", "saturated [s]", ".3g"))


def status_text(row: Mapping[str, Any]) -> str:
    """``completed``, or ``diverged at 1.23 s``."""
    at = row.get("diverged_at")
    return f"diverged at {at:.4g} s" if row.get("status") == "diverged" and at is not None else str(row["status"])


def metrics_table(rows: Mapping[str, Mapping[str, Any]], joint_names: Mapping[str, Sequence[str]] | None = None,
                  console: Any = None) -> None:
    """Print one line per run and joint: status (with the divergence time) and the window metrics.

    ``rows[label]`` holds ``status``, ``diverged_at`` and ``metrics`` (per-joint lists, see
    :func:`pinsmc.artifacts.run_metrics`); ``joint_names[label]`` names the joints (default 1, 2, ...).
    A run that diverged before the metrics window has no metrics: one line with its status. ``console``: as
    for :func:`table`.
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
    table(headers, lines, right=[False, False, *(True for _ in METRIC_COLUMNS), False], keys=2, console=console)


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
