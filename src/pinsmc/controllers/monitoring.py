"""Sliding-mode control with unknown control direction by switching and a monitoring function.

After Yan, Hsu, Costa & Lizarralde (Automatica 44(4), 2008) for the switching scheme and Oliveira,
Peixoto & Hsu (IEEE TAC 55(4), 2010) for sliding-mode control of multivariable plants with unknown
control direction; one monitoring function per joint for a diagonal ``B``. Equations, the Lyapunov
argument and our choices [C]: docs/unknown_direction.md.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, Controller, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.unknown_direction import LAW_PARAMETERS, DesignedDirectionLaw, check_signs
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
    worst = int(ratio.argmax())
    switched[worst] = ratio[worst] >= 1.0
    return MonitorStep(switched, threshold)


def restart_monitor(step: MonitorStep, abs_s: np.ndarray, decaying: np.ndarray,
                    switches: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The decaying term and the switch count right after the instant of ``step`` (the jump map).

    On a switch at ``t_k`` the switching joint's decaying term restarts from ``|s(t_k)|``, and every other
    joint's from ``max(its value, |s_j(t_k)|)`` [C]; without a switch nothing changes. Between instants the
    term decays as ``exp(-decay (t - t_k))`` (the flow).
    """
    if not step.switched.any():
        return decaying, switches
    return np.where(step.switched, abs_s, np.maximum(decaying, abs_s)), switches + step.switched


@register
class MonitoringSMC(DesignedDirectionLaw):
    """Sliding-mode control with unknown control direction: switching by a monitoring function per joint.

    ::

        tau = diag(d) u,   u = rnea(q, q', a)   with a the designed law (pinsmc.controllers.unknown_direction)
        phi_k(t) = |s_i(t_k)| exp(-decay (t - t_k)) + c_k,   c_k = offset growth^k        on [t_k, t_k+1)
        t_k+1 = the first instant with |s_i| >= phi_k(t): d_i -> -d_i, k -> k + 1, xi_i -> 0

    At most one joint switches per instant (the one furthest past its function), and a switch restarts the
    other joints' decaying terms at ``max(value, |s_j|)``: the kick a switch gives the coupled joints is not
    taken for evidence [C]. A hybrid law: ``xi' = s`` and the decaying term's ``m' = -decay m`` flow, the
    switch is the jump map (:meth:`jump`), checked at every sample (sampled mode) or at the end of every
    integration step (continuous mode), and acts at the instant that decides it. With a right
    ``d_i`` and ``decay`` below the closed loop's rate, ``|s_i|`` stays below ``phi_k``; with a wrong one
    that joint's loop is unstable and ``|s_i|`` meets the function in finite time; since ``c_k`` grows
    without bound the number of switches is finite (docs/unknown_direction.md). Only a designed form (the
    papers have no such law).

    Measured (tests/test_unknown_direction.py, the robot matrix of docs/design.md plus a wiring, 1 kHz, 10 s):
    the 3-link arm's 8 wirings at friction x1, x1.5, x2 and 12 seeded random wirings each of the UR5 and the
    Panda: every case completes, max |e| over 6-10 s <= 0.02 rad, ``direction`` = B from 0.1 s on. Continuous
    mode (RK4 at 1 ms, the 3-link arm's 8 wirings at friction x1, x1.5, x2): max |e| <= 6.5e-4 rad,
    ``direction`` = B from 0.037 s on.

    Logged: ``s`` [rad/s], ``direction`` (+1/-1), ``threshold`` (the monitoring function right after the
    instant's jump) [rad/s] and ``switches`` (the count ``k``).

    Args:
        robot: the nominal model.
        form: ``"designed"`` (the only form).
        lam, k, integral_gain, eta, boundary_layer, integral_limit: the designed law
            (:class:`~pinsmc.controllers.unknown_direction.DesignedDirectionLaw`).
        decay: ``a`` of the monitoring function [1/s], positive, below the closed loop's rate.
        offset: ``c_0`` [rad/s], positive.
        growth: ``c_k+1 / c_k``, greater than 1.
        direction0: the initial estimate of ``sign(B_ii)``, +1 or -1 per joint (default +1).

    Gains left out come from :func:`pinsmc.tuning.design` for the control period.
    """

    name = "monitoring_smc"
    DESIGNED = (*LAW_PARAMETERS, "decay", "offset", "growth", "direction0")

    def __init__(self, robot: RobotModel, *, form: str = "designed", lam: object = None, k: object = None,
                 integral_gain: object = None, eta: object = None, boundary_layer: object = None,
                 integral_limit: object = None, decay: object = None, offset: object = None, growth: object = None,
                 direction0: object = None) -> None:
        Controller.__init__(self, robot)
        if form != "designed":
            raise InvalidParameterError(f"form: monitoring_smc has only form='designed', received {form!r}")
        given = {"lam": lam, "k": k, "integral_gain": integral_gain, "eta": eta, "boundary_layer": boundary_layer,
                 "integral_limit": integral_limit, "decay": decay, "offset": offset, "growth": growth,
                 "direction0": direction0}
        self.setup_form(form, {key: value for key, value in given.items() if value is not None})

    def configure(self, params: dict[str, Any]) -> None:
        self.configure_law(params)
        n = self.nv
        self.decay = check_vector("decay", params["decay"], n, positive=True)
        self.offset = check_vector("offset", params["offset"], n, positive=True)
        self.growth = check_number("growth", params["growth"])
        if not (self.growth > 1.0 and math.isfinite(self.growth)):
            raise InvalidParameterError(f"growth: expected a factor greater than 1, received {params['growth']!r}")
        self.direction0 = check_signs("direction0", params.get("direction0", 1.0), n)
        self._parts = [slice(i * n, (i + 1) * n) for i in range(4)]
        self._decay_period, self._decay_factor = math.nan, np.ones(n)  # exp(-decay dt) for the last dt

    def state_layout(self) -> dict[str, int]:
        self.require_configured()
        n = self.nv
        return {"xi": n, "held_direction": n, "monitor": n, "switch_count": n}

    def initial_state(self) -> np.ndarray:
        self.require_configured()
        z = np.zeros(4 * self.nv)
        z[self._parts[1]] = self.direction0
        return z  # the decaying term starts at 0: phi_0 = c_0

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        xi, direction, decaying, switches = (z[part] for part in self._parts)
        abs_s = np.abs(self.surface(x)[2])
        step = monitor(abs_s, decaying, switches, self.offset, self.growth)
        if not step.switched.any():
            return z
        decaying, switches = restart_monitor(step, abs_s, decaying, switches)
        return np.concatenate([np.where(step.switched, 0.0, xi), np.where(step.switched, -direction, direction),
                               decaying, switches])

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        self.require_configured()
        xi, direction, decaying, switches = (z[part] for part in self._parts)
        _, de, s = self.surface(x)
        tau = direction * self.command(x, de, s, xi)
        rate = np.where((np.abs(xi) >= self._xi_max) & (s * xi > 0.0), 0.0, s)
        n = self.nv
        derivative = np.concatenate([rate, np.zeros(n), -self.decay * decaying, np.zeros(n)])
        signals = NO_SIGNALS
        if log:
            signals = {"s": s, "direction": direction,
                       "threshold": monitoring_threshold(decaying, switches, self.offset, self.growth),
                       "switches": switches}
        return ControlOutput(tau, derivative, signals)

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        """One sample of the flow: forward Euler for ``xi``, the exact ``exp(-decay dt)`` for the decaying term."""
        z_next = z + dt * output.state_derivative
        if dt != self._decay_period:  # the same period every sample of a run: exp once
            self._decay_period, self._decay_factor = dt, np.exp(-self.decay * dt)
        part = self._parts[2]
        z_next[part] = z[part] * self._decay_factor
        return z_next

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        part = self._parts[0]
        z_next[part] = self.clamp_integral(z_next[part])
        return z_next
