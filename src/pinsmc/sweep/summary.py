"""The summary of a sweep: per controller, outcome counts, the success rate and metric quantiles.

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


def rates_table(summary: Mapping[str, Any]) -> str:
    """A fixed-width table: per controller, counts, success rate and the median / 95 % max ``|e|``."""
    header = (f"{'controller':<16}{'samples':>8}{'completed':>10}{'diverged':>9}{'failed':>7}{'success':>9}"
              f"{'failure rate':>13}{'median max|e|':>15}{'p95 max|e|':>12}")
    lines = [header, "-" * len(header)]
    for label, c in summary["controllers"].items():
        q = c["quantiles"]["max_abs_error"]
        median = "n/a" if q["q50"] is None else f"{q['q50']:.3g}"
        p95 = "n/a" if q["q95"] is None else f"{q['q95']:.3g}"
        rate = "n/a" if c["failure_rate"] is None else f"{100 * c['failure_rate']:.1f} %"
        lines.append(f"{label:<16}{c['samples']:>8}{c['completed']:>10}{c['diverged']:>9}{c['failed']:>7}"
                     f"{c['successes']:>9}{rate:>13}{median:>15}{p95:>12}")
    lines.append(f"(success: completed and max |e| < {summary['tolerance_rad']} rad over the metrics window; "
                 "errors in rad)")
    return "\n".join(lines)
