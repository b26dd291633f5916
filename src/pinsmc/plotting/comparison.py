"""Several controllers on one case, like the papers' figures: per-joint error, torque and internal signals."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from pinsmc.plotting.style import joint_names, mark_faults, pyplot
from pinsmc.simulation.result import SimulationResult

QUANTITIES = {
    "position": ("q", "q_{j} [rad]"),
    "error": ("error", "e_{j} [rad]"),
    "torque": ("tau_cmd", "tau_{j} [N m]"),
    "applied": ("tau_applied", "applied tau_{j} [N m]"),
}
SIGNAL_LABELS = {"s": "s (sliding variable)", "eta_hat": "eta_hat: adaptive gain [N m]",
                 "zeta": "zeta: Nussbaum argument", "N": "N: applied Nussbaum gain",
                 "rho_hat": "rho_hat: bound estimate [N m]",
                 "direction": "direction: estimate of sign(B_jj)", "gain_hat": "gain_hat: estimate of B_jj"}
CONTROLLER_SIGNAL_LABELS = {("antsmc", "b_hat"): "b_hat: bound coefficients"}
"""Axis labels; a signal whose meaning depends on the controller is looked up with its type first."""


def plot_comparison(results: Mapping[str, SimulationResult], quantity: str = "error", axes: Any = None,
                    title: str | None = None) -> Any:
    """One panel per joint with ``quantity`` ("position", "error", "torque", "applied") of every result.

    With ``"position"`` the reference is drawn dashed in black. Fault onsets are marked.
    """
    attribute, ylabel = QUANTITIES[quantity]
    first = next(iter(results.values()))
    names = joint_names(first)
    if axes is None:
        fig, axes = pyplot().subplots(len(names), 1, sharex=True, figsize=(8, 2.2 * len(names) + 0.8),
                                      constrained_layout=True, squeeze=False)
        axes = axes[:, 0]
    else:
        fig = axes[0].figure
    for j, (ax, name) in enumerate(zip(axes, names, strict=False)):
        if quantity == "position":
            ax.plot(first.t, first.q_ref[:, j], color="black", linestyle="--", linewidth=1, label="reference")
        for k, (label, result) in enumerate(results.items()):
            ax.plot(result.t, getattr(result, attribute)[:, j], color=f"C{k}", linewidth=1.0,
                    label=label + ("" if result.success else " (diverged)"))
        mark_faults(ax, first)
        ax.set_ylabel(ylabel.format(j=j + 1))
        ax.set_title(name, fontsize="small", loc="left")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize="small", ncol=min(len(results) + 1, 4))
    axes[-1].set_xlabel("time t [s]")
    fig.suptitle(title or f"{first.metadata.get('scenario', first.metadata.get('robot', ''))}: {quantity}")
    return fig


def plot_signal(results: Mapping[str, SimulationResult], name: str, axes: Any = None,
                title: str | None = None) -> Any:
    """A logged controller signal (``b_hat``, ``eta_hat``, ``s``, ``zeta``, ``N`` ...), one line per component.

    Every result that logged the signal is drawn (line style by result, colour by component).
    """
    having = {label: r for label, r in results.items() if name in r.signals}
    if not having:
        raise KeyError(f"no result logged the signal {name!r}")
    if axes is None:
        fig, ax = pyplot().subplots(1, 1, figsize=(8, 3.2), constrained_layout=True)
    else:
        ax, fig = axes, axes.figure
    styles = ["-", "--", ":", "-."]
    for k, (label, result) in enumerate(having.items()):
        values = np.atleast_2d(result.signals[name].T).T
        for c in range(values.shape[1]):
            ax.plot(result.t, values[:, c], color=f"C{c}", linestyle=styles[k % 4], linewidth=1.0,
                    label=f"{label} [{c + 1}]")
        mark_faults(ax, result)
    kinds = {str(r.metadata.get("controller")) for r in having.values()}
    labels = {CONTROLLER_SIGNAL_LABELS.get((kind, name), SIGNAL_LABELS.get(name, name)) for kind in kinds}
    ax.set_ylabel(labels.pop() if len(labels) == 1 else name)
    ax.set_xlabel("time t [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="x-small", ncol=3)
    fig.suptitle(title or f"{name}")
    return fig
