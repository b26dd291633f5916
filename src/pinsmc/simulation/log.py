"""The simulator's log: preallocated arrays filled sample by sample, cut at divergence.

Times and the reference are known before the run, so only the state, the torques and the controller's
signals are written in the loop (on the compiled plant step's path the state and torques by the step itself, in
C++: :meth:`Log.compiled_rows`); the tracking error is computed for all rows at the end.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.base import Controller, ControlOutput
from pinsmc.errors import InvalidParameterError
from pinsmc.model import RobotModel
from pinsmc.simulation.result import ControlRate, SimulationResult

DIVERGENCE_LIMIT = 1e8
"""A state component beyond this magnitude (rad, rad/s) counts as diverged."""
_SQUARED_LIMIT = DIVERGENCE_LIMIT * DIVERGENCE_LIMIT


def finite(v: np.ndarray, z: np.ndarray, tau: np.ndarray) -> bool:
    """True when v, z and tau are finite and inside :data:`DIVERGENCE_LIMIT` (one dot product per array)."""
    # NaN, inf and blow-ups all fail the comparison. q is the integral of v, so a finite v over the past
    # sample keeps q finite.
    if z.size:
        return v.dot(v) + tau.dot(tau) + z.dot(z) < _SQUARED_LIMIT
    return v.dot(v) + tau.dot(tau) < _SQUARED_LIMIT


class Log:
    """Rows of q, v, torques and signals; the grids of t and the reference are given up front.

    Besides the (possibly decimated) rows, :meth:`feed` keeps the commanded and applied torque at every
    control sample (``control_rows`` of them, one every control period): the full-rate torque the chattering
    metrics need, independent of ``log_every``. When every control sample is logged (``times`` has
    ``control_rows`` entries) the rows' torques are those arrays, written once by :meth:`feed`.
    """

    def __init__(self, controller: Controller, times: np.ndarray,
                 reference: tuple[np.ndarray, np.ndarray, np.ndarray], nq: int, nv: int,
                 environment: bool, control_rows: int) -> None:
        rows = times.size
        self.control_tau_cmd, self.control_tau_applied = np.empty((control_rows, nv)), np.empty((control_rows, nv))
        self.control_count = 0
        self.rows, self.count = rows, 0
        self.times, self.reference = times, reference
        self.q, self.v = np.empty((rows, nq)), np.empty((rows, nv))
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
        if name in self._layout:
            raise InvalidParameterError(f"controller signal {name!r} has the name of one of its states "
                                        f"({sorted(self._layout)}); rename the signal")
        array = self.signals[name] = np.full((self.rows, int(np.size(value))), np.nan)
        return array

    def diverged(self, t: float, controller: Controller, z: np.ndarray) -> Log:
        """Close the log at a blow-up detected at time ``t`` [s]."""
        self.status = "diverged"
        self.diverged_at = float(t)
        self.message = (f"diverged: the state or torque left the finite range at t = {t:.6g} s; "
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
        return SimulationResult(status=self.status, message=self.message,  # type: ignore[arg-type]
                                signals={k: v[:n].copy() for k, v in {**self.states, **self.signals}.items()},
                                metadata=metadata, diverged_at=self.diverged_at, last_finite_state=last,
                                control_rate=control, **cut)
