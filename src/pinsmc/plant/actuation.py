"""The actuation chain: computation delay, torque rate limit and first-order actuator lag (their parameters).

Per control sample ``k`` (period ``T`` [s]) the controller's command ``tau_cmd_k`` passes, in this order:

1. **computation delay** of ``d`` samples: ``u_k = tau_cmd_{max(k - d, 0)}`` (a :class:`DelayLine`);
2. **rate limit** ``r`` [N m/s] per joint: ``w_k = w_{k-1} + clip(u_k - w_{k-1}, -r T, r T)``, ``w_{-1} = u_0``;
3. **first-order lag** of bandwidth ``f`` [Hz] (``omega = 2 pi f``): ``y' = omega (w_k - y)`` over
   ``[t_k, t_k + T)`` with ``w_k`` held, solved exactly: ``y(t) = w_k + (y_k - w_k) exp(-omega (t - t_k))``,
   evaluated at every integrator stage time ``t``; ``y_{k+1} = w_k + (y_k - w_k) exp(-omega T)``,
   ``y_0 = w_0``.

``y(t)`` (``w_k`` without a lag) then enters the plant's effects (dead zone, saturation, wiring, ...). The
chain starts in steady state at the first command. Its per-run state lives in :class:`pinsmc.plant.drive.Drive`.
"""

from __future__ import annotations

import math

import numpy as np

from pinsmc.errors import InvalidParameterError, SettingsError, echo
from pinsmc.model import RobotModel
from pinsmc.plant.effect import positive_per_joint

_WHOLE = 1e-9  # relative slack of "a whole number of periods"


class Actuation:
    """The actuation chain's parameters; the default (no delay, no rate limit, no lag) is the ideal actuator.

    Args:
        delay_samples: computation delay [samples], a whole number >= 0.
        delay_time: computation delay [s], a whole number of control periods (added to ``delay_samples``; a
            delay between samples is refused when the run starts).
        rate_limit: largest torque rate per joint [N m/s] (scalar, array or ``{joint: value}``; ``inf``: none).
        bandwidth: first-order actuator bandwidth per joint [Hz] (finite, positive), or None for no lag.
    """

    def __init__(self, delay_samples: int = 0, delay_time: float = 0.0, rate_limit: object = math.inf,
                 bandwidth: object = None) -> None:
        if isinstance(delay_samples, bool) or not isinstance(delay_samples, int | np.integer) or delay_samples < 0:
            raise InvalidParameterError(f"Actuation.delay_samples: expected a whole number of samples >= 0, "
                                        f"received {echo(delay_samples)}")
        if isinstance(delay_time, bool) or not isinstance(delay_time, int | float) or not (
                math.isfinite(delay_time) and delay_time >= 0):
            raise InvalidParameterError(f"Actuation.delay_time: expected a finite time >= 0 [s], received "
                                        f"{echo(delay_time)}")
        self.delay_samples = int(delay_samples)
        self.delay_time = float(delay_time)
        self.rate_limit = rate_limit
        self.bandwidth = bandwidth

    def bind(self, robot: RobotModel) -> Actuation:
        """A copy with its per-joint parameters checked and resolved for ``robot`` (shapes ``(nv,)``)."""
        bound = Actuation(self.delay_samples, self.delay_time)
        bound.rate_limit = positive_per_joint(robot, "Actuation.rate_limit", self.rate_limit,
                                              "rates [N m/s] (inf: none)", math.inf, infinite=True)
        if self.bandwidth is not None:
            bound.bandwidth = positive_per_joint(robot, "Actuation.bandwidth", self.bandwidth,
                                                 "finite bandwidths [Hz]")
        return bound

    @property
    def is_ideal(self) -> bool:
        """True when the chain changes nothing (no delay, no rate limit, no lag)."""
        rate = np.asarray(self.rate_limit, dtype=float)
        return (self.delay_samples == 0 and self.delay_time == 0.0 and bool(np.all(np.isinf(rate)))
                and self.bandwidth is None)

    @property
    def rate_limited(self) -> bool:
        """True when some joint's rate is limited."""
        return not bool(np.all(np.isinf(np.asarray(self.rate_limit, dtype=float))))

    def delay(self, period: float) -> int:
        """The whole computation delay [samples] at control period ``period`` [s]; SettingsError if fractional."""
        periods = self.delay_time / period
        if abs(periods - round(periods)) > _WHOLE * max(1.0, periods):
            raise SettingsError(f"Actuation.delay_time = {self.delay_time:g} s is {periods:.6g} control periods of "
                                f"{period:g} s: the sampled loop delays the command by whole samples only; give a "
                                "multiple of the period (or delay_samples)", key="actuation.delay_time")
        return self.delay_samples + round(periods)

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description."""
        def plain(value: object) -> object:
            return value.tolist() if isinstance(value, np.ndarray) else value
        return {"delay_samples": self.delay_samples, "delay_time": self.delay_time,
                "rate_limit": plain(self.rate_limit), "bandwidth": plain(self.bandwidth)}

    def __repr__(self) -> str:
        return f"Actuation({', '.join(f'{k}={v!r}' for k, v in self.describe().items())})"
