"""Performance metrics of a SimulationResult, per joint, over a time window ``[start, end]`` [s].

Every function refuses a window that reaches past the blow-up of a diverged run (the log there is
truncated, so the number would describe a different window) unless ``allow_diverged=True``.
"""

from __future__ import annotations

import numpy as np

from pinsmc.errors import InvalidParameterError, SimulationDivergedError
from pinsmc.simulation.result import SimulationResult


def _window(result: SimulationResult, start: float, end: float, allow_diverged: bool) -> np.ndarray:
    reaches_blow_up = result.t.size == 0 or end > result.t[-1]
    if not result.success and not allow_diverged and reaches_blow_up:
        raise SimulationDivergedError(
            f"window [{start}, {end}] s: {result.message}; pass allow_diverged=True to use the finite part")
    mask = result.window(start, end)
    if not mask.any():
        raise InvalidParameterError(f"window [{start}, {end}] s: no logged sample inside "
                                    f"(log covers [{result.t[0] if result.t.size else 'n/a'}, "
                                    f"{result.t[-1] if result.t.size else 'n/a'}] s)")
    return mask


def rms_error(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
              allow_diverged: bool = False) -> np.ndarray:
    """Root-mean-square tracking error per joint [rad]."""
    e = result.error[_window(result, start, end, allow_diverged)]
    return np.sqrt(np.mean(e * e, axis=0))


def max_error(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
              allow_diverged: bool = False) -> np.ndarray:
    """Largest absolute tracking error per joint [rad]."""
    return np.abs(result.error[_window(result, start, end, allow_diverged)]).max(axis=0)


def settling_time(result: SimulationResult, tolerance: float, *, allow_diverged: bool = False) -> np.ndarray:
    """Per joint, the first time [s] after which ``|e|`` stays below ``tolerance`` [rad] to the end.

    ``inf`` for a joint that is still outside the band at the end of the log.
    """
    _window(result, -np.inf, np.inf, allow_diverged)
    outside = np.abs(result.error) >= tolerance
    times = np.full(outside.shape[1], np.inf)
    for j in range(outside.shape[1]):
        idx = np.flatnonzero(outside[:, j])
        if idx.size == 0:
            times[j] = result.t[0]
        elif idx[-1] < result.t.size - 1:
            times[j] = result.t[idx[-1] + 1]
    return times


def torque_total_variation(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                           signal: str = "tau_cmd", allow_diverged: bool = False) -> np.ndarray:
    """Total variation ``sum_k |tau_k+1 - tau_k|`` per joint [N m]: a measure of chattering.

    Args:
        signal: ``"tau_cmd"`` (the controller's output, default) or ``"tau_applied"``.
    """
    if signal not in ("tau_cmd", "tau_applied"):
        raise InvalidParameterError(f"signal: expected 'tau_cmd' or 'tau_applied', received {signal!r}")
    tau = getattr(result, signal)[_window(result, start, end, allow_diverged)]
    return np.abs(np.diff(tau, axis=0)).sum(axis=0)


def time_in_saturation(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                       limit: np.ndarray | None = None, allow_diverged: bool = False) -> np.ndarray:
    """Time [s] per joint during which the command reached the saturation limit [N m].

    ``limit`` defaults to the plant's saturation limit recorded in the result.
    """
    mask = _window(result, start, end, allow_diverged)
    bound = result.saturation_limit if limit is None else np.broadcast_to(np.asarray(limit, float),
                                                                          (result.tau_cmd.shape[1],))
    saturated = np.abs(result.tau_cmd[mask]) >= bound
    return saturated.sum(axis=0) * _sample_period(result)


def control_energy(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                   allow_diverged: bool = False) -> np.ndarray:
    """Control effort ``integral tau_cmd^2 dt`` per joint [N^2 m^2 s] (rectangle rule, zero-order hold)."""
    tau = result.tau_cmd[_window(result, start, end, allow_diverged)]
    return (tau * tau).sum(axis=0) * _sample_period(result)


WINDOW_METRICS = {"rms_error": rms_error, "max_error": max_error, "torque_total_variation": torque_total_variation,
                  "time_in_saturation": time_in_saturation, "control_energy": control_energy}
"""The per-joint metrics over a window, by name (the keys of :func:`summary`)."""
UNITS = {"rms_error": "rad", "max_error": "rad", "torque_total_variation": "N m", "time_in_saturation": "s",
         "control_energy": "N^2 m^2 s", "settling_time": "s"}
"""Unit of every metric."""


def has_samples(result: SimulationResult, start: float, end: float) -> bool:
    """Whether the log has a sample in ``[start, end]`` [s] (a run that diverged earlier has none)."""
    return bool(result.t.size) and bool(result.window(start, end).any())


def summary(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
            allow_diverged: bool = False) -> dict[str, list[float]]:
    """Every metric of :data:`WINDOW_METRICS` at once, JSON-friendly (lists per joint)."""
    return {name: metric(result, start, end, allow_diverged=allow_diverged).tolist()  # type: ignore[operator]
            for name, metric in WINDOW_METRICS.items()}


def _sample_period(result: SimulationResult) -> float:
    return float(result.t[1] - result.t[0]) if result.t.size > 1 else 0.0
