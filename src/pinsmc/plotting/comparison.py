"""Several controllers on one case, like the papers' figures: per-joint error, torque and internal signals."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from pinsmc.plotting.style import (
    diverged_handle,
    joint_angles,
    joint_names,
    mark_faults,
    mark_limits,
    outside_legend,
    plot_runs,
    pyplot,
    set_title,
    steady_window,
)
from pinsmc.simulation.result import SimulationResult

Extractor = Callable[[SimulationResult], np.ndarray]
QUANTITIES: dict[str, tuple[Extractor, str]] = {
    "position": (joint_angles, r"$q_{{{j}}}$ [rad]"),
    "error": (lambda r: r.error, r"$e_{{{j}}}$ [rad]"),
    "torque": (lambda r: r.tau_applied, r"$\tau_{{{j}}}$ [N m]"),
    "commanded": (lambda r: r.tau_cmd, r"commanded $\tau_{{{j}}}$ [N m]"),
    "applied": (lambda r: r.tau_applied, r"applied $\tau_{{{j}}}$ [N m]"),
}
"""Quantity -> (per-joint values ``(N, nv)`` of a result, y label of joint ``j``)."""
SIGNAL_LABELS = {"s": r"sliding variable $s$ [rad/s]", "eta_hat": r"adaptive gain $\hat\eta$",
                 "zeta": r"Nussbaum argument $\zeta$", "N": r"Nussbaum gain $N(\zeta)$",
                 "rho_hat": r"bound estimate $\hat\rho$", "gain_hat": r"input gain estimate $\hat g$",
                 "direction": r"direction estimate $\hat d_{{{j}}}$", "b_hat": r"bound coefficients $\hat b$"}
"""Axis labels of the logged signals (``{j}``: the joint number of a per-joint panel)."""
CONTROLLER_SIGNAL_LABELS: dict[tuple[str, str], str] = {}
"""Labels whose meaning depends on the controller, looked up with its type first (none since the glossary gave
each signal one name)."""
PER_JOINT_SIGNALS = ("direction",)
"""Signals drawn one panel per joint (a +-1 estimate per joint would hide itself in one panel)."""


def plot_comparison(results: Mapping[str, SimulationResult], quantity: str = "error", axes: Any = None,
                    title: str | None = None, steady_state: tuple[float, float] | None = None) -> Any:
    """One row per joint with ``quantity`` of every result; see docs/figures.md.

    Args:
        results: label -> result (the same robot).
        quantity: ``"position"`` (unwrapped joint angles, reference dashed black), ``"error"`` (with a
            zoomed panel of the steady state on the right), ``"torque"`` (applied solid, commanded dotted and
            clipped to the axes when it is far beyond the applied torque and the limits, saturation limits
            dashed), ``"commanded"`` or ``"applied"``.
        axes: axes to draw into, one per joint (the ``"error"`` zoom is then left out).
        title: figure title.
        steady_state: the ``[start, end]`` window [s] of the error zoom (default: the second half of the run).
    """
    if quantity not in QUANTITIES:
        raise KeyError(f"quantity: expected one of {sorted(QUANTITIES)}, received {quantity!r}")
    extract, ylabel = QUANTITIES[quantity]
    first = next(iter(results.values()))
    names = joint_names(first)
    zoom = quantity == "error" and axes is None
    if axes is None:
        fig, grid = pyplot().subplots(len(names), 2 if zoom else 1, figsize=(10 if zoom else 8, 1.9 * len(names) + 1),
                                      layout="constrained", squeeze=False, sharex="col",
                                      width_ratios=[2.2, 1] if zoom else None)
        axes, zooms = grid[:, 0], (grid[:, 1] if zoom else None)
    else:
        fig, zooms = axes[0].figure, None
    values = {label: extract(r) for label, r in results.items()}
    commanded = {label: r.tau_cmd for label, r in results.items()} if quantity == "torque" else {}
    reference = joint_angles(first, "q_ref") if quantity == "position" else None
    limits = first.saturation_limit if quantity in ("torque", "commanded", "applied") else None
    window = steady_window(first, steady_state)
    for j, (ax, name) in enumerate(zip(axes, names, strict=False)):
        if reference is not None:
            ax.plot(first.t, reference[:, j], color="black", linestyle="--", linewidth=1, label="reference")
        if limits is not None:
            mark_limits(ax, float(limits[j]))
        curves, off_scale = [], []
        scale = _torque_scale(results, values, j, limits) if commanded else np.inf
        for k, (label, result) in enumerate(results.items()):
            tag = label + ("" if result.success else " (diverged)")
            if label in commanded and not np.allclose(commanded[label][:, j], values[label][:, j]):
                beyond = bool(np.abs(commanded[label][:, j]).max() > COMMAND_SPAN * scale)
                curves.append((result, commanded[label][:, j], {
                    "color": f"C{k}", "linewidth": 0.8, "linestyle": ":",
                    "label": f"{tag}: commanded" + (" (clipped to the axes)" if beyond else "")}))
                off_scale.append(beyond)
            curves.append((result, values[label][:, j], {"color": f"C{k}", "linewidth": 1.1,
                                                         "label": f"{tag}: applied" if commanded else tag}))
            off_scale.append(False)
        plot_runs(ax, curves, off_scale=off_scale)
        mark_faults(ax, first)
        ax.set_ylabel(ylabel.format(j=j + 1))
        ax.set_title(name, fontsize="small", loc="left")
        ax.grid(True, alpha=0.3)
        if zooms is not None:
            _zoom(zooms[j], results, j, window)
    axes[-1].set_xlabel(r"time $t$ [s]")
    if zooms is not None:
        zooms[0].set_title(f"steady state, {window[0]:g}-{window[1]:g} s", fontsize="small", loc="left")
        zooms[-1].set_xlabel(r"time $t$ [s]")
    extra = [] if all(r.success for r in results.values()) else [diverged_handle(axes[0])]
    outside_legend(fig, axes, extra)
    set_title(fig, title or f"{first.metadata.get('scenario', first.metadata.get('robot', ''))}: {quantity}")
    return fig


COMMAND_SPAN = 3.0
"""A command beyond this many times the applied torques and the limits is clipped to the axes they set."""


def _torque_scale(results: Mapping[str, SimulationResult], applied: Mapping[str, np.ndarray], j: int,
                  limits: np.ndarray | None) -> float:
    """The largest applied torque of joint ``j`` among the completed runs, or its finite limit if larger [N m]."""
    peaks = [float(np.abs(applied[label][:, j]).max()) for label, r in results.items() if r.success and r.t.size]
    limit = float(limits[j]) if limits is not None and np.isfinite(limits[j]) else 0.0
    return max([limit, *peaks]) or np.inf


ZOOM_SPAN = 10.0
"""The zoom is scaled to the completed runs whose largest error in it is within this factor of the smallest."""


def _zoom(ax: Any, results: Mapping[str, SimulationResult], j: int, window: tuple[float, float]) -> None:
    """Joint ``j``'s error of every result within ``window`` [s], scaled to the best completed runs there.

    A run that diverged, or whose error there is more than :data:`ZOOM_SPAN` times the smallest, is clipped.
    """
    curves = [(r, r.error[:, j], {"color": f"C{k}", "linewidth": 1.0}) for k, r in enumerate(results.values())
              if r.window(*window).any()]
    peaks = [float(np.abs(v[r.window(*window)]).max()) if r.success else np.inf for r, v, _ in curves]
    best = min((p for p in peaks if p > 0), default=np.inf)
    plot_runs(ax, curves, window, off_scale=[np.isfinite(best) and p > ZOOM_SPAN * best for p in peaks])
    ax.set_xlim(*window)
    ax.axhline(0.0, color="0.5", linewidth=0.6)
    ax.grid(True, alpha=0.3)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))


def plot_signal(results: Mapping[str, SimulationResult], name: str, axes: Any = None,
                title: str | None = None) -> Any:
    """A logged controller signal (``b_hat``, ``eta_hat``, ``s``, ``zeta``, ``N``, ``direction`` ...).

    Every result that logged the signal is drawn (colour by result). A per-joint signal such as
    ``direction`` gets one panel per joint; otherwise one panel, line style by component.
    """
    having = {label: r for label, r in results.items() if name in r.signals}
    if not having:
        raise KeyError(f"no result logged the signal {name!r}")
    first = next(iter(having.values()))
    width = np.atleast_2d(first.signals[name].T).T.shape[1]
    panels = width if name in PER_JOINT_SIGNALS else 1
    if axes is None:
        fig, grid = pyplot().subplots(panels, 1, figsize=(8, 3.0 if panels == 1 else 1.4 * panels + 1),
                                      layout="constrained", squeeze=False, sharex=True)
        axes = list(grid[:, 0])
    else:
        axes = list(np.atleast_1d(axes))
        fig = axes[0].figure
    styles = ["-", "--", ":", "-."]
    kinds = {str(r.metadata.get("controller")) for r in having.values()}
    labels = {CONTROLLER_SIGNAL_LABELS.get((kind, name), SIGNAL_LABELS.get(name, name)) for kind in kinds}
    ylabel = labels.pop() if len(labels) == 1 else name
    for p, ax in enumerate(axes[:panels]):
        curves = []
        for k, (label, result) in enumerate(having.items()):
            values = np.atleast_2d(result.signals[name].T).T
            components = [p] if panels > 1 else range(values.shape[1])
            for c in components:
                suffix = "" if panels > 1 or values.shape[1] == 1 else f" [{c + 1}]"
                curves.append((result, values[:, c], {"color": f"C{k}", "linewidth": 1.0,
                                                      "linestyle": styles[0 if panels > 1 else c % 4],
                                                      "label": label + suffix}))
        plot_runs(ax, curves)
        mark_faults(ax, first)
        if name == "direction":
            ax.set_yticks([-1, 1])
            ax.set_ylim(-1.4, 1.4)
            ax.set_title(joint_names(first)[p], fontsize="small", loc="left")
        ax.set_ylabel(ylabel.format(j=p + 1))
        ax.grid(True, alpha=0.3)
    axes[panels - 1].set_xlabel(r"time $t$ [s]")
    outside_legend(fig, axes[:panels])
    set_title(fig, title or ylabel.format(j="j").split(" $")[0])
    return fig
