"""The simulator's log: preallocated arrays filled sample by sample, cut at divergence.

Times and the reference are known before the run, so only the state, the torques and the controller's
signals are written in the loop (on the compiled plant step's path the state and torques by the step itself, in
C++: :meth:`Log.compiled_rows`); the tracking error is computed for all rows at the end.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pinsmc.controllers.base import Controller, ControlOutput
from pinsmc.controllers.state import STATE_LIMIT, StateLayout
from pinsmc.errors import InvalidParameterError
from pinsmc.model import RobotModel
from pinsmc.simulation.result import ControlRate, SimulationResult

DIVERGENCE_LIMIT = 1e8
"""A joint velocity [rad/s] or torque [N m] of this magnitude counts as diverged (no arm comes near it)."""
_SQUARED_LIMIT = DIVERGENCE_LIMIT * DIVERGENCE_LIMIT


class DivergenceTest:
    """When a run has diverged, each quantity judged in its own unit.

    The arm's velocity [rad/s] and the commanded torque [N m] against :data:`DIVERGENCE_LIMIT` (the norm of
    each), the controller's state in units of its parts' limits (``controller.layout``,
    :meth:`~pinsmc.controllers.state.StateLayout.with_limits`: the norm of ``z / limit``, an infinite limit
    only for being finite). NaN and inf fail every comparison. :attr:`finite` is the per-sample test: one dot
    product per array; a state beyond its smallest limit costs one multiplication more.
    """

    def __init__(self, controller: Controller) -> None:
        layout = controller.layout
        if layout.sizes != controller.state_layout():
            layout = StateLayout(**controller.state_layout())
        self.layout = layout
        inverse = layout.inverse_limits()
        self.inverse_limits = inverse
        if inverse is None:
            self.finite = _finite_default
        else:
            scaled = np.empty(inverse.size)
            largest = float(inverse.max())
            inside = 1.0 / (largest * largest) if largest > 0.0 else math.inf  # |z| below the smallest limit

            def finite(v: np.ndarray, z: np.ndarray, tau: np.ndarray) -> bool:
                if v.dot(v) < _SQUARED_LIMIT and tau.dot(tau) < _SQUARED_LIMIT:
                    if z.dot(z) < inside:
                        return True
                    w = np.multiply(z, inverse, out=scaled)
                    return bool(w.dot(w) < 1.0)
                return False

            self.finite = finite

    def state_excess(self, z: np.ndarray) -> float:
        """The squared norm of ``z`` in units of its limits, minus 1 (negative inside, NaN when not finite)."""
        scaled = z / STATE_LIMIT if self.inverse_limits is None else z * self.inverse_limits
        return float(scaled.dot(scaled)) - 1.0

    def cause(self, v: np.ndarray, z: np.ndarray, tau: np.ndarray) -> str:
        """Which quantity left its range, in words (called once, at a divergence)."""
        if not v.dot(v) < _SQUARED_LIMIT:
            return f"the joint velocity (|v| = {np.sqrt(v.dot(v)):.3g} rad/s, limit {DIVERGENCE_LIMIT:g})"
        if not tau.dot(tau) < _SQUARED_LIMIT:
            return f"the commanded torque (|tau| = {np.sqrt(tau.dot(tau)):.3g} N m, limit {DIVERGENCE_LIMIT:g})"
        if z.size:
            return f"the controller state (its part {self.layout.largest_part(z)!r} past its limit)"
        return "the state"


def _finite_default(v: np.ndarray, z: np.ndarray, tau: np.ndarray) -> bool:
    """The test of :class:`DivergenceTest` when every state part has the default limit :data:`STATE_LIMIT`."""
    # q is the integral of v, so a finite v over the past sample keeps q finite.
    if v.dot(v) < _SQUARED_LIMIT and tau.dot(tau) < _SQUARED_LIMIT:
        return not z.size or bool(z.dot(z) < _SQUARED_STATE_LIMIT)
    return False


_SQUARED_STATE_LIMIT = STATE_LIMIT * STATE_LIMIT


class Log:
    """Rows of q, v, torques and signals; the grids of t and the reference are given up front.

    Besides the (possibly decimated) rows, :meth:`feed` keeps the commanded and applied torque at every
    control sample (``control_rows`` of them, one every control period): the full-rate torque the chattering
    metrics need, independent of ``log_every``. When every control sample is logged (``times`` has
    ``control_rows`` entries) the rows' torques are those arrays, written once by :meth:`feed`. With
    ``measured``, the rows also keep what the controller read (:meth:`record_measured`): the result's signals
    ``q_measured`` and ``v_measured``.
    """

    def __init__(self, controller: Controller, times: np.ndarray,
                 reference: tuple[np.ndarray, np.ndarray, np.ndarray], nq: int, nv: int,
                 environment: bool, control_rows: int, measured: bool = False) -> None:
        rows = times.size
        self.control_tau_cmd, self.control_tau_applied = np.empty((control_rows, nv)), np.empty((control_rows, nv))
        self.control_count = 0
        self.rows, self.count = rows, 0
        self.times, self.reference = times, reference
        self.q, self.v = np.empty((rows, nq)), np.empty((rows, nv))
        self.measured = {"q_measured": np.empty((rows, nq)), "v_measured": np.empty((rows, nv))} if measured else {}
        self._torques_fed = rows == control_rows
        if self._torques_fed:
            self.tau_cmd, self.tau_applied = self.control_tau_cmd, self.control_tau_applied
        else:
            self.tau_cmd, self.tau_applied = np.empty((rows, nv)), np.empty((rows, nv))
        self.tau_joint = np.empty((rows, nv)) if environment else self.tau_applied
        self.states: dict[str, np.ndarray] = {}  # the logged parts of the controller's state
        self.signals: dict[str, np.ndarray] = {}  # the controller's own signals
        layout, logged = controller.state_layout(), set(controller.logged_states())
        offsets = np.cumsum([0, *layout.values()])
        self._layout = layout
        self._logged = [(name, int(start), int(start) + size)
                        for (name, size), start in zip(layout.items(), offsets[:-1], strict=True) if name in logged]
        self.status, self.message = "completed", "completed"
        self.diverged_at: float | None = None
        self.final_controller_state = controller.initial_state()

    def record(self, q: np.ndarray, v: np.ndarray, z: np.ndarray, out: ControlOutput,
               tau_applied: np.ndarray, tau_joint: np.ndarray | None) -> None:
        """Write one row, after :meth:`feed` of the same sample.

        ``tau_joint`` is None when no friction or disturbance acts (it equals tau_applied).
        """
        i = self.count
        self.q[i], self.v[i] = q, v
        if not self._torques_fed:
            self.tau_cmd[i], self.tau_applied[i] = out.tau, tau_applied
        self.record_rest(i, z, out, tau_joint)
        self.count = i + 1

    @property
    def has_rest(self) -> bool:
        """True when a row holds more than q, v and the torques: logged controller states or ``tau_joint``.

        (A controller output's signals come on top, see :meth:`record_rest`.)
        """
        return bool(self._logged) or self.tau_joint is not self.tau_applied

    def compiled_rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The arrays the compiled plant step writes rows of.

        ``(control_tau_cmd, control_tau_applied, q, v, tau_cmd, tau_applied)``: it does :meth:`feed` and the state
        and torques of :meth:`record` itself; the loop then calls :meth:`record_rest` and, at the end,
        :meth:`written`.
        """
        return (self.control_tau_cmd, self.control_tau_applied, self.q, self.v, self.tau_cmd, self.tau_applied)

    def record_rest(self, i: int, z: np.ndarray, out: ControlOutput, tau_joint: np.ndarray | None) -> None:
        """Write row ``i``'s logged controller states, signals and ``tau_joint`` (None: it equals tau_applied)."""
        if tau_joint is not None:
            self.tau_joint[i] = tau_joint
        states, signals = self.states, self.signals
        for name, start, stop in self._logged:
            array = states.get(name)
            if array is None:
                array = states[name] = np.full((self.rows, stop - start), np.nan)
            array[i] = z[start:stop]
        for name, value in out.signals.items():
            array = signals.get(name)
            if array is None:
                array = self._new_signal(name, value)
            array[i] = value

    def written(self, samples: int, every: int) -> None:
        """The compiled step wrote the first ``samples`` control samples, a row every ``every`` of them."""
        self.control_count = samples
        self.count = (samples + every - 1) // every

    def record_measured(self, q_measured: np.ndarray, v_measured: np.ndarray, i: int | None = None) -> None:
        """Write what the controller read into row ``i`` (default: the next row, before :meth:`record`)."""
        i = self.count if i is None else i
        self.measured["q_measured"][i], self.measured["v_measured"][i] = q_measured, v_measured

    def feed(self, tau_cmd: np.ndarray, tau_applied: np.ndarray) -> None:
        """Keep the torques of the next control sample (every sample, logged or not)."""
        i = self.control_count
        self.control_tau_cmd[i], self.control_tau_applied[i] = tau_cmd, tau_applied
        self.control_count = i + 1

    def last_time(self) -> str:
        """The time of the last logged row, as text (``"none"`` before the first)."""
        return f"{self.times[self.count - 1]:.6g} s" if self.count else "none"

    def _new_signal(self, name: str, value: Any) -> np.ndarray:
        """The rows of a controller signal first seen with ``value`` (NaN until written)."""
        if name in self._layout or name in self.measured:
            raise InvalidParameterError(f"controller signal {name!r} has the name of one of its states "
                                        f"({sorted(self._layout)}); rename the signal")
        array = self.signals[name] = np.full((self.rows, int(np.size(value))), np.nan)
        return array

    def diverged(self, t: float, controller: Controller, z: np.ndarray, cause: str = "the state or torque") -> Log:
        """Close the log at a blow-up detected at time ``t`` [s]; ``cause`` names what left its range."""
        self.status = "diverged"
        self.diverged_at = float(t)
        self.message = (f"diverged: {cause} left its range at t = {t:.6g} s; "
                        f"last finite sample at {self.last_time()}")
        self.final_controller_state = z if np.all(np.isfinite(z)) else controller.initial_state()
        return self

    def completed(self, z: np.ndarray) -> Log:
        """Close the log at the end of the run."""
        self.final_controller_state = z
        return self

    def result(self, metadata: dict[str, Any], robot: RobotModel) -> SimulationResult:
        """The result, arrays cut to the rows written (all finite), with the tracking error."""
        n = self.count
        q_ref, v_ref, a_ref = (r[:n].copy() for r in self.reference)
        cut = {"t": self.times[:n].copy(), "q_ref": q_ref, "v_ref": v_ref, "a_ref": a_ref}
        cut.update({name: getattr(self, name)[:n].copy() for name in
                    ("q", "v", "tau_cmd", "tau_applied", "tau_joint")})
        if robot.has_continuous_joints:
            cut["error"] = np.array([robot.difference(r, q) for r, q in zip(q_ref, cut["q"], strict=True)]
                                    ).reshape(n, robot.nv)
        else:
            cut["error"] = cut["q"] - q_ref
        cut["error_dot"] = cut["v"] - v_ref
        last = (cut["q"][-1].copy(), cut["v"][-1].copy()) if self.status == "diverged" and n else None
        m = self.control_count
        control = ControlRate(float(metadata["period"]), self.control_tau_cmd[:m].copy(),
                              self.control_tau_applied[:m].copy())
        logged = {**self.states, **self.signals, **self.measured}
        return SimulationResult(status=self.status, message=self.message,  # type: ignore[arg-type]
                                signals={k: v[:n].copy() for k, v in logged.items()},
                                metadata=metadata, diverged_at=self.diverged_at, last_finite_state=last,
                                control_rate=control, **cut)
