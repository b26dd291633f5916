"""Drive: one run's actuation chain (:mod:`pinsmc.plant.actuation`) in front of the plant, with its named state."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.plant.actuation import Actuation
from pinsmc.plant.delay_line import DelayLine
from pinsmc.plant.plant import HeldCommand, Plant


class Drive:
    """The plant under a sampled command passed through its actuation chain, sample after sample.

    State (named, per run): ``commands`` (the computation delay's :class:`DelayLine`), ``rate_output``
    (``w_{k-1}`` [N m], None before the first sample) and ``lag_output`` (``y_k`` [N m], None before the first
    sample). Call :meth:`hold` once per sample, in order.

    Args:
        plant: the plant; its ``actuation`` is the chain.
        period: the control period ``T`` [s].
    """

    def __init__(self, plant: Plant, period: float) -> None:
        actuation: Actuation = plant.actuation
        self.plant, self.period = plant, period
        self.commands = DelayLine(actuation.delay(period))
        self.rate_output: np.ndarray | None = None
        self.lag_output: np.ndarray | None = None
        self._step = np.asarray(actuation.rate_limit, dtype=float) * period if actuation.rate_limited else None
        self._omega = None if actuation.bandwidth is None else 2.0 * math.pi * np.asarray(actuation.bandwidth)
        self._decay = None if self._omega is None else np.exp(-self._omega * period)  # exp(-omega T)
        self._schedule = plant.hold_schedule()

    def hold(self, t0: float, t1: float, q: np.ndarray, v: np.ndarray, tau_cmd: np.ndarray) -> HeldCommand:
        """The plant over ``[t0, t1)`` under the command ``tau_cmd`` [N m] of this sample (see the module)."""
        u = self.commands.push(tau_cmd)
        step = self._step
        if step is not None:
            w_prev = self.rate_output
            u = u.copy() if w_prev is None else w_prev + np.minimum(np.maximum(u - w_prev, -step), step)
            self.rate_output = u
        omega = self._omega
        if omega is None:
            return self._schedule.hold(t0, t1, q, v, u)
        y0 = u if self.lag_output is None else self.lag_output
        self.lag_output = u + (y0 - u) * self._decay
        plant = self.plant
        gap = y0 - u

        def acceleration(t: float, q_: np.ndarray, v_: np.ndarray) -> np.ndarray:
            return plant.acceleration(t, q_, v_, u + gap * np.exp(-omega * (t - t0)))

        return HeldCommand(acceleration, plant.actuator_torque(t0, q, v, y0))
