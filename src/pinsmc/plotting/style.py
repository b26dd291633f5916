"""Shared figure plumbing: the lazily-imported pyplot, fault-onset markers, atomic PNG writes."""

from __future__ import annotations

import os
from typing import Any

from pinsmc.errors import require
from pinsmc.simulation.result import SimulationResult

FAULT_TYPES = ("LossOfEffectiveness", "BiasFault", "StuckActuator", "Wiring", "Disturbance")


def pyplot() -> Any:
    """matplotlib.pyplot, on the Agg backend when there is no display (raises naming the ``plot`` extra)."""
    matplotlib = require("matplotlib", "plot")
    if not os.environ.get("DISPLAY") and "inline" not in str(matplotlib.get_backend()):  # type: ignore[attr-defined]
        matplotlib.use("Agg")  # type: ignore[attr-defined]
    import matplotlib.pyplot as plt

    return plt


def fault_onsets(result: SimulationResult) -> list[tuple[float, str]]:
    """``(time [s], effect type)`` of every effect of the plant that switches on after t = 0."""
    onsets = []
    for effect in result.metadata.get("plant_effects", []):
        start = float(effect.get("start", 0.0))
        if effect.get("type") in FAULT_TYPES and start > 0.0:
            onsets.append((start, str(effect["type"])))
    return sorted(set(onsets))


def mark_faults(ax: Any, result: SimulationResult) -> None:
    """Draw a dashed vertical line at each fault onset, labelled with the faults starting then."""
    by_time: dict[float, list[str]] = {}
    for start, kind in fault_onsets(result):
        by_time.setdefault(start, []).append(kind)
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
