"""One result: joint angles with the reference, tracking error, applied and commanded torque."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.plotting.comparison import COMMAND_SPAN
from pinsmc.plotting.style import (
    LIMIT_STYLE,
    diverged_handle,
    joint_angles,
    joint_names,
    mark_faults,
    mark_limits,
    outside_legend,
    plot_runs,
    pyplot,
    set_title,
    style_handle,
)
from pinsmc.simulation.result import SimulationResult


def plot_tracking(result: SimulationResult, axes: Any = None, title: str | None = None) -> Any:
    """Three stacked panels: joint angles with the reference (dashed), tracking error, torque.

    Continuous joints are drawn as unwrapped angles. The torque panel shows the applied torque (solid), the
    commanded one (dotted) where it differs, and the saturation limits (dashed grey). The legend names each
    joint's colour once and the dotted style once. A diverged run ends
    in a cross at its divergence, clipped to the range it had before.

    Args:
        result: a simulation result.
        axes: three matplotlib axes to draw into; a new figure when ``None``.
        title: figure title (default: robot, controller and status).

    Returns:
        The matplotlib figure.
    """
    if axes is None:
        fig, axes = pyplot().subplots(3, 1, sharex=True, figsize=(8, 7), layout="constrained")
    else:
        fig = axes[0].figure
    names = joint_names(result)
    angles, reference = joint_angles(result), joint_angles(result, "q_ref")
    limits = result.saturation_limit
    shared_limit = limits.size and np.all(limits == limits[0])
    if shared_limit:
        mark_limits(axes[2], float(limits[0]))
    for j, name in enumerate(names):
        color = f"C{j % 10}"
        axes[0].plot(result.t, reference[:, j], color=color, linestyle="--", linewidth=0.9)
        if not shared_limit:
            mark_limits(axes[2], float(limits[j]), label=f"{name} saturation limit", color=color)
    curves: list[list[Any]] = [[], [], []]
    off_scale: list[list[bool]] = [[], [], []]
    finite = limits[np.isfinite(limits)]
    scale = max([float(np.abs(result.tau_applied).max()) if result.tau_applied.size else 0.0,
                 float(finite.max()) if finite.size else 0.0]) or np.inf
    for j, name in enumerate(names):
        style = {"color": f"C{j % 10}", "linewidth": 1.1}
        curves[0].append((result, angles[:, j], {**style, "label": name}))
        curves[1].append((result, result.error[:, j], {**style, "label": name}))
        curves[2].append((result, result.tau_applied[:, j], {**style, "label": name}))
        for flags in off_scale:
            flags.append(False)
        if not np.allclose(result.tau_applied[:, j], result.tau_cmd[:, j]):
            beyond = bool(np.abs(result.tau_cmd[:, j]).max() > COMMAND_SPAN * scale)
            curves[2].append((result, result.tau_cmd[:, j], {
                **style, "linewidth": 0.8, "linestyle": ":",
                "label": f"{name} (commanded{', clipped to the axes' if beyond else ''})"}))
            off_scale[2].append(beyond)
    for ax, panel, flags in zip(axes, curves, off_scale, strict=True):
        plot_runs(ax, panel, off_scale=flags)
        mark_faults(ax, result)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("joint angle $q$ [rad]\n(-- reference)")
    axes[1].set_ylabel(r"error $e = q \ominus q_d$ [rad]")
    axes[2].set_ylabel(r"torque $\tau$ [N m]" + "\n(solid applied, dotted commanded)")
    axes[2].set_xlabel(r"time $t$ [s]")
    drawn = {line.get_label() for line in axes[2].get_lines()}
    commanded = {label for label in drawn if "(commanded" in label}
    limited = {label for label in drawn if label.endswith(" saturation limit")}  # one per joint, in its colour
    styles = [style_handle("commanded (clipped to the axes when far beyond)", linestyle=":")] if commanded else []
    styles += [style_handle("saturation limits (in the joint's colour)", linestyle=LIMIT_STYLE["linestyle"],
                            linewidth=LIMIT_STYLE["linewidth"])] if limited else []
    outside_legend(fig, axes, styles + ([] if result.success else [diverged_handle(axes[0])]),
                   hide=commanded | limited)
    meta = result.metadata
    label = meta.get("controller_label", meta.get("controller", "controller"))
    set_title(fig, title or f"{meta.get('robot', 'robot')}: {label} ({result.status})")
    return fig
