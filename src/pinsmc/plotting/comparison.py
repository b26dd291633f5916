"""Several controllers on one case, like the papers' figures: per-joint error, torque and internal signals."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from pinsmc.plotting.style import (
    diverged_handle,
    faults_in,
    joint_angles,
    joint_names,
    mark_faults,
    mark_limits,
    outside_legend,
    plot_runs,
    pyplot,
    set_title,
    steady_window,
    style_handle,
)
from pinsmc.simulation.findings import CHATTER_SHARE, chattering_share, reversals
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


TORQUES = ("torque", "commanded", "applied")
"""Quantities drawn with the saturation limits, and a switching zoom when a run chatters."""
BAND_ALPHA, BAND_WIDTH = 0.35, 0.5
"""A chattering curve (a band at the figure's scale) is drawn this translucent and thin [pt], underneath."""
SWITCHING_PERIODS = 60
"""The switching zoom spans this many control periods."""
SAME_DASHES = (0, (5, 3))
"""A run equal to an earlier one is drawn dashed on top of it, so that both show."""


def plot_comparison(results: Mapping[str, SimulationResult], quantity: str = "error", axes: Any = None,
                    title: str | None = None, steady_state: tuple[float, float] | None = None) -> Any:
    """One row per joint with ``quantity`` of every result; see docs/figures.md.

    Args:
        results: label -> result (the same robot).
        quantity: ``"position"`` (unwrapped joint angles, reference dashed black), ``"error"`` (with a
            zoomed panel of the steady state on the right), ``"torque"`` (applied solid, commanded dotted and
            clipped to the axes when it is far beyond the applied torque and the limits, saturation limits
            dashed), ``"commanded"`` or ``"applied"``. A torque figure in which a run chatters gets a zoom on
            :data:`SWITCHING_PERIODS` control periods in the steady state, where the switching shows sample by
            sample; chattering runs are drawn thin and translucent under the others.
        axes: axes to draw into, one per joint (the zoom is then left out).
        title: figure title.
        steady_state: the ``[start, end]`` window [s] of the zoom (default: the second half of the last
            fault-free stretch, see :func:`~pinsmc.plotting.style.steady_window`).
    """
    if quantity not in QUANTITIES:
        raise KeyError(f"quantity: expected one of {sorted(QUANTITIES)}, received {quantity!r}")
    extract, ylabel = QUANTITIES[quantity]
    first = next(iter(results.values()))
    names = joint_names(first)
    values = {label: extract(r) for label, r in results.items()}
    commanded = {label: r.tau_cmd for label, r in results.items()} if quantity == "torque" else {}
    limits = first.saturation_limit if quantity in TORQUES else None
    bands = _bands(results, values, limits) if limits is not None else {}
    steady = steady_window(list(results.values()), steady_state)
    window = steady if quantity == "error" else \
        _switching_window(results, values, limits, steady) if limits is not None else None
    zoom = axes is None and window is not None
    if axes is None:
        fig, grid = pyplot().subplots(len(names), 2 if zoom else 1, figsize=(11 if zoom else 8, 1.9 * len(names) + 1),
                                      layout="constrained", squeeze=False, sharex="col",
                                      width_ratios=[2.2, 1] if zoom else None)
        axes, zooms = grid[:, 0], (grid[:, 1] if zoom else None)
    else:
        fig, zooms = axes[0].figure, None
    reference = joint_angles(first, "q_ref") if quantity == "position" else None
    same = _same_as(results, values)
    tags = {label: label + ("" if r.success else " (diverged)") + (f" (= {same[label]})" if label in same else "")
            for label, r in results.items()}
    for j, (ax, name) in enumerate(zip(axes, names, strict=False)):
        if reference is not None:
            ax.plot(first.t, reference[:, j], color="black", linestyle="--", linewidth=1, label="reference")
        if limits is not None:
            mark_limits(ax, float(limits[j]))
        curves, off_scale = [], []
        scale = _torque_scale(results, values, j, limits) if commanded else np.inf
        rough = {label: float(bands[label][0][j]) if label in bands else 0.0 for label in results}
        order = sorted(results, key=lambda label: -rough[label])  # the roughest lowest
        for k, (label, result) in enumerate(results.items()):
            band = label in bands and bool(bands[label][1][j])
            line = _line_style(k, order.index(label), band, label in same)
            if label in commanded and not np.allclose(commanded[label][:, j], values[label][:, j]):
                beyond = bool(np.abs(commanded[label][:, j]).max() > COMMAND_SPAN * scale)
                curves.append((result, commanded[label][:, j], {
                    **line, "linewidth": min(0.8, line["linewidth"]), "linestyle": ":",
                    "label": f"{tags[label]}: commanded" + (" (clipped to the axes)" if beyond else "")}))
                off_scale.append(beyond)
            curves.append((result, values[label][:, j], {**line, "label": f"{tags[label]}: applied" if commanded
                                                         else tags[label]}))
            off_scale.append(False)
        plot_runs(ax, curves, off_scale=off_scale)
        mark_faults(ax, first)
        ax.set_ylabel(ylabel.format(j=j + 1))
        ax.set_title(name, fontsize="small", loc="left")
        ax.grid(True, alpha=0.3)
        if zooms is not None and window is not None:
            if quantity == "error":
                _zoom(zooms[j], results, j, window, same)
            else:
                _switching_zoom(zooms[j], results, values, j, window, limits, tags)
            mark_faults(zooms[j], first)
    axes[-1].set_xlabel(r"time $t$ [s]")
    if zooms is not None and window is not None:
        faults = faults_in(list(results.values()), window)
        span = f"{window[0]:.4g}-{window[1]:.4g} s"
        what = (f"steady state, {span}" if not faults else f"zoom, {span} (fault at {faults[0]:g} s)") \
            if quantity == "error" else f"switching, {span} (dots: samples)"
        zooms[0].set_title(what, fontsize="small", loc="left")
        zooms[-1].set_xlabel(r"time $t$ [s]")
    extra = [] if all(r.success for r in results.values()) else [diverged_handle(axes[0])]
    hide: set[str] = set()
    if commanded:  # colour names the run, line style what is drawn: one entry each
        drawn = {line.get_label() for ax in axes for line in ax.get_lines()}
        hide = {label for label in drawn if label.endswith((": applied", ": commanded",
                                                             ": commanded (clipped to the axes)"))}
        styles = [style_handle("applied"), style_handle("commanded (clipped to the axes when far beyond)",
                                                        linestyle=":")]
        styles = styles if any(": commanded" in d for d in drawn) else []
        extra = [*(_run_handle(k, tags[label], label in same) for k, label in enumerate(results)), *styles, *extra]
    outside_legend(fig, axes, extra, hide)
    set_title(fig, title or f"{first.metadata.get('scenario', first.metadata.get('robot', ''))}: {quantity}")
    return fig


def _bands(results: Mapping[str, SimulationResult], values: Mapping[str, np.ndarray], limits: np.ndarray
           ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per run, each joint's roughness and whether it chatters.

    Roughness [N m]: the mean step between samples (a chattering curve's band is wide). Chatters: reverses by
    steps of 1 % of its scale on 20 % of the samples (drawn as a band).
    """
    bands = {}
    for label in results:
        data = values[label]
        scale = np.where(np.isfinite(limits), limits, np.abs(data).max(axis=0, initial=0.0))
        step = np.abs(np.diff(data, axis=0)).mean(axis=0) if data.shape[0] > 1 else np.zeros(data.shape[1])
        bands[label] = (np.nan_to_num(step), chattering_share(data, scale) > CHATTER_SHARE)
    return bands


def _same_as(results: Mapping[str, SimulationResult], values: Mapping[str, np.ndarray]) -> dict[str, str]:
    """Each run whose drawn values equal an earlier run's, with that run's label."""
    same: dict[str, str] = {}
    labels = list(results)
    for k, label in enumerate(labels):
        for other in labels[:k]:
            if other not in same and values[label].shape == values[other].shape and \
                    np.array_equal(results[label].t, results[other].t) and \
                    np.allclose(values[label], values[other], rtol=1e-9, atol=1e-12):
                same[label] = other
                break
    return same


def _line_style(k: int, rank: int, band: bool, same: bool) -> dict[str, Any]:
    """Run ``k``'s line, the ``rank``-th roughest.

    Rougher runs are drawn lower; a chattering one (``band``) thin and translucent under every smooth one; a
    smooth copy of an earlier run dashed on top of it.
    """
    if band:
        return {"color": f"C{k}", "linewidth": BAND_WIDTH, "alpha": BAND_ALPHA, "zorder": 1.2 + 0.01 * rank}
    if same:
        return {"color": f"C{k}", "linewidth": 1.4, "linestyle": SAME_DASHES, "zorder": 3.5 + 0.01 * rank}
    return {"color": f"C{k}", "linewidth": 1.1, "zorder": 2.5 + 0.01 * rank}


def _run_handle(k: int, tag: str, same: bool) -> Any:
    from matplotlib.lines import Line2D

    return Line2D([], [], color=f"C{k}", linewidth=1.4, linestyle=SAME_DASHES if same else "-", label=tag)


def _switching_window(results: Mapping[str, SimulationResult], values: Mapping[str, np.ndarray],
                      limits: np.ndarray, steady: tuple[float, float]) -> tuple[float, float] | None:
    """:data:`SWITCHING_PERIODS` control periods [s] where a completed run switches on most of the samples.

    The middle of the steady window if one does there, else the stretch where switching is densest; ``None``
    when no run switches that much anywhere.
    """
    first = next(iter(results.values()))
    period = float(first.metadata.get("period") or first.metadata.get("dt") or
                   (np.median(np.diff(first.t)) if first.t.size > 1 else 1e-3))
    middle = 0.5 * (steady[0] + steady[1])
    width = min(SWITCHING_PERIODS * period, steady[1] - steady[0])
    centred = (middle - 0.5 * width, middle + 0.5 * width)
    densest: tuple[float, float, float] = (0.0, *centred)
    for label, result in results.items():
        data = values[label]
        if not result.success or data.shape[0] < 3:
            continue
        scale = np.where(np.isfinite(limits), limits, np.abs(data).max(axis=0, initial=0.0))
        switching = reversals(data, scale).any(axis=1).astype(float)
        samples = max(1, int(round(width / max(float(np.median(np.diff(result.t))), 1e-12))))
        if switching.size < samples:
            continue
        density = np.convolve(switching, np.ones(samples) / samples, mode="valid")
        inside = result.window(*centred)[1:-1]
        if inside.any() and switching[inside].mean() >= SWITCHING_DENSITY:
            return centred
        at = int(np.argmax(density))
        if density[at] > densest[0]:
            densest = (float(density[at]), float(result.t[at]), float(result.t[at]) + width)
    return densest[1:] if densest[0] >= SWITCHING_DENSITY else None


SWITCHING_DENSITY = 0.5
"""A run switches where its torque step reverses on this share of the samples (see the switching zoom)."""


def _switching_zoom(ax: Any, results: Mapping[str, SimulationResult], values: Mapping[str, np.ndarray], j: int,
                    window: tuple[float, float], limits: np.ndarray | None, tags: Mapping[str, str]) -> None:
    """Joint ``j``'s drawn torque of every run within ``window`` [s], a marker at each logged sample."""
    curves = [(r, values[label][:, j], {"color": f"C{k}", "linewidth": 0.8, "marker": ".", "markersize": 2.5,
                                        "label": f"_{tags[label]}"})
              for k, (label, r) in enumerate(results.items()) if r.window(*window).any()]
    plot_runs(ax, curves, window)
    ax.set_xlim(*window)
    if limits is not None and np.isfinite(limits[j]) and max(abs(v) for v in ax.get_ylim()) > 0.8 * limits[j]:
        mark_limits(ax, float(limits[j]))
    ax.grid(True, alpha=0.3)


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


def _zoom(ax: Any, results: Mapping[str, SimulationResult], j: int, window: tuple[float, float],
          same: Mapping[str, str] | None = None) -> None:
    """Joint ``j``'s error of every result within ``window`` [s], scaled to the best completed runs there.

    A run that diverged, or whose error there is more than :data:`ZOOM_SPAN` times the smallest, is clipped.
    """
    curves = [(r, r.error[:, j], {**_line_style(k, k, False, label in (same or {})), "linewidth": 1.0})
              for k, (label, r) in enumerate(results.items()) if r.window(*window).any()]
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
    ``direction``, and a signal of named components such as ANTSMC's bound coefficients ``b_hat`` (each with
    its unit: :data:`COMPONENTS`), get one panel each; otherwise one panel, line style by joint.
    """
    having = {label: r for label, r in results.items() if name in r.signals}
    if not having:
        raise KeyError(f"no result logged the signal {name!r}")
    first = next(iter(having.values()))
    width = np.atleast_2d(first.signals[name].T).T.shape[1]
    components = _component_labels(having, name, width)
    panels = width if name in PER_JOINT_SIGNALS or components else 1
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
    names = joint_names(first)
    for p, ax in enumerate(axes[:panels]):
        curves = []
        for k, (label, result) in enumerate(having.items()):
            values = np.atleast_2d(result.signals[name].T).T
            drawn = [p] if panels > 1 else range(values.shape[1])
            for c in drawn:
                suffix = "" if panels > 1 or values.shape[1] == 1 else \
                    f" ({names[c]})" if values.shape[1] == len(names) else f" (component {c + 1})"
                curves.append((result, values[:, c], {"color": f"C{k}", "linewidth": 1.0,
                                                      "linestyle": styles[0 if panels > 1 else c % 4],
                                                      "label": label + suffix}))
        plot_runs(ax, curves)
        mark_faults(ax, first)
        if name == "direction":
            ax.set_yticks([-1, 1])
            ax.set_ylim(-1.4, 1.4)
        if name in PER_JOINT_SIGNALS:
            ax.set_title(names[p], fontsize="small", loc="left")
        ax.set_ylabel(components[p] if components else ylabel.format(j=p + 1))
        ax.grid(True, alpha=0.3)
    axes[panels - 1].set_xlabel(r"time $t$ [s]")
    outside_legend(fig, axes[:panels])
    set_title(fig, title or ylabel.format(j="j").split(" $")[0])
    return fig


COMPONENTS: dict[str, dict[str, tuple[str, ...]]] = {
    "b_hat": {"paper": (r"$\hat b_0$ [N m]", r"$\hat b_1$ [N m/rad]", r"$\hat b_2$ [N m s$^2$/rad$^2$]"),
              "designed": (r"$\hat b_0$ [1]", r"$\hat b_1$ [s/rad]", r"$\hat b_2$ [s$^2$/rad$^2$]")},
}
"""Signals of named components, by the controller's ``form``: the axis label (name and unit) of each.
ANTSMC's ``rho_hat = b0 + b1 ||q|| + b2 ||q'||^2`` [N m] in the paper's law; ``eta_i (b0 + b1 ||q'|| +
b2 ||q'||^2)`` [rad/s^2] in the designed one (docs/paper000.md, docs/design.md)."""


def _component_labels(having: Mapping[str, SimulationResult], name: str, width: int) -> tuple[str, ...]:
    """The panel labels of a signal of named components (empty for any other signal)."""
    forms = {str((r.metadata.get("controller_parameters") or {}).get("form", "paper")) for r in having.values()}
    labels = {COMPONENTS.get(name, {}).get(form) for form in forms}
    if len(labels) == 1 and (found := labels.pop()) is not None and len(found) == width:
        return found
    named = COMPONENTS.get(name, {}).get("paper")
    if named is not None and len(named) == width:  # several forms: the names, without a unit
        return tuple(label.split(" [")[0] for label in named)
    return ()
