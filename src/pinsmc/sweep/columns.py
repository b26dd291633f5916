"""The fixed columns of a sweep's rows (:mod:`pinsmc.sweep.rows`): names a sweep parameter may not take, and units."""

from __future__ import annotations

from pinsmc.metrics import UNITS as METRIC_UNITS
from pinsmc.metrics import WINDOW_METRICS

METRICS = tuple(WINDOW_METRICS)
"""The per-joint metric columns (``<metric>.<joint>``), measured over the scenario's metrics window."""
RESERVED = ("sample", "controller", "status", "success", "message", "diverged_at", "max_abs_error")
"""The columns every row has besides the parameters and the metrics."""
UNITS = {"diverged_at": "s", "max_abs_error": "rad", **{name: METRIC_UNITS[name] for name in METRICS}}
"""Unit of each column that has one."""
