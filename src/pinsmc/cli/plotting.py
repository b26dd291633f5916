"""``pinsmc plot``: figures of saved results."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from pinsmc.cli.output import say
from pinsmc.io import confined


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``plot``."""
    plot = sub.add_parser("plot", help="figures of saved results (result.npz)",
                          description="Draw the tracking figure (positions with the reference [rad], error "
                          "[rad], torque [N m]) of each RESULT file written by 'pinsmc run', and, with several "
                          "results, comparison figures; fault onsets are marked.")
    plot.add_argument("results", nargs="+", type=Path, metavar="RESULT", help="result.npz files")
    plot.add_argument("--out", type=Path, default=None, help="output folder (default: next to each result)")
    plot.set_defaults(handler=plot_command)


def plot_command(args: argparse.Namespace) -> int:
    """Write tracking.png next to (or under --out for) each result."""
    from pinsmc.artifacts import write_comparison_figures
    from pinsmc.plotting import plot_tracking, save_figure
    from pinsmc.simulation import SimulationResult

    loaded = [(path, SimulationResult.load(path)) for path in args.results]  # every file is checked first
    figures = [confined(args.out, f"tracking_{_label(path, result)}.png", f"the figure of result file {str(path)!r}")
               if args.out else path.parent / "tracking.png" for path, result in loaded]  # names from the files
    results = {}
    for (path, result), figure in zip(loaded, figures, strict=True):
        label = _label(path, result)
        folder = figure.parent
        save_figure(plot_tracking(result), figure)
        results[label] = result
        say(f"{path}: {result.status}, figure in {folder}")
    if len(results) > 1 and len({r.v.shape[1] for r in results.values()}) == 1:
        write_comparison_figures(results, args.out or args.results[0].parent)
    return 0


def _label(path: Path, result: Any) -> str:
    """The controller label a result file gives (its folder's name when it gives none)."""
    return str(result.metadata.get("controller_label") or path.parent.name)
