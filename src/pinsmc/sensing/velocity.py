"""Velocity estimation from the measured positions.

The contract, the true velocity, a backward difference and a first-order filter of it (Levant's differentiator
is :mod:`pinsmc.sensing.levant`).

Every estimator sees, at each control sample ``k`` (period ``T`` [s]), the measured position ``p_k`` [rad] and
the measured velocity ``w_k`` [rad/s] (the true velocity with the chain's noise and delay), and starts from the
first sample's ``p_0``, ``w_0``: a drive that starts from a known state.
"""

from __future__ import annotations

import copy
import math
from abc import ABC, abstractmethod

import numpy as np

from pinsmc.model import RobotModel
from pinsmc.plant.effect import positive_per_joint
from pinsmc.sensing.window import Windowed


class Estimate(ABC):
    """One run of an estimator: its named state, advanced by :meth:`__call__` once per sample, in order."""

    @abstractmethod
    def __call__(self, position: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """The velocity estimate [rad/s] at this sample from the measured ``position`` and ``velocity``."""


class VelocityEstimator(Windowed):
    """How the controller's side gets ``q'``; while inactive the controller reads the measured velocity."""

    name: str = ""

    def bind(self, robot: RobotModel) -> VelocityEstimator:
        """A copy with its per-joint parameters resolved for ``robot`` (default: nothing to resolve)."""
        return copy.copy(self)

    @abstractmethod
    def run(self, position: np.ndarray, velocity: np.ndarray, period: float) -> Estimate:
        """A run from the first sample's measured ``position`` [rad] and ``velocity`` [rad/s], every ``period`` [s]."""

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description."""
        params = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()
                  if k not in ("start", "end") and not k.startswith("_")}
        return {"type": type(self).__name__, **params, **self.window()}


class TrueVelocity(VelocityEstimator):
    """``v_hat_k = w_k``: the measured velocity itself (a velocity sensor; with no noise nor delay, the true one)."""

    name = "true"

    def run(self, position, velocity, period):
        return _Passthrough()


class _Passthrough(Estimate):
    def __call__(self, position, velocity):
        return velocity


class BackwardDifference(VelocityEstimator):
    """``v_hat_k = (p_k - p_{k-1}) / T`` with ``p_{-1} = p_0 - T w_0``.

    With a quantiser of resolution ``Delta`` the estimate moves in steps of ``Delta / T`` (a 16-bit encoder at
    1 kHz: ``2 pi / 2**16 / 1e-3 = 0.096 rad/s``), and its error is at most ``Delta / T + T max|q''| / 2``.
    """

    name = "backward_difference"

    def run(self, position, velocity, period):
        return _Difference(position - period * velocity, 1.0 / period)


class _Difference(Estimate):
    def __init__(self, previous_position: np.ndarray, rate: float) -> None:
        self.previous_position = previous_position.copy()
        self.rate = rate  # 1 / T [1/s]

    def __call__(self, position, velocity):
        estimate = (position - self.previous_position) * self.rate
        self.previous_position = position.copy()
        return estimate


class FirstOrderFilter(VelocityEstimator):
    """The backward difference through a first-order low-pass of time constant ``time_constant`` [s].

    ``v_hat_k = v_hat_{k-1} + a (d_k - v_hat_{k-1})``, ``a = 1 - exp(-T / time_constant)``, ``d_k`` the backward
    difference, ``v_hat_{-1} = w_0``: the exact discretisation of ``tau y' = d - y`` with ``d`` held over each
    period. It divides the quantisation steps by about ``time_constant / T`` and adds a lag of about
    ``time_constant``.
    """

    name = "first_order"

    def __init__(self, time_constant: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.time_constant = time_constant

    def bind(self, robot):
        bound = copy.copy(self)
        bound.time_constant = positive_per_joint(robot, "FirstOrderFilter.time_constant", self.time_constant,
                                                 "times [s]")
        return bound

    def run(self, position, velocity, period):
        gain = 1.0 - np.exp(-period / np.asarray(self.time_constant, dtype=float))
        return _Filtered(_Difference(position - period * velocity, 1.0 / period), velocity, gain)


class _Filtered(Estimate):
    def __init__(self, difference: _Difference, velocity: np.ndarray, gain: np.ndarray) -> None:
        self.difference = difference
        self.filtered = velocity.copy()
        self.gain = gain  # a = 1 - exp(-T / time_constant) [-]

    def __call__(self, position, velocity):
        self.filtered = self.filtered + self.gain * (self.difference(position, velocity) - self.filtered)
        return self.filtered
