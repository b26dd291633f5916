"""Joint tracking, tracking error and torque of one result."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.errors import require
from pinsmc.simulation.result import SimulationResult


def _pyplot() -> Any:
    matplotlib = require("matplotlib", "plot")
    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):  # type: ignore[attr-defined]
        import os

        if not os.environ.get("DISPLAY"):
            matplotlib.use("Agg")  # type: ignore[attr-defined]
    import matplotlib.pyplot as plt

    return plt


def plot_tracking(result: SimulationResult, axes: Any = None, title: str | None = None) -> Any:
    """Three stacked panels: joint positions with the reference, tracking error, commanded torque.

    Args:
        result: a simulation result.
        axes: three matplotlib axes to draw into; new figure when ``None``.
        title: figure title (default: robot and controller names).

    Returns:
        The matplotlib figure.
    """
    plt = _pyplot()
    if axes is None:
        fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7), constrained_layout=True)
    else:
        fig = axes[0].figure
    names = result.metadata.get("joint_names", [f"joint {i + 1}" for i in range(result.v.shape[1])])
    position = result.q if result.q.shape[1] == result.v.shape[1] else None
    for j, name in enumerate(names):
        color = f"C{j % 10}"
        if position is not None:
            axes[0].plot(result.t, position[:, j], color=color, label=f"{name}")
            axes[0].plot(result.t, result.q_ref[:, j], color=color, linestyle="--", linewidth=1)
        axes[1].plot(result.t, result.error[:, j], color=color, label=name)
        axes[2].plot(result.t, result.tau_cmd[:, j], color=color, label=name)
    axes[0].set_ylabel("q [rad]  (-- reference)")
    axes[1].set_ylabel("error q - q_d [rad]")
    axes[2].set_ylabel("commanded torque [N m]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[1].legend(loc="upper right", fontsize="small", ncol=min(len(names), 4))
    if not result.success and result.diverged_at is not None:
        for ax in axes:
            ax.axvline(result.diverged_at, color="red", linestyle=":", label="diverged")
    meta = result.metadata
    fig.suptitle(title or f"{meta.get('robot', 'robot')}: {meta.get('controller', 'controller')} "
                 f"({result.status})")
    if np.all(np.isfinite(result.saturation_limit)):
        for j, limit in enumerate(result.saturation_limit):
            axes[2].axhline(limit, color=f"C{j % 10}", linestyle=":", linewidth=0.8)
            axes[2].axhline(-limit, color=f"C{j % 10}", linestyle=":", linewidth=0.8)
    return fig


def save_figure(figure: Any, path: Any, dpi: int = 110) -> None:
    """Write ``figure`` as PNG to ``path`` atomically."""
    from pinsmc.io import atomic_open

    with atomic_open(path, "wb") as stream:
        figure.savefig(stream, format="png", dpi=dpi)
