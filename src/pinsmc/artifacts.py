"""The files of a run: per controller ``result.npz``, ``metrics.json`` and figures; per scenario a summary.

Layout written by :func:`write_scenario_results` under ``out``::

    <scenario>/<label>/result.npz       every logged array, signals, metadata with units
    <scenario>/<label>/metrics.json     status and the window metrics (units included)
    <scenario>/<label>/tracking.png     positions with the reference, error, torque
    <scenario>/<label>/playback.html    the meshcat playback (on request)
    <scenario>/comparison.html          every controller's playback side by side, one timeline (on request)
    <scenario>/comparison_<q>.png       error, torque (and signals such as b_hat, eta_hat, N) of every controller
    meshcat.js                          meshcat's viewer script, shared by every page under ``out``
    <scenario>/metrics.json             the per-controller metrics together

Every file is written atomically. A scenario name or controller label that is not one plain file name (an
absolute path, ``..``, a separator, a control character) is refused before anything is written
(:func:`pinsmc.io.confined`): nothing lands outside ``out``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc import metrics
from pinsmc.io import atomic_write, confined
from pinsmc.scenarios import Scenario
from pinsmc.simulation.result import SimulationResult

SIGNALS_TO_PLOT = ("direction", "b_hat", "eta_hat", "N", "zeta", "gain_hat", "s")


def run_metrics(result: SimulationResult, window: tuple[float, float] | None = None,
                settling_tolerance: float = 0.01) -> dict[str, Any]:
    """Status and metrics of one result over ``window`` [s] (default: the whole run), JSON-friendly."""
    start, end = window if window is not None else (0.0, float(result.metadata.get("duration", result.t[-1])))
    values: dict[str, Any] = {}  # metric name -> per-joint list (None where undefined)
    if metrics.has_samples(result, start, end):  # a run that diverged before the window has no metrics there
        values = dict(metrics.summary(result, start, end, allow_diverged=True))
        values["settling_time"] = [float(x) if np.isfinite(x) else None
                                   for x in metrics.settling_time(result, settling_tolerance, allow_diverged=True)]
    return {
        "scenario": result.metadata.get("scenario"), "controller": result.metadata.get("controller_label",
                                                                                        result.metadata.get("controller")),
        "controller_type": result.metadata.get("controller"), "status": result.status, "message": result.message,
        "diverged_at": result.diverged_at, "window_s": [start, end], "settling_tolerance_rad": settling_tolerance,
        "joint_names": result.dof_names, "units": metrics.UNITS, "metrics": values,
    }


def write_json(path: Path, payload: Any) -> Path:
    """Write ``payload`` as indented JSON, atomically."""
    text = json.dumps(payload, indent=2, allow_nan=False).encode()
    return atomic_write(path, lambda stream: stream.write(text))


def write_run(result: SimulationResult, folder: Path, window: tuple[float, float] | None = None,
              figures: bool = True) -> dict[str, Any]:
    """Write one controller's ``result.npz``, ``metrics.json`` and ``tracking.png`` into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    result.save(folder / "result.npz")
    summary = run_metrics(result, window)
    write_json(folder / "metrics.json", summary)
    if figures:
        from pinsmc.plotting import plot_tracking, save_figure
        from pinsmc.plotting.style import pyplot

        figure = plot_tracking(result)
        save_figure(figure, folder / "tracking.png")
        pyplot().close(figure)
    return summary


def write_scenario_results(scenario: Scenario, results: Mapping[str, SimulationResult], out: Path,
                           figures: bool = True, html_fps: float | None = None) -> dict[str, Any]:
    """Write every controller's files (metrics over the scenario's window) and the comparison figures.

    With ``html_fps`` each controller also gets a meshcat ``playback.html`` at that frame rate [1/s] and the
    scenario a ``comparison.html`` of all of them; the pages share ``out/meshcat.js``. Returns the metrics
    by label.
    """
    folder = confined(out, scenario.name, "scenario name")
    runs = {label: confined(folder, label, "controller label") for label in results}  # all checked before writing
    window = scenario.metrics_window
    table = {label: write_run(result, runs[label], window, figures) for label, result in results.items()}
    write_json(folder / "metrics.json", table)
    if figures:
        write_comparison_figures(results, folder)
    if html_fps is not None:
        from pinsmc.viz import VIEWER_SCRIPT, export_comparison_html, export_html

        for label, result in results.items():
            export_html(result, runs[label] / "playback.html", fps=html_fps, viewer_script=out / VIEWER_SCRIPT)
        # The side-by-side page leaves out the reference ghosts (each run keeps its green reference trace):
        # they would add half again to the page, and every run's own page has them.
        export_comparison_html(results, folder / "comparison.html", fps=html_fps, ghost=False,
                               viewer_script=out / VIEWER_SCRIPT)
    return table


def write_comparison_figures(results: Mapping[str, SimulationResult], folder: Path) -> list[Path]:
    """Comparison figures of several results (error, torque, and each logged adaptive signal)."""
    from pinsmc.plotting import plot_comparison, plot_signal, save_figure
    from pinsmc.plotting.style import pyplot

    plt = pyplot()
    written = []
    for quantity in ("position", "error", "torque"):
        figure = plot_comparison(results, quantity)
        save_figure(figure, folder / f"comparison_{quantity}.png")
        plt.close(figure)
        written.append(folder / f"comparison_{quantity}.png")
    for signal in SIGNALS_TO_PLOT:
        if any(signal in r.signals for r in results.values()):
            figure = plot_signal(results, signal)
            save_figure(figure, folder / f"signal_{signal}.png")
            plt.close(figure)
            written.append(folder / f"signal_{signal}.png")
    return written
