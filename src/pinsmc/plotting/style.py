"""Shared figure plumbing: the lazily-imported pyplot, fault-onset markers, atomic PNG writes."""

from __future__ import annotations

import os
from typing import Any

from pinsmc.errors import require
from pinsmc.simulation.result import SimulationResult


def pyplot() -> Any:
    """matplotlib.pyplot, on the Agg backend when there is no display (raises naming the ``plot`` extra)."""
    matplotlib = require("matplotlib", "plot")
    if not os.environ.get("DISPLAY") and "inline" not in str(matplotlib.get_backend()):  # type: ignore[attr-defined]
        matplotlib.use("Agg")  # type: ignore[attr-defined]
    import matplotlib.pyplot as plt

    return plt


def mark_faults(ax: Any, result: SimulationResult) -> None:
    """Draw a dashed vertical line at each fault onset, labelled with the faults starting then."""
    by_time: dict[float, list[str]] = {}
    for onset in result.fault_onsets(start=1e-12):  # a fault present from t = 0 needs no marker
        by_time.setdefault(onset.start, []).append(onset.kind)
    for start, kinds in by_time.items():
        ax.axvline(start, color="0.35", linestyle="--", linewidth=1.0, label=f"onset: {', '.join(kinds)}")


def save_figure(figure: Any, path: Any, dpi: int = 110) -> None:
    """Write ``figure`` as PNG to ``path`` atomically."""
    from pinsmc.io import atomic_open

    with atomic_open(path, "wb") as stream:
        figure.savefig(stream, format="png", dpi=dpi)


def joint_names(result: SimulationResult) -> list[str]:
    """Joint names from the metadata (``joint i`` when absent)."""
    return list(result.metadata.get("joint_names", [f"joint {i + 1}" for i in range(result.v.shape[1])]))
