"""The memory a run will need, estimated before anything is allocated, and the limit it must stay under.

The simulator holds the time grid and the reference (position, velocity, acceleration) at every control
sample (every half step in continuous mode) and the commanded and applied torque at every control sample
(every step in continuous mode), whatever ``log_every``; it logs ``nq + 4 nv`` numbers plus the controller's
signals per logged row; the result copies the logged rows and the torques once more. A run whose estimate exceeds
:data:`MAX_RUN_BYTES` is refused with a message saying what to change.
"""

from __future__ import annotations

from dataclasses import dataclass

from pinsmc.errors import SettingsError

MAX_RUN_BYTES = 2 << 30
"""Largest estimated memory of one run [bytes] (2 GiB)."""
_FLOAT = 8  # bytes per logged number
_SIGNALS_PER_JOINT = 4  # controller signals per joint (sliding variable, estimates ...): a generous guess


@dataclass(frozen=True)
class RunSize:
    """Sizes of one run: grid points, logged rows and the estimated memory [bytes]."""

    grid_points: int
    rows: int
    grid_bytes: int
    log_bytes: int

    @property
    def total_bytes(self) -> int:
        return self.grid_bytes + self.log_bytes


def run_size(duration: float, dt: float, period: float, mode: str, log_every: int, nq: int, nv: int) -> RunSize:
    """Estimate the memory of a run of ``duration`` [s] at plant step ``dt`` and control period ``period`` [s]."""
    grid = duration / period + 1 if mode == "sampled" else 2 * duration / dt + 1
    rows = (duration / period if mode == "sampled" else duration / dt) / log_every + 1
    control = duration / period + 1 if mode == "sampled" else duration / dt + 1
    grid_bytes = _FLOAT * (grid * (1 + 3 * nv) + control * 2 * nv) * 2  # times, reference, control-rate torques
    log_bytes = _FLOAT * rows * (1 + 3 * nv + nq + (7 + _SIGNALS_PER_JOINT) * nv) * 2  # log, then the result
    return RunSize(int(min(grid, 2**62)), int(min(rows, 2**62)), int(min(grid_bytes, 2**62)),
                   int(min(log_bytes, 2**62)))


def check_run_size(duration: float, dt: float, period: float, mode: str, log_every: int, nq: int,
                   nv: int, limit: int = MAX_RUN_BYTES) -> RunSize:
    """Raise SettingsError (key ``duration``, naming dt or period and log_every) when the run needs over ``limit``.

    Also refuses (key ``log_every``) a ``log_every`` larger than the run's control samples (steps in continuous
    mode): its log would hold the initial sample only, and every metric would be measured on that one row.
    """
    samples = round(duration / (period if mode == "sampled" else dt))
    if log_every > samples:
        raise SettingsError(f"{log_every} would log only the initial sample of a run of {samples} "
                            f"{'control samples' if mode == 'sampled' else 'steps'}; expected at most {samples}",
                            key="log_every")
    size = run_size(duration, dt, period, mode, log_every, nq, nv)
    if size.total_bytes <= limit:
        return size
    which = "period" if mode == "sampled" and period != dt else "dt"
    period = period if mode == "sampled" else dt
    advice = f"shorten the duration or lengthen {which} (the control and logging rate)"
    if size.grid_bytes <= limit / 2:
        needed = log_every * size.log_bytes / (limit - size.grid_bytes)
        advice += f", or log fewer samples: log_every = {int(needed) + 1} or more (now {log_every})"
    else:
        advice += ("; log_every does not help here: the reference is held at every "
                   f"{'control sample' if mode == 'sampled' else 'half step'}")
    raise SettingsError(
        f"{duration:g} s at {which} = {period:g} s is {size.grid_points - 1:.3g} steps; the run would need "
        f"about {_gib(size.total_bytes)} of memory, over the limit of {_gib(limit)}: {advice}", key="duration")


def _gib(count: int) -> str:
    return f"{count / 2**30:.3g} GiB" if count >= 2**30 else f"{count / 2**20:.3g} MiB"
