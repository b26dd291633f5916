"""Sliding-mode control with unknown control direction by switching and a monitoring function.

After Yan, Hsu, Costa & Lizarralde (Automatica 44(4), 2008) for the switching scheme and Oliveira,
Peixoto & Hsu (IEEE TAC 55(4), 2010) for sliding-mode control of multivariable plants with unknown
control direction; one monitoring function per joint for a diagonal ``B``. Equations, the Lyapunov
argument and our choices [C]: docs/unknown_direction.md.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.unknown_direction import DesignedDirectionLaw, check_signs
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel


class MonitorStep(NamedTuple):
    """One sample of the monitoring rule, per joint."""

    switched: np.ndarray
    """Boolean: ``|s_i|`` reached the monitoring function, ``d_i`` flips now."""
    threshold: np.ndarray
    """The monitoring function ``phi_k(t) = m + c_k`` before the switch [rad/s]."""


def monitoring_threshold(decaying: np.ndarray, switches: np.ndarray, offset: np.ndarray,
                         growth: float) -> np.ndarray:
    """``phi_k(t) = |s(t_k)| exp(-a (t - t_k)) + c_k`` with ``c_k = offset growth^k`` [rad/s].

    ``decaying`` is the first term (its current value), ``switches`` the count ``k`` per joint.
    """
    return decaying + offset * growth ** switches


def monitor(abs_s: np.ndarray, decaying: np.ndarray, switches: np.ndarray, offset: np.ndarray,
            growth: float) -> MonitorStep:
    """Which joint switches at this sample: of those with ``|s_i| >= phi_k``, the one furthest past it [C]."""
    threshold = monitoring_threshold(decaying, switches, offset, growth)
    ratio = abs_s / threshold
    switched = np.zeros(abs_s.shape, dtype=bool)
    worst = int(np.argmax(ratio))
    switched[worst] = ratio[worst] >= 1.0
    return MonitorStep(switched, threshold)


def advance_monitor(step: MonitorStep, abs_s: np.ndarray, decaying: np.ndarray, switches: np.ndarray,
                    decay: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The decaying term and the switch count one sample of ``dt`` [s] later.

    On a switch at ``t_k`` the decaying term restarts from ``|s(t_k)|``; it then decays as
    ``exp(-decay (t - t_k))``.
    """
    restarted = np.where(step.switched, abs_s, np.maximum(decaying, abs_s) if step.switched.any() else decaying)
    return restarted * np.exp(-decay * dt), switches + step.switched


@register
class MonitoringSMC(DesignedDirectionLaw):
    """Sliding-mode control with unknown control direction: switching by a monitoring function per joint.

    ::

        tau = diag(d) u,   u = rnea(q, q', a)   with a the designed law (pinsmc.controllers.unknown_direction)
        phi_k(t) = |s_i(t_k)| exp(-decay (t - t_k)) + c_k,   c_k = offset growth^k        on [t_k, t_k+1)
        t_k+1 = the first sample with |s_i| >= phi_k(t):  d_i -> -d_i, k -> k + 1, xi_i -> 0

    The switch is decided at the sample where ``|s_i|`` reaches the function and acts at that sample
    (no extra delay). With a right ``d_i`` and ``decay`` below the closed loop's rate, ``|s_i|`` stays
    below ``phi_k``; with a wrong one the loop is unstable on that joint and ``|s_i|`` meets the function
    in finite time; since ``c_k`` grows without bound the number of switches is finite
    (docs/unknown_direction.md). A discrete-time law (``continuous = False``).

    Logged: ``s`` [rad/s], ``direction`` (+1/-1), ``threshold`` (the monitoring function) [rad/s] and
    ``switches`` (the count ``k``).

    Args:
        robot: the nominal model.
        dt: the control period [s] the default gains are designed for.
        lam, k_s, k_i, switching_gain, boundary_layer, integral_limit: the designed law
            (:class:`~pinsmc.controllers.unknown_direction.DesignedDirectionLaw`).
        decay: ``a`` of the monitoring function [1/s], positive, below the closed loop's rate (default: a
            quarter of the designed rate ``omega``) [C].
        offset: ``c_0`` [rad/s], positive (default: ``omega / 2`` times a 0.01 rad tolerance) [C].
        growth: ``c_k+1 / c_k``, greater than 1.
        direction0: the initial estimate of ``sign(B_ii)``, +1 or -1 per joint.
    """

    name = "monitoring_smc"
    continuous = False

    def __init__(self, robot: RobotModel, *, dt: float = 1e-3, lam: object = None, k_s: object = None,
                 k_i: object = None, switching_gain: object = None, boundary_layer: object = None,
                 integral_limit: object = None, decay: object = None, offset: object = None, growth: float = 2.0,
                 direction0: object = 1.0) -> None:
        super().__init__(robot, dt=dt, lam=lam, k_s=k_s, k_i=k_i, switching_gain=switching_gain,
                         boundary_layer=boundary_layer, integral_limit=integral_limit)
        n = self.nv
        rate = self._designed["rate"]
        self.decay = check_vector("decay", rate / 4.0 if decay is None else decay, n, positive=True)
        self.offset = check_vector("offset", self._designed["offset"] if offset is None else offset, n,
                                   positive=True)
        self.growth = check_number("growth", growth)
        if not (self.growth > 1.0 and math.isfinite(self.growth)):
            raise InvalidParameterError(f"growth: expected a factor greater than 1, received {growth!r}")
        self.direction0 = check_signs("direction0", direction0, n)
        self._parts = [slice(i * n, (i + 1) * n) for i in range(4)]

    def state_layout(self) -> dict[str, int]:
        n = self.nv
        return {"xi": n, "held_direction": n, "monitor": n, "switch_count": n}

    def initial_state(self) -> np.ndarray:
        z = np.zeros(4 * self.nv)
        z[self._parts[1]] = self.direction0
        return z  # the decaying term starts at |s(0)| = 0 in effect: phi_0 = c_0

    def _decide(self, x: ControlInput, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, MonitorStep, np.ndarray]:
        xi, direction, decaying, switches = (z[part] for part in self._parts)
        _, de, s = self.surface(x)
        step = monitor(np.abs(s), decaying, switches, self.offset, self.growth)
        direction = np.where(step.switched, -direction, direction)
        xi = np.where(step.switched, 0.0, xi)
        return s, de, step, np.concatenate([xi, direction])

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        s, de, step, now = self._decide(x, z)
        n = self.nv
        xi, direction = now[:n], now[n:]
        tau = direction * self.command(x, de, s, xi)
        derivative = np.concatenate([self.integral_rate(s, xi), np.zeros(3 * n)])
        signals = NO_SIGNALS
        if log:
            signals = {"s": s, "direction": direction, "threshold": step.threshold,
                       "switches": z[self._parts[3]] + step.switched}
        return ControlOutput(tau, derivative, signals)

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        s, _, step, now = self._decide(x, z)
        n = self.nv
        xi = self.clamp_integral(now[:n] + dt * output.state_derivative[:n])
        decaying, switches = advance_monitor(step, np.abs(s), z[self._parts[2]], z[self._parts[3]],
                                             self.decay, dt)
        return np.concatenate([xi, now[n:], decaying, switches])
