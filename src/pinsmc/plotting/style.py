r"""Shared figure plumbing: pyplot, joint angles, fault onsets, saturation limits, diverged runs, atomic writes.

Publication rules applied by every figure (see docs/figures.md):

* symbols and units in the labels (mathtext: ``$e_{1}$ [rad]``, ``$\hat b$``);
* continuous joints drawn as unwrapped angles, every panel indexed by velocity coordinate;
* a diverged run is clipped to the axes of the others and ends in a cross at its divergence, so that its
  blow-up does not flatten the completed runs;
* fault onsets as dashed vertical lines named in words ("loss of effectiveness"), a healthy wiring
  (``B = I``) is no fault;
* legends outside the data (right of the panels), compact: one entry per run or joint (colour), and one per
  line style (what dotted means), labels wrapped;
* a run drawn as a chattering band (thin, translucent, underneath) never hides the smooth ones; a run whose
  curves equal another's is drawn dashed on top and says so.
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Sequence
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError, require
from pinsmc.simulation.result import SimulationResult

FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg", ".eps": "eps"}
"""File suffix -> matplotlib format written by :func:`save_figure`."""
DEFAULT_DPI = 200
"""Resolution of PNG figures [dots per inch] (vector formats ignore it)."""
SIMPLIFY_THRESHOLD = 1.0
"""[device pixels]: a line drops vertices that deviate less than this from its course (matplotlib's
``path.simplify_threshold``, default 1/9), applied by :func:`save_figure`. A chattering torque of 10 000 samples
sweeps each pixel column eight times over; drawn at 1 pixel its figure is written 2.5 times sooner and about
0.1 % of its pixels differ visibly (docs/figures.md)."""
LIMIT_STYLE = {"color": "0.25", "linestyle": (0, (6, 3)), "linewidth": 0.9}
DIVERGED_MARKER: dict[str, Any] = {"marker": "X", "markersize": 8, "markeredgecolor": "black", "markeredgewidth": 0.6,
                   "linestyle": "none", "zorder": 5}


def pyplot() -> Any:
    """matplotlib.pyplot, on the Agg backend when there is no display (raises naming the ``plot`` extra)."""
    matplotlib = require("matplotlib", "plot")
    if not os.environ.get("DISPLAY") and "inline" not in str(matplotlib.get_backend()):  # type: ignore[attr-defined]
        matplotlib.use("Agg")  # type: ignore[attr-defined]
    import matplotlib.pyplot as plt

    return plt


def save_figure(figure: Any, path: Any, dpi: int = DEFAULT_DPI) -> None:
    """Write ``figure`` to ``path`` atomically, in the format of its suffix (.pdf, .svg, .eps or .png).

    PNG is written at ``dpi`` (default 200); PDF, SVG and EPS are vector files. Lines are simplified at
    :data:`SIMPLIFY_THRESHOLD`. A figure with constrained layout (all of pinsmc's) is written as laid out;
    any other is cropped to its drawn extent (``bbox_inches="tight"``, a second layout pass).
    """
    import matplotlib

    from pinsmc.io import atomic_open

    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in FORMATS:
        raise InvalidParameterError(f"path: expected a file ending in one of {sorted(FORMATS)}, received {path!s}")
    with atomic_open(path, "wb") as stream, matplotlib.rc_context({"path.simplify_threshold": SIMPLIFY_THRESHOLD}):
        crop = None if _constrained(figure) else "tight"
        if suffix == ".png":
            _write_png(figure, stream, dpi, crop)
        else:
            figure.savefig(stream, format=FORMATS[suffix], dpi=dpi, bbox_inches=crop)


def _constrained(figure: Any) -> bool:
    """True when matplotlib's constrained layout fits every artist inside the figure already."""
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    return isinstance(figure.get_layout_engine(), ConstrainedLayoutEngine)


def _write_png(figure: Any, stream: Any, dpi: int, crop: str | None) -> None:
    """The figure as a 256-colour PNG (a line plot has few colours: about 2.6 times smaller than RGBA).

    PIL's fast octree palette at zlib level 6: against median cut with ``optimize`` (before), measured on
    four report figures, 4 times sooner (0.04-0.07 s instead of 0.16-0.33 s), files 0.9-1.05 times the size,
    and colours closer to the RGBA drawing (docs/figures.md).
    """
    import io

    from PIL import Image

    buffer = io.BytesIO()  # uncompressed: only PIL reads it back (same file, about 10 % sooner)
    figure.savefig(buffer, format="png", dpi=dpi, bbox_inches=crop, pil_kwargs={"compress_level": 0})
    buffer.seek(0)
    with Image.open(buffer) as image:
        palette = image.convert("RGB").quantize(colors=256, method=Image.Quantize.FASTOCTREE,
                                                dither=Image.Dither.NONE)
        palette.save(stream, format="PNG", compress_level=6, dpi=(dpi, dpi))


def joint_names(result: SimulationResult) -> list[str]:
    """The label of each velocity coordinate (:attr:`SimulationResult.dof_names`; ``joint i`` when unknown)."""
    names = result.dof_names
    return names if result.robot is not None or result.metadata.get("joint_names") else \
        [f"joint {i + 1}" for i in range(result.v.shape[1])]


def joint_angles(result: SimulationResult, which: str = "q") -> np.ndarray:
    """``result.joint_angles(which)``: ``(N, nv)`` [rad], continuous joints unwrapped, by velocity coordinate."""
    return result.joint_angles(which)  # type: ignore[arg-type]


def mark_faults(ax: Any, result: SimulationResult) -> list[Any]:
    """Dashed vertical lines at the fault onsets after t = 0, labelled in words; returns the lines."""
    by_time: dict[float, list[str]] = {}
    for onset in result.fault_onsets(start=1e-12):  # a fault present from t = 0 needs no marker
        names = by_time.setdefault(onset.start, [])
        if onset.name not in names:
            names.append(onset.name)
    return [ax.axvline(start, color="0.35", linestyle="--", linewidth=1.0,
                       label=f"{' + '.join(names)} from {start:g} s") for start, names in by_time.items()]


def mark_limits(ax: Any, limit: float, label: str = "saturation limit", color: str | None = None) -> None:
    """Dashed horizontal lines at ``+-limit`` (nothing for an infinite limit)."""
    if np.isfinite(limit):
        style = {**LIMIT_STYLE, **({"color": color} if color is not None else {})}
        ax.axhline(limit, **style, label=label)
        ax.axhline(-limit, **style)


def plot_runs(ax: Any, curves: Sequence[tuple[SimulationResult, np.ndarray, dict[str, Any]]],
              window: tuple[float, float] | None = None, off_scale: Sequence[bool] = ()) -> None:
    """Draw ``(result, values (N,), line options)`` curves; diverged runs are clipped to the others' axes.

    The completed runs (and whatever the axes already hold, such as limits) set the y range; each diverged
    run is drawn clipped to it, with a cross where it diverged. A completed curve flagged in ``off_scale``
    is clipped too (no cross). With ``window`` only the samples in it are drawn.
    """
    def visible(result: SimulationResult, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mask = np.ones(result.t.shape, bool) if window is None else result.window(*window)
        return result.t[mask], values[mask]

    flags = list(off_scale) + [False] * (len(curves) - len(off_scale))
    diverged, scaled = [], False
    for (result, values, style), flag in zip(curves, flags, strict=True):
        if result.success and not flag:
            ax.plot(*visible(result, values), **style)
            scaled = True
        else:
            diverged.append((result, values, style))
    if not diverged:
        return
    if scaled:
        low, high = ax.get_ylim()
    else:  # only diverged runs: their range before the blow-up
        finite = np.concatenate([v[: max(1, int(0.9 * v.size))] for _, v, _ in diverged])
        low, high = (float(np.min(finite)), float(np.max(finite))) if finite.size else (-1.0, 1.0)
        pad = 0.05 * (high - low) or 1.0
        low, high = low - pad, high + pad
    for result, values, style in diverged:
        t, v = visible(result, values)
        lines = ax.plot(t, np.clip(v, low, high), **style)
        if result.success:
            continue
        at = result.diverged_at if result.diverged_at is not None else (float(result.t[-1]) if t.size else None)
        if at is not None and t.size and (window is None or window[0] <= at <= window[1]):
            ax.plot([at], [float(np.clip(v[-1], low, high))], color=lines[0].get_color(), **DIVERGED_MARKER)
    ax.set_ylim(low, high)


def outside_legend(fig: Any, axes: Sequence[Any], extra: Sequence[Any] = (), hide: Any = ()) -> Any:
    """One compact legend for the figure, right of the panels (labels deduplicated, in drawing order).

    Curves whose label is in ``hide`` stay out of it (``extra`` handles, such as a line style's meaning, say
    what they are once); a label of more than :data:`LEGEND_WRAP` characters is wrapped.
    """
    handles: dict[str, Any] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            if not label.startswith("_") and label not in hide:
                handles.setdefault(label, handle)
    for handle in extra:
        handles.setdefault(handle.get_label(), handle)
    if not handles:
        return None
    labels = [textwrap.fill(label, LEGEND_WRAP) for label in handles]
    options = {"fontsize": "small", "frameon": False, "handlelength": 2.0, "borderaxespad": 0.2}
    if _constrained(fig):
        return fig.legend(list(handles.values()), labels, loc="outside right upper", **options)
    return axes[0].legend(list(handles.values()), labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), **options)


LEGEND_WRAP = 24
"""Characters per legend line: a long label wraps rather than widening the legend."""


def style_handle(label: str, **style: Any) -> Any:
    """A legend entry for a line style (``linestyle=":"``: what dotted lines are), drawn in grey."""
    from matplotlib.lines import Line2D

    return Line2D([], [], **{"color": "0.35", "linewidth": 1.1, **style}, label=label)


def set_title(fig: Any, text: str) -> None:
    """The figure title, left-aligned so that the legend on the right never covers it."""
    fig.suptitle(text, x=0.01, ha="left")


def diverged_handle(ax: Any) -> Any:
    """A legend entry explaining the divergence cross."""
    from matplotlib.lines import Line2D

    return Line2D([], [], color="0.4", label="diverged here (clipped to the axes)", **DIVERGED_MARKER)


def steady_window(results: SimulationResult | Sequence[SimulationResult],
                  window: tuple[float, float] | None) -> tuple[float, float]:
    """``window``, else a fault-free stretch [s] to judge the steady state on.

    The second half of the last span between fault onsets (and the run's ends) that lasts a quarter of the run
    or more (else of the longest span): a steady-state zoom never holds a fault's onset.
    """
    if window is not None:
        return float(window[0]), float(window[1])
    runs = [results] if isinstance(results, SimulationResult) else list(results)
    first = runs[0]
    end = float(first.metadata.get("duration", first.t[-1] if first.t.size else 1.0))
    onsets = sorted({o.start for r in runs for o in r.fault_onsets(start=1e-12, end=end)})
    edges = [0.0, *[t for t in onsets if t < end], end]
    spans = [(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]
    long = [span for span in spans if span[1] - span[0] >= 0.25 * end]
    start, stop = long[-1] if long else max(spans, key=lambda span: span[1] - span[0])
    return start + 0.5 * (stop - start), stop


def faults_in(results: Sequence[SimulationResult], window: tuple[float, float]) -> list[float]:
    """The fault onsets [s] inside ``window`` (its ends excluded) of any of ``results``."""
    return sorted({o.start for r in results for o in r.fault_onsets(start=1e-12)
                   if window[0] < o.start < window[1]})
