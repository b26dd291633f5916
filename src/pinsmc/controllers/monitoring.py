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

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.design import DEFAULT_UNCERTAINTY, DESIGNED, rounded1
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import StateLayout
from pinsmc.controllers.surfaces import check_signs
from pinsmc.controllers.unknown_direction import DirectionLaw, direction_law_gains, loop_rate
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel
from pinsmc.model.workspace import Workspace

TOLERANCE = 0.01
"""[rad]: the tracking error the direction logic treats as normal (monitoring offset ``lam TOLERANCE``) [C]."""
GROWTH = 2.0
"""``c_k+1 / c_k`` of the monitoring function [C]."""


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
class MonitoringSMC(DirectionLaw):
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
    without bound the number of switches is finite (docs/unknown_direction.md). The papers have no such law.

    Logged: ``s`` [rad/s], ``direction`` (+1/-1), ``threshold`` (the monitoring function right after the
    instant's jump) [rad/s] and ``switches`` (the count ``k``). Gains left at ``designed`` come from
    :meth:`design`.

    Args:
        robot: the nominal model.
        period: the control period [s] the gains are designed for.
        uncertainty: the matched uncertainty the design covers, a fraction of the model torque [-].
        lam: the surface's bandwidth [1/s].
        linear_gain: the linear feedback on ``s`` [1/s].
        integral_gain: the feedback on ``xi``, the integral of ``s`` [1/s^2].
        switching_gain: the switching term's gain [rad/s^2].
        boundary_layer: the width of the switching term's layer on ``s`` [rad/s].
        integral_limit: the most the integral term may ask for [rad/s^2].
        decay: ``a`` of the monitoring function, below the closed loop's rate [1/s].
        offset: ``c_0``, the monitoring function's first offset [rad/s].
        growth: ``c_k+1 / c_k``, greater than 1 [-].
        direction0: the initial estimate of ``sign(B_ii)``, +1 or -1 per joint [-].
    """

    name = "monitoring_smc"
    GAINS = ("lam", "linear_gain", "integral_gain", "switching_gain", "boundary_layer", "integral_limit", "decay",
             "offset")

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, uncertainty: float = DEFAULT_UNCERTAINTY,
                 lam: object = DESIGNED, linear_gain: object = DESIGNED, integral_gain: object = DESIGNED,
                 switching_gain: object = DESIGNED, boundary_layer: object = DESIGNED,
                 integral_limit: object = DESIGNED, decay: object = DESIGNED, offset: object = DESIGNED,
                 growth: object = GROWTH, direction0: object = 1.0) -> None:
        super().__init__(robot, period=period)
        self.setup(uncertainty, {"lam": lam, "linear_gain": linear_gain, "integral_gain": integral_gain,
                                 "switching_gain": switching_gain, "boundary_layer": boundary_layer,
                                 "integral_limit": integral_limit, "decay": decay, "offset": offset,
                                 "growth": growth, "direction0": direction0})

    def configure(self, gains: dict[str, Any]) -> None:
        self.configure_law(gains)
        n = self.nv
        self.decay = check_vector("decay", gains["decay"], n, positive=True)
        self.offset = check_vector("offset", gains["offset"], n, positive=True)
        self.growth = check_number("growth", gains["growth"])
        if not (self.growth > 1.0 and math.isfinite(self.growth)):
            raise InvalidParameterError(f"growth: expected a factor greater than 1, received {gains['growth']!r}")
        self.direction0 = check_signs("direction0", gains["direction0"], n)
        self.layout = StateLayout(xi=n, held_direction=n, monitor=n, switch_count=n, started=1)
        self._parts = self.layout.parts
        self._decay_factor = np.exp(-self.decay * self.period)  # the exact flow of one period

    def initial_state(self) -> np.ndarray:
        return self.layout.pack({"held_direction": self.direction0})  # the first instant starts the function

    def logged_states(self) -> tuple[str, ...]:
        """Every state but ``started``, the flag of the first instant."""
        return ("xi", "held_direction", "monitor", "switch_count")

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        z = self.start_reaching(x, z)
        x = self.reaching_input(x, z)
        parts = self._parts
        abs_s = np.abs(self.surface(x)[2])
        if not z[parts.started][0]:  # t_0: phi_0(t) = |s(t_0)| exp(-decay (t - t_0)) + c_0
            started = z.copy()
            started[parts.monitor], started[parts.started] = abs_s, 1.0
            return started
        decaying, switches = z[parts.monitor], z[parts.switch_count]
        step = monitor(abs_s, decaying, switches, self.offset, self.growth)
        if not step.switched.any():
            return z
        jumped = z.copy()
        jumped[parts.monitor], jumped[parts.switch_count] = restart_monitor(step, abs_s, decaying, switches)
        jumped[parts.xi] = np.where(step.switched, 0.0, z[parts.xi])
        direction = z[parts.held_direction]
        jumped[parts.held_direction] = np.where(step.switched, -direction, direction)
        return jumped

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        x = self.reaching_input(x, z)
        parts = self._parts
        xi, direction = z[parts.xi], z[parts.held_direction]
        _, de, s = self.surface(x)
        tau = direction * self.command(x, de, s, xi)
        derivative = np.zeros(z.size)
        clipped = self.clipped(tau)
        derivative[parts.xi] = self.integral_rate(s, xi, clipped)
        derivative[parts.monitor] = 0.0 if clipped else -self.decay * z[parts.monitor]  # held while clipped
        signals = NO_SIGNALS
        if log:
            signals = {"s": s, "direction": direction,
                       "threshold": monitoring_threshold(z[parts.monitor], z[parts.switch_count], self.offset,
                                                         self.growth),
                       "switches": z[parts.switch_count]}
        return ControlOutput(tau, derivative, signals)

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        """One sample of the flow: forward Euler for ``xi``, the exact ``exp(-decay dt)`` for the decaying term."""
        z_next = z + dt * output.state_derivative
        part = self._parts.monitor
        if self.clipped(output.tau):  # a clipped command is no evidence: the function holds its value
            return z_next
        factor = self._decay_factor if dt == self.period else np.exp(-self.decay * dt)
        z_next[part] = z[part] * factor
        return z_next

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        part = self._parts.xi
        z_next[part] = self.clamp_integral(z_next[part])
        return z_next

    @classmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        """The shared law plus ``decay``, ``offset`` and ``growth``."""
        params, reasons = direction_law_gains(space, period, bound, bound_reason)
        omega = loop_rate(period)
        params.update(decay=rounded1(omega / 4), offset=rounded1(0.5 * omega * TOLERANCE), growth=GROWTH)
        reasons.update(decay="[1/s] = omega / 4: below the loop's rate, so a right direction stays under phi_k",
                       offset=f"[rad/s] = lam x {TOLERANCE:g} rad: |s| a tracking error of {TOLERANCE:g} rad gives",
                       growth=f"c_k+1 = {GROWTH:g} c_k: the offsets grow without bound, so switches are finite")
        return params, reasons
