"""The simulator's log: preallocated arrays filled sample by sample, cut at divergence.

Times and the reference are known before the run, so only the state, the torques and the controller's
signals are written in the loop; the tracking error is computed for all rows at the end.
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
        parts = [(name, int(start), int(start) + size)
                 for (name, size), start in zip(layout.items(), offsets[:-1], strict=True) if name in logged]
        self._runs: list[tuple[int, int, list[tuple[str, int, int]]]] = []  # adjacent logged parts: one copy a row
        for name, start, stop in parts:
            if self._runs and self._runs[-1][1] == start:
                self._runs[-1] = (self._runs[-1][0], stop, [*self._runs[-1][2], (name, start, stop)])
            else:
                self._runs.append((start, stop, [(name, start, stop)]))
        self._blocks: list[tuple[int, int, np.ndarray]] | None = None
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
        if tau_joint is not None:
            self.tau_joint[i] = tau_joint
        blocks = self._blocks
        if blocks is None:
            blocks = self._blocks = self._new_blocks()
        for start, stop, block in blocks:
            block[i] = z[start:stop]
        signals = self.signals
        for name, value in out.signals.items():
            array = signals.get(name)
            if array is None:
                array = self._new_signal(name, value)
            array[i] = value
        self.count = i + 1

    def _new_blocks(self) -> list[tuple[int, int, np.ndarray]]:
        """The rows of each run of logged states (NaN until written), each part's rows a view into its run's."""
        blocks = []
        for start, stop, names in self._runs:
            block = np.full((self.rows, stop - start), np.nan)
            for name, a, b in names:
                self.states[name] = block[:, a - start:b - start]
            blocks.append((start, stop, block))
        return blocks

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
