"""The summary of a sweep: per controller, outcome counts, the success and failure rates, metric quantiles.

Success: the run completed and ``max_abs_error`` (max over joints of max ``|e|`` in the metrics window)
is below the sweep's ``tolerance``. Quantiles are over the completed runs only (a diverged run's metrics
cover a truncated window).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from pinsmc.sweep.columns import METRICS, UNITS

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

QUANTILES = (0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0)


def summarize(columns: Mapping[str, Sequence[Any]], sweep: Sweep, joint_names: Sequence[str]) -> dict[str, Any]:
    """The summary of the rows (``columns``: column name -> values, e.g. ``table.to_pydict()``)."""
    controllers = list(columns["controller"])
    per_controller = {}
    for label in sweep.controllers:
        rows = [i for i, c in enumerate(controllers) if c == label]
        status = [columns["status"][i] for i in rows]
        completed = [i for i in rows if columns["status"][i] == "completed"]
        successes = sum(bool(columns["success"][i]) for i in rows)
        quantiles = {"max_abs_error": _quantiles(columns["max_abs_error"], completed)}
        tv = [sum(columns[f"torque_total_variation.{j}"][i] for j in joint_names) for i in completed]
        quantiles["torque_total_variation.sum"] = _quantiles(tv, range(len(tv)))
        for metric in METRICS:
            for joint in joint_names:
                quantiles[f"{metric}.{joint}"] = _quantiles(columns[f"{metric}.{joint}"], completed)
        per_controller[label] = {
            "samples": len(rows), "completed": status.count("completed"), "diverged": status.count("diverged"),
            "failed": status.count("failed"), "successes": successes,
            "inaccurate": status.count("completed") - successes,
            "success_rate": successes / len(rows) if rows else None,
            "failure_rate": 1.0 - successes / len(rows) if rows else None,
            "quantiles": quantiles,
        }
    return {
        "sweep": sweep.name, "hash": sweep.hash, "scenario": sweep.base.name, "samples": sweep.total,
        "seed": sweep.seed, "tolerance_rad": sweep.tolerance, "joint_names": list(joint_names),
        "parameters": [{"name": p.name, "targets": list(p.targets), "distribution": p.distribution,
                        **{k: v for k, v in p.options.items()}} for p in sweep.parameters],
        "success": "completed and max_abs_error < tolerance_rad",
        "quantile_levels": list(QUANTILES), "units": UNITS, "controllers": per_controller,
    }


def _quantiles(values: Sequence[Any], rows: Any) -> dict[str, float | None]:
    data = np.array([values[i] for i in rows if values[i] is not None], dtype=float)
    data = data[np.isfinite(data)]
    if data.size == 0:
        return {f"q{round(100 * q):02d}": None for q in QUANTILES}
    levels = np.quantile(data, QUANTILES)
    return {f"q{round(100 * q):02d}": float(v) for q, v in zip(QUANTILES, levels, strict=True)}


RATE_HEADERS = ("controller", "samples", "succeeded", "inaccurate", "diverged", "failed", "failure_rate",
                "median_max|e|", "p95_max|e|")
"""Columns of the rates table, one word each (``awk``, ``cut`` and a data frame read them as they are)."""


def rates_rows(summary: Mapping[str, Any]) -> tuple[tuple[str, ...], list[list[str]], str]:
    """The rates table as headers, rows (text cells) and the legend saying what each column counts.

    Every run is counted once: succeeded + inaccurate + diverged + failed = samples, and the failure rate is
    the share of the samples that did not succeed.
    """
    rows = []
    for label, c in summary["controllers"].items():
        q = c["quantiles"]["max_abs_error"]
        rate = "n/a" if c["failure_rate"] is None else f"{100 * c['failure_rate']:.1f} %"
        inaccurate = c["completed"] - c["successes"]
        rows.append([label, str(c["samples"]), str(c["successes"]), str(inaccurate), str(c["diverged"]),
                     str(c["failed"]), rate, *("n/a" if q[k] is None else f"{q[k]:.3g}" for k in ("q50", "q95"))])
    tolerance = summary["tolerance_rad"]
    legend = (f"(each run is counted once: succeeded = completed with max |e| < {tolerance} rad over the metrics "
              f"window, inaccurate = completed with max |e| >= {tolerance} rad, diverged, failed = its sample could "
              "not be built or simulated; failure_rate = (inaccurate + diverged + failed) / samples; median and p95 "
              "of max |e| [rad] over the completed runs)")
    return RATE_HEADERS, rows, legend


def rates_table(summary: Mapping[str, Any]) -> str:
    """The rates table as plain text: per controller, how its runs ended, the failure rate and max ``|e|``.

    Aligned columns under one-word headers, no rule, then the legend (see :func:`rates_rows`).
    """
    headers, rows, legend = rates_rows(summary)
    widths = [max(len(r[i]) for r in [list(headers), *rows]) for i in range(len(headers))]
    lines = ["  ".join(cell.ljust(w) if i == 0 else cell.rjust(w) for i, (cell, w) in
                       enumerate(zip(row, widths, strict=True))).rstrip() for row in [list(headers), *rows]]
    return "\n".join([*lines, legend])
