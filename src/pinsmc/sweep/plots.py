"""Figures of a sweep (matplotlib, loaded only here): distributions per controller, metric vs parameter."""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinsmc.plotting.style import pyplot, save_figure

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

Columns = Mapping[str, Sequence[Any]]


def plot_failure_rates(summary: Mapping[str, Any], ax: Any = None) -> Any:
    """Bar plot of the failure rate (1 - success rate) per controller, split into diverged/failed/other."""
    plt = pyplot()
    figure = None
    if ax is None:
        figure, ax = plt.subplots(figsize=(5.0, 3.2), layout="constrained")
    labels = list(summary["controllers"])
    stats = [summary["controllers"][lb] for lb in labels]
    n = np.array([max(s["samples"], 1) for s in stats], float)
    diverged = np.array([s["diverged"] for s in stats]) / n
    failed = np.array([s["failed"] for s in stats]) / n
    rate = np.array([s["failure_rate"] or 0.0 for s in stats])
    missed = np.clip(rate - diverged - failed, 0.0, None)
    x = np.arange(len(labels))
    ax.bar(x, missed, color="C1", label=f"completed, max |e| >= {summary['tolerance_rad']} rad")
    ax.bar(x, diverged, bottom=missed, color="C3", label="diverged")
    ax.bar(x, failed, bottom=missed + diverged, color="0.5", label="failed (invalid sample)")
    for xi, r in zip(x, rate, strict=True):
        ax.text(xi, r + 0.01, f"{100 * r:.0f} %", ha="center", va="bottom")
    ax.set_xticks(x, labels)
    ax.set_ylim(0.0, 1.6)  # room above the bars for the legend
    ax.set_yticks(np.linspace(0.0, 1.0, 6))
    ax.set_ylabel("failure rate")
    ax.set_title(f"{summary['sweep']}: {summary['samples']} samples")
    ax.legend(fontsize="small", loc="upper center", ncols=2 if len(labels) > 3 else 1)
    return figure if figure is not None else ax.figure


def plot_distributions(columns: Columns, summary: Mapping[str, Any], joint_names: Sequence[str]) -> Any:
    """Failure rates, and box plots of max ``|e|`` and of the torque total variation per controller."""
    plt = pyplot()
    figure, axes = plt.subplots(1, 3, figsize=(13.0, 3.8), layout="constrained")
    plot_failure_rates(summary, axes[0])
    labels = list(summary["controllers"])
    done = [i for i, s in enumerate(columns["status"]) if s == "completed"]
    errors = [[columns["max_abs_error"][i] for i in done if columns["controller"][i] == lb] for lb in labels]
    tv = [[sum(columns[f"torque_total_variation.{j}"][i] for j in joint_names) for i in done
           if columns["controller"][i] == lb] for lb in labels]
    for ax, data, title, unit in ((axes[1], errors, "max |e| over the window (completed runs)", "rad"),
                                  (axes[2], tv, "torque total variation, sum over joints", "N m")):
        if any(data):
            ax.boxplot([d if d else [np.nan] for d in data], showfliers=True)
            ax.set_xticks(range(1, len(labels) + 1), labels)  # (boxplot's own labels argument was renamed)
            positive = [v for d in data for v in d if v > 0]
            if positive and max(positive) / min(positive) > 100:
                ax.set_yscale("log")
        ax.set_title(title)
        ax.set_ylabel(f"[{unit}]")
    axes[1].axhline(summary["tolerance_rad"], color="C2", linestyle="--", label="tolerance")
    axes[1].legend(fontsize="small")
    return figure


def plot_versus(columns: Columns, column: str, labels: Sequence[str], tolerance: float) -> Any:
    """Max ``|e|`` against the parameter ``column``, per controller; diverged and failed runs on top (x)."""
    plt = pyplot()
    figure, ax = plt.subplots(figsize=(6.0, 3.8), layout="constrained")
    raw = list(columns[column])
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in raw)
    if numeric:
        x = np.asarray(raw, float)
    else:
        categories = sorted({repr(v) for v in raw})
        x = np.array([categories.index(repr(v)) for v in raw], float)
        x = x + _offsets(columns, labels)
        ax.set_xticks(range(len(categories)), categories)
    errors = np.array([np.nan if v is None else v for v in columns["max_abs_error"]], float)
    completed = np.array([s == "completed" for s in columns["status"]])
    finite = errors[completed & np.isfinite(errors)]
    top = (finite.max() if finite.size else tolerance) * 2.0
    for k, label in enumerate(labels):
        mine = np.array([c == label for c in columns["controller"]])
        ok = mine & completed
        ax.scatter(x[ok], errors[ok], s=14, color=f"C{k}", label=label, alpha=0.8)
        bad = mine & ~completed
        if bad.any():
            ax.scatter(x[bad], np.full(bad.sum(), top), marker="x", color=f"C{k}")
    ax.axhline(tolerance, color="0.3", linestyle="--", linewidth=1.0, label="tolerance")
    if finite.size and finite.min() > 0 and top / finite.min() > 100:
        ax.set_yscale("log")
    ax.set_xlabel(column)
    ax.set_ylabel("max |e| [rad] (x: diverged / failed)")
    ax.legend(fontsize="small")
    return figure


def _offsets(columns: Columns, labels: Sequence[str]) -> np.ndarray:
    """Side-by-side positions of the controllers within a category."""
    width = 0.6 / max(len(labels), 1)
    return np.array([(labels.index(c) - (len(labels) - 1) / 2) * width for c in columns["controller"]])


def varied_columns(columns: Columns, sweep: Sweep) -> list[str]:
    """The parameter columns that vary (constant ones are left out)."""
    from pinsmc.sweep.rows import parameter_columns

    names = [c for c in parameter_columns(sweep) if c in columns]
    return [c for c in names if len({repr(v) for v in columns[c]}) > 1]


def write_figures(columns: Columns, summary: Mapping[str, Any], sweep: Sweep, joint_names: Sequence[str],
                  folder: Path) -> list[Path]:
    """``distributions.png`` and one ``vs_<parameter>.png`` per varied column, written atomically."""
    plt = pyplot()
    written = []
    figures = [("distributions.png", plot_distributions(columns, summary, joint_names))]
    for column in varied_columns(columns, sweep):
        slug = re.sub(r"[^A-Za-z0-9_.-]+", "_", column).strip("_")
        figures.append((f"vs_{slug}.png", plot_versus(columns, column, sweep.controllers, sweep.tolerance)))
    for name, figure in figures:
        save_figure(figure, folder / name)
        plt.close(figure)
        written.append(folder / name)
    return written
