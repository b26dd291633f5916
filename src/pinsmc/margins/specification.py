"""The specification a law must meet at a severity: completed, tracking, not saturated, not chattering.

A run passes when all four hold over the scenario's metrics window ``[start, end]``:

1. it completed (did not diverge or fail);
2. ``max_j max_t |e_j(t)| <= tolerance`` [rad];
3. the saturated share ``max_j time_in_saturation_j / (end - start) <= saturated_share`` [1];
4. the torque's RMS above :data:`pinsmc.metrics.CHATTERING_CUTOFF` (10 Hz), per joint, ``<= high_frequency_rms``
   [N m] (default: :data:`HIGH_FREQUENCY_SHARE` of the joint's effort limit; not checked on a joint without one).

The metrics are :func:`pinsmc.metrics.summary`'s (docs/metrics.md).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.metrics import CHATTERING_CUTOFF

TOLERANCE = 0.05
"""Default largest tracking error over the window [rad] (about 3 degrees)."""
SATURATED_SHARE = 0.1
"""Default largest share of the window a joint's command may spend at its limit [1]."""
HIGH_FREQUENCY_SHARE = 0.05
"""Default bound of the torque's RMS above 10 Hz: this share of each joint's effort limit [1]."""


@dataclass(frozen=True)
class Judgement:
    """Whether a run met the specification, and if not, the first reason (``""`` when it passed)."""

    passed: bool
    reason: str = ""


@dataclass(frozen=True)
class Specification:
    """What a law must achieve at a severity (module docstring).

    Attributes:
        tolerance: largest ``|e|`` over the window [rad].
        saturated_share: largest share of the window a joint's command spends at the limit [1].
        high_frequency_rms: largest RMS of the torque above 10 Hz [N m], one number for every joint or one per
            joint; ``None``: :data:`HIGH_FREQUENCY_SHARE` of each joint's effort limit.
    """

    tolerance: float = TOLERANCE
    saturated_share: float = SATURATED_SHARE
    high_frequency_rms: float | tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if not (_number(self.tolerance) and self.tolerance > 0 and math.isfinite(self.tolerance)):
            raise InvalidParameterError(f"tolerance: expected a positive error [rad], received {echo(self.tolerance)}")
        if not (_number(self.saturated_share) and 0 <= self.saturated_share <= 1):
            raise InvalidParameterError(f"saturated_share: expected a share in [0, 1], received "
                                        f"{echo(self.saturated_share)}")
        bound = self.high_frequency_rms
        if bound is not None:
            values = list(bound) if isinstance(bound, list | tuple) else [bound]
            if not values or not all(_number(v) and v > 0 for v in values):
                raise InvalidParameterError(f"high_frequency_rms: expected a positive torque [N m] or one per joint, "
                                            f"received {echo(bound)}")
            if isinstance(bound, list):
                object.__setattr__(self, "high_frequency_rms", tuple(float(v) for v in bound))

    def high_frequency_bounds(self, effort_limit: np.ndarray) -> np.ndarray:
        """The bound of the torque's RMS above 10 Hz for each joint [N m] (``inf``: not checked)."""
        bound = self.high_frequency_rms
        if bound is None:
            return HIGH_FREQUENCY_SHARE * np.asarray(effort_limit, float)
        values = np.asarray(bound, float)
        if values.ndim == 1 and values.size != effort_limit.size:
            raise InvalidParameterError(f"high_frequency_rms: {values.size} bounds for {effort_limit.size} joints")
        return np.broadcast_to(values, effort_limit.shape).astype(float)

    def judge(self, row: Mapping[str, Any], window: Sequence[float], bounds: np.ndarray,
              joints: Sequence[str]) -> Judgement:
        """Judge one run's row (:func:`pinsmc.sweep.sample.result_row`) over ``window`` [s]."""
        if row["status"] != "completed":
            when = f" at {row['diverged_at']:.4g} s" if row.get("diverged_at") is not None else ""
            return Judgement(False, f"{row['status']}{when}")
        values = row["metrics"]
        if values is None:
            return Judgement(False, "no logged sample in the window")
        errors = values["max_error"]
        worst = _worst(errors)
        if worst is None or errors[worst] is None or errors[worst] > self.tolerance:
            shown = "n/a" if worst is None or errors[worst] is None else f"{errors[worst]:.3g} rad"
            return Judgement(False, f"max |e| {shown} > {self.tolerance:g} rad ({_joint(joints, worst)})")
        length = float(window[1]) - float(window[0])
        saturated = values["time_in_saturation"]
        worst = _worst(saturated)
        if worst is not None and saturated[worst] is not None and saturated[worst] > self.saturated_share * length:
            return Judgement(False, f"saturated {saturated[worst] / length:.0%} of the window > "
                             f"{self.saturated_share:.0%} ({_joint(joints, worst)})")
        rms = values["torque_high_frequency_rms"]
        for j, (value, bound) in enumerate(zip(rms, bounds, strict=True)):
            if math.isfinite(bound) and (value is None or value > bound):
                shown = "n/a (fewer than 4 control samples)" if value is None else f"{value:.3g} N m"
                return Judgement(False, f"torque RMS above {CHATTERING_CUTOFF:g} Hz {shown} > {bound:.3g} N m "
                                 f"({_joint(joints, j)})")
        return Judgement(True)

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly."""
        bound = self.high_frequency_rms
        return {"tolerance_rad": self.tolerance, "saturated_share": self.saturated_share,
                "high_frequency_rms_nm": list(bound) if isinstance(bound, tuple) else bound,
                "high_frequency_cutoff_hz": CHATTERING_CUTOFF}


def _number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _worst(values: Sequence[float | None]) -> int | None:
    """The index of the largest value (a None, an unmeasured joint, counts as the largest)."""
    if not values:
        return None
    for j, value in enumerate(values):
        if value is None:
            return j
    return int(np.argmax(np.asarray(values, float)))


def _joint(joints: Sequence[str], index: int | None) -> str:
    return joints[index] if index is not None and index < len(joints) else "?"
