"""Performance metrics of a SimulationResult, per joint, over a time window ``[start, end]`` [s].

Every function refuses a window that reaches past the blow-up of a diverged run (the log there is
truncated, so the number would describe a different window) unless ``allow_diverged=True``.

The chattering measures (:func:`torque_total_variation`, :func:`torque_high_frequency_share`,
:func:`torque_high_frequency_rms`) need the torque
at every control sample: they use the result's control-rate torques (``result.control_rate``, kept by the
simulator whatever ``log_every``); a result without them (built from a log alone) is measured on the log's own
grid, and :func:`torque_grid` (the ``"torque_grid"`` entry of :func:`summary`) says which. Definitions and
reasons: docs/metrics.md.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from scipy import signal as sps

from pinsmc.errors import InvalidParameterError, SimulationDivergedError
from pinsmc.simulation.result import SimulationResult

CHATTERING_CUTOFF = 10.0
"""Default cut-off [Hz] of :func:`torque_high_frequency_share`: about six times the fastest closed-loop bandwidth
of the shipped designs (lam = 10 rad/s = 1.6 Hz), so torque power above it does no tracking work (docs/metrics.md)."""


def _refuse_blow_up(result: SimulationResult, start: float, end: float, allow_diverged: bool) -> None:
    reaches_blow_up = result.t.size == 0 or end > result.t[-1]
    if not result.success and not allow_diverged and reaches_blow_up:
        raise SimulationDivergedError(
            f"window [{start}, {end}] s: {result.message}; pass allow_diverged=True to use the finite part")


def _window(result: SimulationResult, start: float, end: float, allow_diverged: bool) -> np.ndarray:
    _refuse_blow_up(result, start, end, allow_diverged)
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


def torque_grid(result: SimulationResult) -> Literal["control", "log"]:
    """Where the chattering measures read the torque: ``"control"`` (every control sample) or ``"log"``."""
    return "log" if result.control_rate is None else "control"


def _torque(result: SimulationResult, start: float, end: float, signal: str,
            allow_diverged: bool) -> tuple[np.ndarray, float]:
    """The torque samples ``signal`` in the window, on the control-rate grid when kept, and their period [s]."""
    if signal not in ("tau_cmd", "tau_applied"):
        raise InvalidParameterError(f"signal: expected 'tau_cmd' or 'tau_applied', received {signal!r}")
    control = result.control_rate
    if control is None:
        return getattr(result, signal)[_window(result, start, end, allow_diverged)], _sample_period(result)
    _refuse_blow_up(result, start, end, allow_diverged)
    mask = control.window(start, end)
    if not mask.any():
        raise InvalidParameterError(f"window [{start}, {end}] s: no control sample inside (the control-rate "
                                    f"torque covers [0, {control.t[-1] if control.t.size else 'n/a'}] s)")
    return getattr(control, signal)[mask], control.period


def torque_total_variation(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                           signal: str = "tau_cmd", allow_diverged: bool = False) -> np.ndarray:
    """Total variation ``sum_k |tau_k+1 - tau_k|`` per joint [N m] over every control sample: a measure of chattering.

    Args:
        signal: ``"tau_cmd"`` (the controller's output, default) or ``"tau_applied"``.
    """
    tau, _ = _torque(result, start, end, signal, allow_diverged)
    return np.abs(np.diff(tau, axis=0)).sum(axis=0)


def _high_frequency_power(result: SimulationResult, start: float, end: float, cutoff: float, signal: str,
                          allow_diverged: bool) -> tuple[np.ndarray, np.ndarray]:
    """Per joint, the torque's mean-square power [N^2 m^2] above ``cutoff`` [Hz] and in all.

    From the detrended (a straight line removed), Hann-windowed periodogram; both NaN for a window of
    fewer than 4 samples.
    """
    if not (np.isfinite(cutoff) and cutoff > 0):
        raise InvalidParameterError(f"cutoff: expected a positive frequency [Hz], received {cutoff!r}")
    tau, period = _torque(result, start, end, signal, allow_diverged)
    if tau.shape[0] < 4:  # no spectrum to speak of
        return np.full(tau.shape[1], np.nan), np.full(tau.shape[1], np.nan)
    frequency, density = sps.periodogram(tau, fs=1.0 / period, window="hann", detrend="linear", axis=0)
    resolution = frequency[1] - frequency[0]
    return density[frequency > cutoff].sum(axis=0) * resolution, density.sum(axis=0) * resolution


def torque_high_frequency_share(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                                cutoff: float = CHATTERING_CUTOFF, signal: str = "tau_cmd",
                                allow_diverged: bool = False) -> np.ndarray:
    """Share (0 to 1) of the torque's power above ``cutoff`` [Hz], per joint: a spectral measure of chattering.

    The torque over the window is detrended (a straight line removed) and Hann-windowed; its periodogram
    (``scipy.signal.periodogram``) is summed above ``cutoff`` and divided by its total. 0 for a torque with
    no power left after detrending (constant or linear), NaN (``None`` in :func:`summary`) for a window of fewer
    than 4 samples. Independent of the torque's scale, of ``log_every``
    and, for a sampled law, of how often the log keeps a sample.
    """
    above, total = _high_frequency_power(result, start, end, cutoff, signal, allow_diverged)
    return np.divide(above, total, out=np.where(np.isnan(total), np.nan, 0.0), where=total > 0)


def torque_high_frequency_rms(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                              cutoff: float = CHATTERING_CUTOFF, signal: str = "tau_cmd",
                              allow_diverged: bool = False) -> np.ndarray:
    """RMS [N m] of the torque's part above ``cutoff`` [Hz], per joint: the spectral measure's amplitude.

    The square root of the periodogram of :func:`torque_high_frequency_share` integrated above ``cutoff`` (a
    tone of amplitude ``A`` above it gives ``A / sqrt(2)``). Unlike the share it grows with the chattering's
    size, so the ratio of two controllers' values says how many times more one chatters; NaN for a window of
    fewer than 4 samples.
    """
    return np.sqrt(_high_frequency_power(result, start, end, cutoff, signal, allow_diverged)[0])


def torque_high_frequency_effort_share(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
                                       cutoff: float = CHATTERING_CUTOFF, signal: str = "tau_cmd",
                                       allow_diverged: bool = False) -> np.ndarray:
    """:func:`torque_high_frequency_rms` over each joint's saturation limit (``metadata["saturation_limit"]``) [-].

    0.05 is an RMS above ``cutoff`` [Hz] of 5 % of the joint's limit; NaN for a joint without a finite limit.
    """
    limit = np.asarray(result.metadata.get("saturation_limit", np.full(result.v.shape[1], np.inf)), dtype=float)
    rms = torque_high_frequency_rms(result, start, end, cutoff=cutoff, signal=signal, allow_diverged=allow_diverged)
    return np.where(np.isfinite(limit), rms / np.where(np.isfinite(limit), limit, 1.0), np.nan)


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
                  "torque_high_frequency_share": torque_high_frequency_share,
                  "torque_high_frequency_rms": torque_high_frequency_rms,
                  "time_in_saturation": time_in_saturation, "control_energy": control_energy}
"""The per-joint metrics over a window, by name (the keys of :func:`summary`)."""
UNITS = {"rms_error": "rad", "max_error": "rad", "torque_total_variation": "N m",
         "torque_high_frequency_share": f"1 (share of torque power above {CHATTERING_CUTOFF:g} Hz)",
         "torque_high_frequency_rms": f"N m (RMS of the torque above {CHATTERING_CUTOFF:g} Hz)",
         "time_in_saturation": "s", "control_energy": "N^2 m^2 s", "settling_time": "s"}
"""Unit of every metric."""


def has_samples(result: SimulationResult, start: float, end: float) -> bool:
    """Whether the log has a sample in ``[start, end]`` [s] (a run that diverged earlier has none)."""
    return bool(result.t.size) and bool(result.window(start, end).any())


def summary(result: SimulationResult, start: float = -np.inf, end: float = np.inf, *,
            allow_diverged: bool = False) -> dict[str, list[float | None] | str]:
    """Every metric of :data:`WINDOW_METRICS` at once, JSON-friendly (lists per joint), and ``"torque_grid"``.

    ``"torque_grid"`` is :func:`torque_grid`: ``"control"`` when the chattering measures used every control
    sample, ``"log"`` when they had only the log's own grid.
    """
    values: dict[str, list[float | None] | str] = {
        name: [float(x) if np.isfinite(x) else None
               for x in metric(result, start, end, allow_diverged=allow_diverged)]  # type: ignore[operator]
        for name, metric in WINDOW_METRICS.items()}
    values["torque_grid"] = torque_grid(result)
    return values


def _sample_period(result: SimulationResult) -> float:
    return float(result.t[1] - result.t[0]) if result.t.size > 1 else 0.0
