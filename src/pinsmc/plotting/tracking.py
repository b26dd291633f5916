"""One result: joint tracking with the reference, tracking error, commanded and applied torque."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.plotting.style import joint_names, mark_faults, pyplot
from pinsmc.simulation.result import SimulationResult


def plot_tracking(result: SimulationResult, axes: Any = None, title: str | None = None) -> Any:
    """Three stacked panels: joint positions with the reference, tracking error, commanded torque.

    Args:
        result: a simulation result.
        axes: three matplotlib axes to draw into; a new figure when ``None``.
        title: figure title (default: robot, controller and status).

    Returns:
        The matplotlib figure.
    """
    if axes is None:
        fig, axes = pyplot().subplots(3, 1, sharex=True, figsize=(8, 7), constrained_layout=True)
    else:
        fig = axes[0].figure
    names = joint_names(result)
    angles = result.q if result.q.shape[1] == result.v.shape[1] else None  # continuous joints: no angle plot
    for j, name in enumerate(names):
        color = f"C{j % 10}"
        if angles is not None:
            axes[0].plot(result.t, angles[:, j], color=color, label=name)
            axes[0].plot(result.t, result.q_ref[:, j], color=color, linestyle="--", linewidth=1)
        axes[1].plot(result.t, result.error[:, j], color=color, label=name)
        axes[2].plot(result.t, result.tau_cmd[:, j], color=color, label=f"{name} (command)")
        if not np.allclose(result.tau_applied[:, j], result.tau_cmd[:, j]):
            axes[2].plot(result.t, result.tau_applied[:, j], color=color, linestyle=":", linewidth=1,
                         label=f"{name} (applied)")
    axes[0].set_ylabel("q [rad]  (-- reference)")
    axes[1].set_ylabel("error q - q_d [rad]")
    axes[2].set_ylabel("torque [N m]")
    axes[2].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        mark_faults(ax, result)
        if not result.success and result.diverged_at is not None:
            ax.axvline(result.diverged_at, color="red", linestyle=":", label="diverged")
    axes[1].legend(loc="upper right", fontsize="small", ncol=min(len(names), 4))
    axes[2].legend(loc="upper right", fontsize="x-small", ncol=min(len(names), 4))
    meta = result.metadata
    label = meta.get("controller_label", meta.get("controller", "controller"))
    fig.suptitle(title or f"{meta.get('robot', 'robot')}: {label} ({result.status})")
    return fig
